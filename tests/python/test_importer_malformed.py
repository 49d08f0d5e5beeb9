"""Malformed glTF input: every case raises fixel.gltf.GltfError with one line that names the
problem — never a crash, never another exception type.

The cases are made here from real models (copied into pytest's tmp_path and broken one way
each) and taken from ../shared/models/malformed/.
"""

import glob
import json
import os
import shutil
import struct

import numpy as np
import pytest

from fixel import gltf

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHARED = os.path.join(REPO, "..", "shared", "models")
KHRONOS = os.path.join(SHARED, "khronos")

needs_shared = pytest.mark.skipif(not os.path.isdir(SHARED), reason="../shared/models is not there")


def expect_error(path, *words):
    """Loads path, expects GltfError whose one-line message contains every word (any case)."""
    with pytest.raises(gltf.GltfError) as info:
        gltf.load(path)
    msg = str(info.value)
    print(f"{os.path.basename(os.fspath(path))}: {msg}")
    assert msg and "\n" not in msg and len(msg) < 300, repr(msg)
    assert info.value.path == os.fspath(path)
    for w in words:
        assert w.lower() in msg.lower(), f"{w!r} not in {msg!r}"
    return msg


def copy_gltf(name, tmp_path):
    """Copies khronos/NAME/glTF into tmp_path; returns (json dict, {file: bytearray}, write)."""
    src = os.path.join(KHRONOS, name, "glTF")
    doc = json.load(open(os.path.join(src, name + ".gltf")))
    files = {f: bytearray(open(os.path.join(src, f), "rb").read())
             for f in os.listdir(src) if not f.endswith(".gltf")}

    def write(doc=doc, files=files, drop=()):
        for f, data in files.items():
            if f not in drop:
                (tmp_path / f).write_bytes(bytes(data))
        out = tmp_path / (name + ".gltf")
        out.write_text(json.dumps(doc))
        return out
    return doc, files, write


def accessor_bytes(doc, index):
    """(buffer offset of element 0, stride, component size) of a non-sparse accessor."""
    acc = doc["accessors"][index]
    bv = doc["bufferViews"][acc["bufferView"]]
    size = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}[acc["componentType"]]
    n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc["type"]]
    return bv.get("byteOffset", 0) + acc.get("byteOffset", 0), bv.get("byteStride", size * n), size


# ------------------------------------------------------------------ Box: one break per case

def box_case(mutate):
    def case(tmp_path):
        doc, files, write = copy_gltf("Box", tmp_path)
        drop = mutate(doc, files["Box0.bin"]) or ()
        return write(drop=drop)
    return case


def set_index(doc, data, value):
    off, _, _ = accessor_bytes(doc, 0)
    struct.pack_into("<H", data, off, value)


