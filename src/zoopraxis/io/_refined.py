"""``refined.json``: a project's refined snapshots on their common canvas, read and written
in one place.

``zoopraxis refine`` writes it in ``out/refined/`` beside one RGBA picture per snapshot;
rendering, the demo and ``zoopraxis animate`` read it. Every read validates the keys the
readers use: a key that is missing, unknown or of the wrong type, or an array of the wrong
shape, is refused in one line that names the file and the key, with the remedy (refine
again).

Conventions: the canvas is the reference's picture times ``scale``, in ``(x, y)`` pixels;
canvas pixel ``[0, 0]`` is at ``origin``. An affine map is ``(2, 3)`` acting on ``[x, y, 1]``:
``pose`` maps a snapshot's own picture into the reference's, ``placement`` its cut-out's
pixels onto the canvas, ``rest`` the canvas back into its own picture (where it stands).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from zoopraxis.errors import InputFileError
from zoopraxis.io._atomic import atomic_write_bytes, encode_json
from zoopraxis.io._json_reader import JsonReader, read_json
from zoopraxis.io._motion import MOTION_CYCLES

#: The refined folder and ``refined.json``, relative to a project folder.
REFINED_DIR = Path("out") / "refined"
REFINED_FILE = REFINED_DIR / "refined.json"
_REQUIRED = {"reference", "order", "branches", "cycle", "canvas", "snapshots", "pose", "stable", "morphology",
             "appearance", "settings", "seconds"}
_OPTIONAL = {"inputs"}
_REMEDY = "; run zoopraxis refine again"


@dataclass(frozen=True)
class RefinedSnapshot:
    """One refined snapshot in ``refined.json``.

    Attributes
    ----------
    file : str
        Its RGBA picture, a file name in the refined folder.
    pose, placement, rest : (2, 3) float64
        Its affine maps (module docstring).
    points : (k, 2) float64
        Its corresponding outline points on the canvas, ``(x, y)``.
    """

    file: str
    pose: np.ndarray
    placement: np.ndarray
    rest: np.ndarray
    points: np.ndarray


@dataclass(frozen=True)
class RefinedFile:
    """The contents of a ``refined.json``.

    Attributes
    ----------
    reference : str
        The snapshot the others were made consistent with.
    order : tuple of str
        The snapshots on the motion path, in motion order.
    branches : dict
        ``{id: parent id}`` of the snapshots off the path.
    cycle : {"half", "full"}
    origin : (float, float)
        Where canvas pixel ``[0, 0]`` lies, ``(x, y)`` in the reference's picture times ``scale``.
    scale : float
    size : (int, int)
        The canvas, ``(width, height)``.
    snapshots : dict
        ``{id: RefinedSnapshot}``, the path's and the branches'.
    inputs : str or None
        Fingerprint of what refinement read.
    doc : dict
        The whole document (the pose, morphology and appearance reports, settings, timings).
    """

    reference: str
    order: tuple[str, ...]
    branches: dict[str, str]
    cycle: str
    origin: tuple[float, float]
    scale: float
    size: tuple[int, int]
    snapshots: dict[str, RefinedSnapshot]
    inputs: str | None
    doc: dict

    @classmethod
    def from_json(cls, doc, *, name: str = "refined.json") -> "RefinedFile":
        """Validate a decoded ``refined.json`` document.

        Parameters
        ----------
        doc : mapping
            The document.
        name : str, keyword-only
            How errors name it.

        Raises
        ------
        InputFileError
            A key missing, unknown or of the wrong type, or an array of the wrong shape,
            named with its path (``snapshots.h01.pose``).
        """
        return _parse(doc, name)


class _RefinedReader(JsonReader):
    def fail(self, where: str, why: str) -> None:
        raise InputFileError(f"{self.file}: {where}: {why}{_REMEDY}")

    def array(self, value, where: str, shape: tuple) -> np.ndarray:
        try:
            out = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            self.fail(where, "expected an array of numbers")
        if out.ndim != len(shape) or any(s is not None and n != s for n, s in zip(out.shape, shape)):
            want = " x ".join("k" if s is None else str(s) for s in shape)
            self.fail(where, f"expected a {want} array, got shape {out.shape}")
        if not np.isfinite(out).all():
            self.fail(where, "expected finite numbers")
        return out


def _parse(doc, name: str) -> RefinedFile:
    r = _RefinedReader(name)
    if not isinstance(doc, Mapping):
        raise InputFileError(f"{name}: expected a JSON object, got {type(doc).__name__}{_REMEDY}")
    doc = dict(doc)
    r.obj(doc, "", _REQUIRED, _OPTIONAL)
    entries = r.typed(doc["snapshots"], "snapshots", dict, "an object {id: snapshot}")
    snapshots, count = {}, None
    for sid, e in entries.items():
        where = f"snapshots.{sid}"
        r.obj(e, where, {"file", "pose", "placement", "rest", "points"})
        points = r.array(e["points"], f"{where}.points", (None, 2))
        if count is not None and len(points) != count:
            r.fail(f"{where}.points", f"expected {count} points like the others, got {len(points)}")
        count = len(points)
        file = r.typed(e["file"], f"{where}.file", str, "a file name")
        if Path(file).name != file or file in ("", ".", ".."):
            r.fail(f"{where}.file", f"expected a file name in the refined folder, got {file!r}")
        snapshots[sid] = RefinedSnapshot(
            file=file,
            pose=r.array(e["pose"], f"{where}.pose", (2, 3)),
            placement=r.array(e["placement"], f"{where}.placement", (2, 3)),
            rest=r.array(e["rest"], f"{where}.rest", (2, 3)), points=points)
    if not snapshots:
        r.fail("snapshots", "expected at least one snapshot")
    reference = r.typed(doc["reference"], "reference", str, "a snapshot id")
    if reference not in snapshots:
        r.fail("reference", f"{reference!r} is not one of snapshots")
    order = tuple(r.typed(v, f"order[{k}]", str, "a snapshot id")
                  for k, v in enumerate(r.typed(doc["order"], "order", list, "a list of snapshot ids")))
    for k, sid in enumerate(order):
        if sid not in snapshots:
            r.fail(f"order[{k}]", f"{sid!r} is not one of snapshots")
    branches = {k: r.typed(v, f"branches.{k}", str, "a parent snapshot id")
                for k, v in r.typed(doc["branches"], "branches", dict, "an object").items()}
    cycle = r.typed(doc["cycle"], "cycle", str, "'half' or 'full'")
    if cycle not in MOTION_CYCLES:
        r.fail("cycle", f"expected 'half' or 'full', got {cycle!r}")
    canvas = r.obj(doc["canvas"], "canvas", {"origin", "scale", "size"}, {"frame"})
    origin = r.array(canvas["origin"], "canvas.origin", (2,))
    scale = r.number(canvas["scale"], "canvas.scale")
    if not scale > 0:
        r.fail("canvas.scale", f"expected a positive number, got {scale}")
    size = r.typed(canvas["size"], "canvas.size", list, "[width, height]")
    if len(size) != 2 or not all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in size):
        r.fail("canvas.size", f"expected [width, height] in whole pixels, got {size}")
    inputs = doc.get("inputs")
    if inputs is not None:
        r.typed(inputs, "inputs", str, "a fingerprint string")
    return RefinedFile(reference=reference, order=order, branches=branches, cycle=cycle,
                       origin=(float(origin[0]), float(origin[1])), scale=scale, size=(size[0], size[1]),
                       snapshots=snapshots, inputs=inputs, doc=doc)


def read_refined(path: str | os.PathLike) -> RefinedFile:
    """Read and validate a ``refined.json``.

    Parameters
    ----------
    path : path-like
        The file (a project's is ``PROJECT / REFINED_FILE``).

    Returns
    -------
    RefinedFile

    Raises
    ------
    InputFileError
        No such file, not JSON, or a key missing, unknown, of the wrong type or shape: one
        line that names the file and the key.
    """
    path = Path(path)
    doc = read_json(path, missing=f"{path}: no such file; refine the project first (zoopraxis refine)", remedy=_REMEDY)
    return _parse(doc, str(path))


def encode_refined(doc: Mapping, *, name: str = "refined.json") -> bytes:
    """A ``refined.json`` document as the bytes :func:`write_refined` writes, validated as
    :func:`read_refined` validates (so a caller can encode it with its other files before
    writing any).

    Parameters
    ----------
    doc : mapping
        The document.
    name : str, keyword-only
        How errors name it.

    Raises
    ------
    InputFileError
        A document that :func:`read_refined` would refuse.
    """
    _parse(doc, name)
    return encode_json(dict(doc))


def write_refined(path: str | os.PathLike, doc: Mapping) -> Path:
    """Write a ``refined.json`` atomically, validated as :func:`read_refined` validates
    before anything is written.

    Parameters
    ----------
    path : path-like
    doc : mapping
        The document (:func:`zoopraxis.project.refine.refinement_json` and ``inputs``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputFileError
        A document that :func:`read_refined` would refuse.
    """
    return atomic_write_bytes(path, encode_refined(doc, name=str(path)))
