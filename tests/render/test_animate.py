"""Animation: poses from the motion sequence, placement along trajectories, depth order,
motion blur, loops."""

import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.eval.metrics import mask_iou
from zoopraxis.render._animate import Individual, PoseLibrary, _sprite_box, feet_y, render_frame
from zoopraxis.render._trajectory import Trajectory

H, W = 60, 80


def _disc(cx, cy, r, colour):
    yy, xx = np.mgrid[:H, :W]
    pic = np.zeros((H, W, 4), np.uint8)
    inside = (xx - cx) ** 2 + (yy - cy) ** 2 <= r * r
    pic[inside] = [*colour, 255]
    return pic


def _library():
    theta = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    pics, pts = {}, {}
    for sid, (r, colour) in {"a": (12, (255, 0, 0)), "b": (18, (0, 0, 255))}.items():
        pics[sid] = _disc(40, 30, r, colour)
        pts[sid] = np.c_[40 + r * np.cos(theta), 30 + r * np.sin(theta)]
    return PoseLibrary(pics, pts)


IDENTITY = np.array([[1.0, 0, 0], [0, 1.0, 0]])


def test_trajectory_walks_by_arc_length_and_handles_its_ends():
    t = Trajectory.from_points([[0, 0], [30, 0], [30, 40]])
    assert t.length == pytest.approx(70)
    assert np.allclose(t.position([0, 15, 50, 99]), [[0, 0], [15, 0], [30, 20], [30, 40]])
    assert np.allclose(np.degrees(t.heading([10, 50])), [0, 90])
    back = Trajectory.from_points([[0, 0], [10, 0]], end="return")
    assert np.allclose(back.position([5, 15, 25]), [[5, 0], [5, 0], [5, 0]])
    assert np.allclose(np.degrees(back.heading([5, 15])), [0, 180])
    loop = Trajectory.from_points([[0, 0], [40, 0], [40, 40], [0, 40]], smooth=True, closed=True)
    assert np.allclose(loop.position(0.0), loop.position(loop.length), atol=1e-6)
    with pytest.raises(ConfigError, match="2 distinct"):
        Trajectory.from_points([[1, 1], [1, 1]])


def test_poses_follow_lead_in_then_loop():
    ind = Individual("x", loop=("a", "b", "c"), lead_in=("t1", "t2"), placement=IDENTITY, rate=1.0)
    # 3 steps a second: lead-in t1 -> t2 -> a, then a -> b -> c -> a ...
    assert ind.pose_at(0.0) == ("t1", "t2", 0.0)
    a, b, s = ind.pose_at(0.5)
    assert (a, b) == ("t2", "a") and s == pytest.approx(0.5)
    assert ind.pose_at(2 / 3 + 1 / 6)[:2] == ("a", "b")
    assert ind.pose_at(1.5)[:2] == ("c", "a")  # 4.5 steps: 2 of lead-in, then 2.5 into the loop
    with pytest.raises(ConfigError):
        Individual("y", loop=(), placement=IDENTITY)


def test_in_place_frame_shows_the_snapshot_where_it_stands_and_loops():
    lib = _library()
    bg = np.full((H, W, 3), 0.5, np.float32)
    ind = Individual("a", loop=("a", "b"), placement=IDENTITY, rate=0.5)  # one cycle in 2 s
    f0 = render_frame(bg, [ind], lib, 0.0)
    assert mask_iou(f0[..., 0] > 200, lib.pictures["a"][..., 3] > 127) > 0.95
    f_mid = render_frame(bg, [ind], lib, 1.0)  # at b
    assert mask_iou(f_mid[..., 2] > 200, lib.pictures["b"][..., 3] > 127) > 0.95
    assert np.array_equal(render_frame(bg, [ind], lib, 2.0), f0)  # whole cycles loop exactly
    half = render_frame(bg, [ind], lib, 0.5)  # halfway: a disc between the two radii
    area = (np.abs(half.astype(int) - 128).sum(-1) > 30).sum()
    assert np.pi * 12**2 < area < np.pi * 18**2


