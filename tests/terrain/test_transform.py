"""The motion carried onto a path (Eq. 16-19) and laid on the local ground plane."""

from __future__ import annotations

import numpy as np
import pygltflib
import pytest

from zoopraxis.export.gltf_skin import encode_skinned_glb
from zoopraxis.motion import BodyMotion, as_points3, quat_to_matrix, rig
from zoopraxis.terrain import body_curvature, fit_ground_plane, follow_path, skin_frames, smooth_path
from zoopraxis.terrain import tilt_matrix, world_from_grid, yaw_matrix


def wiggle(n_frames=60, k=14, fps=30.0, speed=40.0, amp=8.0):
    """A top-view body of k points, 100 px (1 m) long, crawling along +x with a sideways wave."""
    t = np.arange(n_frames)[:, None] / fps
    x = 50.0 - np.linspace(0, 100, k)[None, :] + speed * t
    y = amp * np.sin(2 * np.pi * (x / 100.0 - 0.8 * t))
    frames = as_points3(np.stack([x, y], -1))
    rest = as_points3(np.c_[50.0 - np.linspace(0, 100, k), np.zeros(k)])
    radii = np.full(k, 4.0)
    return BodyMotion(names=("body",), parents=(None,), rest=(rest,), radii=(radii,), frames=(frames,), fps=fps,
                      view="top", scale=0.01, name="wiggle")


@pytest.fixture(scope="module")
def proto():
    return rig(wiggle(), n_ring_points=8)


def test_straight_path_gives_back_the_prototype(proto):
    u0 = proto.positions[0, :, 0].min()
    moved = follow_path(proto, [[u0, 0.0], [u0 + 3.0, 0.0], [u0 + 7.0, 0.0]])
    assert np.allclose(moved.rig.positions, proto.positions, atol=1e-9)
    same = np.abs((moved.rig.rotations * proto.rotations).sum(-1))
    assert np.allclose(same, 1.0, atol=1e-9)
    assert np.allclose(skin_frames(moved.rig, [0, 30]), skin_frames(proto, [0, 30]), atol=1e-9)


def test_arc_length_and_sideways_offset_kept_on_a_circle(proto):
    radius = 3.0
    a = np.linspace(0.0, 1.5 * np.pi, 80)
    circle = np.c_[radius * np.sin(a), radius * (1 - np.cos(a))]  # starts at 0 heading +X, turns to +Z
    path = smooth_path(circle)
    assert path.length == pytest.approx(radius * 1.5 * np.pi, rel=1e-5)
    moved = follow_path(proto, path)
    u0 = proto.positions[0, :, 0].min()
    p, q = proto.positions, moved.rig.positions
    centre = np.array([0.0, radius])
    rel = q[..., [0, 2]] - centre
    # Eq. 19: the sideways offset v (prototype Z) keeps its length across the path (+Z = left of +X = inward)
    assert np.allclose(np.linalg.norm(rel, axis=-1), radius - p[..., 2], atol=2e-4)
    # Eq. 17 with the arc lengths kept: the angle along the circle is (u - u0) / radius
    ang = np.arctan2(rel[..., 0], -rel[..., 1])
    assert np.allclose(np.unwrap(ang, axis=0), (p[..., 0] - u0) / radius, atol=2e-4)
    assert np.allclose(q[..., 1], p[..., 1], atol=1e-12)  # flat ground: heights unchanged
    assert moved.info["beyond_path_end_m"] == 0.0


