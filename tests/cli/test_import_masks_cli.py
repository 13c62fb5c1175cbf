import json

import numpy as np
import pytest
from conftest import sky
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.io import SnapshotEntry, create_project, load_project, mask_box, read_mask, save_project


@pytest.fixture
def pics(tmp_path):
    paths = []
    for k in range(2):
        rgb, _ = sky(k)
        p = tmp_path / f"sky{k}.png"
        Image.fromarray(np.round(rgb * 255).astype(np.uint8)).save(p)
        paths.append(p)
    return paths


def _state(root):
    """Every file of a project and its bytes."""
    return {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_round_trip_and_imported_masks_stay(tmp_path, pics, capsys):
    a = create_project(tmp_path / "a", [pics[0]])
    assert main(["extract", str(a.root), "--auto"]) == 0
    exported = {s.id: read_mask(a.root / s.mask) for s in load_project(a.root).snapshots}
    b = create_project(tmp_path / "b", [pics[0]])
    capsys.readouterr()
    assert main(["import-masks", str(b.root), str(a.root)]) == 0  # a project: its masks/
    assert capsys.readouterr().out.count("added:") == len(exported)
    back = load_project(b.root)
    assert [s.id for s in back.snapshots] == sorted(exported)
    for s in back.snapshots:
        mask = read_mask(b.root / s.mask)
        assert (mask == exported[s.id]).all()
        assert s.box == tuple(float(v) for v in mask_box(mask)) and s.image == "sky0.png"
        cut = np.asarray(Image.open(b.root / "out" / "snapshots" / f"{s.id}.png"))
        # the mask's box grown by the edge matte's 3 px outside band, within the picture
        (r0, c0), (r1, c1) = np.argwhere(mask).min(axis=0), np.argwhere(mask).max(axis=0)
        h, w = mask.shape
        assert cut.shape == (min(h - 1, r1 + 3) - max(0, r0 - 3) + 1, min(w - 1, c1 + 3) - max(0, c0 - 3) + 1, 4)
        assert ((cut[..., 3] > 0) & (cut[..., 3] < 255)).any() and (cut[..., 3] == 255).sum() <= mask.sum()

    # a later extract leaves the imported masks alone ...
    before = _state(b.root)
    assert main(["extract", str(b.root)]) == 0
    assert "up to date: " + " ".join(sorted(exported)) in capsys.readouterr().out
    assert _state(b.root) == before
    # ... until a box changes (that one is extracted again), or --force
    first = back.snapshots[0]
    x0, y0, x1, y1 = first.box
    save_project(back.with_snapshots([SnapshotEntry(first.id, first.image, (x0 - 5, y0 - 5, x1 + 5, y1 + 5)),
                                      *back.snapshots[1:]]))
    assert main(["extract", str(b.root)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{first.id}: box") and "up to date" in out
    assert main(["extract", str(b.root), "--force"]) == 0
    assert "up to date" not in capsys.readouterr().out


def test_replacing_a_mask_keeps_the_snapshot(tmp_path, pics, capsys):
    p = create_project(tmp_path / "p", [pics[0], pics[1]])
    snaps = [SnapshotEntry("bird", "sky1.png", (150, 95, 195, 145), fg=(((170.0, 120.0),),), excluded=True),
             SnapshotEntry("nobox", "sky1.png", one_animal=True, brush=6.0)]
    save_project(p.with_snapshots(snaps))
    src = tmp_path / "in"
    src.mkdir()
    m = np.zeros((240, 360), np.uint8)
    m[100:140, 150:190] = 255
    Image.fromarray(m).convert("RGBA").save(src / "bird.png")  # RGBA, opaque: grey decides
    rgba = np.zeros((240, 360, 4), np.uint8)
    rgba[10:20, 30:35, 3] = 255  # alpha marks the animal
    Image.fromarray(rgba).save(src / "nobox.png")
    assert main(["import-masks", str(p.root), str(src)]) == 0  # no new ids: no --image needed
    assert capsys.readouterr().out.count("replaced:") == 2
    back = load_project(p.root)
    assert back.snapshot("bird") == snaps[0]  # box, strokes, flag kept
    assert back.snapshot("nobox").box == (30.0, 10.0, 34.0, 19.0)
    assert back.snapshot("nobox").one_animal and back.snapshot("nobox").brush == 6.0  # its flags stay with the box
    assert read_mask(p.root / "masks" / "bird.png").sum() == 40 * 40


def test_image_option(tmp_path, pics, capsys):
    p = create_project(tmp_path / "p", pics)
    src = tmp_path / "in"
    src.mkdir()
    m = np.zeros((240, 360), bool)
    m[50:60, 70:100] = True
    Image.fromarray(m).save(src / "new1.png")
    before = _state(p.root)
    assert main(["import-masks", str(p.root), str(src)]) == 2
    err = capsys.readouterr().err
    assert "2 pictures" in err and "--image" in err and "new1" in err
    assert main(["import-masks", str(p.root), str(src), "--image", "nope.png"]) == 2
    assert "'nope.png' is not one of the project's pictures (sky0.png, sky1.png)" in capsys.readouterr().err
    assert _state(p.root) == before
    assert main(["import-masks", str(p.root), str(src), "--image", "sky1.png"]) == 0
    assert load_project(p.root).snapshot("new1").image == "sky1.png"


@pytest.mark.parametrize("case", ["size", "empty", "name"])
def test_bad_masks_change_nothing(tmp_path, pics, capsys, case):
    p = create_project(tmp_path / "p", [pics[0]])
    src = tmp_path / "in"
    src.mkdir()
    good = np.zeros((240, 360), bool)
    good[5:20, 5:20] = True
    Image.fromarray(good).save(src / "a_good.png")
    name = {"size": "b.png", "empty": "b.png", "name": "b b.png"}[case]
    bad = np.zeros((100, 120), bool) if case == "size" else np.zeros((240, 360), bool)
    bad[:3, :3] = case != "empty"
    Image.fromarray(bad).save(src / name)
    before = _state(p.root)
    assert main(["import-masks", str(p.root), str(src)]) == 2
    err = capsys.readouterr().err
    assert name in err and err.count("\n") == 1
    assert {"size": "120x100 but its picture sky0.png is 360x240", "empty": "the mask is empty",
            "name": "not a valid snapshot id"}[case] in err
    assert _state(p.root) == before


def test_no_masks_and_help(tmp_path, pics, capsys):
    p = create_project(tmp_path / "p", [pics[0]])
    (tmp_path / "empty").mkdir()
    assert main(["import-masks", str(p.root), str(tmp_path / "empty")]) == 2
    assert "no masks found" in capsys.readouterr().err
    assert main(["import-masks", "--help"]) == 0
    assert "Example: zoopraxis import-masks" in " ".join(capsys.readouterr().out.split())  # rich wraps help


def test_extract_cache_keeps_other_entries(tmp_path, pics):
    p = create_project(tmp_path / "p", [pics[0]])
    src = tmp_path / "in"
    src.mkdir()
    m = np.zeros((240, 360), bool)
    m[50:60, 70:100] = True
    Image.fromarray(m).save(src / "one.png")
    (p.root / "out" / "extract.json").write_text(json.dumps({"other": "k"}))
    assert main(["import-masks", str(p.root), str(src)]) == 0
    assert set(json.loads((p.root / "out" / "extract.json").read_text())) == {"one", "other"}
