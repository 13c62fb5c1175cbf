"""Bodies of ellipse cross-sections: a closed triangle mesh around skeleton points.

Conventions: skeleton points are ``(K, 2)`` float64 ``(x, y)`` pixels, origin at the centre of
the top-left pixel, y down. Meshes are 3D, right-handed, Y up, in metres (as glTF): the picture
point ``(x, y)`` at depth ``z`` pixels becomes ``((x - x0) * s, -(y - y0) * s, z * s)`` with
``s = scale`` metres per pixel and ``(x0, y0) = origin`` (default the picture's origin). The
picture plane is ``z = 0``; +Z points from the picture toward the viewer. Triangles are
counter-clockwise seen from outside (their right-hand normals point out).

References
----------
Construction of Animal Models and Motion Synthesis in 3D Virtual Environments using Image
Sequences, section 2.2: "the animal could be divided into parts whose normal sections are
ellipses ... computed using the skeleton points p (ellipse center), the d(p) and the
eccentricity of the ellipse".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from zoopraxis.body._articulate import Articulation
from zoopraxis.body._skeleton import Skeleton
from zoopraxis.errors import ConfigError

#: Depth semi-axis over the picture-plane semi-axis of each cross-section (1 = circular).
DEFAULT_ECCENTRICITY = 0.7
#: Vertices per ellipse (M).
DEFAULT_RING_POINTS = 16
#: Metres per pixel.
DEFAULT_SCALE = 0.01


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh of one or more closed parts.

    Attributes
    ----------
    vertices : (V, 3) float64
        Metres, right-handed, Y up (see the module's conventions).
    normals : (V, 3) float64
        Unit outward normals (area-weighted means of the faces around each vertex).
    faces : (F, 3) int64
        Vertex indices, counter-clockwise seen from outside.
    vertex_part : (V,) int64
        Index into :attr:`parts` of each vertex; each part's vertices and faces are contiguous.
    parts : tuple of str
        Part names (``"body"``, ``"head"``, ``"limb1"`` ...).
    parents : tuple of (int or None)
        Parent part of each part; None for the root.
    origins : (P, 3) float64
        Each part's pivot in metres: its joint with the parent (the first skeleton point; for
        the root, its first point too). Exporters place part nodes there.
    name : str
        The model's name.
    scale : float
        Metres per pixel of the picture the model came from.
    """

    vertices: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    vertex_part: np.ndarray
    parts: tuple[str, ...]
    parents: tuple[int | None, ...]
    origins: np.ndarray
    name: str
    scale: float

    @property
    def face_part(self) -> np.ndarray:
        """``(F,)`` part index of each face."""
        return self.vertex_part[self.faces[:, 0]]

    def part_arrays(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertices, normals and faces (indices local to the part) of part ``i``.

        Conventions: 3D, right-handed, Y up, metres (as glTF).

        Parameters
        ----------
        i : int
            Index into :attr:`parts`.

        Returns
        -------
        vertices : (v, 3) float64
            The part's vertices, metres.
        normals : (v, 3) float64
            Their unit outward normals.
        faces : (f, 3) int64
            Its triangles, indexing the part's own ``vertices`` (0 is its first vertex),
            counter-clockwise seen from outside. All three are empty for a part without
            vertices (or an ``i`` out of range).
        """
        v = np.flatnonzero(self.vertex_part == i)
        f = self.faces[self.face_part == i]
        if v.size == 0:
            return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        return self.vertices[v], self.normals[v], f - v[0]

    @property
    def bounds(self) -> np.ndarray:
        """``(2, 3)`` smallest and largest vertex coordinates."""
        return np.stack([self.vertices.min(axis=0), self.vertices.max(axis=0)])


# --- checks ---------------------------------------------------------------------------------


def _edges(faces: np.ndarray) -> np.ndarray:
    f = np.asarray(faces, dtype=np.int64)
    return np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])


def is_watertight(faces: np.ndarray) -> bool:
    """Every (undirected) edge is shared by exactly two faces.

    Parameters
    ----------
    faces : (F, 3) int
        Vertex indices of each triangle.

    Returns
    -------
    bool
    """
    e = np.sort(_edges(faces), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return bool(counts.size) and bool((counts == 2).all())


def is_consistently_oriented(faces: np.ndarray) -> bool:
    """Every directed edge occurs once and its reverse once (neighbours agree on the winding).

    Parameters
    ----------
    faces : (F, 3) int
        As for :func:`is_watertight`.

    Returns
    -------
    bool
        False also where a directed edge occurs twice (two faces wound against each other).
    """
    e = _edges(faces)
    directed, counts = np.unique(e, axis=0, return_counts=True)
    if not counts.size or (counts != 1).any():
        return False
    key = directed[:, 0] * (directed.max() + 1) + directed[:, 1]
    rev = directed[:, 1] * (directed.max() + 1) + directed[:, 0]
    return bool(np.isin(rev, key).all())


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Volume enclosed by a closed mesh: positive when its faces are counter-clockwise seen
    from outside (outward normals), negative when they are inside out.

    Parameters
    ----------
    vertices : (V, 3) float64
        Right-handed, Y up (metres for a :class:`Mesh`).
    faces : (F, 3) int
        Vertex indices of each triangle.

    Returns
    -------
    float
        In the cube of the vertices' unit.
    """
    v = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def face_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """``(F,)`` area of each triangle."""
    v = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
    return 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)


