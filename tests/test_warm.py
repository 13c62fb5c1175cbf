"""``python -m zoopraxis.warm`` (run by ``make setup``): after it, a fresh process compiles nothing."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import zoopraxis
from zoopraxis.warm import KERNEL_MODULES

SRC = Path(zoopraxis.__file__).resolve().parent
REPO = SRC.parents[1]

# A user's first calls in a fresh process: ordering (annealing, polish; half and full cycle),
# the exact search, a model preview (the rasteriser), pymatting's import; then what numba
# compiled instead of loading from its cache.
_FIRST_USE = r"""
import json
import numpy as np
from zoopraxis.project.order import order_masks
from zoopraxis.cycle import exact_path
from zoopraxis.viz._raster import rasterise
from zoopraxis.warm import compiled_in_process, kernels

rr, cc = np.mgrid[:60, :80]
masks = {f"m{k}": ((cc - 40) / (12 + 2 * k)) ** 2 + ((rr - 30) / (20 - k)) ** 2 <= 1 for k in range(6)}
for cycle in ("half", "full"):
    order_masks(masks, cycle=cycle, seed=0)
d = np.abs(np.subtract.outer(np.arange(5.0), np.arange(5.0)))
exact_path(d, 0, 4, closed=False)
p = np.linspace(0.0, 8.0, 3)  # the argument types of viz._model_plot._render
rasterise(p, p[::-1].copy(), np.zeros(3), np.ones((3, 3)), np.array([[0, 1, 2]], np.int64), 8, 8)
import pymatting
print(json.dumps({"compiled": compiled_in_process(),
                  "called": sorted(n for n, k in kernels().items() if k.signatures)}))
"""


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                          env={**os.environ, "PYTHONPATH": str(SRC.parent)})


def test_every_module_with_numba_kernels_is_warmed():
    uses = {".".join(p.relative_to(SRC.parent).with_suffix("").parts) for p in SRC.rglob("*.py")
            if re.search(r"^\s*@(numba\.)?(njit|jit|vectorize|guvectorize|cfunc)\b", p.read_text(), re.M)}
    assert uses == set(KERNEL_MODULES)
    # make setup re-warms when one of them changes: each is a prerequisite of the warm stamp
    rule = next(line for line in (REPO / "Makefile").read_text().splitlines() if line.startswith("$(WARM):"))
    for name in KERNEL_MODULES:
        assert "src/" + name.replace(".", "/") + ".py" in rule


def test_after_warming_a_fresh_process_compiles_nothing():
    warm = _run("import sys; from zoopraxis.warm import warm; warm(sys.stdout)")
    assert warm.returncode == 0, warm.stderr
    assert re.search(r"warm: \d+ kernels and pymatting", warm.stdout)
    first = _run(_FIRST_USE)
    assert first.returncode == 0, first.stderr
    report = json.loads(first.stdout.strip().splitlines()[-1])
    assert report["compiled"] == {}
    # the calls above did reach the kernels (a check that called none would pass vacuously)
    assert {"zoopraxis.cycle._kernels.anneal_kernel", "zoopraxis.cycle._kernels.polish_kernel",
            "zoopraxis.cycle._kernels.exact_kernel", "zoopraxis.viz._raster.rasterise"} <= set(report["called"])


def test_compiled_in_process_sees_a_compile(tmp_path):
    """The check above could not fail if ``compiled_in_process`` never saw a compile: with an
    empty cache folder the same first call is reported as compiled."""
    code = ("import os, json, numpy as np\n"
            "from zoopraxis.viz._raster import rasterise\n"
            "from zoopraxis.warm import compiled_in_process\n"
            "p = np.array([1.0, 7.0, 2.0])\n"
            "rasterise(p, p[::-1].copy(), np.zeros(3), np.ones((3, 3)), np.array([[0, 1, 2]], np.int64), 8, 8)\n"
            "print(json.dumps(compiled_in_process()))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                         env={**os.environ, "PYTHONPATH": str(SRC.parent),
                              "NUMBA_CACHE_DIR": str(tmp_path)})
    assert out.returncode == 0, out.stderr
    assert list(json.loads(out.stdout.strip().splitlines()[-1])) == ["zoopraxis.viz._raster.rasterise"]


def test_pymatting_kernels_are_seen(tmp_path):
    """pymatting's kernels compile at import: with an empty cache folder they are reported."""
    code = ("import json, pymatting\n"
            "from zoopraxis.warm import compiled_in_process, library_kernels\n"
            "print(json.dumps([len(library_kernels()), sorted(compiled_in_process())]))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900,
                         env={**os.environ, "PYTHONPATH": str(SRC.parent), "NUMBA_CACHE_DIR": str(tmp_path)})
    assert out.returncode == 0, out.stderr
    seen, compiled = json.loads(out.stdout.strip().splitlines()[-1])
    assert seen >= 5 and len(compiled) == seen
    assert any(name.startswith("pymatting.laplacian.cf_laplacian") for name in compiled)
