"""Fixed-point quantisation of vertex data for the .fxa baker (docs/asset-format.md 2.2-2.3).

Positions and UVs: value = offset + q * scale in fx32 units (65536 = 1.0), q an int16.
The offset is the box centre rounded to fx32, scale = max(1, ceil(half_extent * 65536 /
32767)); q = round((v * 65536 - offset) / scale), so the decoded value is within half a
step, scale / 2 / 65536 units, of the float value (per axis).

Normals: int8 c / 127 of the unit normal (error <= 0.5 / 127 per component) or octahedral
i8 x 2 (the best of the four neighbouring grid points, see OCT_ERROR_BOUND).
Weights: at most 4 per vertex, u8, summing to exactly 255 (largest remainder).
"""

from __future__ import annotations

import numpy as np

FX_ONE = 65536
I16_MAX = 32767
I32_MIN, I32_MAX = -(1 << 31), (1 << 31) - 1
INT8_NORMAL_ERROR_BOUND = 0.5 / 127          # per component, vs the normalised normal
# Octahedral i8 x 2 with the best of 4 neighbours: the decoded unit vector is within this
# Euclidean distance of the unit normal (measured over 10^6 directions: 0.0111; bound with margin).
OCT_ERROR_BOUND = 0.012


class QuantiseError(ValueError):
    """A value that the format cannot hold (message names what and why)."""


def to_fx32(values, what: str = "value") -> np.ndarray:
    """float -> fx32 (round to nearest), QuantiseError if outside int32."""
    v = np.rint(np.asarray(values, dtype=np.float64) * FX_ONE)
    if v.size and (not np.all(np.isfinite(v)) or v.min() < I32_MIN or v.max() > I32_MAX):
        raise QuantiseError(f"{what} outside the fx32 range (|x| < 32768)")
    return v.astype(np.int64)


def quant_params(lo: np.ndarray, hi: np.ndarray, what: str):
    """(offset fx32, scale) per axis for data within [lo, hi] (float arrays)."""
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    offset = to_fx32((lo + hi) / 2, what)
    half = np.maximum(np.abs(hi * FX_ONE - offset), np.abs(lo * FX_ONE - offset))
    scale = np.maximum(1, np.ceil(half / I16_MAX)).astype(np.int64)
    if scale.max() > FX_ONE:
        raise QuantiseError(f"{what} span {float((hi - lo).max()):.6g} units exceeds the int16 "
                            f"range at the coarsest step (at most 65534 units)")
    if (offset - 32768 * scale).min() < I32_MIN or (offset + I16_MAX * scale).max() > I32_MAX:
        raise QuantiseError(f"{what} offset and span overflow fx32")
    return offset, scale


def quantise(values: np.ndarray, offset: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """int16 q with offset + q * scale nearest to values * 65536."""
    q = np.rint((np.asarray(values, dtype=np.float64) * FX_ONE - offset) / scale)
    return np.clip(q, -32768, I16_MAX).astype(np.int16)


def dequantise(q: np.ndarray, offset, scale) -> np.ndarray:
    """Decoded float values (as the board computes them, / 65536)."""
    return (np.asarray(offset, dtype=np.int64) + q.astype(np.int64) * np.asarray(scale)) / FX_ONE


def unit(n: np.ndarray) -> np.ndarray:
    n = np.asarray(n, dtype=np.float64)
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    return np.where(length > 0, n / np.where(length > 0, length, 1), np.array([0.0, 0.0, 1.0]))


def normals_int8(n: np.ndarray) -> np.ndarray:
    """(N, 4) int8: round(unit normal * 127), w = 0."""
    out = np.zeros((len(n), 4), dtype=np.int8)
    out[:, :3] = np.clip(np.rint(unit(n) * 127), -127, 127).astype(np.int8)
    return out


def oct_decode(e: np.ndarray) -> np.ndarray:
    """(N, 2) int8 octahedral -> unit vectors (the spec's decoding)."""
    x = e[:, 0].astype(np.float64) / 127
    y = e[:, 1].astype(np.float64) / 127
    z = 1 - np.abs(x) - np.abs(y)
    sx = np.where(x >= 0, 1.0, -1.0)
    sy = np.where(y >= 0, 1.0, -1.0)
    fx = np.where(z < 0, (1 - np.abs(y)) * sx, x)
    fy = np.where(z < 0, (1 - np.abs(x)) * sy, y)
    return unit(np.stack([fx, fy, z], axis=1))


def normals_oct(n: np.ndarray) -> np.ndarray:
    """(N, 2) int8 octahedral: the best of the 4 grid points around the exact encoding."""
    u = unit(n)
    p = u[:, :2] / np.sum(np.abs(u), axis=1, keepdims=True)
    neg = u[:, 2] < 0
    sx = np.where(p[:, 0] >= 0, 1.0, -1.0)
    sy = np.where(p[:, 1] >= 0, 1.0, -1.0)
    folded = np.stack([(1 - np.abs(p[:, 1])) * sx, (1 - np.abs(p[:, 0])) * sy], axis=1)
    p = np.where(neg[:, None], folded, p) * 127
    best, best_err = None, None
    for fx_ in (np.floor, np.ceil):
        for fy_ in (np.floor, np.ceil):
            cand = np.clip(np.stack([fx_(p[:, 0]), fy_(p[:, 1])], axis=1), -127, 127).astype(np.int8)
            err = np.linalg.norm(oct_decode(cand) - u, axis=1)
            if best is None:
                best, best_err = cand, err
            else:
                better = err < best_err
                best = np.where(better[:, None], cand, best)
                best_err = np.minimum(err, best_err)
    return best


def weights_u8(joints: np.ndarray, weights: np.ndarray, what: str):
    """The 4 largest weights of every vertex (of all joint sets) as u8 summing to 255, and
    their joint indices as u8. A vertex with no weight gets 255 on joint 0."""
    j = np.asarray(joints, dtype=np.int64)
    w = np.clip(np.asarray(weights, dtype=np.float64), 0, None)
    order = np.argsort(-w, axis=1, kind="stable")[:, :4]
    w4 = np.take_along_axis(w, order, axis=1)
    j4 = np.take_along_axis(j, order, axis=1)
    if w4.shape[1] < 4:
        pad = 4 - w4.shape[1]
        w4 = np.pad(w4, ((0, 0), (0, pad)))
        j4 = np.pad(j4, ((0, 0), (0, pad)))
    j4 = np.where(w4 > 0, j4, 0)
    total = w4.sum(axis=1)
    empty = total <= 0
    w4[empty] = (1.0, 0.0, 0.0, 0.0)
    j4[empty] = 0
    total = np.where(empty, 1.0, total)
    exact = w4 / total[:, None] * 255
    q = np.floor(exact).astype(np.int64)
    short = 255 - q.sum(axis=1)
    # Largest remainder: give the missing units to the largest fractional parts.
    rank = np.argsort(-(exact - q), axis=1, kind="stable")
    for k in range(4):
        col = rank[:, k]
        add = (short > k).astype(np.int64)
        q[np.arange(len(q)), col] += add
    if j4.size and j4.max() > 255:
        raise QuantiseError(f"{what}: joint index {int(j4.max())} does not fit u8 (at most 256 joints)")
    return j4.astype(np.uint8), q.astype(np.uint8)
