"""Consistency refinement of 15 snapshots of 500x500 pixels.

Target (issue 4): at most 2 s on one core (the paper: 5 to 158 s). Data: DAVIS ``camel``
frames 0, 2, ..., 28 with their ground-truth masks, each the 500x500 square around the
animal (as in ``bench_morph``), refined in time order with the default settings: chained
correspondences, pose, morphology, one warp a snapshot. Reference in the same run: the
same refinement with every warp evaluated exactly at every pixel (grid step 1), which is
what a plain implementation does. Speed is reported as ratios, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import time  # noqa: E402

import cv2  # noqa: E402

from bench_morph import SEQUENCE, SIZE, square_snapshots  # noqa: E402
from timing import median_seconds  # noqa: E402

NAME = "refine"
FRAMES = tuple(f"{k:05d}" for k in range(0, 30, 2))
REPEATS = 3


def run() -> dict:
    if not SEQUENCE.is_dir():
        return {"skipped": f"{SEQUENCE} is not there (the benchmark needs ../shared/data/davis)"}
    cv2.setNumThreads(1)
    from zoopraxis.eval.metrics import mask_iou
    from zoopraxis.refine import RefineConfig, SnapshotCrop, refine_sequence

    snaps = [SnapshotCrop(f, rgba) for f, rgba in zip(FRAMES, square_snapshots(FRAMES))]
    ours = median_seconds(lambda: refine_sequence(snaps), REPEATS)
    result = refine_sequence(snaps)
    t0 = time.perf_counter()
    exact = refine_sequence(snaps, config=RefineConfig(step=1))
    exact_s = time.perf_counter() - t0
    agreement = min(mask_iou(a[..., 3] > 127, b[..., 3] > 127) for a, b in zip(result.pictures, exact.pictures))
    return {"snapshots": len(snaps), "size": SIZE, "s": ours, "stages": result.seconds,
            "canvas": list(result.pictures[0].shape[1::-1]), "exact_s": exact_s, "exact_ratio": exact_s / ours,
            "min_iou_vs_exact": agreement, "target_s": 2.0, "paper_s": [5, 158]}


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"Refinement of {r['snapshots']} snapshots of {r['size']}x{r['size']} (DAVIS camel), one thread", "",
             f"{'stage':<20}{'ms':>9}"]
    for k, v in r["stages"].items():
        if k != "total":
            lines.append(f"{k:<20}{1000 * v:>9.1f}")
    lines += [f"{'total (median of 3)':<20}{1000 * r['s']:>9.1f}", "",
              f"exact warps at every pixel: {r['exact_s']:.2f} s ({r['exact_ratio']:.1f}x ours), silhouettes agree "
              f"with ours to IoU >= {r['min_iou_vs_exact']:.3f}",
              f"target {r['target_s']:.0f} s: {'met' if r['s'] <= r['target_s'] else 'NOT met'}; the paper took "
              f"{r['paper_s'][0]}-{r['paper_s'][1]} s ({r['paper_s'][0] / r['s']:.0f}x-{r['paper_s'][1] / r['s']:.0f}x ours)",
              f"canvas {r['canvas'][0]}x{r['canvas'][1]}"]
    return "\n".join(lines)
