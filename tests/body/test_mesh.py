"""Ellipse-section body meshes: closed, consistently oriented, outward, no degenerate faces;
each cross-section's semi-axes are d(p) and e * d(p); parts of an articulation meshed apart."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.body import Skeleton, articulate, skeleton
from zoopraxis.body._mesh import (
    Mesh,
    body_mesh,
    degenerate_faces,
    face_areas,
    is_consistently_oriented,
    is_watertight,
    signed_volume,
)
from zoopraxis.errors import ConfigError
from zoopraxis.io import read_mask


def _skeleton(points, radii) -> Skeleton:
    points = np.asarray(points, dtype=np.float64)
    d = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return Skeleton(points=points, radii=np.asarray(radii, dtype=np.float64), spacing=float(d.mean()),
                    axis=points.copy(), converged=True)


def _arc(k=12, radius=40.0, r0=6.0):
    """Points on a half circle (x, y pixels, centre (100, 100)), radii swelling in the middle."""
    t = np.linspace(0.2, np.pi - 0.2, k)
    xy = np.c_[100 + radius * np.cos(t), 100 + radius * np.sin(t)]
    radii = r0 * (0.3 + np.sin(np.linspace(0, np.pi, k)))
    return _skeleton(xy, radii)


def _check_closed(mesh: Mesh):
    for i in range(len(mesh.parts)):
        v, n, f = mesh.part_arrays(i)
        assert is_watertight(f), mesh.parts[i]
        assert is_consistently_oriented(f), mesh.parts[i]
        assert signed_volume(v, f) > 0, mesh.parts[i]
        assert degenerate_faces(v, f).size == 0, mesh.parts[i]
    assert is_watertight(mesh.faces) and is_consistently_oriented(mesh.faces)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
    assert mesh.faces.min() == 0 and mesh.faces.max() == len(mesh.vertices) - 1


@pytest.mark.parametrize("m", [3, 8, 16])
def test_arc_mesh_is_closed_oriented_outward(m):
    sk = _arc()
    mesh = body_mesh(sk, n_ring_points=m, eccentricity=0.6)
    k = len(sk.points)
    assert mesh.vertices.shape == (k * m + 2, 3) and mesh.faces.shape == (2 * m * (k - 1) + 2 * m, 3)
    assert mesh.vertices.dtype == np.float64 and mesh.faces.dtype == np.int64
    _check_closed(mesh)


def test_volume_matches_the_ellipse_sections():
    # a straight tube of constant sections: the volume is close to pi a b L (plus the caps)
    k, r, e, s = 21, 10.0, 0.5, 0.01
    sk = _skeleton(np.c_[np.linspace(0, 200, k), np.full(k, 50.0)], np.full(k, r))
    mesh = body_mesh(sk, eccentricity=e, n_ring_points=64, scale=s, cap=0.0)
    m = 64
    polygon = 0.5 * m * np.sin(2 * np.pi / m) * (r * s) * (e * r * s)  # area of the inscribed M-gon
    assert signed_volume(mesh.vertices, mesh.faces) == pytest.approx(polygon * 200 * s, rel=1e-9)


def test_sections_have_semi_axes_d_and_e_d_perpendicular_to_the_axis():
    sk, e, s, m = _arc(), 0.4, 0.02, 16
    mesh = body_mesh(sk, eccentricity=e, n_ring_points=m, scale=s)
    centres = np.c_[sk.points[:, 0] * s, -sk.points[:, 1] * s, np.zeros(len(sk.points))]
    t = np.gradient(centres, axis=0)
    t[1:-1] = centres[2:] - centres[:-2]
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    for i, c in enumerate(centres):
        ring = mesh.vertices[i * m:(i + 1) * m] - c
        assert np.abs(ring @ t[i]).max() < 1e-12              # in the plane normal to the axis
        assert np.abs(ring[:, :2] @ t[i, :2]).max() < 1e-12
        a = np.linalg.norm(ring[:, :2], axis=1).max()         # picture-plane semi-axis
        b = np.abs(ring[:, 2]).max()                          # depth semi-axis
        assert a == pytest.approx(max(sk.radii[i], 0.5) * s, rel=1e-12)
        assert b == pytest.approx(e * max(sk.radii[i], 0.5) * s, rel=1e-12)
        # every vertex lies on the ellipse (x/a)^2 + (z/b)^2 = 1
        assert np.allclose((np.linalg.norm(ring[:, :2], axis=1) / a) ** 2 + (ring[:, 2] / b) ** 2, 1.0)
        # normals point away from the section's centre
        if 0 < i < len(centres) - 1:
            assert (np.einsum("ij,ij->i", mesh.normals[i * m:(i + 1) * m], ring) > 0).all()


def test_picture_to_model_axes_y_up_metres():
    sk = _skeleton([[10.0, 20.0], [10.0, 120.0]], [5.0, 5.0])  # a vertical bar, head at the top
    mesh = body_mesh(sk, scale=0.01, origin=(10.0, 120.0))
    lo, hi = mesh.bounds
    assert hi[1] > 0.99 and lo[1] < 0.001  # y down in the picture -> Y up; the foot at the origin
    assert np.allclose(mesh.origins[0], [0.0, 1.0, 0.0])
    assert hi[0] == pytest.approx(0.05) and hi[2] == pytest.approx(0.05 * 0.7)


def test_checks_catch_broken_meshes():
    mesh = body_mesh(_arc(), n_ring_points=8)
    v, f = mesh.vertices, mesh.faces
    flipped = f.copy()
    flipped[5] = flipped[5, ::-1]
    assert is_watertight(flipped) and not is_consistently_oriented(flipped)
    assert not is_watertight(f[1:])
    assert signed_volume(v, f[:, ::-1]) == pytest.approx(-signed_volume(v, f))
    bad = np.vstack([f, [[0, 0, 1]], [[0, 1, 2]]])
    v2 = v.copy()
    v2[2] = 0.5 * (v2[0] + v2[1])  # collinear
    assert set(degenerate_faces(v2, bad)) >= {len(f), len(f) + 1}
    assert (face_areas(v, f) > 0).all()


def test_bad_settings_are_refused_and_inputs_kept():
    sk = _arc()
    before = sk.points.copy(), sk.radii.copy()
    for kw in ({"eccentricity": 0}, {"n_ring_points": 2}, {"n_ring_points": 4.5}, {"scale": -1},
               {"min_radius": 0}, {"cap": -0.1}):
        with pytest.raises(ConfigError):
            body_mesh(sk, **kw)
    with pytest.raises(ConfigError, match="Skeleton or an Articulation"):
        body_mesh(sk.points)
    with pytest.raises(ConfigError, match="coincide"):
        body_mesh(_skeleton([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]], [1, 1, 1]))
    body_mesh(sk)
    assert np.array_equal(sk.points, before[0]) and np.array_equal(sk.radii, before[1])


def test_real_sea_snake(data_dir):
    m = read_mask(data_dir / "mpeg7" / "shapes" / "sea_snake-1.gif")
    sk = skeleton(m, n_points=30)
    mesh = body_mesh(sk, name="sea_snake")
    assert mesh.parts == ("body",) and mesh.parents == (None,)
    _check_closed(mesh)
    # the model covers the silhouette's extent (in metres at 0.01 m/px), Y up
    rows, cols = np.nonzero(m)
    lo, hi = mesh.bounds
    assert hi[0] - lo[0] == pytest.approx(0.01 * np.ptp(cols), rel=0.05)
    assert hi[1] - lo[1] == pytest.approx(0.01 * np.ptp(rows), rel=0.05)
    assert -hi[1] == pytest.approx(0.01 * rows.min(), abs=0.03)


def test_real_camel_parts_at_their_joints(data_dir):
    mask = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    art = articulate(mask, n_points=30)
    mesh = body_mesh(art, name="camel")
    assert mesh.parts == tuple(p.name for p in art.parts) and len(art.limbs) >= 4
    assert mesh.parents == tuple(p.parent for p in art.parts)
    _check_closed(mesh)
    for j in art.joints:  # each part's pivot is its joint, in metres, Y up
        assert np.allclose(mesh.origins[j.child], [j.xy[0] * 0.01, -j.xy[1] * 0.01, 0.0])
    assert np.array_equal(np.unique(mesh.vertex_part), np.arange(len(art.parts)))
    # height is Y: the feet (the lowest limb vertices) are below the body
    body = mesh.part_arrays(0)[0]
    feet = mesh.vertices[np.isin(mesh.vertex_part, [i for i, p in enumerate(mesh.parts) if p.startswith("limb")])]
    assert feet[:, 1].min() < body[:, 1].min()
    rows = np.nonzero(mask)[0]
    assert mesh.bounds[0, 1] == pytest.approx(-0.01 * rows.max(), abs=0.03)
