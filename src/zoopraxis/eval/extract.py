"""``zoopraxis eval extract``: interactive segmentation protocol on DAVIS frames.

The standard protocol of interactive segmentation benchmarks: a box from the ground-truth
mask padded by 10%, then simulated corrective clicks, each a dot (radius ``brush``) at the
interior-most point of the largest error region, foreground or background as the error
demands. Scores: IoU from the box alone and after each stroke, and NoC@85, the number of
strokes needed to reach IoU 0.85 (capped at ``max_strokes``). Ours (``zoopraxis.extract``) is
run beside plain OpenCV GrabCut on the whole picture with the same box and the same kind of
strokes (each method gets the strokes its own errors call for).

Conventions: pictures RGB float32 in [0, 1]; masks ``bool`` ``[row, col]``; points ``(x, y)``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.errors import ConfigError, InputFileError, MaskError
from zoopraxis.eval.metrics import mask_iou
from zoopraxis.extract import extract
from zoopraxis.io import largest_piece, mask_box, read_mask, read_picture, to_uint8
from zoopraxis.progress import Progress, notify

TARGET_IOU = 0.85


def padded_box(mask: np.ndarray, *, pad: float = 0.1) -> tuple[float, float, float, float]:
    """Bounding box ``(x0, y0, x1, y1)`` of a mask, grown by ``pad`` of its size on each side
    and clipped to the picture.

    Parameters
    ----------
    mask : (H, W) bool
        Indexed ``[row, col]``, not empty.
    pad : float, keyword-only
        Growth on each side, as a fraction of the box's width (height).

    Returns
    -------
    (x0, y0, x1, y1) : float
        Pixels, ``(x, y)`` corners.
    """
    x0, y0, x1, y1 = mask_box(mask)
    pw = pad * (x1 - x0 + 1)
    ph = pad * (y1 - y0 + 1)
    h, w = mask.shape
    return (max(0.0, x0 - pw), max(0.0, y0 - ph), min(w - 1.0, x1 + pw), min(h - 1.0, y1 + ph))


def next_click(pred: np.ndarray, gt: np.ndarray) -> tuple[tuple[float, float], str] | None:
    """The simulated user's next dot: the interior-most point of the largest error region,
    ``"fg"`` where the animal was missed, ``"bg"`` where background was taken. None if no error.

    Parameters
    ----------
    pred, gt : (H, W) bool
        The prediction and the truth, indexed ``[row, col]``.

    Returns
    -------
    ((x, y), kind) or None
        The dot in ``(x, y)`` float pixels and ``"fg"`` or ``"bg"``.
    """
    best = None
    for kind, err in (("fg", gt & ~pred), ("bg", pred & ~gt)):
        region = largest_piece(err, fill_holes=False)
        size = int(np.count_nonzero(region))
        if size and (best is None or size > best[0]):
            best = (size, kind, region)
    if best is None:
        return None
    region = np.pad(best[2], 1)
    depth = ndimage.distance_transform_edt(region)[1:-1, 1:-1]
    r, c = np.unravel_index(np.argmax(depth), depth.shape)
    return (float(c), float(r)), best[1]


def plain_grabcut(rgb, box, fg=(), bg=(), *, brush: float = 4.0, iterations: int = 5) -> np.ndarray:
    """OpenCV GrabCut on the whole picture: the reference the issue measures against.

    Parameters
    ----------
    rgb : (H, W, 3) float
        RGB in [0, 1], indexed ``[row, col]``.
    box : (x0, y0, x1, y1)
        Pixels.
    fg, bg : sequences of (x, y) strokes
        Dots or polylines in pixels.
    brush : float, keyword-only
        Stroke radius in pixels.
    iterations : int, keyword-only
        GrabCut iterations.

    Returns
    -------
    (H, W) bool
    """
    img = to_uint8(rgb)
    h, w = img.shape[:2]
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    lab = np.full((h, w), cv2.GC_BGD, np.uint8)
    lab[y0 : y1 + 1, x0 : x1 + 1] = cv2.GC_PR_FGD
    for value, strokes in ((cv2.GC_BGD, bg), (cv2.GC_FGD, fg)):
        for line in strokes:
            for x, y in line:
                cv2.circle(lab, (int(round(x)), int(round(y))), int(round(brush)), value, -1)
    bgd = np.zeros((1, 65))
    fgd = np.zeros((1, 65))
    cv2.setRNGSeed(0)
    cv2.grabCut(img, lab, None, bgd, fgd, iterations, cv2.GC_INIT_WITH_MASK)
    return (lab == cv2.GC_FGD) | (lab == cv2.GC_PR_FGD)


def ours(rgb, box, fg=(), bg=(), *, brush: float = 4.0) -> np.ndarray:
    """:func:`zoopraxis.extract.extract`'s mask, or an empty mask where it finds no animal.

    Parameters
    ----------
    rgb, box, fg, bg, brush
        As for :func:`plain_grabcut`.

    Returns
    -------
    (H, W) bool
    """
    try:
        return extract(rgb, box, fg=fg, bg=bg, brush=brush).mask
    except MaskError:
        return np.zeros(rgb.shape[:2], bool)


METHODS: dict[str, Callable] = {"ours": ours, "grabcut": plain_grabcut}


def run_clicks(method: Callable, rgb, gt, *, max_strokes: int = 10, brush: float = 4.0) -> dict:
    """IoU after 0..max_strokes simulated dots, NoC@85 and the time of the box-only run.

    Parameters
    ----------
    method : callable
        ``method(rgb, box, fg, bg, brush=...) -> (H, W) bool``, as :func:`ours`.
    rgb : (H, W, 3) float
        RGB in [0, 1], indexed ``[row, col]``.
    gt : (H, W) bool
        The true mask.
    max_strokes : int, keyword-only
        Simulated dots at most.
    brush : float, keyword-only
        Stroke radius in pixels.

    Returns
    -------
    dict
        ``iou`` after each dot, ``noc85``, ``seconds`` (the box-only run) and the ``box``.
    """
    box = padded_box(gt)
    fg: list = []
    bg: list = []
    ious = []
    t0 = time.perf_counter()
    seconds = 0.0
    for k in range(max_strokes + 1):
        pred = method(rgb, box, fg, bg, brush=brush)
        if k == 0:
            seconds = time.perf_counter() - t0
        ious.append(mask_iou(pred, gt))
        if k == max_strokes or ious[-1] >= 0.999:
            break
        click = next_click(pred, gt)
        if click is None:
            break
        (fg if click[1] == "fg" else bg).append([click[0]])
    ious += [ious[-1]] * (max_strokes + 1 - len(ious))
    reached = [k for k, v in enumerate(ious) if v >= TARGET_IOU]
    return {"iou": ious, "noc85": reached[0] if reached else max_strokes, "seconds": seconds,
            "box": [round(v, 1) for v in box]}


def evaluate_extract(
    folders: Sequence[str | Path],
    *,
    step: int = 10,
    max_strokes: int = 10,
    methods: Sequence[str] = ("ours", "grabcut"),
    progress: Progress | None = None,
    client=None,
) -> dict:
    """Run the protocol on every ``step``-th frame of each sequence folder (``frames/*.jpg``
    with ``masks/*.png``).

    Parameters
    ----------
    folders : sequence of path-like
        Sequence folders.
    step : int, keyword-only
        Every ``step``-th frame is scored.
    max_strokes : int, keyword-only
        Simulated dots at most per frame.
    methods : sequence of {"ours", "grabcut"}, keyword-only
        Methods to score.
    progress : callable, keyword-only
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) after each sequence.
    client : distributed.Client or None, keyword-only
        Score the frames as tasks on a Dask cluster (:mod:`zoopraxis.cluster`): the same
        figures, the seconds aside.

    Returns
    -------
    dict
        The ``protocol`` and, per sequence, each method's clicks and IoU (JSON-ready).
    """
    from zoopraxis.cluster import map_ordered

    unknown = sorted(set(methods) - set(METHODS))
    if unknown:
        raise ConfigError(f"methods: unknown {unknown[0]!r} (expected {', '.join(METHODS)})")
    report = {"protocol": {"step": step, "max_strokes": max_strokes, "pad": 0.1, "target": TARGET_IOU,
                           "methods": list(methods)},
              "sequences": []}
    tasks = []
    for folder in map(Path, folders):
        frames = sorted((folder / "frames").glob("*.jpg"))[::step]
        if not frames:
            raise InputFileError(f"{folder}: no frames/*.jpg found")
        tasks += [(str(f), str(folder / "masks" / f"{f.stem}.png"), tuple(methods), max_strokes) for f in frames]
    scored: dict[str, list] = {}
    left = {str(Path(f)): sum(Path(t[0]).parent.parent == Path(f) for t in tasks) for f in folders}

    def sequence_done(task, row) -> str:  # as each frame comes back: say when its sequence is whole
        folder = str(Path(task[0]).parent.parent)
        scored.setdefault(folder, []).append(row)
        left[folder] -= 1
        if left[folder] == 0:
            done = [r for r in scored[folder] if r is not None]
            notify(progress, sum(v == 0 for v in left.values()), len(folders), f"{Path(folder).name}: {len(done)} frames, "
                   + ", ".join(f"{m} {np.mean([r[m]['iou'][0] for r in done]):.3f}" for m in methods))
        return ""

    rows = map_ordered(_score_frame, tasks, client=client, describe=sequence_done)
    for folder in map(Path, folders):
        seq = {"name": folder.name, "frames": [r for t, r in zip(tasks, rows)
                                              if r is not None and Path(t[0]).parent.parent == folder],
               "summary": {}}
        for m in methods:
            frame_rows = [fr[m] for fr in seq["frames"]]
            ious = np.array([r["iou"] for r in frame_rows])
            seq["summary"][m] = {
                "iou": [float(v) for v in ious.mean(axis=0)],
                "noc85": float(np.mean([r["noc85"] for r in frame_rows])),
                "seconds": float(np.mean([r["seconds"] for r in frame_rows])),
            }
        report["sequences"].append(seq)
    report["mean"] = mean_summary(report, [s["name"] for s in report["sequences"]])
    return report


def _score_frame(task: tuple[str, str, tuple[str, ...], int]) -> dict | None:
    """One frame of the protocol (a task of :func:`evaluate_extract`): each method's clicks,
    or None when the frame has no animal."""
    frame, mask, methods, max_strokes = task
    gt = read_mask(mask)
    if not gt.any():
        return None
    rgb = read_picture(frame).rgb
    return {"frame": Path(frame).stem, **{m: run_clicks(METHODS[m], rgb, gt, max_strokes=max_strokes) for m in methods}}


def format_extract(report: dict, *, tuned_on: Sequence[str] | None = None) -> str:
    """Per-sequence table: IoU from the box (each method's side by side), after 1/3/5 strokes,
    NoC@85, seconds per box-only snapshot; the mean over all sequences and, when some of them
    are in ``tuned_on`` (default: :data:`zoopraxis.extract.TUNED_ON`, the sequences the
    extraction's settings were chosen on), the means over those and over the held-out rest.

    Parameters
    ----------
    report : dict
        As :func:`evaluate_extract` returns it.
    tuned_on : sequence of str, keyword-only
        Names of the sequences the settings were tuned on.

    Returns
    -------
    str
    """
    from zoopraxis.extract import TUNED_ON

    tuned_on = TUNED_ON if tuned_on is None else tuple(tuned_on)
    methods = list(report["mean"])
    head = f"{'sequence':16s}" + "".join(f"{m + ' box':>13s}" for m in methods) + "".join(
        f"{m + ' 1':>{len(m) + 4}s}{'3':>6s}{'5':>6s}{'NoC85':>7s}{'s':>6s}" for m in methods)
    lines = [head, "-" * len(head)]

    def after(iou, k, width):  # the IoU after k strokes, '-' when fewer were simulated
        return f"{iou[k]:{width}.3f}" if k < len(iou) else "-".rjust(width)

    def row(name, summ):
        out = f"{name:16s}" + "".join(f"{summ[m]['iou'][0]:13.3f}" for m in methods)
        for m in methods:
            s = summ[m]
            out += (after(s["iou"], 1, len(m) + 4) + after(s["iou"], 3, 6) + after(s["iou"], 5, 6)
                    + f"{s['noc85']:7.2f}{s['seconds']:6.2f}")
        return out

    for s in report["sequences"]:
        mark = " *" if s["name"] in tuned_on else ""
        lines.append(row(s["name"] + mark, s["summary"]))
    lines.append("-" * len(head))
    lines.append(row("mean", report["mean"]))
    names = [s["name"] for s in report["sequences"]]
    tuned = [n for n in names if n in tuned_on]
    if tuned:
        for label, part in (("mean tuned *", tuned), ("mean held out", [n for n in names if n not in tuned_on])):
            if part:
                lines.append(row(label, mean_summary(report, part)))
        lines.append("* the extraction's settings were chosen on these sequences (zoopraxis.extract.TUNED_ON)")
    return "\n".join(lines)


def mean_summary(report: dict, names: Sequence[str]) -> dict:
    """Per method, the mean over the named sequences of their summaries (IoU after each
    stroke, NoC@85, seconds).

    Parameters
    ----------
    report : dict
        As :func:`evaluate_extract` returns it.
    names : sequence of str
        Sequences to average over.

    Returns
    -------
    dict
        Method name to its mean summary.
    """
    seqs = [s for s in report["sequences"] if s["name"] in set(names)]
    return {
        m: {
            "iou": [float(v) for v in np.mean([s["summary"][m]["iou"] for s in seqs], axis=0)],
            "noc85": float(np.mean([s["summary"][m]["noc85"] for s in seqs])),
            "seconds": float(np.mean([s["summary"][m]["seconds"] for s in seqs])),
        }
        for m in report["protocol"]["methods"]
    }
