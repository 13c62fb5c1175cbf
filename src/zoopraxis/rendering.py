"""``zoopraxis render PROJECT``: the animation of a project's picture, written as clips.

Reads ``out/refined/`` (refining first when it is missing), ``out/motion.json`` and the
picture the reference snapshot comes from. Every refined individual of that picture plays
its motion sequence where it stands (trajectories come from the project in a later
release), over the picture with those animals removed and the holes filled by exemplar-based
inpainting (:func:`zoopraxis.still.inpaint`, copying only from outside every snapshot of the
picture, so no fur is copied into the grass), with motion blur, and
the clip is written in each asked format (:func:`zoopraxis.io.write_animation`).

Conventions: points ``(x, y)`` float64 pixels; pictures indexed ``[row, col]``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.io import load_project, read_mask, read_picture, write_animation
from zoopraxis.still import Individual, PoseLibrary, inpaint, render_frame

FORMATS = ("gif", "mp4", "webp", "apng", "png", "sheet")
SUFFIX = {"gif": ".gif", "mp4": ".mp4", "webp": ".webp", "apng": ".apng", "png": "", "sheet": "-sheet.png"}


@dataclass(frozen=True)
class RenderSettings:
    """How to render. ``seconds`` and ``rate`` (cycles a second) together decide whether the
    clip loops seamlessly: it does when ``seconds * rate`` is a whole number."""

    fps: float = 25.0
    seconds: float = 4.0
    rate: float = 1.0
    blur_samples: int = 5
    shutter: float = 0.5
    size: tuple[int, int] | None = None

    def __post_init__(self) -> None:
        if not (self.fps > 0 and self.seconds > 0 and self.rate >= 0 and self.blur_samples >= 1):
            raise ConfigError(f"render: expected fps > 0, seconds > 0, rate >= 0, blur >= 1, got {self}")


def _library(root: Path) -> tuple[dict, PoseLibrary]:
    folder = root / "out" / "refined"
    path = folder / "refined.json"
    if not path.is_file():
        from zoopraxis.refinement import refine_project

        refine_project(root)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        entries = doc["snapshots"]
        points = {sid: np.asarray(e["points"], np.float64) for sid, e in entries.items()}
    except (KeyError, TypeError, ValueError) as exc:
        raise InputFileError(f"{path}: not a refined.json of this release ({exc}); run zoopraxis refine again") from None
    pictures = {}
    for sid, e in entries.items():
        rgba = read_picture(folder / e["file"])
        if rgba.alpha is None:
            raise InputFileError(f"{folder / e['file']}: a refined snapshot without alpha")
        pictures[sid] = np.clip(np.round(np.dstack([rgba.rgb, rgba.alpha]) * 255), 0, 255).astype(np.uint8)
    return doc, PoseLibrary(pictures, points)


def background_of(rgb: np.ndarray, animated: list[np.ndarray], others: list[np.ndarray] = (), *, grow: int = 4,
                  method: str = "exemplar") -> np.ndarray:
    """The picture with the ``animated`` animals removed (each mask grown by ``grow``
    pixels) and the holes filled (:func:`zoopraxis.still.inpaint`), copying from neither
    them nor the ``others`` (animals that stay): RGB float32 in [0, 1]."""
    kernel = np.ones((2 * grow + 1, 2 * grow + 1), np.uint8)

    def union(masks):
        out = np.zeros(rgb.shape[:2], np.uint8)
        for m in masks:
            out |= m.astype(np.uint8)
        return cv2.dilate(out, kernel).astype(bool) if grow > 0 else out.astype(bool)

    hole = union(animated)
    source = ~(hole | union(others))
    if not source.any():
        source = ~hole
    return inpaint(np.asarray(rgb, np.float32), hole, method=method, source=source).astype(np.float32)


def render_project(root: str | os.PathLike, formats=("gif", "mp4"), *, settings: RenderSettings = RenderSettings(),
                   out: str | os.PathLike | None = None, progress=None) -> list[Path]:
    """Render a project's picture and write ``out/animation.<format>`` for each format.

    Raises
    ------
    ConfigError
        An unknown format, bad settings.
    InputFileError
        A broken project or refined folder.
    """
    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise ConfigError(f"render: unknown format {unknown[0]!r} (expected {', '.join(FORMATS)})")
    project = load_project(root)
    doc, library = _library(project.root)
    motion = json.loads((project.root / "out" / "motion.json").read_text(encoding="utf-8"))
    ref = project.snapshot(doc["reference"])
    picture = read_picture(project.root / "images" / ref.image).rgb
    here = [sid for sid in doc["order"] if project.snapshot(sid).image == ref.image]
    individuals = []
    for sid in here:
        seq = motion["sequences"][sid]
        loop = tuple(s for s in seq["loop"] if s in library.pictures)
        lead = tuple(s for s in seq["lead_in"] if s in library.pictures)
        individuals.append(Individual(sid, loop=loop, lead_in=lead, rate=settings.rate,
                                      placement=np.asarray(doc["snapshots"][sid]["rest"], np.float64)))
    masks = {s.id: read_mask(project.root / s.mask) for s in project.snapshots
             if s.image == ref.image and (project.root / s.mask).is_file()}
    background = background_of(picture, [masks[s] for s in here], [m for s, m in masks.items() if s not in here])
    n = max(1, int(round(settings.seconds * settings.fps)))
    frames = []
    for k in range(n):
        frame = render_frame(background, individuals, library, k / settings.fps, fps=settings.fps,
                             blur_samples=settings.blur_samples, shutter=settings.shutter)
        if settings.size is not None:
            frame = cv2.resize(frame, settings.size, interpolation=cv2.INTER_AREA)
        frames.append(frame)
        if progress is not None:
            progress(k + 1, n)
    folder = Path(out) if out is not None else project.root / "out"
    written = []
    for fmt in formats:
        path = folder / f"animation{SUFFIX[fmt]}" if fmt != "png" else folder / "frames"
        written.append(write_animation(frames, path, fps=settings.fps, format=fmt))
    return written
