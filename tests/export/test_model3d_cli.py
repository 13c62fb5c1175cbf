"""zoopraxis model3d IMAGE (--background BG | --mask MASK) --out FILE."""

from __future__ import annotations

import json

import numpy as np
import pygltflib
import pytest
from PIL import Image

from zoopraxis.cli.main import main


def _scene(tmp_path):
    """A dark bent bar on a light noisy background, and the empty background."""
    rng = np.random.default_rng(0)
    bg = np.clip(0.8 + rng.normal(0, 0.01, (80, 160, 3)), 0, 1)
    img = bg.copy()
    rr, cc = np.mgrid[:80, :160]
    body = (np.abs(rr - (40 + 12 * np.sin(cc / 25.0))) < 7) & (cc > 15) & (cc < 145)
    img[body] = (0.2, 0.15, 0.1)
    Image.fromarray((img * 255).astype(np.uint8)).save(tmp_path / "animal.png")
    Image.fromarray((bg * 255).astype(np.uint8)).save(tmp_path / "empty.png")
    Image.fromarray(body.astype(np.uint8) * 255).save(tmp_path / "mask.png")
    return body


def _size(path):
    """The model's extent (x, y, z) in metres, read back from the file (one part)."""
    if path.suffix in (".glb", ".gltf"):
        g = pygltflib.GLTF2.load(str(path))
        acc = g.accessors[g.meshes[0].primitives[0].attributes.POSITION]
        return np.subtract(acc.max, acc.min), acc.count
    text = path.read_text()
    if path.suffix == ".obj":
        v = [line.split()[1:4] for line in text.splitlines() if line.startswith("v ")]
    else:  # VRML: the numbers of Coordinate { point [ ... ] }
        block = text.split("point [", 1)[1].split("]", 1)[0]
        v = [line.replace(",", " ").split() for line in block.splitlines() if line.strip()]
    v = np.array(v, float)
    return v.max(axis=0) - v.min(axis=0), len(v)


@pytest.mark.parametrize("suffix", [".glb", ".gltf", ".wrl", ".obj"])
def test_model3d_from_background_every_format(tmp_path, capsys, suffix):
    body = _scene(tmp_path)
    out = tmp_path / f"model{suffix}"
    code = main(["model3d", str(tmp_path / "animal.png"), "--background", str(tmp_path / "empty.png"),
                 "--no-parts", "--points", "12", "--rings", "8", "--eccentricity", "0.5", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    assert "1 part(s): body" in capsys.readouterr().out
    if suffix == ".gltf":
        assert json.loads(out.read_text())["asset"]["version"] == "2.0"
    elif suffix == ".wrl":
        assert out.read_text().startswith("#VRML V2.0 utf8\n")
    size, count = _size(out)
    assert count == 12 * 8 + 2  # 12 rings of 8 and the two end points
    # the model has the silhouette's size at 0.01 m a pixel: 128 x 36 px (the bar found by
    # background subtraction), and its depth is 0.5 of the bar's 14 px thickness
    ys, xs = np.nonzero(body)
    assert size[0] == pytest.approx(0.01 * (xs.max() - xs.min()), rel=0.03)
    assert size[1] == pytest.approx(0.01 * (ys.max() - ys.min()), rel=0.06)
    assert size[2] == pytest.approx(0.5 * 0.01 * 14, rel=0.15)


def test_every_format_holds_the_same_model(tmp_path, capsys):
    _scene(tmp_path)
    sizes = []
    for suffix in (".glb", ".gltf", ".wrl", ".obj"):
        out = tmp_path / f"model{suffix}"
        assert main(["model3d", str(tmp_path / "animal.png"), "--background", str(tmp_path / "empty.png"),
                     "--no-parts", "--points", "12", "--rings", "8", "--out", str(out)]) == 0
        sizes.append(_size(out)[0])
    assert np.allclose(sizes, sizes[0], atol=1e-5), sizes


def test_model3d_real_camel_with_parts(data_dir, tmp_path, capsys):
    d = data_dir / "davis" / "camel"
    out = tmp_path / "camel.glb"
    assert main(["model3d", str(d / "frames" / "00020.jpg"), "--mask", str(d / "masks" / "00020.png"),
                 "--out", str(out)]) == 0
    g = pygltflib.GLTF2.load_from_bytes(out.read_bytes())
    names = {n.name for n in g.nodes}
    assert {"body", "head", "tail", "limb1", "limb4"} <= names and "00020" in names


def test_model3d_bad_input_exits_2(tmp_path, capsys):
    _scene(tmp_path)
    a, m, bg = (str(tmp_path / n) for n in ("animal.png", "mask.png", "empty.png"))
    out = tmp_path / "m.glb"
    cases = [
        (["--mask", m, "--out", str(tmp_path / "m.stl")], "unknown model format"),
        ([ "--out", str(out)], "either --background"),
        (["--mask", m, "--background", bg, "--out", str(out)], "either --background"),
        (["--mask", str(tmp_path / "missing.png"), "--out", str(out)], "missing.png"),
    ]
    Image.fromarray(np.zeros((80, 160), np.uint8)).save(tmp_path / "empty_mask.png")
    cases.append((["--mask", str(tmp_path / "empty_mask.png"), "--out", str(out)], "empty"))
    Image.fromarray(np.zeros((40, 160), np.uint8)).save(tmp_path / "small.png")
    cases.append((["--mask", str(tmp_path / "small.png"), "--out", str(out)], "160x40"))
    cases.append((["--background", str(tmp_path / "small.png"), "--out", str(out)], "same size"))
    (tmp_path / "junk.png").write_bytes(b"not a picture")
    cases.append((["--background", str(tmp_path / "junk.png"), "--out", str(out)], "junk.png"))
    cases.append((["--background", a, "--out", str(out)], "background"))  # the picture is its own background
    for args, words in cases:
        assert main(["model3d", a, *args]) == 2, args
        err = capsys.readouterr().err
        assert words in err and len(err.strip().splitlines()) == 1, (args, err)
    assert not out.exists()


@pytest.mark.parametrize("view", ["side", "top"])
def test_model_stands_on_the_ground_facing_x(tmp_path, capsys, view):
    """As people place models in 3D tools: metres, +Y up, on y = 0, centred, facing +X (the
    head, here the bar's left end, turned to +X)."""
    _scene(tmp_path)
    out = tmp_path / "model.glb"
    code = main(["model3d", str(tmp_path / "animal.png"), "--mask", str(tmp_path / "mask.png"), "--no-parts",
                 "--points", "12", "--rings", "8", "--head", "left", "--view", view, "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    g = pygltflib.GLTF2.load(str(out))
    acc = g.accessors[g.meshes[0].primitives[0].attributes.POSITION]
    node = g.nodes[0]
    lo, hi = np.add(acc.min, node.translation), np.add(acc.max, node.translation)
    assert lo[1] == pytest.approx(0.0, abs=1e-6)
    assert (lo[0] + hi[0]) / 2 == pytest.approx(0.0, abs=1e-6) and (lo[2] + hi[2]) / 2 == pytest.approx(0.0, abs=1e-6)
    assert node.translation[0] > 0.5  # the head's joint (the root's first point) is at +X
    size = hi - lo
    if view == "side":  # the bar 36 px high and 7 deep (0.5 of 14 px each way)
        assert size[1] > 2 * size[2]
    else:  # lying on the ground: its depth is its height now
        assert size[2] > 2 * size[1]
