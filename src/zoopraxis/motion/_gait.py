"""A legged gait measured from an image sequence: which legs stand and which swing, frame by
frame (the leg-state table of Panagiotakis and Tziritas, section 2.3.2, Figure 10), its
period, the legs' phases and the joint-angle limits.

Legs are numbered as the paper's ``L_1 .. L_4``: :data:`LEGS` ``= ("FL", "HL", "FR", "HR")``
(front left, hind left, front right, hind right), so that the paper's rule
``L_3(t) = L_1(t - T/2)``, ``L_4(t) = L_2(t - T/2)`` says that the right leg of each girdle
moves half a period after the left one (true of every symmetric gait: walk, trot, pace).

Conventions: points are ``(x, y)`` float64 pixels of the sequence's frames, origin at the centre
of the top-left pixel, y down (BADJA's ``[row, col]`` full-resolution joints are converted
through :func:`zoopraxis.body.rc_to_xy` and scaled to the frames' size). Angles are radians in
the animal's own frame: x forward (from the hind girdle to the front girdle), y toward the
ground, so that a leg straight down is at ``pi/2`` and a leg reaching forward is below
``pi/2``. Time is in frames of the clip unless a name says ``_s`` (seconds, at :attr:`Gait.fps`).

References
----------
C. Panagiotakis and G. Tziritas, "Construction of Animal Models and Motion Synthesis in 3D
Virtual Environments using Image Sequences", section 2.3.2 (leg states, period, phase rule,
motion limits). B. Biggs et al., "Creatures great and SMAL", ACCV 2018 (BADJA joints).
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.motion._badja import BADJA_LEGS, _apply, camera_motion, read_badja

#: The paper's legs 1..4: front left, hind left, front right, hind right.
LEGS = ("FL", "HL", "FR", "HR")

#: DAVIS is 24 frames per second.
DAVIS_FPS = 24.0

#: Default threshold on a paw's speed over the ground, body lengths per second, above which
#: the leg is moving (state 1).
MOVING_SPEED = 0.35


@dataclass(frozen=True, eq=False)
class Gait:
    """A leg gait: the leg-state table, its period, the legs' phases and the motion limits.

    Attributes
    ----------
    legs : tuple of str
        The legs, the paper's ``L_1 .. L_4`` in order (:data:`LEGS`).
    table : (4, F) int8
        ``L_i(t)``: 0 static (the paw stands on the ground), 1 moving, -1 unknown (the paw is
        not seen there), one column per frame of :attr:`frames`.
    frames : (F,) int
        The clip's frame index of each column.
    fps : float
        Frames per second of the clip the gait was measured on (of the pattern's frames for a
        default gait).
    period_frames : float or None
        T in frames; None when the data hold less than one cycle (then see ``info``).
    phases : tuple of (float or None)
        Each leg's lag behind leg 1 as a fraction of T in [0, 1) (leg 1: 0): leg i repeats
        leg 1's states ``phases[i] * T`` frames later. None where T is unknown.
    duty : float
        The duty factor: the fraction of the known table entries that are static.
    stride : float or None
        Stride length (how far a paw moves over the ground in one swing) over body length.
    angle_limits : dict
        ``{leg: {"thigh": (lo, hi), "shank": (lo, hi), "leg": (lo, hi), "flexion": (lo, hi)}}``
        radians: the hip->knee ("thigh"), knee->paw ("shank") and hip->paw ("leg") directions in
        the animal's frame (module conventions) and the knee's flexion (shank less thigh).
    phase_rule_disagreement : float or None
        The fraction of frames (over both pairs, where both states are known) at which the table
        breaks ``L_3(t) = L_1(t - T/2)`` or ``L_4(t) = L_2(t - T/2)``; None without T.
    source : str
        Where the gait comes from (``"default"``, or the joints file).
    info : dict
        JSON-ready details: the speed threshold, the body length in pixels, the camera
        motion, the periodic fit, the swings seen, each paw's ground speed and ground position
        (frame 0's pixels) per table column.
    """

    legs: tuple[str, ...]
    table: np.ndarray
    frames: np.ndarray
    fps: float
    period_frames: float | None
    phases: tuple[float | None, ...]
    duty: float
    stride: float | None
    angle_limits: dict
    phase_rule_disagreement: float | None
    source: str
    info: dict = field(default_factory=dict)

    @property
    def period_s(self) -> float | None:
        """T in seconds, ``period_frames / fps``; None when T is unknown."""
        return None if self.period_frames is None else float(self.period_frames) / self.fps

    @property
    def duty_per_leg(self) -> tuple[float, ...]:
        """The fraction of each leg's known table entries that are static."""
        out = []
        for row in self.table:
            known = row >= 0
            out.append(float(np.mean(row[known] == 0)) if known.any() else float("nan"))
        return tuple(out)

    def to_json(self) -> dict:
        """The gait as JSON-ready values (angles in degrees, ``*_deg``)."""
        return {
            "source": self.source,
            "legs": list(self.legs),
            "fps": float(self.fps),
            "period_frames": None if self.period_frames is None else round(float(self.period_frames), 3),
            "period_s": None if self.period_s is None else round(self.period_s, 4),
            "phases": [None if p is None else round(float(p), 4) for p in self.phases],
            "duty": round(float(self.duty), 4),
            "duty_per_leg": [round(v, 4) for v in self.duty_per_leg],
            "stride_over_body": None if self.stride is None else round(float(self.stride), 4),
            "phase_rule_disagreement": (None if self.phase_rule_disagreement is None
                                        else round(float(self.phase_rule_disagreement), 4)),
            "angle_limits_deg": {leg: {k: [round(float(np.degrees(v)), 2) for v in lim] for k, lim in d.items()}
                                 for leg, d in self.angle_limits.items()},
            "frames": [int(f) for f in self.frames],
            "table": [[int(v) for v in row] for row in self.table],
            "info": self.info,
        }


def moving_runs(row: np.ndarray) -> list[tuple[int, int]]:
    """The runs of moving entries (1) of one leg's row of a leg-state table.

    Parameters
    ----------
    row : (F,) int array_like
        ``L_i(t)``: 0 static, 1 moving, -1 unknown.

    Returns
    -------
    list of (first, last)
        Column indices, both ends included, in order.

    Examples
    --------
    >>> moving_runs([0, 1, 1, 0, -1, 1])
    [(1, 2), (5, 5)]
    """
    r = np.asarray(row)
    edges = np.diff(np.r_[0, (r == 1).astype(np.int8), 0])
    return [(int(a), int(b) - 1) for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1))]


