"""Outline points carried along a sequence of shapes by chained correspondences.

Neighbours on a motion path look alike, so their shape-context correspondences are
reliable where a direct match from the first snapshot to a far one is not (paper section
4.1: stable points of the first snapshot are found on every other one "via the
correspondence from shape matching"). Each neighbour pair is matched with contour order
kept (:func:`zoopraxis.shape.correspondences`, ``pairing="ordered"``), which is a monotone map
of outline positions; the maps are made piecewise linear in the (fractional) outline index
and composed, so a point is carried smoothly along the outline, not snapped to a neighbour.

Conventions: outline positions are fractional indices ``u`` in ``[0, n)`` into a closed
contour of ``n`` points (``u = 2.5`` is halfway between points 2 and 3); points are
``(x, y)`` float64 pixels.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.shape._matching import Descriptor, chi2_costs, correspondences


def outline_map(a: Descriptor, b: Descriptor) -> tuple[np.ndarray, np.ndarray]:
    """The monotone map from ``a``'s outline positions to ``b``'s: knots ``(x, y)`` with
    ``x = 0, 1, ..., n`` and ``y`` non-decreasing, unwrapped (``y[n] = y[0] + n``); apply it
    with :func:`carry`.

    Each matched index is refined to a fraction of a point by the parabola through the
    matching costs of its two neighbours on ``b`` (at most half a point either way), so
    that composing many maps does not add up the rounding to whole points.

    Parameters
    ----------
    a, b : Descriptor
        Two shapes with the same number ``n`` of outline points.

    Returns
    -------
    (x, y) : two (n + 1,) float64
        The knots.

    Raises
    ------
    ConfigError
        An outline point of ``a`` without a partner on ``b``.
    """
    n = a.shape.n_outline
    pairs = correspondences(a, b, pairing="ordered")
    outline = pairs.index_a < n
    ia, ib = pairs.index_a[outline], pairs.index_b[outline]
    if len(ia) != n or not np.array_equal(ia, np.arange(n)):
        raise ConfigError("outline map: every outline point of the first shape needs a partner")
    cost = chi2_costs(a.histograms[:n], b.histograms[:n])
    c0 = cost[ia, ib]
    cm, cp = cost[ia, (ib - 1) % n], cost[ia, (ib + 1) % n]
    curve = cm - 2 * c0 + cp
    frac = np.where(curve > 1e-12, (cm - cp) / (2 * np.maximum(curve, 1e-12)), 0.0)
    frac = np.clip(frac, -0.5, 0.5)
    steps = np.diff(ib) % n
    y = ib[0] + np.concatenate([[0], np.cumsum(steps)]) + frac
    y = np.minimum(np.maximum.accumulate(y), y[0] + n)
    return np.arange(n + 1, dtype=np.float64), np.append(y, y[0] + n)


def carry(u: np.ndarray, knots: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Outline positions ``u`` (fractional, any real) mapped by :func:`outline_map`'s knots,
    returned in ``[0, n)``.

    Parameters
    ----------
    u : array of float
        Fractional outline positions on the first shape.
    knots : (x, y)
        As :func:`outline_map` returns them.

    Returns
    -------
    array of float64
        Positions on the second shape, the shape of ``u``.
    """
    x, y = knots
    n = len(x) - 1
    return np.interp(np.mod(u, n), x, y) % n


def outline_at(xy: np.ndarray, u: np.ndarray, *, pieces: np.ndarray | None = None) -> np.ndarray:
    """Points ``(x, y)`` at fractional positions ``u`` of the closed contour ``xy`` (n, 2),
    linear between neighbours. With ``pieces`` (the piece of each point,
    :attr:`zoopraxis.shape.Contour.piece`), a position between two points on different
    pieces goes to the nearer of the two, not onto the gap between the pieces.

    Parameters
    ----------
    xy : (n, 2) float64
        The closed contour, ``(x, y)`` pixels.
    u : array of float
        Fractional positions, any real (taken modulo n).
    pieces : (n,) int, keyword-only
        The piece of each contour point.

    Returns
    -------
    (..., 2) float64
        ``(x, y)`` pixels, one point per position.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    >>> outline_at(square, [0.5, 3.5])
    array([[1., 0.],
           [0., 1.]])
    """
    n = len(xy)
    u = np.mod(np.asarray(u, dtype=np.float64), n)
    i = np.floor(u).astype(np.intp)
    f = u - i
    if pieces is not None:
        pieces = np.asarray(pieces)
        f = np.where(pieces[i % n] != pieces[(i + 1) % n], np.round(f), f)
    f = f[..., None]
    return (1 - f) * xy[i % n] + f * xy[(i + 1) % n]


def chain_outlines(descriptors: Sequence[Descriptor], *, reference: int = 0,
                   positions: np.ndarray | None = None) -> np.ndarray:
    """Where the reference's outline points lie on every shape of a sequence.

    Parameters
    ----------
    descriptors : sequence of Descriptor
        Shapes in sequence order, all with the same number ``n`` of outline points.
    reference : int, keyword-only
        The shape the points start on; they are carried forward and backward from it, one
        neighbour at a time.
    positions : (k,) float, keyword-only
        The reference's outline positions to carry (default: its ``n`` points, ``0 .. n-1``).

    Returns
    -------
    (len(descriptors), k) float64
        Fractional outline positions, row ``i`` on shape ``i`` (the reference's row is
        ``positions``); :func:`outline_at` turns them into points.

    Raises
    ------
    ConfigError
        Fewer than one shape, a reference out of range or outlines of different lengths.
    """
    m = len(descriptors)
    if m == 0 or not 0 <= reference < m:
        raise ConfigError(f"chain: expected a reference in 0..{m - 1}, got {reference}")
    n = descriptors[reference].shape.n_outline
    if any(d.shape.n_outline != n for d in descriptors):
        raise ConfigError("chain: every shape needs the same number of outline points")
    u = np.arange(n, dtype=np.float64) if positions is None else np.asarray(positions, np.float64)
    out = np.empty((m, len(u)))
    out[reference] = u
    for i in range(reference + 1, m):
        out[i] = carry(out[i - 1], outline_map(descriptors[i - 1], descriptors[i]))
    for i in range(reference - 1, -1, -1):
        out[i] = carry(out[i + 1], outline_map(descriptors[i + 1], descriptors[i]))
    return out
