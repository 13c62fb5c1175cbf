"""Motion-cycle inference speed: 30 snapshots of 100 contour points on one core.

Target (issue): descriptors + distance matrix + annealing in at most 1 s on one core, where
Xu et al. 2008 (Table 1) report 7 to 35 s (35 s for the bird, 30 snapshots, Xeon 3.73 GHz).
Reference in the same process: OpenCV contrib's ``ShapeContextDistanceExtractor`` on the same
435 unordered pairs of the same 100-point contours; and a per-pair loop of
:func:`zoopraxis.shape.snapshot_distance` (the same formula without batching).

Data: DAVIS ``elephant`` masks, frames 0, 2, ..., 58, from ``<repo>/../shared``. Reading the
masks is not timed. Speed is reported as ratios, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from itertools import combinations  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

NAME = "ordering"
REPO = Path(__file__).resolve().parents[1]
MASKS = REPO.parent / "shared" / "data" / "davis" / "elephant" / "masks"
FRAMES = tuple(range(0, 60, 2))  # 30 snapshots
N_POINTS = 100
REPEATS = 5
TARGET_S = 1.0
PAPER_S = 35.0
PAPER_NOTE = "Xu et al. 2008 Table 1: motion inference 7 to 35 s; 35 s = bird, 30 snapshots, Xeon 3.73 GHz"

_COLD_COMPILE = r"""
import json, time, numpy as np
from zoopraxis.cycle import OrderConfig, order_snapshots
rng = np.random.default_rng(0)
x = rng.random((30, 2))
d = np.hypot(*(x[:, None] - x[None]).transpose(2, 0, 1))
t = time.perf_counter(); order_snapshots(d, config=OrderConfig(cycle="full"), seed=0)
first = time.perf_counter() - t
t = time.perf_counter(); order_snapshots(d, config=OrderConfig(cycle="full"), seed=0)
print(json.dumps({"first": first, "second": time.perf_counter() - t}))
"""


def _blas() -> str:
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return "threadpoolctl not installed (skipped)"
    libs = [i for i in threadpool_info() if i.get("user_api") == "blas"]
    return "; ".join(f"{i['internal_api']} {i.get('version')} ({i['num_threads']} thread(s))" for i in libs) or "none found"


def _timed(fn, repeats: int = REPEATS) -> dict:
    """One warm-up call, then ``repeats`` timed calls: first, median and min wall seconds,
    and CPU seconds / wall seconds of the repeats (about 1 on one thread)."""
    t0 = time.perf_counter()
    value = fn()
    first = time.perf_counter() - t0
    walls, cpus = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return {
        "first_s": first,
        "median_s": statistics.median(walls),
        "min_s": min(walls),
        "cpu_per_wall": sum(cpus) / sum(walls),
        "repeats": repeats,
        "_value": value,
    }


def _cold_compile_s() -> dict:
    """Numba compile time of the annealing kernels: a fresh process with an empty cache dir
    (so the repository's own numba cache is neither used nor touched)."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        try:
            out = subprocess.run([sys.executable, "-c", _COLD_COMPILE], env=env, capture_output=True,
                                 text=True, timeout=300, check=True)
            r = json.loads(out.stdout.strip().splitlines()[-1])
        except (subprocess.SubprocessError, ValueError, IndexError) as exc:
            return {"error": f"{exc.__class__.__name__}: {exc}"}
    return {"first_call_s": r["first"], "warm_call_s": r["second"], "compile_s": r["first"] - r["second"]}


def run() -> dict:
    """Time the stages and the references; return every number (seconds) and the ratios."""
    missing = [MASKS / f"{i:05d}.png" for i in FRAMES if not (MASKS / f"{i:05d}.png").is_file()]
    if missing:
        where = (f"{REPO.parent / 'shared'} does not exist" if not (REPO.parent / "shared").is_dir()
                 else f"{missing[0]} and {len(missing) - 1} more of the masks are missing")
        return {"skipped": f"shared data not found ({where}); the benchmark needs the DAVIS "
                           f"elephant masks, frames 0, 2, ..., 58, under {MASKS}"}

    from zoopraxis.cycle import PAPER_SCHEDULE, OrderConfig, order_snapshots
    from zoopraxis.cycle import _kernels
    from zoopraxis.io import read_mask
    from zoopraxis.shape import describe_masks, distance_matrix, mask_contour, snapshot_distance

    cv2.setNumThreads(1)
    masks = {f"{i:05d}": read_mask(MASKS / f"{i:05d}.png") for i in FRAMES}
    ids = list(masks)
    cache_dir = Path(_kernels.__file__).parent / "__pycache__"
    jit_cache_found = any(cache_dir.glob("_kernels.anneal_kernel-*.nbi"))

    # -- ours ---------------------------------------------------------------------------
    desc = _timed(lambda: describe_masks(masks, n_points=N_POINTS))
    descs = desc.pop("_value")
    dlist = list(descs.values())
    dm = _timed(lambda: distance_matrix(dlist))
    D = dm.pop("_value")
    configs = {
        "anneal_full": OrderConfig(cycle="full"),
        "anneal_half": OrderConfig(cycle="half"),
        "anneal_full_paper_schedule": OrderConfig(cycle="full", schedule=PAPER_SCHEDULE),
    }
    stages = {"describe": desc, "distance_matrix": dm}
    cycles = {}
    for key, cfg in configs.items():
        stages[key] = _timed(lambda cfg=cfg: order_snapshots(D, ids, config=cfg, seed=0))
        mc = stages[key].pop("_value")
        cycles[key] = {"path_length": len(mc.order), "converged": bool(mc.converged),
                       "outliers": len(mc.outliers), "energy": float(mc.energy.total)}

    def total():
        ds = describe_masks(masks, n_points=N_POINTS)
        return order_snapshots(distance_matrix(list(ds.values())), list(ds),
                               config=configs["anneal_full"], seed=0)

    stages["total"] = _timed(total)
    stages["total"].pop("_value")
    total_s = stages["total"]["median_s"]
    total_paper_schedule_s = (desc["median_s"] + dm["median_s"]
                              + stages["anneal_full_paper_schedule"]["median_s"])

    # -- reference 1: the same formula, one pair at a time ---------------------------------
    loop = _timed(lambda: np.array([[snapshot_distance(a, b) for b in dlist] for a in dlist]))
    loop_diff = float(np.abs(loop.pop("_value") - D).max())

    # -- reference 2: OpenCV contrib shape context distance, all unordered pairs, once -------
    pts = [mask_contour(m, n_points=N_POINTS).xy.astype(np.float32).reshape(1, N_POINTS, 2)
           for m in masks.values()]
    extractor = cv2.createShapeContextDistanceExtractor(nAngularBins=12, nRadialBins=5)
    extractor.computeDistance(pts[0], pts[1])  # warm-up, untimed
    pairs = list(combinations(range(len(pts)), 2))
    t0 = time.perf_counter()
    cv_d = [extractor.computeDistance(pts[i], pts[j]) for i, j in pairs]
    cv_total = time.perf_counter() - t0
    ours_d = [D[i, j] for i, j in pairs]
    from scipy.stats import spearmanr

    rho = float(spearmanr(cv_d, ours_d).statistic)

    for s in stages.values():
        for k in ("first_s", "median_s", "min_s", "cpu_per_wall"):
            s[k] = round(s[k], 6)
    return {
        "benchmark": NAME,
        "data": {"masks": str(MASKS), "frames": list(FRAMES), "snapshots": len(masks),
                 "contour_points": N_POINTS},
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "processor": platform.processor() or platform.machine(),
                    "numpy": np.__version__, "opencv": cv2.__version__, "blas": _blas(),
                    "threads": {v: os.environ.get(v) for v in
                                ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                                 "NUMBA_NUM_THREADS")} | {"cv2": cv2.getNumThreads()}},
        "stages": stages,
        "cycles": cycles,
        "numba": {"cache_found_before_first_call": jit_cache_found,
                  "first_call_in_this_run_s": stages["anneal_full"]["first_s"],
                  "cold_compile": _cold_compile_s()},
        "reference": {
            "per_pair_loop": {**{k: round(v, 6) for k, v in loop.items() if k.endswith("_s")},
                              "pairs": len(dlist) ** 2, "max_abs_diff_vs_batched": loop_diff},
            "opencv": {"function": "cv2.createShapeContextDistanceExtractor(nAngularBins=12, "
                                   "nRadialBins=5).computeDistance, (1, 100, 2) float32",
                       "pairs": len(pairs), "total_s": round(cv_total, 6),
                       "ms_per_pair": round(1e3 * cv_total / len(pairs), 4),
                       "spearman_vs_ours": round(rho, 4)},
            "paper": {"seconds": PAPER_S, "note": PAPER_NOTE},
        },
        "ours_total_s": round(total_s, 6),
        "ours_total_paper_schedule_s": round(total_paper_schedule_s, 6),
        "ratios": {
            "opencv_pairs_over_ours_total": round(cv_total / total_s, 3),
            "paper_35s_over_ours_total": round(PAPER_S / total_s, 3),
            "paper_35s_over_ours_total_paper_schedule": round(PAPER_S / total_paper_schedule_s, 3),
            "per_pair_loop_over_batched_matrix": round(loop["median_s"] / dm["median_s"], 3),
        },
        "target": {"seconds": TARGET_S, "met": bool(total_s <= TARGET_S)},
    }


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"ordering benchmark SKIPPED, nothing measured: {r['skipped']}"
    s, ref, ra = r["stages"], r["reference"], r["ratios"]
    n, m = r["data"]["snapshots"], r["data"]["contour_points"]
    lines = [
        f"Motion-cycle inference: {n} snapshots x {m} contour points, one thread "
        f"(median of {s['total']['repeats']} after one warm-up)",
        f"BLAS: {r['machine']['blas']}",
        "",
        f"{'stage':<44}{'first s':>9}{'median s':>10}{'min s':>9}{'cpu/wall':>9}",
    ]
    rows = [
        ("1 contours + shape contexts", "describe"),
        ("2 distance matrix (batched, 30x30)", "distance_matrix"),
        ("3 annealing, full cycle", "anneal_full"),
        ("ours total 1+2+3 (end to end)", "total"),
        ("  annealing, half cycle", "anneal_half"),
        ("  annealing, full cycle, paper schedule", "anneal_full_paper_schedule"),
    ]
    for label, key in rows:
        x = s[key]
        lines.append(f"{label:<44}{x['first_s']:>9.3f}{x['median_s']:>10.3f}{x['min_s']:>9.3f}"
                     f"{x['cpu_per_wall']:>9.2f}")
    lp, cv = ref["per_pair_loop"], ref["opencv"]
    lines += [
        f"{'ref: per-pair snapshot_distance loop 30x30':<44}{lp['first_s']:>9.3f}{lp['median_s']:>10.3f}"
        f"{lp['min_s']:>9.3f}",
        f"{'ref: OpenCV shape context, %d pairs once' % cv['pairs']:<44}{'':>9}{cv['total_s']:>10.3f}"
        f"   ({cv['ms_per_pair']:.2f} ms a pair)",
        f"{'ref: paper (Xu et al. 2008, Table 1)':<44}{'':>9}{ref['paper']['seconds']:>10.3f}",
        "",
        "ratios (larger = ours faster)",
        f"  OpenCV {cv['pairs']} pairs / ours total            {ra['opencv_pairs_over_ours_total']:>9.1f}x",
        f"  paper 35 s / ours total                    {ra['paper_35s_over_ours_total']:>9.1f}x",
        f"  paper 35 s / ours total, paper schedule    {ra['paper_35s_over_ours_total_paper_schedule']:>9.1f}x"
        f"   (ours {r['ours_total_paper_schedule_s']:.3f} s, sum of medians)",
        f"  per-pair loop / batched distance matrix    {ra['per_pair_loop_over_batched_matrix']:>9.2f}x",
        "",
    ]
    nb = r["numba"]
    cc = nb["cold_compile"]
    cold = (f"{cc['compile_s']:.2f} s cold compile (fresh process, empty cache)" if "compile_s" in cc
            else f"cold compile not measured ({cc['error']})")
    lines.append(f"numba: first annealing call here {nb['first_call_in_this_run_s']:.3f} s "
                 f"(disk cache {'found' if nb['cache_found_before_first_call'] else 'not found'}); {cold}")
    lines.append(f"check: loop vs batched max |diff| {lp['max_abs_diff_vs_batched']:.1e}; "
                 f"Spearman(OpenCV, ours) over the pairs {cv['spearman_vs_ours']:.3f}")
    for key, c in r["cycles"].items():
        lines.append(f"  {key}: {c['path_length']} snapshots on the path, converged {c['converged']}, "
                     f"energy {c['energy']:.4f}")
    met = r["target"]["met"]
    lines.append(f"target (ours total <= {r['target']['seconds']:.0f} s on one core): "
                 f"{'MET' if met else 'NOT MET'} ({r['ours_total_s']:.3f} s)")
    return "\n".join(lines)
