import pytest

from zoopraxis.cli.main import main
from zoopraxis.eval.order import METHODS, evaluate_order, format_table


def test_gallop_protocol(data_dir):
    rep = evaluate_order([data_dir / "muybridge" / "horse_gallop", data_dir / "davis" / "bear"], draws=3)
    gallop, bear = rep["sequences"]
    assert "skipped" in bear and "skipped" not in gallop
    s = gallop["summary"]
    assert set(s) == set(METHODS)
    assert s["ours"]["score"] == pytest.approx(1.0)
    assert s["ours"]["covers"] == 1.0
    assert s["ours"]["score"] > s["random"]["score"] + 0.2
    assert gallop["auto_correct"] == 1.0
    text = format_table(rep)
    assert "horse_gallop" in text and "skipped" in text


def test_flamingo_scored_twice(data_dir):
    rep = evaluate_order([data_dir / "davis" / "flamingo"], draws=2)
    names = [s["name"] for s in rep["sequences"]]
    assert names == ["flamingo", "flamingo@gait"]
    assert rep["sequences"][0]["period"] == 31.0 and rep["sequences"][1]["period"] == 61.5


def test_cli_eval_order(data_dir, tmp_path, capsys):
    out = tmp_path / "eval.json"
    assert main(["eval", "order", str(data_dir / "muybridge" / "horse_gallop"), "--draws", "2",
                 "--json", str(out)]) == 0
    assert "mean" in capsys.readouterr().out and out.exists()
    assert main(["eval", "order", str(tmp_path)]) == 2  # no cycle.json
    assert "cycle.json" in capsys.readouterr().err
