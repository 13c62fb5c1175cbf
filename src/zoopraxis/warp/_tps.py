"""Thin-plate splines: fitting (Xu et al. Eq. 8 with its side conditions) and exact evaluation.

A thin-plate spline maps the plane to the plane,

    f(p) = a0 + A p + sum_i w_i U(|p - c_i|),    U(r) = r^2 log r,

with control points ``c_i`` sent to targets ``t_i`` and the side conditions ``sum w_i = 0``,
``sum w_i c_i = 0`` (Bookstein 1989). With a smoothing ``lam > 0`` the control points are
approximated instead of interpolated: ``(K + lam I) w + P a = t``, the same regularisation as
``scipy.interpolate.RBFInterpolator(kernel="thin_plate_spline", smoothing=lam)``.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down.
"""

from __future__ import annotations

import cv2
import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.warp._scratch import scratch

#: Control points closer than this (pixels) count as duplicates.
DUPLICATE_TOL = 1e-9
#: Points evaluated per block in :meth:`ThinPlateSpline.transform` (bounds the memory).
BLOCK = 65536


def tps_kernel(r2: np.ndarray) -> np.ndarray:
    """``U = r^2 log r`` from squared distances ``r2`` (``0`` at ``r = 0``).

    Parameters
    ----------
    r2 : array of float
        Squared distances between ``(x, y)`` points, pixels squared; any shape.

    Returns
    -------
    array of float64
        ``U``, the shape of ``r2``; computed as ``r2 * log(r2) / 2``.

    Examples
    --------
    >>> round(float(tps_kernel(np.e**2)), 6)  # U(e) = e^2
    7.389056
    """
    r2 = np.asarray(r2, dtype=np.float64)
    u = np.log(np.maximum(r2, 1e-300))  # 0 * log(1e-300) = 0 at r = 0
    u *= r2
    u *= 0.5
    return u


def _sq_dist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.subtract.outer(a[:, 0], b[:, 0])
    d *= d
    e = np.subtract.outer(a[:, 1], b[:, 1])
    e *= e
    d += e
    return d


