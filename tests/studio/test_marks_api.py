"""The studio's refinement marks and per-animal settings over a project folder (FastAPI's
TestClient): stable region, appearance regions and auxiliary contours saved through
``PUT /api/refine`` and read back by ProjectFolder, refusals with nothing written, the outline
points a circle is judged against, ``zoopraxis refine`` using what was marked, strokes and
trajectories leaving their picture."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from test_api import client, folder_hash, horse_box, one, one_line  # noqa: F401  (`one` is a fixture)
from zoopraxis.cli.main import main
from zoopraxis.io import Region, read_mask
from zoopraxis.project.folder import ProjectFolder


def circle(cx: float, cy: float, r: float, n: int = 24) -> list[list[float]]:
    """A circle as the page sends it: ``n`` vertices ``[x, y]``."""
    return [[round(cx + r * math.cos(2 * math.pi * k / n), 2), round(cy + r * math.sin(2 * math.pi * k / n), 2)]
            for k in range(n)]


def test_marks_round_trip_through_the_project_folder_and_undo(gallop):
    c = client(gallop)
    stable = {"snapshot": "h00000", "polygons": [circle(120, 150, 30), circle(330, 120, 25)]}
    appearance = {"snapshot": "h00000", "polygons": [[[100, 100], [200, 100], [200, 200]]]}
    legs = [{"label": "left legs", "xy": [[150, 200], [160, 240], [170, 280]]},
            {"label": "right legs", "xy": [[250, 200], [255, 270]]}]
    r = c.put("/api/refine", json={"stable_region": stable, "appearance_regions": appearance,
                                   "auxiliary": {"h00004": legs}})
    assert r.status_code == 200, r.text
    project = ProjectFolder(gallop).project
    assert project.stable_region == Region("h00000", tuple(tuple(map(tuple, p)) for p in stable["polygons"]))
    assert project.appearance_regions.polygons == (((100.0, 100.0), (200.0, 100.0), (200.0, 200.0)),)
    assert project.auxiliary == {"h00004": legs}
    assert r.json()["project"]["stable_region"] == stable  # the page's state is what was saved

    # one snapshot's contours replaced, another's added: the rest kept; [] removes
    r = c.put("/api/refine", json={"auxiliary": {"h00002": legs[:1]}})
    assert r.status_code == 200, r.text
    assert set(ProjectFolder(gallop).project.auxiliary) == {"h00002", "h00004"}
    r = c.put("/api/refine", json={"auxiliary": {"h00004": []}, "appearance_regions": None})
    project = ProjectFolder(gallop).project
    assert r.status_code == 200 and project.auxiliary == {"h00002": legs[:1]} and project.appearance_regions is None
    assert project.stable_region is not None  # not in the body: kept

    # every edit is one step of the history
    for _ in range(2):
        assert c.post("/api/undo").status_code == 200
    project = ProjectFolder(gallop).project
    assert project.auxiliary == {"h00004": legs} and project.appearance_regions is not None
    assert c.post("/api/redo").status_code == 200
    assert set(ProjectFolder(gallop).project.auxiliary) == {"h00002", "h00004"}


@pytest.mark.parametrize("body, words", [
    ({"stable": None}, "body.stable: unknown key"),
    ({"stable_region": {"snapshot": "h00000", "polygons": [[[1, 1], [5, 5]]]}},
     "stable_region.polygons[0]: expected at least 3"),
    ({"stable_region": {"snapshot": "nobody", "polygons": [circle(50, 50, 10)]}}, "stable_region.snapshot"),
    ({"stable_region": {"snapshot": "h00000", "polygons": []}}, "stable_region.polygons: expected at least one"),
    ({"appearance_regions": {"snapshot": "h00002", "polygons": [circle(50, 50, 10)]}},
     "appearance_regions.snapshot: must be the snapshot of stable_region"),
    ({"stable_region": {"snapshot": "h00000", "polygons": [circle(20, 20, 40)]}},
     "body.stable_region.polygons[0]["),
    ({"auxiliary": {"h00004": [{"label": "outline", "xy": [[1, 1], [9, 9]]}]}}, "auxiliary.h00004[0].label"),
    ({"auxiliary": {"h00004": [{"label": "left legs", "xy": [[1, 1]]}]}}, "auxiliary.h00004[0].xy"),
    ({"auxiliary": {"h00004": [{"label": "left legs", "xy": [[1, 1], [900, 9]]}]}}, "body.auxiliary.h00004[0].xy[1]"),
    ({"auxiliary": {"nobody": []}}, "body.auxiliary.nobody: no snapshot"),
    ({"auxiliary": [1, 2]}, "body.auxiliary: expected an object"),
    ([1, 2], "body: expected a JSON object"),
])
def test_bad_marks_are_refused_422_naming_the_key_and_nothing_written(gallop, body, words):
    c = client(gallop)
    c.put("/api/refine", json={"stable_region": {"snapshot": "h00000", "polygons": [circle(120, 150, 30)]}})
    before = folder_hash(gallop)
    r = c.put("/api/refine", json=body)
    assert r.status_code == 422, r.text
    assert words in one_line(r)
    assert folder_hash(gallop) == before


def test_the_outline_points_lie_on_the_masks_edge(gallop):
    import cv2

    r = client(gallop).get("/api/outline/h00000")
    assert r.status_code == 200, r.text
    xy = np.array(r.json()["points"])
    assert xy.shape == (100, 2)
    mask = read_mask(gallop / "masks" / "h00000.png")
    edge = mask & ~cv2.erode(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    rows, cols = np.nonzero(edge)
    d = np.hypot(xy[:, None, 0] - cols[None], xy[:, None, 1] - rows[None]).min(axis=1)
    assert d.max() < 1.5  # every point on the silhouette's boundary (an independent trace of it)
    assert client(gallop).get("/api/outline/h99999").status_code == 422


def test_zoopraxis_refine_uses_the_stable_region_marked_in_the_studio(gallop, capsys):
    assert main(["refine", str(gallop)]) == 0
    auto = json.loads((gallop / "out" / "refined" / "refined.json").read_text())
    assert auto["stable"]["from"] == "auto"
    ref = auto["reference"]
    outline = np.array(client(gallop).get(f"/api/outline/{ref}").json()["points"])
    x0, y0, x1, y1 = ProjectFolder(gallop).project.snapshot(ref).box
    head = circle(x1 - 0.15 * (x1 - x0), y0 + 0.25 * (y1 - y0), 0.3 * (y1 - y0))  # the front of the horse
    from matplotlib.path import Path as Polygon

    inside = int(Polygon(head).contains_points(outline).sum())
    assert inside >= 3
    r = client(gallop).put("/api/refine", json={"stable_region": {"snapshot": ref, "polygons": [head]}})
    assert r.status_code == 200, r.text
    capsys.readouterr()
    assert main(["refine", str(gallop)]) == 0
    marked = json.loads((gallop / "out" / "refined" / "refined.json").read_text())
    assert marked["stable"]["from"] == "region" and marked["reference"] == ref
    assert abs(marked["stable"]["points"] - inside) <= 2  # what the page shows as inside is what refine takes
    other = next(s for s in marked["order"] if s != ref)
    pose = np.array(marked["snapshots"][other]["pose"])
    assert np.abs(pose - np.array(auto["snapshots"][other]["pose"])).max() > 1e-3  # fitted on other points


def test_strokes_leaving_the_picture_are_refused_and_trajectories_far_from_it(one):
    c = client(one)
    sid = c.post("/api/snapshots", json={"image": "00000.png"}).json()["id"]  # no box yet: nothing extracted
    for body, words in (({"fg": [[[10, 10], [420, 10]]]}, "body.fg[0][1]: [420.0, 10.0] is not inside the picture"),
                        ({"bg": [[[5, 5]], [[-3, 5]]]}, "body.bg[1][0]")):
        before = folder_hash(one)
        r = c.put(f"/api/snapshots/{sid}", json=body)
        assert r.status_code == 422 and words in one_line(r) and folder_hash(one) == before
    # a trajectory may lead out of the frame (one picture size), not further
    r = c.put(f"/api/snapshots/{sid}/motion", json={"trajectory": [[10, 150], [700, 150]], "speed": 50})
    assert r.status_code == 200, r.text
    before = folder_hash(one)
    r = c.put(f"/api/snapshots/{sid}/motion", json={"trajectory": [[10, 150], [900, 150]]})
    assert r.status_code == 422 and "body.trajectory[1]" in one_line(r) and folder_hash(one) == before
    assert ProjectFolder(one).project.animation.individuals[sid].trajectory[1] == (700.0, 150.0)
    # with a box, a stroke inside the picture but leaving the box is refused by the extraction
    box = horse_box()
    assert c.put(f"/api/snapshots/{sid}", json={"box": box}).status_code == 200
    before = folder_hash(one)
    r = c.put(f"/api/snapshots/{sid}", json={"fg": [[[box[0] + 20, 150], [box[0] - 5, 150]]]})
    assert r.status_code == 422 and "a fg stroke leaves the box" in one_line(r) and folder_hash(one) == before


def test_per_animal_rate_speed_scale_and_offset(gallop):
    c = client(gallop)
    r = c.put("/api/snapshots/h00002/motion", json={"rate": 2.5, "speed": 80, "scale_end": 1.25, "offset": 12})
    assert r.status_code == 200, r.text
    m = ProjectFolder(gallop).project.animation.individuals["h00002"]
    assert (m.rate, m.speed, m.scale_end, m.offset, m.trajectory) == (2.5, 80.0, 1.25, 12.0, None)
    r = c.put("/api/snapshots/h00002/motion", json={"rate": None})
    assert r.status_code == 200 and ProjectFolder(gallop).project.animation.individuals["h00002"].rate is None
    before = folder_hash(gallop)
    for body, words in (({"rate": -1}, "individuals.h00002.rate"), ({"scale_end": 0}, "individuals.h00002.scale_end"),
                        ({"phase": 0.5}, "body.phase: unknown key")):
        r = c.put("/api/snapshots/h00002/motion", json=body)
        assert r.status_code == 422 and words in one_line(r), r.text
    assert folder_hash(gallop) == before
