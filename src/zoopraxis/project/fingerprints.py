"""Fingerprints of what a stage reads, recorded in what it writes (``inputs``), so that
``zoopraxis animate`` runs a stage again only when they changed: SHA-256 digests of the
bytes and settings involved.
"""

from __future__ import annotations

import hashlib
import json

from zoopraxis.io import MotionFile, Project


def _digest(parts) -> str:
    h = hashlib.sha256()
    for part in parts:
        h.update(part if isinstance(part, bytes) else json.dumps(part, sort_keys=True).encode())
        h.update(b"\0")
    return h.hexdigest()[:32]


def order_inputs(project: Project) -> str:
    """Fingerprint of what ordering reads."""
    parts = [project.cycle, project.seed, project.auxiliary]
    for s in sorted(project.snapshots, key=lambda s: s.id):
        if not s.excluded and (project.root / s.mask).is_file():
            parts += [s.id, (project.root / s.mask).read_bytes()]
    return _digest(parts)


def refine_inputs(project: Project, motion: MotionFile) -> str:
    """Fingerprint of what refinement reads: the motion path and tree, the regions, and per
    snapshot its mask and the picture in ``images/`` its cut-out is taken from."""
    regions = [None if r is None else r.to_json() for r in (project.stable_region, project.appearance_regions)]
    parts = [list(motion.order), dict(motion.tree), regions]
    pictures: dict[str, str] = {}
    known = {s.id: s for s in project.snapshots}
    for sid in motion.snapshots:
        mask = project.root / "masks" / f"{sid}.png"
        if mask.is_file():
            parts += [sid, mask.read_bytes()]
        entry = known.get(sid)
        if entry is not None:
            picture = project.root / "images" / entry.image
            if entry.image not in pictures:
                pictures[entry.image] = _digest([picture.read_bytes()]) if picture.is_file() else "missing"
            parts += [entry.image, pictures[entry.image]]
    return _digest(parts)
