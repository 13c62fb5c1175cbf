"""Running many independent tasks on dask.distributed, or one after another.

zoopraxis does not schedule work itself: with ``--workers N`` it starts a ``LocalCluster`` of
N single-threaded processes on this machine, with ``--scheduler ADDRESS`` it joins a Dask
cluster that is already running (``tcp://host:8786``, or a scheduler file written by
``dask scheduler --scheduler-file``), and with neither it runs today's serial path in this
process. Dask is an optional extra (``pip install 'zoopraxis[dask]'``): nothing here imports
it until a cluster is asked for.

The tasks' results come back in the order of their inputs whatever order they finish in, so
a run on a cluster writes the same bytes as the serial run.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from zoopraxis.errors import ConfigError
from zoopraxis.progress import Progress, notify

#: Seconds to wait for a scheduler named by ``--scheduler`` before giving up.
CONNECT_TIMEOUT = 10.0
#: ``--workers`` may ask for at most this many local processes per core.
MAX_WORKERS_PER_CORE = 4


def _dask():
    try:
        import distributed
    except ImportError:
        raise ConfigError("--workers/--scheduler: needs dask.distributed, which is not installed "
                          "(pip install 'zoopraxis[dask]')") from None
    return distributed


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None) -> Iterator[object | None]:
    """A dask.distributed ``Client`` for the block, or None for the serial path.

    Parameters
    ----------
    scheduler : str or None
        The address of a running scheduler (``tcp://10.0.0.5:8786``) or the path of its
        scheduler file; the cluster is left running afterwards.
    workers : int or None
        Start a ``LocalCluster`` of this many processes, one thread each, for the block (at
        most :data:`MAX_WORKERS_PER_CORE` a core). Not together with ``scheduler``.

    Yields
    ------
    distributed.Client or None
        None when neither is given.

    Raises
    ------
    ConfigError
        Both given, ``workers`` below 1 or too many, dask not installed, or no scheduler answering at
        ``scheduler`` within :data:`CONNECT_TIMEOUT` seconds.
    """
    if scheduler is not None and workers is not None:
        raise ConfigError(f"--scheduler {scheduler} and --workers {workers}: give one of them (a cluster to join, "
                          "or how many local processes to start)")
    if scheduler is None and workers is None:
        yield None
        return
    distributed = _dask()
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ConfigError(f"--workers: expected a number of processes >= 1, got {workers!r}")
        most = MAX_WORKERS_PER_CORE * (os.cpu_count() or 1)
        if workers > most:
            raise ConfigError(f"--workers: {workers} processes on this machine's {os.cpu_count()} cores is more than "
                              f"{MAX_WORKERS_PER_CORE} a core ({most}); for more, give --scheduler a cluster")
        import logging

        import dask

        # Dask's nanny sets MALLOC_TRIM_THRESHOLD_ for its workers, which turns off glibc's
        # dynamic mmap threshold: every large temporary array is then mapped and unmapped
        # (the batch of two demo projects spent 16 s of system time instead of 1.4 s). One
        # thread per process for the numerical libraries, as Dask does; and no statistical
        # profiler sampling the task's stack every 10 ms.
        environ = {key: 1 for key in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
        with dask.config.set({"distributed.nanny.pre-spawn-environ": environ,
                              "distributed.worker.profile.enabled": False}):
            cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                               dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
        try:
            with distributed.Client(cluster) as client:
                yield client
        finally:
            cluster.close()
        return
    text = str(scheduler).strip()
    if not text or "\n" in text:
        raise ConfigError(f"--scheduler: expected an address such as tcp://host:8786 or a scheduler file, got {scheduler!r}")
    kwargs = {"scheduler_file": text} if Path(text).is_file() else {"address": text}
    try:
        client = distributed.Client(timeout=CONNECT_TIMEOUT, **kwargs)
    except (OSError, TimeoutError, ValueError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ConfigError(f"--scheduler {text}: no Dask scheduler answered ({reason})") from None
    try:
        yield client
    finally:
        client.close()


def map_ordered(fn: Callable, items: Sequence, *, client=None, progress: Progress | None = None,
                describe: Callable[[object, object], str] | None = None, broadcast: Iterable = ()) -> list:
    """``[fn(*broadcast, item) for item in items]``, as tasks on ``client`` when there is one.

    Parameters
    ----------
    fn : callable
        A module-level function (it is pickled to the workers); it is called with the
        ``broadcast`` objects first, then one item.
    items : sequence
        One task each.
    client : distributed.Client or None, keyword-only
        None: one after another in this process.
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` as each task finishes (in the order they finish).
    describe : callable or None, keyword-only
        ``describe(item, result) -> str``, the progress message (default ``""``).
    broadcast : iterable, keyword-only
        Objects every task needs (a prepared scene): sent to each worker once
        (``client.scatter(..., broadcast=True)``), not once per task.

    Returns
    -------
    list
        The results, in the order of ``items``.

    Raises
    ------
    Exception
        What a task raised (the first one to fail), re-raised here.
    """
    items = list(items)
    shared = list(broadcast)
    total = len(items)
    results: list = [None] * total
    if client is None:
        for k, item in enumerate(items):
            results[k] = fn(*shared, item)
            notify(progress, k + 1, total, describe(item, results[k]) if describe else "")
        return results
    distributed = _dask()
    scattered = [client.scatter(obj, broadcast=True, hash=False) for obj in shared]
    futures = [client.submit(fn, *scattered, item, pure=False) for item in items]
    index = {f.key: k for k, f in enumerate(futures)}
    try:
        for done, future in enumerate(distributed.as_completed(futures), 1):
            k = index[future.key]
            results[k] = future.result()
            notify(progress, done, total, describe(items[k], results[k]) if describe else "")
    finally:
        for f in futures:
            f.cancel()
        for s in scattered:
            s.release()
    return results
