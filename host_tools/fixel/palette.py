"""Palettes and palette-aware shading tables, built on the host (numpy only).

The tables are the ones the core builds at start-up (firmware/core/src/fx_palette.c), with
the same definitions (see firmware/core/include/fixel/fx_palette.h), so for one palette the
bytes are identical: `colormap(p, 32).tobytes()` is what `fx_colormap_build(p, n, 32, out)`
writes.

    nearest colour  index j < count minimising (R-r_j)^2 + (G-g_j)^2 + (B-b_j)^2, ties to the
                    lowest index; targets are integer RGB, round(n/d) = (2n + d) // (2d)
    colormap        rows x 256, row L: nearest(round(c * L / (rows-1))), row rows-1 = identity
    fogmap          rows x 256, row F: nearest(round((c * (rows-1-F) + fog * F) / (rows-1)))
    blend_table     256 x 256 [src][dst]: nearest(round((s*a + d*(255-a)) / 255))
    blend_table_additive  256 x 256 [src][dst]: nearest(min(255, s + d))
    build_lut       4096: the RGB444 -> index table of I8 targets, cell colour 17 * nibble
    entries of indices >= count are 0.

Quantisation for the asset baker: `median_cut`, `kmeans` (deterministic for a seed) and
`quantize` (optionally with ordered 4x4 Bayer dithering).

The distances are computed with a float32 matrix product: every operand and partial sum is
an integer below 2^24, so the result is exact and the arg-min is the integer one.
"""

import numpy as np

BLEND_HALF = 128  # alpha_255 of a 50 % translucency table, as FX_BLEND_HALF

_BAYER4 = np.array([[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]])
_CHUNK = 16384  # targets per distance matrix (16384 x 256 float32 = 16 MB)


def as_palette(palette):
    """A palette as an (n, 3) int64 array, 1 <= n <= 256; accepts (n, 3) arrays, nested
    lists or flat bytes of RGB triplets."""
    if isinstance(palette, (bytes, bytearray, memoryview)):
        palette = np.frombuffer(bytes(palette), dtype=np.uint8)
    p = np.asarray(palette)
    if p.ndim == 1:
        if p.size % 3:
            raise ValueError("a flat palette needs 3 bytes per entry")
        p = p.reshape(-1, 3)
    if p.ndim != 2 or p.shape[1] != 3 or not 1 <= p.shape[0] <= 256:
        raise ValueError(f"a palette is 1..256 RGB triplets, got shape {p.shape}")
    if p.min() < 0 or p.max() > 255:
        raise ValueError("palette channels must be 0..255")
    return p.astype(np.int64)


def nearest(palette, rgb):
    """The nearest palette index for each integer RGB triplet in rgb (..., 3): exact,
    squared RGB distance, ties to the lowest index. Returns an int64 array of shape (...)."""
    p = as_palette(palette)
    t = np.asarray(rgb, dtype=np.int64)
    shape = t.shape[:-1]
    t = t.reshape(-1, 3)
    if len(t) and (t.min() < 0 or t.max() > 255):
        raise ValueError("target channels must be 0..255")
    # |t - p|^2 - |t|^2 = [t, 1] . [-2p, |p|^2]: one product per target. Every term and
    # partial sum is an integer of magnitude < 2^20, so float32 holds it exactly.
    q = np.ones((len(t), 4), dtype=np.float32)
    q[:, :3] = t
    m = np.concatenate([-2 * p, (p * p).sum(axis=1)[:, None]], axis=1).T.astype(np.float32)
    out = np.empty(len(t), dtype=np.int64)
    for lo in range(0, len(t), _CHUNK):
        out[lo:lo + _CHUNK] = np.argmin(q[lo:lo + _CHUNK] @ m, axis=1)  # first: lowest index
    return out.reshape(shape)


def _round_div(n, d):
    return (2 * n + d) // (2 * d)


def _lerp_map(palette, rows, to):
    p = as_palette(palette)
    rows = int(rows)
    if not 2 <= rows <= 256:
        raise ValueError("rows must be 2..256")
    den = rows - 1
    w = np.arange(rows, dtype=np.int64)[:, None, None]
    target = _round_div(p[None, :, :] * (den - w) + np.asarray(to, dtype=np.int64) * w, den)
    out = np.zeros((rows, 256), dtype=np.uint8)
    out[:, :len(p)] = nearest(p, target)
    return out


def colormap(palette, rows=32):
    """rows x 256 colour map: row L scales every colour by L / (rows-1) (row 0 black, row
    rows-1 identity). Pick a row for a light level 0..255 with colormap_row()."""
    # lerp towards black by (rows-1-L)/(rows-1), i.e. c * L / (rows-1)
    return _lerp_map(palette, rows, (0, 0, 0))[::-1].copy()


