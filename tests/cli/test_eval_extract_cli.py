"""``zoopraxis eval extract`` from the command line, on a small slice of real data: one
DAVIS frame (where cv2.grabCut's box-only cut is poor), up to 5 simulated clicks (the table shows the IoU after 1, 3 and 5)."""

from __future__ import annotations

import json
import shutil

import pytest

from zoopraxis.cli.main import main

FRAMES = {"bear": ("00050",)}


@pytest.fixture
def slice_dirs(data_dir, tmp_path):
    dirs = []
    for seq, frames in FRAMES.items():
        d = tmp_path / seq
        for sub, ext in (("frames", "jpg"), ("masks", "png")):
            (d / sub).mkdir(parents=True)
            for f in frames:
                shutil.copy(data_dir / "davis" / seq / sub / f"{f}.{ext}", d / sub / f"{f}.{ext}")
        dirs.append(d)
    return dirs


def test_cli_eval_extract(slice_dirs, tmp_path, capsys):
    out = tmp_path / "extract.json"
    assert main(["eval", "extract", *map(str, slice_dirs), "--step", "1", "--strokes", "5", "--json", str(out)]) == 0
    captured = capsys.readouterr()
    rep = json.loads(out.read_text())
    assert rep["protocol"]["max_strokes"] == 5 and rep["protocol"]["step"] == 1
    (seq,) = rep["sequences"]
    assert seq["name"] == "bear" and [f["frame"] for f in seq["frames"]] == list(FRAMES["bear"])
    ours, grabcut = seq["summary"]["ours"], seq["summary"]["grabcut"]
    assert len(ours["iou"]) == len(grabcut["iou"]) == 6  # the box, then after each of 5 clicks
    # measured on this frame (extraction version 5: the box reaches the picture's top edge,
    # which is no edge of the box): box 0.837 (cv2.grabCut 0.631), 0.936 after one click,
    # 0.964 after three, 0.962 after five, NoC@85 1 (version 4, which held the picture's edge
    # as the box's: box 0.902, NoC@85 0)
    assert all(b >= a - 0.01 for a, b in zip(ours["iou"], ours["iou"][1:]))  # no click loses much
    assert ours["iou"][5] > ours["iou"][1] > ours["iou"][0] + 0.02
    assert ours["iou"][0] > 0.82 and ours["iou"][0] > grabcut["iou"][0] + 0.15
    assert ours["iou"][1] > 0.92 and ours["iou"][3] > 0.95
    assert ours["noc85"] <= 1 and grabcut["noc85"] > 1
    for m in ("ours", "grabcut"):  # the table prints the report's figures
        s = seq["summary"][m]
        for v in (s["iou"][0], s["iou"][1], s["iou"][3], s["iou"][5]):
            assert f"{v:.3f}" in captured.out, (m, v)
    assert "bear" in captured.out and "bear: 1 frames" in captured.err or "bear: 1 frame" in captured.err  # progress on stderr


def test_table_with_fewer_than_five_strokes(slice_dirs, tmp_path, capsys):
    """--strokes 2: the table shows the IoU after 1 stroke and '-' for 3 and 5."""
    out = tmp_path / "extract.json"
    assert main(["eval", "extract", *map(str, slice_dirs), "--step", "1", "--strokes", "2", "--json", str(out)]) == 0
    rep = json.loads(out.read_text())
    ours = rep["sequences"][0]["summary"]["ours"]
    assert len(ours["iou"]) == 3
    row = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("bear"))
    assert f"{ours['iou'][1]:.3f}" in row and row.split().count("-") == 4  # ours and grabcut, after 3 and 5
