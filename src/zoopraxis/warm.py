"""``python -m zoopraxis.warm``: compile every numba kernel once, so that no command compiles.

numba compiles a kernel on its first call and keeps the machine code in its cache (``cache=True``:
``__pycache__`` beside the source). On a fresh install that first call costs seconds (8.5 s for
the demo's kernels on this machine), and it falls on whichever command a user happens to run
first. ``make setup`` therefore runs this module once after installing: it calls every kernel of
:data:`KERNEL_MODULES` with arguments of the types the library passes (through the library's own
functions where it can), and imports ``pymatting``, whose kernels have explicit signatures and
compile at import. A later process loads them all from the cache (:func:`compiled_in_process`
says whether anything was compiled instead).

Run again after editing a kernel's source (numba's cache is keyed on the file): the command
prints each kernel, its signatures and whether it was loaded or compiled.
"""

from __future__ import annotations

import importlib
import sys
import time

#: The modules of ``zoopraxis`` that hold numba kernels (``tests/test_warm.py`` checks that
#: every module importing numba is listed here).
KERNEL_MODULES = ("zoopraxis.cycle._kernels", "zoopraxis.viz._raster", "zoopraxis.render._composite",
                  "zoopraxis.render._inpaint_kernels", "zoopraxis.warp._box_kernels")


def kernels() -> dict[str, object]:
    """Every numba dispatcher of :data:`KERNEL_MODULES`, by ``module.name``."""
    from numba.core.registry import CPUDispatcher

    found = {}
    for name in KERNEL_MODULES:
        module = importlib.import_module(name)
        for attr, value in vars(module).items():
            if isinstance(value, CPUDispatcher):
                found[f"{name}.{attr}"] = value
    return found


def library_kernels() -> dict[str, object]:
    """The numba dispatchers of the libraries we call that this process has imported
    (pymatting's), by ``module.name``; none are imported here."""
    from numba.core.registry import CPUDispatcher

    found = {}
    for name, module in list(sys.modules.items()):
        if name == "pymatting" or name.startswith("pymatting."):
            for attr, value in list(vars(module).items()):
                if isinstance(value, CPUDispatcher):
                    found[f"{value.py_func.__module__}.{value.py_func.__name__}"] = value
    return found


def compiled_in_process() -> dict[str, list[str]]:
    """The kernels this process compiled instead of loading from the cache (ours, and
    pymatting's when it was imported), with the signatures; empty when every kernel
    called or imported so far came from the cache."""
    return {name: [str(sig) for sig in d.stats.cache_misses]
            for name, d in {**kernels(), **library_kernels()}.items() if d.stats.cache_misses}


def _cycle() -> None:
    """The motion-path kernels, through the searches that call them: annealing (with its
    polish) and the exact search, open and closed, on a small distance matrix."""
    import numpy as np

    from zoopraxis.cycle._kernels import path_energy_kernel
    from zoopraxis.cycle._search import AnnealSchedule, anneal_path, exact_path

    rng = np.random.default_rng(0)
    xy = rng.random((6, 2))
    d = np.linalg.norm(xy[:, None] - xy[None], axis=-1)
    short = AnnealSchedule(k=5, limit=0.5, restarts=1)  # a few proposals: the types are what count
    for closed in (False, True):
        anneal_path(d, 0, 5, closed=closed, schedule=short, seed=0)
        exact_path(d, 0, 5, closed=closed)
        path_energy_kernel(np.ascontiguousarray(d / d.max()), np.arange(4, dtype=np.int64), closed, 2.5, 0.5)


def _raster() -> None:
    """The previews' rasteriser, with the argument types of ``viz._model_plot``."""
    import numpy as np

    from zoopraxis.viz._raster import rasterise

    px = np.array([1.0, 7.0, 2.0])
    rasterise(px, px[::-1].copy(), np.zeros(3), np.ones((3, 3)), np.array([[0, 1, 2]], np.int64), 8, 8)


def _composite() -> None:
    """The renderer's one-pass compositing, with the frame's and the sprite's types."""
    import numpy as np

    from zoopraxis.render._composite import over

    over(np.zeros((2, 2, 3), np.float32), np.zeros((1, 1, 4), np.float32), (0, 0), 1.0)


def _inpaint() -> None:
    """The exemplar inpainting's fill loop, through :func:`zoopraxis.render.inpaint` on a
    picture of two pyramid levels (the coarse one's global search, the fine one's guided
    search against the coarse fill)."""
    import numpy as np

    from zoopraxis.render import inpaint

    rgb = np.random.default_rng(0).random((64, 64, 3)).astype(np.float32)
    hole = np.zeros((64, 64), bool)
    hole[24:36, 20:40] = True
    inpaint(rgb, hole, patch=3, coarse_pixels=1000)


def _box_kernels() -> None:
    """The box warps' loops, through the functions that call them, with the types of a
    morph and a frame: ``uint8`` snapshots, float32 in-betweens (whole and cut), float32
    node grids (one map's two columns of the spline's values)."""
    import numpy as np

    from zoopraxis.warp._box import reach_box, visible_box

    pic = np.zeros((4, 4, 4), np.uint8)
    pic[1, 2, 3] = 255
    for p in (pic, pic.astype(np.float32), pic.astype(np.float32)[1:, 1:]):
        visible_box(p)
    nodes = np.zeros((3, 3, 4), np.float32)
    reach_box([nodes[..., 0:2], nodes[..., 2:4]], [(0, 0, 2, 2), (0, 0, 2, 2)], (8, 8), 4)


def _pymatting() -> None:
    """pymatting's kernels (the edge matte's): explicit signatures, compiled (or loaded) at import."""
    import pymatting  # noqa: F401


WARMERS = {"zoopraxis.cycle._kernels": _cycle, "zoopraxis.viz._raster": _raster, "zoopraxis.render._composite": _composite,
           "zoopraxis.render._inpaint_kernels": _inpaint, "zoopraxis.warp._box_kernels": _box_kernels}


def warm(out=None) -> dict[str, list[str]]:
    """Call every kernel once (compiling it into numba's cache when it is not there) and
    import pymatting; write a line per kernel to ``out`` when given.

    Returns
    -------
    dict
        ``{kernel: [signatures compiled in this call]}`` for the kernels that were compiled.
    """
    start = time.perf_counter()
    for module in KERNEL_MODULES:
        WARMERS[module]()
    _pymatting()
    compiled = compiled_in_process()
    if out is not None:
        for name, d in sorted(kernels().items()):
            sigs = ", ".join(str(s) for s in d.signatures) or "not called (compiled inside its callers)"
            how = "compiled" if name in compiled else "cached"
            print(f"{how:9} {name}: {sigs}", file=out)
        print(f"warm: {len(kernels())} kernels and pymatting in {time.perf_counter() - start:.1f} s "
              f"({len(compiled)} compiled now)", file=out)
    return compiled


if __name__ == "__main__":  # pragma: no cover - exercised by tests/test_warm.py in a subprocess
    warm(sys.stdout)