def pattern_table(phases, duty: float, period: float, n: int, *, start: float = 0.0) -> np.ndarray:
    """The leg-state table of a regular gait: leg i is static for the first ``duty`` of each of
    its cycles and moving for the rest, its cycles lagging leg 1's by ``phases[i] * period``.

    Parameters
    ----------
    phases : sequence of float
        Each leg's lag behind leg 1 as a fraction of the period.
    duty : float
        Fraction of a cycle each leg is static, in (0, 1).
    period : float
        T, frames.
    n : int
        Number of frames.
    start : float, keyword-only
        Leg 1's phase at frame 0, a fraction of T (0: leg 1 just put its paw down).

    Returns
    -------
    (len(phases), n) int8
        ``L_i(t)``: 0 static, 1 moving.
    """
    t = np.arange(int(n), dtype=np.float64)
    ph = np.mod(t[None, :] / float(period) + float(start) - np.asarray(phases, np.float64)[:, None], 1.0)
    return (ph >= float(duty) - 1e-12).astype(np.int8)


def phase_rule_disagreement(table: np.ndarray, period: float) -> float | None:
    """How far a table is from the paper's rule ``L_3(t) = L_1(t - T/2)``, ``L_4(t) = L_2(t - T/2)``.

    Parameters
    ----------
    table : (4, F) int
        ``L_i(t)`` of the legs :data:`LEGS` in order, -1 where unknown.
    period : float
        T in frames (``T/2`` is rounded to whole frames).

    Returns
    -------
    float or None
        The fraction of compared frames (both pairs together) where the rule fails; None when no
        frame can be compared (the table is shorter than ``T/2``).
    """
    table = np.asarray(table)
    h = int(round(float(period) / 2.0))
    if h <= 0 or h >= table.shape[1]:
        return None
    bad = total = 0
    for late, early in ((2, 0), (3, 1)):
        a, b = table[late, h:], table[early, :-h]
        known = (a >= 0) & (b >= 0)
        bad += int(np.sum(a[known] != b[known]))
        total += int(known.sum())
    return bad / total if total else None


# ------------------------------------------------------------------------- the default gait

