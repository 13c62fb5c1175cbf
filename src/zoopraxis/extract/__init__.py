"""Extraction of the snapshots (Xu et al. 2008, section 3: "we first interactively extract
the snapshots using GrabCut"): colour models and graph cut, strokes, box proposals, and the
edge mattes of the cut-outs.

Conventions: pictures are RGB float32 in [0, 1] indexed ``[row, col]``; boxes and strokes
are ``(x, y)`` pixels.
"""

from zoopraxis.extract._extract import (
    EXTRACT_VERSION,
    TUNED_ON,
    ExtractConfig,
    Extraction,
    check_box,
    extract,
    extract_many,
    soft_alpha,
)
from zoopraxis.extract._boxcut import BoxCut, BoxCutCache, box_cut
from zoopraxis.extract._matte import Matte, edge_matte, trimap
from zoopraxis.extract._proposals import BackgroundModel, Proposal, ProposalConfig, propose_boxes
from zoopraxis.extract._strokes import assign_strokes

__all__ = ["EXTRACT_VERSION", "TUNED_ON", "BackgroundModel", "BoxCut", "BoxCutCache", "ExtractConfig", "Extraction", "Matte", "Proposal", "ProposalConfig",
           "assign_strokes", "box_cut", "check_box", "edge_matte", "extract", "extract_many",
           "propose_boxes", "soft_alpha", "trimap"]
