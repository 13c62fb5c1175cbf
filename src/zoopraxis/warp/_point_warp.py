"""Warps decided by corresponding points: a thin-plate spline through the pairs, with the
picture's frame held still, as dense backward maps.

Morphing, posing a snapshot in another's shape and carrying a marked region from one
snapshot to another all warp a picture so that some of its points land on given places.
:func:`spline_maps` fits the one backward spline for that (several pictures side by side in
one solve) and evaluates it on the grid of :func:`zoopraxis.warp.grid_map`;
:func:`zoopraxis.warp.warp_picture` then resamples each picture by its map.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; pictures and maps are indexed ``[row, col]``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.warp._grid import grid_map, grid_nodes
from zoopraxis.warp._tps import ThinPlateSpline


def frame_anchors(shape: tuple[int, int]) -> np.ndarray:
    """The 4 corners and 4 edge midpoints of a ``(rows, cols)`` picture, ``(x, y)``.

    Parameters
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the picture.

    Returns
    -------
    (8, 2) float64
        ``(x, y)`` pixels, row by row from the top-left corner.

    Examples
    --------
    >>> frame_anchors((3, 5))[:4]
    array([[0., 0.],
           [2., 0.],
           [4., 0.],
           [0., 1.]])
    """
    h, w = shape
    xs, ys = (0.0, (w - 1) / 2, w - 1.0), (0.0, (h - 1) / 2, h - 1.0)
    return np.array([(x, y) for y in ys for x in xs if not (x == xs[1] and y == ys[1])])


def spline_maps(to_xy: np.ndarray, from_xy: Sequence[np.ndarray], shape: tuple[int, int], *,
                smoothing: float = 0.0, step: int = 8) -> list[np.ndarray]:
    """Backward maps that bring points ``from_xy[i]`` of picture ``i`` to ``to_xy``, the
    picture's frame held still.

    One thin-plate spline is fitted from ``to_xy`` and the :func:`frame_anchors` of
    ``shape`` to each ``from_xy[i]`` and the same anchors, all maps side by side in one solve
    (:meth:`ThinPlateSpline.fit` with ``D = 2 * len(from_xy)``), and evaluated at every
    pixel of a ``shape`` output by :func:`zoopraxis.warp.grid_map` (exact every ``step``
    pixels, bilinear in between). ``zoopraxis.warp.warp_picture(picture_i, maps[i])`` is
    then picture ``i`` warped.

    Parameters
    ----------
    to_xy : (n, 2) array_like
        Where the points land in the output, ``(x, y)`` pixels.
    from_xy : sequence of (n, 2) array_like
        For each picture, its points that land there, ``(x, y)`` pixels of that picture.
    shape : (int, int)
        ``(rows, cols)`` of the output, whose corners and edge midpoints stay put.
    smoothing : float, keyword-only
        Thin-plate-spline smoothing (0 interpolates; noisy pairs want more).
    step : int, keyword-only
        Grid step of the dense maps (1: every pixel exact).

    Returns
    -------
    list of (rows, cols, 2) float32
        One backward map per entry of ``from_xy``: the ``(x, y)`` of that picture each
        output pixel ``[row, col]`` takes.

    Raises
    ------
    ConfigError
        No ``from_xy``, point sets of different shapes, or a spline that cannot be fitted
        (:meth:`ThinPlateSpline.fit`).
    """
    maps, _ = grid_map(_fit(to_xy, from_xy, shape, smoothing), shape, step=step, check=False)
    return maps


def _fit(to_xy, from_xy, shape, smoothing) -> ThinPlateSpline:
    """The backward spline of :func:`spline_maps`, all maps side by side."""
    to_xy = np.asarray(to_xy, dtype=np.float64)
    sources = [np.asarray(f, dtype=np.float64) for f in from_xy]
    if not sources or any(f.shape != to_xy.shape for f in sources):
        raise ConfigError(f"spline maps: expected one or more (n, 2) point sets like to_xy {to_xy.shape}, "
                          f"got {[f.shape for f in sources]}")
    anchors = frame_anchors(shape)
    return ThinPlateSpline.fit(np.vstack([to_xy, anchors]), np.hstack([np.vstack([f, anchors]) for f in sources]),
                               smoothing=smoothing)


def spline_nodes(to_xy: np.ndarray, from_xy: Sequence[np.ndarray], shape: tuple[int, int], *,
                 smoothing: float = 0.0, step: int = 8) -> list[np.ndarray]:
    """The backward maps of :func:`spline_maps` at the grid nodes only
    (:func:`zoopraxis.warp.grid_nodes`), the kernel in float32
    (:meth:`ThinPlateSpline.grid` with ``single``): for :func:`zoopraxis.warp.reach_box`
    and :func:`zoopraxis.warp.upsample_box`, which enlarge them where the pictures land.

    Parameters
    ----------
    to_xy, from_xy, shape, smoothing
        As for :func:`spline_maps`.
    step : int, keyword-only
        Grid step, > 1.

    Returns
    -------
    list of (len(grid_nodes(rows, step)), len(grid_nodes(cols, step)), 2) float32
        One per entry of ``from_xy``: ``(x, y)`` of that picture at each node, indexed
        ``[row, col]`` of the grid.

    Raises
    ------
    ConfigError
        As :func:`spline_maps`, or ``step < 2``.
    """
    if step < 2:
        raise ConfigError(f"spline nodes: expected a grid step >= 2, got {step}")
    spline = _fit(to_xy, from_xy, shape, smoothing)
    h, w = shape
    g = spline.grid(grid_nodes(w, step), grid_nodes(h, step), single=True).astype(np.float32)
    return [g[..., c : c + 2] for c in range(0, g.shape[2], 2)]
