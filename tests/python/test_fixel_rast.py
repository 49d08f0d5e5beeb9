"""fixel-rast, the real binary: known triangles give known pixels, every bad input gives
exit status 1 or 2 and exactly one `error: ...` line, never a crash.

The binary is $B/bin/fixel-rast (B: the build folder, default `build`); the san build
($B/san/bin/fixel-rast) runs the bad and extreme inputs too when it exists.
"""

import os
import subprocess
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
BIN = BUILD / "bin" / "fixel-rast"
SAN_BIN = BUILD / "san" / "bin" / "fixel-rast"
BINARIES = [BIN] + ([SAN_BIN] if SAN_BIN.exists() else [])


def vtx(x, y, z=0.5, w=1, r=255, g=255, b=255, a=255, u=0, v=0):
    return f"{x} {y} {z} {w} {r} {g} {b} {a} {u} {v}"


def tri(*verts):
    return "   ".join(verts)


def run(tmp_path, lines, *args, binary=BIN, name="tris.txt"):
    src = tmp_path / name
    src.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.png"
    proc = subprocess.run([str(binary), *args, "--out", str(out), str(src)],
                          capture_output=True, text=True, timeout=60)
    return proc, out


def pixels(path):
    img = Image.open(path)
    assert img.mode == "RGB"
    return img


@pytest.fixture(autouse=True)
def need_binary():
    assert BIN.exists(), f"{BIN} not built (make build)"


def test_help():
    proc = subprocess.run([str(BIN), "--help"], capture_output=True, text=True)
    assert proc.returncode == 0
    assert "usage: fixel-rast" in proc.stdout
    for opt in ("--size", "--blend", "--depth", "--cull", "--band-height", "--format", "--dither",
                "--out", "--depth-out", "--clear"):
        assert opt in proc.stdout


def test_square_covers_exactly_its_pixels(tmp_path):
    # Two triangles over [2, 6) x [3, 7) with corners on pixel corners: 16 pixels, each once.
    c = dict(r=10, g=200, b=30)
    lines = ["# a square of two triangles", "",
             tri(vtx(2, 3, **c), vtx(6, 3, **c), vtx(6, 7, **c)),
             tri(vtx(2, 3, **c), vtx(6, 7, **c), vtx(2, 7, **c)) + "  # second half"]
    proc, out = run(tmp_path, lines, "--size", "10x9", "--clear", "5,6,7")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "2 triangles, 16 covered pixels, 0 rejected, 1 bands"
    img = pixels(out)
    assert img.size == (10, 9)
    for y in range(9):
        for x in range(10):
            inside = 2 <= x < 6 and 3 <= y < 7
            assert img.getpixel((x, y)) == ((10, 200, 30) if inside else (5, 6, 7)), (x, y)


def test_top_left_rule_on_pixel_centres(tmp_path):
    # Corners on pixel centres 1.5 .. 5.5: the left and top edges' centres are in, the
    # right and bottom ones out: pixels 1..4 x 1..4.
    lines = [tri(vtx(1.5, 1.5), vtx(5.5, 1.5), vtx(5.5, 5.5)),
             tri(vtx(1.5, 1.5), vtx(5.5, 5.5), vtx(1.5, 5.5))]
    proc, out = run(tmp_path, lines, "--size", "8x8")
    assert proc.returncode == 0, proc.stderr
    img = pixels(out)
    for y in range(8):
        for x in range(8):
            want = (255, 255, 255) if 1 <= x <= 4 and 1 <= y <= 4 else (0, 0, 0)
            assert img.getpixel((x, y)) == want, (x, y)


def test_snapping_to_sixteenths(tmp_path):
    # x = 2.03 snaps to 2 + 0/16 (2.03 * 16 = 32.48): the same picture as x = 2.
    a, _ = run(tmp_path, [tri(vtx(2.03, 0), vtx(7, 0), vtx(2.03, 7))], "--size", "8x8", name="a.txt")
    img_a = pixels(tmp_path / "out.png").tobytes()
    b, _ = run(tmp_path, [tri(vtx(2, 0), vtx(7, 0), vtx(2, 7))], "--size", "8x8", name="b.txt")
    assert a.returncode == b.returncode == 0
    assert pixels(tmp_path / "out.png").tobytes() == img_a


