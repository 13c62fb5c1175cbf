"""Stages chained over folders: what the command line and the demo call.

The core functions work on arrays; this module reads the folders they need.
"""

from __future__ import annotations

import dataclasses
import os
import re
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path

import numpy as np

from zoopraxis.cycle import PAPER_SCHEDULE, MotionCycle, OrderConfig, order_snapshots
from zoopraxis.errors import MaskError, SnapshotSetError
from zoopraxis.io import (
    Project,
    SnapshotEntry,
    is_project,
    list_mask_files,
    load_project,
    read_mask,
    read_picture,
    save_project,
)
from zoopraxis.extract import ProposalConfig, extract, propose_boxes
from zoopraxis.io._extract_cache import extract_key, read_extract_cache, write_extract_cache
from zoopraxis.project.files import write_extractions
from zoopraxis.shape import (
    DEFAULT_METRIC,
    DEFAULT_TRIM,
    AuxiliaryContour,
    ShapeContextConfig,
    describe_silhouettes,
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
    max_border: float | None = None,
    one_animal: bool | Collection[str] = False,
) -> MotionCycle:
    """Contours, shape contexts, Eq. 1 distances and the motion cycle of a set of masks.

    Conventions: masks are ``bool`` arrays indexed ``[row, col]``, keyed by snapshot id.
    A silhouette in pieces is every piece's outline; where it runs along the picture's edge
    that run is left out, up to ``max_border`` of the outline; ``one_animal`` (all masks, or
    these ids) accepts pieces that look like two animals (:func:`zoopraxis.shape.mask_contour`).
    The result's ``settings["silhouettes"]`` says, per snapshot, what was done to its
    silhouette where anything was.

    Raises
    ------
    SnapshotSetError
        Fewer than 3 masks, or all the same shape.
    MaskError
        A mask that gives no silhouette, named by its id.
    """
    if len(masks) < 3:
        raise SnapshotSetError(f"expected at least 3 snapshots to order, got {len(masks)}")
    descs, contours = describe_silhouettes(
        masks, n_points=n_points, auxiliary=auxiliary, names=names, max_border=max_border, one_animal=one_animal,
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
        "silhouettes": {sid: c.note() for sid, c in contours.items() if c.note()},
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
        if options.get("one_animal") is not True:  # the snapshots flagged in project.json
            options["one_animal"] = {s.id for s in project.snapshots if s.one_animal}
        if options.get("max_border") is None:
            options["max_border"] = project.max_border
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


def project_motion(root: str | os.PathLike) -> dict:
    """The ``motion.json`` document of a project: :func:`order_folder`'s cycle, or, with
    exactly two snapshots taking part, the only motion there is (``"trivial": true``): a
    half cycle from one to the other and back (a herd photo may have just two animals that
    nothing hides)."""
    project = load_project(root)
    usable = [s.id for s in project.snapshots if not s.excluded]
    if len(usable) == 2:
        a, b = usable
        return {"cycle": "half", "order": [a, b], "outliers": [], "extremes": [a, b], "trivial": True,
                "snapshots": [a, b], "tree": {}, "seed": project.seed, "filled": [],
                "sequences": {a: {"lead_in": [], "loop": [a, b]}, b: {"lead_in": [], "loop": [b, a]}}}
    result, _ = order_folder(root)
    return result.to_json()


def _box_iou(a, b) -> float:
    """IoU of two boxes ``(x0, y0, x1, y1)`` in pixels, ``x`` the column, both corners inside."""
    ix = min(a[2], b[2]) - max(a[0], b[0]) + 1
    iy = min(a[3], b[3]) - max(a[1], b[1]) + 1
    if ix <= 0 or iy <= 0:
        return 0.0
    inter = ix * iy
    area = (a[2] - a[0] + 1) * (a[3] - a[1] + 1) + (b[2] - b[0] + 1) * (b[3] - b[1] + 1)
    return inter / (area - inter)


def _proposal_stem(image: str) -> str:
    """The id prefix of a picture's proposals: its stem in the characters ids allow."""
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", Path(image).stem).lstrip("_.-") or "image"
    return stem[:54]


@dataclasses.dataclass(frozen=True)
class ProjectProposals:
    """Box proposals added to a project (not saved yet).

    Attributes
    ----------
    project : Project
        The project with the new snapshots appended.
    added : tuple of SnapshotEntry
        The new snapshots: id ``<picture stem>-auto-NN``, a box, no strokes.
    found : dict
        ``{picture: proposals found}``, including those already in the project.
    known : dict
        ``{picture: proposals left out}`` because a snapshot of that picture already has a
        box overlapping theirs with IoU > ``REPROPOSE_IOU`` (accepted, edited or excluded).
    """

    project: Project
    added: tuple[SnapshotEntry, ...]
    found: dict[str, int]
    known: dict[str, int]


#: A proposal overlapping a snapshot's box of the same picture by more is already there.
REPROPOSE_IOU = 0.5


def propose_project(
    project: Project, *, config: ProposalConfig = ProposalConfig(), pictures: dict | None = None
) -> ProjectProposals:
    """:func:`zoopraxis.extract.propose_boxes` on every picture of a project, as new snapshots.

    A proposal is left out when a snapshot of the same picture (excluded or not) has a box
    with IoU > ``REPROPOSE_IOU`` with it, so proposing again adds nothing twice and never
    brings back a proposal the user excluded or moved. Ids are ``<picture stem>-auto-NN``,
    the lowest free numbers. Nothing is written. Conventions: boxes are ``(x0, y0, x1, y1)``
    pixels of the picture, ``x`` the column, ``y`` the row.

    ``pictures`` is an optional ``{picture name: rgb}`` cache, filled as pictures are read.
    """
    pictures = {} if pictures is None else pictures
    snapshots = list(project.snapshots)
    used = {s.id for s in snapshots}
    added, found, known = [], {}, {}
    for image in project.images:
        if image not in pictures:
            pictures[image] = read_picture(project.root / "images" / image).rgb
        boxes = propose_boxes(pictures[image], config=config)
        found[image], known[image] = len(boxes), 0
        stem = _proposal_stem(image)
        number = 0
        for p in boxes:
            box = tuple(float(v) for v in p.box)
            if any(s.image == image and s.box is not None and _box_iou(s.box, box) > REPROPOSE_IOU
                   for s in snapshots):
                known[image] += 1
                continue
            while f"{stem}-auto-{number:02d}" in used:
                number += 1
            entry = SnapshotEntry(f"{stem}-auto-{number:02d}", image, box)
            used.add(entry.id)
            snapshots.append(entry)
            added.append(entry)
    return ProjectProposals(project.with_snapshots(snapshots), tuple(added), found, known)


@dataclasses.dataclass(frozen=True)
class ProjectExtraction:
    """What :func:`extract_project` did.

    Attributes
    ----------
    project : Project
        The project as saved (with the proposals kept, when there were any).
    done : dict
        ``{id: Extraction}`` of the snapshots extracted now.
    skipped : tuple of str
        Snapshots whose mask is up to date.
    proposals : ProjectProposals or None
        With ``propose``: the proposals, after ``rejected`` were taken out.
    rejected : tuple of str
        Proposals left out because GrabCut found nothing in their box.
    """

    project: Project
    done: dict
    skipped: tuple[str, ...]
    proposals: ProjectProposals | None = None
    rejected: tuple[str, ...] = ()


def extract_project(
    root: str | os.PathLike, *, force: bool = False, propose: ProposalConfig | None = None
) -> ProjectExtraction:
    """Extract every snapshot of a project that has a box, honouring its strokes.

    A snapshot whose picture, box, strokes and brush are unchanged since its mask was made
    or imported (recorded in ``out/extract.json``) is skipped unless ``force``. With
    ``propose``, box proposals for every picture (:func:`propose_project`) are added to
    ``project.json`` first and extracted with the rest; a proposal GrabCut finds nothing in
    is left out. Everything is computed before anything is written, so a bad snapshot leaves
    the project unchanged.
    """
    project = load_project(root)
    pictures: dict = {}
    proposals = None
    if propose is not None:
        proposals = propose_project(project, config=propose, pictures=pictures)
        project = proposals.project
    new = {s.id for s in proposals.added} if proposals else set()
    cache = read_extract_cache(project)
    done, skipped, keys, rejected = {}, [], {}, []
    for s in project.snapshots:
        if s.box is None:
            continue
        key = extract_key(project, s)
        if not force and cache.get(s.id) == key and (project.root / s.mask).is_file():
            keys[s.id] = key
            skipped.append(s.id)
            continue
        if s.image not in pictures:
            pictures[s.image] = read_picture(project.root / "images" / s.image).rgb
        try:
            done[s.id] = extract(pictures[s.image], s.box, fg=s.fg, bg=s.bg, brush=s.brush,
                                 name=f"{project.file}: snapshot {s.id}")
        except MaskError:
            if s.id not in new:
                raise
            rejected.append(s.id)
            continue
        keys[s.id] = key
    if proposals is not None:
        project = project.with_snapshots([s for s in project.snapshots if s.id not in rejected])
        proposals = dataclasses.replace(proposals, project=project, added=tuple(
            s for s in proposals.added if s.id not in rejected))
        if proposals.added:
            save_project(project)
    write_extractions(project.root / "masks", project.root / "out" / "snapshots",
                      {sid: pictures[project.snapshot(sid).image] for sid in done}, done)
    write_extract_cache(project, keys)
    return ProjectExtraction(project, done, tuple(skipped), proposals, tuple(rejected))
