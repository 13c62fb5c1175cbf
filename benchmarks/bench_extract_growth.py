"""How the extraction's cost grows with the box: one snapshot, box only, on one core.

Issue 19 asks for the growth of each cost as a table with its fitted exponent. Data: DAVIS
``bear`` 00000, ``camel`` 00040 and ``rhino`` 00020 (854x480) from ``<repo>/../shared``, each
picture and its ground-truth mask scaled (``cv2.INTER_AREA`` down, ``cv2.INTER_LINEAR`` up;
the mask nearest) so that the longer side of the mask's box padded by 10% (the ``zoopraxis
eval extract`` protocol) is S = 100, 200, 400 and 800 pixels. Timed for each: ours
(``zoopraxis.extract.extract``, box only, the box-only cut computed afresh) and plain
``cv2.grabCut`` (5 iterations) on the same padded crop as ours (the box plus half its size),
with the IoU of each against the scaled truth, so that a size where a method breaks shows (an extraction that refuses,
finding nothing in the box, counts as IoU 0).
The exponent ``k`` of ``t = c S^k`` is fitted by least squares on ``log t, log S`` over the
mean of the three pictures: 2 means the cost grows as the box's area.

Reading pictures is not timed. Speed is reported, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import statistics  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from bench_extract import grabcut_crop  # noqa: E402
from timing import fitted_exponent  # noqa: E402

NAME = "extract_growth"
REPO = Path(__file__).resolve().parents[1]
DAVIS = REPO.parent / "shared" / "data" / "davis"
FRAMES = (("bear", "00000"), ("camel", "00040"), ("rhino", "00020"))
SIDES = (100, 200, 400, 800)
#: Timed calls per size (after one warm-up call at the smallest size for each picture).
REPEATS = {100: 3, 200: 3, 400: 1, 800: 1}


def _fresh():
    """Forget the box-only states :func:`zoopraxis.extract.extract` keeps, so that each call is a first one."""
    from zoopraxis.extract._boxcut import CACHE

    CACHE.clear()


def _scaled(rgb: np.ndarray, gt: np.ndarray, side: int):
    from zoopraxis.eval.extract import padded_box

    x0, y0, x1, y1 = padded_box(gt)
    f = side / max(x1 - x0 + 1, y1 - y0 + 1)
    h, w = gt.shape
    size = (max(1, round(w * f)), max(1, round(h * f)))
    pic = cv2.resize(rgb, size, interpolation=cv2.INTER_AREA if f < 1 else cv2.INTER_LINEAR)
    mask = cv2.resize(gt.astype(np.uint8), size, interpolation=cv2.INTER_NEAREST).astype(bool)
    return pic, mask, padded_box(mask)


def _timed(fn, repeats: int):
    """Median wall and CPU seconds of ``repeats`` calls (each a first one), and the last result."""
    wall, cpu, result = [], [], None
    for _ in range(repeats):
        _fresh()
        w, c = time.perf_counter(), time.process_time()
        result = fn()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu), result


def _ours(extract, pic, box) -> np.ndarray:
    """Our box-only mask, or an empty one where the extraction refuses (counted as IoU 0)."""
    from zoopraxis.errors import MaskError

    try:
        return extract(pic, box).mask
    except MaskError:
        return np.zeros(pic.shape[:2], bool)


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / max(1, (a | b).sum()))


def run() -> dict:
    if not DAVIS.is_dir():
        return {"skipped": f"DAVIS data not found at {DAVIS}"}
    cv2.setNumThreads(1)
    from zoopraxis.eval.extract import padded_box
    from zoopraxis.extract import extract
    from zoopraxis.io import read_mask, read_picture, to_uint8

    rows = []
    for seq, frame in FRAMES:
        rgb = read_picture(DAVIS / seq / "frames" / f"{frame}.jpg").rgb
        gt = read_mask(DAVIS / seq / "masks" / f"{frame}.png")
        for k, side in enumerate(SIDES):
            pic, truth, box = _scaled(rgb, gt, side)
            pic8 = to_uint8(pic)
            if k == 0:
                _ours(extract, rgb, padded_box(gt))  # warm-up: the kernels and OpenCV's first calls
            ours_s, ours_cpu, ours = _timed(lambda: _ours(extract, pic, box), REPEATS[side])
            cv_s, cv_cpu, cv = _timed(lambda: grabcut_crop(pic8, box), REPEATS[side])
            rows.append({"picture": f"{seq}/{frame}", "side": side, "size": [pic.shape[1], pic.shape[0]],
                         "ours_s": ours_s, "grabcut_s": cv_s, "ours_cpu_s": ours_cpu, "grabcut_cpu_s": cv_cpu,
                         "ours_iou": _iou(ours, truth), "grabcut_iou": _iou(cv, truth)})
    mean = {m: [float(np.mean([r[m] for r in rows if r["side"] == s])) for s in SIDES]
            for m in ("ours_s", "grabcut_s", "ours_cpu_s", "grabcut_cpu_s", "ours_iou", "grabcut_iou")}
    return {"sides": list(SIDES), "rows": rows, "mean": mean, "load": os.getloadavg()[0],
            "k": {m: fitted_exponent(SIDES, mean[m]) for m in ("ours_s", "grabcut_s", "ours_cpu_s", "grabcut_cpu_s")}}


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"extract_growth benchmark SKIPPED, nothing measured: {r['skipped']}"
    lines = [f"Extraction, box only, by box side S (one thread, load average {r['load']:.1f}, wall and CPU seconds; median of "
             f"{REPEATS[SIDES[0]]} calls for S <= 200, one call above)", "",
             f"{'picture':<14}{'S':>5}{'picture size':>14}{'ours s':>9}{'cpu':>8}{'cv2 s':>8}{'cpu':>8}"
             f"{'ours IoU':>10}{'cv2 IoU':>9}"]
    for x in r["rows"]:
        lines.append(f"{x['picture']:<14}{x['side']:>5}{'%dx%d' % tuple(x['size']):>14}{x['ours_s']:>9.3f}"
                     f"{x['ours_cpu_s']:>8.3f}{x['grabcut_s']:>8.3f}{x['grabcut_cpu_s']:>8.3f}"
                     f"{x['ours_iou']:>10.3f}{x['grabcut_iou']:>9.3f}")
    m, k = r["mean"], r["k"]
    lines += ["", "mean of the three pictures (k: the exponent of t = c S^k):",
              "  S              " + "".join(f"{s:>9}" for s in r["sides"]) + f"{'k':>7}"]
    for key, label in (("ours_s", "ours s"), ("ours_cpu_s", "ours cpu s"), ("grabcut_s", "cv2 crop s"),
                       ("grabcut_cpu_s", "cv2 crop cpu s")):
        lines.append(f"  {label:<15}" + "".join(f"{v:>9.3f}" for v in m[key]) + f"{k[key]:>7.2f}")
    lines += ["  ours IoU       " + "".join(f"{v:>9.3f}" for v in m["ours_iou"]),
              "  cv2 IoU        " + "".join(f"{v:>9.3f}" for v in m["grabcut_iou"])]
    return "\n".join(lines)
