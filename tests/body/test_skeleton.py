"""Skeleton points: equal spacing (the paper's property), inside the silhouette, radii from
the distance transform, the axis along the body, the head option, limbs at joints."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage
from skimage.graph import MCP_Geometric

from zoopraxis.body import (
    Skeleton,
    articulate,
    clean_mask,
    equidistant_points,
    heading_point,
    rc_to_xy,
    skeleton,
    xy_to_rc,
)
from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io import read_mask

from tests.conftest import disk


def _bar(shape=(60, 120), rows=(20, 40), cols=(10, 110)):
    m = np.zeros(shape, bool)
    m[rows[0] : rows[1], cols[0] : cols[1]] = True
    return m


def _inside(mask, xy):
    rc = np.rint(xy_to_rc(xy)).astype(int)
    return mask[rc[:, 0], rc[:, 1]]


def _spacing_spread(points):
    d = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return (d.max() - d.min()) / d.mean()


def _check(sk: Skeleton, mask, k, tol=0.01):
    assert sk.points.shape == (k, 2) and sk.radii.shape == (k,) and sk.points.dtype == np.float64
    assert sk.converged
    assert _inside(clean_mask(mask), sk.points).all()  # the silhouette modelled: holes filled
    assert _spacing_spread(sk.points) < tol  # the issue asks 1%
    assert sk.spacing == pytest.approx(np.linalg.norm(np.diff(sk.points, axis=0), axis=1).mean(), rel=1e-6)
    # d(p) against an independent exact distance transform (scipy), bilinear, less half a pixel
    edt = ndimage.distance_transform_edt(np.pad(clean_mask(mask), 1))[1:-1, 1:-1]
    ref = np.maximum(ndimage.map_coordinates(edt, xy_to_rc(sk.points).T, order=1) - 0.5, 0)
    assert np.abs(sk.radii - ref).max() < 0.75


def _geodesic_diameter(mask):
    """The longest shortest path inside the silhouette (two sweeps of a geodesic distance)."""
    cost = np.where(mask, 1.0, np.inf)
    start = tuple(np.argwhere(mask)[0])
    for _ in range(2):
        d, _ = MCP_Geometric(cost).find_costs([start])
        d = np.where(mask, d, -1)
        start = np.unravel_index(np.argmax(d), d.shape)
    return float(d.max())


def test_equidistant_points_on_a_corner():
    pts, r, ok = equidistant_points(np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), 3)
    assert ok and np.allclose(pts[[0, -1]], [[0, 0], [3, 4]])
    assert np.allclose(np.linalg.norm(np.diff(pts, axis=0), axis=1), r, rtol=1e-9)
    # a half circle: equal chords are equal arcs, so the points are evenly spaced in angle
    t = np.linspace(0, np.pi, 2000)
    pts, r, ok = equidistant_points(np.column_stack([np.cos(t), np.sin(t)]), 7)
    assert ok and r == pytest.approx(2 * np.sin(np.pi / 12), rel=1e-5)
    assert np.allclose(np.arctan2(pts[:, 1], pts[:, 0]), np.linspace(0, np.pi, 7), atol=1e-4)
    with pytest.raises(ConfigError, match="points"):
        equidistant_points(np.array([[0.0, 0.0], [1.0, 0.0]]), 1)
    with pytest.raises(ConfigError, match="no length"):
        equidistant_points(np.zeros((4, 2)), 3)


def test_equidistant_points_on_a_hooked_end():
    # a line that ends in a tight hook turning back (a hanging tail's tip): for k = 12 no
    # spacing lands on the end (measured: the last step came out 6.8 px against 9.3 on the
    # DAVIS camel's tail); the points keep equal steps and leave out less than one spacing
    t = np.linspace(0, 1.6 * np.pi, 200)
    hook = np.column_stack([100 + 3 * np.sin(t), 3 - 3 * np.cos(t)])
    line = np.column_stack([np.linspace(0, 100, 400), np.zeros(400)])
    xy = np.vstack([line, hook[1:]])
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    for k in (5, 12, 13):
        pts, r, ok = equidistant_points(xy, k)
        d = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        assert ok and np.allclose(d, r, rtol=1e-6), (k, d)
        assert np.allclose(pts[0], xy[0])
        # the last point lies on the polyline, within one spacing of arc from its end
        near = np.argmin(np.linalg.norm(xy - pts[-1], axis=1))
        assert np.linalg.norm(xy[near] - pts[-1]) < 0.2 and s[-1] - s[near] < r + 0.2


def test_bar_axis_radii_and_length():
    m = _bar()
    sk = skeleton(m, n_points=11)
    _check(sk, m, 11)
    # the axis is the bar's midline (rows 20..39: y = 29.5; the pixel ridge sits on a row),
    # from end to end (the ends, carried on from the ridge's last direction, within 1.5 px)
    assert np.allclose(sk.points[1:-1, 1], 29.5, atol=0.6)
    assert np.allclose(sk.points[[0, -1], 1], 29.5, atol=1.5)
    assert sk.points[0, 0] <= 11 and sk.points[-1, 0] >= 108
    # d(p) = the distance to the nearer long side (the border lies at y = 19.5 and 39.5)
    y = sk.points[2:-2, 1]
    assert np.allclose(sk.radii[2:-2], np.minimum(y - 19.5, 39.5 - y), atol=0.05)


def test_head_option():
    m = _bar()
    assert skeleton(m, head="left").points[0, 0] < skeleton(m, head="right").points[0, 0]
    assert np.allclose(skeleton(m, head="left").points, skeleton(m, head="right").points[::-1])
    v = _bar(shape=(120, 60), rows=(10, 110), cols=(20, 40))
    assert skeleton(v, head="top").points[0, 1] < 15 and skeleton(v, head="bottom").points[0, 1] > 105
    assert skeleton(m, head=(200.0, 30.0)).points[0, 0] > 100
    with pytest.raises(ConfigError, match="head"):
        skeleton(m, head="middle")
    with pytest.raises(ConfigError, match="head"):
        skeleton(m, head=(1.0,))


def test_heading_point_is_the_end_the_animal_moves_toward():
    before = _bar(cols=(10, 90))
    after = _bar(cols=(20, 100))
    sk = skeleton(after, head=heading_point([before, after]))
    assert sk.points[0, 0] > 95  # moving right: the head is the right end
    sk = skeleton(before, head=heading_point([after, before]))
    assert sk.points[0, 0] < 15
    with pytest.raises(MaskError, match="moves 0.00 px"):
        heading_point([before, before])


def test_a_disc_has_points_too():
    m = disk((80, 80), (40.0, 40.0), 20.0)
    sk = skeleton(m, n_points=5)
    _check(sk, m, 5)
    assert sk.length > 30  # a diameter, not a point


def test_bad_masks():
    with pytest.raises(MaskError, match="snake.png: the mask is empty"):
        skeleton(np.zeros((10, 10), bool), name="snake.png")
    with pytest.raises(MaskError, match="2-D"):
        skeleton(np.ones((4, 4, 3), bool))
    with pytest.raises(ConfigError, match="points"):
        skeleton(_bar(), n_points=1)
    with pytest.raises(ConfigError, match="axis"):
        skeleton(_bar(), axis="shortest")


def test_rc_xy_round_trip():
    rc = np.array([[1, 2], [3, 4]])
    assert np.array_equal(rc_to_xy(rc), [[2.0, 1.0], [4.0, 3.0]])
    assert np.array_equal(xy_to_rc(rc_to_xy(rc)), rc)


@pytest.mark.parametrize("k", [1, 2, 5, 9])
def test_sea_snake(data_dir, k):
    m = read_mask(data_dir / "mpeg7" / "shapes" / f"sea_snake-{k}.gif")
    sk = skeleton(m, n_points=30)
    _check(sk, m, 30)
    # the axis follows the body: its length is that of the silhouette's geodesic diameter
    # (which cuts the inside of bends and ends at corners); measured 1.016-1.057 on 1-12
    ratio = sk.length / _geodesic_diameter(clean_mask(m))
    assert 0.97 <= ratio <= 1.10, ratio
    assert sk.spacing == pytest.approx(sk.length / 29, rel=0.05)


def test_lizard_parts(data_dir):
    m = read_mask(data_dir / "mpeg7" / "shapes" / "lizzard-2.gif")
    sk = skeleton(m, n_points=30, head="left")
    _check(sk, m, 30)
    art = articulate(m, n_points=30, head="left")
    assert np.allclose(art.axis.points, sk.points)
    assert art.parts[0].parent is None and {"body", "head", "tail"} <= {p.name for p in art.parts}
    assert len(art.limbs) >= 2
    assert len(art.joints) == len(art.parts) - 1
    for part in art.parts:
        _check(part.skeleton, m, len(part.skeleton.points))
    for j in art.joints:
        child = art.parts[j.child].skeleton
        assert np.allclose(child.points[0], j.xy)
        assert -np.pi < j.angle <= np.pi
        # every joint lies on its parent's axis
        parent = art.parts[j.parent].skeleton
        assert np.min(np.linalg.norm(parent.axis - j.xy, axis=1)) < 2.0
    # the parts along the axis cover it: head + body + tail lengths = the axis length
    along = sum(art.part(n).skeleton.length for n in ("head", "body", "tail"))
    assert along == pytest.approx(art.axis.length, rel=0.01)


def test_davis_camel(data_dir):
    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00010.png")
    sk = skeleton(m, n_points=30, head="right")
    _check(sk, m, 30)
    assert sk.points[0, 0] > sk.points[-1, 0]
    art = articulate(m, n_points=30, head="right")
    assert len(art.limbs) >= 3  # legs and the hump reach out of the body
    for part in art.parts:
        _check(part.skeleton, m, len(part.skeleton.points))


def test_large_mask_traced_at_a_coarser_scale(data_dir):
    """A 1.5-megapixel silhouette: the graph is traced on a shrunk copy, points and radii
    are at full resolution."""
    small = read_mask(data_dir / "davis" / "goat" / "masks" / "00040.png")
    big = np.array(Image.fromarray(small).resize((1632, 918), Image.NEAREST))
    sk = skeleton(big, n_points=30)
    _check(sk, big, 30)
    ref = skeleton(small, n_points=30)
    scale = 1632 / 480
    assert sk.length == pytest.approx(ref.length * scale, rel=0.1)


def test_body_axis_of_a_side_view_runs_head_to_tail_not_into_a_leg(data_dir):
    # DAVIS camel, seen from the side: the longest skeleton path runs from one hoof to
    # another; axis="body" leaves out ends on the ground and finds the head and the tail
    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    rows = np.flatnonzero(m.any(axis=1))
    low = rows[0] + 0.75 * (rows[-1] - rows[0])
    longest = skeleton(m, n_points=30, axis="longest")
    body = skeleton(m, n_points=30, axis="body")
    assert max(longest.points[[0, -1], 1]) > low  # an end on the ground: a hoof
    assert max(body.points[[0, -1], 1]) < low
    assert np.ptp(body.points[:, 0]) > 0.5 * np.ptp(np.flatnonzero(m.any(0)))
    # a snake has only two ends: the same axis either way
    snake = read_mask(data_dir / "mpeg7" / "shapes" / "sea_snake-1.gif")
    assert np.allclose(skeleton(snake, axis="body").points, skeleton(snake, axis="longest").points)


def _axis_ends_low(sk, m):
    rows = np.flatnonzero(m.any(axis=1))
    low = rows[0] + 0.75 * (rows[-1] - rows[0])
    return max(sk.points[[0, -1], 1]) > low


def test_auto_axis_keeps_snakes_and_fish_and_lifts_side_views_off_their_legs(data_dir):
    shapes = data_dir / "mpeg7" / "shapes"
    # top views and legless bodies: auto is the paper's longest path, every one of them
    for name in [f"sea_snake-{k}" for k in range(1, 21, 2)] + [f"fish-{k}" for k in range(1, 21, 2)]:
        m = read_mask(shapes / f"{name}.gif")
        assert np.allclose(skeleton(m, n_points=20).points, skeleton(m, n_points=20, axis="longest").points), name
    # side views on legs whose longest path runs into a foot: auto leaves the ground for
    # most (measured on all 20 of each class: dog 16, horse 11 of those switched)
    runs_low = lifted = 0
    for name in [f"dog-{k}" for k in range(1, 21)] + [f"horse-{k}" for k in range(1, 21, 2)]:
        m = read_mask(shapes / f"{name}.gif")
        if _axis_ends_low(skeleton(m, n_points=20, axis="longest"), m):
            runs_low += 1
            lifted += not _axis_ends_low(skeleton(m, n_points=20), m)
    assert runs_low >= 20 and lifted >= 0.7 * runs_low, (lifted, runs_low)
    # the DAVIS camel, every 20th frame: auto never ends on the ground, and its spacing is
    # equal (its tail hooks: frame 20's last step came out 6.8 px against 9.3)
    for f in range(0, 80, 20):
        m = read_mask(data_dir / "davis" / "camel" / "masks" / f"{f:05d}.png")
        sk = skeleton(m, n_points=30)
        assert not _axis_ends_low(sk, m), f
        _check(sk, m, 30)
