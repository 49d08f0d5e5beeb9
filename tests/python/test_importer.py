"""The glTF importer (fixel.gltf on the C++ extension fixel._gltf) on real models.

Every expectation is computed here, independently of the importer: counts from the glTF JSON
and the mode rules, vertex data by reading the raw buffer bytes with numpy, images with
Pillow. Models: ../shared/models/ (beside the repo, as CI lays it out) and the repo's models/.
"""

import base64
import glob
import json
import os
import struct

import numpy as np
import pytest
from PIL import Image as PILImage

from fixel import gltf

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHARED = os.path.join(REPO, "..", "shared", "models")


def model_files(root, exclude_malformed=True):
    files = sorted(glob.glob(os.path.join(root, "**", "*.gltf"), recursive=True) +
                   glob.glob(os.path.join(root, "**", "*.glb"), recursive=True))
    if exclude_malformed:
        files = [f for f in files if os.sep + "malformed" + os.sep not in f]
    return files


SHARED_FILES = model_files(SHARED) if os.path.isdir(SHARED) else []
REPO_FILES = model_files(os.path.join(REPO, "models"))
# Valid edge cases kept among tinygltf's regression files (sparse morph targets, a GLB whose
# BIN chunk once broke tinygltf): they must import correctly, not be rejected.
EDGE_FILES = [os.path.join(SHARED, "malformed", "tinygltf", n)
              for n in ("singleBlendshapeCube_sparse.glb", "zero-sized-bin-chunk-issue-440.glb")]
EDGE_FILES = [f for f in EDGE_FILES if os.path.exists(f)]


def rel(path):
    return os.path.relpath(path, REPO)


# ---------------------------------------------------------------- independent glTF reading

def read_container(path):
    """(json dict, [buffer bytes]) read without the importer."""
    data = open(path, "rb").read()
    bin_chunk = None
    if data[:4] == b"glTF":
        at, doc = 12, None
        while at < len(data):
            length, kind = struct.unpack_from("<II", data, at)
            chunk = data[at + 8:at + 8 + length]
            if kind == 0x4E4F534A:
                doc = json.loads(chunk)
            elif kind == 0x004E4942:
                bin_chunk = chunk
            at += 8 + length
    else:
        doc = json.loads(data)
    buffers = []
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            buffers.append(open(os.path.join(os.path.dirname(path), uri), "rb").read())
    return doc, buffers


NP_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
NORM = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}


def np_accessor(doc, buffers, index):
    """The accessor as float64 (count, ncomp), by numpy from the raw bytes (no matrix padding:
    the test models use float matrices)."""
    acc = doc["accessors"][index]
    ct, n, count = acc["componentType"], NCOMP[acc["type"]], acc["count"]
    dt = np.dtype(NP_TYPES[ct]).newbyteorder("<")
    out = np.zeros((count, n))
    if "bufferView" in acc:
        bv = doc["bufferViews"][acc["bufferView"]]
        buf = buffers[bv.get("buffer", 0)]
        start = bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
        stride = bv.get("byteStride", dt.itemsize * n)
        for i in range(count):
            out[i] = np.frombuffer(buf, dt, n, start + i * stride)
    if "sparse" in acc:
        sp = acc["sparse"]
        ib, vb = doc["bufferViews"][sp["indices"]["bufferView"]], doc["bufferViews"][sp["values"]["bufferView"]]
        idx = np.frombuffer(buffers[ib.get("buffer", 0)], NP_TYPES[sp["indices"]["componentType"]], sp["count"],
                            ib.get("byteOffset", 0) + sp["indices"].get("byteOffset", 0))
        vals = np.frombuffer(buffers[vb.get("buffer", 0)], dt, sp["count"] * n,
                             vb.get("byteOffset", 0) + sp["values"].get("byteOffset", 0))
        out[idx.astype(np.int64)] = vals.reshape(-1, n)
    if acc.get("normalized") and ct in NORM:
        out = np.maximum(out / NORM[ct], -1.0)
    return out


