import itertools

import numpy as np
import pytest
from conftest import disk

from zoopraxis.shape import (
    AuxiliaryContour,
    build_shape,
    correspondences,
    describe,
    distance_matrix,
    mask_contour,
    snapshot_distance,
)
from zoopraxis.shape._matching import chi2_costs


def _blob(seed, n=60):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 20 + sum(rng.normal(0, 2.5) * np.cos(k * t + rng.uniform(0, 6)) for k in range(2, 6))
    return np.column_stack([50 + r * np.cos(t), 50 + r * np.sin(t)])


@pytest.mark.parametrize("metric", ["hellinger", "euclidean"])
def test_batched_matrix_equals_pairwise_eq1(metric):
    descs = [describe(build_shape(_blob(s))) for s in range(6)]
    d = distance_matrix(descs, metric=metric)
    ref = np.array([[snapshot_distance(a, b, metric=metric) for b in descs] for a in descs])
    np.fill_diagonal(ref, 0)
    assert np.allclose(d, ref, atol=1e-9)
    assert np.allclose(d, d.T) and (np.diag(d) == 0).all()


def test_eq1_by_hand():
    a, b = describe(build_shape(_blob(0))), describe(build_shape(_blob(1)))
    cost = np.linalg.norm(a.histograms[:, None] - b.histograms[None], axis=2)
    assert snapshot_distance(a, b, metric="euclidean", trim=0) == pytest.approx(
        cost.min(1).mean() + cost.min(0).mean(), abs=1e-12)
    root = np.linalg.norm(np.sqrt(a.histograms)[:, None] - np.sqrt(b.histograms)[None], axis=2)
    assert snapshot_distance(a, b, trim=0) == pytest.approx(root.min(1).mean() + root.min(0).mean(), abs=1e-9)
    # trimmed: the 30% best-matched points of each side (18 of 60) left out of its mean
    rows, cols = np.sort(root.min(1)), np.sort(root.min(0))
    assert snapshot_distance(a, b) == pytest.approx(rows[18:].mean() + cols[18:].mean(), abs=1e-9)
    num = (a.histograms[:, None] - b.histograms[None]) ** 2
    den = a.histograms[:, None] + b.histograms[None]
    chi = 0.5 * (num / np.where(den > 0, den, 1.0)).sum(axis=2)
    assert snapshot_distance(a, b, metric="chi2", trim=0) == pytest.approx(chi.min(1).mean() + chi.min(0).mean())


def test_labels_and_uneven_sizes_in_batch():
    shapes = []
    for s in range(5):
        xy = _blob(s, n=50 + 5 * s)
        aux = [AuxiliaryContour("left", xy[[3, 20]] * 0.9 + 5)] if s % 2 else []
        if s == 4:
            aux.append(AuxiliaryContour("right", xy[[30, 40]] * 0.9 + 5))
        shapes.append(describe(build_shape(xy, aux)))
    d = distance_matrix(shapes)
    ref = np.array([[snapshot_distance(a, b) for b in shapes] for a in shapes])
    np.fill_diagonal(ref, 0)
    assert np.allclose(d, ref, atol=1e-9)
    cross = distance_matrix(shapes[:2], shapes[2:])
    assert np.allclose(cross, ref[:2, 2:], atol=1e-9)


def test_labels_restrict_matching():
    xy = _blob(3)
    left = AuxiliaryContour("left", [[40, 45], [40, 60]])
    right = AuxiliaryContour("right", [[60, 45], [60, 60]])
    a = describe(build_shape(xy, [left, right]))
    swapped = describe(build_shape(xy, [AuxiliaryContour("left", right.xy), AuxiliaryContour("right", left.xy)]))
    same = describe(build_shape(xy, [left, right]))
    assert snapshot_distance(a, same) == pytest.approx(0, abs=1e-8)
    assert snapshot_distance(a, swapped) > 0.05
    c = correspondences(a, swapped)
    la = np.array(a.shape.point_labels())[c.index_a]
    lb = np.array(swapped.shape.point_labels())[c.index_b]
    assert (la == lb).all()


def test_assignment_is_optimal_by_brute_force():
    rng = np.random.default_rng(0)
    a = describe(build_shape(_blob(0, n=7)))
    b = describe(build_shape(_blob(1, n=7)))
    cost = chi2_costs(a.histograms, b.histograms)
    best = min(sum(cost[i, p[i]] for i in range(7)) for p in itertools.permutations(range(7)))
    c = correspondences(a, b)
    assert c.cost.sum() == pytest.approx(best, abs=1e-12)
    assert sorted(c.index_b) == list(range(7)) and rng is not None


def test_cyclic_correspondence_recovers_shift():
    xy = _blob(5, n=80)
    a = describe(build_shape(xy))
    b = describe(build_shape(np.roll(xy, -17, axis=0)))
    c = correspondences(a, b, pairing="cyclic")
    assert ((c.index_b - c.index_a) % 80 == 63).all()
    assert c.mean_cost == pytest.approx(0, abs=1e-12)


