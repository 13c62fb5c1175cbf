"""A prototype motion bent onto a path and laid on the local ground (Panagiotakis and
Tziritas, section 2.5, Eq. 15-19).

The path: one cubic Hermite segment between consecutive path points (Eq. 16: ``c(0) = A``,
``c(1) = B`` and the path's direction at both ends), the direction at a point the mean of the
unit chords on either side of it (at the ends, the next direction mirrored in the end chord,
as a circle through three points has it), the tangent's length the segment's chord (so a
segment neither overshoots nor loops; the path is continuous in direction, G1). Arc length (Eq. 17) is
computed numerically: dense samples of each segment, the cumulative chord length, and its
inverse by linear interpolation.

The motion: a point of the prototype at ``(u, y, v)`` (u along +X, the straight path;
v sideways, +Z; y its height) goes to ``c(s) + v * w_k / |w_k|`` (Eq. 18-19, ``w_k =
(-z', x')`` the path's normal at s), with ``s = u - u_0`` the arc length along the path: the
prototype's arc lengths are kept, not stretched to the path (Eq. 17's proportion with the
path as long as the prototype's travel), and ``u_0`` is the hindmost point of the first
frame, so the animal starts wholly on the path, its tail at U_1. Beyond the path's ends the
path goes on straight along its end tangents (said in :attr:`PathMotion.info`).

Height: in every frame a least-squares plane ``Y = a X + b Z + d`` is fitted to the world
points within ``ground_radius`` of the animal's centre of mass on the ground
(:func:`numpy.linalg.lstsq`); the bent animal is turned about its centre of mass by the
smallest rotation that takes +Y to the plane's normal, and moved so that its own ground
(y = 0 of the prototype, where its lowest points rest) is that plane.

This works on the :class:`~zoopraxis.motion.Rig` level (joints' world positions and
rotations, metres) rather than on :class:`~zoopraxis.motion.BodyMotion` (pixels of a picture
whose axes depend on its view): a rig is already in the world's units and axes for a snake
(top view) and a quadruped (side view) alike, each joint's rotation can be turned with the
path's heading at its arc length, and the result is a Rig that
:func:`zoopraxis.export.gltf_skin.build_skinned` and the VRML and preview writers take as it
is (the bind pose is unchanged; only the joints move).

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)``; quaternions
``(x, y, z, w)``.

References
----------
C. Panagiotakis and G. Tziritas, animal models and motion synthesis in 3D, section 2.5.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.motion._rig import Rig, matrix_to_quat, quat_to_matrix

log = logging.getLogger(__name__)

#: Dense samples per Hermite segment for the arc length.
SAMPLES = 64
#: Prototype points this close to its ground (metres) count as the animal's lowest points.
LOW = 1e-3


@dataclass(frozen=True, eq=False)
class SmoothPath:
    """A G1 piecewise cubic Hermite path on the ground, parameterised by arc length.

    Attributes
    ----------
    points : (M, 2) float64
        The points it passes, ``(X, Z)`` metres.
    tangents : (M, 2) float64
        Unit directions at the points.
    s : (D,) float64
        Arc length of the dense samples, metres (0 at the first point).
    param : (D,) float64
        Their Hermite parameter, segment index plus t in [0, 1].
    """

    points: np.ndarray
    tangents: np.ndarray
    s: np.ndarray
    param: np.ndarray

    @property
    def length(self) -> float:
        """The path's length, metres."""
        return float(self.s[-1])

    def _eval(self, param: np.ndarray):
        """Position, first and second derivative at Hermite parameters."""
        m = len(self.points) - 1
        k = np.clip(np.floor(param).astype(np.int64), 0, m - 1)
        t = (param - k)[..., None]
        p0, p1 = self.points[k], self.points[k + 1]
        chord = np.linalg.norm(p1 - p0, axis=-1, keepdims=True)
        m0, m1 = self.tangents[k] * chord, self.tangents[k + 1] * chord
        t2, t3 = t * t, t * t * t
        pos = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1
        d1 = (6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * p1 + (3 * t2 - 2 * t) * m1
        d2 = (12 * t - 6) * p0 + (6 * t - 4) * m0 + (-12 * t + 6) * p1 + (6 * t - 2) * m1
        return pos, d1, d2

    def at(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The path at arc lengths ``s`` (beyond the ends: straight on along the end tangents).

        Parameters
        ----------
        s : array_like
            Arc lengths, metres.

        Returns
        -------
        xz : (..., 2) float64
            Ground points ``(X, Z)``.
        tangent : (..., 2) float64
            Unit directions ``w / |w|``.
        curvature : (...,) float64
            Signed curvature ``(x' z'' - z' x'') / |c'|^3``, 1/metres (0 beyond the ends).
        """
        s = np.asarray(s, np.float64)
        inside = np.clip(s, 0.0, self.length)
        pos, d1, d2 = self._eval(np.interp(inside, self.s, self.param))
        speed = np.linalg.norm(d1, axis=-1)
        tangent = d1 / np.maximum(speed, 1e-12)[..., None]
        curv = (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / np.maximum(speed, 1e-12) ** 3
        over = s - inside
        pos = pos + over[..., None] * tangent
        return pos, tangent, np.where(over != 0, 0.0, curv)


def smooth_path(points, *, samples: int = SAMPLES) -> SmoothPath:
    """The smooth path through ground points (Eq. 16-17).

    Parameters
    ----------
    points : (M, 2) or (M, 3) array_like
        ``(X, Z)`` or world ``(X, Y, Z)`` points (Y is dropped), metres; M >= 2.
        Consecutive duplicates are dropped.
    samples : int, keyword-only
        Dense samples per segment for the arc length.

    Returns
    -------
    SmoothPath
    """
    p = np.asarray(points, np.float64)
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ConfigError(f"path: expected (M, 2) ground or (M, 3) world points, got shape {p.shape}")
    xz = p[:, [0, 2]] if p.shape[1] == 3 else p.copy()
    keep = np.r_[True, np.linalg.norm(np.diff(xz, axis=0), axis=1) > 1e-9]
    xz = xz[keep]
    if len(xz) < 2:
        raise ConfigError("path: needs two distinct ground points at least")
    chords = np.diff(xz, axis=0)
    unit = chords / np.linalg.norm(chords, axis=1, keepdims=True)
    tan = np.empty_like(xz)
    tan[0], tan[-1] = unit[0], unit[-1]
    mid = unit[:-1] + unit[1:]
    norm = np.linalg.norm(mid, axis=1, keepdims=True)
    tan[1:-1] = np.where(norm > 1e-9, mid / np.maximum(norm, 1e-12), unit[1:])  # a U-turn: the outgoing chord
    if len(xz) > 2:  # the ends: the next direction mirrored in the end chord (a circle's tangent on an arc)
        tan[0] = 2 * (tan[1] @ unit[0]) * unit[0] - tan[1]
        tan[-1] = 2 * (tan[-2] @ unit[-1]) * unit[-1] - tan[-2]
    m = len(xz) - 1
    param = (np.arange(m)[:, None] + np.linspace(0.0, 1.0, int(samples) + 1)[None, :-1]).ravel()
    param = np.r_[param, float(m)]
    path = SmoothPath(points=xz, tangents=tan, s=np.zeros(1), param=param)
    pos, _, _ = path._eval(param)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pos, axis=0), axis=1))]
    return SmoothPath(points=xz, tangents=tan, s=s, param=param)


def yaw_matrix(tangent: np.ndarray) -> np.ndarray:
    """Rotations about +Y taking +X to ``(tx, 0, tz)`` (and +Z to ``(-tz, 0, tx)``, the
    normal ``w_k`` of Eq. 19).

    Parameters
    ----------
    tangent : (..., 2) array_like
        Unit ground directions ``(tx, tz)``.

    Returns
    -------
    (..., 3, 3) float64
    """
    t = np.asarray(tangent, np.float64)
    c, sn = t[..., 0], -t[..., 1]
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, z, sn], -1), np.stack([z, o, z], -1), np.stack([-sn, z, c], -1)], -2)


def tilt_matrix(normal: np.ndarray) -> np.ndarray:
    """The smallest rotations taking +Y to unit ``normal`` (Rodrigues).

    Parameters
    ----------
    normal : (..., 3) array_like
        Unit normals with a positive Y.

    Returns
    -------
    (..., 3, 3) float64
    """
    n = np.asarray(normal, np.float64)
    axis = np.stack([n[..., 2], np.zeros_like(n[..., 0]), -n[..., 0]], -1)  # +Y x n
    s = np.linalg.norm(axis, axis=-1)
    c = n[..., 1]
    k = axis / np.maximum(s, 1e-15)[..., None]
    kx = np.zeros(n.shape[:-1] + (3, 3))
    kx[..., 0, 1], kx[..., 0, 2] = -k[..., 2], k[..., 1]
    kx[..., 1, 0], kx[..., 1, 2] = k[..., 2], -k[..., 0]
    kx[..., 2, 0], kx[..., 2, 1] = -k[..., 1], k[..., 0]
    eye = np.broadcast_to(np.eye(3), kx.shape)
    return eye + s[..., None, None] * kx + (1 - c)[..., None, None] * (kx @ kx)


def fit_ground_plane(points: np.ndarray) -> np.ndarray:
    """The least-squares plane ``Y = a X + b Z + d`` of world points.

    Parameters
    ----------
    points : (N, 3) array_like
        World metres, +Y up (N >= 3, not all on one line on the ground).

    Returns
    -------
    (3,) float64
        ``(a, b, d)``.
    """
    p = np.asarray(points, np.float64)
    a = np.column_stack([p[:, 0], p[:, 2], np.ones(len(p))])
    coef, _, rank, _ = np.linalg.lstsq(a, p[:, 1], rcond=None)
    if rank < 3:
        raise ConfigError("ground plane: the world points under the animal lie on a line; need a patch of ground")
    return coef


def skin_frames(rig: Rig, frames) -> np.ndarray:
    """``(F, V, 3)`` skinned vertices of several frames at once (:meth:`Rig.skinned_frames`).

    Parameters
    ----------
    rig : Rig
        Metres, +Y up.
    frames : (F,) int array_like
        Frame indices.

    Returns
    -------
    (F, V, 3) float64
    """
    return rig.skinned_frames(frames)


def body_curvature(rig: Rig, *, part: int = 0, quantile: float = 95.0) -> float:
    """The largest bend the body makes on the ground in its own motion: per frame the
    largest discrete curvature of the part's joints on the ground (``2 sin(turn) / |p_{i+1}
    - p_{i-1}|``), and of those the ``quantile`` percentile over the frames (so that one
    odd frame does not decide).

    Parameters
    ----------
    rig : Rig
        The prototype (metres, +Y up).
    part : int, keyword-only
        The part whose joints are the body's axis (the root).
    quantile : float, keyword-only

    Returns
    -------
    float
        1/metres; 0 for a body that never bends on the ground (a side-view quadruped).
    """
    xz = rig.positions[:, rig.joint_part == part][:, :, [0, 2]]
    if xz.shape[1] < 3:
        return 0.0
    a, b = xz[:, 1:-1] - xz[:, :-2], xz[:, 2:] - xz[:, 1:-1]
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    la, lb = np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1)
    span = np.linalg.norm(xz[:, 2:] - xz[:, :-2], axis=-1)
    sin = np.abs(cross) / np.maximum(la * lb, 1e-15)
    k = 2 * sin / np.maximum(span, 1e-15)
    return float(np.percentile(k.max(axis=1), quantile))


@dataclass(frozen=True, eq=False)
class PathMotion:
    """A prototype motion carried onto a path and the ground.

    Attributes
    ----------
    rig : Rig
        The moved rig (same bind pose and mesh; joints' world positions and rotations per
        frame), ready for :func:`zoopraxis.export.gltf_skin.build_skinned`.
    path : SmoothPath
    planes : (T, 3) float64
        Each frame's local ground plane ``(a, b, d)``: ``Y = a X + b Z + d``.
    centres : (T, 3) float64
        The animal's centre of mass per frame (mean of its joints), metres.
    lowest_to_plane : (T,) float64
        Signed distance of each frame's lowest vertex to its plane, metres (along the
        normal; 0: resting on it).
    lowest_to_terrain : (T,) float64
        Mean, over each frame's lowest points (the prototype's vertices within :data:`LOW`
        of its ground), of their height above the world's terrain under them, metres.
    curvature : dict
        The realism check: the path's largest curvature, the body's, and where the path
        bends more (arc-length intervals).
    lift : (T,) float64
        How far each frame was lifted off its plane to rest on the terrain, metres (0 for
        ``rest="plane"``).
    info : dict
        JSON-ready: arc-length offset, how far the motion runs beyond the path, the radius.
    """

    rig: Rig
    path: SmoothPath
    planes: np.ndarray
    centres: np.ndarray
    lowest_to_plane: np.ndarray
    lowest_to_terrain: np.ndarray
    curvature: dict
    lift: np.ndarray
    info: dict = field(default_factory=dict)


def _bend(rig: Rig, path: SmoothPath, u0: float):
    """Eq. 18-19 for every joint and frame: positions (T, J, 3), rotations (T, J, 3, 3), and
    the arc length of each joint."""
    pos = rig.positions
    s = pos[..., 0] - u0
    xz, tan, _ = path.at(s)
    normal = np.stack([-tan[..., 1], tan[..., 0]], -1)  # w_k / |w_k|
    ground = xz + pos[..., 2:3] * normal
    bent = np.stack([ground[..., 0], pos[..., 1], ground[..., 1]], -1)
    rot = yaw_matrix(tan) @ quat_to_matrix(rig.rotations)
    return bent, rot, s


def _curvature_report(path: SmoothPath, body: float, assumed: bool, step: float) -> dict:
    s = np.arange(0.0, path.length + step, step)
    s = np.minimum(s, path.length)
    _, _, k = path.at(s)
    ak = np.abs(k)
    over = ak > body
    spans = []
    if over.any():
        edges = np.flatnonzero(np.diff(np.r_[0, over.astype(np.int8), 0]))
        for a, b in zip(edges[0::2], edges[1::2]):
            spans.append({"from_m": round(float(s[a]), 4), "to_m": round(float(s[b - 1]), 4),
                          "max_curvature_per_m": round(float(ak[a:b].max()), 4)})
    return {"path_max_curvature_per_m": round(float(ak.max()), 4), "body_max_curvature_per_m": round(body, 4),
            "body_curvature": "assumed" if assumed else "measured", "realistic": not spans,
            "path_bends_more_at": spans, "fraction_over": round(float(over.mean()), 4)}


def follow_path(rig: Rig, path, world=None, *, ground_radius: float | None = None, u0: float | None = None,
                body_bend: float | None = None, rest: str = "plane") -> PathMotion:
    """Carry a prototype rig's motion along a path and onto the world's local ground.

    Parameters
    ----------
    rig : Rig
        The prototype (:func:`zoopraxis.motion.rig`): metres, +Y up, moving along +X on the
        ground y = 0.
    path : SmoothPath or (M, 2) / (M, 3) array_like
        The path (:func:`smooth_path` of :attr:`Plan.points`, or the points themselves).
    world : World, optional
        The terrain; None: the flat ground y = 0 (only the bending, Eq. 15-19).
    ground_radius : float, keyword-only
        World points within this ground distance of the centre of mass fit the plane;
        None: the body's length (the rig's extent along X).
    u0 : float, keyword-only
        The prototype's X that goes to the path's start; None: the hindmost joint of the
        first frame.
    body_bend : float, keyword-only
        The body's largest curvature (1/m) for the realism check; None:
        :func:`body_curvature`, or ``2 / length`` (a turning circle of half the body's
        length, assumed) where the body never bends on the ground.
    rest : {"plane", "terrain"}, keyword-only
        ``"plane"`` (the paper): the lowest points on the local ground plane. ``"terrain"``:
        then lifted straight up in frames where some of them would be under the terrain
        (the plane of a convex patch, a ridge, runs under it), until the deepest touches it.

    Returns
    -------
    PathMotion
    """
    if rest not in ("plane", "terrain"):
        raise ConfigError(f"rest: expected plane or terrain, got {rest!r}")
    if rest == "terrain" and world is None:
        raise ConfigError("rest: 'terrain' needs a world")
    if not isinstance(path, SmoothPath):
        path = smooth_path(path)
    length = float(np.ptp(rig.mesh.vertices[:, 0]))
    radius = length if ground_radius is None else float(ground_radius)
    if not (np.isfinite(radius) and radius > 0):
        raise ConfigError(f"ground_radius: expected metres > 0, got {ground_radius!r}")
    u0 = float(rig.positions[0, :, 0].min()) if u0 is None else float(u0)
    bent, rot, s = _bend(rig, path, u0)
    t_n = rig.n_frames
    centres = bent.mean(axis=1)
    if world is None:
        planes = np.zeros((t_n, 3))
    else:
        from scipy.spatial import cKDTree

        tree = cKDTree(world.points[:, [0, 2]])
        near = tree.query_ball_point(centres[:, [0, 2]], radius)
        planes = np.empty((t_n, 3))
        for t, idx in enumerate(near):
            if len(idx) < 3:
                raise ConfigError(f"frame {t}: fewer than 3 world points within {radius:.3g} m of the animal at "
                                  f"({centres[t, 0]:.3g}, {centres[t, 2]:.3g}); the path leaves the terrain")
            planes[t] = fit_ground_plane(world.points[idx])
    normal = np.column_stack([-planes[:, 0], np.ones(t_n), -planes[:, 1]])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    tilt = tilt_matrix(normal)  # (T, 3, 3)
    foot = np.column_stack([centres[:, 0], planes[:, 0] * centres[:, 0] + planes[:, 1] * centres[:, 2] + planes[:, 2],
                            centres[:, 2]])
    new_c = foot + centres[:, 1:2] * normal
    positions = new_c[:, None, :] + np.einsum("tij,tkj->tki", tilt, bent - centres[:, None, :])
    rotations = matrix_to_quat(tilt[:, None] @ rot)
    for t in range(1, t_n):
        flip = (rotations[t] * rotations[t - 1]).sum(-1) < 0
        rotations[t, flip] *= -1
    moved = Rig(mesh=rig.mesh, vertex_joint=rig.vertex_joint, joint_part=rig.joint_part, joint_names=rig.joint_names,
                bind=rig.bind, positions=positions, rotations=rotations, fps=rig.fps)
    # the lowest points: the prototype's vertices on its ground (y < LOW; its lowest vertex
    # where none is), followed through the move
    to_plane = np.empty(t_n)
    to_terrain = np.empty(t_n)
    lifted = np.zeros(t_n)
    for t0 in range(0, t_n, 100):
        frames = np.arange(t0, min(t0 + 100, t_n))
        proto, v = skin_frames(rig, frames), skin_frames(moved, frames)
        d = np.einsum("tvi,ti->tv", v - foot[frames, None, :], normal[frames])
        low = proto[..., 1] < np.maximum(LOW, proto[..., 1].min(axis=1, keepdims=True) + LOW)
        if world is None:
            ground = np.zeros(v.shape[:2])
        else:
            ground = world.height_at(v[..., [0, 2]])
        above = v[..., 1] - ground
        if rest == "terrain":
            lift = np.maximum(0.0, -np.where(low, above, np.inf).min(axis=1))
            positions[frames, :, 1] += lift[:, None]
            above = above + lift[:, None]
            d = d + (lift * normal[frames, 1])[:, None]
            lifted[frames] = lift
        to_plane[frames] = d.min(axis=1)
        to_terrain[frames] = np.where(low, above, 0.0).sum(axis=1) / low.sum(axis=1)
    new_c[:, 1] += lifted
    assumed = False
    if body_bend is None:
        body_bend = body_curvature(rig)
        if body_bend < 1e-6:
            body_bend, assumed = 2.0 / max(length, 1e-9), True
    curvature = _curvature_report(path, float(body_bend), assumed, step=max(path.length / 2000, 1e-3))
    if not curvature["realistic"]:
        log.info("terrain: the path bends more than the body (%.3g > %.3g 1/m) at %d place(s)",
                 curvature["path_max_curvature_per_m"], body_bend, len(curvature["path_bends_more_at"]))
    beyond = float(max(s.max() - path.length, 0.0))
    info = {"u0_m": round(u0, 6), "ground_radius_m": round(radius, 6), "path_length_m": round(path.length, 6),
            "beyond_path_end_m": round(beyond, 6), "travel_m": round(float(s.max() - s.min()), 6),
            "rest": rest, "mean_lift_m": float(lifted.mean()), "frames_lifted": int((lifted > 0).sum()),
            "mean_abs_lowest_to_plane_m": float(np.mean(np.abs(to_plane))),
            "mean_lowest_to_terrain_m": float(np.mean(to_terrain)),
            "mean_abs_lowest_to_terrain_m": float(np.mean(np.abs(to_terrain)))}
    if beyond > 0:
        log.info("terrain: the motion runs %.3g m beyond the path's end (straight on along its last tangent)", beyond)
    return PathMotion(rig=moved, path=path, planes=planes, centres=new_c, lowest_to_plane=to_plane,
                      lowest_to_terrain=to_terrain, curvature=curvature, lift=lifted, info=info)
