#!/usr/bin/env python3
"""The code-size part of `make bench` (also `make bench-size`, which runs only this):

- the core at -Os for Cortex-M0+ ($B/m0plus-Os/libfixel.a) split by stage folder of
  firmware/core/src, from the per-object sizes (arm-none-eabi-size -A: `text` = code
  (.text*) + read-only data (.rodata*), as size's Berkeley `text` counts them), and the
  raster + span + texture total that issue 8 bounds to 32 KB (32,768 B) with every switch on;
- the cost of every FX_CONFIG_* switch of fixel/fx_config.h: the same core built with that
  one switch at 0 ($B/size/no-<SWITCH>/libfixel.a, mk/apps.mk), and the text it saves;
- the minimal configuration (mk/apps.mk FX_MINIMAL_CONFIG: only the specialised RGB565 LE
  Gouraud + depth LEQUAL loop and the vertex stage) linked for Cortex-M0+ at -Os with
  --gc-sections ($B/m0plus-min/anchor_link.elf: what the anchor scene calls), beside
  small3dlib's 5.2-5.9 KB (shared/BENCH-SCENE.md).
A build that failed is reported with its log ($B/size/no-<SWITCH>.log, $B/bench-minimal.log)
and its first error, and its figure is null.

    .venv/bin/python scripts/code_size.py [--build build] [--json FILE]
"""

import argparse
import collections
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import core_checks  # noqa: E402

ARM_SIZE = core_checks.ARM_PREFIX + "size"
BUDGET_FOLDERS = ("raster", "span", "texture")
BUDGET_BYTES = 32 * 1024
# shared/BENCH-SCENE.md: small3dlib's core at -Os, object code without libgcc/libm.
SMALL3DLIB_KB = (5.2, 5.9)


