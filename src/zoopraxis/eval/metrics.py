"""Scores of the evaluations: a returned motion order against the true phase (DESIGN.md
evaluation protocol), and the overlap of two masks.

Phases are in cycles, ``[0, 1)``; positions are places in the returned order; masks are
``bool`` arrays indexed ``[row, col]``.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from scipy.stats import kendalltau


def true_phase(frames, period: float, anchors=None) -> np.ndarray:
    """Phase ``(t mod period) / period`` of each frame, or piecewise linear through
    ``anchors`` ``[[frame, phase], ...]`` (a pace that changes), continued periodically
    with the given period beyond the first and last anchor.

    Parameters
    ----------
    frames : sequence of int
        Frame numbers.
    period : float
        Frames per cycle.
    anchors : sequence of (frame, phase), optional
        Known phases (``cycle.json``'s ``phase_anchors``).

    Returns
    -------
    (len(frames),) float64
        Phases in [0, 1).
    """
    t = np.asarray(frames, dtype=np.float64)
    if not anchors:
        return np.mod(t / period, 1.0)
    a = np.asarray(sorted(anchors), dtype=np.float64)
    ph = np.unwrap(a[:, 1] * 2 * np.pi) / (2 * np.pi)
    if len(a) > 1 and ph[-1] < ph[0]:
        ph = -ph  # phases given decreasing: keep them increasing
    out = np.interp(t, a[:, 0], ph)
    out = np.where(t < a[0, 0], ph[0] + (t - a[0, 0]) / period, out)
    out = np.where(t > a[-1, 0], ph[-1] + (t - a[-1, 0]) / period, out)
    return np.mod(out, 1.0)


def cyclic_triple_score(phases) -> float:
    """Fraction of triples of a returned loop whose cyclic orientation matches that of their
    phases on the circle, maximised over reflection (1.0 perfect, 0.5 chance).

    ``phases[i]`` is the true phase of the i-th snapshot of the returned loop. Triples with
    two equal phases have no orientation and are left out; NaN when no triple is left.
        Parameters
    ----------
    phases : sequence of float
        True phase of each returned snapshot, in returned order.

    Returns
    -------
    float
        In [0.5, 1]; NaN with fewer than 3 usable snapshots.
    """
    p = np.asarray(phases, dtype=np.float64)
    if len(p) < 3:
        return float("nan")
    idx = np.array(list(combinations(range(len(p)), 3)))
    a, b, c = p[idx[:, 0]], p[idx[:, 1]], p[idx[:, 2]]
    ab = np.mod(b - a, 1.0)
    ac = np.mod(c - a, 1.0)
    ok = (ab > 1e-9) & (ac > 1e-9) & (np.abs(ab - ac) > 1e-9)
    if not ok.any():
        return float("nan")
    agree = float(np.mean(ab[ok] < ac[ok]))  # positions i < j < k: the loop turns one way
    return max(agree, 1.0 - agree)


def folded_phase(phases) -> np.ndarray:
    """Half-cycle phase ``1 - |2 phi - 1|``: 0 at one extreme, 1 at the other.

    Parameters
    ----------
    phases : sequence of float
        Phases in [0, 1).

    Returns
    -------
    array of float64
    """
    return 1.0 - np.abs(2.0 * np.asarray(phases, dtype=np.float64) - 1.0)


def half_cycle_score(phases) -> float:
    """``|Kendall tau|`` between place on the returned path and the folded phase.

    Parameters
    ----------
    phases : sequence of float
        True phase of each snapshot on the returned path, in path order.

    Returns
    -------
    float
        In [0, 1]; NaN for fewer than 2 snapshots or a constant folded phase.
    """
    f = folded_phase(phases)
    if len(f) < 2 or np.ptp(f) == 0:
        return float("nan")
    tau = kendalltau(np.arange(len(f)), f).statistic
    return float(abs(tau))


def largest_gap(phases) -> float:
    """Largest circular gap, in cycles, between consecutive phases of a set of snapshots.

    Parameters
    ----------
    phases : sequence of float
        Phases (taken modulo 1).

    Returns
    -------
    float
        In (0, 1]; 1 for no snapshot.
    """
    p = np.sort(np.mod(np.asarray(phases, dtype=np.float64), 1.0))
    if len(p) == 0:
        return 1.0
    gaps = np.diff(np.concatenate([p, p[:1] + 1.0]))
    return float(gaps.max())


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two ``bool`` masks of one shape (0 when both are empty).

    Parameters
    ----------
    a, b : (H, W) bool
        Masks indexed ``[row, col]``.

    Returns
    -------
    float
        In [0, 1].
    """
    return float((a & b).sum() / max((a | b).sum(), 1))
