"""Dijkstra over the safe graph against networkx; waypoints refused with named errors."""

from __future__ import annotations

import json

import networkx as nx
import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.terrain import build_graph, load_dem, plan_path, world_from_grid


def wall_world(gap=True, n=48, spacing=0.25, seed=0):
    """Gently rolling ground with a wall across it (X = 6 m), with a gap (Z 5..11 m) or not."""
    rng = np.random.default_rng(seed)
    zz, xx = np.mgrid[:n, :n] * spacing
    y = 0.05 * np.sin(xx) + 0.04 * np.cos(0.7 * zz) + 0.005 * rng.standard_normal(xx.shape)
    wall = np.abs(xx - 6.0) < 0.5
    if gap:
        wall &= ~((zz > 5.0) & (zz < 11.0))
    y[wall] += 2.0
    return world_from_grid(y, spacing, name="wall")


@pytest.fixture(scope="module")
def graph():
    return build_graph(wall_world(), 1.0)


def test_dijkstra_equals_networkx(graph):
    g = nx.Graph()
    for (a, b), c in zip(graph.edges.tolist(), graph.cost):
        g.add_edge(a, b, weight=float(c))
    waypoints = [[1.0, 1.0], [11.0, 2.0], [2.0, 10.5]]
    plan = plan_path(graph, waypoints)
    node_of = {int(v): k for k, v in enumerate(graph.nodes)}
    ids = [node_of[int(v)] for v in plan.node_ids]
    for k in range(len(waypoints) - 1):
        a, b = (node_of[int(v)] for v in plan.waypoint_nodes[k:k + 2])
        seg = ids[plan.waypoint_index[k]:plan.waypoint_index[k + 1] + 1]
        assert seg == nx.dijkstra_path(g, a, b)
        ref = nx.dijkstra_path_length(g, a, b)
        ours = plan.costs[plan.waypoint_index[k]:plan.waypoint_index[k + 1]].sum()
        assert ours == pytest.approx(ref, rel=1e-12)


def test_path_stays_in_the_safe_set(graph):
    plan = plan_path(graph, [[1.0, 1.0], [11.0, 2.0]])
    assert graph.safe[plan.node_ids].all()
    assert len(plan.weights) == len(plan.points) - 1
    assert plan.length >= np.hypot(10.0, 1.0) - 2 * graph.config.thin * 2
    # it goes through the gap: no point of the path on the wall
    on_wall = np.abs(plan.points[:, 0] - 6.0) < 0.5
    assert ((plan.points[on_wall, 2] > 5.0) & (plan.points[on_wall, 2] < 11.0)).all() and on_wall.any()
    from zoopraxis.terrain import smooth_path

    path = smooth_path(plan.points)
    xz, _, _ = path.at(np.linspace(0, path.length, 500))
    assert graph.safe_at(xz).all()  # the smooth path stays on safe ground too
    doc = json.loads(json.dumps(plan.to_json()))
    assert doc["length_m"] == pytest.approx(plan.length) and len(doc["safety_weights"]) == len(plan.weights)


def test_unsafe_waypoint_named(graph):
    with pytest.raises(ConfigError, match=r"waypoint 2 \(6, 2\): unsafe ground"):
        plan_path(graph, [[1.0, 1.0], [6.0, 2.0]])


def test_off_terrain_waypoint_named(graph):
    with pytest.raises(ConfigError, match=r"waypoint 3 \(40, 2\): off the terrain"):
        plan_path(graph, [[1.0, 1.0], [2.0, 2.0], [40.0, 2.0]])


def test_disconnected_pair_named():
    g = build_graph(wall_world(gap=False), 1.0)
    with pytest.raises(ConfigError, match=r"waypoints 1 \(1, 1\) and 2 \(11, 2\): not connected"):
        plan_path(g, [[1.0, 1.0], [11.0, 2.0]])


def test_jacksboro_from_matplotlib_equals_the_shared_copy(data_dir):
    shared = load_dem(data_dir / "dem" / "jacksboro_fault_dem.npz")
    mine = load_dem("jacksboro")
    assert np.array_equal(shared.points, mine.points)
    with np.load(data_dir / "dem" / "jacksboro_fault_dem.npz") as d:
        rows, cols = d["elevation"].shape
        # "ymin" is the northern edge: the rows span ymin - ymax
        assert rows * float(d["dy"]) == pytest.approx(float(d["ymin"]) - float(d["ymax"]), rel=1e-6)
        assert cols * float(d["dx"]) == pytest.approx(float(d["xmax"]) - float(d["xmin"]), rel=1e-6)
        # row 0 north goes to Z = 0 (Z south), unflipped
        assert np.allclose(mine.grid.elevation[0], d["elevation"][0] / 250.0)
    dx, dz = mine.grid.spacing
    assert dx == pytest.approx(0.000833333 * 111320 * np.cos(np.radians(36.5896)) / 250, rel=1e-4)
    assert dz == pytest.approx(0.000833333 * 110540 / 250, rel=1e-4)


def test_topobathy_north_up_and_resampling():
    w = load_dem("topobathy")
    assert w.grid.shape == (91, 120)
    from matplotlib import cbook

    with np.load(cbook.get_sample_data("topobathy.npz", asfileobj=False)) as d:
        assert d["latitude"][0] < d["latitude"][-1]
        assert np.allclose(w.grid.elevation[0], d["topo"][-1] / 8000.0)  # the northernmost row first
    fine = load_dem("jacksboro", crop=(10, 30, 10, 30), spacing=0.1)
    coarse = load_dem("jacksboro", crop=(10, 30, 10, 30))
    # the bicubic spline passes through the samples: compare where the fine grid hits them
    sx, sz = coarse.grid.spacing
    xs = np.arange(fine.grid.shape[1]) * 0.1
    zs = np.arange(fine.grid.shape[0]) * 0.1
    hit_c = np.flatnonzero(np.isclose(xs / sx, np.round(xs / sx), atol=1e-9))
    hit_r = np.flatnonzero(np.isclose(zs / sz, np.round(zs / sz), atol=1e-9))
    if len(hit_c) and len(hit_r):
        got = fine.grid.elevation[np.ix_(hit_r, hit_c)]
        want = coarse.grid.elevation[np.ix_(np.round(zs[hit_r] / sz).astype(int), np.round(xs[hit_c] / sx).astype(int))]
        assert np.allclose(got, want, atol=1e-9)
    assert abs(fine.grid.elevation.mean() - coarse.grid.elevation.mean()) < 0.01


def test_point_cloud_files(tmp_path):
    w = wall_world()
    np.save(tmp_path / "w.npy", w.points)
    np.savetxt(tmp_path / "w.csv", w.points, delimiter=",", header="x,y,z")
    from zoopraxis.terrain import load_world

    for name in ("w.npy", "w.csv"):
        cloud = load_world(tmp_path / name)
        assert cloud.grid is None and np.allclose(cloud.points, w.points)
    g = build_graph(load_world(tmp_path / "w.npy"), 1.0)
    plan = plan_path(g, [[1.0, 1.0], [11.0, 2.0]])
    assert g.safe[plan.node_ids].all()
