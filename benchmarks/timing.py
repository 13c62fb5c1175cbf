"""Timing helpers shared by the benchmarks: one warm-up call, then timed repeats."""

import statistics
import time


def run_times(fn, repeats: int) -> list[float]:
    """Wall times of ``repeats`` calls of ``fn()``, after one call not counted."""
    fn()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - t0)
    return runs


def median_seconds(fn, repeats: int) -> float:
    """Median wall time of ``fn()`` over ``repeats`` calls, after one call not counted."""
    return statistics.median(run_times(fn, repeats))