def degenerate_faces(vertices: np.ndarray, faces: np.ndarray, *, rel_tol: float = 1e-10) -> np.ndarray:
    """Indices of faces with a repeated vertex or an area below ``rel_tol`` times the squared
    diagonal of the mesh's bounding box.

    Parameters
    ----------
    vertices : (V, 3) float64
        Right-handed, Y up.
    faces : (F, 3) int
        Vertex indices of each triangle.
    rel_tol : float, keyword-only
        Area threshold, relative to the squared bounding-box diagonal.

    Returns
    -------
    (D,) int
        Indices into ``faces``.
    """
    f = np.asarray(faces)
    v = np.asarray(vertices, dtype=np.float64)
    diag2 = float(np.sum((v.max(axis=0) - v.min(axis=0)) ** 2)) if len(v) else 0.0
    repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
    return np.flatnonzero(repeated | (face_areas(v, f) <= rel_tol * diag2))


# --- construction ---------------------------------------------------------------------------


def _check_settings(eccentricity, n_ring_points, scale, min_radius, cap) -> int:
    if not (np.isfinite(eccentricity) and eccentricity > 0):
        raise ConfigError(f"eccentricity: expected a ratio > 0 (depth semi-axis over d(p)), got {eccentricity!r}")
    if int(n_ring_points) != n_ring_points or n_ring_points < 3:
        raise ConfigError(f"n_ring_points: expected a whole number >= 3 (vertices per ellipse), got {n_ring_points!r}")
    if not (np.isfinite(scale) and scale > 0):
        raise ConfigError(f"scale: expected metres per pixel > 0, got {scale!r}")
    if not (np.isfinite(min_radius) and min_radius > 0):
        raise ConfigError(f"min_radius: expected pixels > 0, got {min_radius!r}")
    if not (np.isfinite(cap) and cap >= 0):
        raise ConfigError(f"cap: expected a fraction >= 0, got {cap!r}")
    return int(n_ring_points)


def _tangents(xy: np.ndarray) -> np.ndarray:
    """Unit directions of the axis at each point (central differences, one-sided at the ends)."""
    d = np.empty_like(xy)
    d[1:-1] = xy[2:] - xy[:-2]
    d[0] = xy[1] - xy[0]
    d[-1] = xy[-1] - xy[-2]
    n = np.linalg.norm(d, axis=1, keepdims=True)
    if (n <= 0).any():
        raise ConfigError("skeleton: two consecutive skeleton points coincide; the axis has no direction there")
    return d / n


def tube_faces(k: int, m: int, *, clockwise: bool) -> np.ndarray:
    """Triangles of a closed tube of ``k`` rings of ``m`` vertices each (ring ``i``'s vertex
    ``j`` at index ``i * m + j``) with an end-cap vertex at ``k * m`` (before ring 0) and one
    at ``k * m + 1`` (after ring ``k - 1``), wound to face outward.

    ``clockwise``: the ring's angle turns clockwise seen from ahead (from ring 0 toward ring
    ``k - 1``, in a right-handed frame); otherwise counter-clockwise. Returns ``(2 m (k - 1)
    + 2 m, 3)`` int64 vertex indices: the head fan, the quads' triangles, the tail fan.
    """
    i = np.arange(k - 1)[:, None]
    j = np.arange(m)[None, :]
    j1 = (j + 1) % m
    p00, p01, p10, p11 = i * m + j, i * m + j1, (i + 1) * m + j, (i + 1) * m + j1
    jj = np.arange(m)
    head, tail = np.full(m, k * m), np.full(m, k * m + 1)
    last, last1 = (k - 1) * m + jj, (k - 1) * m + (jj + 1) % m
    if clockwise:
        quads = np.stack([np.stack([p00, p10, p01], -1), np.stack([p01, p10, p11], -1)], axis=2)
        fans = np.stack([head, jj, (jj + 1) % m], axis=1), np.stack([tail, last1, last], axis=1)
    else:
        quads = np.stack([np.stack([p00, p01, p10], -1), np.stack([p01, p11, p10], -1)], axis=2)
        fans = np.stack([head, (jj + 1) % m, jj], axis=1), np.stack([tail, last, last1], axis=1)
    return np.vstack([fans[0], quads.reshape(-1, 3), fans[1]]).astype(np.int64)


