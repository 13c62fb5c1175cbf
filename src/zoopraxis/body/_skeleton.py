"""Skeleton points of a silhouette: the ridge of the distance to the border, its longest path
as the body axis, equally spaced points on it with their radii, and limbs joined at joints.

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

import heapq
import logging
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.body._segment import clean_mask
from zoopraxis.errors import ConfigError, MaskError

log = logging.getLogger(__name__)

#: Which end of the axis is the head: a side of the picture, or a point the head is nearest to.
HEAD_SIDES = ("left", "right", "top", "bottom")

Head = str | tuple[float, float]

#: How the body axis is chosen among the paths between two ends of the skeleton graph:
#: ``"auto"`` (``"body"`` for a side view on legs, else ``"longest"``), the longest, the one
#: with the most area (the integral of d(p) along it), or the longest between ends that are
#: not feet.
AXES = ("auto", "longest", "thickest", "body")
#: ``axis="body"``: skeleton ends this low in the silhouette (a fraction of its height from
#: the bottom) are feet, not the body's ends.
FEET_BAND = 0.25
#: ``axis="auto"``: a foot hangs (a side view's leg) when the chord from it to the point this
#: far up its branch (a fraction of the silhouette's height) is within :data:`HANG_ANGLE`
#: degrees of straight up.
HANG_SPAN = 0.25
HANG_ANGLE = 45.0


def rc_to_xy(rc: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(row, col)`` indices to ``(N, 2)`` float64 ``(x, y)`` points."""
    rc = np.asarray(rc)
    return np.column_stack([rc[:, 1], rc[:, 0]]).astype(np.float64)


