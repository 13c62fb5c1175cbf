"""The 3D rig of a :class:`~zoopraxis.motion.BodyMotion`: a mesh of ellipse sections in its
bind pose, one joint per skeleton point, and every joint's place in every frame.

Each ring of the body (paper section 2.2: an ellipse around each skeleton point) is bound
to the joint at its skeleton point; the joint sits on the point and turns with the body's
axis there (its frame: the axis direction, the in-plane normal, the body plane's normal), so
skinning the bind mesh with a frame's joints gives the mesh of ellipse sections around that
frame's skeleton points, exactly. The exporters write the joints as a glTF skin or the
skinned vertices as VRML coordinate interpolators.

Conventions: the world is metres, right-handed, +Y up. A ``"top"`` view maps the picture's
``(x, y)`` to the ground ``(X, Z)`` and its depth to height (each ring's centre at its depth
semi-axis above y = 0, so the body lies on the ground); a ``"side"`` view maps ``(x, y)`` to
``(X, -Y)`` with the lowest point of the rest pose (a foot's ring) on y = 0. The origin is
under the centre of the root part's points in the first frame; the animal faces +X there. Quaternions are
``(x, y, z, w)`` (glTF's order).
"""

from __future__ import annotations

from dataclasses import dataclass

from functools import cached_property

import numpy as np

from zoopraxis.body._mesh import DEFAULT_ECCENTRICITY, DEFAULT_RING_POINTS, Mesh, _vertex_normals, tube_faces
from zoopraxis.errors import ConfigError
from zoopraxis.motion._body import BodyMotion

#: The body plane's normal in the world, per view.
PLANE_NORMAL = {"top": np.array([0.0, 1.0, 0.0]), "side": np.array([0.0, 0.0, 1.0])}


@dataclass(frozen=True, eq=False)
class Rig:
    """A skinned body and its joints over time.

    Attributes
    ----------
    mesh : Mesh
        The bind pose (metres, Y up); part ``i``'s vertices are contiguous, ring by ring.
    vertex_joint : (V,) int64
        The joint each vertex is bound to (weight 1).
    joint_part : (J,) int64
        The part of each joint (joints are numbered part by part, point by point).
    joint_names : tuple of str
        ``"<part>_<k>"``.
    bind : (J, 4, 4) float64
        Each joint's world matrix in the bind pose.
    positions : (T, J, 3) float64
        Each joint's world position per frame, metres.
    rotations : (T, J, 4) float64
        Each joint's world rotation per frame, unit quaternions ``(x, y, z, w)``, the sign
        chosen continuous over time.
    fps : float
        Frames per second.
    """

    mesh: Mesh
    vertex_joint: np.ndarray
    joint_part: np.ndarray
    joint_names: tuple[str, ...]
    bind: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray
    fps: float

    @property
    def n_frames(self) -> int:
        """T."""
        return int(self.positions.shape[0])

    @cached_property
    def inverse_bind(self) -> np.ndarray:
        """``(J, 4, 4)`` inverses of :attr:`bind` (the skin's inverse bind matrices), computed once."""
        return np.linalg.inv(self.bind)

    def skinned_frames(self, frames) -> np.ndarray:
        """``(F, V, 3)`` vertices of several frames at once (linear blend skinning, one joint
        per vertex).

        Parameters
        ----------
        frames : (F,) int array_like
            Frame indices.

        Returns
        -------
        (F, V, 3) float64
            Metres, Y up.
        """
        f = np.asarray(frames, np.int64)
        turn = quat_to_matrix(self.rotations[f])  # (F, J, 3, 3)
        inv = self.inverse_bind
        r = turn @ inv[None, :, :3, :3]
        t = self.positions[f] + np.einsum("fjik,jk->fji", turn, inv[:, :3, 3])
        j = self.vertex_joint
        return np.einsum("fvik,vk->fvi", r[:, j], self.mesh.vertices) + t[:, j]

    def skinned(self, t: int) -> np.ndarray:
        """``(V, 3)`` vertices of frame ``t`` (:meth:`skinned_frames` of one frame).

        Parameters
        ----------
        t : int
            Frame index.

        Returns
        -------
        (V, 3) float64
            Metres, Y up.
        """
        return self.skinned_frames([t])[0]

    def mesh_at(self, t: int) -> Mesh:
        """The body of frame ``t`` as a :class:`~zoopraxis.body.Mesh` (for the preview).

        Parameters
        ----------
        t : int
            Frame index.

        Returns
        -------
        Mesh
        """
        v = self.skinned(t)
        m = self.mesh
        return Mesh(vertices=v, normals=_vertex_normals(v, m.faces), faces=m.faces, vertex_part=m.vertex_part,
                    parts=m.parts, parents=m.parents, origins=m.origins, name=m.name, scale=m.scale)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices of unit quaternions ``(x, y, z, w)``.

    Parameters
    ----------
    q : (..., 4) array_like

    Returns
    -------
    (..., 3, 3) float64
    """
    x, y, z, w = np.moveaxis(np.asarray(q, np.float64), -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(x, y, z, w)`` of rotation matrices (Shepperd's method, the
    largest of the four candidates divided by).

    Parameters
    ----------
    m : (..., 3, 3) array_like
        Rotation matrices.

    Returns
    -------
    (..., 4) float64
        ``w >= 0``.
    """
    m = np.asarray(m, np.float64)
    tr = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    cand = np.stack([
        np.stack([1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2], m[..., 0, 1] + m[..., 1, 0],
                  m[..., 0, 2] + m[..., 2, 0], m[..., 2, 1] - m[..., 1, 2]], -1),
        np.stack([m[..., 0, 1] + m[..., 1, 0], 1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
                  m[..., 1, 2] + m[..., 2, 1], m[..., 0, 2] - m[..., 2, 0]], -1),
        np.stack([m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1],
                  1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2], m[..., 1, 0] - m[..., 0, 1]], -1),
        np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1], 1 + tr], -1),
    ], -2)  # (..., 4 candidates, 4)
    diag = np.stack([cand[..., 0, 0], cand[..., 1, 1], cand[..., 2, 2], cand[..., 3, 3]], -1)
    best = np.argmax(diag, axis=-1)
    q = np.take_along_axis(cand, best[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., 3:4] < 0, -q, q)


