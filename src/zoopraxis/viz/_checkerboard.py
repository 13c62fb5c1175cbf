"""The grey checkerboard that pictures with alpha are shown over, so transparency shows.

Conventions: pictures are indexed ``[row, col]``.
"""

from __future__ import annotations

import numpy as np

#: Side of a square, and the grey levels of the squares (the top-left one is light).
SQUARE = 8
LIGHT, DARK = 200.0, 150.0


def checkerboard(rows: int, cols: int) -> np.ndarray:
    """A grey checkerboard of :data:`SQUARE`-pixel squares, :data:`LIGHT` and :data:`DARK`.

    Parameters
    ----------
    rows, cols : int
        Its size in pixels.

    Returns
    -------
    (rows, cols, 3) float64
        RGB in 0-255, the square at ``[0, 0]`` light.

    Examples
    --------
    >>> board = checkerboard(2, 10)
    >>> board.shape, board[0, :, 0].tolist()
    ((2, 10, 3), [200.0, 200.0, 200.0, 200.0, 200.0, 200.0, 200.0, 200.0, 150.0, 150.0])
    """
    yy, xx = np.mgrid[:rows, :cols]
    return np.repeat(np.where(((yy // SQUARE) + (xx // SQUARE)) % 2 == 0, LIGHT, DARK)[..., None], 3, axis=2)
