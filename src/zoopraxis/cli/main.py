"""The ``zoopraxis`` command: one subcommand per stage.

Exit codes: 0 ok, 1 failed, 2 bad usage or bad input (one line on stderr naming the input).
"""

from __future__ import annotations

import logging
import sys
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from zoopraxis.errors import ZoopraxisError

app = typer.Typer(
    add_completion=False,
    pretty_exceptions_enable=False,
    no_args_is_help=True,
    help="Bring animals in pictures to life.\n\nExample: zoopraxis order masks/ --plot graph.png",
)
eval_app = typer.Typer(no_args_is_help=True, help="Evaluations on real data.\n\n"
                       "Example: zoopraxis eval order ../shared/data/muybridge/horse_gallop --draws 40")
app.add_typer(eval_app, name="eval")


class Cycle(str, Enum):
    auto = "auto"
    half = "half"
    full = "full"


class Metric(str, Enum):
    hellinger = "hellinger"
    euclidean = "euclidean"
    chi2 = "chi2"


class Schedule(str, Enum):
    default = "default"
    paper = "paper"


_INPUT: list[Path] = []  # the input of the command running now, for errors that do not name one


def _about(path: Path) -> None:
    """Record the command's main input: an error whose message names no input of its own
    (``expected at least 3 snapshots``) is said about this one."""
    _INPUT[:] = [path]


def _names_input(message: str) -> bool:
    """Whether a message starts with what it is about (``masks/03.png: ...``, ``--box: ...``)."""
    head, sep, _ = message.partition(": ")
    return bool(sep) and " " not in head.strip()


def _write_report(json_out: Path | None, report: dict) -> None:
    if json_out is not None:
        from zoopraxis.io import atomic_write_json

        atomic_write_json(json_out, report)


def _parse_head(head: str) -> str | tuple[float, float]:
    """``--head``: a side name, or ``X,Y`` (the end nearer that point)."""
    if "," not in head:
        return head
    try:
        x, y = (float(v) for v in head.split(","))
    except ValueError:
        from zoopraxis.errors import ConfigError

        raise ConfigError(f"--head: expected left, right, top, bottom or X,Y, got {head!r}") from None
    return (x, y)


@contextmanager
def _progress(label: str):
    """A progress bar on stderr, as a ``progress(done, total)`` callback.

    The bar (and its label) appears with the first report, so that a stage refusing its
    input before any work says only its one-line error.
    """
    state: dict = {"bar": None, "shown": 0}

    def progress(done: int, total: int) -> None:
        if state["bar"] is None:
            state["bar"] = typer.progressbar(length=100, label=label, file=sys.stderr).__enter__()
        now = int(100 * done / max(total, 1))
        state["bar"].update(now - state["shown"])
        state["shown"] = now

    try:
        yield progress
    finally:
        if state["bar"] is not None:
            state["bar"].__exit__(None, None, None)


def _formats(text: str) -> list[str]:
    """``--format``: comma-separated clip formats, each one the render writes."""
    from zoopraxis.rendering import FORMATS

    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = [f for f in formats if f not in FORMATS]
    if unknown or not formats:
        got = f"unknown format {unknown[0]!r}" if unknown else f"no format in {text!r}"
        raise typer.BadParameter(f"--format: {got} (expected a comma-separated list of {', '.join(FORMATS)})")
    return formats


def _sequences(dirs: list[Path], need: str) -> list[Path]:
    """Sequence folders for an evaluation, each checked before any is scored (so that a bad
    one is refused in one line, not after the others' progress): ``need`` is ``cycle.json``
    or ``frames``."""
    from zoopraxis.errors import InputFileError

    for d in dirs:
        if not d.is_dir():
            raise InputFileError(f"{d}: not a folder (expected a sequence folder with frames/ and masks/)")
        if need == "cycle.json" and not (d / "cycle.json").is_file():
            raise InputFileError(f"{d / 'cycle.json'}: no such file (a sequence needs cycle.json to be scored)")
        if need == "frames" and not any((d / "frames").glob("*.jpg")):
            raise InputFileError(f"{d}: no frames/*.jpg found")
    return dirs


def _read_aux(path: Path | None):
    from zoopraxis.io import read_auxiliary

    return read_auxiliary(path) if path is not None else None


