"""``zoopraxis extract``: every snapshot of a project that has a box extracted, honouring
its strokes, and (``--auto``) box proposals for its pictures added as new snapshots.

Reads ``project.json`` and the pictures in ``images/``; writes ``masks/<id>.png``, the cut-outs
``out/snapshots/<id>.png`` (:mod:`zoopraxis.project.files`) and ``out/extract.json`` (what each
mask was made from, so an unchanged snapshot is skipped: :mod:`zoopraxis.project.fingerprints`). The cut itself is
:func:`zoopraxis.extract.extract` (Xu et al. section 3, GrabCut).

Conventions: boxes are ``(x0, y0, x1, y1)`` pixels of the picture, ``x`` the column, ``y`` the row.
"""

from __future__ import annotations

import dataclasses
import os
import re
from pathlib import Path

from zoopraxis.errors import InputFileError, MaskError
from zoopraxis.extract import EXTRACT_VERSION, ExtractConfig, ProposalConfig, extract, propose_boxes
from zoopraxis.io import Project, SnapshotEntry
from zoopraxis.progress import notify
from zoopraxis.project.files import extraction_files
from zoopraxis.project.fingerprints import extract_key, up_to_date
from zoopraxis.project.folder import ProjectFolder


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


def propose_project(folder: ProjectFolder, *, config: ProposalConfig = ProposalConfig()) -> ProjectProposals:
    """:func:`zoopraxis.extract.propose_boxes` on every picture of a project, as new snapshots.

    A proposal is left out when a snapshot of the same picture (excluded or not) has a box
    with IoU > ``REPROPOSE_IOU`` with it, so proposing again adds nothing twice and never
    brings back a proposal the user excluded or moved. Ids are ``<picture stem>-auto-NN``,
    the lowest free numbers. Nothing is written. Conventions: boxes are ``(x0, y0, x1, y1)``
    pixels of the picture, ``x`` the column, ``y`` the row.

    Parameters
    ----------
    folder : ProjectFolder
        The project (its pictures are read once, through the folder).
    config : ProposalConfig, keyword-only
        The proposals' settings.
    """
    project = folder.project
    snapshots = list(project.snapshots)
    used = {s.id for s in snapshots}
    added, found, known = [], {}, {}
    for image in project.images:
        boxes = propose_boxes(folder.picture(image), config=config)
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


#: Pictures narrower or lower than this are refused by extraction: GrabCut needs a background around the animal.
MIN_PICTURE_SIDE = 16


def extract_picture(source: str | os.PathLike, boxes, out: str | os.PathLike, *, fg=(), bg=(), brush: float = 4.0,
                    names=None) -> dict:
    """GrabCut on boxes of one picture, outside any project: ``out/masks/<id>.png`` and the
    cut-outs ``out/snapshots/<id>.png``, ids ``<picture stem>-NN`` in the order of the boxes.

    Parameters
    ----------
    source : path-like
        The picture.
    boxes : sequence of (x0, y0, x1, y1)
        Around one animal each, pixels of the picture, ``x`` the column.
    out : path-like
        The folder written.
    fg, bg : sequence of polylines, keyword-only
        Strokes, each a sequence of ``(x, y)`` points; each goes to the box it lies in
        (:func:`zoopraxis.extract.assign_strokes`).
    brush : float, keyword-only
        Stroke radius in pixels.
    names : sequence of str, optional, keyword-only
        How errors name each box (e.g. the option it came from).

    Returns
    -------
    dict
        ``{id: Extraction}``.

    Raises
    ------
    InputFileError
        The picture cannot be read.
    ConfigError
        A box outside the picture or empty, a stroke outside every box.
    MaskError
        A box in which GrabCut finds nothing.
    """
    from zoopraxis.extract import assign_strokes, check_box, extract_many
    from zoopraxis.io import read_picture
    from zoopraxis.project.files import write_extractions

    source, out = Path(source), Path(out)
    picture = read_picture(source)
    if min(picture.shape) < MIN_PICTURE_SIDE:
        raise InputFileError(f"{source}: the picture is {picture.shape[1]}x{picture.shape[0]} pixels; too small to cut an "
                             f"animal out of (at least {MIN_PICTURE_SIDE}x{MIN_PICTURE_SIDE})")
    names = list(names) if names is not None else [f"box {k}" for k in range(len(boxes))]
    checked = [check_box(b, picture.shape, name=n) for b, n in zip(boxes, names)]
    per_box = assign_strokes(checked, list(fg), list(bg))
    ids = [f"{source.stem}-{k:02d}" for k in range(len(checked))]
    done = dict(zip(ids, extract_many(picture.rgb, checked, per_box, brush=brush, names=ids)))
    write_extractions(out / "masks", out / "snapshots", picture.rgb, done)
    return done


