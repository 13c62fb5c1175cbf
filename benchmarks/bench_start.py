"""A command answers at once (issue 19): whole processes, as a user meets them, one thread.

Measured, each beside its reference in this run:

- ``zoopraxis order`` of N DAVIS masks (N = 10, 30, 100, 300), the whole process (start,
  imports, reading, ordering, writing ``motion.json``), median of a loop of runs (hyperfine is
  not installed: a loop of ``subprocess.run``), wall and CPU (user + system) seconds;
  references: the inference alone (contours + shape contexts + distances +
  ``order_snapshots``) on the same masks in this process, and a process that only imports
  NumPy (the floor any command pays); on a loaded machine the CPU seconds say more than
  the wall seconds;
- ``zoopraxis --help``, whole process;
- the first kernel call in a fresh process after ``python -m zoopraxis.warm`` (``make setup``),
  with what numba compiled there (nothing, when the warm-up covered it); reference: the same
  first call with an empty numba cache (the compile a user would wait for without it);
- ``zoopraxis demo`` after set-up, the whole process, once, with what it compiled;
  reference: the issue's 30-36 s before this work (a figure, not remeasured) and its 20 s goal.

The growth table fits ``t = c N^k`` by least squares on log t, log N (whole process and
inference). Speed is reported, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from timing import fitted_exponent  # noqa: E402

NAME = "start"
REPO = Path(__file__).resolve().parents[1]
DAVIS = REPO.parent / "shared" / "data" / "davis"
#: Sequences the masks are taken from, in this order (camel alone up to 80).
SEQUENCES = ("camel", "elephant", "goat", "bear")
SIZES = (10, 30, 100, 300)
REPEATS = {10: 5, 30: 5, 100: 3, 300: 1}
TARGETS = {30: 1.0, 100: 2.5}  # issue 19, whole process
DEMO_TARGET_S = 20.0
DEMO_BEFORE_S = "30-36"  # issue 19, this machine, before this work
FLOOR_LABEL = 'ref: python -c "import numpy"'

_FIRST_CALL = r"""
import json, time
t = time.perf_counter()
import numpy as np
from zoopraxis.cycle import OrderConfig, order_snapshots
from zoopraxis.warm import compiled_in_process
rng = np.random.default_rng(0)
x = rng.random((30, 2))
d = np.hypot(*(x[:, None] - x[None]).transpose(2, 0, 1))
imported = time.perf_counter() - t
t = time.perf_counter(); order_snapshots(d, config=OrderConfig(cycle="full"), seed=0)
first = time.perf_counter() - t
t = time.perf_counter(); order_snapshots(d, config=OrderConfig(cycle="full"), seed=0)
print(json.dumps({"imports_s": imported, "first_s": first, "second_s": time.perf_counter() - t,
                  "compiled": compiled_in_process()}))
"""

_DEMO = r"""
import json, sys, time
t = time.perf_counter()
from zoopraxis.cli.main import main
rc = main(["demo", "--out", sys.argv[1]])
from zoopraxis.warm import compiled_in_process
print(json.dumps({"rc": rc, "s": time.perf_counter() - t, "compiled": compiled_in_process()}))
"""


def _env(**extra) -> dict:
    return {**os.environ, "PYTHONPATH": str(REPO / "src"), **extra}


def _children_cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _process_runs(argv: list[str], repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU (user + system) seconds of ``repeats`` whole processes, after one not
    counted (the page cache) unless only one is asked for."""
    walls, cpus = [], []
    for k in range(repeats + (repeats > 1)):
        c0, t0 = _children_cpu_s(), time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, env=_env(), timeout=900)
        if k or repeats == 1:
            walls.append(time.perf_counter() - t0)
            cpus.append(_children_cpu_s() - c0)
    return walls, cpus


def _process_s(argv: list[str], repeats: int) -> list[float]:
    """Wall seconds of ``repeats`` whole processes (see :func:`_process_runs`)."""
    return _process_runs(argv, repeats)[0]


def _child(code: str, *args, **env) -> dict:
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=900,
                         env=_env(**env), check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _mask_files(n: int) -> list[Path]:
    files = [p for s in SEQUENCES for p in sorted((DAVIS / s / "masks").glob("*.png"))]
    return files[:n]


def _inference_s(files: list[Path], repeats: int) -> float:
    """Median seconds of the inference alone on these masks, in this process (warmed up
    when repeated)."""
    from zoopraxis.cycle import OrderConfig, order_snapshots
    from zoopraxis.io import read_mask
    from zoopraxis.shape import describe_silhouettes, distance_matrix

    masks = {f"{p.parent.parent.name}-{p.stem}": read_mask(p) for p in files}

    def once():
        descs, _ = describe_silhouettes(masks, n_points=100)
        order_snapshots(distance_matrix(list(descs.values())), list(descs), config=OrderConfig(), seed=0)

    if repeats > 1:
        once()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        once()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs)


