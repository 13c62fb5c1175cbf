"""The studio's path override over the API: ``POST /api/order/energy`` (the energy of a
candidate path, nothing written) and ``PUT /api/order`` (the override saved as
``motion.json``), their refusals with nothing written, and "Run ordering" putting the
optimiser's path back."""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from zoopraxis.io import atomic_write_json, create_project, read_motion
from zoopraxis.project.import_masks import import_masks
from zoopraxis.studio import create_app

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
PORT = 8765


def folder_hash(root: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        h.update(str(p.relative_to(root)).encode())
        if p.is_file():
            h.update(p.read_bytes())
    return h.hexdigest()


@pytest.fixture(scope="module")
def ordered_once(tmp_path_factory):
    """The 13 Muybridge plates with their masks, ordered once (motion.json, graph.json)."""
    from zoopraxis.project.order import current_motion

    frames = sorted((GALLOP / "frames").glob("*.png"))
    root = create_project(tmp_path_factory.mktemp("gallop") / "gallop", frames).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": f.stem, "image": f.name} for f in frames]
    atomic_write_json(root / "project.json", doc)
    import_masks(root, GALLOP / "masks")
    current_motion(root)
    return root


@pytest.fixture
def gallop(ordered_once, tmp_path):
    root = tmp_path / "gallop"
    shutil.copytree(ordered_once, root)
    return root, TestClient(create_app(root, port=PORT), base_url=f"http://127.0.0.1:{PORT}")


def test_the_energy_of_a_candidate_path_and_nothing_written(gallop):
    from zoopraxis.project.override import path_energy_of

    root, c = gallop
    motion = read_motion(root / "out" / "motion.json")
    before = folder_hash(root)
    r = c.post("/api/order/energy", json={"order": list(motion.order), "cycle": motion.cycle})
    assert r.status_code == 200, r.text
    got = r.json()
    assert abs(got["energy"]["total"] - motion.energy["total"]) < 1e-6
    assert got["optimised"]["order"] == list(motion.order)
    worse = list(motion.order)
    worse[1], worse[7] = worse[7], worse[1]
    w = c.post("/api/order/energy", json={"order": worse, "cycle": "full"}).json()
    want, _ = path_energy_of(root, worse, "full")
    assert w["energy"] == want.to_dict() and w["energy"]["total"] > got["energy"]["total"]
    half = c.post("/api/order/energy", json={"order": worse[:5], "cycle": "half"}).json()
    assert half["energy"]["total"] != w["energy"]["total"]
    assert folder_hash(root) == before


def test_saving_a_path_writes_motion_json_and_run_ordering_puts_the_optimisers_back(gallop):
    root, c = gallop
    optimiser = read_motion(root / "out" / "motion.json")
    user = list(optimiser.order)[:10]
    user[0], user[3] = user[3], user[0]
    steps = c.get("/api/project").json()["history"]["steps"]
    r = c.put("/api/order", json={"order": user, "cycle": "half"})
    assert r.status_code == 200, r.text
    got = r.json()
    saved = read_motion(root / "out" / "motion.json")
    assert saved.override and list(saved.order) == user and saved.cycle == "half"
    assert got["motion"]["order"] == user and got["motion"]["override"] is True
    assert got["energy"] == saved.energy and saved.energy["total"] > optimiser.energy["total"]
    assert set(saved.tree) == set(optimiser.snapshots) - set(user)
    assert got["history"]["steps"] == steps  # motion.json is not in the history (project.json is)
    png = root / "out" / "graph.png"  # the graph drawn with the user's path
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "graph.png" in got["files"]
    from PIL import Image

    with Image.open(png) as im:
        assert im.size[0] > 400
    r = c.post("/api/order")
    assert r.status_code == 200, r.text
    back = read_motion(root / "out" / "motion.json")
    assert not back.override and back.order == optimiser.order


@pytest.mark.parametrize("body, status, words", [
    ({"order": ["00000", "../x"], "cycle": "half"}, 400, "body.order[1]: '../x' is not a snapshot id"),
    ({"order": ["00000", "zzz"], "cycle": "half"}, 422, "order[1]: 'zzz' is not a snapshot"),
    ({"order": ["00000", "00001", "00000"], "cycle": "full"}, 422, "order[2]: '00000' is already order[0]"),
    ({"order": ["00000", "00001"], "cycle": "full"}, 422, "a full cycle needs at least 3"),
    ({"order": ["00000", "00001"], "cycle": "loop"}, 422, "cycle: expected 'half' or 'full'"),
    ({"order": ["00000", "00001"]}, 422, "body.cycle: missing"),
    ({"order": ["00000", "00001"], "cycle": "half", "energy": 1}, 422, "body.energy: unknown key"),
    ({"order": "00000", "cycle": "half"}, 422, "body.order: expected a list"),
    ({"order": [1, 2], "cycle": "half"}, 422, "body.order[0]: expected a snapshot id"),
    ([1, 2], 422, "body: expected an object"),
])
def test_bad_paths_are_refused_in_one_line_and_nothing_written(gallop, body, status, words):
    root, c = gallop
    before = folder_hash(root)
    for method, path in (("POST", "/api/order/energy"), ("PUT", "/api/order")):
        r = c.request(method, path, json=body)
        assert r.status_code == status, (method, r.text)
        detail = r.json()["detail"]
        assert words in detail and "\n" not in detail
    assert c.put("/api/order", content=b"order", headers={"content-type": "text/plain"}).status_code == 415
    assert folder_hash(root) == before


def test_an_excluded_snapshot_cannot_be_put_on_the_path(gallop):
    root, c = gallop
    r = c.put("/api/snapshots/00004", json={"excluded": True})
    assert r.status_code == 200, r.text
    before = (root / "out" / "motion.json").read_bytes()
    r = c.put("/api/order", json={"order": ["00000", "00004", "00008"], "cycle": "full"})
    assert r.status_code == 422 and "order[1]: snapshot '00004' is excluded" in r.json()["detail"]
    assert (root / "out" / "motion.json").read_bytes() == before
