"""The `fixel` command as users meet it: installed in the venv, --help, one-line errors."""

import os
import subprocess
import sys

import pytest

FIXEL = os.path.join(os.path.dirname(sys.executable), "fixel")


def run(*args):
    return subprocess.run([FIXEL, *args], capture_output=True, text=True, timeout=60)


def test_fixel_command_is_installed_in_the_venv():
    assert os.access(FIXEL, os.X_OK), FIXEL


def test_help_lists_commands():
    proc = run("--help")
    assert proc.returncode == 0
    assert "usage: fixel" in proc.stdout
    assert "version" in proc.stdout


def test_version_matches_package():
    import fixel

    proc = run("version")
    assert proc.returncode == 0
    assert proc.stdout.strip() == f"fixel {fixel.__version__}"


@pytest.mark.parametrize("argv", [["no-such-command"], ["--no-such-flag"]])
def test_bad_usage_is_one_clear_error_and_nonzero(argv):
    proc = run(*argv)
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    assert "error:" in proc.stderr
