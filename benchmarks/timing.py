"""Timing helpers shared by the benchmarks: one warm-up call, then timed repeats; the fitted
exponent of a growth table."""

import statistics
import time

import numpy as np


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


def median_wall_cpu(fn, repeats: int, *, warm_up: bool = True) -> tuple[float, float]:
    """Median wall time and median CPU time of this process (``time.process_time``) of
    ``fn()`` over the same ``repeats`` calls, after one call not counted (``warm_up``). On a
    machine shared with other jobs the CPU time of a one-thread call moves far less than
    its wall time."""
    if warm_up:
        fn()
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu)


def fitted_exponent(ns, ts) -> float:
    """Exponent k of ``t = c N^k`` (least squares on the logs)."""
    return float(np.polyfit(np.log(ns), np.log(ts), 1)[0])