def expected_counts(doc):
    """Triangles, lines, vertices, joints, animations, channels as the JSON declares them."""
    acc = doc.get("accessors", [])
    tris = lines = verts = 0
    for mesh in doc.get("meshes", []):
        for prim in mesh["primitives"]:
            nv = acc[prim["attributes"]["POSITION"]]["count"]
            n = acc[prim["indices"]]["count"] if "indices" in prim else nv
            mode = prim.get("mode", 4)
            verts += nv
            tris += {4: n // 3, 5: max(n - 2, 0), 6: max(n - 2, 0)}.get(mode, 0)
            lines += {1: n // 2, 2: n if n >= 2 else 0, 3: max(n - 1, 0)}.get(mode, 0)
    return {
        "triangles": tris, "lines": lines, "vertices": verts,
        "joints": sum(len(s["joints"]) for s in doc.get("skins", [])),
        "animations": len(doc.get("animations", [])),
        "channels": sum(len(a["channels"]) for a in doc.get("animations", [])),
        "nodes": len(doc.get("nodes", [])), "meshes": len(doc.get("meshes", [])),
        "materials": len(doc.get("materials", [])), "textures": len(doc.get("textures", [])),
        "images": len(doc.get("images", [])), "cameras": len(doc.get("cameras", [])),
    }


def actual_counts(m):
    return {
        "triangles": m.triangle_count, "lines": sum(len(p.lines) for p in m.primitives),
        "vertices": m.vertex_count, "joints": m.joint_count, "animations": len(m.animations),
        "channels": sum(len(a.channels) for a in m.animations), "nodes": len(m.nodes),
        "meshes": len(m.meshes), "materials": len(m.materials), "textures": len(m.textures),
        "images": len(m.images), "cameras": len(m.cameras),
    }


ATTRS = {"POSITION": "positions", "NORMAL": "normals", "TANGENT": "tangents", "COLOR_0": "colors"}


def check_model(path):
    m = gltf.load(path)
    doc, buffers = read_container(path)
    assert actual_counts(m) == expected_counts(doc)
    for mi, mesh in enumerate(doc.get("meshes", [])):
        for pi, prim in enumerate(mesh["primitives"]):
            p = m.meshes[mi].primitives[pi]
            assert p.mode == prim.get("mode", 4)
            # Every attribute equals numpy's reading of the bytes.
            for name, acc in prim["attributes"].items():
                ref = np_accessor(doc, buffers, acc)
                if name in ATTRS:
                    got = getattr(p, ATTRS[name])
                elif name.startswith("TEXCOORD_"):
                    got = p.texcoords[int(name[9:])]
                elif name.startswith("JOINTS_") or name.startswith("WEIGHTS_"):
                    s = int(name.split("_")[1])
                    got = (p.joints if name[0] == "J" else p.weights)[:, 4 * s:4 * s + 4]
                    if name[0] == "J":  # zero-weight joints may have been set to 0
                        w = np_accessor(doc, buffers, prim["attributes"]["WEIGHTS_%d" % s])
                        ref = np.where(w == 0, got, ref)
                else:
                    continue
                np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-7, err_msg=f"{rel(path)} {name}")
                a = doc["accessors"][acc]
                if name == "POSITION" and "min" in a and "max" in a:
                    np.testing.assert_allclose(p.positions.min(0), a["min"], rtol=1e-5, atol=1e-6)
                    np.testing.assert_allclose(p.positions.max(0), a["max"], rtol=1e-5, atol=1e-6)
            if "indices" in prim:
                ref = np_accessor(doc, buffers, prim["indices"])[:, 0]
                assert p.indexed and np.array_equal(p.indices, ref)
            else:
                assert not p.indexed and np.array_equal(p.indices, np.arange(p.vertex_count))
            assert p.indices.max(initial=0) < max(p.vertex_count, 1)
            for ti, target in enumerate(prim.get("targets", [])):
                for name, acc in target.items():
                    got = getattr(p.targets[ti], ATTRS[name])
                    np.testing.assert_allclose(got, np_accessor(doc, buffers, acc), rtol=1e-6, atol=1e-7)
    for si, skin in enumerate(doc.get("skins", [])):
        assert m.skins[si].joints == skin["joints"]
        if "inverseBindMatrices" in skin:
            ref = np_accessor(doc, buffers, skin["inverseBindMatrices"])[:len(skin["joints"])]
            got = m.skins[si].inverse_bind_matrices.transpose(0, 2, 1).reshape(-1, 16)  # column-major
            np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-7)
    for ai, anim in enumerate(doc.get("animations", [])):
        for ci, ch in enumerate(anim["channels"]):
            c = m.animations[ai].channels[ci]
            assert (c.sampler, c.target_node, c.path) == (ch["sampler"], ch["target"]["node"], ch["target"]["path"])
        for si, s in enumerate(anim["samplers"]):
            got = m.animations[ai].samplers[si]
            assert got.interpolation == s.get("interpolation", "LINEAR")
            np.testing.assert_allclose(got.times, np_accessor(doc, buffers, s["input"])[:, 0], rtol=1e-6)
            np.testing.assert_allclose(got.output, np_accessor(doc, buffers, s["output"]).ravel(),
                                       rtol=1e-6, atol=1e-7)
    return m, doc