def fogmap(palette, rows, fog_rgb):
    """rows x 256 fog map: row F blends every colour towards fog_rgb by F / (rows-1)."""
    fog = np.asarray(fog_rgb, dtype=np.int64)
    if fog.shape != (3,) or fog.min() < 0 or fog.max() > 255:
        raise ValueError("fog_rgb is one RGB triplet, 0..255")
    return _lerp_map(palette, rows, fog)


def _pair_table(palette, mix):
    p = as_palette(palette)
    n = len(p)
    target = mix(p[:, None, :], p[None, :, :])  # [src][dst]
    out = np.zeros((256, 256), dtype=np.uint8)
    out[:n, :n] = nearest(p, target)
    return out


def blend_table(palette, alpha_255=BLEND_HALF):
    """256 x 256 translucency table [src][dst], src weighted alpha_255 / 255 (the
    rasteriser's FX_BLEND_ALPHA mix)."""
    a = int(alpha_255)
    if not 0 <= a <= 255:
        raise ValueError("alpha_255 must be 0..255")
    return _pair_table(palette, lambda s, d: _round_div(s * a + d * (255 - a), 255))


def blend_table_additive(palette):
    """256 x 256 additive table [src][dst]: min(255, s + d) per channel (FX_BLEND_ADD)."""
    return _pair_table(palette, lambda s, d: np.minimum(255, s + d))


def build_lut(palette):
    """The 4096-entry RGB444 -> index table of I8 targets (fx_palette_build_lut)."""
    cell = np.arange(4096)
    rgb = np.stack([(cell >> 8) & 15, (cell >> 4) & 15, cell & 15], axis=1) * 17
    return nearest(palette, rgb).astype(np.uint8)


def colormap_row(level, rows):
    """The row of a rows-row colour or fog map for a level 0..255: round(level*(rows-1)/255)."""
    return _round_div(np.asarray(level, dtype=np.int64) * (int(rows) - 1), 255)


# ---- quantisation -----------------------------------------------------------------------

def _unique_colors(rgb_pixels):
    """The distinct colours of an (..., 3) uint8 array, ascending as 0xRRGGBB, with counts."""
    px = np.asarray(rgb_pixels)
    if px.shape[-1] != 3:
        raise ValueError("pixels are RGB triplets (..., 3)")
    px = px.reshape(-1, 3).astype(np.int64)
    if len(px) == 0:
        raise ValueError("no pixels")
    key = (px[:, 0] << 16) | (px[:, 1] << 8) | px[:, 2]
    keys, counts = np.unique(key, return_counts=True)
    colors = np.stack([keys >> 16, (keys >> 8) & 255, keys & 255], axis=1)
    return colors, counts.astype(np.int64)


def _round_half_up(x):
    return np.floor(np.asarray(x) + 0.5).astype(np.int64)


def _box_error(colors, weights):
    """Weighted squared error of a box's colours around their mean."""
    w = weights.astype(np.float64)
    mean = (colors * w[:, None]).sum(axis=0) / w.sum()
    return float((((colors - mean) ** 2).sum(axis=1) * w).sum())


def median_cut(rgb_pixels, n):
    """A palette of at most n colours ((m, 3) uint8, m = min(n, distinct colours)) by median
    cut: the box with the largest weighted squared error is split at the weighted median of
    its widest channel, until there are n boxes; each colour is its box's rounded weighted
    mean. Deterministic."""
    n = int(n)
    if not 1 <= n <= 256:
        raise ValueError("n must be 1..256")
    colors, counts = _unique_colors(rgb_pixels)
    boxes = [(colors, counts, _box_error(colors, counts))]
    while len(boxes) < n:
        # the splittable box (two or more colours) with the most error; the first on a tie
        best = -1
        for i, (c, _, err) in enumerate(boxes):
            if len(c) > 1 and (best < 0 or err > boxes[best][2]):
                best = i
        if best < 0:
            break
        c, w, _ = boxes.pop(best)
        axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
        order = np.argsort(c[:, axis], kind="stable")
        c, w = c[order], w[order]
        cum = np.cumsum(w)
        split = int(np.searchsorted(cum, cum[-1] / 2.0, side="left")) + 1
        split = min(max(split, 1), len(c) - 1)
        for part in ((c[:split], w[:split]), (c[split:], w[split:])):
            boxes.insert(best, (part[0], part[1], _box_error(*part)))
            best += 1
    pal = [_round_half_up((c * w[:, None]).sum(axis=0) / w.sum()) for c, w, _ in boxes]
    return np.clip(np.array(pal), 0, 255).astype(np.uint8)


_KMEANS_POINTS = 32768  # more distinct colours than this: merged per 5-bit cell first


