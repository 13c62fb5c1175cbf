"""The user's motion path: a path chosen by hand instead of the optimiser's (the studio's
override: drag to reorder, add or remove a snapshot).

:func:`path_energy_of` is the Eq. 2-5 energy of a candidate path with the distances,
normalisation (the largest distance between inliers) and weights the ordering used
(:func:`zoopraxis.project.graph.project_graph`), so it compares with the optimiser's;
:func:`override_motion` is the ``motion.json`` of that path, marked ``"override": true``:
its energy, and the outliers, spanning tree and sequences rebuilt for it as
:func:`zoopraxis.cycle.order_snapshots` builds them (the tree grown from the path, the
inliers off it first, then the outliers; every snapshot off the path reaches it through the
tree), ``filled`` empty, no ``converged``. Graph outliers the user put on the path are no
longer outliers. The extremes stay the graph's (its two most distant inliers).

:func:`zoopraxis.project.order.current_motion` keeps an override: while every snapshot on it
still takes part it is rebuilt for the project as it is (a mask made again, a snapshot
added, another seed or cycle setting), with its own order and cycle; when one is removed or
excluded it is dropped, with a warning naming them, and the project is ordered again.

Conventions: snapshot ids are strings; ``order`` is in motion order (a full cycle closes
from the last back to the first).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from zoopraxis.cycle import Energy, motion_sequence, spanning_tree
from zoopraxis.errors import ConfigError
from zoopraxis.io import MOTION_CYCLES, MotionFile, SnapshotSequence
from zoopraxis.project.fingerprints import order_inputs
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.project.graph import ProjectGraph, project_graph


def check_path(folder: ProjectFolder, order, cycle) -> tuple[tuple[str, ...], str]:
    """A user's path checked against the project: ids of snapshots that take part (not
    excluded, with a mask), no repeats, at least 2 (3 for a full cycle).

    Parameters
    ----------
    folder : ProjectFolder
    order : sequence of str
        Snapshot ids in motion order.
    cycle : {"half", "full"}

    Returns
    -------
    order, cycle : tuple of str, str

    Raises
    ------
    ConfigError
        One line naming the key (``order[2]``, ``cycle``) and the reason.
    """
    if not isinstance(cycle, str) or cycle not in MOTION_CYCLES:
        raise ConfigError(f"cycle: expected 'half' or 'full', got {cycle!r}")
    if isinstance(order, (str, bytes)) or not isinstance(order, Sequence):
        raise ConfigError(f"order: expected a list of snapshot ids, got {type(order).__name__}")
    known = {s.id: s for s in folder.project.snapshots}
    seen: dict[str, int] = {}
    for k, sid in enumerate(order):
        where = f"order[{k}]"
        if not isinstance(sid, str):
            raise ConfigError(f"{where}: expected a snapshot id, got {sid!r}")
        if sid not in known:
            raise ConfigError(f"{where}: {sid!r} is not a snapshot of {folder.file}")
        if known[sid].excluded:
            raise ConfigError(f"{where}: snapshot {sid!r} is excluded; include it first")
        if folder.mask_bytes(sid) is None:  # read once: the graph's fingerprint reads it again
            raise ConfigError(f"{where}: snapshot {sid!r} has no mask yet; extract it first")
        if sid in seen:
            raise ConfigError(f"{where}: {sid!r} is already order[{seen[sid]}]; a path visits a snapshot once")
        seen[sid] = k
    need = 3 if cycle == "full" else 2
    if len(order) < need:
        raise ConfigError(f"order: a {cycle} cycle needs at least {need} snapshots, got {len(order)}")
    return tuple(order), cycle


def path_energy_of(root: str | os.PathLike | ProjectFolder, order, cycle: str) -> tuple[Energy, ProjectGraph]:
    """The Eq. 2-5 energy of a user's path, comparable to the optimiser's.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    order : sequence of str
        Snapshot ids in motion order (:func:`check_path`).
    cycle : {"half", "full"}

    Returns
    -------
    Energy, ProjectGraph
        The terms, and the graph they were computed on (its ``optimised``: the ordering's
        own path and energy, where recorded).

    Raises
    ------
    ConfigError
        A path :func:`check_path` refuses.
    """
    folder = ProjectFolder.of(root)
    order, cycle = check_path(folder, order, cycle)
    graph = project_graph(folder)
    return graph.energy(order, cycle), graph


def override_motion(root: str | os.PathLike | ProjectFolder, order, cycle: str) -> MotionFile:
    """The ``motion.json`` of a user's path (``"override": true``), with its energy, and
    the outliers, spanning tree and sequences rebuilt for it.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    order : sequence of str
        Snapshot ids in motion order (:func:`check_path`).
    cycle : {"half", "full"}

    Returns
    -------
    MotionFile
        Not written (``folder.write_motion`` writes it).

    Raises
    ------
    ConfigError
        A path :func:`check_path` refuses.
    """
    folder = ProjectFolder.of(root)
    order, cycle = check_path(folder, order, cycle)
    graph = project_graph(folder)
    ids, d = graph.ids, graph.distances
    path = [graph.index[sid] for sid in order]
    on = set(path)
    outlier = graph.outliers
    parent = spanning_tree(d, path, nodes=np.flatnonzero(~outlier))  # the inliers first, as ordering does
    parent.update(spanning_tree(d, path + list(parent)))
    sequences = {}
    for k, sid in enumerate(ids):
        seq = motion_sequence(k, path, parent, closed=cycle == "full")
        sequences[sid] = SnapshotSequence(tuple(ids[i] for i in seq.lead_in), tuple(ids[i] for i in seq.loop))
    energy = graph.energy(order, cycle)
    return MotionFile(
        cycle=cycle, order=order,
        outliers=tuple(ids[i] for i in np.flatnonzero(outlier) if i not in on),
        extremes=graph.extremes if len(ids) >= 2 else tuple(order[:2]), filled=(), seed=folder.project.seed,
        snapshots=ids, tree=dict(sorted((ids[c], ids[p]) for c, p in parent.items())), sequences=sequences,
        energy={k: round(v, 6) for k, v in energy.to_dict().items()}, settings=dict(sorted(graph.settings.items())),
        inputs=order_inputs(folder), override=True,
    )


def override_graph_png(root: str | os.PathLike | ProjectFolder, motion: MotionFile) -> bytes:
    """The snapshot graph drawn with a user's path (:func:`zoopraxis.viz.render_graph_png`:
    the path, its spanning tree, the extremes and outliers, the silhouettes as nodes).

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    motion : MotionFile
        Its override (:func:`override_motion`).

    Returns
    -------
    bytes
        A PNG.
    """
    from zoopraxis.cycle import MotionCycle
    from zoopraxis.project.order import project_masks
    from zoopraxis.viz import render_graph_png

    folder = ProjectFolder.of(root)
    graph = project_graph(folder)
    masks, _ = project_masks(folder)
    energy = Energy(**motion.energy)
    drawn = MotionCycle(ids=graph.ids, distances=graph.distances, cycle=motion.cycle, decision=None,
                        order=motion.order, outliers=motion.outliers, extremes=motion.extremes, energy=energy,
                        converged=True, seed=motion.seed, parent=dict(motion.tree))
    title = (f"your {motion.cycle} cycle: {len(motion.order)} of {len(graph.ids)} snapshots on the motion path, "
             f"energy {energy.total:.3f}")
    return render_graph_png(drawn, masks, title=title)