def run() -> dict:
    """Time the processes and their references; return every number (seconds)."""
    if len(_mask_files(max(SIZES))) < max(SIZES):
        return {"skipped": f"shared data not found: the benchmark needs {max(SIZES)} DAVIS masks of "
                           f"{', '.join(SEQUENCES)} under {DAVIS}"}
    import cv2

    cv2.setNumThreads(1)
    load = os.getloadavg()
    py = sys.executable
    floor = _process_s([py, "-c", "import numpy"], 5)
    help_ = _process_s([py, "-m", "zoopraxis", "--help"], 5)
    order = {}
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            folder = Path(tmp) / f"n{n}"
            (folder / "masks").mkdir(parents=True)
            files = _mask_files(n)
            for p in files:  # ids unique across sequences
                (folder / "masks" / f"{p.parent.parent.name}-{p.stem}.png").symlink_to(p)
            argv = [py, "-m", "zoopraxis", "order", str(folder), "--json", str(folder / "m.json")]
            walls, cpus = _process_runs(argv, REPEATS[n])
            order[n] = {"process_s": statistics.median(walls), "runs_s": [round(t, 3) for t in walls],
                        "cpu_s": statistics.median(cpus), "inference_s": _inference_s(files, REPEATS[n])}
        with tempfile.TemporaryDirectory() as cache:
            cold = _child(_FIRST_CALL, NUMBA_CACHE_DIR=cache)
        warm = _child(_FIRST_CALL)
        demo = _child(_DEMO, str(Path(tmp) / "demo"))
    ns = list(SIZES)
    return {
        "benchmark": NAME,
        "load_before": [round(x, 2) for x in load],
        "load_after": [round(x, 2) for x in os.getloadavg()],
        "how": "a loop of subprocess.run, median; one run first not counted (hyperfine is not installed)",
        "floor_import_numpy_s": statistics.median(floor),
        "help_s": statistics.median(help_),
        "order": {str(n): v for n, v in order.items()},
        "exponent": {"process": fitted_exponent(ns, [order[n]["process_s"] for n in ns]),
                     "inference": fitted_exponent(ns, [order[n]["inference_s"] for n in ns])},
        "targets": {str(n): {"seconds": t, "met": bool(order[n]["process_s"] <= t)} for n, t in TARGETS.items()},
        "first_call": {"after_warm": warm, "empty_cache": cold},
        "demo": {**demo, "target_s": DEMO_TARGET_S, "met": bool(demo["s"] <= DEMO_TARGET_S),
                 "before_s": DEMO_BEFORE_S},
    }


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"start benchmark SKIPPED, nothing measured: {r['skipped']}"
    lines = [
        "Whole processes, one thread (" + r["how"] + ")",
        f"load average before {r['load_before']}, after {r['load_after']}",
        "",
        f"{'':<36}{'process s':>10}{'CPU s':>8}{'inference s':>13}{'process - inference':>21}",
        f"{FLOOR_LABEL:<36}{r['floor_import_numpy_s']:>10.3f}",
        f"{'zoopraxis --help':<36}{r['help_s']:>10.3f}",
    ]
    for n, v in r["order"].items():
        lines.append(f"{'zoopraxis order, N = ' + n:<36}{v['process_s']:>10.3f}{v.get('cpu_s', float('nan')):>8.3f}"
                     f"{v['inference_s']:>13.3f}{v['process_s'] - v['inference_s']:>21.3f}")
    e = r["exponent"]
    lines.append(f"fitted t ~ N^k: process k = {e['process']:.2f}, inference k = {e['inference']:.2f}")
    for n, t in r["targets"].items():
        lines.append(f"target: order of {n} <= {t['seconds']} s: {'MET' if t['met'] else 'NOT MET'} "
                     f"({r['order'][n]['process_s']:.2f} s)")
    fw, fc = r["first_call"]["after_warm"], r["first_call"]["empty_cache"]
    lines += [
        "",
        f"first order_snapshots in a fresh process: after warm-up {fw['first_s']:.3f} s "
        f"(second {fw['second_s']:.3f} s; compiled: {sorted(fw['compiled']) or 'nothing'})",
        f"  ref: empty numba cache {fc['first_s']:.3f} s (second {fc['second_s']:.3f} s; "
        f"compiled {len(fc['compiled'])} kernels)",
    ]
    d = r["demo"]
    lines.append(f"zoopraxis demo after set-up: {d['s']:.1f} s (before: {d['before_s']} s; target {d['target_s']:.0f} s: "
                 f"{'MET' if d['met'] else 'NOT MET'}); compiled: {sorted(d['compiled']) or 'nothing'}")
    return "\n".join(lines)
