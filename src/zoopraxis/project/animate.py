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
from zoopraxis.progress import notify


#: The stages of :func:`animate_project`, in the order they run.
STAGES = ("extract", "order", "refine", "render")


@dataclass(frozen=True)
class Animated:
    """What :func:`animate_project` ran (``ran``) and left alone (``fresh``), and the files
    written by the render."""

    ran: tuple[str, ...]
    fresh: tuple[str, ...]
    files: tuple[Path, ...]


def bring_up_to_date(root: str | os.PathLike | ProjectFolder, *, until: str = "refine",
                     progress=None) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Run the stages of a project up to ``until`` that are out of date, in order (extract,
    order, refine); one :class:`ProjectFolder` goes through them all, so each picture and
    mask is read once.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    until : {"extract", "order", "refine"}, keyword-only
        The last stage run.
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) through every stage,
        each counting its own steps, ``message`` starting with the stage's name
        (``"extract: herd-00"``, ``"order: 13 snapshot(s)"``). Each stage reports at its
        start (none of its steps done: what it starts on), then extract after each snapshot
        it extracts and once the masks are written, order and refine when done (1 of 1,
        ``up to date`` when they did not run).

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

    if until not in STAGES[:-1]:
        raise ConfigError(f"stage: expected one of {', '.join(STAGES[:-1])}, got {until!r}")
    folder = ProjectFolder.of(root)
    ran, fresh = [], []
    step = stage_progress(progress, "extract")
    notify(step, 0, 0, "checking the masks")
    done = extract_project(folder, progress=step)
    (ran if done.done else fresh).append("extract")
    if until == "extract":
        return tuple(ran), tuple(fresh)
    step = stage_progress(progress, "order")
    notify(step, 0, 1, f"{len(folder.usable())} snapshot(s)")
    motion, ordered = current_motion(folder)
    (ran if ordered else fresh).append("order")
    notify(step, 1, 1, f"{len(motion.order)} snapshot(s) on the path" if ordered else "up to date")
    if until == "order":
        return tuple(ran), tuple(fresh)
    step = stage_progress(progress, "refine")
    try:
        refined = folder.read_refined()
    except ZoopraxisError:  # not one this release reads: made again
        refined = None
    if refined is None or refined.inputs != refine_inputs(folder, motion):
        notify(step, 0, 1, f"{len(motion.order)} snapshot(s)")
        refine_project(folder)  # records the same inputs
        ran.append("refine")
        notify(step, 1, 1, "refined")
    else:
        fresh.append("refine")
        notify(step, 1, 1, "up to date")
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
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) through every stage,
        in :data:`STAGES` order, each counting its own steps (:func:`bring_up_to_date`);
        then the render's: ``"render: preparing the scene"``, after each frame, and after
        each format written.
    client : distributed.Client or None, keyword-only
        Render the frames on a Dask cluster (:func:`zoopraxis.project.render.render_frames`).

    Raises
    ------
    ZoopraxisError
        What the stages raise.
    """
    from zoopraxis.project.render import RenderConfig, render_project

    folder = ProjectFolder.of(root)
    ran, fresh = bring_up_to_date(folder, progress=progress)
    step = stage_progress(progress, "render")
    notify(step, 0, 0, "preparing the scene")
    files = render_project(folder, formats, config=config or RenderConfig(), progress=step, client=client)
    return Animated((*ran, "render"), fresh, tuple(files))


def stage_progress(progress, stage: str):
    """``progress`` for one stage of :func:`animate_project`: its messages start with the
    stage's name (``"render: frame 3"``); None stays None.

    Parameters
    ----------
    progress : callable or None
        ``progress(done, total, message)``.
    stage : str
        One of :data:`STAGES`.

    >>> stage_progress(lambda d, t, m: print(d, t, m), "order")(0, 1, "13 snapshot(s)")
    0 1 order: 13 snapshot(s)
    """
    if progress is None:
        return None
    return lambda done, total, message="": progress(done, total, f"{stage}: {message}" if message else stage)
