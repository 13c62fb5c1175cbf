"""Consistency refinement of the ordered snapshots (Xu et al. 2008, section 4): pose (4.1),
morphology (4.2) and appearance (4.3) made consistent, so that morphing between neighbours
is smooth.

Conventions: points, polygons and origins are ``(x, y)`` float64 pixels; pictures RGBA
``uint8`` indexed ``[row, col]``; an affine map is ``(2, 3)`` acting on ``[x, y, 1]``.
"""

from zoopraxis.refine._appearance import region_mask, transfer
from zoopraxis.refine._morphology import Regression, regress, sequence_params
from zoopraxis.refine._pose import anisotropy, apply_affine, auto_stable, fit_affine, invert_affine, pose_affines, turn_deg
from zoopraxis.refine._refine import Refined, RefineConfig, SnapshotCrop, refine_sequence

__all__ = ["RefineConfig", "Refined", "Regression", "SnapshotCrop", "anisotropy", "apply_affine", "auto_stable",
           "fit_affine", "invert_affine", "pose_affines", "refine_sequence", "region_mask", "regress",
           "sequence_params", "transfer", "turn_deg"]
