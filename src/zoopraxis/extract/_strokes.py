"""User strokes: painting them as labels, what a single click claims, and which box they belong to.

A stroke is a polyline of ``(x, y)`` pixels painted with a brush radius; a stroke of one
point is a dot (a click). Strokes are hard labels. A click on a part of the animal (or of
the background) that the box-only result got wrong means that part, not only the brush's
few pixels: :func:`claim_clicks` grows such a dot into the region around it that is bounded
by the picture's edges and by the box-only result's boundary.

Conventions: ``(x, y)`` float pixels, origin at the centre of the top-left pixel; label
pictures are indexed ``[row, col]``.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
from scipy import ndimage
from skimage.graph import MCP_Geometric

from zoopraxis.errors import ConfigError
from zoopraxis.extract._graphcut import gradient_magnitude

Polyline = Sequence[tuple[float, float]]


def paint(labels: np.ndarray, strokes: Sequence[Polyline], value: int, radius: float,
          offset=(0.0, 0.0), scale: float = 1.0) -> None:
    """Paint ``strokes`` into ``labels`` in place with ``value``.

    A stroke's points are mapped to ``(p - offset) * scale``; the brush radius is scaled too
    (at least one pixel).
    """
    r = max(1, int(round(radius * scale)))
    for line in strokes:
        pts = (np.asarray(line, dtype=np.float64).reshape(-1, 2) - offset) * scale
        pts = np.round(pts).astype(np.int32)
        if len(pts) == 1:
            cv2.circle(labels, tuple(int(v) for v in pts[0]), r, value, -1)
        else:
            cv2.polylines(labels, [pts.reshape(-1, 1, 2)], False, value, thickness=2 * r + 1)


def stroke_mask(shape: tuple[int, int], strokes: Sequence[Polyline], radius: float,
                offset=(0.0, 0.0), scale: float = 1.0) -> np.ndarray:
    """``bool`` mask of ``shape`` covered by the painted ``strokes``."""
    m = np.zeros(shape, np.uint8)
    paint(m, strokes, 1, radius, offset, scale)
    return m.astype(bool)


def edge_cost(img: np.ndarray, strength: float) -> np.ndarray:
    """Per-pixel cost of walking through the picture: ``1 + strength * (g / g90)^2``, with
    ``g`` the colour gradient magnitude (after a 1-pixel Gaussian) and ``g90`` its 90th
    percentile; flat regions cost about 1 a pixel, edges ``1 + strength`` or more."""
    mag = gradient_magnitude(img)
    return 1.0 + strength * (mag / (np.quantile(mag, 0.9) + 1e-9)) ** 2


def geodesic_distance(cost: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """Least accumulated ``cost`` from any ``True`` pixel of ``seeds`` (``inf`` if none)."""
    starts = np.argwhere(seeds)
    if not len(starts):
        return np.full(cost.shape, np.inf)
    dist, _ = MCP_Geometric(cost).find_costs(starts)
    return dist


def claim_clicks(cost: np.ndarray, base: np.ndarray, clicks: Sequence[tuple[float, float]],
                 want_fg: bool, radius: float, shrink: float, *, img: np.ndarray | None = None,
                 tol: float = 0.0, depths: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """The regions single clicks claim, as a ``bool`` mask.

    A click where ``base`` (the box-only result) has the other label corrects a region: it
    claims the pixels within geodesic distance ``R`` of it (``cost`` from
    :func:`edge_cost`, so the claim stops at edges), where ``R`` is ``shrink`` times the
    click's distance to the boundary of ``base`` (at least ``radius``). With ``img`` (the
    picture, same grid) and ``tol > 0`` the claim only walks through pixels whose colour is
    within ``tol`` (Euclidean) of the click's colour (its 3x3 mean): a click on a thin leg
    far from ``base`` otherwise floods the flat background around the leg (DAVIS flamingo).
    A click that agrees with ``base`` claims its brush disc of ``radius``. Clicks are
    ``(x, y)`` in the grid of ``cost``. ``depths``: the Euclidean distance transforms of
    ``base`` and of ``~base``, when already computed.
    """
    h, w = base.shape
    out = np.zeros((h, w), bool)
    if not len(clicks):
        return out
    if depths is None:
        depths = ndimage.distance_transform_edt(base), ndimage.distance_transform_edt(~base)
    depth_in, depth_out = depths
    for x, y in clicks:
        c = int(round(min(max(x, 0), w - 1)))
        r = int(round(min(max(y, 0), h - 1)))
        reach = radius
        if base[r, c] != want_fg:
            reach = max(radius, shrink * (depth_in[r, c] if base[r, c] else depth_out[r, c]))
        k = int(np.ceil(reach))
        r0, r1, c0, c1 = max(0, r - k), min(h, r + k + 1), max(0, c - k), min(w, c + k + 1)
        seeds = np.zeros((r1 - r0, c1 - c0), bool)
        seeds[r - r0, c - c0] = True
        local = cost[r0:r1, c0:c1]
        if img is not None and tol > 0 and reach > radius:
            colours = np.asarray(img[r0:r1, c0:c1], np.float64)
            mean = np.asarray(img[max(0, r - 1) : r + 2, max(0, c - 1) : c + 2], np.float64).reshape(-1, 3).mean(0)
            local = np.where(np.linalg.norm(colours - mean, axis=-1) <= tol, local, np.inf)
        out[r0:r1, c0:c1] |= geodesic_distance(local, seeds) <= reach
    return out


def assign_strokes(boxes, fg=(), bg=()) -> list[tuple[list, list]]:
    """Give each stroke to the box it lies in (the smallest, when boxes overlap).

    Returns ``[(fg_strokes, bg_strokes)]`` per box. Conventions: ``(x, y)`` pixels.

    Parameters
    ----------
    boxes : sequence of (x0, y0, x1, y1)
        Boxes in ``(x, y)`` pixels (origin at the centre of the top-left pixel, y down),
        inclusive on every side.
    fg, bg : sequence of polylines
        Foreground / background strokes, each a sequence of ``(x, y)`` points (one point is
        a dot). A stroke belongs to a box when all of its points lie in it.

    Returns
    -------
    list of (list, list)
        One ``(fg_strokes, bg_strokes)`` pair per box, in the order of ``boxes``; each stroke
        a list of ``(x, y)`` float tuples, in the order given. Ties in area go to the first box.

    Raises
    ------
    ConfigError
        A stroke that lies in no box.
    """
    out = [([], []) for _ in boxes]
    for kind, strokes in ((0, fg), (1, bg)):
        for line in strokes:
            pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
            holders = [
                k for k, (x0, y0, x1, y1) in enumerate(boxes)
                if ((pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)).all()
            ]
            if not holders:
                raise ConfigError(
                    f"{'fg' if kind == 0 else 'bg'} stroke {pts.tolist()}: lies in no box; a stroke "
                    "must lie inside the box of the animal it corrects"
                )
            k = min(holders, key=lambda i: (boxes[i][2] - boxes[i][0]) * (boxes[i][3] - boxes[i][1]))
            out[k][kind].append([tuple(p) for p in pts])
    return out


def touching(change: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """The 8-connected pieces of ``change`` that hold or touch a pixel of ``seeds``, as a
    ``bool`` mask of the same shape.

    The strokes' re-cut of the whole box (``zoopraxis.extract.extract``) changes the box-only
    result here and there; only the pieces of the change that touch a stroke or a click's
    claim are the strokes' doing, the others are the re-cut's colour models drifting
    (``change`` is ``recut ^ box_only``, ``seeds`` the strokes and claims)."""
    lab, n = ndimage.label(change, structure=np.ones((3, 3), bool))
    if n == 0:
        return np.zeros(change.shape, bool)
    keep = np.zeros(n + 1, bool)
    keep[np.unique(lab[ndimage.binary_dilation(seeds, np.ones((3, 3), bool))])] = True
    keep[0] = False
    return keep[lab]
