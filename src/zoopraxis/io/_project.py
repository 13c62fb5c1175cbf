"""The project folder (DESIGN.md contract): ``project.json``, ``images/``, ``masks/``, ``out/``.

``project.json`` is schema-versioned and validated on every load: an unknown key, a missing
key or a value of the wrong type is refused with the key's path and the reason, and nothing
is half-read. Every write is atomic. The values it holds are :mod:`zoopraxis.io._project_schema`.
Conventions: boxes and strokes are ``(x, y)`` pixels of the snapshot's source picture
(origin at the centre of the top-left pixel, y down); a box is ``[x0, y0, x1, y1]`` with
``x0 < x1`` and ``y0 < y1``.
"""

from __future__ import annotations

import json
import os
import shutil
from dataclasses import replace
from pathlib import Path

from zoopraxis.errors import InputFileError
from zoopraxis.io._atomic import atomic_write_json
from zoopraxis.io._auxiliary import check_auxiliary
from zoopraxis.io._json_reader import JsonReader, read_json
from zoopraxis.io._project_schema import (CYCLES, ENDS, PROJECT_FILE, SCHEMA_VERSION, Animation, Motion, Project, Region,
                                          SnapshotEntry, is_snapshot_id)


def _upgrade(doc: dict, file: Path) -> dict:
    """Bring an older schema up to ``SCHEMA_VERSION`` (none exists yet), or say why not."""
    version = doc.get("schema_version")
    if not isinstance(version, int) or isinstance(version, bool):
        raise InputFileError(f"{file}: schema_version: expected an integer, got {version!r}")
    if version > SCHEMA_VERSION:
        raise InputFileError(
            f"{file}: schema_version {version} is newer than this zoopraxis reads "
            f"({SCHEMA_VERSION}); upgrade zoopraxis"
        )
    if version < 1:
        raise InputFileError(f"{file}: schema_version {version} is not a zoopraxis project schema")
    return doc


