"""Background inpainting: exemplar-based (Criminisi et al. 2004) beside OpenCV's Telea and FSR."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.render import exemplar_offsets, inpaint


def _stripes(shape=(120, 120), period=12):
    """Diagonal two-colour stripes (an edge every half period, at 45 degrees)."""
    rr, cc = np.mgrid[: shape[0], : shape[1]]
    g = (((rr + cc) // (period // 2)) % 2).astype(np.float32)[..., None]
    return (g * np.array([0.8, 0.3, 0.2]) + (1 - g) * np.array([0.1, 0.5, 0.7])).astype(np.float32)


def _blob_hole(shape, seed=0, count=3, radius=9):
    rng = np.random.default_rng(seed)
    hole = np.zeros(shape, np.uint8)
    for _ in range(count):
        x, y = rng.uniform(radius, shape[1] - radius), rng.uniform(radius, shape[0] - radius)
        cv2.circle(hole, (int(x), int(y)), radius, 1, -1)
    return hole.astype(bool)


@pytest.mark.parametrize("method", ["exemplar", "telea", "fsr"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_pixels_outside_the_hole_are_untouched(method, dtype):
    rng = np.random.default_rng(1)
    rgb = rng.random((70, 90, 3)).astype(dtype)
    hole = _blob_hole(rgb.shape[:2])
    given = rgb.copy()
    given[hole] = np.nan  # what lies in the hole is never read
    out = inpaint(given, hole, method=method)
    assert out.dtype == dtype and out.shape == rgb.shape
    np.testing.assert_array_equal(out[~hole], rgb[~hole])
    assert np.isfinite(out).all()
    assert np.isnan(given[hole]).all()  # the input is not modified


def test_every_filled_pixel_copies_a_known_input_pixel():
    rng = np.random.default_rng(2)
    rgb = rng.random((80, 100, 3)).astype(np.float64)
    hole = _blob_hole(rgb.shape[:2], seed=3, radius=12)
    d_row, d_col = exemplar_offsets(rgb, hole, patch=7)
    rr, cc = np.nonzero(hole)
    sr, sc = rr + d_row[rr, cc], cc + d_col[rr, cc]
    assert (sr >= 0).all() and (sr < 80).all() and (sc >= 0).all() and (sc < 100).all()
    assert not hole[sr, sc].any()
    out = inpaint(rgb, hole, patch=7)
    np.testing.assert_array_equal(out[rr, cc], rgb[sr, sc])  # exact copies, float64 kept


def test_stripes_continue_through_the_hole_better_than_telea():
    """Criminisi's signature: straight edges (here 45-degree stripe edges) go on through the
    hole. Ground truth is the unbroken pattern: at most 2% of the hole's pixels may differ by
    more than 0.1, against a mean error of 0.1 or more for Telea, which smears the colours."""
    truth = _stripes()
    hole = np.zeros(truth.shape[:2], bool)
    hole[40:85, 30:90] = True
    ours = inpaint(truth, hole)
    telea = inpaint(truth, hole, method="telea")
    err_ours = np.abs(ours - truth).max(2)[hole]
    err_telea = np.abs(telea - truth).max(2)[hole]
    assert (err_ours > 0.1).mean() <= 0.02
    assert err_telea.mean() >= 0.1
    assert err_ours.mean() <= err_telea.mean() / 5


def test_checkerboard_through_the_pyramid():
    """A picture large enough for two pyramid levels: the coarse level's global search and
    the fine level's guided search together still rebuild a checkerboard of 16 px squares
    under three holes (at most 3% of hole pixels off by more than 0.1)."""
    rr, cc = np.mgrid[:300, :400]
    g = ((rr // 16 + cc // 16) % 2).astype(np.float32)[..., None]
    truth = (g * np.array([0.9, 0.85, 0.6]) + (1 - g) * np.array([0.2, 0.25, 0.3])).astype(np.float32)
    hole = _blob_hole(truth.shape[:2], seed=4, count=3, radius=30)
    out = inpaint(truth, hole, coarse_pixels=40_000)
    err = np.abs(out - truth).max(2)[hole]
    assert (err > 0.1).mean() <= 0.03


def test_a_real_photo_hole_is_filled_with_background(data_dir):
    """DAVIS ``bear`` frame 0 without the bear (its ground-truth mask dilated by 7 px): no
    ground truth behind the bear, so the fill must look like the surroundings: its mean
    colour within 0.06 of the 20 px ring around the hole, its spread (std) within a factor
    1.6 of the ring's, no dark blotches the picture does not have (darkest 1% at least
    the ring's darkest 1% less 0.05)."""
    from zoopraxis.io import read_mask, read_picture

    seq = data_dir / "davis" / "bear"
    rgb = read_picture(seq / "frames" / "00000.jpg").rgb
    bear = read_mask(seq / "masks" / "00000.png")
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (15, 15))
    hole = cv2.dilate(bear.astype(np.uint8), disc).astype(bool)
    ring = cv2.dilate(hole.astype(np.uint8), cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (41, 41))).astype(bool)
    ring &= ~hole
    out = inpaint(rgb, hole)
    assert np.isfinite(out).all()
    np.testing.assert_array_equal(out[~hole], rgb[~hole])
    filled, around = out[hole], rgb[ring]
    assert np.abs(filled.mean(0) - around.mean(0)).max() <= 0.06
    ratio = filled.std(0) / around.std(0)
    assert (ratio > 1 / 1.6).all() and (ratio < 1.6).all()
    luma = np.array([0.299, 0.587, 0.114])
    assert np.quantile(filled @ luma, 0.01) >= np.quantile(around @ luma, 0.01) - 0.05


