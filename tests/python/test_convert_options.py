"""`fixel convert` options on every model, checked by the board's loader, and the stored
animation, node and skin data against the importer's float data."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fixel import bake_animation as banim
from fixel import convert, fxa, gltf

from test_convert import CHECK, MODELS, ROOT, _decoded_prims, loader_verdict  # noqa: F401

OPTION_SETS = {
    "oct-i4-resample-blend": convert.Options(normals="oct", texture_format="i4", resample=24,
                                             blend_table=True, mips=False, max_texture=32),
    "i8-kmeans-l8ish": convert.Options(texture_format="i8", palette="kmeans", palette_given=True,
                                       max_texture=16, colormap_rows=16),
}


@pytest.mark.parametrize("opts", list(OPTION_SETS))
@pytest.mark.parametrize("model", MODELS)
def test_every_model_with_options_passes_the_loader(model, opts, tmp_path):
    data = convert.bake(gltf.load(ROOT / model), OPTION_SETS[opts])
    out = tmp_path / "m.fxa"
    out.write_bytes(data)
    ok, verdict = loader_verdict(out)
    assert ok, verdict


def _fx(v):
    return np.rint(np.asarray(v, dtype=np.float64) * 65536).astype(np.int64)


ANIMATED = [m for m in MODELS if gltf.load(ROOT / m).animations]


@pytest.mark.parametrize("model", ANIMATED)
def test_animation_keys_are_stored_exactly(model):
    m = gltf.load(ROOT / model)
    f = fxa.read_fxa(convert.bake(m, convert.Options()))
    anmd = f.blob("ANMD")
    samp = f.records("SAMP")
    flat = [s for a in m.animations for s in a.samplers]
    assert len(samp) == len(flat)
    for rec, s in zip(samp, flat):
        assert rec["interpolation"] == banim.INTERP[s.interpolation]
        times = np.frombuffer(anmd, "<i4", rec["key_count"], rec["times"])
        assert np.array_equal(times, _fx(s.times))
        n = len(s.output)
        vals = np.frombuffer(anmd, "<i4", n, rec["values"])
        assert np.array_equal(vals, _fx(s.output))
    chans = f.records("CHAN")
    assert len(chans) == sum(len(a.channels) for a in m.animations)
    paths = [banim.PATHS[c.path] for a in m.animations for c in a.channels]
    assert [c["path"] for c in chans] == paths


def test_resampled_linear_keys_match_the_curve_at_the_original_keys():
    model = "models/arm.glb"
    m = gltf.load(ROOT / model)
    for a in m.animations:
        rot = {c.sampler for c in a.channels if c.path == "rotation"}
        for si, s in enumerate(a.samplers):
            hz = 1000.0
            times, values = banim.resample(s, hz, si in rot)
            assert times[0] == s.times[0] and abs(times[-1] - s.times[-1]) < 1e-9
            assert np.all(np.diff(times) > 0)
            # At the original key times (reached within 1 ms) the values agree.
            for t, v in zip(s.times, s.values):
                k = int(np.argmin(np.abs(times - t)))
                if abs(times[k] - t) < 1e-9:
                    assert np.allclose(values[k], v, atol=1e-6)


def test_nodes_skins_and_cameras_against_the_importer():
    for model in MODELS:
        m = gltf.load(ROOT / model)
        f = fxa.read_fxa(convert.bake(m, convert.Options()))
        nodes = f.records("NODE")
        order = [i for i in m.scene_nodes()]
        assert len(nodes) >= len(order)
        for k, rec in enumerate(nodes[:len(order)]):
            n = m.nodes[order[k]]
            # Parents first and the same parent.
            assert rec["parent"] == (fxa.NONE16 if n.parent < 0 else order.index(n.parent))
            if rec["parent"] != fxa.NONE16:
                assert rec["parent"] < k
            t = np.asarray(rec["translation"]) / 65536
            q = np.asarray(rec["rotation"]) / 65536
            s = np.asarray(rec["scale"]) / 65536
            x, y, z, w = q
            r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
            local = np.eye(4)
            local[:3, :3] = r * s
            local[:3, 3] = t
            tol = 1e-4 * max(1.0, float(np.abs(n.local_matrix).max()))
            assert np.allclose(local, n.local_matrix, atol=tol), (model, order[k])
        anmd = f.blob("ANMD")
        for rec, sk in zip(f.records("SKIN"), m.skins):
            joints = np.frombuffer(anmd, "<u2", rec["joint_count"], rec["joints"])
            stored = [order[j] if j < len(order) else None for j in joints]
            assert [j for j in stored if j is not None] == [j for j in sk.joints if j in order]
        assert f.count("CAMR") == len(m.cameras)
