"""Snakes: body-wave motion learned from a sequence and synthesised for as long as wanted
(Panagiotakis and Tziritas, section 2.3.1).

:func:`learn_wave` measures a :class:`WaveModel` from a :class:`SkeletonSequence`: the
states (the shape coefficients of every frame), the spacing, the radii, the speed and how
fast the angles change. :func:`synthesise_wave` walks a roadmap of states built from them
(Eq. 1-6), interpolates in-between states so that no angle jumps, turns the body to its
path (the centre of mass moves along a cubic spline, the head points along its velocity)
and, for a land snake, applies the head-to-tail rule of Eq. 7-8: the angle at skeleton
point s follows the angle that the point ahead of it had a moment before, so the wave the
head makes runs down the body.

Eq. 7 as printed, ``m(s) = 1 - exp(-(c s / N)^6)``, is 0 at the head and 1 at the tail,
which contradicts the text around it (m is one near the head, zero near the tail, and the
rule ``A_f(t, s) ~ A_f(t - 1, s - 1)`` holds for s beyond p); :func:`head_weight` uses
``m(s) = exp(-(c s / N)^6)``, which is what the text describes (p ~ N / c). The rule moves
the wave one skeleton point per step; here a step is ``delta = v / r`` points per frame (v
the speed in pixels per frame, r the spacing), the delayed angle interpolated along s, so
the wave runs down the body as fast as the body moves along its path (delta = 1 is the
paper's rule).

Conventions: skeleton points ``(x, y)`` in the sequence's unit (pixels, y down), head first;
A(s) as in :mod:`zoopraxis.motion._wave`; a heading is the direction of travel,
``atan2(dy, dx)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from zoopraxis.body._mesh import DEFAULT_ECCENTRICITY
from zoopraxis.errors import ConfigError
from zoopraxis.motion._body import BodyMotion, as_points3
from zoopraxis.motion._roadmap import build_roadmap, interpolate_path, state_angles
from zoopraxis.motion._sequence import SkeletonSequence
from zoopraxis.motion._wave import EXTENSION, N_COEFFICIENTS, fit_wave, segment_angles, skeleton_from_angles

#: The kinds of body-wave motion.
WAVE_KINDS = ("snake", "water-snake")
#: The range c of Eq. 7 is drawn from, and how often (seconds) it is drawn again.
C_RANGE = (4.0, 8.0)
C_PERIOD = 1.5
#: Seconds over which the leading point's drift from the path's heading is averaged out (chosen
#: by eye on the worm among 1, 3, 6 and 12 s: 1 s leaves the trail nearly straight, 6 s and more
#: let the body wander off its path).
DRIFT_S = 3.0
#: The tongue's full length and its radius, as fractions of the body length.
TONGUE_LENGTH = 0.06
TONGUE_RADIUS = 0.003
#: Quantile of the measured per-second angle changes that bounds the synthesised ones.
RATE_QUANTILE = 0.95


@dataclass(frozen=True, eq=False)
class WaveModel:
    """A body wave learned from a sequence.

    Attributes
    ----------
    states : (T, c - 1) complex128
        C(1..c - 1) of every usable frame (the rotation dropped).
    n_angles : int
        K - 1.
    spacing : float
        r, the median spacing of the skeleton points (the sequence's unit).
    radii : (K,) float64
        The median d(p) of each point, in the sequence's unit (zeros for a midline file).
    speed : float
        Mean speed of the centre of the points, body lengths per second.
    rate : float
        How fast the shape's angles change, radians per second (the ``RATE_QUANTILE`` of
        ``|dA/dt|`` between consecutive frames, the rotation taken out).
    fit : dict
        :meth:`~zoopraxis.motion.WaveFit.summary` of the sequence.
    source : str
        What the sequence was read from.
    unit : str
        The unit of ``spacing`` and ``radii``.
    extension : float
        The periodic extension the states were measured with.
    """

    states: np.ndarray
    n_angles: int
    spacing: float
    radii: np.ndarray
    speed: float
    rate: float
    fit: dict = field(default_factory=dict)
    source: str = ""
    unit: str = "px"
    extension: float = EXTENSION

    @property
    def length(self) -> float:
        """Body length, ``n_angles * spacing``."""
        return self.n_angles * self.spacing


def learn_wave(seq: SkeletonSequence, *, n_coefficients: int = N_COEFFICIENTS,
               extension: float = EXTENSION) -> WaveModel:
    """Measure a body wave from a skeleton sequence.

    Parameters
    ----------
    seq : SkeletonSequence
        At least 3 usable frames.
    n_coefficients : int, keyword-only
        Coefficients kept, the rotation included (the paper: 8).
    extension : float, keyword-only
        The periodic extension.

    Returns
    -------
    WaveModel
    """
    try:
        fit = fit_wave(seq.points, n_coefficients=n_coefficients, extension=extension)
    except ConfigError as exc:
        if not str(exc).startswith("n_coefficients:") or not seq.source:
            raise
        raise ConfigError(f"{seq.source}: {seq.points.shape[1]} points a frame are too few for a body wave of "
                          f"{n_coefficients} Fourier coefficients; give each frame more points") from None
    a, r = segment_angles(seq.points)
    shape = a - a.mean(axis=1, keepdims=True)
    dt = np.diff(seq.frames) / seq.fps
    rates = np.abs(np.diff(shape, axis=0)) / dt[:, None]
    near = np.diff(seq.frames) <= 1 if (np.diff(seq.frames) <= 1).any() else np.ones(len(dt), bool)
    rate = float(np.quantile(rates[near], RATE_QUANTILE))
    return WaveModel(states=fit.coefficients[:, 1:], n_angles=a.shape[1], spacing=float(np.median(r)),
                     radii=np.median(seq.radii, axis=0), speed=seq.speed(), rate=rate, fit=fit.summary(),
                     source=seq.source, unit=seq.unit, extension=extension)


def head_weight(n_points: int, c: float) -> np.ndarray:
    """m(s) of Eq. 7 as the text describes it: 1 at the head, falling to 0 beyond p ~ N / c.

    Parameters
    ----------
    n_points : int
        N, the angles along the body.
    c : float
        Where the rule takes over (1 <= c <= N).

    Returns
    -------
    (N,) float64
        ``exp(-(c s / N)^6)`` for s = 0 .. N - 1.
    """
    s = np.arange(int(n_points)) / float(n_points)
    return np.exp(-((float(c) * s) ** 6))


def follow_head(computed: np.ndarray, delta: float, c: np.ndarray) -> np.ndarray:
    """Eq. 8: ``A_f(t, s) = m(s) A_c(t, s) + (1 - m(s)) A_f(t - 1, s - delta)``.

    Parameters
    ----------
    computed : (F, N) array_like
        A_c, the roadmap's angles per frame, head first.
    delta : float
        Skeleton points the wave moves per frame (the paper's rule: 1).
    c : (F,) array_like
        Eq. 7's c in each frame.

    Returns
    -------
    (F, N) float64
        A_f; the first frame is A_c's.
    """
    ac = np.asarray(computed, np.float64)
    f, n = ac.shape
    out = np.empty_like(ac)
    out[0] = ac[0]
    s = np.arange(n) - float(delta)
    for t in range(1, f):
        m = head_weight(n, c[t])
        delayed = np.interp(s, np.arange(n), out[t - 1])  # s - delta < 0 holds the head's value (m ~ 1 there)
        out[t] = m * ac[t] + (1.0 - m) * delayed
    return out


def c_schedule(n_frames: int, fps: float, *, c_range=C_RANGE, period: float = C_PERIOD, seed: int = 0) -> np.ndarray:
    """Eq. 7's c over time: drawn anew every ``period`` seconds, uniform in ``c_range``,
    and eased from one draw to the next (a cosine), so the body does not jerk.

    Parameters
    ----------
    n_frames : int
        Frames.
    fps : float
        Frames per second.
    c_range : (lo, hi), keyword-only
        The range of c.
    period : float, keyword-only
        Seconds between draws.
    seed : int, keyword-only
        For the draws.

    Returns
    -------
    (n_frames,) float64
    """
    rng = np.random.default_rng(seed)
    step = max(1, int(round(period * fps)))
    knots = rng.uniform(c_range[0], c_range[1], n_frames // step + 2)
    t = np.arange(n_frames) / step
    i = t.astype(int)
    w = 0.5 - 0.5 * np.cos(np.pi * (t - i))
    return knots[i] * (1 - w) + knots[i + 1] * w


def moving_average(x: np.ndarray, window: int) -> np.ndarray:
    """A centred moving average of ``x`` over ``window`` samples (the ends average what there is).

    Parameters
    ----------
    x : (F,) array_like
    window : int

    Returns
    -------
    (F,) float64
    """
    x = np.asarray(x, np.float64)
    half = int(window) // 2
    c = np.r_[0.0, np.cumsum(x)]
    i = np.arange(len(x))
    lo, hi = np.maximum(i - half, 0), np.minimum(i + half + 1, len(x))
    return (c[hi] - c[lo]) / (hi - lo)


def leader_points(c: np.ndarray, n_angles: int) -> np.ndarray:
    """p of Eq. 7 in each frame: the skeleton point from which on the head-to-tail rule
    holds, ``round(N / c)`` (where ``m(s)`` has fallen to 1/e), within the body.

    Parameters
    ----------
    c : (F,) array_like
        Eq. 7's c per frame.
    n_angles : int
        N.

    Returns
    -------
    (F,) int64
    """
    return np.clip(np.round(n_angles / np.asarray(c, np.float64)).astype(np.int64), 0, int(n_angles) - 1)


def trail(angles: np.ndarray, spacing: float, step: float, start, leader: np.ndarray) -> np.ndarray:
    """Skeleton points of a body led by its point p: p moves ``step`` per frame along the
    body's direction there (``A(t, p) + pi``, toward the head) and the body hangs from it by
    the angles. With the head-to-tail rule every point behind p then follows p's trail, as a
    land snake's body follows its front (little slip sideways); the front sways.

    Parameters
    ----------
    angles : (F, N) array_like
        A_f per frame.
    spacing : float
        r.
    step : float
        How far p moves per frame.
    start : (x, y)
        Where the first frame's centre of mass is.
    leader : (F,) int array_like
        p in each frame (:func:`leader_points`).

    Returns
    -------
    (F, N + 1, 2) float64
    """
    a = np.asarray(angles, np.float64)
    rel = skeleton_from_angles(a, spacing)  # head at the origin
    out = np.empty_like(rel)
    out[0] = rel[0] - rel[0].mean(axis=0) + np.asarray(start, np.float64)
    for t in range(1, len(a)):
        p = int(leader[t])
        d = a[t, p] + np.pi
        at = out[t - 1, p] + step * np.array([np.cos(d), np.sin(d)])
        out[t] = rel[t] - rel[t, p] + at
    return out


def centre_path(points: np.ndarray, n_frames: int, fps: float, speed: float):
    """Positions and headings along a path through ``points`` (a cubic spline by arc length,
    :class:`scipy.interpolate.CubicSpline`), travelled at ``speed`` units per second.

    Parameters
    ----------
    points : (P, 2) array_like
        Waypoints ``(x, y)``; two points give a straight line.
    n_frames : int
        Frames.
    fps : float
        Frames per second.
    speed : float
        Units per second along the path (the path ends where it ends: the last point holds).

    Returns
    -------
    centre : (n_frames, 2) float64
        Where the centre of mass is in each frame.
    heading : (n_frames,) float64
        The direction of the spline's velocity there (radians).
    """
    from scipy.interpolate import CubicSpline

    p = np.asarray(points, np.float64)
    if len(p) < 2:
        raise ConfigError("path: needs at least two points")
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    if (seg <= 0).any():
        raise ConfigError("path: two consecutive points coincide")
    s = np.r_[0.0, np.cumsum(seg)]
    spline = CubicSpline(s, p, bc_type="natural" if len(p) > 2 else "not-a-knot")
    at = np.minimum(np.arange(n_frames) * speed / fps, s[-1])
    vel = spline(at, 1)
    return spline(at), np.arctan2(vel[:, 1], vel[:, 0])


def synthesise_wave(model: WaveModel, *, seconds: float, fps: float = 30.0, kind: str = "snake",
                    n_states: int = 1000, c_range=C_RANGE, seed: int = 0, roadmap=None) -> tuple[np.ndarray, dict]:
    """Skeleton points of a synthesised body wave, frame by frame: the prototype motion along
    a straight line, +x, the centre of mass starting at the origin.

    A land snake's body trails its front, so its motion is run for as long as the wave takes
    to travel the body before the first frame returned (the rule would otherwise drag the
    first frame's shape along behind it).

    Parameters
    ----------
    model : WaveModel
        What was learned (:func:`learn_wave`).
    seconds : float, keyword-only
        Duration (> 0).
    fps : float, keyword-only
        Frames per second of the result.
    kind : {"snake", "water-snake"}, keyword-only
        ``"snake"`` (land: the head-to-tail rule of Eq. 7-8) or ``"water-snake"`` (the plain
        roadmap motion).
    n_states : int, keyword-only
        Random states of the roadmap.
    c_range : (lo, hi), keyword-only
        The range of Eq. 7's c (land snakes).
    seed : int, keyword-only
        For the roadmap, the walk and c.
    roadmap : Roadmap, keyword-only
        A roadmap built from ``model`` already (:func:`~zoopraxis.motion.build_roadmap`);
        None: one of ``n_states`` random states, seeded by ``seed``.

    Returns
    -------
    points : (F, K, 2) float64
        ``(x, y)`` per frame, head first, in the model's unit.
    info : dict
        JSON-ready: the states passed, the largest per-frame angle change, the speed, c.
    """
    if kind not in WAVE_KINDS:
        raise ConfigError(f"kind: expected one of {', '.join(WAVE_KINDS)}, got {kind!r}")
    if not (np.isfinite(seconds) and seconds > 0):
        raise ConfigError(f"seconds: expected a duration > 0, got {seconds!r}")
    if not (np.isfinite(fps) and fps > 0):
        raise ConfigError(f"fps: expected frames per second > 0, got {fps!r}")
    wanted = max(2, int(round(seconds * fps)))
    length = model.length
    speed = model.speed * length  # units per second
    delta = speed / fps / model.spacing  # skeleton points the wave travels per frame
    warm = int(np.ceil(model.n_angles / max(delta, 1e-9))) if kind == "snake" else 0
    if warm > 20 * wanted + 2000:
        raise ConfigError(f"the learned speed ({model.speed:.3g} body lengths per second) is too slow for the "
                          "head-to-tail rule to cross the body; learn from a sequence in which the animal travels")
    n_frames = wanted + warm
    if roadmap is None:
        roadmap = build_roadmap(model.states, n_states, n_angles=model.n_angles, extension=model.extension, seed=seed)
    step = model.rate / fps
    # enough states for the whole duration: each leg takes at least one frame
    walk = roadmap.walk(n_frames, seed=seed + 1)
    per_frame, reached = interpolate_path(roadmap.states, walk, step)
    per_frame = per_frame[:n_frames]
    legs = int((reached < n_frames).sum())
    shape = state_angles(per_frame, model.n_angles, extension=model.extension)
    way = np.array([[0.0, 0.0], [max(speed * n_frames / fps, length), 0.0]])
    centre, heading = centre_path(way, n_frames, fps, speed)
    if kind == "snake":
        # p's direction sways about the path's heading: its angle less its own slow drift (a
        # centred moving average over DRIFT_S), so the trail it leaves runs along the path
        cs = c_schedule(n_frames, fps, c_range=c_range, seed=seed + 2)
        lead = leader_points(cs, model.n_angles)
        at_p = shape[np.arange(n_frames), lead]
        drift = moving_average(at_p, max(1, int(round(DRIFT_S * fps))))
        computed = shape - drift[:, None] + np.pi + heading[:, None]
        angles = follow_head(computed, delta, cs)[warm:]
        points = trail(angles, model.spacing, speed / fps, centre[0], lead[warm:])
        heading, cs = heading[warm:], cs[warm:]
    else:
        # segments point tailwards: the head's direction is A(0) + pi; the body's mean
        # direction is the path's, its centre of mass on the path
        angles = shape + np.pi + heading[:, None]
        body = skeleton_from_angles(angles, model.spacing)
        points = body - body.mean(axis=1, keepdims=True) + centre[:, None, :]
    change = float(np.abs(np.diff(angles - heading[:, None], axis=0)).max())
    info = {"kind": kind, "frames": wanted, "warm_up_frames": warm, "fps": fps, "states_in_roadmap": len(roadmap.states),
            "measured_states": roadmap.measured, "rejected_random_states": roadmap.rejected,
            "states_passed": legs, "distinct_states_passed": int(len(set(walk[:legs].tolist()))),
            "largest_angle_change_per_frame_rad": round(float(change), 5),
            "angle_change_bound_per_frame_rad": round(float(step), 5),
            "speed_body_lengths_per_s": round(model.speed, 4),
            "wave_points_per_frame": round(float(delta), 4) if kind == "snake" else None,
            "c_range": list(c_range) if kind == "snake" else None}
    return points, info


def wave_motion(model: WaveModel, *, seconds: float, fps: float = 30.0, kind: str = "snake", length_m: float = 1.0,
                radii=None, tongue: bool = True, seed: int = 0, n_states: int = 1000,
                name: str = "snake") -> BodyMotion:
    """A synthesised body wave as a :class:`BodyMotion` (view ``"top"``, one part) of a body
    ``length_m`` metres long.

    Parameters
    ----------
    model : WaveModel
        What was learned.
    seconds, fps, kind, seed, n_states : keyword-only
        As for :func:`synthesise_wave`.
    length_m : float, keyword-only
        The body's length in metres (the model's unit is scaled to it).
    radii : (K,) array_like, keyword-only
        d(p) along the body in the model's unit; None: the model's own, or where it has none
        (a midline file) a snake's: 4% of the length, rounded at the head and tapering to
        the tail.
    tongue : bool, keyword-only
        Add the tongue (a second part, ``"tongue"``: a cylinder from the head along its
        direction, :data:`TONGUE_LENGTH` of the body at most, its length drawn from
        :func:`~zoopraxis.motion.default_chain`).
    name : str, keyword-only
        The animal's name.

    Returns
    -------
    BodyMotion
        ``rest`` is the body straight along +x (the bind pose), ``frames`` the motion.
    """
    points, info = synthesise_wave(model, seconds=seconds, fps=fps, kind=kind, n_states=n_states, seed=seed)
    k = model.n_angles + 1
    if radii is None:
        radii = model.radii if np.asarray(model.radii).max(initial=0) > 0 else snake_radii(k, model.length)
    radii = np.asarray(radii, np.float64)
    if radii.shape != (k,):
        raise ConfigError(f"radii: expected {k} values, got shape {radii.shape}")
    rest = as_points3(np.c_[-np.arange(k) * model.spacing + model.length / 2, np.zeros(k)])
    info = dict(info, learned_from=model.source, fit=model.fit, unit=model.unit,
                body_length_m=length_m, angle_rate_rad_per_s=round(model.rate, 4))
    parts = {"names": ["body"], "parents": [None], "rest": [rest], "radii": [radii], "frames": [as_points3(points)]}
    if tongue:
        from zoopraxis.motion._tongue import default_chain

        out = default_chain(fps).lengths(len(points), seed=seed + 3)
        head_r = float(radii[: max(2, k // 10)].max())
        r_t = TONGUE_RADIUS * model.length
        lift = DEFAULT_ECCENTRICITY * (head_r - r_t)  # the tongue at the height of the head's centre

        def tongue_points(head, toward, amount):
            d = toward / np.linalg.norm(toward, axis=-1, keepdims=True)
            reach = (0.02 + np.asarray(amount)[..., None]) * TONGUE_LENGTH * model.length
            return np.stack([as_points3(head, lift), as_points3(head + reach * d, lift)], axis=-2)

        parts["names"].append("tongue")
        parts["parents"].append(0)
        parts["rest"].append(tongue_points(rest[0, :2], rest[0, :2] - rest[1, :2], 1.0))
        parts["radii"].append(np.full(2, r_t))
        parts["frames"].append(tongue_points(points[:, 0], points[:, 0] - points[:, 1], out))
        info["tongue_out_fraction"] = round(float((out > 0).mean()), 3)
        info["tongue_chain"] = "default_chain: a flick pattern written down, not measured"
    return BodyMotion(names=tuple(parts["names"]), parents=tuple(parts["parents"]), rest=tuple(parts["rest"]),
                      radii=tuple(parts["radii"]), frames=tuple(parts["frames"]), fps=float(fps), view="top",
                      scale=float(length_m) / model.length, name=name, info=info)


def snake_radii(n_points: int, length: float) -> np.ndarray:
    """A snake's half-widths along its body: 4% of the length at most, a rounded head, a
    tail tapering over its last third.

    Parameters
    ----------
    n_points : int
        K.
    length : float
        Body length (the unit of the result).

    Returns
    -------
    (K,) float64
    """
    s = np.linspace(0.0, 1.0, int(n_points))
    head = np.sqrt(np.clip(s / 0.06, 0.0, 1.0))
    tail = np.clip((1.0 - s) / 0.35, 0.0, 1.0) ** 0.8
    return 0.04 * length * np.maximum(np.minimum(head, tail), 0.08)