def _tube(xy: np.ndarray, radii: np.ndarray, eccentricity: float, m: int, min_radius: float, cap: float):
    """Vertices (pixels, z toward the viewer) and faces of one closed part."""
    k = len(xy)
    t = _tangents(xy)
    # in the picture's (x, y-down) frame; u = the in-plane normal, w = +z (toward the viewer)
    u = np.c_[-t[:, 1], t[:, 0]]
    a = np.maximum(np.asarray(radii, dtype=np.float64), min_radius)
    b = eccentricity * a
    theta = 2.0 * np.pi * np.arange(m) / m
    c, s = np.cos(theta), np.sin(theta)
    ring_xy = xy[:, None, :] + (a[:, None] * c[None, :])[..., None] * u[:, None, :]  # (K, M, 2)
    ring_z = b[:, None] * s[None, :]                                                 # (K, M)
    side = np.concatenate([ring_xy, ring_z[..., None]], axis=2).reshape(k * m, 3)
    # end caps: a vertex on the axis, pushed out along it by cap * the smaller semi-axis
    head = np.r_[xy[0] - cap * b[0] * t[0], 0.0]
    tail = np.r_[xy[-1] + cap * b[-1] * t[-1], 0.0]
    verts = np.vstack([side, head, tail])
    # Picture y points down, so (u, z, t) is left-handed there and right-handed once y is
    # flipped to Y up: in the model frame theta turns clockwise seen from ahead (+t)
    return verts, tube_faces(k, m, clockwise=True)


def _vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = vertices[faces]
    fn = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])  # length = twice the area
    n = np.zeros_like(vertices)
    for c in range(3):
        np.add.at(n, faces[:, c], fn)
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(norm > 0, norm, 1.0)