@pytest.mark.skipif(not SHARED_FILES, reason="../shared/models is not there")
@pytest.mark.parametrize("path", SHARED_FILES + EDGE_FILES, ids=rel)
def test_shared_model_imports_with_declared_counts_and_data(path):
    check_model(path)


@pytest.mark.parametrize("path", REPO_FILES, ids=rel)
def test_repo_model_imports_with_declared_counts_and_data(path):
    check_model(path)


def test_the_shared_and_repo_model_sets_are_not_empty():
    assert REPO_FILES, "models/ has no .gltf/.glb"
    if os.path.isdir(SHARED):
        assert len(SHARED_FILES) >= 40


# ---------------------------------------------------------------- specific features

def shared(*parts):
    path = os.path.join(SHARED, *parts)
    if not os.path.exists(path):
        pytest.skip(f"{path} is not there")
    return path


def test_strips_fans_and_lines_follow_the_gltf_rules():
    folder = ("asset-generator", "Mesh_PrimitiveMode")
    strip = gltf.load(shared(*folder, "Mesh_PrimitiveMode_11.gltf")).primitives[0]   # indices 0 3 1 2
    assert strip.mode_name == "TRIANGLE_STRIP"
    assert strip.triangles.tolist() == [[0, 3, 1], [3, 2, 1]]
    fan = gltf.load(shared(*folder, "Mesh_PrimitiveMode_12.gltf")).primitives[0]      # indices 0 3 2 1
    assert fan.triangles.tolist() == [[3, 2, 0], [2, 1, 0]]
    loop = gltf.load(shared(*folder, "Mesh_PrimitiveMode_09.gltf")).primitives[0]     # indices 0 3 2 1
    assert loop.lines.tolist() == [[0, 3], [3, 2], [2, 1], [1, 0]] and len(loop.triangles) == 0
    lstrip = gltf.load(shared(*folder, "Mesh_PrimitiveMode_10.gltf")).primitives[0]   # 0 3 2 1 0
    assert lstrip.lines.tolist() == [[0, 3], [3, 2], [2, 1], [1, 0]]
    points = gltf.load(shared(*folder, "Mesh_PrimitiveMode_00.gltf")).primitives[0]
    assert points.mode == gltf.POINTS and not points.indexed and len(points.triangles) == 0
    # Strips and fans as triangle lists keep the winding of the first triangle.
    for p in (strip, fan):
        v = p.positions[p.triangles]
        normal = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        assert (np.sign(normal[:, 2]) == np.sign(normal[0, 2])).all()


def test_images_decode_to_the_same_pixels_as_pillow():
    for parts in (("khronos", "BoxTextured", "glTF", "BoxTextured.gltf"),
                  ("khronos", "Duck", "glTF", "Duck.gltf"),
                  ("khronos", "TextureLinearInterpolationTest", "glTF", "TextureLinearInterpolationTest.gltf")):
        path = shared(*parts)
        m = gltf.load(path)
        doc, _ = read_container(path)
        for im, spec in zip(m.images, doc["images"]):
            ref = np.asarray(PILImage.open(os.path.join(os.path.dirname(path), spec["uri"])).convert("RGBA"))
            assert im.rgba.shape == (im.height, im.width, 4) == ref.shape
            assert np.array_equal(im.rgba, ref), spec["uri"]


def test_glb_embedded_image_matches_the_external_one():
    a = gltf.load(shared("khronos", "BoxTextured", "glTF", "BoxTextured.gltf")).images[0]
    b = gltf.load(shared("khronos", "BoxTextured", "glTF-Binary", "BoxTextured.glb")).images[0]
    assert np.array_equal(a.rgba, b.rgba) and b.uri == "" and b.mime_type == "image/png"


