import networkx as nx
import numpy as np
import pytest
from scipy.stats import multivariate_normal

from zoopraxis.extract._cuts import choose_cut
from zoopraxis.extract._graphcut import (HARD, OFFSETS, ColourModel, Cut, Palette, colour_cut, colour_cuts,
                                        edge_weights, min_cut)


def _energy(weights, cost_fg, cost_bg, fg):
    e = np.where(fg, cost_fg, cost_bg).sum()
    h, w = fg.shape
    for (dr, dc), wgt in weights.items():
        for r in range(h):
            for c in range(w):
                r2, c2 = r + dr, c + dc
                if 0 <= r2 < h and 0 <= c2 < w and fg[r, c] != fg[r2, c2]:
                    e += wgt[r, c]
    return e


def _random_grid(rng, h, w):
    cost_fg, cost_bg = rng.uniform(0, 5, (h, w)), rng.uniform(0, 5, (h, w))
    weights = {o: rng.uniform(0, 2, (h, w)) for o in OFFSETS}
    for (dr, dc), wgt in weights.items():  # no edges leaving the grid
        if dr:
            wgt[h - dr:, :] = 0
        if dc > 0:
            wgt[:, w - dc:] = 0
        if dc < 0:
            wgt[:, :-dc] = 0
    return weights, cost_fg, cost_bg


def _networkx_cut(weights, cost_fg, cost_bg):
    h, w = cost_fg.shape
    g = nx.DiGraph()
    for r in range(h):
        for c in range(w):
            g.add_edge("s", (r, c), capacity=cost_bg[r, c])
            g.add_edge((r, c), "t", capacity=cost_fg[r, c])
    for (dr, dc), wgt in weights.items():
        for r in range(h):
            for c in range(w):
                if wgt[r, c] > 0:
                    for a, b in (((r, c), (r + dr, c + dc)), ((r + dr, c + dc), (r, c))):
                        cap = g.edges[a, b]["capacity"] if g.has_edge(a, b) else 0.0
                        g.add_edge(a, b, capacity=cap + wgt[r, c])
    value, (source_side, _) = nx.minimum_cut(g, "s", "t")
    return value, source_side


def test_min_cut_matches_networkx_on_random_grids():
    """The grid min-cut against networkx's minimum_cut on the same s-t graph (1e-6)."""
    rng = np.random.default_rng(0)
    for trial in range(5):
        weights, cost_fg, cost_bg = _random_grid(rng, 6, 7)
        fg, energy = min_cut(weights, cost_fg, cost_bg)
        ref, _ = _networkx_cut(weights, cost_fg, cost_bg)
        assert energy == pytest.approx(ref, abs=1e-6)
        assert _energy(weights, cost_fg, cost_bg, fg) == pytest.approx(ref, abs=1e-6)


def test_forced_pixels_left_out_of_the_graph_change_nothing():
    """Pixels forced to a label (a HARD cost: the context outside the box, strokes) are not
    nodes of the graph; the cut and its energy are still the whole grid's (networkx)."""
    rng = np.random.default_rng(1)
    for trial in range(5):
        weights, cost_fg, cost_bg = _random_grid(rng, 8, 9)
        outside = np.ones((8, 9), bool)
        outside[2:6, 2:7] = False
        cost_fg[outside] = HARD  # forced background, paying its (random) background cost
        stroke = (rng.uniform(size=(8, 9)) < 0.15) & ~outside
        cost_bg[stroke] = HARD  # forced foreground
        cost_fg[stroke] = rng.uniform(0, 1, stroke.sum())
        fg, energy = min_cut(weights, cost_fg, cost_bg)
        # (networkx's own partition is not always a minimum with capacities of 1e9: compare
        # the value of its cut with the energy of ours)
        ref, _ = _networkx_cut(weights, cost_fg, cost_bg)
        assert energy == pytest.approx(ref, rel=1e-12, abs=1e-6)
        assert _energy(weights, cost_fg, cost_bg, fg) == pytest.approx(ref, abs=1e-6)
        assert not (fg & outside).any() and fg[stroke].all()


