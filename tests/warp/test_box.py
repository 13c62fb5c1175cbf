"""Warps on the box the picture reaches: the same maps and pictures as the whole-picture
path, the float32 spline kernel within 0.02 px of float64, the kept work arrays."""

import numpy as np
import pytest

from zoopraxis.warp import Morph, ThinPlateSpline, frame_anchors, grid_nodes, spline_maps, upsample, warp_picture
from zoopraxis.warp._box import reach_box, upsample_box, visible_box
from zoopraxis.warp._point_warp import spline_nodes
from zoopraxis.warp._scratch import scratch


def _blob(h, w, cx, cy, rx, ry, colour):
    yy, xx = np.mgrid[:h, :w]
    pic = np.zeros((h, w, 4), np.uint8)
    inside = ((xx - cx) / rx) ** 2 + ((yy - cy) / ry) ** 2 <= 1
    pic[inside] = [*colour, 255]
    pic[inside, 0] = (xx[inside] * 3) % 256  # texture, so resampling differences show
    return pic


def _pair(h=120, w=160):
    theta = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    a = _blob(h, w, 60, 60, 30, 20, (200, 120, 40))
    b = _blob(h, w, 95, 55, 22, 30, (40, 160, 220))
    pa = np.c_[60 + 30 * np.cos(theta), 60 + 20 * np.sin(theta)]
    pb = np.c_[95 + 22 * np.cos(theta + 0.3), 55 + 30 * np.sin(theta + 0.3)]
    return a, b, pa, pb


@pytest.mark.parametrize("step", [4, 8, 5])
def test_upsample_box_equals_the_whole_picture_upsample_on_its_box(step):
    h, w = 67, 93
    g = np.random.default_rng(step).normal(size=(len(grid_nodes(h, step)), len(grid_nodes(w, step)), 2))
    full = upsample(g, (h, w), step)
    for box in [(0, 0, w, h), (5, 7, 60, 50), (13, 1, 14, 2), (w - 9, h - 4, w, h), (0, 30, 1, 67)]:
        x0, y0, x1, y1 = box
        part = upsample_box(g, box, step)
        if step in (4, 8):  # weights of a power of two: the very same floats
            assert np.array_equal(part, full[y0:y1, x0:x1]), box
        else:  # the weights' rounding differs by the block's offset
            assert np.abs(part - full[y0:y1, x0:x1]).max() < 1e-5, box


def test_single_precision_grid_is_within_a_fiftieth_of_a_pixel_of_double():
    _, _, pa, pb = _pair(500, 500)
    pa, pb = pa * 3, pb * 3  # a 500 x 500 warp, as a morph's
    an = frame_anchors((500, 500))
    xs = ys = grid_nodes(500, 8)
    for t, smoothing in [(0.5, 0.0), (0.2, 10.0)]:
        to = (1 - t) * pa + t * pb
        spline = ThinPlateSpline.fit(np.vstack([to, an]), np.hstack([np.vstack([pa, an]), np.vstack([pb, an])]),
                                     smoothing=smoothing)
        exact, single = spline.grid(xs, ys), spline.grid(xs, ys, single=True)
        assert single.dtype == np.float32
        err = np.abs(single - exact).max()
        assert err < 0.02, err
        assert np.abs(exact).max() > 400  # the values are pixels of the whole picture, not small
    square = np.array([[0.0, 0], [10, 0], [0, 10], [10, 10], [5, 5]])
    spline = ThinPlateSpline.fit(square, square + [[1, 0], [0, 1], [1, 1], [0, 0], [2, 2]])
    on = spline.grid([0.0, 5, 10], [0.0, 5, 10], single=True)  # nodes on control points: r = 0
    assert np.abs(on - spline.grid([0.0, 5, 10], [0.0, 5, 10])).max() < 1e-4


def test_outside_the_reach_box_the_whole_picture_warp_is_transparent():
    a, b, pa, pb = _pair()
    to = 0.4 * pa + 0.6 * pb
    nodes = spline_nodes(to, [pa], a.shape[:2], smoothing=0.0, step=8)
    x0, y0, x1, y1 = reach_box(nodes, [visible_box(a)], a.shape[:2], 8)
    assert 0 < x1 - x0 < a.shape[1] and 0 < y1 - y0 < a.shape[0]  # a real cut
    (xy,) = spline_maps(to, [pa], a.shape[:2], step=8)
    whole = warp_picture(a, xy)
    outside = np.ones(a.shape[:2], bool)
    outside[y0:y1, x0:x1] = False
    assert whole[..., 3][outside].max() == 0
    assert whole[..., 3][~outside].max() == 255
    empty = np.zeros_like(a)
    assert visible_box(empty) == (0, 0, 0, 0)
    assert reach_box(nodes, [visible_box(empty)], a.shape[:2], 8) == (0, 0, 0, 0)


