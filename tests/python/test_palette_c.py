"""The core's palette tables (firmware/core/src/palette/fx_palette.c, compiled here into a shared
library and called through ctypes) and host_tools/fixel/palette.py give the same bytes for
the same palette: colour maps, fog maps, blend tables, the RGB444 LUT, single searches."""

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fixel import palette as P

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "firmware" / "core" / "src" / "palette" / "fx_palette.c"


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    lib = tmp_path_factory.mktemp("palette") / "libfxpalette.so"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O2",
                    "-shared", "-fPIC", "-I", str(ROOT / "firmware" / "core" / "include"),
                    str(SRC), "-o", str(lib)], check=True)
    so = ctypes.CDLL(str(lib))
    u8p = ctypes.POINTER(ctypes.c_uint8)
    so.fx_colormap_build.argtypes = [u8p, ctypes.c_int, ctypes.c_int, u8p]
    so.fx_fogmap_build.argtypes = [u8p, ctypes.c_int, ctypes.c_int, u8p, u8p]
    so.fx_blendtable_build.argtypes = [u8p, ctypes.c_int, ctypes.c_int, u8p]
    so.fx_blendtable_build_additive.argtypes = [u8p, ctypes.c_int, u8p]
    so.fx_palette_build_lut.argtypes = [u8p, u8p]
    so.fx_palette_build_lut.restype = None
    so.fx_palette_search_init.argtypes = [ctypes.c_void_p, u8p, ctypes.c_int]
    so.fx_palette_search_init.restype = None
    so.fx_palette_nearest.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    return so


def buf(data):
    a = np.ascontiguousarray(data, dtype=np.uint8)
    return a, a.ctypes.data_as(ctypes.POINTER(ctypes.c_uint8))


def palette_bytes(pal):
    """768 bytes: the palette, then junk the core must not read as colours."""
    out = np.random.default_rng(99).integers(0, 256, 768).astype(np.uint8)
    out[:3 * len(pal)] = np.asarray(pal, dtype=np.uint8).ravel()
    return buf(out)


def random_palettes():
    rng = np.random.default_rng(2024)
    yield "uniform256", rng.integers(0, 256, (256, 3))
    yield "coarse256", rng.integers(0, 4, (256, 3)) * 85          # many duplicates and ties
    yield "even256", rng.integers(0, 128, (256, 3)) * 2           # odd targets tie
    yield "grey", np.repeat(np.arange(256)[:, None], 3, axis=1)
    for n in (1, 2, 17, 100, 255):
        yield f"uniform{n}", rng.integers(0, 256, (n, 3))
    yield "dark40", rng.integers(0, 60, (40, 3))


PALETTES = list(random_palettes())
IDS = [name for name, _ in PALETTES]


@pytest.mark.parametrize("name,pal", PALETTES, ids=IDS)
def test_colormaps_and_fogmaps_are_byte_identical(core, name, pal):
    _, pp = palette_bytes(pal)
    for rows in (2, 17, 32, 256):
        out, op = buf(np.full(rows * 256, 0xA5))
        assert core.fx_colormap_build(pp, len(pal), rows, op) == 0
        want = P.colormap(pal, rows)
        assert want.shape == (rows, 256)
        assert out.tobytes() == want.tobytes(), (name, rows)
    for fog in ((128, 128, 140), (255, 255, 255), (3, 250, 7)):
        _, fp = buf(fog)
        out, op = buf(np.full(32 * 256, 0xA5))
        assert core.fx_fogmap_build(pp, len(pal), 32, fp, op) == 0
        assert out.tobytes() == P.fogmap(pal, 32, fog).tobytes(), (name, fog)


@pytest.mark.parametrize("name,pal", PALETTES, ids=IDS)
def test_blend_tables_are_byte_identical(core, name, pal):
    _, pp = palette_bytes(pal)
    for alpha in (0, 77, P.BLEND_HALF, 255):
        out, op = buf(np.full(65536, 0xA5))
        assert core.fx_blendtable_build(pp, len(pal), alpha, op) == 0
        assert out.tobytes() == P.blend_table(pal, alpha).tobytes(), (name, alpha)
    out, op = buf(np.full(65536, 0xA5))
    assert core.fx_blendtable_build_additive(pp, len(pal), op) == 0
    assert out.tobytes() == P.blend_table_additive(pal).tobytes(), name


FULL = [(n, p) for n, p in PALETTES if len(p) == 256]


@pytest.mark.parametrize("name,pal", FULL, ids=[n for n, _ in FULL])
def test_rgb444_lut_is_byte_identical(core, name, pal):
    _, pp = palette_bytes(pal)
    out, op = buf(np.zeros(4096))
    core.fx_palette_build_lut(pp, op)
    assert out.tobytes() == P.build_lut(pal).tobytes(), name


@pytest.mark.parametrize("name,pal", PALETTES, ids=IDS)
def test_single_searches_agree(core, name, pal):
    _, pp = palette_bytes(pal)
    search = ctypes.create_string_buffer(2048)  # >= sizeof(fx_palette_search) (about 1 KB)
    core.fx_palette_search_init(search, pp, len(pal))
    rng = np.random.default_rng(5)
    queries = rng.integers(0, 256, (3000, 3))
    want = P.nearest(pal, queries)
    got = [core.fx_palette_nearest(search, int(r), int(g), int(b)) for r, g, b in queries]
    assert got == want.tolist(), name


def test_bad_arguments_are_refused_on_both_sides(core):
    pal = np.zeros((4, 3))
    _, pp = palette_bytes(pal)
    out, op = buf(np.zeros(65536))
    assert core.fx_colormap_build(pp, 4, 1, op) != 0
    assert core.fx_blendtable_build(pp, 4, 256, op) != 0
    with pytest.raises(ValueError):
        P.colormap(pal, 1)
    with pytest.raises(ValueError):
        P.blend_table(pal, 256)
    with pytest.raises(ValueError):
        P.as_palette(np.zeros((257, 3)))
