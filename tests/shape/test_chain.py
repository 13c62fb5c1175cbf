import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.shape import build_shape, carry, chain_outlines, describe, mask_contour, outline_at, outline_map


def _blob(stretch=1.0, shape=(200, 300)):
    """An ellipse with two bumps, stretched along x about its centre (150, 100)."""
    yy, xx = np.mgrid[: shape[0], : shape[1]].astype(float)
    u, v = (xx - 150) / stretch, yy - 100
    theta = np.arctan2(v / 45, u / 80)
    r = np.hypot(u / 80, v / 45)
    return r <= 1 + 0.25 * np.exp(-((theta - 1.0) ** 2) / 0.1) + 0.15 * np.exp(-((theta + 2.0) ** 2) / 0.05)


def _desc(mask):
    c = mask_contour(mask, n_points=80)
    return c, describe(build_shape(c))


def test_outline_at_interpolates_on_the_closed_contour():
    sq = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    assert np.allclose(outline_at(sq, [0.5, 3.5, 4.0, -0.5]), [[5, 0], [0, 5], [0, 0], [0, 5]])
    # two pieces (points 0-1 and 2-3): nothing lands on the gap between them
    two = np.array([[0.0, 0.0], [1.0, 0.0], [10.0, 0.0], [11.0, 0.0]])
    pieces = np.array([0, 0, 1, 1])
    assert np.allclose(outline_at(two, [0.5, 1.3, 1.7, 2.5], pieces=pieces), [[0.5, 0], [1, 0], [10, 0], [10.5, 0]])


def test_carry_is_monotone_and_wraps():
    x = np.arange(11, dtype=float)
    y = np.r_[3.0, 3, 4, 6, 7, 8, 9, 10, 11, 12, 13]  # unwrapped, y[10] = y[0] + 10
    out = carry(np.array([0.0, 0.5, 9.5, 10.0, 12.0]), (x, y))
    assert np.allclose(out, [3.0, 3.0, 12.5 % 10, 3.0, 4.0])


def test_chained_points_follow_a_known_deformation():
    # a shape stretched 5% more at each of 6 steps: a point of the first, carried along the
    # chain, must land where the stretch takes it. Points are ~6 px apart; the error may
    # grow along the chain but stays under half a point (median) after 6 steps.
    stretch = 1 + 0.05 * np.arange(7)
    contours, descs = zip(*(_desc(_blob(s)) for s in stretch))
    u = chain_outlines(descs, reference=0)
    ref = contours[0].xy
    for k, s in enumerate(stretch):
        truth = (ref - [150, 100]) * [s, 1] + [150, 100]
        err = np.linalg.norm(outline_at(contours[k].xy, u[k]) - truth, axis=1)
        assert np.median(err) < 3.0 and np.percentile(err, 90) < 7.0, k
    # from the middle, backward as well as forward
    mid = chain_outlines(descs, reference=3)
    assert np.allclose(mid[3], np.arange(80))
    truth = (contours[3].xy - [150, 100]) * [stretch[0] / stretch[3], 1] + [150, 100]
    assert np.median(np.linalg.norm(outline_at(contours[0].xy, mid[0]) - truth, axis=1)) < 3.0


def test_chain_refuses_bad_reference_and_mixed_lengths():
    _, d1 = _desc(_blob())
    d2 = describe(build_shape(mask_contour(_blob(1.2), n_points=60)))
    with pytest.raises(ConfigError):
        chain_outlines([d1], reference=2)
    with pytest.raises(ConfigError):
        chain_outlines([d1, d2])
    x, y = outline_map(d1, d1)
    # a shape maps onto itself one to one, up to the sub-point refinement (the costs of a
    # point's two neighbours differ, so the parabola's vertex moves off the point a little)
    off = y - y[0] - x
    assert np.abs(off).max() <= 0.5 and np.abs(off).mean() < 0.15 and abs(off.mean()) < 0.05
