#!/usr/bin/env python3
"""Generates anchor_mesh.c: the anchor scene (shared/BENCH-SCENE.md) as const tables:
the two meshes, the projection and the eight poses' model-view matrices.

The page defines the geometry and the baked vertex colours with real numbers; computing them
here in double precision and rounding once gives every board the exact same tables (a
fixed-point sin/cos at startup would be off by an LSB here and there, and the colour formula
would round differently). Positions, normals and uv are Q16.16 (fx32), rounded to nearest;
colours are 8-bit, rounded half up and clamped to 0..255, alpha 255.

Usage: python3 gen_anchor_mesh.py [OUT.c]   (default: anchor_mesh.c beside this script)
tests/unit/test_scene_anchor.cpp recomputes the page's formulas and checks these tables.
"""

import math
import os
import sys

SLICES, STACKS = 32, 24
FX_ONE = 65536

CUBE_FACES = [  # (normal, colour) in the page's order +X, -X, +Y, -Y, +Z, -Z
    ((1, 0, 0), (230, 60, 60)),
    ((-1, 0, 0), (60, 200, 60)),
    ((0, 1, 0), (60, 90, 230)),
    ((0, -1, 0), (230, 220, 60)),
    ((0, 0, 1), (200, 70, 220)),
    ((0, 0, -1), (60, 210, 210)),
]
CUBE_CORNERS = [(-1, -1), (1, -1), (1, 1), (-1, 1)]


def fx(v):
    return int(math.floor(v * FX_ONE + 0.5))


def byte(v):
    return max(0, min(255, int(math.floor(v + 0.5))))


def sphere_color(x, y, z):
    d = 0.2 + 0.8 * max(0.0, 0.4 * x + 0.7 * y + 0.59 * z)
    return (byte(255 * d * (0.6 + 0.4 * x * x)), byte(255 * d * 0.8),
            byte(255 * d * (0.5 + 0.5 * y * y)), 255)


def sphere():
    verts, tris = [], []
    for i in range(STACKS + 1):
        theta = math.pi * i / STACKS
        for j in range(SLICES + 1):
            phi = 2 * math.pi * j / SLICES
            p = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            verts.append((p, sphere_color(*p), (j / SLICES, i / STACKS), p))
    for i in range(STACKS):
        for j in range(SLICES):
            a = i * (SLICES + 1) + j
            b = a + SLICES + 1
            if i != 0:
                tris.append((a, b, a + 1))
            if i != STACKS - 1:
                tris.append((a + 1, b, b + 1))
    return verts, tris


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def cube():
    verts, tris = [], []
    for n, rgb in CUBE_FACES:
        u = (1, 0, 0) if n[1] != 0 else (0, 1, 0)
        w = cross(n, u)
        base = len(verts)
        for k, (s, t) in enumerate(CUBE_CORNERS):
            p = tuple(n[c] + s * u[c] + t * w[c] for c in range(3))
            shade = 0.75 if k % 2 == 0 else 1.0
            col = tuple(byte(c * shade) for c in rgb) + (255,)
            verts.append((p, col, ((s + 1) / 2, (t + 1) / 2), n))
        tris += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return verts, tris


def rotate(angle, axis):
    """glRotate: right-handed rotation by angle (radians) about axis (normalised here)."""
    n = math.sqrt(sum(c * c for c in axis))
    x, y, z = (c / n for c in axis)
    c, s = math.cos(angle), math.sin(angle)
    k = 1 - c
    return [[x * x * k + c, x * y * k - z * s, x * z * k + y * s, 0],
            [y * x * k + z * s, y * y * k + c, y * z * k - x * s, 0],
            [x * z * k - y * s, y * z * k + x * s, z * z * k + c, 0],
            [0, 0, 0, 1]]


def translate(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def scale(s):
    return [[s, 0, 0, 0], [0, s, 0, 0], [0, 0, s, 0], [0, 0, 0, 1]]


def mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def frustum(l, r, b, t, n, f):
    return [[2 * n / (r - l), 0, (r + l) / (r - l), 0],
            [0, 2 * n / (t - b), (t + b) / (t - b), 0],
            [0, 0, -(f + n) / (f - n), -2 * f * n / (f - n)],
            [0, 0, -1, 0]]


def poses():
    """The page's model-view matrices for k = 0..7: (cube, sphere)."""
    out = []
    for k in range(8):
        a = 2 * math.pi * k / 8
        cube_mv = mul(mul(translate(-1.0, 0.35, -3.6), rotate(a + 0.3, (1, 1, 0.3))), scale(0.55))
        sphere_mv = mul(translate(0.45, -0.15, -2.5), rotate(a, (0.2, 1, 0)))
        out.append((cube_mv, sphere_mv))
    return out


def column_major(m):
    return [str(fx(m[r][c])) for c in range(4) for r in range(4)]


def emit_matrices():
    proj = column_major(frustum(-0.5, 0.5, -0.375, 0.375, 0.5, 10.0))
    cube = ",\n".join("    {" + ", ".join(column_major(c)) + "}" for c, _ in poses())
    sphere = ",\n".join("    {" + ", ".join(column_major(s)) + "}" for _, s in poses())
    return f"""
/* glFrustum(-0.5, 0.5, -0.375, 0.375, 0.5, 10.0), column-major. */
const fx32 anchor_projection[16] = {{
    {", ".join(proj)}
}};
/* Model-view matrices of pose k (column-major): cube T(-1, 0.35, -3.6) R(a + 0.3, (1, 1, 0.3))
 * S(0.55), sphere T(0.45, -0.15, -2.5) R(a, (0.2, 1, 0)), a = 2 pi k / 8, R as glRotate. */
const fx32 anchor_cube_modelview[ANCHOR_POSES][16] = {{
{cube}
}};
const fx32 anchor_sphere_modelview[ANCHOR_POSES][16] = {{
{sphere}
}};
"""


def rows(items, per_line):
    out = []
    for k in range(0, len(items), per_line):
        out.append("    " + ", ".join(items[k:k + per_line]) + ",")
    return "\n".join(out)


def emit_mesh(name, verts, tris):
    pos = [str(fx(c)) for v in verts for c in v[0]]
    col = [str(c) for v in verts for c in v[1]]
    uv = [str(fx(c)) for v in verts for c in v[2]]
    nrm = [str(fx(c)) for v in verts for c in v[3]]
    idx = [str(i) for t in tris for i in t]
    nv, nt = len(verts), len(tris)
    return f"""
const fx32 anchor_{name}_position[{nv} * 3] = {{
{rows(pos, 9)}
}};
const uint8_t anchor_{name}_color[{nv} * 4] = {{
{rows(col, 16)}
}};
const fx32 anchor_{name}_uv[{nv} * 2] = {{
{rows(uv, 8)}
}};
const fx32 anchor_{name}_normal[{nv} * 3] = {{
{rows(nrm, 9)}
}};
const uint16_t anchor_{name}_index[{nt} * 3] = {{
{rows(idx, 18)}
}};
"""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "anchor_mesh.c")
    sv, st = sphere()
    cv, ct = cube()
    assert (len(sv), len(st), len(cv), len(ct)) == (825, 1472, 24, 12)
    text = ("/* Generated by gen_anchor_mesh.py from shared/BENCH-SCENE.md: do not edit. */\n"
            "#include \"anchor_scene.h\"\n"
            + emit_mesh("sphere", sv, st) + emit_mesh("cube", cv, ct) + emit_matrices())
    with open(out, "w") as fh:
        fh.write(text)


if __name__ == "__main__":
    main()
