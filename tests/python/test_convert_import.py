"""Issue 9: nothing lost silently, strict where the glTF schema is, and the convert summary.

* every model of ../shared/models: each material slot's texture, UV set and transform, and
  every image, is in the asset as the glTF holds it, or a warning names it by JSON Pointer;
  the board's loader (fixel-asset-check) accepts the asset; an image shared by several slots
  is stored once;
* malformed inputs (written here as small files in tmp dirs): one `error:` line naming the
  JSON Pointer, non-zero exit; files that are not glTF at all; URIs; image limits;
* .fxa 1.0 files still load (Python reader and C loader), a writer writes 1.0 when it can;
* converting twice gives the same bytes; the summary and the flash budget.
"""

import base64
import contextlib
import io
import json
import os
import struct
import subprocess
import zlib
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fixel import bake_report, bake_textures as btex, cli, convert, fxa, gltf

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT / ".." / "shared" / "models"
KHRONOS = SHARED / "khronos"
CHECK = ROOT / os.environ.get("B", "build") / "bin" / "fixel-asset-check"
needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/models is not there")


def shared_models():
    if not SHARED.is_dir():
        return []
    return sorted(str(p.relative_to(SHARED)) for p in SHARED.rglob("*")
                  if p.suffix in (".gltf", ".glb") and "malformed" not in p.parts)


