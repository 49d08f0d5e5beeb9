#!/usr/bin/env python3
"""Cortex-M instruction counts of the anchor scene, under QEMU with fixel's own TCG plugin.

Runs a bare-metal benchmark image (BUILD/<profile>/anchor-bench.elf: firmware/apps/bench on
the qemu-mps2 port) on QEMU — ARMv6-M (Cortex-M0+) images on mps2-an385, Cortex-M4F ones on
mps2-an386 — with the plugin BUILD/bench/qemu/libfxcount.so (tests/bench/qemu/fxcount.c),
which counts every instruction executed between the image's two marker functions
(anchor_bench_frame_begin / _end, around anchor_render_frame), per frame and per PC, and the
cost of each call into a libgcc or libc function attributed to its call site.

It then maps PCs to functions with the image's symbol table (arm-none-eabi-nm) and link map
(which archive each function came from) and prints, as JSON: per pose the instructions of
the frame function (callees included, as callgrind's --toggle-collect counts them; the few
instructions of the harness between the markers are left out and reported apart), the
statistics the program printed, the frame files, and the profile of the frames (mean per
frame): self instructions per function, the libgcc/libc helpers and which functions call
them at what cost.

    bench_qemu.py --elf build/m0plus/anchor-bench.elf --core cortex_m0plus \\
                  --variant gouraud --config full --poses 0,1 --workdir /tmp/x

Also: --armv6m-check ELF: exit 1 (and list them) if the image's disassembly holds any
instruction outside ARMv6-M (16-bit Thumb but CBZ/CBNZ/IT, and of the 32-bit encodings only
BL, MRS, MSR, DMB, DSB, ISB).
"""

import argparse
import bisect
import json
import os
import re
import shutil
import subprocess
import sys

CORES = {
    # core: QEMU machine. mps2-an385 is a Cortex-M3 (QEMU 7.2 has no M0+); it runs the
    # ARMv6-M image, which --armv6m-check proves holds only ARMv6-M instructions.
    "cortex_m0plus": "mps2-an385",
    "cortex_m4f": "mps2-an386",
}
PROFILES = {("cortex_m0plus", "O2"): "m0plus", ("cortex_m0plus", "Os"): "m0plus-Os",
            ("cortex_m4f", "O2"): "m4f", ("cortex_m4f", "Os"): "m4f-Os"}
# The benchmark image's variants (firmware/apps/bench/anchor_bench.h): the page's two, and
# the textured one drawn affinely (what that frame costs without a perspective divide).
VARIANTS = ("gouraud", "textured", "textured_affine")
MARKERS = ("anchor_bench_frame_begin", "anchor_bench_frame_end")
FRAME_FUNCTION = "anchor_render_frame"
PREFIX = os.environ.get("ARM_PREFIX", "arm-none-eabi-")
# Names preferred when several symbols share an address (libgcc's aliases).
PREFERRED = ("__aeabi_lmul", "__aeabi_uldivmod", "__aeabi_ldivmod", "__udivmoddi4", "__divmoddi4",
             "__aeabi_llsl", "__aeabi_llsr", "__aeabi_lasr", "__aeabi_uidiv", "__aeabi_idiv",
             "__aeabi_uidivmod", "__aeabi_idivmod", "__muldi3", "__clzdi2", "__clzsi2")


class Error(Exception):
    pass


def tool(name, *args):
    try:
        return subprocess.run([PREFIX + name, *args], check=True, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True).stdout
    except FileNotFoundError:
        raise Error(f"{PREFIX}{name} not found (scripts/apt-packages.txt: binutils-arm-none-eabi)")
    except subprocess.CalledProcessError as e:
        raise Error(f"{PREFIX}{name} {' '.join(args)} failed: {e.stderr.strip()}")


def group_of(owner):
    """Which part of the link an input file is: core, app, bench, port, libgcc, libc."""
    if "libgcc.a(" in owner:
        return "libgcc"
    if re.search(r"lib(c|g|c_nano|g_nano)\.a\(", owner):
        return "libc"
    if "libfixel.a(" in owner:
        return "core"
    if "libfxapps.a(" in owner:
        return "app"
    if "/apps/bench/" in owner:
        return "bench"
    if "qemu-mps2" in owner:
        return "port"
    return "other"