def _tangents(p: np.ndarray) -> np.ndarray:
    """Unit axis directions at each point of ``(..., K, 3)`` (central differences)."""
    d = np.empty_like(p)
    d[..., 1:-1, :] = p[..., 2:, :] - p[..., :-2, :]
    d[..., 0, :] = p[..., 1, :] - p[..., 0, :]
    d[..., -1, :] = p[..., -1, :] - p[..., -2, :]
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    if (n <= 0).any():
        raise ConfigError("motion: two consecutive skeleton points coincide; the axis has no direction there")
    return d / n


def joint_frames(points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Rotation matrices whose columns are (axis direction, in-plane normal, plane normal) at
    each point: the frame a ring of the body turns with.

    Parameters
    ----------
    points : (..., K, 3) array_like
        World points of a part, metres.
    normal : (3,) array_like
        The body plane's normal (the ring's depth direction).

    Returns
    -------
    (..., K, 3, 3) float64
        Right-handed orthonormal frames (the axis direction projected into the body plane).
    """
    t = _tangents(np.asarray(points, np.float64))
    n = np.broadcast_to(np.asarray(normal, np.float64), t.shape)
    t = t - (t * n).sum(-1, keepdims=True) * n
    t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-12)
    u = np.cross(n, t)
    return np.stack([t, u, n], axis=-1)


def _world(motion: BodyMotion, eccentricity: float, min_radius: float = 0.5, ground: float = 0.0):
    """The map from the motion's pixels to the world (a function of (..., K, 3) points and
    their (K,) radii); a side view's picture row ``ground`` is y = 0."""
    s = motion.scale
    first = motion.frames[0][0]  # the root part's first frame
    cx, cy = first[:, 0].mean(), first[:, 1].mean()
    if motion.view == "top":
        def world(p, radii):
            lift = eccentricity * np.maximum(radii, min_radius)  # each ring's lowest point on the ground
            return np.stack([(p[..., 0] - cx) * s, (p[..., 2] + lift) * s, (p[..., 1] - cy) * s], -1)
    else:
        def world(p, radii):
            return np.stack([(p[..., 0] - cx) * s, (ground - p[..., 1]) * s, p[..., 2] * s], -1)
    return world


def _ring_mesh(points: np.ndarray, frames: np.ndarray, radii: np.ndarray, eccentricity: float, m: int,
               scale: float, min_radius: float, cap: float):
    """Vertices and faces of one part's tube around world points with the given joint frames."""
    k = len(points)
    a = np.maximum(radii, min_radius) * scale
    b = eccentricity * a
    theta = 2.0 * np.pi * np.arange(m) / m
    u, n, t = frames[:, :, 1], frames[:, :, 2], frames[:, :, 0]
    ring = (points[:, None, :] + (a[:, None] * np.cos(theta))[..., None] * u[:, None, :]
            + (b[:, None] * np.sin(theta))[..., None] * n[:, None, :])
    head = points[0] - cap * b[0] * t[0]
    tail = points[-1] + cap * b[-1] * t[-1]
    verts = np.vstack([ring.reshape(k * m, 3), head, tail])
    # (t, u, n) right-handed: theta turns counter-clockwise seen from ahead (+t)
    faces = tube_faces(k, m, clockwise=False)
    owner = np.r_[np.repeat(np.arange(k), m), 0, k - 1]
    return verts, faces, owner


