"""``zoopraxis eval order``: ordering scored on real sequences with a known cycle.

Protocol (DESIGN.md): from a usable sequence take N frames (12-30) at random inside a
periodic range, give their masks to each method with the names hidden (rows shuffled), and
score the returned order against the true phase. Every method sees the same draws, the
same distance matrix, the same outliers and extremes. Methods:

- ``ours``: the Eq. 5 motion path (annealing) with its gaps filled, cycle type from
  ``cycle.json``;
- ``ours-eq5``: the Eq. 5 path alone, as in the paper;
- ``ours-auto``: ``ours`` with the cycle type decided from the data;
- ``spectral``: spectral seriation (circular for full cycles, Fiedler order for half);
- ``spectral-bbox``: the same on ``1 - IoU`` of bounding-box-aligned masks;
- ``shortest``: shortest path between the extremes (a loop: there and back);
- ``tour``: nearest-neighbour tour + 2-opt;
- ``random``: every snapshot in random order.
"""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from zoopraxis.cycle import (
    OrderConfig,
    extremal_pair,
    find_outliers,
    order_snapshots,
    random_order,
    shortest_path_order,
    spectral_order,
    tour_order,
)
from zoopraxis.errors import InputFileError
from zoopraxis.eval.metrics import (
    cyclic_triple_score,
    half_cycle_score,
    largest_gap,
    true_phase,
)
from zoopraxis.io import list_mask_files, mask_box, read_mask
from zoopraxis.shape import DEFAULT_METRIC, describe_masks, distance_matrix
from zoopraxis.cluster import map_ordered
from zoopraxis.progress import Progress, notify

METHODS = ("ours", "ours-eq5", "ours-auto", "spectral", "spectral-bbox", "shortest", "tour", "random")
MIN_RETURNED = 6
MAX_GAP = 0.25


def read_cycle(folder: Path) -> dict:
    """``cycle.json`` of a sequence folder, with a clear error when it is missing or broken.

    Parameters
    ----------
    folder : Path
        A sequence folder.

    Returns
    -------
    dict
        The decoded ``cycle.json``.

    Raises
    ------
    InputFileError
        Missing or not valid JSON.
    """
    path = Path(folder) / "cycle.json"
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file (a sequence needs cycle.json to be scored)") from None
    except json.JSONDecodeError as exc:
        raise InputFileError(f"{path}: not valid JSON ({exc})") from None


def bbox_iou_distances(masks: Sequence[np.ndarray], *, size: int = 64) -> np.ndarray:
    """``1 - IoU`` of masks cropped to their bounding boxes and resized to ``size`` squared.

    Parameters
    ----------
    masks : sequence of (H, W) bool
        Silhouettes indexed ``[row, col]``, not empty.
    size : int, keyword-only
        Side of the square each crop is resized to, pixels.

    Returns
    -------
    (n, n) float64
        Symmetric, zero diagonal.
    """
    crops = []
    for m in masks:
        x0, y0, x1, y1 = mask_box(m)
        c = m[y0 : y1 + 1, x0 : x1 + 1].astype(np.uint8)
        crops.append(cv2.resize(c, (size, size), interpolation=cv2.INTER_NEAREST).astype(bool).ravel())
    x = np.array(crops, dtype=np.float64)
    inter = x @ x.T
    area = x.sum(1)
    union = area[:, None] + area[None, :] - inter
    d = 1.0 - inter / np.maximum(union, 1)
    np.fill_diagonal(d, 0.0)
    return d


def _nan_to_none(x: float) -> float | None:
    return None if x != x else float(x)


def _score(phases: np.ndarray, closed: bool) -> float:
    return cyclic_triple_score(phases) if closed else half_cycle_score(phases)


def _entry(order_idx, phases_all, closed: bool, input_gap: float) -> dict:
    ph = phases_all[np.asarray(order_idx, dtype=np.intp)]
    gap = largest_gap(ph)
    return {
        "score": _nan_to_none(_score(ph, closed)),
        "returned": len(order_idx),
        "gap": gap,
        "covers": bool(len(order_idx) >= MIN_RETURNED and (gap <= MAX_GAP or gap <= input_gap + 1e-9)),
    }


