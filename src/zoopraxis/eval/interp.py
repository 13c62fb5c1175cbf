"""``zoopraxis eval interp``: in-betweens against held-out frames of real sequences.

Protocol (issue 4): hold out frame ``t``, morph frames ``t - k`` and ``t + k`` (each an RGBA
picture: the frame with its ground-truth mask as alpha) and compare the silhouette
(``alpha > 0.5``) of the middle in-between with the ground-truth mask of ``t``: IoU, for
``k = 1, 2, 3``. Beside it, two baselines: the nearest frame (the better of the two inputs'
masks) and a plain cross-dissolve of the two inputs. A mask in pieces (an animal behind
a post) is morphed whole; frames whose mask the morph cannot use (empty, or pieces that look
like two animals) are skipped and counted.

Conventions: masks ``bool`` ``[row, col]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from zoopraxis.errors import InputFileError, MaskError
from zoopraxis.eval.metrics import mask_iou
from zoopraxis.io import read_mask, read_picture, to_uint8
from zoopraxis.warp import cross_dissolve, morph
from zoopraxis.progress import Progress, notify

METHODS = ("ours", "nearest", "dissolve")


def _cell(v: float | None) -> str:
    return f"{'-':>16s}" if v is None else f"{v:16.3f}"


def _rgba(frame: Path, mask: np.ndarray) -> np.ndarray:
    rgb = read_picture(frame).rgb
    return np.dstack([to_uint8(rgb), (mask * 255).astype(np.uint8)])


def evaluate_interp(folders: Sequence[str | Path], *, ks: Sequence[int] = (1, 2, 3), step: int = 10,
                    progress: Progress | None = None) -> dict:
    """Run the protocol on every ``step``-th frame ``t`` of each sequence folder
    (``frames/*.jpg`` with ``masks/*.png``) for which ``t - k`` and ``t + k`` exist.

    Parameters
    ----------
    folders : sequence of path-like
        Sequence folders.
    ks : sequence of int, keyword-only
        Half-gaps: the frames ``t - k`` and ``t + k`` are morphed and compared with ``t``.
    step : int, keyword-only
        Every ``step``-th frame is a ``t``.
    progress : callable, keyword-only
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) after each sequence.

    Returns
    -------
    dict
        ``protocol`` and per-sequence ``sequences`` (JSON-ready).
    """
    report = {"protocol": {"ks": list(ks), "step": step}, "sequences": []}
    for folder in map(Path, folders):
        frames = sorted((folder / "frames").glob("*.jpg"))
        if not frames:
            raise InputFileError(f"{folder}: no frames/*.jpg found")
        masks = {}

        def mask(i):
            if i not in masks:
                masks[i] = read_mask(folder / "masks" / f"{frames[i].stem}.png")
            return masks[i]

        seq = {"name": folder.name, "scores": {str(k): {m: [] for m in METHODS} for k in ks}, "skipped": 0}
        kmax = max(ks)
        for t in range(kmax, len(frames) - kmax, step):
            truth = mask(t)
            for k in ks:
                a, b = mask(t - k), mask(t + k)
                if not (truth.any() and a.any() and b.any()):
                    seq["skipped"] += 1
                    continue
                pa, pb = _rgba(frames[t - k], a), _rgba(frames[t + k], b)
                try:
                    mid = morph(pa, pb, [0.5], names=(str(frames[t - k]), str(frames[t + k])))[0]
                except MaskError:
                    seq["skipped"] += 1
                    continue
                s = seq["scores"][str(k)]
                s["ours"].append(mask_iou(mid[..., 3] > 127, truth))
                s["nearest"].append(max(mask_iou(a, truth), mask_iou(b, truth)))
                s["dissolve"].append(mask_iou(cross_dissolve(pa, pb, 0.5)[..., 3] > 127, truth))
        seq["mean"] = {k: {m: float(np.mean(v)) if v else None for m, v in s.items()}
                       for k, s in seq["scores"].items()}
        report["sequences"].append(seq)
        notify(progress, len(report["sequences"]), len(folders),
               f"{folder.name}: " + ", ".join(f"k={k} ours{_cell(seq['mean'][str(k)]['ours'])}" for k in ks))
    report["mean"] = {}
    for k in ks:
        report["mean"][str(k)] = {}
        for m in METHODS:
            vals = [s["mean"][str(k)][m] for s in report["sequences"] if s["mean"][str(k)][m] is not None]
            report["mean"][str(k)][m] = float(np.mean(vals)) if vals else None
    return report


def format_interp(report: dict) -> str:
    """Per-sequence table: mean IoU of the middle in-between for each k, ours and baselines.

    Parameters
    ----------
    report : dict
        As :func:`evaluate_interp` returns it.

    Returns
    -------
    str
    """
    ks = report["protocol"]["ks"]
    head = f"{'sequence':14s}" + "".join(f"{f'k={k} ' + m:>16s}" for k in ks for m in METHODS)
    lines = [head, "-" * len(head)]
    for s in report["sequences"]:
        lines.append(f"{s['name']:14s}" + "".join(_cell(s["mean"][str(k)][m]) for k in ks for m in METHODS)
                     + (f"  ({s['skipped']} skipped)" if s["skipped"] else ""))
    lines.append("-" * len(head))
    lines.append(f"{'mean':14s}" + "".join(_cell(report["mean"][str(k)][m]) for k in ks for m in METHODS))
    return "\n".join(lines)