def section_sizes(tool, path):
    """{member: {'code', 'rodata', 'data', 'bss', 'text'}} of an archive (or {file: ...} of an
    object or ELF), from `size -A`; None when it cannot be measured."""
    if not os.path.exists(path):
        return None
    try:
        out = subprocess.run([tool, "-A", path], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    result, cur = {}, None
    for line in out.splitlines():
        m = re.match(r"^(\S+)\s+(?:\(ex .*\))?\s*:\s*$", line)
        if m:
            cur = result.setdefault(os.path.basename(m.group(1)),
                                    {"code": 0, "rodata": 0, "data": 0, "bss": 0})
            continue
        f = line.split()
        if cur is None or len(f) < 2 or not f[1].isdigit():
            continue
        name, size = f[0], int(f[1])
        for key, prefixes in (("code", (".text",)), ("rodata", (".rodata",)), ("data", (".data",)),
                              ("bss", (".bss", "COMMON"))):
            if name.startswith(prefixes):
                cur[key] += size
    for v in result.values():
        v["text"] = v["code"] + v["rodata"]
    return result


def total(sizes):
    out = {"text": 0, "code": 0, "rodata": 0, "data": 0, "bss": 0}
    for v in sizes.values():
        for k in out:
            out[k] += v[k]
    return out


def by_folder(sizes):
    """{folder: {'text', 'code', 'rodata', 'data', 'bss', 'objects': {source node: text}}}."""
    sources = core_checks.object_sources()
    out = collections.OrderedDict()
    for obj, v in sorted(sizes.items(), key=lambda kv: sources.get(kv[0], kv[0])):
        node = sources.get(obj, obj)
        folder = core_checks.folder_of(node) if "/" in node else "(unknown)"
        f = out.setdefault(folder, {"text": 0, "code": 0, "rodata": 0, "data": 0, "bss": 0, "objects": {}})
        for k in ("text", "code", "rodata", "data", "bss"):
            f[k] += v[k]
        f["objects"][node] = v["text"]
    return out


def first_error(log):
    try:
        with open(log, errors="replace") as fh:
            for line in fh:
                if re.search(r"\berror\b|undefined reference", line):
                    return re.sub(r"^.*?firmware/", "firmware/", line.strip())
    except OSError:
        return None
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


def linked_core_by_object(mapfile):
    """{object of libfixel.a: bytes of code + const data it contributes to the link}."""
    if not os.path.exists(mapfile):
        return None
    with open(mapfile) as fh:
        text = fh.read()
    start = text.find("Linker script and memory map")
    out = collections.Counter()
    pattern = re.compile(r"^ (\.(?:text|rodata)\S*)\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+\S*libfixel\.a\((\S+)\)", re.M)
    for m in pattern.finditer(text, max(start, 0)):
        out[m.group(3)] += int(m.group(2), 16)
    return dict(out)


def helper_calls(elf):
    """Which functions of the link call a libgcc arithmetic helper (soft divide, 64-bit
    shifts, soft float): {function: [helpers]}. Divides are slow on cores without one."""
    try:
        text = subprocess.run([core_checks.ARM_PREFIX + "objdump", "-d", elf], check=True,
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


def measure(build):
    """Every figure of the code-size part (the `code_size` keys beyond the archive totals)."""
    base_lib = os.path.join(build, "m0plus-Os", "libfixel.a")
    base = section_sizes(ARM_SIZE, base_lib)
    out = {"m0plus_Os_by_folder": None, "m0plus_Os_total": None, "raster_span_texture": None,
           "switches": [], "minimal": None}
    base_total = None
    if base:
        folders = by_folder(base)
        base_total = total(base)
        out["m0plus_Os_by_folder"] = folders
        out["m0plus_Os_total"] = {**base_total, "archive": base_lib}
        rst = sum(folders.get(f, {}).get("text", 0) for f in BUDGET_FOLDERS)
        out["raster_span_texture"] = {"folders": list(BUDGET_FOLDERS), "text": rst, "budget": BUDGET_BYTES,
                                      "within_budget": rst <= BUDGET_BYTES,
                                      "config": "default (every FX_CONFIG_* switch at 1)"}
    switches, _ = core_checks.config_switches()
    for name, sw in switches.items():
        short = name[len("FX_CONFIG_"):]
        lib = os.path.join(build, "size", f"no-{short}", "libfixel.a")
        log = os.path.join(build, "size", f"no-{short}.log")
        sizes = section_sizes(ARM_SIZE, lib)
        entry = {"switch": name, "default": sw["default"], "flags": f"-D{name}=0", "archive": lib,
                 "builds": sizes is not None, "text": None, "saved": None, "saved_by_folder": None,
                 "log": log, "error": None if sizes else first_error(log)}
        if sizes and base:
            t = total(sizes)
            entry["text"] = t["text"]
            entry["saved"] = base_total["text"] - t["text"]
            fo = by_folder(sizes)
            entry["saved_by_folder"] = {f: v["text"] - fo.get(f, {}).get("text", 0)
                                        for f, v in out["m0plus_Os_by_folder"].items()
                                        if v["text"] != fo.get(f, {}).get("text", 0)}
        out["switches"].append(entry)
    mmap = os.path.join(build, "m0plus-min", "anchor_link.map")
    mlib = os.path.join(build, "m0plus-min", "libfixel.a")
    mlog = os.path.join(build, "bench-minimal.log")
    link = linked_size(mmap)
    msizes = section_sizes(ARM_SIZE, mlib)
    out["minimal"] = {
        "flags": minimal_flags(),
        "builds": link is not None,
        "archive_text": total(msizes)["text"] if msizes and link else None,
        "linked_core": link["core"] if link else None,
        "linked_core_by_object": linked_core_by_object(mmap) if link else None,
        "linked": {k: v for k, v in link.items() if k != "helper_calls"} if link else None,
        "small3dlib_kb": list(SMALL3DLIB_KB),
        "within_small3dlib": (link["core"] <= SMALL3DLIB_KB[1] * 1000) if link else None,
        "log": mlog, "error": None if link else first_error(mlog),
    }
    dmap = os.path.join(build, "m0plus-Os", "anchor_link.map")
    dlink = linked_size(dmap)
    out["default_link_core"] = dlink["core"] if dlink else None
    return out


def minimal_flags():
    """FX_MINIMAL_CONFIG's flags as mk/apps.mk defines them (continued lines joined, the
    $(NAME) references to variables of mk/*.mk expanded), or None."""
    defs = {}
    for name in sorted(os.listdir(os.path.join(core_checks.ROOT, "mk"))):
        if name.endswith(".mk"):
            with open(os.path.join(core_checks.ROOT, "mk", name)) as fh:
                text = fh.read().replace("\\\n", " ")
            defs.update(re.findall(r"^([A-Z0-9_]+)\s*:?=(.*)$", text, re.M))
    if "FX_MINIMAL_CONFIG" not in defs:
        return None
    value = defs["FX_MINIMAL_CONFIG"]
    for _ in range(8):  # (nested references)
        value = re.sub(r"\$\(([A-Z0-9_]+)\)", lambda m: defs.get(m.group(1), ""), value)
    return value.split()


def kb(n):
    return f"{n / 1024:.1f} KB" if n is not None else "-"


def print_report(cs):
    fo = cs.get("m0plus_Os_by_folder")
    if fo:
        t = cs["m0plus_Os_total"]
        print(f"  core at -Os, Cortex-M0+ ({t['archive']}), by stage folder (text = code + const data):")
        for f, v in sorted(fo.items(), key=lambda kv: -kv[1]["text"]):
            print(f"    {f:<9} {v['text']:>7,} B  (code {v['code']:,}, const {v['rodata']:,})  "
                  + ", ".join(f"{os.path.basename(k)} {n:,}" for k, n in v["objects"].items()))
        print(f"    {'total':<9} {t['text']:>7,} B")
        r = cs["raster_span_texture"]
        print(f"    raster + span + texture: {r['text']:,} B ({kb(r['text'])}): "
              f"{'within' if r['within_budget'] else 'NOT within'} the 32 KB ({r['budget']:,} B) of issue 8")
    if cs.get("switches"):
        print("  each FX_CONFIG_* switch at 0 (Cortex-M0+ -Os, the whole core's text; saved vs. the default):")
        for s in cs["switches"]:
            if s["builds"] and s["saved"] is not None:
                where = ", ".join(f"{f} {n:,}" for f, n in sorted(s["saved_by_folder"].items(), key=lambda kv: -kv[1]))
                print(f"    {s['flags']:<28} saves {s['saved']:>7,} B ({kb(s['saved'])})  [{where}]")
            else:
                print(f"    {s['flags']:<28} DOES NOT BUILD ({s['log']}): {s['error']}")
    m = cs.get("minimal")
    if m:
        if m["builds"]:
            print(f"  minimal configuration ({' '.join(m['flags'] or [])}), anchor scene linked for Cortex-M0+ -Os "
                  f"--gc-sections: core {m['linked_core']:,} B ({kb(m['linked_core'])}; small3dlib "
                  f"{SMALL3DLIB_KB[0]}-{SMALL3DLIB_KB[1]} KB: {'no larger' if m['within_small3dlib'] else 'LARGER'}); "
                  f"the whole minimal core {m['archive_text']:,} B")
        else:
            print(f"  minimal configuration: DOES NOT BUILD ({m['log']}): {m['error']}")
    if cs.get("default_link_core") is not None:
        print(f"  the same link with every switch on: core {cs['default_link_core']:,} B")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("B", "build"))
    ap.add_argument("--json", help="write the figures to this file")
    args = ap.parse_args()
    cs = measure(args.build)
    print_report(cs)
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as fh:
            json.dump(cs, fh, indent=2)
            fh.write("\n")
    return 0 if cs["m0plus_Os_by_folder"] else 1


if __name__ == "__main__":
    sys.exit(main())
