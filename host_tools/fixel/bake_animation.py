"""Animation samplers for .fxa: kept as in the file (every interpolation), or resampled to
LINEAR keys at a fixed rate (glTF evaluation rules: STEP holds, LINEAR lerps with slerp for
rotations, CUBICSPLINE is the Hermite spline with tangents scaled by the key interval)."""

from __future__ import annotations

import numpy as np

from . import fxa

INTERP = {"STEP": fxa.INTERP_STEP, "LINEAR": fxa.INTERP_LINEAR, "CUBICSPLINE": fxa.INTERP_CUBICSPLINE}
PATHS = {"translation": fxa.PATH_TRANSLATION, "rotation": fxa.PATH_ROTATION,
         "scale": fxa.PATH_SCALE, "weights": fxa.PATH_WEIGHTS}


def _slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    d = float(np.dot(a, b))
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + (b - a) * s
    else:
        th = np.arccos(d)
        q = (np.sin((1 - s) * th) * a + np.sin(s * th) * b) / np.sin(th)
    return q / np.linalg.norm(q)


def evaluate(sampler, t: float, rotation: bool) -> np.ndarray:
    """The sampler's value at time t (clamped to its key range)."""
    times, vals = sampler.times, sampler.values
    k = len(times)
    if k == 1 or t <= times[0]:
        return vals[0].astype(np.float64)
    if t >= times[-1]:
        return vals[-1].astype(np.float64)
    i = int(np.searchsorted(times, t, side="right")) - 1
    t0, t1 = float(times[i]), float(times[i + 1])
    dt = t1 - t0
    s = (t - t0) / dt if dt > 0 else 0.0
    a, b = vals[i].astype(np.float64), vals[i + 1].astype(np.float64)
    if sampler.interpolation == "STEP":
        return a
    if sampler.interpolation == "LINEAR":
        return _slerp(a, b, s) if rotation else a + (b - a) * s
    m0 = sampler.out_tangents[i].astype(np.float64) * dt
    m1 = sampler.in_tangents[i + 1].astype(np.float64) * dt
    s2, s3 = s * s, s * s * s
    v = (2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * b + (s3 - s2) * m1
    return v / np.linalg.norm(v) if rotation and np.linalg.norm(v) > 0 else v


def resample(sampler, hz: float, rotation: bool):
    """(times, values) of LINEAR keys every 1/hz seconds over the sampler's range (the last
    key time always included)."""
    t0, t1 = float(sampler.times[0]), float(sampler.times[-1])
    n = int(np.floor((t1 - t0) * hz + 1e-9)) + 1
    times = t0 + np.arange(n) / hz
    if times[-1] < t1 - 1e-9:
        times = np.append(times, t1)
    values = np.stack([evaluate(sampler, float(t), rotation) for t in times])
    return times, values
