import numpy as np
import pytest
from conftest import disk

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.shape import AuxiliaryContour, build_shape, mask_contour, resample_closed, resample_open


def test_disc_contour_is_uniform_and_round():
    c = mask_contour(disk(radius=20.0), n_points=100)
    assert c.xy.shape == (100, 2)
    r = np.hypot(c.xy[:, 0] - 40, c.xy[:, 1] - 30)
    assert np.allclose(r, 20, atol=1.0)  # boundary pixel centres lie within a pixel of the circle
    steps = np.hypot(*np.diff(np.vstack([c.xy, c.xy[:1]]), axis=0).T)
    assert steps.std() / steps.mean() < 0.1
    assert c.dropped_components == 0


def test_orientation_and_start_are_consistent():
    c = mask_contour(disk(), n_points=64)
    x, y = c.xy.T
    area = 0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    assert area > 0  # clockwise on screen in y-down coordinates
    assert np.argmin(c.xy[:, 0]) == 0  # starts at the leftmost point


def test_flipped_mask_keeps_orientation():
    m = disk(centre=(30.0, 30.0))
    m[20:40, 30:60] = True
    a = mask_contour(m, n_points=80)
    b = mask_contour(m[:, ::-1], n_points=80)
    for c in (a, b):
        x, y = c.xy.T
        assert 0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) > 0


def test_small_components_dropped_and_counted():
    m = disk()
    m[2:4, 2:4] = True
    c = mask_contour(m)
    assert c.dropped_components == 1 and c.dropped_area == 4


def test_bad_masks_name_the_input():
    with pytest.raises(MaskError, match="cat.png: the mask is empty"):
        mask_contour(np.zeros((10, 10), bool), name="cat.png")
    edge = disk(radius=15.0, centre=(10.0, 30.0))
    with pytest.raises(MaskError, match="border"):
        mask_contour(edge)
    assert mask_contour(edge, allow_border=True).xy.shape == (100, 2)
    two = disk(centre=(20.0, 30.0), radius=10) | disk(centre=(60.0, 30.0), radius=10)
    with pytest.raises(MaskError, match="separate components"):
        mask_contour(two)
    with pytest.raises(MaskError, match="2-D"):
        mask_contour(np.zeros((4, 4, 3), bool))


def test_holes_are_filled():
    m = disk(radius=20)
    m[28:33, 38:43] = False
    assert mask_contour(m).area == int(m.sum())


def test_resampling_keeps_shape():
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    pts = resample_closed(square, 40)
    assert pts.shape == (40, 2)
    assert np.allclose(np.hypot(*np.diff(np.vstack([pts, pts[:1]]), axis=0).T), 1.0)
    line = resample_open(np.array([[0, 0], [3, 4.0]]), 6)
    assert np.allclose(line[-1], [3, 4]) and np.allclose(np.diff(line[:, 0]), 0.6)


def test_auxiliary_contours_get_labels():
    c = mask_contour(disk(radius=20), n_points=50)
    legs = AuxiliaryContour("left legs", [[35, 30], [35, 45]])
    s = build_shape(c, [legs, AuxiliaryContour("right legs", [[45, 30], [45, 45]])])
    assert s.label_names == ("outline", "left legs", "right legs")
    assert s.n_outline == 50
    assert (s.labels[50:] > 0).all() and len(s.xy) == len(s.labels) == len(s.tangents)
    with pytest.raises(ConfigError, match="outline"):
        AuxiliaryContour("outline", [[0, 0], [1, 1]])
    with pytest.raises(ConfigError, match="k >= 2"):
        AuxiliaryContour("leg", [[0, 0]])
