"""What a command imports before it answers (issue 19): ``--help`` nothing numerical,
``order`` none of SciPy's heavy subpackages nor the other stages."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

import zoopraxis

SRC = Path(zoopraxis.__file__).resolve().parents[1]

_RUN = r"""
import json, sys
from zoopraxis.cli.main import main
rc = main(sys.argv[2:])
print(json.dumps({"rc": rc, "loaded": sorted(m for m in json.loads(sys.argv[1]) if m in sys.modules)}))
"""


def _loaded(argv: list[str], watch: list[str]) -> dict:
    out = subprocess.run([sys.executable, "-c", _RUN, json.dumps(watch), *argv], capture_output=True, text=True,
                         timeout=300, env={**os.environ, "PYTHONPATH": str(SRC)})
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_help_imports_nothing_numerical():
    watch = ["numpy", "scipy", "cv2", "numba", "PIL", "zoopraxis.io", "zoopraxis.cycle", "zoopraxis.shape"]
    for argv in (["--help"], ["order", "--help"], ["demo", "--help"]):
        assert _loaded(argv, watch) == {"rc": 0, "loaded": []}, argv


def test_order_imports_only_what_ordering_needs(tmp_path):
    rr, cc = np.mgrid[:60, :80]
    (tmp_path / "masks").mkdir()
    for k in range(5):
        m = ((cc - 40) / (12 + 3 * k)) ** 2 + ((rr - 30) / (22 - 2 * k)) ** 2 <= 1
        Image.fromarray(m.astype(np.uint8) * 255).save(tmp_path / "masks" / f"{k:02d}.png")
    watch = ["scipy.ndimage", "scipy.optimize", "scipy.spatial", "scipy.sparse.csgraph", "scipy.interpolate",
             "imageio", "pymatting", "zoopraxis.io._animation", "zoopraxis.extract", "zoopraxis.render",
             "zoopraxis.warp", "zoopraxis.refine", "zoopraxis.cycle", "zoopraxis.shape"]
    got = _loaded(["order", str(tmp_path), "--json", str(tmp_path / "motion.json")], watch)
    # what it does need is there (the check sees imports), the rest is not
    assert got == {"rc": 0, "loaded": ["zoopraxis.cycle", "zoopraxis.shape"]}
    assert len(json.loads((tmp_path / "motion.json").read_text())["order"]) >= 3


def test_order_of_a_missing_folder_answers_without_numba(tmp_path):
    # numba comes with the first search, so a wrong path is answered without importing it
    code = ("import json, sys\nfrom zoopraxis.cli.main import main\nrc = main(sys.argv[1:])\n"
            "print(json.dumps({'rc': rc, 'numba': 'numba' in sys.modules}))")
    out = subprocess.run([sys.executable, "-c", code, "order", str(tmp_path / "missing")], capture_output=True,
                         text=True, timeout=300, env={**os.environ, "PYTHONPATH": str(SRC)})
    assert json.loads(out.stdout.strip().splitlines()[-1]) == {"rc": 2, "numba": False}
    assert "not a folder" in out.stderr and len(out.stderr.strip().splitlines()) == 1
