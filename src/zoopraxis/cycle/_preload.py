"""Loading the motion-path kernels in a background thread while a command does other work.

numba's import and the first call of a kernel, even one already in numba's cache, cost about
0.75 s on this machine (the CPU target's registries, SciPy's BLAS that numba checks, the
cached machine code linked in), before any annealing. ``zoopraxis order`` spends about as long
reading the masks and computing their shape contexts and Eq. 1 distances, mostly in OpenCV and
NumPy, which let go of the GIL; :func:`preload_kernels` does numba's part meanwhile on the other
core. The kernels are loaded by calling :func:`~zoopraxis.cycle.anneal_path` on a tiny graph,
with arguments of the types the ordering passes, so the ordering's own call finds them loaded
(a kernel called while the thread is still loading it waits for numba's compiler lock).
Nothing the thread does changes a result: every kernel call seeds its own random stream.
"""

from __future__ import annotations

import threading

_lock = threading.Lock()
_thread: threading.Thread | None = None
#: What went wrong in the thread, if anything (the ordering's own call then meets it again
#: and reports it the usual way).
failure: BaseException | None = None


def _load() -> None:
    global failure
    try:
        import numpy as np

        from zoopraxis.cycle._search import AnnealSchedule, anneal_path

        xy = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
        anneal_path(d, 0, 2, closed=False, schedule=AnnealSchedule(k=1, limit=0.5, restarts=1), seed=0)
    except BaseException as exc:  # noqa: BLE001 (kept for the ordering's own call to meet)
        failure = exc


def preload_kernels() -> threading.Thread:
    """Start importing numba and loading the annealing kernels in a background thread.

    Call it first thing in a command that will order snapshots; the work it starts would
    otherwise fall on the ordering's first kernel call. It is not a daemon thread, so the
    process does not end while numba is half set up. Calling it again returns the same thread.

    Returns
    -------
    threading.Thread
        The (started) thread; ``join()`` it to wait for the kernels.
    """
    global _thread
    with _lock:
        if _thread is None:
            _thread = threading.Thread(target=_load, name="zoopraxis-preload-kernels")
            _thread.start()
        return _thread
