"""`make run`'s program (sim/headless/fixel_demo.c): the frames it assembles from flushed
bands are whole pictures, the same whatever the band height, and its statistics add up."""

import os
import re
import subprocess

import numpy as np
import pytest
from PIL import Image

BUILD = os.environ.get("B", "build")
DEMO = os.path.join(BUILD, "bin", "fixel-demo")
CLEAR = (24 >> 3 << 3 | 24 >> 5, 28 >> 2 << 2 | 28 >> 6, 24 >> 3 << 3 | 24 >> 5)  # RGB565, expanded

pytestmark = pytest.mark.skipif(not os.access(DEMO, os.X_OK), reason=f"{DEMO} not built")


def run_demo(out, *args):
    proc = subprocess.run([DEMO, "--out", str(out), *args], capture_output=True, text=True,
                          timeout=60, check=True)
    return proc.stdout


def test_writes_the_last_frame_and_samples(tmp_path):
    text = run_demo(tmp_path, "--frames", "13", "--every", "6")
    names = sorted(os.listdir(tmp_path))
    assert names == ["demo.png", "demo_000.png", "demo_006.png", "demo_012.png"]
    img = Image.open(tmp_path / "demo.png").convert("RGB")
    assert img.size == (320, 240)
    pixels = np.asarray(img)
    drawn = int(np.any(pixels != np.array(CLEAR, dtype=np.uint8), axis=2).sum())
    m = re.search(r"(\d+) in the last frame", text)
    assert m and int(m.group(1)) == drawn and drawn > 5000
    # The last sample is the last frame.
    assert np.array_equal(np.asarray(Image.open(tmp_path / "demo_012.png").convert("RGB")), pixels)


def test_statistics_add_up(tmp_path):
    text = run_demo(tmp_path, "--frames", "4", "--every", "0")
    m = re.search(r"([\d.]+) submitted, ([\d.]+) drawn, ([\d.]+) culled \(back\), ([\d.]+) clipped, "
                  r"([\d.]+) rejected", text)
    submitted, drawn, culled, clipped, rejected = (float(v) for v in m.groups())
    assert submitted == 1472 + 12
    assert drawn + culled + clipped + rejected == submitted
    assert 300 < drawn < 700
    m = re.search(r"bands flushed: (\d+) \((\d+) bytes", text)
    assert int(m.group(1)) == 4 * 6 and int(m.group(2)) == 4 * 320 * 240 * 2


@pytest.mark.parametrize("band_height", ["1", "7", "240"])
def test_band_height_does_not_change_the_picture(tmp_path, band_height):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    run_demo(a, "--frames", "3", "--every", "0")
    run_demo(b, "--frames", "3", "--every", "0", "--band-height", band_height)
    assert (a / "demo.png").read_bytes() == (b / "demo.png").read_bytes()
