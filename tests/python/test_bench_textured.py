"""fixel-bench --textured: the anchor scene's textured variant renders the same coverage as
the Gouraud frame with different pixels, persp_step 8 and affine differ from each other, and
a bad --persp-step is refused (status 2). Binary: $B/bin/fixel-bench."""

import json
import os
import subprocess

import pytest

BUILD = os.environ.get("B", "build")
BENCH = os.path.join(BUILD, "bin", "fixel-bench")


def stats(*args):
    out = subprocess.run([BENCH, "--pose", "3", "--json", *args], check=True,
                         capture_output=True, text=True, timeout=60).stdout
    return json.loads(out)


@pytest.fixture(autouse=True)
def need_binary():
    assert os.path.exists(BENCH), f"{BENCH} not built (make bench or make {BENCH})"


def test_textured_variant_covers_the_same_pixels_with_other_colours():
    g, t8, t0 = stats(), stats("--textured"), stats("--textured", "--persp-step", "0")
    assert t8["covered_pixels"] == g["covered_pixels"] == t0["covered_pixels"]
    assert t8["frame_status"] == 0 and t0["frame_status"] == 0
    assert len({g["frame_crc32"], t8["frame_crc32"], t0["frame_crc32"]}) == 3
    assert stats("--textured", "--persp-step", "8") == t8  # the default is 8


def test_bad_persp_step_is_refused():
    proc = subprocess.run([BENCH, "--pose", "0", "--textured", "--persp-step", "4"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "usage" in proc.stderr
