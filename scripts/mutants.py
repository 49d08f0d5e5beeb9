#!/usr/bin/env python3
"""Planted bugs ("mutants") that the test suite must catch: each one is applied to a copy of
the tree, the test binaries named for it are built (host profile unless --profile san) and
run, and the mutant is "killed" when some test fails (or crashes, or times out) and
"survived" when every test still passes. Ends with `N mutants: K killed, S survived, A
anchor(s) missing`; exit status 1 if any mutant survived, an anchor was not found, or the
named tests already fail on the unmutated copy.

How it works: the working tree (tracked files plus untracked, not ignored ones, i.e. what
`git ls-files --cached --others --exclude-standard` lists: uncommitted edits included) is
copied to a temporary directory, with ../shared linked beside it so tests that read
../shared/models find it. The union of the named binaries is built and run there once
unmutated (they must pass), then per mutant: apply the edits, rebuild only those binaries
(make rebuilds just what the edit touches), run them, restore the files.

Updating the anchors (the core is being reorganised; expect to do this):
  Each mutant in MUTANTS below has, per layout of the core (LAYOUTS: the tree's is the one
  whose marker file exists), a list of edits (path, original, replacement[, count]).
  `original` is exact text (whitespace included) that must occur exactly `count` times
  (default 1) in `path`; all those occurrences are replaced. When code moves or changes,
  run `scripts/mutants.py --check` (no build, a second) to list every anchor that no longer
  matches, find the new place with `grep -rn 'some words of it' firmware/core`, and update
  path and text (keep the bug the same: the description says what it is). An anchor that
  matches nothing or too often is reported as "anchor missing" and fails the run. A mutant
  with no edits for the tree's layout is listed as "n/a" and does not fail it (a bug only
  one layout can have). When a layout is gone, delete its marker and its edits.
  `tests` names the binaries (tests/unit/NAME.cpp) that must kill the mutant.

Not part of `make test` (it rebuilds the core once per run): `make mutants`.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORE = "firmware/core/src/"
C = CORE

# The core's file layouts: the one whose marker file exists is the tree's. The rewrite
# moves the core from one folder ("flat") into per-stage folders ("staged"); a mutant lists
# its edits per layout. Once a layout is gone from the tree, delete its edits and marker.
LAYOUTS = {
    "flat": C + "fx_raster_tri.c",
    "staged": C + "raster/fx_setup.c",
}

# id, what, edits {layout: [(path, original, replacement[, count])]}, tests (binaries)
MUTANTS = [
    {
        "id": "alpha-test-half",
        "what": "the alpha test keeps fragments with alpha >= alpha_ref / 2 (RGBA texels)",
        "edits": {
            "flat": [(C + "fx_span_tex_generic.c", "if (st->alpha_test && c[3] < st->alpha_ref)",
                      "if (st->alpha_test && c[3] < st->alpha_ref / 2)")],
            "staged": [(C + "span/fx_span_body.h", "if ((key & FX_K_ATEST) && c[3] < ctx->state.alpha_ref)",
                        "if ((key & FX_K_ATEST) && c[3] < ctx->state.alpha_ref / 2)")],
        },
        "tests": ["test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "alpha-test-off",
        "what": "the alpha test switched off (RGBA texels)",
        "edits": {
            "flat": [(C + "fx_span_tex_generic.c", "if (st->alpha_test && c[3] < st->alpha_ref)",
                      "if (0 && st->alpha_test && c[3] < st->alpha_ref)")],
            "staged": [(C + "span/fx_span_body.h", "if ((key & FX_K_ATEST) && c[3] < ctx->state.alpha_ref)",
                        "if (0 && (key & FX_K_ATEST) && c[3] < ctx->state.alpha_ref)")],
        },
        "tests": ["test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "alpha-test-fast-path",
        "what": "a faster path for an opaque RGB565 texture on RGB565 skips the alpha test on vertex alpha",
        "edits": {
            "flat": [(C + "fx_span_tex.c", "if (ctx->sampler->reference || st->alpha_test || st->dither",
                      "if (ctx->sampler->reference || st->dither")],
            "staged": [(C + "span/fx_span_body.h", "!(key & (FX_K_DITHER | FX_K_ATEST))", "!(key & FX_K_DITHER)")],
        },
        "tests": ["test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "alpha-test-state-key",
        "what": "the alpha test left out of the draw-state key (no loop applies it)",
        "edits": {
            "staged": [(C + "frame/fx_context.c", "if (st->alpha_test)\n            key |= FX_K_ATEST;",
                        "if (0)\n            key |= FX_K_ATEST;")],
        },
        "tests": ["test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "alpha-test-palette-half",
        "what": "the alpha test on palette alpha (texel indices on a colour-mapped I8 target) at alpha_ref / 2",
        "edits": {
            "flat": [(C + "fx_span_tex_generic.c", "tex->palette_alpha[idx] < st->alpha_ref",
                      "tex->palette_alpha[idx] < st->alpha_ref / 2")],
            "staged": [(C + "span/fx_span_body.h", "tex->palette_alpha[idx] < ctx->state.alpha_ref",
                        "tex->palette_alpha[idx] < ctx->state.alpha_ref / 2")],
        },
        "tests": ["test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "gouraud-truncate",
        "what": "Gouraud colour planes truncated instead of rounded (no +1/2 bias)",
        "edits": {
            "flat": [(C + "fx_raster_tri.c", "(int64_t)prov->r * 65536, FX_BIAS);\n            plane",
                      "(int64_t)prov->r * 65536, 0);\n            plane"),
                     (C + "fx_raster_tri.c", "(int64_t)prov->g * 65536, FX_BIAS);\n            plane",
                      "(int64_t)prov->g * 65536, 0);\n            plane"),
                     (C + "fx_raster_tri.c", "(int64_t)v[2]->b * 65536, (int64_t)prov->b * 65536, FX_BIAS);",
                      "(int64_t)v[2]->b * 65536, (int64_t)prov->b * 65536, 0);")],
            "staged": [(C + "raster/fx_setup.c", "plane(S, T, FX_AR + ch, c[0], c[1], c[2], 23, 1u << 22, pc);",
                        "plane(S, T, FX_AR + ch, c[0], c[1], c[2], 23, 0, pc);"),
                       (C + "raster/fx_setup.c", "((uint32_t)c0 << 23) + (1u << 22));", "((uint32_t)c0 << 23));", 2)],
        },
        "tests": ["test_conformance_gouraud", "test_conformance_depth"],
    },
    {
        "id": "bias-zero",
        "what": "no 1/2 bias in the triangle set-up: colour and depth planes truncated",
        "edits": {
            "flat": [(C + "fx_raster_tri.c", "#define FX_BIAS 0x8000u", "#define FX_BIAS 0u")],
            "staged": [(C + "raster/fx_setup.c", "plane(S, T, FX_AR + ch, c[0], c[1], c[2], 23, 1u << 22, pc);",
                        "plane(S, T, FX_AR + ch, c[0], c[1], c[2], 23, 0, pc);"),
                       (C + "raster/fx_setup.c", "((uint32_t)c0 << 23) + (1u << 22));", "((uint32_t)c0 << 23));", 2),
                       (C + "raster/fx_setup.c", "(int32_t)((z2 > zc ? zc : z2) >> 1), 1u << 14,",
                        "(int32_t)((z2 > zc ? zc : z2) >> 1), 0,")],
        },
        "tests": ["test_conformance_gouraud", "test_conformance_depth"],
    },
    {
        "id": "persp-colour-truncate",
        "what": "perspective-correct colour truncated at each divide (no +1/2 after it)",
        "edits": {
            "flat": [(C + "fx_raster_tri.c", "c.r = unq(pr, q) + FX_BIAS;", "c.r = unq(pr, q);"),
                     (C + "fx_raster_tri.c", "c.g = unq(pg, q) + FX_BIAS;", "c.g = unq(pg, q);"),
                     (C + "fx_raster_tri.c", "c.b = unq(pb, q) + FX_BIAS;", "c.b = unq(pb, q);")],
            "staged": [(C + "span/fx_span_body.h", "return (c > (255u << 23) ? (255u << 23) : c) + (1u << 22);",
                        "return c > (255u << 23) ? (255u << 23) : c;")],
        },
        "tests": ["test_conformance_gouraud"],
    },
    {
        "id": "wrap-u-as-v-spans",
        "what": "the specialised textured loops wrap u with v's mode",
        "edits": {
            "flat": [(C + "fx_span_tex.inc", "ulo = sm->wrap_u == FX_WRAP_CLAMP", "ulo = sm->wrap_v == FX_WRAP_CLAMP"),
                     (C + "fx_span_tex.inc", "uhi = sm->wrap_u == FX_WRAP_CLAMP", "uhi = sm->wrap_v == FX_WRAP_CLAMP"),
                     (C + "fx_span_tex.inc", "umir = sm->wrap_u == FX_WRAP_MIRROR", "umir = sm->wrap_v == FX_WRAP_MIRROR")],
            "staged": [(C + "span/fx_span_body.h", "tx = fx__tex_wrap(tv->wrap_u, tx, lw);",
                        "tx = fx__tex_wrap(tv->wrap_v, tx, lw);")],
        },
        "tests": ["test_texture_conformance"],
    },
    {
        "id": "wrap-u-as-v-view",
        "what": "the texture view loaded per trapezoid takes v's wrap mode for u",
        "edits": {
            "staged": [(C + "span/fx_span_body.h", "tv.wrap_u = S->ctx->sampler->wrap_u,",
                        "tv.wrap_u = S->ctx->sampler->wrap_v,")],
        },
        "tests": ["test_texture_conformance"],
    },
    {
        "id": "wrap-u-as-v-setup",
        "what": "the set-up brings u into range by v's wrap mode (its period and clamping)",
        "edits": {
            "staged": [(C + "raster/fx_setup.c", "texel_coords(uc, tex->log2_w, ctx->sampler->wrap_u, tu);",
                        "texel_coords(uc, tex->log2_w, ctx->sampler->wrap_v, tu);")],
        },
        "tests": ["test_texture_conformance"],
    },
    {
        "id": "wrap-u-as-v-sampler",
        "what": "the reference sampler (generic loops, fx_texture_sample) wraps u with v's mode",
        "edits": {
            "flat": [(C + "fx_texture.c", "fx__tex_wrap(s->wrap_u,", "fx__tex_wrap(s->wrap_v,", 3)],
            "staged": [(C + "texture/fx_texture.c", "fx__tex_wrap(s->wrap_u,", "fx__tex_wrap(s->wrap_v,", 3)],
        },
        "tests": ["test_texture_conformance"],
    },
    {
        "id": "wrap-u-as-v-index",
        "what": "the palette-shaded loops (texel index look-up) wrap u with v's mode",
        "edits": {
            "flat": [(C + "fx_span_tex_generic.c", "fx__tex_wrap(sm->wrap_u,", "fx__tex_wrap(sm->wrap_v,")],
            "staged": [(C + "span/fx_span_body.h", "fx__tex_wrap(ctx->sampler->wrap_u, (int32_t)v->u",
                        "fx__tex_wrap(ctx->sampler->wrap_v, (int32_t)v->u")],
        },
        "tests": ["test_texture_conformance"],
    },
    {
        "id": "blend-div256",
        "what": "alpha blending divides by 256 instead of 255 (fx__blend_alpha)",
        "edits": {
            "flat": [(C + "fx_pixel_pack.h", "return fx__div255(s * a + d * (255 - a));",
                      "return (s * a + d * (255 - a) + 128) >> 8;")],
            "staged": [(C + "format/fx_pixel_pack.h", "return fx__div255(s * a + d * (255 - a));",
                        "return (s * a + d * (255 - a) + 128) >> 8;")],
        },
        "tests": ["test_raster_blend", "test_conformance_depth", "test_texture_conformance"],
    },
    {
        "id": "blend-div256-exact-ends",
        "what": "alpha blending by 256 with a' = a + (a >> 7) (exact at 0 and 255, off between)",
        "edits": {
            "flat": [(C + "fx_pixel_pack.h", "return fx__div255(s * a + d * (255 - a));",
                      "a += a >> 7;\n    return (s * a + d * (256 - a) + 128) >> 8;")],
            "staged": [(C + "format/fx_pixel_pack.h", "return fx__div255(s * a + d * (255 - a));",
                        "a += a >> 7;\n    return (s * a + d * (256 - a) + 128) >> 8;")],
        },
        "tests": ["test_raster_blend", "test_texture_conformance"],
    },
    {
        "id": "div255-by-256",
        "what": "fx__div255 divides by 256 (modulate, decal and blending all off by up to 1)",
        "edits": {
            "flat": [(C + "fx_pixel_pack.h", "return (x + (x >> 8)) >> 8;", "return x >> 8;")],
            "staged": [(C + "format/fx_pixel_pack.h", "return (x + (x >> 8)) >> 8;", "return x >> 8;")],
        },
        "tests": ["test_raster_blend", "test_conformance_depth", "test_texture_conformance", "test_texture_raster"],
    },
    {
        "id": "modulate-565-by-256",
        "what": "the RGB565 MODULATE shortcut divides t c by 256 instead of 255",
        "edits": {
            "staged": [(C + "texture/fx_texture.c", "& 255) * 257)", "& 255) * 256)", 2),
                       (C + "span/fx_span_body.h", "+ 32896u)", "+ 32768u)", 3)],
        },
        "tests": ["test_texture_raster", "test_texture_conformance"],
    },
    {
        "id": "recip-line-intercept",
        "what": "the reciprocals' table-free first estimate starts from a line 0.5 % low (the minimal configuration)",
        "edits": {
            "staged": [(C + "math/fx_arith.h", "y = 185043u - ((dh * 30840u) >> 14);",
                        "y = 184043u - ((dh * 30840u) >> 14);")],
        },
        "tests": ["test_arith_line"],
    },
    {
        "id": "round-shift-half-high",
        "what": "ARMv6-M's fx__round_shift64 adds 2^s instead of 2^(s - 1) for shifts above 32",
        "edits": {
            "staged": [(C + "math/fx_arith.h", "(uint64_t)(1u << (s - 33)) << 32;", "(uint64_t)(1u << (s - 32)) << 32;")],
        },
        "tests": ["test_arith"],
    },
    {
        "id": "udiv64-no-carry",
        "what": "the core's 64-bit divide drops the bit shifted out of the remainder (divisors >= 2^31 go wrong)",
        "edits": {
            "staged": [(C + "math/fx_arith.c", "        if (top || hi >= d) {", "        if ((top & 0u) || hi >= d) {")],
        },
        "tests": ["test_arith"],
    },
    {
        "id": "sdiv64-floor-rem",
        "what": "the edge set-up's signed 64-bit floor division keeps a negative dividend's remainder unreflected",
        "edits": {
            "staged": [(C + "math/fx_arith.h", "    *rem = r ? d - r : 0u;", "    *rem = r;")],
        },
        "tests": ["test_arith"],
    },
    {
        "id": "edge-near-ceil",
        "what": "the divide-free edge start (ARMv6-M) rounds an exact multiple of 16 up a pixel",
        "edits": {
            "staged": [(C + "raster/fx_setup.c", "    E->x = b ? (c >> 4) + 1 : (c + 15) >> 4;",
                        "    E->x = b ? (c >> 4) + 1 : (c + 16) >> 4;")],
        },
        "tests": ["test_raster_setup_nodiv"],
    },
    {
        "id": "edge-steep-bound",
        "what": "the divide-free step of an edge (ARMv6-M) also takes dx = 4 dy, whose quotient is 4",
        "edits": {
            "staged": [(C + "raster/fx_setup.c", "    if ((uint32_t)(dx + 4 * dy) < 8u * (uint32_t)dy) {",
                        "    if ((uint32_t)(dx + 4 * dy) <= 8u * (uint32_t)dy) {")],
        },
        "tests": ["test_raster_setup_nodiv"],
    },
]

DROP_PREFIXES = ("GTEST_", "TESTBRIDGE_")


def log(msg):
    print(msg, flush=True)


def tree_files():
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         cwd=REPO, check=True, stdout=subprocess.PIPE).stdout.decode()
    return [f for f in out.split("\0") if f and os.path.isfile(os.path.join(REPO, f))]


def copy_tree(dst):
    for rel in tree_files():
        target = os.path.join(dst, rel)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(os.path.join(REPO, rel), target)
    # ../shared beside the copy, as beside the repository (models the tests read)
    shared = os.path.realpath(os.path.join(REPO, "..", "shared"))
    if os.path.isdir(shared):
        os.symlink(shared, os.path.join(os.path.dirname(dst), "shared"))


def detect_layout(root):
    """The name of the core's layout in the tree at root, or None (none or several match)."""
    found = [name for name, marker in LAYOUTS.items() if os.path.isfile(os.path.join(root, marker))]
    return found[0] if len(found) == 1 else None


