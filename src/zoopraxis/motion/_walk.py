"""The prototype walk of a quadruped along a straight line (Panagiotakis and Tziritas, section
2.3.2, equations 9 and 10): the paws stand or swing as a :class:`~zoopraxis.motion.Gait` says,
the body's centre is the mean of the paws, and each leg follows its paw by two-link inverse
kinematics within its knee's limits.

Conventions: points are ``(x, y, z)`` float64 pixels in the frame of the picture the
:class:`~zoopraxis.body.Articulation` was built from: x right, y down (the ground is a line of
constant y, the lowest paw's y in the rest pose), z toward the picture's viewer. The animal
walks toward +x (an articulation whose head faces -x is mirrored about its body's centre
first). Leg angles are radians in the animal's frame (x forward, y toward the ground: a leg
straight down is at ``pi/2``); a knee's flexion is its shank's direction less its thigh's.
Time is in frames of ``fps``.

References
----------
C. Panagiotakis and G. Tziritas, "Construction of Animal Models and Motion Synthesis in 3D
Virtual Environments using Image Sequences", section 2.3.2: ``X_i(t) = X_i(t-1)`` for a static
leg and ``X_i(t-1) + u(t) + v_i(t)`` for a moving one (eq. 9), ``sum_i v_i(t) = N(t) u(t)``
(eq. 10), balance ``c(t) = E(X_i(t))``, and a leg that changes state when its motion limits say so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.body._articulate import Articulation
from zoopraxis.body._skeleton_graph import arc_lengths
from zoopraxis.errors import ConfigError
from zoopraxis.motion._body import BodyMotion, as_points3
from zoopraxis.motion._gait import LEGS, Gait, default_gait, moving_runs, pattern_table, phase_rule_disagreement

#: A limb is a leg if its tip reaches this fraction of the tallest limb's drop above the ground.
LEG_REACH = 0.35
#: Depth of the near and far legs, a fraction of the body's half-depth (its largest radius).
LEG_DEPTH = 0.6
#: Highest lift of a swinging paw, a fraction of the leg's hip height (less if the knee's limit says so).
LIFT = 0.12
#: Smallest knee flexion used, radians: a leg never straightens fully (inverse kinematics stays defined).
MIN_FLEXION = np.radians(3.0)
#: Flexion a swing may add to the standing leg's, radians (the limits widen to allow it).
LIFT_FLEXION = np.radians(12.0)


@dataclass(frozen=True, eq=False)
class _Leg:
    """One leg of the walk: a chain hip -> knee -> paw in rest-pose pixels (mirrored if needed)."""

    gait_leg: str  # FL, HL, FR, HR
    part: int  # index into the output parts
    source: int  # the articulation part it is drawn from
    z: float
    chain: np.ndarray  # (m, 2) rest points of the whole chain from the hip on the body
    own: slice  # the rows of ``chain`` that are this part's points
    knee: int  # row of ``chain`` that is the knee
    l1: float
    l2: float
    bend: float  # +1 / -1: the side of the hip->paw chord the knee lies on
    height: float  # hip above the ground, pixels
    flex: tuple[float, float]  # |flexion| limits in use


def _facing_right(art: Articulation) -> bool:
    names = [p.name for p in art.parts]
    if "head" in names:
        head = art.part("head").skeleton.points
        return bool(head[-1, 0] >= head[0, 0])
    pts = art.axis.points
    return bool(pts[0, 0] >= pts[-1, 0])


def _chain_of(names, parents, points, k: int) -> tuple[np.ndarray, int]:
    """Points from the body joint of limb ``k``'s root limb to its tip, and the row where the
    limb's own points begin."""
    own = points[k]
    p = parents[k]
    if p is None or not names[p].startswith("limb"):
        return own.copy(), 0
    up, _ = _chain_of(names, parents, points, p)
    j = int(np.argmin(np.linalg.norm(up - own[0], axis=1)))
    return np.vstack([up[: j + 1], own]), j + 1