#: The default walk's angle limits, radians in the animal's frame (module conventions): round
#: numbers that hold the camel's measured ranges (BADJA, DAVIS camel) of each joint.
DEFAULT_LIMITS = {
    "thigh": (np.radians(60.0), np.radians(125.0)),
    "shank": (np.radians(55.0), np.radians(125.0)),
    "leg": (np.radians(60.0), np.radians(120.0)),
    "flexion": (np.radians(-45.0), np.radians(45.0)),
}


def default_gait(*, period_s: float = 1.0, duty: float = 0.75, stride: float = 1.3, fps: float = 30.0) -> Gait:
    """The walk to use when there is no data: a lateral-sequence walk of a quadruped.

    The paws lift in the order hind left, front left, hind right, front right, a quarter of a
    period apart (legs ``FL, HL, FR, HR`` lag leg 1 by ``0, 0.75, 0.5, 0.25`` of T), each static
    for ``duty`` of its cycle: with 0.75, three paws are always on the ground. It meets the
    paper's rule ``L_3(t) = L_1(t - T/2)``, ``L_4(t) = L_2(t - T/2)`` exactly.

    Parameters
    ----------
    period_s : float, keyword-only
        T in seconds (a walking horse: about 1 s).
    duty : float, keyword-only
        Fraction of a cycle each paw is static, in (0.5, 1) for a walk.
    stride : float, keyword-only
        Stride length over body length (the hip-to-shoulder distance; a walking horse: about
        1.3, the DAVIS camel measured 1.25).
    fps : float, keyword-only
        Frames per second of the table's columns.

    Returns
    -------
    Gait
        One period of the pattern as the table; the limits :data:`DEFAULT_LIMITS` for every leg.

    Raises
    ------
    ConfigError
        A setting out of range.
    """
    for name, v, lo, hi in (("period_s", period_s, 0.05, 60.0), ("duty", duty, 0.5, 0.99),
                            ("stride", stride, 0.01, 10.0), ("fps", fps, 1.0, 1000.0)):
        if not (isinstance(v, (int, float)) and np.isfinite(v) and lo <= v <= hi):
            raise ConfigError(f"default_gait: {name} must be in [{lo}, {hi}], got {v!r}")
    phases = (0.0, 0.75, 0.5, 0.25)
    period = float(period_s) * float(fps)
    n = max(4, int(round(period)))
    table = pattern_table(phases, duty, period, n)
    return Gait(legs=LEGS, table=table, frames=np.arange(n), fps=float(fps), period_frames=period,
                phases=phases, duty=float(np.mean(table == 0)), stride=float(stride),
                angle_limits={leg: dict(DEFAULT_LIMITS) for leg in LEGS},
                phase_rule_disagreement=phase_rule_disagreement(table, period), source="default",
                info={"kind": "lateral-sequence walk", "lift_order": ["HL", "FL", "HR", "FR"],
                      "duty_setting": float(duty)})


# ------------------------------------------------------------------------- measuring

def _interp(t_known: np.ndarray, v: np.ndarray, t: np.ndarray) -> np.ndarray:
    """PCHIP through the finite samples; NaN outside their span."""
    from scipy.interpolate import PchipInterpolator

    ok = np.isfinite(v)
    out = np.full(t.shape, np.nan)
    if ok.sum() < 2:
        return out
    inside = (t >= t_known[ok][0]) & (t <= t_known[ok][-1])
    out[inside] = PchipInterpolator(t_known[ok], v[ok])(t[inside])
    return out