def run(*args):
    """cli.main in-process; (returncode, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = cli.main([str(a) for a in args])
        except SystemExit as exc:
            rc = exc.code if isinstance(exc.code, int) else 1
    return SimpleNamespace(returncode=rc, stdout=out.getvalue(), stderr=err.getvalue())


def error_line(proc):
    """The one error line of a failed run (never the generic handler's)."""
    assert proc.returncode == 1, proc
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1, proc.stderr
    assert "--debug" not in lines[0] and "Traceback" not in proc.stderr, lines[0]
    return lines[0]


def board_accepts(path):
    if not CHECK.exists():
        pytest.skip(f"{CHECK} not built")
    out = subprocess.run([str(CHECK), str(path)], capture_output=True, text=True)
    assert out.returncode == 0 and "status 0 ok" in out.stdout, out.stdout + out.stderr


# ------------------------------------------------------------------ every shared model

def gltf_json(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        n = struct.unpack_from("<I", data, 12)[0]
        return json.loads(data[20:20 + n])
    return json.loads(data)


def decode_level0(f, t):
    """Level 0 of a TEXR as (h, w, 4) ints (RGB565, ARGB4444: channels scaled to 0..255; L8: grey)."""
    w, h = 1 << t["log2_width"], 1 << t["log2_height"]
    blob = f.blob("IMGD")
    if t["format"] == fxa.TEX_L8:
        v = np.frombuffer(blob, np.uint8, w * h, t["levels"][0]).astype(int).reshape(h, w)
        return np.stack([v, v, v, np.full_like(v, 255)], axis=-1)
    v = np.frombuffer(blob, "<u2", w * h, t["levels"][0]).astype(int).reshape(h, w)
    if t["format"] == fxa.TEX_RGB565:
        c = [(v >> 11) * 255 / 31, ((v >> 5) & 63) * 255 / 63, (v & 31) * 255 / 31, np.full(v.shape, 255)]
    else:
        assert t["format"] == fxa.TEX_ARGB4444, t["format"]
        c = [((v >> s) & 15) * 17 for s in (8, 4, 0, 12)]
    return np.rint(np.stack(c, axis=-1)).astype(int)


@needs_shared
@pytest.mark.parametrize("model", shared_models())
def test_every_slot_uv_set_and_image_is_stored_or_named(model, tmp_path):
    path = SHARED / model
    doc = gltf_json(path)
    m = gltf.load(path)
    res = convert.bake_result(m, convert.Options(max_texture=32))
    out = tmp_path / "a.fxa"
    out.write_bytes(res.data)
    board_accepts(out)
    f = fxa.read_fxa(res.data)
    warned = "\n".join(res.warnings)
    texr, matl = f.records("TEXR"), f.records("MATL")
    stored_images = {}
    for mi, mj in enumerate(doc.get("materials", [])):
        rec = matl[mi]
        for k, (prefix, _, where, role) in enumerate(convert.SLOTS):
            info = convert._json_at(mj, where)
            tex = rec[prefix + "_texture"]
            if info is None or "source" not in doc["textures"][info["index"]]:
                assert tex == fxa.NONE16, (mi, prefix)
                continue
            src = doc["textures"][info["index"]]["source"]
            assert tex != fxa.NONE16, f"{model}: /materials/{mi}{where} dropped"
            assert stored_images.setdefault(src, tex) == tex, "one image, one TEXR"
            im = m.images[src]
            t = texr[tex]
            assert (1 << t["log2_width"], 1 << t["log2_height"]) == \
                (btex.pot(im.width, 32), btex.pot(im.height, 32))
            assert f.string(t["name"]) == m.image_label(src)
            if role == "red" and all(r == "red" for _, _, w2, r in convert.SLOTS
                                     if convert._json_at(mj, w2) is not None and
                                     doc["textures"][convert._json_at(mj, w2)["index"]].get("source") == src):
                assert t["format"] == fxa.TEX_L8
            xf = (info.get("extensions") or {}).get("KHR_texture_transform")
            texcoord = (xf or {}).get("texCoord", info.get("texCoord", 0))
            if texcoord <= 1:
                assert (rec["uv1_slots"] >> k) & 1 == texcoord, (mi, prefix)
            else:
                assert f"/materials/{mi}{where}/texCoord" in warned
            assert (rec["transform_slots"] >> k) & 1 == (xf is not None)
            if xf:
                want = list(xf.get("offset", [0, 0])) + [xf.get("rotation", 0)] + list(xf.get("scale", [1, 1]))
                got = np.asarray(rec["transforms"][5 * k:5 * k + 5]) / 65536
                assert np.allclose(got, want, atol=1 / 65536), (got, want)
    # Every image is a TEXR (once) or named as left out; nothing else is in TEXR; its texels
    # are the image's, resized, within the format's rounding.
    assert len(texr) == len(stored_images)
    for src, tex in stored_images.items():
        t = texr[tex]
        rgba = m.images[src].rgba.copy()
        if t["format"] == fxa.TEX_L8:
            rgba[..., 1] = rgba[..., 2] = rgba[..., 0]
            rgba[..., 3] = 255
        want = btex.resize_pot(rgba, 32).astype(int)
        got = decode_level0(f, t)
        channels = 1 if t["format"] == fxa.TEX_L8 else (4 if t["format"] == fxa.TEX_ARGB4444 else 3)
        assert np.abs(got[..., :channels] - want[..., :channels]).max() <= (9 if channels == 4 else 5), \
            f"{model}: image {src}"
    for i in range(len(doc.get("images", []))):
        assert i in stored_images or f"/images/{i}:" in warned, f"{model}: image {i}"
    # UV sets: TEXCOORD_0 / _1 stored, others named.
    prims = f.records("PRIM")
    k = 0
    for mi, mesh in enumerate(doc.get("meshes", [])):
        for pi, p in enumerate(mesh["primitives"]):
            attrs = p["attributes"]
            assert (prims[k]["uv0"] != fxa.NONE32) == ("TEXCOORD_0" in attrs)
            assert (prims[k]["uv1"] != fxa.NONE32) == ("TEXCOORD_1" in attrs)
            assert (prims[k]["colors0"] != fxa.NONE32) == ("COLOR_0" in attrs)
            mesh_rec = f.records("MESH")[mi]
            for uv_set, field in ((0, "uv0"), (1, "uv1")):
                if prims[k][field] == fxa.NONE32:
                    continue
                n = prims[k]["vertex_count"]
                q = np.frombuffer(f.blob("VTXD"), "<i2", 2 * n, prims[k][field]).reshape(n, 2)
                scale = np.asarray(mesh_rec["uv_scale"])
                uv = (np.asarray(mesh_rec["uv_offset"]) + q * scale) / 65536
                want = m.meshes[mi].primitives[pi].texcoords[uv_set]
                assert np.abs(uv - want).max() <= scale.max() / 65536 / 2 + 1e-6, (model, mi, pi, field)
            for name in attrs:
                if name not in bake_report.STORED_ATTRIBUTES:
                    assert f"/meshes/{mi}/primitives/{pi}/attributes/{name}:" in warned
            k += 1
    # Extensions fixel does not store are each named.
    for name in doc.get("extensionsUsed", []):
        if name not in bake_report.STORED_EXTENSIONS:
            assert f"/extensions/{name}: not stored" in warned, name


@needs_shared
@pytest.mark.parametrize("model,slots", [
    ("khronos/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb",
     ("occlusion", "metallic_roughness")),
    ("khronos/TextureLinearInterpolationTest/glTF/TextureLinearInterpolationTest.gltf", ("base", "emissive")),
])
def test_an_image_in_two_slots_is_stored_once(model, slots):
    m = gltf.load(SHARED / model)
    res = convert.bake_result(m, convert.Options())
    f = fxa.read_fxa(res.data)
    shared = [r for r in f.records("MATL") if r[slots[0] + "_texture"] != fxa.NONE16 and
              r[slots[0] + "_texture"] == r[slots[1] + "_texture"]]
    assert shared, "both slots point at one TEXR"
    used = {src for mt in m.materials for _, attr, _, _ in convert.SLOTS
            for src in [m.textures[getattr(mt, attr).index].source] if getattr(mt, attr).index >= 0}
    assert f.count("TEXR") == len(used)
    levels = [lv for t in f.records("TEXR") for lv in t["levels"][:t["level_count"]]]
    assert len(levels) == len(set(levels)), "no level stored twice"
    # The image data is each stored image's levels once (plus alignment), not once per slot.
    assert len(f.blob("IMGD")) <= sum(t["bytes"] for t in res.textures) + 4 * len(levels)


@needs_shared
@pytest.mark.parametrize("model", ["khronos/Cube/glTF/Cube.gltf",
                                   "khronos/DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
                                   "khronos/TextureTransformTest/glTF/TextureTransformTest.gltf"])
def test_converting_twice_gives_the_same_bytes(model, tmp_path):
    for name in ("a.fxa", "b.fxa"):
        assert run("convert", SHARED / model, "-o", tmp_path / name, "--max-texture", "64").returncode == 0
    assert (tmp_path / "a.fxa").read_bytes() == (tmp_path / "b.fxa").read_bytes()


@needs_shared
def test_occlusion_alone_is_l8_of_the_red_channel():
    m = gltf.load(KHRONOS / "DamagedHelmet" / "glTF-Binary" / "DamagedHelmet.glb")
    f = fxa.read_fxa(convert.bake(m, convert.Options(max_texture=16, mips=False)))
    mat = f.records("MATL")[0]
    t = f.records("TEXR")[mat["occlusion_texture"]]
    assert t["format"] == fxa.TEX_L8
    src = m.textures[m.materials[0].occlusion_texture.index].source
    rgba = m.images[src].rgba.copy()
    rgba[..., 1] = rgba[..., 2] = rgba[..., 0]
    rgba[..., 3] = 255
    red = btex.resize_pot(rgba, 16)[..., 0]
    got = np.frombuffer(f.blob("IMGD"), np.uint8, 16 * 16, t["levels"][0]).reshape(16, 16)
    assert np.abs(got.astype(int) - red.astype(int)).max() <= 1
    # The metallic-roughness texture keeps its colour channels.
    assert f.records("TEXR")[mat["metallic_roughness_texture"]]["format"] == fxa.TEX_RGB565


# ------------------------------------------------------------------ generated models

def data_uri(blob, mime="application/octet-stream"):
    return f"data:{mime};base64," + base64.b64encode(blob).decode()


def png_bytes(w, h, rgba=(255, 0, 0, 255)):
    from PIL import Image
    buf = io.BytesIO()
    Image.new("RGBA", (w, h), rgba).save(buf, "PNG")
    return buf.getvalue()


def quad(uv1=False, normals=None, extra_attrs=None):
    """A textured quad: POSITION, TEXCOORD_0 (and _1), indices; one material, one image."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32)
    uv0 = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], np.float32)
    uvb = np.array([[0.5, 0.5], [1, 0.5], [0.5, 1], [0.25, 0.75]], np.float32)
    idx = np.array([0, 1, 2, 2, 1, 3], np.uint16)
    parts = [pos.tobytes(), uv0.tobytes(), uvb.tobytes(), idx.tobytes() + b"\0\0"]
    if normals is not None:
        parts.append(np.asarray(normals, np.float32).tobytes())
    views, off = [], 0
    for p in parts:
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(p)})
        off += len(p)
    views[3]["byteLength"] = 12
    blob = b"".join(parts)
    acc = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]},
           {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
           {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
           {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}]
    attrs = {"POSITION": 0, "TEXCOORD_0": 1}
    if uv1:
        attrs["TEXCOORD_1"] = 2
    if normals is not None:
        acc.append({"bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC3"})
        attrs["NORMAL"] = 4
    attrs.update(extra_attrs or {})
    return {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
        "bufferViews": views, "accessors": acc,
        "images": [{"uri": data_uri(png_bytes(4, 4), "image/png"), "name": "red"}],
        "textures": [{"source": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "meshes": [{"primitives": [{"attributes": attrs, "indices": 3, "material": 0}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0,
    }


def write(tmp_path, doc, name="m.gltf"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def test_texcoord_1_and_texture_transform_are_stored(tmp_path):
    doc = quad(uv1=True)
    doc["materials"][0]["emissiveTexture"] = {
        "index": 0, "texCoord": 1,
        "extensions": {"KHR_texture_transform": {"offset": [0.25, -0.5], "rotation": 1.5, "scale": [2, 0.5]}}}
    doc["extensionsUsed"] = ["KHR_texture_transform"]
    src = write(tmp_path, doc)
    proc = run("convert", src, "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0, proc.stderr
    assert "warning" not in proc.stderr
    board_accepts(tmp_path / "a.fxa")
    f = fxa.read_fxa((tmp_path / "a.fxa").read_bytes())
    assert f.version == (1, 1)
    assert f.sections["PRIM"].item_size == fxa.RECORD_SIZES_1_1["PRIM"]
    mesh, prim, mat = f.records("MESH")[0], f.records("PRIM")[0], f.records("MATL")[0]
    q = np.frombuffer(f.blob("VTXD"), "<i2", 8, prim["uv1"]).reshape(4, 2)
    uv1 = (np.asarray(mesh["uv_offset"]) + q * np.asarray(mesh["uv_scale"])) / 65536
    assert np.allclose(uv1, [[0.5, 0.5], [1, 0.5], [0.5, 1], [0.25, 0.75]], atol=1e-4)
    assert mat["uv1_slots"] == 0b10 and mat["transform_slots"] == 0b10
    assert mat["base_texture"] == mat["emissive_texture"] == 0 and f.count("TEXR") == 1
    assert np.allclose(np.asarray(mat["transforms"][5:10]) / 65536, [0.25, -0.5, 1.5, 2, 0.5], atol=1e-4)
    assert mat["transforms"][:5] == fxa.UV_TRANSFORM_IDENTITY


def test_a_texture_free_model_is_written_as_1_0_and_1_0_files_load(tmp_path):
    doc = quad()
    for k in ("images", "textures", "materials"):
        del doc[k]
    del doc["meshes"][0]["primitives"][0]["material"]
    proc = run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0, proc.stderr
    data = (tmp_path / "a.fxa").read_bytes()
    assert struct.unpack_from("<HH", data, 4) == (1, 0)
    f = fxa.read_fxa(data)
    assert f.sections["PRIM"].item_size == 48
    assert f.records("PRIM")[0]["uv1"] == fxa.NONE32      # the 1.1 field's default
    board_accepts(tmp_path / "a.fxa")
    # A 1.0 material with a texture (what 1.0 writers wrote): both readers take it.
    w = fxa.FxaWriter((1, 0))
    w.records("TEXR", [dict(format=fxa.TEX_L8, level_count=1, levels=(w.blob("IMGD", b"\x80\0\0\0"),) +
                            (fxa.NONE32,) * 10)])
    w.records("MATL", [dict(base_texture=0, base_texcoord=0)])
    assert w._sections["MATL"].item_size == 48
    (tmp_path / "v10.fxa").write_bytes(w.build())
    board_accepts(tmp_path / "v10.fxa")
    mat = fxa.read_fxa((tmp_path / "v10.fxa").read_bytes()).records("MATL")[0]
    assert mat["base_texture"] == 0 and mat["occlusion_texture"] == fxa.NONE16
    assert mat["transforms"] == fxa.UV_TRANSFORM_IDENTITY * 5 and mat["normal_scale"] == 65536


def big_model(n, mode, indices=None):
    pos = np.zeros((n, 3), np.float32)
    pos[:, 0] = np.arange(n) / n
    pos[:, 1] = (np.arange(n) % 7) / 7
    blob = pos.tobytes() + (indices.astype("<u4").tobytes() if indices is not None else b"")
    doc = {"asset": {"version": "2.0"},
           "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
           "bufferViews": [{"buffer": 0, "byteLength": pos.nbytes}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3"}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": mode}]}],
           "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]}
    if indices is not None:
        doc["bufferViews"].append({"buffer": 0, "byteOffset": pos.nbytes, "byteLength": indices.size * 4})
        doc["accessors"].append({"bufferView": 1, "componentType": 5125, "count": int(indices.size),
                                 "type": "SCALAR"})
        doc["meshes"][0]["primitives"][0]["indices"] = 1
    return doc, pos


def decoded_elements(f, per):
    """Every primitive's elements (per vertices each) as decoded positions, in order."""
    mesh, vtx, out = f.records("MESH")[0], f.blob("VTXD"), []
    for p in f.records("PRIM"):
        assert p["vertex_count"] <= 65536 and p["index_size"] == 2
        q = np.frombuffer(vtx, "<i2", 3 * p["vertex_count"], p["positions"]).reshape(-1, 3)
        pos = (np.asarray(mesh["pos_offset"]) + q * np.asarray(mesh["pos_scale"])) / 65536
        idx = np.frombuffer(vtx, "<u2", p["index_count"], p["indices"])
        out.append(pos[idx].reshape(-1, per, 3))
    return np.concatenate(out)


@pytest.mark.parametrize("mode,per", [(0, 1), (4, 3), (1, 2)])
def test_more_than_65536_vertices_are_split(mode, per, tmp_path):
    n = 65536 + 1000
    rng = np.random.default_rng(9)
    indices = None if mode == 0 else rng.permutation(n - n % per).astype(np.uint32)
    doc, pos = big_model(n, mode, indices)
    src = write(tmp_path, doc)
    proc = run("convert", src, "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0, proc.stderr
    board_accepts(tmp_path / "a.fxa")
    f = fxa.read_fxa((tmp_path / "a.fxa").read_bytes())
    assert f.count("PRIM") == 2 and f.records("MESH")[0]["prim_count"] == 2
    want = pos[np.arange(n) if indices is None else indices].reshape(-1, per, 3)
    step = np.asarray(f.records("MESH")[0]["pos_scale"]) / 65536
    assert np.abs(decoded_elements(f, per) - want).max() <= step.max() / 2 + 1e-9


# ------------------------------------------------------------------ warnings and --strict

def test_unstored_extension_is_a_warning_and_strict_makes_it_an_error(tmp_path):
    doc = quad()
    doc["materials"][0]["extensions"] = {"KHR_materials_clearcoat": {"clearcoatFactor": 1}}
    src = write(tmp_path, doc)
    proc = run("convert", src, "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0
    assert f"warning: {src}: /materials/0/extensions/KHR_materials_clearcoat: not stored" in proc.stderr
    strict = run("convert", src, "-o", tmp_path / "b.fxa", "--strict")
    assert "--strict" in error_line(strict) and not (tmp_path / "b.fxa").exists()


def test_unused_image_tangents_and_texcoord_2_are_named(tmp_path):
    doc = quad()
    doc["images"].append({"uri": data_uri(png_bytes(2, 2), "image/png")})
    doc["accessors"].append({"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"})
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_2"] = 4
    doc["materials"][0]["normalTexture"] = {"index": 0, "texCoord": 2}
    proc = run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0, proc.stderr
    for p in ("/images/1: not used", "/meshes/0/primitives/0/attributes/TEXCOORD_2: not stored",
              "/materials/0/normalTexture/texCoord: TEXCOORD_2 is not stored"):
        assert p in proc.stderr, p


@pytest.mark.parametrize("normals,what", [([[0, 0, 0]] + [[0, 0, 1]] * 3, "length 0"),
                                          ([[0, 0, 0.1]] + [[0, 0, 1]] * 3, "0.1")])
def test_bad_normals_are_a_warning(normals, what, tmp_path):
    proc = run("convert", write(tmp_path, quad(normals=normals)), "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0
    lines = [ln for ln in proc.stderr.splitlines() if "attributes/NORMAL" in ln]
    assert len(lines) == 1 and lines[0].startswith("warning:") and "1 of 4 normals" in lines[0]
    assert what in lines[0]
    good = run("convert", write(tmp_path, quad(normals=[[0, 0, 1]] * 4), "g.gltf"), "-o", tmp_path / "g.fxa")
    assert "NORMAL" not in good.stderr


def test_a_scene_without_nodes_is_a_warning(tmp_path):
    doc = quad()
    doc["scenes"] = [{}]  # the schema allows no "nodes", not an empty list
    proc = run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0
    assert "warning:" in proc.stderr and "/scenes/0/nodes: the scene has no nodes" in proc.stderr
    doc["scenes"] = [{"nodes": []}]
    assert "/scenes/0/nodes: 0 items, at least 1 expected" in \
        error_line(run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa"))


# ------------------------------------------------------------------ the schema, strictly

SCHEMA_CASES = {
    "pbr is an array": (lambda d: d["materials"][0].update(pbrMetallicRoughness=[1]),
                        "/materials/0/pbrMetallicRoughness: array, object expected"),
    "texture index -1": (lambda d: d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"].update(index=-1),
                         "/materials/0/pbrMetallicRoughness/baseColorTexture/index: texture -1 does not exist"),
    "texture index too large": (
        lambda d: d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"].update(index=1),
        "/materials/0/pbrMetallicRoughness/baseColorTexture/index: texture 1 does not exist (the file has 1)"),
    "scale is a string": (lambda d: d["materials"][0].update(normalTexture={"index": 0, "scale": "not a number"}),
                          "/materials/0/normalTexture/scale: string \"not a number\", number expected"),
    "extension is a string": (lambda d: d["materials"][0].update(extensions={"KHR_materials_unlit": "yes"}),
                              "/materials/0/extensions/KHR_materials_unlit: string, object expected"),
    "extensions is an array": (lambda d: d["nodes"][0].update(extensions=[]),
                               "/nodes/0/extensions: array, object expected"),
    "count is a string": (lambda d: d["accessors"][0].update(count="4"),
                          "/accessors/0/count: string \"4\", integer expected"),
    "material -1": (lambda d: d["meshes"][0]["primitives"][0].update(material=-1),
                    "/meshes/0/primitives/0/material: material -1 does not exist"),
    "mesh is 1.5": (lambda d: d["nodes"][0].update(mesh=1.5), "/nodes/0/mesh: number 1.5, integer expected"),
    "doubleSided is 1": (lambda d: d["materials"][0].update(doubleSided=1),
                         "/materials/0/doubleSided: integer, boolean expected"),
    "name is a number": (lambda d: d["meshes"][0].update(name=3), "/meshes/0/name: integer, string expected"),
    "scene -1": (lambda d: d.update(scene=-1), "/scene: scene -1 does not exist"),
    "baseColorFactor of 3": (lambda d: d["materials"][0]["pbrMetallicRoughness"].update(baseColorFactor=[1, 1, 1]),
                             "/materials/0/pbrMetallicRoughness/baseColorFactor: 3 items, 4 expected"),
    "transform offset is a string": (
        lambda d: d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"].update(
            extensions={"KHR_texture_transform": {"offset": "0"}}),
        "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset: "
        "string, array expected"),
    "images is an object": (lambda d: d.update(images={}), "/images: object, array expected"),
    "metallicFactor 2": (lambda d: d["materials"][0]["pbrMetallicRoughness"].update(metallicFactor=2),
                         "/materials/0/pbrMetallicRoughness/metallicFactor: 2 is outside [0, 1]"),
    "byteStride 3": (lambda d: d["bufferViews"][0].update(byteStride=3),
                     "/bufferViews/0/byteStride: 3 is not a byteStride (4..252, a multiple of 4)"),
    "mode 7": (lambda d: d["meshes"][0]["primitives"][0].update(mode=7),
               "/meshes/0/primitives/0/mode: 7 is not one of 0, 1, 2, 3, 4, 5, 6"),
    "attribute accessor 9": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(NORMAL=9),
                             "/meshes/0/primitives/0/attributes/NORMAL: accessor 9 does not exist (the file has 4)"),
    "asset missing version": (lambda d: d["asset"].pop("version"), "/asset: required property version is missing"),
}


@pytest.mark.parametrize("case", sorted(SCHEMA_CASES))
def test_schema_violation_is_an_error_naming_its_json_pointer(case, tmp_path):
    mutate, want = SCHEMA_CASES[case]
    doc = quad()
    mutate(doc)
    src = write(tmp_path, doc)
    line = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert line == f"error: {src}: {want}" or line.startswith(f"error: {src}: {want}"), line
    assert not (tmp_path / "a.fxa").exists()


def test_morph_weight_too_large_is_the_importers_error(tmp_path):
    doc = quad()
    doc["accessors"].append({"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"})
    doc["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": 4}]
    doc["meshes"][0]["weights"] = [1e30]
    line = error_line(run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa"))
    assert "morph weight" in line and "Error" not in line


@pytest.mark.parametrize("name,content", [
    ("image.gltf", png_bytes(2, 2)),
    ("model.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
    ("asset.glb", b"FXAS" + bytes(60)),
    ("empty.gltf", b"{}"),
    ("latin1.gltf", b'{"asset": {"version": "2.0"}, "\xe9t\xe9": 1}'),
    ("array.gltf", b"[1, 2]"),
])
def test_not_a_gltf_file(name, content, tmp_path):
    (tmp_path / name).write_bytes(content)
    line = error_line(run("convert", tmp_path / name, "-o", tmp_path / "a.fxa"))
    assert "not a glTF or GLB file" in line, line


def test_a_real_fxa_given_as_model_is_not_gltf(tmp_path):
    doc = quad()
    assert run("convert", write(tmp_path, doc), "-o", tmp_path / "a.fxa").returncode == 0
    line = error_line(run("convert", tmp_path / "a.fxa", "-o", tmp_path / "b.fxa"))
    assert "not a glTF or GLB file" in line


# ------------------------------------------------------------------ URIs and images

def external_model(tmp_path, buffer_uri, image_uri=None):
    """quad() with its buffer (and image) in files; the model in tmp_path/model/."""
    doc = quad()
    blob = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    (tmp_path / "model").mkdir(exist_ok=True)
    doc["buffers"][0]["uri"] = buffer_uri
    if image_uri:
        doc["images"][0]["uri"] = image_uri
    return doc, blob


def test_relative_percent_encoded_uris_resolve_inside_the_folder(tmp_path):
    doc, blob = external_model(tmp_path, "sub%20dir/my%20buffer.bin", "tex%23.png")
    (tmp_path / "model" / "sub dir").mkdir()
    (tmp_path / "model" / "sub dir" / "my buffer.bin").write_bytes(blob)
    (tmp_path / "model" / "tex#.png").write_bytes(png_bytes(4, 4))
    src = write(tmp_path / "model", doc)
    proc = run("convert", src, "-o", tmp_path / "a.fxa")
    assert proc.returncode == 0, proc.stderr
    inline = run("convert", write(tmp_path, quad(), "inline.gltf"), "-o", tmp_path / "b.fxa")
    assert inline.returncode == 0
    assert (tmp_path / "a.fxa").read_bytes() == (tmp_path / "b.fxa").read_bytes()


@pytest.mark.parametrize("kind", ["absolute", "file", "parent"])
def test_uris_leaving_the_folder_are_refused_unless_allowed(kind, tmp_path):
    doc, blob = external_model(tmp_path, "")
    outside = tmp_path / "outside.bin"
    outside.write_bytes(blob)
    doc["buffers"][0]["uri"] = {"absolute": str(outside), "file": outside.as_uri(),
                                "parent": "../outside.bin"}[kind]
    src = write(tmp_path / "model", doc)
    line = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert "/buffers/0/uri" in line and "--allow-external-uris" in line
    proc = run("convert", src, "-o", tmp_path / "a.fxa", "--allow-external-uris")
    assert proc.returncode == 0, proc.stderr
    assert run("convert", write(tmp_path, quad(), "inline.gltf"), "-o", tmp_path / "b.fxa").returncode == 0
    assert (tmp_path / "a.fxa").read_bytes() == (tmp_path / "b.fxa").read_bytes()
    # inspect checks a glTF as convert does, with the same option
    assert "--allow-external-uris" in error_line(run("inspect", src))
    seen = run("inspect", "--json", src, "--allow-external-uris")
    assert seen.returncode == 0 and json.loads(seen.stdout)["triangles"] == 2, seen.stderr


def test_a_symlink_out_of_the_folder_is_refused(tmp_path):
    doc, blob = external_model(tmp_path, "link.bin")
    (tmp_path / "outside.bin").write_bytes(blob)
    os.symlink(tmp_path / "outside.bin", tmp_path / "model" / "link.bin")
    line = error_line(run("convert", write(tmp_path / "model", doc), "-o", tmp_path / "a.fxa"))
    assert "outside the model's folder" in line and "--allow-external-uris" in line


def test_missing_and_corrupt_images_get_different_messages(tmp_path):
    doc, blob = external_model(tmp_path, quad()["buffers"][0]["uri"], "tex.png")
    src = write(tmp_path / "model", doc)
    missing = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert "/images/0/uri: image file tex.png not found" in missing
    (tmp_path / "model" / "tex.png").write_bytes(b"this is no image at all" * 10)
    corrupt = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert "/images/0: corrupt or not a PNG/JPEG image" in corrupt
    # A sound header with damaged pixels: found when decoding.
    png = bytearray(png_bytes(64, 64))
    idat = png.index(b"IDAT")
    png[idat + 8:idat + 40] = b"\xff" * 32
    (tmp_path / "model" / "tex.png").write_bytes(bytes(png))
    damaged = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert "image 0" in damaged and "corrupt image data" in damaged
    assert len({missing, corrupt, damaged}) == 3


def png_header(w, h):
    """A PNG signature and IHDR claiming w x h, with no pixel data."""
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    chunk = struct.pack(">I", 13) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    return b"\x89PNG\r\n\x1a\n" + chunk


def test_images_over_the_pixel_limit_are_refused_before_decoding(tmp_path):
    doc = quad()
    doc["images"][0]["uri"] = data_uri(png_header(8192, 8192), "image/png")
    src = write(tmp_path, doc)
    line = error_line(run("convert", src, "-o", tmp_path / "a.fxa"))
    assert "8192x8192" in line and "--max-image-pixels 16777216" in line
    small = write(tmp_path, quad(), "small.gltf")  # a 4x4 image
    assert "--max-image-pixels 15" in error_line(run("convert", small, "-o", tmp_path / "a.fxa",
                                                     "--max-image-pixels", "15"))
    assert run("convert", small, "-o", tmp_path / "a.fxa", "--max-image-pixels", "16").returncode == 0


# ------------------------------------------------------------------ summary and budget

@needs_shared
def test_summary_names_sizes_counts_textures_and_resizing(tmp_path):
    src = KHRONOS / "Cube" / "glTF" / "Cube.gltf"
    proc = run("convert", src, "-o", tmp_path / "c.fxa", "--max-texture", "64")
    assert proc.returncode == 0 and proc.stdout == ""
    size = (tmp_path / "c.fxa").stat().st_size
    err = proc.stderr
    assert f"({size} bytes, .fxa 1.1)" in err
    assert "meshes 1 (1 primitives), triangles 12, vertices 36" in err
    assert "Cube_BaseColor.png RGB565 512x512 -> 64x64, 7 level(s)" in err
    assert "(metallic_roughness)" in err and "left out: 1 item(s)" in err
    assert "flash budget" not in err
    over = run("convert", src, "-o", tmp_path / "c.fxa", "--max-texture", "64", "--flash-budget", "10K")
    assert over.returncode == 0
    assert "warning:" in over.stderr and "more than the flash budget of 10.0 KB (--flash-budget)" in over.stderr


@pytest.mark.parametrize("text,value", [("2M", 2 * 1024 * 1024), ("512K", 524288), ("1000", 1000),
                                        ("1.5M", 1572864), ("64KiB", 65536)])
def test_flash_budget_sizes(text, value):
    assert bake_report.parse_size(text) == value


@pytest.mark.parametrize("bad", ["", "2X", "-1", "M"])
def test_bad_flash_budget_is_an_error(bad, tmp_path):
    proc = run("convert", write(tmp_path, quad()), "-o", tmp_path / "a.fxa", "--flash-budget", bad)
    assert proc.returncode == 2  # a usage error
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and lines[0].startswith("error: --flash-budget: ") and repr(bad) in lines[0], proc.stderr


@needs_shared
def test_inspect_names_textures_the_same_for_gltf_and_fxa(tmp_path):
    src = KHRONOS / "Cube" / "glTF" / "Cube.gltf"
    assert run("convert", src, "-o", tmp_path / "c.fxa").returncode == 0
    names = [json.loads(run("inspect", "--json", p).stdout)["texture_list"] for p in (src, tmp_path / "c.fxa")]
    assert [t["name"] for t in names[0]] == [t["name"] for t in names[1]] == \
        ["Cube_BaseColor.png", "Cube_MetallicRoughness.png"]
    box = KHRONOS / "BoxTextured" / "glTF-Binary" / "BoxTextured.glb"   # an image without a name
    assert run("convert", box, "-o", tmp_path / "b.fxa").returncode == 0
    for p in (box, tmp_path / "b.fxa"):
        assert [t["name"] for t in json.loads(run("inspect", "--json", p).stdout)["texture_list"]] == [None]
