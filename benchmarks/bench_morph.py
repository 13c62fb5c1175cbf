"""One morph in-between of two 500x500 RGBA snapshots, ours beside skimage and OpenCV.

Targets: issue 4, at most 15 ms median on one core for a 500x500 RGBA in-between (the
paper: 0.76 s on a GPU); issue 19, at most 3 ms. Beside ours in the same run: the former
``Morph.at`` (float64 splines, whole-picture maps and resamplings; its in-between compared
with ours level by level) and one ``cv2.remap`` of one 500x500 RGBA float32 picture (the floor).
``Morph.at_box`` is the in-between on the box it covers, into a kept work array, as the
renderer takes it: ``at`` adds a new whole picture, whose fresh memory costs page faults; beside it main's
``at_box`` before the one-pass box loops (``frame_reference.main_at_box``: the reach box and
visible boxes in numpy, the maps copied before ``cv2.remap``). References in the same run, on the same control points (100
outline pairs plus the 8 frame anchors, warped toward the halfway points and blended 1:1 in
premultiplied colour): ``skimage.transform.ThinPlateSplineTransform`` with
``skimage.transform.warp`` (bilinear), and OpenCV contrib's
``ThinPlateSplineShapeTransformer.warpImage`` (bilinear). Each one's silhouette
(alpha > 0.5) is compared with ours by IoU, so a fast wrong answer would show.

Data: DAVIS ``camel`` frames 0 and 2 with their ground-truth masks, the 500x500 square around
the animal, when ``../shared`` is there; otherwise the benchmark says so and is skipped.
Speed is reported as ratios, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from timing import median_seconds  # noqa: E402

NAME = "morph"
SIZE = 500
SEQUENCE = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "davis" / "camel"
FRAMES = ("00000", "00002")
REPEATS = 15


def _time(fn, repeats=REPEATS):
    return median_seconds(fn, repeats)


def square_snapshots(frames=FRAMES, size=SIZE, sequence=SEQUENCE) -> list[np.ndarray]:
    """DAVIS frames as ``size`` x ``size`` RGBA (alpha = the ground-truth mask), cut around
    the union of the masks' boxes and resized."""
    from zoopraxis.io import mask_box, read_mask, read_picture

    pics = [read_picture(sequence / "frames" / f"{f}.jpg").rgb for f in frames]
    masks = [read_mask(sequence / "masks" / f"{f}.png") for f in frames]
    x0, y0, x1, y1 = mask_box(np.logical_or.reduce(masks))
    side = int(max(x1 - x0, y1 - y0) * 1.15)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    left, top = int(cx - side / 2), int(cy - side / 2)
    out = []
    for rgb, m in zip(pics, masks):
        rgba = np.dstack([np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8), m.astype(np.uint8) * 255])
        h, w = m.shape
        canvas = np.zeros((side, side, 4), np.uint8)
        sy0, sx0 = max(top, 0), max(left, 0)
        sy1, sx1 = min(top + side, h), min(left + side, w)
        canvas[sy0 - top : sy1 - top, sx0 - left : sx1 - left] = rgba[sy0:sy1, sx0:sx1]
        out.append(cv2.resize(canvas, (size, size), interpolation=cv2.INTER_AREA))
    return out


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a[..., 3] > 127, b[..., 3] > 127
    return float((a & b).sum() / max(1, (a | b).sum()))


