"""The safe set (Eq. 11), the thinning and the edges (Eq. 12-14) against brute force."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.terrain import PlannerConfig, edge_variability, elevation_variability, safe_set, segment_distances
from zoopraxis.terrain import thin_points


def bumpy_cloud(n=400, seed=0):
    rng = np.random.default_rng(seed)
    xz = rng.uniform(0, 6, size=(n, 2))
    y = 0.3 * np.sin(xz[:, 0]) * np.cos(1.3 * xz[:, 1]) + 0.05 * rng.standard_normal(n)
    y[(np.hypot(xz[:, 0] - 3, xz[:, 1] - 3) < 0.6)] += 1.5  # a rock
    return np.column_stack([xz[:, 0], y, xz[:, 1]])


def test_eq11_against_a_loop():
    p = bumpy_cloud()
    la, c1, c2 = 1.0, 1.5, 0.25
    ref = np.empty(len(p))
    for i in range(len(p)):
        near = [j for j in range(len(p)) if np.linalg.norm(p[i, [0, 2]] - p[j, [0, 2]]) < c1 * la]
        ref[i] = np.mean([abs(p[i, 1] - p[j, 1]) for j in near])
    e = elevation_variability(p, c1 * la)
    assert np.allclose(e, ref, rtol=0, atol=1e-12)
    safe, e2 = safe_set(p, la, c1=c1, c2=c2)
    assert np.array_equal(safe, ref < c2 * la) and np.allclose(e2, ref)
    assert 0 < safe.sum() < len(p)  # the rock is unsafe, some flat ground is safe


def test_eq12_13_against_a_loop():
    p = bumpy_cloud(300, seed=3)
    rng = np.random.default_rng(1)
    i, j = rng.integers(0, len(p), 40), rng.integers(0, len(p), 40)
    w, ym, cnt = edge_variability(p, i, j, 0.8)
    for k in range(40):
        a, b = p[i[k], [0, 2]], p[j[k], [0, 2]]
        d = []
        for q in p[:, [0, 2]]:  # D(p, ab) by projection, clamped
            ab = b - a
            t = 0.0 if not ab.any() else np.clip(np.dot(q - a, ab) / np.dot(ab, ab), 0, 1)
            d.append(np.linalg.norm(q - (a + t * ab)))
        near = np.array(d) < 0.8
        assert cnt[k] == near.sum()
        assert ym[k] == pytest.approx(p[near, 1].max(), abs=1e-12)
        assert w[k] == pytest.approx(np.sum(np.abs(p[near, 1] - p[near, 1].max())), abs=1e-9)


def test_segment_distance_cases():
    a = np.array([[0.0, 0, 0]] * 3)
    b = np.array([[2.0, 0, 0]] * 3)
    p = np.array([[1.0, 1, 0], [-1.0, 0, 0], [3.0, 0, 4]])
    assert np.allclose(segment_distances(p, a, b), [1.0, 1.0, np.hypot(1, 4)])


@pytest.mark.parametrize("radius", [0.2, 0.5, 1.3])
def test_thinning_leaves_no_close_pair(radius):
    rng = np.random.default_rng(2)
    xz = rng.uniform(0, 10, size=(3000, 2))
    order = rng.permutation(len(xz))
    keep = thin_points(xz, radius, order=order)
    d = np.linalg.norm(xz[keep, None] - xz[None, keep], axis=-1)
    np.fill_diagonal(d, np.inf)
    assert d.min() >= radius
    assert np.array_equal(keep, thin_points(xz, radius, order=order))  # deterministic
    # every point lies within 2 * radius of a kept one
    far = np.linalg.norm(xz[:, None] - xz[None, keep], axis=-1).min(axis=1)
    assert far.max() < 2 * radius


@pytest.mark.parametrize("kw", [{"c1": 2.0}, {"c1": 1.0}, {"c2": 0.5}, {"c2": 0.0}, {"thin": 0.0},
                                {"edge_radius": 0.4}, {"length_weight": -1.0}, {"c3": 0.0}])
def test_config_refuses_out_of_range(kw):
    with pytest.raises(ConfigError):
        PlannerConfig(**kw)
