"""`fixel convert` and `fixel inspect` on every real model.

- Every model of models/ and ../shared/models/ (except malformed/) converts to .fxa and .h;
  `fixel inspect --json` on the .fxa reports the triangle, vertex, joint and animation
  counts that the glTF JSON declares (computed here from the JSON, not by the importer);
  the .fxa passes the board's fx_asset_open through $B/bin/fixel-asset-check (or, if that
  program is not built, fxa.read_fxa — a warning says so); the .h holds the same bytes.
- Quantisation errors, stated and asserted against the importer's float data:
  positions and UVs within scale / 65536 / 2 per axis, int8 normals within 0.5 / 127 per
  component of the unit normal, octahedral normals within 0.012 (Euclidean), weights sum 255.
- Rendering: a converted model projected with a perspective MVP lands within a stated
  sub-pixel bound of the same model's float data (see test_dequantised_model_projects_within_bound).
"""

import io
import json
import os
import struct
import subprocess
import warnings
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from fixel import bake_quantise as bq
from fixel import cli, convert, fxa, gltf

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
CHECK = BUILD / "bin" / "fixel-asset-check"
SHARED = Path("..") / "shared" / "models"


def _models():
    own = sorted(p.relative_to(ROOT) for p in (ROOT / "models").glob("*.gl*"))
    shared = []
    if (ROOT / SHARED).is_dir():
        shared = sorted(SHARED / p.relative_to(ROOT / SHARED) for p in (ROOT / SHARED).rglob("*")
                        if p.suffix in (".gltf", ".glb") and "malformed" not in p.parts)
    return [str(p) for p in own + shared]


MODELS = _models()


@pytest.fixture(autouse=True)
def _at_repo_root(monkeypatch):
    """Model paths are relative to the repository root (../shared/models is beside it)."""
    monkeypatch.chdir(ROOT)


def gltf_json(path):
    """The JSON document of a .gltf or .glb, read here independently of the importer."""
    data = Path(path).read_bytes()
    if data[:4] == b"glTF":
        length, ctype = struct.unpack_from("<II", data, 12)
        assert ctype == 0x4E4F534A
        return json.loads(data[20:20 + length])
    return json.loads(data)


def declared_counts(doc):
    """Triangles, vertices, joints and animations the glTF declares."""
    acc = doc.get("accessors", [])
    tris = verts = 0
    for mesh in doc.get("meshes", []):
        for p in mesh["primitives"]:
            nv = acc[p["attributes"]["POSITION"]]["count"]
            n = acc[p["indices"]]["count"] if "indices" in p else nv
            mode = p.get("mode", 4)
            tris += n // 3 if mode == 4 else (max(0, n - 2) if mode in (5, 6) else 0)
            verts += nv
    joints = sum(len(s["joints"]) for s in doc.get("skins", []))
    return {"triangles": tris, "vertices": verts, "joints": joints,
            "animations": len(doc.get("animations", []))}


def run_cli(*argv):
    out = io.StringIO()
    with redirect_stdout(out):
        rc = cli.main(list(argv))
    return rc, out.getvalue()


def loader_verdict(path):
    """(ok, text): the board loader's verdict, or fxa.read_fxa's if the checker is not built."""
    if CHECK.exists():
        proc = subprocess.run([str(CHECK), str(path)], capture_output=True, text=True, timeout=60)
        return proc.returncode == 0 and proc.stdout.startswith("status 0 ok"), proc.stdout.splitlines()[0]
    warnings.warn(f"{CHECK} not built: checked with fxa.read_fxa only, not the board's loader")
    fxa.read_fxa(Path(path).read_bytes())
    return True, "read_fxa ok"


def header_bytes(text):
    body = text[text.index("= {") + 3:text.rindex("};")]
    return bytes.fromhex(body.replace("0x", "").replace(",", "").replace(" ", "").replace("\n", ""))


def test_there_are_models():
    assert len([m for m in MODELS if m.startswith("models")]) >= 8
    if (ROOT / SHARED).is_dir():
        assert len(MODELS) > 40


@pytest.mark.parametrize("model", MODELS)
def test_model_converts_and_counts_match_the_gltf(model, tmp_path):
    out = tmp_path / "m.fxa"
    rc, _ = run_cli("convert", model, "-o", str(out))
    assert rc == 0
    ok, verdict = loader_verdict(out)
    assert ok, verdict
    rc, text = run_cli("inspect", str(out), "--json")
    assert rc == 0
    got = json.loads(text)
    want = declared_counts(gltf_json(model))
    for key in ("triangles", "vertices", "joints", "animations"):
        assert got[key] == want[key], key
    for key in ("nodes", "meshes", "textures"):
        assert isinstance(got[key], int)
    assert got["meshes"] == len(gltf_json(model).get("meshes", []))
    # The inspector says the same of the glTF itself.
    rc, text = run_cli("inspect", model, "--json")
    assert rc == 0
    src = json.loads(text)
    for key in ("triangles", "vertices", "joints", "animations", "meshes"):
        assert src[key] == want[key] if key in want else src[key] == got[key], key

    h = tmp_path / "m.h"
    rc, _ = run_cli("convert", model, "-o", str(h))
    assert rc == 0
    assert header_bytes(h.read_text()) == out.read_bytes()


