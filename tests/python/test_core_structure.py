"""The core's structure (scripts/core_checks.py; `.venv/bin/python scripts/core_checks.py`
prints the folder graph and every finding):

- layers: the include graph of firmware/core/src and the reference graph of the objects of
  $B/host/libfixel.a and $B/m0plus/libfixel.a (nm: undefined symbols resolved to the object
  that defines them), folded to the stage folders, are acyclic; neither has a cycle between
  two files;
- symbols: every global symbol of both archives starts with fx_, the ones no public header
  declares with fx__, and every fx_ one without the double underscore is declared in
  firmware/core/include/fixel/*.h;
- switches: every FX_CONFIG_* name is a switch of fixel/fx_config.h, defined (with its
  default, under #ifndef) and described only there; the architecture and compiler tests of
  firmware/core are there only; the core compiles warning-free with each switch at 0 and in
  the minimal configuration of mk/apps.mk (FX_MINIMAL_CONFIG).

A check that cannot run (an archive or a compiler missing) fails; self-tests first prove
that each scan catches what it looks for.
"""

import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.path.join(ROOT, os.environ.get("B", "build"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import code_size  # noqa: E402
import core_checks  # noqa: E402


def joined(items):
    return "\n  " + "\n  ".join(i.replace("\n", "\n  ") for i in items)


@pytest.fixture(scope="module")
def layers():
    try:
        return core_checks.layers(BUILD)
    except core_checks.CheckError as e:
        pytest.fail(str(e))


# --- self-tests of the scans -------------------------------------------------------------------

def test_cycle_finder_finds_cycles_and_only_them():
    g = {"a": {"b": 1}, "b": {"c": 1}, "c": {"a": 1, "d": 1}, "d": {}, "e": {"e": 1}, "f": {"a": 1}}
    assert core_checks.cycles(g) == [["a", "b", "c"], ["e"]]
    assert core_checks.cycles({"a": {"b": 1}, "b": {}, "c": {"b": 1}}) == []
    assert core_checks.layer_order({"a": {"b": 1}, "b": {}}) == {"a": 1, "b": 0}
    assert core_checks.layer_order({"a": {"b": 1}, "b": {"a": 1}}) is None


def test_folding_keeps_only_edges_between_folders():
    g = {"vertex/a.c": {"vertex/b.h": [3], "math/m.h": [4], "fixel/fx_math.h": [5]}}
    assert core_checks.fold(g) == {"vertex": {"math": [("vertex/a.c", "math/m.h")]}}


def test_declaration_probe_tells_declared_from_undeclared():
    missing = core_checks.undeclared({"fx_mul", "fx_context_init", "fx_zz_nowhere", "fxp_zz_nowhere"}, ["gcc"])
    assert missing == {"fx_zz_nowhere", "fxp_zz_nowhere"}


def test_architecture_scan_catches_a_planted_test(tmp_path, monkeypatch):
    core = tmp_path / "core"
    (core / "src" / "x").mkdir(parents=True)
    (core / "src" / "x" / "a.c").write_text(
        "/* #if __x86_64__ in a comment is no test */\n#if defined(__ARM_ARCH) && \\\n    __ARM_ARCH >= 7\n"
        "#endif\n#ifdef __cplusplus\n#endif\n#if __GNUC__\n#endif\n")
    monkeypatch.setattr(core_checks, "CORE", str(core))
    monkeypatch.setattr(core_checks, "ROOT", str(tmp_path))
    arch, comp = core_checks.arch_test_violations()
    assert [a.split(" ")[:2] for a in arch] == [["core/src/x/a.c:2:", "__ARM_ARCH"]]
    assert [c.split(" ")[:2] for c in comp] == [["core/src/x/a.c:7:", "__GNUC__"]]


# --- 1. layers ---------------------------------------------------------------------------------

def test_includes_resolve(layers):
    assert not layers["unresolved"], "includes that resolve to no file:" + joined(layers["unresolved"])


def test_no_cycle_between_folders(layers):
    graph = core_checks.format_folder_graph(layers)
    print(graph)
    assert layers["folders"], "the folder graph is empty: the scan found no dependency at all"
    assert not layers["folder_cycles"], "the stage folders of firmware/core/src depend on each other in a " \
        "cycle:" + joined(layers["folder_cycles"]) + "\n" + graph


def test_no_include_cycle_between_files(layers):
    assert not layers["include_cycles"], "include cycles between files:" + joined(layers["include_cycles"])


def test_no_call_cycle_between_files(layers):
    assert layers["references"], "the reference graph is empty"
    assert not layers["reference_cycles"], \
        "objects of the core that call (or reference) each other in a cycle:" + joined(layers["reference_cycles"])


# --- 2. symbols --------------------------------------------------------------------------------

@pytest.mark.parametrize("profile", list(core_checks.PROFILES))
def test_global_symbols_are_prefixed_and_declared(profile):
    try:
        bad, summary = core_checks.symbol_violations(BUILD, profile)
    except core_checks.CheckError as e:
        pytest.fail(str(e))
    print(summary)
    assert not bad, f"{summary}\nglobal symbols that break the naming rule (public: fx_ and declared in " \
        "fixel/*.h; internal: fx__):" + joined(bad)


# --- 3. switches and architecture tests ---------------------------------------------------------

def test_config_switches_are_defined_and_described_only_in_fx_config():
    bad, switches = core_checks.switch_violations()
    assert len(switches) >= 5, f"fx_config.h defines only {sorted(switches)}: the parse is broken"
    assert not bad, "FX_CONFIG_* problems:" + joined(bad)


def test_switch_check_catches_unknown_names_and_defines(tmp_path):
    """The check itself: a misspelt switch anywhere, and a #define of one in firmware, are named."""
    switches, _ = core_checks.config_switches()
    known = sorted(switches)[0]
    unknown = "FX_CONFIG_" + "NO_SUCH_SWITCH"  # split: the tree-wide check reads this file too
    src = tmp_path / "planted.c"
    src.write_text(f"#if {known}\n#endif\n#if {unknown}\n#endif\n#define {known} 0\n")
    bad = core_checks.unknown_switches(str(src), switches, core_checks.firmware_line_checks)
    assert len(bad) == 2, bad
    assert f"planted.c:3: {unknown} is no switch" in bad[0]
    assert f"planted.c:5: #define {known}: switches are defined only in" in bad[1]
    assert core_checks.unknown_switches(str(src), switches) == bad[:1]


def test_architecture_tests_only_in_fx_config():
    arch, _ = core_checks.arch_test_violations()
    assert not arch, "architecture tests outside fixel/fx_config.h (derive an FX_ macro there):" + joined(arch)


def test_compiler_tests_only_in_fx_config():
    _, comp = core_checks.arch_test_violations()
    assert not comp, "compiler tests outside fixel/fx_config.h (derive an FX_ macro there):" + joined(comp)


def minimal_config():
    """The -D flags of FX_MINIMAL_CONFIG in mk/apps.mk (scripts/code_size.py reads them, as
    `make bench` reports them)."""
    flags = code_size.minimal_flags()
    assert flags, "mk/apps.mk defines no FX_MINIMAL_CONFIG"
    return flags


SWITCHES = sorted(core_checks.config_switches()[0])
CONFIGS = {f"{s}=0": [f"-D{s}=0"] for s in SWITCHES}
CONFIGS["minimal"] = minimal_config()


def compile_core(flags):
    """Every core source compiled (gcc -O0, the core's strict flags) in a scratch folder."""
    srcs = core_checks.src_files((".c",))
    with tempfile.TemporaryDirectory(prefix="fx-cfg-") as tmp:
        proc = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O0",
                               "-I", core_checks.INCLUDE, "-I", core_checks.SRC, *flags, "-c", *srcs],
                              cwd=tmp, capture_output=True, text=True, env={**os.environ, "LC_ALL": "C"})
    return proc.returncode, proc.stderr.replace(ROOT + os.sep, "")


@pytest.fixture(scope="module")
def config_builds():
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futures = {name: pool.submit(compile_core, flags) for name, flags in CONFIGS.items()}
        return {name: f.result() for name, f in futures.items()}


def test_minimal_config_names_every_switch():
    named = {re.match(r"-D(FX_CONFIG_\w+)=", f).group(1) for f in CONFIGS["minimal"]}
    assert named == set(SWITCHES), f"FX_MINIMAL_CONFIG (mk/apps.mk) sets {sorted(named)}; the switches of " \
        f"fx_config.h are {SWITCHES}"


@pytest.mark.parametrize("config", list(CONFIGS))
def test_core_builds_with_switch_off(config, config_builds):
    code, err = config_builds[config]
    errors = list(dict.fromkeys(l for l in err.splitlines() if re.search(r"\b(error|warning)\b", l)))
    assert code == 0, f"the core does not compile with {' '.join(CONFIGS[config])} (gcc -O0 -Werror):" + \
        joined(errors or err.splitlines()[-20:])
