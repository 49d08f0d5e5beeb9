"""scripts/mutants.py (`make mutants`, outside `make test`): its planted bugs must still land
in the code they are meant to break. `--check` (no build, about a second) finds every anchor
in the tree; an anchor that no longer matches (the code moved or changed) would make
`make mutants` fail, so it fails here first, where it is cheap. Whether each mutant is then
killed is `make mutants`' own run (every mutant built and tested, about a minute and a half).
"""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "mutants.py"


def test_every_mutant_anchor_matches_the_tree():
    r = subprocess.run([sys.executable, str(SCRIPT), "--check"], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    last = r.stdout.strip().splitlines()[-1]
    assert last.endswith(", 0 anchor(s) missing") and int(last.split()[0]) >= 19, r.stdout
