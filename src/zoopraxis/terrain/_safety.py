"""Where an animal can stand and which way it can go: the safe set S (Eq. 11), thinned, and
the graph of safe edges (Eq. 12-14) of Panagiotakis and Tziritas, section 2.4.

A world point P is safe when the mean elevation difference to the world points within
``c1 * L_a`` of it is below ``c2 * L_a`` (Eq. 11, P itself counted). S is then thinned (a
deterministic greedy Poisson-disc sampling: the safest points first, a point kept when no
kept point lies closer than ``thin * L_a``) so that no two nodes are closer than that
threshold. Two nodes within ``edge_radius * L_a`` of each other are joined when the
elevation variability along their segment, W of Eq. 13 (the sum over the world points
within L_a of the segment of their depth under the highest of them, Eq. 12), is below
``c3 * L_a`` (Eq. 14).

Distances are measured on the ground ``(X, Z)``, not in 3D as Eq. 11's ``|P_i - K_j|_2``
reads: with 3D distances the top of a wall or a pillar and the bottom of a pit look safe
(their neighbours within ``c1 * L_a`` are only the points of the top or the bottom itself),
and the wall is not seen from the ground beside it, while the paper's intent is that "the
animal should avoid obstacles and holes". On a height field the two differ only where the
ground is steep. Worlds are height fields here (one height per ground point; a cloud with
overhangs would mix its levels).

W is a sum, so it grows with the world's point density; the paper gives no value of c3.
Its default here is ``c3 = C3_PER_POINT * n_ref``, ``n_ref`` the mean number of world points
within L_a of a point (the density times pi L_a^2, measured from the world's spacing). On an
even slope of grade g, W is about ``1.4 g n_ref L_a`` (measured on the Jacksboro crop for
edges of the default lengths), so ``C3_PER_POINT = 0.6`` allows edges up to a grade of about
0.43, about as steep as Eq. 11 with c2 = 0.25 lets the animal stand (a plane of grade g has
a mean difference of ``0.42 g c1 L_a`` within ``c1 L_a``: g < 0.4); rougher ground (a step,
a hole, a ridge crossed) is refused sooner. Dijkstra's weight is W
(the paper: the path of least elevation variability) plus ``length_weight * n_ref`` per
metre of edge, so that on even ground (W = 0) the path is also short; the paper asks for a
"safe, smooth and short" path, and W alone ties every path over flat ground.

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)``; node and point
indices are rows of :attr:`World.points`.

References
----------
C. Panagiotakis and G. Tziritas, animal models and motion synthesis in 3D (the paper in
``../shared/papers``), section 2.4, Eq. 11-14.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from zoopraxis.errors import ConfigError

#: c3 per point of an L_a disc (see the module's text).
C3_PER_POINT = 0.6
#: Points per query in the chunked neighbour searches (memory bound).
CHUNK = 20000


@dataclass(frozen=True)
class PlannerConfig:
    """Settings of the safe set, the graph and the path (constants relative to L_a).

    Attributes
    ----------
    c1 : float
        Eq. 11's neighbourhood radius, in L_a, in (1, 2).
    c2 : float
        Eq. 11's bound on the mean elevation difference, in L_a, in (0, 0.5).
    c3 : float or None
        Eq. 14's bound on W, in L_a; None: ``C3_PER_POINT * n_ref`` (module text).
    thin : float
        The thinning threshold, in L_a: no two nodes are closer than this on the ground.
    edge_radius : float
        Candidate edges join nodes closer than this on the ground, in L_a (> thin).
    length_weight : float
        Dijkstra's weight per metre of edge, in units of ``n_ref`` metres (>= 0).
    snap : float or None
        How far (ground metres) a waypoint may be from its node; None: ``2 * thin * L_a``
        (every safe point lies within that of a node).
    """

    c1: float = 1.5
    c2: float = 0.25
    c3: float | None = None
    thin: float = 0.5
    edge_radius: float = 1.1
    length_weight: float = 0.02
    snap: float | None = None

    def __post_init__(self) -> None:
        if not 1.0 < self.c1 < 2.0:
            raise ConfigError(f"c1: expected a value in (1, 2) (Eq. 11), got {self.c1!r}")
        if not 0.0 < self.c2 < 0.5:
            raise ConfigError(f"c2: expected a value in (0, 0.5) (Eq. 11), got {self.c2!r}")
        if self.c3 is not None and not (np.isfinite(self.c3) and self.c3 > 0):
            raise ConfigError(f"c3: expected a bound > 0 (Eq. 14) or None, got {self.c3!r}")
        if not (np.isfinite(self.thin) and self.thin > 0):
            raise ConfigError(f"thin: expected a threshold > 0 in animal lengths, got {self.thin!r}")
        if not (np.isfinite(self.edge_radius) and self.edge_radius > self.thin):
            raise ConfigError(f"edge_radius: expected more than thin ({self.thin}), got {self.edge_radius!r}")
        if not (np.isfinite(self.length_weight) and self.length_weight >= 0):
            raise ConfigError(f"length_weight: expected >= 0, got {self.length_weight!r}")
        if self.snap is not None and not (np.isfinite(self.snap) and self.snap > 0):
            raise ConfigError(f"snap: expected ground metres > 0 or None, got {self.snap!r}")

    def to_json(self) -> dict:
        """The settings as a JSON-ready dict."""
        return asdict(self)


def _check_length(animal_length: float) -> float:
    if not (np.isfinite(animal_length) and animal_length > 0):
        raise ConfigError(f"animal_length: expected L_a in metres > 0, got {animal_length!r}")
    return float(animal_length)


def _pairs_within(centres: np.ndarray, tree, radius: float):
    """``(owner, index)`` int64 arrays of every tree point within ``radius`` of each centre
    (one k-d tree per chunk of centres against ``tree``; owners ascending per chunk)."""
    from scipy.spatial import cKDTree

    owners, found = [], []
    for start in range(0, len(centres), CHUNK * 5):
        part = centres[start:start + CHUNK * 5]
        m = cKDTree(part).sparse_distance_matrix(tree, radius, output_type="ndarray")
        owners.append(m["i"].astype(np.int64) + start)
        found.append(m["j"].astype(np.int64))
    return np.concatenate(owners), np.concatenate(found)


def elevation_variability(points: np.ndarray, radius: float, *, tree=None) -> np.ndarray:
    """The left side of Eq. 11 at every point: the mean ``|Y(P) - Y(K)|`` over the points K
    within ``radius`` of P on the ground (P itself included).

    Parameters
    ----------
    points : (N, 3) array_like
        ``(X, Y, Z)``, world metres, +Y up.
    radius : float
        ``c1 * L_a``, metres.
    tree : scipy.spatial.cKDTree, keyword-only
        A tree of the ground points ``points[:, [0, 2]]`` already built.

    Returns
    -------
    (N,) float64
        Metres.
    """
    from scipy.spatial import cKDTree

    p = np.asarray(points, np.float64)
    n = len(p)
    xz = p[:, [0, 2]]
    tree = cKDTree(xz) if tree is None else tree
    if n <= 300_000:  # every pair once (fast; memory ~ n * neighbours * 8 bytes)
        pairs = tree.query_pairs(radius, output_type="ndarray")
        diff = np.abs(p[pairs[:, 0], 1] - p[pairs[:, 1], 1])
        total = np.bincount(pairs[:, 0], weights=diff, minlength=n) + np.bincount(pairs[:, 1], weights=diff, minlength=n)
        count = np.bincount(pairs[:, 0], minlength=n) + np.bincount(pairs[:, 1], minlength=n) + 1  # P itself
        return total / count
    own, idx = _pairs_within(xz, tree, radius)
    diff = np.abs(p[own, 1] - p[idx, 1])
    return np.bincount(own, weights=diff, minlength=n) / np.bincount(own, minlength=n)


def safe_set(points: np.ndarray, animal_length: float, *, c1: float = 1.5, c2: float = 0.25, tree=None):
    """Eq. 11: the world points where an animal of length L_a can stand safely.

    Parameters
    ----------
    points : (N, 3) array_like
        World metres, +Y up.
    animal_length : float
        L_a, metres.
    c1, c2 : float, keyword-only
        Eq. 11's constants (c1 in (1, 2), c2 in (0, 0.5)).
    tree : scipy.spatial.cKDTree, keyword-only
        A tree of ``points[:, [0, 2]]``.

    Returns
    -------
    safe : (N,) bool
        ``E < c2 * L_a``.
    variability : (N,) float64
        E, the mean elevation difference within ``c1 * L_a``, metres.
    """
    la = _check_length(animal_length)
    PlannerConfig(c1=c1, c2=c2)  # validates the constants
    e = elevation_variability(points, c1 * la, tree=tree)
    return e < c2 * la, e


def thin_points(xz: np.ndarray, radius: float, *, order: np.ndarray | None = None) -> np.ndarray:
    """Greedy Poisson-disc thinning: the indices of points kept so that no two kept points
    are closer than ``radius``.

    The points are visited in ``order`` (default: as given); each is kept unless a kept point
    lies closer than ``radius``. To keep it fast, the points are first reduced to the first
    of ``order`` in each square cell of side ``radius / 1.5`` (any two points of a cell are
    closer than ``radius``), so every input point lies within ``2 * radius`` of a kept one.
    Deterministic: the same points and order give the same result.

    Parameters
    ----------
    xz : (N, 2) array_like
        Ground points ``(X, Z)``, metres (or any 2D points).
    radius : float
        The threshold, metres (> 0).
    order : (N,) int array_like, keyword-only
        The visiting order (a permutation of the indices, or a subset of them).

    Returns
    -------
    (M,) int64
        Indices into ``xz``, in visiting order.
    """
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    xz = np.asarray(xz, np.float64)
    order = np.arange(len(xz)) if order is None else np.asarray(order, np.int64)
    if not (np.isfinite(radius) and radius > 0):
        raise ConfigError(f"radius: expected metres > 0, got {radius!r}")
    if len(order) == 0:
        return order
    cell = np.floor(xz[order] / (radius / 1.5)).astype(np.int64)
    cell -= cell.min(axis=0)
    key = cell[:, 0] * (cell[:, 1].max() + 1) + cell[:, 1]
    _, first = np.unique(key, return_index=True)  # the first in visiting order of each cell
    cand = order[np.sort(first)]
    pairs = cKDTree(xz[cand]).query_pairs(radius * (1 - 1e-12), output_type="ndarray")
    m = len(cand)
    a = csr_matrix((np.ones(2 * len(pairs), bool), (np.r_[pairs[:, 0], pairs[:, 1]], np.r_[pairs[:, 1], pairs[:, 0]])),
                   shape=(m, m))
    indptr, indices = a.indptr, a.indices
    removed = np.zeros(m, bool)
    keep = []
    for i in range(m):
        if removed[i]:
            continue
        keep.append(i)
        removed[indices[indptr[i]:indptr[i + 1]]] = True
    return cand[np.asarray(keep, np.int64)]


def segment_distances(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """D(p, ab): the distance of each point to its segment (row by row).

    Parameters
    ----------
    p, a, b : (N, D) array_like
        Points and the segments' ends, metres (ground ``(X, Z)`` or 3D).

    Returns
    -------
    (N,) float64
    """
    p, a, b = (np.asarray(x, np.float64) for x in (p, a, b))
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    t = np.einsum("ij,ij->i", p - a, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def edge_variability(points: np.ndarray, i: np.ndarray, j: np.ndarray, animal_length: float, *, tree=None):
    """Eq. 12-13 for segments between world points: Y_m, the highest world point within
    L_a of the segment on the ground, and W, the sum of ``Y_m - Y`` over those points.

    Parameters
    ----------
    points : (N, 3) array_like
        World metres, +Y up.
    i, j : (E,) int array_like
        The segments' ends (indices into ``points``).
    animal_length : float
        L_a, metres.
    tree : scipy.spatial.cKDTree, keyword-only
        A tree of ``points[:, [0, 2]]``.

    Returns
    -------
    w : (E,) float64
        W of Eq. 13, metres.
    y_max : (E,) float64
        Y_m of Eq. 12, metres.
    count : (E,) int64
        How many world points lie within L_a of each segment.
    """
    from scipy.spatial import cKDTree

    la = _check_length(animal_length)
    p = np.asarray(points, np.float64)
    xz = p[:, [0, 2]]
    tree = cKDTree(xz) if tree is None else tree
    i, j = np.asarray(i, np.int64), np.asarray(j, np.int64)
    n_e = len(i)
    w, ym, cnt = np.zeros(n_e), np.full(n_e, -np.inf), np.zeros(n_e, np.int64)
    step = CHUNK // 4
    for start in range(0, n_e, step):
        ii, jj = i[start:start + step], j[start:start + step]
        a, b = xz[ii], xz[jj]
        mid = 0.5 * (a + b)
        reach = 0.5 * float(np.linalg.norm(b - a, axis=1).max(initial=0.0)) + la
        own, idx = _pairs_within(mid, tree, reach)
        near = segment_distances(xz[idx], a[own], b[own]) < la
        own, y = own[near], p[idx[near], 1]
        k = len(ii)
        top = np.full(k, -np.inf)
        np.maximum.at(top, own, y)
        cnt[start:start + k] = np.bincount(own, minlength=k)
        w[start:start + k] = np.bincount(own, weights=top[own] - y, minlength=k)
        ym[start:start + k] = top
    return w, ym, cnt
