import json

import numpy as np
import pytest
from conftest import DISCS, sky
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.io import SnapshotEntry, create_project, load_project, read_mask, save_project


@pytest.fixture
def flock(tmp_path):
    rgb, masks = sky()
    pic = tmp_path / "my sky.png"  # a space: not allowed in ids
    Image.fromarray(np.round(rgb * 255).astype(np.uint8)).save(pic)
    return create_project(tmp_path / "proj", [pic]), masks


def _ids(root):
    return [s.id for s in load_project(root).snapshots]


def test_auto_proposes_extracts_and_does_not_repeat(flock, capsys):
    p, masks = flock
    assert main(["extract", str(p.root), "--auto"]) == 0
    out = capsys.readouterr().out
    assert "my sky.png: 4 proposed, 4 new, 0 already in the project" in out
    ids = _ids(p.root)
    assert ids == [f"my_sky-auto-{k:02d}" for k in range(len(DISCS))]
    for s in load_project(p.root).snapshots:
        mask = read_mask(p.root / s.mask)
        disc = max(masks, key=lambda m: (m & mask).sum())
        assert (mask & disc).sum() / (mask | disc).sum() > 0.9
        assert (p.root / "out" / "snapshots" / f"{s.id}.png").is_file()
    doc = json.loads(p.file.read_text())
    assert all(s["box"] and not s["fg"] and s["excluded"] is False for s in doc["snapshots"])

    # the user excludes one, moves another's box a little: proposing again adds nothing
    proj = load_project(p.root)
    a, b, *rest = proj.snapshots
    x0, y0, x1, y1 = b.box
    b2 = SnapshotEntry(b.id, b.image, (x0 + 3, y0 - 2, x1 + 3, y1), fg=b.fg, bg=b.bg)
    save_project(proj.with_snapshots([SnapshotEntry(a.id, a.image, a.box, excluded=True), b2, *rest]))
    assert main(["extract", str(p.root), "--auto"]) == 0
    out = capsys.readouterr().out
    assert "4 proposed, 0 new, 4 already in the project" in out
    assert out.count("\n") == 3 and out.splitlines()[1].startswith(f"{b.id}:")  # only b re-extracted
    back = load_project(p.root)
    assert [s.id for s in back.snapshots] == ids
    assert back.snapshot(a.id).excluded and back.snapshot(b.id).box == b2.box


def test_auto_ids_do_not_collide(flock, capsys):
    p, _ = flock
    # the user already has a snapshot called like the first proposal (IoU 0.2 with a proposal)
    save_project(p.with_snapshots([SnapshotEntry("my_sky-auto-00", "my sky.png", (225, 165, 300, 235),
                                                 excluded=True)]))
    assert main(["extract", str(p.root), "--auto"]) == 0
    ids = _ids(p.root)
    assert ids[0] == "my_sky-auto-00" and ids[1:] == [f"my_sky-auto-{k:02d}" for k in range(1, 5)]


def test_auto_changes_nothing_on_error(flock, capsys):
    p, _ = flock
    save_project(p.with_snapshots([SnapshotEntry("bad", "my sky.png", (10, 10, 40, 40),
                                                 fg=(((100.0, 100.0),),))]))  # a stroke outside
    before = p.file.read_bytes()
    assert main(["extract", str(p.root), "--auto"]) == 2
    assert "snapshot bad" in capsys.readouterr().err
    assert p.file.read_bytes() == before
    assert not any((p.root / "masks").iterdir()) and not (p.root / "out" / "extract.json").exists()


def test_auto_is_for_projects(tmp_path, capsys):
    rgb, _ = sky()
    Image.fromarray(np.round(rgb * 255).astype(np.uint8)).save(tmp_path / "pic.png")
    assert main(["extract", str(tmp_path / "pic.png"), "--auto", "--out", str(tmp_path / "o")]) == 2
    assert "--auto is for a project" in capsys.readouterr().err


def test_help_has_an_example(capsys):
    assert main(["extract", "--help"]) == 0
    # (rich wraps the help to the terminal's width: COLUMNS=40 in CI)
    assert "zoopraxis extract myflock --auto" in " ".join(capsys.readouterr().out.split())
