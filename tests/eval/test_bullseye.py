"""MPEG-7 bullseye retrieval on three classes (60 shapes) of the shared data set."""

from __future__ import annotations

import contextlib
import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA, need_folder

from zoopraxis.errors import InputFileError
from zoopraxis.eval.bullseye import bullseye_hits, evaluate_bullseye, format_bullseye

MPEG7 = DATA / "mpeg7"


@pytest.fixture(scope="module")
def mpeg7() -> Path:
    """The MPEG-7 folder: skipped without it on a user's machine, a failure in CI."""
    need_folder(MPEG7 / "shapes", "MPEG-7 shapes (../shared/data/mpeg7/shapes)")
    return MPEG7


#: Three of the hardest animal classes (bats and birds seen in every pose, beetles with
#: legs), so that the score says something: the first three classes (Bone, Comma, Glas)
#: score 100% with every variant.
SLICE = ("bat", "beetle", "bird")


@pytest.fixture(scope="module")
def slice_root(mpeg7, tmp_path_factory) -> Path:
    """An MPEG-7 folder holding the :data:`SLICE` classes and, after them, bottles."""
    root = tmp_path_factory.mktemp("mpeg7")
    (root / "shapes").mkdir()
    for cls in (*SLICE, "bottle"):
        for p in sorted((mpeg7 / "shapes").glob(f"{cls}-*.gif")):
            shutil.copy(p, root / "shapes" / p.name)
    return root


@pytest.fixture(scope="module")
def cli_run(slice_root, tmp_path_factory) -> tuple[dict, str, str]:
    """``zoopraxis eval bullseye ROOT --classes 3 --json FILE`` on :func:`slice_root`: the
    first three classes (the :data:`SLICE`); the report, stdout and stderr."""
    from zoopraxis.cli.main import main

    out = tmp_path_factory.mktemp("bullseye") / "bullseye.json"
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["eval", "bullseye", str(slice_root), "--classes", "3", "--json", str(out)])
    assert code == 0, stderr.getvalue()
    return json.loads(out.read_text()), stdout.getvalue(), stderr.getvalue()


@pytest.fixture(scope="module")
def report(cli_run) -> dict:
    return cli_run[0]


def test_hard_classes_score_as_measured(report: dict) -> None:
    assert report["shapes"] == 60 and report["classes"] == 3 and report["n_points"] == 100
    # Under a random ranking a query finds itself plus 39 * 19 / 59 of its 19 classmates
    # among its 40 neighbours on average: 0.68.
    chance = (1 + 39 * 19 / 59) / 20
    s = report["scores"]
    # measured (100 points): default 0.766, rotation invariant 0.928, the paper's Euclidean
    # Eq. 1 0.763 and 0.891; bounds about 0.025 below
    floors = {"eq1_default": 0.74, "eq1_default_rotation_invariant": 0.90, "eq1_paper": 0.74,
              "eq1_paper_rotation_invariant": 0.865}
    for key, floor in floors.items():
        assert floor <= s[key] <= 1.0, (key, s[key], floor)
        assert s[key] > chance + 0.05
    # bats and birds turn: tangent-relative shape contexts retrieve far better (on all 1400
    # shapes 76.45% against 65.58%), and the default histogram distance beats the paper's
    assert s["eq1_default_rotation_invariant"] > s["eq1_default"] + 0.1
    assert s["eq1_default_rotation_invariant"] > s["eq1_paper_rotation_invariant"] + 0.02
    # beetles are easy, bats and birds hard
    per = report["per_class"]
    assert per["beetle"] > 0.95 and max(per["bat"], per["bird"]) < 0.8
    json.dumps(report)  # plain types only


def test_per_class_keys(report: dict) -> None:
    assert sorted(report["per_class"]) == list(SLICE)
    assert all(0 < v <= 1 for v in report["per_class"].values())
    mean = np.mean(list(report["per_class"].values()))  # equal class sizes
    assert mean == pytest.approx(report["scores"]["eq1_default"])


def test_format_names_published_figure(report: dict) -> None:
    text = format_bullseye(report)
    assert "Belongie et al. 2002 (shape context + TPS + appearance)" in text
    assert "76.51%" in text and f"{report['scores']['eq1_default']:.2%}" in text


def test_one_to_one_on_a_few_queries(mpeg7: Path) -> None:
    rep = evaluate_bullseye(mpeg7, classes=1, one_to_one_queries=2)
    assert rep["scores"]["one_to_one_queries"] == 2
    assert rep["scores"]["one_to_one_chi2"] == 1.0  # 20 shapes, 40 neighbours: all found


def test_hits_break_ties_by_index() -> None:
    labels = np.array([1, 1, 1, 0, 0, 1])
    # Every distance ties, so the 4 neighbours of shapes 3 and 4 (class size 2) are shapes
    # 0..3: shape 4 misses itself; class 1 (size 4, 8 neighbours) finds all its shapes.
    assert bullseye_hits(np.zeros((6, 6)), labels).tolist() == [4, 4, 4, 1, 1, 4]
    dist = np.array([[1.0, 1.0, 1.0, 0.0, 1.0, 1.0], [1.0, 1.0, 1.0, 0.0, 0.5, 1.0]])
    assert bullseye_hits(dist, labels, queries=[3, 3]).tolist() == [1, 2]


def test_bad_root(tmp_path: Path) -> None:
    with pytest.raises(InputFileError, match=str(tmp_path)):
        evaluate_bullseye(tmp_path / "missing")
    (tmp_path / "shapes").mkdir()
    with pytest.raises(InputFileError, match="found none"):
        evaluate_bullseye(tmp_path)


def test_cli_eval_bullseye(cli_run) -> None:
    """The command line: the table on stdout (every score of --json, the published
    figure), a progress line per step on stderr."""
    rep, out, err = cli_run
    for value in rep["scores"].values():
        assert f"{value:.2%}" in out
    assert "76.51%" in out
    assert len(err.splitlines()) >= 2 and all(line.strip() for line in err.splitlines())


def test_the_api_gives_what_the_command_line_wrote(slice_root, report) -> None:
    lines: list[tuple] = []
    rep = evaluate_bullseye(slice_root, classes=3, progress=lambda done, total, message: lines.append((done, total, message)))
    assert lines and all(isinstance(m, str) and m for _, _, m in lines)
    steps = [done for done, _, _ in lines]
    assert steps == sorted(steps) and lines[-1][0] == lines[-1][1]  # counts up to the total
    assert rep["scores"] == report["scores"] and rep["per_class"] == report["per_class"]
