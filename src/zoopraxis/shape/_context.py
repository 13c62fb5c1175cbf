"""Shape context descriptors (Belongie, Malik and Puzicha 2002), vectorised over points.

Conventions: points are ``(m, 2)`` float64 ``(x, y)`` pixels, y down. Angles are measured with
``atan2(dy, dx)`` in these coordinates (clockwise on screen), in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError


@dataclass(frozen=True)
class ShapeContextConfig:
    """Settings of the log-polar histograms.

    Attributes
    ----------
    n_radial, n_angular : int
        Bins in log distance and in angle (Belongie et al.: 5 and 12).
    r_inner, r_outer : float
        Radial range, in units of the mean pairwise point distance (1/8 and 2). Points closer
        than ``r_inner`` fall in the innermost ring; points beyond ``r_outer`` are not counted.
    rotation_invariant : bool
        Measure each point's angles from its tangent direction instead of the x axis.
    """

    n_radial: int = 5
    n_angular: int = 12
    r_inner: float = 0.125
    r_outer: float = 2.0
    rotation_invariant: bool = False

    def __post_init__(self) -> None:
        if self.n_radial < 1 or self.n_angular < 1:
            raise ConfigError(
                f"shape context bins: expected n_radial, n_angular >= 1, got "
                f"{self.n_radial}, {self.n_angular}"
            )
        if not 0 < self.r_inner < self.r_outer:
            raise ConfigError(
                f"shape context radii: expected 0 < r_inner < r_outer, got "
                f"{self.r_inner}, {self.r_outer}"
            )

    @property
    def n_bins(self) -> int:
        """Length of one descriptor."""
        return self.n_radial * self.n_angular


def shape_context(
    xy: np.ndarray,
    *,
    config: ShapeContextConfig = ShapeContextConfig(),
    tangents: np.ndarray | None = None,
) -> np.ndarray:
    """Log-polar shape context histogram of every point relative to all the others.

    Conventions: ``xy`` is ``(m, 2)`` float64 ``(x, y)`` pixels, y down; ``tangents`` are
    radians, ``atan2(dy, dx)``.

    Parameters
    ----------
    xy : (m, 2) array_like
        Sample points of one shape, m >= 2.
    config : ShapeContextConfig, keyword-only
        Bin layout and rotation invariance.
    tangents : (m,) array_like, keyword-only
        Tangent direction at each point; required when ``config.rotation_invariant``.

    Returns
    -------
    (m, n_radial * n_angular) float64
        Histograms normalised to sum 1 (a row with no counted neighbour stays zero). Bin
        ``r * n_angular + a`` holds radial ring ``r`` (0 innermost) and angular sector ``a``.
        Distances are divided by the mean distance over all pairs, so the descriptor is
        invariant to translation and scale (and to rotation with tangent-relative angles).

    References
    ----------
    S. Belongie, J. Malik, J. Puzicha, "Shape matching and object recognition using shape
    contexts", IEEE TPAMI 24(4), 2002, section 3.1.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    >>> h = shape_context(np.column_stack([np.cos(t), np.sin(t)]))
    >>> h.shape, bool(np.allclose(h.sum(axis=1), 1))
    ((50, 60), True)
    """
    xy = np.asarray(xy, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
        raise ConfigError(f"xy: expected (m, 2) points with m >= 2, got shape {xy.shape}")
    m = len(xy)
    d = xy[None, :, :] - xy[:, None, :]  # d[i, j] = xy[j] - xy[i]
    r = np.hypot(d[..., 0], d[..., 1])
    mean_r = r.sum() / (m * (m - 1))
    if not mean_r > 0:
        raise ConfigError("xy: all points coincide; a shape needs distinct points")
    r = r / mean_r
    theta = np.arctan2(d[..., 1], d[..., 0])
    if config.rotation_invariant:
        if tangents is None:
            raise ConfigError("tangents: required when rotation_invariant is set")
        theta = theta - np.asarray(tangents, dtype=np.float64)[:, None]
    edges = np.logspace(np.log10(config.r_inner), np.log10(config.r_outer), config.n_radial + 1)
    # Ring index: 0 for r < edges[1] (r < r_inner included), n_radial for r >= r_outer.
    ring = np.searchsorted(edges[1:], r, side="right")
    sector = np.floor(np.mod(theta, 2 * np.pi) * (config.n_angular / (2 * np.pi))).astype(np.intp)
    sector = np.minimum(sector, config.n_angular - 1)
    counted = (ring < config.n_radial) & ~np.eye(m, dtype=bool)
    rows = np.broadcast_to(np.arange(m)[:, None], (m, m))
    flat = rows[counted] * config.n_bins + ring[counted] * config.n_angular + sector[counted]
    hist = np.bincount(flat, minlength=m * config.n_bins).reshape(m, config.n_bins)
    hist = hist.astype(np.float64)
    total = hist.sum(axis=1, keepdims=True)
    np.divide(hist, total, out=hist, where=total > 0)
    return hist
