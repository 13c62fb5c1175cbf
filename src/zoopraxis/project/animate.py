"""``zoopraxis animate PROJECT``: every stage that is out of date, then the render.

Each stage's output records a fingerprint of what it was made from, and the stage runs
again only when that changed:

- extract: per snapshot, its picture, box, strokes and brush (``out/extract.json``; see
  :func:`zoopraxis.project.extract.extract_project`);
- order: the masks of the snapshots that take part and their one-animal flags, the cycle
  type, the seed, the auxiliary contours and the border share (``inputs`` in
  ``out/motion.json``);
- refine: the motion path, those masks and their pictures in ``images/``, the stable and
  appearance regions (``inputs`` in ``out/refined/refined.json``);
- render: always (it is the product, and the settings are cheap to change).

The fingerprints are :mod:`zoopraxis.project.fingerprints`; ``zoopraxis order`` and ``zoopraxis
refine`` record them too.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.errors import ConfigError, ZoopraxisError
from zoopraxis.project.fingerprints import refine_inputs
from zoopraxis.project.folder import ProjectFolder


@dataclass(frozen=True)
class Animated:
    """What :func:`animate_project` ran (``ran``) and left alone (``fresh``), and the files
    written by the render."""

    ran: tuple[str, ...]
    fresh: tuple[str, ...]
    files: tuple[Path, ...]


#: The stages before the render, in the order they run.
STAGES = ("extract", "order", "refine")


def bring_up_to_date(root: str | os.PathLike | ProjectFolder, *, until: str = "refine") -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Run the stages of a project up to ``until`` (:data:`STAGES`) that are out of date, in
    order; one :class:`ProjectFolder` goes through them all, so each picture and mask is
    read once.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    until : {"extract", "order", "refine"}, keyword-only
        The last stage run.

    Returns
    -------
    ran, fresh : tuple of str
        The stages that ran, and those that were up to date.

    Raises
    ------
    ConfigError
        An unknown stage.
    ZoopraxisError
        What the stages raise.
    """
    from zoopraxis.project.extract import extract_project
    from zoopraxis.project.order import current_motion
    from zoopraxis.project.refine import refine_project

    if until not in STAGES:
        raise ConfigError(f"stage: expected one of {', '.join(STAGES)}, got {until!r}")
    folder = ProjectFolder.of(root)
    ran, fresh = [], []
    done = extract_project(folder)
    (ran if done.done else fresh).append("extract")
    if until == "extract":
        return tuple(ran), tuple(fresh)
    motion, ordered = current_motion(folder)
    (ran if ordered else fresh).append("order")
    if until == "order":
        return tuple(ran), tuple(fresh)
    try:
        refined = folder.read_refined()
    except ZoopraxisError:  # not one this release reads: made again
        refined = None
    if refined is None or refined.inputs != refine_inputs(folder, motion):
        refine_project(folder)  # records the same inputs
        ran.append("refine")
    else:
        fresh.append("refine")
    return tuple(ran), tuple(fresh)


def animate_project(root: str | os.PathLike | ProjectFolder, formats=("gif", "mp4"), *, config=None,
                    progress=None, client=None) -> Animated:
    """Run the stages of a project that are out of date (extract, order, refine:
    :func:`bring_up_to_date`), then render.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    formats : sequence of str
        The clips to write (:data:`zoopraxis.project.render.FORMATS`).
    config : RenderConfig or None, keyword-only
        Overrides of the project's ``animation``.
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` after each rendered frame (:mod:`zoopraxis.progress`).
    client : distributed.Client or None, keyword-only
        Render the frames on a Dask cluster (:func:`zoopraxis.project.render.render_frames`).

    Raises
    ------
    ZoopraxisError
        What the stages raise.
    """
    from zoopraxis.project.render import RenderConfig, render_project

    folder = ProjectFolder.of(root)
    ran, fresh = bring_up_to_date(folder)
    files = render_project(folder, formats, config=config or RenderConfig(), progress=progress, client=client)
    return Animated((*ran, "render"), fresh, tuple(files))
