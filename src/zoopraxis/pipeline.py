"""Stages chained over folders: what the command line and the demo call.

The core functions work on arrays; this module reads the folders they need.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Mapping, Sequence

import numpy as np

from zoopraxis.cycle import PAPER_SCHEDULE, MotionCycle, OrderConfig, order_snapshots
from zoopraxis.errors import SnapshotSetError
from zoopraxis.io import (
    Project,
    atomic_write_json,
    is_project,
    list_mask_files,
    load_project,
    read_mask,
    read_picture,
)
from zoopraxis.still import extract
from zoopraxis.still.files import write_extractions
from zoopraxis.shape import (
    DEFAULT_METRIC,
    DEFAULT_TRIM,
    AuxiliaryContour,
    ShapeContextConfig,
    describe_masks,
    distance_matrix,
)


def order_masks(
    masks: Mapping[str, np.ndarray],
    *,
    cycle: str = "auto",
    seed: int | None = 0,
    n_points: int = 100,
    rotation_invariant: bool = False,
    auxiliary: Mapping[str, Sequence[AuxiliaryContour]] | None = None,
    paper_schedule: bool = False,
    metric: str = DEFAULT_METRIC,
    fill: bool = True,
    trim: float = DEFAULT_TRIM,
    names: Mapping[str, str] | None = None,
) -> MotionCycle:
    """Contours, shape contexts, Eq. 1 distances and the motion cycle of a set of masks.

    Conventions: masks are ``bool`` arrays indexed ``[row, col]``, keyed by snapshot id.

    Raises
    ------
    SnapshotSetError
        Fewer than 3 masks, or all the same shape.
    MaskError
        A mask that gives no silhouette, named by its id.
    """
    if len(masks) < 3:
        raise SnapshotSetError(f"expected at least 3 snapshots to order, got {len(masks)}")
    descs = describe_masks(
        masks, n_points=n_points, auxiliary=auxiliary, names=names,
        config=ShapeContextConfig(rotation_invariant=rotation_invariant),
    )
    d = distance_matrix(list(descs.values()), metric=metric, trim=trim)
    if d.max() <= 1e-6:  # histogram distances are O(0.1); round-off leaves ~1e-9
        raise SnapshotSetError(
            "all snapshots have the same shape (every distance is 0); a motion needs different poses"
        )
    config = OrderConfig(cycle=cycle, fill=fill, **({"schedule": PAPER_SCHEDULE} if paper_schedule else {}))
    result = order_snapshots(d, list(descs), config=config, seed=seed)
    shape_settings = {
        "n_points": n_points, "metric": metric, "trim": trim,
        "rotation_invariant": rotation_invariant,
        "auxiliary_contours": sum(len(v) for v in (auxiliary or {}).values()),
    }
    return dataclasses.replace(result, settings={**result.settings, **shape_settings})


def project_masks(project: Project) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """The masks of a project's snapshots that are not excluded, and their file names.

    Raises
    ------
    SnapshotSetError
        A snapshot that takes part has no mask file yet.
    """
    masks, names = {}, {}
    for s in project.snapshots:
        if s.excluded:
            continue
        path = project.root / s.mask
        if not path.is_file():
            raise SnapshotSetError(
                f"{project.file}: snapshot {s.id!r} has no mask ({s.mask} is missing); "
                "extract it or mark it excluded"
            )
        masks[s.id] = read_mask(path)
        names[s.id] = str(path)
    return masks, names


def order_folder(
    source: str | os.PathLike, *, cycle: str | None = None, seed: int | None = None, **options
) -> tuple[MotionCycle, dict[str, np.ndarray]]:
    """:func:`order_masks` on a project folder or a folder of mask pictures.

    For a project (``project.json``), the snapshots that are not excluded take part, with
    the project's auxiliary contours, and ``cycle`` and ``seed`` default to the project's.
    Returns the motion cycle and the masks (for plots).
    """
    if is_project(source):
        project = load_project(source)
        masks, names = project_masks(project)
        aux = {sid: [AuxiliaryContour(c["label"], c["xy"]) for c in items]
               for sid, items in project.auxiliary.items() if sid in masks}
        options.setdefault("auxiliary", aux or None)
        result = order_masks(masks, names=names, cycle=cycle or project.cycle,
                             seed=project.seed if seed is None else seed, **options)
        return result, masks
    cycle = cycle or "auto"
    seed = 0 if seed is None else seed
    paths = list_mask_files(source)
    masks = {sid: read_mask(p) for sid, p in paths.items()}
    result = order_masks(masks, names={k: str(p) for k, p in paths.items()}, cycle=cycle, seed=seed,
                         **options)
    return result, masks


def extract_project(root: str | os.PathLike, *, force: bool = False) -> tuple[dict, list[str]]:
    """Extract every snapshot of a project that has a box, honouring its strokes.

    A snapshot whose picture, box, strokes and brush are unchanged since its mask was made
    (recorded in ``out/extract.json``) is skipped unless ``force``. Everything is computed
    before anything is written, so a bad snapshot leaves the project unchanged.

    Returns
    -------
    (dict, list)
        The new extractions by id, and the ids skipped as up to date.
    """
    project = load_project(root)
    cache_file = project.root / "out" / "extract.json"
    try:
        cache = json.loads(cache_file.read_text(encoding="utf-8"))
    except (FileNotFoundError, ValueError):
        cache = {}
    pictures: dict = {}
    done, skipped, keys = {}, [], {}
    for s in project.snapshots:
        if s.box is None:
            continue
        image = project.root / "images" / s.image
        stat = image.stat()
        key = hashlib.sha256(json.dumps(
            [s.image, stat.st_size, stat.st_mtime_ns, s.box, s.fg, s.bg, s.brush], sort_keys=True
        ).encode()).hexdigest()
        keys[s.id] = key
        if not force and cache.get(s.id) == key and (project.root / s.mask).is_file():
            skipped.append(s.id)
            continue
        if s.image not in pictures:
            pictures[s.image] = read_picture(image).rgb
        done[s.id] = extract(pictures[s.image], s.box, fg=s.fg, bg=s.bg, brush=s.brush,
                             name=f"{project.file}: snapshot {s.id}")
    write_extractions(project.root / "masks", project.root / "out" / "snapshots",
                      {sid: pictures[project.snapshot(sid).image] for sid in done}, done)
    atomic_write_json(cache_file, {sid: keys[sid] for sid in sorted(keys)})
    return done, skipped
