"""``zoopraxis eval``: the evaluations on real data."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from zoopraxis.cli._app import _about, _sequences, _write_report, eval_app
from zoopraxis.cli._scale import SCHEDULER_HELP, WORKERS_HELP, cluster


def _say(done: int, total: int, message: str) -> None:
    """Progress of an evaluation: its message on stderr, so stdout holds the report alone."""
    typer.echo(message, err=True)


@eval_app.command("order")
def eval_order(
    dirs: list[Path] = typer.Argument(..., help="Sequence folders with masks/ and cycle.json."),
    draws: int = typer.Option(200, help="Random draws per sequence (200: the score of one seed varies by about 0.005; 40 gives about 0.01)."),
    seed: int = typer.Option(0, help="Seed of the draws."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write every score to this JSON file."),
    frames: Optional[str] = typer.Option(None, help="FIRST-LAST: draw from these frames instead of cycle.json's periodic ranges; scores a sequence cycle.json calls not usable too (reported, not in the mean)."),
    occlude: bool = typer.Option(False, help="Put a post and a rope, still in the picture, in front of every mask first (animals cut into pieces)."),
    largest_piece: bool = typer.Option(False, help="Trace each mask's largest piece alone, not every piece (for comparison)."),
    scheduler: Optional[str] = typer.Option(None, help=SCHEDULER_HELP + " Each draw is a task; the same figures."),
    workers: Optional[int] = typer.Option(None, help=WORKERS_HELP),
) -> None:
    """Score our ordering and every baseline on sequences with a known cycle (DESIGN.md protocol).

    Example: zoopraxis eval order ../shared/data/muybridge/horse_gallop ../shared/data/davis/flamingo
    """
    from zoopraxis.eval.order import evaluate_order, format_table

    dirs = _sequences(dirs, "cycle.json")
    options = {**({"occlude": True} if occlude else {}), **({"pieces": "largest"} if largest_piece else {})}
    if frames is not None:
        first, _, last = frames.partition("-")
        if not (first.isdecimal() and last.isdecimal() and int(first) <= int(last)):
            from zoopraxis.errors import ConfigError

            raise ConfigError(f"--frames: expected FIRST-LAST frame numbers, FIRST <= LAST, got {frames!r}")
        options["ranges"] = [(int(first), int(last))]
    with cluster(scheduler, workers) as client:
        report = evaluate_order(dirs, draws=draws, seed=seed, progress=_say, client=client, **options)
    typer.echo(format_table(report))
    _write_report(json_out, report)


@eval_app.command("extract")
def eval_extract(
    dirs: list[Path] = typer.Argument(..., help="Sequence folders with frames/*.jpg and masks/*.png."),
    step: int = typer.Option(10, help="Use every STEP-th frame."),
    strokes: int = typer.Option(10, help="Simulated corrective strokes at most (NoC@85 is capped here)."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write every score to this JSON file."),
    scheduler: Optional[str] = typer.Option(None, help=SCHEDULER_HELP + " Each frame is a task; the same figures."),
    workers: Optional[int] = typer.Option(None, help=WORKERS_HELP),
) -> None:
    """Interactive segmentation protocol: IoU from the box, after each simulated stroke, NoC@85.

    Example: zoopraxis eval extract ../shared/data/davis/bear ../shared/data/davis/rhino
    """
    from zoopraxis.eval.extract import evaluate_extract, format_extract

    dirs = _sequences(dirs, "frames")
    with cluster(scheduler, workers) as client:
        report = evaluate_extract(dirs, step=step, max_strokes=strokes, progress=_say, client=client)
    typer.echo(format_extract(report))
    _write_report(json_out, report)


@eval_app.command("interp")
def eval_interp(
    dirs: list[Path] = typer.Argument(..., help="Sequence folders with frames/*.jpg and masks/*.png."),
    step: int = typer.Option(10, help="Hold out every STEP-th frame."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write every score to this JSON file."),
) -> None:
    """In-betweens against held-out frames: morph t-k and t+k, compare with t (k = 1, 2, 3).

    Example: zoopraxis eval interp ../shared/data/davis/bear ../shared/data/davis/camel
    """
    from zoopraxis.eval.interp import evaluate_interp, format_interp

    dirs = _sequences(dirs, "frames")
    report = evaluate_interp(dirs, step=step, progress=_say)
    typer.echo(format_interp(report))
    _write_report(json_out, report)


@eval_app.command("bullseye")
def eval_bullseye(
    root: Path = typer.Argument(Path("../shared/data/mpeg7"), help="MPEG-7 CE-Shape-1 folder (shapes/*.gif)."),
    classes: int = typer.Option(0, help="Use only the first N classes (0 = all 70)."),
    one_to_one: int = typer.Option(0, help="Also score the one-to-one matching cost on this many queries (0 = skip)."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the scores to this JSON file."),
) -> None:
    """MPEG-7 bullseye retrieval score of our shape-context distance (Belongie et al.: 76.51%).

    Example: zoopraxis eval bullseye ../shared/data/mpeg7
    """
    from zoopraxis.eval.bullseye import evaluate_bullseye, format_bullseye

    report = evaluate_bullseye(root, classes=classes or None, one_to_one_queries=one_to_one,
                               progress=_say)
    typer.echo(format_bullseye(report))
    _write_report(json_out, report)


@eval_app.command("wave")
def eval_wave(
    sources: list[Path] = typer.Argument(..., help="Folders of masks (or frames/ with background.png), or midline CSV files."),
    points: int = typer.Option(30, "--points", help="K, skeleton points per frame (masks and frames)."),
    fps: Optional[float] = typer.Option(None, "--fps", help="Frame rate where a folder's cycle.json does not give it."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the figures to this JSON file."),
) -> None:
    """Body waves: the energy share of 8 Fourier coefficients of the skeleton angles and the
    skeleton rebuilt from them (paper: animal models and motion, 2.3.1).

    Example: zoopraxis eval wave ../shared/data/undulation/wormtracer_celegans ../shared/data/undulation/fishmechr/lamprey_midline_50fps.csv
    """
    from zoopraxis.eval.motion import evaluate_wave, format_wave

    _about(sources[0])
    report = evaluate_wave(sources, n_points=points, fps=fps, progress=_say)
    typer.echo(format_wave(report))
    _write_report(json_out, report)


@eval_app.command("gait")
def eval_gait(
    dirs: list[Path] = typer.Argument(..., help="DAVIS clip folders with frames/, masks/ and badja_joints.json."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the figures and tables to this JSON file."),
) -> None:
    """Leg gaits from hand-annotated joints: the leg-state table, T, duty, phases and the paper's
    L3(t) = L1(t - T/2) rule (paper: animal models and motion, 2.3.2).

    Example: zoopraxis eval gait ../shared/data/davis/camel ../shared/data/davis/bear
    """
    from zoopraxis.eval.motion import evaluate_gait, format_gait

    dirs = _sequences(dirs, "frames")
    for d in dirs:
        if not (Path(d) / "badja_joints.json").is_file():
            from zoopraxis.errors import InputFileError

            raise InputFileError(f"{d}: no badja_joints.json (hand-annotated joints) in the folder")
    report = evaluate_gait(dirs, progress=_say)
    typer.echo(format_gait(report))
    _write_report(json_out, report)
