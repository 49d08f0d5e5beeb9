"""fixel-bench --textured: the anchor scene's textured variant renders the same coverage as
the Gouraud frame with different pixels, persp_step 8 and affine differ from each other, and
a bad --persp-step is refused (status 2). Binary: $B/bin/fixel-bench."""

import json
import os
import subprocess

import pytest

BUILD = os.environ.get("B", "build")
BENCH = os.path.join(BUILD, "bin", "fixel-bench")


CLEAR565 = (24 >> 3) << 11 | (28 >> 2) << 5 | (24 >> 3)  # the anchor scene's clear colour


def stats(*args):
    out = subprocess.run([BENCH, "--pose", "3", "--json", *args], check=True,
                         capture_output=True, text=True, timeout=60).stdout
    return json.loads(out)


def drawn_set(tmp_path, *args):
    """The pixels of pose 3 that are not the clear colour (the scene never draws it)."""
    frame = tmp_path / "frame.raw"
    subprocess.run([BENCH, "--pose", "3", "--frame-out", str(frame), *args], check=True, capture_output=True,
                   timeout=60)
    raw = frame.read_bytes()
    return {i // 2 for i in range(0, len(raw), 2) if (raw[i] | raw[i + 1] << 8) != CLEAR565}


@pytest.fixture(autouse=True)
def need_binary():
    assert os.path.exists(BENCH), f"{BENCH} not built (make bench or make {BENCH})"


def test_textured_variant_covers_the_same_pixels_with_other_colours(tmp_path):
    g, t8, t0 = stats(), stats("--textured"), stats("--textured", "--persp-step", "0")
    assert t8["covered_pixels"] == g["covered_pixels"] == t0["covered_pixels"]
    # the same pixels, not only as many
    drawn = drawn_set(tmp_path)
    assert len(drawn) == g["covered_pixels"]
    assert drawn_set(tmp_path, "--textured") == drawn
    assert drawn_set(tmp_path, "--textured", "--persp-step", "0") == drawn
    assert t8["frame_status"] == 0 and t0["frame_status"] == 0
    assert len({g["frame_crc32"], t8["frame_crc32"], t0["frame_crc32"]}) == 3
    assert stats("--textured", "--persp-step", "8") == t8  # the default is 8


def test_bad_persp_step_is_refused():
    proc = subprocess.run([BENCH, "--pose", "0", "--textured", "--persp-step", "4"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "error: --persp-step: expected 0|1|8|16, got '4'" in proc.stderr
