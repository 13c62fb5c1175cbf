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


def _anim(**over):
    return _doc(animation=over)


def _walker(**over):
    return _doc(animation={"individuals": {"s1": over}})


BAD_ANIMATION = [  # (document, the key it names, the reason)
    (_anim(fps=0), "animation.fps", "expected a number > 0, got 0"),
    (_anim(fps=-25), "animation.fps", "> 0"),
    (_anim(fps="25"), "animation.fps", "expected a number"),
    (_anim(fps=True), "animation.fps", "expected a number"),
    (_anim(fps=float("inf")), "animation.fps", "> 0, got inf"),
    (_anim(fps=float("nan")), "animation.fps", "> 0, got nan"),
    (_anim(seconds=0), "animation.seconds", "> 0"),
    (_anim(seconds=-1.5), "animation.seconds", "> 0"),
    (_anim(rate=-0.5), "animation.rate", ">= 0"),
    (_anim(blur=0), "animation.blur", "at least 1 sample, got 0"),
    (_anim(blur=2.5), "animation.blur", "expected an integer"),
    (_anim(blur=True), "animation.blur", "expected an integer"),
    (_anim(shutter=-0.1), "animation.shutter", "in [0, 1], got -0.1"),
    (_anim(shutter=1.5), "animation.shutter", "in [0, 1]"),
    (_anim(dissolve=0), "animation.dissolve", "in (0, 1], got 0"),
    (_anim(dissolve=1.2), "animation.dissolve", "in (0, 1]"),
    (_anim(coat="fur"), "animation.coat", "expected morph or own, got 'fur'"),
    (_anim(background="../sky.png"), "animation.background", "plain file name"),
    (_anim(background=".sky.png"), "animation.background", "plain file name"),
    (_anim(background=3), "animation.background", "a file name in images/"),
    (_anim(loop="yes"), "animation.loop", "true or false"),
    (_anim(reverse=1), "animation.reverse", "true or false"),
    (_anim(speed=3), "animation.speed", "unknown key"),
    (_anim(individuals=[]), "animation.individuals", "expected an object"),
    (_anim(individuals={"nobody": {}}), "animation.individuals.nobody", "no snapshot has this id"),
    (_walker(colour="red"), "animation.individuals.s1.colour", "unknown key"),
    (_walker(trajectory=[[0, 0]]), "animation.individuals.s1.trajectory", "at least 2 distinct points"),
    (_walker(trajectory=[[5, 5], [5, 5]]), "animation.individuals.s1.trajectory", "at least 2 distinct points"),
    (_walker(trajectory=[[0, 0], [1]]), "animation.individuals.s1.trajectory[1]", "an [x, y] point"),
    (_walker(trajectory=[]), "animation.individuals.s1.trajectory", "at least one point"),
    (_walker(end="bounce"), "animation.individuals.s1.end", "expected one of stop, return, wrap, got 'bounce'"),
    (_walker(speed=-40), "animation.individuals.s1.speed", ">= 0, got -40"),
    (_walker(rate=-1), "animation.individuals.s1.rate", ">= 0"),
    (_walker(scale_end=0), "animation.individuals.s1.scale_end", "> 0, got 0"),
    (_walker(offset="far"), "animation.individuals.s1.offset", "expected a number"),
    (_walker(smooth="no"), "animation.individuals.s1.smooth", "true or false"),
    (_walker(closed=0), "animation.individuals.s1.closed", "true or false"),
    (_walker(follow=None), "animation.individuals.s1.follow", "true or false"),
    (_walker(anchor="on"), "animation.individuals.s1.anchor", "true or false"),
]


@pytest.mark.parametrize("doc, where, why", BAD_ANIMATION, ids=[f"{w}:{y[:20]}" for _, w, y in BAD_ANIMATION])
def test_animation_range_checks_name_the_key(tmp_path, doc, where, why):
    with pytest.raises(InputFileError) as err:
        parse_project(doc, tmp_path)
    assert f"project.json: {where}: " in str(err.value) and why in str(err.value), str(err.value)


def test_animation_edges_of_the_ranges_are_accepted(tmp_path):
    """The ends of every range that includes them: rate and speed 0 (standing still),
    shutter 0 and 1, dissolve 1 (the paper's), blur 1 (none); values come back as given."""
    doc = _doc(animation={"fps": 0.5, "seconds": 0.1, "rate": 0, "blur": 1, "shutter": 0, "dissolve": 1,
                          "coat": "own", "loop": True, "reverse": True,
                          "individuals": {"s1": {"trajectory": [[0, 0], [10, 0]], "speed": 0, "rate": 0,
                                                 "scale_end": 0.01, "offset": -5, "end": "wrap"}}})
    a = parse_project(doc, tmp_path).animation
    assert (a.fps, a.seconds, a.rate, a.blur, a.shutter, a.dissolve, a.coat, a.loop, a.reverse) == \
        (0.5, 0.1, 0.0, 1, 0.0, 1.0, "own", True, True)
    m = a.individuals["s1"]
    assert (m.speed, m.rate, m.scale_end, m.offset, m.end, m.trajectory) == (0.0, 0.0, 0.01, -5.0, "wrap",
                                                                            ((0.0, 0.0), (10.0, 0.0)))
    assert parse_project(_anim(shutter=1), tmp_path).animation.shutter == 1.0
    assert parse_project(_doc(), tmp_path).animation == type(a)()  # every key optional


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
