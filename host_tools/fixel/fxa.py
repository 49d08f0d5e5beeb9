"""The .fxa container (docs/asset-format.md): writer and reader.

The container is the part every .fxa user shares: the 32-byte header, the section table,
16-byte section alignment, 4-byte alignment inside blobs, and the CRC-32. The record layouts
of section 2 of the spec are here too (RECORDS), as struct formats, so that the baker packs
and the inspector unpacks exactly the bytes the board's loader (fx_asset.c) reads.

Writing:
    w = FxaWriter()
    name = w.string("cube")                      # offset into STRS
    pos = w.blob("VTXD", positions_bytes)        # 4-aligned offset into VTXD
    w.records("MESH", [dict(name=name, first_prim=0, prim_count=1, ...)])
    data = w.build()                             # bytes, CRC filled in

Reading:
    f = read_fxa(data)                           # FxaError on a malformed container
    f.sections["MESH"].data, f.records("MESH"), f.string(offset)
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

MAGIC = b"FXAS"
VERSION_MAJOR = 1
VERSION_MINOR = 1                 # the newest minor this module writes (when the data needs it)
HEADER_SIZE = 32
ENTRY_SIZE = 24
SECTION_ALIGN = 16
BLOB_ALIGN = 4
MAX_SECTIONS = 64
FLAG_REQUIRED = 1

NONE16 = 0xFFFF
NONE32 = 0xFFFFFFFF

HEADER_FMT = "<4sHHIIHHHHII"      # magic, major, minor, crc, total, hsize, count, esize, flags, r0, r1
ENTRY_FMT = "<4sIIIHHHH"          # type, offset, size, count, item_size, align, flags, reserved
assert struct.calcsize(HEADER_FMT) == HEADER_SIZE
assert struct.calcsize(ENTRY_FMT) == ENTRY_SIZE

BLOB_TYPES = ("STRS", "VTXD", "IMGD", "ANMD")

# Enumerations (the same numbers as fixel/fx_asset.h).
MODE_POINTS, MODE_LINES, MODE_LINE_LOOP, MODE_LINE_STRIP = 0, 1, 2, 3
MODE_TRIANGLES, MODE_TRIANGLE_STRIP, MODE_TRIANGLE_FAN = 4, 5, 6
ATTR_POSITION, ATTR_NORMAL, ATTR_NORMAL_OCT, ATTR_UV0 = 0x01, 0x02, 0x04, 0x08
ATTR_COLOR0, ATTR_JOINTS0, ATTR_WEIGHTS0 = 0x10, 0x20, 0x40
ALPHA_OPAQUE, ALPHA_MASK, ALPHA_BLEND = 0, 1, 2
MATERIAL_DOUBLE_SIDED, MATERIAL_UNLIT = 0x01, 0x02
WRAP_REPEAT, WRAP_CLAMP, WRAP_MIRROR = 0, 1, 2
FILTER_NEAREST, FILTER_LINEAR = 0, 1
FILTER_NEAREST_MIPMAP_NEAREST, FILTER_LINEAR_MIPMAP_NEAREST = 2, 3
FILTER_NEAREST_MIPMAP_LINEAR, FILTER_LINEAR_MIPMAP_LINEAR = 4, 5
TEX_RGB565, TEX_ARGB1555, TEX_ARGB4444, TEX_L8, TEX_I8, TEX_I4 = 1, 2, 3, 4, 5, 6
TEX_FORMAT_NAMES = {1: "RGB565", 2: "ARGB1555", 3: "ARGB4444", 4: "L8", 5: "I8", 6: "I4"}
TEX_MAX_LOG2 = 10
TEX_MAX_LEVELS = 11
CMAP_LIGHT, CMAP_FOG = 0, 1
BLEND_ALPHA, BLEND_ADDITIVE = 0, 1
PATH_TRANSLATION, PATH_ROTATION, PATH_SCALE, PATH_WEIGHTS = 0, 1, 2, 3
INTERP_STEP, INTERP_LINEAR, INTERP_CUBICSPLINE = 0, 1, 2
CAMERA_PERSPECTIVE, CAMERA_ORTHOGRAPHIC = 0, 1


def _slot(prefix: str) -> List[Tuple[str, str]]:
    return [(prefix + "texture", "H"), (prefix + "texcoord", "B"), (prefix + "wrap", "B"),
            (prefix + "mag_filter", "B"), (prefix + "min_filter", "B"), (prefix + "slot_reserved", "H")]


# Record layouts of spec section 2: (field, struct code). "3i" is a tuple of 3 int32.
# Every field not given to FxaWriter.records() is written as its default (reserved: 0).
RECORDS: Dict[str, List[Tuple[str, str]]] = {
    "MESH": [("name", "I"), ("first_prim", "H"), ("prim_count", "H"), ("pos_offset", "3i"),
             ("pos_scale", "3i"), ("uv_offset", "2i"), ("uv_scale", "2i"), ("bounds_min", "3i"),
             ("bounds_max", "3i"), ("flags", "I"), ("reserved", "I")],
    "PRIM": [("mode", "B"), ("index_size", "B"), ("attributes", "H"), ("material", "H"),
             ("reserved", "H"), ("vertex_count", "I"), ("index_count", "I"), ("positions", "I"),
             ("normals", "I"), ("uv0", "I"), ("colors0", "I"), ("joints0", "I"), ("weights0", "I"),
             ("indices", "I"), ("first_target", "H"), ("target_count", "H")],
    "MRPH": [("name", "I"), ("default_weight", "i"), ("positions", "I"), ("normals", "I"),
             ("delta_scale", "3i")],
    "MATL": [("name", "I"), ("base_color", "4B")] + _slot("base_") + _slot("emissive_") +
            _slot("normal_") +
            [("emissive", "3B"), ("alpha_mode", "B"), ("alpha_cutoff", "B"), ("flags", "B"),
             ("metallic", "B"), ("roughness", "B"), ("colormap", "H"), ("blend_table", "H"),
             ("reserved", "I")],
    "TEXR": [("name", "I"), ("format", "B"), ("log2_width", "B"), ("log2_height", "B"),
             ("level_count", "B"), ("palette", "H"), ("flags", "H"), ("levels", "11I")],
    "PALT": [("name", "I"), ("count", "H"), ("reserved", "H"), ("entries", "I")],
    "CMAP": [("name", "I"), ("palette", "H"), ("rows", "H"), ("data", "I"), ("kind", "B"),
             ("fog_rgb", "3B")],
    "BLND": [("palette", "H"), ("kind", "B"), ("alpha", "B"), ("data", "I"), ("name", "I")],
    "NODE": [("name", "I"), ("parent", "H"), ("mesh", "H"), ("skin", "H"), ("camera", "H"),
             ("translation", "3i"), ("rotation", "4i"), ("scale", "3i"), ("reserved", "I")],
    "SKIN": [("name", "I"), ("joint_count", "H"), ("skeleton", "H"), ("joints", "I"),
             ("inverse_bind", "I")],
    "ANIM": [("name", "I"), ("first_channel", "H"), ("channel_count", "H"),
             ("first_sampler", "H"), ("sampler_count", "H"), ("duration", "i")],
    "CHAN": [("node", "H"), ("path", "B"), ("reserved", "B"), ("sampler", "H"), ("reserved2", "H")],
    "SAMP": [("interpolation", "B"), ("components", "B"), ("reserved", "H"), ("key_count", "I"),
             ("times", "I"), ("values", "I")],
    "CAMR": [("name", "I"), ("type", "B"), ("reserved", "3B"), ("yfov", "i"), ("aspect", "i"),
             ("znear", "i"), ("zfar", "i")],
}

# Fields appended in .fxa 1.1 (spec 6: item_size grows; a 1.0 reader skips them by the stride).
# A record section is written with them only when one of its records needs them, and the file
# is 1.1 only then (the lowest version that expresses the data).
MATL_SLOTS = ("base", "emissive", "normal", "occlusion", "metallic_roughness")  # uv1/transform bits
RECORDS_1_1: Dict[str, List[Tuple[str, str]]] = {
    "PRIM": [("uv1", "I")],
    "MATL": _slot("occlusion_") + _slot("metallic_roughness_") +
            [("uv1_slots", "B"), ("transform_slots", "B"), ("occlusion_strength", "B"),
             ("reserved_1_1", "B"), ("normal_scale", "i"), ("transforms", "25i")],
}
UV_TRANSFORM_IDENTITY = (0, 0, 0, 65536, 65536)   # offset u, v; rotation; scale u, v (fx32)

# Fields whose absence means NONE rather than 0.
_NONE_DEFAULTS = {
    "name", "material", "texture", "base_texture", "emissive_texture", "normal_texture",
    "palette", "colormap", "blend_table", "parent", "mesh", "skin", "camera", "skeleton",
    "normals", "uv0", "uv1", "colors0", "joints0", "weights0", "indices", "positions", "inverse_bind",
}
RECORD_SIZES = {}
RECORD_SIZES_1_1 = {}
_RECORD_STRUCTS = {}
_RECORD_STRUCTS_1_1 = {}


def _count(code: str) -> int:
    return int(code[:-1]) if len(code) > 1 else 1


for _t, _fields in RECORDS.items():
    _fmt = "<" + "".join(code for _, code in _fields)
    _RECORD_STRUCTS[_t] = struct.Struct(_fmt)
    RECORD_SIZES[_t] = _RECORD_STRUCTS[_t].size
for _t, _fields in RECORDS_1_1.items():
    _RECORD_STRUCTS_1_1[_t] = struct.Struct(_RECORD_STRUCTS[_t].format + "".join(c for _, c in _fields))
    RECORD_SIZES_1_1[_t] = _RECORD_STRUCTS_1_1[_t].size
assert RECORD_SIZES_1_1 == {"PRIM": 52, "MATL": 172}, RECORD_SIZES_1_1
assert RECORD_SIZES == {"MESH": 80, "PRIM": 48, "MRPH": 28, "MATL": 48, "TEXR": 56, "PALT": 12,
                        "CMAP": 16, "BLND": 12, "NODE": 56, "SKIN": 16, "ANIM": 16, "CHAN": 8,
                        "SAMP": 16, "CAMR": 24}, RECORD_SIZES


class FxaError(ValueError):
    """A malformed .fxa container (the message says what is wrong)."""


def crc32(data: bytes) -> int:
    """The .fxa checksum of a whole file image: bytes [0, 8) and [12, total)."""
    total = struct.unpack_from("<I", data, 12)[0] if len(data) >= 16 else len(data)
    return zlib.crc32(data[12:total], zlib.crc32(data[0:8])) & 0xFFFFFFFF


# Defaults that are not 0 / NONE: scales of 1 step, the identity transform.
_SPECIAL_DEFAULTS = {
    ("MESH", "pos_scale"): (1, 1, 1), ("MESH", "uv_scale"): (1, 1),
    ("MRPH", "delta_scale"): (1, 1, 1), ("NODE", "rotation"): (0, 0, 0, 65536),
    ("NODE", "scale"): (65536, 65536, 65536), ("PRIM", "mode"): MODE_TRIANGLES,
    ("PRIM", "attributes"): ATTR_POSITION, ("PRIM", "first_target"): 0,
    ("MATL", "base_color"): (255, 255, 255, 255), ("MATL", "alpha_cutoff"): 128,
    ("MATL", "roughness"): 255, ("MATL", "metallic"): 255,
    ("MATL", "occlusion_strength"): 255, ("MATL", "normal_scale"): 65536,
    ("MATL", "transforms"): UV_TRANSFORM_IDENTITY * 5,
}


def _default(name: str, code: str, rtype: str = ""):
    if (rtype, name) in _SPECIAL_DEFAULTS:
        return _SPECIAL_DEFAULTS[(rtype, name)]
    n = _count(code)
    if name.endswith("_slot_reserved") or name.startswith("reserved"):
        v = 0
    elif name in _NONE_DEFAULTS or name.endswith("texture"):
        v = NONE16 if code[-1] == "H" else NONE32
    else:
        v = 0
    return (v,) * n if n > 1 else v


def _fields(rtype: str, v11: bool) -> List[Tuple[str, str]]:
    return RECORDS[rtype] + (RECORDS_1_1.get(rtype, []) if v11 else [])


def needs_1_1(rtype: str, values: dict) -> bool:
    """Whether a record holds a 1.1 field with other than its default value."""
    return any(name in values and _default(name, code, rtype) != (tuple(values[name]) if _count(code) > 1
                                                                  else values[name])
               for name, code in RECORDS_1_1.get(rtype, []))


def pack_record(rtype: str, values: dict, v11: bool = False) -> bytes:
    """One record of type rtype from a dict of its fields (missing ones take defaults); with
    v11 in the 1.1 layout (the 1.0 fields, then RECORDS_1_1's)."""
    fields = _fields(rtype, v11 or needs_1_1(rtype, values))
    unknown = set(values) - {name for name, _ in _fields(rtype, True)}
    if unknown:
        raise FxaError(f"{rtype}: unknown record field(s) {sorted(unknown)}")
    flat = []
    for name, code in fields:
        v = values.get(name, _default(name, code, rtype))
        n = _count(code)
        if n > 1:
            v = tuple(v)
            if len(v) != n:
                raise FxaError(f"{rtype}.{name}: {n} values expected, got {len(v)}")
            flat.extend(v)
        else:
            flat.append(v)
    try:
        return struct.pack("<" + "".join(c for _, c in fields), *flat)
    except struct.error as exc:
        raise FxaError(f"{rtype}: {exc}") from None


def unpack_record(rtype: str, data: bytes, offset: int = 0, item_size: int = 0) -> dict:
    """The fields of one record (arrays as tuples); the 1.1 fields are read when item_size
    holds them, and are their defaults otherwise (a 1.0 file)."""
    v11 = rtype in RECORDS_1_1 and item_size >= RECORD_SIZES_1_1[rtype]
    raw = (_RECORD_STRUCTS_1_1 if v11 else _RECORD_STRUCTS)[rtype].unpack_from(data, offset)
    out, i = {}, 0
    for name, code in _fields(rtype, v11):
        n = _count(code)
        out[name] = raw[i] if n == 1 else tuple(raw[i:i + n])
        i += n
    for name, code in ([] if v11 else RECORDS_1_1.get(rtype, [])):
        out[name] = _default(name, code, rtype)
    return out


def align_up(n: int, a: int) -> int:
    return (n + a - 1) // a * a


@dataclass
class Section:
    type: str
    data: bytes
    count: int
    item_size: int
    align: int = SECTION_ALIGN
    flags: int = 0
    offset: int = 0  # set by the reader / build()


class FxaWriter:
    """Collects sections and writes a complete .fxa image (spec sections 1-2)."""

    def __init__(self, version: Optional[Tuple[int, int]] = None):
        self.version = version      # None: the lowest that expresses the records (1.0 or 1.1)
        self._blobs: Dict[str, bytearray] = {}
        self._strings: Dict[str, int] = {}
        self._sections: Dict[str, Section] = {}

    def string(self, text: Optional[str]) -> int:
        """The STRS offset of text (stored once), or NONE32 for None."""
        if text is None:
            return NONE32
        strs = self._blobs.setdefault("STRS", bytearray(b"\0"))
        if text not in self._strings:
            raw = text.encode("utf-8")
            if b"\0" in raw:
                raise FxaError(f"name {text!r} contains a NUL character")
            self._strings[text] = len(strs) if raw else 0
            if raw:
                strs += raw + b"\0"
        return self._strings[text]

    def blob(self, btype: str, data: bytes, align: int = BLOB_ALIGN) -> int:
        """Appends data to blob section btype (VTXD, IMGD, ANMD) at an aligned offset."""
        if btype not in ("VTXD", "IMGD", "ANMD"):
            raise FxaError(f"{btype} is not a data blob section")
        buf = self._blobs.setdefault(btype, bytearray())
        buf += b"\0" * (align_up(len(buf), align) - len(buf))
        offset = len(buf)
        buf += bytes(data)
        return offset

    def blob_size(self, btype: str) -> int:
        return len(self._blobs.get(btype, b""))

    def records(self, rtype: str, items: Iterable[dict]) -> int:
        """Sets section rtype to these records; returns the count."""
        items = list(items)
        v11 = any(needs_1_1(rtype, it) for it in items)
        packed = [pack_record(rtype, it, v11) for it in items]
        size = (RECORD_SIZES_1_1 if v11 else RECORD_SIZES)[rtype]
        self._sections[rtype] = Section(rtype, b"".join(packed), len(packed), size)
        return len(packed)

    def raw_section(self, stype: str, data: bytes, count: int, item_size: int,
                    flags: int = 0, align: int = SECTION_ALIGN) -> None:
        """Any section, as given (for extensions and for tests of the readers)."""
        self._sections[stype] = Section(stype, bytes(data), count, item_size, align, flags)

    def sections(self) -> List[Section]:
        out = [Section(t, bytes(b), len(b), 1) for t, b in self._blobs.items() if b]
        order = {t: i for i, t in enumerate(BLOB_TYPES + tuple(RECORDS))}
        out += list(self._sections.values())
        return sorted(out, key=lambda s: order.get(s.type, len(order)))

    def build(self) -> bytes:
        version = self.version
        if version is None:
            v11 = any(s.type in RECORDS_1_1 and s.item_size >= RECORD_SIZES_1_1[s.type]
                      for s in self._sections.values())
            version = (VERSION_MAJOR, 1 if v11 else 0)
        return build_fxa(self.sections(), version)


def build_fxa(sections: Sequence[Section], version=(VERSION_MAJOR, 0)) -> bytes:
    """Lays out sections after the header and table, each aligned, and fills in the CRC."""
    if len(sections) > MAX_SECTIONS:
        raise FxaError(f"{len(sections)} sections (at most {MAX_SECTIONS})")
    pos = HEADER_SIZE + ENTRY_SIZE * len(sections)
    table, body = bytearray(), bytearray()
    for s in sections:
        if len(s.type.encode("ascii")) != 4:
            raise FxaError(f"section type {s.type!r} is not a fourcc")
        pos = align_up(pos, s.align)
        s.offset = pos
        table += struct.pack(ENTRY_FMT, s.type.encode("ascii"), pos, len(s.data), s.count,
                             s.item_size, s.align, s.flags, 0)
        body_start = HEADER_SIZE + ENTRY_SIZE * len(sections)
        body += b"\0" * (pos - body_start - len(body))
        body += s.data
        pos += len(s.data)
    total = HEADER_SIZE + len(table) + len(body)
    if total > 0xFFFFFFFF:
        raise FxaError(f"the asset is {total} bytes (at most 4 GiB)")
    header = struct.pack(HEADER_FMT, MAGIC, version[0], version[1], 0, total, HEADER_SIZE,
                         len(sections), ENTRY_SIZE, 0, 0, 0)
    image = bytearray(header + table + body)
    struct.pack_into("<I", image, 8, crc32(bytes(image)))
    return bytes(image)


@dataclass
class FxaFile:
    version: Tuple[int, int]
    total_size: int
    crc: int
    sections: Dict[str, Section] = field(default_factory=dict)
    order: List[str] = field(default_factory=list)

    def records(self, rtype: str) -> List[dict]:
        s = self.sections.get(rtype)
        if s is None:
            return []
        return [unpack_record(rtype, s.data, i * s.item_size, s.item_size) for i in range(s.count)]

    def count(self, rtype: str) -> int:
        s = self.sections.get(rtype)
        return s.count if s else 0

    def blob(self, btype: str) -> bytes:
        s = self.sections.get(btype)
        return s.data if s else b""

    def string(self, offset: int) -> Optional[str]:
        if offset == NONE32:
            return None
        strs = self.blob("STRS")
        end = strs.find(b"\0", offset)
        if offset >= len(strs) or end < 0:
            raise FxaError(f"name offset {offset} outside the string table")
        return strs[offset:end].decode("utf-8", "replace")


def read_fxa(data: bytes, check_crc: bool = True) -> FxaFile:
    """Parses the container (header, table, CRC, section bounds and record sizes).

    Record contents are not cross-checked here: that is the board loader's job
    (fixel-asset-check runs it); this reader is for tools that show what a file holds.
    """
    data = bytes(data)
    if len(data) < HEADER_SIZE:
        raise FxaError(f"truncated: {len(data)} bytes, the header alone is {HEADER_SIZE}")
    magic, major, minor, crc, total, hsize, count, esize, _flags, _r0, _r1 = \
        struct.unpack_from(HEADER_FMT, data, 0)
    if magic != MAGIC:
        raise FxaError("not an .fxa file (bad magic)")
    if major != VERSION_MAJOR:
        raise FxaError(f"unsupported version {major}.{minor} (this reader knows {VERSION_MAJOR}.x)")
    table_end = hsize + count * esize
    if hsize < HEADER_SIZE or hsize % 4 or esize < ENTRY_SIZE or esize % 4 or \
            count > MAX_SECTIONS or total < table_end:
        raise FxaError("inconsistent header fields")
    if total > len(data):
        raise FxaError(f"truncated: the header says {total} bytes, the file has {len(data)}")
    if check_crc and crc32(data) != crc:
        raise FxaError(f"CRC mismatch (stored 0x{crc:08x}, computed 0x{crc32(data):08x})")
    out = FxaFile((major, minor), total, crc)
    for i in range(count):
        raw_type, off, size, n, item, align, sflags, _ = struct.unpack_from(ENTRY_FMT, data, hsize + i * esize)
        stype = raw_type.decode("latin-1")
        if off < table_end or off > total or size > total - off:
            raise FxaError(f"section {stype}: bytes {off}..{off + size} outside the file")
        if align < SECTION_ALIGN or align & (align - 1) or off % align:
            raise FxaError(f"section {stype}: misaligned (offset {off}, align {align})")
        if n * item != size:
            raise FxaError(f"section {stype}: size {size} != {n} x {item}")
        if stype in out.sections:
            raise FxaError(f"section {stype} appears twice")
        if stype in RECORDS and item < RECORD_SIZES[stype]:
            raise FxaError(f"section {stype}: records of {item} bytes, at least {RECORD_SIZES[stype]} expected")
        out.sections[stype] = Section(stype, data[off:off + size], n, item, align, sflags, off)
        out.order.append(stype)
    return out


def c_identifier(path_stem: str) -> str:
    """The C name of an asset header (spec section 5): [A-Za-z0-9_], not starting with a digit."""
    ident = "".join(ch if ch.isascii() and (ch.isalnum() or ch == "_") else "_" for ch in path_stem)
    if not ident or ident[0].isdigit():
        ident = "_" + ident
    return ident


def to_c_header(data: bytes, stem: str, source: str = "") -> str:
    """The C header output of `fixel convert -o NAME.h` (spec section 5)."""
    ident = c_identifier(stem)
    lower, upper = ident.lower(), ident.upper()
    crc = struct.unpack_from("<I", data, 8)[0] if len(data) >= 12 else 0
    ver = struct.unpack_from("<HH", data, 4) if len(data) >= 8 else (0, 0)
    lines = [f"/* generated by fixel convert{' from ' + source if source else ''}; "
             f".fxa {ver[0]}.{ver[1]}, {len(data)} bytes, CRC-32 0x{crc:08x} */",
             f"#ifndef FXA_{upper}_H", f"#define FXA_{upper}_H", "#include <stdint.h>",
             f"#define FXA_{upper}_SIZE {len(data)}u",
             f"__attribute__((aligned(16))) const uint8_t fxa_{lower}[FXA_{upper}_SIZE] = {{"]
    hexes = [f"0x{b:02x}" for b in range(256)]  # one lookup per byte: MB-sized assets in ~1 s
    for i in range(0, len(data), 16):
        lines.append("    " + ", ".join(map(hexes.__getitem__, data[i:i + 16])) + ",")
    lines += ["};", f"#endif /* FXA_{upper}_H */", ""]
    return "\n".join(lines)


# ---- figures for `fixel inspect` (spec section 4) ----------------------------------------

BOARD_SIZEOF_ASSET = 232      # sizeof(fx_asset) with 32-bit pointers (Cortex-M)
SIZEOF_MAT4 = 64              # fx_mat4
SIZEOF_POSE = 40              # TRS of one node
SIZEOF_CACHE_SLOT = 48        # fx_pipeline_vertex
RECORD_SECTION_NAMES = {
    "MESH": "meshes", "PRIM": "primitives", "MRPH": "morph_targets", "MATL": "materials",
    "TEXR": "textures", "PALT": "palettes", "CMAP": "colormaps", "BLND": "blend_tables",
    "NODE": "nodes", "SKIN": "skins", "ANIM": "animations", "CHAN": "channels",
    "SAMP": "samplers", "CAMR": "cameras",
}


def triangles_of(prim: dict) -> int:
    """Triangles a PRIM record draws (0 for points and lines)."""
    n = prim["index_count"] if prim["index_size"] else prim["vertex_count"]
    if prim["mode"] == MODE_TRIANGLES:
        return n // 3
    if prim["mode"] in (MODE_TRIANGLE_STRIP, MODE_TRIANGLE_FAN):
        return max(0, n - 2)
    return 0


def ram_bytes(f: "FxaFile", cache_slots: Optional[int] = None,
              sizeof_asset: int = BOARD_SIZEOF_ASSET) -> int:
    """The RAM the renderer needs for this model (spec section 4; fx_asset_ram_bytes in C).

    cache_slots defaults to min(largest vertex count, 256), as `fixel inspect` reports it."""
    prims = f.records("PRIM")
    if cache_slots is None:
        cache_slots = min(max([p["vertex_count"] for p in prims] or [0]), 256)
    nodes = f.count("NODE")
    joints = max([s["joint_count"] for s in f.records("SKIN")] or [0])
    pose = nodes * SIZEOF_POSE if f.count("ANIM") else 0
    return sizeof_asset + nodes * SIZEOF_MAT4 + pose + joints * SIZEOF_MAT4 + \
        cache_slots * SIZEOF_CACHE_SLOT


def summarize(f: "FxaFile") -> dict:
    """The figures of `fixel inspect --json` for an .fxa file."""
    prims = f.records("PRIM")
    textures = [dict(index=i, name=f.string(t["name"]), width=1 << t["log2_width"],
                     height=1 << t["log2_height"], levels=t["level_count"],
                     format=TEX_FORMAT_NAMES.get(t["format"], str(t["format"])))
                for i, t in enumerate(f.records("TEXR"))]
    out = {name: f.count(t) for t, name in RECORD_SECTION_NAMES.items()}
    out.update(
        version=f"{f.version[0]}.{f.version[1]}",
        size=f.total_size,
        triangles=sum(triangles_of(p) for p in prims),
        vertices=sum(p["vertex_count"] for p in prims),
        joints=sum(s["joint_count"] for s in f.records("SKIN")),
        texture_list=textures,
        section_bytes={t: len(s.data) for t, s in f.sections.items()},
        ram=ram_bytes(f),
    )
    return out