def test_lowest_points_on_a_tilted_plane(proto):
    n = 80
    zz, xx = np.mgrid[:n, :n] * 0.1
    y = 0.25 * xx - 0.15 * zz + 1.0  # a plane, 14 deg up along X
    world = world_from_grid(y, 0.1)
    u0 = proto.positions[0, :, 0].min()
    moved = follow_path(proto, [[1.0, 4.0], [4.0, 4.5], [7.0, 3.0]], world)
    assert np.allclose(moved.planes, [0.25, -0.15, 1.0], atol=1e-9)
    # the lowest points rest on the plane: the signed distance of each frame's lowest vertex is 0
    assert np.abs(moved.lowest_to_plane).max() < 1e-9
    assert moved.info["mean_abs_lowest_to_plane_m"] < 1e-9
    assert abs(moved.info["mean_lowest_to_terrain_m"]) < 1e-6  # the terrain is the plane
    # no vertex under the plane
    v = skin_frames(moved.rig, np.arange(moved.rig.n_frames))
    d = (v[..., 1] - (0.25 * v[..., 0] - 0.15 * v[..., 2] + 1.0)) / np.linalg.norm([0.25, 1, 0.15])
    assert d.min() > -1e-9
    # the body's shape is kept (a rigid turn per frame of each ring): joint spacing as in the prototype
    seg = np.linalg.norm(np.diff(moved.rig.positions, axis=1), axis=-1)
    seg0 = np.linalg.norm(np.diff(proto.positions, axis=1), axis=-1)
    assert np.allclose(seg, seg0, rtol=0.05)
    assert u0 < 0


def test_rotations_and_plane_fit():
    rng = np.random.default_rng(0)
    t = rng.standard_normal((20, 2))
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    r = yaw_matrix(t)
    assert np.allclose(r @ [1.0, 0, 0], np.c_[t[:, 0], np.zeros(20), t[:, 1]], atol=1e-12)
    assert np.allclose(r @ [0, 0, 1.0], np.c_[-t[:, 1], np.zeros(20), t[:, 0]], atol=1e-12)
    assert np.allclose(np.linalg.det(r), 1.0)
    nrm = rng.standard_normal((20, 3))
    nrm[:, 1] = np.abs(nrm[:, 1]) + 0.2
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    tm = tilt_matrix(nrm)
    assert np.allclose(tm @ [0, 1.0, 0], nrm, atol=1e-12) and np.allclose(np.linalg.det(tm), 1.0)
    pts = np.c_[rng.uniform(0, 1, 50), np.zeros(50), rng.uniform(0, 1, 50)]
    pts[:, 1] = 0.3 * pts[:, 0] - 0.2 * pts[:, 2] + 0.5
    assert np.allclose(fit_ground_plane(pts), [0.3, -0.2, 0.5])


def test_curvature_check_reports_where_the_path_bends_too_much(proto):
    bend = body_curvature(proto)
    assert bend > 0
    sharp = follow_path(proto, [[0.0, 0.0], [2.0, 0.0], [2.05, 0.3], [2.0, 2.0]])
    assert not sharp.curvature["realistic"]
    assert sharp.curvature["path_max_curvature_per_m"] > bend
    spans = sharp.curvature["path_bends_more_at"]
    assert spans and all(1.5 < s["from_m"] < 3.0 for s in spans)
    gentle = follow_path(proto, smooth_path(np.c_[np.linspace(0, 6, 30), 0.2 * np.sin(np.linspace(0, 6, 30) / 2)]))
    assert gentle.curvature["realistic"]


def test_the_moved_rig_exports_a_valid_animated_glb(proto, tmp_path):
    n = 60
    zz, xx = np.mgrid[:n, :n] * 0.1
    world = world_from_grid(0.1 * np.sin(xx) + 0.05 * zz, 0.1)
    moved = follow_path(proto, [[0.5, 3.0], [3.0, 3.5], [5.0, 2.0]], world)
    data = encode_skinned_glb(moved.rig)
    path = tmp_path / "moved.glb"
    path.write_bytes(data)
    doc = pygltflib.GLTF2().load(str(path))
    assert len(doc.animations[0].channels) == 2 * len(proto.joint_names)
    rot = quat_to_matrix(moved.rig.rotations)
    assert np.allclose(np.linalg.det(rot), 1.0)
    from conftest import khronos_reports

    reports = khronos_reports([path])
    assert reports[0]["errors"] == 0, reports[0]["messages"][:5]