class Image:
    """An image's functions: address ranges, names, and where each came from."""

    def __init__(self, elf, required=(*MARKERS, FRAME_FUNCTION)):
        if not os.path.exists(elf):
            raise Error(f"{elf} missing (make {elf})")
        self.elf = elf
        mapfile = elf[:-4] + ".map"
        sections = []  # (start, end, owner) of every input section of code
        if os.path.exists(mapfile):
            with open(mapfile) as fh:
                text = fh.read()
            start = text.find("Linker script and memory map")
            for m in re.finditer(r"^ (\.text\S*)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", text[start:], re.M):
                a, n = int(m.group(2), 16), int(m.group(3), 16)
                if n:
                    sections.append((a, a + n, m.group(4)))
        sections.sort()
        sec_starts = [s[0] for s in sections]
        by_addr = {}
        for line in tool("nm", "-S", "-n", "--defined-only", elf).splitlines():
            parts = line.split()
            if len(parts) == 4:
                addr, size, kind, name = int(parts[0], 16), int(parts[1], 16), parts[2], parts[3]
            elif len(parts) == 3:
                addr, size, kind, name = int(parts[0], 16), 0, parts[1], parts[2]
            else:
                continue
            if kind not in "TtWw":
                continue
            by_addr.setdefault(addr & ~1, []).append((name, size, kind))
        self.funcs = []  # (start, end, name, aliases, group)
        starts = sorted(by_addr)
        for i, a in enumerate(starts):
            syms = by_addr[a]
            size = max(s[1] for s in syms)
            end = a + size if size else (starts[i + 1] if i + 1 < len(starts) else a + 2)
            names = sorted({s[0] for s in syms},
                           key=lambda n: (n not in PREFERRED, PREFERRED.index(n) if n in PREFERRED else 0,
                                          n.startswith("__") and not n.startswith("__aeabi"), n))
            k = bisect.bisect_right(sec_starts, a) - 1
            owner = sections[k][2] if k >= 0 and a < sections[k][1] else ""
            self.funcs.append((a, end, names[0], names[1:], group_of(owner)))
        self.starts = [f[0] for f in self.funcs]
        self.by_name = {}
        for f in self.funcs:
            for n in (f[2], *f[3]):
                self.by_name[n] = f
        for m in required:
            if m not in self.by_name:
                raise Error(f"{elf} has no function {m}")
        self.harness = set(MARKERS) | self.marker_callers()

    def marker_callers(self):
        """The functions that call the markers: their instructions between the markers are
        the harness (argument set-up, the call of the frame function), not the frame."""
        callers, fn = set(), None
        pattern = re.compile(r"\sbl\s+[0-9a-f]+ <(%s)>" % "|".join(MARKERS))
        for line in tool("objdump", "-d", "--no-show-raw-insn", self.elf).splitlines():
            m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
            if m:
                fn = m.group(1)
            elif fn and pattern.search(line):
                callers.add(self.function_at(self.by_name[fn][0])[2] if fn in self.by_name else fn)
        return callers

    def function_at(self, pc):
        k = bisect.bisect_right(self.starts, pc) - 1
        if k >= 0 and pc < self.funcs[k][1]:
            return self.funcs[k]
        return (pc, pc + 2, f"?{pc:#x}", [], "other")

    def helper_ranges(self):
        return [(f[0], f[1], f[2]) for f in self.funcs if f[4] in ("libgcc", "libc")]

    def address(self, name):
        return self.by_name[name][0]


def qemu_arg(value):
    return value.replace(",", ",,")


def qemu_count(image, machine, semihosting_args, workdir, plugin, tag, timeout=600):
    """Runs an image under QEMU with the plugin (markers: MARKERS; helpers: the image's libgcc
    and libc functions). Returns (QEMU's stderr, exit status, the frames the plugin counted)."""
    qemu = shutil.which("qemu-system-arm")
    if not qemu:
        raise Error("qemu-system-arm not found (scripts/apt-packages.txt: qemu-system-arm)")
    if not os.path.exists(plugin):
        raise Error(f"{plugin} missing (make {plugin})")
    os.makedirs(workdir, exist_ok=True)
    calls = tag + ".calls"
    with open(os.path.join(workdir, calls), "w") as fh:
        fh.write("# helper ranges: lo hi (hex, hi exclusive) name\n")
        for lo, hi, name in image.helper_ranges():
            fh.write(f"{lo:x} {hi:x} {name}\n")
    counts = tag + ".fxcount"
    plugin_arg = ",".join([os.path.abspath(plugin), "out=" + counts,
                           f"begin={image.address(MARKERS[0]):#x}", f"end={image.address(MARKERS[1]):#x}",
                           "calls=" + calls])
    semi = ",".join(["enable=on", "target=native"] + ["arg=" + qemu_arg(a) for a in semihosting_args])
    cmd = [qemu, "-M", machine, "-display", "none", "-monitor", "none", "-serial", "none",
           "-semihosting-config", semi, "-plugin", plugin_arg, "-kernel", os.path.abspath(image.elf)]
    try:
        proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Error(f"QEMU timed out after {timeout} s: {' '.join(cmd)}")
    path = os.path.join(workdir, counts)
    frames = parse_counts(path) if os.path.exists(path) else []
    return proc.stderr, proc.returncode, frames


