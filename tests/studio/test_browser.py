"""The studio end to end in a real browser (Playwright driving Debian's chromium): a project
from the herd photograph, boxes drawn, masks shown, the ordering, a trajectory, the preview
played and scrubbed, a GIF exported, undo; asserted on the files written and on the page,
with a screenshot of each screen (kept in ``$STUDIO_SCREENSHOTS`` when it is set)."""

from __future__ import annotations

import json
import os
import threading
import time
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


@pytest.fixture
def served(tmp_path, data_dir):
    import uvicorn

    from zoopraxis.io import create_project
    from zoopraxis.studio import create_app
    from zoopraxis.studio.server import free_port

    root = create_project(tmp_path / "herd", [data_dir / "groups" / "darknet_horses.jpg"]).root
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(root, port=port), host="127.0.0.1", port=port,
                                           log_level="warning", lifespan="off"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    for _ in range(200):
        if server.started:
            break
        time.sleep(0.05)
    yield root, f"http://127.0.0.1:{port}/"
    server.should_exit = True
    thread.join(timeout=10)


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