def test_materials_and_samplers_as_declared_with_defaults():
    path = shared("khronos", "TextureSettingsTest", "glTF", "TextureSettingsTest.gltf")
    m = gltf.load(path)
    doc, _ = read_container(path)
    for s, spec in zip(m.samplers, doc["samplers"]):
        assert (s.wrap_s, s.wrap_t) == (spec.get("wrapS", gltf.REPEAT), spec.get("wrapT", gltf.REPEAT))
        assert s.mag_filter == spec.get("magFilter", gltf.LINEAR)
        assert s.mag_filter_defined == ("magFilter" in spec)
        assert s.min_filter == spec.get("minFilter", gltf.LINEAR_MIPMAP_LINEAR)
    for t, spec in zip(m.textures, doc["textures"]):
        assert t.sampler == spec.get("sampler", -1) and t.source == spec["source"]
        if t.sampler >= 0:
            assert t.resolved_sampler == m.samplers[t.sampler]
    for mt, spec in zip(m.materials, doc["materials"]):
        pbr = spec.get("pbrMetallicRoughness", {})
        assert mt.base_color_factor.tolist() == pbr.get("baseColorFactor", [1, 1, 1, 1])
        assert mt.base_color_texture.index == pbr.get("baseColorTexture", {}).get("index", -1)
        assert mt.double_sided == spec.get("doubleSided", False)
        assert mt.alpha_mode == spec.get("alphaMode", "OPAQUE")
        assert mt.emissive_factor.tolist() == spec.get("emissiveFactor", [0, 0, 0])
    mask = gltf.load(shared("khronos", "TextureLinearInterpolationTest", "glTF",
                            "TextureLinearInterpolationTest.gltf"))
    doc, _ = read_container(mask.path)
    for mt, spec in zip(mask.materials, doc["materials"]):
        assert mt.alpha_mode == spec.get("alphaMode", "OPAQUE")
        assert mt.alpha_cutoff == pytest.approx(spec.get("alphaCutoff", 0.5))
    assert "MASK" in [mt.alpha_mode for mt in mask.materials]


def test_texture_coordinate_sets_of_materials_exist():
    for path in SHARED_FILES + REPO_FILES:
        m = gltf.load(path)
        for p in m.primitives:
            if p.material < 0:
                continue
            ref = m.materials[p.material].base_color_texture
            if ref.index >= 0:
                assert ref.texcoord < len(p.texcoords) and p.texcoords[ref.texcoord] is not None, rel(path)


def test_interpolation_modes_and_cubic_tangents():
    path = shared("khronos", "InterpolationTest", "glTF", "InterpolationTest.gltf")
    m = gltf.load(path)
    modes = {s.interpolation for a in m.animations for s in a.samplers}
    assert modes == {"STEP", "LINEAR", "CUBICSPLINE"}
    for a in m.animations:
        for c in a.channels:
            s = a.samplers[c.sampler]
            width = {"translation": 3, "scale": 3, "rotation": 4}[c.path]
            assert s.values.shape == (len(s.times), width)
            flat = s.output.reshape(len(s.times), -1, width)
            if s.interpolation == "CUBICSPLINE":
                assert np.array_equal(s.in_tangents, flat[:, 0]) and np.array_equal(s.values, flat[:, 1])
                assert np.array_equal(s.out_tangents, flat[:, 2])
            else:
                assert s.in_tangents is None and np.array_equal(s.values, flat[:, 0])
        assert a.duration == max(s.times[-1] for s in a.samplers)


def test_morph_weights_animation_has_one_element_per_target():
    m = gltf.load(shared("khronos", "AnimatedMorphCube", "glTF", "AnimatedMorphCube.gltf"))
    targets = len(m.meshes[0].primitives[0].targets)
    assert targets == 2 and any("morph" in n for n in m.notes)
    s = m.animations[0].samplers[m.animations[0].channels[0].sampler]
    assert m.animations[0].channels[0].path == "weights"
    assert s.elements_per_key == targets and s.values.shape == (len(s.times), targets)


def test_sparse_morph_target_is_applied_over_zeros():
    path = shared("malformed", "tinygltf", "singleBlendshapeCube_sparse.glb")
    p = gltf.load(path).primitives[0]
    moved = np.abs(p.targets[0].positions).sum(1) > 0
    assert 0 < moved.sum() <= 12  # sparse count 12: the rest stays zero


