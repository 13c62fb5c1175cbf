"""The refinement's marks and each individual's settings in a real browser (Playwright driving
Debian's chromium, the fixtures of test_browser): a stable region circled on the reference
showing which outline points it holds, an auxiliary contour drawn on another snapshot, one
animal's cycle rate set, a mark deleted and the deletion undone; asserted on project.json and
on the page, with screenshots (kept in ``$STUDIO_SCREENSHOTS`` when it is set)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from test_browser import browser, serving  # noqa: F401  (the fixture)


@pytest.fixture
def served_gallop(gallop):
    with serving(gallop) as url:
        yield gallop, url


def test_stable_points_an_auxiliary_contour_and_a_rate_in_the_page(browser, served_gallop, tmp_path):
    from matplotlib.path import Path as Polygon

    from zoopraxis.project.folder import ProjectFolder
    from zoopraxis.studio.marks import outline_points

    root, url = served_gallop
    shots = Path(os.environ.get("STUDIO_SCREENSHOTS") or tmp_path / "shots")
    shots.mkdir(parents=True, exist_ok=True)
    page = browser.new_page(viewport={"width": 1500, "height": 1000})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    project = lambda: json.loads((root / "project.json").read_text())  # noqa: E731
    folder = ProjectFolder(root)
    rows, cols = folder.picture("00000.png").shape[:2]

    def wait_status(words: str) -> str:
        page.wait_for_function("w => document.getElementById('status').textContent.includes(w)", arg=words,
                               timeout=60_000)
        return page.locator("#status").text_content()

    def at(x: float, y: float) -> tuple[float, float]:  # picture pixel -> page point
        r = page.locator("#canvas").bounding_box()
        return r["x"] + (x + 0.5) * r["width"] / cols, r["y"] + (y + 0.5) * r["height"] / rows

    def drag(points) -> None:
        page.mouse.move(*at(*points[0]))
        page.mouse.down()
        for p in points[1:]:
            page.mouse.move(*at(*p), steps=3)
        page.mouse.up()

    page.goto(url)
    wait_status("Opened")
    page.click("#pictures li[data-id='h00000']")
    page.click("input[value=stable]")
    page.wait_for_function("() => document.getElementById('marks-info').textContent.includes('a circle on h00000')")

    x0, y0, x1, y1 = folder.project.snapshot("h00000").box
    centre, radius = (x1 - 0.15 * (x1 - x0), y0 + 0.25 * (y1 - y0)), 0.3 * (y1 - y0)
    page.mouse.move(*at(*centre))
    page.mouse.down()
    page.mouse.move(*at(centre[0] + radius * 0.7, centre[1]), steps=3)
    page.mouse.move(*at(centre[0] + radius, centre[1]), steps=3)
    page.screenshot(path=str(shots / "marks-1-circling.png"))  # the circle being dragged, its points yellow
    page.mouse.up()
    said = wait_status("stable region saved")
    region = project()["stable_region"]
    assert region["snapshot"] == "h00000" and len(region["polygons"]) == 1 and len(region["polygons"][0]) == 24
    poly = np.array(region["polygons"][0])
    assert np.allclose(poly.mean(axis=0), centre, atol=1.5)
    assert abs(np.hypot(*(poly - poly.mean(axis=0)).T).mean() - radius) < 1.5
    # the count the page shows is that of an independent test of the same outline against the saved polygon
    inside = int(Polygon(poly).contains_points(outline_points(folder.mask("h00000"))).sum())
    assert inside >= 3
    assert f"({inside} outline point(s) in it)" in said
    assert page.locator("#canvas ~ #marks-canvas").get_attribute("data-stable-points") == str(inside)
    assert f"Reference: h00000 (the regions are marked on it); stable: {inside} of 100 outline points" \
        in page.locator("#marks-info").text_content()
    assert "stable 1 on h00000" in page.locator("#marks-list").text_content()

    # an appearance region clicked as a polygon (the first corner again closes it)
    page.click("input[value=appearance]")
    corners = [(x0 + 0.3 * (x1 - x0), y0 + 0.3 * (y1 - y0)), (x0 + 0.55 * (x1 - x0), y0 + 0.3 * (y1 - y0)),
               (x0 + 0.55 * (x1 - x0), y0 + 0.5 * (y1 - y0)), (x0 + 0.3 * (x1 - x0), y0 + 0.5 * (y1 - y0))]
    for q in corners + corners[:1]:
        page.mouse.click(*at(*q))
    wait_status("h00000: appearance region saved")
    appearance = project()["appearance_regions"]
    assert appearance["snapshot"] == "h00000" and np.allclose(appearance["polygons"], [corners], atol=0.6)
    assert "appearance 1 on h00000" in page.locator("#marks-list").text_content()
    page.screenshot(path=str(shots / "marks-2-stable.png"))

    # an auxiliary contour, right side, on another snapshot (another picture)
    page.click("#pictures li[data-id='h00004']")
    page.click("input[value=auxiliary]")
    page.check("input[name=aux-side][value=right]")
    assert page.input_value("#aux-label") == "right legs"
    mask = folder.mask("h00004")
    bx0, by0, bx1, by1 = folder.project.snapshot("h00004").box
    leg = []  # down the middle of the leftmost leg: its first run of mask pixels on rows of the lower box
    for share in (0.6, 0.75, 0.9):
        row = round(by0 + share * (by1 - by0))
        on = np.flatnonzero(mask[row])
        run = on[: np.argmax(np.diff(on) > 1) + 1] if (np.diff(on) > 1).any() else on
        leg.append((float(run.mean()), float(row)))
    drag(leg)
    wait_status("h00004: auxiliary contour 'right legs' saved")
    aux = project()["auxiliary"]
    assert list(aux) == ["h00004"] and aux["h00004"][0]["label"] == "right legs"
    xy = np.array(aux["h00004"][0]["xy"])
    assert len(xy) >= 3 and np.hypot(*(xy[0] - leg[0])) < 1.5 and np.hypot(*(xy[-1] - leg[-1])) < 1.5
    assert mask[np.round(xy[:, 1]).astype(int), np.round(xy[:, 0]).astype(int)].mean() > 0.8  # along the leg
    assert "h00004: right legs" in page.locator("#marks-list").text_content()

    # one animal's cycle rate, in the animation panel
    rate = page.locator("#individuals tr[data-id='h00006'] input[name=rate]")
    rate.fill("2.5")
    rate.press("Enter")
    wait_status("h00006: rate 2.5 saved")
    assert project()["animation"]["individuals"]["h00006"]["rate"] == 2.5
    assert page.locator("#individuals tr[data-id='h00006'] input[name=rate]").input_value() == "2.5"
    assert page.locator("#individuals tr[data-id='h00002'] input[name=rate]").input_value() == ""
    page.screenshot(path=str(shots / "marks-3-auxiliary-and-rate.png"))

    # a foreground stroke dragged past the box's edge: its part inside the box is kept
    page.click("#pictures li[data-id='h00000']")
    page.click("input[value=fg]")
    drag([(x0 + 40, (y0 + y1) / 2), (x0 + 10, (y0 + y1) / 2 + 2), (x0 - 20, (y0 + y1) / 2 + 4)])
    wait_status("h00000: mask of")
    (stroke,) = project()["snapshots"][0]["fg"]
    assert np.allclose(stroke[0], [x0 + 40, (y0 + y1) / 2], atol=0.6)
    assert abs(stroke[-1][0] - np.ceil(x0)) < 1e-6  # cut where it crossed the box's edge
    assert all(np.ceil(x0) <= x <= x1 and y0 <= y <= y1 for x, y in stroke)

    # delete the stable circle, then undo that
    page.locator("#marks-list li", has_text="stable 1").locator("button").click()
    wait_status("stable region 1 deleted")
    assert project()["stable_region"] is None and project()["auxiliary"]  # the other marks kept
    page.click("#undo")
    wait_status("Undone")
    assert project()["stable_region"] == region
    page.click("#pictures li[data-id='h00000']")
    page.wait_for_function("() => document.getElementById('marks-info').textContent.includes('stable: ')")
    page.screenshot(path=str(shots / "marks-4-undone.png"))
    assert not errors, errors
