"""The studio end to end in a real browser (Playwright driving Debian's chromium): a project
from the herd photograph, boxes drawn, masks shown, the ordering, a trajectory, the preview
played and scrubbed, a GIF exported, undo; asserted on the files written and on the page,
with a screenshot of each screen (kept in ``$STUDIO_SCREENSHOTS`` when it is set)."""

from __future__ import annotations

import json
import os
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from conftest import skip_or_fail

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
# the example herd's boxes (examples/herd/README.md), x0, y0, x1, y1 in the picture's pixels
GREY_RIGHT = (432, 206, 600, 352)
WHITE_LEFT = (2, 188, 318, 412)


@pytest.fixture
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        skip_or_fail("playwright is not installed (pip install -e '.[test]')")
    if not CHROMIUM.is_file():
        skip_or_fail(f"chromium is not installed at {CHROMIUM} (apt-get install chromium; make test does)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


@contextmanager
def serving(root: Path):
    """The studio of project ``root`` served by uvicorn in a thread on a free loopback port, for
    the block: its URL."""
    import uvicorn

    from zoopraxis.studio import create_app
    from zoopraxis.studio.server import free_port

    port = free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(root, port=port), host="127.0.0.1", port=port,
                                           log_level="warning", lifespan="off"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    for _ in range(200):
        if server.started:
            break
        time.sleep(0.05)
    try:
        yield f"http://127.0.0.1:{port}/"
    finally:
        server.should_exit = True
        thread.join(timeout=10)


@pytest.fixture
def served(tmp_path, data_dir):
    from zoopraxis.io import create_project

    root = create_project(tmp_path / "herd", [data_dir / "groups" / "darknet_horses.jpg"]).root
    with serving(root) as url:
        yield root, url


def test_the_studio_end_to_end(browser, served, tmp_path):
    from zoopraxis.io import read_animation, read_mask

    root, url = served
    shots = Path(os.environ.get("STUDIO_SCREENSHOTS") or tmp_path / "shots")
    shots.mkdir(parents=True, exist_ok=True)
    page = browser.new_page(viewport={"width": 1500, "height": 950})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    status = page.locator("#status")

    def wait_status(words: str, timeout: float = 120_000) -> str:
        page.wait_for_function("w => document.getElementById('status').textContent.includes(w)", arg=words,
                               timeout=timeout)
        return status.text_content()

    def at(x: float, y: float) -> tuple[float, float]:  # picture pixel -> page point
        r = page.locator("#canvas").bounding_box()
        return r["x"] + (x + 0.5) * r["width"] / 773, r["y"] + (y + 0.5) * r["height"] / 512

    def drag(box) -> None:
        page.mouse.move(*at(box[0], box[1]))
        page.mouse.down()
        page.mouse.move(*at((box[0] + box[2]) / 2, (box[1] + box[3]) / 2), steps=4)
        page.mouse.move(*at(box[2], box[3]), steps=4)
        page.mouse.up()

    page.goto(url)
    wait_status("Opened")
    assert "no snapshots yet" in page.locator("#pictures").text_content()
    assert page.locator("#undo").is_disabled() and page.locator("#redo").is_disabled()
    assert page.locator("#model-make").is_hidden()  # no snapshot with a mask to make a 3D model of
    page.screenshot(path=str(shots / "1-opened.png"))

    drag(GREY_RIGHT)
    assert "mask of" in wait_status("mask of")
    drag_id = json.loads((root / "project.json").read_text())["snapshots"][0]["id"]
    assert read_mask(root / "masks" / f"{drag_id}.png").sum() > 5000
    page.wait_for_function("() => document.querySelector('#pictures li.selected .chip.ok')")
    page.wait_for_function("() => (document.getElementById('canvas').dataset.overlay || '').includes('darknet_horses-00')")
    assert "darknet_horses.jpg" in page.locator("#pictures h3").text_content()
    page.screenshot(path=str(shots / "2-mask.png"))

    page.click("#new-snapshot")
    drag(WHITE_LEFT)
    wait_status("darknet_horses-01: mask of")
    page.click("input[value=bg]")  # a background click on the field above the white horse's back
    page.mouse.click(*at(180, 194))
    wait_status("darknet_horses-01: mask of")
    snaps = json.loads((root / "project.json").read_text())["snapshots"]
    assert [s["id"] for s in snaps] == ["darknet_horses-00", "darknet_horses-01"]
    assert snaps[1]["bg"] == [[[180.0, 194.0]]] or abs(snaps[1]["bg"][0][0][0] - 180) < 1.5

    page.click("#run-order")
    wait_status("Ordered 2 snapshot(s)")
    motion = json.loads((root / "out" / "motion.json").read_text())
    assert motion["trivial"] and sorted(motion["order"]) == ["darknet_horses-00", "darknet_horses-01"]
    assert "half cycle of 2" in page.locator("#order-result").text_content()
    page.screenshot(path=str(shots / "3-ordered.png"))

    for sid, y in (("darknet_horses-00", 352), ("darknet_horses-01", 412)):
        page.click(f"#pictures li[data-id='{sid}']")
        page.click("input[value=trajectory]")
        page.fill("#speed", "120")
        page.mouse.click(*at(300 if sid.endswith("00") else 160, y))
        page.mouse.click(*at(700 if sid.endswith("00") else 560, y))
        page.click("#finish-trajectory")
        wait_status(f"{sid}: trajectory saved")
    individuals = json.loads((root / "project.json").read_text())["animation"]["individuals"]
    assert individuals["darknet_horses-00"]["speed"] == 120 and len(individuals["darknet_horses-01"]["trajectory"]) == 2
    page.screenshot(path=str(shots / "4-trajectories.png"))

    page.fill("#fps", "5")
    page.fill("#seconds", "1.2")
    page.click("#preview-button")
    # every stage before the render shows its progress: the bar names the stage it counts
    page.wait_for_function("() => document.getElementById('progress').dataset.stage === 'refine'", timeout=400_000)
    page.wait_for_function("() => document.getElementById('progress').dataset.stage === 'render'", timeout=400_000)
    line = page.locator("#progress-text").text_content()
    assert line.startswith("extract \u2713 \u00b7 order \u2713 \u00b7 refine \u2713 \u00b7 render: "), line
    page.screenshot(path=str(shots / "5a-render-progress.png"))
    wait_status("Rendered gif, png", timeout=400_000)
    assert len(list((root / "out" / "frames").glob("frame-*.png"))) == 6
    assert page.locator("#frame-label").text_content().endswith("/ 6")
    page.screenshot(path=str(shots / "5-preview-playing.png"))
    page.click("#play")  # pause
    assert "Play" in page.locator("#play").text_content()
    page.locator("#timeline").fill("3")
    page.wait_for_function("() => document.getElementById('frame-label').textContent === '4 / 6'")
    page.screenshot(path=str(shots / "6-preview-scrubbed.png"))

    gif = root / "out" / "animation.gif"
    gif.unlink()
    page.click(".export button[data-format=gif]")
    wait_status("Rendered gif", timeout=400_000)
    frames, fps = read_animation(gif)
    assert len(frames) == 6 and frames[0].shape[:2] == (512, 773)
    assert page.locator("#downloads a", has_text="animation.gif").count() == 1

    before = json.loads((root / "project.json").read_text())
    page.click("#undo")
    wait_status("Undone")
    after = json.loads((root / "project.json").read_text())
    assert before["animation"]["fps"] == 5 and after != before
    assert page.locator("#redo").is_enabled()
    page.screenshot(path=str(shots / "7-undone.png"))
    assert not errors, errors


GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"


def test_the_3d_viewer(browser, served, tmp_path):
    """The project's GLBs listed and opened in the page (three.js, vendored): a file it cannot
    open says so in one line; ``synth``'s skinned model is drawn in its parts' colours and its
    animation time advances, stops on pause; ``model3d``'s still model has no animation. No
    request leaves the server."""
    import numpy as np
    from PIL import Image

    from zoopraxis.project.model3d import model_from_picture
    from zoopraxis.project.synth import synthesise

    root, url = served
    shots = Path(os.environ.get("STUDIO_SCREENSHOTS") or tmp_path / "shots")
    shots.mkdir(parents=True, exist_ok=True)
    out = root / "out"
    made = synthesise("quadruped", GALLOP / "masks" / "00000.png", out / "synth" / "horse.glb", seconds=1.0, fps=20.0)
    model_from_picture(GALLOP / "frames" / "00000.png", out / "model3d" / "horse.glb", mask=GALLOP / "masks" / "00000.png")
    (out / "broken.glb").write_bytes(b"glTF, but only in name")
    from zoopraxis.io import SnapshotEntry
    from zoopraxis.project.extract import extract_project
    from zoopraxis.project.folder import ProjectFolder

    folder = ProjectFolder(root)  # a snapshot with a mask, to make a model of from the page
    folder.save(folder.project.with_snapshots([SnapshotEntry("grey", "darknet_horses.jpg", GREY_RIGHT)]))
    extract_project(folder)
    page = browser.new_page(viewport={"width": 1500, "height": 1200})
    errors, requests = [], []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    canvas = page.locator("#model-canvas")

    def state(name: str, want: str = "shown") -> None:
        page.wait_for_function("([n, w]) => { const d = document.getElementById('model-canvas').dataset;"
                               " return d.state === w && (w === 'error' || d.model === n); }",
                               arg=[name, want], timeout=60_000)

    def model_time() -> float:
        return float(canvas.get_attribute("data-time"))

    page.goto(url)
    page.wait_for_function("() => !document.getElementById('model-make').hidden")  # a snapshot with a mask
    names = page.locator("#model-list option").evaluate_all("os => os.map(o => o.dataset.name)")
    assert names == ["out/broken.glb", "out/model3d/horse.glb", "out/synth/horse.glb"]
    state("out/broken.glb", "error")  # the first one is opened at once
    message = page.locator("#model-status").text_content()
    assert message.startswith("out/broken.glb: cannot open it") and "\n" not in message
    page.locator("#viewer3d").screenshot(path=str(shots / "8-model-error.png"))

    page.select_option("#model-list", label=page.locator("#model-list option").nth(2).text_content())
    state("out/synth/horse.glb")
    last_key = (made.motion.n_frames - 1) / made.motion.fps  # the clip's length: its last key's time
    assert f"1 animation(s) of {last_key:.2f} s" in page.locator("#model-status").text_content()
    def advances(seconds: float) -> None:  # the animation time passes (by the frames drawn: slow ones on a busy machine)
        page.wait_for_function("t => Number(document.getElementById('model-canvas').dataset.time) > t",
                               arg=model_time() + seconds, timeout=20_000)

    advances(0.3)
    page.locator("#viewer3d").screenshot(path=str(shots / "9-model-synth.png"))
    picture = np.asarray(Image.open(canvas.screenshot(path=str(tmp_path / "canvas.png")) and tmp_path / "canvas.png")
                         .convert("RGB")).astype(int)
    r, b = picture[..., 0], picture[..., 2]
    # the body is part 0, tab10's blue (0x1f77b4: blue well above red); the background 0x1d2127
    # and the grid are grey (every channel within 12 of the others)
    blue = (b > r + 40) & (b > 60)
    grey = (np.ptp(picture, axis=2) <= 12)
    assert blue.mean() > 0.01, blue.mean()
    assert grey.mean() > 0.3 and not grey.all()
    page.click("#model-play")  # pause
    assert "Play" in page.locator("#model-play").text_content()
    page.wait_for_timeout(100)
    t2 = model_time()
    page.wait_for_timeout(400)
    assert model_time() == t2

    page.select_option("#model-list", label=page.locator("#model-list option").nth(1).text_content())
    state("out/model3d/horse.glb")
    assert page.locator("#model-time").text_content() == "no animation" and page.locator("#model-play").is_disabled()
    assert page.locator("#model-status").text_content().endswith("still")
    page.locator("#viewer3d").screenshot(path=str(shots / "10-model-still.png"))

    # a walk made from the page (zoopraxis synth quadruped on the grey horse's mask), then shown
    assert page.locator("#model-snapshot").input_value() == "grey"
    page.select_option("#model-head", "right")
    page.click("#model-make button[data-kind=synth]")
    state("out/synth/grey.glb")
    assert (out / "synth" / "grey.glb").read_bytes()[:4] == b"glTF"
    assert page.locator("#model-status").text_content().startswith("out/synth/grey.glb: ")
    assert "1 animation(s) of 1.97 s" in page.locator("#model-status").text_content()  # 2 s at 30 fps: 59 steps
    assert page.locator("#model-list option").count() == 4 and page.locator("#model-progress").is_hidden()
    advances(0.3)
    page.locator("#viewer3d").screenshot(path=str(shots / "11-model-made-walk.png"))
    assert all(u.startswith(url) or u.startswith("data:") for u in requests), [u for u in requests if not u.startswith(url)]
    assert any("/static/vendor/three/three.core.js" in u for u in requests)
    assert not errors, errors