def parse_project(doc, root: Path) -> Project:
    """Validate a decoded ``project.json`` document and return the :class:`Project`.

    Parameters
    ----------
    doc : object
        The decoded JSON.
    root : Path
        The project folder (errors name ``root/project.json``).

    Returns
    -------
    Project
        Rooted at ``root``.

    Raises
    ------
    InputFileError
        A key that is unknown, missing or of the wrong type (named with its path).
    """
    file = Path(root) / PROJECT_FILE
    r = JsonReader(file)
    r.obj(doc, "", {"schema_version", "images", "snapshots"},
          {"cycle", "seed", "auxiliary", "stable_region", "appearance_regions", "animation", "feet", "feet_pairs",
           "max_border"})
    doc = _upgrade(doc, file)
    images = tuple(r.typed(v, f"images[{k}]", str, "a file name")
                   for k, v in enumerate(r.typed(doc["images"], "images", list, "a list")))
    for k, name in enumerate(images):
        if Path(name).name != name or name.startswith("."):
            r.fail(f"images[{k}]", f"expected a plain file name in images/, got {name!r}")
    snaps = []
    seen = set()
    for k, raw in enumerate(r.typed(doc["snapshots"], "snapshots", list, "a list")):
        w = f"snapshots[{k}]"
        r.obj(raw, w, {"id", "image"}, {"box", "fg", "bg", "brush", "excluded", "one_animal"})
        sid = r.typed(raw["id"], f"{w}.id", str, "a string")
        if not is_snapshot_id(sid):
            r.fail(f"{w}.id", f"{sid!r} is not a valid id (letters, digits, _ . -, at most 64)")
        if sid in seen:
            r.fail(f"{w}.id", f"{sid!r} is used twice")
        seen.add(sid)
        image = r.typed(raw["image"], f"{w}.image", str, "a file name")
        if image not in images:
            r.fail(f"{w}.image", f"{image!r} is not one of the project's images")
        box = raw.get("box")
        if box is not None:
            r.typed(box, f"{w}.box", list, "[x0, y0, x1, y1]")
            if len(box) != 4:
                r.fail(f"{w}.box", "expected [x0, y0, x1, y1]")
            box = tuple(r.number(v, f"{w}.box[{i}]") for i, v in enumerate(box))
            if not (box[0] < box[2] and box[1] < box[3]):
                r.fail(f"{w}.box", f"expected x0 < x1 and y0 < y1, got {list(box)}")
        strokes = {}
        for key in ("fg", "bg"):
            lines = r.typed(raw.get(key, []), f"{w}.{key}", list, "a list of strokes")
            strokes[key] = tuple(r.points(line, f"{w}.{key}[{i}]") for i, line in enumerate(lines))
        brush = r.number(raw.get("brush", 4.0), f"{w}.brush")
        if brush <= 0:
            r.fail(f"{w}.brush", f"expected a radius > 0, got {brush}")
        excluded = r.typed(raw.get("excluded", False), f"{w}.excluded", bool, "true or false")
        one_animal = r.typed(raw.get("one_animal", False), f"{w}.one_animal", bool, "true or false")
        snaps.append(SnapshotEntry(sid, image, box, strokes["fg"], strokes["bg"], brush, excluded, one_animal))
    cycle = r.typed(doc.get("cycle", "auto"), "cycle", str, "a string")
    if cycle not in CYCLES:
        r.fail("cycle", f"expected one of {', '.join(CYCLES)}, got {cycle!r}")
    seed = r.typed(doc.get("seed", 0), "seed", int, "an integer")
    aux = check_auxiliary(r, doc.get("auxiliary", {}), "auxiliary", ids=seen)
    regions = {key: _region(r, doc.get(key), key, seen) for key in ("stable_region", "appearance_regions")}
    marked = {reg.snapshot for reg in regions.values() if reg is not None}
    if len(marked) > 1:
        r.fail("appearance_regions.snapshot", "must be the snapshot of stable_region (both are marked on the "
               f"reference), got {regions['appearance_regions'].snapshot!r} and {regions['stable_region'].snapshot!r}")
    animation = _animation(r, doc.get("animation", {}), seen)
    feet, pairs = _feet(r, doc.get("feet", {}), doc.get("feet_pairs", []), seen)
    max_border = doc.get("max_border")
    if max_border is not None:
        max_border = r.number(max_border, "max_border")
        if not 0 <= max_border <= 1:
            r.fail("max_border", f"expected a share in [0, 1], got {max_border}")
    return Project(root=Path(root), images=images, snapshots=tuple(snaps), cycle=cycle, seed=seed,
                   auxiliary=aux, animation=animation, feet=feet, feet_pairs=pairs, max_border=max_border,
                   **regions)


def _feet(r: JsonReader, raw, raw_pairs, ids: set[str]) -> tuple[dict, tuple[tuple[int, int], ...]]:
    feet = {}
    for sid, pts in r.typed(raw, "feet", dict, "an object {snapshot id: [[x, y], ...]}").items():
        if sid not in ids:
            r.fail(f"feet.{sid}", "no snapshot has this id")
        feet[sid] = r.points(pts, f"feet.{sid}")
    counts = {len(v) for v in feet.values()}
    if len(counts) > 1:
        r.fail("feet", f"every snapshot needs the same number of feet, in the same order; got {sorted(counts)}")
    m = counts.pop() if counts else 0
    pairs = []
    for k, pair in enumerate(r.typed(raw_pairs, "feet_pairs", list, "a list of [i, j] pairs")):
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                                  and 0 <= v < m for v in pair) and pair[0] != pair[1]):
            r.fail(f"feet_pairs[{k}]", f"expected two different foot numbers in 0..{m - 1}, got {json.dumps(pair)}")
        pairs.append((pair[0], pair[1]))
    return feet, tuple(pairs)


