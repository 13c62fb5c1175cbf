"""numba is imported by the first search, not by ``import zoopraxis.cycle`` (issue 19): a
command that only needs the package's types, baselines or energies does not pay for it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import zoopraxis

SRC = Path(zoopraxis.__file__).resolve().parents[1]

_CODE = r"""
import json, sys
import numpy as np
import zoopraxis.cycle as cycle
seen = {"import": "numba" in sys.modules}
d = np.abs(np.subtract.outer(np.arange(6.0), np.arange(6.0)))
cycle.tour_order(d, 0, 5, closed=False)
cycle.path_energy(d, [0, 2, 5], closed=False)
seen["baseline and energy"] = "numba" in sys.modules
r = cycle.anneal_path(d, 0, 5, closed=False, schedule=cycle.AnnealSchedule(k=20, restarts=2), seed=0)
seen["search"] = "numba" in sys.modules
seen["path"] = list(r.path)
print(json.dumps(seen))
"""


def test_numba_is_imported_by_the_first_search_only():
    out = subprocess.run([sys.executable, "-c", _CODE], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "PYTHONPATH": str(SRC)})
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got == {"import": False, "baseline and energy": False, "search": True, "path": [0, 1, 2, 3, 4, 5]}
