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
    two = disk(centre=(15.0, 30.0), radius=10) | disk(centre=(65.0, 30.0), radius=9)
    with pytest.raises(MaskError, match="cats.png: two pieces .* looks like two animals.*--one-animal"):
        mask_contour(two, name="cats.png")
    assert mask_contour(two, one_animal=True).pieces == 2
    with pytest.raises(MaskError, match="2-D"):
        mask_contour(np.zeros((4, 4, 3), bool))


def test_pieces_cut_by_an_occluder_make_one_outline():
    """A post (columns 36-41) in front of a disc: both pieces are the outline, points shared
    by outline length, none on the post's edges beyond the pieces' own."""
    whole = disk(shape=(60, 90), centre=(40.0, 30.0), radius=20.0)
    cut = whole.copy()
    cut[:, 36:42] = False
    c = mask_contour(cut, n_points=200)
    assert c.pieces == 2 and c.dropped_components == 0 and c.area == int(cut.sum())
    assert set(np.unique(c.piece)) == {0, 1}
    # every point lies on one of the two pieces' outlines
    inside = cut[np.round(c.xy[:, 1]).astype(int), np.round(c.xy[:, 0]).astype(int)]
    assert inside.all()
    # shared in proportion to outline length (the pieces are near mirror images: about half each)
    share = np.count_nonzero(c.piece == 1) / len(c.xy)
    assert 0.4 < share < 0.6
    # each piece's points are one run of the closed sequence (spliced in once)
    assert np.count_nonzero(np.diff(np.append(c.piece, c.piece[0])) != 0) == 2
    # the points go all round: the outline's spread matches the uncut disc's
    ref = mask_contour(whole, n_points=200)
    assert np.allclose(c.xy.min(0), ref.xy.min(0), atol=1.0) and np.allclose(c.xy.max(0), ref.xy.max(0), atol=1.0)
    assert "2 pieces" in c.note()
    largest = mask_contour(cut, n_points=200, pieces="largest")
    assert largest.pieces == 1 and largest.dropped_components == 1 and (largest.piece == 0).all()


def test_picture_edge_is_left_out_or_refused():
    edge = disk(radius=15.0, centre=(10.0, 30.0))  # 5 px cut off by the left edge
    c = mask_contour(edge, n_points=100)
    assert c.border_omitted and 0.1 < c.border_fraction < 0.25
    assert np.count_nonzero(c.xy[:, 0] < 1e-6) <= 2  # none along the left edge but its two ends
    steps = np.hypot(*np.diff(c.xy, axis=0).T)
    assert steps.max() > 15  # the jump across the left-out run
    kept = mask_contour(edge, border="keep")
    assert np.count_nonzero(kept.xy[:, 0] == 0) > 10 and not kept.border_omitted
    deep = disk(radius=15.0, centre=(2.0, 30.0))
    with pytest.raises(MaskError, match=r"deep.png: .*picture's edge.*--max-border"):
        mask_contour(deep, name="deep.png")
    assert mask_contour(deep, max_border=0.5).border_fraction > 0.25
    assert "picture's edge left out" in c.note()
    assert mask_contour(disk()).note() is None


def test_holes_are_filled():
    m = disk(radius=20)
    m[28:33, 38:43] = False
    c = mask_contour(m)
    assert c.area == int(disk(radius=20).sum()) and c.pieces == 1
    assert np.allclose(c.xy, mask_contour(disk(radius=20)).xy)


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
