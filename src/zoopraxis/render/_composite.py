"""Laying a premultiplied sprite over a frame in one pass (numba): the inner loop of
:func:`zoopraxis.render.render_frame`.

Conventions: frames are opaque RGB float32 in 0-255 and sprites premultiplied RGBA float32
(alpha in 0-255), both indexed ``[row, col]``.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _over(frame, stack, x0, y0, k):
    n, h, w = stack.shape[0], stack.shape[1], stack.shape[2]
    k = np.float32(k)
    inv = np.float32(1.0 / 255.0)
    for i in range(h):
        for j in range(w):
            a = stack[0, i, j, 3]
            for s in range(1, n):
                a += stack[s, i, j, 3]
            a *= k
            if a == 0:
                continue
            f = np.float32(1.0) - a * inv
            for c in range(3):
                v = stack[0, i, j, c]
                for s in range(1, n):  # summed in order, as cv2.add one after the other
                    v += stack[s, i, j, c]
                frame[y0 + i, x0 + j, c] = frame[y0 + i, x0 + j, c] * f + v * k


def over(frame: np.ndarray, sprite: np.ndarray, corner: tuple[int, int], scale: float = 1.0) -> None:
    """``frame = frame (1 - scale alpha / 255) + scale colour`` on the pixels the sprite
    covers, in place: the sprite (times ``scale``, e.g. ``1 / n`` for the sum of ``n``
    motion-blur samples) laid over the frame. A stack of sprites is summed first, pixel by
    pixel in the stack's order (the motion-blur samples, with no array of their sum).

    Parameters
    ----------
    frame : (H, W, 3) float32
        Opaque RGB in 0-255, C-contiguous; changed in place.
    sprite : (h, w, 4) or (n, h, w, 4) float32
        Premultiplied RGBA, alpha in 0-255 (or ``n`` of them, summed); inside the frame at
        ``corner``.
    corner : (int, int)
        ``(x, y)`` of the frame pixel under the sprite's top-left pixel.
    scale : float
        Factor on the (summed) sprite's colour and alpha.
    """
    x0, y0 = corner
    stack = np.ascontiguousarray(sprite, dtype=np.float32)
    _over(frame, stack if stack.ndim == 4 else stack[None], int(x0), int(y0), float(scale))
