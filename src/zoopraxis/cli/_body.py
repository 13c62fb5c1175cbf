"""Commands of the 3D models (Panagiotakis and Tziritas): skeleton, model3d."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from zoopraxis.cli._app import _about, _check, _finite, _parse_head, _writable, _write_report, app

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
    _check(points >= 2, "--points", "at least 2 skeleton points", points)
    _writable(json_out, "--json")
    from zoopraxis.body import skeleton
    from zoopraxis.io import read_mask

    where = _parse_head(head)
    result = skeleton(read_mask(mask), n_points=points, head=where, axis=axis, name=str(mask))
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
    view: str = typer.Option("side", "--view", help="How the picture saw the animal: side, or top (from above: a snake on the ground)."),
    out: Path = typer.Option(..., "--out", help="The model: .glb, .gltf (buffer embedded), .wrl (VRML 2.0) or .obj."),
    preview: Optional[Path] = typer.Option(None, help="Also write a PNG of the model rendered from two viewpoints."),
) -> None:
    """A 3D model of ellipse sections around skeleton points (paper: animal models from images, 2.2).

    The model is in metres, +Y up, standing on y = 0, centred on the origin and facing +X.

    Example: zoopraxis model3d goat.jpg --background empty.jpg --points 30 --out goat.glb --preview goat.png
    """
    _about(image)
    _check(points >= 2, "--points", "at least 2 skeleton points", points)
    _check(rings >= 3, "--rings", "at least 3 vertices on each section", rings)
    _check(_finite(scale) and scale > 0, "--scale", "metres per pixel > 0", scale)
    _writable(out, "--out")
    _writable(preview, "--preview")
    from zoopraxis.project.model3d import model_from_picture

    made = model_from_picture(image, out, background=background, mask=mask, n_points=points,
                              eccentricity=eccentricity, n_ring_points=rings, parts=parts, head=_parse_head(head),
                              axis=axis, scale=scale, view=view, preview=preview)
    mesh = made.mesh
    size = mesh.bounds[1] - mesh.bounds[0]
    typer.echo(f"wrote: {out} ({len(mesh.parts)} part(s): {', '.join(mesh.parts)}; {len(mesh.vertices)} vertices, "
               f"{len(mesh.faces)} triangles; {size[0]:.2f} x {size[1]:.2f} x {size[2]:.2f} m)")
    if preview is not None:
        typer.echo(f"wrote: {preview}")


SYNTH_FROM_HELP = ("The sequence to learn from (for a lizard: its body wave): a folder of masks (or with masks/), "
                   "a folder with frames/ and background.png (the empty scene), or a midline CSV (frame, point, x, y); "
                   "for a quadruped a side-view folder with masks/ (and badja_joints.json, whose paws give the gait) "
                   "or one side-view mask picture (a dark animal on a light ground is inverted).")


@app.command("synth")
def synth(
    kind: str = typer.Argument(..., help="snake (land: the head-to-tail rule), water-snake, lizard (the snake's body wave plus four legs), or quadruped."),
    source: Path = typer.Option(..., "--from", help=SYNTH_FROM_HELP),
    seconds: float = typer.Option(10.0, "--seconds", help="Duration of the synthesised motion (> 0)."),
    out: list[Path] = typer.Option(..., "--out", help="Animated model: .glb (skinned) or .wrl (VRML 2.0); repeat for both."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Also write the states and skeleton points per frame."),
    preview: Optional[Path] = typer.Option(None, "--preview", help="Also write a clip of the motion (.gif, .mp4, .webp, .png)."),
    fps: float = typer.Option(30.0, "--fps", help="Frames per second of the synthesised motion."),
    seed: int = typer.Option(0, "--seed", help="Seed of every random choice (the same seed, the same motion)."),
    length: Optional[float] = typer.Option(None, "--length", help="Length of the body axis in metres, measured along it (head, neck and back of a quadruped: longer than its nose-to-tail span when the neck rises); default: snake 1.2, water-snake 0.8, lizard 0.3, quadruped 1.4."),
    points: int = typer.Option(30, "--points", help="K, skeleton points per frame of the sequence."),
    head: str = typer.Option("left", help="The first frame's head end: left, right, top, bottom, or X,Y."),
    source_fps: Optional[float] = typer.Option(None, "--source-fps", help="The sequence's frame rate, where its folder's cycle.json does not give it."),
    frames: Optional[int] = typer.Option(None, "--frames", help="Learn from at most this many frames (the first)."),
    states: int = typer.Option(1000, "--states", help="Random states in the roadmap (snakes, the lizard's body)."),
    gait: Optional[Path] = typer.Option(None, "--gait", help="quadruped: measure the gait on this clip (frames/, masks/, badja_joints.json) instead of --from's."),
) -> None:
    """Motion learned from an image sequence, synthesised for as long as wanted (paper: animal models, 2.3).

    Example: zoopraxis synth snake --from worm/ --seconds 10 --out snake.glb --out snake.wrl --preview snake.gif
    """
    _about(source)
    for path in out:
        _writable(path, "--out")
    _writable(json_out, "--json")
    _writable(preview, "--preview")
    from zoopraxis.project.synth import synthesise

    made = synthesise(kind, source, out, seconds=seconds, json_out=json_out, preview=preview, fps=fps, seed=seed,
                      length_m=length, n_points=points, head=_parse_head(head), source_fps=source_fps, limit=frames,
                      n_states=states, gait_from=gait)
    info = made.motion.info
    typer.echo(f"learned from: {info.get('learned_from', source)}")
    typer.echo(f"synthesised: {made.motion.n_frames} frames at {made.motion.fps:g} fps ({made.motion.seconds:.2f} s), "
               f"{len(made.rig.joint_names)} joints")
    if "largest_angle_change_per_frame_rad" in info:
        typer.echo(f"largest change of a skeleton angle per frame: {info['largest_angle_change_per_frame_rad']:.3f} rad; "
                   f"states passed: {info['states_passed']} of {info['states_in_roadmap']}")
    for p in made.files:
        typer.echo(f"wrote: {p}")
