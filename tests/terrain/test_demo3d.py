"""``zoopraxis demo3d``: the world's files, validated and opened, and the clip's frames."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pygltflib
import pytest

from zoopraxis.cli.main import main

from conftest import khronos_reports, skip_or_fail, tovrmlx3d_check

BLENDER_SCRIPT = Path(__file__).resolve().parents[1] / "export" / "blender_import.py"


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo3d")
    assert main(["demo3d", "--out", str(out), "--seconds", "3"]) == 0
    return out


def test_files_and_report(demo):
    assert sorted(p.name for p in demo.iterdir()) == ["plan.json", "plan.png", "world.gif", "world.glb", "world.wrl"]
    doc = json.loads((demo / "plan.json").read_text())
    assert set(doc["animals"]) == {"snake", "quadruped"}
    for a in doc["animals"].values():
        assert a["plan"]["length_m"] > 1.0 and a["frames"] >= 2
        assert 0.0 <= a["mean_lowest_to_terrain_m"] < 0.1  # resting on the terrain, not under it
        assert "realistic" in a["curvature"]


def test_world_glb_valid_with_terrain_and_animals(demo):
    path = demo / "world.glb"
    report = khronos_reports([path])[0]
    assert report["errors"] == 0, report["messages"][:5]
    g = pygltflib.GLTF2().load(str(path))
    assert g.meshes[0].name == "terrain" and g.meshes[0].primitives[0].attributes.COLOR_0 is not None
    assert len(g.skins) == 2 and len(g.animations) == 1
    assert {g.nodes[s.skeleton].name for s in g.skins} == {"snake", "quadruped"}


def test_world_glb_opens_in_blender(demo, tmp_path):
    exe = shutil.which("blender")
    if exe is None:
        skip_or_fail("blender is not installed (Debian: apt-get install blender)")
    out = tmp_path / "blender.json"
    run = subprocess.run([exe, "--background", "--factory-startup", "--python-exit-code", "1", "--python",
                          str(BLENDER_SCRIPT), "--", str(demo / "world.glb"), str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and out.is_file(), run.stdout[-2000:] + run.stderr[-2000:]
    got = json.loads(out.read_text())
    assert got["meshes"]["terrain"]["vertices"] == 10000
    skins = pygltflib.GLTF2().load(str(demo / "world.glb")).skins
    assert sorted(got["armatures"].values()) == sorted(len(s.joints) for s in skins)  # a bone per joint
    assert min(got["armatures"].values()) == 32  # the snake's 30 points and its tongue's 2
    assert got["actions"]


def test_world_wrl_clean(demo):
    x3d = tovrmlx3d_check(demo / "world.wrl")
    assert "ElevationGrid" in x3d and x3d.count("CoordinateInterpolator") >= 3


def test_clip_frames(demo):
    import imageio.v3 as iio

    frames = iio.imread(demo / "world.gif", index=None)[..., :3]
    assert frames.shape[0] >= 10 and frames.shape[1:] == (270, 480, 3)
    # the snake (the first part colour, blue) is in view in every frame, and it moves
    blue = frames[..., 2].astype(int) - frames[..., 0] > 30  # the terrain's colours are warmer
    assert (blue.reshape(len(frames), -1).sum(axis=1) > 50).all()
    assert np.abs(frames[-1].astype(int) - frames[0]).mean() > 1.0
