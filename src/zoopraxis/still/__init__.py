"""The still-picture pipeline's image stages: box proposals, extraction, consistency
refinement, edge mattes of the cut-outs, background inpainting, trajectories, foot anchoring, animation (compositing,
depth, motion blur).

Conventions: pictures are RGB float32 in [0, 1] indexed ``[row, col]``; boxes and strokes
are ``(x, y)`` pixels.
"""

from zoopraxis.still._extract import (
    ExtractConfig,
    Extraction,
    check_box,
    extract,
    extract_many,
    soft_alpha,
)
from zoopraxis.still._anchor import AnchorTrack, Feet, find_feet
from zoopraxis.still._animate import Individual, PoseLibrary, feet_y, render_frame
from zoopraxis.still._appearance import region_mask, transfer
from zoopraxis.still._inpaint import exemplar_offsets, inpaint
from zoopraxis.still._matte import Matte, edge_matte, trimap
from zoopraxis.still._morphology import Regression, regress, sequence_params
from zoopraxis.still._pose import anisotropy, apply_affine, auto_stable, fit_affine, invert_affine, pose_affines, turn
from zoopraxis.still._refine import Refined, RefineConfig, SnapshotCrop, refine_sequence
from zoopraxis.still._strokes import assign_strokes
from zoopraxis.still._trajectory import Trajectory
from zoopraxis.still._proposals import BackgroundModel, Proposal, ProposalConfig, mask_box, propose_boxes

__all__ = ["AnchorTrack", "Feet", "find_feet", "BackgroundModel", "ExtractConfig", "Extraction", "Individual", "PoseLibrary", "Proposal", "ProposalConfig",
           "RefineConfig", "Trajectory", "feet_y", "render_frame",
           "Refined", "Regression", "SnapshotCrop", "anisotropy", "apply_affine", "assign_strokes", "auto_stable", "check_box",
           "edge_matte", "exemplar_offsets", "inpaint", "Matte", "trimap",
           "extract", "extract_many", "fit_affine", "invert_affine", "mask_box", "pose_affines", "propose_boxes",
           "refine_sequence", "region_mask", "regress", "sequence_params", "soft_alpha", "transfer", "turn"]
