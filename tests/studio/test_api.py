"""The studio's API over a project folder (FastAPI's TestClient): extraction, security
refusals with nothing written, undo byte for byte, ordering as the project layer orders."""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

import io

from PIL import Image

from zoopraxis.io import atomic_write_json, create_project, decode_picture, encode_png, read_mask
from zoopraxis.project.import_masks import import_masks
from zoopraxis.studio import create_app
from zoopraxis.studio.security import JSON_LIMIT, UPLOAD_LIMIT

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
PORT = 8765
URL = f"http://127.0.0.1:{PORT}"


def folder_hash(root: Path) -> str:
    """Every file's path and bytes under ``root`` (what a refused request must not change)."""
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        h.update(str(p.relative_to(root)).encode())
        if p.is_file() and not p.is_symlink():
            h.update(p.read_bytes())
    return h.hexdigest()


def client(root: Path) -> TestClient:
    return TestClient(create_app(root, port=PORT), base_url=URL)


@pytest.fixture
def one(tmp_path) -> Path:
    """A project of one Muybridge plate (400x300) without snapshots."""
    return create_project(tmp_path / "one", [GALLOP / "frames" / "00000.png"]).root


@pytest.fixture
def gallop(tmp_path) -> Path:
    """A project of the 13 Muybridge plates, one snapshot each, with their masks imported."""
    frames = sorted((GALLOP / "frames").glob("*.png"))
    root = create_project(tmp_path / "gallop", frames).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": f.stem, "image": f.name} for f in frames]
    atomic_write_json(root / "project.json", doc)
    import_masks(root, GALLOP / "masks")
    return root


def horse_box() -> list[float]:
    """The box of plate 0's horse from its mask, grown by 8 px."""
    m = read_mask(GALLOP / "masks" / "00000.png")
    rows, cols = np.nonzero(m)
    h, w = m.shape
    return [float(max(0, cols.min() - 8)), float(max(0, rows.min() - 8)),
            float(min(w - 1, cols.max() + 8)), float(min(h - 1, rows.max() + 8))]


def one_line(response) -> str:
    detail = response.json()["detail"]
    assert isinstance(detail, str) and "\n" not in detail and detail
    return detail


def test_a_box_gives_a_mask_and_its_png(one):
    c = client(one)
    r = c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()})
    assert r.status_code == 200, r.text
    data = r.json()
    sid = data["id"]
    assert data["extraction"]["id"] == sid and data["extraction"]["seconds"] > 0
    mask_file = one / "masks" / f"{sid}.png"
    assert mask_file.is_file() and (one / "out" / "snapshots" / f"{sid}.png").is_file()
    entry = next(s for s in data["snapshots"] if s["id"] == sid)
    assert entry["has_mask"] and entry["fresh"] and entry["box"] == horse_box()
    got = c.get(entry["mask"])
    assert got.status_code == 200 and got.headers["content-type"] == "image/png"
    assert got.content == mask_file.read_bytes()
    # the mask found covers most of the horse the plate's own mask marks, and little else
    found, truth = read_mask(mask_file), read_mask(GALLOP / "masks" / "00000.png")
    assert (found & truth).sum() / (found | truth).sum() > 0.7
    overlay = decode_picture(Image.open(io.BytesIO(c.get(entry["overlay"]).content)))
    assert overlay.alpha is not None and ((overlay.alpha > 0) == found).mean() > 0.99
    saved = json.loads((one / "project.json").read_text())
    assert saved["snapshots"][0]["box"] == horse_box()
    # a foreground dot refines it, through the same route
    r = c.put(f"/api/snapshots/{sid}", json={"fg": [[[200.0, 150.0]]]})
    assert r.status_code == 200, r.text and r.json()["extraction"]["id"] == sid


