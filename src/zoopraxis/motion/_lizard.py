"""The lizard: a body wave plus four legs (Panagiotakis and Tziritas, section 2.3: "we have
implemented our methodology in lizard and goat motion synthesis").

The body is a land snake's (:func:`~zoopraxis.motion.synthesise_wave` with the head-to-tail
rule of Eq. 7-8) with its wave's amplitude scaled down (a lizard's trunk bends less than a
crawling worm's, and the legs must reach their planted feet). Four sprawling legs hang from
the shoulder and hip skeleton points: each a two-link chain (upper leg, lower leg) from its
girdle to a foot. A foot is planted while its leg is static, so it does not move at all (Eq. 9
in the ground plane: ``X_i(t) = X_i(t - 1)``), and swings forward along the body's travel
while it moves, landing ahead of its girdle; which legs move is the gait's pattern
(:func:`~zoopraxis.motion.pattern_table`), its period T set by the body's speed so that one
stride is what the body travels in one period.

Conventions: points are ``(x, y, z)`` in the wave model's unit (pixels of the sequence), the
picture plane is the ground (view ``"top"``): ``(x, y)`` with y down, ``z`` toward the
viewer, that is up from the ground. The animal travels toward +x. Facing +x with y down, its
right side is +y (the world's +Z, :mod:`zoopraxis.motion._rig`): the right-hand normal of a
forward direction ``(fx, fy)`` is ``(-fy, fx)``. Legs are :data:`~zoopraxis.motion.LEGS`
(``FL, HL, FR, HR``), parts ``limb1 .. limb4`` in that order. A part's points are heights
above the ground less its ring's depth semi-axis (the rig lifts every ring's centre by it), so
``z = 0`` is a foot standing on the ground.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from zoopraxis.body._mesh import DEFAULT_ECCENTRICITY
from zoopraxis.errors import ConfigError
from zoopraxis.motion._body import BodyMotion, as_points3
from zoopraxis.motion._gait import LEGS, Gait, default_gait, pattern_table, phase_rule_disagreement
from zoopraxis.motion._snake import WaveModel, synthesise_wave

#: Shoulder and hip: fractions of the body from the head (the skeleton point nearest).
GIRDLES = (0.2, 0.5)
#: Upper and lower leg lengths, fractions of the body length.
LINKS = (0.085, 0.085)
#: The wave's amplitude relative to the learned one: half. With the crawling worm's full wave
#: the legs must be 44% longer than :data:`LINKS` to reach their planted feet and the head
#: whips from side to side; with half, 19%, and the trunk swings as a walking lizard's.
AMPLITUDE = 0.5
#: Where a leg leaves the body: this fraction of the body's half-width out from the axis.
HIP_OUT = 0.6
#: The neutral foot's distance out from its hip, a fraction of the leg's full reach.
SPRAWL = 0.72
#: A swinging foot's highest lift, a fraction of the lower leg.
LIFT = 0.35
#: The knee's pole: how much up (against the fore/aft bend, 1) the knee is pushed.
KNEE_UP = 0.4
#: The most of its full reach a leg is asked for (the links are lengthened, never the feet moved).
REACH = 0.97
#: Bounds of the gait's period, seconds (a very slow or fast body makes the stride shorter or longer).
PERIOD_RANGE = (0.3, 4.0)
#: Points per leg: hip, mid upper leg, knee, mid lower leg, foot.
LEG_POINTS = 5


def lizard_radii(n_points: int, length: float) -> np.ndarray:
    """A lizard's half-widths along its body: a rounded snout, a neck, a trunk 6% of the length
    wide at most, and a tail tapering from the hips to a point.

    Parameters
    ----------
    n_points : int
        K, skeleton points head first.
    length : float
        Body length (the unit of the result).

    Returns
    -------
    (K,) float64
    """
    s = np.linspace(0.0, 1.0, int(n_points))
    knots = [0.0, 0.03, 0.08, 0.13, 0.2, 0.35, 0.5, 0.58, 1.0]
    r = [0.012, 0.032, 0.04, 0.03, 0.05, 0.06, 0.05, 0.032, 0.004]
    return np.interp(s, knots, r) * float(length)


def _tangent(points: np.ndarray, k: int, reach: int = 2) -> np.ndarray:
    """(F, 2) unit forward direction (toward the head) of the body at point ``k``, over
    ``reach`` points each way."""
    a, b = max(k - reach, 0), min(k + reach, points.shape[1] - 1)
    d = points[:, a] - points[:, b]
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def two_link(hip: np.ndarray, foot: np.ndarray, l1: float, l2: float, pole: np.ndarray) -> np.ndarray:
    """The knee of a two-link chain reaching from ``hip`` to ``foot`` (3D inverse kinematics):
    in the plane of the hip-foot chord and ``pole``, on the pole's side.

    Parameters
    ----------
    hip, foot : (..., 3) array_like
        The chain's ends.
    l1, l2 : float
        Upper and lower link lengths.
    pole : (..., 3) array_like
        Which way the knee bends (any vector not along the chord).

    Returns
    -------
    (..., 3) float64
        The knee: ``|knee - hip| = l1`` and ``|foot - knee| = l2`` exactly where the foot is
        within reach (``|l1 - l2| <= |foot - hip| <= l1 + l2``); beyond, the chain points at
        the foot, straight or folded.
    """
    hip, foot, pole = (np.asarray(v, np.float64) for v in (hip, foot, pole))
    c = foot - hip
    d = np.linalg.norm(c, axis=-1, keepdims=True)
    u = c / np.maximum(d, 1e-12)
    d = np.clip(d, abs(l1 - l2) + 1e-12, l1 + l2)
    w = pole - np.sum(pole * u, axis=-1, keepdims=True) * u
    w /= np.maximum(np.linalg.norm(w, axis=-1, keepdims=True), 1e-12)
    a = (l1 * l1 - l2 * l2 + d * d) / (2.0 * d)
    h = np.sqrt(np.maximum(l1 * l1 - a * a, 0.0))
    return hip + a * u + h * w


def _runs(row: np.ndarray):
    """``(value, first, last)`` of each run of equal values in a table row."""
    k = 0
    while k < len(row):
        e = k
        while e + 1 < len(row) and row[e + 1] == row[k]:
            e += 1
        yield int(row[k]), k, e
        k = e + 1


def lizard_motion(model: WaveModel, gait: Gait | None = None, *, seconds: float, fps: float = 30.0,
                  length_m: float = 0.3, seed: int = 0, n_states: int = 1000, name: str = "lizard",
                  amplitude: float = AMPLITUDE) -> BodyMotion:
    """A lizard's walk: a land snake's body wave with four sprawling legs (view ``"top"``).

    * Body: :func:`~zoopraxis.motion.synthesise_wave` (``kind="snake"``) of ``model`` with its
      states (and its angle rate) scaled by ``amplitude``; half-widths :func:`lizard_radii`.
    * Legs ``FL, HL, FR, HR`` (parts ``limb1 .. limb4``, parent the body): hips at the skeleton
      points nearest :data:`GIRDLES` of the body from the head, :data:`HIP_OUT` of the
      half-width out to the leg's side; links :data:`LINKS` of the body length (lengthened
      alike where a leg would have to reach past :data:`REACH` of them,
      ``info["leg_length_scale"]``); the knee bends up and, as a lizard's, the elbow back and
      the knee forward.
    * Gait: phases and duty factor from ``gait`` (default :func:`~zoopraxis.motion.default_gait`,
      a lateral-sequence walk), its stride ``gait.stride`` girdle distances (the gait's body
      length: hip to shoulder), and T the time the body takes to travel one stride at its
      learned speed (within :data:`PERIOD_RANGE`; the stride follows where T is bounded).
      The table is :func:`~zoopraxis.motion.pattern_table` of these from a seeded phase.
    * Feet: a static foot keeps its ``(x, y, 0)`` exactly; a moving one goes from where it
      stood to where it lands (its hip's place in the landing frame, the leg's neutral sprawl
      out to the side and half the stance excursion ``duty * stride`` ahead) along a smooth
      step, lifted by up to :data:`LIFT` of the lower leg.

    Parameters
    ----------
    model : WaveModel
        The body wave learned from a sequence (:func:`~zoopraxis.motion.learn_wave`).
    gait : Gait, optional
        The leg gait (its phases, duty and stride; T comes from the body's speed).
    seconds : float, keyword-only
        Duration (> 0).
    fps : float, keyword-only
        Frames per second.
    length_m : float, keyword-only
        The body's length in metres.
    seed : int, keyword-only
        For the body's roadmap and walk and the gait's starting phase.
    n_states : int, keyword-only
        Random states of the roadmap.
    name : str, keyword-only
        The animal's name.
    amplitude : float, keyword-only
        The body wave's amplitude relative to the learned one, in (0, 1.5].

    Returns
    -------
    BodyMotion
        View ``"top"``, parts ``body, limb1 .. limb4`` (rest: the body straight along +x, the
        legs in their neutral sprawl); ``info`` JSON-ready: the body's synthesis, the gait
        (T, phases, duty, stride), the synthesised table ``L_i(t)`` (legs :data:`LEGS`), the
        legs' parts and lengths.

    Raises
    ------
    ConfigError
        A setting out of range.
    """
    if not (isinstance(amplitude, (int, float)) and np.isfinite(amplitude) and 0 < amplitude <= 1.5):
        raise ConfigError(f"lizard_motion: amplitude must be in (0, 1.5], got {amplitude!r}")
    if not (isinstance(length_m, (int, float)) and np.isfinite(length_m) and length_m > 0):
        raise ConfigError(f"lizard_motion: length_m must be metres > 0, got {length_m!r}")
    body_model = replace(model, states=model.states * float(amplitude), rate=model.rate * float(amplitude))
    points, winfo = synthesise_wave(body_model, seconds=seconds, fps=fps, kind="snake", n_states=n_states, seed=seed)
    n, k = points.shape[:2]
    length = model.length
    radii = lizard_radii(k, length)
    # ---- the gait, its period from the body's speed
    base = default_gait()
    gait = base if gait is None else gait
    filled = []
    phases = gait.phases
    if any(p is None for p in phases):
        phases, filled = base.phases, filled + ["phases"]
    duty = float(gait.duty) if np.isfinite(gait.duty) and 0.5 <= gait.duty < 1 else base.duty
    if duty != gait.duty:
        filled.append("duty")
    stride_bl = gait.stride if gait.stride is not None else base.stride
    if gait.stride is None:
        filled.append("stride")
    girdle = [int(round(f * (k - 1))) for f in GIRDLES]
    girdle_gap = (girdle[1] - girdle[0]) * model.spacing
    speed = model.speed * length  # units per second along the path
    stride = float(stride_bl) * girdle_gap
    period_s = float(np.clip(stride / max(speed, 1e-12), *PERIOD_RANGE))
    stride = speed * period_s
    T = period_s * float(fps)
    start = float(np.random.default_rng(seed).random())
    ph = np.asarray(phases, np.float64)
    table = pattern_table(ph, duty, T, n, start=start)
    exc = duty * stride  # how far a hip passes its planted foot
    # ---- hips, their frames, the legs' neutral sprawl
    l1, l2 = (f * length for f in LINKS)
    sides = {"L": -1.0, "R": 1.0}
    hips, fwds, rights, out_of = {}, {}, {}, {}
    for leg in LEGS:
        g = girdle[0 if leg[0] == "F" else 1]
        f = _tangent(points, g)
        r = np.column_stack([-f[:, 1], f[:, 0]])
        s = sides[leg[1]]
        leg_r = 0.4 * radii[g]
        z = DEFAULT_ECCENTRICITY * (radii[g] - leg_r)  # the hip's ring centred on the body's
        hips[leg] = as_points3(points[:, g] + s * HIP_OUT * radii[g] * r, z)
        fwds[leg], rights[leg], out_of[leg] = f, r, g
    lat = SPRAWL * (l1 + l2)

    def target(leg: str, t: int, ahead: float) -> np.ndarray:
        """Where the leg's foot stands relative to its hip in frame ``t`` (``ahead``: along the body)."""
        t = min(max(t, 0), n - 1)
        s = sides[leg[1]]
        xy = hips[leg][t, :2] + ahead * fwds[leg][t] + s * lat * rights[leg][t]
        return np.array([xy[0], xy[1], 0.0])

    feet = {leg: np.zeros((n, 3)) for leg in LEGS}
    for i, leg in enumerate(LEGS):
        p0 = np.mod(start - ph[i], 1.0)  # the leg's phase at frame 0
        lift = LIFT * l2
        prev = None
        for value, a, b in _runs(table[i]):
            if value == 0:
                if prev is None:  # standing at frame 0: landed p0 / duty of a stance ago
                    prev = target(leg, 0, exc / 2.0 - (p0 / duty) * exc)
                feet[leg][a : b + 1] = prev
                continue
            land = target(leg, b + 1, exc / 2.0)
            if prev is None:  # swinging at frame 0: lifted this far through its swing
                q0 = (p0 - duty) / (1.0 - duty)
                prev = target(leg, 0, -exc / 2.0 + q0 * exc)
                q = q0 + (1.0 - q0) * (np.arange(a, b + 1) - a + 1.0) / (b - a + 2.0)
            else:
                q = (np.arange(a, b + 1) - a + 1.0) / (b - a + 2.0)
            e = q * q * (3.0 - 2.0 * q)  # a smooth step: the foot starts and lands at rest
            feet[leg][a : b + 1] = prev + e[:, None] * (land - prev)
            feet[leg][a : b + 1, 2] = lift * np.sin(np.pi * q)
            prev = land
    # ---- links long enough for every pose, then the knees
    need = max(float(np.linalg.norm(feet[leg] - hips[leg], axis=1).max()) for leg in LEGS)
    grow = max(1.0, need / (REACH * (l1 + l2)))
    l1, l2 = l1 * grow, l2 * grow
    names, parents, rest, rad, frames = ["body"], [None], [], [radii], [as_points3(points)]
    rest_body = np.c_[-np.arange(k) * model.spacing + length / 2, np.zeros(k)]
    rest.append(as_points3(rest_body))
    up = np.array([0.0, 0.0, 1.0])
    leg_parts = {}
    for i, leg in enumerate(LEGS):
        g, s = out_of[leg], sides[leg[1]]
        bend = -1.0 if leg[0] == "F" else 1.0  # the elbow back, the knee forward

        def chain(hip, foot, f, r):
            flat = np.zeros((len(f), 1))
            pole = bend * np.hstack([f, flat]) + KNEE_UP * up + 0.3 * s * np.hstack([r, flat])
            knee = two_link(hip, foot, l1, l2, pole)
            return np.stack([hip, 0.5 * (hip + knee), knee, 0.5 * (knee + foot), foot], axis=1)

        frames.append(chain(hips[leg], feet[leg], fwds[leg], rights[leg]))
        hip_r = np.array([rest_body[g, 0], s * HIP_OUT * radii[g], hips[leg][0, 2]])
        foot_r = np.array([hip_r[0], hip_r[1] + s * lat, 0.0])
        rest.append(chain(hip_r[None], foot_r[None], np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]))[0])
        rad.append(np.interp(np.linspace(0, 1, LEG_POINTS), [0, 0.5, 1], [0.4, 0.3, 0.24]) * radii[g])
        names.append(f"limb{i + 1}")
        parents.append(0)
        leg_parts[leg] = names[-1]
    info = dict(winfo, kind="lizard", learned_from=model.source, fit=model.fit, unit=model.unit,
                body_length_m=float(length_m), wave_amplitude=float(amplitude),
                synthesiser="lizard: land-snake body wave (Eq. 7-8) plus four legs (Eq. 9 in the ground plane)",
                gait_source=gait.source, filled_from_default=filled, legs=list(LEGS), leg_parts=leg_parts,
                girdle_points=girdle, girdle_fractions=list(GIRDLES),
                period_s=round(period_s, 4), period_frames=round(T, 4), phases=[round(float(p), 4) for p in ph],
                duty=round(duty, 4), start_phase=round(start, 6), stride_units=round(stride, 4),
                stride_over_girdle_distance=round(stride / girdle_gap, 4),
                leg_links_over_body=[round(l1 / length, 4), round(l2 / length, 4)],
                leg_length_scale=round(grow, 4),
                table=[[int(v) for v in row] for row in table],
                phase_rule_disagreement=(None if (r := phase_rule_disagreement(table, T)) is None
                                         else round(float(r), 4)),
                static_legs_min=int((table == 0).sum(axis=0).min()))
    return BodyMotion(names=tuple(names), parents=tuple(parents), rest=tuple(rest), radii=tuple(rad),
                      frames=tuple(frames), fps=float(fps), view="top", scale=float(length_m) / length,
                      name=str(name), info=info)
