"""The batch command, and the options every command that can spread over Dask shares."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from zoopraxis.cli._app import _about, _formats, _progress, _write_report, app

SCHEDULER_HELP = ("Run on the Dask cluster whose scheduler is at this address (tcp://host:8786) or "
                  "described by this scheduler file (needs the dask extra: pip install zoopraxis\\[dask]).")
WORKERS_HELP = "Run on a local Dask cluster of this many processes (default: one after another, here)."


def cluster(scheduler: Optional[str], workers: Optional[int]):
    """The ``dask_client`` for ``--scheduler`` / ``--workers`` (:mod:`zoopraxis.cluster`)."""
    from zoopraxis.cluster import dask_client

    return dask_client(scheduler=scheduler, workers=workers)  # it refuses bad values in one line


@app.command()
def batch(
    projects: list[Path] = typer.Argument(..., help="Project folders."),
    stage: str = typer.Option("animate", help="animate (every out-of-date stage, then the render), extract, "
                              "order or refine (the stages up to it, when out of date), render (the render alone)."),
    format: str = typer.Option("gif,mp4", "--format", help="Comma-separated clips the render writes."),
    scheduler: Optional[str] = typer.Option(None, help=SCHEDULER_HELP),
    workers: Optional[int] = typer.Option(None, help=WORKERS_HELP),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the summary as JSON here."),
) -> None:
    """Bring many projects up to date: each project's out-of-date stages in order, the
    projects side by side. A project that fails is reported with its reason; the others
    go on. Exit code 1 when any failed.

    Example: zoopraxis batch herds/* --workers 4 --json batch.json
    """
    from zoopraxis.project.batch import BATCH_STAGES, batch_projects

    _about(projects[0])
    if stage not in BATCH_STAGES:
        raise typer.BadParameter(f"--stage: expected one of {', '.join(BATCH_STAGES)}, got {stage!r}")
    formats = _formats(format)
    with cluster(scheduler, workers) as client, _progress(f"{len(projects)} projects") as progress:
        outcomes = batch_projects([str(p) for p in projects], stage=stage, formats=formats, client=client,
                                  progress=progress)
    width = max(len(o.project) for o in outcomes)
    typer.echo(f"{'project':<{width}}  status  seconds  stages")
    for o in outcomes:
        stages = (f"ran {' '.join(o.ran) or '-'}; up to date {' '.join(o.fresh) or '-'}" if o.status != "failed"
                  else o.reason)
        typer.echo(f"{o.project:<{width}}  {o.status:<6}  {o.seconds:7.1f}  {stages}")
    failed = [o for o in outcomes if o.status == "failed"]
    _write_report(json_out, {"stage": stage, "formats": formats, "projects": [o.to_json() for o in outcomes],
                             "failed": len(failed)})
    typer.echo(f"{len(outcomes) - len(failed)} of {len(outcomes)} projects done, {len(failed)} failed")
    if failed:
        raise typer.Exit(1)