def test_gouraud_and_rgb565(tmp_path):
    # Flat-coloured rgb565: 255 -> 31 -> 255, 128 -> 32 -> 130, 0 -> 0.
    c = dict(r=255, g=128, b=0)
    proc, out = run(tmp_path, [tri(vtx(0, 0, **c), vtx(8, 0, **c), vtx(0, 8, **c))], "--size", "8x8",
                    "--format", "rgb565")
    assert proc.returncode == 0, proc.stderr
    assert pixels(out).getpixel((1, 1)) == (255, 130, 0)
    # Gouraud: red at (0, 0), green at (32, 0), blue at (0, 32); centre (8.5, 4.5) has
    # weights (19/32, 8.5/32, 4.5/32) -> (151.4, 67.7, 35.9).
    proc, out = run(tmp_path, [tri(vtx(0, 0, r=255, g=0, b=0), vtx(32, 0, r=0, g=255, b=0),
                                   vtx(0, 32, r=0, g=0, b=255))], "--size", "32x32")
    assert proc.returncode == 0, proc.stderr
    got = pixels(out).getpixel((8, 4))
    for g, want in zip(got, (255 * 19 / 32, 255 * 8.5 / 32, 255 * 4.5 / 32)):
        assert abs(g - want) <= 2, got


def test_perspective_correct_colour(tmp_path):
    # w = 1, 4, 2 at the three corners: weights lambda_i / w_i, normalised.
    verts = [vtx(0, 0, w=1, r=255, g=0, b=0), vtx(32, 0, w=4, r=0, g=255, b=0),
             vtx(0, 32, w=2, r=0, g=0, b=255)]
    proc, out = run(tmp_path, [tri(*verts)], "--size", "32x32")
    assert proc.returncode == 0, proc.stderr
    l0, l1, l2 = 19 / 32, 8.5 / 32, 4.5 / 32
    q = (l0 / 1, l1 / 4, l2 / 2)
    want = [255 * v / sum(q) for v in q]
    got = pixels(out).getpixel((8, 4))
    for g, w in zip(got, want):
        assert abs(g - w) <= 3, (got, want)


def test_depth_test_and_depth_png(tmp_path):
    near = dict(z=0.2, r=0, g=255, b=0)
    far = dict(z=0.6, r=255, g=0, b=0)
    lines = [tri(vtx(0, 0, **near), vtx(8, 0, **near), vtx(0, 8, **near)),
             tri(vtx(0, 0, **far), vtx(12, 0, **far), vtx(0, 12, **far))]
    depth = tmp_path / "depth.png"
    proc, out = run(tmp_path, lines, "--size", "12x12", "--depth", "lequal", "--depth-out", str(depth))
    assert proc.returncode == 0, proc.stderr
    img = pixels(out)
    assert img.getpixel((1, 1)) == (0, 255, 0)   # near drawn first, far one hidden
    assert img.getpixel((9, 1)) == (255, 0, 0)   # only the far one there
    d = Image.open(depth)
    assert d.mode in ("I;16", "I;16B", "I")
    assert d.size == (12, 12)
    assert d.getpixel((1, 1)) == 13107           # 0.2 * 65535
    assert abs(d.getpixel((9, 1)) - 39321) <= 1  # 0.6 * 65535
    assert d.getpixel((11, 11)) == 65535         # untouched: the clear depth
    # Without a depth test the later (far) triangle overwrites.
    proc, out = run(tmp_path, lines, "--size", "12x12")
    assert pixels(out).getpixel((1, 1)) == (255, 0, 0)


def test_culling_counter_clockwise_is_front(tmp_path):
    # (0,0) -> (0,8) -> (8,0) on a y-down screen turns counter-clockwise: a front face.
    ccw = [tri(vtx(0, 0), vtx(0, 8), vtx(8, 0))]
    cw = [tri(vtx(0, 0), vtx(8, 0), vtx(0, 8))]
    for lines, cull, drawn in ((ccw, "back", True), (ccw, "front", False), (cw, "back", False),
                               (cw, "front", True), (cw, "none", True)):
        proc, out = run(tmp_path, lines, "--size", "8x8", "--cull", cull)
        assert proc.returncode == 0, proc.stderr
        assert (pixels(out).getpixel((1, 1)) == (255, 255, 255)) == drawn, (lines, cull)
        assert proc.stdout.startswith(f"1 triangles, {28 if drawn else 0} covered pixels")


def test_blending(tmp_path):
    c = dict(r=100, g=50, b=200, a=64)
    lines = [tri(vtx(0, 0, **c), vtx(8, 0, **c), vtx(0, 8, **c))] * 2
    proc, out = run(tmp_path, lines, "--size", "8x8", "--blend", "add")
    assert proc.returncode == 0, proc.stderr
    assert pixels(out).getpixel((1, 1)) == (200, 100, 255)  # saturates at 255
    proc, out = run(tmp_path, lines[:1], "--size", "8x8", "--blend", "alpha", "--clear", "0,200,0")
    got = pixels(out).getpixel((1, 1))
    a = 64 / 255
    for g, want in zip(got, (100 * a, 50 * a + 200 * (1 - a), 200 * a)):
        assert abs(g - want) <= 2, got