def xy_to_rc(xy: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(x, y)`` points to ``(N, 2)`` float64 ``(row, col)``."""
    xy = np.asarray(xy, dtype=np.float64)
    return np.column_stack([xy[:, 1], xy[:, 0]])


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
        return _wrap(np.diff(self.directions))

    def to_json(self) -> dict:
        """``{"points": [[x, y], ...], "radii": [...], "spacing": r}`` (pixels, head first)."""
        return {
            "points": [[float(x), float(y)] for x, y in self.points],
            "radii": [float(v) for v in self.radii],
            "spacing": float(self.spacing),
        }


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
        The joint: a branch point of the skeleton graph (the child's first point).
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
        """The part called ``name``."""
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(f"no part {name!r}; the parts are {', '.join(p.name for p in self.parts)}")

    @property
    def limbs(self) -> tuple[Part, ...]:
        """The parts that are limbs."""
        return tuple(p for p in self.parts if p.name.startswith("limb"))


def _wrap(a: np.ndarray | float) -> np.ndarray | float:
    return np.pi - np.mod(np.pi - np.asarray(a), 2 * np.pi)


# --------------------------------------------------------------------------- resampling

def _arc(xy: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])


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
    xy: np.ndarray, k: int, *, tol: float = 1e-13, max_iter: int = 200
) -> tuple[np.ndarray, float, bool]:
    """``k`` points on an open polyline, from its first vertex to (nearly always) its last,
    whose consecutive Euclidean distances are all equal.

    The iteration (our reading of the paper's "original iterative method"): for a trial
    spacing r, start at the first vertex and step ``k - 1`` times to the first point further on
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
    k : int
        Points wanted, >= 2.
    tol : float, keyword-only
        Bisection stops when the bracket of r is narrower than ``tol`` times the arc length.

    Returns
    -------
    points : (k, 2) float64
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
    if int(k) != k or k < 2:
        raise ConfigError(f"points: expected a whole number >= 2, got {k!r}")
    k = int(k)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
        raise ConfigError(f"xy: expected an (M, 2) polyline with M >= 2, got shape {xy.shape}")
    keep = np.concatenate([[True], np.any(np.diff(xy, axis=0) != 0, axis=1)])
    xy = xy[keep]
    s = _arc(xy)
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


# --------------------------------------------------------------------------- skeleton graph

_OFFSETS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


@dataclass
class _Graph:
    """Nodes (leaf pixels and junction clusters) and edges (pixel chains) of a skeleton."""

    node_rc: list[np.ndarray]          # (2,) float row, col of each node
    edges: dict[int, tuple[int, int, np.ndarray, float]]  # id -> (u, v, path rc (n, 2), length)
    adj: dict[int, set[int]]           # node -> edge ids

    def other(self, e: int, n: int) -> int:
        u, v = self.edges[e][:2]
        return v if u == n else u

    def degree(self, n: int) -> int:
        return len(self.adj[n])

    def remove_edge(self, e: int) -> None:
        u, v = self.edges.pop(e)[:2]
        self.adj[u].discard(e)
        self.adj[v].discard(e)

    def path_from(self, e: int, n: int) -> np.ndarray:
        """Edge ``e``'s pixels starting at node ``n``."""
        u, _, path, _ = self.edges[e]
        return path if u == n else path[::-1]


def _path_length(rc: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(rc.astype(np.float64), axis=0), axis=1).sum()) if len(rc) > 1 else 0.0


def _skeleton_graph(sk: np.ndarray) -> _Graph:
    rows, cols = sk.shape
    u8 = sk.astype(np.uint8)
    deg = cv2.filter2D(u8, cv2.CV_16S, np.ones((3, 3), np.float32), borderType=cv2.BORDER_CONSTANT) - u8
    deg = np.where(sk, deg, 0)
    junction = sk & (deg >= 3)
    n_clusters, cluster = cv2.connectedComponents(junction.astype(np.uint8), connectivity=8)
    jrc = np.argwhere(junction)
    jlab = cluster[jrc[:, 0], jrc[:, 1]] - 1
    counts = np.maximum(np.bincount(jlab, minlength=n_clusters - 1), 1)
    sums = np.column_stack([np.bincount(jlab, weights=jrc[:, i], minlength=n_clusters - 1) for i in (0, 1)])
    node_rc: list[np.ndarray] = list(sums / counts[:, None]) if n_clusters > 1 else []
    chain = sk & ~junction
    n_chains, chain_lab = cv2.connectedComponents(chain.astype(np.uint8), connectivity=8)
    edges: dict[int, tuple[int, int, np.ndarray, float]] = {}
    adj: dict[int, set[int]] = {i: set() for i in range(len(node_rc))}

    def neighbours(r, c, where):
        out = []
        for dr, dc in _OFFSETS:
            rr, cc = r + dr, c + dc
            if 0 <= rr < rows and 0 <= cc < cols and where[rr, cc]:
                out.append((rr, cc))
        return out

    def clusters_near(r, c):
        seen = []
        for rr, cc in neighbours(r, c, junction):
            k = int(cluster[rr, cc]) - 1
            if k not in [s[0] for s in seen]:
                seen.append((k, (rr, cc)))
        return seen

    def new_node(rc):
        node_rc.append(np.asarray(rc, np.float64))
        adj[len(node_rc) - 1] = set()
        return len(node_rc) - 1

    objects = ndimage.find_objects(chain_lab)
    for lab, sl in enumerate(objects, start=1):
        if sl is None:
            continue
        r0, c0 = sl[0].start, sl[1].start
        local = chain_lab[sl] == lab
        pix = [tuple(p) for p in (np.argwhere(local) + (r0, c0))]
        member = set(pix)
        inner = {p: [q for q in neighbours(*p, chain) if q in member] for p in pix}
        ends = [p for p in pix if len(inner[p]) <= 1]
        if not ends:
            continue  # a closed loop without junctions (a hole the clean-up did not fill)
        start = ends[0]
        order = [start]
        seen = {start}
        cur = start
        while True:
            nxt = [q for q in inner[cur] if q not in seen]
            if not nxt:
                break
            nxt.sort(key=lambda q: abs(q[0] - cur[0]) + abs(q[1] - cur[1]))  # orthogonal first
            cur = nxt[0]
            seen.add(cur)
            order.append(cur)
        first, last = order[0], order[-1]
        near_first = clusters_near(*first)
        near_last = clusters_near(*last)
        if len(order) == 1 and len(near_first) >= 2:
            (a, pa), (b, pb) = near_first[:2]
        else:
            if near_first:
                a, pa = near_first[0]
            else:
                a, pa = new_node(first), None
            rest = [x for x in near_last if not (len(order) == 1 and x[0] == a)]
            if rest:
                b, pb = rest[0]
            else:
                b, pb = new_node(last), None
        path = ([pa] if pa is not None else []) + order + ([pb] if pb is not None else [])
        path = np.array(path, dtype=np.int64)
        if a == b:
            continue  # a loop at one junction
        e = len(edges)
        edges[e] = (a, b, path, _path_length(path))
        adj[a].add(e)
        adj[b].add(e)
    return _Graph(node_rc, edges, adj)


def _ends(g: _Graph) -> list[int]:
    """The skeleton's end nodes (degree 1)."""
    return [n for n in g.adj if len(g.adj[n]) == 1]


def _is_low(g: _Graph, n: int, height: int) -> bool:
    """Whether node ``n`` lies in the lowest :data:`FEET_BAND` of the silhouette (where a side
    view's legs end on the ground)."""
    return bool(g.node_rc[n][0] >= (1 - FEET_BAND) * height)


def _body_ends(g: _Graph, a: int, b: int, pred: dict, height: int) -> tuple[int, int, dict]:
    """The longest path between skeleton ends that are not feet (:func:`_is_low`), or the
    given ``a``, ``b`` when fewer than two such ends remain (a snake, a top view)."""
    body = [n for n in _ends(g) if not _is_low(g, n, height)]
    if len(body) < 2:
        return a, b, pred
    best = (-1.0, a, b, pred)
    for n in body:
        dist, p = _farthest(g, n)
        for m in body:
            if m != n and dist.get(m, -1.0) > best[0]:
                best = (dist[m], n, m, p)
    return best[1], best[2], best[3]


def _hangs(g: _Graph, n: int, height: int) -> bool:
    """Whether the skeleton end ``n`` is a hanging foot: in the lowest :data:`FEET_BAND`, and
    its path toward the far end of the graph rises nearly straight up for
    :data:`HANG_SPAN` of the silhouette's height (a leg seen from the side)."""
    if not _is_low(g, n, height):
        return False
    dist, pred = _farthest(g, n)
    far = max(dist, key=dist.get)
    rc, _ = _edge_xy(g, _trace(g, pred, n, far))
    rc = xy_to_rc(rc)
    s = _arc(rc)
    span = HANG_SPAN * height
    if s[-1] < span:
        return False
    up = rc[0] - np.array([np.interp(span, s, rc[:, 0]), np.interp(span, s, rc[:, 1])])
    return bool(up[0] >= np.cos(np.radians(HANG_ANGLE)) * np.hypot(*up))


def _side_view(g: _Graph, a: int, b: int, height: int) -> bool:
    """``axis="auto"``: a side view of an animal on legs, whose longest path runs into a leg:
    two or more skeleton ends hang (:func:`_hangs`) and the longest path ends in the lowest
    :data:`FEET_BAND`."""
    if not (_is_low(g, a, height) or _is_low(g, b, height)):
        return False
    return sum(_hangs(g, n, height) for n in _ends(g)) >= 2


def _farthest(g: _Graph, start: int, blocked: set[int] = frozenset(), weight: dict | None = None) -> tuple[dict, dict]:
    """Dijkstra from ``start`` over edges not in ``blocked``: distances (edge lengths, or
    ``weight[e]``) and predecessor edges."""
    dist = {start: 0.0}
    pred: dict[int, int] = {}
    heap = [(0.0, start)]
    while heap:
        d, n = heapq.heappop(heap)
        if d > dist[n]:
            continue
        for e in g.adj[n]:
            if e in blocked:
                continue
            m = g.other(e, n)
            nd = d + (g.edges[e][3] if weight is None else weight[e])
            if nd < dist.get(m, np.inf):
                dist[m] = nd
                pred[m] = e
                heapq.heappush(heap, (nd, m))
    return dist, pred


def _trace(g: _Graph, pred: dict, start: int, end: int) -> list[tuple[int, int]]:
    """(node, edge-into-next) pairs from ``start`` to ``end``; the last edge is -1."""
    out = []
    n = end
    while n != start:
        e = pred[n]
        out.append(e)
        n = g.other(e, n)
    out.reverse()
    seq = []
    n = start
    for e in out:
        seq.append((n, e))
        n = g.other(e, n)
    seq.append((n, -1))
    return seq


def _prune(g: _Graph, dist: np.ndarray, spur_ratio: float, min_spur: float) -> int:
    """Remove end branches that barely leave the body (spurs), shortest first, until none is
    left; returns how many.

    A branch from a leaf to a branch point of radius R is a spur when it reaches less than
    ``spur_ratio`` times its own mean radius beyond R (a bump of the outline, the forks of a
    blunt end), or is shorter than ``min_spur``; a leg reaches further than it is thick."""

    def radius_sum(path):
        return float(dist[path[:, 0], path[:, 1]].sum()), len(path)

    removed = 0
    while True:
        best = None
        for n in list(g.adj):
            if g.degree(n) != 1:
                continue
            chain, length, cur, prev_e = [], 0.0, n, None
            rsum, rcount = 0.0, 0
            while True:
                es = [e for e in g.adj[cur] if e != prev_e]
                if len(es) != 1 and cur != n:
                    break
                if not es:
                    break
                e = es[0]
                chain.append(e)
                length += g.edges[e][3]
                a, b = radius_sum(g.edges[e][2])
                rsum, rcount = rsum + a, rcount + b
                cur, prev_e = g.other(e, cur), e
                if g.degree(cur) != 2:
                    break
            if g.degree(cur) < 3:
                continue  # the whole graph is one path: nothing to prune
            rc = np.rint(g.node_rc[cur]).astype(int)
            protrusion = length - float(dist[rc[0], rc[1]])
            spur = length < min_spur or protrusion < spur_ratio * rsum / max(rcount, 1)
            if spur and (best is None or length < best[0]):
                best = (length, chain)
        if best is None:
            return removed
        for e in best[1]:
            g.remove_edge(e)
        removed += 1


# --------------------------------------------------------------------------- the axis

def _as_silhouette(mask, name: str) -> np.ndarray:
    return clean_mask(mask, name=name)


def _smooth(xy: np.ndarray, window: int) -> np.ndarray:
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


def _extend(mask: np.ndarray, xy: np.ndarray, back: float) -> np.ndarray:
    """Points from ``xy[-1]`` on along the end's direction (taken over ``back`` px of arc) up to
    the last one inside the silhouette."""
    s = _arc(xy)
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


def _check_head(head) -> Head:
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
    graph: _Graph
    main: list                # (node, edge) sequence along the main path, head first
    main_xy: np.ndarray       # dense axis (crop x, y), head first
    node_s: dict              # node -> arc position on main_xy


def _radius(dist: np.ndarray, xy: np.ndarray) -> np.ndarray:
    rc = xy_to_rc(xy)
    v = ndimage.map_coordinates(dist, rc.T, order=1, mode="constant", cval=0.0)
    return np.maximum(v - 0.5, 0.0)


def _edge_xy(g: _Graph, seq) -> tuple[np.ndarray, dict]:
    """Concatenated (x, y) pixels of a node/edge sequence, and each node's index in them
    (where its outgoing edge's pixels begin; the last node's is the last pixel)."""
    parts, idx, count = [], {}, 0
    for n, e in seq:
        if e < 0:
            idx[n] = max(count - 1, 0)
            break
        idx[n] = count
        p = g.path_from(e, n)
        parts.append(p)
        count += len(p)
    if not parts:
        return rc_to_xy(np.array([g.node_rc[seq[0][0]]])), {seq[0][0]: 0}
    return rc_to_xy(np.vstack(parts)), idx


def _analyse(mask: np.ndarray, head: Head, spur_ratio: float, min_spur: float, axis: str, name: str) -> _Analysis:
    sil = _as_silhouette(mask, name)
    rows = np.flatnonzero(sil.any(axis=1))
    cols = np.flatnonzero(sil.any(axis=0))
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    crop = np.pad(sil[r0:r1, c0:c1], 1)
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
    g = _skeleton_graph(sk)

    n_spurs = _prune(g, dist_w, spur_ratio, min_spur)
    live = [n for n in g.adj if g.adj[n]]
    if not live:
        xy = _principal_axis(work)
        seq = []
    else:
        start = live[0]
        weight = None
        if axis == "thickest":
            weight = {e: float(dist_w[p[:, 0], p[:, 1]].mean()) * ln for e, (_, _, p, ln) in g.edges.items()}
        dist0, _ = _farthest(g, start, weight=weight)
        a = max(dist0, key=dist0.get)
        dist1, pred = _farthest(g, a, weight=weight)
        b = max(dist1, key=dist1.get)
        if axis == "body" or (axis == "auto" and _side_view(g, a, b, work.shape[0])):
            a, b, pred = _body_ends(g, a, b, pred, work.shape[0])
        seq = _trace(g, pred, a, b)
        xy, idx = _edge_xy(g, seq)
        if len(xy) < 2:
            xy = _principal_axis(work)
            idx = {}
    xy = _to_full(xy, f)
    log.debug("%s: skeleton graph of %d nodes, %d edges after pruning %d spurs",
              name, len(g.node_rc), len(g.edges), n_spurs)
    # smooth the pixel staircase; carry both ends on to the border
    window = int(np.clip(round(np.median(_radius(dist, xy))), 3, 15)) if len(xy) > 2 else 1
    sm = _smooth(xy, window)
    back = max(3.0, float(np.max(_radius(dist, sm[[0, -1]]))))
    tail = _extend(crop, sm, back)
    front = _extend(crop, sm[::-1], back)[::-1]
    axis = np.vstack([front, sm, tail])
    s = _arc(axis)
    node_s = {} if not seq else {n: float(s[len(front) + i]) for n, i in idx.items()}
    if _orient(axis + offset, head):
        axis = axis[::-1]
        seq = seq[::-1]
        node_s = {n: float(s[-1] - v) for n, v in node_s.items()}
    return _Analysis(crop, offset, dist, f, g, seq, axis, node_s)


def _to_full(xy: np.ndarray, f: int) -> np.ndarray:
    """Graph pixels to crop pixels (pixel centres: graph pixel i covers crop pixels i f ... i f + f - 1)."""
    return xy if f == 1 else (xy + 0.5) * f - 0.5


def _resample(an: _Analysis, xy: np.ndarray, k: int) -> Skeleton:
    pts, r, ok = equidistant_points(xy, k)
    return Skeleton(points=pts + an.offset, radii=_radius(an.dist, pts), spacing=r,
                    axis=xy + an.offset, converged=ok)


def _check_common(points, spur_ratio, min_spur, axis) -> int:
    if axis not in AXES:
        raise ConfigError(f"axis: expected one of {', '.join(AXES)}, got {axis!r}")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ConfigError(f"points: expected a whole number >= 2, got {points!r}")
    if not (np.isfinite(spur_ratio) and spur_ratio >= 0):
        raise ConfigError(f"spur_ratio: expected a number >= 0, got {spur_ratio!r}")
    if not (np.isfinite(min_spur) and min_spur >= 0):
        raise ConfigError(f"min_spur: expected pixels >= 0, got {min_spur!r}")
    return int(points)


def skeleton(
    mask: np.ndarray,
    *,
    points: int = 30,
    head: Head = "left",
    spur_ratio: float = 1.0,
    min_spur: float = 3.0,
    axis: str = "auto",
    name: str = "mask",
) -> Skeleton:
    """The skeleton points of a silhouette: ``points`` equally spaced points along its body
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
    points : int, keyword-only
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
    k = _check_common(points, spur_ratio, min_spur, axis)
    head = _check_head(head)
    an = _analyse(mask, head, spur_ratio, min_spur, axis, name)
    return _resample(an, an.main_xy, k)


def _cut(xy: np.ndarray, s0: float, s1: float) -> np.ndarray:
    """The piece of a polyline between arc positions s0 < s1 (interpolated ends)."""
    s = _arc(xy)
    inner = (s > s0) & (s < s1)
    a = np.array([np.interp(s0, s, xy[:, 0]), np.interp(s0, s, xy[:, 1])])
    b = np.array([np.interp(s1, s, xy[:, 0]), np.interp(s1, s, xy[:, 1])])
    return np.vstack([a, xy[inner], b])


def _direction_at(xy: np.ndarray, s_at: float, span: float, forward: bool = True) -> float:
    s = _arc(xy)
    lo, hi = (s_at, min(s_at + span, s[-1])) if forward else (max(s_at - span, 0.0), s_at)
    if hi - lo <= 1e-9:
        lo, hi = max(s_at - span, 0.0), min(s_at + span, s[-1])
    p = np.array([np.interp(lo, s, xy[:, 0]), np.interp(lo, s, xy[:, 1])])
    q = np.array([np.interp(hi, s, xy[:, 0]), np.interp(hi, s, xy[:, 1])])
    return float(np.arctan2(q[1] - p[1], q[0] - p[0]))


def articulate(
    mask: np.ndarray,
    *,
    points: int = 30,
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
    mask, points, head, spur_ratio, min_spur, axis, name
        As for :func:`skeleton` (``points`` counts the whole axis and sets the spacing).
    limb_fraction : float, keyword-only
        How far a branch must reach, as a fraction of the axis length, to be a limb.

    Returns
    -------
    Articulation
        The axis, the parts (root first) and a joint for every other part.
    """
    k = _check_common(points, spur_ratio, min_spur, axis)
    head = _check_head(head)
    if not (np.isfinite(limb_fraction) and 0 < limb_fraction < 1):
        raise ConfigError(f"limb_fraction: expected a fraction in (0, 1), got {limb_fraction!r}")
    an = _analyse(mask, head, spur_ratio, min_spur, axis, name)
    axis = _resample(an, an.main_xy, k)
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
                d, pred = _farthest(g, n, sub_blocked)
                tip = max(d, key=d.get)
                if d[tip] < limb_fraction * length:
                    continue
                lseq = _trace(g, pred, n, tip)
                blocked |= {ee for _, ee in lseq if ee >= 0}
                xy, idx = _edge_xy(g, lseq)
                xy = _to_full(np.vstack([rc_to_xy(np.array([g.node_rc[n]])), xy]), an.scale)
                window = int(np.clip(round(np.median(_radius(an.dist, xy))), 3, 15))
                sm = _smooth(xy, window)
                sm = np.vstack([sm, _extend(an.mask, sm, max(3.0, float(_radius(an.dist, sm[-1:])[0])))])
                s_l = _arc(sm)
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
        if len(xy_) < 2 or _arc(xy_)[-1] <= 1e-9:
            return None
        kk = max(2, int(round(_arc(xy_)[-1] / r)) + 1)
        part = Part(name_, _resample(an, xy_, kk), parent)
        parts.append(part)
        if parent is not None:
            pts = part.skeleton.points
            child_dir = float(np.arctan2(*(pts[1] - pts[0])[::-1]))
            joints.append(Joint(parent, len(parts) - 1, pts[0].copy(), float(_wrap(child_dir - joint_dir))))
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
        rc = np.argwhere(m.astype(bool))
        if not len(rc):
            raise MaskError(f"{name}[{i}]: the mask is empty (no pixel is set)")
        cents.append(rc_to_xy(rc).mean(axis=0))
    shift = cents[1] - cents[0]
    norm = float(np.linalg.norm(shift))
    if norm < min_shift:
        raise MaskError(f"{name}: the animal's centroid moves {norm:.2f} px, less than {min_shift} px; "
                        "give masks further apart in time, or name the head's side yourself (--head)")
    p = cents[1] + shift / norm * float(sum(first.shape))
    return (float(p[0]), float(p[1]))
