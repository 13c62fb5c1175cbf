"""zoopraxis refine PROJECT on real pictures (Muybridge's gallop, one frame a picture)."""

import json
from dataclasses import replace

import pytest
from PIL import Image

from conftest import GALLOP_FRAMES

from zoopraxis.cli.main import main
from zoopraxis.errors import InputFileError
from zoopraxis.io import Region, load_project, save_project

def _files(folder):
    return {q.name: q.read_bytes() for q in sorted(folder.glob("*"))}


def test_refine_writes_the_refined_snapshots_and_refuses_bad_regions(gallop, capsys):
    assert main(["refine", str(gallop)]) == 0
    out = capsys.readouterr().out
    assert "was missing or stale" in out and "pose:       auto: affine" in out and "chosen from the data" in out
    folder = gallop / "out" / "refined"
    doc = json.loads((folder / "refined.json").read_text())
    order = json.loads((gallop / "out" / "motion.json").read_text())["order"]
    assert doc["order"] == order and set(order) <= {f"h{f}" for f in GALLOP_FRAMES}
    def look(path):
        with Image.open(path) as im:
            return im.size, im.mode

    assert {look(folder / f"{sid}.png") for sid in order} == {(tuple(doc["canvas"]["size"]), "RGBA")}
    for name in ("sheet.png", "trajectories.png"):
        assert look(folder / name)[0][0] > 200
    assert doc["stable"]["from"] == "auto" and doc["morphology"]["control_points"] == (4 if len(order) > 4 else 0)
    before = _files(folder)

    # a stable region that holds no outline point: exit 2, one line naming the snapshot, nothing changed
    project = load_project(gallop)
    ref = order[0]
    nowhere = Region(ref, (((0.0, 0.0), (3.0, 0.0), (3.0, 3.0)),))
    save_project(replace(project, stable_region=nowhere))
    capsys.readouterr()
    assert main(["refine", str(gallop)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and ref in err and "outline points" in err
    assert _files(folder) == before

    # regions on the upper half of the reference: affine pose on them, appearance moved to the others
    x0, y0, x1, y1 = project.snapshot(ref).box
    upper = ((x0 - 2, y0 - 2), (x1 + 2, y0 - 2), (x1 + 2, (y0 + y1) / 2), (x0 - 2, (y0 + y1) / 2))
    save_project(replace(project, stable_region=Region(ref, (upper,)), appearance_regions=Region(ref, (upper,))))
    assert main(["refine", str(gallop), "--json", str(gallop / "r.json")]) == 0
    doc = json.loads((gallop / "r.json").read_text())
    assert doc["pose"]["model"] == "auto" and doc["stable"]["from"] == "region"
    assert doc["pose"]["used"][ref] == "identity" and set(doc["pose"]["used"].values()) <= {"identity", "affine", "similarity"}
    assert sorted(doc["appearance"]) == sorted(s for s in doc["snapshots"] if s != ref)  # branches too

    # excluding a snapshot makes motion.json stale: ordered again, its refined picture removed
    gone = order[-1]
    project = load_project(gallop)
    save_project(project.with_snapshots([replace(s, excluded=s.id == gone) for s in project.snapshots]))
    capsys.readouterr()
    assert main(["refine", str(gallop)]) == 0
    assert "was missing or stale" in capsys.readouterr().out
    assert not (folder / f"{gone}.png").exists()
    assert gone not in json.loads((folder / "refined.json").read_text())["order"]


def test_regions_on_an_excluded_snapshot_are_refused(gallop, capsys):
    project = load_project(gallop)
    first = project.snapshots[0]
    tri = (((0.0, 0.0), (50.0, 0.0), (0.0, 50.0)),)
    save_project(replace(project.with_snapshots([replace(first, excluded=True), *project.snapshots[1:]]),
                         stable_region=Region(first.id, tri)))
    assert main(["refine", str(gallop)]) == 2
    assert "excluded" in capsys.readouterr().err


def test_region_schema_errors_name_the_key(gallop):
    from zoopraxis.io import parse_project

    doc = json.loads((gallop / "project.json").read_text())
    bad = [({"snapshot": "nobody", "polygons": [[[0, 0], [1, 0], [0, 1]]]}, "no snapshot"),
           ({"snapshot": "h00000", "polygons": [[[0, 0], [1, 0]]]}, "at least 3"),
           ({"snapshot": "h00000", "polygons": []}, "at least one polygon"),
           ({"snapshot": "h00000"}, "polygons: missing")]
    for region, why in bad:
        with pytest.raises(InputFileError, match=why):
            parse_project({**doc, "stable_region": region}, gallop)
    with pytest.raises(InputFileError, match="must be the snapshot of stable_region"):
        parse_project({**doc, "stable_region": {"snapshot": "h00000", "polygons": [[[0, 0], [9, 0], [0, 9]]]},
                       "appearance_regions": {"snapshot": "h00002", "polygons": [[[0, 0], [9, 0], [0, 9]]]}}, gallop)