def test_a_foreign_host_or_origin_is_refused_and_nothing_written(one):
    c = client(one)
    before = folder_hash(one)
    for headers in ({"host": "evil.example"}, {"host": f"evil.example:{PORT}"}, {"host": "127.0.0.1:9999"},
                    {"origin": "http://evil.example"}, {"origin": "null"}, {"origin": f"https://127.0.0.1:{PORT}"},
                    {"sec-fetch-site": "cross-site"}, {"sec-fetch-site": "same-site"}):
        for method, path, body in (("GET", "/api/project", None), ("GET", "/", None),
                                   ("POST", "/api/snapshots", {"image": "00000.png", "box": horse_box()}),
                                   ("PUT", "/api/settings", {"seed": 3}), ("POST", "/api/undo", None)):
            r = c.request(method, path, json=body, headers=headers)
            assert r.status_code == 403, (headers, path, r.text)
            assert "not this studio" in one_line(r) or "other sites" in one_line(r)
    assert folder_hash(one) == before
    # its own address is served, under every name of the loopback
    for host in (f"127.0.0.1:{PORT}", f"localhost:{PORT}"):
        for site in ("same-origin", "none"):
            assert c.get("/api/project", headers={"host": host, "origin": f"http://{host}",
                                                  "sec-fetch-site": site}).status_code == 200


def test_paths_outside_the_project_are_refused(one, tmp_path):
    outside = tmp_path / "secret.png"
    outside.write_bytes(encode_png(np.zeros((2, 2, 3), np.uint8)))
    os.symlink(outside, one / "images" / "link.png")
    os.symlink(tmp_path, one / "out" / "up")
    c = client(one)
    before = folder_hash(one)
    for path, status in (("/api/files/..%2Fsecret.png", 400), ("/api/files/images%2F..%2F..%2Fsecret.png", 400),
                         ("/api/files/%2Fetc%2Fpasswd", 400), ("/api/files/project.json", 400),
                         ("/api/files/images/link.png", 403), ("/api/files/out/up/secret.png", 403),
                         ("/api/files/images/none.png", 404), ("/api/overlays/..%2Fx.png", 404),
                         ("/static/..%2F..%2Fapp.py", 404)):
        r = c.get(path)
        assert r.status_code == status, (path, r.status_code, r.text)
        one_line(r)
    r = c.put("/api/snapshots/..%2Fx", json={"excluded": True})
    assert r.status_code in (400, 404)
    assert c.get("/api/files/images/00000.png").content == (one / "images" / "00000.png").read_bytes()
    assert folder_hash(one) == before