def _positive(r: JsonReader, value, where: str, *, zero: bool = False) -> float:
    v = float(r.typed(value, where, (int, float), "a number"))  # NaN and infinity refused below, with the range
    if not (v >= 0 if zero else v > 0) or v != v or v == float("inf"):
        r.fail(where, f"expected a number {'>=' if zero else '>'} 0, got {v}")
    return v


def _animation(r: JsonReader, raw, ids: set[str]) -> Animation:
    w = "animation"
    r.obj(raw, w, set(), {"fps", "seconds", "rate", "blur", "shutter", "coat", "dissolve", "background", "loop",
                          "reverse", "individuals"})
    dissolve = r.number(raw.get("dissolve", Animation.dissolve), f"{w}.dissolve")
    if not 0 < dissolve <= 1:
        r.fail(f"{w}.dissolve", f"expected a width in (0, 1], got {dissolve}")
    background = raw.get("background")
    if background is not None:
        r.typed(background, f"{w}.background", str, "a file name in images/")
        if Path(background).name != background or background.startswith("."):
            r.fail(f"{w}.background", f"expected a plain file name in images/, got {background!r}")
    coat = r.typed(raw.get("coat", "morph"), f"{w}.coat", str, "a string")
    if coat not in ("morph", "own"):
        r.fail(f"{w}.coat", f"expected morph or own, got {coat!r}")
    base = Animation()
    blur = r.typed(raw.get("blur", base.blur), f"{w}.blur", int, "an integer")
    if blur < 1:
        r.fail(f"{w}.blur", f"expected at least 1 sample, got {blur}")
    shutter = r.number(raw.get("shutter", base.shutter), f"{w}.shutter")
    if not 0 <= shutter <= 1:
        r.fail(f"{w}.shutter", f"expected a fraction of the frame interval in [0, 1], got {shutter}")
    individuals = {}
    for sid, m in r.typed(raw.get("individuals", {}), f"{w}.individuals", dict, "an object").items():
        where = f"{w}.individuals.{sid}"
        if sid not in ids:
            r.fail(where, "no snapshot has this id")
        r.obj(m, where, set(), {"trajectory", "smooth", "closed", "end", "speed", "offset", "rate", "follow", "anchor",
                                "scale_end"})
        traj = m.get("trajectory")
        if traj is not None:
            traj = r.points(traj, f"{where}.trajectory")
            if len(set(traj)) < 2:
                r.fail(f"{where}.trajectory", "expected at least 2 distinct points")
        end = r.typed(m.get("end", "stop"), f"{where}.end", str, "a string")
        if end not in ENDS:
            r.fail(f"{where}.end", f"expected one of {', '.join(ENDS)}, got {end!r}")
        rate = m.get("rate")
        individuals[sid] = Motion(
            trajectory=traj,
            smooth=r.typed(m.get("smooth", False), f"{where}.smooth", bool, "true or false"),
            closed=r.typed(m.get("closed", False), f"{where}.closed", bool, "true or false"),
            end=end,
            speed=_positive(r, m.get("speed", 0.0), f"{where}.speed", zero=True),
            offset=r.number(m.get("offset", 0.0), f"{where}.offset"),
            rate=None if rate is None else _positive(r, rate, f"{where}.rate", zero=True),
            follow=r.typed(m.get("follow", False), f"{where}.follow", bool, "true or false"),
            anchor=r.typed(m.get("anchor", False), f"{where}.anchor", bool, "true or false"),
            scale_end=_positive(r, m.get("scale_end", 1.0), f"{where}.scale_end"),
        )
    return Animation(fps=_positive(r, raw.get("fps", base.fps), f"{w}.fps"),
                     seconds=_positive(r, raw.get("seconds", base.seconds), f"{w}.seconds"),
                     rate=_positive(r, raw.get("rate", base.rate), f"{w}.rate", zero=True),
                     blur=blur, shutter=shutter, coat=coat, dissolve=dissolve, background=background,
                     loop=r.typed(raw.get("loop", False), f"{w}.loop", bool, "true or false"),
                     reverse=r.typed(raw.get("reverse", False), f"{w}.reverse", bool, "true or false"),
                     individuals=individuals)