def _body_frame(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per annotated frame: the girdles' midpoint, the forward unit vector (hind girdle to front
    girdle), the unit normal toward the ground (the legs' side) and the girdles' distance; NaN
    where a girdle's top joints are both unseen."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows stay NaN
        front = np.nanmean(xy[:, [BADJA_LEGS["FL"][0], BADJA_LEGS["FR"][0]]], axis=1)
        hind = np.nanmean(xy[:, [BADJA_LEGS["HL"][0], BADJA_LEGS["HR"][0]]], axis=1)
        paws = np.nanmean(xy[:, [BADJA_LEGS[leg][2] for leg in LEGS]], axis=1)
    f = front - hind
    f /= np.linalg.norm(f, axis=1, keepdims=True)
    n = np.column_stack([-f[:, 1], f[:, 0]])
    side = np.sign(np.nansum((paws - 0.5 * (front + hind)) * n, axis=1))
    n *= np.where(side == 0, 1.0, side)[:, None]
    return 0.5 * (front + hind), f, n, np.linalg.norm(front - hind, axis=1)


def _angles(v: np.ndarray, f: np.ndarray, n: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sum(v * n, axis=-1), np.sum(v * f, axis=-1))


def _drop_blips(row: np.ndarray, ground: np.ndarray, min_frames: int, min_move: float) -> None:
    """In place: a run of moving frames shorter than ``min_frames`` whose paw moves less than
    ``min_move`` pixels over it is static (interpolation wobble, not a step)."""
    k = 0
    while k < len(row):
        if row[k] != 1:
            k += 1
            continue
        e = k
        while e + 1 < len(row) and row[e + 1] == 1:
            e += 1
        a, b = max(k - 1, 0), min(e + 1, len(row) - 1)
        if e - k + 1 < min_frames and np.linalg.norm(ground[b] - ground[a]) < min_move:
            row[k : e + 1] = 0
        k = e + 1


def periodic_fit(t: np.ndarray, signals: np.ndarray, *, periods=None, harmonics: int = 2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A common period for several signals: each is fitted by least squares with a mean and
    ``harmonics`` harmonics of the trial period, and the residual is summed over the signals.

    Parameters
    ----------
    t : (A,) float
        Sample times, frames.
    signals : (L, A) float
        One row per signal, NaN where unknown.
    periods : (P,) float, optional, keyword-only
        Trial periods, frames (default 12 to 3 times the span, every quarter frame).
    harmonics : int, keyword-only
        Harmonics per fit.

    Returns
    -------
    periods : (P,) float
    residual : (P,) float
        The summed squared residual over the signals' total variance about their means.
    first : (P, L) complex
        The first harmonic of each signal, ``a - i b`` for ``a cos + b sin`` (its angle: the
        signal's phase, ``cos(2 pi t / T + angle)``).
    """
    t = np.asarray(t, np.float64)
    signals = np.atleast_2d(np.asarray(signals, np.float64))
    if periods is None:
        span = np.nanmax(t) - np.nanmin(t)
        periods = np.arange(12.0, 3.0 * span, 0.25)
    periods = np.asarray(periods, np.float64)
    res = np.zeros(len(periods))
    first = np.zeros((len(periods), len(signals)), complex)
    total = sum(float(np.nansum((s - np.nanmean(s)) ** 2)) for s in signals)
    for k, per in enumerate(periods):
        for j, s in enumerate(signals):
            ok = np.isfinite(s)
            if ok.sum() < 2 * harmonics + 2:  # too few samples to fit: left out
                continue
            cols = [np.ones(ok.sum())]
            for h in range(1, harmonics + 1):
                w = 2 * np.pi * h * t[ok] / per
                cols += [np.cos(w), np.sin(w)]
            a = np.column_stack(cols)
            coef, *_ = np.linalg.lstsq(a, s[ok], rcond=None)
            res[k] += float(np.sum((a @ coef - s[ok]) ** 2))
            first[k, j] = coef[1] - 1j * coef[2]
    return periods, res / max(total, 1e-12), first


def gait_from_badja(path: str | os.PathLike, frames_dir: str | os.PathLike, masks_dir: str | os.PathLike, *,
                    fps: float = DAVIS_FPS, moving_speed: float = MOVING_SPEED, min_cycles: float = 1.0,
                    min_frames: int = 4, min_stride: float = 0.15) -> Gait:
    """Measure a gait from BADJA joints of a DAVIS clip (paper section 2.3.2, Figure 10).

    * The joints (annotated on about every 5th frame) are read in the frames' pixels, and the
      camera's motion (:func:`camera_motion`) carries the paws onto the ground as frame 0 saw
      it; the paws' ground positions are interpolated (PCHIP) to every frame.
    * ``L_i(t)`` is 1 (moving) where the paw's ground speed exceeds ``moving_speed`` body
      lengths per second, 0 (static) below, -1 where the paw is not seen; a moving run shorter
      than ``min_frames`` over which the paw moves less than ``min_stride`` body lengths is
      static (the wobble of interpolating between annotations). Body length: the median
      distance between the front and hind girdles (the top leg joints).
    * T: a common period of the four legs' hip->paw angles in the body's frame (a mean and one
      harmonic each, least squares over trial periods from 12 frames to three times the
      annotated span; camera-free, so every annotated frame counts; with two harmonics a
      period of two strides fits as well as one). When the best period is longer than the annotated span over
      ``min_cycles``, the clip holds less than one cycle: T, the phases and the phase-rule
      disagreement are None (``info["period_reason"]`` says why, ``info["best_fit_period"]``
      gives the fit's value anyway).
    * Phases: each leg's lag behind leg 1 from the fitted harmonic's phases at T.
    * Stride: each swing's ground displacement (from the last static frame before it to the
      first after) over body length, the median over swings.
    * Angle limits: min and max over the annotated frames of each leg's thigh (hip->knee),
      shank (knee->paw) and leg (hip->paw) directions and the knee's flexion, in the animal's
      frame (module conventions). The hip, knee and paw are BADJA's ``*_1``, ``*_2``, ``*_3``
      joints of the leg (:data:`BADJA_LEGS`).

    Parameters
    ----------
    path : path-like
        The BADJA joints file of the clip.
    frames_dir, masks_dir : path-like
        The clip's ``NNNNN.jpg`` frames and ``NNNNN.png`` masks; only frames present count.
    fps : float, keyword-only
        The clip's frame rate (DAVIS: 24).
    moving_speed : float, keyword-only
        Speed threshold, body lengths per second.
    min_cycles : float, keyword-only
        How many cycles the annotated span must hold for T to be reported.
    min_frames : int, keyword-only
        Shortest swing, frames, unless the paw moves ``min_stride`` in it.
    min_stride : float, keyword-only
        Body lengths a paw must move in a swing shorter than ``min_frames``.

    Returns
    -------
    Gait
        The measured gait; ``table`` covers the annotated frames that have a frame on disk,
        first to last.

    Raises
    ------
    InputFileError
        A file is missing or unreadable, or fewer than two annotated frames are on disk.
    ConfigError
        A setting out of range.
    """
    import cv2

    for name, v in (("fps", fps), ("moving_speed", moving_speed), ("min_cycles", min_cycles),
                    ("min_frames", min_frames), ("min_stride", min_stride)):
        if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
            raise ConfigError(f"gait_from_badja: {name} must be a number > 0, got {v!r}")
    frames_dir, masks_dir = Path(frames_dir), Path(masks_dir)
    on_disk = sorted(int(p.stem) for p in frames_dir.glob("*.jpg") if p.stem.isdecimal())
    if not on_disk:
        raise InputFileError(f"{frames_dir}: no NNNNN.jpg frames")
    first = cv2.imread(str(frames_dir / f"{on_disk[0]:05d}.jpg"), cv2.IMREAD_GRAYSCALE)
    if first is None:
        raise InputFileError(f"{frames_dir / f'{on_disk[0]:05d}.jpg'}: not a readable frame")
    size = (first.shape[1], first.shape[0])
    ann, xy = read_badja(path, size)
    centre, fwd, down, girdle = _body_frame(xy)
    if not np.isfinite(girdle).any():
        raise InputFileError(f"{path}: no frame shows a front and a hind leg's top joint (BADJA 8/12 and 18/22)")
    body_px = float(np.nanmedian(girdle))
    # T from the legs' hip->paw angles in the body's frame (every annotation, camera-free)
    paw_ids = [BADJA_LEGS[leg][2] for leg in LEGS]
    swing = np.stack([_angles(xy[:, BADJA_LEGS[leg][2]] - xy[:, BADJA_LEGS[leg][0]], fwd, down) for leg in LEGS])
    t_ann = ann.astype(np.float64)
    span = float(t_ann[-1] - t_ann[0])
    periods, resid, harm = periodic_fit(t_ann, swing, harmonics=1)
    kbest = int(np.argmin(resid))
    best = float(periods[kbest])
    period = best if best * min_cycles <= span else None
    reason = (None if period is not None else
              f"the best common period of the paws, {best:.1f} frames, is longer than the annotated span "
              f"({span:.0f} frames): the clip holds less than one cycle")
    phases: tuple = (None,) * 4
    if period is not None:
        ang = np.angle(harm[kbest])
        seen = np.isfinite(swing).sum(axis=1) >= 4
        phases = tuple(float(np.mod(-(a - ang[0]) / (2 * np.pi), 1.0)) if seen[i] and seen[0] else None
                       for i, a in enumerate(ang))
    # leg states from ground speed, on the frames present on disk
    keep = np.isin(ann, on_disk)
    if keep.sum() < 2:
        raise InputFileError(f"{path}: fewer than two annotated frames have a frame in {frames_dir}")
    t_tab = np.arange(ann[keep][0], ann[keep][-1] + 1)
    if not np.all(np.isin(t_tab, on_disk)):
        raise InputFileError(f"{frames_dir}: frames {t_tab[0]}..{t_tab[-1]} are not all present")
    w, cam = camera_motion(frames_dir, masks_dir, t_tab)
    row = {int(f): k for k, f in enumerate(t_tab)}
    table = np.full((4, len(t_tab)), -1, np.int8)
    ground = np.full((4, len(t_tab), 2), np.nan)
    speed_bl = np.full((4, len(t_tab)), np.nan)
    for i, j in enumerate(paw_ids):
        g = np.array([_apply(w[row[int(f)]], xy[a, j][None])[0] for a, f in enumerate(ann) if keep[a]])
        for c in range(2):
            ground[i, :, c] = _interp(t_ann[keep], g[:, c], t_tab.astype(np.float64))
        v = np.gradient(ground[i], axis=0)
        speed_bl[i] = np.linalg.norm(v, axis=1) * fps / body_px
        known = np.isfinite(speed_bl[i])
        table[i, known] = (speed_bl[i, known] > moving_speed).astype(np.int8)
        _drop_blips(table[i], ground[i], min_frames, min_stride * body_px)
    # strides: ground displacement over each swing
    strides, swings = [], {}
    for i, leg in enumerate(LEGS):
        r = table[i]
        swings[leg] = []
        for k, e in moving_runs(r):
            a, b = k - 1, e + 1
            full = a >= 0 and b < len(r) and r[a] == 0 and r[b] == 0
            swings[leg].append({"frames": [int(t_tab[k]), int(t_tab[e])], "complete": bool(full)})
            if full:
                d = float(np.linalg.norm(ground[i, b] - ground[i, a])) / body_px
                strides.append(d)
                swings[leg][-1]["stride_over_body"] = round(d, 4)
    known = table >= 0
    duty = float(np.mean(table[known] == 0)) if known.any() else float("nan")
    # angle limits over the annotated frames
    limits, defaulted = {}, []
    for leg in LEGS:
        h, kn, p = (xy[:, j] for j in BADJA_LEGS[leg])
        th, sh, lg = _angles(kn - h, fwd, down), _angles(p - kn, fwd, down), _angles(p - h, fwd, down)
        fl = np.angle(np.exp(1j * (sh - th)))
        limits[leg] = {}
        for k, a in (("thigh", th), ("shank", sh), ("leg", lg), ("flexion", fl)):
            if np.isfinite(a).sum() >= 2:
                limits[leg][k] = (float(np.nanmin(a)), float(np.nanmax(a)))
            else:  # a joint never seen: the default walk's limit
                limits[leg][k] = tuple(float(v) for v in DEFAULT_LIMITS[k])
                defaulted.append(f"{leg} {k}")
    info = {
        "moving_speed_body_per_s": float(moving_speed),
        "body_length_px": round(body_px, 3),
        "body_length": "median distance between the girdles (mean of the two front and of the two hind top leg joints)",
        "annotated_frames": [int(f) for f in ann],
        "annotated_span_frames": span,
        "best_fit_period": best,
        "period_signal": "hip->paw angle of each leg in the body's frame, one harmonic",
        "best_fit_residual": round(float(resid[kbest]), 5),
        "period_reason": reason,
        "camera": cam,
        "swings": swings,
        "frame_size": list(size),
        "limits_defaulted": defaulted,
        "paw_ground_speed_body_per_s": [[None if not np.isfinite(v) else round(float(v), 4) for v in row]
                                        for row in speed_bl],
        "paw_ground_xy_px": [[None if not np.isfinite(p).all() else [round(float(p[0]), 3), round(float(p[1]), 3)]
                              for p in row] for row in ground],
    }
    return Gait(legs=LEGS, table=table, frames=t_tab, fps=float(fps), period_frames=period, phases=phases,
                duty=duty, stride=float(np.median(strides)) if strides else None, angle_limits=limits,
                phase_rule_disagreement=None if period is None else phase_rule_disagreement(table, period),
                source=str(path), info=info)
