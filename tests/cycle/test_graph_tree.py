import networkx as nx
import numpy as np
import pytest

from zoopraxis.cycle import extremal_pair, find_outliers, motion_sequence, spanning_tree


def _dist(n, seed, dim=2):
    x = np.random.default_rng(seed).random((n, dim))
    return np.linalg.norm(x[:, None] - x[None], axis=2)


def test_outlier_rule():
    rng = np.random.default_rng(0)
    x = np.vstack([rng.normal(0, 1, (20, 2)), [[25.0, 25.0]]])
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    out = find_outliers(d, c=2.0)
    assert out.tolist() == [False] * 20 + [True]
    off = d[~np.eye(21, dtype=bool)]
    nearest = np.where(np.eye(21, dtype=bool), np.inf, d).min(1)
    assert (out == (nearest > off.mean() + 2 * off.std())).all()


def test_extremes_skip_outliers():
    d = _dist(8, 1)
    inl = np.ones(8, bool)
    i, j = extremal_pair(d, inliers=inl)
    assert d[i, j] == d.max()
    inl[i] = False
    k, m = extremal_pair(d, inliers=inl)
    assert i not in (k, m)


def test_identical_snapshots_refused():
    with pytest.raises(ValueError, match="identical"):
        extremal_pair(np.zeros((4, 4)))


def test_spanning_tree_is_prim_from_the_path():
    """Same total weight as networkx's minimum spanning tree with the path contracted."""
    d = _dist(15, 3)
    path = [0, 4, 7, 2]
    parent = spanning_tree(d, path)
    assert set(parent) == set(range(15)) - set(path)
    g = nx.Graph()
    rest = [v for v in range(15) if v not in path]
    for v in rest:
        g.add_edge("P", v, weight=d[v, path].min())
        for u in rest:
            if u < v:
                g.add_edge(u, v, weight=d[u, v])
    ref = nx.minimum_spanning_tree(g).size(weight="weight")
    assert sum(d[c, p] for c, p in parent.items()) == pytest.approx(ref)
    # every node reaches the path
    for v in rest:
        seen = set()
        while v not in path:
            assert v not in seen
            seen.add(v)
            v = parent[v]


def test_motion_sequences():
    parent = {9: 8, 8: 2}
    half = motion_sequence(9, [0, 1, 2, 3], parent, closed=False)
    assert half.lead_in == (9, 8)
    assert half.loop == (2, 3, 2, 1, 0, 1)
    full = motion_sequence(9, [0, 1, 2, 3], parent, closed=True)
    assert full.loop == (2, 3, 0, 1)
    on = motion_sequence(0, [0, 1, 2], {}, closed=False)
    assert on.lead_in == () and on.loop == (0, 1, 2, 1)
