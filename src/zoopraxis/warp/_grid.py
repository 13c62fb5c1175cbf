"""Dense warps from a point map, fast: exact on a coarse grid, bilinear in between, then
``cv2.remap``.

Evaluating a thin-plate spline at every pixel costs ``O(pixels x control points)``. Here the
map is evaluated exactly on grid nodes every ``step`` pixels and interpolated bilinearly
inside each cell. The nodes sit where ``cv2.resize`` (bilinear, float weights) puts the
samples of an image it enlarges ``step`` times, ``(k + 1/2) step - 1/2``, with one ring of
nodes outside the picture, so the resize *is* exact bilinear interpolation between nodes
and every pixel, the border included, lies inside a cell. (Resizing a grid of nodes at
``0, step, 2 step, ...`` to the picture's size instead shifts the border by up to half a
cell, about 4 px at step 8.) The deviation from the exact map is measured at every cell's
centre, where bilinear interpolation of a smooth map errs most, and reported.

Conventions: points and maps are ``(x, y)`` float pixels, origin at the centre of the
top-left pixel; images and maps are indexed ``[row, col]``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.warp._scratch import scratch

PointMap = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class DenseMap:
    """A per-pixel map, as ``cv2.remap`` takes it.

    Attributes
    ----------
    map_x, map_y : (H, W) float32
        Where each pixel ``[row, col]`` goes (or comes from, for a backward warp).
    step : int
        Spacing of the exactly evaluated grid nodes (1: every pixel exact).
    max_deviation : float
        Largest distance, in pixels, between the interpolated and the exact map at the cell
        centres (0 when ``step == 1``; NaN when not measured).
    """

    map_x: np.ndarray
    map_y: np.ndarray
    step: int
    max_deviation: float

    @property
    def xy(self) -> np.ndarray:
        """The map as one ``(H, W, 2)`` float32 array (``cv2.remap``'s two-channel form)."""
        return np.dstack([self.map_x, self.map_y])


def grid_nodes(n: int, step: int) -> np.ndarray:
    """Node coordinates along an axis of ``n`` pixels: ``(k + 1/2) step - 1/2 - step`` for
    ``k = 0 .. ceil(n / step) + 1``, the first and last outside the picture.

    Parameters
    ----------
    n : int
        Pixels along the axis (columns for x, rows for y).
    step : int
        Grid step in pixels.

    Returns
    -------
    (ceil(n / step) + 2,) float64
        Pixel coordinates (``x`` or ``y``, origin at the centre of the first pixel).

    Examples
    --------
    >>> grid_nodes(16, 8)
    array([-4.5,  3.5, 11.5, 19.5])
    """
    count = -(-int(n) // int(step)) + 2
    return (np.arange(count) + 0.5) * step - 0.5 - step


def _values(f: PointMap, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """``f`` at every ``(xs[j], ys[i])`` as ``(len(ys), len(xs), D)``."""
    grid = getattr(f, "grid", None)
    if grid is not None:
        return np.asarray(grid(xs, ys), dtype=np.float64)
    gx, gy = np.meshgrid(xs, ys)
    v = np.asarray(f(np.c_[gx.ravel(), gy.ravel()]), dtype=np.float64)
    return v.reshape(len(ys), len(xs), -1)


def upsample(nodes: np.ndarray, shape: tuple[int, int], step: int) -> np.ndarray:
    """Bilinear interpolation of values on the nodes of :func:`grid_nodes` at every pixel of
    a ``(rows, cols)`` picture: ``(rows, cols, D)`` float32, ``D <= 4`` (a view of the
    enlarged grid, which ``cv2`` takes as it is).

    Parameters
    ----------
    nodes : (len(grid_nodes(rows, step)), len(grid_nodes(cols, step)), D) array
        Values at the grid nodes, indexed ``[row, col]``.
    shape : (int, int)
        ``(rows, cols)`` of the picture.
    step : int
        The grid step the nodes were laid out with.

    Returns
    -------
    (rows, cols, D) float32
        Indexed ``[row, col]``.

    Raises
    ------
    ConfigError
        More than 4 values a node.
    """
    h, w = shape
    g = np.ascontiguousarray(nodes, dtype=np.float32)
    rows, cols, depth = g.shape
    if depth > 4:
        raise ConfigError(f"upsample: cv2.resize takes at most 4 values a node, got {depth}")
    big = cv2.resize(g, (cols * step, rows * step), interpolation=cv2.INTER_LINEAR)
    return big.reshape(rows * step, cols * step, depth)[step : step + h, step : step + w]


def grid_map(f: PointMap, shape: tuple[int, int], *, step: int = 8, check: bool = True) -> tuple[list[np.ndarray], float]:
    """The map ``f`` (``(M, 2)`` points to ``(M, D)``) at every pixel of a ``(rows, cols)``
    picture, exact on the grid of :func:`grid_nodes` and bilinear in between: a list of
    ``(rows, cols, 2)`` float32 maps (the values two at a time; ``D`` must be even), with
    the measured deviation at the cell centres (NaN without ``check``).

    Parameters
    ----------
    f : callable
        ``(M, 2)`` ``(x, y)`` pixel points to ``(M, D)`` values; a ``grid(xs, ys)`` method
        (as :meth:`ThinPlateSpline.grid`) is used when it has one.
    shape : (int, int)
        ``(rows, cols)`` of the picture.
    step : int, keyword-only
        Grid step in pixels (1: exact at every pixel).
    check : bool, keyword-only
        Measure the deviation from the exact map at the cell centres.

    Returns
    -------
    maps : list of (rows, cols, 2) float32
        Indexed ``[row, col]``; each holds two of the ``D`` values (``(x, y)`` for a map of
        the plane).
    deviation : float
        Pixels; 0 for ``step == 1``, NaN without ``check``.

    Raises
    ------
    ConfigError
        ``step < 1``, an empty shape or an odd ``D``.
    """
    h, w = (int(v) for v in shape)
    if step < 1 or h < 1 or w < 1:
        raise ConfigError(f"dense map: expected step >= 1 and a non-empty shape, got step {step}, shape {shape}")
    if step == 1:
        g = _values(f, np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64)).astype(np.float32)
        deviation = 0.0
    else:
        rows, cols = grid_nodes(h, step), grid_nodes(w, step)
        g = _values(f, cols, rows)
        deviation = float("nan")
        if check:
            exact = _values(f, (cols[:-1] + cols[1:]) / 2, (rows[:-1] + rows[1:]) / 2)
            approx = (g[:-1, :-1] + g[:-1, 1:] + g[1:, :-1] + g[1:, 1:]) / 4
            deviation = float(np.sqrt(((exact - approx) ** 2).sum(-1)).max())
    if g.shape[2] % 2:
        raise ConfigError(f"dense map: expected (x, y) maps, got {g.shape[2]} values a point")
    pairs = [g[..., c : c + 2] for c in range(0, g.shape[2], 2)]
    if step == 1:
        return [np.ascontiguousarray(p) for p in pairs], deviation
    return [upsample(p, (h, w), step) for p in pairs], deviation


def dense_map(f: PointMap, shape: tuple[int, int], *, step: int = 8, check: bool = True) -> DenseMap:
    """The map ``f`` of ``(M, 2)`` ``(x, y)`` points at every pixel of a ``shape = (rows, cols)``
    picture (:func:`grid_map` with ``D = 2``), as a :class:`DenseMap`.

    Parameters
    ----------
    f : callable
        ``(M, 2)`` ``(x, y)`` pixel points to ``(M, 2)`` ``(x, y)`` points.
    shape : (int, int)
        ``(rows, cols)`` of the picture.
    step, check : keyword-only
        As for :func:`grid_map`.

    Returns
    -------
    DenseMap

    Raises
    ------
    ConfigError
        ``step < 1``, an empty shape, or a map that does not give ``(x, y)``.
    """
    maps, deviation = grid_map(f, shape, step=step, check=check)
    if len(maps) != 1:
        raise ConfigError(f"dense map: expected a map to (x, y) points, got {2 * len(maps)} values a point")
    return DenseMap(np.ascontiguousarray(maps[0][..., 0]), np.ascontiguousarray(maps[0][..., 1]), step, deviation)


def premultiply(image: np.ndarray) -> np.ndarray:
    """RGBA ``uint8`` (or float in [0, 1]) to float32 with colour times alpha, alpha in the
    picture's own scale (255 for ``uint8``).

    Parameters
    ----------
    image : (H, W, 4) uint8 or float
        RGBA, indexed ``[row, col]``.

    Returns
    -------
    (H, W, 4) float32
        Premultiplied RGB and alpha, in the picture's scale.
    """
    src = np.asarray(image, dtype=np.float32)
    scale = 255.0 if image.dtype == np.uint8 else 1.0
    out = src.copy()
    out[..., :3] *= src[..., 3:] / scale
    return out


def unpremultiply(image: np.ndarray, *, dtype=np.uint8) -> np.ndarray:
    """The inverse of :func:`premultiply`: colour divided by alpha (0 where alpha is 0),
    rounded and saturated for ``uint8``.

    Parameters
    ----------
    image : (H, W, 4) float32
        Premultiplied RGBA, indexed ``[row, col]``, in the scale of ``dtype`` (255 for
        ``uint8``, else 1).
    dtype : dtype, keyword-only
        Of the result.

    Returns
    -------
    (H, W, 4) array of ``dtype``
    """
    img = np.ascontiguousarray(image, dtype=np.float32)
    scale = 255.0 if dtype == np.uint8 else 1.0
    h, w = img.shape[:2]
    # the temporaries are kept work arrays: fresh ones cost more in page faults than the arithmetic
    alpha = cv2.extractChannel(img, 3, dst=scratch("unpremultiply.alpha", (h, w)))
    inv = cv2.divide(scale, alpha, dst=scratch("unpremultiply.inv", (h, w)))  # 0 where alpha is 0
    inv[alpha <= 1e-6 * scale] = 0.0
    factor = cv2.merge([inv, inv, inv, inv], dst=scratch("unpremultiply.factor", (h, w, 4)))
    out = cv2.multiply(img, factor, dst=scratch("unpremultiply.out", (h, w, 4)))
    out[..., 3] = alpha
    if dtype == np.uint8:
        return cv2.convertScaleAbs(out)
    return out.astype(dtype)


def remap(image: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """``cv2.remap`` of a float32 picture by an ``(H, W, 2)`` backward map, bilinear,
    transparent black outside.

    Parameters
    ----------
    image : (h, w[, C]) float32
        Indexed ``[row, col]``.
    xy : (H, W, 2) array
        For each output pixel ``[row, col]``, the ``(x, y)`` pixel of ``image`` it takes.

    Returns
    -------
    (H, W[, C]) float32
    """
    return cv2.remap(image, np.asarray(xy, dtype=np.float32), None, cv2.INTER_LINEAR,
                     borderMode=cv2.BORDER_CONSTANT, borderValue=0)


def warp_picture(picture: np.ndarray, xy: np.ndarray, *, premultiplied: bool = False) -> np.ndarray:
    """Resample ``picture`` by a backward map: output pixel ``[row, col]`` takes the input at
    ``xy[row, col] = (x, y)``, bilinearly; outside the input is transparent black.

    Parameters
    ----------
    picture : (H, W), (H, W, C) uint8 or float array
        An ``(H, W, 4)`` picture is RGBA: its colour is premultiplied by alpha before
        resampling and divided by it after (:func:`premultiply`, :func:`unpremultiply`), so
        edges get no dark fringe.
    xy : (H', W', 2) float array
        The backward map (:func:`grid_map`, :attr:`DenseMap.xy`): ``(x, y)`` pixels of
        ``picture`` for every output pixel; the output is ``H' x W'``.
    premultiplied : bool, keyword-only
        ``picture`` is already float32 RGBA in premultiplied colour (kept so, for blending
        or compositing): it is resampled as it is and returned premultiplied.

    Returns
    -------
    ndarray
        The warped picture, same dtype and channels (``uint8`` is rounded and saturated;
        float32 in premultiplied colour with ``premultiplied``).

    Conventions: maps are ``(x, y)`` float pixels, origin at the centre of the top-left
    pixel; pictures and maps are indexed ``[row, col]``.
    """
    if premultiplied:
        return remap(picture, xy)
    img = np.asarray(picture)
    rgba = img.ndim == 3 and img.shape[2] == 4
    out = remap(premultiply(img) if rgba else img.astype(np.float32), xy)
    if out.ndim == 2 and img.ndim == 3:
        out = out[..., None]
    if rgba:
        return unpremultiply(out, dtype=img.dtype if img.dtype == np.uint8 else np.float32).astype(img.dtype, copy=False)
    if img.dtype == np.uint8:
        return np.clip(np.round(out), 0, 255).astype(np.uint8)
    return out.astype(img.dtype, copy=False)


def warp_image(image: np.ndarray, backward: PointMap, *, out_shape: tuple[int, int] | None = None,
               step: int = 8, check: bool = True) -> tuple[np.ndarray, DenseMap]:
    """Warp ``image`` by a backward map: output pixel ``(x, y)`` takes the input at
    ``backward((x, y))``, bilinearly; outside the input is transparent black.

    The map is evaluated by :func:`dense_map` (every ``step`` pixels, bilinear in between)
    and applied by :func:`warp_picture` (an RGBA image is resampled in premultiplied
    colour). Returns the warped image (same dtype; uint8 is rounded) and the
    :class:`DenseMap` used (with its measured deviation, NaN without ``check``).

    Parameters
    ----------
    image : (H, W[, C]) uint8 or float
        Indexed ``[row, col]``; 4 channels are RGBA.
    backward : callable
        ``(M, 2)`` ``(x, y)`` output pixels to ``(M, 2)`` ``(x, y)`` input pixels (a
        :class:`ThinPlateSpline`, say).
    out_shape : (int, int), keyword-only
        ``(rows, cols)`` of the output; default the input's.
    step, check : keyword-only
        As for :func:`grid_map`.

    Returns
    -------
    warped : array
        The image's dtype, ``out_shape`` rows and columns.
    dense_map : DenseMap

    Raises
    ------
    ConfigError
        As :func:`dense_map`.
    """
    img = np.asarray(image)
    out_shape = img.shape[:2] if out_shape is None else tuple(int(v) for v in out_shape)
    dmap = dense_map(backward, out_shape, step=step, check=check)
    return warp_picture(img, dmap.xy), dmap
