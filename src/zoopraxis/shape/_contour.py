"""Silhouette contours, uniform arc-length resampling, labelled auxiliary contours.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; masks are ``bool`` arrays indexed ``[row, col]``. Outer contours are
oriented clockwise *as seen on screen* (positive shoelace area in these y-down coordinates)
and start at their leftmost point (the topmost of ties).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io._masks import fill_holes as _fill_holes
from zoopraxis.io._masks import label_pieces

#: Label of the outer contour's points in a :class:`Shape`.
OUTLINE = "outline"


#: Pieces smaller than this many pixels, or than ``SPECK_FRACTION`` of the largest piece,
#: are specks (segmentation noise, a hair's tip): they are dropped, and counted.
SPECK_PIXELS = 20
SPECK_FRACTION = 0.005
#: Two pieces look like two animals when the smaller has at least this share of the
#: larger's area and lies farther from it than ``APART`` times its own equivalent diameter.
SIMILAR_AREA = 1 / 3
APART = 1.0
#: Default share of the outline's length that may lie on the picture's edge.
MAX_BORDER = 0.25


@dataclass(frozen=True)
class Contour:
    """The outline of a silhouette of one or more pieces, resampled uniformly by arc length.

    An animal seen behind a post, a rope or a branch is cut into pieces; its outline is every
    piece's outer boundary, joined into one closed sequence: each further piece is spliced
    into the outline at the point nearest to it (a keyhole, of zero length: no point is put
    on it), so the points go round the first piece, round the second from its nearest point
    and back, and on. Points are shared out in proportion to each piece's outline length.
    Where the silhouette runs along the picture's edge (a tail cut off by the frame) that run
    of the outline is, with ``border="omit"``, likewise given no points: it is the frame's
    shape, not the animal's.

    Conventions: ``(x, y)`` float64 pixels, origin at the centre of the top-left pixel;
    every piece is traced clockwise on screen; the sequence starts at its leftmost point
    (the topmost of ties).

    Attributes
    ----------
    xy : (n, 2) float64
        The points, in outline order.
    area : int
        Pixels of the pieces kept (their holes filled when ``fill_holes``).
    piece : (n,) intp
        The piece each point lies on, 0 the largest.
    pieces : int
        Pieces kept.
    dropped_components : int
        Specks left out (see ``SPECK_PIXELS``, ``SPECK_FRACTION``).
    dropped_area : int
        Their pixels.
    border_fraction : float
        Share of the traced outline's length that lies on the picture's edge.
    border_omitted : bool
        Whether that run was given no points.
    """

    xy: np.ndarray
    area: int
    piece: np.ndarray | None = None
    pieces: int = 1
    dropped_components: int = 0
    dropped_area: int = 0
    border_fraction: float = 0.0
    border_omitted: bool = False

    def __post_init__(self) -> None:
        if self.piece is None:
            object.__setattr__(self, "piece", np.zeros(len(self.xy), dtype=np.intp))

    def note(self) -> str | None:
        """One line on what was done to the silhouette (pieces joined, specks dropped, the
        picture's edge left out), or None when it was one clean piece."""
        said = []
        if self.pieces > 1:
            said.append(f"{self.pieces} pieces joined into one outline")
        if self.dropped_components:
            said.append(f"{self.dropped_components} speck(s) of {self.dropped_area} px dropped")
        if self.border_fraction > 0:
            said.append(f"{self.border_fraction:.0%} of the outline on the picture's edge"
                        + (" left out" if self.border_omitted else " kept"))
        return "; ".join(said) or None


@dataclass(frozen=True)
class AuxiliaryContour:
    """A labelled polyline drawn inside a silhouette (paper Fig. 5), e.g. ``"left legs"``.

    Matching pairs points only with points of the same label, so two shapes whose outlines
    look alike but whose left and right legs are swapped are told apart.

    Attributes
    ----------
    label : str
        Any name but ``"outline"``; the same name on two snapshots means the same body part.
    xy : (k, 2) float64
        Polyline vertices ``(x, y)`` in the snapshot's pixel coordinates, k >= 2.
    """

    label: str
    xy: np.ndarray

    def __post_init__(self) -> None:
        xy = np.asarray(self.xy, dtype=np.float64)
        if not isinstance(self.label, str) or not self.label or self.label == OUTLINE:
            raise ConfigError(
                f"auxiliary contour label: expected a non-empty name other than {OUTLINE!r}, "
                f"got {self.label!r}"
            )
        if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 2 or not np.isfinite(xy).all():
            raise ConfigError(
                f"auxiliary contour {self.label!r}: expected (k, 2) finite (x, y) points with "
                f"k >= 2, got shape {xy.shape}"
            )
        object.__setattr__(self, "xy", xy)


@dataclass(frozen=True)
class Shape:
    """Sampled points of one snapshot with a label for each point.

    Attributes
    ----------
    xy : (m, 2) float64
        ``(x, y)`` points: the outline first, then each auxiliary contour.
    labels : (m,) int
        Index into ``label_names`` for every point.
    label_names : tuple of str
        ``label_names[0] == "outline"``.
    tangents : (m,) float64
        Tangent direction of the curve at each point, radians, ``atan2(dy, dx)``.
    pieces : (m,) intp, optional
        The silhouette piece each outline point lies on (:attr:`Contour.piece`), -1 for
        auxiliary points; default all 0 (one piece).
    """

    xy: np.ndarray
    labels: np.ndarray
    label_names: tuple[str, ...]
    tangents: np.ndarray
    pieces: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.pieces is None:
            object.__setattr__(self, "pieces", np.where(np.asarray(self.labels) == 0, 0, -1).astype(np.intp))

    @property
    def n_outline(self) -> int:
        """Number of outline points (they come first in ``xy``)."""
        return int(np.count_nonzero(self.labels == 0))

    def point_labels(self) -> list[str]:
        """The label name of every point."""
        return [self.label_names[i] for i in self.labels]


def _arc_lengths(xy: np.ndarray, closed: bool) -> np.ndarray:
    pts = np.vstack([xy, xy[:1]]) if closed else xy
    seg = np.hypot(*np.diff(pts, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)])