def body_mesh(
    body: Skeleton | Articulation,
    *,
    eccentricity: float = DEFAULT_ECCENTRICITY,
    n_ring_points: int = DEFAULT_RING_POINTS,
    scale: float = DEFAULT_SCALE,
    origin: Sequence[float] | None = None,
    min_radius: float = 0.5,
    cap: float = 0.5,
    name: str = "animal",
) -> Mesh:
    """A closed triangle mesh of ellipse cross-sections around skeleton points.

    At each skeleton point p an ellipse perpendicular to the axis (the axis direction is the
    central difference of the neighbouring points) has its centre at p, the semi-axis d(p) in
    the picture plane and ``eccentricity * d(p)`` in depth; ``n_ring_points`` vertices on each
    ellipse (at equal parameter angles, the first in the picture plane on the left of the
    axis) are joined ring to ring into quads of two triangles, and each end is closed by a fan
    to a vertex on the axis, ``cap`` times the end's depth semi-axis beyond the last point. An
    :class:`~zoopraxis.body.Articulation` is meshed part by part: each part's skeleton already
    lies in picture coordinates, so the parts stand at their joints as they are; each part is
    a closed mesh of its own.

    Parameters
    ----------
    body : Skeleton or Articulation
        Skeleton points, ``(x, y)`` float64 pixels, y down (see
        :func:`~zoopraxis.body.skeleton`, :func:`~zoopraxis.body.articulate`).
    eccentricity : float, keyword-only
        Depth semi-axis over the picture-plane semi-axis (1: circular sections).
    n_ring_points : int, keyword-only
        M, vertices per ellipse (>= 3).
    scale : float, keyword-only
        Metres per pixel.
    origin : (x, y) or None, keyword-only
        The picture point (pixels) that becomes the model's origin; None: the picture's.
    min_radius : float, keyword-only
        Smallest semi-axis in pixels (the axis ends on the border, where d(p) is 0; a ring of
        radius 0 would give degenerate triangles).
    cap : float, keyword-only
        How far the end vertices stand beyond the end rings, in depth semi-axes (0: flat caps).
    name : str, keyword-only
        The model's name (the exporters' scene name).

    Returns
    -------
    Mesh
        Vertices ``K * M + 2`` and faces ``2 * M * (K - 1) + 2 * M`` per part; metres,
        right-handed, Y up (the picture's y flipped), +Z toward the viewer.

    Raises
    ------
    ConfigError
        A setting out of range, or ``body`` neither a Skeleton nor an Articulation.

    References
    ----------
    Paper section 2.2 and its Figure 1 (a snake part of ellipses around skeleton points).
    """
    m = _check_settings(eccentricity, n_ring_points, scale, min_radius, cap)
    if isinstance(body, Articulation):
        skeletons = [p.skeleton for p in body.parts]
        names = tuple(p.name for p in body.parts)
        parents = tuple(p.parent for p in body.parts)
    elif isinstance(body, Skeleton):
        skeletons, names, parents = [body], ("body",), (None,)
    else:
        raise ConfigError(f"body: expected a Skeleton or an Articulation, got {type(body).__name__}")
    x0, y0 = (0.0, 0.0) if origin is None else (float(origin[0]), float(origin[1]))
    s = float(scale)

    def to_model(p: np.ndarray) -> np.ndarray:
        return np.c_[(p[:, 0] - x0) * s, -(p[:, 1] - y0) * s, p[:, 2] * s]

    verts, faces, owner, origins = [], [], [], []
    offset = 0
    for i, sk in enumerate(skeletons):
        xy = np.asarray(sk.points, dtype=np.float64)
        if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
            raise ConfigError(f"body: part {names[i]!r} needs at least 2 skeleton points, got shape {xy.shape}")
        v, f = _tube(xy, sk.radii, float(eccentricity), m, float(min_radius), float(cap))
        v = to_model(v)
        verts.append(v)
        faces.append(f + offset)
        owner.append(np.full(len(v), i, np.int64))
        origins.append(to_model(np.r_[xy[0], 0.0][None])[0])
        offset += len(v)
    vertices = np.vstack(verts)
    faces_all = np.vstack(faces)
    return Mesh(
        vertices=vertices,
        normals=_vertex_normals(vertices, faces_all),
        faces=faces_all,
        vertex_part=np.concatenate(owner),
        parts=names,
        parents=parents,
        origins=np.array(origins),
        name=str(name),
        scale=s,
    )


def standing(mesh: Mesh, *, view: str = "side") -> Mesh:
    """``mesh`` as people place models in 3D tools: on the ground y = 0, centred on the
    origin, facing +X.

    Parameters
    ----------
    mesh : Mesh
        From :func:`body_mesh` (the picture plane z = 0, Y up, +Z toward the viewer).
    view : {"side", "top"}, keyword-only
        How the picture saw the animal: from the side (the picture's up stays up) or from
        above (a snake on the ground: the picture plane becomes the ground, its depth the
        height; a turn of -90 degrees about X).

    Returns
    -------
    Mesh
        Turned (about Y by 180 degrees when the head, the root part's first skeleton point,
        was on the -X side), then moved: the lowest vertex on y = 0 and the middle of the
        bounds in x and z at 0. Part origins move with it.

    Raises
    ------
    ConfigError
        An unknown view.
    """
    if view not in ("side", "top"):
        raise ConfigError(f"view: expected side or top, got {view!r}")
    r = np.eye(3) if view == "side" else np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    v, n, o = mesh.vertices @ r.T, mesh.normals @ r.T, mesh.origins @ r.T
    if o[0, 0] < v[:, 0].mean():  # the head toward -X: turn half round about Y
        turn = np.diag([-1.0, 1.0, -1.0])
        v, n, o = v @ turn.T, n @ turn.T, o @ turn.T
    shift = np.array([-(v[:, 0].min() + v[:, 0].max()) / 2, -v[:, 1].min(), -(v[:, 2].min() + v[:, 2].max()) / 2])
    return Mesh(vertices=v + shift, normals=n, faces=mesh.faces, vertex_part=mesh.vertex_part, parts=mesh.parts,
                parents=mesh.parents, origins=o + shift, name=mesh.name, scale=mesh.scale)
