"""``out/extract.json``: which mask in ``masks/`` was made from which snapshot settings.

``{snapshot id: key}``, the key a hash of the snapshot's picture (name, size, modification
time), box, strokes and brush, and for a mask made by extraction also of the extraction's
settings (every setting that changes a mask, and the version of the algorithm). A mask
imported from elsewhere (``zoopraxis import-masks``) is recorded under a key without them,
marked ``import:``. ``zoopraxis extract PROJECT`` leaves a snapshot alone whose mask exists
and whose key is either its extraction key (made with today's settings) or its import key,
so an imported or hand-edited mask stays until its box or strokes change, and an extracted
one is made again when the extraction improves. A key written before the settings were part
of it (no ``import:`` mark, no settings) counts as an import: such a mask is kept until its
box or strokes change or ``--force`` (it may have been imported). A missing or unreadable
file means nothing is known to be up to date.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from zoopraxis.errors import InputFileError
from zoopraxis.io._atomic import atomic_write_json
from zoopraxis.io._project import Project, SnapshotEntry

#: The cache, relative to the project folder.
EXTRACT_CACHE = "out/extract.json"


def extract_key(project: Project, snapshot: SnapshotEntry, settings=None) -> str:
    """The key of a snapshot's extraction: its picture, box, strokes and brush, and
    ``settings`` (JSON-able: the extraction's settings and version) when given.

    Without ``settings`` this is the key of the snapshot alone, what :func:`import_key`
    marks. Raises :class:`InputFileError` when the snapshot's picture is missing from
    ``images/``.
    """
    picture = project.root / "images" / snapshot.image
    try:
        stat = picture.stat()
    except FileNotFoundError:
        raise InputFileError(f"{project.file}: snapshot {snapshot.id!r}: its picture {picture} is missing") from None
    fields = [snapshot.image, stat.st_size, stat.st_mtime_ns, snapshot.box, snapshot.fg, snapshot.bg, snapshot.brush]
    if settings is not None:
        fields.append(settings)
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def import_key(project: Project, snapshot: SnapshotEntry) -> str:
    """The key recorded for an imported mask: ``import:`` and the snapshot's own key."""
    return "import:" + extract_key(project, snapshot)


def up_to_date(recorded: str | None, project: Project, snapshot: SnapshotEntry, settings) -> bool:
    """Whether the recorded key says the snapshot's mask is current: made with these
    ``settings`` from its box and strokes, or imported (or recorded before settings were
    keyed) for the same box and strokes."""
    if recorded is None:
        return False
    if recorded == extract_key(project, snapshot, settings):
        return True
    own = extract_key(project, snapshot)
    return recorded in (own, "import:" + own)


def read_extract_cache(project: Project) -> dict[str, str]:
    """The recorded keys; empty when the file is missing or not a JSON object of strings."""
    try:
        doc = json.loads((project.root / EXTRACT_CACHE).read_text(encoding="utf-8"))
    except (FileNotFoundError, ValueError):
        return {}
    if not isinstance(doc, dict):
        return {}
    return {k: v for k, v in doc.items() if isinstance(k, str) and isinstance(v, str)}


def write_extract_cache(project: Project, keys: dict[str, str]) -> Path:
    """Write the keys atomically (sorted, so the same project gives the same bytes)."""
    return atomic_write_json(project.root / EXTRACT_CACHE, {k: keys[k] for k in sorted(keys)})