def run(image, core, variant, config, poses, workdir, plugin, tag, timeout=600):
    """Runs the benchmark image once for these poses; returns the frames (plugin) with the
    program's statistics; raises Error on any failure."""
    stderr, status, frames = qemu_count(image, CORES[core], (variant, config, ",".join(map(str, poses)), tag),
                                        workdir, plugin, tag, timeout)
    stats = []
    for line in stderr.splitlines():
        if line.startswith("fxbench pose="):
            stats.append({k: (int(v) if re.fullmatch(r"-?\d+", v) else v)
                          for k, v in (kv.split("=", 1) for kv in line.split()[1:])})
    if status != 0 or "fxbench: done" not in stderr:
        raise Error(f"{image.elf} failed under QEMU (status {status}): {' / '.join(stderr.strip().splitlines()[-2:])}")
    if len(frames) != len(poses) or len(stats) != len(poses):
        raise Error(f"expected {len(poses)} frames, the plugin counted {len(frames)}")
    for pose, frame, st in zip(poses, frames, stats):
        frame["pose"] = pose
        frame["stats"] = st
        frame["frame_file"] = os.path.join(workdir, f"{tag}.pose{pose}.rgb565")
    return frames


def parse_counts(path):
    frames, cur = [], None
    with open(path) as fh:
        for line in fh:
            w = line.split()
            if not w:
                continue
            if w[0] == "frame":
                cur = {"region": int(w[3]), "pcs": {}, "calls": []}
            elif w[0] == "pc":
                cur["pcs"][int(w[1], 16)] = int(w[2])
            elif w[0] == "call":
                cur["calls"].append((int(w[1], 16), int(w[2], 16), int(w[3]), int(w[4])))
            elif w[0] == "endframe":
                frames.append(cur)
                cur = None
            elif w[0] == "error":
                raise Error(f"{path}: plugin error {w[1]}")
    return frames


def analyse(image, frames):
    """Per frame: the frame function's count; over the frames: the mean profile."""
    n = len(frames)
    self_counts, calls = {}, {}
    for fr in frames:
        harness = 0
        for pc, c in fr["pcs"].items():
            f = image.function_at(pc)
            if f[2] in image.harness:
                harness += c
            else:
                self_counts[f[2]] = self_counts.get(f[2], 0) + c
        fr["harness"] = harness
        fr["instructions"] = fr["region"] - harness
        for site, entry, ncalls, insns in fr["calls"]:
            key = (image.function_at(site)[2], image.function_at(entry)[2])
            agg = calls.setdefault(key, [0, 0, set()])
            agg[0] += ncalls
            agg[1] += insns
            agg[2].add(site)
    total = sum(fr["instructions"] for fr in frames) / n
    groups = {f[2]: f[4] for f in image.funcs}
    functions = sorted(({"function": name, "group": groups.get(name, "other"), "instructions": c / n,
                         "share": c / n / total} for name, c in self_counts.items()),
                       key=lambda r: -r["instructions"])
    helpers = [dict(r) for r in functions if r["group"] in ("libgcc", "libc")]
    helper_calls = sorted(({"caller": caller, "caller_group": groups.get(caller, "other"), "helper": helper,
                            "calls": v[0] / n, "instructions": v[1] / n, "share": v[1] / n / total,
                            "call_sites": len(v[2])} for (caller, helper), v in calls.items()),
                          key=lambda r: -r["instructions"])
    helper_total = sum(r["instructions"] for r in helpers)
    attributed = sum(r["instructions"] for r in helper_calls)
    by_group = {}
    for r in functions:
        by_group[r["group"]] = by_group.get(r["group"], 0) + r["instructions"]
    return {
        "instructions_per_frame": total,
        "by_group": by_group,
        "functions": functions,
        "helpers": helpers,
        "helper_instructions": helper_total,
        "helper_share": helper_total / total,
        "helper_calls": helper_calls,
        # Every helper instruction is attributed to exactly one call site.
        "helper_attribution_exact": abs(attributed - helper_total) < 1e-6,
    }