def test_node_matrices_compose_parent_times_local():
    for path in SHARED_FILES + REPO_FILES:
        m = gltf.load(path)
        for n in m.nodes:
            if n.has_matrix:
                local = n.matrix
            else:
                x, y, z, w = n.rotation
                r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                              [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                              [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
                local = np.eye(4)
                local[:3, :3] = r * n.scale
                local[:3, 3] = n.translation
            np.testing.assert_allclose(n.local_matrix, local, atol=1e-9)
            parent = m.nodes[n.parent].world_matrix if n.parent >= 0 else np.eye(4)
            np.testing.assert_allclose(n.world_matrix, parent @ local, atol=1e-9)
            for c in n.children:
                assert m.nodes[c].parent == m.nodes.index(n)


def test_scene_roots_of_the_default_scene():
    path = shared("khronos", "Fox", "glTF", "Fox.gltf")
    m = gltf.load(path)
    doc, _ = read_container(path)
    assert m.scene == doc.get("scene", 0)
    assert m.scene_roots == doc["scenes"][m.scene]["nodes"]
    assert all(m.nodes[r].parent == -1 for r in m.scene_roots)


def test_skinned_joints_are_below_the_joint_count():
    for path in SHARED_FILES + REPO_FILES:
        m = gltf.load(path)
        for n in m.nodes:
            if n.skin >= 0:
                for p in m.meshes[n.mesh].primitives:
                    if p.joints is not None:
                        assert p.joints.max() < len(m.skins[n.skin].joints), rel(path)


def test_vertex_colours_normalised_to_unit_range():
    for path in SHARED_FILES + REPO_FILES:
        for p in gltf.load(path).primitives:
            if p.colors is not None:
                assert p.colors.shape[1] in (3, 4) and p.colors.min() >= 0 and p.colors.max() <= 1


def test_data_uri_buffers_and_images(tmp_path):
    src = shared("khronos", "BoxTextured", "glTF", "BoxTextured.gltf")
    doc = json.load(open(src))
    folder = os.path.dirname(src)
    for b in doc["buffers"]:
        b["uri"] = "data:application/octet-stream;base64," + \
            base64.b64encode(open(os.path.join(folder, b["uri"]), "rb").read()).decode()
    for im in doc["images"]:
        im["uri"] = "data:image/png;base64," + \
            base64.b64encode(open(os.path.join(folder, im["uri"]), "rb").read()).decode()
    out = tmp_path / "embedded.gltf"
    out.write_text(json.dumps(doc))
    a, b = gltf.load(src), gltf.load(out)
    assert np.array_equal(a.primitives[0].positions, b.primitives[0].positions)
    assert np.array_equal(a.primitives[0].uv0, b.primitives[0].uv0)
    assert np.array_equal(a.images[0].rgba, b.images[0].rgba)


def test_quantized_and_normalized_attributes(tmp_path):
    """KHR_mesh_quantization: positions as int16, normals as normalised int8, UVs as
    normalised uint16, colours as normalised uint8 — all converted to float."""
    pos = np.array([[0, 0, 0], [1000, 0, 0], [0, -32768, 7]], np.int16)
    nrm = np.array([[0, 0, 127], [0, 127, 0], [-128, 0, 0]], np.int8)
    uv = np.array([[0, 0], [65535, 0], [0, 32768]], np.uint16)
    col = np.array([[255, 0, 0, 255], [0, 255, 0, 128], [0, 0, 255, 0]], np.uint8)
    # Interleave with padding so every element is 4-byte aligned: stride 8 / 4 / 4 / 4.
    blob = b"".join(np.pad(pos, ((0, 0), (0, 1))).astype("<i2").tobytes()[i * 8:i * 8 + 8] for i in range(3))
    blob += np.pad(nrm, ((0, 0), (0, 1))).tobytes()
    blob += uv.astype("<u2").tobytes()
    blob += col.tobytes()
    doc = {
        "asset": {"version": "2.0"}, "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 24, "byteStride": 8},
                        {"buffer": 0, "byteOffset": 24, "byteLength": 12, "byteStride": 4},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 12},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5122, "count": 3, "type": "VEC3"},
                      {"bufferView": 1, "componentType": 5120, "normalized": True, "count": 3, "type": "VEC3"},
                      {"bufferView": 2, "componentType": 5123, "normalized": True, "count": 3, "type": "VEC2"},
                      {"bufferView": 3, "componentType": 5121, "normalized": True, "count": 3, "type": "VEC4"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3}}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}],
    }
    path = tmp_path / "quantized.gltf"
    path.write_text(json.dumps(doc))
    p = gltf.load(path).primitives[0]
    np.testing.assert_array_equal(p.positions, pos.astype(np.float32))
    np.testing.assert_allclose(p.normals, np.maximum(nrm / 127.0, -1.0), rtol=1e-6)
    np.testing.assert_allclose(p.uv0, uv / 65535.0, rtol=1e-6)
    np.testing.assert_allclose(p.colors, col / 255.0, rtol=1e-6)
    assert p.normals.min() == -1.0


