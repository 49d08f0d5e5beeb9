"""`fixel inspect`: what a .fxa, .glb or .gltf file holds, as text or JSON.

summary(path) returns a dict whose integer keys `nodes`, `meshes`, `triangles`, `vertices`,
`textures`, `joints`, `animations` are the same figures for every input kind; more detail
(per texture, per section, RAM) is under other keys. Triangles count what a primitive draws:
n / 3 for lists, n - 2 for strips and fans (n = indices, or vertices when non-indexed).
RAM is docs/asset-format.md section 4 with a vertex cache of min(largest vertex count, 256)
slots (fxa.ram_bytes, the figure fx_asset_ram_bytes computes on the board).

An .fxa file is first opened by the board's own loader, fx_asset_open, compiled into the
extension fixel._board: a file the board refuses is refused here with the board's reason
(BoardRefusal: the fx_asset_status name, code and fx_asset_strerror text), and only a file
it accepts is read by fxa.py for the figures.
"""

from __future__ import annotations

import json
import os
from typing import Dict

from . import fxa, gltf

# The RAM figures are fxa.py's (spec section 4, the same as fx_asset_ram_bytes in C).


class InspectError(ValueError):
    """A file that cannot be inspected (one-line message, no path)."""


class BoardRefusal(InspectError):
    """fx_asset_open refused the file: status is its fx_asset_status code."""

    def __init__(self, status: int, text: str):
        self.status, self.name, self.text = status, fxa.STATUS_NAMES.get(status, str(status)), text
        super().__init__(f"refused by the board's loader (fx_asset_open): {self.name} ({status}): {text}")


def board_check(data, size=None) -> None:
    """Opens data[:size] (default: all of it, a bytes-like object, not copied) with the
    board's loader; raises BoardRefusal with its reason if the board would not load it."""
    try:
        from . import _board  # noqa: PLC0415 (the extension is needed for .fxa files only)
    except ImportError as exc:
        raise InspectError(f"the board's loader extension fixel._board is missing ({exc}); "
                           "build it with `make board-pyext`") from None
    status = _board.open(data, size)
    if status != 0:
        raise BoardRefusal(status, _board.strerror(status))


def triangles_of(mode: int, n: int) -> int:
    return fxa.triangles_of({"mode": mode, "index_size": 0, "index_count": 0, "vertex_count": n})


def ram_bytes(nodes: int, max_joints: int, max_vertices: int, animated: bool) -> Dict[str, int]:
    """Spec section 4 by part; the total equals fxa.ram_bytes() of the asset."""
    ram = {"asset": fxa.BOARD_SIZEOF_ASSET, "world_matrices": fxa.SIZEOF_MAT4 * nodes,
           "animated_pose": fxa.SIZEOF_POSE * nodes if animated else 0,
           "skinning_matrices": fxa.SIZEOF_MAT4 * max_joints,
           "vertex_cache": fxa.SIZEOF_CACHE_SLOT * min(max_vertices, 256)}
    ram["total"] = sum(ram.values())
    return ram


def _texel_bytes(fmt: int, w: int, h: int) -> int:
    if fmt == fxa.TEX_I4:
        return (w + 1) // 2 * h
    return w * h * (1 if fmt in (fxa.TEX_L8, fxa.TEX_I8) else 2)


def summary_fxa(data: bytes) -> dict:
    board_check(data)
    try:
        f = fxa.read_fxa(data)
        prims = f.records("PRIM")
        tex = f.records("TEXR")
        skins = f.records("SKIN")
        textures = []
        for t in tex:
            w, h = 1 << t["log2_width"], 1 << t["log2_height"]
            nbytes = sum(_texel_bytes(t["format"], max(1, w >> l), max(1, h >> l))
                         for l in range(t["level_count"]))
            textures.append({"name": f.string(t["name"]), "format": fxa.TEX_FORMAT_NAMES.get(t["format"], str(t["format"])),
                             "width": w, "height": h, "levels": t["level_count"], "bytes": nbytes})
        names = [f.string(m["name"]) for m in f.records("MESH")]
    except (fxa.FxaError, KeyError, IndexError) as exc:
        raise InspectError(str(exc)) from None
    tris = sum(triangles_of(p["mode"], p["index_count"] if p["index_size"] else p["vertex_count"])
               for p in prims)
    verts = sum(p["vertex_count"] for p in prims)
    joints = sum(s["joint_count"] for s in skins)
    nodes = f.count("NODE")
    out = {
        "kind": "fxa", "version": f"{f.version[0]}.{f.version[1]}", "size": f.total_size,
        "crc32": f"0x{f.crc:08x}",
        "nodes": nodes, "meshes": f.count("MESH"), "primitives": len(prims),
        "triangles": tris, "vertices": verts, "textures": len(tex), "joints": joints,
        "skins": len(skins), "animations": f.count("ANIM"), "channels": f.count("CHAN"),
        "samplers": f.count("SAMP"), "materials": f.count("MATL"), "palettes": f.count("PALT"),
        "colormaps": f.count("CMAP"), "blend_tables": f.count("BLND"), "cameras": f.count("CAMR"),
        "morph_targets": f.count("MRPH"), "mesh_names": names, "texture_list": textures,
        "sections": {t: {"bytes": len(f.sections[t].data), "count": f.sections[t].count}
                     for t in f.order},
    }
    out["ram"] = ram_bytes(nodes, max([s["joint_count"] for s in skins] or [0]),
                           max([p["vertex_count"] for p in prims] or [0]), out["animations"] > 0)
    assert out["ram"]["total"] == fxa.ram_bytes(f)
    return out


