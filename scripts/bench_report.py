#!/usr/bin/env python3
"""`make bench`: instruction counts of the anchor scene (shared/BENCH-SCENE.md) on x86-64,
Cortex-M4F and Cortex-M0+, Gouraud and textured, beside the page's other renderers.

x86-64: for each of the eight poses the host benchmark program runs natively (frame
statistics, the frame) and under `valgrind --tool=callgrind --toggle-collect=<frame function>`
(the instructions the frame function executes, clear of colour and depth included).
Cortex-M0+ and M4F: the bare-metal images BUILD/<profile>/anchor-bench.elf run under QEMU with
fixel's TCG plugin (scripts/bench_qemu.py), which counts the Thumb instructions of each frame
exactly and profiles them per function, libgcc helpers and their callers included. Every
figure is counted at -O2 (the headline) and -Os; the Cortex-M frames must be byte-identical to
the host's. It adds the 32 KB banded configuration (RAM included, its cost beside the full frame's), code sizes and
the RAM of a frame, prints a table beside the page's figures and writes everything to
BUILD/bench/results.json (keys documented in docs/bench.md).
"""

import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_qemu  # noqa: E402
import code_size  # noqa: E402
from code_size import linked_size  # noqa: E402

# shared/BENCH-SCENE.md's table (re-measured 2026-12-17): instructions per frame in millions on
# x86-64, Cortex-M4F, Cortex-M0+, and covered pixels. The page withdrew its earlier figures
# (about twice these) and the rows it did not re-measure (raylib rlsw, PortableGL): they are gone.
REFERENCE = [
    # renderer, the page's variant, fixel's variant it stands beside, x86_64, m4f, m0plus, covered px
    ("small3dlib", "Gouraud", "gouraud", 2.91, 3.17, 6.23, 18145),
    ("small3dlib", "texture, perspective every 8 px", "textured", 4.15, 4.08, 8.78, 18145),
    ("TinyGL", "Gouraud", "gouraud", 2.52, 3.11, 27.7, 18607),
    ("TinyGL", "texture, perspective every 8 px", "textured", 3.04, 3.67, 39.8, 18607),
    ("tgx", "Gouraud, vertex colours", "gouraud", 1.73, 1.55, 30.4, 18601),
    ("tgx", "lit Gouraud (one light)", "gouraud", 1.63, 1.47, 30.5, 18601),
    ("tgx", "lit texture, perspective every pixel", "textured", 2.46, 2.15, 50.9, 18601),
]
CORES = ("x86_64", "cortex_m4f", "cortex_m0plus")
CORE_TITLES = {"x86_64": "x86-64", "cortex_m4f": "Cortex-M4F", "cortex_m0plus": "Cortex-M0+"}
VARIANTS = ("gouraud", "textured")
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


# The textured variant (BENCH-SCENE.md: 256x256 RGB565 checker, nearest, perspective-correct),
# once with a divide every 8 pixels and once affine.
TEXTURED_MODES = {
    "persp_step_8": ["--textured", "--persp-step", "8"],
    "affine": ["--textured", "--persp-step", "0"],
}
# Their frames' names in the frames folder (the Cortex-M images' variants: bench_qemu.VARIANTS).
TEXTURED_FRAMES = {"persp_step_8": "textured", "affine": "textured_affine"}
TEXTURE_VARIANTS = ("texture", "lit texture")


def textured_runs(bench, function, outdir, framedir):
    runs = {}
    for name, extra in TEXTURED_MODES.items():
        counts, pixels, crcs = [], [], []
        for k in range(POSES):
            frame = ["--frame-out", os.path.join(framedir, f"x86_64.{TEXTURED_FRAMES[name]}.pose{k}.rgb565")]
            stats = run_json([bench, "--pose", str(k), "--json", *extra, *frame])
            pixels.append(stats["covered_pixels"])
            crcs.append(stats["frame_crc32"])
            counts.append(callgrind_count(bench, k, function,
                                          os.path.join(outdir, f"callgrind.textured_{name}.pose{k}.out"), extra))
        per_frame = sum(counts) / POSES
        runs[name] = {"args": extra, "per_pose": counts, "instructions_per_frame": per_frame,
                      "instructions_per_pixel": per_frame / (sum(pixels) / POSES),
                      "frame_crc32": crcs, "covered_pixels": pixels}
    return runs


