"""A project's snapshot graph kept beside its motion path: ``out/graph.json``.

The Eq. 1 distances are what ordering spends its time on besides the annealing; the path
override (:mod:`zoopraxis.project.override`) needs them again for every candidate path, so
each ordering of a project records them, with the settings that made them, the ordering's
own path and energy, and the fingerprint of what they were computed from
(:func:`zoopraxis.project.fingerprints.graph_inputs`: the masks, the auxiliary contours,
the border share, the one-animal flags and the shape settings, not the cycle type nor the
seed). :func:`project_graph` answers from it while the fingerprint matches, and otherwise
computes the distances again from the masks (as ordering does) and records them.
``graph.json`` is a cache: one that cannot be read is computed again, never an error.

Conventions: snapshot ids are strings; the matrix's rows follow ``ids``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from zoopraxis.cycle import Energy, MotionCycle, extremal_pair, find_outliers, path_energy
from zoopraxis.cycle._energy import LAMBDA1, LAMBDA2
from zoopraxis.io import atomic_write_json
from zoopraxis.project.fingerprints import graph_inputs
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.shape import DEFAULT_METRIC, DEFAULT_TRIM

#: ``graph.json`` relative to a project folder.
GRAPH_FILE = Path("out") / "graph.json"
#: The settings that make the distances and the energy, and their defaults (those of
#: :func:`zoopraxis.project.order.order_masks` and :class:`zoopraxis.cycle.OrderConfig`).
GRAPH_SETTINGS = {"n_points": 100, "metric": DEFAULT_METRIC, "trim": DEFAULT_TRIM, "rotation_invariant": False,
                  "outlier_c": 2.0, "lambda1": LAMBDA1, "lambda2": LAMBDA2}
_SHAPE = ("n_points", "metric", "trim", "rotation_invariant")


def graph_settings(settings: Mapping | None) -> dict:
    """:data:`GRAPH_SETTINGS` with the values an ordering recorded (``motion.json``'s
    ``settings``; None: the defaults)."""
    given = settings or {}
    return {key: given.get(key, default) for key, default in GRAPH_SETTINGS.items()}


@dataclass(frozen=True)
class ProjectGraph:
    """The snapshot graph of a project's snapshots that take part.

    Attributes
    ----------
    ids : tuple of str
        The snapshots, in the order of the matrix's rows.
    distances : (n, n) float64
        Eq. 1 distances.
    settings : dict
        :data:`GRAPH_SETTINGS` as used.
    optimised : dict or None
        ``{"cycle", "order", "energy"}`` of the ordering that recorded the graph (None when
        it was computed again from the masks).
    """

    ids: tuple[str, ...]
    distances: np.ndarray
    settings: dict
    optimised: dict | None = None

    @cached_property
    def index(self) -> dict[str, int]:
        """``{id: row}``."""
        return {sid: k for k, sid in enumerate(self.ids)}

    @cached_property
    def outliers(self) -> np.ndarray:
        """(n,) bool: the outliers of section 3.2 (:func:`zoopraxis.cycle.find_outliers`
        with the ordering's threshold); none with fewer than 3 snapshots."""
        if len(self.ids) < 3:
            return np.zeros(len(self.ids), bool)
        return find_outliers(self.distances, c=self.settings["outlier_c"])

    @cached_property
    def scale(self) -> float:
        """The energy's normalisation: the largest distance between inliers, as ordering
        divides by (:func:`zoopraxis.cycle.order_snapshots`)."""
        inl = np.flatnonzero(~self.outliers)
        return float(self.distances[np.ix_(inl, inl)].max())

    @cached_property
    def extremes(self) -> tuple[str, str]:
        """The two most distant inliers, as ordering names them."""
        a, b = extremal_pair(self.distances, inliers=~self.outliers)
        return self.ids[a], self.ids[b]

    def energy(self, order, cycle: str) -> Energy:
        """Eq. 2-5 of a path (ids on the graph, no repeats) with the ordering's distances,
        normalisation and weights: comparable to the optimiser's energy.

        Parameters
        ----------
        order : sequence of str
            Snapshot ids in motion order.
        cycle : {"half", "full"}
            A full cycle closes from the last back to the first.
        """
        s = self.settings
        return path_energy(self.distances, [self.index[sid] for sid in order], closed=cycle == "full",
                           lambda1=s["lambda1"], lambda2=s["lambda2"], scale=self.scale)


def record_graph(folder: ProjectFolder, result: MotionCycle) -> Path:
    """Write ``out/graph.json`` from an ordering of the project as it is
    (:func:`zoopraxis.project.order.order_folder` with the project's own options).

    Parameters
    ----------
    folder : ProjectFolder
    result : MotionCycle

    Returns
    -------
    Path
        The file written (atomically).
    """
    settings = graph_settings(result.settings)
    optimised = {"cycle": result.cycle, "order": list(result.order), "energy": result.energy.to_dict()}
    return _write(folder, ProjectGraph(tuple(result.ids), result.distances, settings, optimised))


def _write(folder: ProjectFolder, graph: ProjectGraph) -> Path:
    doc = {"key": graph_inputs(folder, graph.settings), "ids": list(graph.ids),
           "distances": np.asarray(graph.distances, np.float64).tolist(), "settings": graph.settings}
    if graph.optimised is not None:
        doc["optimised"] = graph.optimised
    return atomic_write_json(folder.root / GRAPH_FILE, doc)


def _read(folder: ProjectFolder, settings: dict | None) -> ProjectGraph | None:
    try:
        doc = json.loads((folder.root / GRAPH_FILE).read_bytes())
        settings = graph_settings(doc["settings"]) if settings is None else settings
        if doc["settings"] != settings or doc["key"] != graph_inputs(folder, settings):
            return None
        ids = tuple(str(s) for s in doc["ids"])
        d = np.asarray(doc["distances"], np.float64)
        if d.shape != (len(ids), len(ids)) or sorted(ids) != sorted(folder.usable()):
            return None
        optimised = doc.get("optimised")
        return ProjectGraph(ids, d, settings, optimised if isinstance(optimised, dict) else None)
    except (OSError, ValueError, KeyError, TypeError):  # a cache: computed again
        return None


def project_graph(root, *, settings: Mapping | None = None) -> ProjectGraph:
    """The snapshot graph of a project: ``out/graph.json`` while it fits, else computed from
    the masks of the snapshots that take part (as :func:`zoopraxis.project.order.order_folder`
    does) and recorded.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    settings : mapping, optional, keyword-only
        The ordering's settings (default: those ``graph.json`` was recorded with while it
        fits; else those of ``out/motion.json``, else :data:`GRAPH_SETTINGS`).

    Returns
    -------
    ProjectGraph

    Raises
    ------
    SnapshotSetError
        A snapshot that takes part has no mask yet.
    MaskError
        A mask that gives no silhouette.
    """
    from zoopraxis.errors import ZoopraxisError
    from zoopraxis.project.order import project_masks, project_options, snapshot_distances

    folder = ProjectFolder.of(root)
    graph = _read(folder, None if settings is None else graph_settings(settings))
    if graph is not None:  # recorded with these settings (by default: the last ordering's)
        return graph
    if settings is None:
        try:
            motion = folder.read_motion()
        except ZoopraxisError:  # a broken motion.json: the defaults
            motion = None
        settings = None if motion is None else motion.settings
    settings = graph_settings(settings)
    masks, names = project_masks(folder)
    options = project_options(folder, {key: settings[key] for key in _SHAPE})
    ids, d, _ = snapshot_distances(masks, names=names, **options)
    graph = ProjectGraph(tuple(ids), d, settings)
    _write(folder, graph)
    return graph
