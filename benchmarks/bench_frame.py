"""One 960x540 frame with 13 animated individuals, beside the former renderer; how the
frame's cost grows with the herd.

Targets: issue 5, at most 50 ms on one core; issue 19, at most 16 ms with motion blur (60
frames a second when scrubbing). Data: the demo's herd (13 of Muybridge's gallop photographs
composed over a painted landscape, extracted masks imported, ordered, refined; everything
shipped in the package), every horse galloping with anchored feet along a wrapping track.
Timed (wall clock, and the process's CPU time, which on a shared machine leaves out the
time other jobs hold the core): :meth:`zoopraxis.project.render.Scene.frame` at 50 times spread over the clip, without
and with motion blur (5 positions a horse), after one warm-up pass over the same times (the
in-between warps of each pair of neighbours are prepared once and kept, as in a render), and
in the same process, interleaved with ours, the former renderer (``frame_reference``:
whole-canvas float64 warps, numpy compositing) and main's box-warp renderer before the
one-pass loops (``frame_reference.main_frame``) on the same times, their frames compared
with ours (mean and largest absolute difference in levels). Growth: the herd repeated (each copy a phase later) to 1-50
individuals, blur 5, 20 times each, and the exponent of a power law fitted to the medians.
Reference: the paper's 0.76 s per morphed snapshot on a GPU, 13 of them a frame. Speed is
reported, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

NAME = "frame"
TIMES = 50
HERDS = (1, 3, 6, 13, 26, 50)


def _times(fn, times, cpu=None):
    """Wall seconds of ``fn(t)`` for each ``t``; the process's CPU seconds appended to
    ``cpu`` too when given (on a shared machine they count only this process's time)."""
    runs = []
    for t in times:
        t0, c0 = time.perf_counter(), time.process_time()
        fn(t)
        runs.append(time.perf_counter() - t0)
        if cpu is not None:
            cpu.append(time.process_time() - c0)
    return runs


def run() -> dict:
    cv2.setNumThreads(1)
    from frame_reference import main_frame, reference_frame

    from zoopraxis.project.demo import run_demo
    from zoopraxis.project.render import prepare_scene

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        made = run_demo(Path(tmp), seconds=6.0, formats=("png",), blur=1)
        demo_s = time.perf_counter() - t0
        scene = prepare_scene(made["project"])
    times = np.linspace(0.0, scene.animation.seconds, TIMES, endpoint=False)
    rows = {}
    for blur in (1, 5):
        s = replace(scene, animation=replace(scene.animation, blur=blur))
        a = s.animation
        cache, main_cache = {}, {}

        def ref(t, s=s, a=a, cache=cache):
            return reference_frame(s.backdrop(t), s.individuals, s.library, t, fps=a.fps, blur=a.blur,
                                   shutter=a.shutter, cache=cache)

        def main(t, s=s, a=a, cache=main_cache):
            return main_frame(s.backdrop(t), s.individuals, s.library, t, fps=a.fps, blur=a.blur,
                              shutter=a.shutter, cache=cache)

        for t in times:  # warm-up: every pair of neighbours' morph is prepared
            s.frame(t)
            ref(t)
            main(t)
        ours, former, before, ours_cpu, main_cpu = [], [], [], [], []
        for _ in range(3):  # interleaved, so a busy spell of the machine falls on all three
            ours += _times(s.frame, times, ours_cpu)
            former += _times(ref, times)
            before += _times(main, times, main_cpu)
        diffs = [np.abs(s.frame(t).astype(int) - ref(t).astype(int)) for t in times]
        main_diffs = [np.abs(s.frame(t).astype(int) - main(t).astype(int)) for t in times]
        rows[f"blur {blur}"] = {"median_s": statistics.median(ours), "max_s": max(ours),
                                "former_median_s": statistics.median(former),
                                "main_median_s": statistics.median(before),
                                "cpu_median_s": statistics.median(ours_cpu),
                                "main_cpu_median_s": statistics.median(main_cpu),
                                "mean_diff": float(np.mean([d.mean() for d in diffs])),
                                "max_diff": int(max(d.max() for d in diffs)),
                                "main_mean_diff": float(np.mean([d.mean() for d in main_diffs])),
                                "main_max_diff": int(max(d.max() for d in main_diffs))}
    growth = {}
    s = replace(scene, animation=replace(scene.animation, blur=5))
    few = times[::TIMES // 20][:20]
    for n in HERDS:
        herd = [replace(ind, start=ind.start + 0.173 * (k // len(scene.individuals)))
                for k, ind in zip(range(n), [i for _ in range(-(-n // len(scene.individuals))) for i in scene.individuals])]
        sn = replace(s, individuals=herd)
        for t in few:
            sn.frame(t)
        growth[n] = statistics.median(_times(sn.frame, few) + _times(sn.frame, few))
    ns = np.array(list(growth), float)
    exponent = float(np.polyfit(np.log(ns), np.log(list(growth.values())), 1)[0])
    return {"size": list(s.frame(0.0).shape[1::-1]), "individuals": len(scene.individuals), "rows": rows,
            "target_s": 0.016, "paper_s": 0.76 * len(scene.individuals), "demo_s": demo_s,
            "growth": {str(k): v for k, v in growth.items()}, "growth_exponent": exponent,
            "load": os.getloadavg()[0]}


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"One {r['size'][0]}x{r['size'][1]} frame, {r['individuals']} galloping horses (the demo's herd), one thread"
             f" (load {r['load']:.1f})", "",
             f"{'setting':<10}{'ours ms':>9}{'max ms':>8}{'main ms':>9}{'former ms':>11}{'x main':>8}{'x former':>10}"
             f"{'diff main':>11}{'diff former':>13}"]
    for name, x in r["rows"].items():
        lines.append(f"{name:<10}{1000 * x['median_s']:>9.1f}{1000 * x['max_s']:>8.1f}{1000 * x['main_median_s']:>9.1f}"
                     f"{1000 * x['former_median_s']:>11.1f}{x['main_median_s'] / x['median_s']:>8.2f}"
                     f"{x['former_median_s'] / x['median_s']:>10.2f}"
                     f"{x['main_mean_diff']:>7.4f}/{x['main_max_diff']:<3d}{x['mean_diff']:>9.4f}/{x['max_diff']:<3d}")
    lines += ["(diff: mean/max absolute difference from our frames, levels of 255)", ""]
    lines += [f"{name}: CPU time of this process, median: ours {1000 * x['cpu_median_s']:.1f} ms, main "
              f"{1000 * x['main_cpu_median_s']:.1f} ms ({x['main_cpu_median_s'] / x['cpu_median_s']:.2f}x)"
              for name, x in r["rows"].items()]
    best = r["rows"]["blur 1"]["median_s"]
    blur = r["rows"]["blur 5"]["median_s"]
    lines += ["", "individuals   " + "".join(f"{n:>8}" for n in r["growth"]),
              "ms (blur 5)   " + "".join(f"{1000 * v:>8.1f}" for v in r["growth"].values()),
              f"fitted: time ~ N^{r['growth_exponent']:.2f}", "",
              f"target {1000 * r['target_s']:.0f} ms with blur: {'met' if blur <= r['target_s'] else 'NOT met'} "
              f"({1000 * blur:.1f} ms)",
              f"the paper's GPU: 0.76 s a morphed snapshot, {r['paper_s']:.1f} s for {r['individuals']} "
              f"({r['paper_s'] / best:.0f}x ours)",
              f"the whole demo (compose, import, order, refine, inpaint, render 6 s at 25 fps as PNG): {r['demo_s']:.1f} s"]
    return "\n".join(lines)