def run() -> dict:
    if not SEQUENCE.is_dir():
        return {"skipped": f"{SEQUENCE} is not there (the benchmark needs ../shared/data/davis)"}
    cv2.setNumThreads(1)
    from skimage.transform import ThinPlateSplineTransform, warp

    from frame_reference import main_at_box

    from zoopraxis.warp import (Morph, frame_anchors, outline_pairs, premultiply, spline_maps, unpremultiply,
                                warp_picture)

    src, dst = square_snapshots()
    t0 = time.perf_counter()
    pa, pb = outline_pairs(src, dst)
    pairing_s = time.perf_counter() - t0
    anchors = frame_anchors(src.shape[:2])
    mid = np.vstack([(pa + pb) / 2, anchors])
    ca, cb = np.vstack([pa, anchors]), np.vstack([pb, anchors])
    fa, fb = premultiply(src) / 255.0, premultiply(dst) / 255.0

    ours = Morph(src, dst, pairs=(pa, pb), smoothing=0.0)

    def skimage_inbetween():
        wa = warp(fa, ThinPlateSplineTransform.from_estimate(mid, ca), order=1, mode="constant")
        wb = warp(fb, ThinPlateSplineTransform.from_estimate(mid, cb), order=1, mode="constant")
        return unpremultiply(255.0 * (0.5 * wa + 0.5 * wb).astype(np.float32))

    def opencv_inbetween():
        matches = [cv2.DMatch(i, i, 0) for i in range(len(mid))]
        out = []
        for img, ctrl in ((src, ca), (dst, cb)):
            tps = cv2.createThinPlateSplineShapeTransformer(0)
            # warpImage applies the backward map of the transformation estimated from the
            # second shape to the first, so the targets go first
            tps.estimateTransformation(mid.reshape(1, -1, 2).astype(np.float32),
                                       ctrl.reshape(1, -1, 2).astype(np.float32), matches)
            out.append(tps.warpImage(premultiply(img), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT))
        return unpremultiply(cv2.addWeighted(out[0], 0.5, out[1], 0.5, 0.0))

    def former_inbetween():  # Morph.at before issue 19: float64 splines, whole-picture maps and resamplings
        ma, mb = spline_maps(mid[: len(pa)], (pa, pb), src.shape[:2], smoothing=0.0, step=8)
        blend = cv2.addWeighted(warp_picture(ours._a, ma, premultiplied=True), 0.5,
                                warp_picture(ours._b, mb, premultiplied=True), 0.5, 0.0)
        return unpremultiply(blend)

    xy = spline_maps(mid[: len(pa)], (pa, pb), src.shape[:2], step=8)[0]

    def remap_alone():  # one cv2.remap of one 500x500 RGBA float32 picture: the floor
        return cv2.remap(ours._a, xy, None, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)

    ref = ours.at(0.5)
    (mine, corner), (theirs, their_corner) = ours.at_box(0.5), main_at_box(ours, 0.5)
    assert corner == their_corner and mine.shape == theirs.shape
    box_diff = np.abs(mine - theirs)  # premultiplied float32 levels
    former = former_inbetween()
    rows = {"ours (Morph.at, grid 8)": {"s": _time(lambda: ours.at(0.5)), "iou_vs_ours": 1.0,
                                        "mean_diff": 0.0, "max_diff": 0},
            "ours, premultiplied float32": {"s": _time(lambda: ours.at(0.5, premultiplied=True)), "iou_vs_ours": 1.0,
                                            "mean_diff": None, "max_diff": None},
            "ours, Morph.at_box (its box)": {"s": _time(lambda: ours.at_box(0.5, work="bench")), "iou_vs_ours": None,
                                             "mean_diff": None, "max_diff": None},
            "main's Morph.at_box (numpy)": {"s": _time(lambda: main_at_box(ours, 0.5)), "iou_vs_ours": None,
                                            "mean_diff": float(box_diff.mean()), "max_diff": float(box_diff.max())},
            "former Morph.at (float64)": {"s": _time(former_inbetween), "iou_vs_ours": _iou(former, ref),
                                          "mean_diff": float(np.abs(former.astype(int) - ref.astype(int)).mean()),
                                          "max_diff": int(np.abs(former.astype(int) - ref.astype(int)).max())},
            "cv2.remap alone (one picture)": {"s": _time(remap_alone), "iou_vs_ours": None,
                                              "mean_diff": None, "max_diff": None}}
    for name, fn, repeats in (("skimage TPS + warp", skimage_inbetween, 2),
                              ("OpenCV TPS warpImage", opencv_inbetween, 3)):
        img = fn()
        rows[name] = {"s": _time(fn, repeats), "iou_vs_ours": _iou(img, ref), "mean_diff": None, "max_diff": None}
    base = rows["ours (Morph.at, grid 8)"]["s"]
    for r in rows.values():
        r["ratio"] = r["s"] / base
    return {"size": SIZE, "pairs": len(pa), "control_points": len(mid), "pairing_s": pairing_s,
            "rows": rows, "paper_gpu_s": 0.76, "target_s": 0.003, "load": os.getloadavg()[0]}


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"Morph in-between, {r['size']}x{r['size']} RGBA (DAVIS camel 0 and 2), {r['control_points']} "
             "control points, one thread",
             f"(load {r.get('load', float('nan')):.1f})", "",
             f"{'method':<32}{'ms':>9}{'x ours':>9}{'IoU vs ours':>13}{'diff mean/max':>16}"]
    for name, x in r["rows"].items():
        iou = "" if x["iou_vs_ours"] is None else f"{x['iou_vs_ours']:.3f}"
        diff = "" if x.get("mean_diff") is None else f"{x['mean_diff']:.4f}/{x['max_diff']}"
        lines.append(f"{name:<32}{1000 * x['s']:>9.2f}{x['ratio']:>9.2f}{iou:>13}{diff:>16}")
    ours = r["rows"]["ours (Morph.at, grid 8)"]["s"]
    lines += ["", f"pairing the outlines once per pair of snapshots: {1000 * r['pairing_s']:.0f} ms",
              f"target {1000 * r['target_s']:.0f} ms: {'met' if ours <= r['target_s'] else 'NOT met'}; "
              f"the paper's GPU in-between (0.76 s) is {r['paper_gpu_s'] / ours:.0f}x slower"]
    return "\n".join(lines)
