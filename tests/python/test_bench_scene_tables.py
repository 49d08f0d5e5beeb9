"""firmware/apps/scenes/anchor_mesh.c is generated: it must be what gen_anchor_mesh.py
writes today, so the page's scene and the committed tables cannot drift apart."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "..", "firmware", "apps", "scenes")


def test_committed_tables_match_the_generator(tmp_path):
    out = tmp_path / "anchor_mesh.c"
    subprocess.run([sys.executable, os.path.join(SCENES, "gen_anchor_mesh.py"), str(out)],
                   check=True, timeout=60)
    with open(os.path.join(SCENES, "anchor_mesh.c")) as fh:
        committed = fh.read()
    assert out.read_text() == committed, "re-run firmware/apps/scenes/gen_anchor_mesh.py"


def test_generator_follows_the_page():
    sys.path.insert(0, SCENES)
    try:
        import gen_anchor_mesh as g
    finally:
        sys.path.pop(0)
    sv, st = g.sphere()
    cv, ct = g.cube()
    assert (len(sv), len(st), len(cv), len(ct)) == (825, 1472, 24, 12)
    # The north pole: d = 0.2 + 0.8 * 0.7 = 0.76 -> (0.76 * 255 * 0.6, * 0.8, * 1.0).
    assert sv[0][1] == (116, 155, 194, 255)
    # Cube +X face, corner 0 (even): 0.75 * (230, 60, 60) rounded half up.
    assert cv[0][1] == (173, 45, 45, 255) and cv[1][1] == (230, 60, 60, 255)
