"""Morphology consistency (Xu et al. section 4.2): every outline point's trajectory over the
ordered snapshots regressed onto one cubic uniform B-spline, robustly.

Different individuals differ in build, so after pose normalisation the trajectory of a
contour point over the sequence is bumpy. Each trajectory is fitted by one clamped uniform
cubic B-spline with ``m = min(15, n / 2)`` control points (at least 4, the fewest a cubic
has), at parameters ``t_i`` in [0, 1] that increase along the sequence with steps
proportional to the shape distance of neighbours, ``t_{i+1} - t_i ~ D(I_i, I_{i+1})``, by
iteratively reweighted least squares (Huber weights, scale from the median residual), so a
mismatched point pulls the curve little and the trajectory is not flattened. All
trajectories share the design matrix, so the whole regression is a handful of small
solves.

Conventions: trajectories are ``(snapshots, points, 2)`` ``(x, y)`` float64 pixels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

from zoopraxis.errors import ConfigError

DEGREE = 3
#: Huber's constant, in units of the robust residual scale (95% efficiency for Gaussian noise).
HUBER = 1.345


@dataclass(frozen=True)
class Regression:
    """Smoothed trajectories.

    Attributes
    ----------
    smoothed : (n, k, 2) float64
        ``P(t_i)`` for every snapshot ``i`` and point.
    params : (n,) float64
        The ``t_i``, from 0 to 1.
    control_points : int
        ``m``; 0 when there were too few snapshots to smooth (``smoothed`` is the input).
    weights : (n, k) float64
        The final IRLS weights (1 = trusted, small = treated as an outlier).
    iterations : int
    """

    smoothed: np.ndarray
    params: np.ndarray
    control_points: int
    weights: np.ndarray
    iterations: int


def sequence_params(steps: np.ndarray) -> np.ndarray:
    """``t_i`` in [0, 1] from the ``n - 1`` neighbour distances: increasing, spaced in
    proportion (a zero or missing distance counts as the smallest positive one).

    Parameters
    ----------
    steps : (n - 1,) array_like
        Shape distance of each snapshot to the next, in motion order; finite, ``>= 0``.

    Returns
    -------
    (n,) float64
        From 0 to 1, increasing (``[0.]`` for no steps; evenly spaced when all are 0).

    Raises
    ------
    ConfigError
        ``steps`` not one-dimensional, not finite, or negative.

    Examples
    --------
    >>> sequence_params([1.0, 0.0, 3.0])
    array([0. , 0.2, 0.4, 1. ])
    """
    steps = np.asarray(steps, dtype=np.float64)
    if steps.ndim != 1 or not np.isfinite(steps).all() or (steps < 0).any():
        raise ConfigError(f"morphology: neighbour distances must be finite and >= 0, got {steps}")
    if len(steps) == 0:
        return np.zeros(1)
    positive = steps[steps > 0]
    floor = positive.min() if len(positive) else 1.0
    t = np.concatenate([[0.0], np.cumsum(np.maximum(steps, floor))])
    return t / t[-1]


def control_point_count(n: int) -> int:
    """The paper's ``m = min(15, n / 2)``, at least 4; 0 when ``n`` is too small for that to
    smooth anything (``n <= 4``)."""
    m = max(DEGREE + 1, min(15, n // 2))
    return m if n > m else 0


def design_matrix(params: np.ndarray, m: int) -> np.ndarray:
    """``(n, m)`` values of the clamped uniform cubic B-spline basis at ``params``."""
    inner = np.linspace(0.0, 1.0, m - DEGREE + 1)
    knots = np.concatenate([[0.0] * DEGREE, inner, [1.0] * DEGREE])
    t = np.clip(np.asarray(params, dtype=np.float64), 0.0, 1.0)
    return BSpline.design_matrix(t, knots, DEGREE, extrapolate=False).toarray()


def regress(tracks: np.ndarray, steps: np.ndarray, *, iterations: int = 10, control_points: int | None = None) -> Regression:
    """Fit every trajectory of ``tracks`` (n, k, 2) by one B-spline over the ``t_i`` of
    :func:`sequence_params` (``steps``: the ``n - 1`` neighbour distances) and return
    ``P(t_i)``.

    Conventions: trajectories are ``(x, y)`` float64 pixels.

    Parameters
    ----------
    tracks : (n, k, 2) array_like
        Position ``(x, y)`` of each of ``k`` points on each of ``n`` snapshots, in motion order
        (pose-normalised).
    steps : (n - 1,) array_like
        The neighbour distances, as for :func:`sequence_params`.
    iterations : int, keyword-only
        Most IRLS rounds (at least 1); the loop stops early when the weights settle.
    control_points : int, keyword-only
        ``m``, from 4 to ``n``, or 0 for no smoothing; None: ``min(15, n // 2)``, at least 4, and
        no smoothing when ``n <= 4``.

    Returns
    -------
    Regression
        The smoothed trajectories, the ``t_i``, ``m``, the final weights and the rounds run.
        The input is not changed.

    Raises
    ------
    ConfigError
        ``tracks`` not ``(n, k, 2)``, ``steps`` not of length ``n - 1`` or not valid for
        :func:`sequence_params`, or ``control_points`` out of range.
    """
    tracks = np.asarray(tracks, dtype=np.float64)
    if tracks.ndim != 3 or tracks.shape[2] != 2:
        raise ConfigError(f"morphology: expected (snapshots, points, 2) trajectories, got {tracks.shape}")
    n, k, _ = tracks.shape
    if len(steps) != n - 1:
        raise ConfigError(f"morphology: expected {n - 1} neighbour distances, got {len(steps)}")
    params = sequence_params(steps)
    m = control_point_count(n) if control_points is None else int(control_points)
    if m == 0:
        return Regression(tracks.copy(), params, 0, np.ones((n, k)), 0)
    if not DEGREE + 1 <= m <= n:
        raise ConfigError(f"morphology: expected {DEGREE + 1} to {n} control points, got {m}")
    basis = design_matrix(params, m)                       # (n, m)
    y = tracks.transpose(1, 0, 2)                          # (k, n, 2)
    w = np.ones((k, n))
    done = 0
    for done in range(1, iterations + 1):
        gram = np.einsum("kn,na,nb->kab", w, basis, basis)  # (k, m, m)
        rhs = np.einsum("kn,na,knd->kad", w, basis, y)      # (k, m, 2)
        ctrl = np.linalg.solve(gram + 1e-9 * np.eye(m), rhs)
        fit = np.einsum("na,kad->knd", basis, ctrl)
        r = np.linalg.norm(y - fit, axis=2)                # (k, n)
        scale = max(1.4826 * float(np.median(r)), 1e-6)
        new = np.minimum(1.0, HUBER * scale / np.maximum(r, 1e-12))
        if np.abs(new - w).max() < 1e-4:
            w = new
            break
        w = new
    return Regression(fit.transpose(1, 0, 2), params, m, w.T, done)
