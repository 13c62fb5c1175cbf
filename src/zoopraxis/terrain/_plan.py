"""The safe graph of a world and the path through the user's waypoints (Panagiotakis and
Tziritas, section 2.4): Dijkstra between consecutive waypoints U_1..U_l over the thinned safe
set S and its edges (Eq. 11-14, :mod:`zoopraxis.terrain._safety`).

Each waypoint ``(X, Z)`` is snapped to the nearest node of the graph on the ground, within
:attr:`PlannerConfig.snap` metres; a waypoint off the terrain (farther than two ground
spacings from every world point), on unsafe ground (its nearest world point is not in S) or
with no node near it is refused with a :class:`~zoopraxis.errors.ConfigError` that names
it, and so is a pair of consecutive waypoints that no path joins.

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)``; node ids are rows
of :attr:`World.points`.

References
----------
C. Panagiotakis and G. Tziritas, animal models and motion synthesis in 3D, section 2.4.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.terrain._safety import C3_PER_POINT, PlannerConfig, _check_length, edge_variability, safe_set, thin_points
from zoopraxis.terrain._world import World

log = logging.getLogger(__name__)

#: An edge whose L_a-neighbourhood holds fewer than this share of the points expected from the
#: world's spacing is cut by the world's edge: its W is scaled up to the expected count.
BORDER = 0.8
#: A waypoint farther than this many ground spacings from every world point is off the terrain.
OFF_TERRAIN = 2.0


@dataclass(frozen=True, eq=False)
class SafeGraph:
    """The graph G = (S, E) of a world for one animal length.

    Attributes
    ----------
    world : World
    animal_length : float
        L_a, metres.
    config : PlannerConfig
    c3 : float
        Eq. 14's constant used (the config's, or the default from ``n_ref``).
    n_ref : float
        Mean number of world points within L_a of a point (density x pi L_a^2).
    safe : (N,) bool
        Eq. 11 at every world point.
    variability : (N,) float64
        Eq. 11's mean elevation difference at every world point, metres.
    nodes : (M,) int64
        The thinned safe points (world point ids), safest first.
    edges : (E, 2) int64
        Node positions (into ``nodes``) of each edge, the smaller first.
    weight : (E,) float64
        W of Eq. 13 of each edge, metres.
    length : (E,) float64
        Each edge's 3D length, metres.
    cost : (E,) float64
        Dijkstra's weight: ``W + length_weight * n_ref * length`` (never 0); for an edge at
        the world's border (its neighbourhood holds fewer than :data:`BORDER` of the points
        the spacing gives) W scaled up to the expected count, here and in Eq. 14's test.
    candidates : int
        Candidate pairs tested by Eq. 14.
    """

    world: World
    animal_length: float
    config: PlannerConfig
    c3: float
    n_ref: float
    safe: np.ndarray
    variability: np.ndarray
    nodes: np.ndarray
    edges: np.ndarray
    weight: np.ndarray
    length: np.ndarray
    cost: np.ndarray
    candidates: int
    _matrix: object = field(default=None, repr=False)

    def matrix(self):
        """The symmetric ``(M, M)`` CSR matrix of ``cost`` (Dijkstra's input)."""
        if self._matrix is None:
            from scipy.sparse import csr_matrix

            m = len(self.nodes)
            e = self.edges
            mat = csr_matrix((np.r_[self.cost, self.cost], (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])),
                             shape=(m, m))
            object.__setattr__(self, "_matrix", mat)
        return self._matrix

    def safe_at(self, xz) -> np.ndarray:
        """Whether ground points are on safe ground: their nearest world point is in S.

        Parameters
        ----------
        xz : (..., 2) array_like
            Ground points ``(X, Z)``, world metres.

        Returns
        -------
        (...,) bool
        """
        from scipy.spatial import cKDTree

        xz = np.asarray(xz, np.float64)
        _, i = cKDTree(self.world.points[:, [0, 2]]).query(xz.reshape(-1, 2))
        return self.safe[i].reshape(xz.shape[:-1])

    def summary(self) -> dict:
        """Counts and constants, JSON-ready."""
        return {"world_points": self.world.n_points, "safe_points": int(self.safe.sum()), "nodes": int(len(self.nodes)),
                "candidate_pairs": int(self.candidates), "edges": int(len(self.edges)), **self.config.to_json(),
                "c3_used": round(self.c3, 6), "n_ref": round(self.n_ref, 3), "animal_length_m": self.animal_length}


