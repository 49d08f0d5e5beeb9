"""Figures the docs quote, measured again: a doc that states a number must stay true.

Code sizes on the Cortex-M0+ (arm-none-eabi-size, text + data, 1 KB = 1000 bytes) of the
asset loader (docs/asset-format.md §3.1) and of the texture modules (docs/textures.md),
from the m0plus library `make build` compiles (-O2) and, for -Os, the same sources compiled
here with the m0plus profile's flags. Each figure must still be quoted in its doc, and the
measurement must round to within 3 % of it (the docs give one decimal).
"""

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
LIB_M0 = BUILD / "m0plus" / "libfixel.a"
PREFIX = os.environ.get("ARM_PREFIX", "arm-none-eabi-")
M0_FLAGS = ["-mcpu=cortex-m0plus", "-mthumb", "-mfloat-abi=soft", "-ffunction-sections", "-fdata-sections",
            "-std=c99", "-I", str(ROOT / "firmware" / "core" / "include")]
ASSET_SOURCES = ["fx_asset.c", "fx_asset_check.c", "fx_asset_view.c", "fx_crc32.c"]


def sizes(path):
    """{object name: text + data} for an archive or object file."""
    out = subprocess.run([PREFIX + "size", str(path)], check=True, capture_output=True, text=True).stdout
    result = {}
    for line in out.splitlines()[1:]:
        f = line.split()
        name = os.path.basename(re.sub(r" \(ex .*\)$", "", line.split("\t")[-1].strip()))
        result[name] = int(f[0]) + int(f[1])
    return result


def lib_sizes():
    if not LIB_M0.exists():
        pytest.fail(f"{LIB_M0} missing: build it with `make B={BUILD.name} {LIB_M0.relative_to(ROOT)}`")
    return sizes(LIB_M0)


def source(name):
    found = sorted((ROOT / "firmware" / "core").rglob(name))
    assert len(found) == 1, f"{name}: {found} (the core's file moved? update {__file__})"
    return found[0]


def quoted(doc, text):
    body = (ROOT / "docs" / doc).read_text()
    assert text in " ".join(body.split()), f"docs/{doc} no longer says {text!r}: update this test with it"


def assert_figure(measured_bytes, kb, what):
    assert abs(measured_bytes / 1000 - kb) <= 0.03 * kb, f"{what}: {measured_bytes} bytes, the doc says {kb} KB"


def test_asset_loader_code_size_matches_the_asset_format_doc(tmp_path):
    quoted("asset-format.md", "for a Cortex-M0+: 11.5 KB at -Os, 14.4 KB at -O2")
    lib = lib_sizes()
    o2 = sum(lib[n.replace(".c", ".o")] for n in ASSET_SOURCES)
    assert_figure(o2, 14.4, "loader at -O2")  # measured 14360 (.fxa 1.1)
    os_total = 0
    for n in ASSET_SOURCES:
        obj = tmp_path / n.replace(".c", ".o")
        subprocess.run([PREFIX + "gcc", *M0_FLAGS, "-Os", "-c", str(source(n)), "-o", str(obj)], check=True)
        os_total += sum(sizes(obj).values())
    assert_figure(os_total, 11.5, "loader at -Os")  # measured 11543 (.fxa 1.1)


def test_texture_code_sizes_match_the_textures_doc(tmp_path):
    quoted("textures.md", "Code size at -O2 on Cortex-M0+: textured span loops 20.1 KB, of which the generic loop 13.7 KB")
    quoted("textures.md", "set-up 14.0 KB (shared with untextured triangles;")
    quoted("textures.md", "sampler and builder 3.5 KB")
    lib = lib_sizes()
    assert_figure(lib["fx_span_tex.o"], 20.1, "textured span loops")       # measured 20052 (a row's last chunk: its own pixel loop)
    # the generic loop alone: the same file without the specialised loops
    obj = tmp_path / "fx_span_tex_generic.o"
    subprocess.run([PREFIX + "gcc", *M0_FLAGS, "-O2", "-I", str(ROOT / "firmware" / "core" / "src"),
                    "-DFX_CONFIG_SPECIALISED=0", "-c", str(source("fx_span_tex.c")), "-o", str(obj)], check=True)
    assert_figure(sum(sizes(obj).values()), 13.7, "generic textured loop")  # measured 13872
    assert_figure(lib["fx_setup.o"], 14.0, "triangle set-up")               # measured 13960 (fx__cross14 inlined)
    assert_figure(lib["fx_texture.o"], 3.5, "sampler and MIP builder")      # measured 3472 (the mag / min picks)
