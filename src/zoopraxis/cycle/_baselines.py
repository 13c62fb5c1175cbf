"""Baselines the motion-path search is compared against.

Each takes the distance matrix first, then (for the paths between extremes) the extremal
nodes, and options keyword-only, as :func:`~zoopraxis.cycle.anneal_path` does, and returns a
:class:`~zoopraxis.cycle.PathResult` whose energy is Eq. 5 of the path it built (with the
default lambdas). A baseline is one construction, not a search for the minimum of Eq. 5:
``converged`` is True once it ran to its end, ``restarts_agreeing`` and ``proposals`` are 1.

Conventions as in :mod:`zoopraxis.cycle`: nodes are indices into the distance matrix.
"""

from __future__ import annotations

import numpy as np

from zoopraxis.cycle._energy import path_energy
from zoopraxis.cycle._search import PathResult
from zoopraxis.errors import ConfigError


def _nodes(distances: np.ndarray, nodes) -> np.ndarray:
    return np.arange(len(distances)) if nodes is None else np.asarray(nodes)


def _result(d: np.ndarray, order: list[int], nodes: np.ndarray, closed: bool, what: str) -> PathResult:
    """The PathResult of a baseline's order, its energy scaled as :func:`anneal_path` scales it
    (by the largest distance among the nodes it may use)."""
    if closed and len(order) < 3:
        raise ConfigError(f"{what}: the loop it built has {len(order)} nodes ({order}); a closed "
                          "path needs at least 3 (give more nodes, or extremes farther apart)")
    used = np.union1d(nodes, order).astype(np.intp)
    scale = float(d[np.ix_(used, used)].max())
    if not scale > 0:
        raise ConfigError(f"{what}: all distances between its nodes are zero")
    path = tuple(int(v) for v in order)
    return PathResult(path=path, closed=closed, energy=path_energy(d, path, closed=closed, scale=scale),
                      converged=True, restarts_agreeing=1, proposals=1)


def spectral_order(distances: np.ndarray, *, closed: bool, nodes: np.ndarray | None = None) -> PathResult:
    """Spectral seriation: the angle of each node in the plane of the Laplacian's 2nd and 3rd
    eigenvectors (circular, for loops) or the Fiedler vector (linear, for open paths).

    Affinities ``exp(-(D / sigma)^2)`` with sigma the median distance; normalised Laplacian.
    Every node is on the path, which starts wherever the seriation puts it (it has no
    extremes).

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    closed : bool, keyword-only
        Order around a loop (full cycle) instead of along a line (half cycle).
    nodes : array of int, keyword-only
        Nodes to order (the inliers); default all.

    Returns
    -------
    PathResult
        Every node of ``nodes``, in seriation order.

    References
    ----------
    Coifman, Shkolnisky, Sigworth, Singer, "Graph Laplacian tomography from unknown random
    projections", IEEE TIP 2008 (circular ordering from the first non-trivial eigenvectors).
    """
    nodes = _nodes(distances, nodes)
    d_all = np.asarray(distances, dtype=np.float64)
    d = d_all[np.ix_(nodes, nodes)]
    sigma = np.median(d[~np.eye(len(nodes), dtype=bool)])
    w = np.exp(-((d / sigma) ** 2))
    deg = w.sum(axis=1)
    lap = np.eye(len(nodes)) - w / np.sqrt(np.outer(deg, deg))
    vals, vecs = np.linalg.eigh(lap)
    v = vecs / np.sqrt(deg)[:, None]
    if closed:
        key = np.arctan2(v[:, 2], v[:, 1])
    else:
        key = v[:, 1]
    order = [int(x) for x in nodes[np.argsort(key, kind="stable")]]
    return _result(d_all, order, nodes, closed, "spectral_order")


def knn_graph(distances: np.ndarray, k: int = 3) -> np.ndarray:
    """Symmetric k-nearest-neighbour graph (weights = distances, 0 = no edge), with k raised
    until the graph is connected."""
    from scipy.sparse.csgraph import connected_components  # here: SciPy's import is the command line's start-up

    d = np.asarray(distances, dtype=np.float64)
    n = len(d)
    order = np.argsort(d + np.diag(np.full(n, np.inf)), axis=1)
    for kk in range(min(k, n - 1), n):
        w = np.zeros_like(d)
        rows = np.repeat(np.arange(n), kk)
        cols = order[:, :kk].ravel()
        w[rows, cols] = d[rows, cols]
        w = np.maximum(w, w.T)
        if connected_components(w != 0, directed=False)[0] == 1:
            return w
    return d


