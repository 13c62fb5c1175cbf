import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from zoopraxis.cycle import AnnealSchedule, anneal_path, exact_path, path_energy


def _graph(rng, n):
    x = rng.random((n, rng.integers(2, 5)))
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    a, b = np.unravel_index(np.argmax(d), d.shape)
    return d, int(a), int(b)


def _brute_force(d, a, b, closed):
    others = [v for v in range(len(d)) if v not in (a, b)]
    best = np.inf
    for k in range(len(others) + 1):
        for sub in itertools.permutations(others, k):
            if closed:
                for pos in range(1, k + 1 + 1):
                    p = [a, *sub[: pos - 1], b, *sub[pos - 1 :]]
                    if len(p) >= 3:
                        best = min(best, path_energy(d, p, closed=True).total)
            else:
                best = min(best, path_energy(d, [a, *sub, b], closed=False).total)
    return best


@pytest.mark.parametrize("closed", [False, True])
def test_exact_search_equals_brute_force(closed):
    rng = np.random.default_rng(7)
    for _ in range(3):
        d, a, b = _graph(rng, 6)
        assert exact_path(d, a, b, closed=closed).energy.total == pytest.approx(
            _brute_force(d, a, b, closed), abs=1e-12
        )


def test_annealing_reaches_the_exact_optimum():
    """The issue's bar: at least 99 of 100 random graphs with N <= 11."""
    rng = np.random.default_rng(2024)
    hits = 0
    for trial in range(100):
        n = int(rng.integers(5, 12))
        d, a, b = _graph(rng, n)
        closed = bool(trial % 2)
        exact = exact_path(d, a, b, closed=closed)
        found = anneal_path(d, a, b, closed=closed, seed=trial)
        hits += found.energy.total <= exact.energy.total + 1e-9
        assert found.energy.total >= exact.energy.total - 1e-9  # exact is a true lower bound
    assert hits >= 99


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(4, 14), closed=st.booleans())
def test_annealed_path_is_a_valid_path(seed, n, closed):
    rng = np.random.default_rng(seed)
    d, a, b = _graph(rng, n)
    allowed = np.flatnonzero(rng.random(n) < 0.8)
    allowed = np.union1d(allowed, [a, b])
    if len(allowed) < 3:
        allowed = np.arange(n)
    r = anneal_path(d, a, b, closed=closed, nodes=allowed, seed=seed,
                    schedule=AnnealSchedule(k=50, factor=0.8, restarts=2))
    p = list(r.path)
    assert len(set(p)) == len(p)
    assert set(p) <= set(allowed.tolist())
    assert p[0] == a
    if closed:
        assert b in p and len(p) >= 3
    else:
        assert p[-1] == b and len(p) >= 2
    assert r.energy.total == pytest.approx(path_energy(d, p, closed=closed, scale=d[np.ix_(allowed, allowed)].max()).total)


def test_seeded_and_reports_convergence():
    d, a, b = _graph(np.random.default_rng(3), 10)
    r1 = anneal_path(d, a, b, closed=True, seed=5)
    r2 = anneal_path(d, a, b, closed=True, seed=5)
    assert r1 == r2
    one = anneal_path(d, a, b, closed=True, seed=5, schedule=AnnealSchedule(restarts=1))
    assert one.converged is False and one.restarts_agreeing == 1


def test_paper_schedule_reaches_the_optimum():
    from zoopraxis.cycle import PAPER_SCHEDULE

    d, a, b = _graph(np.random.default_rng(11), 9)
    exact = exact_path(d, a, b, closed=True)
    r = anneal_path(d, a, b, closed=True, seed=0, schedule=PAPER_SCHEDULE)
    assert r.energy.total == pytest.approx(exact.energy.total, abs=1e-9)
    assert r.proposals == 2 * 500 * int(np.ceil(np.log(0.01 / 50_000) / np.log(0.992)))


def test_exact_refuses_large_graphs():
    d, a, b = _graph(np.random.default_rng(0), 12)
    with pytest.raises(ValueError, match="at most 11"):
        exact_path(d, a, b, closed=False)