def _region(r: JsonReader, raw, where: str, ids: set[str]) -> Region | None:
    if raw is None:
        return None
    r.obj(raw, where, {"snapshot", "polygons"})
    sid = r.typed(raw["snapshot"], f"{where}.snapshot", str, "a snapshot id")
    if sid not in ids:
        r.fail(f"{where}.snapshot", f"no snapshot has the id {sid!r}")
    polygons = []
    for i, poly in enumerate(r.typed(raw["polygons"], f"{where}.polygons", list, "a list of polygons")):
        pts = r.points(poly, f"{where}.polygons[{i}]")
        if len(pts) < 3:
            r.fail(f"{where}.polygons[{i}]", f"expected at least 3 [x, y] vertices, got {len(pts)}")
        polygons.append(pts)
    if not polygons:
        r.fail(f"{where}.polygons", "expected at least one polygon")
    return Region(sid, tuple(polygons))


def load_project(root: str | os.PathLike) -> Project:
    """Read and validate ``root/project.json``.

    Parameters
    ----------
    root : str or path-like
        The project folder.

    Returns
    -------
    Project

    Raises
    ------
    InputFileError
        No project there, broken JSON, or a key that is unknown, missing or of the wrong
        type (named with its path, e.g. ``snapshots[2].box``).
    """
    root = Path(root)
    doc = read_json(root / PROJECT_FILE, missing=f"{root}: not a zoopraxis project (no {PROJECT_FILE})")
    return parse_project(doc, root)


def is_project(root: str | os.PathLike) -> bool:
    """Whether ``root`` holds a ``project.json``.

    Parameters
    ----------
    root : str or path-like
        A folder.

    Returns
    -------
    bool
    """
    return (Path(root) / PROJECT_FILE).is_file()


def save_project(project: Project) -> Path:
    """Validate and write ``project.json`` atomically; returns its path.

    Parameters
    ----------
    project : Project
        Written to ``project.root / "project.json"``.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    InputFileError
        A project that would not read back.
    """
    doc = project.to_json()
    parse_project(json.loads(json.dumps(doc)), project.root)  # never write what we cannot read
    return atomic_write_json(project.file, doc)


def create_project(root: str | os.PathLike, images, *, read=None) -> Project:
    """Make a new project folder holding copies of ``images``.

    Each picture is checked with ``read`` (default :func:`zoopraxis.io.read_picture`)
    before anything is written; the folder must not exist yet or be empty.

    Parameters
    ----------
    root : str or path-like
        The new project folder.
    images : sequence of path-like
        Pictures to copy into ``root/images``.
    read : callable, keyword-only
        Checks one picture (raises when it is unreadable).

    Returns
    -------
    Project
        The new project, saved.

    Raises
    ------
    InputFileError
        The folder is in use, a picture is unreadable, or two pictures share a file name.
    """
    from zoopraxis.io._pictures import read_picture

    root = Path(root)
    read = read or read_picture
    if root.exists() and (not root.is_dir() or any(root.iterdir())):
        raise InputFileError(f"{root}: already exists and is not an empty folder")
    images = [Path(p) for p in images]
    if not images:
        raise InputFileError(f"{root}: a project needs at least one picture")
    names = [p.name for p in images]
    if len(set(names)) != len(names):
        raise InputFileError(f"{root}: two pictures share a file name; rename one")
    for p in images:
        read(p)  # refuse unreadable pictures before creating anything
    staging = root.with_name(f".{root.name}.creating")
    if staging.exists():
        shutil.rmtree(staging)
    try:
        for sub in ("images", "masks", "out"):
            (staging / sub).mkdir(parents=True)
        for p in images:
            shutil.copy2(p, staging / "images" / p.name)
        project = Project(root=staging, images=tuple(names))
        save_project(project)
        if root.exists():
            root.rmdir()
        os.replace(staging, root)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return replace(project, root=root)