def test_oversized_bodies_are_refused_413(one):
    c = client(one)
    c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()})
    before = folder_hash(one)
    sid = json.loads((one / "project.json").read_text())["snapshots"][0]["id"]
    big = b"\x89PNG" + bytes(UPLOAD_LIMIT)
    r = c.put(f"/api/upload/masks/{sid}", content=big, headers={"content-type": "image/png"})
    assert r.status_code == 413 and "at most" in one_line(r)
    streamed = (bytes(1 << 20) for _ in range(UPLOAD_LIMIT // (1 << 20) + 2))  # chunked, no Content-Length
    r = c.put(f"/api/upload/masks/{sid}", content=streamed, headers={"content-type": "image/png"})
    assert r.status_code == 413, r.text
    r = c.put("/api/settings", content=b"{" + b" " * JSON_LIMIT + b"}", headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert folder_hash(one) == before
    # a mask of the right size goes in through the project layer
    mask = read_mask(GALLOP / "masks" / "00000.png")
    r = c.put(f"/api/upload/masks/{sid}", content=encode_png(mask), headers={"content-type": "image/png"})
    assert r.status_code == 200, r.text
    assert np.array_equal(read_mask(one / "masks" / f"{sid}.png"), mask)
    r = c.put(f"/api/upload/masks/{sid}", content=encode_png(mask[:10]), headers={"content-type": "image/png"})
    assert r.status_code == 422 and "size" in one_line(r)


def test_malformed_bodies_are_refused_422_with_one_line_and_nothing_written(one):
    c = client(one)
    c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()})
    sid = json.loads((one / "project.json").read_text())["snapshots"][0]["id"]
    before = folder_hash(one)
    cases = [
        (f"/api/snapshots/{sid}", b"{bad json", "not valid JSON"),
        (f"/api/snapshots/{sid}", json.dumps({"box": [10, 10, 900, 200]}).encode(), "not inside the picture"),
        (f"/api/snapshots/{sid}", json.dumps({"box": [-40, -40, 20, 20]}).encode(), "not inside the picture"),
        (f"/api/snapshots/{sid}", json.dumps({"box": [50, 50, 10, 10]}).encode(), "snapshots[0].box"),
        (f"/api/snapshots/{sid}", json.dumps({"box": "wide"}).encode(), "snapshots[0].box"),
        (f"/api/snapshots/{sid}", json.dumps({"colour": "red"}).encode(), "body.colour: unknown key"),
        (f"/api/snapshots/{sid}", json.dumps([1, 2]).encode(), "expected a JSON object"),
        (f"/api/snapshots/{sid}", json.dumps({"excluded": "yes"}).encode(), "snapshots[0].excluded"),
        (f"/api/snapshots/{sid}", json.dumps({"fg": [[[1, 2, 3]]]}).encode(), "snapshots[0].fg"),
        (f"/api/snapshots/{sid}/motion", json.dumps({"trajectory": [[1, 1]]}).encode(), "trajectory"),
        (f"/api/snapshots/{sid}/motion", json.dumps({"end": "fly"}).encode(), ".end"),
        ("/api/settings", json.dumps({"cycle": "triple"}).encode(), "cycle"),
        ("/api/settings", json.dumps({"animation": {"fps": -1}}).encode(), "animation.fps"),
    ]
    for path, body, words in cases:
        r = c.put(path, content=body, headers={"content-type": "application/json"})
        assert r.status_code == 422, (path, body, r.status_code, r.text)
        assert words in one_line(r), (words, r.json())
    # no such snapshot: 404, as the uploads answer, whatever the body
    for path in ("/api/snapshots/nobody", "/api/snapshots/nobody/motion"):
        for body in (json.dumps({"excluded": True}).encode(), b"{bad json"):
            r = c.put(path, content=body, headers={"content-type": "application/json"})
            assert r.status_code == 404 and "no snapshot 'nobody'" in one_line(r), (path, r.status_code, r.text)
    r = c.delete("/api/snapshots/nobody")
    assert r.status_code == 404 and "no snapshot 'nobody'" in one_line(r)
    r = c.post("/api/snapshots", json={"image": "../00000.png", "box": [1, 1, 20, 20]})
    assert r.status_code == 422 and "not one of the project's images" in one_line(r)
    r = c.put("/api/settings", content=b"seed=3", headers={"content-type": "application/x-www-form-urlencoded"})
    assert r.status_code == 415
    r = c.post("/api/render", json={"formats": ["avi"]})
    assert r.status_code == 422 and "body.formats" in one_line(r)
    assert folder_hash(one) == before


def test_undo_restores_project_json_byte_for_byte(one):
    c = client(one)
    first = (one / "project.json").read_bytes()
    assert c.get("/api/project").json()["history"] == {"undo": False, "redo": False, "step": 1, "steps": 1}
    r = c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()})
    sid = r.json()["id"]
    second = (one / "project.json").read_bytes()
    r = c.put(f"/api/snapshots/{sid}", json={"excluded": True})
    third = (one / "project.json").read_bytes()
    assert r.json()["history"]["undo"] and len({first, second, third}) == 3
    assert c.post("/api/undo").status_code == 200
    assert (one / "project.json").read_bytes() == second
    assert c.post("/api/undo").json()["history"] == {"undo": False, "redo": True, "step": 1, "steps": 3}
    assert (one / "project.json").read_bytes() == first
    assert c.post("/api/undo").status_code == 422  # nothing left to undo, nothing written
    assert (one / "project.json").read_bytes() == first
    c.post("/api/redo")
    c.post("/api/redo")
    assert (one / "project.json").read_bytes() == third
    assert c.post("/api/redo").status_code == 422
    # an edit after an undo drops the steps above; a change made outside is a step of its own
    c.post("/api/undo")
    c.put("/api/settings", json={"seed": 7})
    assert not c.get("/api/project").json()["history"]["redo"]
    edited = (one / "project.json").read_bytes()
    outside = edited.replace(b'"seed": 7', b'"seed": 9')
    (one / "project.json").write_bytes(outside)
    c.post("/api/undo")
    assert (one / "project.json").read_bytes() == edited
    c.post("/api/redo")
    assert (one / "project.json").read_bytes() == outside
    # the history outlives the server
    assert client(one).post("/api/undo").status_code == 200
    assert (one / "project.json").read_bytes() == edited


