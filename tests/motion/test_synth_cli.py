"""zoopraxis synth KIND --from DIR --seconds S --out FILE [--json] [--preview]."""

from __future__ import annotations

import json

import imageio.v3 as iio
import numpy as np
import pygltflib
import pytest

from zoopraxis.cli.main import main

from conftest import one_line_error

WORM = "undulation/wormtracer_celegans"


def test_synth_snake_writes_every_file(data_dir, tmp_path, capsys):
    glb, wrl, js, gif = (tmp_path / n for n in ("snake.glb", "snake.wrl", "snake.json", "snake.gif"))
    code = main(["synth", "snake", "--from", str(data_dir / WORM), "--frames", "40", "--seconds", "2", "--fps", "20",
                 "--states", "200", "--length", "1.5", "--out", str(glb), "--out", str(wrl), "--json", str(js),
                 "--preview", str(gif)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "40 masks" in out and "40 frames at 20 fps" in out
    report = json.loads(js.read_text())
    assert report["frames"] == 40 and report["parts"] == ["body", "tongue"]
    pts = np.array(report["points_m"]["body"])  # (T, K, 3) metres
    assert pts.shape == (40, 30, 3)
    # on the ground (x, z) the body is as long as asked; the ring centres stand at their
    # depth semi-axes above it (y), higher where the body is thicker
    length = np.linalg.norm(np.diff(pts[..., [0, 2]], axis=1), axis=2).sum(axis=1)
    assert np.allclose(length, 1.5, atol=2e-3)  # 4 decimals a coordinate
    assert (pts[..., 1] > 0).all()
    assert pts[-1, :, 0].mean() > pts[0, :, 0].mean()  # it travels along +x
    g = pygltflib.GLTF2.load(str(glb))
    assert g.animations[0].channels and len(g.skins[0].joints) == 32
    assert wrl.read_text().startswith("#VRML V2.0 utf8")
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 40 and frames.shape[1:3] == (270, 480)
    # the body is drawn (its blue against the ground's beige) and it moves: frames differ
    blue = (frames[..., 2].astype(int) - frames[..., 0]) > 60
    assert (blue.sum(axis=(1, 2)) > 200).all()
    assert np.abs(frames[0].astype(int) - frames[-1]).mean() > 1


@pytest.mark.parametrize("args, words", [
    (["synth", "eel"], ["kind", "eel"]),
    (["synth", "snake", "--out", "X.obj"], ["X.obj", "animated model format"]),
    (["synth", "snake", "--seconds", "0"], ["--seconds"]),
    (["synth", "snake", "--fps", "-5"], ["--fps"]),
    (["synth", "snake", "--length", "0"], ["--length"]),
    (["synth", "snake", "--states", "0"], ["--states"]),
    (["synth", "snake", "--from", "NOWHERE"], ["NOWHERE"]),
])
def test_synth_refuses_bad_input(data_dir, deep, capsys, args, words):
    src = str(data_dir / WORM)
    argv = [a.replace("X.obj", str(deep / "m.obj")) for a in args]
    if "--from" not in argv:
        argv += ["--from", src]
    if "--out" not in argv:
        argv += ["--out", str(deep / "m.glb")]
    argv = [str(deep / "missing") if a == "NOWHERE" else a for a in argv]
    words = [str(deep / "m.obj") if w == "X.obj" else (str(deep / "missing") if w == "NOWHERE" else w) for w in words]
    assert main([*argv, "--frames", "5"]) == 2
    one_line_error(capsys, *words)
    assert sorted(p.name for p in deep.iterdir()) == []  # nothing written


def test_synth_lizard(data_dir, tmp_path, capsys):
    glb, js = tmp_path / "lizard.glb", tmp_path / "lizard.json"
    code = main(["synth", "lizard", "--from", str(data_dir / WORM), "--frames", "40", "--seconds", "2", "--fps", "20",
                 "--states", "200", "--out", str(glb), "--json", str(js)])
    out = capsys.readouterr().out
    assert code == 0, out
    report = json.loads(js.read_text())
    assert report["kind"] == "lizard" and report["parts"] == ["body", "limb1", "limb2", "limb3", "limb4"]
    body = np.array(report["points_m"]["body"])
    length = np.linalg.norm(np.diff(body[..., [0, 2]], axis=1), axis=2).sum(axis=1)
    assert np.allclose(length, 0.3, atol=2e-3)  # the default length
    g = pygltflib.GLTF2.load(str(glb))
    assert len(g.skins[0].joints) == 30 + 4 * 5


def test_synth_quadruped_from_one_picture_with_a_measured_gait(data_dir, tmp_path, capsys):
    js = tmp_path / "horse.json"
    code = main(["synth", "quadruped", "--from", str(data_dir / "silhouettes/skimage_horse.png"), "--gait",
                 str(data_dir / "davis/camel"), "--head", "right", "--seconds", "1", "--out", str(tmp_path / "h.glb"),
                 "--json", str(js)])
    assert code == 0, capsys.readouterr().err
    info = json.loads(js.read_text())["info"]
    assert "camel/badja_joints.json" in info["learned_from"] and "skimage_horse.png" in info["learned_from"]
    capsys.readouterr()
    assert main(["synth", "quadruped", "--from", str(data_dir / "silhouettes/skimage_horse.png"), "--gait",
                 str(tmp_path), "--out", str(tmp_path / "x.glb")]) == 2
    one_line_error(capsys, "--gait", "badja_joints.json")
