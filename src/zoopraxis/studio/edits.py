"""The page's edits as changes of ``project.json``, validated against the project schema.

Each edit takes the project and a decoded JSON body, applies the body to the project's
document and parses the result with :func:`zoopraxis.io.parse_project`, so an edit is
refused exactly where a hand-edited ``project.json`` would be, with the key's path and the
reason. Nothing is written here.

Conventions: boxes, strokes and trajectories are ``(x, y)`` pixels of the snapshot's source
picture (origin at the centre of the top-left pixel, y down).
"""

from __future__ import annotations

import re
from pathlib import Path

from zoopraxis.errors import ConfigError
from zoopraxis.io import Project, parse_project

SNAPSHOT_KEYS = frozenset({"box", "fg", "bg", "brush", "excluded", "one_animal"})
MOTION_KEYS = frozenset({"trajectory", "smooth", "closed", "end", "speed", "offset", "rate", "follow", "anchor",
                         "scale_end"})
ANIMATION_KEYS = frozenset({"fps", "seconds", "rate", "blur", "shutter", "coat", "dissolve", "loop", "reverse"})
SETTINGS_KEYS = frozenset({"cycle", "seed", "animation"})


def _object(body, what: str, allowed: frozenset, *, required: frozenset = frozenset()) -> dict:
    if not isinstance(body, dict):
        raise ConfigError(f"{what}: expected a JSON object, got {type(body).__name__}")
    unknown = sorted(set(body) - allowed)
    if unknown:
        raise ConfigError(f"{what}.{unknown[0]}: unknown key (expected {', '.join(sorted(allowed))})")
    missing = sorted(required - set(body))
    if missing:
        raise ConfigError(f"{what}.{missing[0]}: missing")
    return body


def _parsed(project: Project, doc: dict) -> Project:
    return parse_project(doc, project.root)


def edit_snapshot(project: Project, sid: str, body) -> Project:
    """A snapshot's box, strokes, brush or flags changed (the keys the body has).

    Parameters
    ----------
    project : Project
    sid : str
        The snapshot.
    body : dict
        Any of ``box``, ``fg``, ``bg``, ``brush``, ``excluded``, ``one_animal``.

    Returns
    -------
    Project
        Validated, not saved.

    Raises
    ------
    ConfigError
        An unknown key, no such snapshot.
    InputFileError
        A value the schema refuses (named ``snapshots[k].<key>``).
    """
    body = _object(body, "body", SNAPSHOT_KEYS)
    project.snapshot(sid)
    doc = project.to_json()
    for entry in doc["snapshots"]:
        if entry["id"] == sid:
            entry.update(body)
    return _parsed(project, doc)


def _free_id(project: Project, image: str) -> str:
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", Path(image).stem).lstrip("_.-")[:54] or "snapshot"
    used = {s.id for s in project.snapshots}
    return next(f"{stem}-{k:02d}" for k in range(len(used) + 1) if f"{stem}-{k:02d}" not in used)


def add_snapshot(project: Project, body) -> tuple[Project, str]:
    """A new snapshot on one of the project's pictures.

    Parameters
    ----------
    project : Project
    body : dict
        ``image`` (required), ``id`` (default ``<picture stem>-NN``, the lowest free), and
        any key of :func:`edit_snapshot`.

    Returns
    -------
    Project, str
        The project (validated, not saved) and the new snapshot's id.
    """
    body = dict(_object(body, "body", SNAPSHOT_KEYS | {"id", "image"}, required=frozenset({"image"})))
    if not isinstance(body["image"], str):
        raise ConfigError(f"body.image: expected a file name of images/, got {body['image']!r}")
    sid = body.pop("id", None) or _free_id(project, body["image"])
    if any(s.id == sid for s in project.snapshots):
        raise ConfigError(f"body.id: {sid!r} is already a snapshot of this project")
    doc = project.to_json()
    doc["snapshots"].append({"id": sid, **body})
    return _parsed(project, doc), sid


def remove_snapshot(project: Project, sid: str) -> Project:
    """The project without snapshot ``sid`` and what refers to it (its motion, auxiliary
    contours, feet); its mask file stays, so undo brings it back whole.

    Parameters
    ----------
    project : Project
    sid : str
    """
    project.snapshot(sid)
    doc = project.to_json()
    for key in ("stable_region", "appearance_regions"):
        if doc[key] is not None and doc[key]["snapshot"] == sid:
            doc[key] = None
    doc["snapshots"] = [s for s in doc["snapshots"] if s["id"] != sid]
    doc["animation"]["individuals"].pop(sid, None)
    doc["auxiliary"].pop(sid, None)
    if sid in doc["feet"]:
        doc["feet"].pop(sid)
        if not doc["feet"]:
            doc["feet_pairs"] = []
    return _parsed(project, doc)


def edit_motion(project: Project, sid: str, body) -> Project:
    """How individual ``sid`` moves (``animation.individuals.<sid>``): the keys the body
    has replace its own; ``{"trajectory": null}`` alone leaves it in place.

    Parameters
    ----------
    project : Project
    sid : str
    body : dict
        Any of ``trajectory`` (``[[x, y], ...]``), ``smooth``, ``closed``, ``end``,
        ``speed``, ``offset``, ``rate``, ``follow``, ``anchor``, ``scale_end``.
    """
    body = _object(body, "body", MOTION_KEYS)
    project.snapshot(sid)
    doc = project.to_json()
    individuals = doc["animation"]["individuals"]
    individuals[sid] = {**individuals.get(sid, {}), **body}
    return _parsed(project, doc)


def edit_settings(project: Project, body) -> Project:
    """The cycle type, the seed, or the animation's timing and render settings.

    Parameters
    ----------
    project : Project
    body : dict
        Any of ``cycle``, ``seed`` and ``animation`` (an object of any of ``fps``,
        ``seconds``, ``rate``, ``blur``, ``shutter``, ``coat``, ``dissolve``, ``loop``,
        ``reverse``).
    """
    body = _object(body, "body", SETTINGS_KEYS)
    doc = project.to_json()
    if "animation" in body:
        doc["animation"].update(_object(body["animation"], "body.animation", ANIMATION_KEYS))
    doc.update({k: v for k, v in body.items() if k != "animation"})
    return _parsed(project, doc)
