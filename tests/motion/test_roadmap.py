"""The roadmap of body states (paper Eq. 1-6) and walks through it."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

from zoopraxis.motion import build_roadmap, interpolate_path, learn_wave, state_angles, state_distance
from zoopraxis.motion._roadmap import self_crossing, state_ranges


@pytest.fixture(scope="module")
def model(worm):
    return learn_wave(worm)


@pytest.fixture(scope="module")
def roadmap(model):
    return build_roadmap(model.states, 300, n_angles=model.n_angles, seed=3)


def test_states_and_mirrors(model, roadmap):
    t = len(model.states)
    assert roadmap.measured == 2 * t and len(roadmap.states) == 2 * t + 300
    assert np.allclose(roadmap.states[:t], model.states)
    assert np.allclose(roadmap.states[t:2 * t], np.conj(model.states))  # Eq. 1
    lo, hi = state_ranges(model.states)
    mag = np.abs(roadmap.states[2 * t:])
    assert (mag >= lo - 1e-12).all() and (mag <= hi + 1e-12).all()  # Eq. 2-4
    # Eq. 5: the phases are spread over the circle (each quadrant holds some of them)
    quad = np.floor((np.angle(roadmap.states[2 * t:]) % (2 * np.pi)) / (np.pi / 2))
    assert set(np.unique(quad)) == {0.0, 1.0, 2.0, 3.0}


def test_random_bodies_neither_cross_nor_overbend(model, roadmap):
    ang = state_angles(roadmap.states[roadmap.measured:], model.n_angles)
    bends = np.abs(np.diff(ang, axis=1)).max(axis=1)
    measured = np.abs(np.diff(state_angles(model.states, model.n_angles), axis=1)).max()
    assert (bends <= 1.25 * measured + 1e-12).all()
    from zoopraxis.motion import skeleton_from_angles

    assert not any(self_crossing(skeleton_from_angles(a, 1.0)) for a in ang)


def test_self_crossing():
    assert self_crossing(np.array([[0, 0], [2, 0], [2, 1], [1, -1.0]]))
    assert not self_crossing(np.array([[0, 0], [1, 0], [2, 0.5], [3, 0.0]]))


def test_edges_are_the_nearest_neighbours(roadmap):
    """Against a brute-force distance matrix: every state is joined to its 8 nearest (and
    to those that have it among theirs), E(s) is its degree, and the graph is connected."""
    s = roadmap.states
    d = state_distance(s[:, None, :], s[None, :, :])
    np.fill_diagonal(d, np.inf)
    near = np.argsort(d, axis=1)[:, :8]
    g = nx.Graph()
    g.add_nodes_from(range(len(s)))
    g.add_edges_from((i, int(j)) for i, row in enumerate(near) for j in row)
    for i in range(len(s)):
        assert set(roadmap.neighbours[i].tolist()) == set(g.neighbors(i))
    assert np.array_equal(roadmap.edges, [g.degree(i) for i in range(len(s))])
    assert nx.is_connected(g)


def test_walk_follows_eq6(roadmap):
    path = roadmap.walk(200, seed=5)
    visits = np.zeros(len(roadmap.states), int)
    visits[path[0]] += 1
    for a, b in zip(path[:-1], path[1:]):
        nb = roadmap.neighbours[a]
        assert b in nb  # along an edge
        w = roadmap.edges[nb] / 2.0 ** visits[nb]
        assert roadmap.edges[b] / 2.0 ** visits[b] == pytest.approx(w.max())  # W(s) = E(s) / 2^n is largest
        visits[b] += 1
    assert len(set(path.tolist())) > 150  # unvisited states come first
    assert np.array_equal(path, roadmap.walk(200, seed=5))


def test_interpolation_bounds_the_angle_change(model, roadmap):
    path = roadmap.walk(40, seed=1)
    step = 0.05
    frames, reached = interpolate_path(roadmap.states, path, step)
    assert np.allclose(frames[reached], roadmap.states[path])
    ang = state_angles(frames, model.n_angles)
    assert np.abs(np.diff(ang, axis=0)).max() <= step + 1e-12
    assert len(frames) == reached[-1] + 1