def _chain_radii(names, parents, points, radii, k: int) -> np.ndarray:
    """The radii of :func:`_chain_of`'s points of limb ``k``."""
    p = parents[k]
    if p is None or not names[p].startswith("limb"):
        return radii[k].copy()
    up, _ = _chain_of(names, parents, points, p)
    j = int(np.argmin(np.linalg.norm(up - points[k][0], axis=1)))
    return np.r_[_chain_radii(names, parents, points, radii, p)[: j + 1], radii[k]]


def _knee(chain: np.ndarray, front: bool) -> tuple[int, float]:
    """The chain's knee row (furthest from the hip->paw chord, within the middle of the leg)
    and the bend side (sign of the chord x knee cross product; y down)."""
    h, p = chain[0], chain[-1]
    c = p - h
    s = arc_lengths(chain)
    frac = s / max(s[-1], 1e-12)
    cross = (c[0] * (chain[:, 1] - h[1]) - c[1] * (chain[:, 0] - h[0])) / max(np.linalg.norm(c), 1e-12)
    inner = np.flatnonzero((frac > 0.3) & (frac < 0.75))
    if not len(inner):
        inner = np.arange(1, len(chain) - 1) if len(chain) > 2 else np.array([0])
    k = int(inner[np.argmax(np.abs(cross[inner]))])
    if abs(cross[k]) < 0.03 * np.linalg.norm(c):
        k = int(inner[np.argmin(np.abs(frac[inner] - 0.5))])
        return k, (-1.0 if front else 1.0)  # a straight leg: the front knee forward, the hock back
    return k, float(np.sign(cross[k]))


def _flex_range(lim: tuple[float, float]) -> tuple[float, float]:
    lo, hi = lim
    if lo <= 0.0 <= hi:
        return 0.0, max(abs(lo), abs(hi))
    return min(abs(lo), abs(hi)), max(abs(lo), abs(hi))


def _reach(l1: float, l2: float, flex: float) -> float:
    """Hip-to-paw distance of a two-link leg whose knee is flexed by ``flex`` radians."""
    return float(np.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * np.cos(flex)))


def _ik(hip: np.ndarray, paw: np.ndarray, leg: _Leg) -> tuple[np.ndarray, float]:
    """Knee position and flexion of the leg reaching from ``hip`` to ``paw`` (``(x, y)``)."""
    c = paw - hip
    d = float(np.hypot(*c))
    d = min(max(d, abs(leg.l1 - leg.l2) + 1e-9), leg.l1 + leg.l2 - 1e-9)
    cos_a = (leg.l1**2 + d * d - leg.l2**2) / (2.0 * leg.l1 * d)
    a = float(np.arccos(np.clip(cos_a, -1.0, 1.0)))
    th = float(np.arctan2(c[1], c[0])) + leg.bend * a
    knee = hip + leg.l1 * np.array([np.cos(th), np.sin(th)])
    sh = paw - knee
    flex = float(np.angle(np.exp(1j * (np.arctan2(sh[1], sh[0]) - th))))
    return knee, flex


def _pose_chain(leg: _Leg, hip: np.ndarray, knee: np.ndarray, paw: np.ndarray) -> np.ndarray:
    """The leg's own rest points carried to their places along hip -> knee -> paw (the same
    fraction of the thigh or the shank as in the rest pose)."""
    s = arc_lengths(leg.chain)
    sk, sp = s[leg.knee], s[-1]
    out = np.empty_like(leg.chain)
    up = s <= sk
    out[up] = hip + (s[up] / max(sk, 1e-12))[:, None] * (knee - hip)
    f = (s[~up] - sk) / max(sp - sk, 1e-12)
    out[~up] = knee + f[:, None] * (paw - knee)
    out[-1] = paw
    return out[leg.own]


