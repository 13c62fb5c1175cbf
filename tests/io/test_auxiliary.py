"""read_auxiliary: the auxiliary-contours file read and its form checked, nothing built."""

import json
import re
import subprocess
import sys

import pytest

from zoopraxis.errors import InputFileError
from zoopraxis.io import read_auxiliary


def test_reads_the_files_form(tmp_path):
    doc = {"00": [{"label": "legs", "xy": [[40, 40], [60, 40.5]]}], "01": []}
    path = tmp_path / "aux.json"
    path.write_text(json.dumps(doc))
    assert read_auxiliary(path) == doc


@pytest.mark.parametrize("doc, where", [
    ([], "(the document)"),
    ({"00": {"label": "legs"}}, "00"),
    ({"00": [{"label": "legs"}]}, "00[0].xy"),
    ({"00": [{"label": "legs", "xy": [[1, 2]], "z": 1}]}, "00[0].z"),
    ({"00": [{"label": 3, "xy": [[1, 2], [3, 4]]}]}, "00[0].label"),
    ({"00": [{"label": "legs", "xy": [[1, 2]]}]}, "00[0].xy"),
    ({"00": [{"label": "legs", "xy": [[1, "2"], [3, 4]]}]}, "00[0].xy[0][1]"),
])
def test_errors_name_the_file_and_the_entry(tmp_path, doc, where):
    path = tmp_path / "aux.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(InputFileError, match=re.escape(f"aux.json: {where}: ")):
        read_auxiliary(path)


def test_missing_and_broken_files(tmp_path):
    with pytest.raises(InputFileError, match="no such file"):
        read_auxiliary(tmp_path / "none.json")
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(InputFileError, match="not valid JSON"):
        read_auxiliary(tmp_path / "bad.json")


def test_io_imports_no_algorithm_package():
    """io sits below the algorithm packages: importing it loads none of them (only errors and
    progress, the two small modules every layer shares)."""
    code = ("import sys, zoopraxis.io; print(sorted(m for m in sys.modules if m.startswith('zoopraxis.') "
            "and m.split('.')[1] not in ('io', 'errors', 'progress')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
