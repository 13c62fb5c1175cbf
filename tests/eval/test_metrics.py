import numpy as np
import pytest

from zoopraxis.eval.metrics import cyclic_triple_score, half_cycle_score, largest_gap, true_phase


def test_triple_score_perfect_reflected_and_rotated():
    ph = np.linspace(0, 1, 12, endpoint=False)
    assert cyclic_triple_score(ph) == 1.0
    assert cyclic_triple_score(ph[::-1]) == 1.0
    assert cyclic_triple_score(np.roll(ph, 5)) == 1.0


def test_triple_score_random_is_near_half():
    rng = np.random.default_rng(0)
    scores = [cyclic_triple_score(rng.permutation(np.linspace(0, 1, 15, endpoint=False))) for _ in range(50)]
    assert 0.5 <= np.mean(scores) < 0.65


def test_triple_score_counts_one_swap():
    ph = np.linspace(0, 1, 6, endpoint=False)
    swapped = ph[[0, 2, 1, 3, 4, 5]]
    # triples holding both swapped items and one other flip: 4 of the 20
    assert cyclic_triple_score(swapped) == pytest.approx(16 / 20)


def test_half_cycle_score():
    ph = np.linspace(0, 0.5, 8)  # one extreme to the other
    assert half_cycle_score(ph) == pytest.approx(1.0)
    assert half_cycle_score(ph[::-1]) == pytest.approx(1.0)


def test_gaps_and_phase():
    assert largest_gap([0.1, 0.2, 0.9]) == pytest.approx(0.7)
    assert largest_gap([0.0, 0.25, 0.5, 0.75]) == pytest.approx(0.25)
    assert np.allclose(true_phase([0, 13, 26, 6.5], 13), [0, 0, 0, 0.5])
    anchors = [[10, 0.0], [20, 0.5], [40, 1.0]]  # fast then slow
    assert np.allclose(true_phase([10, 15, 20, 30, 40, 50], 30, anchors), [0, 0.25, 0.5, 0.75, 0, 1 / 3])