def resample_closed(xy: np.ndarray, n_points: int) -> np.ndarray:
    """Resample a closed polygon to ``n_points`` points equally spaced by arc length.

    The first output point is the first input point; the closing edge from the last vertex
    back to the first is part of the curve.

    Parameters
    ----------
    xy : (M, 2) float64
        ``(x, y)`` pixel vertices of the polygon.
    n_points : int
        Points wanted, >= 3.

    Returns
    -------
    (n_points, 2) float64
        ``(x, y)`` pixels.

    Raises
    ------
    ConfigError
        Fewer than 3 points wanted.
    MaskError
        A polygon of zero length.

    Examples
    --------
    >>> resample_closed(np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]), 8)[:3]
    array([[0., 0.],
           [2., 0.],
           [4., 0.]])
    """
    xy = np.asarray(xy, dtype=np.float64)
    n = n_points
    if n < 3:
        raise ConfigError(f"n_points: expected at least 3 points on a contour, got {n}")
    s = _arc_lengths(xy, closed=True)
    if s[-1] <= 0:
        raise MaskError("contour has zero length")
    pts = np.vstack([xy, xy[:1]])
    t = np.arange(n) * (s[-1] / n)
    return np.column_stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])])


def resample_open(xy: np.ndarray, n_points: int) -> np.ndarray:
    """Resample an open polyline to ``n_points >= 2`` points equally spaced by arc length, ends
    kept.

    Parameters
    ----------
    xy, n_points
        As for :func:`resample_closed` (the vertices of a polyline; ``n_points >= 2``).

    Returns
    -------
    (n_points, 2) float64
        ``(x, y)`` pixels, ``xy[0]`` first and ``xy[-1]`` last.

    Raises
    ------
    ConfigError
        Fewer than 2 points wanted, or a polyline of zero length.
    """
    xy = np.asarray(xy, dtype=np.float64)
    n = n_points
    if n < 2:
        raise ConfigError(f"n_points: expected at least 2 points on a polyline, got {n}")
    s = _arc_lengths(xy, closed=False)
    if s[-1] <= 0:
        raise ConfigError("polyline has zero length")
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, xy[:, 0]), np.interp(t, s, xy[:, 1])])


def _signed_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _as_mask(mask: np.ndarray, name: str) -> np.ndarray:
    mask = np.asarray(mask)
    if mask.ndim != 2:
        raise MaskError(f"{name}: expected a 2-D mask, got an array of shape {mask.shape}")
    if mask.dtype != bool:
        if not np.isin(mask, (0, 1)).all():
            raise MaskError(f"{name}: expected a bool or 0/1 mask, got values outside {{0, 1}}")
        mask = mask.astype(bool)
    return mask


