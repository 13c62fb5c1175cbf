"""Run the registered benchmarks, print each one's table and save its numbers as JSON.

Usage, from the repository root::

    .venv/bin/python benchmarks/run.py            # every benchmark
    .venv/bin/python benchmarks/run.py ordering   # only the named ones

Every benchmark runs on one thread: the BLAS, OpenMP and numba thread counts are set to 1
below, before anything imports NumPy. Results go to ``benchmarks/results/<name>.json``.

A benchmark is a module in this folder with ``NAME`` (str), ``run() -> dict`` and
``table(result: dict) -> str``; a result holding ``"skipped"`` (the reason) measured
nothing. To add one, write the module and append its module name to ``BENCHMARKS``.
"""

import os

# One core: must come before the first import of numpy (here or in a benchmark module).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import importlib  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"

#: Module names of the benchmarks, run in this order.
BENCHMARKS = ["bench_ordering", "bench_extract", "bench_extract_growth", "bench_warp", "bench_morph", "bench_refine", "bench_inpaint", "bench_frame", "bench_model", "bench_motion", "bench_terrain", "bench_scale", "bench_start"]


def _load(module_name: str):
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    return importlib.import_module(module_name)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    modules = [_load(m) for m in BENCHMARKS]
    known = {m.NAME: m for m in modules}
    unknown = [a for a in argv if a not in known]
    if unknown:
        print(f"unknown benchmark(s): {', '.join(unknown)}; expected some of: {', '.join(known)}",
              file=sys.stderr)
        return 2
    chosen = [known[a] for a in argv] if argv else modules
    from zoopraxis.io import atomic_write_json

    for k, mod in enumerate(chosen):
        if k:
            print()
        result = mod.run()
        print(mod.table(result))
        if "skipped" in result:
            print(f"[{mod.NAME}] nothing was measured; {RESULTS / (mod.NAME + '.json')} left as it was.")
            continue
        path = atomic_write_json(RESULTS / f"{mod.NAME}.json", result)
        print(f"[{mod.NAME}] numbers written to {path.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
