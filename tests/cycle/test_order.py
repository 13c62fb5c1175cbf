import json

import numpy as np
import pytest

from zoopraxis.cycle import OrderConfig, order_snapshots
from zoopraxis.io import read_masks_folder
from zoopraxis.project.order import order_masks


def _cyclic_in_order(frames, period):
    """Frames are visited in one rotational direction around the cycle, each step forward."""
    f = np.asarray(frames)
    for sign in (1, -1):
        steps = (sign * np.diff(np.concatenate([f, f[:1]]))) % period
        if steps.sum() == period and (steps > 0).all():
            return True
    return False


def test_gallop_shuffled_comes_back_in_order(data_dir):
    masks = read_masks_folder(data_dir / "muybridge" / "horse_gallop")
    rng = np.random.default_rng(0)
    names = [f"s{v:03d}" for v in rng.permutation(1000)[: len(masks)]]
    truth = {}
    shuffled = {}
    for (frame, mask), k in zip(masks.items(), rng.permutation(len(masks))):
        shuffled[names[k]] = mask
        truth[names[k]] = int(frame)
    shuffled = dict(sorted(shuffled.items()))
    result = order_masks(shuffled, cycle="auto", seed=0)
    assert result.cycle == "full" and result.decision.confidence > 0.9
    frames = [truth[s] for s in result.order]
    assert len(frames) >= 10
    assert _cyclic_in_order(frames, 13)
    assert result.converged
    doc = result.to_json()
    assert json.loads(json.dumps(doc)) == doc
    for s in result.ids:  # every individual has a motion that reaches the path
        lead, loop = result.sequence(s)
        assert loop[0] in result.order and set(loop) == set(result.order)
        assert (lead[0] if lead else loop[0]) == s


def test_outliers_are_left_off_the_path():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    x = np.column_stack([np.cos(t), np.sin(t), np.zeros(16)])
    x = np.vstack([x, [[0, 0, 9.0]]])
    d = np.linalg.norm(x[:, None] - x[None], axis=2) + rng.uniform(0, 1e-3, (17, 17))
    d = (d + d.T) / 2
    np.fill_diagonal(d, 0)
    r = order_snapshots(d, config=OrderConfig(cycle="full"), seed=0)
    assert r.outliers == ("16",)
    assert "16" not in r.order and "16" in r.parent
    assert len(r.order) >= 8


def test_too_few_and_identical():
    with pytest.raises(ValueError, match="at least 3"):
        order_snapshots(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="identical"):
        order_snapshots(np.zeros((4, 4)))