def build_graph(world: World, animal_length: float, config: PlannerConfig | None = None) -> SafeGraph:
    """The safe set (Eq. 11), thinned, and its edges (Eq. 12-14).

    Parameters
    ----------
    world : World
        World metres, +Y up.
    animal_length : float
        L_a, metres.
    config : PlannerConfig, optional

    Returns
    -------
    SafeGraph
    """
    from scipy.spatial import cKDTree

    la = _check_length(animal_length)
    cfg = PlannerConfig() if config is None else config
    p = world.points
    tree = cKDTree(p[:, [0, 2]])
    safe, e = safe_set(p, la, c1=cfg.c1, c2=cfg.c2, tree=tree)
    spacing = world.ground_spacing()
    n_ref = float(np.pi * la * la / (spacing * spacing))
    c3 = C3_PER_POINT * n_ref if cfg.c3 is None else float(cfg.c3)
    ids = np.flatnonzero(safe)
    order = ids[np.lexsort((ids, e[ids]))]  # the safest first, ties by index
    nodes = thin_points(p[:, [0, 2]], cfg.thin * la, order=order)
    pairs = cKDTree(p[nodes][:, [0, 2]]).query_pairs(cfg.edge_radius * la, output_type="ndarray")
    pairs = np.sort(pairs, axis=1) if len(pairs) else np.zeros((0, 2), np.int64)
    w, _, count = edge_variability(p, nodes[pairs[:, 0]], nodes[pairs[:, 1]], la, tree=tree)
    # a segment whose L_a-neighbourhood the world's edge (or a gap in a cloud) cuts sums over
    # fewer points: its W is scaled up to the points expected, so the border is not favoured
    ground = np.linalg.norm(p[nodes[pairs[:, 0]]][:, [0, 2]] - p[nodes[pairs[:, 1]]][:, [0, 2]], axis=1)
    expected = (2.0 * la * ground + np.pi * la * la) / (spacing * spacing)
    short = count < BORDER * expected
    w_test = np.where(short, w * expected / np.maximum(count, 1), w)
    ok = w_test < c3 * la
    edges = pairs[ok]
    length = np.linalg.norm(p[nodes[edges[:, 0]]] - p[nodes[edges[:, 1]]], axis=1)
    cost = np.maximum(w_test[ok] + cfg.length_weight * n_ref * length, 1e-12)
    log.info("terrain: %d points, %d safe, %d nodes, %d of %d candidate edges", len(p), len(ids), len(nodes),
             len(edges), len(pairs))
    return SafeGraph(world=world, animal_length=la, config=cfg, c3=c3, n_ref=n_ref, safe=safe, variability=e,
                     nodes=nodes, edges=edges.astype(np.int64), weight=w[ok], length=length, cost=cost,
                     candidates=int(len(pairs)))


@dataclass(frozen=True, eq=False)
class Plan:
    """A safe path through the waypoints.

    Attributes
    ----------
    points : (M, 3) float64
        The path's nodes, world metres ``(X, Y, Z)``, +Y up, from U_1 to U_l.
    node_ids : (M,) int64
        World point ids of the path's nodes.
    weights : (M - 1,) float64
        W of Eq. 13 of each edge along the path, metres.
    costs : (M - 1,) float64
        Dijkstra's weight of each edge.
    waypoints : (l, 2) float64
        The waypoints as given, ``(X, Z)``.
    waypoint_nodes : (l,) int64
        The world point id each waypoint was snapped to.
    waypoint_index : (l,) int64
        Where each waypoint's node is in ``points``.
    snapped : (l,) float64
        Ground distance from each waypoint to its node, metres.
    graph : dict
        :meth:`SafeGraph.summary`.
    """

    points: np.ndarray
    node_ids: np.ndarray
    weights: np.ndarray
    costs: np.ndarray
    waypoints: np.ndarray
    waypoint_nodes: np.ndarray
    waypoint_index: np.ndarray
    snapped: np.ndarray
    graph: dict

    @property
    def length(self) -> float:
        """The polyline's 3D length, metres."""
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())

    @property
    def ground_length(self) -> float:
        """The polyline's length on the ground ``(X, Z)``, metres."""
        return float(np.linalg.norm(np.diff(self.points[:, [0, 2]], axis=0), axis=1).sum())

    def to_json(self) -> dict:
        """The plan as a JSON-ready dict (metres, +Y up)."""
        r = lambda a: np.round(np.asarray(a, np.float64), 6).tolist()  # noqa: E731
        return {"conventions": "world metres, right-handed, +Y up; ground points (X, Z); X east, Z south",
                "points": r(self.points), "node_ids": self.node_ids.tolist(), "length_m": round(self.length, 6),
                "ground_length_m": round(self.ground_length, 6), "safety_weights": r(self.weights),
                "costs": r(self.costs), "total_safety_weight": round(float(self.weights.sum()), 6),
                "waypoints": r(self.waypoints), "waypoint_nodes": self.waypoint_nodes.tolist(),
                "waypoint_index": self.waypoint_index.tolist(), "snapped_m": r(self.snapped), "graph": self.graph}