def summary_gltf(path: str, **load_options) -> dict:
    m = gltf.load(path, **load_options)
    textures = []
    for t in m.textures:
        im = m.images[t.source] if t.source >= 0 else None
        name = m.image_label(t.source) if im else (t.name or None)  # as convert names it; null if none
        textures.append({"name": name, "format": "RGBA8", "width": im.width if im else 0,
                         "height": im.height if im else 0, "levels": 1,
                         "bytes": im.width * im.height * 4 if im else 0})
    prims = m.primitives
    out = {
        "kind": "glb" if path.lower().endswith(".glb") else "gltf", "size": os.path.getsize(path),
        "generator": m.generator,
        "nodes": len(m.nodes), "meshes": len(m.meshes), "primitives": len(prims),
        "triangles": m.triangle_count, "vertices": m.vertex_count, "textures": len(m.textures),
        "joints": m.joint_count, "skins": len(m.skins), "animations": len(m.animations),
        "channels": sum(len(a.channels) for a in m.animations),
        "samplers": sum(len(a.samplers) for a in m.animations), "materials": len(m.materials),
        "cameras": len(m.cameras), "morph_targets": sum(len(p.targets) for p in prims),
        "mesh_names": [me.name for me in m.meshes], "texture_list": textures,
        "sections": {}, "notes": m.notes,
    }
    out["ram"] = ram_bytes(len(m.scene_nodes()), max([len(s.joints) for s in m.skins] or [0]),
                           max([p.vertex_count for p in prims] or [0]), bool(m.animations))
    return out


def summary(path: str, **load_options) -> dict:
    """The figures of a file; InspectError / gltf.GltfError / OSError for bad input.
    A file that starts like an .fxa or is named .fxa is what the board's loader says of it;
    load_options go to gltf.load for a glTF (allow_external_uris, max_image_pixels)."""
    with open(path, "rb") as fh:
        head = fh.read(4)
        if head == fxa.MAGIC or str(path).lower().endswith(".fxa"):
            return summary_fxa(head + fh.read())
    return summary_gltf(path, **load_options)


def text(path: str, s: dict) -> str:
    """The readable summary."""
    lines = [f"{path}: {s['kind']}" + (f" {s['version']}" if "version" in s else "") +
             f", {s['size']} bytes"]
    lines.append(f"  meshes {s['meshes']} ({s['primitives']} primitives), triangles {s['triangles']}, "
                 f"vertices {s['vertices']}, morph targets {s['morph_targets']}")
    lines.append(f"  nodes {s['nodes']}, skins {s['skins']} ({s['joints']} joints), animations "
                 f"{s['animations']} ({s['channels']} channels, {s['samplers']} samplers), "
                 f"cameras {s['cameras']}, materials {s['materials']}")
    lines.append(f"  textures {s['textures']}")
    for i, t in enumerate(s["texture_list"]):
        lines.append(f"    {i}: {t['name'] or '(unnamed)'} {t['format']} {t['width']}x{t['height']}, "
                     f"{t['levels']} level(s), {t['bytes']} bytes")
    if "palettes" in s and s["palettes"]:
        lines.append(f"  palettes {s['palettes']}, colour maps {s['colormaps']}, blend tables {s['blend_tables']}")
    if s["sections"]:
        lines.append("  sections:")
        for t, v in s["sections"].items():
            lines.append(f"    {t} {v['bytes']:>8} bytes, {v['count']} item(s)")
    r = s["ram"]
    lines.append(f"  RAM on the board: {r['total']} bytes (fx_asset {r['asset']}, world matrices "
                 f"{r['world_matrices']}, animated pose {r['animated_pose']}, skinning "
                 f"{r['skinning_matrices']}, vertex cache {r['vertex_cache']})")
    return "\n".join(lines)


def to_json(s: dict) -> str:
    return json.dumps(s, indent=2, sort_keys=False)
