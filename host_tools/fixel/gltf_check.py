"""What fixel.gltf.load checks before the C++ importer runs: the container, the glTF 2.0
schema's types and index ranges, where buffer and image URIs may point, and image sizes.

tinygltf skips a value of the wrong JSON type (and the material or texture with it) without a
word, resolves URIs anywhere on the disk and decodes an image of any size; so these checks run
on the JSON first and every problem is one line naming its JSON Pointer (RFC 6901, as
glTF-Validator prints paths), e.g. ``/materials/0/pbrMetallicRoughness: array, object
expected``. ``prepare(path, ...)`` returns the bytes the importer then reads (every external
URI that passed the checks is inlined as a data URI, so the importer reads exactly the bytes
checked here and never the disk) and the parsed JSON document.
"""

from __future__ import annotations

import base64
import json
import os
import struct
import urllib.parse
from dataclasses import dataclass
from typing import Dict, List, Optional

DEFAULT_MAX_IMAGE_PIXELS = 16 * 1024 * 1024
NOT_GLTF = "not a glTF or GLB file"


class CheckError(ValueError):
    """One line; gltf.load turns it into a GltfError."""


def ptr(*parts) -> str:
    """A JSON Pointer of the given keys / indices (RFC 6901 escaping)."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


# ---------------------------------------------------------------- the schema, as a table
# A spec is a type name, ("idx", top-level array), ("enum", values), ("arr", elem, min, max)
# or ("obj", {property: spec}); a property name starting with "!" is required.
INT, UINT, POS, NUM, BOOL, STR, ANY = "int", "uint", "pos", "num", "bool", "str", "any"
STRIDE = "stride"   # 4..252, a multiple of 4


def IDX(name):
    return ("idx", name)


def ARR(elem, lo=0, hi=None):
    return ("arr", elem, lo, hi)


def OBJ(**props):
    return ("obj", props)


def ENUM(*values):
    return ("enum", values)


def RANGE(lo, hi, exclusive_lo=False):
    """A number in [lo, hi] (None: unbounded), (lo, hi] with exclusive_lo."""
    return ("range", lo, hi, exclusive_lo)


UNIT = RANGE(0, 1)


def _req(**props):  # keys given as name_ (trailing underscore) are required
    return {("!" + k[:-1] if k.endswith("_") else k): v for k, v in props.items()}


NUMS = lambda n, elem=NUM: ARR(elem, n, n)  # noqa: E731
TEXINFO = ("obj", _req(index_=IDX("textures"), texCoord=UINT, scale=NUM, strength=UNIT))
FILTERS = ENUM(9728, 9729, 9984, 9985, 9986, 9987)
WRAPS = ENUM(33071, 33648, 10497)
COMPONENT_TYPES = ENUM(5120, 5121, 5122, 5123, 5125, 5126)
SPARSE_PART = ("obj", _req(bufferView_=IDX("bufferViews"), byteOffset=UINT, componentType=ENUM(5121, 5123, 5125)))

CHANNEL = OBJ(**_req(sampler_=("local", "samplers"), target_=OBJ(**_req(
    node=IDX("nodes"), path_=ENUM("translation", "rotation", "scale", "weights")))))
ANIM_SAMPLER = OBJ(**_req(input_=IDX("accessors"), output_=IDX("accessors"),
                          interpolation=ENUM("LINEAR", "STEP", "CUBICSPLINE")))

SCHEMA: Dict[str, tuple] = {
    "asset": OBJ(**_req(version_=STR, minVersion=STR, generator=STR, copyright=STR)),
    "extensionsUsed": ARR(STR),
    "extensionsRequired": ARR(STR),
    "scene": IDX("scenes"),
    "buffers": ARR(OBJ(**_req(byteLength_=POS, uri=STR, name=STR))),
    "bufferViews": ARR(OBJ(**_req(buffer_=IDX("buffers"), byteOffset=UINT, byteLength_=POS, byteStride=STRIDE,
                                  target=ENUM(34962, 34963), name=STR))),
    "accessors": ARR(OBJ(**_req(bufferView=IDX("bufferViews"), byteOffset=UINT, componentType_=COMPONENT_TYPES,
                                normalized=BOOL, count_=POS,
                                type_=ENUM("SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"),
                                max=ARR(NUM, 1, 16), min=ARR(NUM, 1, 16), name=STR,
                                sparse=OBJ(**_req(count_=POS, indices_=SPARSE_PART,
                                                  values_=("obj", _req(bufferView_=IDX("bufferViews"),
                                                                       byteOffset=UINT))))))),
    "images": ARR(OBJ(**_req(uri=STR, mimeType=ENUM("image/png", "image/jpeg"), bufferView=IDX("bufferViews"),
                             name=STR))),
    "samplers": ARR(OBJ(magFilter=ENUM(9728, 9729), minFilter=FILTERS, wrapS=WRAPS, wrapT=WRAPS, name=STR)),
    "textures": ARR(OBJ(sampler=IDX("samplers"), source=IDX("images"), name=STR)),
    "materials": ARR(OBJ(name=STR, pbrMetallicRoughness=OBJ(
        baseColorFactor=NUMS(4, UNIT), baseColorTexture=TEXINFO, metallicFactor=UNIT, roughnessFactor=UNIT,
        metallicRoughnessTexture=TEXINFO), normalTexture=TEXINFO, occlusionTexture=TEXINFO,
        emissiveTexture=TEXINFO, emissiveFactor=NUMS(3, UNIT), alphaMode=ENUM("OPAQUE", "MASK", "BLEND"),
        alphaCutoff=RANGE(0, None), doubleSided=BOOL)),
    "meshes": ARR(OBJ(**_req(name=STR, weights=ARR(NUM), primitives_=ARR(OBJ(**_req(
        attributes_=("map", IDX("accessors")), indices=IDX("accessors"), material=IDX("materials"),
        mode=ENUM(0, 1, 2, 3, 4, 5, 6), targets=ARR(("map", IDX("accessors")), 1))), 1)))),
    "nodes": ARR(OBJ(camera=IDX("cameras"), children=ARR(IDX("nodes"), 1), skin=IDX("skins"),
                     matrix=NUMS(16), mesh=IDX("meshes"), rotation=NUMS(4), scale=NUMS(3),
                     translation=NUMS(3), weights=ARR(NUM, 1), name=STR)),
    "skins": ARR(OBJ(**_req(inverseBindMatrices=IDX("accessors"), skeleton=IDX("nodes"),
                            joints_=ARR(IDX("nodes"), 1), name=STR))),
    "animations": ARR(OBJ(**_req(name=STR, channels_=ARR(CHANNEL, 1), samplers_=ARR(ANIM_SAMPLER, 1)))),
    "cameras": ARR(OBJ(**_req(type_=ENUM("perspective", "orthographic"), name=STR,
                              perspective=OBJ(**_req(aspectRatio=RANGE(0, None, True), yfov_=RANGE(0, None, True),
                                                     zfar=RANGE(0, None, True), znear_=RANGE(0, None, True))),
                              orthographic=OBJ(**_req(xmag_=NUM, ymag_=NUM, zfar_=RANGE(0, None, True),
                                                      znear_=RANGE(0, None)))))),
    "scenes": ARR(OBJ(nodes=ARR(IDX("nodes"), 1), name=STR)),
}

# Extensions whose content fixel reads: their own schema.
EXTENSION_SCHEMA = {
    "KHR_texture_transform": OBJ(offset=NUMS(2), rotation=NUM, scale=NUMS(2), texCoord=UINT),
    "KHR_materials_unlit": OBJ(),
    "KHR_materials_emissive_strength": OBJ(emissiveStrength=RANGE(0, None)),
}

_TYPE_NAMES = {dict: "object", list: "array", str: "string", bool: "boolean", int: "integer",
               float: "number", type(None): "null"}


def _jtype(v) -> str:
    return _TYPE_NAMES.get(type(v), type(v).__name__)


class _Checker:
    def __init__(self, doc: dict):
        self.doc = doc

    def fail(self, path, msg):
        raise CheckError(f"{ptr(*path)}: {msg}")

    def value(self, v, spec, path, local=None):
        kind = spec if isinstance(spec, str) else spec[0]
        if kind == ANY:
            return
        if kind in (INT, UINT, POS, STRIDE, "idx", "local"):
            if isinstance(v, bool) or not (isinstance(v, int) or (isinstance(v, float) and v.is_integer())):
                self.fail(path, f"{_jtype(v)} {json.dumps(v)[:40]}, integer expected")
            v = int(v)
            if kind == UINT and v < 0 or kind == POS and v < 1:
                self.fail(path, f"{v} is out of range (at least {0 if kind == UINT else 1})")
            if kind == STRIDE and not (4 <= v <= 252 and v % 4 == 0):
                self.fail(path, f"{v} is not a byteStride (4..252, a multiple of 4)")
            if kind in ("idx", "local"):
                target = spec[1]
                n = len(local or []) if kind == "local" else len(self.doc.get(target) or [])
                what = {"meshes": "mesh"}.get(target, target[:-1])
                if not 0 <= v < n:
                    self.fail(path, f"{what} {v} does not exist (the file has {n})")
        elif kind == NUM:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                self.fail(path, f"{_jtype(v)} {json.dumps(v)[:40]}, number expected")
        elif kind == "range":
            _, lo, hi, open_lo = spec
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                self.fail(path, f"{_jtype(v)} {json.dumps(v)[:40]}, number expected")
            if (lo is not None and (v <= lo if open_lo else v < lo)) or (hi is not None and v > hi):
                want = f"{'(' if open_lo else '['}{lo}, {'inf)' if hi is None else f'{hi}]'}"
                self.fail(path, f"{v} is outside {want}")
        elif kind == BOOL:
            if not isinstance(v, bool):
                self.fail(path, f"{_jtype(v)}, boolean expected")
        elif kind == STR:
            if not isinstance(v, str):
                self.fail(path, f"{_jtype(v)}, string expected")
        elif kind == "enum":
            if isinstance(v, bool) or v not in spec[1]:
                self.fail(path, f"{json.dumps(v)[:40]} is not one of {', '.join(map(str, spec[1]))}")
        elif kind == "arr":
            _, elem, lo, hi = spec
            if not isinstance(v, list):
                self.fail(path, f"{_jtype(v)}, array expected")
            if len(v) < lo or (hi is not None and len(v) > hi):
                want = f"{lo}" if lo == hi else f"{lo}..{hi}" if hi is not None else f"at least {lo}"
                self.fail(path, f"{len(v)} items, {want} expected")
            for i, e in enumerate(v):
                self.value(e, elem, path + [i], local)
        elif kind == "map":
            if not isinstance(v, dict):
                self.fail(path, f"{_jtype(v)}, object expected")
            for k, e in v.items():
                self.value(e, spec[1], path + [k], local)
        elif kind == "obj":
            self.obj(v, spec[1], path, local)

    def obj(self, v, props, path, local=None):
        if not isinstance(v, dict):
            self.fail(path, f"{_jtype(v)}, object expected")
        for name, spec in props.items():
            if name.startswith("!") and name[1:] not in v:
                self.fail(path, f"required property {name[1:]} is missing")
        if isinstance(v.get("samplers"), list):  # an animation: its channels index these
            local = v["samplers"]
        for k, e in v.items():
            if k == "extensions":
                self.extensions(e, path + [k])
            elif k == "extras":
                continue
            else:
                spec = props.get(k, props.get("!" + k))
                if spec is not None:
                    self.value(e, spec, path + [k], local)

    def extensions(self, v, path):
        if not isinstance(v, dict):
            self.fail(path, f"{_jtype(v)}, object expected")
        for name, e in v.items():
            if not isinstance(e, dict):
                self.fail(path + [name], f"{_jtype(e)}, object expected (an extension is an object)")
            if name in EXTENSION_SCHEMA:
                self.value(e, EXTENSION_SCHEMA[name], path + [name])

    def run(self):
        self.obj(self.doc, {("!asset" if k == "asset" else k): s for k, s in SCHEMA.items()}, [])


def check_schema(doc: dict) -> None:
    """CheckError naming the JSON Pointer of the first value the glTF 2.0 schema refuses."""
    _Checker(doc).run()


# ---------------------------------------------------------------- container

@dataclass
class Container:
    doc: dict
    glb: bool
    bin_chunk: Optional[bytes]


def parse_container(data: bytes) -> Container:
    """The JSON document (and GLB BIN chunk); CheckError 'not a glTF or GLB file' otherwise.
    A GLB whose chunks are damaged is left to the importer, which names the damage."""
    if data[:4] == b"glTF":
        if not _glb_sound(data):
            return Container({}, True, None)
        jlen = struct.unpack_from("<I", data, 12)[0]
        raw = data[20:20 + jlen]
        at = 20 + jlen
        bin_chunk = None
        if at + 8 <= len(data) and data[at + 4:at + 8] == b"BIN\0":
            blen = struct.unpack_from("<I", data, at)[0]
            bin_chunk = data[at + 8:at + 8 + blen]
        doc = _parse_json(raw, glb=True)
        return Container(doc, True, bin_chunk)
    return Container(_parse_json(data, glb=False), False, None)


def _glb_sound(data: bytes) -> bool:
    """Header and chunk lengths consistent (the importer names what is not)."""
    if len(data) < 20:
        return False
    _, version, length, _, jtype = struct.unpack_from("<4sIIII", data, 0)
    at = 12
    while at + 8 <= len(data):
        at += 8 + struct.unpack_from("<I", data, at)[0]
    return version == 2 and length == len(data) and jtype == 0x4E4F534A and at == len(data)


def _parse_json(raw: bytes, glb: bool) -> dict:
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CheckError(f"{NOT_GLTF} (not UTF-8 JSON text: byte 0x{raw[exc.start]:02x} at {exc.start})") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        if glb or text.lstrip()[:1] == "{":
            raise CheckError(f"{NOT_GLTF} (invalid JSON at line {exc.lineno} column {exc.colno}: "
                             f"{exc.msg})") from None
        raise CheckError(f"{NOT_GLTF} (not JSON)") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("asset"), dict):
        raise CheckError(f"{NOT_GLTF} (no \"asset\" object: a glTF file has one)")
    return doc


# ---------------------------------------------------------------- URIs and images

def resolve_uri(uri: str, base_dir: str, where: str, allow_external: bool) -> str:
    """The file a relative URI names: percent-decoded, inside base_dir unless allowed."""
    parsed = urllib.parse.urlsplit(uri)
    external = None
    if parsed.scheme == "file":
        path = urllib.parse.unquote(parsed.path)
        external = "a file:// URI"
    elif parsed.scheme and len(parsed.scheme) > 1:
        raise CheckError(f"{where}: URI scheme {parsed.scheme}: is not supported (relative paths, "
                         f"file:// with --allow-external-uris, and data: are)")
    else:
        path = urllib.parse.unquote(uri)
        if os.path.isabs(path) or parsed.scheme:
            external = "an absolute path"
        else:
            path = os.path.join(base_dir, path)
    real, root = os.path.realpath(path), os.path.realpath(base_dir)
    if external is None and os.path.commonpath([real, root]) != root:
        external = "a path outside the model's folder"
    if external and not allow_external:
        raise CheckError(f"{where}: {uri!r} is {external}; refused (--allow-external-uris allows it)")
    return path


def image_size(data: bytes):
    """(width, height) from a PNG IHDR or a JPEG SOF marker, without decoding; None if the
    bytes are neither."""
    if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR" and len(data) >= 24:
        return struct.unpack_from(">II", data, 16)
    if data[:2] != b"\xff\xd8":
        return None
    at = 2
    while at + 4 <= len(data):
        if data[at] != 0xFF:
            return None
        marker = data[at + 1]
        if marker == 0xFF:            # fill byte
            at += 1
            continue
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            at += 2
            continue
        length = struct.unpack_from(">H", data, at + 2)[0]
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            if at + 9 > len(data):
                return None
            h, w = struct.unpack_from(">HH", data, at + 5)
            return (w, h)
        at += 2 + length
    return None


def _data_uri(uri: str, where: str) -> bytes:
    head, _, payload = uri.partition(",")
    if ";base64" not in head:
        return urllib.parse.unquote_to_bytes(payload)
    try:
        return base64.b64decode(payload, validate=False)
    except ValueError:
        raise CheckError(f"{where}: data URI is not valid base64") from None


@dataclass
class Prepared:
    data: bytes            # what the importer reads
    doc: dict              # the parsed glTF JSON (as in the file)
    image_sizes: List[Optional[tuple]]


def prepare(path: str, data: bytes, allow_external: bool = False,
            max_image_pixels: int = DEFAULT_MAX_IMAGE_PIXELS) -> Prepared:
    base_dir = os.path.dirname(os.path.abspath(path))
    c = parse_container(data)
    if not c.doc:
        return Prepared(data, {}, [])
    check_schema(c.doc)
    doc = json.loads(json.dumps(c.doc))  # the copy whose URIs may be rewritten
    inlined = False
    buffers: Dict[int, Optional[bytes]] = {}

    def read_file(file, where, kind):
        if not os.path.isfile(file):
            raise CheckError(f"{where}: {kind} file {os.path.basename(file)} not found")
        with open(file, "rb") as fh:
            return fh.read()

    def resource(i, kind, obj):
        nonlocal inlined
        where = ptr(kind + "s", i, "uri")
        uri = obj.get("uri")
        if uri is None:
            return None
        if uri.startswith("data:"):
            return _data_uri(uri, where)
        blob = read_file(resolve_uri(uri, base_dir, where, allow_external), where, kind)
        # Inlined: the importer reads exactly the bytes checked here and never the disk.
        mime = "application/octet-stream" if kind == "buffer" else obj.get("mimeType", "image/png")
        obj["uri"] = f"data:{mime};base64," + base64.b64encode(blob).decode("ascii")
        inlined = True
        return blob

    for i, b in enumerate(doc.get("buffers", [])):
        buffers[i] = c.bin_chunk if (i == 0 and c.glb and "uri" not in b) else resource(i, "buffer", b)
    sizes = []
    for i, im in enumerate(doc.get("images", [])):
        where = ptr("images", i)
        if "bufferView" in im:
            bv = doc["bufferViews"][im["bufferView"]]
            buf = buffers.get(bv["buffer"])
            off = bv.get("byteOffset", 0)
            blob = buf[off:off + bv["byteLength"]] if buf is not None else b""
        elif "uri" in im:
            blob = resource(i, "image", im)
        else:
            raise CheckError(f"{where}: has neither uri nor bufferView")
        size = image_size(blob)
        if size is None:
            raise CheckError(f"{where}: corrupt or not a PNG/JPEG image ({len(blob)} bytes)")
        if size[0] * size[1] > max_image_pixels:
            raise CheckError(f"{where}: {size[0]}x{size[1]} = {size[0] * size[1]} pixels, more than "
                             f"--max-image-pixels {max_image_pixels}; refused before decoding")
        sizes.append(size)
    if inlined:
        text = json.dumps(doc).encode("utf-8")
        if c.glb:
            text += b" " * (-len(text) % 4)
            chunks = struct.pack("<I4s", len(text), b"JSON") + text
            if c.bin_chunk is not None:
                binp = c.bin_chunk + b"\0" * (-len(c.bin_chunk) % 4)
                chunks += struct.pack("<I4s", len(binp), b"BIN\0") + binp
            data = struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks
        else:
            data = text
    return Prepared(data, c.doc, sizes)
