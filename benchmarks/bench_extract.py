"""Extraction speed: one snapshot from its box, on one core.

Target (issue 3): at most 0.5 s for a 200x200 box; (issue 19) a stroke answers in at most
0.25 s given the box-only state (:class:`zoopraxis.extract.BoxCut`, kept by
:func:`zoopraxis.extract.extract`'s cache). "ours" and "1 click" are first calls (the cache
emptied before each: the box-only state and the stroke); "stroke" is the same click on a
warm cache (what the studio waits for after the first cut: hashing the crop, the strokes'
phase and the soft alpha). Reference in the same process: plain
OpenCV GrabCut (``cv2.grabCut``, 5 iterations) on the whole picture with the same box, the
call the issue measured at about 3 s for 500x500; and ``cv2.grabCut`` on our padded crop
only, to separate the saving of the crop from that of our own solver.

Data: DAVIS frames from ``<repo>/../shared`` (``bear`` 00000, ``camel`` 00040, ``rhino``
00020, 854x480), each with a 200x200 box centred on its ground-truth mask and the mask's own
box padded by 10% (the ``zoopraxis eval extract`` protocol). Reading pictures is not timed.
Speed is reported as ratios, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import statistics  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from timing import run_times  # noqa: E402

NAME = "extract"
REPO = Path(__file__).resolve().parents[1]
DAVIS = REPO.parent / "shared" / "data" / "davis"
FRAMES = (("bear", "00000"), ("camel", "00040"), ("rhino", "00020"))
REPEATS = 3
TARGET_S = 0.5
STROKE_TARGET_S = 0.25


def _time(fn, repeats=REPEATS) -> dict:
    runs = run_times(fn, repeats)
    return {"median_s": statistics.median(runs), "min_s": min(runs)}


def _time_cpu(fn, repeats=REPEATS) -> dict:
    """:func:`_time` and the median CPU time of the calls (this process's; one thread: on a
    loaded machine what the wall time would be on a core of its own)."""
    cpu = []

    def timed():
        t0 = time.process_time()
        fn()
        cpu.append(time.process_time() - t0)

    out = _time(timed, repeats)
    return {**out, "cpu_s": statistics.median(cpu[1:])}


def grabcut_crop(rgb, box, margin=0.5) -> np.ndarray:
    """``cv2.grabCut`` (5 iterations) on the padded crop the extraction sees (the box plus
    ``margin`` of its size, clipped to the picture); the mask of the whole picture. ``rgb``
    float in [0, 1] or uint8, ``[row, col]``; ``box`` ``(x0, y0, x1, y1)`` pixels."""
    img = rgb if rgb.dtype == np.uint8 else np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8)
    h, w = img.shape[:2]
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    cx0, cy0 = max(0, int(x0 - margin * bw)), max(0, int(y0 - margin * bh))
    cx1, cy1 = min(w, int(x1 + margin * bw) + 1), min(h, int(y1 + margin * bh) + 1)
    lab = np.full((cy1 - cy0, cx1 - cx0), cv2.GC_BGD, np.uint8)
    lab[y0 - cy0 : y1 - cy0 + 1, x0 - cx0 : x1 - cx0 + 1] = cv2.GC_PR_FGD
    cv2.setRNGSeed(0)
    cv2.grabCut(np.ascontiguousarray(img[cy0:cy1, cx0:cx1]), lab, None, np.zeros((1, 65)), np.zeros((1, 65)), 5,
                cv2.GC_INIT_WITH_MASK)
    out = np.zeros((h, w), bool)
    out[cy0:cy1, cx0:cx1] = (lab == cv2.GC_FGD) | (lab == cv2.GC_PR_FGD)
    return out


def run() -> dict:
    if not DAVIS.is_dir():
        return {"skipped": f"DAVIS data not found at {DAVIS}"}
    cv2.setNumThreads(1)
    from zoopraxis.eval.extract import padded_box, plain_grabcut
    from zoopraxis.extract import extract
    from zoopraxis.extract._boxcut import CACHE
    from zoopraxis.io import mask_box, read_mask, read_picture

    rows = []
    for seq, frame in FRAMES:
        rgb = read_picture(DAVIS / seq / "frames" / f"{frame}.jpg").rgb
        gt = read_mask(DAVIS / seq / "masks" / f"{frame}.png")
        gx0, gy0, gx1, gy1 = mask_box(gt)
        cy, cx = (gy0 + gy1) / 2, (gx0 + gx1) / 2
        h, w = gt.shape
        x0, y0 = min(max(0.0, cx - 100), w - 201.0), min(max(0.0, cy - 100), h - 201.0)
        for kind, box in (("200x200", (x0, y0, x0 + 199, y0 + 199)), ("gt box +10%", padded_box(gt))):
            bw, bh = box[2] - box[0] + 1, box[3] - box[1] + 1
            click = [[(box[0] + 5, box[1] + 5)]]
            rows.append({
                "picture": f"{seq}/{frame}", "box": kind, "box_size": [round(bw), round(bh)],
                "ours": _time(lambda: (CACHE.clear(), extract(rgb, box))),
                "ours_one_click": _time(lambda: (CACHE.clear(), extract(rgb, box, bg=click))),
                "stroke_given_state": _time_cpu(lambda: extract(rgb, box, bg=click), repeats=7),
                "grabcut_crop": _time(lambda: grabcut_crop(rgb, box)),
                "grabcut_whole": _time(lambda: plain_grabcut(rgb, box), repeats=1),
            })
    sq = [r for r in rows if r["box"] == "200x200"]
    mean = {k: float(np.mean([r[k]["median_s"] for r in sq]))
            for k in ("ours", "ours_one_click", "stroke_given_state", "grabcut_crop", "grabcut_whole")}
    mean["stroke_given_state_cpu"] = float(np.mean([r["stroke_given_state"]["cpu_s"] for r in sq]))
    return {"rows": rows, "mean_200x200": mean, "target_s": TARGET_S, "stroke_target_s": STROKE_TARGET_S,
            "load_average": list(os.getloadavg()),
            "ratios": {"grabcut_whole_over_ours": mean["grabcut_whole"] / mean["ours"],
                       "grabcut_crop_over_ours": mean["grabcut_crop"] / mean["ours"]}}


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"extract benchmark SKIPPED, nothing measured: {r['skipped']}"
    load = r.get("load_average", [float("nan")] * 3)
    lines = ["Extraction of one snapshot, one thread (median of 3 after one warm-up, the stroke of 7; whole-picture "
             f"GrabCut once); load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the end", "",
             f"{'picture':<14}{'box':<13}{'size':>9}{'ours s':>9}{'1 click':>9}{'stroke':>9}{'cpu':>7}{'cv2 crop':>10}{'cv2 whole':>11}"]
    for x in r["rows"]:
        lines.append(f"{x['picture']:<14}{x['box']:<13}{'%dx%d' % tuple(x['box_size']):>9}"
                     f"{x['ours']['median_s']:>9.3f}{x['ours_one_click']['median_s']:>9.3f}"
                     f"{x['stroke_given_state']['median_s']:>9.3f}{x['stroke_given_state']['cpu_s']:>7.3f}"
                     f"{x['grabcut_crop']['median_s']:>10.3f}{x['grabcut_whole']['median_s']:>11.3f}")
    m, ra = r["mean_200x200"], r["ratios"]
    lines += ["", f"200x200 mean: ours {m['ours']:.3f} s (target {r['target_s']} s), first call with one click "
              f"(state + stroke) {m['ours_one_click']:.3f} s, the stroke given the state {m['stroke_given_state']:.3f} s "
              f"(CPU {m['stroke_given_state_cpu']:.3f} s; target {r['stroke_target_s']} s),",
              "  "
              f"cv2.grabCut on the crop {m['grabcut_crop']:.3f} s, on the whole picture {m['grabcut_whole']:.3f} s",
              f"whole-picture GrabCut / ours = {ra['grabcut_whole_over_ours']:.1f}x, crop GrabCut / ours = {ra['grabcut_crop_over_ours']:.1f}x"]
    return "\n".join(lines)
