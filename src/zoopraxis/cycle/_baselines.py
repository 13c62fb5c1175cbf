"""Baselines the motion-path search is compared against.

Each takes a distance matrix, the node indices it may use and (for paths) the extremal
nodes, and returns node indices in motion order. Conventions as in :mod:`zoopraxis.cycle`.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.csgraph import connected_components, dijkstra


def spectral_order(distances: np.ndarray, nodes, *, closed: bool) -> list[int]:
    """Spectral seriation: the angle of each node in the plane of the Laplacian's 2nd and 3rd
    eigenvectors (circular, for loops) or the Fiedler vector (linear, for open paths).

    Affinities ``exp(-(D / sigma)^2)`` with sigma the median distance; normalised Laplacian.

    References
    ----------
    Coifman, Shkolnisky, Sigworth, Singer, "Graph Laplacian tomography from unknown random
    projections", IEEE TIP 2008 (circular ordering from the first non-trivial eigenvectors).
    """
    nodes = np.asarray(nodes)
    d = np.asarray(distances, dtype=np.float64)[np.ix_(nodes, nodes)]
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
    return [int(x) for x in nodes[np.argsort(key, kind="stable")]]


def knn_graph(distances: np.ndarray, k: int = 3) -> np.ndarray:
    """Symmetric k-nearest-neighbour graph (weights = distances, 0 = no edge), with k raised
    until the graph is connected."""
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


def shortest_path_order(distances: np.ndarray, nodes, a: int, b: int, *, closed: bool, k: int = 3) -> list[int]:
    """Shortest path from a to b in the k-nearest-neighbour graph of the nodes (on the
    complete graph the direct edge is always shortest); for a loop, a second shortest path
    back from b to a through the nodes the first one left."""
    d = np.asarray(distances, dtype=np.float64)
    nodes = [int(v) for v in nodes]

    def route(src: int, dst: int, allowed: list[int]) -> list[int]:
        idx = np.array(allowed)
        w = knn_graph(d[np.ix_(idx, idx)], k)
        _, pred = dijkstra(w, directed=False, indices=allowed.index(src), return_predecessors=True)
        out = [allowed.index(dst)]
        while out[-1] != allowed.index(src):
            out.append(int(pred[out[-1]]))
        return [int(idx[i]) for i in out[::-1]]

    there = route(a, b, nodes)
    if not closed:
        return there
    left = [v for v in nodes if v not in there[1:-1]]
    back = route(b, a, left)
    return there + back[1:-1]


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


def tour_order(distances: np.ndarray, nodes, a: int, b: int, *, closed: bool) -> list[int]:
    """Greedy nearest-neighbour tour from a over every node, then 2-opt.

    For an open path the tour ends at b (b is held back until last)."""
    d = np.asarray(distances, dtype=np.float64)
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


def random_order(nodes, a: int, b: int, *, closed: bool, rng=None) -> list[int]:
    """Every node in random order (an open path keeps a first and b last)."""
    rng = np.random.default_rng(rng)
    rest = [int(v) for v in rng.permutation([v for v in nodes if v not in (a, b)])]
    return [a] + rest + [b] if not closed else [a] + rest[: len(rest) // 2] + [b] + rest[len(rest) // 2 :]
