"""`fixel inspect`: the readable summary and --json carry the same figures; the RAM figure is
docs/asset-format.md section 4; sections and texture bytes are what the file holds."""

import contextlib
import io
import json
import os
from pathlib import Path

import pytest

from fixel import cli, convert, fxa, gltf, inspect

ROOT = Path(__file__).resolve().parents[2]


def run(*args):
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            rc = cli.main([str(a) for a in args])
    finally:
        os.chdir(cwd)
    return rc, out.getvalue()


@pytest.fixture(scope="module")
def arm_fxa(tmp_path_factory):
    out = tmp_path_factory.mktemp("inspect") / "arm.fxa"
    rc, _ = run("convert", "models/arm.glb", "-o", out)
    assert rc == 0
    return out


def test_json_has_the_integer_keys(arm_fxa):
    rc, text = run("inspect", arm_fxa, "--json")
    assert rc == 0
    s = json.loads(text)
    for key in ("nodes", "meshes", "triangles", "vertices", "textures", "joints", "animations"):
        assert type(s[key]) is int, key
    m = gltf.load(ROOT / "models" / "arm.glb")
    assert s["nodes"] == len(m.scene_nodes())
    assert s["joints"] == m.joint_count >= 2
    assert s["animations"] == len(m.animations) >= 1


def test_text_shows_the_same_figures(arm_fxa):
    _, text = run("inspect", arm_fxa)
    s = json.loads(run("inspect", arm_fxa, "--json")[1])
    assert f"triangles {s['triangles']}" in text
    assert f"vertices {s['vertices']}" in text
    assert f"({s['joints']} joints)" in text
    assert f"animations {s['animations']}" in text
    assert f"nodes {s['nodes']}" in text
    assert f"RAM on the board: {s['ram']['total']} bytes" in text
    for t, v in s["sections"].items():
        assert f"{t} {v['bytes']:>8} bytes" in text


def test_sections_and_ram_follow_the_spec(arm_fxa):
    data = arm_fxa.read_bytes()
    s = inspect.summary_fxa(data)
    f = fxa.read_fxa(data)
    assert s["sections"] == {t: {"bytes": len(f.sections[t].data), "count": f.sections[t].count}
                             for t in f.order}
    prims = f.records("PRIM")
    nodes = f.count("NODE")
    joints = max(sk["joint_count"] for sk in f.records("SKIN"))
    slots = min(max(p["vertex_count"] for p in prims), 256)
    want = fxa.BOARD_SIZEOF_ASSET + 64 * nodes + 40 * nodes + 64 * joints + 48 * slots
    assert s["ram"]["total"] == want == fxa.ram_bytes(f)


def test_texture_sizes_and_formats(tmp_path):
    m = gltf.load(ROOT / "models" / "cube.gltf")
    data = convert.bake(m, convert.Options(texture_format="i4", max_texture=16))
    s = inspect.summary_fxa(data)
    t = s["texture_list"][0]
    assert t["format"] == "I4" and t["width"] == 16 and t["height"] == 16 and t["levels"] == 5
    # I4: half a byte per texel, rows rounded up: 8*16 + 4*8 + 2*4 + 1*2 + 1*1
    assert t["bytes"] == 128 + 32 + 8 + 2 + 1


def test_gltf_inspection_matches_the_importer():
    rc, text = run("inspect", "models/teapot.gltf", "--json")
    assert rc == 0
    s = json.loads(text)
    m = gltf.load(ROOT / "models" / "teapot.gltf")
    assert (s["triangles"], s["vertices"], s["meshes"], s["nodes"]) == \
        (m.triangle_count, m.vertex_count, len(m.meshes), len(m.nodes))