def test_colour_model_density_is_scipys():
    rng = np.random.default_rng(1)
    x = rng.multivariate_normal([100, 120, 140], [[40, 5, 0], [5, 30, 2], [0, 2, 20]], 2000)
    m = ColourModel.from_pixels(x, 1)
    ref = multivariate_normal(x.mean(0), np.cov(x.T) + np.eye(3)).logpdf(x[:50])
    assert m.log_likelihood(x[:50]) == pytest.approx(ref, abs=1e-9)
    two = ColourModel.from_pixels(np.vstack([x, x + 100]), 2)
    assert sorted(two.mean[:, 0].round(-1)) == [100, 200]
    assert np.exp(two.log_weight).sum() == pytest.approx(1.0)


def test_palette_costs_are_close_to_per_pixel_costs():
    rng = np.random.default_rng(2)
    x = np.clip(rng.normal(128, 25, (5000, 3)), 0, 255).round()
    m = ColourModel.from_pixels(x, 3)
    pal = Palette(x)
    assert len(pal.colours) < len(x)
    exact = -m.log_likelihood(x)
    err = np.abs(pal.cost(m) - exact)
    # bins of 8 levels against Gaussians of spread ~25: small in the bulk, < 1 nat in the tails
    assert np.median(err) < 0.05 and err.max() < 1.0


def test_edge_weights_follow_contrast():
    img = np.zeros((10, 10, 3))
    img[:, 5:] = 200
    w = edge_weights(img, 10.0)
    right = w[(0, 1)]
    assert right[0, 2] == pytest.approx(10.0) and right[0, 4] < 0.01 * right[0, 2]  # across the edge
    assert (right[:, 9] == 0).all() and (w[(1, 0)][9] == 0).all()


def test_colour_cut_and_the_background_start():
    """A loose box half full of a ground colour that also lies outside it: leaving the
    background-like half of the box out of the first model gets the animal, and the choice
    between starts takes it."""
    rng = np.random.default_rng(3)
    h, w = 120, 160
    img = rng.normal([90, 140, 60], 6, (h, w, 3))       # green field
    img[70:, :] = rng.normal([150, 130, 110], 6, (50, w, 3))  # a band of ground
    rr, cc = np.mgrid[:h, :w]
    animal = ((cc - 80) / 30) ** 2 + ((rr - 60) / 22) ** 2 <= 1
    img[animal] = rng.normal([60, 40, 30], 6, (animal.sum(), 3))
    img = np.clip(img, 0, 255)
    inside = np.zeros((h, w), bool)
    inside[30:110, 40:121] = True
    none = np.zeros((h, w), bool)
    runs = [colour_cut(img, inside, none, none, smoothness=20, iterations=4, init_quantile=q) for q in (0.0, 0.5)]
    iou = [(r.mask & animal).sum() / (r.mask | animal).sum() for r in runs]
    assert iou[1] > 0.95 and runs[1].margin > 1.0
    best = runs[choose_cut(img, inside, runs)].mask
    assert (best & animal).sum() / (best | animal).sum() > 0.95
    assert not best[~inside].any()
    # a collapsed cut is never chosen over a real one
    empty = Cut(np.zeros((h, w), bool), 0.0, 0.0)
    assert choose_cut(img, inside, [empty, runs[1]]) == 1
    # several starts at once share their first models and edge contrasts: the same cuts
    starts = ((0.0, 20.0), (0.5, 20.0), (0.5, 35.0))
    shared = colour_cuts(img, inside, starts, iterations=4)
    for (q, lam), cut in zip(starts, shared):
        one = colour_cut(img, inside, none, none, smoothness=lam, iterations=4, init_quantile=q)
        assert np.array_equal(cut.mask, one.mask)
        assert cut.energy == pytest.approx(one.energy, rel=1e-12) and cut.margin == pytest.approx(one.margin, rel=1e-12)


def test_choose_cut_takes_the_outline_on_the_edges():
    """Of two cuts of a disc, the one whose outline lies on the disc's edge wins over one
    that takes a ring of the ground with it (its outline lies on flat ground), whatever
    their colour margins say."""
    rng = np.random.default_rng(4)
    h, w = 80, 80
    rr, cc = np.mgrid[:h, :w]
    disc = (cc - 40) ** 2 + (rr - 40) ** 2 <= 20**2
    img = np.clip(rng.normal(100, 3, (h, w, 3)) + 80 * disc[..., None], 0, 255)
    inside = np.zeros((h, w), bool)
    inside[10:71, 10:71] = True
    loose = (cc - 40) ** 2 + (rr - 40) ** 2 <= 26**2
    runs = [Cut(loose, 0.0, 1000.0), Cut(disc, 0.0, 0.01)]  # margins would pick the loose one
    assert choose_cut(img, inside, runs) == 1