def test_bands_and_bin_mode_give_the_same_picture(tmp_path):
    lines = []
    for k in range(40):
        x0, y0 = (k * 37) % 61, (k * 23) % 47
        lines.append(tri(vtx(x0, y0, z=(k % 7) / 7, r=k * 6, g=255 - k * 5, b=(k * 40) % 256),
                         vtx(x0 + 25.3, y0 + 3.7, z=0.5, r=0, g=k, b=255),
                         vtx(x0 + 4.1, y0 + 30.9, z=1 - (k % 5) / 5, r=255, g=0, b=k)))
    ref = None
    for extra in (["--band-height", "48"], ["--band-height", "1"], ["--band-height", "7"],
                  ["--band-height", "16"], ["--band-height", "16", "--bin", "1000000"],
                  ["--band-height", "7", "--bin", "1000000"], ["--band-height", "7", "--bin", "64"]):
        proc, out = run(tmp_path, lines, "--size", "64x48", "--depth", "less", "--format", "rgb565", *extra)
        assert proc.returncode == 0, (extra, proc.stderr)
        data = pixels(out).tobytes()
        if ref is None:
            ref = data
            bands = int(proc.stdout.split(",")[3].split()[0])
            assert bands == 1
        assert data == ref, extra
    assert "fell back" in proc.stdout  # the 64-byte arena cannot hold the frame


@pytest.mark.parametrize("fmt", ["rgb888", "rgb565", "rgb565be", "rgb332", "l8", "i8", "mono1"])
def test_every_format_renders(tmp_path, fmt):
    c = dict(r=255, g=255, b=255)
    proc, out = run(tmp_path, [tri(vtx(0, 0, **c), vtx(16, 0, **c), vtx(0, 16, **c))], "--size", "16x16",
                    "--format", fmt, "--band-height", "8")
    assert proc.returncode == 0, proc.stderr
    img = pixels(out)
    assert img.getpixel((2, 2)) == (255, 255, 255)
    assert img.getpixel((15, 15)) == (0, 0, 0)


def test_mono1_height_not_a_multiple_of_8(tmp_path):
    # 10 rows: bands of 8 (the default) and then 2; the picture is the same as in rgb888.
    lines = [tri(vtx(0, 0), vtx(10, 0), vtx(0, 10))]
    proc, out = run(tmp_path, lines, "--size", "12x10", "--format", "mono1")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().endswith("2 bands")
    mono = pixels(out).tobytes()
    proc, out = run(tmp_path, lines, "--size", "12x10")
    assert pixels(out).tobytes() == mono


def test_extreme_coordinates_are_rejected_cleanly(tmp_path):
    lines = [tri(vtx(-100000, -100000), vtx(100000, -100000), vtx(0, 100000)),
             tri(vtx(-8191, -8191), vtx(8191, -8191), vtx(0, 8191)),
             tri(vtx(3, 3), vtx(3, 3), vtx(3, 3)),                       # degenerate
             tri(vtx(1, 1, w=1 / 65536), vtx(5, 1, w=32767), vtx(1, 5))]  # extreme w
    for binary in BINARIES:
        proc, out = run(tmp_path, lines, "--size", "16x16", binary=binary)
        assert proc.returncode == 0, (binary, proc.stderr)
        assert proc.stderr == ""
        n_tri, covered, rejected = (int(s.split()[0]) for s in proc.stdout.split(",")[:3])
        assert (n_tri, covered) == (4, 256)  # the +-8191 triangle covers the whole target
        assert rejected >= 1                 # the +-100000 one is outside the guard band


BAD_LINES = [
    ([tri(vtx(0, 0), vtx(1, 0))], 1, "expected 30 numbers", 1),
    (["# ok", tri(vtx(0, 0), vtx(1, 0), vtx(0, 1)) + " 7"], 1, "got more than 30", 2),
    ([tri(vtx(0, 0), vtx("abc", 0), vtx(0, 1))], 1, "'abc' is not a number (vertex 2, field x)", 1),
    ([tri(vtx(0, 0), vtx(1, 0), vtx(0, 1, w=0))], 1, "vertex 3: w = 0 must be > 0", 1),
    ([tri(vtx(0, 0, w=-2), vtx(1, 0), vtx(0, 1))], 1, "w = -2 must be > 0", 1),
    ([tri(vtx(0, 0, w=1e-9), vtx(1, 0), vtx(0, 1))], 1, "too small", 1),
    (["", tri(vtx(0, 0, z=1.5), vtx(1, 0), vtx(0, 1))], 1, "z = 1.5 must be in [0, 1]", 2),
    ([tri(vtx(0, 0, r=256), vtx(1, 0), vtx(0, 1))], 1, "r = 256 must be in [0, 255]", 1),
    ([tri(vtx("nan", 0), vtx(1, 0), vtx(0, 1))], 1, "is not a number", 1),
    ([tri(vtx("inf", 0), vtx(1, 0), vtx(0, 1))], 1, "is not a number", 1),
    ([tri(vtx(1e300, 0), vtx(1, 0), vtx(0, 1))], 1, "x = 1e+300 must be within", 1),
    ([tri(vtx(0, 0, u=1e6), vtx(1, 0), vtx(0, 1))], 1, "u = 1000000.0 must be within", 1),
]


