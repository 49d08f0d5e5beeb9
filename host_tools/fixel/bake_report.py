"""What `fixel convert` tells the user: the parts of a glTF file that the .fxa does not store
(one warning each, named by JSON Pointer), suspicious data (normals that are not unit length,
a scene without nodes), and the closing summary (sizes, counts, textures, flash budget).
"""

from __future__ import annotations

import re
from typing import Iterable, List

import numpy as np

# Extensions whose data the .fxa keeps (KHR_mesh_quantization: as the decoded values).
STORED_EXTENSIONS = {"KHR_materials_unlit", "KHR_texture_transform", "KHR_mesh_quantization"}
STORED_ATTRIBUTES = {"POSITION", "NORMAL", "TEXCOORD_0", "TEXCOORD_1", "COLOR_0", "JOINTS_0", "WEIGHTS_0"}
STORED_TARGET_ATTRIBUTES = {"POSITION", "NORMAL"}
NORMAL_TOLERANCE = 0.01      # |length - 1| above this is "not unit length"


def _extensions(v, path: str) -> Iterable[str]:
    """Pointers of every extension object fixel does not store, in file order."""
    if isinstance(v, dict):
        for k, e in v.items():
            if k == "extensions" and isinstance(e, dict):
                for name in e:
                    if name not in STORED_EXTENSIONS:
                        yield f"{path}/extensions/{name}"
            elif k != "extras":
                yield from _extensions(e, f"{path}/{k}")
    elif isinstance(v, list):
        for i, e in enumerate(v):
            yield from _extensions(e, f"{path}/{i}")


def unstored(model, flatten: bool, stored_images: Iterable[int], stored_nodes: Iterable[int],
             stored_meshes: Iterable[int]) -> List[str]:
    """One 'POINTER: reason' line per part of the file the asset leaves out."""
    doc, out = model.json, []
    out += [f"{p}: not stored" for p in _extensions(doc, "")]
    for mi, mesh in enumerate(doc.get("meshes", [])):
        for pi, prim in enumerate(mesh.get("primitives", [])):
            where = f"/meshes/{mi}/primitives/{pi}"
            for name in prim.get("attributes", {}):
                if name in STORED_ATTRIBUTES:
                    continue
                if re.fullmatch(r"(JOINTS|WEIGHTS)_\d+", name):
                    out.append(f"{where}/attributes/{name}: not stored (the 4 largest weights of each "
                               f"vertex over all sets are)")
                else:
                    out.append(f"{where}/attributes/{name}: not stored")
            for ti, target in enumerate(prim.get("targets", [])):
                if flatten:
                    out.append(f"{where}/targets/{ti}: not stored (--flatten)")
                    continue
                out += [f"{where}/targets/{ti}/{n}: not stored" for n in target
                        if n not in STORED_TARGET_ATTRIBUTES]
    images = set(stored_images)
    for i, _ in enumerate(doc.get("images", [])):
        if i not in images:
            out.append(f"/images/{i}: not used by a material's texture slot, not stored")
    used_textures = {ref.index for mt in model.materials
                     for ref in (mt.base_color_texture, mt.emissive_texture, mt.normal_texture,
                                 mt.occlusion_texture, mt.metallic_roughness_texture)}
    for i, t in enumerate(model.textures):
        if i not in used_textures:
            out.append(f"/textures/{i}: not used by a material, not stored")
        elif t.source < 0:
            out.append(f"/textures/{i}: has no image, not stored")
    for s, _ in enumerate(doc.get("scenes", [])):
        if s != model.scene:
            out.append(f"/scenes/{s}: not the default scene, not stored")
    if flatten:
        meshes = set(stored_meshes)
        out += [f"/meshes/{i}: not drawn by the default scene, not stored (--flatten)"
                for i in range(len(model.meshes)) if i not in meshes]
    else:
        nodes = set(stored_nodes)
        out += [f"/nodes/{i}: not in the default scene, not stored"
                for i in range(len(model.nodes)) if i not in nodes]
    return out


def data_warnings(model) -> List[str]:
    """Normals that are not unit length (the glTF spec requires it), and an empty scene."""
    out = []
    for mi, mesh in enumerate(model.meshes):
        for pi, p in enumerate(mesh.primitives):
            if p.normals is None or not len(p.normals):
                continue
            length = np.linalg.norm(np.asarray(p.normals, dtype=np.float64), axis=1)
            bad = np.flatnonzero(np.abs(length - 1) > NORMAL_TOLERANCE)
            if len(bad):
                zero = int(np.sum(length[bad] == 0))
                out.append(f"/meshes/{mi}/primitives/{pi}/attributes/NORMAL: {len(bad)} of {len(length)} "
                           f"normals are not unit length (vertex {int(bad[0])}: {length[bad[0]]:.3g}"
                           f"{f'; {zero} of length 0, stored as +Z' if zero else ''}); stored normalised")
    if not model.scene_nodes():
        where = f"/scenes/{model.scene}/nodes" if model.json.get("scenes") else "/nodes"
        out.append(f"{where}: the scene has no nodes, so the asset draws nothing")
    return out


# ---------------------------------------------------------------- sizes and the summary

_UNITS = {"": 1, "K": 1024, "M": 1024 ** 2, "G": 1024 ** 3}


def parse_size(text: str) -> int:
    """Bytes from '2097152', '512K', '2M', '1.5M' (K = 1024); ValueError otherwise."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([KMG]?)i?B?\s*", str(text), re.IGNORECASE)
    if not m:
        raise ValueError(text)
    return int(float(m.group(1)) * _UNITS[m.group(2).upper()])


def human(n: int) -> str:
    for unit, div in (("MB", 1024 ** 2), ("KB", 1024)):
        if n >= div:
            return f"{n / div:.1f} {unit}"
    return f"{n} bytes"


def summary(in_path: str, in_size: int, out_path: str, data: bytes, stats: dict,
            textures: List[dict], left_out: int, budget: int) -> List[str]:
    """The lines convert prints on stderr when it has written out_path (gltfpack-like)."""
    minor = int.from_bytes(data[6:8], "little") if len(data) >= 8 else 0
    lines = [f"{in_path}: {human(in_size)} -> {out_path}: {human(len(data))} ({len(data)} bytes, .fxa 1.{minor})",
             f"  meshes {stats['meshes']} ({stats['primitives']} primitives), triangles {stats['triangles']}, "
             f"vertices {stats['vertices']}, nodes {stats['nodes']}, materials {stats['materials']}, "
             f"animations {stats['animations']}",
             f"  textures {len(textures)}, {human(sum(t['bytes'] for t in textures))}"]
    for i, t in enumerate(textures):
        (sw, sh), (w, h) = t["source_size"], t["size"]
        size = f"{sw}x{sh}" if (sw, sh) == (w, h) else f"{sw}x{sh} -> {w}x{h}"
        lines.append(f"    {i}: {t['name'] or '(unnamed)'} {t['format']} {size}, {t['levels']} level(s), "
                     f"{t['bytes']} bytes ({', '.join(t['slots'])})")
    lines.append(f"  left out: {left_out} item(s){', see the warnings above' if left_out else ''}")
    if len(data) > budget:
        lines.append(f"warning: {out_path}: {human(len(data))} is more than the flash budget of "
                     f"{human(budget)} (--flash-budget)")
    return lines
