"""A stroke through the studio's route (``PUT /api/snapshots/{sid}``) reuses the box-only
state its box left in the cache, writes only the edited snapshot's files, and gives the mask
a fresh extraction gives (functional only: the timing is in the report, not asserted)."""

from __future__ import annotations

import numpy as np
import pytest
from fastapi.testclient import TestClient

from zoopraxis.extract import BoxCut, BoxCutCache
from zoopraxis.extract import _boxcut
from zoopraxis.io import create_project, read_mask, read_picture, to_uint8
from zoopraxis.studio import create_app

from test_api import GALLOP, PORT, URL, horse_box


@pytest.fixture
def fresh_cache(monkeypatch):
    cache = BoxCutCache()
    monkeypatch.setattr(_boxcut, "CACHE", cache)
    return cache


def test_a_stroke_reuses_the_state_and_writes_only_its_snapshot(tmp_path, fresh_cache):
    root = create_project(tmp_path / "two", [GALLOP / "frames" / "00000.png", GALLOP / "frames" / "00001.png"]).root
    c = TestClient(create_app(root, port=PORT), base_url=URL)
    box = horse_box()
    a = c.post("/api/snapshots", json={"image": "00000.png", "box": box}).json()["id"]
    b = c.post("/api/snapshots", json={"image": "00001.png", "box": box}).json()["id"]
    assert (fresh_cache.misses, fresh_cache.hits) == (2, 0)
    other = {p: p.read_bytes() for p in (root / "masks" / f"{b}.png", root / "out" / "snapshots" / f"{b}.png")}
    stamps = {p: p.stat().st_mtime_ns for p in other}
    strokes = []
    for k in range(3):  # strokes in sequence, each a hit on the state the box made
        strokes.append([[box[0] + 4 + 6 * k, box[1] + 4]])
        r = c.put(f"/api/snapshots/{a}", json={"bg": strokes})
        assert r.status_code == 200, r.text
        assert r.json()["extraction"]["id"] == a and r.json()["extraction"]["seconds"] > 0
    assert (fresh_cache.misses, fresh_cache.hits) == (2, 3)
    assert {p: p.read_bytes() for p in other} == other and {p: p.stat().st_mtime_ns for p in other} == stamps
    picture = read_picture(root / "images" / "00000.png").rgb
    alone = BoxCut(to_uint8(picture), box).cut(bg=[[tuple(p) for p in line] for line in strokes])
    assert np.array_equal(read_mask(root / "masks" / f"{a}.png"), alone.mask)
    # a box moved is another state
    moved = [box[0] + 10, box[1], box[2], box[3]]
    assert c.put(f"/api/snapshots/{a}", json={"box": moved, "bg": []}).status_code == 200
    assert fresh_cache.misses == 3
