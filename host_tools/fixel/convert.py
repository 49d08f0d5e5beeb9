"""`fixel convert`: bakes a glTF model (fixel.gltf, the one importer) into a .fxa asset
(docs/asset-format.md) or its C header, for a target with the given limits.

bake(model, options) returns the .fxa bytes; every record is packed by fxa.py, so the bytes
are exactly what the board's fx_asset_open reads. Problems are ConvertError (one line).
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from typing import Dict, List, Optional

import numpy as np

from . import bake_animation as banim
from . import bake_report as report
from . import bake_quantise as bq
from . import bake_textures as btex
from . import fxa, gltf
from . import palette as pal


class ConvertError(ValueError):
    """A model that cannot be baked with the given options (message: one line, no path)."""


@dataclass
class Options:
    normals: str = "int8"               # int8 | oct
    max_texture: int = 256
    mips: bool = True
    texture_format: str = "auto"        # rgb565 argb4444 argb1555 l8 i8 i4 auto
    palette: str = "median-cut"         # median-cut | kmeans | FILE
    palette_given: bool = False
    colormap_rows: int = 32
    blend_table: bool = False
    flatten: bool = False
    resample: Optional[float] = None
    max_joints: int = 256
    max_triangles: Optional[int] = None
    progress: bool = False


# Material texture slots in .fxa order (fxa.MATL_SLOTS): record prefix, Material attribute,
# JSON Pointer below /materials/i, and what the texels are (colour, data, red = one channel).
SLOTS = (("base", "base_color_texture", "/pbrMetallicRoughness/baseColorTexture", "colour"),
         ("emissive", "emissive_texture", "/emissiveTexture", "colour"),
         ("normal", "normal_texture", "/normalTexture", "data"),
         ("occlusion", "occlusion_texture", "/occlusionTexture", "red"),
         ("metallic_roughness", "metallic_roughness_texture",
          "/pbrMetallicRoughness/metallicRoughnessTexture", "data"))
assert tuple(s[0] for s in SLOTS) == fxa.MATL_SLOTS


def _json_at(doc, pointer: str):
    """The value at a JSON Pointer of doc, or None."""
    v = doc
    for part in pointer.split("/")[1:]:
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(v, list) and part.isdigit() and int(part) < len(v):
            v = v[int(part)]
        elif isinstance(v, dict) and part in v:
            v = v[part]
        else:
            return None
    return v


def _prim_triangles(mode: int, n: int) -> int:
    if mode == gltf.TRIANGLES:
        return n // 3
    if mode in (gltf.TRIANGLE_STRIP, gltf.TRIANGLE_FAN):
        return max(0, n - 2)
    return 0


MAX_PRIM_VERTICES = 65536     # what the core's 16-bit indices address


def _split_large(p: gltf.Primitive) -> List[gltf.Primitive]:
    """p, or p cut into primitives of at most MAX_PRIM_VERTICES vertices each: its triangles
    (strips and fans as lists), lines or points in order, each piece indexed with the vertices
    it uses (morph targets and every attribute taken along)."""
    if p.vertex_count <= MAX_PRIM_VERTICES:
        return [p]
    if p.mode >= gltf.TRIANGLES:
        elems, mode = np.asarray(p.triangles), gltf.TRIANGLES
    elif p.mode == gltf.POINTS:
        elems, mode = np.asarray(p.indices).reshape(-1, 1), gltf.POINTS
    else:
        elems, mode = np.asarray(p.lines), gltf.LINES
    pieces, used, start = [], {}, 0
    for i, e in enumerate(elems.tolist()):
        fresh = {v for v in e if v not in used}
        if len(used) + len(fresh) > MAX_PRIM_VERTICES:
            pieces.append((start, i, list(used)))
            used, start = {}, i
        for v in e:
            used.setdefault(v, len(used))
    pieces.append((start, len(elems), list(used)))
    out = []
    for a, b, verts in pieces:
        verts = np.asarray(verts, dtype=np.int64)
        lookup = np.full(p.vertex_count, -1, dtype=np.int64)
        lookup[verts] = np.arange(len(verts))
        idx = lookup[elems[a:b].reshape(-1)].astype(np.uint32)
        take = (lambda arr: None if arr is None else np.asarray(arr)[verts])  # noqa: E731
        q = gltf.Primitive(
            mode=mode, material=p.material, vertex_count=len(verts), positions=take(p.positions),
            normals=take(p.normals), tangents=take(p.tangents), texcoords=[take(t) for t in p.texcoords],
            colors=take(p.colors), joints=take(p.joints), weights=take(p.weights), indices=idx,
            indexed=True, triangles=idx.reshape(-1, 3) if mode == gltf.TRIANGLES else np.zeros((0, 3), np.uint32),
            lines=idx.reshape(-1, 2) if mode == gltf.LINES else np.zeros((0, 2), np.uint32),
            targets=[gltf.MorphTarget(take(t.positions), take(t.normals), take(t.tangents)) for t in p.targets],
            custom={k: take(v) for k, v in p.custom.items()})
        out.append(q)
    return out


def _check_limits(model: gltf.Model, opt: Options) -> None:
    for si, skin in enumerate(model.skins):
        if len(skin.joints) > opt.max_joints:
            raise ConvertError(f"skin {si} ({skin.name or 'unnamed'}) has {len(skin.joints)} joints, "
                               f"more than --max-joints {opt.max_joints}")
    if opt.max_triangles is not None:
        per_mesh = [sum(len(p.triangles) for p in m.primitives) for m in model.meshes]
        total = sum(per_mesh)
        if total > opt.max_triangles:
            big = int(np.argmax(per_mesh))
            raise ConvertError(f"{total} triangles, more than --max-triangles {opt.max_triangles} "
                               f"(largest: mesh {big} '{model.meshes[big].name}' with {per_mesh[big]})")


def _decompose(m: np.ndarray):
    """TRS of a 4x4 affine matrix (quaternion x, y, z, w)."""
    t = m[:3, 3].copy()
    a = m[:3, :3].copy()
    s = np.linalg.norm(a, axis=0)
    if np.linalg.det(a) < 0:
        s[0] = -s[0]
    r = a / np.where(s == 0, 1, s)
    tr = np.trace(r)
    if tr > 0:
        w = np.sqrt(1 + tr) / 2
        q = [(r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w), w]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        x = np.sqrt(max(0.0, 1 + r[i, i] - r[j, j] - r[k, k])) / 2
        q = [0.0, 0.0, 0.0, 0.0]
        q[i] = x
        q[j] = (r[j, i] + r[i, j]) / (4 * x)
        q[k] = (r[k, i] + r[i, k]) / (4 * x)
        q[3] = (r[k, j] - r[j, k]) / (4 * x)
    q = np.asarray(q)
    return t, q / np.linalg.norm(q), s


def _fx(v, what):
    return tuple(int(x) for x in bq.to_fx32(v, what).reshape(-1))


class _Baker:
    def __init__(self, model: gltf.Model, opt: Options):
        self.m, self.opt = model, opt
        self.w = fxa.FxaWriter()
        self.warnings: List[str] = []
        self.texture_report: List[dict] = []

    def warn(self, pointer: str, message: str) -> None:
        self.warnings.append(f"{pointer}: {message}")

    # ---------------------------------------------------------------- nodes
    def node_order(self) -> List[int]:
        """Scene nodes parents first, then nodes outside the scene that skins or animations
        use (with their ancestors), so every reference has a target."""
        order = list(self.m.scene_nodes())
        seen = set(order)
        needed = [j for s in self.m.skins for j in s.joints]
        needed += [c.target_node for a in self.m.animations for c in a.channels]
        for n in needed:
            chain = []
            while n >= 0 and n not in seen:
                chain.append(n)
                n = self.m.nodes[n].parent
            for c in reversed(chain):
                seen.add(c)
                # Its descendants come with it, parents first.
                stack = [c]
                while stack:
                    i = stack.pop()
                    if i not in order:
                        order.append(i)
                    seen.add(i)
                    stack.extend(reversed(self.m.nodes[i].children))
        return order

    # ---------------------------------------------------------------- meshes
    def mesh_records(self, meshes, progress):
        prims, morphs, recs = [], [], []
        opt, w = self.opt, self.w
        for mi, (name, parts) in enumerate(meshes):
            what = f"mesh {mi} ({name or 'unnamed'})"
            allpos = np.concatenate([p[0].positions for p in parts]).astype(np.float64)
            try:
                lo, hi = allpos.min(axis=0), allpos.max(axis=0)
                off, sc = bq.quant_params(lo, hi, f"{what} positions")
                # One uv_offset/uv_scale per mesh decodes both stored UV sets.
                uvs = [t for p in parts for t in p[0].texcoords[:2] if t is not None]
                if uvs:
                    alluv = np.concatenate(uvs).astype(np.float64)
                    uoff, usc = bq.quant_params(alluv.min(axis=0), alluv.max(axis=0), f"{what} UVs")
                else:
                    uoff, usc = np.zeros(2, dtype=np.int64), np.ones(2, dtype=np.int64)
            except bq.QuantiseError as exc:
                raise ConvertError(str(exc)) from None
            first = len(prims)
            for pi, (prim, mat, targets_w) in enumerate(parts):
                assert prim.vertex_count <= MAX_PRIM_VERTICES  # _split_large made it so
                prims.append(self.prim_record(prim, mat, off, sc, uoff, usc, morphs, targets_w, what))
            dec = bq.dequantise(bq.quantise(allpos, off, sc), off, sc)
            recs.append(dict(name=w.string(name), first_prim=first, prim_count=len(parts),
                             pos_offset=tuple(int(v) for v in off), pos_scale=tuple(int(v) for v in sc),
                             uv_offset=tuple(int(v) for v in uoff), uv_scale=tuple(int(v) for v in usc),
                             bounds_min=_fx(dec.min(axis=0), what), bounds_max=_fx(dec.max(axis=0), what)))
            progress.update(1)
        w.records("MESH", recs)
        w.records("PRIM", prims)
        if morphs:
            w.records("MRPH", morphs)

    def prim_record(self, p, material, off, sc, uoff, usc, morphs, target_weights, what):
        w, opt = self.w, self.opt
        attrs = fxa.ATTR_POSITION
        rec = dict(mode=p.mode, material=material if material >= 0 else fxa.NONE16,
                   vertex_count=p.vertex_count)
        rec["positions"] = w.blob("VTXD", bq.quantise(p.positions, off, sc).astype("<i2").tobytes())
        if p.normals is not None:
            if opt.normals == "oct":
                rec["normals"] = w.blob("VTXD", bq.normals_oct(p.normals).tobytes())
                attrs |= fxa.ATTR_NORMAL_OCT
            else:
                rec["normals"] = w.blob("VTXD", bq.normals_int8(p.normals).tobytes())
                attrs |= fxa.ATTR_NORMAL
        if p.uv0 is not None:
            rec["uv0"] = w.blob("VTXD", bq.quantise(p.uv0, uoff, usc).astype("<i2").tobytes())
            attrs |= fxa.ATTR_UV0
        if len(p.texcoords) > 1 and p.texcoords[1] is not None:
            rec["uv1"] = w.blob("VTXD", bq.quantise(p.texcoords[1], uoff, usc).astype("<i2").tobytes())
        if p.colors is not None:
            c = np.clip(np.rint(np.asarray(p.colors, dtype=np.float64) * 255), 0, 255).astype(np.uint8)
            if c.shape[1] == 3:
                c = np.concatenate([c, np.full((len(c), 1), 255, np.uint8)], axis=1)
            rec["colors0"] = w.blob("VTXD", c.tobytes())
            attrs |= fxa.ATTR_COLOR0
        if p.joints is not None and p.weights is not None:
            try:
                j4, w4 = bq.weights_u8(p.joints, p.weights, what)
            except bq.QuantiseError as exc:
                raise ConvertError(str(exc)) from None
            rec["joints0"] = w.blob("VTXD", j4.tobytes())
            rec["weights0"] = w.blob("VTXD", w4.tobytes())
            attrs |= fxa.ATTR_JOINTS0 | fxa.ATTR_WEIGHTS0
        if p.indexed:
            isize = 2
            rec["index_size"] = isize
            rec["index_count"] = len(p.indices)
            rec["indices"] = w.blob("VTXD", np.asarray(p.indices).astype("<u4" if isize == 4 else "<u2").tobytes())
        rec["attributes"] = attrs
        if p.targets:
            rec["first_target"] = len(morphs)
            rec["target_count"] = len(p.targets)
            for ti, t in enumerate(p.targets):
                dw = float(target_weights[ti]) if ti < len(target_weights) else 0.0
                m = dict(default_weight=int(bq.to_fx32(dw, f"{what} morph weight")))
                if t.positions is not None:
                    d = np.asarray(t.positions, dtype=np.float64)
                    big = np.abs(d).max(axis=0) if len(d) else np.zeros(3)
                    ds = np.maximum(1, np.ceil(big * bq.FX_ONE / bq.I16_MAX)).astype(np.int64)
                    if ds.max() > bq.FX_ONE:
                        raise ConvertError(f"{what}: morph target {ti} deltas too large for int16")
                    q = np.clip(np.rint(d * bq.FX_ONE / ds), -32768, 32767).astype("<i2")
                    m["positions"] = w.blob("VTXD", q.tobytes())
                    m["delta_scale"] = tuple(int(v) for v in ds)
                if t.normals is not None:
                    nd = np.zeros((len(t.normals), 4), dtype=np.int8)
                    nd[:, :3] = np.clip(np.rint(np.asarray(t.normals) * 127), -127, 127)
                    m["normals"] = w.blob("VTXD", nd.tobytes())
                morphs.append(m)
        return rec

    # ---------------------------------------------------------------- materials, textures
    def texture_uses(self):
        """{image: set of roles} and {image: slot names} over every material slot that has a
        texture with an image."""
        m, roles, slots = self.m, {}, {}
        for mt in m.materials:
            for name, attr, _, role in SLOTS:
                ref = getattr(mt, attr)
                if ref.index >= 0 and m.textures[ref.index].source >= 0:
                    roles.setdefault(m.textures[ref.index].source, set()).add(role)
                    slots.setdefault(m.textures[ref.index].source, set()).add(name)
        return roles, slots

    def textures(self, progress):
        """One TEXR per image (textures sharing an image share its record and levels): colour
        images in --texture-format, normal / metallic-roughness data in the automatic colour
        format, occlusion-only images as L8 of their R channel."""
        m, opt, w = self.m, self.opt, self.w
        roles, slot_names = self.texture_uses()
        used = sorted(roles)
        imgs, fmts = {}, {}
        for src in used:
            rgba = m.images[src].rgba
            if roles[src] == {"red"}:
                rgba = np.repeat(rgba[..., :1], 3, axis=2)
                rgba = np.concatenate([rgba, np.full(rgba.shape[:2] + (1,), 255, np.uint8)], axis=2)
            imgs[src] = btex.mip_chain(btex.resize_pot(rgba, opt.max_texture), opt.mips)
            fmts[src] = fxa.TEX_L8 if roles[src] == {"red"} else \
                btex.format_for(opt.texture_format if "colour" in roles[src] else "auto", imgs[src][0])
        indexed = any(f in btex.INDEXED for f in fmts.values()) or \
            opt.texture_format in ("i8", "i4")
        want_palette = indexed or opt.palette_given or opt.blend_table
        palette_idx = fxa.NONE16
        pal_entries = None
        if want_palette:
            n = 16 if opt.texture_format == "i4" else 256
            if opt.palette in ("median-cut", "kmeans"):
                colours = [np.rint(np.asarray(mt.base_color_factor[:3]) * 255) for mt in m.materials]
                pal_entries = btex.model_palette([imgs[s][0] for s in used if "colour" in roles[s]], colours,
                                                 opt.palette, n)
            else:
                try:
                    pal_entries = btex.load_palette_file(opt.palette)
                except ValueError as exc:
                    raise ConvertError(str(exc)) from None
                if len(pal_entries) > n:
                    raise ConvertError(f"palette {opt.palette} has {len(pal_entries)} colours, "
                                       f"I4 textures take at most 16")
            off = w.blob("IMGD", pal_entries.astype(np.uint8).tobytes())
            w.records("PALT", [dict(name=w.string("model"), count=len(pal_entries), entries=off)])
            palette_idx = 0
            cm = pal.colormap(pal_entries, opt.colormap_rows).astype(np.uint8)
            w.records("CMAP", [dict(name=w.string("light"), palette=0, rows=opt.colormap_rows,
                                    data=w.blob("IMGD", cm.tobytes()), kind=fxa.CMAP_LIGHT)])
            if opt.blend_table:
                bt = pal.blend_table(pal_entries).astype(np.uint8)
                w.records("BLND", [dict(name=w.string("alpha50"), palette=0, kind=fxa.BLEND_ALPHA,
                                        alpha=pal.BLEND_HALF, data=w.blob("IMGD", bt.tobytes()))])
        recs, remap = [], {}
        for src in used:
            levels, fmt = imgs[src], fmts[src]
            encoded = [btex.encode(lv, fmt, pal_entries) for lv in levels]
            offs = [w.blob("IMGD", e) for e in encoded]
            h, wd = levels[0].shape[:2]
            remap[src] = len(recs)
            name = m.image_label(src)
            recs.append(dict(name=w.string(name or None), format=fmt,
                             log2_width=wd.bit_length() - 1, log2_height=h.bit_length() - 1,
                             level_count=len(levels),
                             palette=palette_idx if fmt in btex.INDEXED else fxa.NONE16,
                             levels=tuple(offs + [fxa.NONE32] * (fxa.TEX_MAX_LEVELS - len(offs)))))
            im = m.images[src]
            self.texture_report.append(dict(
                name=name or None, image=src, format=fxa.TEX_FORMAT_NAMES[fmt],
                source_size=(im.width, im.height), size=(wd, h), levels=len(levels),
                bytes=sum(len(e) for e in encoded),
                slots=[n for n, _, _, _ in SLOTS if n in slot_names[src]]))
            progress.update(1)
        if recs:
            w.records("TEXR", recs)
        return remap, palette_idx != fxa.NONE16

    def slot(self, prefix, ref, remap, where):
        """The slot fields, and (uv set, transform or None) for the 1.1 fields."""
        tex = self.m.textures[ref.index] if ref.index >= 0 else None
        if tex is None or tex.source not in remap:
            return {}, 0, None
        s = tex.resolved_sampler
        wrap = {gltf.REPEAT: fxa.WRAP_REPEAT, gltf.CLAMP_TO_EDGE: fxa.WRAP_CLAMP,
                gltf.MIRRORED_REPEAT: fxa.WRAP_MIRROR}
        minf = {gltf.NEAREST: 0, gltf.LINEAR: 1, gltf.NEAREST_MIPMAP_NEAREST: 2,
                gltf.LINEAR_MIPMAP_NEAREST: 3, gltf.NEAREST_MIPMAP_LINEAR: 4,
                gltf.LINEAR_MIPMAP_LINEAR: 5}.get(s.min_filter, 5)
        if not self.opt.mips and minf >= 2:
            minf = 0 if minf in (2, 4) else 1
        info = _json_at(self.m.json, where) or {}
        xf = (info.get("extensions") or {}).get("KHR_texture_transform")
        texcoord = xf.get("texCoord", ref.texcoord) if xf else ref.texcoord
        if texcoord > 1:
            self.warn(where + "/texCoord", f"TEXCOORD_{texcoord} is not stored (fixel stores TEXCOORD_0 "
                                           f"and TEXCOORD_1); the slot samples TEXCOORD_0")
            texcoord = 0
        transform = None
        if xf:
            try:
                transform = _fx(list(xf.get("offset", (0, 0))) + [xf.get("rotation", 0)] +
                                list(xf.get("scale", (1, 1))), where + "/extensions/KHR_texture_transform")
            except bq.QuantiseError as exc:
                raise ConvertError(str(exc)) from None
        return ({prefix + "texture": remap[tex.source], prefix + "texcoord": 0,
                 prefix + "wrap": wrap.get(s.wrap_s, 0) | (wrap.get(s.wrap_t, 0) << 2),
                 prefix + "mag_filter": 0 if s.mag_filter == gltf.NEAREST else 1,
                 prefix + "min_filter": minf}, texcoord, transform)

    def materials(self, remap, has_palette):
        w, recs = self.w, []
        u8 = lambda v: int(np.clip(np.rint(float(v) * 255), 0, 255))  # noqa: E731
        for mi, mt in enumerate(self.m.materials):
            r = dict(name=w.string(mt.name or None), base_color=tuple(u8(c) for c in mt.base_color_factor),
                     emissive=tuple(u8(c) for c in mt.emissive_factor[:3]),
                     alpha_mode={"OPAQUE": 0, "MASK": 1, "BLEND": 2}.get(mt.alpha_mode, 0),
                     alpha_cutoff=u8(mt.alpha_cutoff),
                     flags=(fxa.MATERIAL_DOUBLE_SIDED if mt.double_sided else 0) |
                           (fxa.MATERIAL_UNLIT if mt.unlit else 0),
                     metallic=u8(mt.metallic_factor), roughness=u8(mt.roughness_factor),
                     occlusion_strength=u8(mt.occlusion_texture.scale) if mt.occlusion_texture.index >= 0 else 255)
            if mt.normal_texture.index >= 0:
                try:
                    r["normal_scale"] = int(bq.to_fx32(mt.normal_texture.scale, f"/materials/{mi}/normalTexture/scale"))
                except bq.QuantiseError as exc:
                    raise ConvertError(str(exc)) from None
            transforms = list(fxa.UV_TRANSFORM_IDENTITY * 5)
            uv1 = xfbits = 0
            for k, (prefix, attr, where, _) in enumerate(SLOTS):
                fields, texcoord, transform = self.slot(prefix + "_", getattr(mt, attr), remap,
                                                        f"/materials/{mi}{where}")
                r.update(fields)
                uv1 |= (1 << k) if fields and texcoord == 1 else 0
                if fields and transform is not None:
                    xfbits |= 1 << k
                    transforms[5 * k:5 * k + 5] = transform
            r.update(uv1_slots=uv1, transform_slots=xfbits, transforms=tuple(transforms))
            if has_palette:
                r["colormap"] = 0
                if self.opt.blend_table and mt.alpha_mode == "BLEND":
                    r["blend_table"] = 0
            recs.append(r)
        if recs:
            w.records("MATL", recs)

    # ---------------------------------------------------------------- nodes, skins, animations
    def nodes(self, order, cam_ok):
        w, recs = self.w, []
        new = {old: i for i, old in enumerate(order)}
        for old in order:
            n = self.m.nodes[old]
            if n.has_matrix:
                t, q, s = _decompose(n.local_matrix)
            else:
                t, q, s = n.translation, n.rotation, n.scale
            what = f"node {old} ({n.name or 'unnamed'})"
            try:
                recs.append(dict(name=w.string(n.name or None),
                                 parent=new[n.parent] if n.parent >= 0 else fxa.NONE16,
                                 mesh=n.mesh if n.mesh >= 0 else fxa.NONE16,
                                 skin=n.skin if (n.skin >= 0 and n.mesh >= 0) else fxa.NONE16,
                                 camera=n.camera if (n.camera >= 0 and n.camera in cam_ok) else fxa.NONE16,
                                 translation=_fx(t, what), rotation=_fx(q, what), scale=_fx(s, what)))
            except bq.QuantiseError as exc:
                raise ConvertError(str(exc)) from None
        if recs:
            w.records("NODE", recs)
        return new

    def skins(self, new):
        w, recs = self.w, []
        for si, s in enumerate(self.m.skins):
            joints = np.array([new[j] for j in s.joints], dtype="<u2")
            ibm = np.asarray(s.inverse_bind_matrices, dtype=np.float64)
            cols = np.stack([ibm[:, :3, c] for c in range(4)], axis=1).reshape(len(ibm), 12)
            try:
                ib = bq.to_fx32(cols, f"skin {si} inverse bind matrix").astype("<i4")
            except bq.QuantiseError as exc:
                raise ConvertError(str(exc)) from None
            recs.append(dict(name=w.string(s.name or None), joint_count=len(s.joints),
                             skeleton=new.get(s.skeleton, fxa.NONE16) if s.skeleton >= 0 else fxa.NONE16,
                             joints=w.blob("ANMD", joints.tobytes()),
                             inverse_bind=w.blob("ANMD", ib.tobytes())))
        if recs:
            w.records("SKIN", recs)

    def animations(self, new, progress):
        w, opt = self.w, self.opt
        anims, chans, samps = [], [], []
        for ai, a in enumerate(self.m.animations):
            what = f"animation {ai} ({a.name or 'unnamed'})"
            first_c, first_s = len(chans), len(samps)
            rot = {c.sampler for c in a.channels if c.path == "rotation"}
            duration = 0
            for si, s in enumerate(a.samplers):
                if opt.resample:
                    times, values = banim.resample(s, opt.resample, si in rot)
                    interp, flat = fxa.INTERP_LINEAR, values.reshape(-1)
                else:
                    times, interp, flat = s.times, banim.INTERP[s.interpolation], s.output
                try:
                    tq = bq.to_fx32(times, f"{what} key times").astype("<i4")
                    vq = bq.to_fx32(flat, f"{what} values").astype("<i4")
                except bq.QuantiseError as exc:
                    raise ConvertError(str(exc)) from None
                duration = max(duration, int(tq.max()) if len(tq) else 0)
                samps.append(dict(interpolation=interp, components=int(np.asarray(s.values).reshape(len(s.times), -1).shape[1]),
                                  key_count=len(tq), times=w.blob("ANMD", tq.tobytes()),
                                  values=w.blob("ANMD", vq.tobytes())))
            for c in a.channels:
                chans.append(dict(node=new[c.target_node], path=banim.PATHS[c.path], sampler=c.sampler))
            anims.append(dict(name=w.string(a.name or None), first_channel=first_c,
                              channel_count=len(chans) - first_c, first_sampler=first_s,
                              sampler_count=len(samps) - first_s, duration=duration))
            progress.update(1)
        if anims:
            w.records("ANIM", anims)
            w.records("CHAN", chans)
            w.records("SAMP", samps)

    def cameras(self):
        recs, ok = [], set()
        for ci, c in enumerate(self.m.cameras):
            try:
                if c.type == "perspective":
                    r = dict(type=fxa.CAMERA_PERSPECTIVE, yfov=int(bq.to_fx32(c.yfov)),
                             aspect=int(bq.to_fx32(c.aspect_ratio)), znear=int(bq.to_fx32(c.znear)),
                             zfar=int(bq.to_fx32(c.zfar)))
                else:
                    r = dict(type=fxa.CAMERA_ORTHOGRAPHIC, yfov=int(bq.to_fx32(c.xmag)),
                             aspect=int(bq.to_fx32(c.ymag)), znear=int(bq.to_fx32(c.znear)),
                             zfar=int(bq.to_fx32(c.zfar)))
            except bq.QuantiseError as exc:
                raise ConvertError(f"camera {ci}: {exc}") from None
            r["name"] = self.w.string(c.name or None)
            ok.add(ci)
            recs.append(r)
        if recs:
            self.w.records("CAMR", recs)
        return ok


def _progress(total, enabled):
    if enabled:
        from tqdm import tqdm
        return tqdm(total=total, desc="baking", unit="step", file=sys.stderr, leave=False)

    class _Null:
        def update(self, n=1):
            pass

        def close(self):
            pass
    return _Null()


@dataclass
class Result:
    """What bake_result made: the .fxa bytes, the warnings (one line each, 'POINTER: what'),
    the textures as stored (name, image, format, source_size, size, levels, bytes, slots) and
    the asset's figures (fxa.summarize)."""
    data: bytes
    warnings: List[str]
    textures: List[dict]
    stats: dict


