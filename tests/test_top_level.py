"""The top-level names: each the same object as in its package, imported only when used."""

import doctest
import subprocess
import sys

import pytest

import zoopraxis


@pytest.mark.parametrize("name", sorted(zoopraxis._EXPORTS))
def test_each_name_is_its_packages_own(name):
    import importlib

    assert getattr(zoopraxis, name) is getattr(importlib.import_module(zoopraxis._EXPORTS[name]), name)
    assert name in dir(zoopraxis) and name in zoopraxis.__all__


def test_unknown_names_are_attribute_errors():
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        zoopraxis.nope  # noqa: B018


def test_import_is_light():
    """``import zoopraxis`` loads none of the heavy dependencies (OpenCV, SciPy, numba)."""
    code = "import sys, zoopraxis; print(sorted(m for m in ('cv2', 'scipy', 'numba', 'zoopraxis.project') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_docstring_example_runs():
    result = doctest.testmod(zoopraxis)
    assert result.attempted >= 2 and result.failed == 0


def test_python_dash_m_runs_the_command():
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "zoopraxis", "synth", "eel", "--from", "x", "--out", "y.glb"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and run.stderr.strip() == \
        "zoopraxis: kind: expected one of snake, water-snake, lizard, quadruped, got 'eel'"
