"""spline_maps and warp_picture: the one point-pair warp of morphs, poses and region transfer."""

import numpy as np
import pytest
from scipy.interpolate import RBFInterpolator
from scipy.ndimage import map_coordinates

from zoopraxis.errors import ConfigError
from zoopraxis.warp import (ThinPlateSpline, dense_map, frame_anchors, premultiply, remap, spline_maps,
                            unpremultiply, warp_picture)

SHAPE = (37, 53)  # (rows, cols)


def _pairs(n=12, seed=0, bend=3.0):
    """Points inside a SHAPE picture and where they come from, ``(x, y)``."""
    rng = np.random.default_rng(seed)
    to_xy = rng.uniform([5, 5], [SHAPE[1] - 5, SHAPE[0] - 5], (n, 2))
    return to_xy, to_xy + rng.normal(0, bend, (n, 2)) + [1.5, -0.75]


def _rgba(seed=0):
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (*SHAPE, 4)).astype(np.uint8)
    img[..., 3][rng.random(SHAPE) < 0.3] = 0  # transparent pixels with colour behind them
    return img


@pytest.mark.parametrize("smoothing", [0.0, 5.0])
def test_spline_maps_match_scipy_thin_plate_with_the_frame_held(smoothing):
    to_xy, from_xy = _pairs()
    (xy,) = spline_maps(to_xy, [from_xy], SHAPE, smoothing=smoothing, step=1)
    anchors = frame_anchors(SHAPE)
    ref = RBFInterpolator(np.vstack([to_xy, anchors]), np.vstack([from_xy, anchors]),
                          kernel="thin_plate_spline", smoothing=smoothing, degree=1)
    gx, gy = np.meshgrid(np.arange(SHAPE[1], dtype=float), np.arange(SHAPE[0], dtype=float))
    expected = ref(np.c_[gx.ravel(), gy.ravel()]).reshape(*SHAPE, 2)
    assert xy.shape == (*SHAPE, 2) and xy.dtype == np.float32
    assert np.abs(xy - expected).max() < 1e-4  # float32 maps
    if smoothing == 0:
        corners = xy[[0, 0, -1, -1], [0, -1, 0, -1]]
        assert np.abs(corners - anchors[[0, 2, 5, 7]]).max() < 1e-4  # the frame stays put


def test_spline_maps_side_by_side_equal_one_at_a_time():
    to_xy, a = _pairs(seed=1)
    b = _pairs(seed=2)[1]
    both = spline_maps(to_xy, [a, b], SHAPE, smoothing=2.0, step=4)
    one = [spline_maps(to_xy, [f], SHAPE, smoothing=2.0, step=4)[0] for f in (a, b)]
    assert len(both) == 2
    assert max(np.abs(x - y).max() for x, y in zip(both, one)) < 1e-4


def test_spline_maps_refuse_mismatched_points():
    to_xy, from_xy = _pairs()
    with pytest.raises(ConfigError, match="spline maps"):
        spline_maps(to_xy, [from_xy[:-1]], SHAPE)
    with pytest.raises(ConfigError, match="spline maps"):
        spline_maps(to_xy, [], SHAPE)


def test_warp_picture_is_the_old_fit_grid_remap_path():
    """What Morph.at, PoseLibrary.shaped and transfer each wrote out before."""
    to_xy, from_xy = _pairs(seed=3)
    img = _rgba(seed=3)
    anchors = frame_anchors(SHAPE)
    old_tps = ThinPlateSpline.fit(np.vstack([to_xy, anchors]), np.vstack([from_xy, anchors]), smoothing=10.0)
    old_xy = dense_map(old_tps, SHAPE, step=8, check=False).xy
    (xy,) = spline_maps(to_xy, [from_xy], SHAPE, smoothing=10.0, step=8)
    assert np.array_equal(xy, old_xy)
    assert np.array_equal(warp_picture(img, xy), unpremultiply(remap(premultiply(img), old_xy)))
    pre = premultiply(img)
    assert np.array_equal(warp_picture(pre, xy, premultiplied=True), remap(pre, old_xy))


def _map_on_32nds(seed=0):
    """A backward map whose coordinates are whole 32nds of a pixel (``cv2.remap``'s bilinear
    weights are exact there), some of it outside the picture."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid(np.arange(SHAPE[1], dtype=float), np.arange(SHAPE[0], dtype=float))
    shift = rng.integers(-96, 97, (*SHAPE, 2)) / 32.0
    return np.dstack([gx, gy]) + shift


def _bilinear(channel, xy):
    """Exact bilinear sampling at ``(x, y)``, zero outside (scipy, rows first)."""
    return map_coordinates(channel, [xy[..., 1], xy[..., 0]], order=1, mode="grid-constant", cval=0.0)


def test_warp_picture_matches_exact_bilinear_in_premultiplied_colour():
    img = _rgba(seed=4)
    xy = _map_on_32nds(seed=4)
    a = img[..., 3].astype(np.float64)
    pre = [_bilinear(img[..., c] * a / 255.0, xy) for c in range(3)] + [_bilinear(a, xy)]
    alpha = pre[3]
    with np.errstate(divide="ignore", invalid="ignore"):
        colour = np.where(alpha[..., None] > 255e-6, np.dstack(pre[:3]) * 255.0 / alpha[..., None], 0.0)
    expected = np.dstack([colour, alpha])
    out = warp_picture(img, xy)
    assert out.dtype == np.uint8 and out.shape == img.shape
    # rounding of the 8-bit result, plus float32 round-off where the weights sum to .5
    assert np.abs(out - expected).max() <= 0.5 + 1e-3
    float_out = warp_picture(img.astype(np.float32) / 255, xy)
    assert float_out.dtype == np.float32
    covered = expected[..., 3] > 1.0  # colour divided by a tiny alpha is noise-sized anywhere
    assert np.abs(float_out * 255 - expected)[covered].max() < 1e-2
    pre_out = warp_picture(premultiply(img), xy, premultiplied=True)
    assert np.abs(pre_out - np.dstack(pre)).max() < 1e-3


def test_warp_picture_leaves_other_pictures_as_they_are():
    xy = _map_on_32nds(seed=5)
    grey = np.random.default_rng(5).random(SHAPE).astype(np.float32)
    out = warp_picture(grey, xy)
    assert out.dtype == np.float32 and out.shape == SHAPE
    assert np.abs(out - _bilinear(grey.astype(np.float64), xy)).max() < 1e-5
    rgb = (grey[..., None] * [255, 128, 64]).astype(np.uint8)
    out8 = warp_picture(rgb, xy)
    ref = np.dstack([_bilinear(rgb[..., c].astype(np.float64), xy) for c in range(3)])
    assert out8.dtype == np.uint8 and np.abs(out8 - ref).max() <= 0.5 + 1e-3
    one = warp_picture(grey[..., None], xy)
    assert one.shape == (*SHAPE, 1)
