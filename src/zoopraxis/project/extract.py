"""``zoopraxis extract``: every snapshot of a project that has a box extracted, honouring
its strokes, and (``--auto``) box proposals for its pictures added as new snapshots.

Reads ``project.json`` and the pictures in ``images/``; writes ``masks/<id>.png``, the cut-outs
``out/snapshots/<id>.png`` (:mod:`zoopraxis.project.files`) and ``out/extract.json`` (what each
mask was made from, so an unchanged snapshot is skipped). The cut itself is
:func:`zoopraxis.extract.extract` (Xu et al. section 3, GrabCut).

Conventions: boxes are ``(x0, y0, x1, y1)`` pixels of the picture, ``x`` the column, ``y`` the row.
"""

from __future__ import annotations

import dataclasses
import os
import re
from pathlib import Path

from zoopraxis.errors import MaskError
from zoopraxis.extract import ExtractConfig, ProposalConfig, extract, propose_boxes
from zoopraxis.extract._extract import EXTRACT_VERSION
from zoopraxis.io import Project, SnapshotEntry, load_project, read_picture, save_project
from zoopraxis.io._extract_cache import extract_key, read_extract_cache, up_to_date, write_extract_cache
from zoopraxis.project.files import write_extractions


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


def extraction_settings(config: ExtractConfig = ExtractConfig()) -> dict:
    """What besides a snapshot's own box and strokes decides its mask: the algorithm's
    version and every setting of ``config`` (part of the key in ``out/extract.json``)."""
    return {"version": EXTRACT_VERSION, "config": dataclasses.asdict(config)}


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
    settings = extraction_settings()
    done, skipped, keys, rejected = {}, [], {}, []
    for s in project.snapshots:
        if s.box is None:
            continue
        if not force and up_to_date(cache.get(s.id), project, s, settings) and (project.root / s.mask).is_file():
            keys[s.id] = cache[s.id]
            skipped.append(s.id)
            continue
        key = extract_key(project, s, settings)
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