def test_trajectory_moves_the_sprite_and_depth_puts_the_lower_one_in_front():
    lib = _library()
    bg = np.zeros((H, W, 3), np.float32)
    walk = Trajectory.from_points([[0, 0], [100, 0]])
    ind = Individual("a", loop=("a",), placement=IDENTITY - [[0, 0, 20], [0, 0, 0]], trajectory=walk, speed=10.0)
    f = render_frame(bg, [ind], lib, 1.5)
    cols = np.flatnonzero((f[..., 0] > 128).any(0))
    assert (cols[0] + cols[-1]) / 2 == pytest.approx(40 - 20 + 15, abs=1)
    # two individuals overlapping: the one whose feet are lower is drawn last
    red = Individual("a", loop=("a",), placement=IDENTITY + [[0, 0, 0], [0, 0, -8]])
    blue = Individual("b", loop=("b",), placement=IDENTITY)
    assert feet_y(lib.pictures["a"], red.placement) < feet_y(lib.pictures["b"], blue.placement)
    f = render_frame(bg, [red, blue], lib, 0.0)
    assert f[25, 40, 2] > 200 and f[25, 40, 0] < 50  # blue (lower feet) in front where both are


def test_motion_blur_smears_along_the_motion_only():
    lib = _library()
    bg = np.zeros((H, W, 3), np.float32)
    walk = Trajectory.from_points([[0, 0], [200, 0]])
    ind = Individual("a", loop=("a",), placement=IDENTITY - [[0, 0, 20], [0, 0, 0]], trajectory=walk, speed=200.0)
    sharp = render_frame(bg, [ind], lib, 0.1, fps=25)
    blurred = render_frame(bg, [ind], lib, 0.1, fps=25, blur_samples=7, shutter=1.0)
    soft = lambda f: ((f[..., 0] > 10) & (f[..., 0] < 245)).sum()
    assert soft(blurred) > 3 * soft(sharp)
    rows = lambda f: np.flatnonzero((f[..., 0] > 10).any(1))
    assert np.array_equal(rows(blurred), rows(sharp))  # no smear across the motion
    assert blurred[..., 0].sum() == pytest.approx(sharp[..., 0].sum(), rel=0.03)  # the same ink, spread
    with pytest.raises(ConfigError):
        render_frame(bg, [ind], lib, 0.0, blur_samples=0)


def test_own_coat_keeps_the_individuals_colour_in_the_other_shape():
    lib = _library()  # a: small red disc, b: large blue disc, 40 corresponding points each
    bg = np.zeros((H, W, 3), np.float32)
    red = Individual("a", loop=("b", "a"), placement=IDENTITY, coat="own")
    f = render_frame(bg, [red], lib, 0.0)  # the pose of b: a large disc, in a's red
    shape = lib.pictures["b"][..., 3] > 127
    assert mask_iou(f.max(-1) > 100, shape) > 0.9
    assert f[shape][:, 0].mean() > 200 and f[shape][:, 2].mean() < 30
    morphed = render_frame(bg, [Individual("a", loop=("b", "a"), placement=IDENTITY)], lib, 0.0)
    assert morphed[shape][:, 2].mean() > 200  # the paper's morph shows b itself
    with pytest.raises(ConfigError, match="coat"):
        Individual("a", loop=("a",), placement=IDENTITY, coat="fur")


def test_scale_along_the_trajectory_grows_about_the_path_point():
    walk = Trajectory.from_points([[0, 0], [100, 0]])
    ind = Individual("a", loop=("a",), placement=IDENTITY, trajectory=walk, speed=10.0, scale_end=2.0)
    assert np.allclose(ind.transform_at(0.0), IDENTITY)
    m = ind.transform_at(5.0)  # halfway: 50 px on, 1.5 times the size, about the path point (50, 0)
    assert np.allclose(m[:, :2], 1.5 * np.eye(2))
    assert np.allclose(m @ [50.0 - 50.0, 0.0, 1.0], [50.0, 0.0])  # the rest's path point lands on the path
    assert np.allclose(ind.transform_at(20.0)[:, :2], 2.0 * np.eye(2))  # stopped at the end
    with pytest.raises(ConfigError, match="scale_end"):
        Individual("a", loop=("a",), placement=IDENTITY, scale_end=0.0)


def test_sprite_box_is_the_half_open_mask_box():
    rgba = np.zeros((6, 9, 4), np.uint8)
    rgba[2:4, 1:7, 3] = 255  # mask_box (1, 2, 6, 3)
    assert _sprite_box(rgba).tolist() == [[1, 2], [7, 2], [1, 4], [7, 4]]  # where the last pixels end
    assert _sprite_box(np.zeros((3, 3, 4), np.uint8)).shape == (0, 2)