def _decoded_prims(data):
    f = fxa.read_fxa(data)
    vtx = f.blob("VTXD")
    out = []
    for mesh in f.records("MESH"):
        for k in range(mesh["first_prim"], mesh["first_prim"] + mesh["prim_count"]):
            p = f.records("PRIM")[k]
            n = p["vertex_count"]
            d = {"mesh": mesh, "prim": p}
            q = np.frombuffer(vtx, "<i2", n * 3, p["positions"]).reshape(n, 3)
            d["pos"] = bq.dequantise(q, mesh["pos_offset"], mesh["pos_scale"])
            if p["uv0"] != fxa.NONE32:
                q = np.frombuffer(vtx, "<i2", n * 2, p["uv0"]).reshape(n, 2)
                d["uv"] = bq.dequantise(q, mesh["uv_offset"], mesh["uv_scale"])
            if p["attributes"] & fxa.ATTR_NORMAL:
                d["n8"] = np.frombuffer(vtx, np.int8, n * 4, p["normals"]).reshape(n, 4)
            if p["attributes"] & fxa.ATTR_NORMAL_OCT:
                d["oct"] = np.frombuffer(vtx, np.int8, n * 2, p["normals"]).reshape(n, 2)
            if p["weights0"] != fxa.NONE32:
                d["w"] = np.frombuffer(vtx, np.uint8, n * 4, p["weights0"]).reshape(n, 4)
            out.append(d)
    return out


def test_octahedral_normal_error_is_the_documented_one():
    """docs/fixel-cli.md: octahedral normals within 0.012 (Euclidean), "measured max 0.0111
    over 10^6 directions". The same measurement, held to just around that figure."""
    rng = np.random.default_rng(1)
    n = rng.normal(size=(10**6, 3))
    err = np.linalg.norm(bq.oct_decode(bq.normals_oct(n)) - bq.unit(n), axis=1)
    assert err.max() <= bq.OCT_ERROR_BOUND
    assert 0.0108 <= err.max() <= 0.0113, err.max()  # measured 0.01108


QUANT_MODELS = [m for m in MODELS if m.startswith("models")] + [
    m for m in MODELS if any(k in m for k in ("Fox/glTF-Binary", "Duck/glTF-Binary", "RiggedFigure/glTF-Binary"))]


@pytest.mark.parametrize("normals", ["int8", "oct"])
@pytest.mark.parametrize("model", QUANT_MODELS)
def test_quantisation_error_within_the_stated_bounds(model, normals):
    m = gltf.load(model)
    data = convert.bake(m, convert.Options(normals=normals))
    prims = _decoded_prims(data)
    src = m.primitives
    assert len(prims) == len(src)
    for d, p in zip(prims, src):
        half_step = np.asarray(d["mesh"]["pos_scale"]) / 65536 / 2
        assert np.all(np.abs(d["pos"] - p.positions) <= half_step + 1e-12)
        if p.uv0 is not None:
            half_uv = np.asarray(d["mesh"]["uv_scale"]) / 65536 / 2
            assert np.all(np.abs(d["uv"] - p.uv0) <= half_uv + 1e-12)
        if p.normals is not None:
            u = bq.unit(p.normals)
            if normals == "int8":
                assert np.all(np.abs(d["n8"][:, :3] / 127 - u) <= bq.INT8_NORMAL_ERROR_BOUND + 1e-12)
                assert np.all(d["n8"][:, 3] == 0)
            else:
                assert np.all(np.linalg.norm(bq.oct_decode(d["oct"]) - u, axis=1) <= bq.OCT_ERROR_BOUND)
        if p.weights is not None:
            assert np.all(d["w"].astype(int).sum(axis=1) == 255)
            # Each stored weight is within 1/255 of the renormalised float weight (top 4).
            w = np.sort(np.asarray(p.weights, dtype=np.float64), axis=1)[:, ::-1][:, :4]
            s = w.sum(axis=1, keepdims=True)
            has = s[:, 0] > 0
            ref = w[has] / s[has]
            got = np.sort(d["w"][has].astype(float) / 255, axis=1)[:, ::-1]
            assert np.all(np.abs(got - ref) <= 1 / 255 + 1e-9)


