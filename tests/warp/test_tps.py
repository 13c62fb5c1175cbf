import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import RBFInterpolator

from zoopraxis.errors import ConfigError
from zoopraxis.warp import ThinPlateSpline, dense_map, grid_nodes, warp_image


def _random_pair(n=40, seed=0, bend=8.0):
    rng = np.random.default_rng(seed)
    src = rng.uniform(0, 500, (n, 2))
    dst = src + rng.normal(0, bend, (n, 2)) + [12.0, -5.0]
    return src, dst


@pytest.mark.parametrize("smoothing", [0.0, 50.0])
def test_matches_scipy_rbf_thin_plate(smoothing):
    src, dst = _random_pair()
    tps = ThinPlateSpline.fit(src, dst, smoothing=smoothing)
    ref = RBFInterpolator(src, dst, kernel="thin_plate_spline", smoothing=smoothing, degree=1)
    q = np.random.default_rng(1).uniform(-20, 520, (2000, 2))
    assert np.abs(tps(q) - ref(q)).max() < 1e-6


def test_interpolates_its_control_points():
    src, dst = _random_pair(seed=2)
    assert np.abs(ThinPlateSpline.fit(src, dst)(src) - dst).max() < 1e-8


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6), st.integers(0, 10_000))
def test_reproduces_affine_maps_exactly(params, seed):
    a = np.array(params).reshape(2, 3)
    A, t = a[:, :2] + np.eye(2), a[:, 2] * 50
    src = np.random.default_rng(seed).uniform(0, 300, (12, 2))
    tps = ThinPlateSpline.fit(src, src @ A.T + t)
    q = np.random.default_rng(seed + 1).uniform(0, 300, (50, 2))
    assert np.abs(tps(q) - (q @ A.T + t)).max() < 1e-6 * (1 + np.abs(A).max())
    assert abs(tps.bending_energy()) < 1e-6


def test_degenerate_control_points_are_refused():
    line = np.c_[np.arange(5.0), 2 * np.arange(5.0)]
    with pytest.raises(ConfigError, match="one line"):
        ThinPlateSpline.fit(line, line + 1)
    src, dst = _random_pair(n=10)
    src[3] = src[7]
    with pytest.raises(ConfigError, match="coincide"):
        ThinPlateSpline.fit(src, dst)
    smooth = ThinPlateSpline.fit(src, dst, smoothing=1.0)  # smoothing averages the two targets
    assert np.isfinite(smooth(src)).all()
    with pytest.raises(ConfigError, match="at least 3"):
        ThinPlateSpline.fit(src[:2], dst[:2])
    with pytest.raises(ConfigError, match="not finite"):
        ThinPlateSpline.fit(np.r_[src[:9], [[np.nan, 1.0]]], dst)


def _smooth_pair(n=60, seed=3):
    # control points displaced by a smooth field: 8 px waves over the 500 px picture
    src = np.random.default_rng(seed).uniform(0, 500, (n, 2))
    field = 8 * np.c_[np.sin(2 * np.pi * src[:, 1] / 500), np.cos(2 * np.pi * src[:, 0] / 400)]
    return src, src + field


def test_grid_map_is_exact_at_nodes_and_close_elsewhere():
    src, dst = _smooth_pair()
    tps = ThinPlateSpline.fit(src, dst)
    h, w = 480, 500
    exact = dense_map(tps, (h, w), step=1)
    for step in (4, 5, 8):
        fast = dense_map(tps, (h, w), step=step)
        err = np.hypot(fast.map_x - exact.map_x, fast.map_y - exact.map_y)
        assert err.max() <= fast.max_deviation * 1.5 + 1e-3  # the reported deviation is honest
        assert fast.max_deviation < (0.05 if step < 8 else 0.2)
        assert err[:, [0, -1]].max() < 0.2 and err[[0, -1]].max() < 0.2  # the border is as good
        if step % 2:  # an odd step puts the nodes on pixels: exact there (float32)
            rows, cols = grid_nodes(h, step), grid_nodes(w, step)
            rows = rows[(rows >= 0) & (rows < h)].astype(int)
            cols = cols[(cols >= 0) & (cols < w)].astype(int)
            assert np.allclose(rows % step, (step - 1) // 2)
            assert err[np.ix_(rows, cols)].max() < 1e-3
    # the same grid without a dense check reports NaN, not a made-up bound
    assert np.isnan(dense_map(tps, (h, w), step=8, check=False).max_deviation)
    # resizing a grid of nodes at 0, 8, 16, ... to the picture's size instead (cv2.resize
    # aligns pixel areas, not the nodes) shifts the border by a large part of a cell
    import cv2

    rows = np.unique(np.r_[np.arange(0, h, 8), h - 1]).astype(float)
    cols = np.unique(np.r_[np.arange(0, w, 8), w - 1]).astype(float)
    gx, gy = np.meshgrid(cols, rows)
    g = tps(np.c_[gx.ravel(), gy.ravel()]).reshape(len(rows), len(cols), 2).astype(np.float32)
    resized = cv2.resize(g, (w, h), interpolation=cv2.INTER_LINEAR)
    naive = np.hypot(resized[..., 0] - exact.map_x, resized[..., 1] - exact.map_y)
    ours = dense_map(tps, (h, w), step=8)
    ours = np.hypot(ours.map_x - exact.map_x, ours.map_y - exact.map_y)
    assert naive[:, -1].max() > 1.0 and ours[:, -1].max() < 0.2


def test_grid_evaluation_matches_pointwise_for_several_maps():
    src, dst = _smooth_pair(n=40)
    both = np.hstack([dst, 2 * src - dst])  # two maps with one set of control points
    tps = ThinPlateSpline.fit(src, both, smoothing=3.0)
    xs, ys = np.linspace(-10, 510, 23), np.linspace(-5, 480, 17)
    gx, gy = np.meshgrid(xs, ys)
    pointwise = tps(np.c_[gx.ravel(), gy.ravel()]).reshape(17, 23, 4)
    assert np.abs(tps.grid(xs, ys) - pointwise).max() < 1e-9
    one = ThinPlateSpline.fit(src, dst, smoothing=3.0)
    assert np.abs(pointwise[..., :2] - one(np.c_[gx.ravel(), gy.ravel()]).reshape(17, 23, 2)).max() < 1e-9


def test_rgba_warp_has_no_dark_fringe():
    img = np.zeros((64, 64, 4), np.uint8)
    img[16:48, 16:48] = [255, 255, 255, 255]
    shift = ThinPlateSpline.fit([[0, 0], [63, 0], [0, 63], [63, 63]], [[0.5, 0.3], [63.5, 0.3], [0.5, 63.3], [63.5, 63.3]])
    out, dmap = warp_image(img, shift)
    soft = (out[..., 3] > 0) & (out[..., 3] < 255)
    assert soft.any()  # a half-pixel shift gives partly covered edge pixels
    assert (out[..., :3][soft] >= 254).all()  # still white, not grey
    assert dmap.max_deviation < 1e-6  # an affine map is exact on the grid
