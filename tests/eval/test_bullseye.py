"""MPEG-7 bullseye retrieval on three classes (60 shapes) of the shared data set."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from zoopraxis.errors import InputFileError
from zoopraxis.eval.bullseye import bullseye_hits, evaluate_bullseye, format_bullseye

MPEG7 = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "mpeg7"

pytestmark = pytest.mark.skipif(not (MPEG7 / "shapes").is_dir(), reason=f"no MPEG-7 data at {MPEG7}")


@pytest.fixture(scope="module")
def report() -> dict:
    lines: list[str] = []
    rep = evaluate_bullseye(MPEG7, classes=3, progress=lines.append)
    assert lines and all(isinstance(s, str) for s in lines)
    return rep


def test_three_classes_beat_chance(report: dict) -> None:
    assert report["shapes"] == 60 and report["classes"] == 3 and report["n_points"] == 100
    # Under a random ranking a query finds itself plus 39 * 19 / 59 of its 19 classmates
    # among its 40 neighbours on average.
    chance = (1 + 39 * 19 / 59) / 20
    for key in ("eq1_default", "eq1_default_rotation_invariant", "eq1_paper",
                "eq1_paper_rotation_invariant"):
        score = report["scores"][key]
        assert 2 / 20 < score <= 1.0
        assert score > chance + 0.1, (key, score, chance)
    json.dumps(report)  # plain types only


def test_per_class_keys(report: dict) -> None:
    names = sorted({p.stem.rpartition("-")[0] for p in (MPEG7 / "shapes").glob("*.gif")})[:3]
    assert sorted(report["per_class"]) == names
    assert all(0 < v <= 1 for v in report["per_class"].values())
    mean = np.mean(list(report["per_class"].values()))  # equal class sizes
    assert mean == pytest.approx(report["scores"]["eq1_default"])


def test_format_names_published_figure(report: dict) -> None:
    text = format_bullseye(report)
    assert "Belongie et al. 2002 (shape context + TPS + appearance)" in text
    assert "76.51%" in text and f"{report['scores']['eq1_default']:.2%}" in text


def test_one_to_one_on_a_few_queries() -> None:
    rep = evaluate_bullseye(MPEG7, classes=1, one_to_one_queries=2)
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
