"""Fingerprints of what a stage reads, recorded in what it writes, so that a stage runs
again only when they changed. One scheme for all: :func:`fingerprint`, a SHA-256 digest of
the bytes and settings involved, and a picture's identity is the digest of its bytes (so a
copied project keeps what it made, and a changed picture does not).

- extraction: per snapshot, ``out/extract.json`` ``{id: key}``. :func:`extract_key` is its
  picture, box, strokes and brush, and for a mask made by extraction also the extraction's
  settings (every setting that changes a mask, and the version of the algorithm). An
  imported mask (``zoopraxis import-masks``) is recorded under the snapshot's key without
  them, marked ``import:`` (:func:`import_key`). ``zoopraxis extract PROJECT`` leaves a
  snapshot alone whose mask exists and whose key is either (:func:`up_to_date`), so an
  imported or hand-edited mask stays until its box or strokes change, and an extracted one
  is made again when the extraction improves. A key written by an earlier release (the
  picture known by name, size and modification time) counts as an import: such a mask is
  kept until its box or strokes change, or ``--force``.
- ordering: the masks that take part, the cycle type, the seed, the auxiliary contours, the
  border share and the one-animal flags (``inputs`` in ``out/motion.json``);
- the snapshot graph: the same less the cycle type and the seed, with the shape settings
  (``key`` in ``out/graph.json``, the distances kept for the path override);
- refinement: the motion path and tree, the regions, and per snapshot its mask and its
  picture (``inputs`` in ``out/refined/refined.json``).
"""

from __future__ import annotations

import hashlib
import json

from zoopraxis.errors import InputFileError
from zoopraxis.io import MotionFile, SnapshotEntry
from zoopraxis.project.folder import ProjectFolder


def fingerprint(*parts) -> str:
    """SHA-256 of ``parts`` in order, as 32 hex digits: bytes as they are, anything else as
    sorted-key JSON.

    >>> fingerprint("a", [1, 2]) == fingerprint("a", [1, 2]) != fingerprint("a", [2, 1])
    True
    """
    h = hashlib.sha256()
    for part in parts:
        h.update(part if isinstance(part, bytes) else json.dumps(part, sort_keys=True).encode())
        h.update(b"\0")
    return h.hexdigest()[:32]


def extract_key(folder: ProjectFolder, snapshot: SnapshotEntry, settings=None) -> str:
    """The key of a snapshot's extraction: its picture (by content), box, strokes and brush,
    and ``settings`` (JSON-able: the extraction's settings and version) when given.

    Without ``settings`` this is the key of the snapshot alone, what :func:`import_key`
    marks.

    Parameters
    ----------
    folder : ProjectFolder
        The project (the picture is read once through it).
    snapshot : SnapshotEntry
    settings : JSON-able, optional
        :func:`zoopraxis.project.extract.extraction_settings`.

    Raises
    ------
    InputFileError
        The snapshot's picture is missing from ``images/``.
    """
    if folder.picture_digest(snapshot.image) == "missing":
        raise InputFileError(f"{folder.file}: snapshot {snapshot.id!r}: its picture "
                             f"{folder.image_file(snapshot.image)} is missing")
    parts = ["extract", snapshot.image, folder.picture_digest(snapshot.image), snapshot.box, snapshot.fg, snapshot.bg,
             snapshot.brush]
    return fingerprint(*parts, *([settings] if settings is not None else []))


def import_key(folder: ProjectFolder, snapshot: SnapshotEntry) -> str:
    """The key recorded for an imported mask: ``import:`` and the snapshot's own key
    (:func:`extract_key` without settings).

    Parameters
    ----------
    folder : ProjectFolder
    snapshot : SnapshotEntry
    """
    return "import:" + extract_key(folder, snapshot)


def _earlier_key(folder: ProjectFolder, snapshot: SnapshotEntry) -> str:
    """A snapshot's own key as earlier releases wrote it (the picture by name, size and
    modification time); such keys are kept as imports."""
    stat = folder.image_file(snapshot.image).stat()
    fields = [snapshot.image, stat.st_size, stat.st_mtime_ns, snapshot.box, snapshot.fg, snapshot.bg, snapshot.brush]
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def up_to_date(recorded: str | None, folder: ProjectFolder, snapshot: SnapshotEntry, settings) -> bool:
    """Whether the recorded key says the snapshot's mask is current: made with these
    ``settings`` from its box and strokes, or imported (or recorded by an earlier release)
    for the same box and strokes.

    Parameters
    ----------
    recorded : str or None
        The key in ``out/extract.json`` (None: none).
    folder : ProjectFolder
    snapshot : SnapshotEntry
    settings : JSON-able
        The extraction's settings now.
    """
    if recorded is None:
        return False
    if recorded in (extract_key(folder, snapshot, settings), import_key(folder, snapshot)):
        return True
    earlier = _earlier_key(folder, snapshot)
    return recorded in (earlier, "import:" + earlier)


def order_inputs(folder: ProjectFolder) -> str:
    """Fingerprint of what ordering reads: the masks of the snapshots that take part and
    their one-animal flags, the cycle type, the seed, the auxiliary contours and the border
    share.

    Parameters
    ----------
    folder : ProjectFolder
        The project (each mask file is read once through it).
    """
    p = folder.project
    parts = [p.cycle, p.seed, p.auxiliary, p.max_border]
    for s in sorted(p.snapshots, key=lambda s: s.id):
        data = None if s.excluded else folder.mask_bytes(s.id)
        if data is not None:
            parts += [s.id, s.one_animal, data]
    return fingerprint(*parts)


def graph_inputs(folder: ProjectFolder, settings) -> str:
    """Fingerprint of what the snapshot graph (the Eq. 1 distances) reads: the masks of the
    snapshots that take part and their one-animal flags, the auxiliary contours, the border
    share and ``settings`` (the shape settings and the outlier threshold).

    Parameters
    ----------
    folder : ProjectFolder
    settings : JSON-able
    """
    p = folder.project
    parts = ["graph", p.auxiliary, p.max_border, settings]
    for s in sorted(p.snapshots, key=lambda s: s.id):
        data = None if s.excluded else folder.mask_bytes(s.id)
        if data is not None:
            parts += [s.id, s.one_animal, data]
    return fingerprint(*parts)


def refine_inputs(folder: ProjectFolder, motion: MotionFile) -> str:
    """Fingerprint of what refinement reads: the motion path and tree, the regions, and per
    snapshot its mask and the picture in ``images/`` its cut-out is taken from.

    Parameters
    ----------
    folder : ProjectFolder
    motion : MotionFile
        The motion path refinement follows.
    """
    p = folder.project
    regions = [None if r is None else r.to_json() for r in (p.stable_region, p.appearance_regions)]
    parts = [list(motion.order), dict(motion.tree), regions]
    known = {s.id: s for s in p.snapshots}
    for sid in motion.snapshots:
        data = folder.mask_bytes(sid) if sid in known else None
        if data is not None:
            parts += [sid, data]
        if sid in known:
            image = known[sid].image
            parts += [image, folder.picture_digest(image)]
    return fingerprint(*parts)