def test_ordering_through_the_api_equals_order_folder(gallop):
    from zoopraxis.project.order import order_folder

    c = client(gallop)
    r = c.post("/api/order")
    assert r.status_code == 200, r.text
    got = r.json()
    expected, _ = order_folder(gallop)
    assert got["order"] == list(expected.order) and got["cycle"] == expected.cycle
    assert got["outliers"] == list(expected.outliers) and got["extremes"] == list(expected.extremes)
    assert got["energy"]["total"] == pytest.approx(expected.energy.total, abs=1e-12)
    motion = json.loads((gallop / "out" / "motion.json").read_text())
    assert motion["order"] == got["order"] and motion["inputs"]
    graph = c.get(got["graph"])
    assert graph.status_code == 200 and Image.open(io.BytesIO(graph.content)).size[1] > 100
    state = c.get("/api/project").json()
    assert state["motion"]["order"] == got["order"] and "graph.png" in state["files"]


def test_a_trajectory_and_a_render_with_progress(gallop):
    from zoopraxis.io import read_animation

    c = client(gallop)
    r = c.put("/api/snapshots/00000/motion", json={"trajectory": [[100, 200], [300, 200]], "speed": 80})
    assert r.status_code == 200, r.text
    assert r.json()["project"]["animation"]["individuals"]["00000"]["trajectory"] == [[100.0, 200.0], [300.0, 200.0]]
    r = c.post("/api/render", json={"formats": ["gif", "png"], "fps": 5, "seconds": 0.6, "blur": 1})
    assert r.status_code == 202, r.text
    job = r.json()["job"]
    events = []
    with c.stream("GET", f"/api/jobs/{job}/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("data: "):
                events.append(json.loads(line[6:]))
    last = events[-1]
    assert last["state"] == "done", last
    assert [e["done"] for e in events if e["total"]][-1] == 3 and last["total"] == 3
    assert c.get(f"/api/jobs/{job}").json()["state"] == "done"
    frames, fps = read_animation(gallop / "out" / "animation.gif")
    assert len(frames) == 3 and frames[0].shape[:2] == (300, 400)
    assert len(last["result"]["frames"]) == 3
    png = c.get(last["result"]["frames"][1])
    assert png.status_code == 200 and png.content == (gallop / "out" / "frames" / "frame-00001.png").read_bytes()
    assert c.get("/api/jobs/none").status_code == 404
    # the other export formats of the render issue, through the same job (refined once: fresh now)
    r = c.post("/api/render", json={"formats": ["mp4", "webp", "apng"], "fps": 5, "seconds": 0.6, "blur": 1})
    job = r.json()["job"]
    for _ in range(600):
        state = c.get(f"/api/jobs/{job}").json()
        if state["state"] in ("done", "failed"):
            break
        time.sleep(0.1)
    assert state["state"] == "done", state
    assert "refine" not in state["result"]["ran"]
    for suffix in ("mp4", "webp", "apng"):
        frames, _ = read_animation(gallop / "out" / f"animation.{suffix}")
        assert len(frames) == 3 and frames[0].shape[:2] == (300, 400), suffix


def test_undo_of_a_box_marks_its_mask_stale_and_extract_makes_it_again(one):
    c = client(one)
    sid = c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()}).json()["id"]
    first = (one / "masks" / f"{sid}.png").read_bytes()
    smaller = horse_box()
    smaller[0] += 30
    c.put(f"/api/snapshots/{sid}", json={"box": smaller})
    assert (one / "masks" / f"{sid}.png").read_bytes() != first
    state = c.post("/api/undo").json()
    assert not state["snapshots"][0]["fresh"]
    r = c.post("/api/extract")
    assert r.status_code == 200 and r.json()["done"] == [sid] and r.json()["snapshots"][0]["fresh"]
    assert (one / "masks" / f"{sid}.png").read_bytes() == first


