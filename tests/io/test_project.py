import json
import shutil

import numpy as np
import pytest
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.errors import InputFileError
from zoopraxis.io import (
    SCHEMA_VERSION,
    SnapshotEntry,
    create_project,
    load_project,
    parse_project,
    save_project,
)


@pytest.fixture
def pictures(tmp_path):
    paths = []
    for k in range(2):
        p = tmp_path / f"herd{k}.png"
        Image.fromarray(np.full((40, 60, 3), 50 * k, np.uint8)).save(p)
        paths.append(p)
    return paths


def test_create_and_round_trip(tmp_path, pictures):
    p = create_project(tmp_path / "proj", pictures)
    assert sorted(x.name for x in p.root.iterdir()) == ["images", "masks", "out", "project.json"]
    assert sorted(x.name for x in (p.root / "images").iterdir()) == ["herd0.png", "herd1.png"]
    snap = SnapshotEntry("a1", "herd0.png", box=(1, 2, 30, 20), fg=(((5.0, 6.0),),), excluded=True)
    p = p.with_snapshots([snap])
    save_project(p)
    back = load_project(p.root)
    assert back.snapshots == (snap,) and back.images == ("herd0.png", "herd1.png")
    assert json.loads(p.file.read_text())["schema_version"] == SCHEMA_VERSION


def test_create_refuses_without_writing(tmp_path, pictures):
    bad = tmp_path / "bad.png"
    bad.write_text("nope")
    with pytest.raises(InputFileError, match="bad.png"):
        create_project(tmp_path / "p2", [pictures[0], bad])
    assert not (tmp_path / "p2").exists()
    assert not any(x.name.startswith(".p2") for x in tmp_path.iterdir())
    (tmp_path / "used").mkdir()
    (tmp_path / "used" / "x").write_text("x")
    with pytest.raises(InputFileError, match="already exists"):
        create_project(tmp_path / "used", pictures)


def _doc(**over):
    doc = {"schema_version": 1, "images": ["a.png"],
           "snapshots": [{"id": "s1", "image": "a.png", "box": [0, 0, 10, 10]}]}
    doc.update(over)
    return doc


@pytest.mark.parametrize("doc, where", [
    (_doc(colour="red"), "colour: unknown key"),
    (_doc(snapshots=[{"id": "s1", "image": "a.png", "boxx": [0, 0, 1, 1]}]), "snapshots[0].boxx: unknown key"),
    (_doc(snapshots=[{"id": "s1", "image": "a.png", "box": [0, 0, 1]}]), "snapshots[0].box"),
    (_doc(snapshots=[{"id": "s1", "image": "a.png", "box": [5, 0, 1, 9]}]), "x0 < x1"),
    (_doc(snapshots=[{"id": "s1", "image": "b.png"}]), "not one of the project's images"),
    (_doc(snapshots=[{"id": "s1", "image": "a.png", "excluded": "yes"}]), "snapshots[0].excluded: expected true or false"),
    (_doc(snapshots=[{"id": "s 1", "image": "a.png"}]), "not a valid id"),
    (_doc(snapshots=[{"id": "s1", "image": "a.png"}, {"id": "s1", "image": "a.png"}]), "used twice"),
    (_doc(seed=True), "seed: expected an integer"),
    (_doc(cycle="sideways"), "cycle: expected one of"),
    (_doc(schema_version=99), "newer than this zoopraxis reads"),
    ({"images": []}, "missing"),
    (_doc(auxiliary={"zz": []}), "auxiliary.zz: no snapshot"),
    (_doc(images=["../x.png"]), "plain file name"),
])
def test_validation_names_the_key(tmp_path, doc, where):
    with pytest.raises(InputFileError, match=None) as err:
        parse_project(doc, tmp_path)
    assert where in str(err.value)


def test_order_on_a_project(data_dir, tmp_path, capsys):
    frames = data_dir / "muybridge" / "horse_gallop"
    root = tmp_path / "gallop"
    p = create_project(root, [frames / "frames" / "00000.png", frames / "frames" / "00001.png"])
    snaps = []
    for k in range(13):  # two pictures, one pool of snapshots
        shutil.copy(frames / "masks" / f"{k:05d}.png", root / "masks" / f"h{k:02d}.png")
        snaps.append(SnapshotEntry(f"h{k:02d}", f"0000{k % 2}.png", excluded=(k == 5)))
    save_project(p.with_snapshots(snaps))
    assert main(["order", str(root)]) == 0
    doc = json.loads((root / "out" / "motion.json").read_text())
    assert "h05" not in doc["snapshots"] and len(doc["snapshots"]) == 12
    assert doc["cycle"] == "full"
    (root / "masks" / "h03.png").unlink()
    assert main(["order", str(root)]) == 2
    assert "h03" in capsys.readouterr().err


def test_cli_new(tmp_path, pictures, capsys):
    assert main(["new", str(tmp_path / "herd"), *map(str, pictures)]) == 0
    assert load_project(tmp_path / "herd").images == ("herd0.png", "herd1.png")
    assert main(["new", str(tmp_path / "herd2"), str(tmp_path / "missing.jpg")]) == 2
    assert "missing.jpg: no such file" in capsys.readouterr().err
    assert not (tmp_path / "herd2").exists()
