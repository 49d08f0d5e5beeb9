#!/usr/bin/env python3
"""`make bench`: instruction counts of the anchor scene (shared/BENCH-SCENE.md), Gouraud variant.

For each of the eight poses it runs the host benchmark program twice: natively for the frame
statistics (covered pixels, triangles) and under `valgrind --tool=callgrind
--toggle-collect=<frame function>` for the instructions the frame function executes (the
whole frame, clear of colour and depth included). It adds code sizes (arm-none-eabi-size of
the Cortex-M libraries, size of a host -Os build) and the RAM the frame needs, prints a table
beside the other renderers' figures and writes everything to BUILD/bench/results.json
(keys documented in docs/bench.md).
"""

import argparse
import json
import os
import re
import subprocess
import sys

# shared/BENCH-SCENE.md, instructions per frame (millions). None: not measured there.
REFERENCE = [
    # name, variant, x86_64, cortex-m4f, cortex-m0plus
    ("small3dlib (integer)", "gouraud", 5.67, 2.86, 5.98),
    ("small3dlib", "texture", 6.33, 3.02, 6.88),
    ("TinyGL", "gouraud", 4.85, 3.10, 32.4),
    ("TinyGL", "texture", 6.32, 3.91, 42.2),
    ("raylib rlsw", "gouraud", 5.97, 4.56, 82.0),
    ("PortableGL", "gouraud", 18.9, 9.73, 237.0),
    ("tgx (float)", "lit gouraud", 3.27, 1.48, 30.7),
    ("tgx", "lit texture", 4.98, 2.19, 53.3),
]
GOURAUD_VARIANTS = ("gouraud", "lit gouraud")
TARGETS = ("x86_64", "cortex-m4f", "cortex-m0plus")
POSES = 8


def run_json(cmd):
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def save_png(raw, png, width, height):
    """The frame a pose rendered, as a PNG to look at (skipped without numpy/Pillow)."""
    try:
        import numpy as np
        from PIL import Image
    except ImportError:
        return
    p = np.fromfile(raw, dtype="<u2").reshape(height, width).astype(np.uint32)
    r, g, b = p >> 11, (p >> 5) & 63, p & 31
    rgb = np.stack([(r << 3) | (r >> 2), (g << 2) | (g >> 4), (b << 3) | (b >> 2)], axis=2)
    Image.fromarray(rgb.astype(np.uint8), "RGB").save(png)
    os.remove(raw)


# The textured variant (BENCH-SCENE.md: 256x256 RGB565 checker, nearest, perspective-correct),
# once with a divide every 8 pixels and once affine.
TEXTURED_MODES = {
    "persp_step_8": ["--textured", "--persp-step", "8"],
    "affine": ["--textured", "--persp-step", "0"],
}
TEXTURE_VARIANTS = ("texture", "lit texture")


def textured_runs(bench, function, outdir):
    runs = {}
    for name, extra in TEXTURED_MODES.items():
        counts, pixels, crcs = [], [], []
        for k in range(POSES):
            stats = run_json([bench, "--pose", str(k), "--json", *extra])
            pixels.append(stats["covered_pixels"])
            crcs.append(stats["frame_crc32"])
            counts.append(callgrind_count(bench, k, function,
                                          os.path.join(outdir, f"callgrind.textured_{name}.pose{k}.out"), extra))
        per_frame = sum(counts) / POSES
        runs[name] = {"args": extra, "per_pose": counts, "instructions_per_frame": per_frame,
                      "instructions_per_pixel": per_frame / (sum(pixels) / POSES),
                      "frame_crc32": crcs}
    return runs


# Banded runs of the same frame (not on the page: what a board with little RAM pays).
BAND_MODES = {
    "picture_loop_band40": ["--band-height", "40"],
    "bin_mode_band40": ["--band-height", "40", "--bin", str(48 * 1024)],
}


def callgrind_count(bench, pose, function, outfile, extra=()):
    """Instructions executed inside `function` (callees included) for one pose's frame."""
    cmd = ["valgrind", "--tool=callgrind", f"--toggle-collect={function}",
           f"--callgrind-out-file={outfile}", bench, "--pose", str(pose), *extra]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(outfile) as fh:
        for line in fh:
            m = re.match(r"(summary|totals):\s+(\d+)", line)
            if m:
                return int(m.group(2))
    raise RuntimeError(f"no instruction total in {outfile}")