def _simulate(pattern, ph, duty, T, start, offs, g_td, exc):
    """Eq. 9 and 10 over the pattern's frames: the paws' x ``X`` (n, 4), the body's centre ``c``
    (n,), its speed ``u(t)`` (n,) and the leg-state table (4, n) (0 static, 1 moving).

    The pattern says which paws move; each moving paw gains on its hip by ``v_i``, what it
    needs to reach its front limit ``g_td`` (paw x less hip x) when the pattern lands it (none
    passes it); the balance ``c(t) = E(X_i(t))`` then gives ``4 u(t) = sum (u(t) + v_i)`` over
    the moving paws, that is ``sum v_i = N(t) u(t)`` (eq. 10), and static paws keep their x.
    """
    n = pattern.shape[1]
    state = pattern[:, 0].copy()
    p0 = np.mod(start - ph, 1.0)
    X = np.zeros((n, 4))
    for i, leg in enumerate(LEGS):
        if state[i] == 0:
            gap = g_td[leg] - (p0[i] / duty) * exc[leg]
        else:
            gap = g_td[leg] - exc[leg] + (p0[i] - duty) / (1.0 - duty) * exc[leg]
        X[0, i] = offs[i] + gap
    c = np.zeros(n)
    c[0] = X[0].mean()
    u_t = np.zeros(n)
    table = np.zeros((4, n), np.int8)
    table[:, 0] = state
    for t in range(1, n):
        gaps = X[t - 1] - (offs + c[t - 1] - c[0])
        state = pattern[:, t].copy()
        if (state == 1).all():  # a walk keeps a paw down: the one furthest from landing
            state[int(np.argmin([gaps[k] - g_td[leg] for k, leg in enumerate(LEGS)]))] = 0
        moving = np.flatnonzero(state == 1)
        v = np.zeros(4)
        for i in moving:
            left = (1.0 - np.mod(start + t / T - ph[i], 1.0)) * T
            room = max(g_td[LEGS[i]] - gaps[i], 0.0)
            v[i] = room if left <= 1.0 else room / left
        u_t[t] = float(v[moving].sum()) / (4 - len(moving))
        X[t] = X[t - 1]
        X[t, moving] = X[t - 1, moving] + u_t[t] + v[moving]  # eq. 9: static paws keep their x exactly
        c[t] = X[t].mean()  # the balance c(t) = E(X_i(t)), which is eq. 10
        table[:, t] = state
    return X, c, u_t, table


def _swing_progress(table: np.ndarray) -> np.ndarray:
    """For each moving entry of the table, how far through its swing it is, in (0, 1]."""
    q = np.zeros(table.shape)
    for i, r in enumerate(table):
        for t, e in moving_runs(r):
            q[i, t : e + 1] = (np.arange(t, e + 1) - t + 1.0) / (e - t + 2.0)
    return q


def _stance_shares(phases, duty: float, *, samples: int = 2000) -> np.ndarray:
    """How far each leg's hip travels while its paw stands, relative to ``duty`` strides, for a
    walk whose paws swing at a steady pace relative to their hips (paper eq. 9, 10).

    With the balance ``c(t) = E(X_i(t))`` the body moves at ``u(t) = sum v_i / N(t)`` (eq. 10),
    so it speeds up while two paws swing. Leg i's stance excursion ``D_i`` is the sum of u(t)
    over its stance, and its swing covers ``D_i`` relative to the hip: ``D = A D``, whose
    eigenvector of eigenvalue 1 (A's columns sum to 1) gives the ``D_i`` (all equal for a
    regular lateral-sequence walk of duty 0.75, where one paw swings at a time).

    Parameters
    ----------
    phases : (4,) float
        Each leg's lag behind leg 1, fractions of the period.
    duty : float
        Fraction of a cycle each paw stands.
    samples : int, keyword-only
        Time steps per period.

    Returns
    -------
    (4,) float
        ``D_i / (duty * stride)``; their mean is 1 (the body covers one stride per period).
    """
    ph = np.asarray(phases, np.float64)
    t = (np.arange(samples) + 0.5) / samples
    moving = np.mod(t[None, :] - ph[:, None], 1.0) >= duty  # (4, samples)
    m = moving.sum(axis=0)
    ok = m < 4
    a = np.zeros((4, 4))
    for i in range(4):
        for j in range(4):
            # u(t) from leg j's swing (v_j = D_j / ((1 - duty) T)) summed over leg i's stance
            w = ~moving[i] & moving[j] & ok
            a[i, j] = np.sum(1.0 / (4 - m[w])) / (samples * (1.0 - duty))
    vals, vecs = np.linalg.eig(a)
    k = int(np.argmin(np.abs(vals - 1.0)))
    d = np.abs(np.real(vecs[:, k]))
    return d / d.mean()