def _merge_cells(colors, counts):
    """Colours sharing a 5-bit-per-channel cell merged into their rounded weighted mean
    (the means of the clusters are unchanged; only assignment gets coarser)."""
    cell = ((colors[:, 0] >> 3) << 10) | ((colors[:, 1] >> 3) << 5) | (colors[:, 2] >> 3)
    cells, inverse = np.unique(cell, return_inverse=True)
    w = np.bincount(inverse, weights=counts, minlength=len(cells))
    means = np.stack([np.bincount(inverse, weights=counts * colors[:, ch], minlength=len(cells))
                      for ch in range(3)], axis=1) / w[:, None]
    return _round_half_up(means), w.astype(np.int64)


def _sq_dist_to(colors, centre):
    d = colors - centre[None, :]
    return (d * d).sum(axis=1)


def kmeans(rgb_pixels, n, iterations=10, seed=0):
    """A palette of at most n colours ((m, 3) uint8) by k-means on the distinct colours
    weighted by their pixel counts: k-means++ seeding from numpy's default_rng(seed), then
    up to `iterations` Lloyd steps with centres rounded to integers (so assignment is the
    exact integer nearest search), an empty cluster re-seeded at the worst-served colour.
    More than 32768 distinct colours are first merged per 5-bit cell (rounded weighted
    mean). The same input and seed give the same palette."""
    n = int(n)
    if not 1 <= n <= 256:
        raise ValueError("n must be 1..256")
    colors, counts = _unique_colors(rgb_pixels)
    if len(colors) <= n:
        return colors.astype(np.uint8)
    if len(colors) > _KMEANS_POINTS:
        colors, counts = _merge_cells(colors, counts)
    rng = np.random.default_rng(seed)
    w = counts.astype(np.float64)
    centres = [colors[rng.choice(len(colors), p=w / w.sum())]]
    best_d = _sq_dist_to(colors, centres[0]).astype(np.float64)
    for _ in range(1, n):
        score = best_d * w
        total = score.sum()
        if total <= 0:
            break
        c = colors[rng.choice(len(colors), p=score / total)]
        centres.append(c)
        best_d = np.minimum(best_d, _sq_dist_to(colors, c))
    centres = np.array(centres, dtype=np.int64)
    assign = None
    for _ in range(int(iterations)):
        new_assign = nearest(centres, colors)
        if assign is not None and np.array_equal(new_assign, assign):
            break
        assign = new_assign
        k = len(centres)
        sw = np.bincount(assign, weights=w, minlength=k)
        sums = np.stack([np.bincount(assign, weights=w * colors[:, ch], minlength=k)
                         for ch in range(3)], axis=1)
        filled = sw > 0
        centres[filled] = _round_half_up(sums[filled] / sw[filled, None])
        for empty in np.flatnonzero(~filled):
            err = (((colors - centres[assign]) ** 2).sum(axis=1)) * w
            worst = int(np.argmax(err))
            centres[empty] = colors[worst]
            assign[worst] = empty
    return np.clip(centres, 0, 255).astype(np.uint8)


def _palette_step(p):
    """The mean distance from each palette entry to its nearest other entry."""
    if len(p) < 2:
        return 0.0
    d = ((p[:, None, :] - p[None, :, :]) ** 2).sum(axis=2).astype(np.float64)
    np.fill_diagonal(d, np.inf)
    return float(np.sqrt(d.min(axis=1)).mean())


def quantize(image, palette, dither=False):
    """Palette indices (H, W) uint8 for an (H, W, 3) image: the nearest entry of each pixel.
    dither=True adds an ordered 4x4 Bayer offset of +-1/2 of the palette's mean step
    (the mean distance between neighbouring entries) to all three channels first."""
    img = np.asarray(image)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ValueError("image must be (H, W, 3)")
    p = as_palette(palette)
    px = img.astype(np.int64)
    if dither:
        h, w = img.shape[:2]
        t = _BAYER4[np.arange(h)[:, None] & 3, np.arange(w)[None, :] & 3]
        offset = ((t + 0.5) / 16.0 - 0.5) * _palette_step(p)
        px = np.clip(_round_half_up(px + offset[:, :, None]), 0, 255)
    colors, inverse = np.unique(((px[..., 0] << 16) | (px[..., 1] << 8) | px[..., 2]).ravel(),
                                return_inverse=True)
    rgb = np.stack([colors >> 16, (colors >> 8) & 255, colors & 255], axis=1)
    return nearest(p, rgb)[inverse.ravel()].reshape(img.shape[:2]).astype(np.uint8)


def quantization_error(image, palette, indices):
    """Per-channel mean and max absolute error of palette[indices] against image."""
    img = np.asarray(image).astype(np.int64)
    err = np.abs(as_palette(palette)[np.asarray(indices)] - img)
    return {"mean": err.reshape(-1, 3).mean(axis=0).tolist(),
            "max": err.reshape(-1, 3).max(axis=0).tolist()}
