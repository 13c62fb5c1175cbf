"""Silhouette contours, uniform arc-length resampling, labelled auxiliary contours.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; masks are ``bool`` arrays indexed ``[row, col]``. Outer contours are
oriented clockwise *as seen on screen* (positive shoelace area in these y-down coordinates)
and start at their leftmost point (the topmost of ties).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.errors import ConfigError, MaskError

log = logging.getLogger(__name__)

#: Label of the outer contour's points in a :class:`Shape`.
OUTLINE = "outline"


@dataclass(frozen=True)
class Contour:
    """The outer boundary of a silhouette, resampled uniformly by arc length.

    Attributes
    ----------
    xy : (n, 2) float64
        Points ``(x, y)``, clockwise on screen, starting at the leftmost point.
    area : int
        Pixels of the component that was traced.
    dropped_components : int
        Smaller, separate components of the mask that were left out.
    dropped_area : int
        Their pixels.
    """

    xy: np.ndarray
    area: int
    dropped_components: int = 0
    dropped_area: int = 0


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
    """

    xy: np.ndarray
    labels: np.ndarray
    label_names: tuple[str, ...]
    tangents: np.ndarray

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


def resample_closed(xy: np.ndarray, n: int) -> np.ndarray:
    """Resample a closed polygon to ``n`` points equally spaced by arc length.

    Conventions: ``(x, y)`` float64 points. The first output point is the first input point;
    the closing edge from the last vertex back to the first is part of the curve.
    """
    xy = np.asarray(xy, dtype=np.float64)
    if n < 3:
        raise ConfigError(f"n_points: expected at least 3 points on a contour, got {n}")
    s = _arc_lengths(xy, closed=True)
    if s[-1] <= 0:
        raise MaskError("contour has zero length")
    pts = np.vstack([xy, xy[:1]])
    t = np.arange(n) * (s[-1] / n)
    return np.column_stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])])


def resample_open(xy: np.ndarray, n: int) -> np.ndarray:
    """Resample an open polyline to ``n >= 2`` points equally spaced by arc length, ends kept.

    Conventions: ``(x, y)`` float64 points.
    """
    xy = np.asarray(xy, dtype=np.float64)
    if n < 2:
        raise ConfigError(f"n: expected at least 2 points on a polyline, got {n}")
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


def mask_contour(
    mask: np.ndarray,
    *,
    n_points: int = 100,
    fill_holes: bool = True,
    allow_border: bool = False,
    max_other_fraction: float = 0.25,
    name: str = "mask",
) -> Contour:
    """Trace the outer boundary of a silhouette and resample it uniformly by arc length.

    Conventions: ``mask`` is indexed ``[row, col]``; the contour is ``(x, y)`` float64 pixels,
    clockwise on screen, starting at its leftmost point (the topmost of ties).

    Parameters
    ----------
    mask : (H, W) bool
        ``True`` on the animal.
    n_points : int, keyword-only
        Points on the returned contour.
    fill_holes : bool, keyword-only
        Fill interior holes first (segmentation masks often have dotted holes).
    allow_border : bool, keyword-only
        Accept a silhouette that touches the picture border (it is cut off by the frame, so
        its shape is not the animal's); by default that is an error.
    max_other_fraction : float, keyword-only
        Separate components smaller than this fraction of the largest are dropped (and
        counted in the result); a larger one means the mask holds several animals, an error.
    name : str, keyword-only
        How errors name the mask (for instance its file name).

    Raises
    ------
    MaskError
        Empty mask, a silhouette touching the border, several comparable components.
    """
    mask = _as_mask(mask, name)
    if not mask.any():
        raise MaskError(f"{name}: the mask is empty (no pixel is set)")
    labels, count = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    areas = np.bincount(labels.ravel())[1:]
    order = np.argsort(areas)[::-1]
    keep = order[0] + 1
    others = areas[order[1:]]
    if others.size and others[0] > max_other_fraction * areas[order[0]]:
        raise MaskError(
            f"{name}: the mask has {count} separate components and the second largest "
            f"({others[0]} px) is {others[0] / areas[order[0]]:.0%} of the largest; "
            "expected one animal per mask (split it into one mask per animal)"
        )
    component = labels == keep
    if others.size:
        log.info("%s: kept the largest component (%d px), dropped %d smaller one(s) of %d px in all",
                 name, areas[order[0]], others.size, others.sum())
    if not allow_border and (
        component[0].any() or component[-1].any() or component[:, 0].any() or component[:, -1].any()
    ):
        raise MaskError(
            f"{name}: the silhouette touches the picture border, so the frame cuts its shape; "
            "pad the picture or pass allow_border=True"
        )
    if fill_holes:
        component = ndimage.binary_fill_holes(component)
    img = np.pad(component.astype(np.uint8), 1)
    found, _ = cv2.findContours(img, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not found:
        raise MaskError(f"{name}: no contour could be traced")
    xy = max(found, key=len)[:, 0, :].astype(np.float64) - 1.0  # undo the padding
    if len(xy) < 3:
        raise MaskError(
            f"{name}: the silhouette is too small to trace ({int(areas[keep - 1])} px); "
            "expected a shape at least a few pixels across"
        )
    if _signed_area(xy) < 0:
        xy = xy[::-1]
    xy = resample_closed(xy, n_points)
    start = np.lexsort((xy[:, 1], xy[:, 0]))[0]
    xy = np.roll(xy, -start, axis=0)
    return Contour(
        xy=xy,
        area=int(areas[keep - 1]),
        dropped_components=int(others.size),
        dropped_area=int(others.sum()),
    )


def _tangents(xy: np.ndarray, closed: bool) -> np.ndarray:
    if closed:
        d = np.roll(xy, -1, axis=0) - np.roll(xy, 1, axis=0)
    else:
        d = np.gradient(xy, axis=0)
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
    """
    xy = outline.xy if isinstance(outline, Contour) else np.asarray(outline, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 3:
        raise ConfigError(f"outline: expected (n, 2) points with n >= 3, got shape {xy.shape}")
    parts = [xy]
    labels = [np.zeros(len(xy), dtype=np.intp)]
    tangents = [_tangents(xy, closed=True)]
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
    return Shape(
        xy=np.vstack(parts),
        labels=np.concatenate(labels),
        label_names=tuple(names),
        tangents=np.concatenate(tangents),
    )
