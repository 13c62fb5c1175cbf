"""The still-picture pipeline's image stages: extraction (and, later, refinement,
compositing, motion blur, anchoring, inpainting).

Conventions: pictures are RGB float32 in [0, 1] indexed ``[row, col]``; boxes and strokes
are ``(x, y)`` pixels.
"""

from zoopraxis.still._extract import (
    ExtractConfig,
    Extraction,
    assign_strokes,
    check_box,
    extract,
    extract_many,
    soft_alpha,
)

__all__ = ["ExtractConfig", "Extraction", "assign_strokes", "check_box", "extract", "extract_many",
           "soft_alpha"]
