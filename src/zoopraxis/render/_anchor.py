"""Foot anchoring for walkers (Xu et al. section 5, Fig. 7b): the body advances so that the
feet on the ground stay where they are, instead of sliding at a constant speed.

- :func:`~zoopraxis.render._feet.find_feet` (in ``_feet``): the feet of one pose, the lowest
  extremities of its outline.
- :class:`AnchorTrack`: computed once per motion loop from a :class:`PoseLibrary`; for every
  loop position ``u`` (in steps, one step from one snapshot of the loop to the next), the
  distance the body has advanced along its heading so that the support foot stays fixed,
  and the vertical offset that keeps it on the ground line.

The paper anchors, for every two adjacent frames, the pair of diagonal feet whose distance
changes least. Which outline foot is left and which is right cannot be told from a side-view
silhouette, so automatic feet are paired among all feet on the ground (two planted feet keep
their distance whatever their sides); marked feet may come with their diagonal pairs, and
then only those pairs anchor. With one foot on the ground (a gallop's single support), that
foot anchors; with none (flight), the advance is interpolated between the neighbouring
contact phases.

Conventions: points are ``(x, y)`` float64 pixels on the canvas of the refined snapshots,
y down; masks and pictures are indexed ``[row, col]``; distances are canvas pixels along the
heading; loop positions ``u`` are in steps (``u = (t + start) * rate * len(loop)`` after the
lead-in); rates in cycles per second.

References
----------
X. Xu, L. Wan, X. Liu, T.-T. Wong, L. Wang, C.-S. Leung, "Animating animal motion from still",
ACM Transactions on Graphics 27(5), 2008, section 5 ("Rendering") and Fig. 7(b).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.render._feet import Feet, alpha_of, find_feet, foot_tip, match_feet, outline_points
from zoopraxis.warp import ThinPlateSpline

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Step:
    """What anchors one step of the loop (from snapshot ``a`` to the next, ``b``).

    Attributes
    ----------
    feet : tuple of int
        The anchoring feet, as positions in ``AnchorTrack.feet[i]`` (the feet of ``a``): two
        (the pair whose distance changed least), one (single support) or none (flight, or
        support feet that moved forward: the advance is interpolated).
    tips : (m, 2, 2) float64
        Their tips ``(x, y)`` in ``a`` and in ``b``, canvas pixels.
    advance : float
        How far the body advances along the heading over the step, canvas pixels.
    """

    feet: tuple[int, ...]
    tips: np.ndarray
    advance: float

    @property
    def contact(self) -> bool:
        return bool(self.feet)


@dataclass(frozen=True)
class AnchorTrack:
    """How far the body advances over a motion loop so that the support feet stay planted.

    Build it with :meth:`from_library`. Positions ``u`` are loop steps (floats; the pose
    between ``loop[floor(u)]`` and the next at ``u - floor(u)``); the track is periodic:
    ``distance(u + n) == distance(u) + stride`` and ``lift(u + n) == lift(u)`` for the loop's
    length ``n``.

    Attributes
    ----------
    loop : tuple of str
        The snapshot ids, cyclic.
    heading : (2,) float64
        Unit direction of travel on the canvas (``(1, 0)``: the animal faces +x).
    steps : tuple of Step
        What anchors each step, ``steps[i]`` from ``loop[i]`` to ``loop[(i + 1) % n]``.
    feet : tuple of Feet
        The feet of every snapshot of the loop.
    ground : float
        The ground line, canvas y: feet at or below ``ground - tolerance`` are on the ground.
    tolerance : float
        Pixels above the ground line a foot may be and still touch it.
    knots : (n + 1,) float64
        Distance at each snapshot, from 0 to :attr:`stride`, non-decreasing.
    lifts : (n + 1,) float64
        Vertical offset (canvas pixels, y down) at each snapshot that puts its lowest foot on
        the ground (interpolated through flight); the last equals the first.
    """

    loop: tuple[str, ...]
    heading: np.ndarray
    steps: tuple[Step, ...]
    feet: tuple[Feet, ...]
    ground: float
    tolerance: float
    knots: np.ndarray
    lifts: np.ndarray

    @property
    def stride(self) -> float:
        """Canvas pixels advanced along the heading in one cycle of the loop."""
        return float(self.knots[-1])

    @property
    def contact(self) -> np.ndarray:
        """``(n,)`` bool: which steps have a foot on the ground."""
        return np.array([s.contact for s in self.steps])

    def _split(self, u) -> tuple[np.ndarray, np.ndarray]:
        u = np.asarray(u, dtype=np.float64)
        if not np.isfinite(u).all():
            raise ConfigError("anchor track: loop positions u must be finite")
        n = len(self.loop)
        cycles = np.floor(u / n)
        return cycles, u - cycles * n

    def distance(self, u) -> np.ndarray | float:
        """Distance advanced along the heading at loop position ``u`` (steps, scalar or
        array), canvas pixels; 0 at ``u = 0``, non-decreasing, ``stride`` per cycle.

        Parameters
        ----------
        u : float or array_like
            Loop position(s) in steps (finite; any sign, the track is periodic).

        Returns
        -------
        float or ndarray of float64
            A float for a scalar ``u``, else an array of the shape of ``u``.

        Raises
        ------
        ConfigError
            A ``u`` that is not finite.
        """
        cycles, r = self._split(u)
        d = np.interp(r, np.arange(len(self.knots)), self.knots) + cycles * self.stride
        return float(d) if d.ndim == 0 else d

    def lift(self, u) -> np.ndarray | float:
        """Vertical offset (canvas pixels, y down) at loop position ``u`` that keeps the
        lowest foot on the ground line; periodic. Optional: add it to the body's y to stop
        feet sinking below or floating above the ground between the snapshots' poses.

        Parameters
        ----------
        u : float or array_like
            Loop position(s) in steps (finite; any sign, the track is periodic).

        Returns
        -------
        float or ndarray of float64
            A float for a scalar ``u``, else an array of the shape of ``u``.

        Raises
        ------
        ConfigError
            A ``u`` that is not finite.
        """
        _, r = self._split(u)
        v = np.interp(r, np.arange(len(self.lifts)), self.lifts)
        return float(v) if v.ndim == 0 else v

    def offset(self, u, *, lift: bool = True) -> np.ndarray:
        """``(..., 2)`` canvas displacement ``(x, y)`` of the body at ``u``: the distance
        along the heading, plus the lift in y when ``lift``.

        Parameters
        ----------
        u : float or array_like
            Loop position(s) in steps (finite; any sign, the track is periodic).
        lift : bool, keyword-only
            Add :meth:`lift` to y.

        Returns
        -------
        (..., 2) float64
            ``(x, y)`` canvas pixels (y down), one row per ``u``; ``(2,)`` for a scalar ``u``.

        Raises
        ------
        ConfigError
            A ``u`` that is not finite.
        """
        d = np.asarray(self.distance(u))[..., None] * self.heading
        if lift:
            d = d + np.stack([np.zeros_like(np.asarray(self.lift(u))), np.asarray(self.lift(u))], -1)
        return d

    def scale(self, placement: np.ndarray | None = None) -> float:
        """Picture pixels per canvas pixel along the heading under ``placement`` ((2, 3),
        canvas to picture); 1 without one.

        Parameters
        ----------
        placement : (2, 3) array_like, optional
            Canvas ``(x, y)`` to picture ``(x, y)``, acting on ``[x, y, 1]``.

        Returns
        -------
        float
            ``|placement[:, :2] @ heading|``; 1.0 for None.

        Raises
        ------
        ConfigError
            A placement that is not a finite ``(2, 3)`` map.
        """
        if placement is None:
            return 1.0
        m = np.asarray(placement, dtype=np.float64)
        if m.shape != (2, 3) or not np.isfinite(m).all():
            raise ConfigError(f"anchor track: placement must be a finite (2, 3) affine map, got shape {m.shape}")
        return float(np.linalg.norm(m[:, :2] @ self.heading))

    def rate_for_speed(self, speed: float, *, placement: np.ndarray | None = None) -> float:
        """The loop rate (cycles per second) at which a ground speed ``speed`` (pixels per
        second in the picture when ``placement`` is given, else canvas pixels) matches the
        stride: ``speed / stride``.

        Parameters
        ----------
        speed : float
            Ground speed, ``>= 0``, pixels per second.
        placement : (2, 3) array_like, optional, keyword-only
            Canvas to picture (see :meth:`scale`).

        Returns
        -------
        float
            Cycles per second.

        Raises
        ------
        ConfigError
            A negative or non-finite speed, or a bad placement.
        """
        speed = float(speed)
        if not np.isfinite(speed) or speed < 0:
            raise ConfigError(f"anchor track: speed must be >= 0 pixels a second, got {speed}")
        return speed / (self.stride * self.scale(placement))

    def speed_for_rate(self, rate: float, *, placement: np.ndarray | None = None) -> float:
        """The ground speed (pixels per second, in the picture when ``placement`` is given)
        that matches a loop rate of ``rate`` cycles per second: ``rate * stride``.

        Parameters
        ----------
        rate : float
            Cycles per second, ``>= 0``.
        placement : (2, 3) array_like, optional, keyword-only
            Canvas to picture (see :meth:`scale`).

        Returns
        -------
        float
            Pixels per second (picture pixels with ``placement``, else canvas pixels).

        Raises
        ------
        ConfigError
            A negative or non-finite rate, or a bad placement.
        """
        rate = float(rate)
        if not np.isfinite(rate) or rate < 0:
            raise ConfigError(f"anchor track: rate must be >= 0 cycles a second, got {rate}")
        return rate * self.stride * self.scale(placement)

    def rate_for_time(self, seconds: float, length: float, *, placement: np.ndarray | None = None) -> float:
        """The loop rate that covers ``length`` pixels (in the picture when ``placement`` is
        given) in ``seconds``.

        Parameters
        ----------
        seconds : float
            The time, ``> 0``.
        length : float
            The distance, ``>= 0``, pixels (picture pixels with ``placement``, else canvas).
        placement : (2, 3) array_like, optional, keyword-only
            Canvas to picture (see :meth:`scale`).

        Returns
        -------
        float
            Cycles per second: :meth:`rate_for_speed` of ``length / seconds``.

        Raises
        ------
        ConfigError
            ``seconds`` not positive and finite, a negative length, or a bad placement.
        """
        seconds = float(seconds)
        if not np.isfinite(seconds) or seconds <= 0:
            raise ConfigError(f"anchor track: seconds must be > 0, got {seconds}")
        return self.rate_for_speed(float(length) / seconds, placement=placement)

    @classmethod
    def from_library(cls, library, loop: Sequence[str], *, heading="auto",
                     feet: Mapping[str, np.ndarray] | None = None, pairs: Sequence[tuple[int, int]] | None = None,
                     n_feet: int = 4, ground: float | None = None, tolerance: float = 0.07,
                     search: float | None = None, reach: float = 0.35,
                     prominence: float = 0.06, separation: float = 0.08, snap: float = 5.0) -> "AnchorTrack":
        """The anchored advance over one motion loop.

        For every step of the loop, the feet of its first snapshot are carried to the second
        by the thin-plate spline of their corresponding points and matched to the feet found
        there (within ``search`` pixels); of those on the ground in both, the pair whose
        distance changed least anchors the step (one foot if only one is on the ground) and
        the body advances by minus their mean motion along the heading. Steps without a foot
        on the ground, or whose support feet moved forward, take an advance interpolated
        between the neighbouring contact steps. Within a step everything is linear, as the
        morph moves the corresponding points linearly.

        Parameters
        ----------
        library : PoseLibrary
            The refined snapshots and their corresponding outline points.
        loop : sequence of str
            Snapshot ids of the motion loop, cyclic, at least 2.
        heading : "auto" or (2,) float, keyword-only
            Direction of travel on the canvas. ``"auto"``: ``(1, 0)`` or ``(-1, 0)``,
            whichever the support feet push against (they move backwards).
        feet : mapping of id to (m, 2) float, optional, keyword-only
            Marked feet (e.g. from the project): for every snapshot of the loop, the same
            ``m`` feet ``(x, y)`` on the canvas in the same order (say front left, front
            right, hind left, hind right), used instead of finding them; each is moved onto
            the silhouette's bottom within ``snap`` pixels.
        pairs : sequence of (int, int), optional, keyword-only
            Diagonal pairs, as numbers of marked feet (``(0, 3), (1, 2)`` for the order
            above); only these pairs anchor (the paper's rule). Default: any two feet on
            the ground (automatic feet carry no left or right).
        n_feet, reach, prominence, separation, snap : keyword-only
            Passed to :func:`find_feet`.
        ground : float, optional, keyword-only
            The ground line's canvas y; default: the median over the loop of each
            snapshot's lowest foot.
        tolerance : float, keyword-only
            How far above the ground line a foot may be and touch it, as a fraction of the
            median silhouette height.
        search : float, optional, keyword-only
            How far, in pixels, a foot may be from where the correspondences carry it to in
            the next snapshot; default a tenth of the median silhouette height.

        Raises
        ------
        ConfigError
            A loop of fewer than 2 snapshots or with unknown ids, a bad heading, marked feet
            or pairs out of range, or no foot on the ground anywhere in the loop.
        """
        loop = tuple(loop)
        if len(loop) < 2:
            raise ConfigError(f"anchor track: the loop needs at least 2 snapshots, got {len(loop)}")
        unknown = sorted(set(loop) - set(library.pictures))
        if unknown:
            raise ConfigError(f"anchor track: no refined snapshot {', '.join(map(repr, unknown))} in the pose library")
        if not 0 <= tolerance < 1:
            raise ConfigError(f"anchor track: tolerance is a fraction of the height in [0, 1), got {tolerance}")
        points = [outline_points(library.points[s], f"snapshot {s!r}") for s in loop]
        k = len(points[0])
        if any(len(p) != k for p in points):
            raise ConfigError("anchor track: the snapshots of the loop must have the same number of outline points")
        alphas = [alpha_of(library.pictures[s], f"snapshot {s!r}") for s in loop]

        heights = [np.ptp(np.flatnonzero(a.any(1))) + 1 for a in alphas if a.any()]
        if not heights:
            raise ConfigError("anchor track: every snapshot of the loop is empty")
        height = float(np.median(heights))
        radius = 0.1 * height if search is None else float(search)
        if not np.isfinite(radius) or radius < 0:
            raise ConfigError(f"anchor track: search must be >= 0 pixels, got {search}")
        n = len(loop)
        if feet is not None:
            missing = sorted(set(loop) - set(feet))
            if missing:
                raise ConfigError(f"anchor track: marked feet missing for snapshot(s) {', '.join(map(repr, missing))}")
            marked = [np.asarray(feet[s], dtype=np.float64) for s in loop]
            m = len(marked[0])
            if any(f.ndim != 2 or f.shape != (m, 2) or not np.isfinite(f).all() for f in marked) or m < 1:
                raise ConfigError("anchor track: marked feet must be (m, 2) finite (x, y) positions, the same m feet "
                                  "in the same order for every snapshot of the loop")
            found = tuple(Feet(foot_tip(al, f, snap=snap), np.argmin(np.linalg.norm(
                f[:, None, :] - p[None, :, :], axis=2), axis=1).astype(np.intp)) for al, f, p in zip(alphas, marked, points))
        else:
            found = tuple(find_feet(p, al, n_feet=n_feet, reach=reach, prominence=prominence, separation=separation, snap=snap,
                                    name=f"snapshot {s!r}") for p, al, s in zip(points, alphas, loop))
        if pairs is not None:
            if feet is None:
                raise ConfigError("anchor track: diagonal pairs need marked feet (feet=...) to refer to")
            pairs = {tuple(sorted((int(a), int(b)))) for a, b in pairs}
            if any(not (0 <= a < m and 0 <= b < m) or a == b for a, b in pairs):
                raise ConfigError(f"anchor track: every pair must hold two different marked feet, numbers in "
                                  f"[0, {m}), got {sorted(pairs)}")

        tol = tolerance * height
        lowest = np.array([f.xy[:, 1].max() if len(f) else -np.inf for f in found])
        if ground is None:
            if not np.isfinite(lowest).any():
                raise ConfigError("anchor track: no feet found in any snapshot of the loop; mark them (feet=...)")
            ground = float(np.median(lowest[np.isfinite(lowest)]))
        ground = float(ground)

        raw = []  # per step: (feet numbers in a, tips (m, 2, 2))
        for i in range(n):
            fa, fb = found[i], found[(i + 1) % n]
            if feet is not None:
                matches = [(j, j) for j in range(len(fa))]
            elif len(fa) and len(fb):
                tps = ThinPlateSpline.fit(points[i], points[(i + 1) % n], smoothing=float(library.smoothing))
                matches = match_feet(tps.transform(fa.xy), fb.xy, radius)
            else:
                matches = []
            on = [(p, fa.xy[p], fb.xy[q]) for p, q in sorted(matches)
                  if fa.xy[p, 1] >= ground - tol and fb.xy[q, 1] >= ground - tol]
            chosen = _support(on, pairs)
            raw.append((tuple(j for j, *_ in chosen), np.array([[ta, tb] for _, ta, tb in chosen]).reshape(-1, 2, 2)))

        motion = np.array([t[:, 1, :].mean(0) - t[:, 0, :].mean(0) if len(t) else (0.0, 0.0) for _, t in raw])
        contact = np.array([bool(j) for j, _ in raw])
        if not contact.any():
            raise ConfigError(f"anchor track: no foot touches the ground (y >= {ground - tol:.1f}) in any step of the "
                              "loop; give the ground line (ground=...) or mark the feet (feet=...)")
        if isinstance(heading, str):
            if heading != "auto":
                raise ConfigError(f"anchor track: heading must be 'auto' or a (2,) direction, got {heading!r}")
            heading = np.array([-1.0 if motion[contact, 0].sum() > 0 else 1.0, 0.0])
        heading = np.asarray(heading, dtype=np.float64)
        if heading.shape != (2,) or not np.isfinite(heading).all() or np.linalg.norm(heading) == 0:
            raise ConfigError(f"anchor track: heading must be a non-zero finite (x, y) direction, got {heading!r}")
        heading = heading / np.linalg.norm(heading)

        advance = -(motion @ heading)
        good = contact & (advance >= 0)
        if not good.any():
            raise ConfigError("anchor track: the feet on the ground move forward in every step of the loop; "
                              "is the heading right (heading=...)?")
        if (contact & ~good).any():
            logger.debug("anchor track: steps %s: support feet moved forward; advance interpolated",
                         np.flatnonzero(contact & ~good).tolist())
        advance = _fill_cyclic(np.where(good, advance, np.nan))
        steps = tuple(Step(j if g else (), t if g else np.zeros((0, 2, 2)), float(a))
                      for (j, t), g, a in zip(raw, good, advance))
        knots = np.concatenate([[0.0], np.cumsum(advance)])

        touching = np.where(lowest >= ground - tol, ground - lowest, np.nan)
        if np.isnan(touching).all():
            touching = np.zeros(n)
        lifts = _fill_cyclic(touching)
        return cls(loop, heading, steps, found, ground, tol, knots, np.append(lifts, lifts[0]))


def _support(on: list, pairs: set | None) -> list:
    """The anchoring feet among those on the ground: the pair whose distance changes least
    (only the given pairs, if any), else the lowest single foot."""
    if len(on) >= 2:
        best, change = None, np.inf
        for f, g in combinations(on, 2):
            if pairs is not None and tuple(sorted((f[0], g[0]))) not in pairs:
                continue
            dc = abs(np.linalg.norm(g[2] - f[2]) - np.linalg.norm(g[1] - f[1]))
            if dc < change:
                best, change = [f, g], dc
        if best is not None:
            return best
    if on:
        return [max(on, key=lambda f: f[1][1] + f[2][1])]
    return []


def _fill_cyclic(values: np.ndarray) -> np.ndarray:
    """NaNs of a cyclic sequence filled linearly between the known neighbours on either side."""
    values = np.asarray(values, dtype=np.float64)
    n = len(values)
    known = np.flatnonzero(~np.isnan(values))
    if len(known) == n:
        return values
    xs = np.concatenate([known - n, known, known + n])
    return np.interp(np.arange(n), xs, np.tile(values[known], 3))