def test_source_keeps_the_animals_left_standing_out_of_the_fill():
    """A red 'animal' that stays in the picture touches the hole: with ``source`` leaving it
    out, no filled pixel copies it (every source pixel lies in ``source``)."""
    rng = np.random.default_rng(6)
    rgb = (0.4 + 0.1 * rng.random((90, 120, 3))).astype(np.float32)
    animal = np.zeros((90, 120), bool)
    animal[30:60, 20:50] = True
    rgb[animal] = (0.9, 0.1, 0.1)
    hole = np.zeros((90, 120), bool)
    hole[25:65, 48:80] = True
    hole &= ~animal
    source = ~animal
    d_row, d_col = exemplar_offsets(rgb, hole, source=source)
    rr, cc = np.nonzero(hole)
    assert source[rr + d_row[rr, cc], cc + d_col[rr, cc]].all()
    out = inpaint(rgb, hole, source=source)
    assert out[hole][:, 0].max() < 0.6  # no red copied in
    with pytest.raises(MaskError, match="source"):
        inpaint(rgb, hole, source=source[:, :-1])


def test_an_empty_hole_gives_an_unchanged_copy():
    rgb = np.random.default_rng(5).random((20, 30, 3)).astype(np.float32)
    out = inpaint(rgb, np.zeros((20, 30), bool))
    assert out is not rgb
    np.testing.assert_array_equal(out, rgb)


@pytest.mark.parametrize(("hole", "message"), [
    (np.zeros((20, 31), bool), "shape"),
    (np.zeros((20, 30), np.uint8), "bool"),
    (np.ones((20, 30), bool), "whole picture"),
])
def test_bad_holes_are_refused(hole, message):
    rgb = np.zeros((20, 30, 3), np.float32)
    with pytest.raises(MaskError, match=message):
        inpaint(rgb, hole)


def test_a_hole_leaving_no_whole_patch_is_refused():
    rgb = np.zeros((20, 30, 3), np.float32)
    hole = np.ones((20, 30), bool)
    hole[:, :5] = False  # known strip 5 px wide: no 9x9 square of known pixels
    with pytest.raises(MaskError, match="9x9"):
        inpaint(rgb, hole)
    assert np.isfinite(inpaint(rgb, hole, method="telea")).all()  # the fallback still works


@pytest.mark.parametrize(("rgb", "options", "message"), [
    (np.zeros((20, 30, 3), np.uint8), {}, "float32 or float64"),
    (np.zeros((20, 30), np.float32), {}, r"\(H, W, 3\)"),
    (np.full((20, 30, 3), np.nan, np.float32), {}, "NaN"),
    (np.zeros((20, 30, 3), np.float32), {"method": "navier"}, "method"),
    (np.zeros((20, 30, 3), np.float32), {"patch": 8}, "odd"),
    (np.zeros((20, 30, 3), np.float32), {"search": -1}, "search"),
])
def test_bad_settings_are_refused(rgb, options, message):
    hole = np.zeros((20, 30), bool)
    hole[5:10, 5:10] = True
    with pytest.raises(ConfigError, match=message):
        inpaint(rgb, hole, **options)