def test_cameras_and_a_file_without_scenes(tmp_path):
    doc = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_materials_unlit", "KHR_texture_transform"],
        "cameras": [{"type": "perspective", "name": "eye",
                     "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50, "aspectRatio": 1.5}},
                    {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1.5, "znear": 0.5, "zfar": 9}}],
        "materials": [{"extensions": {"KHR_materials_unlit": {}}, "emissiveFactor": [0.5, 0.25, 0],
                       "alphaMode": "BLEND", "doubleSided": True}],
        "nodes": [{"camera": 0, "translation": [1, 2, 3], "children": [2]}, {"camera": 1}, {"scale": [2, 2, 2]}],
    }
    (tmp_path / "cams.gltf").write_text(json.dumps(doc))
    m = gltf.load(tmp_path / "cams.gltf")
    persp, ortho = m.cameras
    assert (persp.type, persp.name, persp.yfov, persp.znear, persp.zfar, persp.aspect_ratio) == \
        ("perspective", "eye", 0.8, 0.1, 50, 1.5)
    assert (ortho.type, ortho.xmag, ortho.ymag, ortho.znear, ortho.zfar) == ("orthographic", 2, 1.5, 0.5, 9)
    assert [n.camera for n in m.nodes] == [0, 1, -1]
    assert m.scene == -1 and m.scene_roots == [0, 1]  # no scenes: every parentless node
    assert m.nodes[2].world_matrix[:3, 3].tolist() == [1, 2, 3] and m.nodes[2].world_matrix[0, 0] == 2
    mt = m.materials[0]
    assert mt.unlit and mt.alpha_mode == "BLEND" and mt.double_sided and mt.emissive_factor.tolist() == [0.5, 0.25, 0]
    assert mt.base_color_factor.tolist() == [1, 1, 1, 1] and mt.base_color_texture.index == -1
    assert not any("KHR_texture_transform" in n for n in m.notes)  # read by convert (issue 9)
    assert "KHR_texture_transform" in gltf.supported_extensions()
    assert not any("KHR_materials_unlit" in n for n in m.notes)
    assert "KHR_mesh_quantization" in gltf.supported_extensions()


def test_matrix_accessor_columns_are_padded_to_four_bytes(tmp_path):
    """A MAT3 of bytes stores each 3-byte column in 4 bytes (glTF alignment rule)."""
    cols = [[1, 2, 3], [4, 5, 6], [7, 8, 9]]
    blob = b"".join(bytes(c) + b"\0" for c in cols)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": 12,
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5121, "count": 1, "type": "MAT3"},
                      {"bufferView": 0, "componentType": 5126, "count": 1, "type": "VEC3"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1, "_CUSTOM": 0}, "mode": 0}]}],
    }
    (tmp_path / "mat.gltf").write_text(json.dumps(doc))
    m = gltf.load(tmp_path / "mat.gltf")
    assert m.primitives[0].custom["_CUSTOM"].tolist() == [[1, 2, 3, 4, 5, 6, 7, 8, 9]]  # column-major
    assert any("_CUSTOM" in n for n in m.notes)


def test_mesh_instances_of_the_default_scene():
    path = shared("khronos", "Box", "glTF", "Box.gltf")
    m = gltf.load(path)
    doc, _ = read_container(path)
    (inst,) = m.mesh_instances()
    parent = np.array(doc["nodes"][0]["matrix"]).reshape(4, 4).T  # glTF: column-major
    assert inst.node == 1 and inst.mesh == 0 and inst.skin == -1
    np.testing.assert_allclose(inst.world_matrix, parent)
    assert m.scene_nodes() == [0, 1]
    fox = gltf.load(shared("khronos", "Fox", "glTF", "Fox.gltf"))
    assert [(i.mesh, i.skin) for i in fox.mesh_instances()] == [(0, 0)]
    assert sorted(fox.scene_nodes()) == list(range(len(fox.nodes)))
