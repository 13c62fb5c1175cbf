"""Laying a premultiplied sprite over a frame in one pass (numba): the inner loop of
:func:`zoopraxis.render.render_frame`.

Conventions: frames are opaque RGB float32 in 0-255 and sprites premultiplied RGBA float32
(alpha in 0-255), both indexed ``[row, col]``.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _over(frame, acc, x0, y0, k):
    h, w = acc.shape[0], acc.shape[1]
    k = np.float32(k)
    inv = np.float32(1.0 / 255.0)
    for i in range(h):
        for j in range(w):
            a = acc[i, j, 3] * k
            if a == 0:
                continue
            f = np.float32(1.0) - a * inv
            for c in range(3):
                frame[y0 + i, x0 + j, c] = frame[y0 + i, x0 + j, c] * f + acc[i, j, c] * k


def over(frame: np.ndarray, sprite: np.ndarray, corner: tuple[int, int], scale: float = 1.0) -> None:
    """``frame = frame (1 - scale alpha / 255) + scale colour`` on the pixels the sprite
    covers, in place: the sprite (times ``scale``, e.g. ``1 / n`` for the sum of ``n``
    motion-blur samples) laid over the frame.

    Parameters
    ----------
    frame : (H, W, 3) float32
        Opaque RGB in 0-255, C-contiguous; changed in place.
    sprite : (h, w, 4) float32
        Premultiplied RGBA, alpha in 0-255; inside the frame at ``corner``.
    corner : (int, int)
        ``(x, y)`` of the frame pixel under the sprite's top-left pixel.
    scale : float
        Factor on the sprite's colour and alpha.
    """
    x0, y0 = corner
    _over(frame, np.ascontiguousarray(sprite, dtype=np.float32), int(x0), int(y0), float(scale))
