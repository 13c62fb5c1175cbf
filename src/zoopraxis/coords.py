"""The one place where ``(row, col)`` and ``(x, y)`` are swapped.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; images are indexed ``[row, col]``, so ``x = col`` and ``y = row``.
"""

from __future__ import annotations

import numpy as np


def rc_to_xy(rc: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(row, col)`` indices to ``(N, 2)`` float64 ``(x, y)`` points."""
    rc = np.asarray(rc, dtype=np.float64)
    return np.ascontiguousarray(rc[..., ::-1])


def xy_to_rc(xy: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(x, y)`` points to ``(N, 2)`` float64 ``(row, col)`` coordinates."""
    xy = np.asarray(xy, dtype=np.float64)
    return np.ascontiguousarray(xy[..., ::-1])
