"""From many silhouette masks to their descriptors, with errors that name the snapshot.

Conventions: masks are ``bool`` arrays indexed ``[row, col]``; auxiliary contours are
``(x, y)`` float64 pixels in the mask's own frame.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.shape._context import ShapeContextConfig
from zoopraxis.shape._contour import AuxiliaryContour, Contour, build_shape, mask_contour
from zoopraxis.shape._matching import Descriptor, describe


def auxiliary_contours(
    auxiliary: Mapping[str, Sequence[AuxiliaryContour | Mapping]] | None,
) -> dict[str, tuple[AuxiliaryContour, ...]]:
    """The labelled contours of each snapshot, from the form of a file (``{snapshot id:
    [{"label": str, "xy": [[x, y], ...]}]}``, :func:`zoopraxis.io.read_auxiliary` and
    ``project.json``'s ``auxiliary``) or from :class:`AuxiliaryContour` objects as they are.

    Conventions: ``xy`` are ``(x, y)`` pixels in the snapshot's mask.

    Parameters
    ----------
    auxiliary : mapping of str to sequence, or None
        ``{snapshot id: [contour, ...]}``, each contour an :class:`AuxiliaryContour` (kept as
        it is) or a mapping with exactly the keys ``"label"`` and ``"xy"``; None: no contours.

    Returns
    -------
    dict of str to tuple of AuxiliaryContour
        The same snapshot ids (as ``str``), each with its contours in the order given.

    Raises
    ------
    ConfigError
        A contour that is neither an :class:`AuxiliaryContour` nor such a mapping, whose label
        is empty or ``"outline"``, or whose points are not ``(k, 2)`` finite with ``k >= 2``,
        named by its snapshot id and index.
    """
    out = {}
    for sid, items in (auxiliary or {}).items():
        contours = []
        for k, item in enumerate(items):
            if isinstance(item, AuxiliaryContour):
                contours.append(item)
                continue
            if not (isinstance(item, Mapping) and set(item) == {"label", "xy"}):
                raise ConfigError(f"auxiliary contours: {sid}[{k}]: expected an AuxiliaryContour or "
                                  f"{{'label': str, 'xy': [[x, y], ...]}}, got {item!r:.60}")
            try:
                contours.append(AuxiliaryContour(item["label"], item["xy"]))
            except (ConfigError, TypeError, ValueError) as exc:
                raise ConfigError(f"auxiliary contours: {sid}[{k}]: {exc}") from None
        out[str(sid)] = tuple(contours)
    return out


def describe_silhouettes(
    masks: Mapping[str, np.ndarray],
    *,
    n_points: int = 100,
    config: ShapeContextConfig = ShapeContextConfig(),
    auxiliary: Mapping[str, Sequence[AuxiliaryContour]] | None = None,
    border: str = "omit",
    max_border: float | None = None,
    one_animal: bool | Collection[str] = False,
    pieces: str = "all",
    names: Mapping[str, str] | None = None,
) -> tuple[dict[str, Descriptor], dict[str, Contour]]:
    """Contour (``n_points`` outline points, every piece of the silhouette), auxiliary
    contours and shape context of each mask; returns the descriptors and the contours
    (whose :meth:`~zoopraxis.shape.Contour.note` says what was done to each silhouette).

    Parameters
    ----------
    masks : mapping of id to (H, W) bool
        Silhouettes indexed ``[row, col]``.
    n_points : int, keyword-only
        Outline points per snapshot.
    config : ShapeContextConfig, keyword-only
        The shape context bins.
    auxiliary : mapping of id to sequence of AuxiliaryContour, keyword-only
        Labelled polylines of some snapshots (paper Fig. 5); the form of a file
        (:func:`auxiliary_contours`) is taken too.
    border, max_border : keyword-only
        What to do where a silhouette runs along the picture's edge
        (:func:`zoopraxis.shape.mask_contour`): by default that run gets no points, and a
        silhouette with more than ``max_border`` of its outline there is refused.
    one_animal : bool or collection of ids, keyword-only
        Masks (all, or these ids) taken as one animal however their pieces lie.
    pieces : {"all", "largest"}, keyword-only
        ``"largest"``: each mask's largest piece alone (for comparison).
    names : mapping of id to str, keyword-only
        How errors name each snapshot (for instance its file); default the id.

    Returns
    -------
    descriptors : dict of id to Descriptor
    contours : dict of id to Contour
        Outline points in ``(x, y)`` float64 pixels of each mask.

    Raises
    ------
    MaskError
        Naming the snapshot whose mask is unusable.
    ConfigError
        Auxiliary contours of an unknown snapshot, or unusable ones (:func:`auxiliary_contours`).
    """
    auxiliary = auxiliary_contours(auxiliary)
    unknown = sorted(set(auxiliary) - set(masks))
    if unknown:
        raise ConfigError(f"auxiliary contours: no snapshot named {', '.join(map(repr, unknown))}")
    descriptors, contours = {}, {}
    for sid, mask in masks.items():
        whole = one_animal if isinstance(one_animal, bool) else sid in one_animal
        contour = mask_contour(mask, n_points=n_points, border=border, max_border=max_border, one_animal=whole,
                               pieces=pieces, name=(names or {}).get(sid, str(sid)))
        shape = build_shape(contour, auxiliary.get(sid, ()))
        descriptors[sid] = describe(shape, config=config)
        contours[sid] = contour
    return descriptors, contours


def describe_masks(masks: Mapping[str, np.ndarray], **options) -> dict[str, Descriptor]:
    """The descriptors of :func:`describe_silhouettes` (same options) alone.

    Parameters
    ----------
    masks : mapping of id to (H, W) bool
        Silhouettes indexed ``[row, col]``.
    **options
        Keyword-only options of :func:`describe_silhouettes`.

    Returns
    -------
    dict of id to Descriptor
    """
    return describe_silhouettes(masks, **options)[0]
