"""``zoopraxis order``: the motion cycle of a project's snapshots or of a folder of masks.

Reads the masks (for a project: the snapshots that are not excluded, with the project's
auxiliary contours, cycle type and seed) and orders them: contours, shape contexts, Eq. 1
distances (the snapshot graph, Xu et al. section 3.1) and the motion cycle (section 3.2,
:func:`zoopraxis.cycle.order_snapshots`).
:func:`project_motion` is the ``motion.json`` that refinement reads (:class:`zoopraxis.io.MotionFile`), and
:func:`current_motion` orders only when what ordering reads has changed.

Conventions: masks are ``bool`` arrays indexed ``[row, col]``, keyed by snapshot id.
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Collection, Mapping, Sequence

import numpy as np

from zoopraxis.cycle import PAPER_SCHEDULE, MotionCycle, OrderConfig, order_snapshots
from zoopraxis.errors import SnapshotSetError
from zoopraxis.io import MotionFile, SnapshotSequence, is_project, list_mask_files, read_mask
from zoopraxis.project.fingerprints import order_inputs
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.shape import (
    DEFAULT_METRIC,
    DEFAULT_TRIM,
    AuxiliaryContour,
    ShapeContextConfig,
    describe_silhouettes,
    distance_matrix,
)

log = logging.getLogger(__name__)


def order_masks(
    masks: Mapping[str, np.ndarray],
    *,
    cycle: str = "auto",
    seed: int | None = 0,
    n_points: int = 100,
    rotation_invariant: bool = False,
    auxiliary: Mapping[str, Sequence[AuxiliaryContour | Mapping]] | None = None,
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

    Parameters
    ----------
    masks : mapping of str to (H, W) bool array
        At least 3 silhouettes, one animal each, keyed by snapshot id.
    cycle : {"auto", "half", "full"}, keyword-only
        An open path (wings flapping), a loop (walking), or decided from the data.
    seed : int or None, keyword-only
        Seed of the annealing (None: a fresh one each call).
    n_points : int, keyword-only
        Outline points sampled per silhouette (over all its pieces, by outline length).
    rotation_invariant : bool, keyword-only
        Shape-context angles relative to the outline's tangent instead of the picture's x axis.
    auxiliary : mapping, optional, keyword-only
        Labelled inner contours per snapshot (paper Fig. 5), matched label to label: lists
        of :class:`~zoopraxis.shape.AuxiliaryContour`, or of ``{"label", "xy"}`` as
        ``project.json`` and :func:`zoopraxis.io.read_auxiliary` have them.
    paper_schedule : bool, keyword-only
        The annealing schedule of the paper's Appendix A instead of ours.
    metric : {"hellinger", "chi2", "euclidean"}, keyword-only
        Histogram distance inside Eq. 1 (``euclidean`` is the paper's literal norm).
    fill : bool, keyword-only
        Put back snapshots the Eq. 5 path misses (False: the paper's path alone).
    trim : float, keyword-only
        Share of the best-matched points left out of Eq. 1's means (0: the paper's plain mean).
    names : mapping of str to str, optional, keyword-only
        How errors name each mask (its file); default its id.
    max_border : float or None, keyword-only
        Largest share of an outline that may lie on the picture's edge (None: 0.25).
    one_animal : bool or collection of str, keyword-only
        Take these masks (True: all) as one animal however their pieces lie.

    Returns
    -------
    MotionCycle
        The order, outliers, extremes, spanning tree, sequences, energy and settings
        (:meth:`MotionCycle.to_json` is ``motion.json``).

    Raises
    ------
    SnapshotSetError
        Fewer than 3 masks, or all the same shape.
    MaskError
        A mask that gives no silhouette, named by its id.
    """
    if len(masks) < 3:
        raise SnapshotSetError(f"expected at least 3 snapshots to order, got {len(masks)}")
    ids, d, contours = snapshot_distances(
        masks, n_points=n_points, rotation_invariant=rotation_invariant, auxiliary=auxiliary, metric=metric,
        trim=trim, names=names, max_border=max_border, one_animal=one_animal)
    if d.max() <= 1e-6:  # histogram distances are O(0.1); round-off leaves ~1e-9
        raise SnapshotSetError(
            "all snapshots have the same shape (every distance is 0); a motion needs different poses"
        )
    config = OrderConfig(cycle=cycle, fill=fill, **({"schedule": PAPER_SCHEDULE} if paper_schedule else {}))
    result = order_snapshots(d, ids, config=config, seed=seed)
    shape_settings = {
        "n_points": n_points, "metric": metric, "trim": trim,
        "rotation_invariant": rotation_invariant,
        "auxiliary_contours": sum(len(v) for v in (auxiliary or {}).values()),
        "silhouettes": {sid: c.note() for sid, c in contours.items() if c.note()},
    }
    return dataclasses.replace(result, settings={**result.settings, **shape_settings})


