"""One 960x540 frame with 13 animated individuals.

Target (issue 5): at most 50 ms on one core. Data: the demo's herd (13 of Muybridge's gallop
photographs composed over a painted landscape, extracted masks imported, ordered, refined;
everything shipped in the package), every horse galloping with anchored feet along a
wrapping track. Timed: :meth:`zoopraxis.project.render.Scene.frame` at 50 times spread over the
clip, without and with motion blur (5 positions a horse), after one warm-up pass over the
same times (the in-between warps of each pair of neighbours are prepared once and kept, as
in a render). Reference: the paper's 0.76 s per morphed snapshot on a GPU, 13 of them a
frame. Speed is reported, never asserted.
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


def run() -> dict:
    cv2.setNumThreads(1)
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
        for t in times:  # warm-up: every pair of neighbours' morph is prepared
            s.frame(t)
        runs = []
        for t in times:
            t0 = time.perf_counter()
            frame = s.frame(t)
            runs.append(time.perf_counter() - t0)
        rows[f"blur {blur}"] = {"median_s": statistics.median(runs), "max_s": max(runs)}
    return {"size": list(frame.shape[1::-1]), "individuals": len(scene.individuals), "rows": rows,
            "target_s": 0.05, "paper_s": 0.76 * len(scene.individuals), "demo_s": demo_s}


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"One {r['size'][0]}x{r['size'][1]} frame, {r['individuals']} galloping horses (the demo's herd), one thread",
             "", f"{'setting':<14}{'median ms':>11}{'max ms':>9}"]
    for name, x in r["rows"].items():
        lines.append(f"{name:<14}{1000 * x['median_s']:>11.1f}{1000 * x['max_s']:>9.1f}")
    best = r["rows"]["blur 1"]["median_s"]
    lines += ["", f"target {1000 * r['target_s']:.0f} ms: {'met' if best <= r['target_s'] else 'NOT met'} without blur, "
              f"{'met' if r['rows']['blur 5']['median_s'] <= r['target_s'] else 'NOT met'} with 5-sample blur",
              f"the paper's GPU: 0.76 s a morphed snapshot, {r['paper_s']:.1f} s for {r['individuals']} "
              f"({r['paper_s'] / best:.0f}x ours)",
              f"the whole demo (compose, import, order, refine, inpaint, render 6 s at 25 fps as PNG): {r['demo_s']:.1f} s"]
    return "\n".join(lines)
