"""Every `fixel convert` / `fixel inspect` problem is one `error:` line naming the file, a
non-zero exit status and no traceback. Most cases call fixel.cli.main in-process with
stdout/stderr captured (fast); a few run the installed `fixel` command as users do."""

import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from fixel import cli

ROOT = Path(__file__).resolve().parents[2]
FIXEL = os.path.join(os.path.dirname(sys.executable), "fixel")
MALFORMED = Path("..") / "shared" / "models" / "malformed"


def run_proc(*args):
    return subprocess.run([FIXEL, *map(str, args)], capture_output=True, text=True, timeout=60, cwd=ROOT)


def run(*args):
    """cli.main in-process at the repository root; (returncode, stdout, stderr) like run_proc."""
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = cli.main([str(a) for a in args])
            except SystemExit as exc:
                rc = exc.code if isinstance(exc.code, int) else 1
    finally:
        os.chdir(cwd)
    return SimpleNamespace(returncode=rc, stdout=out.getvalue(), stderr=err.getvalue())


def assert_one_error(proc, names):
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip("\n").split("\n")
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: "), lines[0]
    assert str(names) in lines[0], (names, lines[0])
    return lines[0]


def _malformed():
    d = ROOT / MALFORMED
    if not d.is_dir():
        return []
    return [str(MALFORMED / p.relative_to(d)) for p in sorted(d.rglob("*"))
            if p.suffix in (".gltf", ".glb")]


@pytest.mark.parametrize("model", _malformed())
def test_shared_malformed_models(model, tmp_path):
    """Each file the importer rejects is one error line; the ones it accepts (valid files
    that broke older tinygltf versions) convert to an asset."""
    from fixel import gltf

    try:
        gltf.load(ROOT / model)
        accepted = True
    except gltf.GltfError:
        accepted = False
    proc = run("convert", model, "-o", tmp_path / "m.fxa")
    if accepted:
        assert proc.returncode == 0, proc.stderr
    else:
        assert_one_error(proc, model)
        assert not (tmp_path / "m.fxa").exists()
        assert_one_error(run("inspect", model), model)


@pytest.mark.parametrize("cut", [0, 11, 12, 100, -1])
def test_truncated_glb(cut, tmp_path):
    data = (ROOT / "models" / "arm.glb").read_bytes()
    bad = tmp_path / "cut.glb"
    bad.write_bytes(data[:cut] if cut >= 0 else data[:-1])
    assert_one_error(run("convert", bad, "-o", tmp_path / "o.fxa"), bad)
    assert_one_error(run("inspect", bad), bad)


def test_not_gltf_and_missing_and_directory(tmp_path):
    text = tmp_path / "notes.gltf"
    text.write_text("hello, not JSON\n")
    assert_one_error(run("convert", text, "-o", tmp_path / "o.fxa"), text)
    missing = tmp_path / "missing.glb"
    line = assert_one_error(run("convert", missing, "-o", tmp_path / "o.fxa"), missing)
    assert "no such file" in line
    assert_one_error(run("inspect", missing), missing)
    assert_one_error(run("convert", tmp_path, "-o", tmp_path / "o.fxa"), tmp_path)


def _without_dac_override():
    """preexec_fn for root: drop CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH from the bounding
    set, so that the exec'd process (still uid 0) is refused a mode-0 file as anyone is."""
    import ctypes
    libc = ctypes.CDLL(None, use_errno=True)
    for cap in (1, 2):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH (linux/capability.h)
        if libc.prctl(24, cap, 0, 0, 0) != 0:  # PR_CAPBSET_DROP
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def test_unreadable_file(tmp_path):
    f = tmp_path / "locked.glb"
    f.write_bytes((ROOT / "models" / "arm.glb").read_bytes())
    f.chmod(0)
    try:
        for cmd in (["convert", f, "-o", tmp_path / "o.fxa"], ["inspect", f]):
            if os.geteuid() == 0:
                # root reads everything: run the installed command without that privilege
                proc = subprocess.run([FIXEL, *map(str, cmd)], capture_output=True, text=True, timeout=60,
                                      cwd=ROOT, preexec_fn=_without_dac_override)
            else:
                proc = run(*cmd)
            line = assert_one_error(proc, f)
            assert "permission denied" in line.lower(), line
        assert not (tmp_path / "o.fxa").exists()
    finally:
        f.chmod(0o644)


