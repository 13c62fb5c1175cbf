"""``motion.json``: a project's motion cycle, read and written in one place.

``zoopraxis order`` writes it (``out/motion.json`` of a project, or where ``--json`` says),
refinement writes it when it orders first, and refinement, rendering and the demo read it.
Its keys are a contract (DESIGN.md "motion.json"): ``cycle``, ``order``, ``outliers``,
``extremes``, ``filled``, ``seed``, ``snapshots``, ``tree`` and ``sequences`` always;
``energy``, ``converged`` and ``settings`` from an ordering; ``cycle_decision`` when the cycle
type was decided from the data; ``trivial`` for the one motion two snapshots have; ``inputs``
(the fingerprint of what ordering read) in a project; ``override`` (true) when the path is
the user's, not the optimiser's (:func:`zoopraxis.project.override.override_motion`: its
energy is that path's, with the ordering's distances, and no ``converged``). Every read validates the whole
document; a key that is missing, unknown or of the wrong type is refused in one line that
names the file and the key.

Conventions: snapshot ids are strings; ``order`` is in motion order (a full cycle closes
from the last back to the first).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.errors import InputFileError
from zoopraxis.io._atomic import atomic_write_json
from zoopraxis.io._json_reader import JsonReader, read_json

#: ``motion.json`` relative to a project folder.
MOTION_FILE = Path("out") / "motion.json"
#: The cycle types a motion path can have.
MOTION_CYCLES = ("half", "full")
_REQUIRED = {"cycle", "order", "outliers", "extremes", "filled", "seed", "snapshots", "tree", "sequences"}
_OPTIONAL = ("energy", "converged", "settings", "cycle_decision", "trivial", "inputs", "override")
_REMEDY = "; delete it to order again"


@dataclass(frozen=True)
class SnapshotSequence:
    """One individual's motion: ``lead_in`` played once (its walk through the spanning tree
    to the path), then ``loop`` over and over.

    Attributes
    ----------
    lead_in : tuple of str
        Snapshot ids played once.
    loop : tuple of str
        Snapshot ids played over and over.
    """

    lead_in: tuple[str, ...]
    loop: tuple[str, ...]


@dataclass(frozen=True)
class MotionFile:
    """The contents of a ``motion.json``.

    Attributes
    ----------
    cycle : {"half", "full"}
    order : tuple of str
        The snapshots on the motion path, in motion order.
    outliers, extremes, filled : tuple of str
        Snapshots set aside, the two most distant inliers, snapshots put back into the
        Eq. 5 path.
    seed : int
    snapshots : tuple of str
        Every snapshot that was ordered.
    tree : dict
        ``{id: parent id}`` of the spanning tree, for every snapshot off the path.
    sequences : dict
        ``{id: SnapshotSequence}`` for every snapshot.
    energy : dict or None
        The Eq. 5 terms of the path (``total``, ``local``, ``uniformity``, ``distinction``).
    converged : bool or None
    settings : dict or None
        Every resolved setting of the ordering.
    cycle_decision : dict or None
        How ``cycle="auto"`` decided.
    trivial : bool or None
        True for the motion of exactly two snapshots (no ordering ran).
    inputs : str or None
        Fingerprint of what ordering read (a project's ``out/motion.json``).
    override : bool or None
        True when ``order`` is the user's path (the studio's override), not the optimiser's.
    """

    cycle: str
    order: tuple[str, ...]
    outliers: tuple[str, ...]
    extremes: tuple[str, ...]
    filled: tuple[str, ...]
    seed: int
    snapshots: tuple[str, ...]
    tree: dict[str, str]
    sequences: dict[str, SnapshotSequence]
    energy: dict[str, float] | None = None
    converged: bool | None = None
    settings: dict | None = None
    cycle_decision: dict | None = None
    trivial: bool | None = None
    inputs: str | None = None
    override: bool | None = None

    @classmethod
    def from_json(cls, doc: Mapping, *, name: str = "motion.json") -> "MotionFile":
        """Validate a decoded ``motion.json`` document (e.g. :meth:`MotionCycle.to_json`).

        Parameters
        ----------
        doc : mapping
            The document.
        name : str, keyword-only
            How errors name it.

        Returns
        -------
        MotionFile

        Raises
        ------
        InputFileError
            A key missing, unknown or of the wrong type, named with its path
            (``sequences.h01.loop[2]``).
        """
        return _parse(doc, name, "")

    def to_json(self) -> dict:
        """The JSON document: the keys always present, and each optional one that is not None."""
        out = {
            "cycle": self.cycle, "order": list(self.order), "outliers": list(self.outliers),
            "extremes": list(self.extremes), "filled": list(self.filled), "seed": self.seed,
            "snapshots": list(self.snapshots), "tree": dict(self.tree),
            "sequences": {sid: {"lead_in": list(s.lead_in), "loop": list(s.loop)} for sid, s in self.sequences.items()},
        }
        out.update({key: getattr(self, key) for key in _OPTIONAL if getattr(self, key) is not None})
        return out


class _MotionReader(JsonReader):
    def __init__(self, name: str, remedy: str):
        super().__init__(name)
        self.remedy = remedy

    def fail(self, where: str, why: str) -> None:
        raise InputFileError(f"{self.file}: {where}: {why}{self.remedy}")

    def ids(self, value, where: str) -> tuple[str, ...]:
        self.typed(value, where, list, "a list of snapshot ids")
        return tuple(self.typed(v, f"{where}[{k}]", str, "a snapshot id") for k, v in enumerate(value))

    def names(self, value, where: str, kind, what: str) -> dict:
        self.typed(value, where, dict, "an object")
        return {k: self.typed(v, f"{where}.{k}", kind, what) for k, v in value.items()}


def _parse(doc, name: str, remedy: str) -> MotionFile:
    r = _MotionReader(name, remedy)
    if not isinstance(doc, Mapping):
        raise InputFileError(f"{name}: expected a JSON object, got {type(doc).__name__}{remedy}")
    r.obj(dict(doc), "", _REQUIRED, set(_OPTIONAL))
    cycle = r.typed(doc["cycle"], "cycle", str, "'half' or 'full'")
    if cycle not in MOTION_CYCLES:
        r.fail("cycle", f"expected 'half' or 'full', got {cycle!r}")
    snapshots = r.ids(doc["snapshots"], "snapshots")
    order = r.ids(doc["order"], "order")
    known = set(snapshots)
    for k, sid in enumerate(order):
        if sid not in known:
            r.fail(f"order[{k}]", f"{sid!r} is not one of snapshots")
    sequences = {}
    for sid, seq in r.typed(doc["sequences"], "sequences", dict, "an object {id: {lead_in, loop}}").items():
        where = f"sequences.{sid}"
        r.obj(seq, where, {"lead_in", "loop"})
        sequences[sid] = SnapshotSequence(r.ids(seq["lead_in"], f"{where}.lead_in"),
                                          r.ids(seq["loop"], f"{where}.loop"))
    get = doc.get
    return MotionFile(
        cycle=cycle, order=order, outliers=r.ids(doc["outliers"], "outliers"),
        extremes=r.ids(doc["extremes"], "extremes"), filled=r.ids(doc["filled"], "filled"),
        seed=r.typed(doc["seed"], "seed", int, "an integer"), snapshots=snapshots,
        tree=r.names(doc["tree"], "tree", str, "a parent snapshot id"), sequences=sequences,
        energy=None if get("energy") is None else r.names(doc["energy"], "energy", (int, float), "a number"),
        converged=None if get("converged") is None else r.typed(doc["converged"], "converged", bool, "true or false"),
        settings=None if get("settings") is None else r.typed(doc["settings"], "settings", dict, "an object"),
        cycle_decision=None if get("cycle_decision") is None else r.typed(doc["cycle_decision"], "cycle_decision",
                                                                          dict, "an object"),
        trivial=None if get("trivial") is None else r.typed(doc["trivial"], "trivial", bool, "true or false"),
        inputs=None if get("inputs") is None else r.typed(doc["inputs"], "inputs", str, "a fingerprint string"),
        override=None if get("override") is None else r.typed(doc["override"], "override", bool, "true or false"),
    )


def read_motion(path: str | os.PathLike) -> MotionFile:
    """Read and validate a ``motion.json``.

    Parameters
    ----------
    path : path-like
        The file (a project's is ``PROJECT / MOTION_FILE``).

    Returns
    -------
    MotionFile

    Raises
    ------
    InputFileError
        No such file, not JSON, or a key missing, unknown or of the wrong type: one line
        that names the file and the key.
    """
    path = Path(path)
    doc = read_json(path, missing=f"{path}: no such file; order the snapshots first (zoopraxis order)", remedy=_REMEDY)
    return _parse(doc, str(path), _REMEDY)


def write_motion(path: str | os.PathLike, motion: MotionFile | Mapping) -> Path:
    """Write a ``motion.json`` atomically (sorted keys, two-space indent).

    Parameters
    ----------
    path : path-like
    motion : MotionFile or mapping
        The motion, or a document (e.g. :meth:`MotionCycle.to_json`, with ``inputs`` for a
        project), validated as :func:`read_motion` validates before anything is written.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputFileError
        A document that :func:`read_motion` would refuse.
    """
    if not isinstance(motion, MotionFile):
        motion = MotionFile.from_json(motion, name=str(path))
    return atomic_write_json(path, motion.to_json())