def shortest_path_order(distances: np.ndarray, a: int, b: int, *, closed: bool,
                        nodes: np.ndarray | None = None, k: int = 3) -> PathResult:
    """Shortest path from a to b in the k-nearest-neighbour graph of the nodes (on the
    complete graph the direct edge is always shortest); for a loop, a second shortest path
    back from b to a through the nodes the first one left.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    a, b : int
        The extremal nodes: the path runs from ``a`` to ``b``.
    closed : bool, keyword-only
        Come back from ``b`` to ``a`` (full cycle).
    nodes : array of int, keyword-only
        Nodes the path may use (the inliers, with ``a`` and ``b``); default all.
    k : int, keyword-only
        Neighbours of each node in the graph (raised until the graph is connected).

    Returns
    -------
    PathResult
        ``a`` first; an open path ends at ``b``.

    Raises
    ------
    ConfigError
        A loop whose way back adds no node (``a`` and ``b`` are neighbours): a closed path
        needs at least 3 nodes.
    """
    from scipy.sparse.csgraph import dijkstra

    d = np.asarray(distances, dtype=np.float64)
    nodes = [int(v) for v in _nodes(distances, nodes)]

    def route(src: int, dst: int, allowed: list[int]) -> list[int]:
        idx = np.array(allowed)
        w = knn_graph(d[np.ix_(idx, idx)], k)
        _, pred = dijkstra(w, directed=False, indices=allowed.index(src), return_predecessors=True)
        out = [allowed.index(dst)]
        while out[-1] != allowed.index(src):
            out.append(int(pred[out[-1]]))
        return [int(idx[i]) for i in out[::-1]]

    there = route(a, b, nodes)
    if closed:
        left = [v for v in nodes if v not in there[1:-1]]
        back = route(b, a, left)
        there = there + back[1:-1]
    return _result(d, there, np.asarray(nodes), closed, "shortest_path_order")


def tour_length(d: np.ndarray, order: list[int], closed: bool) -> float:
    o = np.asarray(order)
    nxt = np.roll(o, -1) if closed else o[1:]
    return float(d[o[: len(nxt)], nxt].sum())


def two_opt(d: np.ndarray, order: list[int], *, closed: bool) -> list[int]:
    """Improve a tour (or an open path with fixed ends) by 2-opt segment reversals."""
    order = list(order)
    n = len(order)
    improved = True
    while improved:
        improved = False
        lo, hi = (1, n) if closed else (1, n - 1)
        for i in range(lo, hi - 1):
            for j in range(i + 1, hi):
                a, b = order[i - 1], order[i]
                c = order[j]
                e = order[(j + 1) % n] if (closed or j + 1 < n) else None
                if e is None:
                    continue
                if d[a, c] + d[b, e] < d[a, b] + d[c, e] - 1e-12:
                    order[i : j + 1] = order[i : j + 1][::-1]
                    improved = True
    return order


def nearest_tour(d: np.ndarray, nodes, a: int, b: int, closed: bool) -> list[int]:
    """Greedy nearest-neighbour order from ``a`` over ``nodes`` (ending at ``b`` when open), then 2-opt."""
    todo = [int(v) for v in nodes if v != a and (closed or v != b)]
    order = [a]
    while todo:
        last = order[-1]
        nxt = min(todo, key=lambda v: d[last, v])
        order.append(nxt)
        todo.remove(nxt)
    if not closed:
        order.append(b)
    return two_opt(d, order, closed=closed)


def tour_order(distances: np.ndarray, a: int, b: int, *, closed: bool,
               nodes: np.ndarray | None = None) -> PathResult:
    """Greedy nearest-neighbour tour from a over every node, then 2-opt.

    For an open path the tour ends at b (b is held back until last).

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    a, b : int
        The extremal nodes: the tour starts at ``a``; an open one ends at ``b``.
    closed : bool, keyword-only
        A closed tour (full cycle) instead of an open path (half cycle).
    nodes : array of int, keyword-only
        Nodes to visit (the inliers, with ``a`` and ``b``); default all.

    Returns
    -------
    PathResult
        Every node of ``nodes``, ``a`` first.
    """
    d = np.asarray(distances, dtype=np.float64)
    nodes = _nodes(distances, nodes)
    return _result(d, nearest_tour(d, nodes, a, b, closed), nodes, closed, "tour_order")


def random_order(distances: np.ndarray, a: int, b: int, *, closed: bool,
                 nodes: np.ndarray | None = None,
                 seed: np.random.Generator | int | None = None) -> PathResult:
    """Every node in random order (an open path keeps a first and b last; a loop has b
    halfway).

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1); only the energy of the result uses them.
    a, b : int
        The extremal nodes.
    closed : bool, keyword-only
        A loop (full cycle) instead of an open path (half cycle).
    nodes : array of int, keyword-only
        Nodes to shuffle (the inliers, with ``a`` and ``b``); default all.
    seed : Generator, int or None, keyword-only
        Seeds the shuffle (``np.random.default_rng(seed)``).

    Returns
    -------
    PathResult
        Every node of ``nodes``, ``a`` first.
    """
    nodes = _nodes(distances, nodes)
    rng = np.random.default_rng(seed)
    rest = [int(v) for v in rng.permutation([v for v in nodes if v not in (a, b)])]
    order = [a] + rest + [b] if not closed else [a] + rest[: len(rest) // 2] + [b] + rest[len(rest) // 2 :]
    return _result(np.asarray(distances, dtype=np.float64), order, nodes, closed, "random_order")