class ThinPlateSpline:
    """A fitted thin-plate spline from control points to targets, both ``(x, y)``.

    Build it with :meth:`fit`. ``weights`` is ``(N, D)``, ``affine`` is ``(3, D)``: rows
    ``[1, x, y]`` of the affine part. ``D`` is 2 for a map of the plane; a larger ``D``
    fits several maps with the same control points in one solve (e.g. the two backward maps
    of a morph, side by side).

    Parameters
    ----------
    centres : (N, 2) float64
        The control points ``c_i``, ``(x, y)`` pixels.
    weights : (N, D) float64
        ``w_i``, the kernel weights.
    affine : (3, D) float64
        ``a0`` and the rows of ``A``: the map's affine part applied to ``[1, x, y]``.
    smoothing : float
        The ``lam`` the spline was fitted with.

    Examples
    --------
    >>> src = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]])
    >>> tps = ThinPlateSpline.fit(src, src + [2.0, -1.0])
    >>> np.round(tps.transform([[5.0, 5.0]]), 9)
    array([[7., 4.]])
    """

    def __init__(self, centres: np.ndarray, weights: np.ndarray, affine: np.ndarray, smoothing: float):
        self.centres = centres
        self.weights = weights
        self.affine = affine
        self.smoothing = smoothing

    @classmethod
    def fit(cls, src, dst, *, smoothing: float = 0.0) -> "ThinPlateSpline":
        """Fit the spline that sends ``src[i]`` to ``dst[i]``.

        Parameters
        ----------
        src : (N, 2) array_like
            Control points, ``(x, y)`` pixels; N >= 3.
        dst : (N, D) array_like
            Their targets: ``(x, y)`` pixels for ``D = 2``, or several maps side by side.
        smoothing : float, keyword-only
            ``0`` interpolates; larger values trade exactness for smoothness (noisy matches).

        Returns
        -------
        ThinPlateSpline

        Raises
        ------
        ConfigError
            ``src`` not ``(N, 2)``, ``dst`` not ``(N, D)``, non-finite values, fewer than 3
            points, all points on one line (the affine part is then undetermined), or
            duplicate control points without smoothing (two targets for one point).
        """
        src = np.asarray(src, dtype=np.float64)
        dst = np.asarray(dst, dtype=np.float64)
        if src.ndim != 2 or src.shape[1] != 2 or dst.ndim != 2 or len(dst) != len(src) or dst.shape[1] < 1:
            raise ConfigError(f"thin-plate spline: expected (N, 2) control points and (N, D) targets, "
                              f"got {src.shape} and {dst.shape}")
        if not (np.isfinite(src).all() and np.isfinite(dst).all()):
            raise ConfigError("thin-plate spline: control points or targets are not finite")
        if smoothing < 0 or not np.isfinite(smoothing):
            raise ConfigError(f"thin-plate spline: smoothing must be >= 0, got {smoothing}")
        n = len(src)
        if n < 3:
            raise ConfigError(f"thin-plate spline: needs at least 3 control points, got {n}")
        centred = src - src.mean(axis=0)
        sv = np.linalg.svd(centred, compute_uv=False)
        spread = max(float(np.abs(centred).max()), 1.0)
        if sv[1] <= 1e-9 * spread * np.sqrt(n):
            raise ConfigError(f"thin-plate spline: the {n} control points lie on one line; the warp "
                              "across it is undetermined")
        d2 = _sq_dist(src, src)
        if smoothing == 0:
            close = np.argwhere(np.triu(d2 <= DUPLICATE_TOL**2, k=1))
            if len(close):
                i, j = close[0]
                raise ConfigError(f"thin-plate spline: control points {i} and {j} coincide at "
                                  f"{src[i].tolist()}; remove one or fit with smoothing > 0")
        L = np.zeros((n + 3, n + 3))
        K = L[:n, :n]  # tps_kernel(d2) + smoothing I, written in place
        np.maximum(d2, 1e-300, out=K)
        np.log(K, out=K)
        K *= d2
        K *= 0.5
        L.ravel()[: n * (n + 4) : n + 4] += smoothing  # K's diagonal (L is C-contiguous: a view)
        L[:n, n] = 1.0
        L[:n, n + 1 :] = src
        L[n:, :n] = L[:n, n:].T
        rhs = np.zeros((n + 3, dst.shape[1]))
        rhs[:n] = dst
        try:
            sol = np.linalg.solve(L, rhs)
        except np.linalg.LinAlgError:
            raise ConfigError("thin-plate spline: the system is singular (duplicate or degenerate "
                              "control points); fit with smoothing > 0") from None
        if not np.isfinite(sol).all():
            raise ConfigError("thin-plate spline: the fit is not finite; fit with smoothing > 0")
        return cls(src, sol[:n], sol[n:], float(smoothing))

    def transform(self, points) -> np.ndarray:
        """The exact map of ``(M, 2)`` ``(x, y)`` points (in blocks of :data:`BLOCK`).

        Parameters
        ----------
        points : (M, 2) array_like
            ``(x, y)`` pixels.

        Returns
        -------
        (M, D) float64
            The mapped points (``(x, y)`` pixels for ``D = 2``).
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        out = np.empty((len(pts), self.weights.shape[1]))
        for s in range(0, len(pts), BLOCK):
            p = pts[s : s + BLOCK]
            out[s : s + BLOCK] = (self.affine[0] + p @ self.affine[1:]
                                  + tps_kernel(_sq_dist(p, self.centres)) @ self.weights)
        return out

    __call__ = transform

    def grid(self, xs, ys, *, single: bool = False) -> np.ndarray:
        """The exact map at every ``(xs[j], ys[i])``: ``(len(ys), len(xs), D)``.

        The same values as :meth:`transform` on the grid's points, computed with the
        squared distances split as ``(x - cx)^2 + (y - cy)^2`` (one broadcast add).

        With ``single`` the kernel is evaluated in float32 (``cv2.log``, about 5x faster
        than float64's ``np.log`` here) on distances divided by a scale ``s`` (the grid's
        half diagonal), ``U(r) = s^2 U(r / s) + r^2 log(s)``: the side conditions cancel the
        second term's ``|p|^2`` and ``p . c_i`` parts, so it is one constant, and the terms
        summed stay small enough for float32. On a 500x500 morph's grid (108 control points)
        the values differ from float64's by at most 0.014 px, under the 0.04 px of the
        grid's own bilinear interpolation.

        Parameters
        ----------
        xs, ys : array_like of float
            The grid's x (columns) and y (rows), pixels.
        single : bool, keyword-only
            Evaluate the kernel in float32 (see above).

        Returns
        -------
        (len(ys), len(xs), D) float64 (float32 with ``single``)
            Indexed ``[row, col]`` of the grid.
        """
        xs = np.asarray(xs, dtype=np.float64).ravel()
        ys = np.asarray(ys, dtype=np.float64).ravel()
        if single:
            return self._grid_single(xs, ys)
        dx = np.subtract.outer(xs, self.centres[:, 0])
        dx *= dx
        out = np.empty((len(ys), len(xs), self.weights.shape[1]))
        rows = max(1, BLOCK // max(1, len(xs)))
        for s in range(0, len(ys), rows):
            dy = np.subtract.outer(ys[s : s + rows], self.centres[:, 1])
            dy *= dy
            u = tps_kernel(dy[:, None, :] + dx[None, :, :])
            out[s : s + rows] = u @ self.weights
        out += self.affine[0]
        out += xs[None, :, None] * self.affine[1]
        out += ys[:, None, None] * self.affine[2]
        return out

    def _grid_single(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """:meth:`grid` with the kernel in float32 on scaled distances (see there)."""
        c, w = self.centres, self.weights
        s2 = max(0.25 * (np.ptp(xs) ** 2 + np.ptp(ys) ** 2), 1.0)
        inv = 1.0 / np.sqrt(s2)
        dx = (np.subtract.outer(xs, c[:, 0]) * inv).astype(np.float32)
        dx *= dx
        dy = (np.subtract.outer(ys, c[:, 1]) * inv).astype(np.float32)
        dy *= dy
        dy += np.float32(1e-30)  # q >= 1e-30: q log q -> 0 at r = 0 (lost in any q of a pixel's size)
        q = scratch("tps.q", (len(ys), len(xs), len(c)))
        np.add(dy[:, None, :], dx[None, :, :], out=q)  # (r / s)^2
        q = q.reshape(-1, len(c))
        u = scratch("tps.u", q.shape)
        cv2.log(q, dst=u)
        cv2.multiply(q, u, dst=u)  # 2 U(r / s)
        out = (u @ (0.5 * s2 * w).astype(np.float32)).reshape(len(ys), len(xs), -1)
        out += (self.affine[0] + 0.5 * np.log(s2) * ((c * c).sum(1) @ w)).astype(np.float32)
        out += (xs[None, :, None] * self.affine[1]).astype(np.float32)
        out += (ys[:, None, None] * self.affine[2]).astype(np.float32)
        return out

    def bending_energy(self) -> float:
        """``trace(W^T K W)``: zero for an affine map, larger for a stronger bend."""
        K = tps_kernel(_sq_dist(self.centres, self.centres))
        return float(np.einsum("ij,ik,kj->", self.weights, K, self.weights))
