import numpy as np
import pytest

from zoopraxis.eval.extract import next_click, padded_box, plain_grabcut, run_clicks
from zoopraxis.eval.extract import ours as ours_method


def test_padded_box():
    m = np.zeros((50, 60), bool)
    m[10:20, 20:40] = True
    assert padded_box(m) == pytest.approx((18.0, 9.0, 41.0, 20.0))
    m[:5, :5] = True
    assert padded_box(m)[:2] == (0.0, 0.0)


def test_next_click_picks_the_deepest_point_of_the_largest_error():
    gt = np.zeros((40, 40), bool)
    gt[5:35, 5:35] = True
    pred = gt.copy()
    pred[10:21, 10:21] = False  # a missed 11x11 square: fg click at its centre
    pred[36:39, 36:39] = True   # a small false positive
    (x, y), kind = next_click(pred, gt)
    assert kind == "fg" and (x, y) == (15.0, 15.0)
    assert next_click(gt, gt) is None


def test_protocol_on_a_synthetic_scene():
    rng = np.random.default_rng(0)
    rgb = np.clip(rng.normal(0.4, 0.05, (120, 160, 3)), 0, 1).astype(np.float32)
    rr, cc = np.mgrid[:120, :160]
    gt = (cc - 80) ** 2 / 40**2 + (rr - 60) ** 2 / 25**2 <= 1
    rgb[gt] = [0.9, 0.8, 0.1]
    for method in (ours_method, plain_grabcut):
        r = run_clicks(method, rgb, gt, max_strokes=3)
        assert len(r["iou"]) == 4 and r["iou"][0] > 0.9 and r["noc85"] == 0


def test_table_puts_grabcut_beside_ours_and_splits_tuned_from_held_out():
    from zoopraxis.eval.extract import format_extract, mean_summary

    def summ(box):
        return {"iou": [box] + [box + 0.01 * k for k in range(1, 11)], "noc85": 3.0, "seconds": 0.5}

    seqs = [{"name": n, "frames": [], "summary": {"ours": summ(a), "grabcut": summ(b)}}
            for n, a, b in (("bear", 0.8, 0.7), ("rhino", 0.6, 0.7), ("camel", 0.7, 0.6))]
    report = {"protocol": {"methods": ["ours", "grabcut"]}, "sequences": seqs}
    report["mean"] = mean_summary(report, ["bear", "rhino", "camel"])
    assert report["mean"]["ours"]["iou"][0] == pytest.approx(0.7)
    text = format_extract(report, tuned_on=("bear", "camel"))
    lines = text.splitlines()
    head = lines[0].split()
    assert head[1:3] == ["ours", "box"] and head[3:5] == ["grabcut", "box"]  # box-only figures side by side
    rhino = next(line for line in lines if line.startswith("rhino"))
    assert rhino.split()[1:3] == ["0.600", "0.700"]
    tuned = next(line for line in lines if line.startswith("mean tuned"))
    held = next(line for line in lines if line.startswith("mean held out"))
    assert tuned.split()[3:5] == ["0.750", "0.650"] and held.split()[3:5] == ["0.600", "0.700"]
    assert "bear *" in text and "rhino *" not in text
