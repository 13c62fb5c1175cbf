"""Skeleton points of a silhouette: the ridge of the distance to the border, its longest path
as the body axis, and equally spaced points on it with their radii (the ridge graph is in
:mod:`zoopraxis.body._skeleton_graph`, the parts and joints in :mod:`zoopraxis.body._articulate`).

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; masks are ``bool`` arrays indexed ``[row, col]``. Angles are radians in
picture coordinates (y down: a positive angle turns clockwise on screen). Every swap between
``(row, col)`` and ``(x, y)`` goes through :func:`rc_to_xy` and :func:`xy_to_rc`.

References
----------
Construction of Animal Models and Motion Synthesis in 3D Virtual Environments using Image
Sequences, section 2.2: the skeleton is the set of points where d(p), the Euclidean distance
to the skin, has a local maximum; "an original iterative method ... whose input is the number
of output skeleton points" gives points whose consecutive Euclidean distances are all equal.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.body._segment import clean_mask
from zoopraxis.body._skeleton_graph import (
    SkeletonGraph,
    arc_lengths,
    body_ends,
    is_side_view,
    path_xy,
    prune_spurs,
    rc_to_xy,
    shortest_paths,
    skeleton_graph,
    trace_path,
    xy_to_rc,
)
from zoopraxis.errors import ConfigError
from zoopraxis.io import mask_box
from zoopraxis.io._masks import check_thickness

log = logging.getLogger(__name__)

#: Which end of the axis is the head: a side of the picture, or a point the head is nearest to.
HEAD_SIDES = ("left", "right", "top", "bottom")

Head = str | tuple[float, float]

#: How the body axis is chosen among the paths between two ends of the skeleton graph:
#: ``"auto"`` (``"body"`` for a side view on legs, else ``"longest"``), the longest, the one
#: with the most area (the integral of d(p) along it), or the longest between ends that are
#: not feet.
AXES = ("auto", "longest", "thickest", "body")

@dataclass(frozen=True, eq=False)
class Skeleton:
    """Equally spaced points along a body axis, head first, with their radii.

    Attributes
    ----------
    points : (K, 2) float64
        ``(x, y)`` pixels; ``points[0]`` is the head (for a limb: the joint), ``points[-1]`` the
        tail (the limb's tip). Consecutive points are ``spacing`` apart (Euclidean distance).
    radii : (K,) float64
        d(p): the distance of each point to the silhouette's border, in pixels (the distance
        transform less half a pixel, so the border lies between the inside and the outside
        pixels).
    spacing : float
        r, the distance between consecutive points.
    axis : (M, 2) float64
        The dense axis the points were taken from (the ridge of the distance transform, its
        ends carried on to the border), from ``points[0]`` to ``points[-1]`` (or on past it,
        by a tip that folds back within one spacing: see :func:`equidistant_points`).
    converged : bool
        Every step equals the spacing (to 1e-6 of it).
    """

    points: np.ndarray
    radii: np.ndarray
    spacing: float
    axis: np.ndarray
    converged: bool

    @property
    def length(self) -> float:
        """Arc length of :attr:`axis` in pixels."""
        return float(np.linalg.norm(np.diff(self.axis, axis=0), axis=1).sum())

    @property
    def directions(self) -> np.ndarray:
        """``(K - 1,)`` angle of each segment ``points[i] -> points[i + 1]`` (``atan2(dy, dx)``)."""
        d = np.diff(self.points, axis=0)
        return np.arctan2(d[:, 1], d[:, 0])

    @property
    def bends(self) -> np.ndarray:
        """``(K - 2,)`` turn from each segment to the next, wrapped to (-pi, pi]."""
        return wrap_angle(np.diff(self.directions))

    def to_json(self) -> dict:
        """``{"points": [[x, y], ...], "radii": [...], "spacing": r}`` (pixels, head first)."""
        return {
            "points": [[float(x), float(y)] for x, y in self.points],
            "radii": [float(v) for v in self.radii],
            "spacing": float(self.spacing),
        }


def wrap_angle(a: np.ndarray | float) -> np.ndarray | float:
    return np.pi - np.mod(np.pi - np.asarray(a), 2 * np.pi)


# --------------------------------------------------------------------------- resampling

def _walk(xy: np.ndarray, s: np.ndarray, r: float, steps: int) -> tuple[np.ndarray, float, bool]:
    """Step ``steps`` times from ``xy[0]``: each next point is the first crossing of the circle
    of radius ``r`` around the current point with the polyline further on. Returns the points,
    the arc position of the last one, and whether the walk ran off the end."""
    pts = [xy[0]]
    cur = xy[0]
    seg = 0  # cur lies on the segment xy[seg] -> xy[seg + 1]
    n = len(xy)
    for _ in range(steps):
        j = None
        lo = seg + 1
        window = 64
        while lo < n:
            hi = min(n, lo + window)
            d = np.hypot(xy[lo:hi, 0] - cur[0], xy[lo:hi, 1] - cur[1])
            hit = np.flatnonzero(d >= r)
            if hit.size:
                j = lo + int(hit[0])
                break
            lo, window = hi, window * 4
        if j is None:
            return np.array(pts), float(s[-1]), True
        a = cur if j - 1 <= seg else xy[j - 1]
        b = xy[j]
        ab = b - a
        ac = a - cur
        qa = float(ab @ ab)
        qb = 2.0 * float(ab @ ac)
        qc = float(ac @ ac) - r * r
        disc = max(qb * qb - 4 * qa * qc, 0.0)
        u = (-qb + np.sqrt(disc)) / (2 * qa) if qa > 0 else 1.0
        u = min(max(u, 0.0), 1.0)
        cur = a + u * ab
        seg = j - 1
        pts.append(cur)
    pos = s[seg] + float(np.linalg.norm(cur - xy[seg]))
    return np.array(pts), pos, False


def equidistant_points(
    xy: np.ndarray, n_points: int, *, tol: float = 1e-13, max_iter: int = 200
) -> tuple[np.ndarray, float, bool]:
    """``n_points`` points on an open polyline, from its first vertex to (nearly always) its last,
    whose consecutive Euclidean distances are all equal.

    The iteration (our reading of the paper's "original iterative method"): for a trial
    spacing r, start at the first vertex and step ``n_points - 1`` times to the first point further on
    the polyline at distance r from the current one; bisect r until the last step lands on the
    polyline's end. Where the polyline's end folds back (a hooked tail, a curled tip), no r
    may land there: the walk either overshoots or, one step short, finds every point further
    on within r. The points then stop where the last full step lands, and the folded tip is
    left out: less than one spacing of arc, or a tip that curls back within one spacing of the
    last-but-one point.

    Parameters
    ----------
    xy : (M, 2) float64
        ``(x, y)`` vertices, M >= 2, not all equal.
    n_points : int
        Points wanted, >= 2.
    tol : float, keyword-only
        Bisection stops when the bracket of r is narrower than ``tol`` times the arc length.
    max_iter : int, keyword-only
        Bisection steps at most.

    Returns
    -------
    points : (n_points, 2) float64
        ``points[0] = xy[0]``; ``points[-1] = xy[-1]`` unless the end folds back.
    spacing : float
        The common distance r.
    converged : bool
        Every distance equals r to 1e-6 r. False where the walk stops short of the end by more
        than a folded tip (a fold further up makes it jump): the last point is then put on
        the end, and the last step differs.

    Examples
    --------
    >>> pts, r, ok = equidistant_points(np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), 3)
    >>> ok, round(r, 6), round(float(np.hypot(*(pts[2] - pts[1]))), 6)
    (True, 3.125, 3.125)
    """
    xy = np.asarray(xy, dtype=np.float64)
    if int(n_points) != n_points or n_points < 2:
        raise ConfigError(f"n_points: expected a whole number >= 2, got {n_points!r}")
    k = int(n_points)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
        raise ConfigError(f"xy: expected an (M, 2) polyline with M >= 2, got shape {xy.shape}")
    keep = np.concatenate([[True], np.any(np.diff(xy, axis=0) != 0, axis=1)])
    xy = xy[keep]
    s = arc_lengths(xy)
    length = float(s[-1])
    if len(xy) < 2 or length <= 0:
        raise ConfigError("xy: the polyline has no length (all its vertices are equal)")
    top = length / (k - 1)  # chords are never longer than arcs: this r reaches the end
    r = _bisect(xy, s, k, 0.0, top, tol * length, max_iter)
    pts, pos, off = _walk(xy, s, r, k - 1)
    if not off and len(pts) == k:
        if length - pos <= 1e-6 * r:  # landed on the end
            pts[-1] = xy[-1]
            return pts, r, True
        tip_reach = np.linalg.norm(xy[s > pos] - pts[-2], axis=1)
        if length - pos < r or np.all(tip_reach <= r * (1 + 1e-6)):  # a folded tip
            log.debug("equidistant_points: the polyline folds back at its end; its last %.3g px "
                      "of arc are left out", length - pos)
            return pts, r, True
    else:
        pts = np.vstack([pts[: k - 1], np.repeat(xy[-1:], k - len(pts[: k - 1]), axis=0)])
    pts[-1] = xy[-1]
    last = float(np.linalg.norm(pts[-1] - pts[-2]))
    log.warning("equidistant_points: the last step is %.4g px, the others %.4g px", last, r)
    return pts, r, False


def _bisect(xy: np.ndarray, s: np.ndarray, k: int, lo: float, hi: float, tol: float, max_iter: int) -> float:
    """The largest r in [lo, hi] (to ``tol``) whose walk of ``k - 1`` steps stays short of the
    end, given that ``lo``'s does and ``hi``'s does not."""
    length = float(s[-1])
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        _, pos, off = _walk(xy, s, mid, k - 1)
        if off or pos >= length:
            hi = mid
        else:
            lo = mid
        if hi - lo <= tol:
            break
    return float(lo)


# --------------------------------------------------------------------------- the axis

def _as_silhouette(mask, name: str) -> np.ndarray:
    return clean_mask(mask, name=name)


def smooth_polyline(xy: np.ndarray, window: int) -> np.ndarray:
    """Moving average along a polyline, the ends kept, the window shrinking near them."""
    n = len(xy)
    if n < 3 or window < 2:
        return xy.copy()
    h = window // 2
    c = np.vstack([np.zeros((1, 2)), np.cumsum(xy, axis=0)])
    i = np.arange(n)
    w = np.minimum(np.minimum(i, n - 1 - i), h)
    return (c[i + w + 1] - c[i - w]) / (2 * w + 1)[:, None]


def _inside(mask: np.ndarray, xy: np.ndarray) -> np.ndarray:
    rc = np.rint(xy_to_rc(xy)).astype(np.int64)
    ok = (rc[:, 0] >= 0) & (rc[:, 0] < mask.shape[0]) & (rc[:, 1] >= 0) & (rc[:, 1] < mask.shape[1])
    out = np.zeros(len(xy), bool)
    out[ok] = mask[rc[ok, 0], rc[ok, 1]]
    return out


def extend_to_outline(mask: np.ndarray, xy: np.ndarray, back: float) -> np.ndarray:
    """Points from ``xy[-1]`` on along the end's direction (taken over ``back`` px of arc) up to
    the last one inside the silhouette."""
    s = arc_lengths(xy)
    if s[-1] <= 0:
        return np.zeros((0, 2))
    j = int(np.searchsorted(s, s[-1] - min(back, s[-1])))
    d = xy[-1] - xy[min(j, len(xy) - 2)]
    norm = float(np.linalg.norm(d))
    if norm == 0:
        return np.zeros((0, 2))
    d /= norm
    step = 0.25
    reach = float(np.hypot(*mask.shape))
    t = np.arange(step, reach, step)
    ray = xy[-1] + t[:, None] * d
    inside = _inside(mask, ray)
    n_in = int(np.argmin(inside)) if not inside.all() else len(inside)
    return ray[:n_in:4] if n_in else np.zeros((0, 2))


def _principal_axis(mask: np.ndarray) -> np.ndarray:
    rc = np.argwhere(mask).astype(np.float64)
    centre = rc.mean(axis=0)
    if len(rc) < 2:
        return rc_to_xy(np.vstack([centre, centre]))
    w, v = np.linalg.eigh(np.cov((rc - centre).T))
    d = v[:, np.argmax(w)]
    return rc_to_xy(np.vstack([centre - 0.5 * d, centre + 0.5 * d]))


def _orient(xy: np.ndarray, head: Head) -> bool:
    """Whether the polyline must be reversed so that its head end comes first."""
    a, b = xy[0], xy[-1]
    if isinstance(head, str):
        if head == "left":
            return b[0] < a[0]
        if head == "right":
            return b[0] > a[0]
        if head == "top":
            return b[1] < a[1]
        if head == "bottom":
            return b[1] > a[1]
    p = np.asarray(head, dtype=np.float64)
    return float(np.linalg.norm(b - p)) < float(np.linalg.norm(a - p))


def check_head(head) -> Head:
    if isinstance(head, str):
        if head not in HEAD_SIDES:
            raise ConfigError(f"head: expected one of {', '.join(HEAD_SIDES)} or an (x, y) point, got {head!r}")
        return head
    try:
        p = np.asarray(head, dtype=np.float64)
    except (TypeError, ValueError):
        p = np.zeros(0)
    if p.shape != (2,) or not np.isfinite(p).all():
        raise ConfigError(f"head: expected one of {', '.join(HEAD_SIDES)} or an (x, y) point, got {head!r}")
    return (float(p[0]), float(p[1]))


#: The skeleton graph is traced on the silhouette's box shrunk to at most this many pixels
#: (radii and the axis' ends use the full resolution): thinning costs grow with the area.
MAX_WORK_PIXELS = 250_000


@dataclass
class _Analysis:
    mask: np.ndarray          # the silhouette (crop)
    offset: np.ndarray        # (x, y) of the crop's origin in the picture
    dist: np.ndarray          # distance transform of the crop
    scale: int                # crop pixels per pixel of the graph
    graph: SkeletonGraph
    main: list                # (node, edge) sequence along the main path, head first
    main_xy: np.ndarray       # dense axis (crop x, y), head first
    node_s: dict              # node -> arc position on main_xy


def radii_along(dist: np.ndarray, xy: np.ndarray) -> np.ndarray:
    rc = xy_to_rc(xy)
    v = ndimage.map_coordinates(dist, rc.T, order=1, mode="constant", cval=0.0)
    return np.maximum(v - 0.5, 0.0)


def analyse_silhouette(mask: np.ndarray, head: Head, spur_ratio: float, min_spur: float, axis: str, name: str) -> _Analysis:
    sil = _as_silhouette(mask, name)
    check_thickness(sil, name=name, purpose="a skeleton")
    c0, r0, c1, r1 = mask_box(sil)
    crop = np.pad(sil[r0 : r1 + 1, c0 : c1 + 1], 1)
    offset = np.array([c0 - 1, r0 - 1], np.float64)
    from skimage.morphology import skeletonize

    dist = cv2.distanceTransform(crop.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    f = max(1, int(np.ceil(np.sqrt(crop.size / MAX_WORK_PIXELS))))
    if f > 1:
        h, w = -(-crop.shape[0] // f) * f, -(-crop.shape[1] // f) * f
        big = np.zeros((h, w), np.float32)
        big[: crop.shape[0], : crop.shape[1]] = crop
        work = cv2.resize(big, (w // f, h // f), interpolation=cv2.INTER_AREA) >= 0.5
        work = np.pad(work[1:-1, 1:-1], 1)
        work = ndimage.binary_fill_holes(work)
        dist_w = cv2.distanceTransform(work.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    else:
        work, dist_w = crop, dist
    sk = skeletonize(work)
    g = skeleton_graph(sk)

    n_spurs = prune_spurs(g, dist_w, spur_ratio, min_spur)
    live = [n for n in g.adj if g.adj[n]]
    if not live:
        xy = _principal_axis(work)
        seq = []
    else:
        start = live[0]
        weight = None
        if axis == "thickest":
            weight = {e: float(dist_w[p[:, 0], p[:, 1]].mean()) * ln for e, (_, _, p, ln) in g.edges.items()}
        dist0, _ = shortest_paths(g, start, weight=weight)
        a = max(dist0, key=dist0.get)
        dist1, pred = shortest_paths(g, a, weight=weight)
        b = max(dist1, key=dist1.get)
        if axis == "body" or (axis == "auto" and is_side_view(g, a, b, work.shape[0])):
            a, b, pred = body_ends(g, a, b, pred, work.shape[0])
        seq = trace_path(g, pred, a, b)
        xy, idx = path_xy(g, seq)
        if len(xy) < 2:
            xy = _principal_axis(work)
            idx = {}
    xy = graph_to_crop(xy, f)
    log.debug("%s: skeleton graph of %d nodes, %d edges after pruning %d spurs",
              name, len(g.node_rc), len(g.edges), n_spurs)
    # smooth the pixel staircase; carry both ends on to the border
    window = int(np.clip(round(np.median(radii_along(dist, xy))), 3, 15)) if len(xy) > 2 else 1
    sm = smooth_polyline(xy, window)
    back = max(3.0, float(np.max(radii_along(dist, sm[[0, -1]]))))
    tail = extend_to_outline(crop, sm, back)
    front = extend_to_outline(crop, sm[::-1], back)[::-1]
    axis = np.vstack([front, sm, tail])
    s = arc_lengths(axis)
    node_s = {} if not seq else {n: float(s[len(front) + i]) for n, i in idx.items()}
    if _orient(axis + offset, head):
        axis = axis[::-1]
        seq = seq[::-1]
        node_s = {n: float(s[-1] - v) for n, v in node_s.items()}
    return _Analysis(crop, offset, dist, f, g, seq, axis, node_s)


def graph_to_crop(xy: np.ndarray, f: int) -> np.ndarray:
    """Graph pixels to crop pixels (pixel centres: graph pixel i covers crop pixels i f ... i f + f - 1)."""
    return xy if f == 1 else (xy + 0.5) * f - 0.5


def skeleton_from_axis(an: _Analysis, xy: np.ndarray, k: int) -> Skeleton:
    pts, r, ok = equidistant_points(xy, k)
    return Skeleton(points=pts + an.offset, radii=radii_along(an.dist, pts), spacing=r,
                    axis=xy + an.offset, converged=ok)


def check_settings(n_points, spur_ratio, min_spur, axis) -> int:
    if axis not in AXES:
        raise ConfigError(f"axis: expected one of {', '.join(AXES)}, got {axis!r}")
    if isinstance(n_points, bool) or int(n_points) != n_points or n_points < 2:
        raise ConfigError(f"n_points: expected a whole number >= 2, got {n_points!r}")
    if not (np.isfinite(spur_ratio) and spur_ratio >= 0):
        raise ConfigError(f"spur_ratio: expected a number >= 0, got {spur_ratio!r}")
    if not (np.isfinite(min_spur) and min_spur >= 0):
        raise ConfigError(f"min_spur: expected pixels >= 0, got {min_spur!r}")
    return int(n_points)


def skeleton(
    mask: np.ndarray,
    *,
    n_points: int = 30,
    head: Head = "left",
    spur_ratio: float = 1.0,
    min_spur: float = 3.0,
    axis: str = "auto",
    name: str = "mask",
) -> Skeleton:
    """The skeleton points of a silhouette: ``n_points`` equally spaced points along its body
    axis, head first, with d(p) at each.

    The silhouette (largest component, holes filled) is thinned to the ridge of its distance
    transform (``skimage.morphology.skeletonize``); the ridge becomes a graph of branches
    between end and branch points; end branches shorter than ``spur_ratio`` times the radius
    at their branch point (or ``min_spur``) are pruned; the body axis is the longest path
    through what is left, smoothed and carried on along its end directions to the border; the
    points are placed on it by :func:`equidistant_points`. A blob without a ridge uses its
    principal axis.

    Parameters
    ----------
    mask : (H, W) bool
        ``True`` on the animal, indexed ``[row, col]``.
    n_points : int, keyword-only
        K, the number of skeleton points (>= 2).
    head : "left", "right", "top", "bottom" or (x, y), keyword-only
        Which end is the head: the one nearer that side of the picture, or nearer that point
        (for a sequence, :func:`heading_point` gives the end the animal moves toward).
    spur_ratio, min_spur : float, keyword-only
        Pruning of short end branches.
    axis : {"auto", "longest", "thickest", "body"}, keyword-only
        ``"longest"``: the longest path through the graph (the paper's snake). ``"thickest"``:
        the path with the largest integral of d(p). ``"body"``: the longest path between ends
        that are not in the lowest quarter of the silhouette (a quadruped seen from the side,
        whose legs end on the ground: on the DAVIS camel the longest path runs from the head
        into a hind leg). ``"auto"`` (default): ``"body"`` when the longest path ends in the
        lowest quarter and two or more ends hang there, each rising within 45 degrees of
        vertical for a quarter of the silhouette's height (legs seen from the side), else
        ``"longest"``. On MPEG-7 it keeps the longest path of all 40 sea snakes and fish, and
        takes the body axis for 73 of the 100 side views (camel, cattle, deer, dog, elephant,
        horse; 120 in all) whose longest path ends in the lowest quarter; on DAVIS it does so
        for every 10th camel and goat frame.
    name : str, keyword-only
        How errors name the mask.

    Returns
    -------
    Skeleton
        ``(x, y)`` pixel points of the picture, head first.

    Raises
    ------
    MaskError
        The mask is empty or not a 2-D 0/1 array.
    ConfigError
        A setting out of range.

    References
    ----------
    Paper section 2.2 (skeleton points, d(p), equal spacing).
    """
    k = check_settings(n_points, spur_ratio, min_spur, axis)
    head = check_head(head)
    an = analyse_silhouette(mask, head, spur_ratio, min_spur, axis, name)
    return skeleton_from_axis(an, an.main_xy, k)
