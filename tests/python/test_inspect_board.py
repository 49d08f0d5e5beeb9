"""`fixel inspect` and the board's loader agree on every damaged asset (issue 9, item 3).

Real converted assets (models/ and ../shared/models, between them every section type) are
damaged in every way below, and for each damaged file `fixel inspect` must accept exactly
when fx_asset_open does, and refuse with the same reason (fx_asset_status and its text):

- every truncation (every strict prefix);
- every bit of the header, the section table and the record sections, flipped alone, with
  the CRC left as it was and with the CRC fixed up (recomputed over the damaged file);
- 20,000 seeded bits of the blob sections (STRS, VTXD, IMGD, ANMD), the same two ways.

In bulk this runs in-process: inspect.summary_fxa (what `fixel inspect` runs on an .fxa)
against fixel._board.open (fx_asset_open). Then a sample — every distinct verdict of every
asset and some accepted files — is written out and run through the separately built C
tool $B/bin/fixel-asset-check, and a smaller one through a real `fixel inspect` process.
"""

import os
import random
import re
import subprocess
import sys
from pathlib import Path

import pytest

from fixel import _board, convert, fxa, gltf, inspect

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
CHECK = BUILD / "bin" / "fixel-asset-check"
SHARED = ROOT.parent / "shared" / "models"
FIXEL = Path(sys.executable).parent / "fixel"
BLOB_BITS = 20000
SEED = 9

# (model, conversion options): every section type, every primitive mode family, skins,
# morph targets, every interpolation, cameras, texture slots, palettes, colour and blend tables.
MODELS = [
    ("models/character.gltf", {}),
    ("models/floor.gltf", {}),
    ("models/cube.gltf", dict(texture_format="i4", blend_table=True, max_texture=16)),
    ("models/arm.glb", dict(normals="oct")),
    ("khronos/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", {}),
    ("khronos/InterpolationTest/glTF-Binary/InterpolationTest.glb", dict(max_texture=8)),
    ("khronos/RiggedSimple/glTF-Binary/RiggedSimple.glb", {}),
    ("khronos/BoxVertexColors/glTF-Binary/BoxVertexColors.glb", {}),
    # .fxa 1.1: occlusion and metallic-roughness slots, KHR_texture_transform, uv1
    ("khronos/Cube/glTF/Cube.gltf", dict(max_texture=4)),
    ("khronos/TextureTransformTest/glTF/TextureTransformTest.gltf", dict(max_texture=4)),
    ("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", {}),
    ("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", {}),
    ("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", {}),
]


def model_path(name):
    return ROOT / name if name.startswith("models/") else SHARED / name


@pytest.fixture(scope="module")
def assets():
    out = {}
    for name, opts in MODELS:
        path = model_path(name)
        assert path.exists(), f"{path} missing (../shared/models is part of the test set-up)"
        out[name] = convert.bake(gltf.load(str(path)), convert.Options(**opts))
        assert _board.open(out[name]) == 0, name
    kinds = set().union(*(fxa.read_fxa(d).sections for d in out.values()))
    assert kinds == set(fxa.BLOB_TYPES) | set(fxa.RECORDS), "every section type is damaged"
    assert {fxa.read_fxa(d).version for d in out.values()} == {(1, 0), (1, 1)}
    return out


def inspect_verdict(data):
    """What `fixel inspect` says of an .fxa: 0 if it shows the file, else the board status
    it refuses with; a refusal of its own (not the board's) is returned as its message."""
    try:
        inspect.summary_fxa(data)
    except inspect.BoardRefusal as exc:
        assert exc.text == _board.strerror(exc.status)
        return exc.status
    except inspect.InspectError as exc:
        return f"inspect alone: {exc}"
    return 0


def damaged(data, rng, blob_bits):
    """(kind, label, damaged image) for every bit flip of the module docstring, one at a
    time: the yielded bytearray is changed back when the consumer asks for the next."""
    img = bytearray(data)
    f = fxa.read_fxa(data)
    crc_at = fxa.layout.offset_of("HEADER", "crc32")
    crc = bytes(img[crc_at:crc_at + 4])
    structure = list(range(8 * (fxa.HEADER_SIZE + fxa.ENTRY_SIZE * len(f.order))))
    blobs = []
    for t, s in f.sections.items():
        span = range(8 * s.offset, 8 * (s.offset + len(s.data)))
        (blobs if t in fxa.BLOB_TYPES else structure).extend(span)
    for kind, bits in (("structure", structure), ("blob", rng.sample(blobs, blob_bits))):
        for bit in bits:
            img[bit >> 3] ^= 1 << (bit & 7)
            yield kind, f"bit {bit}", img
            img[crc_at:crc_at + 4] = fxa.crc32(img).to_bytes(4, "little")
            yield kind + ", CRC fixed", f"bit {bit}", img
            img[bit >> 3] ^= 1 << (bit & 7)
            img[crc_at:crc_at + 4] = crc


