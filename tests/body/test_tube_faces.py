"""The tube topology shared by the body mesh and the rig: closed, consistently and outward wound."""

import numpy as np
import pytest

from zoopraxis.body._mesh import tube_faces


def _tube(k: int, m: int, clockwise: bool) -> np.ndarray:
    """Rings along +x in a right-handed frame, the angle turning as ``clockwise`` says seen from ahead."""
    theta = 2 * np.pi * np.arange(m) / m * (-1 if clockwise else 1)
    x = np.repeat(np.arange(k, dtype=float), m)
    ring = np.c_[x, np.tile(np.cos(theta), k), np.tile(np.sin(theta), k)]
    return np.vstack([ring, [-0.5, 0, 0], [k - 0.5, 0, 0]])


@pytest.mark.parametrize("clockwise", [True, False])
@pytest.mark.parametrize("k,m", [(2, 3), (5, 8), (12, 16)])
def test_closed_and_outward(k, m, clockwise):
    faces = tube_faces(k, m, clockwise=clockwise)
    assert faces.shape == (2 * m * (k - 1) + 2 * m, 3) and faces.dtype == np.int64
    # every directed edge once and its reverse once: a closed, consistently wound surface
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = {tuple(e) for e in edges.tolist()}
    assert len(directed) == len(edges)
    assert all((b, a) in directed for a, b in directed)
    # outward: the enclosed volume (divergence theorem) is positive, close to the polyhedron's
    v = _tube(k, m, clockwise)[faces]
    volume = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6
    prism = 0.5 * m * np.sin(2 * np.pi / m) * (k - 1)  # the rings' polygon times the length
    assert prism < volume < prism + 2 * 0.5 * m * np.sin(2 * np.pi / m)  # plus the two cones at most
    # the other winding on the same vertices is the inside-out surface
    w = _tube(k, m, clockwise)[tube_faces(k, m, clockwise=not clockwise)]
    assert np.einsum("ij,ij->i", w[:, 0], np.cross(w[:, 1], w[:, 2])).sum() / 6 == pytest.approx(-volume)
