"""Trajectories: where an individual goes, parametrised by distance travelled.

A trajectory is drawn by the user as a polyline in picture coordinates (paper section 5);
``smooth`` passes a cubic spline through its points instead (chord-length parameters). It
is resampled densely and walked by arc length, so speed is in pixels per second whatever
the spacing of the drawn points. Past its end an open trajectory stops, returns
(ping-pong) or wraps to its start; a closed one goes round.

Conventions: points are ``(x, y)`` float64 pixels of the picture, y down; angles are in
radians, measured from +x toward +y (clockwise on screen).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import make_interp_spline

from zoopraxis.errors import ConfigError

ENDS = ("stop", "return", "wrap")
#: Spacing of the dense resampling, pixels.
RESOLUTION = 1.0


@dataclass(frozen=True)
class Trajectory:
    """A path to walk by arc length (build it with :meth:`from_points`).

    Attributes
    ----------
    xy : (n, 2) float64
        Densely resampled points (the first repeated at the end when ``closed``).
    arc : (n,) float64
        Arc length at each point, from 0 to :attr:`length`.
    closed : bool
    end : {"stop", "return", "wrap"}
        What an open trajectory does past its end.
    """

    xy: np.ndarray
    arc: np.ndarray
    closed: bool = False
    end: str = "stop"

    @property
    def length(self) -> float:
        return float(self.arc[-1])

    @classmethod
    def from_points(cls, points, *, smooth: bool = False, closed: bool = False, end: str = "stop",
                    name: str = "trajectory") -> "Trajectory":
        """A trajectory through ``points`` (``(k, 2)`` ``(x, y)``, at least 2 distinct).

        Conventions: points are ``(x, y)`` float64 pixels of the picture, y down.

        Parameters
        ----------
        points : (k, 2) array_like
            The drawn polyline's vertices ``(x, y)``; repeated neighbours are dropped.
        smooth : bool, keyword-only
            Pass a cubic spline through the points (chord-length parameters, resampled every
            :data:`RESOLUTION` pixels) instead of the polyline; periodic when ``closed``.
        closed : bool, keyword-only
            A loop: the last point joins the first (a repeated first point is dropped).
        end : {"stop", "return", "wrap"}, keyword-only
            What an open trajectory does past its end.
        name : str, keyword-only
            How errors name the trajectory.

        Returns
        -------
        Trajectory

        Raises
        ------
        ConfigError
            Fewer than 2 distinct points, non-finite points, or an unknown ``end``.

        Examples
        --------
        >>> walk = Trajectory.from_points([[0, 0], [10, 0], [10, 10]])
        >>> walk.length, walk.position(15.0)
        (20.0, array([10.,  5.]))
        """
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2 or not np.isfinite(pts).all():
            raise ConfigError(f"{name}: expected a list of finite [x, y] points, got shape {pts.shape}")
        if end not in ENDS:
            raise ConfigError(f"{name}: end must be one of {', '.join(ENDS)}, got {end!r}")
        keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-9]
        pts = pts[keep]
        if closed and len(pts) > 2 and np.linalg.norm(pts[0] - pts[-1]) < 1e-9:
            pts = pts[:-1]
        if len(pts) < 2:
            raise ConfigError(f"{name}: needs at least 2 distinct points, got {len(pts)}")
        if closed:
            pts = np.vstack([pts, pts[:1]])
        if smooth and len(pts) >= 3:
            chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
            degree = min(3, len(pts) - 1)
            spline = make_interp_spline(chord, pts, k=degree, bc_type="periodic" if closed and len(pts) > 3 else None)
            u = np.linspace(0.0, chord[-1], max(8, int(np.ceil(chord[-1] / RESOLUTION)) + 1))
            pts = spline(u)
        steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        arc = np.r_[0.0, np.cumsum(steps)]
        return cls(pts, arc, closed, end)

    def _wrap(self, distance: np.ndarray) -> np.ndarray:
        d = np.asarray(distance, dtype=np.float64)
        L = self.length
        if self.closed or self.end == "wrap":
            return np.mod(d, L)
        if self.end == "return":
            m = np.mod(d, 2 * L)
            return np.where(m <= L, m, 2 * L - m)
        return np.clip(d, 0.0, L)

    def fraction(self, distance) -> np.ndarray:
        """Where ``distance`` pixels of travel put the walker along the path, as a fraction
        of its length (0 at the start, 1 at the end; ends and wraps as :meth:`position`).

        Parameters
        ----------
        distance : float or array_like
            Pixels travelled from the start (any value: past the ends as ``end`` says).

        Returns
        -------
        float64 or ndarray of float64
            In [0, 1], the shape of ``distance``.
        """
        return self._wrap(distance) / self.length

    def position(self, distance) -> np.ndarray:
        """``(x, y)`` after travelling ``distance`` pixels (scalar or array).

        Parameters
        ----------
        distance : float or array_like
            Pixels travelled from the start (any value: past the ends as ``end`` says).

        Returns
        -------
        (..., 2) float64
            ``(x, y)`` pixels of the picture, one row per distance; ``(2,)`` for a scalar.
        """
        d = self._wrap(distance)
        return np.stack([np.interp(d, self.arc, self.xy[:, 0]), np.interp(d, self.arc, self.xy[:, 1])], axis=-1)

    def heading(self, distance, *, window: float = 6.0) -> np.ndarray:
        """Direction of travel (radians) after ``distance`` pixels: the chord over
        ``window`` pixels around it (on the way back of a returning trajectory it points
        back; at a stop, the last direction).

        Parameters
        ----------
        distance : float or array_like
            Pixels travelled from the start (any value: past the ends as ``end`` says).
        window : float, keyword-only
            Length in pixels of the chord the direction is taken over.

        Returns
        -------
        float64 or ndarray of float64
            Radians in [-pi, pi], from +x toward +y (clockwise on screen, y down), the shape
            of ``distance``.

        Examples
        --------
        >>> float(Trajectory.from_points([[0, 0], [0, 10]]).heading(5.0))  # straight down the picture
        1.5707963267948966
        """
        d = np.asarray(distance, dtype=np.float64)
        if not self.closed and self.end == "stop":
            d = np.clip(d, window / 2, max(window / 2, self.length - window / 2))
        v = self.position(d + window / 2) - self.position(d - window / 2)
        return np.arctan2(v[..., 1], v[..., 0])