def test_inspect_and_the_board_agree_on_every_damage(assets, tmp_path):
    rng = random.Random(SEED)
    # The 20,000 blob bits shared out by blob size.
    blob_bytes = {n: sum(len(s.data) for t, s in fxa.read_fxa(d).sections.items()
                         if t in fxa.BLOB_TYPES) for n, d in assets.items()}
    share = {n: BLOB_BITS * b // sum(blob_bytes.values()) for n, b in blob_bytes.items()}
    share[max(share, key=share.get)] += BLOB_BITS - sum(share.values())

    # sample: the first damaged file of each (asset, kind of damage, verdict), and a few
    # more accepted ones, for the round trips through real processes below.
    mismatches, sample, flips = [], {}, 0
    for name, data in assets.items():
        mv = memoryview(data)
        for n in range(len(data)):
            want, got = _board.open(data, n), inspect_verdict(mv[:n])
            if want != got:
                mismatches.append((name, f"truncated to {n}", want, got))
            if (name, "truncated", got) not in sample:
                sample[(name, "truncated", got)] = data[:n]
        for kind, label, img in damaged(data, rng, share[name]):
            want, got = _board.open(img), inspect_verdict(img)
            flips += 1
            if want != got:
                mismatches.append((name, f"{kind}: {label}", want, got))
            key = (name, kind, got)
            if key in sample and got == 0 and rng.random() < 0.002:
                key += (label,)
            if key not in sample:
                sample[key] = bytes(img)
    assert not mismatches, f"{len(mismatches)} disagreements, e.g. {mismatches[:8]}"
    assert flips >= 2 * BLOB_BITS
    verdicts = {k[2] for k in sample}
    # The damage reaches far into the loader: most of its refusals are seen.
    assert len(verdicts) >= 15, sorted(verdicts, key=str)

    # The sample through the C tool (fx_asset_open of build/host/libfixel.a).
    if not CHECK.exists():
        pytest.fail(f"{CHECK} missing: build it with `make {CHECK.relative_to(ROOT)}`")
    files = []
    for i, (key, image) in enumerate(sorted(sample.items(), key=lambda kv: str(kv[0]))):
        path = tmp_path / f"d{i}.fxa"
        path.write_bytes(image)
        files.append((key, path))
    for key, path in files:
        proc = subprocess.run([str(CHECK), str(path)], capture_output=True, text=True,
                              errors="replace", timeout=60)  # names are bytes
        status_line = proc.stdout.splitlines()[0]
        code = int(status_line.split()[1])
        assert code == key[2], (key, status_line)
        assert proc.returncode == (0 if code == 0 else 1), (key, proc.stdout)
        if code:
            assert status_line == f"status {code} {_board.strerror(code)}", key

    # A real `fixel inspect` per verdict: one `error:` line with the board's reason, exit 1.
    seen = set()
    for key, path in files:
        if key[2] in seen:
            continue
        seen.add(key[2])
        proc = subprocess.run([str(FIXEL), "inspect", str(path)], capture_output=True,
                              text=True, errors="replace", timeout=60)
        if key[2] == 0:
            assert proc.returncode == 0 and proc.stderr == "", (key, proc.stderr)
            continue
        lines = proc.stderr.splitlines()
        assert proc.returncode == 1 and len(lines) == 1 and proc.stdout == "", (key, proc.stderr)
        name = fxa.STATUS_NAMES[key[2]]
        assert lines[0] == (f"error: {path}: refused by the board's loader (fx_asset_open): "
                            f"{name} ({key[2]}): {_board.strerror(key[2])}"), key


def test_the_docs_example_refusal_is_what_inspect_prints():
    text = (ROOT / "docs" / "fixel-cli.md").read_text()
    m = re.search(r"^error: \S+\.fxa: refused by the board's loader \(fx_asset_open\): "
                  r"(FX_ASSET_\w+) \((-\d+)\): (.+)$", text, re.M)
    assert m, "docs/fixel-cli.md shows inspect's refusal line"
    code = int(m.group(2))
    assert fxa.STATUS_NAMES[code] == m.group(1) and _board.strerror(code) == m.group(3)
