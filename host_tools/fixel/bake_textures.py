"""Texture baking for .fxa: power-of-two sizes, MIP chains, texel formats, model palettes.

Sizes: each side becomes the power of two nearest to it (in log scale), at most
max_size. Levels: level l+1 is the 2x2 box average of level l (rounded), down to 1 x 1.
Formats (docs/asset-format.md 2.6): RGB565, ARGB1555, ARGB4444 (channels rounded to
their bit depth), L8 (Rec. 601 luma), I8 / I4 (nearest entry of the model's palette).
"""

from __future__ import annotations

import os

import numpy as np
from PIL import Image as PILImage

from . import fxa, palette as pal

FORMATS = {"rgb565": fxa.TEX_RGB565, "argb1555": fxa.TEX_ARGB1555, "argb4444": fxa.TEX_ARGB4444,
           "l8": fxa.TEX_L8, "i8": fxa.TEX_I8, "i4": fxa.TEX_I4}
INDEXED = (fxa.TEX_I8, fxa.TEX_I4)


def has_alpha(rgba: np.ndarray) -> bool:
    return bool(rgba.shape[-1] == 4 and rgba[..., 3].min() < 255)


def format_for(name: str, rgba: np.ndarray) -> int:
    """The format code for --texture-format name ('auto': alpha -> ARGB4444 else RGB565)."""
    if name == "auto":
        return fxa.TEX_ARGB4444 if has_alpha(rgba) else fxa.TEX_RGB565
    return FORMATS[name]


def pot(n: int, max_size: int) -> int:
    """The power of two nearest n (log scale), at most max_size, at least 1."""
    k = max(0, int(round(np.log2(max(1, n)))))
    return int(min(1 << k, max_size))


def resize_pot(rgba: np.ndarray, max_size: int) -> np.ndarray:
    h, w = rgba.shape[:2]
    tw, th = pot(w, max_size), pot(h, max_size)
    if (tw, th) == (w, h):
        return rgba
    img = PILImage.fromarray(np.ascontiguousarray(rgba), "RGBA")
    return np.asarray(img.resize((tw, th), PILImage.LANCZOS if tw * th > 1 else PILImage.BOX))


def mip_chain(rgba: np.ndarray, mips: bool):
    """[level 0, level 1, ...] each (h, w, 4) uint8, down to 1 x 1 (just level 0 without mips)."""
    levels = [rgba]
    while mips and max(levels[-1].shape[:2]) > 1:
        a = levels[-1].astype(np.int64)
        h, w = a.shape[:2]
        if h > 1:
            a = a[0::2] + a[1::2]
        else:
            a = a * 2
        if w > 1:
            a = a[:, 0::2] + a[:, 1::2]
        else:
            a = a * 2
        levels.append(((a + 2) // 4).astype(np.uint8))
    return levels


def _bits(c: np.ndarray, bits: int) -> np.ndarray:
    m = (1 << bits) - 1
    return (c.astype(np.int64) * m + 127) // 255


def encode(level: np.ndarray, fmt: int, palette=None) -> bytes:
    """The texel bytes of one level in format fmt (rows top to bottom, no padding)."""
    r, g, b, a = (level[..., i].astype(np.int64) for i in range(4))
    if fmt == fxa.TEX_RGB565:
        v = (_bits(r, 5) << 11) | (_bits(g, 6) << 5) | _bits(b, 5)
        return v.astype("<u2").tobytes()
    if fmt == fxa.TEX_ARGB1555:
        v = ((a >= 128).astype(np.int64) << 15) | (_bits(r, 5) << 10) | (_bits(g, 5) << 5) | _bits(b, 5)
        return v.astype("<u2").tobytes()
    if fmt == fxa.TEX_ARGB4444:
        v = (_bits(a, 4) << 12) | (_bits(r, 4) << 8) | (_bits(g, 4) << 4) | _bits(b, 4)
        return v.astype("<u2").tobytes()
    if fmt == fxa.TEX_L8:
        y = (299 * r + 587 * g + 114 * b + 500) // 1000
        return y.astype(np.uint8).tobytes()
    idx = pal.quantize(level[..., :3], palette).astype(np.uint8)
    if fmt == fxa.TEX_I8:
        return idx.tobytes()
    h, w = idx.shape
    if w % 2:
        idx = np.pad(idx, ((0, 0), (0, 1)))
    return (idx[:, 0::2] | (idx[:, 1::2] << 4)).astype(np.uint8).tobytes()


def load_palette_file(path: str) -> np.ndarray:
    """A palette from FILE: an image (its distinct colours in row-major order of first use,
    at most 256) or raw RGB triplets (.pal/.act/.rgb/.bin: 3 bytes per entry)."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: palette file not found")
    ext = os.path.splitext(path)[1].lower()
    if ext in (".pal", ".act", ".rgb", ".bin", ".raw"):
        with open(path, "rb") as f:
            data = f.read()
        if not data or len(data) % 3 or len(data) > 768:
            raise ValueError(f"{path}: a raw palette is 1..256 RGB triplets ({len(data)} bytes)")
        return pal.as_palette(data).astype(np.uint8)
    try:
        img = np.asarray(PILImage.open(path).convert("RGB")).reshape(-1, 3)
    except Exception as exc:  # PIL raises many kinds
        raise ValueError(f"{path}: not a palette image ({exc})") from None
    _, first = np.unique(img, axis=0, return_index=True)
    colours = img[np.sort(first)]
    if len(colours) > 256:
        raise ValueError(f"{path}: {len(colours)} distinct colours, a palette has at most 256")
    return colours.astype(np.uint8)


def model_palette(images, material_colours, method: str, n: int) -> np.ndarray:
    """One palette for the whole model: from all textures' pixels and the material colours."""
    pixels = [im[..., :3].reshape(-1, 3) for im in images]
    if len(material_colours):
        # Weight material colours like a 16 x 16 patch so flat-shaded parts get entries too.
        pixels.append(np.repeat(np.asarray(material_colours, dtype=np.uint8).reshape(-1, 3), 256, axis=0))
    if not pixels:
        pixels = [np.array([[0, 0, 0], [255, 255, 255]], dtype=np.uint8)]
    allpix = np.concatenate(pixels).astype(np.uint8)
    if method == "kmeans":
        return np.asarray(pal.kmeans(allpix, n), dtype=np.uint8)
    return np.asarray(pal.median_cut(allpix, n), dtype=np.uint8)