def _pieces(mask: np.ndarray, name: str, one_animal: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Labels of the mask's 8-connected pieces, the areas of those kept (largest first) and
    of the specks dropped; refuses pieces that look like two animals unless ``one_animal``."""
    labels, count = label_pieces(mask, connectivity=8)
    areas = np.bincount(labels.ravel())[1:]
    order = np.argsort(areas, kind="stable")[::-1]
    largest = areas[order[0]]
    speck = areas[order] < max(SPECK_PIXELS, SPECK_FRACTION * largest)
    speck[0] = False
    kept, specks = order[~speck], order[speck]
    if not one_animal and len(kept) > 1:
        for k, lab in enumerate(kept[1:], start=1):
            if areas[lab] < SIMILAR_AREA * largest:
                break  # sorted by area: the rest are smaller still
            from scipy import ndimage  # here only: two large pieces are rare, SciPy's import is not cheap

            larger = np.isin(labels, kept[:k] + 1)
            gap = float(ndimage.distance_transform_edt(~larger)[labels == lab + 1].min()) - 1.0
            diameter = 2.0 * np.sqrt(areas[lab] / np.pi)
            if gap > APART * diameter:
                raise MaskError(
                    f"{name}: two pieces of similar size lie far apart ({areas[order[0]]} and {areas[lab]} px, "
                    f"{gap:.0f} px between them), which looks like two animals; split it into one mask per "
                    "animal, or take it as one animal with --one-animal (project.json: \"one_animal\": true "
                    "on the snapshot)"
                )
    relabel = np.zeros(count + 1, dtype=np.intp)
    relabel[kept + 1] = np.arange(1, len(kept) + 1)
    return relabel[labels], areas[kept], areas[specks]


def _on_edge(xy: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Per segment ``i -> i + 1`` of a closed pixel contour: does it run along one edge of
    a picture of ``shape`` (rows, cols)?"""
    h, w = shape
    a, b = xy, np.roll(xy, -1, axis=0)
    return (((a[:, 0] == 0) & (b[:, 0] == 0)) | ((a[:, 0] == w - 1) & (b[:, 0] == w - 1))
            | ((a[:, 1] == 0) & (b[:, 1] == 0)) | ((a[:, 1] == h - 1) & (b[:, 1] == h - 1)))


def _splice(loops: list[np.ndarray], weights: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One closed sequence through every loop: each further loop (nearest first) is spliced
    in at the point of the sequence nearest to it, entered and left there by segments of
    weight 0. Returns the vertices, the weight of each segment ``i -> i + 1`` and each
    vertex's loop.

    The splices are the edges of the loops' minimum spanning tree (by gap), and the result
    is the boundary walk of the loops joined by them, so the same pieces give the same
    cyclic sequence whichever loop comes first. Where many pairs of points are nearly as
    near (two straight edges of a post), the splice is the pair nearest to the midpoint of
    the two loops' centres, not whichever pair the trace met first."""
    from scipy.spatial import cKDTree

    xy, wt = loops[0], weights[0]
    owner = np.zeros(len(xy), dtype=np.intp)
    centre = [loop.mean(axis=0) for loop in loops]
    todo = list(range(1, len(loops)))
    while todo:
        tree = cKDTree(xy)
        gaps = [tree.query(loops[k])[0].min() for k in todo]
        k = todo.pop(int(np.argmin(gaps)))
        d, near = tree.query(loops[k])
        ties = np.flatnonzero(d <= d.min() + 1.5)
        middle = (centre[k] + np.array([centre[o] for o in owner[near[ties]]])) / 2
        off = np.linalg.norm((loops[k][ties] + xy[near[ties]]) / 2 - middle, axis=1)
        j = int(ties[np.argmin(off)])
        i = int(near[j])
        ring = np.roll(loops[k], -j, axis=0)
        ring_wt = np.roll(weights[k], -j)
        # ... xy[i] -> ring[0] ... ring[-1] -> ring[0] -> xy[i] (a copy) -> xy[i + 1] ...
        xy = np.vstack([xy[: i + 1], ring, ring[:1], xy[i : i + 1], xy[i + 1 :]])
        wt = np.concatenate([wt[:i], [0.0], ring_wt, [0.0], wt[i:]])
        owner = np.concatenate([owner[: i + 1], np.full(len(ring) + 1, k), owner[i : i + 1], owner[i + 1 :]])
    return xy, wt, owner


def _resample_weighted(xy: np.ndarray, weight: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` points equally spaced along a closed polygon whose segment ``i -> i + 1`` counts
    ``weight[i]`` times its length (0: no point falls on it); returns the points and the
    segment each lies on."""
    nxt = np.roll(xy, -1, axis=0)
    length = np.hypot(*(nxt - xy).T) * weight
    s = np.concatenate([[0.0], np.cumsum(length)])
    if s[-1] <= 0:
        raise MaskError("contour has zero length")
    t = np.arange(n) * (s[-1] / n)
    seg = np.clip(np.searchsorted(s, t, side="right") - 1, 0, len(xy) - 1)
    while True:  # a point at the end of a segment belongs to the next one of positive length
        stuck = length[seg] <= 0
        if not stuck.any():
            break
        seg[stuck] = (seg[stuck] + 1) % len(xy)
    f = np.clip((t - s[seg]) / length[seg], 0.0, 1.0)[:, None]
    return (1 - f) * xy[seg] + f * nxt[seg], seg


def mask_contour(
    mask: np.ndarray,
    *,
    n_points: int = 100,
    fill_holes: bool = True,
    border: str = "omit",
    max_border: float | None = None,
    one_animal: bool = False,
    pieces: str = "all",
    name: str = "mask",
) -> Contour:
    """Trace the outline of a silhouette (every piece of it) and resample it by arc length.

    Conventions: ``mask`` is indexed ``[row, col]``; the contour is ``(x, y)`` float64 pixels,
    each piece clockwise on screen, starting at the leftmost point (the topmost of ties).
    See :class:`Contour` for how pieces are joined and the picture's edge is left out.

    Parameters
    ----------
    mask : (H, W) bool
        ``True`` on the animal, indexed ``[row, col]``.
    n_points : int, keyword-only
        Points on the returned contour, shared out between the pieces by outline length.
    fill_holes : bool, keyword-only
        Fill interior holes first (segmentation masks often have dotted holes).
    border : {"omit", "keep"}, keyword-only
        ``"omit"``: where the silhouette runs along the picture's edge (the frame cuts the
        animal off), that run of the outline gets no points, and a silhouette with more than
        ``max_border`` of its outline there is refused. ``"keep"``: the edge is outline like
        any other (a cut-out cropped to its silhouette, a mask to be warped whole).
    max_border : float, keyword-only
        With ``border="omit"``, the largest share of the outline's length that may lie on the
        picture's edge; None: ``MAX_BORDER``.
    one_animal : bool, keyword-only
        Take every piece as part of one animal, even two large pieces far apart (which are
        otherwise refused as two animals in one mask).
    pieces : {"all", "largest"}, keyword-only
        ``"largest"`` traces the largest piece alone (the others count as dropped).
    name : str, keyword-only
        How errors name the mask (for instance its file name).

    Returns
    -------
    Contour
        ``n_points`` outline points, ``(x, y)`` float64 pixels (the pixel ``[r, c]`` is the
        point ``(c, r)``), with what was dropped or left out.

    Raises
    ------
    MaskError
        An empty mask, pieces that look like two animals, too much of the outline on the
        picture's edge.
    ConfigError
        A setting out of range.
    """
    mask = _as_mask(mask, name)
    if border not in ("omit", "keep"):
        raise ConfigError(f"border: expected 'omit' or 'keep', got {border!r}")
    if pieces not in ("all", "largest"):
        raise ConfigError(f"pieces: expected 'all' or 'largest', got {pieces!r}")
    max_border = MAX_BORDER if max_border is None else float(max_border)
    if not 0 <= max_border <= 1:
        raise ConfigError(f"max_border: expected a share in [0, 1], got {max_border}")
    if not mask.any():
        raise MaskError(f"{name}: the mask is empty (no pixel is set)")
    if fill_holes:  # first, so a piece inside another's hole is part of it
        mask = _fill_holes(mask)
    labels, kept, specks = _pieces(mask, name, one_animal or pieces == "largest")
    if pieces == "largest":
        specks = np.concatenate([kept[1:], specks])
        kept = kept[:1]
        labels = np.where(labels == 1, 1, 0)
    shape = mask.shape
    loops, weights, on_edge = [], [], 0.0
    total = 0.0
    for k in range(1, len(kept) + 1):
        found, _ = cv2.findContours(np.pad((labels == k).astype(np.uint8), 1), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        if not found:
            continue
        xy = max(found, key=len)[:, 0, :].astype(np.float64) - 1.0  # undo the padding
        if len(xy) < 3:
            if k == 1:
                raise MaskError(f"{name}: the silhouette is too small to trace ({int(kept[0])} px); "
                                "expected a shape at least a few pixels across")
            continue
        if _signed_area(xy) < 0:
            xy = xy[::-1]
        seg = np.hypot(*(np.roll(xy, -1, axis=0) - xy).T)
        edge = _on_edge(xy, shape)
        on_edge += float(seg[edge].sum())
        total += float(seg.sum())
        w = np.ones(len(xy))
        if border == "omit":
            w[edge] = 0.0
        loops.append(xy)
        weights.append(w)
    fraction = on_edge / total if total > 0 else 0.0
    if border == "omit" and fraction > max_border:
        raise MaskError(
            f"{name}: {fraction:.0%} of the silhouette's outline lies on the picture's edge, so the frame "
            f"cuts off much of the animal; at most {max_border:.0%} is accepted (raise it with --max-border)"
        )
    if len(loops) == 1 and not (border == "omit" and on_edge > 0):
        xy = resample_closed(loops[0], n_points)
        owner = np.zeros(n_points, dtype=np.intp)
    else:
        joined, wt, vertex_owner = _splice(loops, weights)
        xy, seg = _resample_weighted(joined, wt, n_points)
        owner = vertex_owner[seg]
    start = np.lexsort((xy[:, 1], xy[:, 0]))[0]
    return Contour(
        xy=np.roll(xy, -start, axis=0),
        area=int(kept.sum()),
        piece=np.roll(owner, -start).astype(np.intp),
        pieces=len(loops),
        dropped_components=int(len(specks)),
        dropped_area=int(specks.sum()),
        border_fraction=fraction,
        border_omitted=border == "omit" and on_edge > 0,
    )


def _tangents(xy: np.ndarray, closed: bool) -> np.ndarray:
    if closed:
        d = np.roll(xy, -1, axis=0) - np.roll(xy, 1, axis=0)
    else:
        d = np.gradient(xy, axis=0)
    return np.arctan2(d[:, 1], d[:, 0])


def _outline_tangents(xy: np.ndarray, piece: np.ndarray) -> np.ndarray:
    """Tangents of a closed outline of pieces: at a piece's first and last point the
    difference is taken within the piece, not across the splice to the next."""
    i = np.arange(len(xy))
    prev, nxt = np.roll(i, 1), np.roll(i, -1)
    prev = np.where(piece[prev] == piece, prev, i)
    nxt = np.where(piece[nxt] == piece, nxt, i)
    d = xy[nxt] - xy[prev]
    return np.arctan2(d[:, 1], d[:, 0])


def build_shape(
    outline: np.ndarray | Contour,
    auxiliary: tuple[AuxiliaryContour, ...] | list[AuxiliaryContour] = (),
    *,
    spacing: float | None = None,
) -> Shape:
    """Combine an outline and labelled auxiliary contours into one :class:`Shape`.

    Conventions: ``(x, y)`` float64 pixels.

    Parameters
    ----------
    outline : (n, 2) float64 or Contour
        Closed outer contour, already resampled.
    auxiliary : sequence of AuxiliaryContour
        Polylines drawn inside the silhouette; several may share a label.
    spacing : float, keyword-only
        Arc-length spacing of the points put on the auxiliary contours; by default the mean
        spacing of the outline. Each auxiliary contour gets at least 2 points.

    Returns
    -------
    Shape
        The outline points first, then each auxiliary contour's, labelled.
    """
    xy = outline.xy if isinstance(outline, Contour) else np.asarray(outline, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 3:
        raise ConfigError(f"outline: expected (n, 2) points with n >= 3, got shape {xy.shape}")
    pieces = [outline.piece if isinstance(outline, Contour) else np.zeros(len(xy), dtype=np.intp)]
    parts = [xy]
    labels = [np.zeros(len(xy), dtype=np.intp)]
    tangents = [_outline_tangents(xy, pieces[0])]
    names = [OUTLINE]
    if spacing is None:
        spacing = _arc_lengths(xy, closed=True)[-1] / len(xy)
    for aux in auxiliary:
        if aux.label not in names:
            names.append(aux.label)
        length = _arc_lengths(aux.xy, closed=False)[-1]
        k = max(2, int(round(length / spacing)) + 1)
        pts = resample_open(aux.xy, k)
        parts.append(pts)
        labels.append(np.full(k, names.index(aux.label), dtype=np.intp))
        tangents.append(_tangents(pts, closed=False))
        pieces.append(np.full(k, -1, dtype=np.intp))
    return Shape(
        xy=np.vstack(parts),
        labels=np.concatenate(labels),
        label_names=tuple(names),
        tangents=np.concatenate(tangents),
        pieces=np.concatenate(pieces),
    )