def test_weights_renormalise_to_255_with_at_most_four():
    j = np.array([[0, 1, 2, 3, 4, 5], [1, 2, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]])
    w = np.array([[0.3, 0.25, 0.2, 0.1, 0.1, 0.05], [1 / 3, 1 / 3, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]])
    jq, wq = bq.weights_u8(j, w, "test")
    assert wq.astype(int).sum(axis=1).tolist() == [255, 255, 255]
    assert jq[0].tolist() == [0, 1, 2, 3]           # the 4 largest are kept
    assert sorted(wq[1].tolist()) == [0, 0, 127, 128]
    assert wq[2].tolist() == [255, 0, 0, 0] and jq[2].tolist() == [0, 0, 0, 0]


def _project(mvp, p, size):
    h = np.c_[p, np.ones(len(p))] @ mvp.T
    return (h[:, :2] / h[:, 3:4] * 0.5 + 0.5) * size, h[:, 3]


@pytest.mark.parametrize("model", [m for m in MODELS if m.startswith("models")])
def test_dequantised_model_projects_within_bound(model):
    """The converted model drawn with the same MVP as the importer's float data: every
    vertex's screen position differs by less than the bound derived from the quantisation
    error e (per axis scale/65536/2): per vertex |d screen| <= f |e| (1 / z + |x| / z^2) per
    axis (camera-space x, depth z), so for the model <= f (|e| / z_near + r |e| / z_near^2), f
    the focal length in pixels, r the model's radius. Asserted: below
    1/16 pixel (fixel's sub-pixel precision) on a 240 x 240 viewport with the model filling it."""
    m = gltf.load(model)
    prims = _decoded_prims(convert.bake(m, convert.Options()))
    allpos = np.concatenate([p.positions for p in m.primitives]).astype(np.float64)
    centre = (allpos.min(axis=0) + allpos.max(axis=0)) / 2
    radius = float(np.linalg.norm(allpos - centre, axis=1).max())
    dist, size, fov = 2.5 * radius, 240.0, np.radians(60)
    f = 1 / np.tan(fov / 2)
    near, far = dist - radius, dist + radius
    proj = np.array([[f, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)], [0, 0, -1, 0]])
    c, s = np.cos(0.6), np.sin(0.6)
    view = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    view[:3, 3] = -(view[:3, :3] @ centre) - np.array([0, 0, dist])
    mvp = proj @ view
    worst = bound_worst = 0.0
    for d, p in zip(prims, m.primitives):
        pf = p.positions.astype(np.float64)
        a, _ = _project(mvp, pf, size)
        b, _ = _project(mvp, d["pos"], size)
        e = float(np.linalg.norm(np.asarray(d["mesh"]["pos_scale"]) / 65536 / 2))
        fpx = f * size / 2
        # Per vertex: screen x = fpx * xc / zc, so |d x| <= fpx * |e| * (1 / zc + |xc| / zc^2).
        cam = (np.c_[pf, np.ones(len(pf))] @ view.T)[:, :3]
        zc = -cam[:, 2]
        per_vertex = fpx * e * (1 / zc[:, None] + np.abs(cam[:, :2]) / zc[:, None] ** 2)
        assert np.all(np.abs(a - b) <= per_vertex * (1 + 1e-9))
        bound = fpx * (e / near + radius * e / near ** 2)   # the whole model's bound
        diff = float(np.abs(a - b).max())
        assert diff <= bound
        worst, bound_worst = max(worst, diff), max(bound_worst, bound)
    assert bound_worst < 1 / 16, bound_worst
    print(f"{model}: max screen difference {worst:.2e} px, bound {bound_worst:.2e} px")


def test_texture_options_bake_what_was_asked(tmp_path):
    m = gltf.load("models/cube.gltf")
    for name, code in (("rgb565", 1), ("argb1555", 2), ("argb4444", 3), ("l8", 4), ("i8", 5), ("i4", 6)):
        data = convert.bake(m, convert.Options(texture_format=name, max_texture=16))
        f = fxa.read_fxa(data)
        t = f.records("TEXR")[0]
        assert t["format"] == code
        assert max(t["log2_width"], t["log2_height"]) <= 4
        assert t["level_count"] == 1 + max(t["log2_width"], t["log2_height"])
        if code in (5, 6):
            assert f.count("PALT") == 1 and t["palette"] == 0
            assert f.records("PALT")[0]["count"] <= (16 if code == 6 else 256)
            assert f.count("CMAP") == 1
        else:
            assert t["palette"] == fxa.NONE16
    f = fxa.read_fxa(convert.bake(m, convert.Options(mips=False)))
    assert f.records("TEXR")[0]["level_count"] == 1
    f = fxa.read_fxa(convert.bake(m, convert.Options(texture_format="i8", blend_table=True)))
    assert f.count("BLND") == 1 and len(f.blob("IMGD")) > 65536


