"""The benchmark harness (sim/headless/fixel_bench.c) run natively, without valgrind: the
frame it renders for a pose is the frame whose statistics it reports, and it is the same
frame every run (the instruction counts of `make bench` rely on that)."""

import json
import os
import subprocess

import pytest

BUILD = os.environ.get("B", "build")
BENCH = os.path.join(BUILD, "bin", "fixel-bench")
W, H = 320, 240
CLEAR565 = (24 >> 3) << 11 | (28 >> 2) << 5 | (24 >> 3)

pytestmark = pytest.mark.skipif(not os.access(BENCH, os.X_OK), reason=f"{BENCH} not built")


def render(pose, tmp_path):
    frame = tmp_path / f"pose{pose}.raw"
    out = subprocess.run([BENCH, "--pose", str(pose), "--json", "--frame-out", str(frame)],
                         check=True, capture_output=True, text=True, timeout=60).stdout
    return json.loads(out), frame.read_bytes()


def test_frame_matches_reported_coverage(tmp_path):
    stats, raw = render(0, tmp_path)
    assert len(raw) == W * H * 2
    pixels = [raw[i] | raw[i + 1] << 8 for i in range(0, len(raw), 2)]
    drawn = sum(1 for p in pixels if p != CLEAR565)
    assert drawn == stats["covered_pixels"]
    # The page: about 18,100-18,600 covered pixels; the exact scene gives 18,2xx-18,8xx.
    assert 18100 <= stats["covered_pixels"] <= 18900
    assert stats["triangles"] == 1472 + 12
    assert stats["front_facing"] + stats["back_facing"] == stats["triangles"]
    assert 355 <= stats["front_facing"] <= 395  # the page: about 374
    assert stats["clipped"] == stats["rejected"] == stats["guard_band_rejected"] == 0
    # The sphere sits right of centre, the cube up left: both are in the picture.
    cube_px = pixels[(80 * W) + 110]
    sphere_px = pixels[(130 * W) + 190]
    assert cube_px != CLEAR565 and sphere_px != CLEAR565 and cube_px != sphere_px


def test_same_binary_same_frame(tmp_path):
    a, raw_a = render(5, tmp_path)
    b, raw_b = render(5, tmp_path)
    assert a == b and raw_a == raw_b


def test_info_reports_the_ram_of_the_frame():
    info = json.loads(subprocess.run([BENCH, "--info"], check=True, capture_output=True,
                                     text=True, timeout=30).stdout)
    ram = info["ram"]
    assert ram["color_bytes"] == W * H * 2 and ram["depth_bytes"] == W * H * 2
    parts = sum(v for k, v in ram.items() if k.endswith("_bytes") and k != "total_bytes")
    assert ram["total_bytes"] == parts
    assert info["frame_function"] == "anchor_render_frame"


