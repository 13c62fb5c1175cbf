"""``zoopraxis plan``: the JSON and the plot it writes, and one-line errors with exit code 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from zoopraxis.cli.main import main

from conftest import one_line_error
from test_plan import wall_world


def test_plan_jacksboro_crop(tmp_path, capsys):
    out, png = tmp_path / "plan.json", tmp_path / "plan.png"
    code = main(["plan", "jacksboro", "--crop", "100,200,150,250", "--waypoints", "3,3;25,30;28,5",
                 "--animal-length", "1", "--json", str(out), "--plot", str(png)])
    assert code == 0, capsys.readouterr().err
    doc = json.loads(out.read_text())
    pts = np.array(doc["points"])
    assert pts.shape[1] == 3 and len(doc["safety_weights"]) == len(pts) - 1
    assert doc["length_m"] == pytest.approx(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum(), rel=1e-6)
    assert doc["world"]["shape"] == [100, 100] and doc["world"]["row0"] == "north"
    assert doc["waypoint_index"][0] == 0 and doc["waypoint_index"][-1] == len(pts) - 1
    from PIL import Image

    with Image.open(png) as im:
        rgb = np.asarray(im.convert("RGB"))
    assert rgb.shape[0] > 300 and rgb.std() > 20  # a picture, not a blank


def test_plan_errors_are_one_line(tmp_path, capsys):
    cloud = tmp_path / "wall.npy"
    np.save(cloud, wall_world(gap=False).points)
    out = str(tmp_path / "p.json")
    base = ["plan", str(cloud), "--animal-length", "1", "--json", out]
    assert main([*base, "--waypoints", "1,1;6,2"]) == 2
    one_line_error(capsys, "--waypoints", "waypoint 2 (6, 2)", "unsafe ground")
    assert main([*base, "--waypoints", "1,1;11,2"]) == 2
    one_line_error(capsys, "--waypoints", "waypoints 1 (1, 1) and 2 (11, 2)", "not connected")
    assert main([*base, "--waypoints", "1,1;99,2"]) == 2
    one_line_error(capsys, "waypoint 2 (99, 2)", "off the terrain")
    assert main([*base, "--waypoints", "1,1"]) == 2
    one_line_error(capsys, "--waypoints", "at least two")
    assert main([*base, "--waypoints", "1,1;2,2", "--c2", "0.7"]) == 2
    one_line_error(capsys, "--c2")
    assert main(["plan", str(tmp_path / "none.npy"), "--waypoints", "1,1;2,2", "--animal-length", "1",
                 "--json", out]) == 2
    one_line_error(capsys, "none.npy")
    assert not (tmp_path / "p.json").exists()
