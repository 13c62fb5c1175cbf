"""The evaluations' draws and frames as tasks on a LocalCluster of 2 processes: the same
figures as the serial run for the same seeds (only the measured seconds differ)."""

from __future__ import annotations

import pytest


def _without_seconds(value):
    if isinstance(value, dict):
        return {k: _without_seconds(v) for k, v in value.items() if "seconds" not in k}
    if isinstance(value, list):
        return [_without_seconds(v) for v in value]
    return value


def test_eval_order_on_dask_gives_the_serial_figures(dask_client, data_dir):
    from zoopraxis.eval.order import evaluate_order

    folders = [data_dir / "muybridge" / "horse_gallop", data_dir / "davis" / "camel"]
    serial = evaluate_order(folders, draws=6, seed=3)
    seen = []
    split = evaluate_order(folders, draws=6, seed=3, client=dask_client, progress=lambda *a: seen.append(a))
    assert _without_seconds(split) == _without_seconds(serial)
    assert len(serial["sequences"]) >= 2 and all(len(s["draws"]) == 6 for s in serial["sequences"] if "draws" in s)
    assert serial["mean"]["ours"] > 0.7  # a real score, not an empty report
    assert [d for d, _, _ in seen] == [1, 2]


def test_eval_extract_on_dask_gives_the_serial_figures(dask_client, data_dir):
    from zoopraxis.eval.extract import evaluate_extract

    folders = [data_dir / "davis" / "bear", data_dir / "davis" / "goat"]
    serial = evaluate_extract(folders, step=80, max_strokes=1)
    seen = []
    split = evaluate_extract(folders, step=80, max_strokes=1, client=dask_client,
                             progress=lambda *a: seen.append(a))
    assert _without_seconds(split) == _without_seconds(serial)
    assert [len(s["frames"]) for s in serial["sequences"]] == [1, 1]
    assert all(0.3 < s["summary"]["ours"]["iou"][0] <= 1 for s in serial["sequences"])
    assert sorted(d for d, _, _ in seen) == [1, 2] and all(t == 2 for _, t, _ in seen)
    assert {m.split(":")[0] for _, _, m in seen} == {"bear", "goat"}


def test_unknown_method_is_refused(data_dir):
    from zoopraxis.errors import ConfigError
    from zoopraxis.eval.extract import evaluate_extract

    with pytest.raises(ConfigError, match="methods: unknown 'magic'"):
        evaluate_extract([data_dir / "davis" / "bear"], methods=("ours", "magic"))
