"""Importing masks made elsewhere into a project (``zoopraxis import-masks``).

Each mask picture becomes the mask of the snapshot named by its file stem: ``masks/<id>.png``
(1-bit), the RGBA cut-out ``out/snapshots/<id>.png`` and, for a new id, a snapshot entry in
``project.json`` whose box is the mask's bounding box. The imported masks are recorded in
``out/extract.json`` with their snapshot's current key, so ``zoopraxis extract PROJECT``
leaves them alone until the user changes the box, the strokes or the brush of that snapshot
(or passes ``--force``).

Conventions: masks are ``bool`` arrays indexed ``[row, col]``, the size of their picture;
boxes are ``(x0, y0, x1, y1)`` pixels, ``x`` the column, ``y`` the row, both corners inside.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.extract import Extraction
from zoopraxis.io import SnapshotEntry, check_mask, is_snapshot_id, list_mask_files, mask_box, read_mask
from zoopraxis.io._masks import MIN_MASK_PIXELS
from zoopraxis.project.files import extraction_files
from zoopraxis.project.fingerprints import import_key
from zoopraxis.project.folder import ProjectFolder


@dataclass(frozen=True)
class MaskImport:
    """What :func:`import_masks` did.

    Attributes
    ----------
    added : tuple of str
        New snapshots (one per mask whose name no snapshot had).
    replaced : tuple of str
        Existing snapshots whose mask was replaced.
    images : dict
        ``{id: picture}`` for every imported mask.
    """

    added: tuple[str, ...]
    replaced: tuple[str, ...]
    images: dict[str, str]


def _box_of(mask: np.ndarray, shape: tuple[int, int]) -> tuple[float, float, float, float]:
    """The mask's bounding box, widened by a pixel where it is one pixel thin (a box needs
    ``x0 < x1`` and ``y0 < y1``). ``shape`` is ``(rows, cols)``."""
    x0, y0, x1, y1 = mask_box(mask)
    rows, cols = shape
    if x0 == x1:
        x0, x1 = (x0, x1 + 1) if x1 + 1 < cols else (x0 - 1, x1)
    if y0 == y1:
        y0, y1 = (y0, y1 + 1) if y1 + 1 < rows else (y0 - 1, y1)
    return float(x0), float(y0), float(x1), float(y1)


def import_masks(
    root: str | os.PathLike | ProjectFolder, source: str | os.PathLike, *, image: str | None = None
) -> MaskImport:
    """Make every mask picture in ``source`` a mask of the project at ``root``.

    A mask named like an existing snapshot replaces that snapshot's mask and is checked
    against that snapshot's picture; the snapshot keeps its box, strokes and flags (one
    without a box gets the mask's bounding box). Any other name becomes a new snapshot of
    ``image`` (needed when the project has several pictures) whose box is the mask's
    bounding box. Everything is read and checked before anything is written.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project folder.
    source : path-like
        A folder of mask pictures (PNG, GIF, BMP, TIFF, WebP; 1-bit, grey, palette, RGB or
        RGBA; see :func:`zoopraxis.io.read_mask`), or a folder with a ``masks/`` subfolder
        (another project).
    image : str, optional, keyword-only
        The picture, a file name in ``images/``, of the new snapshots.

    Raises
    ------
    ConfigError
        ``image`` is not one of the project's pictures, or it is needed and missing.
    InputFileError
        A mask that cannot be read, or whose name is not a valid snapshot id.
    MaskError
        An empty mask, or one whose size is not its picture's (named with both sizes).
    """
    folder = ProjectFolder.of(root)
    project = folder.project
    if image is not None and image not in project.images:
        raise ConfigError(
            f"{project.file}: image {image!r} is not one of the project's pictures "
            f"({', '.join(project.images)})"
        )
    files = list_mask_files(source)
    existing = {s.id: s for s in project.snapshots}
    bad = [p for sid, p in files.items() if not is_snapshot_id(sid)]
    if bad:
        raise InputFileError(
            f"{bad[0]}: {bad[0].stem!r} is not a valid snapshot id (letters, digits, _ . -, "
            "at most 64, starting with a letter or digit); rename the file"
        )
    new = [sid for sid in files if sid not in existing]
    if new and image is None:
        if len(project.images) != 1:
            raise ConfigError(
                f"{project.file}: the project has {len(project.images)} pictures "
                f"({', '.join(project.images)}); say which one the new snapshots "
                f"{', '.join(new[:3])}{' ...' if len(new) > 3 else ''} belong to (--image NAME)"
            )
        image = project.images[0]
    results: dict[str, Extraction] = {}
    images: dict[str, str] = {}
    snapshots = list(project.snapshots)
    for sid, path in files.items():
        picture = existing[sid].image if sid in existing else image
        rows, cols = folder.picture(picture).shape[:2]
        mask = check_mask(read_mask(path), (rows, cols), name=str(path), picture=f"its picture {picture}",
                          least=MIN_MASK_PIXELS, full=False)
        box = _box_of(mask, (rows, cols))
        if sid in existing:
            s = existing[sid]
            if s.box is None:
                snapshots[snapshots.index(s)] = replace(s, box=box)  # its flags and strokes stay
        else:
            snapshots.append(SnapshotEntry(sid, picture, box))
        x0, y0, x1, y1 = (int(v) for v in box)
        results[sid] = Extraction(mask=mask, alpha=mask.astype(np.float32), box=(x0, y0, x1, y1))
        images[sid] = picture
    updated = project.with_snapshots(snapshots)
    keys = folder.read_extract_cache()
    for sid in files:
        keys[sid] = import_key(folder, updated.snapshot(sid))
    encoded = extraction_files(folder.root / "masks", folder.cutouts_dir,
                               {sid: folder.picture(images[sid]) for sid in results}, results)
    if updated != project:
        folder.save(updated)
    folder.write_files(encoded, masks={sid: r.mask for sid, r in results.items()})
    folder.write_extract_cache(keys)
    return MaskImport(added=tuple(new), replaced=tuple(sid for sid in files if sid in existing),
                      images=images)