def _snap(graph: SafeGraph, waypoints: np.ndarray):
    """Node positions (into graph.nodes) and ground distances of the waypoints, or the error."""
    from scipy.spatial import cKDTree

    world = graph.world
    la = graph.animal_length
    snap = 2.0 * graph.config.thin * la if graph.config.snap is None else graph.config.snap
    d_w, i_w = cKDTree(world.points[:, [0, 2]]).query(waypoints)
    off = OFF_TERRAIN * world.ground_spacing()
    if not len(graph.nodes):
        raise ConfigError(f"waypoints: the world has no safe point for an animal of {la:g} m (Eq. 11 with "
                          f"c2 = {graph.config.c2:g}); try a smaller --animal-length or a flatter world")
    d_n, i_n = cKDTree(world.points[graph.nodes][:, [0, 2]]).query(waypoints)
    for k, (x, z) in enumerate(waypoints):
        where = f"waypoint {k + 1} ({x:g}, {z:g})"
        if d_w[k] > off:
            ext = world.points[:, [0, 2]]
            raise ConfigError(f"{where}: off the terrain (the nearest world point is {d_w[k]:.3g} m away; the world "
                              f"spans X {ext[:, 0].min():.3g}..{ext[:, 0].max():.3g}, "
                              f"Z {ext[:, 1].min():.3g}..{ext[:, 1].max():.3g} m)")
        if not graph.safe[i_w[k]]:
            raise ConfigError(f"{where}: unsafe ground (mean elevation difference {graph.variability[i_w[k]]:.3g} m "
                              f"within {graph.config.c1 * la:.3g} m, not under c2 * L_a = "
                              f"{graph.config.c2 * la:.3g} m, Eq. 11); move it to flatter ground")
        if d_n[k] > snap:
            raise ConfigError(f"{where}: no safe node within {snap:.3g} m (the nearest is {d_n[k]:.3g} m away)")
    return i_n.astype(np.int64), d_n


def plan_path(graph: SafeGraph, waypoints) -> Plan:
    """The path of least Dijkstra weight through consecutive waypoints.

    Parameters
    ----------
    graph : SafeGraph
        From :func:`build_graph`.
    waypoints : (l, 2) array_like
        U_1..U_l on the ground, ``(X, Z)`` world metres (l >= 2).

    Returns
    -------
    Plan

    Raises
    ------
    ConfigError
        A waypoint is off the terrain, on unsafe ground or far from every node, or two
        consecutive waypoints are not connected; the message names the waypoint(s).
    """
    from scipy.sparse.csgraph import dijkstra

    u = np.asarray(waypoints, np.float64)
    if u.ndim != 2 or u.shape[1] != 2 or len(u) < 2 or not np.isfinite(u).all():
        raise ConfigError(f"waypoints: expected at least two finite (X, Z) points, got {np.shape(waypoints)}")
    at, dist = _snap(graph, u)
    mat = graph.matrix()
    sources, first = np.unique(at[:-1], return_index=True)
    d, pred = dijkstra(mat, directed=False, indices=sources, return_predecessors=True)
    row = {int(s): k for k, s in enumerate(sources)}
    path = [int(at[0])]
    index = [0]
    for k in range(len(u) - 1):
        a, b = int(at[k]), int(at[k + 1])
        r = row[a]
        if not np.isfinite(d[r, b]):
            raise ConfigError(f"waypoints {k + 1} ({u[k, 0]:g}, {u[k, 1]:g}) and {k + 2} ({u[k + 1, 0]:g}, "
                              f"{u[k + 1, 1]:g}): not connected by safe ground (no path of edges with W < c3 * L_a "
                              "joins them); add a waypoint between them or choose another")
        seg = [b]
        while seg[-1] != a:
            seg.append(int(pred[r, seg[-1]]))
        path.extend(seg[::-1][1:])
        index.append(len(path) - 1)
    path = np.asarray(path, np.int64)
    m = len(graph.nodes)
    keys = graph.edges[:, 0] * m + graph.edges[:, 1]
    sort = np.argsort(keys)
    want = np.minimum(path[:-1], path[1:]) * m + np.maximum(path[:-1], path[1:])
    which = sort[np.searchsorted(keys, want, sorter=sort)]
    ids = graph.nodes[path]
    return Plan(points=graph.world.points[ids].copy(), node_ids=ids, weights=graph.weight[which],
                costs=graph.cost[which], waypoints=u, waypoint_nodes=graph.nodes[at], waypoint_index=np.asarray(index),
                snapped=dist, graph=graph.summary())


def plan(world: World, waypoints, animal_length: float, config: PlannerConfig | None = None) -> Plan:
    """Build the safe graph of ``world`` and plan the path through ``waypoints``.

    Parameters
    ----------
    world : World
    waypoints : (l, 2) array_like
        ``(X, Z)`` world metres.
    animal_length : float
        L_a, metres.
    config : PlannerConfig, optional

    Returns
    -------
    Plan
    """
    return plan_path(build_graph(world, animal_length, config), waypoints)