def test_self_match_is_identity():
    d = describe(build_shape(mask_contour(disk(radius=22), n_points=60)))
    c = correspondences(d, d)
    assert c.mean_cost == pytest.approx(0, abs=1e-12)


def test_ordered_correspondences_keep_contour_order():
    """The monotone alignment pairs every outline point once, in contour order; a shape with
    itself pairs every point with itself."""
    rr, cc = np.mgrid[:120, :160]
    body = ((cc - 80) / 50) ** 2 + ((rr - 50) / 22) ** 2 <= 1
    a = body | ((cc > 50) & (cc < 58) & (rr > 50) & (rr < 100))   # one leg
    b = body | ((cc > 62) & (cc < 70) & (rr > 50) & (rr < 110))   # the leg moved and longer
    da, db = (describe(build_shape(mask_contour(m, n_points=80))) for m in (a, b))
    same = correspondences(da, da, pairing="ordered")
    assert (same.index_a == same.index_b).all()
    pairs = correspondences(da, db, pairing="ordered")
    assert len(pairs.index_a) == 80 and (pairs.index_a == np.arange(80)).all()
    steps = np.diff(np.r_[pairs.index_b, pairs.index_b[0] + 80]) % 80
    assert (steps <= 80 // 8 + 1).all() and steps.sum() == 80  # monotone around the outline once
    cyclic = correspondences(da, db, pairing="cyclic")
    assert pairs.mean_cost <= cyclic.mean_cost + 1e-12


def _roots_before_minima(descs, trim=0.3):
    """Eq. 1 as the batched matrix first computed it: every distance's square root taken
    before the minima (the reference for the same bits)."""
    from zoopraxis.shape._matching import _padded, _trimmed_mean

    f, _, valid, _ = _padded(descs, np.float64, True)
    n, m, nb = f.shape
    sq = (f * f).sum(-1)
    out = np.empty((n, n))
    for k in range(n):
        g = (f[k] @ f.reshape(n * m, nb).T).reshape(1, m, n, m)
        d = np.sqrt(np.maximum(sq[k, :, None, None] + sq[None, None] - 2.0 * g, 0.0))
        d_rows = np.where(valid[None, None], d, np.inf)
        d_cols = np.where(valid[k][None, :, None, None], d, np.inf)
        out[k] = (_trimmed_mean(d_rows.min(axis=3), valid[k][None, :, None], 1, trim)
                  + _trimmed_mean(d_cols.min(axis=1), valid[None], 2, trim))
    out = 0.5 * (out + out.T)
    np.fill_diagonal(out, 0.0)
    return out


@pytest.mark.parametrize("block_bytes", [4 * 2**20, 1])  # one block; one snapshot a block, pairs mirrored
@pytest.mark.parametrize("sizes", [(60,) * 7, (50, 55, 60, 65, 70, 52, 58)])
def test_matrix_bits_unchanged_by_roots_after_minima_and_mirroring(sizes, block_bytes):
    # the square root is monotone, so taking it after the minima gives the same bits, and so
    # does taking a pair's minima from the other side: the orders annealed from these
    # distances cannot move by round-off (issue 19)
    descs = [describe(build_shape(_blob(s, n=n))) for s, n in enumerate(sizes)]
    got, ref = distance_matrix(descs, max_block_bytes=block_bytes), _roots_before_minima(descs)
    assert np.array_equal(got, ref), np.abs(got - ref).max()
    assert not np.allclose(ref, 0)  # a real matrix, not all zeros on both sides


def test_mirrored_pairs_with_labels_are_the_same_bits(monkeypatch):
    import zoopraxis.shape._matching as matching

    shapes = []
    for s in range(6):
        xy = _blob(s, n=50 + 5 * s)
        aux = [AuxiliaryContour("left", xy[[3, 20]] * 0.9 + 5)] if s % 2 else []
        if s == 4:
            aux.append(AuxiliaryContour("right", xy[[30, 40]] * 0.9 + 5))
        shapes.append(describe(build_shape(xy, aux)))
    seen = []
    root = matching._root
    monkeypatch.setattr(matching, "_root", lambda d2: seen.append(d2.shape) or root(d2))
    mirrored = distance_matrix(shapes, max_block_bytes=1)
    m = max(len(d.histograms) for d in shapes)  # points, padded to the most
    assert (1, m, 2) in seen and (1, m, 6) in seen  # the fifth snapshot compared with itself and the last only
    monkeypatch.setattr(matching, "_MIRROR_BYTES", 0)  # every pair compared from both sides
    full = distance_matrix(shapes, max_block_bytes=1)
    assert np.array_equal(mirrored, full) and np.array_equal(mirrored, distance_matrix(shapes))
    ref = np.array([[snapshot_distance(a, b) for b in shapes] for a in shapes])
    np.fill_diagonal(ref, 0)
    assert np.allclose(mirrored, ref, atol=1e-9)