# Banded runs of the same frame (not on the page: what a board with little RAM pays).
BAND_MODES = {
    "picture_loop_band40": ["--band-height", "40"],
    "bin_mode_band40": ["--band-height", "40", "--bin", str(48 * 1024)],
}


# The host runner's flush callback copies each band into its frame buffer; on a board (and
# in the Cortex-M harness: a semihosting write) it starts a DMA. Its copy is not counted.
HOST_FLUSH = "flush_band"


def callgrind_count(bench, pose, function, outfile, extra=(), exclude=()):
    """Instructions executed inside `function` (callees included, those of `exclude` not)
    for one pose's frame."""
    cmd = ["valgrind", "--tool=callgrind", f"--toggle-collect={function}",
           *[f"--toggle-collect={x}" for x in exclude],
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
    ("triangle set-up, edge walk, culling", ("fx_setup", "fx_plane", "fx_raster", "fx_line")),
    ("bin mode (record, replay)", ("fx_bin",)),
    ("32/64-bit arithmetic inlined in the stages above", ("fx_arith",)),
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


def reference_table():
    rows = []
    for name, variant, fixel_variant, *figures, covered in REFERENCE:
        rows.append({"renderer": name, "variant": variant, "fixel_variant": fixel_variant,
                     **{c: f * 1e6 for c, f in zip(CORES, figures)}, "covered_pixels": covered})
    return rows


def best_of(refs, variant, core):
    rows = [r for r in refs if r["fixel_variant"] == variant]
    return min(rows, key=lambda r: r[core])


def mean(values):
    return sum(values) / len(values)


def figures(per_pose, covered):
    """The common keys of one (variant, core) figure."""
    per_frame = mean(per_pose)
    return {"instructions_per_frame": per_frame, "per_pose": per_pose,
            "covered_pixels": mean(covered), "covered_pixels_per_pose": covered,
            "instructions_per_pixel": per_frame / mean(covered)}


def compare_to_page(entry, refs, variant, core):
    best = best_of(refs, variant, core)
    entry["best_reference"] = {"renderer": best["renderer"], "variant": best["variant"],
                               "instructions_per_frame": best[core]}
    entry["ratio_to_best"] = entry["instructions_per_frame"] / best[core]
    entry["target_instructions_per_frame"] = best[core] / 2
    entry["meets_target"] = entry["instructions_per_frame"] <= best[core] / 2


def x86_variant(bench, function, outdir, variant, extra, tag, framedir=None):
    """Callgrind counts of 8 poses (+ the native statistics)."""
    counts, covered, crcs = [], [], []
    for k in range(POSES):
        frame = ["--frame-out", os.path.join(framedir, f"x86_64.{tag}.pose{k}.rgb565")] if framedir else []
        stats = run_json([bench, "--pose", str(k), "--json", *extra, *frame])
        covered.append(stats["covered_pixels"])
        crcs.append(stats["frame_crc32"])
        counts.append(callgrind_count(bench, k, function, os.path.join(outdir, f"callgrind.{tag}.pose{k}.out"), extra))
    return counts, covered, crcs


def same_bytes(a, b):
    try:
        with open(a, "rb") as fa, open(b, "rb") as fb:
            return fa.read() == fb.read()
    except OSError:
        return False


def profile_summary(prof, top=10):
    keep = ("function", "group", "instructions", "share")
    return {
        "top_functions": [{k: r[k] for k in keep} for r in prof["functions"][:top]],
        "by_group": prof["by_group"],
        "helpers": [{k: r[k] for k in keep} for r in prof["helpers"]],
        "helper_instructions": prof["helper_instructions"],
        "helper_share": prof["helper_share"],
        "helper_calls": prof["helper_calls"][:20],
        "helper_attribution_exact": prof["helper_attribution_exact"],
    }


def qemu_frames(image, core, variant, config, qdir, plugin, tag, title, host_frame):
    """One counted run of the 8 poses under QEMU: its frames, profile (written to
    QDIR/TAG.profile.txt) and whether every frame equals the host's (host_frame(pose): its
    file; the Cortex-M copy of an identical frame is removed, the host's is kept)."""
    frames = bench_qemu.run(image, core, variant, config, list(range(POSES)), qdir, plugin, tag)
    prof = bench_qemu.analyse(image, frames)
    prof_file = os.path.join(qdir, tag + ".profile.txt")
    bench_qemu.write_profile(prof_file, f"{image.elf}: anchor scene, {title}", prof, frames)
    same = []
    for f in frames:
        ok = same_bytes(f["frame_file"], host_frame(f["pose"]))
        same.append(ok)
        if ok:
            os.remove(f["frame_file"])
    return frames, prof, prof_file, all(same)


def host_frames(framedir, name):
    """The host's frame files of one variant (x86_64.NAME.poseK.rgb565), by pose."""
    return lambda pose: os.path.join(framedir, f"x86_64.{name}.pose{pose}.rgb565")


def cortex_runs(build, outdir, framedir, refs, configs, log):
    """Every Cortex-M figure: {variant: {core: entry}} and {core: banded_32k entry}."""
    qdir = os.path.join(outdir, "qemu")
    plugin = os.path.join(qdir, "libfxcount.so")
    scene = {v: {} for v in VARIANTS}
    banded = {}
    for core in ("cortex_m4f", "cortex_m0plus"):
        images = {opt: bench_qemu.Image(os.path.join(build, bench_qemu.PROFILES[(core, opt)], "anchor-bench.elf"))
                  for opt in ("O2", "Os")}
        for variant in VARIANTS:
            entry = None
            for opt, image in images.items():
                tag = f"{core}.{opt}.{variant}"
                frames, prof, prof_file, same = qemu_frames(image, core, variant, "full", qdir, plugin, tag,
                                                            f"{variant}, {core} -{opt}", host_frames(framedir, variant))
                fig = figures([f["instructions"] for f in frames], [f["stats"]["covered"] for f in frames])
                fig.update({
                    "compiler": f"arm-none-eabi-gcc -{opt} " + ("-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft"
                                                              if core == "cortex_m0plus" else
                                                              "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"),
                    "elf": image.elf,
                    "same_frames_as_x86_64": same,
                    "stack_bytes": max(f["stats"]["stack"] for f in frames),
                    "harness_instructions_per_frame": mean([f["harness"] for f in frames]),
                    "profile": {"file": prof_file, "fxcount_file": os.path.join(qdir, tag + ".fxcount"),
                                **profile_summary(prof)},
                })
                if opt == "O2":
                    entry = fig
                    entry["tool"] = (f"qemu-system-arm -M {bench_qemu.CORES[core]} + {plugin} "
                                     f"(between {bench_qemu.MARKERS[0]} and {bench_qemu.MARKERS[1]})")
                    again = bench_qemu.run(image, core, variant, "full", [0], qdir, plugin, tag + ".repeat")
                    entry["repeatable"] = (again[0]["region"] == frames[0]["region"] and
                                           again[0]["pcs"] == frames[0]["pcs"])
                    os.remove(again[0]["frame_file"])
                    if core == "cortex_m0plus":
                        entry["armv6m_only"] = not bench_qemu.armv6m_violations(image.elf)
                        entry["Os_armv6m_only"] = not bench_qemu.armv6m_violations(images["Os"].elf)
                    compare_to_page(entry, refs, variant, core)
                else:
                    entry["Os"] = fig
                log(f"{core} {variant} -{opt}: {fig['instructions_per_frame'] / 1e6:.3f}M per frame, "
                    f"frames {'identical to x86-64' if same else 'DIFFER from x86-64'}")
            scene[variant][core] = entry
        banded[core] = cortex_banded(images, core, qdir, plugin, framedir, configs["banded_32k"], log)
    return scene, banded


def cortex_affine(build, outdir, framedir, refs, log):
    """The textured frame drawn affinely (persp_step 0) on each Cortex-M core at -O2: what it
    costs with no perspective divide at all, beside the textured must ({core: entry})."""
    qdir = os.path.join(outdir, "qemu")
    plugin = os.path.join(qdir, "libfxcount.so")
    out = {}
    for core in ("cortex_m4f", "cortex_m0plus"):
        image = bench_qemu.Image(os.path.join(build, bench_qemu.PROFILES[(core, "O2")], "anchor-bench.elf"))
        frames, prof, prof_file, same = qemu_frames(image, core, "textured_affine", "full", qdir, plugin,
                                                    f"{core}.O2.textured_affine", f"textured affine, {core} -O2",
                                                    host_frames(framedir, "textured_affine"))
        best = best_of(refs, "textured", core)
        entry = figures([f["instructions"] for f in frames], [f["stats"]["covered"] for f in frames])
        entry.update({"same_frames_as_x86_64": same, "profile": {"file": prof_file, **profile_summary(prof, 6)},
                      "textured_must": 0.8 * best[core], "ratio_to_best": entry["instructions_per_frame"] / best[core]})
        out[core] = entry
        log(f"{core} textured affine -O2: {entry['instructions_per_frame'] / 1e6:.3f}M per frame, "
            f"frames {'identical to x86-64' if same else 'DIFFER from x86-64'}")
    return out


def cortex_minimal(build, outdir, framedir, log):
    """The minimal configuration's image (FX_MINIMAL_CONFIG, Cortex-M0+ -Os): the Gouraud
    frame counted and its frames compared with the host's (the full core's)."""
    qdir = os.path.join(outdir, "qemu")
    elf = os.path.join(build, "m0plus-min", "anchor-bench.elf")
    image = bench_qemu.Image(elf)
    frames, prof, prof_file, same = qemu_frames(image, "cortex_m0plus", "gouraud", "full", qdir,
                                                os.path.join(qdir, "libfxcount.so"), "cortex_m0plus.min.gouraud",
                                                "gouraud, minimal configuration", host_frames(framedir, "gouraud"))
    entry = figures([f["instructions"] for f in frames], [f["stats"]["covered"] for f in frames])
    entry.update({"elf": elf, "flags": code_size.minimal_flags(), "same_frames_as_x86_64": same,
                  "armv6m_only": not bench_qemu.armv6m_violations(elf),
                  "profile": {"file": prof_file, **profile_summary(prof, 6)}})
    log(f"cortex_m0plus gouraud, minimal configuration (-Os): {entry['instructions_per_frame'] / 1e6:.3f}M per frame, "
        f"frames {'identical to x86-64' if same else 'DIFFER from x86-64'}")
    return entry


def cortex_banded(images, core, qdir, plugin, framedir, config, log):
    out = None
    for opt, image in images.items():
        frames, prof, prof_file, same = qemu_frames(image, core, "gouraud", "banded_32k", qdir, plugin,
                                                    f"{core}.{opt}.gouraud.banded_32k",
                                                    f"gouraud, banded_32k, {core} -{opt}", host_frames(framedir, "gouraud"))
        st = frames[0]["stats"]
        stack = max(f["stats"]["stack"] for f in frames)
        ram = {"color_bytes": config["color_bytes"], "depth_bytes": config["depth_bytes"],
               "bin_arena_bytes": config["bin_arena_bytes"], "vertex_cache_bytes": config["vertex_cache_bytes"],
               "context_bytes": st["context"], "pipeline_bytes": st["pipeline"], "stack_bytes": stack}
        per_pose = [f["instructions"] for f in frames]
        fig = {"instructions_per_frame": mean(per_pose), "per_pose": per_pose,
               "ram_bytes": sum(ram.values()), "ram": ram,
               "fits_budget": sum(ram.values()) <= config["ram_budget_bytes"],
               "frame_status": [f["stats"]["frame_status"] for f in frames],
               "bin_arena_used_max": max(f["stats"]["arena_used"] for f in frames),
               "same_frames_as_full": same,
               "profile": {"file": prof_file, **profile_summary(prof, top=8)}}
        if opt == "O2":
            out = {"config": config, **fig}
        else:
            out["Os"] = fig
        log(f"{core} gouraud banded_32k -{opt}: {fig['instructions_per_frame'] / 1e6:.3f}M per frame, "
            f"RAM {fig['ram_bytes']:,} B")
    return out


def x86_banded(bench, function, outdir, info, config):
    counts, status, used, stack, same = [], [], [], [], []
    for k in range(POSES):
        stats = run_json([bench, "--pose", str(k), "--json", "--config", "banded_32k", "--stack"])
        ref = run_json([bench, "--pose", str(k), "--json"])
        same.append(stats["frame_crc32"] == ref["frame_crc32"])
        status.append(stats["frame_status"])
        used.append(stats["bin_arena_used"])
        stack.append(stats["stack_bytes"])
        counts.append(callgrind_count(bench, k, function, os.path.join(outdir, f"callgrind.banded_32k.pose{k}.out"),
                                      ["--config", "banded_32k"], exclude=[HOST_FLUSH]))
    ram = {"color_bytes": config["color_bytes"], "depth_bytes": config["depth_bytes"],
           "bin_arena_bytes": config["bin_arena_bytes"], "vertex_cache_bytes": config["vertex_cache_bytes"],
           "context_bytes": info["ram"]["context_bytes"], "pipeline_bytes": info["ram"]["pipeline_bytes"],
           "stack_bytes": max(stack)}
    return {"config": config, "instructions_per_frame": mean(counts), "per_pose": counts,
            "ram_bytes": sum(ram.values()), "ram": ram, "fits_budget": sum(ram.values()) <= config["ram_budget_bytes"],
            "frame_status": status, "bin_arena_used_max": max(used), "same_frames_as_full": all(same),
            "profile": {"file": os.path.join(outdir, "callgrind.banded_32k.pose0.out"),
                        "top": profile(os.path.join(outdir, "callgrind.banded_32k.pose0.out"), top=8)}}


def m(v):
    return f"{v / 1e6:.3f}M" if v is not None else "-"


def print_report(results, log):
    scene = results["anchor_scene"]
    refs = results["reference"]
    print()
    print("anchor scene, 320x240 RGB565 + 16-bit depth: instructions per frame (mean of 8 poses)")
    print(f"  {'':<44}" + "".join(f"{CORE_TITLES[c]:>14}" for c in CORES))
    for variant in VARIANTS:
        title = "Gouraud" if variant == "gouraud" else "textured (256x256 checker, nearest, perspective every 8 px)"
        print(f"  {title}")
        rows = scene[variant]
        print(f"    {'fixel -O2':<42}" + "".join(f"{m(rows[c]['instructions_per_frame']) if rows.get(c) else '-':>14}"
                                             for c in CORES))
        print(f"    {'fixel -Os':<42}" + "".join(
            f"{m(rows[c]['Os']['instructions_per_frame']) if rows.get(c) and rows[c].get('Os') else '-':>14}"
            for c in CORES))
        for r in refs:
            if r["fixel_variant"] == variant:
                print(f"    {r['renderer'] + ' ' + r['variant']:<42}" + "".join(f"{m(r[c]):>14}" for c in CORES))
        print(f"    {'fixel / best other (-O2)':<42}" + "".join(
            f"{rows[c]['ratio_to_best']:>13.2f}x" if rows.get(c) else f"{'-':>14}" for c in CORES))
        print(f"    {'  best other':<42}" + "".join(
            f"{rows[c]['best_reference']['renderer']:>14}" if rows.get(c) else f"{'-':>14}" for c in CORES))
        print(f"    {'per covered pixel (-O2)':<42}" + "".join(
            f"{rows[c]['instructions_per_pixel']:>14.1f}" if rows.get(c) else f"{'-':>14}" for c in CORES))
        print(f"    {'repeatable / frames identical to x86-64':<42}" + "".join(
            f"{('yes' if rows[c]['repeatable'] else 'NO') + ' / ' + ('yes' if rows[c].get('same_frames_as_x86_64', True) else 'NO'):>14}"
            if rows.get(c) else f"{'-':>14}" for c in CORES))
    m0 = scene["gouraud"].get("cortex_m0plus")
    if m0:
        print(f"  Cortex-M0+ images hold only ARMv6-M instructions: -O2 {'yes' if m0['armv6m_only'] else 'NO'}, "
              f"-Os {'yes' if m0['Os_armv6m_only'] else 'NO'}"
              + (f", minimal {'yes' if m0['minimal']['armv6m_only'] else 'NO'}" if m0.get("minimal") else ""))
        mi = m0.get("minimal")
        if mi:
            print(f"  Cortex-M0+ gouraud, minimal configuration (-Os, {' '.join(mi['flags'] or [])}): "
                  f"{m(mi['instructions_per_frame'])} per frame, frames identical to x86-64: "
                  f"{'yes' if mi['same_frames_as_x86_64'] else 'NO'}")
    for variant in VARIANTS:
        for core in ("cortex_m4f", "cortex_m0plus"):
            e = scene[variant].get(core)
            if not e:
                continue
            p = e["profile"]
            print(f"  {CORE_TITLES[core]} {variant} -O2 profile ({p['file']}):")
            print("    self: " + ", ".join(f"{r['function']} {100 * r['share']:.1f}%" for r in p["top_functions"][:6]))
            print(f"    libgcc/libc helpers {100 * p['helper_share']:.1f}% of the frame: " + ", ".join(
                f"{r['function']} {100 * r['share']:.1f}%" for r in p["helpers"][:5]))
            if p["helper_calls"]:
                print("    called from: " + ", ".join(
                    f"{r['caller']}->{r['helper']} {100 * r['share']:.1f}% ({r['calls']:,.0f} calls)"
                    for r in p["helper_calls"][:5]))
    print("  gouraud banded_32k (configuration: " + ", ".join(
        f"{k} {v}" for k, v in results["anchor_scene"]["banded_32k_config"].items()
        if k in ("band_height", "color_buffers", "bin_arena_bytes", "vertex_cache_slots")) + "):")
    for c in CORES:
        b = scene["gouraud"].get(c, {}) and scene["gouraud"][c].get("banded_32k")
        if b:
            os_fig = f", -Os {m(b['Os']['instructions_per_frame'])}" if b.get("Os") else ""
            ratio = f" ({b['ratio_to_full']:.3f}x the full frame)" if "ratio_to_full" in b else ""
            print(f"    {CORE_TITLES[c]:<11} {m(b['instructions_per_frame'])} per frame{ratio}{os_fig}; RAM {b['ram_bytes']:,} B "
                  f"({'fits' if b['fits_budget'] else 'does NOT fit'} 32 KB; stack {b['ram']['stack_bytes']:,} B); "
                  f"same frames: {'yes' if b['same_frames_as_full'] else 'NO'}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--bench", help="the benchmark program (default BUILD/bin/fixel-bench)")
    ap.add_argument("--out", help="results file (default BUILD/bench/results.json)")
    args = ap.parse_args()
    try:
        return report(args)
    except (bench_qemu.Error, OSError, subprocess.CalledProcessError, ValueError, KeyError) as e:
        print(f"bench_report: error: {e}", file=sys.stderr)
        return 1


def report(args):
    bench = args.bench or os.path.join(args.build, "bin", "fixel-bench")
    bench_os = os.path.join(args.build, "bin", "fixel-bench-Os")
    outdir = os.path.join(args.build, "bench")
    framedir = os.path.join(outdir, "frames")
    os.makedirs(framedir, exist_ok=True)
    out = args.out or os.path.join(outdir, "results.json")
    for prog in (bench, bench_os):
        if not os.access(prog, os.X_OK):
            raise bench_qemu.Error(f"{prog} missing (make bench builds it)")

    def log(text):
        print(text, flush=True)

    info = run_json([bench, "--info"])
    configs = {c["name"]: c for c in info["configs"]}
    function = info["frame_function"]
    refs = reference_table()

    # x86-64, Gouraud: the frames, the counts, pose 0 once more.
    poses = []
    for k in range(POSES):
        raw = os.path.join(framedir, f"x86_64.gouraud.pose{k}.rgb565")
        stats = run_json([bench, "--pose", str(k), "--json", "--frame-out", raw])
        save_png(raw, os.path.join(outdir, f"pose{k}.png"), info["width"], info["height"])
        stats["instructions"] = {"x86_64": callgrind_count(
            bench, k, function, os.path.join(outdir, f"callgrind.pose{k}.out"))}
        poses.append(stats)
        log(f"x86-64 gouraud pose {k}: {stats['instructions']['x86_64']:>10,} instructions, "
            f"{stats['covered_pixels']:>6,} pixels")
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
    log("x86-64 band modes counted")

    textured = textured_runs(bench, function, outdir, framedir)
    log(f"x86-64 textured: {textured['persp_step_8']['instructions_per_frame'] / 1e6:.3f}M per frame")

    # x86-64 entries of anchor_scene.
    x86 = {}
    x86["gouraud"] = figures([p["instructions"]["x86_64"] for p in poses], [p["covered_pixels"] for p in poses])
    x86["gouraud"].update({"repeatable": repeatable, "frame_crc32": [p["frame_crc32"] for p in poses],
                           "profile": {"file": os.path.join(outdir, "callgrind.pose0.out"),
                                       "top": profile(os.path.join(outdir, "callgrind.pose0.out"))}})
    t8 = textured["persp_step_8"]
    x86["textured"] = figures(t8["per_pose"], t8["covered_pixels"])
    t_again = callgrind_count(bench, 0, function, os.path.join(outdir, "callgrind.textured.repeat.out"),
                              TEXTURED_MODES["persp_step_8"])
    x86["textured"].update({"repeatable": t_again == t8["per_pose"][0], "frame_crc32": t8["frame_crc32"],
                            "profile": {"file": os.path.join(outdir, "callgrind.textured_persp_step_8.pose0.out"),
                                        "top": profile(os.path.join(outdir, "callgrind.textured_persp_step_8.pose0.out"))}})
    for variant, extra in (("gouraud", []), ("textured", TEXTURED_MODES["persp_step_8"])):
        counts, covered, crcs = x86_variant(bench_os, function, outdir, variant, extra, f"Os.{variant}")
        x86[variant]["Os"] = {**figures(counts, covered), "compiler": "gcc -Os (core and scene)",
                              "same_frames": crcs == x86[variant]["frame_crc32"],
                              "profile": {"file": os.path.join(outdir, f"callgrind.Os.{variant}.pose0.out"),
                                          "top": profile(os.path.join(outdir, f"callgrind.Os.{variant}.pose0.out"))}}
        x86[variant].update({"tool": "valgrind --tool=callgrind --toggle-collect=" + function,
                             "compiler": info.get("compiler", "gcc -O2")})
        compare_to_page(x86[variant], refs, variant, "x86_64")
        log(f"x86-64 {variant} -Os: {x86[variant]['Os']['instructions_per_frame'] / 1e6:.3f}M per frame")
    x86["gouraud"]["banded_32k"] = x86_banded(bench, function, outdir, info, configs["banded_32k"])
    os_counts = [callgrind_count(bench_os, k, function, os.path.join(outdir, f"callgrind.Os.banded_32k.pose{k}.out"),
                                 ["--config", "banded_32k"], exclude=[HOST_FLUSH]) for k in range(POSES)]
    x86["gouraud"]["banded_32k"]["Os"] = {"instructions_per_frame": mean(os_counts), "per_pose": os_counts}
    log(f"x86-64 gouraud banded_32k: {x86['gouraud']['banded_32k']['instructions_per_frame'] / 1e6:.3f}M per frame")

    # Cortex-M0+ and M4F under QEMU.
    cortex, banded = cortex_runs(args.build, outdir, framedir, refs, configs, log)
    affine = {"x86_64": {**{k: textured["affine"][k] for k in ("instructions_per_frame", "per_pose",
                                                                 "instructions_per_pixel")},
                         "textured_must": 0.8 * best_of(refs, "textured", "x86_64")["x86_64"],
                         "ratio_to_best": textured["affine"]["instructions_per_frame"] /
                         best_of(refs, "textured", "x86_64")["x86_64"]},
              **cortex_affine(args.build, outdir, framedir, refs, log)}
    anchor_scene = {v: {"x86_64": x86[v], **cortex[v]} for v in VARIANTS}
    for core, b in banded.items():
        anchor_scene["gouraud"][core]["banded_32k"] = b
    anchor_scene["gouraud"]["cortex_m0plus"]["minimal"] = cortex_minimal(args.build, outdir, framedir, log)
    for core, entry in anchor_scene["gouraud"].items():
        b = entry.get("banded_32k")
        if b:  # the bound: at most 1.15x the full frame, in 32 KB
            b["ratio_to_full"] = b["instructions_per_frame"] / entry["instructions_per_frame"]
            b["within_1_15_of_full"] = b["ratio_to_full"] <= 1.15
    anchor_scene["banded_32k_config"] = configs["banded_32k"]

    per_frame = x86["gouraud"]["instructions_per_frame"]
    pixels = x86["gouraud"]["covered_pixels"]

    def alias(e):
        keys = ("instructions_per_frame", "instructions_per_pixel", "per_pose", "repeatable", "best_reference",
                "ratio_to_best", "target_instructions_per_frame", "meets_target", "tool", "compiler")
        return {k: e[k] for k in keys if k in e}

    results = {
        "scene": "anchor",
        "variant": "gouraud",
        "frame_function": function,
        "width": info["width"], "height": info["height"], "format": info["format"],
        "anchor_scene": anchor_scene,
        "poses": poses,
        "covered_pixels_mean": pixels,
        # Aliases of anchor_scene.gouraud.* kept for older readers (docs/bench.md).
        "targets": {
            "x86_64": {**alias(x86["gouraud"]), "band_modes": band_modes},
            "cortex-m4f": alias(anchor_scene["gouraud"]["cortex_m4f"]),
            "cortex-m0plus": alias(anchor_scene["gouraud"]["cortex_m0plus"]),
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
            # by stage folder, raster + span + texture against 32 KB, each switch's cost, the
            # minimal configuration's link (scripts/code_size.py; docs/bench.md)
            **code_size.measure(args.build),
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
        # x86-64 textured modes (persp_step_8 is anchor_scene.textured.x86_64; affine only here).
        "textured": {
            "modes": textured,
            # the textured frame drawn affinely on every core (-O2), beside the textured must
            "affine": affine,
            "reference": [r for r in refs if r["fixel_variant"] == "textured"],
        },
    }
    with open(out, "w") as fh:
        json.dump(results, fh, indent=2)
        fh.write("\n")

    print_report(results, log)
    print("  textured, affine (persp_step 0: no perspective divide), -O2: " + ", ".join(
        f"{CORE_TITLES[c]} {affine[c]['instructions_per_frame'] / 1e6:.3f}M ({affine[c]['ratio_to_best']:.2f}x best; "
        f"the textured must {affine[c]['textured_must'] / 1e6:.2f}M)" for c in CORES))
    for name, mode in band_modes.items():
        extra = f", arena used up to {mode['bin_arena_used_max']:,} B" if mode["bin_arena_used_max"] else ""
        print(f"  x86-64 {name}: {mode['instructions_per_frame'] / 1e6:.3f}M per frame"
              f" ({mode['instructions_per_frame'] / per_frame:.2f}x the full frame), same frame: "
              f"{'yes' if mode['same_frame_as_full'] else 'NO'}{extra}")
    if results["stages_pose0"]:
        total0 = poses[0]["instructions"]["x86_64"]
        print("  x86-64 pose 0 by stage:")
        for name, n in sorted(results["stages_pose0"].items(), key=lambda kv: -kv[1]):
            print(f"    {n:>9,}  {100.0 * n / total0:5.1f}%  {name}")
    for key in ("m0plus_O2", "m4f_O2", "host_Os", "m0plus_Os", "m4f_Os"):
        s = results["code_size"][key]
        if s:
            print(f"  core code {key}: text {s['text']:,} B, data {s['data']:,} B, bss {s['bss']:,} B")
    code_size.print_report(results["code_size"])
    for key, s in results["linked_size"].items():
        if s:
            print(f"  anchor scene link {key} (--gc-sections): core {s['core']:,} B, "
                  f"app {s['app']:,} B (meshes), libc/libgcc {s['libc_libgcc']:,} B")
    ram = info["ram"]
    print("  RAM for the full frame (x86-64 sizes): " + ", ".join(
        f"{k[:-6]} {v:,} B" for k, v in ram.items() if k.endswith("_bytes")))
    print(f"  results: {out}")
    bad = [f"{v}/{c}" for v in VARIANTS for c in ("cortex_m4f", "cortex_m0plus")
           if not (anchor_scene[v][c]["repeatable"] and anchor_scene[v][c]["same_frames_as_x86_64"])]
    bad += [f"textured_affine/{c}" for c in ("cortex_m4f", "cortex_m0plus") if not affine[c]["same_frames_as_x86_64"]]
    mi = anchor_scene["gouraud"]["cortex_m0plus"]["minimal"]
    if not (mi["same_frames_as_x86_64"] and mi["armv6m_only"]):
        bad.append("gouraud/cortex_m0plus minimal")
    if bad or not (anchor_scene["gouraud"]["cortex_m0plus"]["armv6m_only"]):
        print("bench_report: error: Cortex-M counts not repeatable, frames differing from x86-64, or v7-M "
              f"instructions in the M0+ image: {', '.join(bad) or 'cortex_m0plus'}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