def extraction_settings(config: ExtractConfig = ExtractConfig()) -> dict:
    """What besides a snapshot's own box and strokes decides its mask: the algorithm's
    version and every setting of ``config`` (part of the key in ``out/extract.json``).

    Parameters
    ----------
    config : ExtractConfig
    """
    return {"version": EXTRACT_VERSION, "config": dataclasses.asdict(config)}


def extract_project(
    root: str | os.PathLike | ProjectFolder, *, force: bool = False, propose: ProposalConfig | None = None,
    only=None, progress=None,
) -> ProjectExtraction:
    """Extract every snapshot of a project that has a box, honouring its strokes.

    A snapshot whose picture, box, strokes and brush are unchanged since its mask was made
    or imported (recorded in ``out/extract.json``; :mod:`zoopraxis.project.fingerprints`) is
    skipped unless ``force``. With ``propose``, box proposals for every picture
    (:func:`propose_project`) are added to ``project.json`` first and extracted with the
    rest; a proposal GrabCut finds nothing in is left out. Everything is computed before
    anything is written, so a bad snapshot leaves the project unchanged.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    force : bool, keyword-only
        Extract every snapshot with a box, imported masks too.
    propose : ProposalConfig or None, keyword-only
        Propose boxes first, with these settings.
    only : collection of str, optional, keyword-only
        Extract only these snapshots (the studio, after one box or stroke changed); the
        others' masks and recorded keys are left as they are.
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` after each snapshot extracted (``total``: those
        out of date; ``message`` names it), and once more (``total`` of ``total``) when the
        masks are written (:mod:`zoopraxis.progress`).

    Raises
    ------
    InputFileError
        A broken project, a missing picture.
    MaskError
        A snapshot's box in which GrabCut finds nothing (a proposal is left out instead).
    """
    folder = ProjectFolder.of(root)
    project = folder.project
    proposals = None
    if propose is not None:
        proposals = propose_project(folder, config=propose)
        project = proposals.project
    new = {s.id for s in proposals.added} if proposals else set()
    cache = folder.read_extract_cache()
    settings = extraction_settings()
    done, skipped, keys, rejected, todo = {}, [], {}, [], []
    for s in project.snapshots:
        if only is not None and s.id not in only:
            if s.id in cache:
                keys[s.id] = cache[s.id]
            continue
        if s.box is None:
            continue
        if not force and up_to_date(cache.get(s.id), folder, s, settings) and folder.has_mask(s.id):
            keys[s.id] = cache[s.id]
            skipped.append(s.id)
        else:
            todo.append(s)
    for k, s in enumerate(todo, 1):
        try:
            done[s.id] = extract(folder.picture(s.image), s.box, fg=s.fg, bg=s.bg, brush=s.brush,
                                 name=f"{project.file}: snapshot {s.id}")
        except MaskError:
            if s.id not in new:
                raise
            rejected.append(s.id)
            notify(progress, k, len(todo), f"{s.id} (GrabCut found nothing)")
            continue
        keys[s.id] = extract_key(folder, s, settings)
        notify(progress, k, len(todo), s.id)
    if proposals is not None:
        project = project.with_snapshots([s for s in project.snapshots if s.id not in rejected])
        proposals = dataclasses.replace(proposals, project=project, added=tuple(
            s for s in proposals.added if s.id not in rejected))
        if proposals.added:
            folder.save(project)
    files = extraction_files(folder.root / "masks", folder.cutouts_dir, {sid: folder.picture(project.snapshot(sid).image) for sid in done}, done)
    if done:  # until all their files are written they are not up to date: a kill among the writes leaves them to redo
        folder.write_extract_cache({sid: key for sid, key in keys.items() if sid not in done})
    folder.write_files(files, masks={sid: r.mask for sid, r in done.items()})
    folder.write_extract_cache(keys)
    notify(progress, len(todo), len(todo), f"{len(done)} mask(s) written" if todo else "nothing to extract")
    return ProjectExtraction(project, done, tuple(skipped), proposals, tuple(rejected))
