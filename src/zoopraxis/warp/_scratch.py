"""Reusable work arrays, one set a thread.

A fresh large array costs a page fault for every 4 KiB the first time it is written (about
2.5 us each on this machine: 0.3 ms for a 0.5 MB temporary), and the allocator hands a
freed one back to the system once several are freed together. The hot loops of a preview
frame keep their temporaries here instead, by name, and write them with ``out=`` / ``dst=``.
"""

from __future__ import annotations

import math
import threading

import numpy as np

_local = threading.local()


def scratch(name: str, shape: tuple[int, ...], dtype=np.float32) -> np.ndarray:
    """A C-contiguous work array of ``shape`` and ``dtype`` kept for this thread under
    ``name`` (grown when too small, never shrunk): its contents are undefined, and the next
    call with the same name in the same thread returns the same memory.

    Parameters
    ----------
    name : str
        Which work array (each caller uses its own names).
    shape : tuple of int
        Its shape.
    dtype : dtype
        Its dtype.

    Returns
    -------
    ndarray
        A view of the kept buffer.
    """
    try:
        pool = _local.pool
    except AttributeError:
        pool = _local.pool = {}
    dtype = np.dtype(dtype)
    count = math.prod(shape)
    buf = pool.get((name, dtype))
    if buf is None or buf.size < count:
        buf = pool[name, dtype] = np.empty(max(count, 1), dtype)
    return buf[:count].reshape(shape)