@pytest.mark.parametrize("lines,status,message,line_no", BAD_LINES)
def test_bad_lines(tmp_path, lines, status, message, line_no):
    for binary in BINARIES:
        proc, out = run(tmp_path, lines, binary=binary)
        assert proc.returncode == status, (binary, proc.stderr)
        err = proc.stderr.splitlines()
        assert len(err) == 1, proc.stderr
        assert err[0].startswith(f"error: {tmp_path / 'tris.txt'}:{line_no}: "), err[0]
        assert message in err[0]
        assert not out.exists()


def test_binary_garbage(tmp_path):
    src = tmp_path / "garbage.txt"
    src.write_bytes(b"1 2 3\x00\xff\xfe\n")
    proc = subprocess.run([str(BIN), str(src)], capture_output=True, text=True)
    assert proc.returncode == 1
    assert proc.stderr.count("\n") == 1 and "garbage.txt:1:" in proc.stderr


BAD_ARGS = [
    (["--size", "0x5"], "--size: expected WxH"),
    (["--size", "12"], "--size: expected WxH"),
    (["--size", "5000x5"], "--size: expected WxH"),
    (["--blend", "multiply"], "--blend: expected off|alpha|add, got 'multiply'"),
    (["--depth", "sometimes"], "--depth: expected off|never|less"),
    (["--cull", "left"], "--cull: expected none|back|front"),
    (["--format", "rgb444"], "--format: expected rgb888|rgb565"),
    (["--dither", "maybe"], "--dither: expected off|on"),
    (["--band-height", "-3"], "--band-height: expected an integer"),
    (["--band-height", "x"], "--band-height: expected an integer"),
    (["--clear", "1,2"], "--clear: expected R,G,B"),
    (["--clear", "1,2,300"], "--clear: expected R,G,B"),
    (["--frobnicate"], "unrecognized option '--frobnicate'"),
    (["--format", "mono1", "--band-height", "5"], "mono1 needs a multiple of 8"),
    (["--format", "mono1", "--size", "8x7"], "mono1 needs a height of at least 8 rows"),
    (["--out"], "option '--out' needs a value"),
]


@pytest.mark.parametrize("args,message", BAD_ARGS)
def test_bad_arguments(tmp_path, args, message):
    src = tmp_path / "ok.txt"
    src.write_text(tri(vtx(0, 0), vtx(1, 0), vtx(0, 1)) + "\n")
    # Put the file first so that a trailing option without its value stays trailing.
    proc = subprocess.run([str(BIN), str(src), *args], capture_output=True, text=True)
    assert proc.returncode == 2, proc.stderr
    err = proc.stderr.splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), proc.stderr
    assert message in err[0] and err[0].endswith("(see fixel-rast --help)"), err[0]


def test_missing_input_and_unwritable_output(tmp_path):
    proc = subprocess.run([str(BIN)], capture_output=True, text=True)
    assert proc.returncode == 2 and "no input file" in proc.stderr
    proc = subprocess.run([str(BIN), str(tmp_path / "nope.txt")], capture_output=True, text=True)
    assert proc.returncode == 1 and proc.stderr.startswith("error: ") and "cannot open" in proc.stderr
    src = tmp_path / "ok.txt"
    src.write_text(tri(vtx(0, 0), vtx(1, 0), vtx(0, 1)) + "\n")
    # A folder where the PNG should go; a file where its folder should go.
    for out, text in ((tmp_path, "cannot write the PNG: Is a directory"),
                      (src / "x.png", f"{src}: cannot create the folder: {src} is not a folder")):
        proc = subprocess.run([str(BIN), str(src), "--out", str(out)], capture_output=True, text=True)
        assert proc.returncode == 1 and text in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr


def test_stdin(tmp_path):
    proc = subprocess.run([str(BIN), "--size", "4x4", "-"], input=tri(vtx(0, 0), vtx(4, 0), vtx(0, 4)) + "\n",
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("1 triangles, 6 covered pixels")