def test_the_page_and_its_modules_are_served(one):
    c = client(one)
    page = c.get("/")
    assert page.status_code == 200 and "zoopraxis studio" in page.text
    assert page.headers["x-frame-options"] == "DENY"
    for name in ("main.js", "api.js", "editor.js", "preview.js", "studio.css"):
        r = c.get(f"/static/{name}")
        assert r.status_code == 200 and len(r.content) > 100, name
    import re

    static = Path(__file__).parents[2] / "src" / "zoopraxis" / "studio" / "static"
    for path in static.rglob("*"):  # nothing fetched from elsewhere at run time
        if path.is_file():  # three.js names the XHTML namespace, which is not a fetch
            text = path.read_text().replace("http://www.w3.org/1999/xhtml", "")
            assert not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}/", text), path


def test_the_studio_command(tmp_path, monkeypatch, capsys):
    from zoopraxis.cli.main import main

    calls = []
    monkeypatch.setattr("zoopraxis.studio.serve", lambda root, **kw: calls.append((Path(root), kw)))
    root = tmp_path / "new"
    assert main(["studio", str(root), "--create", "--picture", str(GALLOP / "frames" / "00000.png"),
                 "--no-browser", "--port", "0"]) == 0
    assert (root / "project.json").is_file() and (root / "images" / "00000.png").is_file()
    assert calls == [(root, {"host": "127.0.0.1", "port": 0, "browser": False, "say": calls[0][1]["say"]})]
    assert main(["studio", str(tmp_path / "none"), "--no-browser"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "not a zoopraxis project" in err
    assert main(["studio", str(root), "--picture", "x.png"]) == 2


def test_proposals_are_snapshots_undone_in_one_step(one):
    c = client(one)
    first = (one / "project.json").read_bytes()
    r = c.post("/api/propose")
    assert r.status_code == 200, r.text
    data = r.json()
    ids = [s["id"] for s in data["snapshots"]]
    assert ids == data["added"] and data["found"]["00000.png"] >= len(ids)
    assert all((one / "masks" / f"{sid}.png").is_file() for sid in ids)
    if ids:
        assert c.post("/api/undo").status_code == 200
        assert (one / "project.json").read_bytes() == first


def test_a_busy_studio_answers_409_and_writes_nothing(one):
    app = create_app(one, port=PORT)
    c = TestClient(app, base_url=URL)
    before = folder_hash(one)
    lock = app.app.state.studio.lock
    with lock:  # as a render job holds it
        r = c.put("/api/settings", json={"seed": 4})
    assert r.status_code == 409 and "busy" in one_line(r)
    assert folder_hash(one) == before
    assert c.put("/api/settings", json={"seed": 4}).status_code == 200


def test_the_history_keeps_its_last_steps(one):
    from zoopraxis.studio.history import HISTORY_DIR, History

    h = History(one, max_steps=5)
    for seed in range(1, 9):
        text = (one / "project.json").read_text()
        (one / "project.json").write_text(text.replace(f'"seed": {seed - 1}', f'"seed": {seed}'))
        h.record()
    steps = sorted((one / HISTORY_DIR).glob("0*.json"))
    assert len(steps) == 5 and h.to_json() == {"undo": True, "redo": False, "step": 9, "steps": 9}
    for _ in range(4):
        h.undo()
    assert not h.can_undo and json.loads((one / "project.json").read_text())["seed"] == 4


def test_the_vendored_three_js_is_served_and_allowed(one):
    """three.js under /static/vendor/ (and nothing beside or above it), and the page's import
    map allowed by the Content-Security-Policy's hash of it."""
    import base64
    import re

    c = client(one)
    static = Path(__file__).parents[2] / "src" / "zoopraxis" / "studio" / "static"
    for name in ("vendor/three/three.module.js", "vendor/three/three.core.js", "vendor/three/LICENSE",
                 "vendor/three/addons/loaders/GLTFLoader.js", "vendor/three/addons/controls/OrbitControls.js",
                 "viewer3d.js"):
        r = c.get(f"/static/{name}")
        assert r.status_code == 200 and r.content == (static / name).read_bytes(), name
    assert c.get("/static/vendor/three/three.module.js").headers["content-type"].startswith("text/javascript")
    for path in ("/static/vendor/..%2F..%2Fapp.py", "/static/vendor%2F..%2Fapp.py", "/static/vendor/three/%2E%2E/../app.py",
                 "/static/vendor/.hidden", "/static/vendor/three/none.js", "/static/vendor", "/static/editor.js%2F",
                 "/static/edits.py", "/static/..%2Fapp.py"):
        r = c.get(path)
        assert r.status_code == 404, (path, r.status_code)
        one_line(r)
    page = c.get("/").text
    imports = re.search(r'<script type="importmap">(.*?)</script>', page, re.S).group(1)
    assert json.loads(imports)["imports"]["three"] == "/static/vendor/three/three.module.js"
    digest = base64.b64encode(hashlib.sha256(imports.encode()).digest()).decode()
    csp = re.search(r'http-equiv="Content-Security-Policy" content="([^"]*)"', page).group(1)
    assert f"'sha256-{digest}'" in csp.split("script-src")[1].split(";")[0]
    # every module the viewer imports is there: its relative imports resolve to vendored files
    for js in (static / "vendor" / "three").rglob("*.js"):
        for target in re.findall(r'from"(\.[^"]+)"', js.read_text()):
            assert (js.parent / target).resolve().is_file(), (js, target)


def test_the_models_are_listed(one, tmp_path):
    """``GET /api/models``: every ``out/**/*.glb`` with its URL and size, none through a symlink
    that leaves the folder; each URL serves the file."""
    (one / "out" / "synth").mkdir(parents=True)
    (one / "out" / "synth" / "a.glb").write_bytes(b"glTF-a")
    (one / "out" / "b.glb").write_bytes(b"glTF-bb")
    (one / "out" / "b.gltf").write_text("{}")
    (tmp_path / "elsewhere.glb").write_bytes(b"secret")
    os.symlink(tmp_path / "elsewhere.glb", one / "out" / "link.glb")
    c = client(one)
    models = c.get("/api/models").json()["models"]
    assert [(m["name"], m["bytes"]) for m in models] == [("out/b.glb", 7), ("out/synth/a.glb", 6)]
    assert c.get(models[1]["url"]).content == b"glTF-a"
    assert c.get(models[1]["url"]).headers["content-type"] == "model/gltf-binary"


def test_a_render_of_a_fresh_project_names_every_stage_in_order(tmp_path):
    """Two plates with a box each and nothing made: the render job runs extract, order,
    refine and render, and its events name each stage, in that order, with its own counts."""
    from zoopraxis.project.animate import STAGES

    plates = ("00000", "00006")
    root = create_project(tmp_path / "two", [GALLOP / "frames" / f"{p}.png" for p in plates]).root
    doc = json.loads((root / "project.json").read_text())
    boxes = {}
    for p in plates:
        rows, cols = np.nonzero(read_mask(GALLOP / "masks" / f"{p}.png"))
        boxes[p] = [float(max(0, cols.min() - 8)), float(max(0, rows.min() - 8)),
                    float(min(399, cols.max() + 8)), float(min(299, rows.max() + 8))]
    doc["snapshots"] = [{"id": p, "image": f"{p}.png", "box": boxes[p]} for p in plates]
    atomic_write_json(root / "project.json", doc)
    c = client(root)
    r = c.post("/api/render", json={"formats": ["png"], "fps": 5, "seconds": 0.6, "blur": 1})
    assert r.status_code == 202, r.text
    events = []
    with c.stream("GET", f"/api/jobs/{r.json()['job']}/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("data: "):
                events.append(json.loads(line[6:]))
    last = events[-1]
    assert last["state"] == "done", last
    assert last["result"]["ran"] == list(STAGES) == ["extract", "order", "refine", "render"]
    assert [s["stage"] for s in last["stages"]] == list(STAGES)
    assert [(s["done"], s["total"]) for s in last["stages"]] == [(2, 2), (1, 1), (1, 1), (3, 3)]
    began = [s["started"] for s in last["stages"]]
    assert began == sorted(began) and began[-1] < last["seconds"]
    named = [e for e in events if e["stage"]]
    seen = [STAGES.index(e["stage"]) for e in named]
    assert seen == sorted(seen) and named[-1]["stage"] == "render"  # never back to an earlier stage
    # the stream sends the state of the moment (20 times a second at most): the ordering of two
    # snapshots takes a millisecond and may pass unseen, GrabCut, refining and rendering do not
    assert {"extract", "refine", "render"} <= {e["stage"] for e in named}
    for e in named:
        assert 0 <= e["done"] <= e["total"] or e["total"] == 0, e
        assert [s["stage"] for s in e["stages"]] == list(STAGES[: len(e["stages"])]) and e["stages"][-1]["stage"] == e["stage"]
        if e["stage"] == "extract" and e["done"]:
            assert e["message"] in (*plates, "2 mask(s) written") and e["total"] == 2
    assert len(list((root / "out" / "frames").glob("frame-*.png"))) == 3


def test_a_model_is_made_from_a_snapshot_as_a_job(one):
    """``POST /api/models``: ``model3d`` of a snapshot's picture and mask, as a job, written to
    ``out/model3d/<id>.glb`` and listed; bad requests refused in one line with nothing written."""
    import struct

    c = client(one)
    sid = c.post("/api/snapshots", json={"image": "00000.png", "box": horse_box()}).json()["id"]
    before = folder_hash(one)
    for body, words in (({"kind": "obj", "snapshot": sid}, "body.kind"), ({"kind": "model3d", "snapshot": "none"}, "no snapshot"),
                        ({"kind": "synth", "snapshot": sid, "seconds": 0}, "body.seconds"),
                        ({"kind": "synth", "snapshot": sid, "seconds": 1e9}, "body.seconds"),
                        ({"kind": "model3d", "snapshot": sid, "head": "up"}, "body.head"),
                        ({"kind": "model3d", "snapshot": sid, "x": 1}, "unknown key 'x'")):
        r = c.post("/api/models", json=body)
        assert r.status_code == 422 and words in one_line(r), (body, r.text)
    assert folder_hash(one) == before and c.get("/api/models").json() == {"models": []}
    r = c.post("/api/models", json={"kind": "model3d", "snapshot": sid})
    assert r.status_code == 202, r.text
    for _ in range(600):
        state = c.get(f"/api/jobs/{r.json()['job']}").json()
        if state["state"] in ("done", "failed"):
            break
        time.sleep(0.1)
    assert state["state"] == "done", state
    assert state["stages"] == [{"stage": "model3d", "started": state["stages"][0]["started"], "done": 1, "total": 1}]
    glb = (one / "out" / "model3d" / f"{sid}.glb").read_bytes()
    magic, version, length = struct.unpack("<4sII", glb[:12])
    chunk, kind = struct.unpack("<I4s", glb[12:20])
    doc = json.loads(glb[20:20 + chunk])
    assert (magic, version, length, kind) == (b"glTF", 2, len(glb), b"JSON")
    assert {m["name"] for m in doc["meshes"]} >= {"body", "head"}  # the parts of a horse
    models = c.get("/api/models").json()["models"]
    assert [m["name"] for m in models] == [f"out/model3d/{sid}.glb"] == [state["result"]["name"]]
    assert c.get(models[0]["url"]).content == glb
