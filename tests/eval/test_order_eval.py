import json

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
    step, gait = rep["sequences"]
    assert step["period"] == 31.0 and gait["period"] == 61.5 and gait["reported_only"] is True
    # against the silhouette's period (a step: left and right legs look alike) the loop is
    # right: measured 0.973 over these 2 draws (0.956 over 200), far above random (0.50)
    ours = step["summary"]["ours"]
    assert ours["score"] > 0.93 and ours["covers"] == 1.0
    assert all(d["methods"]["ours"]["score"] > 0.9 for d in step["draws"])
    assert ours["score"] > step["summary"]["random"]["score"] + 0.4
    assert ours["score"] > step["summary"]["tour"]["score"] + 0.05  # measured 0.973 against 0.873
    # against the gait's period one loop holds two steps: no ordering of silhouettes can
    # tell them apart (measured 0.727), so it is reported, not scored
    assert 0.65 < gait["summary"]["ours"]["score"] < ours["score"] - 0.15


def test_cli_eval_order(data_dir, tmp_path, capsys):
    out = tmp_path / "eval.json"
    assert main(["eval", "order", str(data_dir / "muybridge" / "horse_gallop"), "--draws", "2",
                 "--json", str(out)]) == 0
    table = capsys.readouterr().out
    rep = json.loads(out.read_text())
    (gallop,) = rep["sequences"]
    assert rep["protocol"]["draws"] == 2 and len(gallop["draws"]) == 2
    # the gallop's 13 frames come back in their order every time; random does not
    assert [d["methods"]["ours"]["score"] for d in gallop["draws"]] == [1.0, 1.0]
    assert gallop["summary"]["random"]["score"] < 0.7
    row = next(line.split() for line in table.splitlines() if line.startswith("horse_gallop "))
    assert row[1] == "1.000"  # ours, as printed
    assert float(row[-1]) == pytest.approx(gallop["summary"]["random"]["score"], abs=5e-4)
    assert main(["eval", "order", str(tmp_path)]) == 2  # no cycle.json
    assert "cycle.json" in capsys.readouterr().err
