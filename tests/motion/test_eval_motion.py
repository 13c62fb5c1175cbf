"""zoopraxis eval wave / eval gait from the command line: the figures the README quotes."""

from __future__ import annotations

import json

import pytest

from zoopraxis.cli.main import main

from conftest import one_line_error


def test_eval_wave_on_the_lamprey(data_dir, tmp_path, capsys):
    js = tmp_path / "wave.json"
    src = data_dir / "undulation/fishmechr/lamprey_midline_50fps.csv"
    assert main(["eval", "wave", str(src), "--json", str(js)]) == 0
    out = capsys.readouterr().out
    s = json.loads(js.read_text())["sequences"]["lamprey_midline_50fps.csv"]
    assert f"{s['energy_share_extended']:.4f}" in out and f"{s['energy_share_plain']:.4f}" in out
    assert s["energy_share_extended"] == pytest.approx(0.9969, abs=5e-4)  # the README's figures
    assert s["energy_share_plain"] == pytest.approx(0.9903, abs=5e-4)
    assert s["max_error_over_length_worst"] < 0.005


def test_eval_gait_on_the_camel_and_the_bear(data_dir, tmp_path, capsys):
    js = tmp_path / "gait.json"
    assert main(["eval", "gait", str(data_dir / "davis/camel"), str(data_dir / "davis/bear"), "--json", str(js)]) == 0
    out = capsys.readouterr().out
    r = json.loads(js.read_text())["sequences"]
    camel, bear = r["camel"], r["bear"]
    # camel: T within 3 frames of its cycle.json (56.5), the phase rule nearly holds
    assert camel["period_frames"] == pytest.approx(camel["true_period_frames"], abs=3.0)
    assert camel["phase_rule_disagreement"] < 0.1
    assert bear["period_frames"] is None and "less than one cycle" in out
    assert len(camel["table"]) == 4 and set("".join(camel["table"])) <= {"0", "1", "-"}


def test_eval_gait_needs_joints(data_dir, capsys):
    assert main(["eval", "gait", str(data_dir / "davis/goat")]) == 2
    one_line_error(capsys, "goat", "badja_joints.json")
