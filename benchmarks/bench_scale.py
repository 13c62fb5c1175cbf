"""Scale-out on dask.distributed (issue 18): 2 local worker processes against the serial run.

Measured, each beside its serial reference run in this process (one thread):

- ``zoopraxis batch`` of 8 projects: copies of the demo's project (13 horses, 480x270, 48
  frames), each with its ordering, refinement and clips gone, so that every one orders,
  refines and renders (the workers having imported the stages' modules first, as this
  process has);
- one render of 600 frames of the demo's project at 960x540, split into runs of frames (the
  scene prepared beforehand, untimed, for both);
- the overhead of one task (a task that does nothing, 400 of them) and the cluster's start;
- the cost model: a project's seconds against its number of snapshots (7 and 13 horses),
  a frame's against its pixels (480x270 and 960x540) and the render's against its frames;
  with what it predicts for 1000 projects on 100 workers.

The paper gives no figures for many pictures; the reference is the serial path.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import logging  # noqa: E402
import math  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

NAME = "scale"
PROJECTS = 8
RENDER_FRAMES = 600
WORKERS = 2


def _noop(x):
    return x


def _warm():
    """Import what the stages use (a worker's first task would pay for it)."""
    import zoopraxis.project.batch  # noqa: F401
    import zoopraxis.project.order  # noqa: F401
    import zoopraxis.project.refine  # noqa: F401
    import zoopraxis.project.render  # noqa: F401


def _stale(src: Path, dst: Path, *, keep: int | None = None) -> Path:
    shutil.copytree(src, dst)
    for name in ("motion.json", "graph.png", "graph.json", "animation.gif", "animation.mp4"):
        (dst / "out" / name).unlink(missing_ok=True)
    shutil.rmtree(dst / "out" / "refined", ignore_errors=True)
    if keep is not None:  # exclude all but the first `keep` horses
        doc = json.loads((dst / "project.json").read_text())
        for k, s in enumerate(doc["snapshots"]):
            s["excluded"] = k >= keep
        (dst / "project.json").write_text(json.dumps(doc))
    return dst


def run() -> dict:
    logging.getLogger("zoopraxis").setLevel(logging.ERROR)
    try:
        import distributed  # noqa: F401
    except ImportError:
        return {"skipped": "dask.distributed is not installed (pip install -e '.[dask]')"}
    from zoopraxis.cluster import dask_client, map_ordered
    from zoopraxis.project.batch import batch_projects
    from zoopraxis.project.demo import run_demo
    from zoopraxis.project.render import RenderConfig, prepare_scene, render_frames

    tmp = Path(tempfile.mkdtemp(prefix="zoopraxis-bench-scale-"))
    try:
        small = Path(run_demo(tmp / "small", seconds=4.0, fps=12.0, width=480, height=270, blur=1)["project"])
        large = Path(run_demo(tmp / "large", seconds=1.0)["project"])
        # serial references, in this process
        serial_dirs = [str(_stale(small, tmp / "serial" / f"p{k}")) for k in range(PROJECTS)]
        t0 = time.perf_counter()
        outcomes = batch_projects(serial_dirs, formats=("gif", "mp4"))
        batch_serial = time.perf_counter() - t0
        assert all(o.status == "ran" for o in outcomes), [o.reason for o in outcomes]
        per_project = [o.seconds for o in outcomes]
        few = batch_projects([str(_stale(small, tmp / "few", keep=7))], formats=("gif", "mp4"))[0]
        scene = prepare_scene(large)
        fps = scene.animation.fps
        t0 = time.perf_counter()
        render_frames(scene, RENDER_FRAMES)
        render_serial = time.perf_counter() - t0
        small_scene = prepare_scene(small)
        t0 = time.perf_counter()
        render_frames(small_scene, 100)
        frame_small = (time.perf_counter() - t0) / 100
        t0 = time.perf_counter()
        render_frames(prepare_scene(large), 100)
        frame_large = (time.perf_counter() - t0) / 100
        # on the cluster
        t0 = time.perf_counter()
        with dask_client(workers=WORKERS) as client:
            start_s = time.perf_counter() - t0
            map_ordered(_noop, range(20), client=client)  # warm
            t0 = time.perf_counter()
            map_ordered(_noop, range(400), client=client)
            overhead = (time.perf_counter() - t0) / 400
            client.run(_warm)  # the workers import what a project's stages use, as this process has
            dirs = [str(_stale(small, tmp / "dask" / f"p{k}")) for k in range(PROJECTS)]
            t0 = time.perf_counter()
            outcomes = batch_projects(dirs, formats=("gif", "mp4"), client=client)
            batch_dask = time.perf_counter() - t0
            assert all(o.status == "ran" for o in outcomes), [o.reason for o in outcomes]
            fresh = prepare_scene(large)  # not timed, as for the serial render
            t0 = time.perf_counter()
            render_frames(fresh, RENDER_FRAMES, client=client)
            render_dask = time.perf_counter() - t0
        # the cost model: a project = its stages (grow with snapshots) + frames x a frame's cost (grows with pixels)
        frames_small = int(round(small_scene.animation.seconds * small_scene.animation.fps))
        stages_13 = sum(per_project) / len(per_project) - frames_small * frame_small
        stages_7 = few.seconds - frames_small * frame_small
        per_snapshot = (stages_13 - stages_7) / 6
        per_megapixel_frame = (frame_large - frame_small) / ((960 * 540 - 480 * 270) / 1e6)
        task = sum(per_project) / len(per_project)
        n_projects, n_workers = 1000, 100
        predicted = math.ceil(n_projects / n_workers) * task + n_projects * overhead + start_s
        return {
            "workers": WORKERS, "projects": PROJECTS, "project": "demo, 13 horses, 480x270, 48 frames",
            "batch_serial_s": batch_serial, "batch_dask_s": batch_dask, "batch_speedup": batch_serial / batch_dask,
            "render_frames": RENDER_FRAMES, "render_size": "960x540", "render_fps": fps,
            "render_serial_s": render_serial, "render_dask_s": render_dask, "render_speedup": render_serial / render_dask,
            "task_overhead_s": overhead, "cluster_start_s": start_s,
            "project_s": task, "project_s_7_snapshots": few.seconds,
            "stages_s_13": stages_13, "stages_s_7": stages_7, "stage_s_per_snapshot": per_snapshot,
            "frame_s_480x270": frame_small, "frame_s_960x540": frame_large,
            "frame_s_per_megapixel": per_megapixel_frame,
            "predict": {"projects": n_projects, "workers": n_workers, "seconds": predicted,
                        "serial_seconds": n_projects * task},
        }
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def table(r: dict) -> str:
    if "skipped" in r:
        return f"scale: skipped ({r['skipped']})"
    p = r["predict"]
    lines = [
        f"scale-out on a LocalCluster of {r['workers']} processes (one thread each) against the serial run here",
        f"{'what':62s}{'serial s':>10s}{'dask s':>10s}{'speed-up':>10s}",
        f"{'batch of %d projects (%s)' % (r['projects'], r['project']):62.62s}{r['batch_serial_s']:10.2f}"
        f"{r['batch_dask_s']:10.2f}{r['batch_speedup']:10.2f}",
        f"{'render of %d frames at %s' % (r['render_frames'], r['render_size']):62s}{r['render_serial_s']:10.2f}"
        f"{r['render_dask_s']:10.2f}{r['render_speedup']:10.2f}",
        f"overhead per task {1e3 * r['task_overhead_s']:.2f} ms; cluster start {r['cluster_start_s']:.2f} s",
        "cost model (serial, one thread):",
        f"  project = stages + frames x frame: stages {r['stages_s_13']:.2f} s for 13 snapshots, "
        f"{r['stages_s_7']:.2f} s for 7 ({r['stage_s_per_snapshot']:.3f} s a snapshot)",
        f"  frame (the first 100 of a clip, its morphs prepared on the way) {1e3 * r['frame_s_480x270']:.1f} ms "
        f"at 480x270, {1e3 * r['frame_s_960x540']:.1f} ms at 960x540 ({1e3 * r['frame_s_per_megapixel']:.1f} ms a "
        "megapixel more)",
        f"  predicted: {p['projects']} such projects on {p['workers']} workers {p['seconds']:.0f} s "
        f"(serially {p['serial_seconds']:.0f} s), if the scheduler keeps up and each worker has its core",
    ]
    return "\n".join(lines)
