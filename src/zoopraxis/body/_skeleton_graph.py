"""The ridge of a silhouette's distance transform as a graph: its nodes and edges, spurs
pruned, ends that are feet, and the paths between ends the body axis is chosen from.

Conventions: graph nodes are ``(row, col)`` pixels of the ridge; masks are ``bool`` ``[row, col]``.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage


def rc_to_xy(rc: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(row, col)`` indices to ``(N, 2)`` float64 ``(x, y)`` points.

    The one place where image indices become points: pixel ``[r, c]`` is the point
    ``(x, y) = (c, r)`` (origin at the centre of the top-left pixel, y down).

    Parameters
    ----------
    rc : (N, 2) array
        ``(row, col)`` indices, as ``np.argwhere(mask)`` gives them.

    Returns
    -------
    (N, 2) float64
        ``(x, y)`` pixels.

    Examples
    --------
    >>> rc_to_xy(np.array([[2, 5]]))
    array([[5., 2.]])
    """
    rc = np.asarray(rc)
    return np.column_stack([rc[:, 1], rc[:, 0]]).astype(np.float64)


def xy_to_rc(xy: np.ndarray) -> np.ndarray:
    """``(N, 2)`` ``(x, y)`` points to ``(N, 2)`` float64 ``(row, col)``.

    The inverse of :func:`rc_to_xy` (not rounded: a point between pixel centres keeps its
    fraction).

    Parameters
    ----------
    xy : (N, 2) array
        ``(x, y)`` pixels.

    Returns
    -------
    (N, 2) float64
        ``(row, col)``.
    """
    xy = np.asarray(xy, dtype=np.float64)
    return np.column_stack([xy[:, 1], xy[:, 0]])


def arc_lengths(xy: np.ndarray) -> np.ndarray:
    """Length along a polyline of ``(N, 2)`` points (``(x, y)`` or ``(row, col)``) at each of
    its points: ``(N,)`` float64, 0 at the first."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])


#: ``axis="body"``: skeleton ends this low in the silhouette (a fraction of its height from
#: the bottom) are feet, not the body's ends.
FEET_BAND = 0.25
#: ``axis="auto"``: a foot hangs (a side view's leg) when the chord from it to the point this
#: far up its branch (a fraction of the silhouette's height) is within :data:`HANG_ANGLE`
#: radians (45 degrees) of straight up.
HANG_SPAN = 0.25
HANG_ANGLE = np.radians(45.0)


_OFFSETS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


@dataclass
class SkeletonGraph:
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


def skeleton_graph(sk: np.ndarray) -> SkeletonGraph:
    """The graph of a one-pixel-wide ``bool`` skeleton ``[row, col]``: leaf pixels and
    8-connected junction clusters are nodes, the pixel chains between them edges."""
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
    return SkeletonGraph(node_rc, edges, adj)


def _ends(g: SkeletonGraph) -> list[int]:
    """The skeleton's end nodes (degree 1)."""
    return [n for n in g.adj if len(g.adj[n]) == 1]


def _is_low(g: SkeletonGraph, n: int, height: int) -> bool:
    """Whether node ``n`` lies in the lowest :data:`FEET_BAND` of the silhouette (where a side
    view's legs end on the ground)."""
    return bool(g.node_rc[n][0] >= (1 - FEET_BAND) * height)


def body_ends(g: SkeletonGraph, a: int, b: int, pred: dict, height: int) -> tuple[int, int, dict]:
    """The longest path between skeleton ends that are not feet (:func:`_is_low`), or the
    given ``a``, ``b`` when fewer than two such ends remain (a snake, a top view)."""
    body = [n for n in _ends(g) if not _is_low(g, n, height)]
    if len(body) < 2:
        return a, b, pred
    best = (-1.0, a, b, pred)
    for n in body:
        dist, p = shortest_paths(g, n)
        for m in body:
            if m != n and dist.get(m, -1.0) > best[0]:
                best = (dist[m], n, m, p)
    return best[1], best[2], best[3]


def _hangs(g: SkeletonGraph, n: int, height: int) -> bool:
    """Whether the skeleton end ``n`` is a hanging foot: in the lowest :data:`FEET_BAND`, and
    its path toward the far end of the graph rises nearly straight up for
    :data:`HANG_SPAN` of the silhouette's height (a leg seen from the side)."""
    if not _is_low(g, n, height):
        return False
    dist, pred = shortest_paths(g, n)
    far = max(dist, key=dist.get)
    rc, _ = path_xy(g, trace_path(g, pred, n, far))
    rc = xy_to_rc(rc)
    s = arc_lengths(rc)
    span = HANG_SPAN * height
    if s[-1] < span:
        return False
    up = rc[0] - np.array([np.interp(span, s, rc[:, 0]), np.interp(span, s, rc[:, 1])])
    return bool(up[0] >= np.cos(HANG_ANGLE) * np.hypot(*up))


def is_side_view(g: SkeletonGraph, a: int, b: int, height: int) -> bool:
    """``axis="auto"``: a side view of an animal on legs, whose longest path runs into a leg:
    two or more skeleton ends hang (:func:`_hangs`) and the longest path ends in the lowest
    :data:`FEET_BAND`."""
    if not (_is_low(g, a, height) or _is_low(g, b, height)):
        return False
    return sum(_hangs(g, n, height) for n in _ends(g)) >= 2


def shortest_paths(g: SkeletonGraph, start: int, blocked: set[int] = frozenset(),
                   weight: dict | None = None) -> tuple[dict, dict]:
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


def trace_path(g: SkeletonGraph, pred: dict, start: int, end: int) -> list[tuple[int, int]]:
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


def prune_spurs(g: SkeletonGraph, dist: np.ndarray, spur_ratio: float, min_spur: float) -> int:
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


def path_xy(g: SkeletonGraph, seq) -> tuple[np.ndarray, dict]:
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
