"""Commands of the still-picture pipeline (Xu et al.): new, extract, import-masks, order, morph,
refine, render, animate, demo."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from zoopraxis.cli._app import (Cycle, Metric, Schedule, _about, _check, _finite, _formats, _progress, _read_aux,
                                _writable, _write_report, _writes, app)
from zoopraxis.cli._scale import SCHEDULER_HELP, WORKERS_HELP, cluster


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
    _check(points >= 3, "--points", "at least 3 contour points", points)
    _check(_finite(trim) and 0 <= trim < 1, "--trim", "a fraction in [0, 1)", trim)
    _writable(json_out, "--json")
    _writable(plot, "--plot")
    _check(max_border is None or (_finite(max_border) and 0 <= max_border <= 1), "--max-border", "a share in [0, 1]",
           max_border)
    _writes(source, "order")
    from zoopraxis.project.order import order_folder

    from zoopraxis.io import MOTION_FILE, is_project

    if json_out is None:
        as_project = is_project(source) or (source / "masks").is_dir()
        json_out = source / MOTION_FILE if as_project else Path("motion.json")
    from zoopraxis.project.folder import ProjectFolder

    folder = ProjectFolder(source) if is_project(source) else None
    result, masks = order_folder(
        folder or source, cycle=cycle.value if cycle else None, seed=seed, n_points=points,
        rotation_invariant=rotation_invariant, auxiliary=_read_aux(aux),
        paper_schedule=schedule is Schedule.paper, metric=metric.value, fill=fill, trim=trim,
        one_animal=one_animal, max_border=max_border,
    )
    from zoopraxis.io import atomic_write_bytes, write_motion

    png = None
    if plot is not None:
        from zoopraxis.viz import render_graph_png

        png = render_graph_png(result, masks)
        atomic_write_bytes(plot, png)  # the extra first: when it cannot be written, motion.json is not either
    if folder is not None:  # with what it was made from, for zoopraxis animate
        from zoopraxis.project.order import project_document

        write_motion(json_out, project_document(folder, result))
    else:
        write_motion(json_out, result.to_json())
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
    _writable(sheet, "--sheet")
    from zoopraxis.io import atomic_write_bytes, encode_png, is_project
    from zoopraxis.project.files import contact_sheet

    if is_project(source):
        from zoopraxis.extract import ProposalConfig
        from zoopraxis.project.extract import extract_project

        if box or fg or bg or out:
            raise typer.BadParameter(f"{source}: --box, --fg, --bg and --out are for a picture; a project keeps them in project.json")
        _writes(source, "extract")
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
        from zoopraxis.project.extract import extract_picture

        _check(_finite(brush) and brush > 0, "--brush", "a stroke radius > 0 pixels", brush)
        _writable(out, "--out", folder=True)
        if not box or out is None:
            raise typer.BadParameter(f"{source}: a picture needs at least one --box and --out")
        boxes = []
        for text in box:
            try:
                vals = [float(v) for v in text.split(",")]
            except ValueError:
                vals = []
            if len(vals) != 4:
                raise typer.BadParameter(f"--box: expected X0,Y0,X1,Y1, got {text!r}")
            boxes.append((vals, f"--box {text}"))
        done = extract_picture(source, [b for b, _ in boxes], out, fg=[_parse_points(t, "--fg") for t in fg],
                               bg=[_parse_points(t, "--bg") for t in bg], brush=brush, names=[n for _, n in boxes])
        skipped = []
        cut_dir = out / "snapshots"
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
    _writes(project, "import-masks")
    from zoopraxis.project.import_masks import import_masks as run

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
    from zoopraxis.io import atomic_write_bytes, encode_png, read_picture
    from zoopraxis.warp import morph as morph_frames

    if frames < 1:
        raise typer.BadParameter(f"--frames: expected at least 1, got {frames}")
    _check(points >= 3, "--points", "at least 3 outline points", points)
    _writable(out, "--out", folder=True)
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
    _writable(json_out, "--json")
    _writes(project, "refine")
    from zoopraxis.project.refine import refine_project
    from zoopraxis.refine import RefineConfig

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
    scheduler: Optional[str] = typer.Option(None, help=SCHEDULER_HELP + " The frames are split into runs."),
    workers: Optional[int] = typer.Option(None, help=WORKERS_HELP),
) -> None:
    """Animate every refined individual of the project's picture from where it stands, along
    its trajectory (project.json animation.individuals), over the picture with the animals
    removed, and write animation.<format> files.

    Example: zoopraxis render examples/flock --format gif,mp4,webp --seconds 2 --rate 1.5
    """
    _about(project)
    from zoopraxis.project.render import RenderConfig, render_project

    formats = _formats(format)
    _check(fps is None or (_finite(fps) and fps > 0), "--fps", "frames per second > 0", fps)
    _check(seconds is None or (_finite(seconds) and seconds > 0), "--seconds", "a length > 0 seconds", seconds)
    _check(rate is None or (_finite(rate) and rate >= 0), "--rate", "cycles per second >= 0", rate)
    _check(blur is None or blur >= 1, "--blur", "at least 1 sample", blur)
    wh = None
    if size is not None:
        try:
            wh = tuple(int(v) for v in size.lower().split("x"))
        except ValueError:
            wh = ()
        if len(wh) != 2 or min(wh) <= 0:
            raise typer.BadParameter(f"--size: expected WxH, e.g. 960x540, got {size!r}")
    _writable(out, "--out", folder=True)
    _writes(project, "render")
    if out is not None:  # its own temporaries in a folder that is not the project's
        from zoopraxis.io._leftovers import remove_leftovers
        from zoopraxis.project.render import output_names

        remove_leftovers(out, names=output_names(formats), recursive=False)
    config = RenderConfig(fps=fps, seconds=seconds, rate=rate, blur=blur, size=wh, loop=loop)
    with cluster(scheduler, workers) as client, _progress("rendering") as progress:
        written = render_project(project, formats, config=config, out=out, progress=progress, client=client)
    for path in written:
        typer.echo(f"wrote: {path}")


@app.command()
def animate(
    project: Path = typer.Argument(..., help="A project folder."),
    format: str = typer.Option("gif,mp4", "--format", help="Comma-separated: gif, mp4, webp, apng, png, sheet."),
    scheduler: Optional[str] = typer.Option(None, help=SCHEDULER_HELP + " The render's frames are split into runs."),
    workers: Optional[int] = typer.Option(None, help=WORKERS_HELP),
) -> None:
    """Run every stage of PROJECT that is out of date (extract, order, refine), then render.

    Each stage records what it was made from and runs again only when that changed (a box,
    a stroke, a mask, the cycle type, the regions); the render always runs.

    Example: zoopraxis animate examples/flock
    """
    _about(project)
    from zoopraxis.project.animate import animate_project

    formats = _formats(format)  # before any stage runs
    _writes(project, "animate")
    with cluster(scheduler, workers) as client, _progress("rendering") as progress:
        # the render's frames: a stage refusing its input says only that
        result = animate_project(project, formats, progress=lambda d, t, m: progress(d, t, m)
                                 if d and m.startswith("render:") else None, client=client)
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

    from zoopraxis.project.demo import run_demo

    if not seconds > 0:
        raise typer.BadParameter(f"--seconds: expected more than 0, got {seconds}")
    _writable(out, "--out", folder=True)
    t0 = time.perf_counter()
    made = run_demo(out, seconds=seconds)
    result = made["cycle"]
    typer.echo(f"herd:      {len(made['herd'].ids)} horses composed from the gallop photographs into {out / 'herd.png'}")
    _summary(result, out / "motion.json", out / "graph.png")
    for path in made["files"][:-3]:
        typer.echo(f"wrote:     {path}")
    typer.echo(f"took:      {time.perf_counter() - t0:.1f} s")