def write_profile(path, title, prof, frames):
    """The profile as text, for people (callgrind_annotate-like)."""
    total = prof["instructions_per_frame"]
    out = [f"# {title}", f"# mean over {len(frames)} frame(s) (poses {', '.join(str(f['pose']) for f in frames)}); "
           f"{total:,.0f} instructions per frame (frame function, callees included)", "",
           "## self instructions per function", f"{'instructions':>14} {'share':>7}  group   function"]
    for r in prof["functions"]:
        out.append(f"{r['instructions']:>14,.0f} {100 * r['share']:>6.2f}%  {r['group']:<7} {r['function']}")
    out += ["", "## by part of the link", *(f"{v:>14,.0f} {100 * v / total:>6.2f}%  {k}"
                                           for k, v in sorted(prof["by_group"].items(), key=lambda kv: -kv[1]))]
    out += ["", f"## libgcc/libc helpers: {prof['helper_instructions']:,.0f} instructions "
            f"({100 * prof['helper_share']:.2f}% of the frame), self"]
    for r in prof["helpers"]:
        out.append(f"{r['instructions']:>14,.0f} {100 * r['share']:>6.2f}%  {r['function']}")
    out += ["", "## who calls them: instructions inside the helpers (nested helpers included) per caller",
            f"{'instructions':>14} {'share':>7} {'calls':>10} {'sites':>5}  caller -> helper entered"]
    for r in prof["helper_calls"]:
        out.append(f"{r['instructions']:>14,.0f} {100 * r['share']:>6.2f}% {r['calls']:>10,.0f} "
                   f"{r['call_sites']:>5}  {r['caller']} -> {r['helper']}")
    with open(path, "w") as fh:
        fh.write("\n".join(out) + "\n")


def armv6m_violations(elf):
    """Instructions of the image that ARMv6-M does not have: (address, text) pairs."""
    allowed32 = {"bl", "mrs", "msr", "dmb", "dsb", "isb"}
    banned16 = {"cbz", "cbnz", "it", "ite", "itt", "itee", "itte", "itet", "ittt", "iteee", "iteet",
                "itete", "itett", "ittee", "ittet", "ittte", "itttt"}
    bad = []
    text = tool("objdump", "-d", elf)
    for line in text.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4}\s)+)\s*(\S+)(.*)$", line)
        if not m:
            continue
        halves = m.group(2).split()
        mnemonic = m.group(3).lower()
        if mnemonic in (".word", ".short", ".byte"):  # literal pools ($d mapping symbols)
            continue
        base = mnemonic.split(".")[0]
        if len(halves) == 2:
            ok = base in allowed32
        elif len(halves) == 1:
            ok = not (base in banned16 or re.fullmatch(r"it[te]{0,3}", base))
        else:
            ok = False
        if not ok:
            bad.append((int(m.group(1), 16), (m.group(3) + m.group(4)).strip()))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--elf", help="the benchmark image")
    ap.add_argument("--core", choices=sorted(CORES), help="which core the image is for")
    ap.add_argument("--variant", choices=VARIANTS, default="gouraud",
                    help="gouraud, textured (a divide every 8 pixels) or textured_affine (persp_step 0)")
    ap.add_argument("--config", default="full", help="anchor_bench_config name (full, banded_32k)")
    ap.add_argument("--poses", default="0,1,2,3,4,5,6,7")
    ap.add_argument("--plugin", default=os.path.join("build", "bench", "qemu", "libfxcount.so"))
    ap.add_argument("--workdir", default=os.path.join("build", "bench", "qemu"))
    ap.add_argument("--tag", help="file name prefix in WORKDIR (default CORE.VARIANT.CONFIG)")
    ap.add_argument("--profile-out", help="also write the text profile to this file")
    ap.add_argument("--armv6m-check", metavar="ELF", help="only check that ELF holds ARMv6-M instructions only")
    args = ap.parse_args()
    try:
        if args.armv6m_check:
            bad = armv6m_violations(args.armv6m_check)
            for addr, insn in bad[:50]:
                print(f"{addr:08x}: {insn}")
            print(f"{args.armv6m_check}: {len(bad)} instruction(s) outside ARMv6-M" if bad
                  else f"{args.armv6m_check}: ARMv6-M only")
            return 1 if bad else 0
        if not args.elf or not args.core:
            raise Error("--elf and --core are required")
        poses = [int(p) for p in args.poses.split(",")]
        if any(p < 0 or p > 7 for p in poses):
            raise Error("poses are 0..7")
        image = Image(args.elf)
        tag = args.tag or f"{args.core}.{args.variant}.{args.config}"
        frames = run(image, args.core, args.variant, args.config, poses, args.workdir, args.plugin, tag)
        prof = analyse(image, frames)
        if args.profile_out:
            write_profile(args.profile_out, f"{args.elf} {args.variant} {args.config}", prof, frames)
        out = {"elf": args.elf, "core": args.core, "machine": CORES[args.core], "variant": args.variant,
               "config": args.config,
               "per_pose": [{"pose": f["pose"], "instructions": f["instructions"], "region": f["region"],
                             "harness": f["harness"], "frame_file": f["frame_file"], **f["stats"]}
                            for f in frames],
               "profile": {k: v for k, v in prof.items() if k != "functions"} | {"functions": prof["functions"][:20]}}
        json.dump(out, sys.stdout, indent=1)
        print()
        return 0
    except (Error, OSError, ValueError) as e:
        print(f"bench_qemu: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
