"""Appearance consistency (Xu et al. section 4.3): regions marked on the reference snapshot
warped by thin-plate splines into every other snapshot and blended in with a feathered seam.

Each individual has its own markings; where the reference's would show through the motion
(parts that deform little and are rarely hidden), the user marks them, possibly as several
disjoint regions. The warp from the reference to snapshot ``k`` is decided by their
corresponding outline points; the region lands where the same part of ``k`` is, and a
Gaussian-feathered weight hides the seam. The silhouette (alpha) of ``k`` is kept.

Conventions: pictures are RGBA ``uint8`` ``(H, W, 4)`` indexed ``[row, col]``, all on one
canvas; points and polygon vertices are ``(x, y)`` float64 pixels of that canvas.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from zoopraxis.warp import spline_maps, warp_picture


def region_mask(shape: tuple[int, int], polygons: Sequence[np.ndarray]) -> np.ndarray:
    """``float32`` mask ``(rows, cols)``: 1 inside any polygon, antialiased at the edges.

    Conventions: the mask is indexed ``[row, col]``; polygon vertices are ``(x, y)`` float64
    pixels (origin at the centre of the top-left pixel), filled at 1/16-pixel precision.

    Parameters
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the mask.
    polygons : sequence of (k, 2) array_like
        Vertices ``(x, y)`` of each polygon; they may overlap or lie partly outside.

    Returns
    -------
    (rows, cols) float32
        In [0, 1]; 0 everywhere for no polygons.
    """
    scale = 16  # cv2.fillPoly's sub-pixel precision: 4 fractional bits
    out = np.zeros(shape, np.uint8)
    for poly in polygons:
        pts = np.round(np.asarray(poly, dtype=np.float64) * scale).astype(np.int32)
        cv2.fillPoly(out, [pts], 255, lineType=cv2.LINE_AA, shift=4)
    return out.astype(np.float32) / 255.0


def transfer(reference: np.ndarray, target: np.ndarray, region: np.ndarray, ref_points: np.ndarray,
             target_points: np.ndarray, *, feather: float = 4.0, smoothing: float = 10.0,
             step: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Blend the reference's region into ``target``.

    Parameters
    ----------
    reference, target : (H, W, 4) uint8
        The two snapshots on one canvas.
    region : (H, W) float
        The marked region on the reference (1 inside).
    ref_points, target_points : (k, 2) float
        Corresponding outline points of the two.
    feather : float
        Standard deviation, in pixels, of the Gaussian that softens the seam.

    Returns
    -------
    picture : (H, W, 4) uint8
        ``target`` with the warped region blended in; its alpha unchanged.
    weight : (H, W) float32
        The blend weight used (the warped, feathered region inside both silhouettes).
    """
    (xy,) = spline_maps(target_points, [ref_points], target.shape[:2], smoothing=smoothing, step=step)
    warped = warp_picture(reference, xy)
    weight = warp_picture(np.asarray(region, dtype=np.float32), xy)
    if feather > 0:
        weight = cv2.GaussianBlur(weight * (weight > 0.5), (0, 0), feather) if weight.any() else weight
    weight *= (warped[..., 3] > 127) & (target[..., 3] > 0)
    out = target.copy()
    blend = weight[..., None] * warped[..., :3].astype(np.float32) + (1 - weight[..., None]) * target[..., :3]
    out[..., :3] = np.clip(np.round(blend), 0, 255).astype(np.uint8)
    return out, weight.astype(np.float32)