def test_animations_kept_with_every_interpolation_or_resampled():
    path = "../shared/models/khronos/InterpolationTest/glTF/InterpolationTest.gltf"
    if not os.path.exists(path):
        pytest.skip("shared models absent")
    m = gltf.load(path)
    f = fxa.read_fxa(convert.bake(m, convert.Options()))
    samp = f.records("SAMP")
    assert sorted({s["interpolation"] for s in samp}) == [0, 1, 2]
    assert len(samp) == sum(len(a.samplers) for a in m.animations)
    f = fxa.read_fxa(convert.bake(m, convert.Options(resample=10)))
    assert {s["interpolation"] for s in f.records("SAMP")} == {fxa.INTERP_LINEAR}
    durs = [a["duration"] for a in f.records("ANIM")]
    assert durs == [int(round(a.duration * 65536)) for a in m.animations]


def test_flatten_bakes_world_transforms():
    m = gltf.load("models/teapot.gltf")
    f = fxa.read_fxa(convert.bake(m, convert.Options(flatten=True)))
    assert f.count("NODE") == 0
    prims = _decoded_prims(convert.bake(m, convert.Options(flatten=True)))
    inst = m.mesh_instances()[0]
    p = m.meshes[inst.mesh].primitives[0].positions.astype(np.float64)
    world = (np.c_[p, np.ones(len(p))] @ inst.world_matrix.T)[:, :3]
    step = np.asarray(prims[0]["mesh"]["pos_scale"]) / 65536 / 2
    assert np.all(np.abs(prims[0]["pos"] - world) <= step + 1e-9)


def test_palette_from_a_file(tmp_path):
    m = gltf.load("models/cube.gltf")
    raw = tmp_path / "p.pal"
    entries = bytes([0, 0, 0, 255, 255, 255, 255, 0, 0, 0, 0, 255])
    raw.write_bytes(entries)
    f = fxa.read_fxa(convert.bake(m, convert.Options(texture_format="i8", palette=str(raw), palette_given=True)))
    p = f.records("PALT")[0]
    assert p["count"] == 4
    assert f.blob("IMGD")[p["entries"]:p["entries"] + 12] == entries
    # Every texel is one of the 4 entries.
    t = f.records("TEXR")[0]
    w, h = 1 << t["log2_width"], 1 << t["log2_height"]
    texels = f.blob("IMGD")[t["levels"][0]:t["levels"][0] + w * h]
    assert set(texels) <= {0, 1, 2, 3}
    from PIL import Image
    img = tmp_path / "p.png"
    Image.fromarray(np.array([[[10, 20, 30], [40, 50, 60]]], dtype=np.uint8)).save(img)
    f = fxa.read_fxa(convert.bake(m, convert.Options(texture_format="i4", palette=str(img), palette_given=True)))
    p = f.records("PALT")[0]
    assert p["count"] == 2
    assert f.blob("IMGD")[p["entries"]:p["entries"] + 6] == bytes([10, 20, 30, 40, 50, 60])


def test_converted_header_compiles_and_opens_on_the_host(tmp_path):
    """`fixel convert -o arm.h` from the command line, compiled into a C program with
    libfixel: fx_asset_open accepts the array and counts the model's joints."""
    libfixel = BUILD / "host" / "libfixel.a"
    if not libfixel.exists():
        pytest.fail(f"{libfixel} missing: build it with `make B={BUILD.name} {libfixel.relative_to(ROOT)}`")
    h = tmp_path / "arm-model.h"
    assert run_cli("convert", "models/arm.glb", "-o", str(h))[0] == 0
    (tmp_path / "main.c").write_text(
        '#include <stdio.h>\n#include <stdint.h>\n#include "fixel/fx_asset.h"\n#include "arm-model.h"\n'
        "int main(void) {\n    fx_asset a;\n"
        "    fx_asset_status st = fx_asset_open(fxa_arm_model, FXA_ARM_MODEL_SIZE, &a);\n"
        "    printf(\"%d %u\\n\", (int)st, (unsigned)fx_asset_count(&a, FX_ASSET_SKINS));\n"
        "    return st != FX_ASSET_OK;\n}\n")
    exe = tmp_path / "main"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{ROOT}/firmware/core/include",
                    f"-I{tmp_path}", str(tmp_path / "main.c"), str(libfixel), "-o", str(exe)],
                   check=True, timeout=120)
    out = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout
    assert out.stdout.split() == ["0", str(len(gltf.load("models/arm.glb").skins))]
