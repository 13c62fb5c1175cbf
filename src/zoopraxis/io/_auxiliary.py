"""Auxiliary contours from a JSON file: ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}]}``,
the form of ``project.json``'s ``auxiliary`` too.

The file is read and its form checked here; :func:`zoopraxis.shape.auxiliary_contours` makes
the labelled contours of it (and checks the labels).

Conventions: ``xy`` are ``(x, y)`` pixels in the snapshot's mask.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from pathlib import Path

from zoopraxis.io._json_reader import JsonReader, read_json


def check_auxiliary(r: JsonReader, value, where: str = "", *, ids: Collection[str] | None = None) -> dict:
    """``value`` if it is of the form ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}]}``
    (at least 2 points a contour, a label that is not empty nor ``"outline"``), else an :class:`InputFileError` naming the entry (under
    ``where``, the key of the whole in its document; ``""`` for a document of its own).
    With ``ids``, every snapshot id must be one of them."""
    prefix = f"{where}." if where else ""
    aux = r.typed(value, where or "(the document)", dict, "an object {snapshot id: [contours]}")
    for sid, items in aux.items():
        at = f"{prefix}{sid}"
        if ids is not None and sid not in ids:
            r.fail(at, "no snapshot has this id")
        for i, item in enumerate(r.typed(items, at, list, "a list of contours")):
            r.obj(item, f"{at}[{i}]", {"label", "xy"})
            label = r.typed(item["label"], f"{at}[{i}].label", str, "a string")
            if not label or label == "outline":  # shape.OUTLINE labels the silhouette's own points
                r.fail(f"{at}[{i}].label", f"expected a non-empty name other than 'outline', got {label!r}")
            if len(r.points(item["xy"], f"{at}[{i}].xy")) < 2:
                r.fail(f"{at}[{i}].xy", "expected at least 2 points")
    return aux


def read_auxiliary(path: str | os.PathLike) -> dict[str, list[dict]]:
    """Read labelled auxiliary contours (paper Fig. 5) keyed by snapshot id.

    Parameters
    ----------
    path : str or path-like
        A JSON file ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}]}``, ``(x, y)``
        float pixels of each snapshot's mask.

    Returns
    -------
    dict
        ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}, ...]}`` as the file has it,
        its form checked; :func:`zoopraxis.shape.auxiliary_contours` (or
        :func:`zoopraxis.shape.describe_silhouettes`, which takes this form too) makes the
        contours of it.

    Raises
    ------
    InputFileError
        The file is missing, not JSON, or not of the documented form (naming the entry).
    """
    path = Path(path)
    doc = read_json(path)
    return {str(sid): items for sid, items in check_auxiliary(JsonReader(path), doc).items()}
