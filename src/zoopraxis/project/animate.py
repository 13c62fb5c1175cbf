"""``zoopraxis animate PROJECT``: every stage that is out of date, then the render.

Each stage's output records a fingerprint of what it was made from, and the stage runs
again only when that changed:

- extract: per snapshot, its picture, box, strokes and brush (``out/extract.json``; see
  :func:`zoopraxis.project.extract.extract_project`);
- order: the masks of the snapshots that take part, the cycle type, the seed and the
  auxiliary contours (``inputs`` in ``out/motion.json``);
- refine: the motion path, those masks and their pictures in ``images/``, the stable and
  appearance regions (``inputs`` in ``out/refined/refined.json``);
- render: always (it is the product, and the settings are cheap to change).

The fingerprints are :mod:`zoopraxis.project.fingerprints`; ``zoopraxis order`` and ``zoopraxis
refine`` record them too.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.io import load_project
from zoopraxis.project.fingerprints import refine_inputs


@dataclass(frozen=True)
class Animated:
    """What :func:`animate_project` ran (``ran``) and left alone (``fresh``), and the files
    written by the render."""

    ran: tuple[str, ...]
    fresh: tuple[str, ...]
    files: tuple[Path, ...]


def _read(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def animate_project(root: str | os.PathLike, formats=("gif", "mp4"), *, settings=None, progress=None) -> Animated:
    """Run the stages of a project that are out of date (extract, order, refine), then
    render. Raises what the stages raise."""
    from zoopraxis.project.extract import extract_project
    from zoopraxis.project.refine import current_motion, refine_project
    from zoopraxis.project.render import RenderSettings, render_project

    ran, fresh = [], []
    done = extract_project(root)
    (ran if done.done else fresh).append("extract")
    project = load_project(root)
    motion, ordered = current_motion(project)
    (ran if ordered else fresh).append("order")
    refined_path = project.root / "out" / "refined" / "refined.json"
    refined = _read(refined_path)
    key = refine_inputs(project, motion)
    if refined is None or refined.get("inputs") != key:
        refine_project(project.root)  # records the same inputs
        ran.append("refine")
    else:
        fresh.append("refine")
    files = render_project(project.root, formats, settings=settings or RenderSettings(), progress=progress)
    ran.append("render")
    return Animated(tuple(ran), tuple(fresh), tuple(files))
