"""The path override in a real browser (Playwright driving Debian's chromium): the ordered
Muybridge gallop, one cut-out dragged to another place in the path, the energy seen to
change to that path's, a snapshot taken off and put back, the path saved and
``motion.json`` holding it, then reset to the optimiser's; a screenshot of each (kept in
``$STUDIO_SCREENSHOTS`` when it is set)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from test_browser import browser, serving  # noqa: F401 (the fixture: chromium, or a skip that says why)
from zoopraxis.io import atomic_write_json, create_project, read_motion
from zoopraxis.project.import_masks import import_masks

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"


@pytest.fixture
def served_gallop(tmp_path):
    from zoopraxis.project.order import current_motion

    frames = sorted((GALLOP / "frames").glob("*.png"))
    root = create_project(tmp_path / "gallop", frames).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": f.stem, "image": f.name} for f in frames]
    atomic_write_json(root / "project.json", doc)
    import_masks(root, GALLOP / "masks")
    current_motion(root)  # ordered: motion.json and graph.json
    with serving(root) as url:
        yield root, url


def test_drag_a_snapshot_see_the_energy_change_and_save_the_path(browser, served_gallop, tmp_path):  # noqa: F811
    from zoopraxis.project.override import path_energy_of

    root, url = served_gallop
    shots = Path(os.environ.get("STUDIO_SCREENSHOTS") or tmp_path / "shots")
    shots.mkdir(parents=True, exist_ok=True)
    optimiser = read_motion(root / "out" / "motion.json")
    page = browser.new_page(viewport={"width": 1500, "height": 1000})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)

    def row() -> list[str]:
        return page.eval_on_selector_all("#path-row li", "els => els.map(e => e.dataset.id)")

    def total() -> str:
        return page.get_attribute("#path-energy", "data-total")

    def wait_total_not(old: str) -> float:
        page.wait_for_function("old => { const t = document.getElementById('path-energy').dataset.total;"
                               " return t && t !== old; }", arg=old, timeout=20_000)
        return float(total())

    page.goto(url)
    page.wait_for_function("() => document.getElementById('status').textContent.includes('Opened')")
    first = wait_total_not("")
    assert row() == list(optimiser.order)
    assert abs(first - optimiser.energy["total"]) < 1e-6
    assert page.locator("#path-row li img").first.get_attribute("src").startswith("/api/files/out/snapshots/")
    assert page.locator("#path-energy tr.total td").nth(2).text_content() == "+0.0000"
    page.locator("#ordering").screenshot(path=str(shots / "order-1-optimiser.png"))

    # drag the first cut-out onto the eighth place
    items = page.locator("#path-row li")
    a, b = items.nth(0).bounding_box(), items.nth(7).bounding_box()
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=12)
    page.locator("#ordering").screenshot(path=str(shots / "order-2-dragging.png"))
    page.mouse.up()
    expected = list(optimiser.order[1:8]) + [optimiser.order[0]] + list(optimiser.order[8:])
    assert row() == expected
    wait_total_not(str(first))
    page.wait_for_timeout(300)  # the last answer in (older ones are ignored)
    dragged = float(total())
    want, _ = path_energy_of(root, expected, optimiser.cycle)
    assert abs(dragged - want.total) < 1e-9 and dragged > first
    diff = page.locator("#path-energy tr.total td").nth(2).text_content()
    assert diff == f"+{want.total - optimiser.energy['total']:.4f}"
    assert "unsaved" in page.locator("#path-energy").text_content()
    page.locator("#ordering").screenshot(path=str(shots / "order-3-dragged.png"))

    # take one off the path, see it among those off it, put it back (at the end)
    off = expected[4]
    page.locator(f"#path-row li[data-id='{off}'] .remove").click()
    page.wait_for_selector(f"#path-off button[data-id='{off}']")
    assert off not in row() and len(row()) == 12
    page.locator("#ordering").screenshot(path=str(shots / "order-3b-one-off.png"))
    page.locator(f"#path-off button[data-id='{off}']").click()
    assert row() == expected[:4] + expected[5:] + [off]
    page.locator(f"#path-row li[data-id='{off}']").hover()
    items = page.locator("#path-row li")  # drag it back to its place
    a, b = items.nth(12).bounding_box(), items.nth(4).bounding_box()
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=12)
    page.mouse.up()
    assert row() == expected
    page.locator("#path-row li").nth(0).focus()  # the keyboard: an arrow moves the focused one
    page.keyboard.press("ArrowRight")
    assert row()[:3] == [expected[1], expected[0], expected[2]]
    page.keyboard.press("ArrowLeft")
    assert row() == expected

    page.click("#path-save")
    page.wait_for_function("() => document.getElementById('status').textContent.includes('Saved a full path')")
    saved = read_motion(root / "out" / "motion.json")
    assert saved.override and list(saved.order) == expected and saved.cycle == optimiser.cycle
    assert abs(saved.energy["total"] - want.total) < 1e-6
    page.wait_for_function("() => document.getElementById('path-energy').textContent.includes('saved: your path')")
    page.locator("#ordering").screenshot(path=str(shots / "order-4-saved.png"))

    page.click("#path-reset")
    page.wait_for_function("o => [...document.querySelectorAll('#path-row li')].map(e => e.dataset.id).join() === o",
                           arg=",".join(optimiser.order))
    assert abs(wait_total_not(str(dragged)) - first) < 1e-6
    page.screenshot(path=str(shots / "order-5-reset.png"))
    assert read_motion(root / "out" / "motion.json").order == tuple(expected)  # reset is not saved until Save
    assert not errors, errors
