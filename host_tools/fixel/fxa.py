"""The .fxa container (docs/asset-format.md): writer and reader.

The container is the part every .fxa user shares: the 32-byte header, the section table,
16-byte section alignment, 4-byte alignment inside blobs, and the CRC-32. The layouts of the
header, the table entry and every record of section 2 are not written here: they are the
table of fxa_layout.py, from which the board loader's offsets (fx_asset_layout.h) are
generated too; this module turns them into struct formats (RECORDS) and defaults, so that
the baker packs and the inspector unpacks exactly the bytes the board's loader reads.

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

from . import fxa_layout as layout

# Everything about the layout comes from fxa_layout.py, the table the C loader's offsets are
# generated from too; here it only becomes struct formats and Python names.
MAGIC = layout.MAGIC
VERSION_MAJOR = layout.VERSION_MAJOR
VERSION_MINOR = layout.VERSION_MINOR
HEADER_SIZE = layout.HEADER.min_size
ENTRY_SIZE = layout.ENTRY.min_size
SECTION_ALIGN = layout.CONSTANTS["SECTION_MIN_ALIGN"]
SECTION_MAX_ALIGN = layout.CONSTANTS["SECTION_MAX_ALIGN"]
BLOB_ALIGN = layout.CONSTANTS["BLOB_ALIGN"]
MAX_SECTIONS = layout.CONSTANTS["MAX_SECTIONS"]
FLAG_REQUIRED = layout.CONSTANTS["SECTION_FLAG_REQUIRED"]
TEX_MAX_LOG2 = layout.CONSTANTS["TEX_MAX_LOG2"]
TEX_MAX_LEVELS = layout.field_of("TEXR", "levels").count

NONE16 = 0xFFFF
NONE32 = 0xFFFFFFFF

BLOB_TYPES = layout.BLOB_TYPES

# The enumerations as module constants, <ENUM>_<MEMBER> (MODE_TRIANGLES, TEX_RGB565, ...:
# the numbers of fixel/fx_asset.h); fx_asset_status as STATUS_NAMES {code: "FX_ASSET_ERR_..."}.
for _enum, _members in layout.ENUMS.items():
    if _enum != "STATUS":
        globals().update({f"{_enum}_{k}": v for k, v in _members.items()})
STATUS_NAMES = {v: "FX_ASSET_" + k for k, v in layout.ENUMS["STATUS"].items()}
TEX_FORMAT_NAMES = {v: k for k, v in layout.ENUMS["TEX"].items()}


class _Packer:
    """One record's flattened fields and struct formats: the whole record as written, and
    for reading a shorter stride (an older minor version) the fields that fit in it."""

    def __init__(self, rec: layout.Record):
        self.rec = rec
        self.fields = layout.flat_fields(rec)
        self.sizes = [rec.end(m) for m in range(VERSION_MINOR + 1)]  # by minor version
        self.names = [f.name for f in self.fields]
        # (name, values it unpacks to: 1 for a scalar or fourcc, else the array length)
        self.shape = [(f.name, 1 if f.count == 1 or f.fourcc else f.count) for f in self.fields]
        self.defaults = [layout.default_value(f) for f in self.fields]
        self.struct = struct.Struct("<" + "".join(layout.struct_code(f) for f in self.fields))
        self.size = rec.size
        assert self.struct.size == self.size, rec.key
        self._prefix: Dict[int, Tuple[struct.Struct, int]] = {}

    def prefix(self, item_size: int) -> Tuple[struct.Struct, int]:
        """The struct of the fields wholly inside item_size bytes, and how many they are."""
        if item_size not in self._prefix:
            n = sum(1 for f in self.fields if f.offset + layout.field_size(f) <= item_size)
            fmt = "<" + "".join(layout.struct_code(f) for f in self.fields[:n])
            self._prefix[item_size] = (struct.Struct(fmt), n)
        return self._prefix[item_size]


_PACKERS: Dict[str, _Packer] = {r.key: _Packer(r) for r in layout.ALL_RECORDS}
# Record layouts of spec section 2: {fourcc: [(field, struct code)]}, nested slots flattened.
RECORDS: Dict[str, List[Tuple[str, str]]] = {
    t: [(f.name, layout.struct_code(f)) for f in _PACKERS[t].fields] for t in layout.RECORDS}
RECORD_SIZES = {t: r.min_size for t, r in layout.RECORDS.items()}  # 1.0
# The sizes of 1.1 of the records that 1.1 extends (what a reader needs to see the new fields).
RECORD_SIZES_1_1 = {t: r.end(1) for t, r in layout.RECORDS.items()
                    if any(f.since == 1 for f in r.fields)}
MIN_RECORD_SIZES = RECORD_SIZES
# Material texture slots in record order (bit k of uv1_slots / transform_slots is slot k).
MATL_SLOTS = tuple(f.name[:-len("_texture")] for f in layout.RECORDS["MATL"].fields
                   if f.type == "slot")
UV_TRANSFORM_IDENTITY = layout.UV_TRANSFORM_IDENTITY


class FxaError(ValueError):
    """A malformed .fxa container (the message says what is wrong)."""


def crc32(data: bytes) -> int:
    """The .fxa checksum of a whole file image: bytes [0, 8) and [12, total)."""
    at, t = layout.offset_of("HEADER", "crc32"), layout.offset_of("HEADER", "total_size")
    total = struct.unpack_from("<I", data, t)[0] if len(data) >= t + 4 else len(data)
    return zlib.crc32(data[at + 4:total], zlib.crc32(data[0:at])) & 0xFFFFFFFF


def needs_minor(rtype: str, values: dict) -> int:
    """The lowest 1.x minor version whose layout of rtype holds these values."""
    return layout.needs_minor(_PACKERS[rtype].rec, values)


def minor_of(rtype: str, item_size: int) -> int:
    """The minor version a section of rtype records of item_size bytes needs: the newest
    that added fields to rtype and whose record fits in item_size (0: 1.0, or no record)."""
    sizes = _PACKERS[rtype].sizes if rtype in RECORDS else [item_size]
    return max([m for m in range(1, len(sizes))
                if sizes[m - 1] < sizes[m] <= item_size] or [0])


def pack_record(rtype: str, values: dict, minor: Optional[int] = None) -> bytes:
    """One record of type rtype (a fourcc, or HEADER / ENTRY) from a dict of its fields;
    missing ones take the table's defaults (reserved: 0, references: NONE). It has the layout
    of 1.minor: by default the lowest that holds the values (needs_minor)."""
    pk = _PACKERS[rtype]
    unknown = set(values) - set(pk.names)
    if unknown:
        raise FxaError(f"{rtype}: unknown record field(s) {sorted(unknown)}")
    minor = needs_minor(rtype, values) if minor is None else minor
    flat = []
    for f, default in zip(pk.fields, pk.defaults):
        if f.since > minor:
            break
        v = values.get(f.name, default)
        if f.count > 1 and not f.fourcc:
            v = tuple(v)
            if len(v) != f.count:
                raise FxaError(f"{rtype}.{f.name}: {f.count} values expected, got {len(v)}")
            flat.extend(v)
        else:
            flat.append(v)
    try:
        st = pk.struct if minor >= VERSION_MINOR else pk.prefix(pk.sizes[minor])[0]
        return st.pack(*flat)
    except struct.error as exc:
        raise FxaError(f"{rtype}: {exc}") from None


def unpack_record(rtype: str, data: bytes, offset: int = 0, item_size: Optional[int] = None) -> dict:
    """The fields of one record (arrays as tuples). With item_size (default: the bytes from
    offset on) smaller than the record — a file of an older minor version — the fields beyond
    it take their defaults."""
    pk = _PACKERS[rtype]
    if item_size is None:
        item_size = len(data) - offset
    st, n = (pk.struct, len(pk.fields)) if item_size >= pk.size else pk.prefix(item_size)
    raw = st.unpack_from(data, offset)
    out, i = {}, 0
    for name, width in pk.shape[:n]:
        if width == 1:
            out[name] = raw[i]
        else:
            out[name] = raw[i:i + width]
        i += width
    for (name, _), value in zip(pk.shape[n:], pk.defaults[n:]):
        out[name] = value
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
        self.version = version  # None: the lowest that expresses the records (spec section 6)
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
        """Sets section rtype to these records, in the layout of the lowest minor version that
        holds all of them; returns the count."""
        items = list(items)
        minor = max([needs_minor(rtype, it) for it in items] or [0])
        packed = [pack_record(rtype, it, minor) for it in items]
        self._sections[rtype] = Section(rtype, b"".join(packed), len(packed),
                                        _PACKERS[rtype].sizes[minor])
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
        version = self.version or (VERSION_MAJOR, max([minor_of(s.type, s.item_size)
                                                       for s in self._sections.values()] or [0]))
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
        table += pack_record("ENTRY", dict(type=s.type.encode("ascii"), offset=pos,
                                           size=len(s.data), count=s.count,
                                           item_size=s.item_size, align=s.align, flags=s.flags))
        body_start = HEADER_SIZE + ENTRY_SIZE * len(sections)
        body += b"\0" * (pos - body_start - len(body))
        body += s.data
        pos += len(s.data)
    total = HEADER_SIZE + len(table) + len(body)
    if total > 0xFFFFFFFF:
        raise FxaError(f"the asset is {total} bytes (at most 4 GiB)")
    header = pack_record("HEADER", dict(version_major=version[0], version_minor=version[1],
                                        total_size=total, section_count=len(sections)))
    image = bytearray(header + table + body)
    struct.pack_into("<I", image, layout.offset_of("HEADER", "crc32"), crc32(bytes(image)))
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
    h = unpack_record("HEADER", data)
    magic, major, minor, crc = h["magic"], h["version_major"], h["version_minor"], h["crc32"]
    total, hsize, count, esize = h["total_size"], h["header_size"], h["section_count"], \
        h["section_entry_size"]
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
        e = unpack_record("ENTRY", data, hsize + i * esize)
        stype = e["type"].decode("latin-1")
        off, size, n, item, align, sflags = e["offset"], e["size"], e["count"], e["item_size"], \
            e["align"], e["flags"]
        if off < table_end or off > total or size > total - off:
            raise FxaError(f"section {stype}: bytes {off}..{off + size} outside the file")
        if align < SECTION_ALIGN or align > SECTION_MAX_ALIGN or align & (align - 1) or off % align:
            raise FxaError(f"section {stype}: misaligned (offset {off}, align {align})")
        if n * item != size:
            raise FxaError(f"section {stype}: size {size} != {n} x {item}")
        known = stype in RECORDS or stype in BLOB_TYPES
        if not known:
            # Skipped, as the board's loader does, unless marked REQUIRED.
            if sflags & FLAG_REQUIRED:
                raise FxaError(f"section {stype}: unknown and marked REQUIRED")
            if stype in out.sections:
                continue
        elif stype in out.sections:
            raise FxaError(f"section {stype} appears twice")
        if stype in RECORDS and (item < MIN_RECORD_SIZES[stype] or item % 4):
            raise FxaError(f"section {stype}: records of {item} bytes, at least "
                           f"{MIN_RECORD_SIZES[stype]} and a multiple of 4 expected")
        if stype in BLOB_TYPES and item != 1:
            raise FxaError(f"section {stype}: a blob with items of {item} bytes (1 expected)")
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
    h = unpack_record("HEADER", data) if len(data) >= HEADER_SIZE else {}
    crc = h.get("crc32", 0)
    ver = (h.get("version_major", 0), h.get("version_minor", 0))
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
RECORD_SECTION_NAMES = {t: name for t, _, name in layout.SECTIONS if t in layout.RECORDS}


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
