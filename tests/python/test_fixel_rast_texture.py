"""fixel-rast --texture: textured quads give the expected pixels (nearest, every wrap mode,
replace and modulate, alpha from an RGBA PNG, trilinear minification), and bad texture files
or sizes give the one-line error and exit status 1 (bad option values: 2).

Binary: $B/bin/fixel-rast (B: the build folder, default `build`).
"""

import os
import subprocess
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
BIN = BUILD / "bin" / "fixel-rast"


@pytest.fixture(autouse=True)
def need_binary():
    assert BIN.exists(), f"{BIN} not built (make build)"


def vtx(x, y, u, v, c=255):
    return f"{x} {y} 0.5 1 {c} {c} {c} 255 {u} {v}"


def quad(x0, y0, x1, y1, u0, v0, u1, v1, c=255):
    a, b = vtx(x0, y0, u0, v0, c), vtx(x1, y0, u1, v0, c)
    d, e = vtx(x1, y1, u1, v1, c), vtx(x0, y1, u0, v1, c)
    return ["   ".join([a, b, d]), "   ".join([a, d, e])]


def rast(tmp_path, lines, *args):
    src = tmp_path / "tris.txt"
    src.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.png"
    proc = subprocess.run([str(BIN), *args, "--out", str(out), str(src)],
                          capture_output=True, text=True, timeout=60)
    return proc, out


def q565(c, bits):
    """The CLI's conversion of an 8-bit channel to `bits` and the core's decoding back."""
    n = (c * ((1 << bits) - 1) + 127) // 255
    return (n << (8 - bits)) | (n >> (2 * bits - 8)) if bits > 4 else n * 17


def texel(x, y):
    return (x * 32 + 10, y * 32 + 5, (x * 7 + y * 13) * 4 % 256)


def write_texture(path, w=8, h=8, rgba=False, fn=texel):
    img = Image.new("RGBA" if rgba else "RGB", (w, h))
    for y in range(h):
        for x in range(w):
            c = fn(x, y)
            img.putpixel((x, y), c + ((0,) if rgba else ()))
    img.save(path)
    return path


def expected(x, y):
    r, g, b = texel(x, y)
    return (q565(r, 5), q565(g, 6), q565(b, 5))


def test_textured_quad_replace_nearest_maps_texel_to_pixel(tmp_path):
    tex = write_texture(tmp_path / "t.png")
    proc, out = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), "--size", "8x8", "--texture", str(tex),
                     "--mode", "replace", "--filter", "nearest")
    assert proc.returncode == 0, proc.stderr
    img = Image.open(out)
    for y in range(8):
        for x in range(8):
            assert img.getpixel((x, y)) == expected(x, y), (x, y)


@pytest.mark.parametrize("wrap,index", [
    ("repeat", lambda i: i % 8),
    ("mirror", lambda i: i if i < 8 else 15 - i),
    ("clamp", lambda i: min(i, 7)),
])
def test_wrap_modes_over_two_repeats(tmp_path, wrap, index):
    tex = write_texture(tmp_path / "t.png")
    proc, out = rast(tmp_path, quad(0, 0, 16, 16, 0, 0, 2, 2), "--size", "16x16", "--texture", str(tex),
                     "--mode", "replace", "--wrap", wrap, "--persp-step", "1")
    assert proc.returncode == 0, proc.stderr
    img = Image.open(out)
    for y in range(16):
        for x in range(16):
            assert img.getpixel((x, y)) == expected(index(x), index(y)), (wrap, x, y)


def test_modulate_scales_by_the_vertex_colour(tmp_path):
    tex = write_texture(tmp_path / "t.png")
    proc, out = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1, c=128), "--size", "8x8", "--texture", str(tex))
    assert proc.returncode == 0, proc.stderr
    img = Image.open(out)
    for y in range(8):
        for x in range(8):
            got, want = img.getpixel((x, y)), [c * 128 / 255 for c in expected(x, y)]
            assert all(abs(g - w) <= 1 for g, w in zip(got, want)), (x, y, got, want)


def test_alpha_png_becomes_argb4444_and_blends(tmp_path):
    tex = tmp_path / "a.png"
    img = Image.new("RGBA", (4, 4), (255, 255, 255, 0))  # fully transparent white
    img.save(tex)
    proc, out = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), "--size", "8x8", "--texture", str(tex),
                     "--mode", "replace", "--blend", "alpha", "--clear", "10,20,30")
    assert proc.returncode == 0, proc.stderr
    assert set(all_pixels(out)) == {(10, 20, 30)}


def test_trilinear_minifies_a_fine_checker_to_grey(tmp_path):
    tex = write_texture(tmp_path / "c.png", 64, 64, fn=lambda x, y: (255,) * 3 if (x ^ y) & 1 else (0,) * 3)
    lines = quad(0, 0, 8, 8, 0, 0, 1, 1)
    proc, out = rast(tmp_path, lines, "--size", "8x8", "--texture", str(tex), "--filter", "trilinear",
                     "--mode", "replace")
    assert proc.returncode == 0, proc.stderr
    grey = all_pixels(out)
    assert all(118 <= c <= 137 for p in grey for c in p), grey[:8]
    # Without MIP maps the same quad aliases: nearest picks black or white texels.
    proc, out = rast(tmp_path, lines, "--size", "8x8", "--texture", str(tex), "--mode", "replace")
    assert proc.returncode == 0
    assert any(c in (0, 255) for p in all_pixels(out) for c in p)


def all_pixels(path):
    img = Image.open(path)
    return [img.getpixel((x, y)) for y in range(img.height) for x in range(img.width)]


def one_error_line(proc, status, text):
    assert proc.returncode == status, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: ")
    assert text in lines[0], lines[0]


@pytest.mark.parametrize("size", [(12, 8), (8, 3), (2048, 2048)])
def test_bad_texture_size(tmp_path, size):
    tex = tmp_path / "bad.png"
    Image.new("RGB", size).save(tex)
    proc, _ = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), "--texture", str(tex))
    one_error_line(proc, 1, f"texture is {size[0]}x{size[1]}; each side must be a power of two, at most 1024")


def test_missing_and_corrupt_texture_files(tmp_path):
    proc, _ = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), "--texture", str(tmp_path / "none.png"))
    one_error_line(proc, 1, "cannot read the texture")
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"\x89PNG\r\n\x1a\n this is not a png")
    proc, _ = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), "--texture", str(junk))
    one_error_line(proc, 1, "cannot read the texture")


@pytest.mark.parametrize("opt,val", [("--filter", "cubic"), ("--wrap", "border"), ("--mode", "decal"),
                                     ("--persp-step", "4")])
def test_bad_texture_option_values(tmp_path, opt, val):
    proc, _ = rast(tmp_path, quad(0, 0, 8, 8, 0, 0, 1, 1), opt, val)
    one_error_line(proc, 2, f"{opt}: expected")
