"""zoopraxis skeleton MASK --points K --json FILE."""

import json

import numpy as np
from PIL import Image

from zoopraxis.cli.main import main


def test_skeleton_writes_points_radii_spacing(tmp_path, capsys):
    m = np.zeros((60, 120), np.uint8)
    m[20:40, 10:110] = 255
    Image.fromarray(m).save(tmp_path / "bar.png")
    out = tmp_path / "sk.json"
    assert main(["skeleton", str(tmp_path / "bar.png"), "--points", "6", "--json", str(out), "--head", "right"]) == 0
    got = json.loads(out.read_text())
    assert sorted(got) == ["points", "radii", "spacing"]
    pts = np.array(got["points"])
    assert pts.shape == (6, 2) and len(got["radii"]) == 6
    assert pts[0, 0] > pts[-1, 0]  # head first: the right end
    assert np.allclose(np.linalg.norm(np.diff(pts, axis=0), axis=1), got["spacing"], rtol=1e-6)
    assert "6 points" in capsys.readouterr().out


def test_skeleton_bad_input_exits_2(tmp_path, capsys):
    out = tmp_path / "sk.json"
    assert main(["skeleton", str(tmp_path / "missing.png"), "--json", str(out)]) == 2
    assert "missing.png" in capsys.readouterr().err
    Image.fromarray(np.zeros((10, 10), np.uint8)).save(tmp_path / "empty.png")
    assert main(["skeleton", str(tmp_path / "empty.png"), "--json", str(out)]) == 2
    err = capsys.readouterr().err
    assert "empty.png" in err and "empty" in err and len(err.strip().splitlines()) == 1
    (tmp_path / "junk.png").write_bytes(b"not a picture")
    assert main(["skeleton", str(tmp_path / "junk.png"), "--json", str(out)]) == 2
    m = np.full((10, 10), 255, np.uint8)
    Image.fromarray(m).save(tmp_path / "full.png")
    assert main(["skeleton", str(tmp_path / "full.png"), "--head", "3,x", "--json", str(out)]) == 2
    assert "--head" in capsys.readouterr().err
    assert not out.exists()