@app.command()
def order(
    source: Path = typer.Argument(..., help="A project folder (project.json) or a folder of mask PNGs (id = file stem; a masks/ subfolder is used when present)."),
    cycle: Optional[Cycle] = typer.Option(None, help="Half cycle (open path), full cycle (loop), or decide from the data (auto; default: the project's, else auto)."),
    seed: Optional[int] = typer.Option(None, help="Seed of the annealing (default: the project's, else 0)."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Where to write motion.json (default: SOURCE/out/motion.json for a project or a folder with masks/, ./motion.json otherwise)."),
    plot: Optional[Path] = typer.Option(None, help="Draw the snapshot graph, motion path, outliers and spanning tree to this PNG."),
    points: int = typer.Option(100, help="Contour points per snapshot."),
    rotation_invariant: bool = typer.Option(False, help="Shape context angles relative to the contour tangent."),
    aux: Optional[Path] = typer.Option(None, help="JSON file of auxiliary contours: {id: [{label, xy}]}."),
    schedule: Schedule = typer.Option(Schedule.default, help="Annealing schedule: ours, or the paper's Appendix A."),
    metric: Metric = typer.Option(Metric.hellinger, help="Histogram distance inside Eq. 1 (euclidean = the paper's literal norm)."),
    fill: bool = typer.Option(True, help="Put back snapshots the Eq. 5 path misses (--no-fill: the paper's path alone)."),
    trim: float = typer.Option(0.3, help="Share of best-matched points left out of Eq. 1's means (0 = the paper's plain mean)."),
    one_animal: bool = typer.Option(False, "--one-animal", help="Take every mask as one animal, even one whose pieces look like two (similar size, far apart)."),
    max_border: Optional[float] = typer.Option(None, help="Largest share of a silhouette's outline that may lie on the picture's edge (default 0.25, or the project's max_border); that run of the outline is left out of the shape."),
) -> None:
    """Order the snapshots of SOURCE into a motion cycle and write motion.json.

    Example: zoopraxis order ../shared/data/muybridge/horse_gallop --json motion.json --plot graph.png
    """
    _about(source)
    from zoopraxis.pipeline import order_folder

    from zoopraxis.io import is_project

    if json_out is None:
        as_project = is_project(source) or (source / "masks").is_dir()
        json_out = source / "out" / "motion.json" if as_project else Path("motion.json")
    result, masks = order_folder(
        source, cycle=cycle.value if cycle else None, seed=seed, n_points=points,
        rotation_invariant=rotation_invariant, auxiliary=_read_aux(aux),
        paper_schedule=schedule is Schedule.paper, metric=metric.value, fill=fill, trim=trim,
        one_animal=one_animal, max_border=max_border,
    )
    from zoopraxis.io import atomic_write_bytes, atomic_write_json

    png = None
    if plot is not None:
        from zoopraxis.viz import render_graph_png

        png = render_graph_png(result, masks)
    doc = result.to_json()
    if is_project(source):  # what it was made from, for zoopraxis animate
        from zoopraxis.fingerprints import order_inputs
        from zoopraxis.io import load_project

        doc["inputs"] = order_inputs(load_project(source))
    atomic_write_json(json_out, doc)
    if png is not None:
        atomic_write_bytes(plot, png)
    _summary(result, json_out, plot)


def _summary(result, json_out: Path, plot: Path | None) -> None:
    how = ""
    if result.decision is not None:
        how = f" (auto, confidence {result.decision.confidence:.2f}, tour/path {result.decision.statistic:.3f})"
    typer.echo(f"cycle:     {result.cycle}{how}")
    typer.echo(f"order:     {' '.join(result.order)}  ({len(result.order)} of {len(result.ids)})")
    if result.filled:
        typer.echo(f"filled:    {' '.join(result.filled)} (put back into the Eq. 5 path)")
    typer.echo(f"outliers:  {' '.join(result.outliers) or '-'}")
    typer.echo(f"extremes:  {' '.join(result.extremes)}")
    e = result.energy
    typer.echo(f"energy:    {e.total:.4f} (local {e.local:.4f}, uniformity {e.uniformity:.4f}, distinction {e.distinction:.4f})")
    typer.echo(f"converged: {'yes' if result.converged else 'NO (restarts disagree; try another seed)'}")
    for sid, note in result.settings.get("silhouettes", {}).items():
        typer.echo(f"silhouette {sid}: {note}")
    typer.echo(f"wrote:     {json_out}" + (f", {plot}" if plot else ""))


@app.command()
def new(
    project: Path = typer.Argument(..., help="The project folder to create (must not exist, or be empty)."),
    images: list[Path] = typer.Argument(..., help="Input pictures (JPEG, PNG, WebP, TIFF)."),
) -> None:
    """Create a project folder: project.json, images/ (copies of IMAGES), masks/, out/.

    Example: zoopraxis new myherd herd.jpg
    """
    _about(project)
    from zoopraxis.io import create_project

    p = create_project(project, images)
    typer.echo(f"created {p.root} with {len(p.images)} picture(s): {', '.join(p.images)}")


def _parse_points(text: str, what: str) -> list[tuple[float, float]]:
    try:
        pts = [tuple(float(v) for v in p.split(",")) for p in text.split(";") if p.strip()]
    except ValueError:
        pts = []
    if not pts or any(len(p) != 2 for p in pts):
        raise typer.BadParameter(f"{what}: expected X,Y[;X,Y...], got {text!r}")
    return pts


@app.command()
def extract(
    source: Path = typer.Argument(..., help="A picture (JPEG, PNG, WebP, TIFF) or a project folder."),
    box: list[str] = typer.Option([], help="X0,Y0,X1,Y1 around one animal; repeat for several (pictures only)."),
    fg: list[str] = typer.Option([], help="Foreground stroke X,Y[;X,Y...] (one point: a dot); goes to the box it lies in."),
    bg: list[str] = typer.Option([], help="Background stroke X,Y[;X,Y...]."),
    brush: float = typer.Option(4.0, help="Stroke radius in pixels."),
    out: Optional[Path] = typer.Option(None, help="For a picture: writes OUT/masks/<id>.png and OUT/snapshots/<id>.png (RGBA cut-out)."),
    sheet: Optional[Path] = typer.Option(None, help="Also write a contact sheet of the cut-outs to this PNG."),
    force: bool = typer.Option(False, help="Project: re-extract every snapshot, not only the changed ones (imported masks too)."),
    auto: bool = typer.Option(False, "--auto", help="Project: first propose boxes for every picture with a simple background (sky, water, a plain wall, a white page) and add them to project.json as snapshots <picture>-auto-NN; proposals already there (IoU > 0.5 with a snapshot's box, excluded ones too) are not added again."),
) -> None:
    """Cut animals out with GrabCut: one mask and one RGBA cut-out per box.

    A project: every snapshot with a box, honouring its strokes; unchanged ones (and imported masks) are skipped.

    With --auto, boxes are proposed first: accept them, edit a box or add strokes in project.json and run extract again, or set "excluded": true.

    Example: zoopraxis extract herd.jpg --box 436,210,597,350 --fg 510,280 --out herd-out --sheet sheet.png

    Example: zoopraxis extract myflock --auto --sheet sheet.png
    """
    _about(source)
    from zoopraxis.io import atomic_write_bytes, is_project
    from zoopraxis.still.files import contact_sheet, encode_png

    if is_project(source):
        from zoopraxis.pipeline import extract_project
        from zoopraxis.still import ProposalConfig

        if box or fg or bg or out:
            raise typer.BadParameter(f"{source}: --box, --fg, --bg and --out are for a picture; a project keeps them in project.json")
        result = extract_project(source, force=force, propose=ProposalConfig() if auto else None)
        done, skipped = result.done, result.skipped
        if result.proposals is not None:
            _proposal_summary(result)
        cut_dir = source / "out" / "snapshots"
        names = {e.id: f"{e.id} (excluded)" if e.excluded else e.id for e in result.project.snapshots
                 if e.id in done or e.id in skipped}
    else:
        if auto:
            raise typer.BadParameter(f"{source}: --auto is for a project folder (zoopraxis new PROJECT PICTURE first)")
        from zoopraxis.io import read_picture
        from zoopraxis.still import assign_strokes, check_box, extract_many
        from zoopraxis.still.files import write_extractions

        if not box or out is None:
            raise typer.BadParameter(f"{source}: a picture needs at least one --box and --out")
        picture = read_picture(source)
        boxes = []
        for text in box:
            try:
                vals = [float(v) for v in text.split(",")]
            except ValueError:
                vals = []
            if len(vals) != 4:
                raise typer.BadParameter(f"--box: expected X0,Y0,X1,Y1, got {text!r}")
            boxes.append(check_box(vals, picture.shape, name=f"--box {text}"))
        per_box = assign_strokes(boxes, [_parse_points(t, "--fg") for t in fg],
                                 [_parse_points(t, "--bg") for t in bg])
        ids = [f"{source.stem}-{k:02d}" for k in range(len(boxes))]
        done = dict(zip(ids, extract_many(picture.rgb, boxes, per_box, brush=brush, names=ids)))
        skipped = []
        cut_dir = out / "snapshots"
        write_extractions(out / "masks", cut_dir, picture.rgb, done)
        names = {sid: sid for sid in done}
    for sid, r in done.items():
        typer.echo(f"{sid}: box {','.join(map(str, r.box))}, {int(r.mask.sum())} px")
    if skipped:
        typer.echo(f"up to date: {' '.join(skipped)}")
    if not is_project(source):
        typer.echo(f"wrote:     {out / 'masks'}, {cut_dir}")
    if sheet is not None:
        import numpy as np
        from PIL import Image

        cuts = {label: np.asarray(Image.open(cut_dir / f"{sid}.png").convert("RGBA")) for sid, label in names.items()
                if (cut_dir / f"{sid}.png").is_file()}
        atomic_write_bytes(sheet, encode_png(contact_sheet(cuts)))
        typer.echo(f"sheet:     {sheet} ({len(cuts)} cut-outs)")


def _proposal_summary(result) -> None:
    p = result.proposals
    for image, found in p.found.items():
        new = sum(s.image == image for s in p.added)
        typer.echo(f"{image}: {found} proposed, {new} new, {p.known[image]} already in the project")
    if result.rejected:
        typer.echo(f"left out (GrabCut found nothing in the box): {' '.join(result.rejected)}")


@app.command("import-masks")
def import_masks(
    project: Path = typer.Argument(..., help="The project folder."),
    source: Path = typer.Argument(..., help="A folder of mask pictures (PNG, GIF, BMP, TIFF, WebP; white or opaque = animal), id = file stem; a masks/ subfolder is used when present."),
    image: Optional[str] = typer.Option(None, help="The picture (file name in images/) of the new snapshots; needed when the project has several."),
) -> None:
    """Import masks made elsewhere: masks/<id>.png, out/snapshots/<id>.png and snapshot entries.

    A mask named like a snapshot replaces its mask (the snapshot keeps its box, strokes and flags); any other name becomes a new snapshot whose box is the mask's bounding box. Each mask must have its picture's size and must not be empty; if one fails, nothing changes.

    Imported masks stay: zoopraxis extract PROJECT leaves them alone until their snapshot's box or strokes change (or --force).

    Example: zoopraxis import-masks myherd ~/gimp-masks --image herd.jpg
    """
    _about(project)
    from zoopraxis.mask_import import import_masks as run

    result = run(project, source, image=image)
    for sid in result.added:
        typer.echo(f"added:    {sid} ({result.images[sid]})")
    for sid in result.replaced:
        typer.echo(f"replaced: {sid} ({result.images[sid]})")
    typer.echo(f"wrote:    {project / 'masks'}, {project / 'out' / 'snapshots'}")


@app.command()
def morph(
    src: Path = typer.Argument(..., help="RGBA picture of one snapshot (alpha = the animal)."),
    dst: Path = typer.Argument(..., help="RGBA picture of the next snapshot, the same size."),
    frames: int = typer.Option(8, help="In-between pictures to write (not counting SRC and DST)."),
    out: Path = typer.Option(..., help="Folder for the in-betweens."),
    points: int = typer.Option(100, help="Outline points paired between the two silhouettes."),
    one_animal: bool = typer.Option(False, "--one-animal", help="Take a silhouette whose pieces look like two animals as one."),
) -> None:
    """Thin-plate-spline morph: N in-between RGBA pictures, the k-th at t = k / (N + 1).

    Files are OUT/<SRC stem>-<DST stem>-<k>.png, k zero-padded so names sort in time order.

    Example: zoopraxis morph herd-out/snapshots/a.png herd-out/snapshots/b.png --frames 6 --out morph
    """
    from zoopraxis.io import atomic_write_bytes, read_picture
    from zoopraxis.still.files import encode_png
    from zoopraxis.warp import morph as morph_frames

    if frames < 1:
        raise typer.BadParameter(f"--frames: expected at least 1, got {frames}")
    pictures = []
    for path in (src, dst):
        pic = read_picture(path)
        if pic.alpha is None:
            raise typer.BadParameter(f"{path}: has no alpha channel; morph needs RGBA cut-outs (alpha = the animal)")
        pictures.append(pic.rgba8())
    (h0, w0), (h1, w1) = (p.shape[:2] for p in pictures)
    if (h0, w0) != (h1, w1):
        raise typer.BadParameter(f"{dst}: is {w1}x{h1} but {src} is {w0}x{h0} (W x H); morph needs pictures of one size")
    times = [k / (frames + 1) for k in range(1, frames + 1)]
    result = morph_frames(pictures[0], pictures[1], times, n_points=points, one_animal=one_animal,
                          names=(str(src), str(dst)))
    width = len(str(frames))
    for k, picture in enumerate(result, start=1):
        atomic_write_bytes(out / f"{src.stem}-{dst.stem}-{k:0{width}d}.png", encode_png(picture))
    typer.echo(f"wrote {frames} in-between(s) to {out}")


class Pose(str, Enum):
    auto = "auto"
    affine = "affine"
    similarity = "similarity"
    scale = "scale"
    none = "none"


@app.command()
def refine(
    project: Path = typer.Argument(..., help="A project folder with extracted snapshots."),
    pose: Pose = typer.Option(Pose.auto, help="Pose model fitted on the stable points: the paper's affine, a similarity, a uniform scale, or none; auto = per snapshot the richest of affine, similarity and scale that neither stretches it (1.25x) nor turns it (15 degrees)."),
    morphology: bool = typer.Option(True, help="Regress the outline trajectories onto a B-spline (paper 4.2)."),
    control_points: Optional[int] = typer.Option(None, help="B-spline control points (default: min(15, n/2), at least 4)."),
    points: int = typer.Option(100, help="Outline points carried along the path."),
    feather: float = typer.Option(4.0, help="Seam softness of the appearance transfer, pixels."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Also write refined.json here."),
) -> None:
    """Make the snapshots on the motion path consistent in pose, morphology and appearance.

    Uses PROJECT/out/motion.json (ordering first when it is missing or stale), the project's
    stable_region and appearance_regions, and writes PROJECT/out/refined/: <id>.png on one
    canvas, refined.json, sheet.png (as found, pose only, refined) and trajectories.png.

    Example: zoopraxis refine examples/herd
    """
    _about(project)
    from zoopraxis.refinement import refine_project
    from zoopraxis.still import RefineConfig

    config = RefineConfig(n_points=points, pose=pose.value, morphology=morphology, control_points=control_points,
                          feather=feather)
    result = refine_project(project, config=config)
    r = result.refined
    doc = result.doc
    if json_out is not None:
        _write_report(json_out, doc)
    m = doc["morphology"]
    if result.ordered:
        typer.echo(f"ordered:    {project / 'out' / 'motion.json'} was missing or stale; wrote it")
    typer.echo(f"path:       {' '.join(r.ids[:r.path])}  (reference {r.ids[r.reference]})")
    if r.branches:
        typer.echo(f"off path:   {' '.join(f'{c} (from {p})' for c, p in r.branches.items())}")
    from collections import Counter

    used = ", ".join(f"{how} {n}x" for how, n in sorted(Counter(r.pose[:r.reference] + r.pose[r.reference + 1:]).items()))
    typer.echo(f"pose:       {config.pose}: {used or '-'}; fitted on {len(r.stable)} of {r.tracks.shape[1]} outline points "
               f"({'the stable region' if r.stable_from == 'region' else 'chosen from the data'})")
    typer.echo("morphology: " + (f"B-spline m = {m['control_points']}, points moved {m['mean_shift_px']:.2f} px on "
                                  f"average (at most {m['max_shift_px']:.1f})" if m["control_points"] else "off (too few snapshots or --no-morphology)"))
    typer.echo(f"appearance: {len(r.appearance)} snapshot(s) took the reference's regions" if r.appearance
               else "appearance: no regions marked")
    typer.echo(f"canvas:     {r.pictures[0].shape[1]}x{r.pictures[0].shape[0]}, {r.seconds['total']:.2f} s")
    typer.echo(f"wrote:      {result.folder}/ ({len(result.files)} files)")


@app.command()
def render(
    project: Path = typer.Argument(..., help="A project folder (refined first when out/refined/ is missing)."),
    format: str = typer.Option("gif,mp4", "--format", help="Comma-separated: gif, mp4, webp, apng, png (a frame folder), sheet."),
    fps: Optional[float] = typer.Option(None, help="Frames per second (default: the project's animation.fps, 25)."),
    seconds: Optional[float] = typer.Option(None, help="Length of the clip (default: the project's, 4)."),
    rate: Optional[float] = typer.Option(None, help="Motion cycles per second of every individual (seconds x rate whole: a seamless loop)."),
    blur: Optional[int] = typer.Option(None, help="Motion-blur samples per individual and frame (1: none; default the project's, 5)."),
    loop: Optional[bool] = typer.Option(None, "--loop/--no-loop", help="Lengthen the clip to the first duration in which every animal plays whole cycles and comes round its track, so it loops seamlessly (default: the project's animation.loop)."),
    size: Optional[str] = typer.Option(None, help="Output size WxH (default: the picture's)."),
    out: Optional[Path] = typer.Option(None, help="Folder for the clips (default PROJECT/out)."),
) -> None:
    """Animate every refined individual of the project's picture from where it stands, along
    its trajectory (project.json animation.individuals), over the picture with the animals
    removed, and write animation.<format> files.

    Example: zoopraxis render examples/flock --format gif,mp4,webp --seconds 2 --rate 1.5
    """
    _about(project)
    from zoopraxis.rendering import RenderSettings, render_project

    formats = _formats(format)
    wh = None
    if size is not None:
        try:
            wh = tuple(int(v) for v in size.lower().split("x"))
        except ValueError:
            wh = ()
        if len(wh) != 2 or min(wh) <= 0:
            raise typer.BadParameter(f"--size: expected WxH, e.g. 960x540, got {size!r}")
    settings = RenderSettings(fps=fps, seconds=seconds, rate=rate, blur_samples=blur, size=wh, loop=loop)
    with _progress("rendering") as progress:
        written = render_project(project, formats, settings=settings, out=out, progress=progress)
    for path in written:
        typer.echo(f"wrote: {path}")


@app.command()
def animate(
    project: Path = typer.Argument(..., help="A project folder."),
    format: str = typer.Option("gif,mp4", "--format", help="Comma-separated: gif, mp4, webp, apng, png, sheet."),
) -> None:
    """Run every stage of PROJECT that is out of date (extract, order, refine), then render.

    Each stage records what it was made from and runs again only when that changed (a box,
    a stroke, a mask, the cycle type, the regions); the render always runs.

    Example: zoopraxis animate examples/flock
    """
    _about(project)
    from zoopraxis.animate import animate_project

    formats = _formats(format)  # before any stage runs
    with _progress("rendering") as progress:
        result = animate_project(project, formats, progress=progress)
    typer.echo(f"ran:        {' '.join(result.ran)}")
    typer.echo(f"up to date: {' '.join(result.fresh) or '-'}")
    for path in result.files:
        typer.echo(f"wrote:      {path}")


@app.command()
def demo(
    out: Path = typer.Option(Path("demo-out"), help="Folder for the results."),
    seconds: float = typer.Option(6.0, help="Length of the clip."),
) -> None:
    """The still-picture pipeline end to end on the sample inside the package: a herd
    composed from Muybridge's gallop photographs (public domain) over a painted landscape,
    extracted, ordered, refined and rendered galloping across.

    Writes OUT/animation.gif, OUT/animation.mp4, OUT/motion.json, OUT/graph.png, OUT/herd.png
    (the still) and OUT/project/ (the project folder, to open and change).

    Example: zoopraxis demo --out demo-out --seconds 4
    """
    import time

    from zoopraxis.demo import run_demo

    if not seconds > 0:
        raise typer.BadParameter(f"--seconds: expected more than 0, got {seconds}")
    t0 = time.perf_counter()
    made = run_demo(out, seconds=seconds)
    result = made["cycle"]
    typer.echo(f"herd:      {len(made['herd'].ids)} horses composed from the gallop photographs into {out / 'herd.png'}")
    _summary(result, out / "motion.json", out / "graph.png")
    for path in made["files"][:-3]:
        typer.echo(f"wrote:     {path}")
    typer.echo(f"took:      {time.perf_counter() - t0:.1f} s")


AXIS_HELP = ("The body axis: auto (body for a side view whose longest path runs into a hanging leg, else longest), "
             "longest (the paper's), thickest, or body (ends in the lowest quarter are feet, not the body's ends).")


@app.command("skeleton")
def skeleton_cmd(
    mask: Path = typer.Argument(..., help="A mask picture (white or opaque = the animal)."),
    points: int = typer.Option(30, "--points", help="K, the number of equally spaced skeleton points (>= 2)."),
    head: str = typer.Option("left", help="Which end is the head: left, right, top, bottom, or X,Y (the end nearer that point)."),
    axis: str = typer.Option("auto", help=AXIS_HELP),
    json_out: Path = typer.Option(..., "--json", help="Where to write the points, radii and spacing."),
) -> None:
    """Skeleton points of a silhouette (paper: animal models from images, section 2.2).

    Writes {"points": [[x, y], ...], "radii": [...], "spacing": r} in pixels, head first.

    Example: zoopraxis skeleton snake.png --points 30 --json skeleton.json
    """
    _about(mask)
    from zoopraxis.body import skeleton
    from zoopraxis.io import read_mask

    where = _parse_head(head)
    result = skeleton(read_mask(mask), points=points, head=where, axis=axis, name=str(mask))
    _write_report(json_out, result.to_json())
    typer.echo(f"wrote: {json_out} ({len(result.points)} points {result.spacing:.2f} px apart)")


@app.command("model3d")
def model3d(
    image: Path = typer.Argument(..., help="The animal's picture (JPEG, PNG, WebP, TIFF)."),
    background: Optional[Path] = typer.Option(None, help="The empty scene, same size: the animal is what differs from it."),
    mask: Optional[Path] = typer.Option(None, help="A mask picture of the animal instead (white or opaque = the animal), same size."),
    points: int = typer.Option(30, "--points", help="K, skeleton points along the whole body axis (>= 2)."),
    eccentricity: float = typer.Option(0.7, help="Depth semi-axis of each ellipse section over d(p) (1 = round)."),
    rings: int = typer.Option(16, "--rings", help="M, vertices on each ellipse section (>= 3)."),
    parts: bool = typer.Option(True, "--parts/--no-parts", help="Head, body, tail and legs as parts joined at joints, or one axis (a snake)."),
    head: str = typer.Option("left", help="Which end is the head: left, right, top, bottom, or X,Y (the end nearer that point)."),
    axis: str = typer.Option("auto", help=AXIS_HELP),
    scale: float = typer.Option(0.01, help="Metres per pixel."),
    out: Path = typer.Option(..., "--out", help="The model: .glb, .gltf (buffer embedded), .wrl (VRML 2.0) or .obj."),
    preview: Optional[Path] = typer.Option(None, help="Also write a PNG of the model rendered from two viewpoints."),
) -> None:
    """A 3D model of ellipse sections around skeleton points (paper: animal models from images, 2.2).

    Example: zoopraxis model3d goat.jpg --background empty.jpg --points 30 --out goat.glb --preview goat.png
    """
    _about(image)
    from zoopraxis.body import articulate, skeleton, subtract_background
    from zoopraxis.body._mesh import body_mesh
    from zoopraxis.errors import ConfigError, MaskError
    from zoopraxis.export import model_suffix, write_model
    from zoopraxis.io import read_mask, read_picture

    model_suffix(out)
    if (background is None) == (mask is None):
        raise ConfigError("model3d: give either --background BG or --mask MASK (one of them)")
    where = _parse_head(head)
    picture = read_picture(image)
    if background is not None:
        bg = read_picture(background)
        silhouette = subtract_background(picture.rgb, bg.rgb, name=str(image)).mask
    else:
        silhouette = read_mask(mask)
        if silhouette.shape != picture.shape:
            raise ConfigError(f"--mask: {mask} is {silhouette.shape[1]}x{silhouette.shape[0]} but {image} is "
                              f"{picture.shape[1]}x{picture.shape[0]} (W x H); give the mask of that picture")
        if not silhouette.any():
            raise MaskError(f"--mask: {mask} is empty (no pixel is set)")
    find = articulate if parts else skeleton
    body = find(silhouette, points=points, head=where, axis=axis, name=str(mask or image))
    mesh = body_mesh(body, eccentricity=eccentricity, ring_points=rings, scale=scale, name=image.stem)
    write_model(out, mesh)
    size = mesh.bounds[1] - mesh.bounds[0]
    typer.echo(f"wrote: {out} ({len(mesh.parts)} part(s): {', '.join(mesh.parts)}; {len(mesh.vertices)} vertices, "
               f"{len(mesh.faces)} triangles; {size[0]:.2f} x {size[1]:.2f} x {size[2]:.2f} m)")
    if preview is not None:
        from zoopraxis.io import atomic_write_bytes
        from zoopraxis.viz import model_preview

        atomic_write_bytes(preview, model_preview(mesh))
        typer.echo(f"wrote: {preview}")


@eval_app.command("order")
def eval_order(
    dirs: list[Path] = typer.Argument(..., help="Sequence folders with masks/ and cycle.json."),
    draws: int = typer.Option(200, help="Random draws per sequence (200: the score of one seed varies by about 0.005; 40 gives about 0.01)."),
    seed: int = typer.Option(0, help="Seed of the draws."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write every score to this JSON file."),
    frames: Optional[str] = typer.Option(None, help="FIRST-LAST: draw from these frames instead of cycle.json's periodic ranges; scores a sequence cycle.json calls not usable too (reported, not in the mean)."),
    occlude: bool = typer.Option(False, help="Put a post and a rope, still in the picture, in front of every mask first (animals cut into pieces)."),
    largest_piece: bool = typer.Option(False, help="Trace each mask's largest piece alone, not every piece (for comparison)."),
) -> None:
    """Score our ordering and every baseline on sequences with a known cycle (DESIGN.md protocol).

    Example: zoopraxis eval order ../shared/data/muybridge/horse_gallop ../shared/data/davis/flamingo
    """
    from zoopraxis.eval.order import evaluate_order, format_table

    dirs = _sequences(dirs, "cycle.json")
    options = {**({"occlude": True} if occlude else {}), **({"pieces": "largest"} if largest_piece else {})}
    if frames is not None:
        first, _, last = frames.partition("-")
        if not (first.isdigit() and last.isdigit() and int(first) <= int(last)):
            from zoopraxis.errors import ConfigError

            raise ConfigError(f"--frames: expected FIRST-LAST frame numbers, FIRST <= LAST, got {frames!r}")
        options["ranges"] = [(int(first), int(last))]
    report = evaluate_order(dirs, draws=draws, seed=seed, progress=lambda s: typer.echo(s, err=True), **options)
    typer.echo(format_table(report))
    _write_report(json_out, report)


@eval_app.command("extract")
def eval_extract(
    dirs: list[Path] = typer.Argument(..., help="Sequence folders with frames/*.jpg and masks/*.png."),
    step: int = typer.Option(10, help="Use every STEP-th frame."),
    strokes: int = typer.Option(10, help="Simulated corrective strokes at most (NoC@85 is capped here)."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write every score to this JSON file."),
) -> None:
    """Interactive segmentation protocol: IoU from the box, after each simulated stroke, NoC@85.

    Example: zoopraxis eval extract ../shared/data/davis/bear ../shared/data/davis/rhino
    """
    from zoopraxis.eval.extract import evaluate_extract, format_extract

    dirs = _sequences(dirs, "frames")
    report = evaluate_extract(dirs, step=step, max_strokes=strokes,
                              progress=lambda s: typer.echo(s, err=True))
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
    report = evaluate_interp(dirs, step=step, progress=lambda s: typer.echo(s, err=True))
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
                               progress=lambda s: typer.echo(s, err=True))
    typer.echo(format_bullseye(report))
    _write_report(json_out, report)


def _one_line(text: str) -> str:
    """``text`` on one line: its lines joined, runs of blanks made one space."""
    return " ".join(str(text).split())


def _param_name(param) -> str:
    """How the user wrote a parameter: ``--cycle`` for an option, ``SOURCE`` for an argument."""
    opts = [o for o in getattr(param, "opts", None) or [] if o.startswith("-")]
    if opts:
        return max(opts, key=len)
    return (getattr(param, "name", None) or "argument").upper()


def _command_name(ctx) -> str:
    """The subcommand a usage error is about (``order``, ``eval extract``), or ``zoopraxis``."""
    path = ctx.command_path if ctx is not None else ""
    return path.partition(" ")[2] or "zoopraxis"


def _given(argv: list[str], param) -> str | None:
    """The value the user gave an option on the command line (its last one), if any."""
    opts = [o for o in getattr(param, "opts", None) or [] if o.startswith("-")]
    value = None
    for k, arg in enumerate(argv):
        for opt in opts:
            if arg == opt and k + 1 < len(argv):
                value = argv[k + 1]
            elif arg.startswith(opt + "="):
                value = arg[len(opt) + 1:]
    return value


def usage_line(exc: Exception, argv: list[str] | None = None) -> str:
    """One line ``zoopraxis: <input>: <problem>`` for a command-line usage error: a bad
    option value, a missing argument, an unknown option or command, an extra argument.

    The parser's own rendering (a usage text and a box drawn to the terminal's width) is
    never used: it breaks a long path or message over several lines.
    """
    from typer._click import exceptions as ce

    message = _one_line(getattr(exc, "message", None) or str(exc))
    if message.startswith("Value error, "):
        message = message[len("Value error, "):]
    if message[:2].istitle():  # "No such command": our messages start in lower case
        message = message[0].lower() + message[1:]
    ctx = getattr(exc, "ctx", None)
    command = _command_name(ctx)
    help_hint = f" (see zoopraxis {command} --help)" if command != "zoopraxis" else " (see zoopraxis --help)"
    if isinstance(exc, ce.MissingParameter):
        param = exc.param
        kind = exc.param_type or (getattr(param, "param_type_name", None) if param is not None else None) or "parameter"
        what = _param_name(param) if param is not None else command
        return f"zoopraxis: {what}: missing {kind}{help_hint}"
    if isinstance(exc, ce.BadParameter):
        if exc.param is not None:
            value = _given(argv or [], exc.param)
            if value is not None and value not in message:
                message = f"{message.rstrip('.')} (got {value!r})"
            return f"zoopraxis: {_param_name(exc.param)}: {message}"
        if exc.param_hint is not None:
            hint = exc.param_hint if isinstance(exc.param_hint, str) else " / ".join(exc.param_hint)
            return f"zoopraxis: {hint}: {message}"
        return f"zoopraxis: {message}"  # ours: the message starts with the option or the file
    if isinstance(exc, ce.NoSuchOption):
        also = f"; did you mean {', '.join(sorted(exc.possibilities))}?" if exc.possibilities else ""
        return f"zoopraxis: {exc.option_name}: no such option for zoopraxis {command}{also}{help_hint}"
    if isinstance(exc, ce.BadOptionUsage):
        return f"zoopraxis: {exc.option_name}: {message}"
    if isinstance(exc, ce.FileError):
        return f"zoopraxis: {exc.filename}: {message}"
    return f"zoopraxis: {command}: {message}{help_hint if isinstance(exc, ce.UsageError) else ''}"


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the app, turning every error a user can cause (bad input, a bad
    option value, a usage error) into one line ``zoopraxis: <input>: <problem>`` on stderr
    and exit code 2, whatever the terminal's width. Help stays rich."""
    from typer._click import exceptions as ce

    argv = list(sys.argv[1:] if argv is None else argv)
    _INPUT.clear()
    logging.basicConfig(level=logging.WARNING, format="zoopraxis: %(message)s")
    try:
        code = app(args=argv, prog_name="zoopraxis", standalone_mode=False)
    except ce.NoArgsIsHelpError as exc:  # a bare command group: its help, not an error
        typer.echo(exc.ctx.get_help())
        return 0
    except ce.ClickException as exc:
        typer.echo(usage_line(exc, argv), err=True)
        return 2 if isinstance(exc, ce.UsageError) else exc.exit_code
    except ZoopraxisError as exc:
        message = _one_line(exc)
        if not _names_input(message) and _INPUT:
            message = f"{_INPUT[0]}: {message}"
        typer.echo(f"zoopraxis: {message}", err=True)
        return 2
    except typer.Abort:
        typer.echo("zoopraxis: aborted", err=True)
        return 1
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return code if isinstance(code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
