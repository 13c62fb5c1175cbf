"""Silhouette shapes: contours, auxiliary contours, shape context, matching.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels, origin at the centre of the
top-left pixel, y down; masks are ``bool`` arrays indexed ``[row, col]``.
"""

from zoopraxis.shape._contour import (
    AuxiliaryContour,
    MAX_BORDER,
    Contour,
    Shape,
    build_shape,
    mask_contour,
    resample_closed,
    resample_open,
)
from zoopraxis.shape._chain import carry, chain_outlines, outline_at, outline_map
from zoopraxis.shape._context import ShapeContextConfig, shape_context
from zoopraxis.shape._snapshots import auxiliary_contours, describe_masks, describe_silhouettes
from zoopraxis.shape._matching import (
    DEFAULT_METRIC,
    DEFAULT_TRIM,
    Correspondence,
    Descriptor,
    correspondences,
    describe,
    distance_matrix,
    snapshot_distance,
)

__all__ = [
    "DEFAULT_METRIC",
    "DEFAULT_TRIM",
    "MAX_BORDER",
    "AuxiliaryContour",
    "Contour",
    "Correspondence",
    "Descriptor",
    "Shape",
    "ShapeContextConfig",
    "auxiliary_contours",
    "build_shape",
    "carry",
    "chain_outlines",
    "correspondences",
    "describe",
    "describe_masks",
    "describe_silhouettes",
    "distance_matrix",
    "mask_contour",
    "outline_at",
    "outline_map",
    "resample_closed",
    "resample_open",
    "shape_context",
    "snapshot_distance",
]
