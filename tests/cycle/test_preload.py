"""Loading the annealing kernels in a background thread (issue 19): ``import zoopraxis.cycle``
leaves numba alone, the thread loads what the ordering calls, and nothing it does moves a result."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import zoopraxis
from zoopraxis.cycle import _preload, preload_kernels

SRC = Path(zoopraxis.__file__).resolve().parents[1]

_ORDER = r"""
import json, sys
import numpy as np
from zoopraxis.cycle import OrderConfig, order_snapshots, preload_kernels
from zoopraxis.cycle._kernels import anneal_kernel, polish_kernel
mode = sys.argv[1]
rng = np.random.default_rng(7)
x = rng.random((14, 3))
d = np.linalg.norm(x[:, None] - x[None], axis=2)
before = None
if mode == "joined":  # the kernels loaded first: the ordering's call must find what it needs
    preload_kernels().join()
    before = [str(s) for k in (anneal_kernel, polish_kernel) for s in k.signatures]
elif mode == "racing":  # the ordering's first call while the thread is still loading
    preload_kernels()
r = order_snapshots(d, config=OrderConfig(cycle="full"), seed=3)
after = [str(s) for k in (anneal_kernel, polish_kernel) for s in k.signatures]
print(json.dumps({"motion": r.to_json(), "before": before, "after": after,
                  "loaded": "numba" in sys.modules}))
"""


def _run(code: str, *args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "PYTHONPATH": str(SRC)})
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_importing_cycle_leaves_numba_alone():
    got = _run("import json, sys\nimport zoopraxis.cycle\nprint(json.dumps('numba' in sys.modules))")
    assert got is False


def test_preloaded_kernels_are_the_ones_ordering_calls():
    got = _run(_ORDER, "joined")
    assert got["before"], "the thread loaded no kernel"
    assert got["after"] == got["before"]  # the ordering needed no signature the thread had not loaded


def test_preloading_leaves_the_result_alone():
    alone, joined, racing = (_run(_ORDER, mode) for mode in ("alone", "joined", "racing"))
    assert alone["motion"] == joined["motion"] == racing["motion"]
    assert len(alone["motion"]["order"]) >= 3


def test_one_thread_and_a_failure_kept_for_the_ordering(monkeypatch):
    import zoopraxis.cycle._search as search

    def broken(*args, **kwargs):
        raise RuntimeError("no kernels here")

    monkeypatch.setattr(_preload, "_thread", None)
    monkeypatch.setattr(_preload, "failure", None)
    monkeypatch.setattr(search, "anneal_path", broken)
    thread = preload_kernels()
    assert preload_kernels() is thread  # started once
    thread.join(timeout=60)
    assert not thread.is_alive()
    assert isinstance(_preload.failure, RuntimeError) and "no kernels" in str(_preload.failure)
