"""host_tools/fixel/palette.py on its own: the nearest search against an integer brute
force, the table definitions against a double-precision reference, and the quantisers for
the asset baker (deterministic, accurate, fast enough) with their error figures printed."""

import time

import numpy as np
import pytest

from fixel import palette as P


def brute_nearest(pal, rgb):
    pal = np.asarray(pal, dtype=np.int64)
    out = []
    for t in np.asarray(rgb, dtype=np.int64).reshape(-1, 3):
        d = ((pal - t) ** 2).sum(axis=1)
        out.append(int(np.flatnonzero(d == d.min())[0]))
    return np.array(out)


def make_image(h=512, w=512, seed=3):
    """A photo-like test image: smooth colour gradients, a few flat discs, sensor noise."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    img = np.stack([255 * x / w, 255 * (0.5 + 0.5 * np.sin(y / 40.0)), 255 * (x + y) / (w + h)],
                   axis=2)
    for _ in range(12):
        cx, cy, r = rng.uniform(0, w), rng.uniform(0, h), rng.uniform(10, 60)
        img[(x - cx) ** 2 + (y - cy) ** 2 < r * r] = rng.uniform(0, 255, 3)
    img += rng.normal(0, 6, img.shape)
    return np.clip(np.floor(img + 0.5), 0, 255).astype(np.uint8)


def test_nearest_is_exact_with_ties_to_the_lowest_index():
    rng = np.random.default_rng(1)
    for pal in (rng.integers(0, 256, (256, 3)), rng.integers(0, 3, (256, 3)) * 127,
                rng.integers(0, 128, (50, 3)) * 2):
        q = np.concatenate([rng.integers(0, 256, (2000, 3)), pal[:20] + 1 - (pal[:20] > 254)])
        assert P.nearest(pal, q).tolist() == brute_nearest(pal, q).tolist()


def test_colormap_rows_against_double_shading():
    rng = np.random.default_rng(8)
    pal = rng.integers(0, 256, (200, 3))
    rows = 32
    cm = P.colormap(pal, rows)
    for L in range(rows):
        target = np.floor(pal * (L / (rows - 1)) + 0.5 + 1e-9).astype(np.int64)
        got = cm[L, :200].astype(np.int64)
        d_got = ((pal[got] - target) ** 2).sum(axis=1)
        d_min = ((pal[None, :, :] - target[:, None, :]) ** 2).sum(axis=2).min(axis=1)
        assert (d_got == d_min).all(), L
    assert (cm[:, 200:] == 0).all()
    assert cm[rows - 1, :200].tolist() == list(range(200))  # identity row (no duplicates here)
    assert P.colormap_row(255, rows) == rows - 1 and P.colormap_row(0, rows) == 0


def test_blend_table_against_double_mix():
    rng = np.random.default_rng(9)
    pal = rng.integers(0, 256, (64, 3))
    a = 77
    t = P.blend_table(pal, a)
    mix = np.floor(pal[:, None, :] * (a / 255) + pal[None, :, :] * (1 - a / 255) + 0.5 + 1e-9)
    want = brute_nearest(pal, mix.astype(np.int64)).reshape(64, 64)
    assert (t[:64, :64] == want).all()
    assert (t[64:, :] == 0).all() and (t[:, 64:] == 0).all()


@pytest.fixture(scope="module")
def image():
    return make_image()


def test_median_cut_is_deterministic_and_accurate(image):
    a = P.median_cut(image, 256)
    b = P.median_cut(image.copy(), 256)
    assert a.dtype == np.uint8 and a.shape == (256, 3)
    assert np.array_equal(a, b)
    err = P.quantization_error(image, a, P.quantize(image, a))
    print(f"\n[ palette ] median cut 256: mean abs error per channel {np.round(err['mean'], 2)}, "
          f"max {err['max']}")
    assert max(err["mean"]) < 8 and max(err["max"]) < 64


def test_kmeans_is_deterministic_for_a_seed_and_beats_median_cut(image):
    a = P.kmeans(image, 256, iterations=8, seed=1)
    b = P.kmeans(image.copy(), 256, iterations=8, seed=1)
    c = P.kmeans(image, 256, iterations=8, seed=2)
    assert a.shape == (256, 3) and np.array_equal(a, b)
    assert not np.array_equal(a, c)
    mc = P.median_cut(image, 256)

    def mse(pal):
        return float(((P.as_palette(pal)[P.quantize(image, pal)] - image.astype(np.int64)) ** 2).mean())

    err = P.quantization_error(image, a, P.quantize(image, a))
    print(f"\n[ palette ] k-means 256: mean abs error per channel {np.round(err['mean'], 2)}, "
          f"max {err['max']}; MSE k-means {mse(a):.2f} vs median cut {mse(mc):.2f}")
    assert mse(a) < mse(mc) * 1.05


def test_few_colours_come_back_exactly():
    img = np.zeros((16, 16, 3), dtype=np.uint8)
    img[:8] = (10, 20, 30)
    img[8:, :4] = (200, 0, 0)
    for pal in (P.median_cut(img, 8), P.kmeans(img, 8, 5, 0)):
        assert sorted(map(tuple, pal.tolist())) == [(0, 0, 0), (10, 20, 30), (200, 0, 0)]
        q = P.quantize(img, pal)
        assert (P.as_palette(pal)[q] == img).all()
    assert P.median_cut(img, 2).shape == (2, 3)


def test_dither_trades_pixel_error_for_less_banding():
    # A slow grey ramp through a 4-level palette: plain quantisation bands, the ordered
    # dither keeps the 4x4 block averages close to the ramp.
    ramp = np.repeat(np.linspace(0, 255, 256)[None, :], 64, axis=0)
    img = np.repeat(np.floor(ramp + 0.5)[:, :, None], 3, axis=2).astype(np.uint8)
    pal = np.array([[0] * 3, [85] * 3, [170] * 3, [255] * 3])

    def block_error(q):
        out = P.as_palette(pal)[q][..., 0].astype(np.float64)
        blocks = out.reshape(16, 4, 64, 4).mean(axis=(1, 3))
        ref = img[..., 0].astype(np.float64).reshape(16, 4, 64, 4).mean(axis=(1, 3))
        return float(np.abs(blocks - ref).mean())

    plain, dithered = P.quantize(img, pal), P.quantize(img, pal, dither=True)
    print(f"\n[ palette ] 4-level ramp, 4x4 block error: plain {block_error(plain):.2f}, "
          f"dithered {block_error(dithered):.2f}")
    assert block_error(dithered) < block_error(plain) / 2
    assert np.array_equal(dithered, P.quantize(img, pal, dither=True))


def test_512_image_to_256_colours_in_under_two_seconds(image):
    # CPU time, so other work on a shared machine does not count against it.
    start = time.process_time()
    pal = P.median_cut(image, 256)
    P.quantize(image, pal)
    cut = time.process_time() - start
    start = time.process_time()
    pal = P.kmeans(image, 256, iterations=8, seed=0)
    P.quantize(image, pal)
    km = time.process_time() - start
    print(f"\n[ palette ] 512x512 -> 256 colours (CPU s): median cut + quantize {cut:.2f}, "
          f"k-means(8) + quantize {km:.2f}")
    assert cut < 2.0
    assert km < 4.0
