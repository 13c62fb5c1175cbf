"""Parts of a body along its skeleton: head, body, tail and limbs joined at joints with their
angles (Panagiotakis and Tziritas, section 2.2), and the heading of a moving animal.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, y down; angles in radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from zoopraxis.body._skeleton import (
    Head,
    Skeleton,
    analyse_silhouette,
    check_head,
    check_settings,
    extend_to_outline,
    graph_to_crop,
    radii_along,
    skeleton_from_axis,
    smooth_polyline,
    wrap_angle,
)
from zoopraxis.body._skeleton_graph import arc_lengths, path_xy, rc_to_xy, shortest_paths, trace_path
from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io import check_mask


@dataclass(frozen=True, eq=False)
class Part:
    """One part of an articulated body: its own skeleton points, from its joint outward.

    Attributes
    ----------
    name : str
        ``"body"`` (head end to tail end between the outermost limb joints), ``"head"``,
        ``"tail"``, or ``"limb1"``, ``"limb2"`` ... in order along the axis from the head.
    skeleton : Skeleton
        Points from the joint with the parent outward (the root runs from the head end on).
    parent : int or None
        Index of the parent part in :attr:`Articulation.parts`; None for the root.
    """

    name: str
    skeleton: Skeleton
    parent: int | None


@dataclass(frozen=True, eq=False)
class Joint:
    """Where a part hangs from its parent.

    Attributes
    ----------
    parent, child : int
        Indices into :attr:`Articulation.parts`.
    xy : (2,) float64
        The joint, ``(x, y)`` pixels: a branch point of the skeleton graph (the child's first
        point).
    angle : float
        The child's first direction less the parent's direction at the joint, wrapped to
        (-pi, pi]; the angle that motion drives.
    """

    parent: int
    child: int
    xy: np.ndarray
    angle: float


@dataclass(frozen=True, eq=False)
class Articulation:
    """An animal with legs as parts joined at joints (paper section 2.2 and 2.3.2).

    Attributes
    ----------
    axis : Skeleton
        The whole body axis, head to tail (the longest path through the skeleton graph).
    parts : tuple of Part
        ``parts[0]`` is the root (``"body"``, or ``"head"`` when no limb splits the axis).
    joints : tuple of Joint
        One per part but the root.
    """

    axis: Skeleton
    parts: tuple[Part, ...]
    joints: tuple[Joint, ...]

    def part(self, name: str) -> Part:
        """The part called ``name``.

        Parameters
        ----------
        name : str
            A part name: ``"body"``, ``"head"``, ``"limb1"``, ...

        Returns
        -------
        Part
            The first part of :attr:`parts` with that name.

        Raises
        ------
        KeyError
            No part has that name (the message lists the parts).
        """
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(f"no part {name!r}; the parts are {', '.join(p.name for p in self.parts)}")

    @property
    def limbs(self) -> tuple[Part, ...]:
        """The parts that are limbs."""
        return tuple(p for p in self.parts if p.name.startswith("limb"))


def _cut(xy: np.ndarray, s0: float, s1: float) -> np.ndarray:
    """The piece of a polyline between arc positions s0 < s1 (interpolated ends)."""
    s = arc_lengths(xy)
    inner = (s > s0) & (s < s1)
    a = np.array([np.interp(s0, s, xy[:, 0]), np.interp(s0, s, xy[:, 1])])
    b = np.array([np.interp(s1, s, xy[:, 0]), np.interp(s1, s, xy[:, 1])])
    return np.vstack([a, xy[inner], b])


def _direction_at(xy: np.ndarray, s_at: float, span: float, forward: bool = True) -> float:
    s = arc_lengths(xy)
    lo, hi = (s_at, min(s_at + span, s[-1])) if forward else (max(s_at - span, 0.0), s_at)
    if hi - lo <= 1e-9:
        lo, hi = max(s_at - span, 0.0), min(s_at + span, s[-1])
    p = np.array([np.interp(lo, s, xy[:, 0]), np.interp(lo, s, xy[:, 1])])
    q = np.array([np.interp(hi, s, xy[:, 0]), np.interp(hi, s, xy[:, 1])])
    return float(np.arctan2(q[1] - p[1], q[0] - p[0]))


def articulate(
    mask: np.ndarray,
    *,
    n_points: int = 30,
    head: Head = "left",
    limb_fraction: float = 0.04,
    spur_ratio: float = 1.0,
    min_spur: float = 3.0,
    axis: str = "auto",
    name: str = "mask",
) -> Articulation:
    """An animal with legs as parts joined at joints: body, head, tail and limbs.

    The main axis is that of :func:`skeleton` (by default the longest path through the pruned
    skeleton graph, or for a side view on legs the longest between ends that are not feet).
    Every other branch that leaves a node of the axis and reaches further than
    ``limb_fraction`` of the axis length is a limb, joined at that node (its longest path from
    the joint; branches of a limb that are long enough become limbs of the limb). The outermost
    limb joints along the axis split it into head (from the head end to the first joint),
    body (between the first and last joints) and tail (from the last joint to the tail end);
    a piece shorter than two spacings is left to its neighbour. Each part is resampled on its
    own at about the axis' spacing.

    Parameters
    ----------
    mask, n_points, head, spur_ratio, min_spur, axis, name
        As for :func:`skeleton` (``n_points`` counts the whole axis and sets the spacing):
        ``mask`` a ``bool`` silhouette indexed ``[row, col]``.
    limb_fraction : float, keyword-only
        How far a branch must reach, as a fraction of the axis length, to be a limb.

    Returns
    -------
    Articulation
        The axis, the parts (root first) and a joint for every other part, in ``(x, y)``
        pixels of the picture.

    Raises
    ------
    MaskError
        The mask is empty or not a 2-D 0/1 array.
    ConfigError
        A setting out of range.
    """
    k = check_settings(n_points, spur_ratio, min_spur, axis)
    head = check_head(head)
    if not (np.isfinite(limb_fraction) and 0 < limb_fraction < 1):
        raise ConfigError(f"limb_fraction: expected a fraction in (0, 1), got {limb_fraction!r}")
    an = analyse_silhouette(mask, head, spur_ratio, min_spur, axis, name)
    axis = skeleton_from_axis(an, an.main_xy, k)
    r = axis.spacing
    length = axis.length
    g = an.graph
    blocked = {e for _, e in an.main if e >= 0}
    # limbs: (parent polyline id, joint node, path seq), found breadth first
    found: list[tuple[int, float, np.ndarray, list]] = []  # (host, s on host, limb xy, seq)
    hosts: list[tuple[np.ndarray, list]] = [(an.main_xy, an.main)]
    host_s = [an.node_s]
    i = 0
    while i < len(hosts):
        _, seq = hosts[i]
        for n, _ in seq:
            for e in sorted(g.adj[n] - blocked):
                sub_blocked = blocked | (g.adj[n] - {e})
                d, pred = shortest_paths(g, n, sub_blocked)
                tip = max(d, key=d.get)
                if d[tip] < limb_fraction * length:
                    continue
                lseq = trace_path(g, pred, n, tip)
                blocked |= {ee for _, ee in lseq if ee >= 0}
                xy, idx = path_xy(g, lseq)
                xy = graph_to_crop(np.vstack([rc_to_xy(np.array([g.node_rc[n]])), xy]), an.scale)
                window = int(np.clip(round(np.median(radii_along(an.dist, xy))), 3, 15))
                sm = smooth_polyline(xy, window)
                sm = np.vstack([sm, extend_to_outline(an.mask, sm, max(3.0, float(radii_along(an.dist, sm[-1:])[0])))])
                s_l = arc_lengths(sm)
                found.append((i, host_s[i].get(n, 0.0), sm, lseq))
                hosts.append((sm, lseq))
                host_s.append({m: float(s_l[min(j + 1, len(sm) - 1)]) for m, j in idx.items()})
        i += 1
    # split the main axis at the outermost joints on it
    on_main = sorted(f[1] for f in found if f[0] == 0)
    cuts = []
    if on_main:
        s_front, s_back = on_main[0], on_main[-1]
        if s_back - s_front < 2 * r:
            s_front = s_back = 0.5 * (s_front + s_back)
        cuts = [s_front, s_back]
    parts: list[Part] = []
    joints: list[Joint] = []

    def add(name_, xy_, parent, joint_dir):
        if len(xy_) < 2 or arc_lengths(xy_)[-1] <= 1e-9:
            return None
        kk = max(2, int(round(arc_lengths(xy_)[-1] / r)) + 1)
        part = Part(name_, skeleton_from_axis(an, xy_, kk), parent)
        parts.append(part)
        if parent is not None:
            pts = part.skeleton.points
            child_dir = float(np.arctan2(*(pts[1] - pts[0])[::-1]))
            joints.append(Joint(parent, len(parts) - 1, pts[0].copy(), float(wrap_angle(child_dir - joint_dir))))
        return len(parts) - 1

    main_xy = an.main_xy
    host_part: dict[int, tuple[int, float]] = {}  # host -> (part index, s offset on its polyline)
    span = 2.0 * r
    if not cuts:
        root = add("body", main_xy, None, 0.0)
        host_part[0] = (root, 0.0)
        pieces = [(root, 0.0, length)]
    else:
        s_front, s_back = cuts
        if s_back - s_front >= 2 * r:
            root = add("body", _cut(main_xy, s_front, s_back), None, 0.0)
            pieces = [(root, s_front, s_back)]
            if s_front >= 2 * r:
                hd = add("head", _cut(main_xy, 0.0, s_front)[::-1], root,
                         _direction_at(main_xy, s_front, span, forward=False) + np.pi)
                pieces.append((hd, 0.0, s_front))
            if length - s_back >= 2 * r:
                tl = add("tail", _cut(main_xy, s_back, length), root, _direction_at(main_xy, s_back, span, False))
                pieces.append((tl, s_back, length))
        else:
            root = add("head", _cut(main_xy, 0.0, s_front)[::-1], None, 0.0) if s_front >= 2 * r else None
            if root is None:
                root = add("body", main_xy, None, 0.0)
                pieces = [(root, 0.0, length)]
            else:
                pieces = [(root, 0.0, s_front)]
                if length - s_front >= 2 * r:
                    tl = add("tail", _cut(main_xy, s_front, length), root,
                             _direction_at(main_xy, s_front, span, forward=False) + np.pi)
                    pieces.append((tl, s_front, length))
    # limbs in order along the axis from the head, each hung on the part holding its joint
    order = sorted(range(len(found)), key=lambda j: (found[j][0], found[j][1]))
    limb_of_host: dict[int, int] = {}
    count = 0
    for j in order:
        host, s_at, xy, _ = found[j]
        if host == 0:
            owner = min(pieces, key=lambda p: 0 if p[1] - 1e-6 <= s_at <= p[2] + 1e-6 else 1)[0]
            parent_dir = _direction_at(main_xy, s_at, span)
        else:
            owner = limb_of_host.get(host)
            if owner is None:
                continue
            parent_dir = _direction_at(hosts[host][0], s_at, span)
        count += 1
        idx = add(f"limb{count}", xy, owner, parent_dir)
        if idx is not None:
            limb_of_host[j + 1] = idx
    return Articulation(axis=axis, parts=tuple(parts), joints=tuple(joints))


def heading_point(masks: Sequence[np.ndarray], *, min_shift: float = 1.0, name: str = "masks") -> tuple[float, float]:
    """A ``head`` for :func:`skeleton` in a sequence: a point far ahead of the animal in the
    direction it moves, so that the axis end nearer to it is the end the animal moves toward.

    The motion is the shift of the silhouette's centroid from the first mask to the last.

    Parameters
    ----------
    masks : sequence of (H, W) bool
        Two or more silhouettes of one animal in time order (say frames t - k and t + k).
    min_shift : float, keyword-only
        Pixels the centroid must move; less is an error (no direction to tell).
    name : str, keyword-only
        How errors name the masks.

    Returns
    -------
    (float, float)
        ``(x, y)`` pixels, ahead of the last silhouette by the sum of the picture's sides.

    Raises
    ------
    MaskError
        Fewer than two masks, an empty one, or a centroid that does not move.
    """
    masks = list(masks)
    if len(masks) < 2:
        raise MaskError(f"{name}: expected two or more masks in time order, got {len(masks)}")
    first = np.asarray(masks[0])
    last = np.asarray(masks[-1])
    if first.shape != last.shape or first.ndim != 2:
        raise MaskError(f"{name}: expected 2-D masks of one size, got {first.shape} and {last.shape}")
    cents = []
    for i, m in ((0, first), (len(masks) - 1, last)):
        rc = np.argwhere(check_mask(m.astype(bool), name=f"{name}[{i}]"))
        cents.append(rc_to_xy(rc).mean(axis=0))
    shift = cents[1] - cents[0]
    norm = float(np.linalg.norm(shift))
    if norm < min_shift:
        raise MaskError(f"{name}: the animal's centroid moves {norm:.2f} px, less than {min_shift} px; "
                        "give masks further apart in time, or name the head's side yourself (--head)")
    p = cents[1] + shift / norm * float(sum(first.shape))
    return (float(p[0]), float(p[1]))
