"""polish_kernel (steepest descent over every move) against a plain-Python descent that
recomputes Eq. 5 in full (zoopraxis.cycle.path_energy) for every candidate."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.cycle import path_energy
from zoopraxis.cycle._kernels import polish_kernel

LAM1, LAM2 = 2.5, 0.5


def _moves(path: list[int], pool: list[int], b: int, closed: bool, lmin: int):
    length = len(path)
    lo, hi = 1, (length - 1 if closed else length - 2)
    if length > lmin:
        for q in range(lo, hi + 1):
            if path[q] != b:
                yield path[:q] + path[q + 1:]
    for v in pool:
        if v in path:
            continue
        for q in range(1, hi + 2):
            yield path[:q] + [v] + path[q:]
        for q in range(lo, hi + 1):
            if path[q] != b:
                yield path[:q] + [v] + path[q + 1:]
    for i0 in range(lo, hi + 1):
        for j0 in range(i0 + 1, hi + 1):
            swap = list(path)
            swap[i0], swap[j0] = path[j0], path[i0]
            yield swap
            yield path[:i0] + path[i0:j0 + 1][::-1] + path[j0 + 1:]
            yield path[:i0] + path[i0 + 1:j0 + 1] + [path[i0]] + path[j0 + 1:]
            yield path[:i0] + [path[j0]] + path[i0:j0] + path[j0 + 1:]


def _descent(d, path, pool, b, closed, lmin):
    def energy(p):
        return path_energy(d, tuple(p), closed=closed, lambda1=LAM1, lambda2=LAM2, scale=1.0).total

    e = energy(path)
    while True:
        best = min(_moves(path, pool, b, closed, lmin), key=energy, default=None)
        if best is None or energy(best) >= e - 1e-12:
            return path, e
        path, e = best, energy(best)


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("seed", range(6))
def test_polish_reaches_the_plain_descents_optimum(seed, closed):
    rng = np.random.default_rng(seed)
    n = 9
    xy = rng.random((n, 2))
    d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
    d /= d.max()
    a, b = 0, n - 1
    middle = [int(v) for v in rng.permutation(np.arange(1, n - 1))[: int(rng.integers(1, n - 2))]]
    start = [a, *middle] + ([] if closed else [b]) if not closed else [a, *middle[:1], b, *middle[1:]]
    pool = [a, b, *range(1, n - 1)]
    lmin = 3 if closed else 2
    want_path, want_e = _descent(d, start, pool, b, closed, lmin)
    got_path, got_e = polish_kernel(d, np.array(start, np.int64), np.array(pool, np.int64), b, closed, lmin,
                                    LAM1, LAM2)
    assert list(got_path) == want_path
    assert got_e == pytest.approx(want_e, abs=1e-12)