BOX_CASES = {
    "missing external buffer": (lambda d, b: ("Box0.bin",), ["Box0.bin"]),
    "bufferView beyond its buffer": (lambda d, b: d["bufferViews"][0].update(byteLength=720),
                                     ["bufferView 0", "buffer 0", "648"]),
    "accessor beyond its bufferView": (lambda d, b: d["accessors"][2].update(count=30),
                                       ["accessor 2", "exceeds bufferView 1", "576"]),
    "accessor offset beyond its bufferView": (lambda d, b: d["accessors"][2].update(byteOffset=600),
                                              ["accessor 2", "bufferView 1"]),
    "accessor that does not exist": (lambda d, b: d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=9),
                                     ["accessor"]),
    "bufferView that does not exist": (lambda d, b: d["accessors"][0].update(bufferView=5), ["bufferView"]),
    "buffer that does not exist": (lambda d, b: d["bufferViews"][0].update(buffer=3), ["buffer"]),
    "index value above the vertex count": (lambda d, b: set_index(d, b, 999), ["index 999", "vertex count 24"]),
    "indices with FLOAT components": (lambda d, b: d["accessors"][0].update(componentType=5126, count=18),
                                      ["indices", "5126", "FLOAT"]),
    "componentType that is not glTF": (lambda d, b: d["accessors"][1].update(componentType=1234), ["componentType"]),
    "POSITION of type VEC2": (lambda d, b: d["accessors"][2].update(type="VEC2"), ["POSITION", "VEC2"]),
    "accessor type that is not glTF": (lambda d, b: d["accessors"][2].update(type="VEC7"), ["type"]),
    "byteStride below the element size": (lambda d, b: d["bufferViews"][1].update(byteStride=8), ["stride"]),
    "triangle index count not a multiple of 3": (lambda d, b: d["accessors"][0].update(count=35),
                                                 ["TRIANGLES", "35"]),
    "attribute counts differ": (lambda d, b: d["accessors"][1].update(count=23), ["NORMAL", "23", "24"]),
    "unsupported required extension": (
        lambda d, b: d.update(extensionsUsed=["KHR_draco_mesh_compression"],
                              extensionsRequired=["KHR_draco_mesh_compression"]),
        ["extension KHR_draco_mesh_compression is required but not supported"]),
    "unknown primitive mode": (lambda d, b: d["meshes"][0]["primitives"][0].update(mode=9), ["mode"]),
    "material that does not exist": (lambda d, b: d["meshes"][0]["primitives"][0].update(material=5),
                                     ["material 5"]),
    "node mesh that does not exist": (lambda d, b: d["nodes"][1].update(mesh=3), ["/nodes/1/mesh", "mesh 3"]),
    "node child that does not exist": (lambda d, b: d["nodes"][0].update(children=[1, 7]), ["/nodes/0/children/1", "node 7"]),
    "node hierarchy cycle": (lambda d, b: d["nodes"][1].update(children=[0]), ["cycle"]),
    "node with two parents": (lambda d, b: d["nodes"].append({"children": [1]}), ["node 1", "two parents"]),
    "node that is its own child": (lambda d, b: d["nodes"][1].update(children=[1]), ["node 1", "own child"]),
    "scene root that does not exist": (lambda d, b: d["scenes"][0].update(nodes=[0, 4]), ["/scenes/0/nodes/1", "node 4"]),
    "matrix with 15 values": (lambda d, b: d["nodes"][0].update(matrix=[1.0] * 15), ["matrix"]),
    "no POSITION attribute": (lambda d, b: d["meshes"][0]["primitives"][0]["attributes"].pop("POSITION") and None,
                              ["POSITION"]),
}


@needs_shared
@pytest.mark.parametrize("case", sorted(BOX_CASES))
def test_broken_box(case, tmp_path):
    mutate, words = BOX_CASES[case]
    expect_error(box_case(mutate)(tmp_path), *words)


def test_missing_file(tmp_path):
    expect_error(tmp_path / "nothing.gltf", "cannot open")


def test_empty_file(tmp_path):
    (tmp_path / "empty.glb").write_bytes(b"")
    expect_error(tmp_path / "empty.glb", "empty")


@needs_shared
@pytest.mark.parametrize("cut", [0.25, 0.5, 0.9, 0.999])
def test_corrupted_json(cut, tmp_path):
    src = open(os.path.join(KHRONOS, "Box", "glTF", "Box.gltf"), "rb").read()
    shutil.copy(os.path.join(KHRONOS, "Box", "glTF", "Box0.bin"), tmp_path)
    (tmp_path / "Box.gltf").write_bytes(src[:int(len(src) * cut)])
    expect_error(tmp_path / "Box.gltf", "json")


def test_not_gltf_at_all(tmp_path):
    (tmp_path / "noise.gltf").write_bytes(bytes(range(256)) * 4)
    expect_error(tmp_path / "noise.gltf")
    (tmp_path / "array.gltf").write_text("[1, 2, 3]")
    expect_error(tmp_path / "array.gltf")


# ------------------------------------------------------------------ GLB container damage

def box_glb():
    return bytearray(open(os.path.join(KHRONOS, "Box", "glTF-Binary", "Box.glb"), "rb").read())


