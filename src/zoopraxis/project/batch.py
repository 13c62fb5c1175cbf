"""``zoopraxis batch PROJECTS...``: the out-of-date stages of many projects, in parallel.

Each project is one task: its stages run in order inside it (:func:`run_project`), and
projects run side by side on a Dask cluster (:mod:`zoopraxis.cluster`), or one after another
without one. A project that fails is reported with its one-line reason and never stops the
others. Every task writes only its own project folder, so the files are the same bytes
whether the projects ran on a cluster or here.

Stages (``--stage``):

- ``extract``, ``order``, ``refine``: the stages up to that one, each only when it is out of
  date (:func:`zoopraxis.project.animate.bring_up_to_date`);
- ``animate`` (the default): all of them, then the render (``zoopraxis animate``);
- ``render``: the render alone, from what is there (``zoopraxis render``: refining first
  when ``out/refined/`` is missing).
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.errors import ConfigError
from zoopraxis.progress import Progress

BATCH_STAGES = ("animate", "extract", "order", "refine", "render")


@dataclass(frozen=True)
class ProjectOutcome:
    """What a batch did to one project.

    Attributes
    ----------
    project : str
        The project folder, as given.
    status : {"ran", "fresh", "failed"}
        Some stage ran; every stage asked for was up to date; a stage failed.
    ran, fresh : tuple of str
        The stages that ran, and those that were up to date (the render always runs).
    reason : str or None
        Why it failed, one line (None unless ``status == "failed"``).
    seconds : float
        Wall time of the project's task.
    files : tuple of str
        What the render wrote.
    """

    project: str
    status: str
    ran: tuple[str, ...] = ()
    fresh: tuple[str, ...] = ()
    reason: str | None = None
    seconds: float = 0.0
    files: tuple[str, ...] = ()

    def to_json(self) -> dict:
        return {"project": self.project, "status": self.status, "ran": list(self.ran), "fresh": list(self.fresh),
                "reason": self.reason, "seconds": round(self.seconds, 3), "files": list(self.files)}


def _reason(exc: BaseException) -> str:
    """An exception as one line; one that is not a refusal of the input says it is a bug."""
    from zoopraxis.errors import ZoopraxisError

    text = " ".join(str(exc).split()) or type(exc).__name__
    if isinstance(exc, (ZoopraxisError, OSError)):
        return text
    return f"internal error, please report it: {type(exc).__name__}: {text}"


def run_project(project: str, stage: str = "animate", formats: Sequence[str] = ("gif", "mp4")) -> ProjectOutcome:
    """One project's stages (a batch's task): never raises for what the project holds.

    Parameters
    ----------
    project : str
        A project folder.
    stage : str
        One of :data:`BATCH_STAGES` (see the module's text).
    formats : sequence of str
        The clips the render writes.

    Returns
    -------
    ProjectOutcome
    """
    from zoopraxis.io import is_project
    from zoopraxis.project.animate import bring_up_to_date
    from zoopraxis.project.folder import ProjectFolder
    from zoopraxis.project.lock import writing
    from zoopraxis.project.render import render_project

    t0 = time.perf_counter()
    try:  # one writer at a time: a project another command is writing is reported busy
        with writing(project, f"zoopraxis batch ({stage})") if is_project(project) else nullcontext():
            folder = ProjectFolder(project)
            ran, fresh, files = (), (), ()
            if stage == "render":
                files, ran = render_project(folder, formats), ("render",)
            elif stage == "animate":
                ran, fresh = bring_up_to_date(folder)
                files, ran = render_project(folder, formats), (*ran, "render")
            else:
                ran, fresh = bring_up_to_date(folder, until=stage)
    except Exception as exc:  # noqa: BLE001 - a failed project is reported, the others go on
        return ProjectOutcome(project, "failed", reason=_reason(exc), seconds=time.perf_counter() - t0)
    return ProjectOutcome(project, "ran" if ran else "fresh", tuple(ran), tuple(fresh),
                          seconds=time.perf_counter() - t0, files=tuple(str(f) for f in files))


def batch_projects(projects: Sequence[str | os.PathLike], *, stage: str = "animate",
                   formats: Sequence[str] = ("gif", "mp4"), client=None,
                   progress: Progress | None = None) -> list[ProjectOutcome]:
    """The out-of-date stages of every project, each project one task.

    Parameters
    ----------
    projects : sequence of path-like
        Project folders, each once.
    stage : str, keyword-only
        One of :data:`BATCH_STAGES`.
    formats : sequence of str, keyword-only
        The clips the render writes (:data:`zoopraxis.project.render.FORMATS`).
    client : distributed.Client or None, keyword-only
        None: one project after another in this process.
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` as each project finishes.

    Returns
    -------
    list of ProjectOutcome
        In the order of ``projects``.

    Raises
    ------
    ConfigError
        No project, one given twice, an unknown stage or format.
    """
    from zoopraxis.cluster import map_ordered
    from zoopraxis.project.render import FORMATS

    if stage not in BATCH_STAGES:
        raise ConfigError(f"--stage: expected one of {', '.join(BATCH_STAGES)}, got {stage!r}")
    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise ConfigError(f"--format: unknown format {unknown[0]!r} (expected {', '.join(FORMATS)})")
    if not projects:
        raise ConfigError("batch: no project given")
    seen: dict[Path, str] = {}
    for p in projects:
        key = Path(p).resolve()
        if key in seen:
            raise ConfigError(f"{p}: given twice (as {seen[key]}); two tasks on one project would write it at once")
        seen[key] = str(p)
    tasks = [(str(p), stage, tuple(formats)) for p in projects]
    return map_ordered(_task, tasks, client=client, progress=progress,
                       describe=lambda task, outcome: f"{task[0]}: {outcome.status}")


def _task(task: tuple[str, str, tuple[str, ...]]) -> ProjectOutcome:
    return run_project(*task)
