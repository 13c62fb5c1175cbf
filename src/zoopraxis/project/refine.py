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
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.extract import edge_matte
from zoopraxis.io import (MOTION_FILE, MotionFile, Project, atomic_write_bytes, atomic_write_json, check_mask, encode_png,
                          load_project, mask_box, read_mask, read_motion, read_picture, to_uint8, write_motion)
from zoopraxis.project.fingerprints import order_inputs, refine_inputs
from zoopraxis.refine import RefineConfig, Refined, SnapshotCrop, refine_sequence

REFINED = Path("out") / "refined"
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


def snapshot_crop(project: Project, sid: str, pictures: dict) -> SnapshotCrop:
    """A project snapshot cut out of its picture: RGBA with the edge matte of its cut-out
    (:func:`zoopraxis.extract.edge_matte`: soft alpha and the animal's own colours in a band
    along the mask's boundary), cropped to the mask with a small margin, and where that
    crop sits."""
    entry = project.snapshot(sid)
    mask_path = project.root / entry.mask
    if not mask_path.is_file():
        raise InputFileError(f"{project.file}: snapshot {sid!r} has no mask ({entry.mask}); extract it first")
    if entry.image not in pictures:
        pictures[entry.image] = read_picture(project.root / "images" / entry.image).rgb
    rgb = pictures[entry.image]
    mask = check_mask(read_mask(mask_path), rgb.shape, name=f"{mask_path} (snapshot {sid!r})", picture=entry.image)
    x0, y0, x1, y1 = mask_box(mask)
    h, w = mask.shape
    x0, y0 = max(0, x0 - CROP_MARGIN), max(0, y0 - CROP_MARGIN)
    x1, y1 = min(w - 1, x1 + CROP_MARGIN), min(h - 1, y1 + CROP_MARGIN)
    rgba = to_uint8(edge_matte(rgb, mask).rgba()[y0 : y1 + 1, x0 : x1 + 1])
    return SnapshotCrop(sid, rgba, (float(x0), float(y0)))


def current_motion(project: Project) -> tuple[MotionFile, bool]:
    """The project's motion path: ``out/motion.json`` while it fits the project (its
    recorded ``inputs`` match what ordering reads now, and it names only snapshots that take
    part), else ordered now and written. Returns it and whether it was ordered now.

    Raises
    ------
    InputFileError
        A ``motion.json`` that is not one (:func:`zoopraxis.io.read_motion`).
    """
    from zoopraxis.project.order import project_motion

    path = project.root / MOTION_FILE
    usable = {s.id for s in project.snapshots if not s.excluded}
    key = order_inputs(project)
    if path.is_file():
        motion = read_motion(path)
        if motion.order and set(motion.order) <= usable and motion.inputs == key:
            return motion, False
    motion = replace(project_motion(project.root), inputs=key)
    write_motion(path, motion)
    return motion, True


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
    """The ``refined.json`` document."""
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


def refine_project(root: str | os.PathLike, *, config: RefineConfig = RefineConfig()) -> ProjectRefinement:
    """Refine a project's snapshots on its motion path and write ``out/refined/``.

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

    project = load_project(root)
    motion, ordered = current_motion(project)
    order = list(motion.order)
    if len(order) < 2:
        raise ConfigError(f"{project.file}: the motion path has {len(order)} snapshot(s); refinement needs 2")
    ref = _reference(project, order)
    pictures: dict = {}
    extra = _branches(motion, order, {s.id for s in project.snapshots if not s.excluded})
    ids = order + [sid for sid, _ in extra]
    crops = [snapshot_crop(project, sid, pictures) for sid in ids]
    branches = {ids.index(sid): ids.index(parent) for sid, parent in extra}
    refined = refine_sequence(crops, reference=order.index(ref), stable=_polygons(project.stable_region),
                              appearance=_polygons(project.appearance_regions), branches=branches, config=config)
    folder = project.root / REFINED
    files = {folder / f"{sid}.png": encode_png(pic) for sid, pic in zip(refined.ids, refined.pictures)}
    raw = [c.rgba for c in crops]
    posed = pose_only(raw, refined)
    sheet = refine_sheet({"found": as_found(raw, refined), "pose": posed, "refined": refined.pictures}, refined.ids)
    files[folder / "sheet.png"] = encode_png(sheet)
    files[folder / "trajectories.png"] = trajectory_png(posed, refined)
    doc = {**refinement_json(refined, motion, config), "inputs": refine_inputs(project, motion)}
    for path, data in files.items():
        atomic_write_bytes(path, data)
    atomic_write_json(folder / "refined.json", doc)
    keep = set(files) | {folder / "refined.json"}
    for old in folder.glob("*.png"):
        if old not in keep:
            old.unlink()
    return ProjectRefinement(refined, folder, ordered, tuple(sorted(keep)), doc)