def test_bad_pose_is_refused():
    proc = subprocess.run([BENCH, "--pose", "8"], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 2 and proc.stderr.startswith("error: --pose: expected an integer in [0, 7], got '8'")


@pytest.mark.parametrize("mode", [["--band-height", "40"], ["--band-height", "7"],
                                  ["--band-height", "40", "--bin", "49152"],
                                  ["--band-height", "40", "--bin", "4000"]])
def test_banded_runs_draw_the_same_frame(tmp_path, mode):
    full, raw_full = render(3, tmp_path)
    frame = tmp_path / "banded.raw"
    out = subprocess.run([BENCH, "--pose", "3", "--json", "--frame-out", str(frame), *mode],
                         check=True, capture_output=True, text=True, timeout=60).stdout
    banded = json.loads(out)
    assert frame.read_bytes() == raw_full
    assert banded["covered_pixels"] == full["covered_pixels"]
    if "--bin" in mode:
        arena = int(mode[mode.index("--bin") + 1])
        assert banded["bin_arena_used"] <= arena
        # A too small arena is reported (FX_ERR_ARENA_FULL) and the frame still completes.
        assert banded["frame_status"] == (-3 if arena < 30000 else 0)


def test_banded_32k_config_draws_the_same_frame_and_measures_its_stack(tmp_path):
    full, raw_full = render(2, tmp_path)
    frame = tmp_path / "banded.raw"
    out = subprocess.run([BENCH, "--pose", "2", "--json", "--config", "banded_32k", "--stack",
                          "--frame-out", str(frame)], check=True, capture_output=True, text=True, timeout=60).stdout
    banded = json.loads(out)
    info = json.loads(subprocess.run([BENCH, "--info"], check=True, capture_output=True, text=True,
                                     timeout=30).stdout)
    cfg = {c["name"]: c for c in info["configs"]}["banded_32k"]
    assert frame.read_bytes() == raw_full
    assert banded["config"] == "banded_32k" and banded["band_height"] == cfg["band_height"] < H
    assert banded["bin_arena_bytes"] == cfg["bin_arena_bytes"] and banded["bin_arena_used"] <= cfg["bin_arena_bytes"]
    assert 200 < banded["stack_bytes"] < 64 * 1024
    assert full["stack_bytes"] == -1  # only measured with --stack


def test_info_lists_the_memory_configurations():
    info = json.loads(subprocess.run([BENCH, "--info"], check=True, capture_output=True, text=True,
                                     timeout=30).stdout)
    cfgs = {c["name"]: c for c in info["configs"]}
    assert set(cfgs) == {"full", "banded_32k"}
    for c in cfgs.values():
        assert c["buffer_bytes"] == c["color_bytes"] + c["depth_bytes"] + c["bin_arena_bytes"] + c["vertex_cache_bytes"]
        assert c["color_bytes"] == c["color_buffers"] * W * c["band_height"] * 2
    assert cfgs["full"]["band_height"] == H and cfgs["full"]["bin_arena_bytes"] == 0
    assert cfgs["banded_32k"]["ram_budget_bytes"] == 32768 > cfgs["banded_32k"]["buffer_bytes"]


def test_unknown_config_is_refused():
    proc = subprocess.run([BENCH, "--pose", "0", "--config", "huge"], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 2 and "error: --config: expected full|banded_32k, got 'huge'" in proc.stderr


def _bench_report():
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
    import bench_report  # noqa: E402
    return bench_report


def test_banded_32k_stays_within_32k_and_1_15_of_the_full_frame(tmp_path):
    """Issue 8's bounds for the banded configuration on the host, counted as `make bench`
    counts them (callgrind, the 8 poses' mean, the host's band copy left out): RAM with the
    stack high-water mark at most 32 KB, instructions at most 1.15 x the full frame's. The
    margins are small (docs/bench.md): a change that costs bin mode more than the full frame
    fails here before the board figures move."""
    br = _bench_report()
    info = json.loads(subprocess.run([BENCH, "--info"], check=True, capture_output=True, text=True,
                                     timeout=30).stdout)
    cfg = {c["name"]: c for c in info["configs"]}["banded_32k"]
    banded = br.x86_banded(BENCH, "anchor_render_frame", str(tmp_path), info, cfg)
    assert banded["same_frames_as_full"] and banded["frame_status"] == [0] * br.POSES
    assert banded["ram_bytes"] <= 32768, banded["ram"]
    full = [br.callgrind_count(BENCH, k, "anchor_render_frame", str(tmp_path / f"full{k}.out"))
            for k in range(br.POSES)]
    ratio = banded["instructions_per_frame"] / (sum(full) / len(full))
    assert 1.0 < ratio <= 1.15, f"banded_32k costs {ratio:.4f} x the full frame"


def test_raster_span_texture_code_fits_32k_on_the_m0plus():
    """Issue 8's code bound, as `make bench` measures it (scripts/code_size.py): the raster,
    span and texture folders of the Cortex-M0+ -Os core, every switch on, at most 32 KB of
    code and const data. The generic loops are where it grows unseen (a shape that depends
    on the key doubles their pixel code), so it is checked here, not only reported."""
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
    import code_size  # noqa: E402
    lib = os.path.join(BUILD, "m0plus-Os", "libfixel.a")
    subprocess.run(["make", "-s", lib], check=True, capture_output=True, timeout=600)
    sizes = code_size.section_sizes(code_size.ARM_SIZE, lib)
    assert sizes, f"could not measure {lib}"
    folders = code_size.by_folder(sizes)
    assert set(code_size.BUDGET_FOLDERS) <= set(folders), sorted(folders)
    text = sum(folders[f]["text"] for f in code_size.BUDGET_FOLDERS)
    assert 20000 < text <= code_size.BUDGET_BYTES, f"raster + span + texture: {text} B"


def test_gouraud_speed_must_holds_on_x86_64(tmp_path):
    """Issue 8's must where it holds on the host (docs/bench.md): the Gouraud frame, the 8
    poses' mean counted by callgrind as `make bench` counts it, at most 0.8 x the best other
    renderer of shared/BENCH-SCENE.md (tgx). The textured must does not hold there (docs say
    why), so it is not here."""
    br = _bench_report()
    best = br.best_of(br.reference_table(), "gouraud", "x86_64")
    counts = [br.callgrind_count(BENCH, k, "anchor_render_frame", str(tmp_path / f"g{k}.out"))
              for k in range(br.POSES)]
    ratio = sum(counts) / len(counts) / best["x86_64"]
    assert ratio <= 0.8, f"x86-64 Gouraud {ratio:.3f} x {best['renderer']} (must: 0.8 x)"
