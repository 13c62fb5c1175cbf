"""project.json's say on silhouettes (issue 12): a snapshot's "one_animal" flag and the
project's "max_border", read, written back and obeyed by `zoopraxis order`."""

import json

import numpy as np
import pytest
from conftest import disk
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.errors import InputFileError
from zoopraxis.io import SnapshotEntry, create_project, encode_png, load_project, save_project


@pytest.fixture
def project(tmp_path):
    Image.fromarray(np.full((80, 100, 3), 200, np.uint8)).save(tmp_path / "field.png")
    p = create_project(tmp_path / "p", [tmp_path / "field.png"])
    masks = {}
    for k in range(5):
        rr, cc = np.mgrid[:80, :100]
        a, b = 20 + 3 * np.cos(2 * np.pi * k / 5), 12 + 3 * np.sin(2 * np.pi * k / 5)
        masks[f"s{k}"] = ((cc - 50) / a) ** 2 + ((rr - 40) / b) ** 2 <= 1
    masks["two"] = disk((80, 100), (18.0, 40.0), 10.0) | disk((80, 100), (80.0, 40.0), 10.0)
    masks["edge"] = disk((80, 100), (2.0, 40.0), 16.0)  # a third of its outline on the left edge
    for sid, m in masks.items():
        (p.root / "masks").mkdir(exist_ok=True)
        (p.root / "masks" / f"{sid}.png").write_bytes(encode_png(m))
    save_project(p.with_snapshots([SnapshotEntry(sid, "field.png", (0.0, 0.0, 99.0, 79.0)) for sid in masks]))
    return p.root


def _edit(root, change):
    doc = json.loads((root / "project.json").read_text())
    change(doc)
    (root / "project.json").write_text(json.dumps(doc))


def test_flags_are_read_written_and_obeyed(project, capsys):
    assert main(["order", str(project)]) == 2
    assert "two.png: two pieces" in capsys.readouterr().err

    def one(doc):
        next(s for s in doc["snapshots"] if s["id"] == "two")["one_animal"] = True

    _edit(project, one)
    assert main(["order", str(project)]) == 2
    err = capsys.readouterr().err
    assert "edge.png" in err and "--max-border" in err
    _edit(project, lambda doc: doc.update(max_border=0.5))
    assert main(["order", str(project)]) == 0
    notes = json.loads((project / "out" / "motion.json").read_text())["settings"]["silhouettes"]
    assert "2 pieces" in notes["two"] and "left out" in notes["edge"]
    p = load_project(project)
    assert p.snapshot("two").one_animal and not p.snapshot("s0").one_animal and p.max_border == 0.5
    save_project(p)  # written back as read; a snapshot without the flag carries no key
    doc = json.loads((project / "project.json").read_text())
    assert doc["max_border"] == 0.5
    assert [s.get("one_animal") for s in doc["snapshots"]] == [None] * 5 + [True, None]


@pytest.mark.parametrize("key, value, needle", [
    ("max_border", 1.5, r"max_border: expected a share in \[0, 1\]"),
    ("max_border", "most", "max_border: expected a number"),
    ("one_animal", "yes", "one_animal: expected true or false"),
])
def test_bad_values_are_refused(project, key, value, needle):
    if key == "one_animal":
        _edit(project, lambda doc: doc["snapshots"][0].update(one_animal=value))
    else:
        _edit(project, lambda doc: doc.update({key: value}))
    with pytest.raises(InputFileError, match=needle):
        load_project(project)
