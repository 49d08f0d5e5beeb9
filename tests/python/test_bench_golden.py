"""The anchor scene's frames, pinned: the CRC-32 of every pose's frame in each variant the
bench draws (Gouraud; textured at persp_step 8, 16, 1 and 0), against the values of the
arithmetic as it is defined today (docs/bench.md, "Tests").

The conformance suites compare pixels with an oracle within tolerances, so a change to the
span or set-up arithmetic that moves a few texels inside those tolerances passes them (a
chunk's end sample taken one pixel too far does). Issue 8 asks that the bench's frames stay
the same where the arithmetic is meant to be the same: these tests are that check, for the
-O2 host runner (fixel-bench), the -Os one (fixel-bench-Os: the FX_OPT_SIZE code paths), the
one on a core without its fast forms ($B/host-nofast/fixel-bench: FX_CONFIG_FAST_PATHS and
FX_CONFIG_FAST_TRANSFORM at 0, so the general forms alone) and the 32 KB banded
configuration. The Cortex-M frames equal the host's (test_bench_qemu.py).

A deliberate change of the arithmetic (a new rounding, another interpolation) changes these
values: update GOLDEN with the new ones and say in the commit and in docs/bench.md what
changed and why. Binaries: $B/bin/fixel-bench, $B/bin/fixel-bench-Os, $B/host-nofast/fixel-bench.
"""

import json
import os
import subprocess

import pytest

BUILD = os.environ.get("B", "build")
BENCH = os.path.join(BUILD, "bin", "fixel-bench")
BENCH_OS = os.path.join(BUILD, "bin", "fixel-bench-Os")
# the core without its fast forms (FX_CONFIG_FAST_PATHS=0, FX_CONFIG_FAST_TRANSFORM=0): the
# general forms alone must draw the same frames
BENCH_NOFAST = os.path.join(BUILD, "host-nofast", "fixel-bench")

# variant: (fixel-bench arguments, the frame CRC-32 of poses 0..7)
GOLDEN = {
    "gouraud": ([], "1080476d 2f89337f 41fa594f 3941b871 1497d575 d7f1b814 5e0b3d6f c36e14ae"),
    # the page's textured variant: the specialised perspective loop
    "textured_persp8": (["--textured", "--persp-step", "8"],
                        "3dfb6ebf b570deb5 ec942d9f 48399379 67cbab41 c6ae47af 98178b00 23fdd220"),
    # the same loop with chunks of 16 (rows up to 16 pixels take the tail run)
    "textured_persp16": (["--textured", "--persp-step", "16"],
                         "ca3d88c4 3f54a09d c5713e94 c781bb7a e4f896fe e083a544 eab34b81 2e9a7c1c"),
    # exact mode: the generic textured loop, a reciprocal per pixel
    "textured_exact": (["--textured", "--persp-step", "1"],
                       "62c0d5c0 7f067f39 66c5512d 4ddb553e 5c5fe213 dff7dbb2 12e62fbd 8605c513"),
    # affine: the specialised affine loop
    "textured_affine": (["--textured", "--persp-step", "0"],
                        "e332dd10 6cad6206 6652f0e9 82da1956 69564c49 8d017edd 2d6e6e0b f6c2762d"),
}
POSES = range(8)


def crc(binary, pose, args):
    out = subprocess.run([binary, "--pose", str(pose), "--json", *args], check=True, capture_output=True,
                         text=True, timeout=60).stdout
    stats = json.loads(out)
    assert stats["frame_status"] == 0, stats
    return stats["frame_crc32"]


@pytest.fixture(autouse=True)
def need_binaries():
    for b in (BENCH, BENCH_OS, BENCH_NOFAST):
        assert os.path.exists(b), f"{b} not built (make test builds it; or make {b})"


@pytest.mark.parametrize("variant", sorted(GOLDEN))
@pytest.mark.parametrize("binary", [BENCH, BENCH_OS, BENCH_NOFAST], ids=["O2", "Os", "nofast"])
def test_anchor_frames_are_the_pinned_ones(binary, variant):
    args, expected = GOLDEN[variant]
    got = " ".join(crc(binary, k, args) for k in POSES)
    assert got == expected, (
        f"{os.path.basename(binary)} {' '.join(args) or '(gouraud)'}: the anchor frames changed "
        f"(poses 0..7 now {got}); if the arithmetic changed on purpose, update GOLDEN and docs/bench.md")


def test_banded_32k_frames_are_the_full_frames():
    args, expected = GOLDEN["gouraud"]
    got = " ".join(crc(BENCH, k, ["--config", "banded_32k"]) for k in POSES)
    assert got == expected


def test_the_variants_differ():
    # five different definitions give five different frames (a pinned value copied from
    # another variant would not be a check)
    firsts = {GOLDEN[v][1].split()[0] for v in GOLDEN}
    assert len(firsts) == len(GOLDEN)
    assert all(len(GOLDEN[v][1].split()) == len(POSES) for v in GOLDEN)
