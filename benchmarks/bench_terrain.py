"""Path planning over real terrain and the motion carried onto the path (issue 15), one thread.

Target: planning in a 10,000-point world plus transforming 300 frames of a snake onto the
path in at most 0.5 s. The paper (animal models and motion synthesis in 3D, section 3) took
22 s for path planning over 10,000 nodes, the motion transformation and the synthesis of
300 frames together, on a 2.8 GHz Pentium 4. Also: how planning time grows with the world,
10^4, 10^5 and 10^6 terrain points.

Worlds: matplotlib's Jacksboro fault DEM as a 1:100 miniature resampled bicubically to
0.3 m cells (an animal of 1 m spans about three cells, as in the 1:250 default world), crops
of 41 x 34, 128 x 104 and 403 x 327 of its cells: the same point density, larger areas.
Planning is the whole of it: the safe set (Eq. 11) of every point, the thinning, the edges
(Eq. 12-14) and Dijkstra between two waypoints (near opposite corners, in the largest
connected part of the graph). The snake is learned from the 150 masks of
``undulation/wormtracer_celegans``.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import logging  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from timing import median_seconds  # noqa: E402

NAME = "terrain"
FRAMES = 300
TARGET_S = 0.5
PAPER_S = 22.0
SCALE = 1.0 / 100.0
SPACING = 0.3
ANIMAL_M = 1.0
#: Crops (rows, cols of the DEM from its north-west corner) for about 10^4, 10^5, 10^6 points.
CROPS = {"1e4": (34, 41), "1e5": (104, 128), "1e6": (327, 403)}
REPEATS = {"1e4": 5, "1e5": 2, "1e6": 0}
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def _waypoints(graph):
    """Two nodes of the largest connected part of the graph, nearest the world's corners."""
    from scipy.sparse.csgraph import connected_components

    _, label = connected_components(graph.matrix(), directed=False)
    big = np.flatnonzero(label == np.bincount(label).argmax())
    xz = graph.world.points[graph.nodes[big]][:, [0, 2]]
    lo, hi = xz.min(axis=0), xz.max(axis=0)
    out = []
    for f in (0.1, 0.9):
        target = lo + f * (hi - lo)
        out.append(xz[np.argmin(np.linalg.norm(xz - target, axis=1))])
    return np.array(out)


def run() -> dict:
    logging.getLogger("zoopraxis").setLevel(logging.ERROR)
    from zoopraxis.terrain import build_graph, follow_path, load_dem, plan_path

    rows = []
    plan10k = world10k = None
    for key, (r, c) in CROPS.items():
        world = load_dem("jacksboro", scale=SCALE, crop=(0, r, 0, c), spacing=SPACING)
        t0 = time.perf_counter()
        graph = build_graph(world, ANIMAL_M)
        build_s = time.perf_counter() - t0
        way = _waypoints(graph)  # not timed
        t0 = time.perf_counter()
        made = plan_path(graph, way)
        s = build_s + time.perf_counter() - t0  # one cold run (the 10^6 world: the only one)
        if REPEATS[key]:
            s = median_seconds(lambda: plan_path(build_graph(world, ANIMAL_M), way), REPEATS[key])
        if key == "1e4":
            plan10k, world10k = made, world
        rows.append({"points": world.n_points, "safe": int(graph.safe.sum()), "nodes": int(len(graph.nodes)),
                     "edges": int(len(graph.edges)), "path_nodes": int(len(made.points)),
                     "path_m": round(made.length, 2), "planning_s": s, "runs": max(1, REPEATS[key])})
    result = {"worlds": rows, "scale": SCALE, "spacing_m": SPACING, "animal_m": ANIMAL_M, "frames": FRAMES,
              "target_s": TARGET_S, "paper_s": PAPER_S}
    if not DATA.is_dir():
        result["transform"] = f"skipped: real data not found at {DATA}"
        return result
    from zoopraxis.motion import learn_wave, load_sequence, rig, wave_motion

    seq = load_sequence(DATA / "undulation" / "wormtracer_celegans", n_points=30)
    snake = rig(wave_motion(learn_wave(seq), seconds=FRAMES / 30.0, fps=30.0, length_m=ANIMAL_M))
    moved = follow_path(snake, plan10k.points, world10k)
    result["transform_s"] = median_seconds(lambda: follow_path(snake, plan10k.points, world10k), 5)
    result["plan_plus_transform_s"] = rows[0]["planning_s"] + result["transform_s"]
    result["within_target"] = bool(result["plan_plus_transform_s"] <= TARGET_S)
    result["mean_abs_lowest_to_plane_m"] = moved.info["mean_abs_lowest_to_plane_m"]
    result["mean_abs_lowest_to_terrain_m"] = moved.info["mean_abs_lowest_to_terrain_m"]
    result["curvature"] = moved.curvature
    result["joints"] = len(snake.joint_names)
    return result


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"Path planning over Jacksboro (1:{1 / r['scale']:.0f}, {r['spacing_m']} m cells, L_a = "
             f"{r['animal_m']:g} m), one thread", "",
             f"{'world points':>13}{'safe':>10}{'nodes':>9}{'edges':>9}{'path m':>9}{'planning s':>12}{'per point us':>14}"]
    for w in r["worlds"]:
        lines.append(f"{w['points']:>13,}{w['safe']:>10,}{w['nodes']:>9,}{w['edges']:>9,}{w['path_m']:>9.1f}"
                     f"{w['planning_s']:>12.3f}{1e6 * w['planning_s'] / w['points']:>14.2f}")
    if "transform_s" not in r:
        lines += ["", f"motion transformation: {r.get('transform', 'not measured')}"]
        return "\n".join(lines)
    verdict = "within" if r["within_target"] else "OVER"
    lines += ["", f"transform {r['frames']} frames of a {r['joints']}-joint snake onto the 10^4 path: "
              f"{1000 * r['transform_s']:.1f} ms",
              f"{verdict} the target: planning (10^4 points) + transform {1000 * r['plan_plus_transform_s']:.0f} ms "
              f"(target {1000 * r['target_s']:.0f} ms; the paper {r['paper_s']:.0f} s, with the synthesis)",
              f"lowest points to the local ground plane: mean {r['mean_abs_lowest_to_plane_m']:.2e} m; "
              f"to the terrain under them: mean {r['mean_abs_lowest_to_terrain_m']:.3f} m",
              f"path curvature max {r['curvature']['path_max_curvature_per_m']:.2f}/m against the body's "
              f"{r['curvature']['body_max_curvature_per_m']:.2f}/m ({r['curvature']['body_curvature']}): "
              f"{'realistic' if r['curvature']['realistic'] else 'the path bends more in places'}"]
    return "\n".join(lines)
