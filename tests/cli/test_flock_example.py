"""The committed example project (examples/flock) on the real flock illustration: extract,
order as a half cycle, refine with the stable region marked on the reference."""

import json
import shutil
from pathlib import Path

import numpy as np
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.io import load_project

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "flock"


def test_flock_example_extracts_orders_and_refines(data_dir, tmp_path, capsys):
    root = tmp_path / "flock"
    (root / "images").mkdir(parents=True)
    shutil.copy(EXAMPLE / "project.json", root / "project.json")
    shutil.copy(data_dir / "groups" / "flock_of_birds_illustration.jpg", root / "images")
    project = load_project(root)
    assert len(project.snapshots) == 9 and project.cycle == "half"
    assert project.stable_region is not None and project.stable_region.snapshot == "bird-01"
    assert main(["extract", str(root)]) == 0
    assert main(["refine", str(root)]) == 0  # orders first: no motion.json yet
    out = capsys.readouterr().out
    assert "was missing or stale" in out and "the stable region" in out
    doc = json.loads((root / "out" / "refined" / "refined.json").read_text())
    assert len(doc["order"]) >= 8 and doc["reference"] == "bird-01"
    # the birds fly level in the picture: no pose map may turn one by more than 15 degrees
    for sid, entry in doc["snapshots"].items():
        a = np.array(entry["pose"])[:, :2]
        u, _, vt = np.linalg.svd(a)
        r = u @ vt
        assert abs(np.degrees(np.arctan2(r[1, 0], r[0, 0]))) <= 15.0 + 1e-6, sid
    # every refined bird is still a bird of about its reference's size (scale evened out)
    areas = []
    for sid in doc["order"]:
        with Image.open(root / "out" / "refined" / f"{sid}.png") as im:
            areas.append((np.asarray(im)[..., 3] > 127).sum())
    assert min(areas) > 0.3 * max(areas)