@pytest.mark.parametrize("dissolve", [1.0, 0.4])
def test_morph_in_between_matches_the_whole_picture_float64_path(dissolve):
    a, b, pa, pb = _pair()
    m = Morph(a, b, pairs=(pa, pb), smoothing=10.0, dissolve=dissolve)
    for t in (0.1, 0.45, 0.5, 0.8):
        ma, mb = spline_maps((1 - t) * pa + t * pb, (pa, pb), a.shape[:2], smoothing=10.0, step=8)
        w = t if dissolve == 1 else float(np.clip((t - 0.5) / dissolve + 0.5, 0, 1))
        w = w if dissolve == 1 else w * w * (3 - 2 * w)
        ref = (1 - w) * warp_picture(m._a, ma, premultiplied=True) + w * warp_picture(m._b, mb, premultiplied=True)
        got = m.at(t, premultiplied=True)
        assert got.shape == ref.shape and got.dtype == np.float32
        assert np.abs(got - ref).max() < 1.0  # levels of 255: the float32 kernel's 0.01 px
        assert np.abs(got - ref).mean() < 0.01
        box, (x0, y0) = m.at_box(t)
        assert np.array_equal(got[y0 : y0 + box.shape[0], x0 : x0 + box.shape[1]], box)
        assert got.sum() == pytest.approx(box.sum(), rel=1e-6)  # nothing outside the box


def test_work_arrays_are_kept_by_name_and_grow():
    one = scratch("test.one", (4, 5))
    assert one.shape == (4, 5) and one.dtype == np.float32 and one.flags.c_contiguous
    one[:] = 7
    again = scratch("test.one", (2, 3))
    assert np.shares_memory(one, again)
    other = scratch("test.other", (4, 5))
    assert not np.shares_memory(one, other)
    big = scratch("test.one", (100, 100))
    assert big.shape == (100, 100)
    assert scratch("test.one", (3,), np.float64).dtype == np.float64


def _numpy_visible_box(picture):
    """The visible box with numpy (main's implementation): the columns and rows with any alpha > 0."""
    alpha = picture[..., 3] > 0
    cols, rows = np.flatnonzero(alpha.any(0)), np.flatnonzero(alpha.any(1))
    if not len(cols):
        return 0, 0, 0, 0
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def _numpy_reach_box(nodes, sources, shape, step):
    """The reach box with numpy (main's implementation): every cell tested at once."""
    h, w = shape
    live = np.zeros((nodes[0].shape[0] - 1, nodes[0].shape[1] - 1), bool)
    for g, (bx0, by0, bx1, by1) in zip(nodes, sources):
        if bx1 <= bx0 or by1 <= by0:
            continue
        quads = np.stack([g[:-1, :-1], g[:-1, 1:], g[1:, :-1], g[1:, 1:]])
        lo, hi = quads.min(0), quads.max(0)
        live |= (hi[..., 0] > bx0 - 2) & (lo[..., 0] < bx1 + 1) & (hi[..., 1] > by0 - 2) & (lo[..., 1] < by1 + 1)
    if not live.any():
        return 0, 0, 0, 0
    ri, ci = np.flatnonzero(live.any(1)), np.flatnonzero(live.any(0))
    half = (step - 1) / 2 - step
    y0, y1 = int(np.floor(ri[0] * step + half)), int(np.ceil((ri[-1] + 1) * step + half)) + 1
    x0, x1 = int(np.floor(ci[0] * step + half)), int(np.ceil((ci[-1] + 1) * step + half)) + 1
    return max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)


@pytest.mark.parametrize("seed", range(6))
def test_visible_box_matches_numpy_on_sparse_pictures(seed):
    rng = np.random.default_rng(seed)
    h, w = rng.integers(1, 40, 2)
    pic = np.zeros((h, w, 4), np.uint8)
    count = int(rng.integers(0, 6))
    pic[rng.integers(0, h, count), rng.integers(0, w, count), 3] = rng.integers(1, 256, count)
    pic[..., :3] = 200  # colour without alpha is not visible
    for p in (pic, pic.astype(np.float32), pic.astype(np.float32)[h // 3 :, w // 4 :]):
        assert visible_box(p) == _numpy_visible_box(p), (seed, p.shape)
    full = np.full((h, w, 4), 9, np.float32)
    assert visible_box(full) == (0, 0, w, h)


@pytest.mark.parametrize("seed", range(5))
def test_reach_box_matches_numpy_on_random_maps(seed):
    rng = np.random.default_rng(seed)
    h, w, step = 57, 83, 8
    rows, cols = len(grid_nodes(h, step)), len(grid_nodes(w, step))
    gy, gx = np.meshgrid(grid_nodes(h, step), grid_nodes(w, step), indexing="ij")
    base = np.dstack([gx, gy])
    seen = set()
    for scale in (1.0, 6.0, 40.0):  # smooth to wild maps
        nodes = [(base + rng.normal(0, scale, (rows, cols, 2))).astype(np.float32) for _ in range(2)]
        for sources in ([(20, 10, 40, 30)], [(0, 0, 0, 0), (60, 40, 83, 57)], [(5, 5, 6, 6), (30, 2, 31, 50)],
                        [(0, 0, 0, 0)]):
            got = reach_box(nodes[: len(sources)], sources, (h, w), step)
            assert got == _numpy_reach_box(nodes[: len(sources)], sources, (h, w), step), (seed, scale, sources)
            seen.add("empty" if got == (0, 0, 0, 0) else "whole" if got == (0, 0, w, h) else "cut")
    assert {"empty", "cut"} <= seen  # the cases compared are not all alike
