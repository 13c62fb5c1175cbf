"""Snapshot distance (Xu et al. Eq. 1) and one-to-one point correspondences.

Conventions: points are ``(m, 2)`` float64 ``(x, y)`` pixels, y down. Points carry labels
(``"outline"`` or an auxiliary contour's name); matching pairs a point only with points of the
same label, unless the other shape has no point of that label at all.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.shape._context import ShapeContextConfig, shape_context
from zoopraxis.shape._contour import Shape

#: Cost given to a pair of points with different labels in a one-to-one matching.
_FORBIDDEN = 1e6


@dataclass(frozen=True)
class Descriptor:
    """A shape with the shape context histogram of each of its points.

    Attributes
    ----------
    shape : Shape
        The sampled, labelled points.
    histograms : (m, n_bins) float64
        Row ``i`` describes point ``shape.xy[i]``; rows sum to 1.
    """

    shape: Shape
    histograms: np.ndarray

    @property
    def labels(self) -> np.ndarray:
        """``(m,)`` label index of each point (see :attr:`Shape.labels`)."""
        return self.shape.labels

    @property
    def label_names(self) -> tuple[str, ...]:
        """The names of the labels (see :attr:`Shape.label_names`)."""
        return self.shape.label_names


def describe(shape: Shape, *, config: ShapeContextConfig = ShapeContextConfig()) -> Descriptor:
    """Shape context of every point of ``shape`` (outline and auxiliary points together).

    Parameters
    ----------
    shape : Shape
        Labelled ``(x, y)`` float64 pixel points with their tangents.
    config : ShapeContextConfig, keyword-only
        The histogram bins.

    Returns
    -------
    Descriptor
        ``shape`` and one histogram per point.
    """
    return Descriptor(shape, shape_context(shape.xy, config=config, tangents=shape.tangents))


def _allowed(a: Descriptor, b: Descriptor) -> tuple[np.ndarray, np.ndarray] | None:
    """Which pairs (i of a, j of b) may match, for a's points and for b's points.

    A point may match points of its own label; a point whose label the other shape lacks
    may match any point. Returns ``(for_a, for_b)`` boolean (m_a, m_b) arrays, or None when
    neither shape has labels.
    """
    if len(a.label_names) == 1 and len(b.label_names) == 1:
        return None
    na = np.array(a.shape.point_labels(), dtype=object)
    nb = np.array(b.shape.point_labels(), dtype=object)
    same = na[:, None] == nb[None, :]
    return same | ~np.isin(na, nb)[:, None], same | ~np.isin(nb, na)[None, :]


def _euclidean(fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    d2 = (fa * fa).sum(1)[:, None] + (fb * fb).sum(1)[None, :] - 2.0 * fa @ fb.T
    return np.sqrt(np.maximum(d2, 0.0))


def chi2_costs(fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    """Belongie's chi-squared cost of every pair of histograms: ``(n, m)`` from ``(n, bins)``
    and ``(m, bins)`` (0 where both bins are empty)."""
    diff = fa[:, None, :] - fb[None, :, :]
    tot = fa[:, None, :] + fb[None, :, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        q = np.where(tot > 0, diff * diff / tot, 0.0)
    return 0.5 * q.sum(axis=2)


def _hellinger(fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    return _euclidean(np.sqrt(fa), np.sqrt(fb))


_METRICS = {"hellinger": _hellinger, "euclidean": _euclidean, "chi2": chi2_costs}

#: Histogram distance used by default: Euclidean distance of square-root histograms.
DEFAULT_METRIC = "hellinger"


#: Default share of each shape's best-matched points left out of the Eq. 1 means.
DEFAULT_TRIM = 0.3

#: Memory for the minima that one set's distance matrix keeps to compare each pair once.
_MIRROR_BYTES = 2**28


def _trimmed_mean(values: np.ndarray, valid: np.ndarray | None, axis: int, trim: float) -> np.ndarray:
    """Mean along ``axis`` of the valid values, the lowest ``floor(trim * count)`` left out."""
    if valid is None:
        valid = np.ones(values.shape, dtype=bool)
    valid = np.broadcast_to(valid, values.shape)
    ordered = np.sort(np.where(valid, values, np.inf), axis=axis)
    count = valid.sum(axis=axis, keepdims=True)
    cut = np.floor(trim * count).astype(np.intp)
    shape = [1] * values.ndim
    shape[axis] = values.shape[axis]
    rank = np.arange(values.shape[axis]).reshape(shape)
    keep = (rank >= cut) & (rank < count)
    total = np.where(keep, ordered, 0.0).sum(axis=axis)
    return total / np.squeeze(count - cut, axis=axis)


def _check_trim(trim: float) -> float:
    if not 0.0 <= trim < 1.0:
        raise ConfigError(f"trim: expected a fraction in [0, 1), got {trim}")
    return float(trim)


def _check_metric(metric: str) -> str:
    if metric not in _METRICS:
        raise ConfigError(f"metric: expected one of {', '.join(_METRICS)}, got {metric!r}")
    return metric


def _cost(a: Descriptor, b: Descriptor, metric: str) -> np.ndarray:
    return _METRICS[_check_metric(metric)](a.histograms, b.histograms)


def snapshot_distance(
    a: Descriptor, b: Descriptor, *, metric: str = DEFAULT_METRIC, trim: float = DEFAULT_TRIM
) -> float:
    """Symmetric nearest-neighbour shape distance of Xu et al. Eq. 1.

    ``D = mean_i min_j ||f_i - h_j|| + mean_j min_i ||f_i - h_j||`` over the shape context
    histograms ``f`` of ``a`` and ``h`` of ``b``, each minimum over points of the same label.

    Parameters
    ----------
    a, b : Descriptor
        The two shapes.
    metric : {"hellinger", "euclidean", "chi2"}, keyword-only
        Histogram distance ``||f - h||``. ``"euclidean"`` is the paper's literal norm;
        ``"chi2"`` is Belongie et al.'s matching cost; ``"hellinger"`` (the default) is the
        Euclidean distance of the square-root histograms, a close relative of chi-squared
        (both are f-divergences) that can be batched as matrix products. On the DAVIS
        flamingo and elephant it orders the cycle best of the three (``zoopraxis eval order``).
    trim : float, keyword-only
        Share of each shape's points left out of its mean: those with the *smallest* nearest
        costs. ``0`` is the paper's plain mean. Parts that do not move (a bird's body, an
        elephant's back) match well in every pair and only dilute the parts that do; leaving
        out the best-matched 30% (the default) raised the cycle-ordering score on the DAVIS
        flamingo from 0.936 to 0.949 and on the elephant from 0.902 to 0.912 (three seeds of
        40 draws each).

    Returns
    -------
    float
        D >= 0; 0 for identical shapes.

    Raises
    ------
    ConfigError
        An unknown metric or a trim out of range.

    References
    ----------
    Xu et al., "Animating animal motion from still", SIGGRAPH Asia 2008, Eq. 1.
    """
    trim = _check_trim(trim)
    cost = _cost(a, b, metric)
    allowed = _allowed(a, b)
    for_a, for_b = (None, None) if allowed is None else allowed
    rows = (cost if for_a is None else np.where(for_a, cost, np.inf)).min(axis=1)
    cols = (cost if for_b is None else np.where(for_b, cost, np.inf)).min(axis=0)
    return float(_trimmed_mean(rows, None, 0, trim) + _trimmed_mean(cols, None, 0, trim))


def _padded(
    descs: Sequence[Descriptor], dtype, root: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
    names: list[str] = []
    for d in descs:
        for nm in d.label_names:
            if nm not in names:
                names.append(nm)
    m = max(len(d.histograms) for d in descs)
    nb = descs[0].histograms.shape[1]
    feats = np.zeros((len(descs), m, nb), dtype=dtype)
    labels = np.full((len(descs), m), -1, dtype=np.intp)
    for k, d in enumerate(descs):
        if d.histograms.shape[1] != nb:
            raise ConfigError("descriptors: all must use the same shape context bins")
        feats[k, : len(d.histograms)] = np.sqrt(d.histograms) if root else d.histograms
        remap = np.array([names.index(nm) for nm in d.label_names])
        labels[k, : len(d.histograms)] = remap[d.labels]
    return feats, labels, labels >= 0, names


def _root(d2: np.ndarray) -> np.ndarray:
    """Distances from squared distances that round-off may have taken below zero (in place)."""
    np.maximum(d2, 0.0, out=d2)
    return np.sqrt(d2, out=d2)


def distance_matrix(
    descriptors: Sequence[Descriptor],
    targets: Sequence[Descriptor] | None = None,
    *,
    metric: str = DEFAULT_METRIC,
    dtype: type = np.float64,
    max_block_bytes: int = 4 * 2**20,
    trim: float = DEFAULT_TRIM,
) -> np.ndarray:
    """All Eq. 1 distances between ``descriptors`` (and ``targets``, default the same set).

    The ``"hellinger"`` and ``"euclidean"`` metrics are computed for many pairs at once from
    one Gram matrix per block of queries, without a Python loop over pairs or points;
    ``"chi2"`` loops over pairs. For one set (``targets`` None) with more than two blocks,
    each pair is compared once from the third block on and its minima are read from both
    sides, when the matrix product allows it bit for bit (checked on the second block);
    the result is the same matrix to the last bit either way.

    Parameters
    ----------
    descriptors : sequence of Descriptor
        The query shapes (rows).
    targets : sequence of Descriptor, optional
        The shapes compared against (columns); default ``descriptors``.
    metric, trim : keyword-only
        As for :func:`snapshot_distance`.
    dtype : type, keyword-only
        Float type of the batched computation (float32 halves the memory).
    max_block_bytes : int, keyword-only
        Memory for one block of queries (the minima kept for one set add
        ``2 n^2 m`` floats for ``m`` points a shape, when that is at most 256 MiB).

    Returns
    -------
    (n, n_targets) float64
        ``D[k, l] = snapshot_distance(descriptors[k], targets[l])``; symmetric with a zero
        diagonal when ``targets`` is None.

    Raises
    ------
    ConfigError
        No descriptors, an unknown metric or a trim out of range.
    """
    descriptors = list(descriptors)
    same = targets is None
    targets = descriptors if same else list(targets)
    if not descriptors or not targets:
        raise ConfigError("descriptors: expected at least one descriptor")
    trim = _check_trim(trim)
    if _check_metric(metric) == "chi2":
        out = np.array([[snapshot_distance(a, b, metric=metric, trim=trim) for b in targets]
                        for a in descriptors])
        if same:
            np.fill_diagonal(out, 0.0)
        return out
    root = metric == "hellinger"
    fq, lq, vq, names_q = _padded(descriptors, dtype, root)
    ft, lt, vt, names_t = (fq, lq, vq, names_q) if same else _padded(targets, dtype, root)
    if names_t != names_q:  # bring both into one label numbering
        allnames = names_q + [nm for nm in names_t if nm not in names_q]
        lt = np.where(vt, np.array([allnames.index(nm) for nm in names_t])[np.maximum(lt, 0)], -1)
        names = allnames
    else:
        names = names_q
    nq, m, nb = fq.shape
    nt, mt, _ = ft.shape
    labelled = len(names) > 1
    padded = not (vq.all() and vt.all())
    if labelled:
        pres_q = np.zeros((nq, len(names)), bool)
        pres_t = np.zeros((nt, len(names)), bool)
        for k in range(nq):
            pres_q[k, lq[k][vq[k]]] = True
        for k in range(nt):
            pres_t[k, lt[k][vt[k]]] = True
    sq_q = (fq * fq).sum(-1)
    sq_t = (ft * ft).sum(-1)
    flat_t = ft.reshape(nt * mt, nb)
    # 2 f (exact: a power of two) so that the product is 2 <f, h> as it comes, bit for bit
    fq2 = 2.0 * fq

    def minima(k0: int, k1: int, t0: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Row and column minima of queries k0:k1 against targets t0:, and their product."""
        bk, n = k1 - k0, nt - t0
        g2 = fq2[k0:k1].reshape(bk * m, nb) @ flat_t[t0 * mt:].T
        d = sq_q[k0:k1, :, None, None] + sq_t[None, None, t0:, :]
        d -= g2.reshape(bk, m, n, mt)  # the squared distances |f|^2 + |h|^2 - 2 <f, h>; the square
        # roots come after the minima: sqrt(max(x, 0)) is monotone, so it commutes with min
        # exactly, and is then taken of m * nt values instead of m * nt * mt (the same bits)
        row_d = d  # for min over target points j
        col_d = d  # for min over query points i
        if labelled:
            same_lab = lq[k0:k1, :, None, None] == lt[None, None, t0:, :]
            # a query label the target lacks matches anything, and vice versa
            q_lonely = ~np.take_along_axis(
                pres_t[None, t0:, :], np.maximum(lq[k0:k1], 0)[:, None, :], axis=2
            ).transpose(0, 2, 1)[:, :, :, None]
            t_lonely = ~np.take_along_axis(
                pres_q[k0:k1, None, :], np.maximum(lt[t0:], 0)[None, :, :], axis=2
            )[:, None, :, :]
            row_d = np.where(same_lab | q_lonely, d, np.inf)
            col_d = np.where(same_lab | t_lonely, d, np.inf)
        if padded:
            row_d = np.where(vt[None, None, t0:, :], row_d, np.inf)
            col_d = np.where(vq[k0:k1, :, None, None], col_d, np.inf)
        return _root(row_d.min(axis=3)), _root(col_d.min(axis=1)), g2  # (bk, m, n), (bk, n, mt)

    def terms(k0: int, k1: int, row_min: np.ndarray, col_min: np.ndarray) -> np.ndarray:
        return (_trimmed_mean(row_min, vq[k0:k1, :, None] if padded else None, 1, trim)
                + _trimmed_mean(col_min, vt[None, :, :] if padded else None, 2, trim))

    out = np.empty((nq, nt), dtype=np.float64)
    block = max(1, int(max_block_bytes // (m * nt * mt * np.dtype(dtype).itemsize * 3)))
    blocks = [(k0, min(nq, k0 + block)) for k0 in range(0, nq, block)]
    # One set: the pairs of a block with the blocks before it are those blocks' pairs seen
    # from the other side, so from the third block on only the targets from the block's own
    # first snapshot are compared, and the minima of the rest are the earlier blocks' column
    # and row minima, transposed. That gives the same bits as comparing every pair only if
    # the matrix product is the same bits whichever side a point is on and wherever its
    # block starts (it is, on this machine's OpenBLAS): the second block, compared with
    # every target, checks it against the first and against its own half product, and
    # every block is compared in full if it fails.
    mirror = same and len(blocks) > 2 and 2 * nq * nt * m * np.dtype(dtype).itemsize <= _MIRROR_BYTES
    if not mirror:
        for k0, k1 in blocks:
            row_min, col_min, _ = minima(k0, k1, 0)
            out[k0:k1] = terms(k0, k1, row_min, col_min)
    else:
        rows = np.empty((nq, m, nt), dtype=fq.dtype)  # rows[k, i, l]: min over l's points j
        cols = np.empty((nq, nt, mt), dtype=fq.dtype)  # cols[k, l, j]: min over k's points i
        (a0, a1), (b0, b1) = blocks[0], blocks[1]
        for index, (k0, k1) in enumerate(blocks):
            t0 = k0 if index >= 2 and mirror else 0
            row_min, col_min, g2 = minima(k0, k1, t0)
            if index == 0:
                first = g2[:, b0 * mt : b1 * mt]  # block 0 against block 1's targets
            elif index == 1:
                half = fq2[k0:k1].reshape(-1, nb) @ flat_t[k0 * mt:].T
                mirror = bool(np.array_equal(g2[:, k0 * mt:], half) and np.array_equal(g2[:, : a1 * mt], first.T))
                del first, half
            rows[k0:k1, :, t0:] = row_min
            cols[k0:k1, t0:] = col_min
            if t0:
                rows[k0:k1, :, :t0] = cols[:t0, k0:k1].transpose(1, 2, 0)
                cols[k0:k1, :t0] = rows[:t0, :, k0:k1].transpose(2, 0, 1)
            out[k0:k1] = terms(k0, k1, rows[k0:k1], cols[k0:k1])
    if same:
        out = 0.5 * (out + out.T)  # exact in theory; removes float round-off asymmetry
        np.fill_diagonal(out, 0.0)
    return out


@dataclass(frozen=True)
class Correspondence:
    """One-to-one pairs of points between two shapes.

    Attributes
    ----------
    index_a, index_b : (k,) intp
        ``a.shape.xy[index_a[i]]`` corresponds to ``b.shape.xy[index_b[i]]``; sorted by
        ``index_a``.
    cost : (k,) float64
        Chi-squared histogram cost of each pair.
    """

    index_a: np.ndarray
    index_b: np.ndarray
    cost: np.ndarray

    @property
    def mean_cost(self) -> float:
        """Mean pair cost: the one-to-one matching cost of the two shapes."""
        return float(self.cost.mean())


def _cyclic_shift(cost: np.ndarray) -> int:
    n = cost.shape[0]
    idx = (np.arange(n)[:, None] + np.arange(n)[None, :]) % n
    return int(np.argmin(cost[np.arange(n)[:, None], idx].sum(axis=0)))


def _ordered_pairs(cost: np.ndarray, shift: int, band: int) -> np.ndarray:
    """For each outline point of a, a point of b such that the pairs keep contour order (a
    monotone alignment, dynamic time warping, of b rolled by ``shift`` against a, within
    ``band`` points of the diagonal) and the summed cost is least; returns b's indices."""
    n = cost.shape[0]
    c = cost[:, (np.arange(n) + shift) % n]
    acc = np.full((n, n), np.inf)
    move = np.zeros((n, n), np.int8)  # 0 diagonal, 1 from above (a advances), 2 from the left
    acc[0, 0] = c[0, 0]
    for i in range(n):
        for j in range(max(0, i - band), min(n, i + band + 1)):
            if i == 0 and j == 0:
                continue
            best, how = np.inf, 0
            if i and j and acc[i - 1, j - 1] < best:
                best, how = acc[i - 1, j - 1], 0
            if i and acc[i - 1, j] < best:
                best, how = acc[i - 1, j], 1
            if j and acc[i, j - 1] < best:
                best, how = acc[i, j - 1], 2
            acc[i, j] = best + c[i, j]
            move[i, j] = how
    pick = np.full(n, -1)
    i, j = n - 1, n - 1
    while True:
        if pick[i] < 0 or c[i, j] < c[i, pick[i]]:
            pick[i] = j
        if i == 0 and j == 0:
            break
        how = move[i, j]
        i, j = (i - 1, j - 1) if how == 0 else (i - 1, j) if how == 1 else (i, j - 1)
    return (pick + shift) % n


#: Cost added to a pair of outline points on pieces that were paired with other pieces.
_OTHER_PIECE = 10.0
#: Pieces whose centres (relative to their silhouette's box) lie farther apart are not paired.
_PIECE_REACH = 0.35


def piece_pairs(a: Shape, b: Shape) -> list[tuple[int, int]]:
    """Which outline pieces of two silhouettes are the same part of the animal (an animal
    behind a post in two snapshots: its head and its body on either side).

    Each piece is placed by the centre of its outline points in its silhouette's box (0 to 1
    across each side); pieces are paired by least total distance (an assignment), and a pair
    farther apart than ``_PIECE_REACH`` is not kept. One piece each: ``[(0, 0)]``.
    """
    def centres(s: Shape) -> np.ndarray:
        on = s.labels == 0
        xy, piece = s.xy[on], s.pieces[on]
        lo, size = xy.min(0), np.maximum(np.ptp(xy, axis=0), 1e-9)
        return np.array([(xy[piece == k].mean(0) - lo) / size for k in range(piece.max() + 1)])

    ca, cb = centres(a), centres(b)
    if len(ca) == 1 and len(cb) == 1:
        return [(0, 0)]
    from scipy.optimize import linear_sum_assignment  # here: SciPy's import is the command line's start-up

    d = np.linalg.norm(ca[:, None, :] - cb[None, :, :], axis=2)
    ia, ib = linear_sum_assignment(d)
    return [(int(i), int(j)) for i, j in zip(ia, ib) if d[i, j] <= _PIECE_REACH]


def _piece_cost(a: Shape, b: Shape, na: int, nb: int) -> np.ndarray | None:
    """``(na, nb)`` extra cost of pairing outline points across pieces that were paired
    with other pieces (:func:`piece_pairs`); None for one piece each."""
    if a.pieces[:na].max() == 0 and b.pieces[:nb].max() == 0:
        return None
    pairs = piece_pairs(a, b)
    partner_a = np.full(a.pieces[:na].max() + 1, -1)
    partner_b = np.full(b.pieces[:nb].max() + 1, -1)
    for i, j in pairs:
        partner_a[i], partner_b[j] = j, i
    pa, pb = a.pieces[:na], b.pieces[:nb]
    known = (partner_a[pa] >= 0)[:, None] | (partner_b[pb] >= 0)[None, :]
    same = partner_a[pa][:, None] == pb[None, :]
    return np.where(known & ~same, _OTHER_PIECE, 0.0)


def correspondences(
    a: Descriptor, b: Descriptor, *, pairing: str = "assignment"
) -> Correspondence:
    """One-to-one correspondences between the points of two shapes.

    Conventions: indices into ``a.shape.xy`` and ``b.shape.xy`` (``(x, y)`` pixels).

    Parameters
    ----------
    a, b : Descriptor
        The two shapes.
    pairing : {"assignment", "cyclic", "ordered"}, keyword-only
        ``"assignment"``: the optimal bipartite matching of the chi-squared cost
        (``scipy.optimize.linear_sum_assignment``), points paired only within a label.
        ``"cyclic"``: outline points keep their contour order (the best cyclic shift of b's
        outline against a's, both having the same number of points), which morphing needs;
        auxiliary points are matched by assignment within their label.
        ``"ordered"``: like ``"cyclic"``, then each stretch of the outline may slide along
        the other (a monotone alignment within an eighth of the outline of the shift), so a
        leg can pair with a longer or shorter leg; one b point per a point, in order.
        Outlines in pieces (an animal behind a post) pair each piece with its counterpart
        (:func:`piece_pairs`) wherever contour order allows.

    Returns
    -------
    Correspondence
        Index pairs sorted by the index into ``a``, with their matching costs.

    Raises
    ------
    ConfigError
        An unknown ``pairing``, or outlines of different lengths for ``"cyclic"`` and
        ``"ordered"``.

    References
    ----------
    Belongie et al. 2002, section 3.2 (bipartite matching of shape contexts).
    """
    from scipy.optimize import linear_sum_assignment

    cost = chi2_costs(a.histograms, b.histograms)
    allowed = _allowed(a, b)
    if allowed is not None:
        cost = np.where(allowed[0] | allowed[1], cost, _FORBIDDEN)
    if pairing == "assignment":
        ia, ib = linear_sum_assignment(cost)
    elif pairing in ("cyclic", "ordered"):
        na, nb = a.shape.n_outline, b.shape.n_outline
        if na != nb:
            raise ConfigError(
                f"pairing={pairing!r}: both outlines need the same number of points, got {na} and {nb}"
            )
        outline = cost[:na, :nb]
        extra = _piece_cost(a.shape, b.shape, na, nb)
        if extra is not None:  # pieces of the outline pair with their own counterparts
            outline = outline + extra
        s = _cyclic_shift(outline)
        ia = np.arange(na)
        ib = (ia + s) % na if pairing == "cyclic" else _ordered_pairs(outline, s, max(1, na // 8))
        if len(a.histograms) > na and len(b.histograms) > nb:
            xa, xb = linear_sum_assignment(cost[na:, nb:])
            ia = np.concatenate([ia, xa + na])
            ib = np.concatenate([ib, xb + nb])
    else:
        raise ConfigError(f"pairing: expected 'assignment', 'cyclic' or 'ordered', got {pairing!r}")
    pair_cost = cost[ia, ib]
    keep = pair_cost < _FORBIDDEN
    order = np.argsort(ia[keep], kind="stable")
    return Correspondence(
        index_a=ia[keep][order].astype(np.intp),
        index_b=ib[keep][order].astype(np.intp),
        cost=pair_cost[keep][order],
    )