def rig(motion: BodyMotion, *, eccentricity: float = DEFAULT_ECCENTRICITY, n_ring_points: int = DEFAULT_RING_POINTS,
        min_radius: float = 0.5, cap: float = 0.5) -> Rig:
    """The skinned 3D body of a motion.

    Parameters
    ----------
    motion : BodyMotion
        Skeleton points per part and frame (pixels).
    eccentricity : float, keyword-only
        Depth semi-axis of each ellipse over its half-width d(p).
    n_ring_points : int, keyword-only
        M, vertices per ellipse (>= 3).
    min_radius : float, keyword-only
        Smallest half-width, pixels.
    cap : float, keyword-only
        How far each end's vertex stands beyond its last ring, in depth semi-axes.

    Returns
    -------
    Rig
        World metres, +Y up (module conventions).
    """
    if not (np.isfinite(eccentricity) and eccentricity > 0):
        raise ConfigError(f"eccentricity: expected a ratio > 0, got {eccentricity!r}")
    if int(n_ring_points) != n_ring_points or n_ring_points < 3:
        raise ConfigError(f"n_ring_points: expected a whole number >= 3, got {n_ring_points!r}")
    world = _world(motion, float(eccentricity), float(min_radius))
    normal = PLANE_NORMAL[motion.view]
    if motion.view == "side":  # the bind mesh's lowest vertex (a foot's) on y = 0
        low = [_ring_mesh(w, joint_frames(w, normal), rad, float(eccentricity), int(n_ring_points), motion.scale,
                          float(min_radius), float(cap))[0][:, 1].min()
               for w, rad in ((world(r, rad), rad) for r, rad in zip(motion.rest, motion.radii))]
        world = _world(motion, float(eccentricity), float(min_radius), ground=-min(low) / motion.scale)
    verts, faces, vpart, vjoint, jpart, names, binds, pos, rot, origins = [], [], [], [], [], [], [], [], [], []
    v_off = j_off = 0
    for i, (name, rest, radii, frames) in enumerate(zip(motion.names, motion.rest, motion.radii, motion.frames)):
        rest_w = world(rest, radii)
        rest_f = joint_frames(rest_w, normal)
        v, f, owner = _ring_mesh(rest_w, rest_f, radii, float(eccentricity), int(n_ring_points), motion.scale,
                                 float(min_radius), float(cap))
        verts.append(v)
        faces.append(f + v_off)
        vpart.append(np.full(len(v), i, np.int64))
        vjoint.append(owner + j_off)
        k = len(rest)
        jpart.append(np.full(k, i, np.int64))
        names.extend(f"{name}_{q}" for q in range(k))
        b = np.zeros((k, 4, 4))
        b[:, :3, :3] = rest_f
        b[:, :3, 3] = rest_w
        b[:, 3, 3] = 1.0
        binds.append(b)
        fw = world(frames, radii)
        pos.append(fw)
        rot.append(matrix_to_quat(joint_frames(fw, normal)))
        origins.append(rest_w[0])
        v_off += len(v)
        j_off += k
    vertices = np.vstack(verts)
    faces_all = np.vstack(faces)
    rotations = np.concatenate(rot, axis=1)
    # the quaternion's sign continuous over time (q and -q are the same turn; linear
    # interpolation between them is not)
    for t in range(1, len(rotations)):
        flip = (rotations[t] * rotations[t - 1]).sum(-1) < 0
        rotations[t, flip] *= -1
    mesh = Mesh(vertices=vertices, normals=_vertex_normals(vertices, faces_all), faces=faces_all,
                vertex_part=np.concatenate(vpart), parts=tuple(motion.names), parents=tuple(motion.parents),
                origins=np.array(origins), name=motion.name, scale=motion.scale)
    return Rig(mesh=mesh, vertex_joint=np.concatenate(vjoint), joint_part=np.concatenate(jpart),
               joint_names=tuple(names), bind=np.concatenate(binds), positions=np.concatenate(pos, axis=1),
               rotations=rotations, fps=motion.fps)
