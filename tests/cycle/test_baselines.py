import networkx as nx
import numpy as np

from zoopraxis.cycle import shortest_path_order, spectral_order, tour_order
from zoopraxis.cycle._baselines import tour_length, knn_graph


def _circle(n, seed=0):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    perm = rng.permutation(n)
    x = np.column_stack([np.cos(t), np.sin(t)])[perm]
    return np.linalg.norm(x[:, None] - x[None], axis=2), perm


def _is_cyclic_order(order, truth_rank):
    r = np.array([truth_rank[v] for v in order])
    steps = np.diff(np.concatenate([r, r[:1]])) % len(r)
    return (steps == 1).all() or (steps == len(r) - 1).all()


def test_spectral_and_tour_recover_a_circle():
    d, rank = _circle(20)
    nodes = np.arange(20)
    a, b = np.unravel_index(d.argmax(), d.shape)
    assert _is_cyclic_order(spectral_order(d, closed=True, nodes=nodes).path, rank)
    assert _is_cyclic_order(tour_order(d, a, b, closed=True, nodes=nodes).path, rank)


def test_shortest_path_matches_networkx():
    d, _ = _circle(12, seed=1)
    a, b = 0, 5
    w = knn_graph(d, 3)
    g = nx.Graph()
    for i in range(12):
        for j in range(i + 1, 12):
            if w[i, j] > 0:
                g.add_edge(i, j, weight=w[i, j])
    ref = nx.shortest_path(g, a, b, weight="weight")
    assert list(shortest_path_order(d, a, b, closed=False, nodes=range(12)).path) == ref
    loop = shortest_path_order(d, a, b, closed=True, nodes=range(12)).path
    assert loop[0] == a and b in loop and len(set(loop)) == len(loop)


def _no_improving_move(d, order, closed):
    n = len(order)
    for i in range(1, n - (0 if closed else 1) - 1):
        for j in range(i + 1, n - (0 if closed else 1)):
            a, b, c, e = order[i - 1], order[i], order[j], order[(j + 1) % n]
            if d[a, c] + d[b, e] < d[a, b] + d[c, e] - 1e-9:
                return False
    return True


def test_two_opt_never_lengthens_the_tour_it_was_given_and_open_paths_keep_ends(monkeypatch):
    import zoopraxis.cycle._baselines as baselines

    given = []
    real = baselines.two_opt

    def spy(d, order, *, closed):
        given.append(list(order))
        return real(d, order, closed=closed)

    monkeypatch.setattr(baselines, "two_opt", spy)
    shorter = 0
    for seed in range(12):
        x = np.random.default_rng(seed).random((15, 2))
        d = np.linalg.norm(x[:, None] - x[None], axis=2)
        for closed in (False, True):
            given.clear()
            order = list(tour_order(d, 2, 9, closed=closed, nodes=range(15)).path)
            (before,) = given  # the nearest-neighbour tour, before 2-opt
            assert sorted(order) == sorted(before) == list(range(15)) and order[0] == before[0] == 2
            if not closed:
                assert order[-1] == before[-1] == 9
            assert tour_length(d, order, closed) <= tour_length(d, before, closed) + 1e-12
            shorter += tour_length(d, order, closed) < tour_length(d, before, closed) - 1e-9
            assert _no_improving_move(d, order, closed)  # 2-opt ran to its end
    assert shorter >= 12  # and it does shorten most nearest-neighbour tours of random points


def test_knn_graph_is_connected_and_symmetric():
    d, _ = _circle(15, seed=2)
    w = knn_graph(d, 1)
    assert (w == w.T).all()
    assert nx.is_connected(nx.from_numpy_array(w))
