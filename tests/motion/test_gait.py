"""Gaits measured from BADJA joints on DAVIS (paper 2.3.2, Figure 10): the leg-state table, the
period against each clip's cycle.json, the phase rule, the joint-angle limits; the default walk."""

from __future__ import annotations

import json

import numpy as np
import pytest

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.motion import LEGS, Gait, default_gait, gait_from_badja, pattern_table, phase_rule_disagreement

from tests.conftest import need_folder

#: The camel's period from its cycle.json is 56.5 frames (55-59 by window); ours within 3 frames.
CAMEL_T_TOL = 3.0


def measure(data_dir, seq: str) -> Gait:
    """The gait of a DAVIS clip with BADJA joints (the tests' ``measure_camel`` and bear)."""
    d = need_folder(data_dir / "davis" / seq, f"DAVIS {seq}")
    return gait_from_badja(d / "badja_joints.json", d / "frames", d / "masks")


@pytest.fixture(scope="module")
def camel(data_dir):
    return measure(data_dir, "camel")


@pytest.fixture(scope="module")
def bear(data_dir):
    return measure(data_dir, "bear")


def test_camel_table_and_period(camel, data_dir):
    truth = json.loads((data_dir / "davis" / "camel" / "cycle.json").read_text())["period_frames"]
    assert camel.legs == LEGS == ("FL", "HL", "FR", "HR")
    # frames 2..75: the annotated frames that have a frame on disk (80, 85 have none)
    assert camel.table.shape == (4, 74) and camel.table.dtype == np.int8
    assert list(camel.frames) == list(range(2, 76))
    assert set(np.unique(camel.table)) <= {0, 1}
    assert camel.period_frames == pytest.approx(truth, abs=CAMEL_T_TOL)
    assert camel.period_s == pytest.approx(camel.period_frames / 24.0)
    # a walk: each paw static most of the time, at least two on the ground at every frame
    assert 0.6 < camel.duty < 0.8
    assert (camel.table == 0).sum(axis=0).min() >= 2
    # swings where cycle.json's BADJA mid-swing frames are (FL 6.2, HR 24.4, FR 33.0, HL 57.2)
    for leg, mid in (("FL", 6.2), ("HR", 24.4), ("FR", 33.0), ("HL", 57.2)):
        assert camel.table[LEGS.index(leg), int(round(mid)) - 2] == 1, leg
    # lateral sequence: HL a little before FL, FR half a period after FL, HR half after HL
    assert camel.phases[0] == 0.0
    assert camel.phases[2] == pytest.approx(0.5, abs=0.1)
    assert np.mod(camel.phases[3] - camel.phases[1], 1.0) == pytest.approx(0.5, abs=0.1)
    assert camel.phase_rule_disagreement < 0.15
    assert 0.3 < camel.stride < 3.0


def test_camel_angle_limits(camel):
    for leg in LEGS:
        lim = camel.angle_limits[leg]
        assert set(lim) == {"thigh", "shank", "leg", "flexion"}
        for lo, hi in lim.values():
            assert -np.pi <= lo < hi <= np.pi
        # legs point down: the hip->paw direction within 45 degrees of straight down
        assert np.pi / 4 < lim["leg"][0] and lim["leg"][1] < 3 * np.pi / 4
    # the front knees (carpi) flex one way, the hocks the other
    assert camel.angle_limits["FL"]["flexion"][1] > 0 > camel.angle_limits["HL"]["flexion"][0]
    assert camel.angle_limits["HR"]["flexion"][1] < 0


def test_bear_less_than_one_cycle(bear):
    # bear/cycle.json: "less than one gait cycle", each paw swings once
    assert bear.table.shape[0] == 4
    assert bear.period_frames is None and bear.period_s is None
    assert bear.phases == (None,) * 4 and bear.phase_rule_disagreement is None
    assert "less than one cycle" in bear.info["period_reason"]
    assert bear.info["best_fit_period"] > bear.info["annotated_span_frames"]
    assert (bear.table == -1).any()  # the hind right paw is hidden at the end
    json.dumps(bear.to_json())


def test_default_gait_meets_phase_rule():
    g = default_gait()
    assert g.source == "default" and g.period_s == pytest.approx(1.0)
    assert g.duty == pytest.approx(0.75)
    assert g.phase_rule_disagreement == 0.0
    assert ((g.table == 0).sum(axis=0) == 3).all()  # one paw swings at a time
    # lift order hind left, front left, hind right, front right
    lifts = {leg: int(np.flatnonzero(np.diff(np.r_[g.table[i], g.table[i]]) == 1)[0]) for i, leg in enumerate(LEGS)}
    order = sorted(LEGS, key=lambda leg: lifts[leg])
    k = order.index("HL")
    assert order[k:] + order[:k] == ["HL", "FL", "HR", "FR"]
    json.dumps(g.to_json())
    with pytest.raises(ConfigError, match="duty"):
        default_gait(duty=0.3)


def test_pattern_and_rule_exact():
    t = pattern_table((0.0, 0.25, 0.5, 0.75), 0.6, 20.0, 60)
    assert t.shape == (4, 60) and t[0, :12].sum() == 0 and t[0, 12:20].all()
    assert phase_rule_disagreement(t, 20.0) == 0.0
    t[2] = t[0]  # a pace of the front legs breaks L3 = L1(t - T/2)
    assert phase_rule_disagreement(t, 20.0) == pytest.approx(0.4)  # 0.8 of the front pair, none of the hind
    assert phase_rule_disagreement(t, 200.0) is None


def test_bad_joints_file(tmp_path, data_dir):
    d = need_folder(data_dir / "davis" / "camel", "DAVIS camel")
    bad = tmp_path / "joints.json"
    bad.write_text('[{"image_path": "x/00002.jpg", "joints": [[0, 0]], "visibility": [true]}]')
    with pytest.raises(InputFileError, match="joints.json"):
        gait_from_badja(bad, d / "frames", d / "masks")
    with pytest.raises(ConfigError, match="moving_speed"):
        gait_from_badja(d / "badja_joints.json", d / "frames", d / "masks", moving_speed=-1)