def occluded(masks: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The masks seen behind a post and a rope that stand still in the picture: the post a
    column band 4% as wide as the union of the masks' boxes, 45% of the way across it; the
    rope a row band 2% as high, 75% of the way down (through the legs of a side view).
    Conventions: masks ``bool`` ``[row, col]``.

    Parameters
    ----------
    masks : dict of str to (H, W) bool
        Silhouettes of one sequence, of one size.

    Returns
    -------
    dict of str to (H, W) bool
        New masks, the bands cleared.
    """
    c0, r0, c1, r1 = mask_box(np.any(np.stack(list(masks.values())), axis=0))
    col, width = int(c0 + 0.45 * (c1 - c0)), max(2, int(0.04 * (c1 - c0)))
    row, height = int(r0 + 0.75 * (r1 - r0)), max(2, int(0.02 * (r1 - r0)))
    out = {}
    for k, m in masks.items():
        m = m.copy()
        m[:, col : col + width] = False
        m[row : row + height, :] = False
        out[k] = m
    return out


def evaluate_sequence(
    folder: str | Path,
    *,
    draws: int = 200,
    seed: int = 0,
    n_range: tuple[int, int] = (12, 30),
    period_key: str | None = None,
    n_points: int = 100,
    metric: str = DEFAULT_METRIC,
    ranges: Sequence[tuple[int, int]] | None = None,
    occlude: bool = False,
    pieces: str = "all",
    client=None,
) -> dict:
    """Run the protocol on one sequence folder (``masks/`` and ``cycle.json``).

    Parameters
    ----------
    n_points : int, keyword-only
        Contour points per snapshot.
    metric : str, keyword-only
        Histogram distance inside Eq. 1 (see :func:`zoopraxis.shape.snapshot_distance`).
    ranges : sequence of (first, last), keyword-only
        Draw only from these frames instead of ``cycle.json``'s ``periodic_ranges`` (for
        instance one viewpoint of a turning animal). A sequence that ``cycle.json`` calls not
        usable is then scored all the same (its result has ``"unusable": reason``).
    occlude : bool, keyword-only
        Put a post and a rope in front of every mask (:func:`occluded`) first: ordering of
        animals cut into pieces.
    pieces : {"all", "largest"}, keyword-only
        Trace every piece of a mask (the default) or its largest piece alone.
    period_key : str, optional
        Which period of ``cycle.json`` to score against; default ``silhouette_period_frames``
        when present (the silhouettes repeat then), else ``period_frames``.
    client : distributed.Client or None, keyword-only
        Score the draws as tasks on a Dask cluster (:mod:`zoopraxis.cluster`): every draw's
        frames and seed are drawn here first, so the figures are the serial run's.

    Returns
    -------
    dict
        ``{"name", "cycle", "period", "draws": [...], "summary": {method: {...}}}``; for a
        sequence that is not usable, ``{"name", "skipped": reason}``.
    """
    folder = Path(folder)
    info = read_cycle(folder)
    name = folder.name
    unusable = None if info.get("usable") else info.get("reason", "cycle.json says it is not usable")
    if unusable is not None and ranges is None:
        return {"name": name, "skipped": unusable}
    closed = info["cycle"] == "full"
    key = period_key or ("silhouette_period_frames" if info.get("silhouette_period_frames") else "period_frames")
    period = float(info[key])
    anchors = info.get("phase_anchors") if key == "period_frames" else None
    files = list_mask_files(folder)
    frames = sorted(int(s) for s in files)
    spans = info["periodic_ranges"] if ranges is None else ranges
    in_range = [f for f in frames if any(lo <= f <= hi for lo, hi in spans)]
    masks = {f"{f:05d}": read_mask(files[f"{f:05d}"]) for f in in_range}
    if occlude:
        masks = occluded(masks)
    t0 = time.perf_counter()
    descs = describe_masks(masks, n_points=n_points, pieces=pieces)
    d_all = distance_matrix(list(descs.values()), metric=metric)
    d_box = bbox_iou_distances(list(masks.values()))
    describe_s = time.perf_counter() - t0
    phase_all = true_phase(in_range, period, anchors)
    rng = np.random.default_rng(seed)
    plans = []  # every draw's size, frames and seed first, in the order the serial loop drew them
    for k in range(draws):
        n = int(min(len(in_range), rng.integers(n_range[0], n_range[1] + 1)))
        pick = rng.permutation(len(in_range))[:n]  # shuffled: row order carries no time
        plans.append((pick, int(rng.integers(2**31))))
    context = _Sequence(d_all, d_box, phase_all, tuple(in_range), info["cycle"])
    rows = map_ordered(_score_draw, plans, client=client, broadcast=[context])
    summary = {}
    for m in METHODS:
        sc = np.array([np.nan if r["methods"][m]["score"] is None else r["methods"][m]["score"]
                       for r in rows], dtype=np.float64)
        summary[m] = {
            "score": float(np.nanmean(sc)),
            "score_std": float(np.nanstd(sc)),
            "returned": float(np.mean([r["methods"][m]["returned"] for r in rows])),
            "covers": float(np.mean([r["methods"][m]["covers"] for r in rows])),
        }
    return {
        "name": name,
        "cycle": info["cycle"],
        "period_key": key,
        "period": period,
        "frames_in_range": len(in_range),
        **({"unusable": unusable} if unusable is not None else {}),
        "describe_seconds": describe_s,
        "auto_correct": float(np.mean([r["auto_cycle"] == info["cycle"] for r in rows])),
        "converged": float(np.mean([r["converged"] for r in rows])),
        "draws": rows,
        "summary": summary,
    }


@dataclass(frozen=True)
class _Sequence:
    """What every draw of one sequence reads (sent to each worker once)."""

    d_all: np.ndarray
    d_box: np.ndarray
    phase: np.ndarray
    frames: tuple[int, ...]
    cycle: str


def _score_draw(seq: _Sequence, plan: tuple[np.ndarray, int]) -> dict:
    """One draw of the protocol (a task of :func:`evaluate_sequence`): every method's order
    of the frames ``plan[0]``, scored."""
    pick, draw_seed = plan
    closed = seq.cycle == "full"
    n = len(pick)
    d = seq.d_all[np.ix_(pick, pick)]
    ph = seq.phase[pick]
    input_gap = largest_gap(ph)
    ids = [f"s{j:02d}" for j in range(n)]
    t = time.perf_counter()
    ours = order_snapshots(d, ids, config=OrderConfig(cycle=seq.cycle), seed=draw_seed)
    ours_s = time.perf_counter() - t
    auto = order_snapshots(d, ids, config=OrderConfig(cycle="auto"), seed=draw_seed)
    eq5 = order_snapshots(d, ids, config=OrderConfig(cycle=seq.cycle, fill=False), seed=draw_seed)
    back = {s: j for j, s in enumerate(ids)}
    out = find_outliers(d)
    nodes = np.flatnonzero(~out)
    a, b = extremal_pair(d, inliers=~out)
    db = seq.d_box[np.ix_(pick, pick)]
    orders = {
        "ours": [back[s] for s in ours.order],
        "ours-eq5": [back[s] for s in eq5.order],
        "ours-auto": [back[s] for s in auto.order],
        "spectral": list(spectral_order(d, closed=closed, nodes=nodes).path),
        "spectral-bbox": list(spectral_order(db, closed=closed, nodes=nodes).path),
        "shortest": list(shortest_path_order(d, a, b, closed=closed, nodes=nodes).path),
        "tour": list(tour_order(d, a, b, closed=closed, nodes=nodes).path),
        "random": list(random_order(d, a, b, closed=closed, nodes=nodes, seed=draw_seed).path),
    }
    row = {"n": n, "frames": [seq.frames[i] for i in pick], "input_gap": input_gap,
           "seconds_ours": ours_s, "converged": bool(ours.converged),
           "auto_cycle": auto.cycle, "auto_confidence": auto.decision.confidence,
           "auto_statistic": auto.decision.statistic, "methods": {}}
    for m, o in orders.items():
        closed_m = closed if m != "ours-auto" else auto.closed
        e = _entry(o, ph, closed_m, input_gap)
        if m == "ours-auto" and closed_m != closed:
            e["score"] = _nan_to_none(_score(ph[np.asarray(o)], closed))  # as the truth says
        row["methods"][m] = e
    return row


def evaluate_order(
    folders: Sequence[str | Path],
    *,
    draws: int = 200,
    seed: int = 0,
    progress: Progress | None = None,
    client=None,
    **options,
) -> dict:
    """:func:`evaluate_sequence` on every folder, plus each method's mean over the usable ones.

    A sequence with a ``silhouette_period_frames`` is scored against it and, in a second
    entry named ``<name>@gait``, against its gait period. ``options`` go to
    :func:`evaluate_sequence` (``n_points``, ``metric``).
        Parameters
    ----------
    folders : sequence of path-like
        Sequence folders, each with ``cycle.json`` and masks.
    draws : int, keyword-only
        Random draws per sequence.
    seed : int, keyword-only
        Seeds the draws.
    progress : callable, keyword-only
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) after each sequence.
    client : distributed.Client or None, keyword-only
        Score the draws as tasks on a Dask cluster (the same figures).
    **options
        Keyword-only options of :func:`evaluate_sequence`.

    Returns
    -------
    dict
        ``protocol``, ``sequences`` and the ``mean`` score of each method (JSON-ready).
    """
    seqs = []
    for done, f in enumerate(map(Path, folders), start=1):
        r = evaluate_sequence(f, draws=draws, seed=seed, client=client, **options)
        seqs.append(r)
        notify(progress, done, len(folders), f"{r['name']}: " + (
            f"skipped ({r['skipped']})" if "skipped" in r else
            f"{len(r['draws'])} draws, ours {r['summary']['ours']['score']:.3f}"))
        if "skipped" not in r and r["period_key"] == "silhouette_period_frames":
            g = evaluate_sequence(f, draws=draws, seed=seed, period_key="period_frames", client=client, **options)
            g["name"] = f"{r['name']}@gait"
            g["reported_only"] = True
            seqs.append(g)
        if "unusable" in r:  # scored on frames asked for: not part of the shared mean
            r["reported_only"] = True
    scored = [s for s in seqs if "skipped" not in s and not s.get("reported_only")]
    overall = {
        m: float(np.mean([s["summary"][m]["score"] for s in scored])) if scored else None  # JSON has no NaN
        for m in METHODS
    }
    return {"protocol": {"draws": draws, "seed": seed, "n": [12, 30], "min_returned": MIN_RETURNED,
                         "max_gap": MAX_GAP, **options},
            "sequences": seqs, "mean": overall}


def format_table(report: dict) -> str:
    """A terminal table: mean score per sequence and method, then coverage and auto rows.

    Parameters
    ----------
    report : dict
        As :func:`evaluate_order` returns it.

    Returns
    -------
    str
    """
    cols = list(METHODS)
    width = max(14, *(len(s["name"]) for s in report["sequences"])) + 2
    head = "sequence".ljust(width) + "".join(c.rjust(14) for c in cols)
    lines = [head, "-" * len(head)]
    for s in report["sequences"]:
        if "skipped" in s:
            lines.append(s["name"].ljust(width) + f"skipped: {s['skipped'][:80]}")
            continue
        tag = f"{s['name']}{' *' if s.get('reported_only') else ''}"
        lines.append(tag.ljust(width) + "".join(f"{s['summary'][c]['score']:14.3f}" for c in cols))
    lines.append("-" * len(head))
    lines.append("mean".ljust(width) + "".join("-".rjust(14) if report["mean"][c] is None else f"{report['mean'][c]:14.3f}"
                                               for c in cols))
    lines.append("")
    lines.append("per sequence: snapshots returned / fraction of draws covering the cycle "
                 f"(>= {MIN_RETURNED} snapshots, no gap > {MAX_GAP} unless the input has one)")
    for s in report["sequences"]:
        if "skipped" in s:
            continue
        lines.append(s["name"].ljust(width) + "".join(
            f"{s['summary'][c]['returned']:8.1f}/{s['summary'][c]['covers']:.2f}" for c in cols))
    lines.append("")
    for s in report["sequences"]:
        if "skipped" in s or s.get("reported_only"):
            continue
        lines.append(f"{s['name']}: truth {s['cycle']}, auto right in {s['auto_correct']:.0%} of draws; "
                     f"annealing converged in {s['converged']:.0%}; scored against {s['period_key']} = {s['period']:g}")
    if any(s.get("reported_only") for s in report["sequences"]):
        lines.append("* scored against the gait period, or on frames that cycle.json calls not usable: "
                     "reported only (not in the mean)")
    return "\n".join(lines)
