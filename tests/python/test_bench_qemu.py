"""The Cortex-M figures of `make bench` (scripts/bench_qemu.py): fixel's QEMU plugin counts
exactly (a calibration image with known counts), the anchor frames counted on Cortex-M0+ and
M4F repeat exactly from run to run and are byte-identical to the host's
(`fixel-bench --frame-out`), the banded 32 KB configuration draws the same frame, and the M0+
images hold only ARMv6-M instructions. These fail — they never skip — when QEMU or the
images are missing. Images: $B/<profile>/anchor-bench.elf, plugin $B/bench/qemu/libfxcount.so
(both built by `make build` / `make bench`)."""

import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.path.abspath(os.environ.get("B", "build"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import bench_qemu  # noqa: E402
import bench_report  # noqa: E402

PLUGIN = os.path.join(BUILD, "bench", "qemu", "libfxcount.so")
BENCH = os.path.join(BUILD, "bin", "fixel-bench")
PREFIX = os.environ.get("ARM_PREFIX", "arm-none-eabi-")
PORT = os.path.join(ROOT, "firmware", "ports", "qemu-mps2")
M0_FLAGS = ["-mcpu=cortex-m0plus", "-mthumb", "-mfloat-abi=soft"]


def image(profile):
    return os.path.join(BUILD, profile, "anchor-bench.elf")


@pytest.fixture(autouse=True)
def tools_present():
    assert shutil.which("qemu-system-arm"), "qemu-system-arm is not installed (scripts/apt-packages.txt)"
    for path in (PLUGIN, BENCH, image("m0plus"), image("m4f")):
        assert os.path.exists(path), f"{path} missing (make build)"


def host_frame(tmp_path, pose, variant):
    out = tmp_path / f"host.{variant}.{pose}.rgb565"
    extra = {"gouraud": [], "textured": ["--textured", "--persp-step", "8"],
             "textured_affine": ["--textured", "--persp-step", "0"]}[variant]
    subprocess.run([BENCH, "--pose", str(pose), "--frame-out", str(out), *extra], check=True, timeout=60)
    return out.read_bytes()


def count(profile, core, variant, config, poses, workdir, tag):
    img = bench_qemu.Image(image(profile))
    frames = bench_qemu.run(img, core, variant, config, poses, str(workdir), PLUGIN, tag)
    return img, frames


@pytest.fixture(scope="module")
def calib(tmp_path_factory):
    """The calibration image (tests/bench/qemu/calib.c) for ARMv6-M, counted once."""
    d = tmp_path_factory.mktemp("calib")
    elf = d / "calib.elf"
    srcs = [os.path.join(ROOT, "tests", "bench", "qemu", "calib.c"),
            os.path.join(ROOT, "firmware", "apps", "bench", "anchor_bench_markers.c"),
            *(os.path.join(PORT, f) for f in ("startup.c", "semihost.c", "stack.c"))]
    subprocess.run([PREFIX + "gcc", *M0_FLAGS, "-O2", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                    "-I" + os.path.join(ROOT, "firmware", "apps", "bench"), "-I" + PORT, "-nostartfiles",
                    "-T", os.path.join(PORT, "mps2.ld"), "-Wl,--gc-sections", f"-Wl,-Map={d / 'calib.map'}",
                    *srcs, "-lc", "-lgcc", "-o", str(elf)], check=True, timeout=120)
    img = bench_qemu.Image(str(elf), required=bench_qemu.MARKERS)
    stderr, status, frames = bench_qemu.qemu_count(img, "mps2-an385", (), str(d), PLUGIN, "calib")
    assert status == 0 and "calib: done" in stderr, stderr
    return img, frames, bench_qemu.analyse(img, frames)


def test_plugin_counts_known_code_exactly(calib):
    img, frames, prof = calib
    assert len(frames) == 3
    # nops1000: 1,000 nops + bx lr, once then twice; nothing else runs in the frame function.
    assert [f["instructions"] for f in frames[:2]] == [1001, 2002]
    lo, hi = img.by_name["nops1000"][:2]
    assert sorted(c for pc, c in frames[1]["pcs"].items() if lo <= pc < hi) == [2] * 1001
    # The region is exactly the per-PC counts; the harness is the markers and main's calls.
    for f in frames:
        assert f["region"] == sum(f["pcs"].values())
        assert 0 < f["harness"] < 40


def test_plugin_attributes_a_helper_to_its_caller(calib):
    img, frames, _ = calib
    mul = frames[2]
    lo, hi = img.by_name["__aeabi_lmul"][:2]
    helper_self = sum(c for pc, c in mul["pcs"].items() if lo <= pc < hi)
    assert helper_self > 10
    [(site, entry, calls, insns)] = mul["calls"]
    assert img.function_at(site)[2] == "mul64" and entry == lo
    assert (calls, insns) == (1, helper_self)
    mlo, mhi = img.by_name["mul64"][:2]
    mul64_self = sum(c for pc, c in mul["pcs"].items() if mlo <= pc < mhi)
    assert mul["instructions"] == mul64_self + helper_self


@pytest.mark.parametrize("profile,core,variant,pose", [
    ("m0plus", "cortex_m0plus", "gouraud", 0),
    ("m0plus", "cortex_m0plus", "textured", 3),
    ("m4f", "cortex_m4f", "gouraud", 5),
    ("m4f", "cortex_m4f", "textured", 2),
    ("m0plus", "cortex_m0plus", "textured_affine", 4),
    ("m4f", "cortex_m4f", "textured_affine", 7),
])
def test_counts_repeat_and_frames_match_the_host(tmp_path, profile, core, variant, pose):
    img, first = count(profile, core, variant, "full", [pose], tmp_path, "a")
    _, second = count(profile, core, variant, "full", [pose], tmp_path, "b")
    prof = bench_qemu.analyse(img, first)
    bench_qemu.analyse(img, second)
    a, b = first[0], second[0]
    assert a["region"] == b["region"] and a["pcs"] == b["pcs"] and a["calls"] == b["calls"]
    assert a["instructions"] == b["instructions"]
    assert 1_000_000 < a["instructions"] < 100_000_000
    assert a["region"] - a["instructions"] == a["harness"] < 40
    host = host_frame(tmp_path, pose, variant)
    assert len(host) == 320 * 240 * 2
    with open(a["frame_file"], "rb") as fh:
        assert fh.read() == host, f"{core} {variant} pose {pose}: frame differs from the host's"
    assert prof["helper_attribution_exact"]
    assert prof["functions"][0]["group"] in ("core", "libgcc")


def test_minimal_configuration_draws_the_hosts_frames(tmp_path):
    """The minimal configuration (FX_MINIMAL_CONFIG, M0+ -Os) is run, not only linked: its
    Gouraud frames are the full core's, byte for byte, and it refuses the textured variant
    with a message rather than drawing something else."""
    assert os.path.exists(image("m0plus-min")), f"{image('m0plus-min')} missing (make build)"
    assert bench_qemu.armv6m_violations(image("m0plus-min")) == []
    _, frames = count("m0plus-min", "cortex_m0plus", "gouraud", "full", [0, 5], tmp_path, "min")
    for f in frames:
        assert f["stats"]["status"] == 0 and f["stats"]["covered"] > 18000
        with open(f["frame_file"], "rb") as fh:
            assert fh.read() == host_frame(tmp_path, f["pose"], "gouraud"), f"pose {f['pose']} differs"
    with pytest.raises(bench_qemu.Error, match="no texture support"):
        count("m0plus-min", "cortex_m0plus", "textured", "full", [0], tmp_path, "min.tex")


def test_banded_32k_draws_the_full_frame_within_32k(tmp_path):
    _, frames = count("m0plus", "cortex_m0plus", "gouraud", "banded_32k", [1], tmp_path, "banded")
    f = frames[0]
    with open(f["frame_file"], "rb") as fh:
        assert fh.read() == host_frame(tmp_path, 1, "gouraud")
    st = f["stats"]
    assert st["config"] == "banded_32k" and st["status"] == 0
    assert st["buffers"] + st["context"] + st["pipeline"] + st["stack"] <= 32768
    assert st["stack"] > 200


@pytest.mark.parametrize("profile", ["m0plus", "m0plus-Os"])
def test_m0plus_images_hold_only_armv6m_instructions(profile):
    assert os.path.exists(image(profile)), f"{image(profile)} missing (make build)"
    assert bench_qemu.armv6m_violations(image(profile)) == []


def test_armv6m_check_catches_v7m_instructions(tmp_path):
    """The check is not vacuous: CBZ and MUL.W (v7-M) in an ARMv6-M object are flagged,
    and so is the Cortex-M4F image."""
    src = tmp_path / "v7.s"
    src.write_text(".syntax unified\n.thumb\n.text\n.thumb_func\nf:\n  movs r0, #1\n"
                   "  .inst.n 0xb100\n  .inst.w 0xfb00f001\n  bl f\n  bx lr\n")
    obj = tmp_path / "v7.o"
    subprocess.run([PREFIX + "as", "-mcpu=cortex-m0plus", str(src), "-o", str(obj)], check=True, timeout=60)
    bad = bench_qemu.armv6m_violations(str(obj))
    assert [addr for addr, _ in bad] == [2, 4]
    assert bench_qemu.armv6m_violations(image("m4f"))


def test_bad_plugin_arguments_stop_qemu(tmp_path):
    proc = subprocess.run(["qemu-system-arm", "-M", "mps2-an385", "-display", "none", "-monitor", "none",
                           "-serial", "none", "-plugin", f"{PLUGIN},out=x.txt", "-kernel", image("m0plus")],
                          cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    assert "needs out=FILE, begin=ADDR and end=ADDR" in proc.stderr + proc.stdout


def test_banded_32k_stays_within_1_15_of_the_full_frame_on_the_m4f(tmp_path):
    """Issue 8's bound where its margin is smallest (docs/bench.md): the M4F's banded_32k
    frame, the 8 poses' mean as `make bench` counts it, at most 1.15 x the full frame's, in
    32 KB with the stack."""
    poses = list(range(8))
    img, full = count("m4f", "cortex_m4f", "gouraud", "full", poses, tmp_path / "full", "full")
    _, banded = count("m4f", "cortex_m4f", "gouraud", "banded_32k", poses, tmp_path / "banded", "banded")
    for f in banded:
        st = f["stats"]
        assert st["status"] == 0 and st["buffers"] + st["context"] + st["pipeline"] + st["stack"] <= 32768
    full_mean = bench_qemu.analyse(img, full)["instructions_per_frame"]
    ratio = bench_qemu.analyse(img, banded)["instructions_per_frame"] / full_mean
    assert 1.0 < ratio <= 1.15, f"M4F banded_32k costs {ratio:.4f} x the full frame"


# Issue 8's speed musts that hold (docs/bench.md): at most 0.8 x the best other renderer of
# shared/BENCH-SCENE.md (scripts/bench_report.py's table), the 8 poses' mean at -O2 as
# `make bench` counts it. The textured must on the M4F does not hold (docs/bench.md says why),
# so it is not here; a change that loses one of these fails before `make bench` is read.
@pytest.mark.parametrize("profile,core,variant", [
    ("m4f", "cortex_m4f", "gouraud"),
    ("m0plus", "cortex_m0plus", "gouraud"),
    ("m0plus", "cortex_m0plus", "textured"),
])
def test_speed_musts_that_hold_on_the_cortex_m_cores(tmp_path, profile, core, variant):
    best = bench_report.best_of(bench_report.reference_table(), variant, core)
    img, frames = count(profile, core, variant, "full", list(range(bench_report.POSES)), tmp_path, "must")
    per_frame = bench_qemu.analyse(img, frames)["instructions_per_frame"]
    ratio = per_frame / best[core]
    assert ratio <= 0.8, (f"{core} {variant}: {per_frame:,.0f} instructions per frame, {ratio:.3f} x "
                          f"{best['renderer']}'s {best[core]:,.0f} (issue 8's must: 0.8 x)")