def check_anchors(root, m, layout):
    """Problems with the mutant's anchors in the tree at root (empty list: all fine)."""
    problems = []
    for e in m["edits"][layout]:
        path, orig, count = e[0], e[1], (e[3] if len(e) > 3 else 1)
        try:
            with open(os.path.join(root, path)) as fh:
                n = fh.read().count(orig)
        except OSError:
            problems.append(f"{path}: file not found")
            continue
        if n != count:
            problems.append(f"{path}: {orig!r} found {n} time(s), expected {count}")
    return problems


def apply(root, m, layout):
    saved = {}
    for e in m["edits"][layout]:
        path, orig, new = e[0], e[1], e[2]
        full = os.path.join(root, path)
        with open(full) as fh:
            text = fh.read()
        saved.setdefault(full, text)
        with open(full, "w") as fh:
            fh.write(text.replace(orig, new))
    return saved


def restore(saved):
    for full, text in saved.items():
        with open(full, "w") as fh:
            fh.write(text)
        now = time.time()
        os.utime(full, (now, now))  # newer than the mutated objects: make rebuilds them


def build(root, profile, tests, jobs):
    targets = [f"build/{profile}/tests/{t}" for t in tests]
    proc = subprocess.run(["make", "--no-print-directory", f"-j{jobs}", "B=build"] + targets, cwd=root,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    return proc.returncode == 0, proc.stdout.decode("utf-8", "replace")


def run_tests(root, profile, tests, timeout):
    """[(test binary, failed test names or a reason)] for every binary that did not pass."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(DROP_PREFIXES)}
    bad = []
    for t in tests:
        try:
            proc = subprocess.run([f"build/{profile}/tests/{t}"], cwd=root, env=env, timeout=timeout,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            bad.append((t, f"timed out after {timeout} s"))
            continue
        if proc.returncode != 0:
            out = proc.stdout.decode("utf-8", "replace")
            names = sorted(set(re.findall(r"^\[  FAILED  \] (\S+\.\S+?)(?: \(|,|$)", out, re.M)))
            bad.append((t, ", ".join(names) if names else f"exit status {proc.returncode}"))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ids", nargs="*", help="mutants to run (default: all); see --list")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--check", action="store_true", help="only check that every anchor matches (no build)")
    ap.add_argument("--profile", default="host", choices=["host", "san"], help="build profile (default host)")
    ap.add_argument("--jobs", type=int, default=2, help="make -j (default 2)")
    ap.add_argument("--tests", help="comma-separated test binaries to run for every mutant instead of "
                                    "each mutant's own (to find out which tests kill what)")
    ap.add_argument("--timeout", type=int, default=300, help="seconds per test binary (default 300)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copy (its path is printed)")
    args = ap.parse_args()

    if args.list:
        for m in MUTANTS:
            log(f"{m['id']:26s} {m['what']}\n{'':26s} tests: {', '.join(m['tests'])}; "
                f"layouts: {', '.join(m['edits'])}")
        return 0
    ids = {m["id"] for m in MUTANTS}
    unknown = [i for i in args.ids if i not in ids]
    if unknown:
        log("unknown mutant(s): " + ", ".join(unknown) + " (see --list)")
        return 2
    chosen = [m for m in MUTANTS if not args.ids or m["id"] in args.ids]
    override = [t for t in (args.tests or "").split(",") if t]

    layout = detect_layout(REPO)
    if layout is None:
        log("the core's layout is none of " + ", ".join(f"{k} ({v})" for k, v in LAYOUTS.items()) +
            ": update LAYOUTS in scripts/mutants.py")
        return 1
    na = [m for m in chosen if layout not in m["edits"]]
    for m in na:
        log(f"n/a       {m['id']}: no edits for the {layout} layout")
    chosen = [m for m in chosen if layout in m["edits"]]

    if args.check:
        missing = 0
        for m in chosen:
            for p in check_anchors(REPO, m, layout):
                log(f"anchor missing  {m['id']}: {p}")
                missing += 1
        log(f"{len(chosen)} mutants ({layout} layout), {missing} anchor(s) missing")
        return 1 if missing else 0

    base = tempfile.mkdtemp(prefix="fixel-mutants-")
    root = os.path.join(base, "tree")
    results = []
    try:
        copy_tree(root)
        log(f"copy of the working tree: {root}")
        todo = [m for m in chosen if not check_anchors(root, m, layout)]
        for m in chosen:
            if m not in todo:
                for p in check_anchors(root, m, layout):
                    log(f"anchor missing  {m['id']}: {p}")
                results.append((m["id"], "anchor missing"))
        all_tests = sorted({t for m in todo for t in (override or m["tests"])})
        if todo:
            t0 = time.monotonic()
            ok, out = build(root, args.profile, all_tests, args.jobs)
            if not ok:
                log("FAIL: the unmutated copy does not build:\n" + out[-3000:])
                return 1
            bad = run_tests(root, args.profile, all_tests, args.timeout)
            if bad:
                for t, why in bad:
                    log(f"FAIL: unmutated {t}: {why}")
                log("the named tests must pass before mutants mean anything")
                return 1
            log(f"unmutated: {len(all_tests)} test binaries ({args.profile}) built and passing "
                f"({time.monotonic() - t0:.0f} s)")
        for m in todo:
            tests = override or m["tests"]
            t0 = time.monotonic()
            saved = apply(root, m, layout)
            try:
                ok, out = build(root, args.profile, tests, args.jobs)
                if not ok:
                    status, detail = "killed", "does not build"
                else:
                    bad = run_tests(root, args.profile, tests, args.timeout)
                    status = "killed" if bad else "survived"
                    detail = "; ".join(f"{t}: {why}" for t, why in bad) if bad else \
                        "every test passed: " + ", ".join(tests)
            finally:
                restore(saved)
            results.append((m["id"], status))
            log(f"{status:9s} {m['id']} ({time.monotonic() - t0:.0f} s): {m['what']}\n          {detail}")
    finally:
        if args.keep:
            log(f"kept {base}")
        else:
            shutil.rmtree(base, ignore_errors=True)

    killed = sum(s == "killed" for _, s in results)
    survived = [i for i, s in results if s == "survived"]
    missing = [i for i, s in results if s == "anchor missing"]
    if survived:
        log("survived: " + ", ".join(survived))
    log(f"{len(results)} mutants ({layout} layout): {killed} killed, {len(survived)} survived, "
        f"{len(missing)} anchor(s) missing" + (f"; {len(na)} not in this layout" if na else ""))
    return 1 if survived or missing else 0


if __name__ == "__main__":
    sys.exit(main())
