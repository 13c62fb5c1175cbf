"""The refinement's marks as edits of ``project.json``: the stable region and the appearance
regions circled on the reference snapshot, and the labelled auxiliary contours drawn on any
snapshot (paper sections 3.1, 4.1 and 4.3, Fig. 5); and the reference's outline points, so
that the page shows which of them a circle holds.

An edit is applied to the project's document and parsed with
:func:`zoopraxis.io.parse_project` (refused exactly where a hand-edited ``project.json`` would
be, naming the key), then every polygon and contour it brings is checked to lie inside its
snapshot's picture (the page clamps what it draws). Nothing is written here.

Conventions: polygons and contours are ``(x, y)`` pixels of the snapshot's source picture
(origin at the centre of the top-left pixel, y down), as ``project.json`` has them.
"""

from __future__ import annotations

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.io import Project, parse_project
from zoopraxis.studio.checks import check_points_inside
from zoopraxis.studio.edits import _object

REFINE_KEYS = frozenset({"stable_region", "appearance_regions", "auxiliary"})
REGION_KEYS = ("stable_region", "appearance_regions")


def edit_marks(project: Project, body, shape_of) -> Project:
    """The stable region, the appearance regions or the auxiliary contours changed.

    Parameters
    ----------
    project : Project
    body : dict
        Any of ``stable_region`` and ``appearance_regions`` (``{"snapshot": id, "polygons":
        [[[x, y], ...], ...]}`` or ``null``: each replaces the project's whole) and
        ``auxiliary`` (``{snapshot id: [{"label": str, "xy": [[x, y], ...]}, ...]}``: each
        snapshot given replaces that snapshot's contours, ``[]`` removes them; the others
        are kept).
    shape_of : callable
        ``shape_of(image)``: the ``(rows, cols)`` of a picture of the project.

    Returns
    -------
    Project
        Validated, not saved.

    Raises
    ------
    ConfigError
        An unknown key, a polygon or contour leaving its picture (named
        ``body.<key>...``).
    InputFileError
        A value the schema refuses (named as in ``project.json``, e.g.
        ``stable_region.polygons[0]``).
    """
    body = _object(body, "body", REFINE_KEYS)
    doc = project.to_json()
    for key in REGION_KEYS:
        if key in body:
            doc[key] = body[key]
    aux = body.get("auxiliary")
    if "auxiliary" in body:
        if not isinstance(aux, dict):
            raise ConfigError(f"body.auxiliary: expected an object {{snapshot id: [contours]}}, got {type(aux).__name__}")
        merged = dict(doc["auxiliary"])
        ids = {s.id for s in project.snapshots}
        for sid, items in aux.items():
            if sid not in ids:
                raise ConfigError(f"body.auxiliary.{sid}: no snapshot has this id")
            if items == []:
                merged.pop(sid, None)
            else:
                merged[sid] = items
        doc["auxiliary"] = merged
    edited = parse_project(doc, project.root)
    for key in REGION_KEYS:
        region = getattr(edited, key)
        if key in body and region is not None:
            shape = shape_of(edited.snapshot(region.snapshot).image)
            for i, poly in enumerate(region.polygons):
                check_points_inside(poly, shape, name=f"body.{key}.polygons[{i}]")
    for sid, items in (aux or {}).items():
        shape = shape_of(edited.snapshot(sid).image) if items else None
        for i, item in enumerate(items):
            check_points_inside(item["xy"], shape, name=f"body.auxiliary.{sid}[{i}].xy")
    return edited


def outline_points(mask: np.ndarray, *, name: str = "mask") -> np.ndarray:
    """The outline points the refinement tracks on a snapshot (as
    :func:`zoopraxis.refine.refine_sequence` samples its cut-out): ``RefineConfig().n_points``
    points by arc length, every piece, the picture's edge kept.

    Parameters
    ----------
    mask : (H, W) bool
        The snapshot's mask, ``[row, col]``.
    name : str, keyword-only
        How errors name the mask.

    Returns
    -------
    (n, 2) float64
        ``(x, y)`` pixels of the mask's picture.
    """
    from zoopraxis.refine import RefineConfig
    from zoopraxis.shape import mask_contour

    return mask_contour(mask, n_points=RefineConfig().n_points, border="keep", one_animal=True, name=name).xy
