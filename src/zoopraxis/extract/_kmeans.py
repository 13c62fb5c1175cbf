"""k-means clustering of colours, for the starts of the colour models (graph cut) and the
background clusters (box proposals): OpenCV's ``cv2.kmeans``, k-means++ seeded.

Conventions: points are ``(N, D)`` rows (colours, ``D = 3``); labels are ``(N,)`` ``intp``.
"""

from __future__ import annotations

import cv2
import numpy as np

from zoopraxis.errors import ConfigError


def kmeans_labels(points: np.ndarray, k: int, *, seed: int = 0, iterations: int = 10,
                  tolerance: float = 0.5) -> np.ndarray:
    """Lloyd's k-means with a k-means++ start (Arthur and Vassilvitskii 2007), one attempt:
    each point's cluster label.

    Parameters
    ----------
    points : (N, D) array_like
        The points, clustered in float32.
    k : int
        Clusters; at most ``N`` are used, and ``k <= 1`` labels every point 0.
    seed : int, keyword-only
        Seed of OpenCV's random generator (``cv2.setRNGSeed``, this thread's), set before the
        start is drawn: the same points and seed give the same labels.
    iterations : int, keyword-only
        Most Lloyd iterations.
    tolerance : float, keyword-only
        Stop earlier once no centre moves by more than this (0: once none moves at all).

    Returns
    -------
    (N,) intp
        Labels in ``0 .. k - 1``. A cluster that empties takes the point farthest from the
        centre of the largest one (OpenCV's rule), so on points with fewer than ``k``
        distinct values some clusters hold a point or two; callers drop small clusters.

    Raises
    ------
    ConfigError
        ``points`` not ``(N, D)``, or ``iterations < 1``.
    """
    pts = np.asarray(points, dtype=np.float32)
    if pts.ndim != 2 or iterations < 1:
        raise ConfigError(f"k-means: expected (N, D) points and iterations >= 1, got shape {pts.shape}, "
                          f"iterations {iterations}")
    k = min(int(k), len(pts))
    if k <= 1:
        return np.zeros(len(pts), np.intp)
    criteria = (cv2.TERM_CRITERIA_MAX_ITER + cv2.TERM_CRITERIA_EPS, int(iterations), float(tolerance))
    cv2.setRNGSeed(int(seed))
    _, labels, _ = cv2.kmeans(np.ascontiguousarray(pts), k, None, criteria, 1, cv2.KMEANS_PP_CENTERS)
    return labels.ravel().astype(np.intp)