@needs_shared
@pytest.mark.parametrize("cut", [1, 4, 11, 12, 19, 20, 27, 100, 500, 900, -1])
def test_truncated_glb(cut, tmp_path):
    data = box_glb()
    data = data[:cut] if cut > 0 else data[:cut]
    (tmp_path / "cut.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "cut.glb", "GLB" if len(data) >= 4 else "")


@needs_shared
@pytest.mark.parametrize("cut", [20, 27, 100, 500, 900, -1])
def test_truncated_glb_with_header_length_patched(cut, tmp_path):
    """The header says the cut size, so only the chunk lengths can tell the data is short."""
    data = box_glb()[:cut]
    struct.pack_into("<I", data, 8, len(data))
    (tmp_path / "cut.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "cut.glb", "chunk")


@needs_shared
def test_glb_bad_version_and_chunk_type(tmp_path):
    data = box_glb()
    struct.pack_into("<I", data, 4, 1)
    (tmp_path / "v1.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "v1.glb", "version 1")
    data = box_glb()
    struct.pack_into("<I", data, 16, 0x12345678)
    (tmp_path / "type.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "type.glb", "JSON")


@needs_shared
def test_glb_json_chunk_length_huge(tmp_path):
    data = box_glb()
    struct.pack_into("<I", data, 12, 0xFFFFFFF0)
    (tmp_path / "huge.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "huge.glb", "chunk 0", "exceeds")


@needs_shared
def test_glb_corrupted_json_chunk(tmp_path):
    data = box_glb()
    data[20:40] = b"\x00{]\xff" * 5
    (tmp_path / "bad.glb").write_bytes(bytes(data))
    expect_error(tmp_path / "bad.glb", "json")


@needs_shared
def test_glb_every_prefix_fails_cleanly(tmp_path):
    """Every cut of a small GLB in 7-byte steps: always a GltfError, never a crash."""
    data = box_glb()
    for cut in range(0, len(data) - 1, 7):
        (tmp_path / "cut.glb").write_bytes(bytes(data[:cut]))
        expect_error(tmp_path / "cut.glb")


# ------------------------------------------------------------------ skins, animations, images

@needs_shared
def test_joint_index_at_the_joint_count(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    attrs = doc["meshes"][0]["primitives"][0]["attributes"]
    joints, weights = attrs["JOINTS_0"], attrs["WEIGHTS_0"]
    joff, jstride, jsize = accessor_bytes(doc, joints)
    woff, wstride, _ = accessor_bytes(doc, weights)
    data = files["RiggedSimple0.bin"]
    assert doc["accessors"][joints]["componentType"] == 5123 and len(doc["skins"][0]["joints"]) == 2
    # Vertex 5, influence 0: give it joint 2 (the skin has joints 0 and 1) with a weight > 0.
    assert struct.unpack_from("<f", data, woff + 5 * wstride)[0] > 0
    struct.pack_into("<H", data, joff + 5 * jstride, 2)
    expect_error(write(), "joint index 2", "vertex 5", "joint count 2", "skin 0")


@needs_shared
def test_zero_weight_joint_out_of_range_is_set_to_zero(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    attrs = doc["meshes"][0]["primitives"][0]["attributes"]
    joff, jstride, _ = accessor_bytes(doc, attrs["JOINTS_0"])
    woff, wstride, _ = accessor_bytes(doc, attrs["WEIGHTS_0"])
    data = files["RiggedSimple0.bin"]
    v = next(i for i in range(160) if struct.unpack_from("<f", data, woff + i * wstride + 12)[0] == 0)
    struct.pack_into("<H", data, joff + v * jstride + 6, 40)
    p = gltf.load(write()).primitives[0]
    assert p.joints[v, 3] == 0 and p.joints.max() < 2


@needs_shared
def test_skin_joint_node_that_does_not_exist(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    doc["skins"][0]["joints"] = [3, 40]
    expect_error(write(), "/skins/0/joints/1", "node 40")


@needs_shared
def test_inverse_bind_matrices_fewer_than_joints(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    doc["accessors"][doc["skins"][0]["inverseBindMatrices"]]["count"] = 1
    expect_error(write(), "inverseBindMatrices", "1 matrices for 2 joints")


@needs_shared
def test_animation_output_count_mismatch(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    s = doc["animations"][0]["samplers"][0]
    doc["accessors"][s["output"]]["count"] = 49
    expect_error(write(), "animation 0 sampler 0", "output count 49")


@needs_shared
def test_animation_bad_references(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    doc["animations"][0]["channels"][0]["sampler"] = 99
    expect_error(write(), "/animations/0/channels/0/sampler", "sampler 99")
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    doc["animations"][0]["channels"][0]["target"]["node"] = 99
    expect_error(write(), "/animations/0/channels/0/target/node", "node 99")
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    doc["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH"
    expect_error(write(), "interpolation", "SMOOTH")


@needs_shared
def test_animation_times_decrease(tmp_path):
    doc, files, write = copy_gltf("RiggedSimple", tmp_path)
    s = doc["animations"][0]["samplers"][0]
    off, stride, _ = accessor_bytes(doc, s["input"])
    struct.pack_into("<f", files["RiggedSimple0.bin"], off + 3 * stride, 0.0)
    expect_error(write(), "animation 0 sampler 0", "decrease")


@needs_shared
def test_undecodable_image(tmp_path):
    doc, files, write = copy_gltf("BoxTextured", tmp_path)
    files["CesiumLogoFlat.png"] = bytearray(b"\x89PNG\r\n\x1a\n" + b"garbage" * 20)
    expect_error(write(), "image")


@needs_shared
def test_missing_image_file(tmp_path):
    doc, files, write = copy_gltf("BoxTextured", tmp_path)
    expect_error(write(drop=("CesiumLogoFlat.png",)), "/images/0/uri", "CesiumLogoFlat.png", "not found")


@needs_shared
def test_texture_source_that_does_not_exist(tmp_path):
    doc, files, write = copy_gltf("BoxTextured", tmp_path)
    doc["textures"][0]["source"] = 4
    expect_error(write(), "/textures/0/source", "image 4")


@needs_shared
def test_sampler_wrap_mode_not_gltf(tmp_path):
    doc, files, write = copy_gltf("BoxTextured", tmp_path)
    doc["samplers"][0]["wrapS"] = 1234
    expect_error(write(), "wrap")


# ------------------------------------------------------------------ sparse accessors

def sparse_doc(sparse_index):
    positions = np.zeros((4, 3), np.float32)
    values = np.array([[1, 2, 3]], np.float32)
    blob = positions.tobytes() + struct.pack("<I", sparse_index) + values.tobytes()
    import base64
    return {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 4},
                        {"buffer": 0, "byteOffset": 52, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5125},
                                  "values": {"bufferView": 2}}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}],
    }


def test_sparse_accessor_replaces_the_listed_elements(tmp_path):
    (tmp_path / "s.gltf").write_text(json.dumps(sparse_doc(2)))
    p = gltf.load(tmp_path / "s.gltf").primitives[0]
    assert p.positions.tolist() == [[0, 0, 0], [0, 0, 0], [1, 2, 3], [0, 0, 0]]


def test_sparse_index_beyond_the_count(tmp_path):
    (tmp_path / "s.gltf").write_text(json.dumps(sparse_doc(4)))
    expect_error(tmp_path / "s.gltf", "sparse", "index 4", "count 4")


def test_sparse_values_beyond_their_bufferView(tmp_path):
    doc = sparse_doc(1)
    doc["accessors"][0]["sparse"]["values"]["byteOffset"] = 4
    (tmp_path / "s.gltf").write_text(json.dumps(doc))
    expect_error(tmp_path / "s.gltf", "sparse values", "exceeds bufferView 2")


# ------------------------------------------------------------------ the shared malformed set

SHARED_MALFORMED = {
    # Their .bin is not shipped: the first problem is the missing buffer file.
    "integer-out-of-bounds.gltf": ["simpleTriangle.bin"],
    "invalid-buffer-index.gltf": ["/bufferViews/1/buffer", "buffer 1"],  # checked before the file
    "invalid-buffer-view-index.gltf": ["bufferView"],
    "invalid-primitive-indices.gltf": ["indices"],
}


@needs_shared
@pytest.mark.parametrize("name", sorted(SHARED_MALFORMED))
def test_shared_malformed(name):
    expect_error(os.path.join(SHARED, "malformed", "tinygltf", name), *SHARED_MALFORMED[name])


@needs_shared
def test_every_shared_malformed_gltf_is_listed():
    names = {os.path.basename(f) for f in glob.glob(os.path.join(SHARED, "malformed", "**", "*.gltf"),
                                                    recursive=True)}
    assert names <= set(SHARED_MALFORMED), names - set(SHARED_MALFORMED)


@needs_shared
@pytest.mark.parametrize("name,words", [("integer-out-of-bounds.gltf", ["byteLength"]),
                                        ("invalid-buffer-index.gltf", ["buffer"])])
def test_shared_malformed_with_its_buffer_present(name, words, tmp_path):
    """With a 44-byte simpleTriangle.bin beside it, the file's real defect is what is named."""
    shutil.copy(os.path.join(SHARED, "malformed", "tinygltf", name), tmp_path)
    shutil.copy(os.path.join(KHRONOS, "Triangle", "glTF", "simpleTriangle.bin"), tmp_path)
    expect_error(tmp_path / name, *words)
