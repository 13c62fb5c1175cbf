"""From many silhouette masks to their descriptors, with errors that name the snapshot.

Conventions: masks are ``bool`` arrays indexed ``[row, col]``; auxiliary contours are
``(x, y)`` float64 pixels in the mask's own frame.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.shape._context import ShapeContextConfig
from zoopraxis.shape._contour import AuxiliaryContour, build_shape, mask_contour
from zoopraxis.shape._matching import Descriptor, describe


def describe_masks(
    masks: Mapping[str, np.ndarray],
    *,
    n_points: int = 100,
    config: ShapeContextConfig = ShapeContextConfig(),
    auxiliary: Mapping[str, Sequence[AuxiliaryContour]] | None = None,
    allow_border: bool = False,
    names: Mapping[str, str] | None = None,
) -> dict[str, Descriptor]:
    """Contour (``n_points`` outline points), auxiliary contours and shape context of each mask.

    Parameters
    ----------
    masks : mapping of id to (H, W) bool
    n_points : int, keyword-only
        Outline points per snapshot.
    config : ShapeContextConfig, keyword-only
    auxiliary : mapping of id to sequence of AuxiliaryContour, keyword-only
        Labelled polylines of some snapshots (paper Fig. 5).
    allow_border : bool, keyword-only
        Accept silhouettes cut by the picture border.
    names : mapping of id to str, keyword-only
        How errors name each snapshot (for instance its file); default the id.

    Raises
    ------
    MaskError
        Naming the snapshot id whose mask is unusable.
    """
    auxiliary = auxiliary or {}
    unknown = sorted(set(auxiliary) - set(masks))
    if unknown:
        raise ConfigError(f"auxiliary contours: no snapshot named {', '.join(map(repr, unknown))}")
    out = {}
    for sid, mask in masks.items():
        contour = mask_contour(mask, n_points=n_points, allow_border=allow_border, name=(names or {}).get(sid, str(sid)))
        shape = build_shape(contour, tuple(auxiliary.get(sid, ())))
        out[sid] = describe(shape, config=config)
    return out
