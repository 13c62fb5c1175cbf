"""Thin-plate splines, dense warps and morphing between snapshots.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel; images are indexed ``[row, col]``.
"""

from zoopraxis.warp._grid import (
    DenseMap,
    dense_map,
    grid_map,
    grid_nodes,
    premultiply,
    remap,
    unpremultiply,
    upsample,
    warp_image,
    warp_picture,
)
from zoopraxis.warp._morph import Morph, cross_dissolve, morph, outline_pairs
from zoopraxis.warp._point_warp import frame_anchors, spline_maps
from zoopraxis.warp._tps import ThinPlateSpline, tps_kernel

__all__ = ["DenseMap", "Morph", "ThinPlateSpline", "cross_dissolve", "dense_map", "frame_anchors", "grid_map",
           "grid_nodes", "morph", "outline_pairs", "premultiply", "remap", "spline_maps", "tps_kernel",
           "unpremultiply", "upsample", "warp_image", "warp_picture"]
