"""The studio's 3D models: the project's GLB files for the viewer, and a model made from a
snapshot as a job, by ``zoopraxis model3d`` (:func:`zoopraxis.project.model3d.model_from_picture`:
the snapshot's picture and mask) or ``zoopraxis synth quadruped``
(:func:`zoopraxis.project.synth.synthesise`: its mask as the side view, a walk of
``seconds``), written to ``out/model3d/<id>.glb`` or ``out/synth/<id>.glb``.

Conventions: the models are glTF's (metres, right-handed, Y up, standing on y = 0); the mask
is the snapshot's, ``[row, col]`` of its picture.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.errors import ConfigError
from zoopraxis.progress import notify
from zoopraxis.studio.security import Refused, project_path

#: What the page may make, and the folder of ``out/`` each writes.
KINDS = {"model3d": "model3d", "synth": "synth"}
#: Longest walk ``synth`` is asked for from the page, in seconds.
MAX_SECONDS = 30.0


def list_models(root: Path) -> list[dict]:
    """Every ``out/**/*.glb`` of the project, by path, with its size; none that leads out of
    the folder (a symlink).

    Parameters
    ----------
    root : Path
        The project folder (resolved).

    Returns
    -------
    list of dict
        ``{"name": "out/synth/a.glb", "bytes": int}``, sorted by name.
    """
    out = root / "out"
    found = []
    for path in sorted(out.rglob("*.glb")) if out.is_dir() else ():
        relative = path.relative_to(root).as_posix()
        try:
            real = project_path(root, relative)
        except Refused:
            continue
        found.append({"name": relative, "bytes": real.stat().st_size})
    return found


@dataclass(frozen=True)
class ModelRequest:
    """A model to make: ``kind`` (``model3d`` or ``synth``), from snapshot ``snapshot``,
    its head at the ``head`` end of the picture, a walk of ``seconds`` (synth)."""

    kind: str
    snapshot: str
    head: str = "left"
    seconds: float = 2.0

    def out(self, root: Path) -> Path:
        """The GLB it writes."""
        return root / "out" / KINDS[self.kind] / f"{self.snapshot}.glb"


def model_request(folder, body) -> ModelRequest:
    """A request body ``{"kind", "snapshot", "head", "seconds"}`` checked against the project.

    Parameters
    ----------
    folder : ProjectFolder
    body : dict

    Raises
    ------
    ConfigError
        An unknown key or kind, a snapshot that is not there or has no mask yet, a bad head
        or duration.
    """
    if not isinstance(body, dict):
        raise ConfigError("body: expected a JSON object")
    unknown = sorted(set(body) - {"kind", "snapshot", "head", "seconds"})
    if unknown:
        raise ConfigError(f"body: unknown key {unknown[0]!r} (expected kind, snapshot, head, seconds)")
    kind = body.get("kind")
    if kind not in KINDS:
        raise ConfigError(f"body.kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    sid = body.get("snapshot")
    if not isinstance(sid, str) or sid not in {s.id for s in folder.project.snapshots}:
        raise ConfigError(f"body.snapshot: no snapshot {sid!r} in the project")
    if not folder.has_mask(sid):
        raise ConfigError(f"body.snapshot: {sid!r} has no mask yet; draw its box first")
    head = body.get("head", "left")
    if head not in ("left", "right"):
        raise ConfigError(f"body.head: expected left or right, got {head!r}")
    seconds = body.get("seconds", 2.0)
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not math.isfinite(seconds) \
            or not 0 < seconds <= MAX_SECONDS:
        raise ConfigError(f"body.seconds: expected a number in (0, {MAX_SECONDS:g}], got {seconds!r}")
    return ModelRequest(kind, sid, head, float(seconds))


def make_model(folder, request: ModelRequest, progress=None) -> Path:
    """Make the model asked for and write it (atomically; nothing when it fails).

    Parameters
    ----------
    folder : ProjectFolder
    request : ModelRequest
    progress : callable or None
        ``progress(done, total, message)``: 0 of 1 at the start, 1 of 1 once written.

    Returns
    -------
    Path
        The GLB written.
    """
    out = request.out(folder.root)
    entry = folder.snapshot(request.snapshot)
    mask = folder.mask_file(request.snapshot)
    notify(progress, 0, 1, f"{request.kind} of {request.snapshot}")
    if request.kind == "model3d":
        from zoopraxis.project.model3d import model_from_picture

        model_from_picture(folder.image_file(entry.image), out, mask=mask, head=request.head)
    else:
        from zoopraxis.project.synth import synthesise

        synthesise("quadruped", mask, out, seconds=request.seconds, head=request.head)
    notify(progress, 1, 1, f"wrote {out.relative_to(folder.root).as_posix()}")
    return out
