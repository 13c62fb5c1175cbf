"""Bodies from pictures: background subtraction, skeleton points, parts, ellipse-section meshes.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; images and masks are indexed ``[row, col]``; masks are ``bool``.
"""

from zoopraxis.body._mesh import (
    Mesh,
    body_mesh,
    degenerate_faces,
    is_consistently_oriented,
    is_watertight,
    signed_volume,
    standing,
)
from zoopraxis.body._segment import (
    DEFAULT_MIN_DISTANCE,
    Segmentation,
    clean_mask,
    colour_distance,
    median_background,
    otsu_threshold,
    subtract_background,
)
from zoopraxis.body._articulate import Articulation, Joint, Part, articulate, heading_point
from zoopraxis.body._skeleton import HEAD_SIDES, Skeleton, equidistant_points, skeleton
from zoopraxis.body._skeleton_graph import rc_to_xy, xy_to_rc

__all__ = [
    "Mesh",
    "body_mesh",
    "degenerate_faces",
    "is_consistently_oriented",
    "is_watertight",
    "signed_volume",
    "standing",
    "HEAD_SIDES",
    "Articulation",
    "Joint",
    "Part",
    "Skeleton",
    "articulate",
    "equidistant_points",
    "heading_point",
    "rc_to_xy",
    "skeleton",
    "xy_to_rc",
    "DEFAULT_MIN_DISTANCE",
    "Segmentation",
    "clean_mask",
    "colour_distance",
    "median_background",
    "otsu_threshold",
    "subtract_background",
]
