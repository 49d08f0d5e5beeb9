"""The .fxa container in Python (host_tools/fixel/fxa.py) against the board's loader in C.

- FxaWriter -> $B/bin/fixel-asset-check (fx_asset_open): the C loader accepts what the
  Python writer writes, and reports the counts that were written.
- read_fxa reads back exactly what FxaWriter wrote (records, blobs, names).
- Corruption found by both sides; the C header output compiles and opens on the host.
"""

import os
import struct
import subprocess
import zlib
from pathlib import Path

import pytest

from fixel import fxa

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
CHECK = BUILD / "bin" / "fixel-asset-check"
LIBFIXEL = BUILD / "host" / "libfixel.a"

FX_ONE = 65536


def check(path, *args):
    proc = subprocess.run([str(CHECK), str(path), *args], capture_output=True, text=True, timeout=60)
    fields = {}
    for line in proc.stdout.splitlines():
        key, _, value = line.partition(" ")
        fields.setdefault(key, value)
    return proc.returncode, fields, proc.stdout


def cube_writer():
    """A textured, skinned, animated cube in the shape `fixel convert` will write."""
    w = fxa.FxaWriter()
    corners = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    scale = 3  # fx32 units per step: +-1.0 needs 65536 / 3 < 32767 steps
    q = [round(c * FX_ONE / scale) for p in corners for c in p]
    pos = w.blob("VTXD", struct.pack(f"<{len(q)}h", *q))
    normals = w.blob("VTXD", bytes([0, 127, 0, 0] * 8))
    uvs = w.blob("VTXD", struct.pack("<16h", *([-32768, 32767] * 8)))
    faces = [0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
             2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3]
    idx = w.blob("VTXD", struct.pack(f"<{len(faces)}H", *faces))
    joints = w.blob("VTXD", bytes([0, 1, 0, 0] * 8))
    weights = w.blob("VTXD", bytes([200, 55, 0, 0] * 8))
    w.records("MESH", [dict(name=w.string("cube"), first_prim=0, prim_count=1,
                            pos_offset=(0, 0, 0), pos_scale=(scale,) * 3,
                            uv_offset=(32768, 32768), uv_scale=(1, 1),
                            bounds_min=(-FX_ONE,) * 3, bounds_max=(FX_ONE,) * 3)])
    w.records("PRIM", [dict(mode=fxa.MODE_TRIANGLES, index_size=2,
                            attributes=fxa.ATTR_POSITION | fxa.ATTR_NORMAL | fxa.ATTR_UV0 |
                            fxa.ATTR_JOINTS0 | fxa.ATTR_WEIGHTS0,
                            material=0, vertex_count=8, index_count=len(faces), positions=pos,
                            normals=normals, uv0=uvs, joints0=joints, weights0=weights,
                            indices=idx)])
    # RGB565 8x4 with its full MIP chain (8x4, 4x2, 2x1, 1x1), and an I8 4x4 with a palette.
    levels = []
    for lw, lh in [(8, 4), (4, 2), (2, 1), (1, 1)]:
        levels.append(w.blob("IMGD", struct.pack(f"<{lw * lh}H", *range(lw * lh))))
    pal = w.blob("IMGD", bytes(range(12)))
    i8 = w.blob("IMGD", bytes([i % 4 for i in range(16)]))
    cmap = w.blob("IMGD", bytes([i % 4 for i in range(256)] * 8))
    w.records("TEXR", [
        dict(name=w.string("bricks"), format=fxa.TEX_RGB565, log2_width=3, log2_height=2,
             level_count=4, levels=tuple(levels) + (fxa.NONE32,) * 7),
        dict(format=fxa.TEX_I8, log2_width=2, log2_height=2, level_count=1, palette=0,
             levels=(i8,) + (fxa.NONE32,) * 10),
    ])
    w.records("PALT", [dict(name=w.string("four"), count=4, entries=pal)])
    w.records("CMAP", [dict(palette=0, rows=8, data=cmap, kind=fxa.CMAP_LIGHT)])
    w.records("MATL", [dict(name=w.string("brick"), base_texture=0,
                            base_wrap=fxa.WRAP_REPEAT | (fxa.WRAP_MIRROR << 2),
                            base_mag_filter=fxa.FILTER_LINEAR,
                            base_min_filter=fxa.FILTER_LINEAR_MIPMAP_LINEAR,
                            alpha_mode=fxa.ALPHA_MASK, colormap=0)])
    w.records("NODE", [dict(name=w.string("root"), mesh=0, skin=0),
                       dict(name=w.string("bone"), parent=0, translation=(0, FX_ONE, 0)),
                       dict(name=w.string("tip"), parent=1, camera=0)])
    sj = w.blob("ANMD", struct.pack("<2H", 1, 2))
    w.records("SKIN", [dict(name=w.string("rig"), joint_count=2, skeleton=1, joints=sj)])
    times = w.blob("ANMD", struct.pack("<3i", 0, FX_ONE // 2, FX_ONE))
    values = w.blob("ANMD", struct.pack("<12i", 0, 0, 0, FX_ONE, 0, 0, 46341, 46341,
                                        0, 0, FX_ONE, 0))
    w.records("SAMP", [dict(interpolation=fxa.INTERP_LINEAR, components=4, key_count=3,
                            times=times, values=values)])
    w.records("CHAN", [dict(node=1, path=fxa.PATH_ROTATION, sampler=0)])
    w.records("ANIM", [dict(name=w.string("turn"), first_channel=0, channel_count=1,
                            first_sampler=0, sampler_count=1, duration=FX_ONE)])
    w.records("CAMR", [dict(name=w.string("eye"), type=fxa.CAMERA_PERSPECTIVE, yfov=68629,
                            znear=6554, zfar=100 * FX_ONE)])
    return w


@pytest.fixture(scope="module")
def cube_bytes():
    return cube_writer().build()


def need_check_tool():
    if not CHECK.exists():
        pytest.fail(f"{CHECK} missing: build it with `make B={BUILD.name} {CHECK.relative_to(ROOT)}`")


def test_c_loader_accepts_python_writer(tmp_path, cube_bytes):
    need_check_tool()
    path = tmp_path / "cube.fxa"
    path.write_bytes(cube_bytes)
    code, f, out = check(path)
    assert code == 0, out
    assert f["status"].startswith("0 ")
    assert f["version"] == "1.0"
    assert int(f["size"]) == len(cube_bytes)
    assert int(f["crc32"], 16) == zlib.crc32(cube_bytes[12:], zlib.crc32(cube_bytes[:8]))
    expect = dict(meshes=1, primitives=1, materials=1, textures=2, palettes=1, colormaps=1,
                  nodes=3, skins=1, animations=1, channels=1, samplers=1, cameras=1,
                  triangles=12, vertices=8, joints=2, blend_tables=0, morph_targets=0)
    for key, value in expect.items():
        assert int(f[key]) == value, (key, out)
    assert "texture 0 8x4 format 1 levels 4" in out
    assert "texture 1 4x4 format 5 levels 1" in out
    assert "node 2 parent 1 name tip" in out
    # fxa.summarize (what `fixel inspect` reports) agrees with the C loader's figures.
    summary = fxa.summarize(fxa.read_fxa(cube_bytes))
    for key in ("meshes", "textures", "nodes", "skins", "animations", "triangles", "vertices", "joints"):
        assert summary[key] == int(f[key]), key
    assert fxa.ram_bytes(fxa.read_fxa(cube_bytes), sizeof_asset=int(f["sizeof_asset"])) == int(f["ram"])
    # 3 world matrices, 3 poses, 2 skinning matrices, 8 cache slots on a 32-bit board.
    assert summary["ram"] == 232 + 3 * 64 + 3 * 40 + 2 * 64 + 8 * 48
    assert summary["texture_list"][0]["format"] == "RGB565"
    assert summary["section_bytes"]["IMGD"] == len(fxa.read_fxa(cube_bytes).blob("IMGD"))


def test_python_reader_reads_what_the_writer_wrote(cube_bytes):
    f = fxa.read_fxa(cube_bytes)
    assert f.version == (1, 0)
    assert f.total_size == len(cube_bytes)
    assert f.order[:4] == ["STRS", "VTXD", "IMGD", "ANMD"]
    for s in f.sections.values():
        assert s.offset % 16 == 0
    mesh = f.records("MESH")[0]
    assert f.string(mesh["name"]) == "cube"
    assert mesh["pos_scale"] == (3, 3, 3)
    prim = f.records("PRIM")[0]
    assert prim["vertex_count"] == 8 and prim["index_count"] == 36
    assert prim["colors0"] == fxa.NONE32
    vtx = f.blob("VTXD")
    q = struct.unpack_from("<24h", vtx, prim["positions"])
    assert q[:3] == (-21845, -21845, -21845)
    tex = f.records("TEXR")
    assert tex[0]["levels"][4:] == (fxa.NONE32,) * 7
    assert fxa.TEX_FORMAT_NAMES[tex[1]["format"]] == "I8"
    nodes = f.records("NODE")
    assert [n["parent"] for n in nodes] == [fxa.NONE16, 0, 1]
    assert nodes[0]["rotation"] == (0, 0, 0, FX_ONE)
    assert [f.string(n["name"]) for n in nodes] == ["root", "bone", "tip"]
    assert f.records("MATL")[0]["base_wrap"] == fxa.WRAP_MIRROR << 2
    assert f.count("BLND") == 0


def test_record_layouts_match_the_spec_sizes():
    assert fxa.RECORD_SIZES["MESH"] == 80
    assert fxa.RECORD_SIZES["PRIM"] == 48
    assert fxa.RECORD_SIZES["TEXR"] == 56
    for rtype, size in fxa.RECORD_SIZES.items():
        assert size % 4 == 0, rtype
        assert len(fxa.pack_record(rtype, {})) == size
    with pytest.raises(fxa.FxaError):
        fxa.pack_record("MESH", {"no_such_field": 1})


@pytest.mark.parametrize("where,expect", [
    (0, -3),     # magic
    (4, -4),     # major version
    (9, -6),     # the CRC itself
    (200, -6),   # the body
])
def test_corruption_is_found_by_both_readers(tmp_path, cube_bytes, where, expect):
    need_check_tool()
    bad = bytearray(cube_bytes)
    bad[where] ^= 0x10
    path = tmp_path / "bad.fxa"
    path.write_bytes(bytes(bad))
    code, f, out = check(path)
    assert code == 1, out
    assert f["status"].split()[0] == str(expect), out
    with pytest.raises(fxa.FxaError):
        fxa.read_fxa(bytes(bad))


def test_truncation_found_by_both_readers(tmp_path, cube_bytes):
    need_check_tool()
    for n in (0, 10, 31, 32, 100, len(cube_bytes) - 1):
        path = tmp_path / "short.fxa"
        path.write_bytes(cube_bytes[:n])
        code, f, out = check(path)
        assert code == 1 and f["status"].split()[0] == "-2", (n, out)
        with pytest.raises(fxa.FxaError, match="truncated"):
            fxa.read_fxa(cube_bytes[:n])


def test_loader_rejects_a_python_written_bad_reference(tmp_path):
    """A record that refers past its data is caught by the C loader (the writer does not check)."""
    need_check_tool()
    w = cube_writer()
    w.records("NODE", [dict(mesh=0, skin=0), dict(parent=1), dict(parent=1)])  # node 1 its own parent
    path = tmp_path / "cycle.fxa"
    path.write_bytes(w.build())
    code, f, out = check(path)
    assert code == 1 and f["status"].split()[0] == "-21", out


def test_c_header_output_compiles_and_opens(tmp_path, cube_bytes):
    need_check_tool()
    header = fxa.to_c_header(cube_bytes, "my-cube", source="cube.glb")
    assert "__attribute__((aligned(16))) const uint8_t fxa_my_cube[FXA_MY_CUBE_SIZE]" in header
    (tmp_path / "my-cube.h").write_text(header)
    (tmp_path / "main.c").write_text(
        '#include <stdio.h>\n#include <stdint.h>\n#include "fixel/fx_asset.h"\n'
        '#include "my-cube.h"\n'
        "int main(void) {\n"
        "    fx_asset a;\n"
        "    fx_asset_status st = fx_asset_open(fxa_my_cube, FXA_MY_CUBE_SIZE, &a);\n"
        "    printf(\"%d %u %u\\n\", (int)st, (unsigned)((uintptr_t)fxa_my_cube % 16),\n"
        "           (unsigned)fx_asset_count(&a, FX_ASSET_NODES));\n"
        "    return st != FX_ASSET_OK;\n}\n")
    exe = tmp_path / "main"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{ROOT}/firmware/core/include",
                    f"-I{tmp_path}", str(tmp_path / "main.c"), str(LIBFIXEL), "-o", str(exe)],
                   check=True, timeout=120)
    out = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout
    assert out.stdout.split() == ["0", "0", "3"]


def test_c_identifiers():
    assert fxa.c_identifier("duck") == "duck"
    assert fxa.c_identifier("9lives") == "_9lives"
    assert fxa.c_identifier("a b.c-d") == "a_b_c_d"
