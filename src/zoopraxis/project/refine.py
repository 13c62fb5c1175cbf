"""``zoopraxis refine PROJECT``: consistency refinement of a project's ordered snapshots.

Reads the project, its masks and pictures and the motion path in ``out/motion.json``
(ordering first when that file is missing or names snapshots the project no longer has),
refines the snapshots on the path (:func:`zoopraxis.refine.refine_sequence`) and writes
``out/refined/``: one RGBA picture per snapshot on the common canvas, ``refined.json``
(canvas, pose maps, morphology, timings), ``sheet.png`` (the snapshots as found, after the
pose step and refined) and ``trajectories.png`` (paper Fig. 9). Every file is encoded
before any is written, each is written atomically, and pictures of snapshots no longer on
the path are removed after.

Conventions: points, polygons and origins are ``(x, y)`` float64 pixels; an affine map is
``(2, 3)`` acting on ``[x, y, 1]``.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.extract import edge_matte
from zoopraxis.io import MotionFile, Project, encode_png, encode_refined, mask_box, to_uint8
from zoopraxis.project.fingerprints import refine_inputs
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.project.order import current_motion
from zoopraxis.refine import RefineConfig, Refined, SnapshotCrop, refine_sequence

#: Transparent pixels kept around each cut-out.
CROP_MARGIN = 4


@dataclass(frozen=True)
class ProjectRefinement:
    """What :func:`refine_project` did.

    Attributes
    ----------
    refined : Refined
    folder : Path
        ``PROJECT/out/refined``.
    ordered : bool
        The motion path was computed first (``out/motion.json`` was missing or stale).
    files : tuple of Path
        Everything written.
    doc : dict
        What ``refined.json`` holds.
    """

    refined: Refined
    folder: Path
    ordered: bool
    files: tuple[Path, ...]
    doc: dict


def snapshot_crop(folder: ProjectFolder, sid: str) -> SnapshotCrop:
    """A project snapshot cut out of its picture: RGBA with the edge matte of its cut-out
    (:func:`zoopraxis.extract.edge_matte`: soft alpha and the animal's own colours in a band
    along the mask's boundary), cropped to the mask with a small margin, and where that
    crop sits (``(x, y)`` of the crop's top-left pixel in the picture).

    Parameters
    ----------
    folder : ProjectFolder
    sid : str
        The snapshot.

    Raises
    ------
    InputFileError
        The snapshot has no mask.
    MaskError
        An empty mask, or one not of its picture's size.
    """
    mask = folder.mask(sid)
    rgb = folder.picture(folder.snapshot(sid).image)
    x0, y0, x1, y1 = mask_box(mask)
    h, w = mask.shape
    x0, y0 = max(0, x0 - CROP_MARGIN), max(0, y0 - CROP_MARGIN)
    x1, y1 = min(w - 1, x1 + CROP_MARGIN), min(h - 1, y1 + CROP_MARGIN)
    rgba = to_uint8(edge_matte(rgb, mask).rgba()[y0 : y1 + 1, x0 : x1 + 1])
    return SnapshotCrop(sid, rgba, (float(x0), float(y0)))


def _branches(motion: MotionFile, order: list[str], usable: set[str]) -> list[tuple[str, str]]:
    """``(id, parent)`` of the snapshots off the motion path, parents first (they walk the
    spanning tree of ``motion.json`` to the path)."""
    tree = motion.tree
    placed, out = set(order), []
    pending = [s for s in motion.snapshots if s in usable and s not in placed and s in tree]
    while pending:
        ready = [s for s in pending if tree[s] in placed]
        if not ready:
            break  # a parent excluded since ordering: such snapshots wait for the next order
        for s in ready:
            out.append((s, tree[s]))
            placed.add(s)
        pending = [s for s in pending if s not in placed]
    return out


def _reference(project: Project, order: list[str]) -> str:
    marked = [r.snapshot for r in (project.stable_region, project.appearance_regions) if r is not None]
    ref = marked[0] if marked else order[0]
    if ref not in order:
        entry = project.snapshot(ref)
        why = "it is excluded" if entry.excluded else "it is not on the motion path (an outlier)"
        raise ConfigError(f"{project.file}: the regions are marked on snapshot {ref!r}, but {why}; mark them "
                          f"on one of {', '.join(order)}")
    return ref


def _polygons(region) -> list[np.ndarray] | None:
    return None if region is None else [np.asarray(p, dtype=np.float64) for p in region.polygons]


def refinement_json(r: Refined, motion: MotionFile, config: RefineConfig) -> dict:
    """The ``refined.json`` document (without ``inputs``; :class:`zoopraxis.io.RefinedFile`).

    Parameters
    ----------
    r : Refined
        The refinement.
    motion : MotionFile
        The motion path it followed.
    config : RefineConfig
        Its settings.
    """
    shift = np.linalg.norm(r.points[: r.path] - r.tracks[: r.path], axis=2)
    return {
        "reference": r.ids[r.reference],
        "order": list(r.ids[: r.path]),
        "branches": dict(r.branches),
        "cycle": motion.cycle,
        "canvas": {"origin": list(r.origin), "scale": r.scale,
                   "size": [r.pictures[0].shape[1], r.pictures[0].shape[0]],
                   "frame": "the reference's picture times scale, (x, y) pixels; canvas pixel [0, 0] is at origin"},
        "snapshots": {sid: {"file": f"{sid}.png", "pose": np.round(r.affines[k], 6).tolist(),
                            "placement": np.round(r.placements[k], 6).tolist(),
                            "rest": np.round(r.rest(k), 6).tolist(),
                            "points": np.round(r.points[k], 2).tolist()}
                      for k, sid in enumerate(r.ids)},
        "pose": {"model": config.pose, "used": dict(zip(r.ids, r.pose))},
        "stable": {"from": r.stable_from, "points": int(len(r.stable)), "of": int(r.tracks.shape[1])},
        "morphology": {"control_points": r.regression.control_points,
                       "params": np.round(r.regression.params, 6).tolist(),
                       "iterations": r.regression.iterations,
                       "mean_shift_px": round(float(shift.mean()), 3), "max_shift_px": round(float(shift.max()), 3),
                       "outlier_share": round(float((r.regression.weights < 0.5).mean()), 4)},
        "appearance": list(r.appearance),
        "settings": asdict(config),
        "seconds": {k: round(v, 4) for k, v in r.seconds.items()},
    }


def refine_project(root: str | os.PathLike | ProjectFolder, *,
                   config: RefineConfig = RefineConfig()) -> ProjectRefinement:
    """Refine a project's snapshots on its motion path and write ``out/refined/``.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project (ordered first when ``out/motion.json`` is missing or stale).
    config : RefineConfig, keyword-only
        The refinement's settings.

    Raises
    ------
    InputFileError
        A broken project, a missing mask.
    MaskError
        An empty mask, a mask of the wrong size.
    ConfigError
        Regions marked on a snapshot that is not on the path, a stable region holding too
        few outline points, a pose fit that distorts a snapshot.
    """
    from zoopraxis.viz import as_found, pose_only, refine_sheet, trajectory_png

    folder = ProjectFolder.of(root)
    project = folder.project
    motion, ordered = current_motion(folder)
    order = list(motion.order)
    if len(order) < 2:
        raise ConfigError(f"{project.file}: the motion path has {len(order)} snapshot(s); refinement needs 2")
    ref = _reference(project, order)
    extra = _branches(motion, order, {s.id for s in project.snapshots if not s.excluded})
    ids = order + [sid for sid, _ in extra]
    crops = [snapshot_crop(folder, sid) for sid in ids]
    branches = {ids.index(sid): ids.index(parent) for sid, parent in extra}
    refined = refine_sequence(crops, reference=order.index(ref), stable=_polygons(project.stable_region),
                              appearance=_polygons(project.appearance_regions), branches=branches, config=config)
    out = folder.refined_dir
    files = {out / f"{sid}.png": encode_png(pic) for sid, pic in zip(refined.ids, refined.pictures)}
    raw = [c.rgba for c in crops]
    posed = pose_only(raw, refined)
    sheet = refine_sheet({"found": as_found(raw, refined), "pose": posed, "refined": refined.pictures}, refined.ids)
    files[out / "sheet.png"] = encode_png(sheet)
    files[out / "trajectories.png"] = trajectory_png(posed, refined)
    doc = {**refinement_json(refined, motion, config), "inputs": refine_inputs(folder, motion)}
    files[folder.refined_file] = encode_refined(doc, name=str(folder.refined_file))  # never what cannot be read
    folder.write_files(files)
    keep = set(files)
    for old in out.glob("*.png"):
        if old not in keep:
            old.unlink()
    return ProjectRefinement(refined, out, ordered, tuple(sorted(keep)), doc)
