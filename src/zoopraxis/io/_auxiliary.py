"""Auxiliary contours from a JSON file: ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}]}``.

Conventions: ``xy`` are ``(x, y)`` pixels in the snapshot's mask.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from zoopraxis.errors import InputFileError, ZoopraxisError
from zoopraxis.shape import AuxiliaryContour


def read_auxiliary(path: str | os.PathLike) -> dict[str, list[AuxiliaryContour]]:
    """Read labelled auxiliary contours (paper Fig. 5) keyed by snapshot id.

    Parameters
    ----------
    path : str or path-like
        A JSON file ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}]}``.

    Returns
    -------
    dict of str to list of AuxiliaryContour
        Polylines in ``(x, y)`` float64 pixels of each snapshot's mask.

    Raises
    ------
    InputFileError
        The file is missing, not JSON, or not of the documented form (naming the entry).
    """
    path = Path(path)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputFileError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise InputFileError(f"{path}: expected an object {{snapshot id: [contours]}}, got {type(doc).__name__}")
    out: dict[str, list[AuxiliaryContour]] = {}
    for sid, items in doc.items():
        if not isinstance(items, list):
            raise InputFileError(f"{path}: {sid}: expected a list of contours, got {type(items).__name__}")
        contours = []
        for k, item in enumerate(items):
            if not isinstance(item, dict) or set(item) != {"label", "xy"}:
                raise InputFileError(f"{path}: {sid}[{k}]: expected exactly the keys 'label' and 'xy'")
            try:
                contours.append(AuxiliaryContour(item["label"], item["xy"]))
            except (ZoopraxisError, TypeError, ValueError) as exc:
                raise InputFileError(f"{path}: {sid}[{k}]: {exc}") from None
        out[str(sid)] = contours
    return out
