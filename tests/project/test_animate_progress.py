"""``animate_project``'s progress: every stage, in order, each counting its own steps (what
the studio's render job streams and ``zoopraxis animate`` draws one bar per stage of)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from zoopraxis.io import atomic_write_json, create_project, read_mask
from zoopraxis.project.animate import STAGES, animate_project
from zoopraxis.project.render import RenderConfig

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
PLATES = ("00000", "00006")


def box_of(mask: np.ndarray, grow: int = 8) -> list[float]:
    """The box ``(x0, y0, x1, y1)`` of a mask's pixels grown by ``grow``, ``x`` the column."""
    rows, cols = np.nonzero(mask)
    h, w = mask.shape
    return [float(max(0, cols.min() - grow)), float(max(0, rows.min() - grow)),
            float(min(w - 1, cols.max() + grow)), float(min(h - 1, rows.max() + grow))]


@pytest.fixture
def fresh(tmp_path) -> Path:
    """Two Muybridge plates, a box around each horse, nothing made yet."""
    root = create_project(tmp_path / "two", [GALLOP / "frames" / f"{p}.png" for p in PLATES]).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": p, "image": f"{p}.png", "box": box_of(read_mask(GALLOP / "masks" / f"{p}.png"))}
                        for p in PLATES]
    atomic_write_json(root / "project.json", doc)
    return root


def test_every_stage_reports_in_order(fresh):
    calls = []
    result = animate_project(fresh, ["png"], config=RenderConfig(fps=5, seconds=0.6, blur=1),
                             progress=lambda d, t, m: calls.append((d, t, m)))
    assert result.ran == STAGES == ("extract", "order", "refine", "render")
    assert calls == [(0, 0, "extract: checking the masks"), (1, 2, "extract: 00000"), (2, 2, "extract: 00006"),
                     (2, 2, "extract: 2 mask(s) written"),
                     (0, 1, "order: 2 snapshot(s)"), (1, 1, "order: 2 snapshot(s) on the path"),
                     (0, 1, "refine: 2 snapshot(s)"), (1, 1, "refine: refined"),
                     (0, 0, "render: preparing the scene"),
                     (1, 3, "render: frame 1"), (2, 3, "render: frame 2"), (3, 3, "render: frame 3"),
                     (3, 3, "render: wrote frames")]
    assert len(list((fresh / "out" / "frames").glob("frame-*.png"))) == 3
    calls.clear()  # again: nothing changed, every stage but the render says so
    result = animate_project(fresh, ["png"], config=RenderConfig(fps=5, seconds=0.6, blur=1),
                             progress=lambda d, t, m: calls.append((d, t, m)))
    assert result.fresh == ("extract", "order", "refine")
    assert calls[:5] == [(0, 0, "extract: checking the masks"), (0, 0, "extract: nothing to extract"),
                         (0, 1, "order: 2 snapshot(s)"), (1, 1, "order: up to date"), (1, 1, "refine: up to date")]
    assert [c[2].split(":")[0] for c in calls[5:]] == ["render"] * 5