def snapshot_distances(
    masks: Mapping[str, np.ndarray],
    *,
    n_points: int = 100,
    rotation_invariant: bool = False,
    auxiliary: Mapping[str, Sequence[AuxiliaryContour | Mapping]] | None = None,
    metric: str = DEFAULT_METRIC,
    trim: float = DEFAULT_TRIM,
    names: Mapping[str, str] | None = None,
    max_border: float | None = None,
    one_animal: bool | Collection[str] = False,
) -> tuple[list[str], np.ndarray, dict]:
    """The snapshot graph of a set of masks: contours, shape contexts and Eq. 1 distances
    (what :func:`order_masks` orders; its keywords mean the same).

    Conventions: masks are ``bool`` arrays indexed ``[row, col]``, keyed by snapshot id.

    Returns
    -------
    ids : list of str
        The snapshots, in the order of the matrix's rows.
    distances : (n, n) float64
        Eq. 1 distances.
    contours : dict
        ``{id: contour}`` (:func:`zoopraxis.shape.describe_silhouettes`).
    """
    descs, contours = describe_silhouettes(
        masks, n_points=n_points, auxiliary=auxiliary, names=names, max_border=max_border, one_animal=one_animal,
        config=ShapeContextConfig(rotation_invariant=rotation_invariant),
    )
    return list(descs), distance_matrix(list(descs.values()), metric=metric, trim=trim), contours


def project_options(folder: ProjectFolder, options: dict) -> dict:
    """``options`` of :func:`order_masks` completed with a project's own: its auxiliary
    contours, one-animal flags and border share (each unless given)."""
    project = folder.project
    options = dict(options)
    usable = set(folder.usable())
    aux = {sid: items for sid, items in project.auxiliary.items() if sid in usable}
    if options.get("auxiliary") is None:  # the command line passes None when --aux is not given
        options["auxiliary"] = aux or None
    if options.get("one_animal") is not True:  # the snapshots flagged in project.json
        options["one_animal"] = {s.id for s in project.snapshots if s.one_animal}
    if options.get("max_border") is None:
        options["max_border"] = project.max_border
    return options


def project_masks(folder: ProjectFolder) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """The masks of a project's snapshots that are not excluded (checked against their
    pictures), and their file names.

    Parameters
    ----------
    folder : ProjectFolder

    Returns
    -------
    masks, names : dict, dict
        ``{id: (H, W) bool}`` and ``{id: its file}``.

    Raises
    ------
    SnapshotSetError
        A snapshot that takes part has no mask file yet.
    MaskError
        A mask that is empty or not of its picture's size.
    """
    masks = {sid: folder.mask(sid, missing=SnapshotSetError) for sid in folder.usable()}
    return masks, {sid: str(folder.mask_file(sid)) for sid in masks}


