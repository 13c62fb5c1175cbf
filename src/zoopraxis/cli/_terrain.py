"""Commands of the 3D world (Panagiotakis and Tziritas, sections 2.4-2.5): plan."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from zoopraxis.cli._app import _about, _writable, _write_report, app

WORLD_HELP = ("The world: jacksboro (matplotlib's Jacksboro fault DEM), topobathy (its Salish Sea grid), an .npz "
              "DEM, or a point cloud (.npy, .csv, .xyz: X, Y, Z per row, metres, +Y up).")


def _floats(text: str, option: str, n: int | None = None) -> list[float]:
    from zoopraxis.errors import ConfigError

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if not values or (n is not None and len(values) != n):
        raise ConfigError(f"{option}: expected {n or 'some'} comma-separated numbers, got {text!r}")
    return values


def parse_waypoints(text: str) -> list[list[float]]:
    """``--waypoints``: ``X,Z;X,Z;...`` (ground metres), two at least."""
    from zoopraxis.errors import ConfigError

    points = [_floats(p.strip(), "--waypoints", 2) for p in text.split(";") if p.strip()]
    if len(points) < 2:
        raise ConfigError(f"--waypoints: expected at least two X,Z points separated by ';', got {text!r}")
    return points


@app.command("plan")
def plan_cmd(
    world: str = typer.Argument(..., help=WORLD_HELP),
    waypoints: str = typer.Option(..., "--waypoints", help="U_1..U_l on the ground: X,Z;X,Z;... (world metres; "
                                  "for a DEM X east and Z south of its north-west corner)."),
    animal_length: float = typer.Option(..., "--animal-length", help="L_a, the animal's length in metres."),
    json_out: Path = typer.Option(..., "--json", help="Where to write the path points, length and safety weights."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Also draw the plan over the shaded relief (PNG)."),
    scale: Optional[float] = typer.Option(None, "--scale", help="DEM: world metres per real metre, all three axes "
                                          "(default: jacksboro 1:250, topobathy 1:8000)."),
    crop: Optional[str] = typer.Option(None, "--crop", help="DEM: rows and columns of the file kept, "
                                       "ROW0,ROW1,COL0,COL1 (row 0 north)."),
    spacing: Optional[float] = typer.Option(None, "--spacing", help="DEM: resample to square cells of this many world "
                                            "metres (bicubic)."),
    c1: float = typer.Option(1.5, "--c1", help="Eq. 11: neighbourhood radius in L_a, in (1, 2)."),
    c2: float = typer.Option(0.25, "--c2", help="Eq. 11: bound on the mean elevation difference in L_a, in (0, 0.5)."),
    c3: Optional[float] = typer.Option(None, "--c3", help="Eq. 14: bound on an edge's W in L_a (default from the "
                                       "world's point density)."),
    thin: float = typer.Option(0.5, "--thin", help="No two nodes closer than this, in L_a."),
) -> None:
    """A safe path through waypoints over a 3D world (paper: animal models and motion synthesis in 3D, 2.4).

    Writes {"points": [[X, Y, Z], ...], "length_m", "safety_weights", "waypoint_nodes", "graph", "world"}
    in world metres, +Y up.

    Example: zoopraxis plan jacksboro --waypoints "10,10;60,75;110,40" --animal-length 1 --json plan.json --plot plan.png
    """
    _about(Path(world))
    _writable(json_out, "--json")
    _writable(plot, "--plot")
    from zoopraxis.errors import ConfigError
    from zoopraxis.terrain import PlannerConfig, build_graph, load_world, plan_path, smooth_path

    points = parse_waypoints(waypoints)
    if not animal_length > 0:
        raise ConfigError(f"--animal-length: expected L_a in metres > 0, got {animal_length!r}")
    try:
        config = PlannerConfig(c1=c1, c2=c2, c3=c3, thin=thin)
    except ConfigError as exc:
        raise ConfigError(f"--{exc}") from None
    box = None if crop is None else _floats(crop, "--crop", 4)
    if box is not None and not all(math.isfinite(v) for v in box):
        raise ConfigError(f"--crop: expected 4 finite numbers ROW0,ROW1,COL0,COL1, got {crop!r}")
    box = None if box is None else [int(v) for v in box]
    try:
        w = load_world(world, scale=scale, crop=box, spacing=spacing)
    except ConfigError as exc:
        raise ConfigError(f"--{exc}" if str(exc).split(":")[0] in ("crop", "scale", "spacing") else str(exc)) from None
    graph = build_graph(w, animal_length, config)
    try:
        made = plan_path(graph, points)
    except ConfigError as exc:
        raise ConfigError(f"--waypoints: {exc}") from None
    report = made.to_json()
    report["world"] = dict(w.info, name=w.name, points=w.n_points)
    import numpy as np

    path = smooth_path(made.points)
    xz, _, _ = path.at(np.linspace(0.0, path.length, 2000))
    report["smooth_path_length_m"] = round(path.length, 6)
    report["smooth_path_unsafe_fraction"] = round(float(1.0 - graph.safe_at(xz).mean()), 6)
    _write_report(json_out, report)
    typer.echo(f"planned: {len(made.points)} nodes, {made.length:.2f} m ({made.ground_length:.2f} m on the ground), "
               f"safety weight {float(made.weights.sum()):.3g}; {graph.safe.sum()} of {w.n_points} points safe, "
               f"{len(graph.nodes)} nodes, {len(graph.edges)} edges")
    typer.echo(f"wrote: {json_out}")
    if plot is not None:
        from zoopraxis.io import atomic_write_bytes
        from zoopraxis.viz import plan_png

        atomic_write_bytes(plot, plan_png(w, made, graph=graph, paths=[xz],
                                          title=f"{w.name}: {made.length:.1f} m for an animal of {animal_length:g} m"))
        typer.echo(f"wrote: {plot}")


@app.command("demo3d")
def demo3d_cmd(
    out: Path = typer.Option(Path("demo3d-out"), "--out", help="Folder for the results."),
    seconds: Optional[float] = typer.Option(None, "--seconds", help="Synthesise this long per animal (default: "
                                            "snake 14 s, quadruped 20 s; cut at each path's end)."),
) -> None:
    """A snake and a quadruped on planned paths over the real Jacksboro terrain (paper: 2.3-2.5).

    Writes world.glb, world.wrl, plan.json, plan.png and world.gif; needs only the installed package.

    Example: zoopraxis demo3d --out demo3d-out
    """
    _about(out)
    from zoopraxis.errors import ConfigError
    from zoopraxis.project.demo3d import run_demo3d

    if seconds is not None and not seconds > 0:
        raise ConfigError(f"--seconds: expected a duration > 0, got {seconds!r}")
    _writable(out, "--out", folder=True)
    made = run_demo3d(out, seconds=seconds)
    for name, a in made.report["animals"].items():
        c = a["curvature"]
        typer.echo(f"{name}: path {a['smooth_path_length_m']:.2f} m, {a['frames']} frames ({a['seconds']:.1f} s); "
                   f"lowest points {a['mean_lowest_to_terrain_m'] * 100:.1f} cm above the terrain on average; "
                   f"path curvature up to {c['path_max_curvature_per_m']:.1f}/m against the body's "
                   f"{c['body_max_curvature_per_m']:.1f}/m ({c['body_curvature']})"
                   + ("" if c["realistic"] else f", bending more at {len(c['path_bends_more_at'])} place(s)"))
    for p in made.files:
        typer.echo(f"wrote: {p}")