def bake(model: gltf.Model, opt: Options) -> bytes:
    """The .fxa image of model for the options."""
    return bake_result(model, opt).data


def bake_result(model: gltf.Model, opt: Options) -> Result:
    """The .fxa image of model, with what was left out and what was stored."""
    try:
        return _bake(model, opt)
    except bq.QuantiseError as exc:  # a value too large for fx32 anywhere
        raise ConvertError(str(exc)) from None


def _bake(model: gltf.Model, opt: Options) -> Result:
    _check_limits(model, opt)
    b = _Baker(model, opt)
    if opt.flatten and (model.skins or model.animations):
        raise ConvertError(f"--flatten bakes node transforms into the meshes, which loses the "
                           f"{len(model.skins)} skin(s) and {len(model.animations)} animation(s); "
                           f"convert without --flatten")
    instances = model.mesh_instances() if opt.flatten else []
    if opt.flatten:
        meshes = []
        for inst in instances:
            mesh = model.meshes[inst.mesh]
            wm = inst.world_matrix
            nm = np.linalg.inv(wm[:3, :3]).T
            parts = []
            for p in mesh.primitives:
                q = gltf.Primitive(**{k: getattr(p, k) for k in p.__dataclass_fields__})
                q.positions = (np.c_[p.positions, np.ones(len(p.positions))] @ wm.T)[:, :3]
                if p.normals is not None:
                    q.normals = bq.unit(np.asarray(p.normals, dtype=np.float64) @ nm.T)
                q.targets = []
                parts += [(r, p.material, []) for r in _split_large(q)]
            meshes.append((mesh.name or model.nodes[inst.node].name or None, parts))
    else:
        meshes = [(m.name or None, [(r, p.material, list(m.weights)) for p in m.primitives
                                    for r in _split_large(p)]) for m in model.meshes]
    steps = len(meshes) + len(model.images) + len(model.animations)
    progress = _progress(steps, opt.progress)
    order = []
    try:
        if meshes:
            b.mesh_records(meshes, progress)
        remap, has_palette = b.textures(progress)
        b.materials(remap, has_palette)
        cam_ok = b.cameras()
        if not opt.flatten:
            order = b.node_order()
            new = b.nodes(order, cam_ok)
            b.skins(new)
            b.animations(new, progress)
        data = b.w.build()
    finally:
        progress.close()
    warnings = report.unstored(model, opt.flatten, remap, order, {i.mesh for i in instances}) + \
        report.data_warnings(model) + b.warnings
    return Result(data, warnings, b.texture_report, fxa.summarize(fxa.read_fxa(data)))


def write_output(data: bytes, out: str, source: str) -> None:
    """Writes the .fxa bytes or the C header (kind from the extension)."""
    ext = os.path.splitext(out)[1].lower()
    if ext == ".h":
        text = fxa.to_c_header(data, os.path.splitext(os.path.basename(out))[0], source)
        with open(out, "w") as f:
            f.write(text)
    else:
        with open(out, "wb") as f:
            f.write(data)