# Source files of the core by pipeline stage, for the per-stage split of the profile.
STAGES = [
    ("clear", ("fx_pixel_format", "fx_frame", "fx_context")),
    ("vertex stage (transform, outcodes, clip, project, fetch)", ("fx_pipeline", "fx_clip", "fx_project", "fx_transform", "fx_mat", "fx_math", "fx_vec")),
    ("pixels (span loops)", ("fx_span",)),
    ("triangle set-up, edge walk, culling", ("fx_raster", "fx_tri", "fx_trap")),
]


def stage_of(path):
    name = os.path.basename(path)
    for stage, prefixes in STAGES:
        if name.startswith(prefixes):
            return stage
    return "other (app, libc)"


def profile(outfile, top=12):
    """The functions that executed most instructions themselves (callgrind_annotate)."""
    try:
        text = subprocess.run(["callgrind_annotate", "--inclusive=no", outfile], check=True,
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return []
    rows = []
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(\S+?):(\S+)", line)
        if m and m.group(3) != "TOTALS":
            rows.append({"function": m.group(3), "file": m.group(2),
                         "instructions": int(m.group(1).replace(",", ""))})
    return rows if top is None else rows[:top]


def stages(outfile):
    """Self instructions summed per pipeline stage."""
    out = {}
    for row in profile(outfile, top=None):
        out[stage_of(row["file"])] = out.get(stage_of(row["file"]), 0) + row["instructions"]
    return out


def size_of(tool, archive):
    """text/data/bss summed over an archive's objects, or None when it cannot be measured."""
    if not os.path.exists(archive):
        return None
    try:
        out = subprocess.run([tool, "-t", archive], check=True, stdout=subprocess.PIPE,
                             stderr=subprocess.DEVNULL, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    for line in out.splitlines():
        if "(TOTALS)" in line:
            text, data, bss = (int(v) for v in line.split()[:3])
            return {"text": text, "data": data, "bss": bss, "archive": archive}
    return None


def linked_size(mapfile):
    """Bytes of code + const data each archive contributes to a --gc-sections link (GNU ld map)."""
    if not os.path.exists(mapfile):
        return None
    with open(mapfile) as fh:
        text = fh.read()
    start = text.find("Linker script and memory map")
    if start < 0:
        return None
    sizes = {"core": 0, "app": 0, "libc_libgcc": 0}
    pattern = re.compile(r"^ (\.(?:text|rodata)\S*)\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)", re.M)
    for m in pattern.finditer(text, start):
        owner = m.group(3)
        size = int(m.group(2), 16)
        if "libfixel.a" in owner:
            sizes["core"] += size
        elif "libfxapps.a" in owner or owner.endswith(".o"):
            sizes["app"] += size
        else:
            sizes["libc_libgcc"] += size
    sizes["map"] = mapfile
    sizes["helper_calls"] = helper_calls(mapfile[:-4] + ".elf")
    return sizes


def helper_calls(elf):
    """Which functions of the link call a libgcc arithmetic helper (soft divide, 64-bit
    shifts, soft float): {function: [helpers]}. Divides are slow on cores without one."""
    try:
        text = subprocess.run(["arm-none-eabi-objdump", "-d", elf], check=True,
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    calls, fn = {}, None
    for line in text.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            fn = m.group(1)
            continue
        m = re.search(r"\sbl\s+[0-9a-f]+ <(__aeabi_\w+|__\w+[sd]f\d?)>", line)
        if m and fn and not fn.startswith("__"):
            calls.setdefault(fn, set()).add(m.group(1))
    return {k: sorted(v) for k, v in sorted(calls.items())}


def reference_table():
    rows = []
    for name, variant, *figures in REFERENCE:
        rows.append({"renderer": name, "variant": variant,
                     **{t: f * 1e6 for t, f in zip(TARGETS, figures)}})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--bench", help="the benchmark program (default BUILD/bin/fixel-bench)")
    ap.add_argument("--out", help="results file (default BUILD/bench/results.json)")
    args = ap.parse_args()
    bench = args.bench or os.path.join(args.build, "bin", "fixel-bench")
    outdir = os.path.join(args.build, "bench")
    os.makedirs(outdir, exist_ok=True)
    out = args.out or os.path.join(outdir, "results.json")

    info = run_json([bench, "--info"])
    function = info["frame_function"]
    poses = []
    for k in range(POSES):
        raw = os.path.join(outdir, f"pose{k}.rgb565")
        stats = run_json([bench, "--pose", str(k), "--json", "--frame-out", raw])
        save_png(raw, os.path.join(outdir, f"pose{k}.png"), info["width"], info["height"])
        stats["instructions"] = {"x86_64": callgrind_count(
            bench, k, function, os.path.join(outdir, f"callgrind.pose{k}.out"))}
        poses.append(stats)
        print(f"pose {k}: {stats['instructions']['x86_64']:>10,} instructions, "
              f"{stats['covered_pixels']:>6,} pixels", flush=True)
    again = callgrind_count(bench, 0, function, os.path.join(outdir, "callgrind.repeat.out"))
    repeatable = again == poses[0]["instructions"]["x86_64"]

    band_modes = {}
    for name, extra in BAND_MODES.items():
        counts, crcs, status = [], [], []
        for k in range(POSES):
            stats = run_json([bench, "--pose", str(k), "--json", *extra])
            crcs.append(stats["frame_crc32"] == poses[k]["frame_crc32"])
            status.append(stats["frame_status"])
            counts.append(callgrind_count(bench, k, function,
                                          os.path.join(outdir, f"callgrind.{name}.pose{k}.out"), extra))
        band_modes[name] = {"args": extra, "per_pose": counts,
                            "instructions_per_frame": sum(counts) / POSES,
                            "same_frame_as_full": all(crcs), "frame_status": status,
                            "bin_arena_used_max": None}
        if "--bin" in extra:
            used = [run_json([bench, "--pose", str(k), "--json", *extra])["bin_arena_used"]
                    for k in range(POSES)]
            band_modes[name]["bin_arena_used_max"] = max(used)

    textured = textured_runs(bench, function, outdir)

    per_frame = sum(p["instructions"]["x86_64"] for p in poses) / POSES
    pixels = sum(p["covered_pixels"] for p in poses) / POSES
    refs = reference_table()
    gouraud = [r for r in refs if r["variant"] in GOURAUD_VARIANTS]
    best = min(gouraud, key=lambda r: r["x86_64"])
    target = best["x86_64"] / 2

    results = {
        "scene": "anchor",
        "variant": "gouraud",
        "frame_function": function,
        "width": info["width"], "height": info["height"], "format": info["format"],
        "poses": poses,
        "covered_pixels_mean": pixels,
        "targets": {
            "x86_64": {
                "tool": "valgrind --tool=callgrind --toggle-collect=" + function,
                "compiler": info.get("compiler", "gcc -O2"),
                "instructions_per_frame": per_frame,
                "instructions_per_pixel": per_frame / pixels,
                "per_pose": [p["instructions"]["x86_64"] for p in poses],
                "repeatable": repeatable,
                "best_reference": {"renderer": best["renderer"], "instructions_per_frame": best["x86_64"]},
                "ratio_to_best": per_frame / best["x86_64"],
                "target_instructions_per_frame": target,
                "meets_target": per_frame <= target,
                "band_modes": band_modes,
            },
            # Counted under QEMU by a later issue; left empty rather than guessed.
            "cortex-m4f": None,
            "cortex-m0plus": None,
        },
        "profile_pose0": profile(os.path.join(outdir, "callgrind.pose0.out")),
        "stages_pose0": stages(os.path.join(outdir, "callgrind.pose0.out")),
        "reference": refs,
        "code_size": {
            "m0plus_O2": size_of("arm-none-eabi-size", os.path.join(args.build, "m0plus", "libfixel.a")),
            "m4f_O2": size_of("arm-none-eabi-size", os.path.join(args.build, "m4f", "libfixel.a")),
            "host_Os": size_of("size", os.path.join(args.build, "host-Os", "libfixel.a")),
            "m0plus_Os": size_of("arm-none-eabi-size", os.path.join(args.build, "m0plus-Os", "libfixel.a")),
            "m4f_Os": size_of("arm-none-eabi-size", os.path.join(args.build, "m4f-Os", "libfixel.a")),
        },
        # What the anchor scene's link really pulls in (-Os, --gc-sections): core = libfixel
        # code + const data, app = the scene (its meshes are const tables), libc_libgcc.
        "linked_size": {
            "m0plus_Os": linked_size(os.path.join(args.build, "m0plus-Os", "anchor_link.map")),
            "m4f_Os": linked_size(os.path.join(args.build, "m4f-Os", "anchor_link.map")),
            # FX_CONFIG_* switches off except the RGB565 Gouraud + depth loops (mk/apps.mk)
            "m0plus_Os_minimal": linked_size(os.path.join(args.build, "m0plus-min", "anchor_link.map")),
        },
        "ram": info["ram"],
        # x86-64 instructions per frame of the textured variant, beside the page's textured
        # renderers (docs/bench.md).
        "textured": {
            "modes": textured,
            "reference": [r for r in refs if r["variant"] in TEXTURE_VARIANTS],
        },
    }
    with open(out, "w") as fh:
        json.dump(results, fh, indent=2)
        fh.write("\n")

    x86 = results["targets"]["x86_64"]
    print()
    print("anchor scene, Gouraud, 320x240 RGB565 + 16-bit depth: instructions per frame (x86-64)")
    print(f"  {'renderer':<24}{'variant':<14}{'x86-64':>10}{'vs fixel':>10}")
    print(f"  {'fixel':<24}{'gouraud':<14}{per_frame / 1e6:>9.3f}M{1.0:>9.2f}x")
    for r in refs:
        if r["variant"] in GOURAUD_VARIANTS:
            print(f"  {r['renderer']:<24}{r['variant']:<14}{r['x86_64'] / 1e6:>9.2f}M"
                  f"{r['x86_64'] / per_frame:>9.2f}x")
    print(f"  per covered pixel: {x86['instructions_per_pixel']:.1f} instructions "
          f"({pixels:,.0f} pixels on average)")
    print(f"  best other: {best['renderer']} {best['x86_64'] / 1e6:.2f}M; fixel / best = "
          f"{x86['ratio_to_best']:.3f}; target (half the best) {target / 1e6:.3f}M: "
          f"{'met' if x86['meets_target'] else 'NOT met'}")
    print(f"  repeatable (pose 0 counted twice): {'yes' if repeatable else 'NO'}")
    print("  textured variant (256x256 RGB565 checker, nearest, texture x vertex colour):")
    for name, m in textured.items():
        print(f"    fixel {name:<22}{m['instructions_per_frame'] / 1e6:>9.3f}M"
              f"  ({m['instructions_per_pixel']:.1f} per covered pixel)")
    for r in results["textured"]["reference"]:
        print(f"    {r['renderer'] + ' ' + r['variant']:<28}{r['x86_64'] / 1e6:>9.2f}M")
    for name, m in band_modes.items():
        extra = f", arena used up to {m['bin_arena_used_max']:,} B" if m["bin_arena_used_max"] else ""
        print(f"  {name}: {m['instructions_per_frame'] / 1e6:.3f}M per frame"
              f" ({m['instructions_per_frame'] / per_frame:.2f}x the full frame), same frame: "
              f"{'yes' if m['same_frame_as_full'] else 'NO'}{extra}")
    if results["stages_pose0"]:
        total0 = poses[0]["instructions"]["x86_64"]
        print("  pose 0 by stage:")
        for name, n in sorted(results["stages_pose0"].items(), key=lambda kv: -kv[1]):
            print(f"    {n:>9,}  {100.0 * n / total0:5.1f}%  {name}")
    if results["profile_pose0"]:
        print("  where pose 0's instructions go (self, callgrind_annotate):")
        for row in results["profile_pose0"][:8]:
            print(f"    {row['instructions']:>9,}  {row['function']}  ({row['file']})")
    for key, s in results["code_size"].items():
        if s:
            print(f"  core code {key}: text {s['text']:,} B, data {s['data']:,} B, bss {s['bss']:,} B")
    for key, s in results["linked_size"].items():
        if s:
            print(f"  anchor scene link {key} (--gc-sections): core {s['core']:,} B, "
                  f"app {s['app']:,} B (meshes), libc/libgcc {s['libc_libgcc']:,} B")
            divides = {f: [h for h in hs if "div" in h] for f, hs in (s.get("helper_calls") or {}).items()}
            divides = {f: hs for f, hs in divides.items() if hs}
            if key == "m0plus_Os" and divides:
                print("    software divides called (M0+ has no divide instruction): " + "; ".join(
                    f"{f} ({', '.join(h)})" for f, h in divides.items()))
    ram = info["ram"]
    print("  RAM for the frame: " + ", ".join(f"{k[:-6]} {v:,} B" for k, v in ram.items()
                                            if k.endswith("_bytes")))
    print(f"  results: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
