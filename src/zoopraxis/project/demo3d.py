"""``zoopraxis demo3d``: a snake and a quadruped moving along planned paths over the real
Jacksboro terrain (Panagiotakis and Tziritas, sections 2.3-2.5), from the installed package
alone.

The world is matplotlib's Jacksboro fault DEM (in its wheel), a 1:250 miniature of the
crop :data:`CROP` (30 m x 37 m, 10,000 points). The quadruped's walk is built from the
Muybridge gallop masks inside the package (its body from the middle mask, the default gait);
the snake's body wave is learned from a serpenoid sequence written down here (lateral
undulation along ``y = a sin(2 pi x / lambda)``, every point following the head: a
textbook curve, not a measurement; ``zoopraxis synth snake`` learns from real masks). Each
animal gets its own safe graph (its length sets Eq. 11-14), a path through its waypoints,
and its prototype motion carried onto the path and the local ground; the motion is cut where
the head would pass the path's end. The animals rest on the local ground plane (the paper)
and are lifted where that plane runs under the terrain (``rest="terrain"``): at 1:250 a
metre-long animal spans 250 m of real hills, and on a ridge the plane of its patch lies
below the crest.

Writes ``world.glb`` (terrain with height colours and both animals, one animation),
``world.wrl`` (VRML 2.0: the terrain as an ElevationGrid and both animals), ``plan.json``
(both plans, the transformations' ground distances and curvature checks), ``plan.png`` (the
paths over the shaded relief) and ``world.gif`` (a camera following the snake).

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)``, X east, Z south.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass, replace
from importlib.resources import as_file, files
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

#: The Jacksboro crop (rows, cols of the DEM, row 0 north).
CROP = (100, 200, 150, 250)
#: Each animal: body length (m), waypoints (X, Z), seconds synthesised.
ANIMALS = {
    "snake": {"length_m": 1.2, "waypoints": [[3.0, 3.0], [5.5, 7.0], [6.5, 12.0]], "seconds": 14.0},
    "quadruped": {"length_m": 1.4, "waypoints": [[21.0, 21.0], [24.0, 24.0]], "seconds": 20.0},
}
FPS = 25.0
#: The serpenoid body's length in its pixels.
BODY_PX = 300.0
SEED = 3


@dataclass(frozen=True)
class Demo3D:
    """What :func:`run_demo3d` made: the files and the report written to ``plan.json``."""

    files: tuple[Path, ...]
    report: dict


def serpenoid_sequence(*, n_points: int = 30, seconds: float = 6.0, fps: float = 25.0, wavelength: float = 0.55,
                       amplitude: float = 0.09, speed: float = 0.3):
    """A snake's lateral undulation as a :class:`~zoopraxis.motion.SkeletonSequence`: the
    body slides along the curve ``y = a sin(2 pi x / lambda)`` at ``speed``, head first.

    Parameters
    ----------
    n_points, seconds, fps : keyword-only
        K points, duration and frame rate.
    wavelength, amplitude : float, keyword-only
        lambda and a, in body lengths.
    speed : float, keyword-only
        Body lengths per second along the curve.

    Returns
    -------
    SkeletonSequence
        Points ``(x, y)`` in pixels of a picture where the body is :data:`BODY_PX` long (y
        down; the rig's smallest ring, half a pixel, stays small beside the body).
    """
    from zoopraxis.motion import SkeletonSequence

    x = np.linspace(-2.0, 2.0 + speed * seconds * 1.2, 20000)
    y = amplitude * np.sin(2 * np.pi * x / wavelength)
    s = np.r_[0.0, np.cumsum(np.hypot(np.diff(x), np.diff(y)))]
    t_n = int(round(seconds * fps))
    head = 1.0 + np.arange(t_n) / fps * speed + s[np.searchsorted(x, 0.0)]
    along = head[:, None] - np.linspace(0.0, 1.0, n_points)[None, :]
    pts = np.stack([np.interp(along, s, x), np.interp(along, s, y)], -1)
    return SkeletonSequence(points=pts * BODY_PX, radii=np.zeros(pts.shape[:2]), frames=np.arange(t_n),
                            fps=float(fps), unit="px", source=f"serpenoid (lambda {wavelength}, a {amplitude}, {speed} L/s)")


def _cut(rig, moved):
    """The rig's frames up to the last one whose foremost joint is still on the path."""
    ahead = rig.positions[:, :, 0].max(axis=1) - moved.info["u0_m"]
    n = int(np.searchsorted(np.maximum.accumulate(ahead), moved.path.length, side="right"))
    n = max(2, min(n, rig.n_frames))
    return replace(moved.rig, positions=moved.rig.positions[:n], rotations=moved.rig.rotations[:n]), n


def run_demo3d(out: str | os.PathLike, *, seconds: float | None = None, gif_frames: int | None = None) -> Demo3D:
    """Plan, move and write the two animals over Jacksboro.

    Parameters
    ----------
    out : path-like
        The folder (made if missing).
    seconds : float, keyword-only
        Synthesise this long for each animal (default :data:`ANIMALS`' own); the motion is cut
        at its path's end.
    gif_frames : int, keyword-only
        At most this many frames in ``world.gif`` (default: the snake's whole motion at 12 fps).

    Returns
    -------
    Demo3D
    """
    from zoopraxis.export.gltf_world import encode_world_glb
    from zoopraxis.export.vrml_world import encode_world_vrml
    from zoopraxis.io import atomic_write_bytes, atomic_write_json
    from zoopraxis.motion import learn_wave, rig, wave_motion
    from zoopraxis.project.quadruped import quadruped_from_folder
    from zoopraxis.terrain import build_graph, follow_path, load_dem, plan_path, smooth_path
    from zoopraxis.terrain._mesh import terrain_mesh
    from zoopraxis.viz import plan_png
    from zoopraxis.viz._world_preview import world_frames

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    world = load_dem("jacksboro", crop=CROP)
    report = {"world": dict(world.info, points=world.n_points), "animals": {}, "fps": FPS, "seed": SEED}
    rigs, plans, paths = [], [], []
    for name, spec in ANIMALS.items():
        secs = spec["seconds"] if seconds is None else float(seconds)
        if name == "snake":
            motion = wave_motion(learn_wave(serpenoid_sequence(fps=FPS)), seconds=secs, fps=FPS,
                                 length_m=spec["length_m"], seed=SEED, n_states=300, name="snake")
        else:
            with as_file(files("zoopraxis") / "data" / "horse_gallop") as src:
                motion = quadruped_from_folder(src, seconds=secs, fps=FPS, seed=SEED, length_m=spec["length_m"],
                                               head="left")
        proto = rig(motion)
        graph = build_graph(world, spec["length_m"])
        plan = plan_path(graph, spec["waypoints"])
        path = smooth_path(plan.points)
        moved = follow_path(proto, path, world, rest="terrain")
        cut, n = _cut(proto, moved)
        rigs.append(cut)
        plans.append(plan)
        xz, _, _ = path.at(np.linspace(0.0, path.length, 1500))
        paths.append(xz)
        report["animals"][name] = {
            "plan": plan.to_json(), "smooth_path_length_m": round(path.length, 6),
            "smooth_path_unsafe_fraction": round(float(1.0 - graph.safe_at(xz).mean()), 6), "frames": n,
            "seconds": round(n / FPS, 3), "travel_m": moved.info["travel_m"],
            "rest": "terrain", "frames_lifted": int((moved.lift[:n] > 0).sum()),
            "mean_lift_m": float(moved.lift[:n].mean()),
            "mean_abs_lowest_to_plane_m": float(np.mean(np.abs(moved.lowest_to_plane[:n]))),
            "mean_lowest_to_terrain_m": float(np.mean(moved.lowest_to_terrain[:n])),
            "mean_abs_lowest_to_terrain_m": float(np.mean(np.abs(moved.lowest_to_terrain[:n]))),
            "curvature": moved.curvature, "learned_from": motion.info.get("learned_from", "")}
    tm = terrain_mesh(world)
    infos = [{"path_length_m": report["animals"][k]["smooth_path_length_m"]} for k in ANIMALS]
    glb = encode_world_glb(tm, rigs, infos=infos, name="jacksboro")
    wrl = encode_world_vrml(world.grid, tm.colours, rigs, names=list(ANIMALS))
    png = plan_png(world, plans, paths=paths, title="Jacksboro 1:250: the snake's and the quadruped's paths")
    frames = world_frames(tm, rigs, follow=0, fps=12.0, view_m=3.5, max_frames=gif_frames)
    import imageio.v3 as iio

    gif = iio.imwrite("<bytes>", np.stack(frames), extension=".gif", duration=1000 / 12.0, loop=0)
    written = []
    for fname, data in (("world.glb", glb), ("world.wrl", wrl), ("plan.png", png), ("world.gif", gif)):
        written.append(atomic_write_bytes(out / fname, data))
    written.append(atomic_write_json(out / "plan.json", report))
    return Demo3D(files=tuple(written), report=report)