def order_folder(
    source: str | os.PathLike | ProjectFolder, *, cycle: str | None = None, seed: int | None = None, **options
) -> tuple[MotionCycle, dict[str, np.ndarray]]:
    """:func:`order_masks` on a project folder or a folder of mask pictures.

    For a project (``project.json``), the snapshots that are not excluded take part, with
    the project's auxiliary contours, one-animal flags and border share, and ``cycle`` and
    ``seed`` default to the project's.

    Parameters
    ----------
    source : path-like or ProjectFolder
        A project, or a folder of mask pictures (id = file stem; a ``masks/`` subfolder is
        used when present).
    cycle : {"auto", "half", "full"} or None, keyword-only
    seed : int or None, keyword-only
    **options
        The other keywords of :func:`order_masks`.

    Returns
    -------
    MotionCycle, dict
        The motion cycle and the masks (for plots).
    """
    if isinstance(source, ProjectFolder) or is_project(source):
        folder = ProjectFolder.of(source)
        project = folder.project
        masks, names = project_masks(folder)
        options = project_options(folder, options)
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


def project_document(folder: ProjectFolder, result: MotionCycle) -> MotionFile:
    """A project's ``motion.json`` from its ordering: the cycle and the fingerprint of what
    ordering read (``inputs``), so ``zoopraxis animate`` orders again only when that changes.

    Parameters
    ----------
    folder : ProjectFolder
        The project that was ordered.
    result : MotionCycle
        Its ordering (:func:`order_folder`).
    """
    return MotionFile.from_json({**result.to_json(), "inputs": order_inputs(folder)})


def project_motion(root: str | os.PathLike | ProjectFolder) -> MotionFile:
    """The ``motion.json`` of a project (with ``inputs``): :func:`order_folder`'s cycle, or,
    with exactly two snapshots taking part, the only motion there is (``trivial``): a half
    cycle from one to the other and back (a herd photo may have just two animals that
    nothing hides), with no ordering's energy, convergence or settings.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    """
    folder = ProjectFolder.of(root)
    usable = folder.usable()
    if len(usable) == 2:
        a, b = usable
        return MotionFile(cycle="half", order=(a, b), outliers=(), extremes=(a, b), filled=(),
                          seed=folder.project.seed, snapshots=(a, b), tree={},
                          sequences={a: SnapshotSequence((), (a, b)), b: SnapshotSequence((), (b, a))}, trivial=True,
                          inputs=order_inputs(folder))
    from zoopraxis.project.graph import record_graph

    result, _ = order_folder(folder)
    record_graph(folder, result)  # the distances, for a path override
    return project_document(folder, result)


def current_motion(root: str | os.PathLike | ProjectFolder) -> tuple[MotionFile, bool]:
    """The project's motion path: ``out/motion.json`` while it fits the project (its
    recorded ``inputs`` match what ordering reads now, and it names only snapshots that take
    part), else ordered now and written.

    A path override (``"override": true``, :mod:`zoopraxis.project.override`) is kept while
    every snapshot on it takes part: when the inputs changed it is rebuilt (energy, tree and
    sequences for the project as it is) with its own order and cycle. When a snapshot on it
    was removed or excluded it is dropped, with a warning naming them, and the project is
    ordered again.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.

    Returns
    -------
    MotionFile, bool
        The motion path, and whether it was ordered now.

    Raises
    ------
    InputFileError
        A ``motion.json`` that is not one (:func:`zoopraxis.io.read_motion`).
    """
    folder = ProjectFolder.of(root)
    motion = folder.read_motion()
    usable = set(folder.usable())
    if motion is not None and motion.override:
        gone = [sid for sid in motion.order if sid not in usable or not folder.has_mask(sid)]
        if not gone:
            if motion.inputs == order_inputs(folder):
                return motion, False
            from zoopraxis.project.override import override_motion

            motion = override_motion(folder, motion.order, motion.cycle)
            folder.write_motion(motion)
            return motion, True
        log.warning("%s: the path override is dropped: %s on it no longer take%s part (removed, excluded or "
                    "without a mask); ordering again", folder.motion_file, ", ".join(map(repr, gone)),
                    "s" if len(gone) == 1 else "")
    elif (motion is not None and motion.order and set(motion.order) <= usable
            and motion.inputs == order_inputs(folder)):
        return motion, False
    motion = project_motion(folder)
    folder.write_motion(motion)
    return motion, True
