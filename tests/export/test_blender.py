"""The models open in Blender (Debian's ``blender``): parts, materials, and the animation.

Where ``blender`` is not installed these tests skip (Blender is not a dependency of the
package: ``apt-get install blender`` to run them); CI installs it (``make setup``)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from zoopraxis.cli.main import main

from conftest import skip_or_fail

HERE = Path(__file__).resolve().parent


def _blender(glb: Path, tmp_path: Path) -> dict:
    exe = shutil.which("blender")
    if exe is None:
        skip_or_fail("blender is not installed (Debian: apt-get install blender)")
    out = tmp_path / f"{glb.stem}-blender.json"
    run = subprocess.run([exe, "--background", "--factory-startup", "--python-exit-code", "1", "--python", str(HERE / "blender_import.py"),
                          "--", str(glb), str(out)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and out.is_file(), run.stdout[-2000:] + run.stderr[-2000:]
    return json.loads(out.read_text())


@pytest.fixture(scope="module")
def camel_mask(data_dir):
    return data_dir / "davis" / "camel" / "masks" / "00040.png"


def test_static_model_opens_with_its_parts(camel_mask, data_dir, tmp_path, capsys):
    glb = tmp_path / "camel.glb"
    frame = data_dir / "davis" / "camel" / "frames" / "00040.jpg"
    assert main(["model3d", str(frame), "--mask", str(camel_mask), "--head", "right", "--out", str(glb)]) == 0
    parts = capsys.readouterr().out.split("part(s): ", 1)[1].split(";", 1)[0].split(", ")
    got = _blender(glb, tmp_path)
    assert sorted(got["meshes"]) == sorted(parts)
    assert all(len(m["materials"]) == 1 for m in got["meshes"].values())
    assert len({m["materials"][0] for m in got["meshes"].values()}) == len(parts)  # a material per part


def test_animated_model_opens_with_its_skin_and_animation(data_dir, tmp_path, capsys):
    glb = tmp_path / "snake.glb"
    assert main(["synth", "snake", "--from", str(data_dir / "undulation" / "wormtracer_celegans"), "--frames", "30",
                 "--seconds", "2", "--fps", "20", "--states", "100", "--out", str(glb)]) == 0
    capsys.readouterr()
    got = _blender(glb, tmp_path)
    assert sorted(got["meshes"]) == ["body", "tongue"]
    assert list(got["armatures"].values()) == [32]  # a bone per skeleton point
    (start, end, curves), = got["actions"].values()
    # 40 keys 1/20 s apart: 1.95 s, which Blender lays on its scene's 24 frames a second
    assert end - start == pytest.approx(39 / 20 * 24, abs=0.5)
    assert curves >= 32 * 7  # location (3) and rotation (4) of every bone
