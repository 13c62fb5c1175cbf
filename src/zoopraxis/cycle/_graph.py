"""The snapshot graph: outliers (Xu et al. section 3.2) and the two extremal nodes.

The graph is complete; the weight of edge (k, l) is the snapshot distance D[k, l] (Eq. 1).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.errors import ConfigError, SnapshotSetError


def check_distances(distances: np.ndarray, *, name: str = "distances") -> np.ndarray:
    """Validate a square, symmetric, finite, non-negative matrix with a zero diagonal."""
    d = np.asarray(distances, dtype=np.float64)
    if d.ndim != 2 or d.shape[0] != d.shape[1]:
        raise ConfigError(f"{name}: expected a square matrix, got shape {d.shape}")
    if d.shape[0] < 3:
        raise SnapshotSetError(f"{name}: expected at least 3 snapshots, got {d.shape[0]}")
    if not np.isfinite(d).all() or (d < 0).any():
        raise ConfigError(f"{name}: expected finite non-negative distances")
    if not np.allclose(d, d.T, rtol=1e-9, atol=1e-12) or np.abs(np.diag(d)).max() > 1e-12:
        raise ConfigError(f"{name}: expected a symmetric matrix with a zero diagonal")
    return d


def find_outliers(distances: np.ndarray, *, c: float = 2.0) -> np.ndarray:
    """Snapshots whose nearest other snapshot is farther than ``mu + c * sigma``.

    ``mu`` and ``sigma`` are the mean and standard deviation of all distances between
    distinct snapshots (the paper models them as Gaussian); c = 2.0 as in the paper.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1): square, symmetric, finite, non-negative, zero diagonal,
        n >= 3.
    c : float, keyword-only
        Standard deviations above the mean.

    Returns
    -------
    (n,) bool
        True for outliers.

    Raises
    ------
    ConfigError
        ``distances`` is not such a matrix.
    SnapshotSetError
        Fewer than 3 snapshots.

    References
    ----------
    Xu et al. 2008, section 3.2.
    """
    d = check_distances(distances)
    n = d.shape[0]
    off = d[~np.eye(n, dtype=bool)]
    threshold = off.mean() + c * off.std()
    nearest = np.where(np.eye(n, dtype=bool), np.inf, d).min(axis=1)
    return nearest > threshold


def extremal_pair(distances: np.ndarray, *, inliers: np.ndarray | None = None) -> tuple[int, int]:
    """The two inlier snapshots with the largest distance, lower index first.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    inliers : (n,) bool, keyword-only
        Snapshots that may be extremes (``~find_outliers(distances)``); default all.

    Returns
    -------
    (int, int)
        Node indices, lower first.

    Raises
    ------
    SnapshotSetError
        Fewer than 2 inliers, or every distance between them zero.
    """
    d = np.asarray(distances, dtype=np.float64)
    idx = np.arange(d.shape[0]) if inliers is None else np.flatnonzero(inliers)
    if len(idx) < 2:
        raise SnapshotSetError("fewer than 2 snapshots remain after removing outliers")
    sub = d[np.ix_(idx, idx)]
    i, j = np.unravel_index(np.argmax(sub), sub.shape)
    if sub[i, j] <= 0:
        raise SnapshotSetError(
            "all snapshots are identical (every distance is 0); a motion needs different poses"
        )
    return (int(min(idx[i], idx[j])), int(max(idx[i], idx[j])))
