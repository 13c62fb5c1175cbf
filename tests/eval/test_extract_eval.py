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