def _mirror(x: np.ndarray, x0: float) -> np.ndarray:
    out = np.array(x, np.float64, copy=True)
    out[..., 0] = 2.0 * x0 - out[..., 0]
    return out


def quadruped_motion(art: Articulation, gait: Gait | None = None, *, seconds: float, fps: float = 30.0,
                     speed: float | None = None, seed: int | None = 0, name: str = "quadruped",
                     scale: float = 0.01) -> BodyMotion:
    """A quadruped's walk along +x from a side-view articulation and a gait (paper eq. 9, 10).

    * Legs: the limbs whose tips reach down to ``LEG_REACH`` of the tallest limb's drop above the
      ground line (the lowest paw); front or hind by
      their hip's side of the body's middle. A group with one leg gets a copy (a new part
      ``limbN``, after the articulation's parts), the pair at depths ``+-LEG_DEPTH`` of the
      body's largest radius; the near legs (+z) are the right legs (``FR``, ``HR``: an animal
      walking toward +x shows the viewer its right side), the far ones the left. A limb hung on
      another limb (the second hind leg of one silhouette branch) reaches from its root's hip:
      its part becomes the whole leg, hip to paw, hung on the body (``info["whole_legs"]``), so
      that it is not a piece of a leg floating at the other leg's depth.
      Each leg is a two-link chain hip -> knee -> paw, the knee the point of its skeleton
      furthest from the hip-paw chord, the links' lengths those of the rest pose scaled so that
      the leg standing straight under its hip on the ground line bends its knee as the rest
      pose does (within the gait's flexion limits; ``info["leg_length_scale"]``).
    * Gait: T, duty factor, phases and stride come from ``gait`` (what it lacks, as a clip with
      less than one cycle lacks T, from :func:`default_gait`; ``info["filled_from_default"]``).
      The stride is ``gait.stride`` body lengths (the hip-to-shoulder distance of the model),
      unless ``speed`` is given (then ``speed * T``). The gait's pattern
      (:func:`~zoopraxis.motion.pattern_table`, from a seeded starting phase) says which paws
      stand in each frame.
    * Eq. 9 and 10: a static paw keeps its x; each moving paw gains ``v_i`` on its hip, what it
      needs to reach its front limit when the pattern lands it; the balance
      ``c(t) = E(X_i(t))`` makes the body's speed ``u(t) = c(t) - c(t-1)`` satisfy
      ``sum v_i = N(t) u(t)`` over the moving paws (N the static legs), so the body goes faster
      while two paws swing and stops while all four stand. Each leg's hip passes its standing
      paw by its stance excursion (about ``duty * stride``: the walk's own, measured on a
      first pass), the range of paw-to-hip gaps centred on the middle of the measured hip->paw
      angles and shrunk with the stride where a knee's flexion limits would not reach it.
    * The motion limits: every paw lands at its front limit (the hip angle at touch-down) and
      lifts at its rear limit (the mean hip angle at lift-off), so a leg switches when its
      hip angle reaches its limit; ``info["limit_rule_disagreement"]`` is the fraction of table
      entries that switching at those limits alone would change (0 for the default gait; the
      frames' rounding for others), ``info["pattern_disagreement"]`` the table against the
      pattern, ``info["phase_rule_disagreement"]`` against ``L_3(t) = L_1(t - T/2)``,
      ``L_4(t) = L_2(t - T/2)``.
    * Poses: a static paw is on the ground line; a moving one rises on a half-sine arc over its
      swing, lower where the knee's flexion limit says so. Head, body, tail and limbs that are
      not legs move rigidly with ``c(t)``. The knee's flexion stays within the gait's limits for
      the leg (widened, ``info["flexion_widened_deg"]``, only where the model's standing leg
      needs it).

    Parameters
    ----------
    art : Articulation
        A side view of an animal with legs (:func:`zoopraxis.body.articulate`), ``(x, y)`` pixels.
    gait : Gait, optional
        The gait (default: :func:`default_gait`).
    seconds : float, keyword-only
        Duration; ``round(seconds * fps)`` frames (at least 2).
    fps : float, keyword-only
        Frames per second.
    speed : float, optional, keyword-only
        Walking speed, pixels per second (default: stride / T).
    seed : int or None, keyword-only
        Seeds the gait's starting phase (``np.random.default_rng``).
    name : str, keyword-only
        The motion's name.
    scale : float, keyword-only
        Metres per pixel of the :class:`BodyMotion`.

    Returns
    -------
    BodyMotion
        ``view="side"``; parts as the articulation's (mirrored if it faced -x) plus any copied
        legs; ``info`` JSON-ready: the gait's source, T, duty, the legs' parts, the synthesised
        leg table ``L_i(t)`` (legs :data:`LEGS`), its disagreement with the pattern and the
        phase rule, the limits in use.

    Raises
    ------
    ConfigError
        No limb reaches the ground, or a setting out of range.
    """
    if not (isinstance(seconds, (int, float)) and np.isfinite(seconds) and seconds > 0):
        raise ConfigError(f"quadruped_motion: seconds must be > 0, got {seconds!r}")
    if not (isinstance(fps, (int, float)) and np.isfinite(fps) and fps > 0):
        raise ConfigError(f"quadruped_motion: fps must be > 0, got {fps!r}")
    if speed is not None and not (isinstance(speed, (int, float)) and np.isfinite(speed) and speed > 0):
        raise ConfigError(f"quadruped_motion: speed must be pixels per second > 0, got {speed!r}")
    n = max(2, int(round(seconds * fps)))
    rng = np.random.default_rng(seed)
    start = float(rng.random())
    # ---- the gait, completed from the default where it lacks something
    base = default_gait()
    gait = base if gait is None else gait
    filled = []
    period_s = gait.period_s
    if period_s is None:
        period_s, filled = base.period_s, filled + ["period"]
    phases = gait.phases
    if any(p is None for p in phases):
        phases, filled = base.phases, filled + ["phases"]
    stride_bl = gait.stride if gait.stride is not None else base.stride
    if gait.stride is None:
        filled.append("stride")
    duty = float(gait.duty) if np.isfinite(gait.duty) and 0.5 <= gait.duty < 1 else base.duty
    if duty != gait.duty:
        filled.append("duty")
    T = float(period_s) * float(fps)
    # ---- the model, facing +x
    parts = list(art.parts)
    right = _facing_right(art)
    rest_xy = [p.skeleton.points.astype(np.float64) for p in parts]
    radii = [p.skeleton.radii.astype(np.float64) for p in parts]
    x0 = float(np.mean(np.vstack(rest_xy)[:, 0]))
    if not right:
        rest_xy = [_mirror(p, x0) for p in rest_xy]
    limbs = [k for k, p in enumerate(parts) if p.name.startswith("limb")]
    chains = {k: _chain_of([p.name for p in parts], [p.parent for p in parts], rest_xy, k) for k in limbs}
    if not limbs:
        raise ConfigError(f"quadruped_motion: the articulation has no limbs (parts: {', '.join(p.name for p in parts)})")
    drop = {k: chains[k][0][-1, 1] - chains[k][0][0, 1] for k in limbs}
    tallest = max(drop.values())
    ground = max(chains[k][0][-1, 1] for k in limbs)
    legs_src = [k for k in limbs if drop[k] > 0.5 * tallest and chains[k][0][-1, 1] >= ground - LEG_REACH * tallest]
    if not legs_src or tallest <= 0:
        raise ConfigError("quadruped_motion: no limb of the articulation reaches down to the ground; "
                          "give a side view of an animal standing on its legs")
    body = rest_xy[0]
    mid_x = 0.5 * (float(body[:, 0].min()) + float(body[:, 0].max()))
    front = [k for k in legs_src if chains[k][0][0, 0] >= mid_x]
    hind = [k for k in legs_src if chains[k][0][0, 0] < mid_x]
    # one pair seen: the other pair is drawn from it (copies), moved to the body's other end
    shift_x = {"F": 0.0, "H": 0.0}
    if not front:
        front = [hind[0]]
        shift_x["F"] = float(body[0, 0] - chains[hind[0]][0][0, 0])
    if not hind:
        hind = [front[-1]]
        shift_x["H"] = float(body[-1, 0] - chains[front[-1]][0][0, 0])
    depth = LEG_DEPTH * float(max(r.max() for r in radii[:1]))
    names = [p.name for p in parts]
    parents = [p.parent for p in parts]
    rest3 = [as_points3(p) for p in rest_xy]
    radii = list(radii)
    assigned: list[tuple[str, int, int, float]] = []  # gait leg, output part, source part, z
    copies: list[dict] = []
    used: set[int] = set()
    next_limb = 1 + max(int(nm[4:]) for nm in names if nm.startswith("limb") and nm[4:].isdigit())

    def output_part(src: int, leg: str) -> int:
        nonlocal next_limb
        if src not in used:
            used.add(src)
            return src
        names.append(f"limb{next_limb}")
        next_limb += 1
        parents.append(parents[src])
        rest3.append(rest3[src].copy())
        radii.append(radii[src].copy())
        copies.append({"copy": names[-1], "of": names[src], "leg": leg})
        return len(names) - 1

    for group, (near, far) in ((front, ("FR", "FL")), (hind, ("HR", "HL"))):
        k1 = group[0]
        k2 = group[1] if len(group) >= 2 else k1
        assigned += [(near, output_part(k1, near), k1, +depth), (far, output_part(k2, far), k2, -depth)]
        for k in group[2:]:
            copies.append({"unused_leg": names[k]})
    completed = []
    for leg, out, src, _ in assigned:
        chain, own0 = chains[src]
        if own0 > 0:  # a leg hung on another leg: the whole leg from the hip on the body, a part of its own
            root = parents[src]
            while root is not None and names[root].startswith("limb"):
                root = parents[root]
            rest3[out] = as_points3(chain)
            radii[out] = _chain_radii([p.name for p in parts], [p.parent for p in parts], rest_xy,
                                      [p.skeleton.radii.astype(np.float64) for p in parts], src)
            parents[out] = root
            completed.append(names[out])
    for leg, out, _, z in assigned:
        rest3[out][:, 2] = z
        rest3[out][:, 0] += shift_x[leg[0]]
    legs: list[_Leg] = []
    widened: dict[str, float] = {}
    scales: dict[str, float] = {}
    for leg, out, src, z in assigned:
        chain, own0 = chains[src]
        chain = chain + np.array([shift_x[leg[0]], 0.0])
        kk, bend = _knee(chain, leg.startswith("F"))
        l1 = float(np.linalg.norm(chain[kk] - chain[0]))
        l2 = float(np.linalg.norm(chain[-1] - chain[kk]))
        h = float(ground - chain[0, 1])
        lim = gait.angle_limits.get(leg, {}).get("flexion", base.angle_limits[leg]["flexion"])
        fmin, fmax = _flex_range(lim)
        fmin = max(MIN_FLEXION, fmin)
        # the links scaled so that the leg standing under its hip bends its knee as in the rest
        # pose (kept inside the limits, with room for a swing): a leg drawn reaching far back
        # is longer than the hip is high
        rest_flex = abs(float(np.angle(np.exp(1j * (np.arctan2(*(chain[-1] - chain[kk])[::-1])
                                                         - np.arctan2(*(chain[kk] - chain[0])[::-1]))))))
        want_flex = float(np.clip(rest_flex, fmin + MIN_FLEXION, max(fmax - LIFT_FLEXION, fmin + MIN_FLEXION)))
        k_len = h / _reach(l1, l2, want_flex)
        l1, l2 = l1 * k_len, l2 * k_len
        scales[leg] = round(float(k_len), 4)
        stand = want_flex
        if stand + LIFT_FLEXION > fmax:
            widened[leg] = round(float(np.degrees(stand + LIFT_FLEXION - fmax)), 3)
            fmax = stand + LIFT_FLEXION
        own = slice(0 if names[out] in completed else own0, None)
        legs.append(_Leg(leg, out, src, z, chain, own, kk, l1, l2, bend, h, (fmin, fmax)))
    by_leg = {lg.gait_leg: lg for lg in legs}
    # ---- stance excursions: each leg's hip travel while its paw stands, from the pattern
    hip_x = {lg.gait_leg: float(lg.chain[0, 0]) for lg in legs}
    fx = np.mean([hip_x["FL"], hip_x["FR"]])
    hx = np.mean([hip_x["HL"], hip_x["HR"]])
    body_px = float(fx - hx) if fx - hx > 1e-6 else float(arc_lengths(body)[-1])
    stride_px = float(speed) / fps * T if speed is not None else float(stride_bl) * body_px
    ph = np.asarray(phases, np.float64)
    share = _stance_shares(ph, duty)  # D_i / (duty * stride): 1 for every leg of a regular walk
    u = stride_px / T  # mean body speed, px per frame
    exc = {leg: float(share[i]) * duty * stride_px for i, leg in enumerate(LEGS)}
    offs = np.array([hip_x[leg] for leg in LEGS])
    pattern = pattern_table(ph, duty, T, n, start=start)
    td0 = {leg: float(exc[leg]) / 2.0 for leg in LEGS}
    X, c, u_t, table = _simulate(pattern, ph, duty, T, start, offs, td0, exc)
    # the walk is the same up to a scale of the stride and a shift of each leg's gaps (paw x less
    # hip x): place each leg's range of gaps on the middle of its measured hip->paw angles, and
    # shrink the stride (and speed) where a knee's flexion limits would not reach it
    gaps = X - (offs[None, :] + (c - c[0])[:, None])
    centre, fit = {}, 1.0
    for i, lg in enumerate(by_leg[leg] for leg in LEGS):
        leg = lg.gait_leg
        leg_lim = gait.angle_limits.get(leg, {}).get("leg", base.angle_limits[leg]["leg"])
        mid = 0.5 * (leg_lim[0] + leg_lim[1])
        centre[leg] = lg.height * np.cos(mid) / max(np.sin(mid), 1e-6)
        half = 0.5 * float(gaps[:, i].max() - gaps[:, i].min())
        gmax = float(np.sqrt(max(_reach(lg.l1, lg.l2, lg.flex[0]) ** 2 - lg.height**2, 0.0)))
        if abs(centre[leg]) + half > gmax:
            if gmax - abs(centre[leg]) < 0.5 * half:  # too little room there: under the hip
                centre[leg] = 0.0
            fit = min(fit, (gmax - abs(centre[leg])) / max(half, 1e-12))
    limited = fit < 1.0
    mids = {leg: 0.5 * float(gaps[:, i].max() + gaps[:, i].min()) for i, leg in enumerate(LEGS)}
    g_td = {leg: centre[leg] + fit * (td0[leg] - mids[leg]) for leg in LEGS}
    exc = {leg: fit * v for leg, v in exc.items()}
    u, stride_px = u * fit, stride_px * fit
    X, c, u_t, table = _simulate(pattern, ph, duty, T, start, offs, g_td, exc)
    gaps = X - (offs[None, :] + (c - c[0])[:, None])
    # the motion limits: the front limit where every paw lands, the rear one where paws lift on
    # average; ``limit_table`` is the table that switching at these limits alone gives
    g_lo, lifts = {}, {}
    for i, leg in enumerate(LEGS):
        at = [gaps[t - 1, i] for t in range(1, n) if table[i, t] == 1 and table[i, t - 1] == 0]
        lifts[leg] = at
        g_lo[leg] = float(np.mean(at)) if at else g_td[leg] - exc[leg]
    limit_table = table.copy()
    tol = 1e-9 * max(stride_px, 1.0)
    for t in range(1, n):
        for i, leg in enumerate(LEGS):
            was = table[i, t - 1]
            step = u_t[t] if u_t[t] > 0 else u
            limit_table[i, t] = (1 if was == 0 and gaps[t - 1, i] - 0.5 * step <= g_lo[leg] + tol else
                                 0 if was == 1 and gaps[t - 1, i] >= g_td[leg] - tol else was)
    # ---- poses
    frames = [np.repeat(r[None], n, axis=0) for r in rest3]
    shift = c - c[0]
    leg_parts = {lg.part for lg in legs}
    for k in range(len(rest3)):
        if k not in leg_parts:
            frames[k][:, :, 0] += shift[:, None]
    flex_seen = {leg: [np.inf, -np.inf] for leg in LEGS}
    swing_q = _swing_progress(table)
    for i, leg in enumerate(LEGS):
        lg = by_leg[leg]
        dmin = _reach(lg.l1, lg.l2, lg.flex[1])
        for t in range(n):
            hip = lg.chain[0] + np.array([shift[t], 0.0])
            paw = np.array([X[t, i], ground])
            if table[i, t] == 1:
                gap = X[t, i] - hip[0]
                q = swing_q[i, t]
                lift = LIFT * lg.height * np.sin(np.pi * q)
                most = lg.height - np.sqrt(max(dmin**2 - gap**2, 0.0))  # the knee's flexion limit
                paw[1] = ground - max(0.0, min(lift, most))
            knee, flex = _ik(hip, paw, lg)
            flex_seen[leg][0] = min(flex_seen[leg][0], abs(flex))
            flex_seen[leg][1] = max(flex_seen[leg][1], abs(flex))
            frames[lg.part][t, :, :2] = _pose_chain(lg, hip, knee, paw)
    # a part that hangs on a leg but is not one (a dew claw, a limb too short) goes with the
    # point of the leg it hangs from
    def on_a_leg(k: int) -> bool:
        p = parents[k]
        return p is not None and (p in leg_parts or on_a_leg(p))

    for k in range(len(rest3)):  # parents come before their children
        if k in leg_parts or not on_a_leg(k):
            continue
        p = parents[k]
        j = int(np.argmin(np.linalg.norm(rest3[p][:, :2] - rest3[k][0, :2], axis=1)))
        frames[k] = rest3[k][None] + (frames[p][:, j] - rest3[p][j])[:, None, :]
    synth_rule = phase_rule_disagreement(table, T)
    info = {
        "synthesiser": "quadruped walk, paper 2.3.2 eq. 9-10",
        "gait_source": gait.source,
        "filled_from_default": filled,
        "period_frames": round(T, 4),
        "period_s": round(float(period_s), 4),
        "duty_target": round(duty, 4),
        "duty": round(float(np.mean(table == 0)), 4),
        "phases": [round(float(p), 4) for p in ph],
        "start_phase": round(start, 6),
        "seed": seed,
        "legs": list(LEGS),
        "leg_parts": {lg.gait_leg: names[lg.part] for lg in legs},
        "copied_legs": copies,
        "whole_legs": completed,
        "n_legs_in_model": len(legs_src),
        "mirrored": not right,
        "ground_y": float(ground),
        "body_length_px": round(body_px, 4),
        "stride_px": round(stride_px, 4),
        "stance_excursion_px": {leg: round(v, 4) for leg, v in exc.items()},
        "stride_limited_by_knee": bool(limited),
        "u_px_per_frame": round(u, 6),
        "u_range_px_per_frame": [round(float(u_t[1:].min()), 6), round(float(u_t[1:].max()), 6)],
        "speed_px_per_s": round(float(c[-1] - c[0]) / max(n - 1, 1) * fps, 4),
        "lift_gap_spread_px": {leg: round(float(np.ptp(v)), 4) if v else None for leg, v in lifts.items()},
        "hip_angle_limits_deg": {leg: [round(float(np.degrees(np.arctan2(by_leg[leg].height, g_td[leg]))), 3),
                                       round(float(np.degrees(np.arctan2(by_leg[leg].height, g_lo[leg]))), 3)]
                                 for leg in LEGS},
        "flexion_limits_deg": {leg: [round(float(np.degrees(v)), 3) for v in by_leg[leg].flex] for leg in LEGS},
        "flexion_widened_deg": widened,
        "leg_length_scale": scales,
        "flexion_seen_deg": {leg: [round(float(np.degrees(v)), 3) for v in flex_seen[leg]] for leg in LEGS},
        "table": [[int(v) for v in row] for row in table],
        "pattern_disagreement": round(float(np.mean(table != pattern)), 4),
        "limit_rule_disagreement": round(float(np.mean(limit_table != table)), 4),
        "phase_rule_disagreement": None if synth_rule is None else round(float(synth_rule), 4),
        "static_legs_min": int((table == 0).sum(axis=0).min()),
    }
    return BodyMotion(names=tuple(names), parents=tuple(parents), rest=tuple(rest3),
                      radii=tuple(radii), frames=tuple(frames), fps=float(fps), view="side",
                      scale=float(scale), name=str(name), info=info)

