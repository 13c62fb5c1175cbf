import numpy as np
import pytest

from zoopraxis.cycle import path_energy
from zoopraxis.cycle._kernels import path_energy_kernel


def _dist(n, seed):
    x = np.random.default_rng(seed).random((n, 3))
    return np.linalg.norm(x[:, None] - x[None], axis=2)


def test_energy_by_hand():
    d = np.array([[0, 1, 2, 4], [1, 0, 1, 3], [2, 1, 0, 2], [4, 3, 2, 0]], float)
    e = path_energy(d, [0, 1, 2, 3], closed=False)
    adj = np.array([1, 1, 2]) / 4
    pairs = np.array([1, 2, 4, 1, 3, 2]) / 4
    assert e.local == pytest.approx(adj.mean())
    assert e.uniformity == pytest.approx(adj.var())
    assert e.distinction == pytest.approx(pairs.mean())
    assert e.total == pytest.approx(adj.mean() + 2.5 * adj.var() + 0.5 * (1 - pairs.mean()))
    closed = path_energy(d, [0, 1, 2, 3], closed=True)
    adj = np.array([1, 1, 2, 4]) / 4
    assert closed.local == pytest.approx(adj.mean())


@pytest.mark.parametrize("closed", [False, True])
def test_kernel_matches_reference(closed):
    d = _dist(9, 0)
    rng = np.random.default_rng(1)
    for _ in range(20):
        p = rng.permutation(9)[: rng.integers(3, 10)]
        ref = path_energy(d, p, closed=closed).total
        assert path_energy_kernel(d / d.max(), p.astype(np.int64), closed, 2.5, 0.5) == pytest.approx(ref)


def test_invalid_paths_refused():
    d = _dist(5, 0)
    with pytest.raises(ValueError, match="distinct"):
        path_energy(d, [0, 1, 1], closed=False)
    with pytest.raises(ValueError, match="at least 3"):
        path_energy(d, [0, 1], closed=True)
