"""The loops of :mod:`zoopraxis.warp._box` in numba: the visible box of an alpha plane and
the live cells of a grid of map nodes, each one pass with no temporary arrays (numpy's
version took a dozen whole-array passes, about 0.1 ms each for a sprite of a preview frame).

Conventions: node grids and alpha planes are indexed ``[row, col]``; node values are
``(x, y)`` pixels; spans are inclusive index ranges.
"""

from __future__ import annotations

import numba


@numba.njit(cache=True, nogil=True)
def alpha_span(alpha):
    """``(x0, y0, x1, y1)``, half-open, of the entries > 0 of a 2-D plane; ``(0, 0, 0, 0)``
    when there is none. Each row is read from both ends up to its first visible entry."""
    h, w = alpha.shape
    x0, y0, x1, y1 = w, h, 0, 0
    for i in range(h):
        first = -1
        for j in range(w):
            if alpha[i, j] > 0:
                first = j
                break
        if first < 0:
            continue
        last = first
        for j in range(w - 1, first, -1):
            if alpha[i, j] > 0:
                last = j
                break
        if i < y0:
            y0 = i
        y1 = i + 1
        if first < x0:
            x0 = first
        if last + 1 > x1:
            x1 = last + 1
    if y1 == 0:
        return 0, 0, 0, 0
    return x0, y0, x1, y1


@numba.njit(cache=True, nogil=True)
def live_cells(g, lo_x, lo_y, hi_x, hi_y, span):
    """Widen ``span`` (``[first row, last row, first col, last col]`` of cells, int64, in
    place) by every cell of the node grid ``g`` (``(R, C, 2)``) whose four nodes' ``(x, y)``
    box reaches into the open box ``lo_x < x < hi_x``, ``lo_y < y < hi_y``."""
    rows, cols = g.shape[0] - 1, g.shape[1] - 1
    for i in range(rows):
        for j in range(cols):
            ax, bx, cx, dx = g[i, j, 0], g[i, j + 1, 0], g[i + 1, j, 0], g[i + 1, j + 1, 0]
            if max(max(ax, bx), max(cx, dx)) <= lo_x or min(min(ax, bx), min(cx, dx)) >= hi_x:
                continue
            ay, by, cy, dy = g[i, j, 1], g[i, j + 1, 1], g[i + 1, j, 1], g[i + 1, j + 1, 1]
            if max(max(ay, by), max(cy, dy)) <= lo_y or min(min(ay, by), min(cy, dy)) >= hi_y:
                continue
            if i < span[0]:
                span[0] = i
            if i > span[1]:
                span[1] = i
            if j < span[2]:
                span[2] = j
            if j > span[3]:
                span[3] = j