def test_output_folder_created_or_refused_and_bad_extension(tmp_path):
    out = tmp_path / "no" / "such" / "dir" / "o.fxa"
    assert run("convert", "models/cube.gltf", "-o", out).returncode == 0 and out.is_file()
    blocked = tmp_path / "no" / "such" / "dir" / "o.fxa" / "p.fxa"  # a file where a folder must go
    line = assert_one_error(run("convert", "models/cube.gltf", "-o", blocked), blocked)
    assert "cannot create the folder" in line and "a file is in the way" in line
    assert_one_error(run("convert", "models/cube.gltf", "-o", tmp_path / "o.png"), tmp_path / "o.png")


@pytest.mark.parametrize("option", [
    ["--max-texture", "100"], ["--max-texture", "big"], ["--max-texture", "2048"],
    ["--normals", "float"], ["--texture-format", "rgb888"], ["--colormap-rows", "1"],
    ["--max-joints", "0"], ["--max-triangles", "-5"], ["--resample", "fast"],
])
def test_bad_option_values(option, tmp_path):
    # a usage error: the option and the value named (not the model), exit status 2
    proc = run("convert", "models/cube.gltf", "-o", tmp_path / "o.fxa", *option)
    line = assert_one_error(proc, option[0])
    assert proc.returncode == 2, proc.stderr
    assert option[1] in line, line
    assert line.startswith(f"error: {option[0]}: ") and line.endswith("(see fixel convert --help)"), line
    assert not (tmp_path / "o.fxa").exists()


def test_bad_palette_file_is_named(tmp_path):
    assert_one_error(run("convert", "models/cube.gltf", "-o", tmp_path / "o.fxa", "--palette",
                         tmp_path / "none.pal"), tmp_path / "none.pal")
    bad = tmp_path / "odd.pal"
    bad.write_bytes(b"\1\2\3\4")
    assert_one_error(run("convert", "models/cube.gltf", "-o", tmp_path / "o.fxa", "--texture-format",
                         "i8", "--palette", bad), bad)


def test_limits_exceeded_name_the_mesh_and_counts(tmp_path):
    line = assert_one_error(run("convert", "models/teapot.gltf", "-o", tmp_path / "o.fxa",
                                "--max-triangles", "100"), "models/teapot.gltf")
    assert "more than --max-triangles 100" in line and "mesh 0" in line
    line = assert_one_error(run("convert", "models/arm.glb", "-o", tmp_path / "o.fxa",
                                "--max-joints", "1"), "models/arm.glb")
    assert "joints, more than --max-joints 1" in line
    assert not (tmp_path / "o.fxa").exists()


def test_debug_shows_the_traceback(tmp_path):
    proc = run_proc("--debug", "convert", tmp_path / "missing.glb", "-o", tmp_path / "o.fxa")
    assert proc.returncode != 0 and "Traceback" in proc.stderr


def test_corrupt_fxa_is_one_error(tmp_path):
    out = tmp_path / "c.fxa"
    assert run("convert", "models/cube.gltf", "-o", out).returncode == 0
    data = bytearray(out.read_bytes())
    data[200] ^= 0xFF
    out.write_bytes(bytes(data))
    line = assert_one_error(run("inspect", out), out)
    assert "CRC" in line
    out.write_bytes(bytes(data[:20]))
    assert_one_error(run("inspect", out), out)
    assert_one_error(run("inspect", tmp_path / "none.fxa"), tmp_path / "none.fxa")


def test_installed_command_one_line_error(tmp_path):
    bad = tmp_path / "cut.glb"
    bad.write_bytes((ROOT / "models" / "arm.glb").read_bytes()[:100])
    assert_one_error(run_proc("convert", bad, "-o", tmp_path / "o.fxa"), bad)
    assert_one_error(run_proc("convert", "models/cube.gltf", "-o", tmp_path / "o.fxa",
                              "--normals", "float"), "--normals")


def test_help_explains_every_option():
    proc = run_proc("convert", "--help")
    assert proc.returncode == 0
    for opt in ("--normals", "--max-texture", "--mips", "--no-mips", "--texture-format", "--palette",
                "--colormap-rows", "--blend-table", "--flatten", "--resample", "--max-joints",
                "--max-triangles", "--progress", "-o"):
        assert opt in proc.stdout, opt
    assert "--json" in run_proc("inspect", "--help").stdout


def test_progress_bar_only_when_asked(tmp_path):
    quiet = run("convert", "models/teapot.gltf", "-o", tmp_path / "a.fxa")
    # Not a terminal: the warnings and the summary, no progress.
    assert quiet.returncode == 0 and "baking" not in quiet.stderr and "importing" not in quiet.stderr
    assert "left out: 2" in quiet.stderr
    loud = run("convert", "models/teapot.gltf", "-o", tmp_path / "b.fxa", "--progress")
    assert loud.returncode == 0 and "baking" in loud.stderr
    assert (tmp_path / "a.fxa").read_bytes() == (tmp_path / "b.fxa").read_bytes()
