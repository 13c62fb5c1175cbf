"""Backward warps computed only where the picture lands: the box of output pixels that can
take a visible input pixel, found from the grid nodes of :func:`zoopraxis.warp.grid_map`.

Between grid nodes a map is bilinear, so every pixel of a cell takes its input within the
box of the cell's four node values. A cell whose box misses the input's visible pixels (one
pixel wider each side: bilinear sampling reaches that far) is transparent black, exactly. The
maps are then enlarged and the picture resampled on the box of the other cells alone, with
the same values as the whole-picture :func:`zoopraxis.warp.upsample` and ``cv2.remap`` there
(the block of nodes enlarged is one node wider than the box needs each side, so
``cv2.resize`` interpolates the same neighbours with the same weights: the very same floats
for a step of 4 or 8, within 1e-5 px for a step whose reciprocal rounds).

Conventions: maps are ``(x, y)`` float pixels, origin at the centre of the top-left pixel;
pictures and node grids are indexed ``[row, col]``; a box is ``(x0, y0, x1, y1)`` pixels,
half-open (``x1``, ``y1`` excluded).
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from zoopraxis.warp._scratch import scratch

#: Extra pixels, beyond bilinear sampling's one, by which a cell's reach is widened (float
#: rounding of the enlarged maps).
MARGIN = 1.0


def visible_box(picture: np.ndarray) -> tuple[int, int, int, int]:
    """The half-open box ``(x0, y0, x1, y1)`` of the pixels with alpha > 0 of an RGBA
    picture (``(0, 0, 0, 0)`` when there is none).

    Parameters
    ----------
    picture : (H, W, 4) array
        RGBA (or premultiplied RGBA), indexed ``[row, col]``.

    Returns
    -------
    (int, int, int, int)
        Columns ``x0 .. x1 - 1`` and rows ``y0 .. y1 - 1`` hold every visible pixel.
    """
    from zoopraxis.warp._box_kernels import alpha_span  # numba, compiled on first use

    return tuple(int(v) for v in alpha_span(picture[..., 3]))


def reach_box(nodes: Sequence[np.ndarray], sources: Sequence[tuple[int, int, int, int]], shape: tuple[int, int],
              step: int) -> tuple[int, int, int, int]:
    """The box of output pixels that can take a visible pixel of any source, from the node
    values of each source's backward map.

    Parameters
    ----------
    nodes : sequence of (R, C, 2) array
        For each source, its backward map's ``(x, y)`` at the nodes of
        :func:`zoopraxis.warp.grid_nodes` (rows, then columns) of a ``shape`` output.
    sources : sequence of (x0, y0, x1, y1)
        Each source's :func:`visible_box`.
    shape : (int, int)
        ``(rows, cols)`` of the output.
    step : int
        The grid step (> 1).

    Returns
    -------
    (x0, y0, x1, y1)
        Half-open pixel box of the output; every pixel outside it is transparent black.
        Empty (``x1 <= x0`` or ``y1 <= y0``) when nothing lands.
    """
    from zoopraxis.warp._box_kernels import live_cells  # numba, compiled on first use

    h, w = shape
    reach = 1.0 + MARGIN  # bilinear sampling takes pixels up to one away
    span = np.array([np.iinfo(np.int64).max, -1, np.iinfo(np.int64).max, -1], np.int64)
    for g, (bx0, by0, bx1, by1) in zip(nodes, sources):
        if bx1 > bx0 and by1 > by0:
            live_cells(g, bx0 - reach, by0 - reach, bx1 - 1 + reach, by1 - 1 + reach, span)
    if span[1] < 0:
        return 0, 0, 0, 0
    r0, r1, c0, c1 = (int(v) for v in span)
    # cell k lies between the nodes k and k + 1, at pixels (k + 1/2) step - 1/2 - step and one step on
    half = (step - 1) / 2 - step
    y0, y1 = int(np.floor(r0 * step + half)), int(np.ceil((r1 + 1) * step + half)) + 1
    x0, x1 = int(np.floor(c0 * step + half)), int(np.ceil((c1 + 1) * step + half)) + 1
    return max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)


def _node_span(p0: int, p1: int, step: int, count: int) -> tuple[int, int]:
    """Nodes ``i0 .. i1`` (inclusive) whose enlargement covers pixels ``p0 .. p1 - 1`` with
    no clamped border, one node to spare each side (within ``0 .. count - 1``)."""
    centre = (step - 1) / 2  # node i's centre in the enlarged grid: i * step + centre
    i0 = int(np.floor((p0 + step - centre) / step)) - 1
    i1 = int(np.ceil((p1 - 1 + step - centre) / step)) + 1
    return max(i0, 0), min(i1, count - 1)


def upsample_box(nodes: np.ndarray, box: tuple[int, int, int, int], step: int) -> np.ndarray:
    """:func:`zoopraxis.warp.upsample` on the pixels of ``box`` alone: the same values (to
    1e-5 px where ``1 / step`` rounds).

    Parameters
    ----------
    nodes : (R, C, D) array
        Values at the grid nodes (:func:`zoopraxis.warp.grid_nodes`), ``D <= 4``.
    box : (x0, y0, x1, y1)
        Half-open, non-empty, inside the picture the nodes were laid out for.
    step : int
        The grid step.

    Returns
    -------
    (y1 - y0, x1 - x0, D) float32
        Indexed ``[row, col]`` of the box.
    """
    x0, y0, x1, y1 = box
    rows, cols = nodes.shape[:2]
    i0, i1 = _node_span(y0, y1, step, rows)
    j0, j1 = _node_span(x0, x1, step, cols)
    g = np.ascontiguousarray(nodes[i0 : i1 + 1, j0 : j1 + 1], dtype=np.float32)
    r, c, depth = g.shape
    big = scratch("box.big", (r * step, c * step, depth))  # kept: a fresh one costs its page faults
    big = cv2.resize(g, (c * step, r * step), dst=big, interpolation=cv2.INTER_LINEAR).reshape(r * step, c * step, depth)
    oy, ox = step - i0 * step, step - j0 * step  # picture pixel p is enlarged-grid pixel p + step
    return big[y0 + oy : y1 + oy, x0 + ox : x1 + ox]


def remap_box(picture: np.ndarray, xy: np.ndarray, *, out: np.ndarray | None = None) -> np.ndarray:
    """``cv2.remap`` of a float32 picture by a backward map of a box, bilinear, transparent
    black outside the picture (as :func:`zoopraxis.warp.remap`).

    Parameters
    ----------
    picture : (H, W, C) float32
        Indexed ``[row, col]``.
    xy : (h, w, 2) float32
        For each pixel of the box, the ``(x, y)`` pixel of ``picture`` it takes.
    out : (h, w, C) float32, optional, keyword-only
        C-contiguous; written and returned.

    Returns
    -------
    (h, w, C) float32
    """
    h, w = xy.shape[:2]  # a view of the enlarged grid is taken as it is (its rows strided)
    out = np.empty((h, w, picture.shape[2]), np.float32) if out is None else out
    return cv2.remap(picture, xy, None, cv2.INTER_LINEAR, dst=out, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
