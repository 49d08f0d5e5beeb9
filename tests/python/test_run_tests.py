"""scripts/run_tests.py, the runner behind `make test`: what it counts and when it fails.

It drives $(B)/host/probe/gtest-probe (tests/tools/gtest_probe.cpp: a pass, a test that skips
when PROBE_SKIP is set, one that fails when PROBE_FAIL is set, a disabled one), the same
source built with no test at all, small pytest folders and shell checks written here.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
RUNNER = ROOT / "scripts" / "run_tests.py"
PROBE = BUILD / "host" / "probe" / "gtest-probe"
EMPTY = BUILD / "host" / "probe" / "gtest-probe-empty"


def probe(path):
    if not path.exists():
        pytest.fail(f"{path} missing: build it with `make B={BUILD.name} {path.relative_to(ROOT)}`")
    return str(path)


def runner(*args, **env):
    """Runs the runner with a clean environment plus env; (status, output lines)."""
    base = {k: v for k, v in os.environ.items() if k not in ("CI", "PROBE_SKIP", "PROBE_FAIL")}
    base.update(env)
    proc = subprocess.run([sys.executable, str(RUNNER), "--build", str(BUILD), *map(str, args)], cwd=ROOT,
                          env=base, capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stdout.splitlines()


def test_counts_passed_and_disabled_and_prints_the_summary_last():
    code, out = runner("--gtest", probe(PROBE))
    assert code == 0, out
    assert out[-1] == "3 passed, 0 failed, 1 skipped"
    assert out[0].startswith("ok   gtest ") and ": 3 passed, 0 failed, 1 skipped (" in out[0]
    assert "Probe.DISABLED_NeverRuns (disabled)" in out[1]


def test_a_gtest_skip_is_counted_and_named_with_its_reason():
    code, out = runner("--gtest", probe(PROBE), PROBE_SKIP="1")
    assert code == 0, out
    assert out[-1] == "2 passed, 0 failed, 2 skipped"
    assert any("Probe.SkipsWhenAsked (PROBE_SKIP is set)" in line for line in out), out


def test_under_ci_every_skip_fails():
    code, out = runner("--gtest", probe(PROBE), PROBE_SKIP="1", CI="true")
    assert code == 1, out
    assert out[-1] == "2 passed, 2 failed, 0 skipped"
    assert out[0].startswith("FAIL gtest ")
    assert any("Probe.SkipsWhenAsked (PROBE_SKIP is set) [skipped under CI=true]" in line for line in out), out


def test_a_failing_case_fails_the_suite_and_the_run():
    code, out = runner("--gtest", probe(PROBE), PROBE_FAIL="1")
    assert code == 1
    assert out[-1] == "2 passed, 1 failed, 1 skipped"
    assert any(line.strip() == "failed: Probe.FailsWhenAsked" for line in out), out


def test_test_selection_from_the_environment_is_ignored():
    # A filter would hide two tests; running the disabled one would fail the suite.
    code, out = runner("--gtest", probe(PROBE), GTEST_FILTER="Probe.Passes", GTEST_ALSO_RUN_DISABLED_TESTS="1",
                       TESTBRIDGE_TEST_ONLY="Probe.Passes")
    assert code == 0, out
    assert out[-1] == "3 passed, 0 failed, 1 skipped"


def test_a_binary_without_test_cases_fails():
    code, out = runner("--gtest", probe(EMPTY))
    assert code == 1
    assert out[-1] == "0 passed, 1 failed, 0 skipped"
    assert "no test case ran" in "\n".join(out)


def test_pytest_skips_are_counted_and_addopts_are_dropped(tmp_path):
    (tmp_path / "test_two.py").write_text(
        "import pytest\n\n\ndef test_runs():\n    assert True\n\n\n"
        "def test_skips():\n    pytest.skip('nothing to do here')\n")
    code, out = runner("--pytest", tmp_path, PYTEST_ADDOPTS="-k test_runs")
    assert code == 0, out
    assert out[-1] == "1 passed, 0 failed, 1 skipped"
    assert any("test_skips (nothing to do here)" in line for line in out), out
    code, out = runner("--pytest", tmp_path, CI="true")
    assert code == 1
    assert out[-1] == "1 passed, 1 failed, 0 skipped"


def test_pytest_collecting_nothing_fails(tmp_path):
    (tmp_path / "notes.txt").write_text("no tests here\n")
    code, out = runner("--pytest", tmp_path)
    assert code == 1
    assert out[-1] == "0 passed, 1 failed, 0 skipped"
    assert "(pytest collected no tests)" in "\n".join(out)


def test_checks_pass_on_exit_zero_and_see_the_build_folder(tmp_path):
    good, bad = tmp_path / "good.sh", tmp_path / "bad.sh"
    good.write_text(f'[ "$B" = "{BUILD}" ] && [ -z "${{GTEST_FILTER:-}}" ]\n')
    bad.write_text("echo broken; exit 3\n")
    code, out = runner("--check", good, "--check", bad, GTEST_FILTER="x")
    assert code == 1
    assert out[-1] == "1 passed, 1 failed, 0 skipped"
    assert out[0].startswith("ok   check ") and out[1].startswith("FAIL check ")
