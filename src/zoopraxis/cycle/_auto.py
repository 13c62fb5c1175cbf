"""Deciding from the data whether a motion is a half cycle or a full cycle.

Xu et al. leave this to the user (section 5, Limitations). In a half cycle (wing flapping)
the second half retraces the first in mirror, so the snapshots lie along an *open* curve of
shapes between the two extremes; in a full cycle (walking) they lie around a *loop*.

Test: compare the shortest closed tour through all inliers (T) with the shortest open path
from one extreme to the other through all of them (P), both by nearest neighbour + 2-opt.
On a loop, closing the path costs little (T/P near 1, below it for many snapshots); on an
open curve the tour must come back over the same ground with steps about twice as long
(T/P up to 2, less with a saturating shape distance). Threshold and spread were set on the
real sets in ``../shared/data`` with the default distance (Hellinger, trimmed): the
Muybridge eagle (1.155) and the flock of birds (1.20) are half cycles; the whole Muybridge
gallop (1.04) and random draws of 12-30 DAVIS elephant and flamingo frames (1.01-1.16) are
full ones. The margin is thin: a draw of a full cycle can read as half, and so can sets of
fewer than about 12 snapshots of one (subsets of 7-11 gallop frames give 1.14-1.21). The
confidence says so, and ``--cycle`` overrides. ``zoopraxis eval order``
reports how often the decision is right.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.cycle._baselines import nearest_tour, tour_length

#: T/P above this reads as a half cycle.
THRESHOLD = 1.15
#: Spread of log(T/P) around the threshold that maps to confidence ~0.73 (one unit).
SPREAD = 0.03


@dataclass(frozen=True)
class CycleDecision:
    """The half/full decision.

    Attributes
    ----------
    cycle : {"half", "full"}
        The decided cycle type.
    confidence : float
        In [0.5, 1): a logistic function of how far the statistic is from the threshold.
    statistic : float
        T / P, closed tour over open path.
    """

    cycle: str
    confidence: float
    statistic: float


def decide_cycle(distances: np.ndarray, a: int, b: int, *, nodes=None) -> CycleDecision:
    """Half or full cycle, from the tour-over-path ratio of the inlier snapshots.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    a, b : int
        The extremal nodes (the open path runs from one to the other).
    nodes : sequence of int, keyword-only
        The inliers, with ``a`` and ``b``; default all.

    Returns
    -------
    CycleDecision
    """
    d = np.asarray(distances, dtype=np.float64)
    nodes = np.arange(len(d)) if nodes is None else nodes
    closed = tour_length(d, nearest_tour(d, nodes, a, b, True), True)
    open_ = tour_length(d, nearest_tour(d, nodes, a, b, False), False)
    ratio = closed / open_
    z = (np.log(ratio) - np.log(THRESHOLD)) / SPREAD
    confidence = float(1.0 / (1.0 + np.exp(-abs(z))))
    return CycleDecision(cycle="half" if ratio > THRESHOLD else "full", confidence=confidence,
                         statistic=float(ratio))
