import json

import numpy as np
import pytest

from zoopraxis.errors import InputFileError
from zoopraxis.io import RefinedFile, read_refined, write_refined


def _doc() -> dict:
    snap = {"file": "a.png", "pose": [[1, 0, 0], [0, 1, 0]], "placement": [[1, 0, 2], [0, 1, 3]],
            "rest": [[1, 0, -2], [0, 1, -3]], "points": [[0, 0], [1, 0], [1, 1]]}
    return {"reference": "a", "order": ["a", "b"], "branches": {}, "cycle": "half",
            "canvas": {"origin": [2.0, 3.0], "scale": 0.5, "size": [40, 30], "frame": "..."},
            "snapshots": {"a": snap, "b": {**snap, "file": "b.png"}}, "pose": {}, "stable": {}, "morphology": {},
            "appearance": [], "settings": {}, "seconds": {}, "inputs": "abc"}


def test_read_back_what_was_written(tmp_path):
    path = write_refined(tmp_path / "refined.json", _doc())
    r = read_refined(path)
    assert isinstance(r, RefinedFile) and r.reference == "a" and r.order == ("a", "b") and r.cycle == "half"
    assert r.origin == (2.0, 3.0) and r.scale == 0.5 and r.size == (40, 30) and r.inputs == "abc"
    assert r.snapshots["b"].file == "b.png" and r.snapshots["a"].pose.shape == (2, 3)
    np.testing.assert_array_equal(r.snapshots["a"].points, [[0, 0], [1, 0], [1, 1]])
    assert r.doc == json.loads(path.read_text())


@pytest.mark.parametrize("change, needle", [
    (lambda d: d.pop("canvas"), "canvas: missing"),
    (lambda d: d.update(extra=1), "extra: unknown key"),
    (lambda d: d.update(reference="z"), "reference: 'z' is not one of snapshots"),
    (lambda d: d.update(order=["a", "q"]), r"order\[1\]: 'q' is not one of snapshots"),
    (lambda d: d.update(cycle="round"), "cycle: expected 'half' or 'full'"),
    (lambda d: d["canvas"].update(scale=0), "canvas.scale: expected a positive number"),
    (lambda d: d["canvas"].update(size=[40.5, 30]), "canvas.size: expected"),
    (lambda d: d["snapshots"]["a"].update(pose=[[1, 0], [0, 1]]), "snapshots.a.pose: expected a 2 x 3 array"),
    (lambda d: d["snapshots"]["b"].update(points=[[0, 0]]), "snapshots.b.points: expected 3 points"),
    (lambda d: d["snapshots"]["a"].update(rest=[[1, 0, "x"], [0, 1, 0]]), "snapshots.a.rest: expected an array"),
    (lambda d: d["snapshots"]["a"].pop("file"), "snapshots.a.file: missing"),
    (lambda d: d["snapshots"]["a"].update(file="../a.png"), "snapshots.a.file: expected a file name in the refined"),
])
def test_every_read_names_the_file_and_the_key(tmp_path, change, needle):
    doc = _doc()
    change(doc)
    path = tmp_path / "refined.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(InputFileError, match=f"^{path}: {needle}.*; run zoopraxis refine again$"):
        read_refined(path)
    with pytest.raises(InputFileError, match=needle):  # what reading refuses is never written
        write_refined(tmp_path / "out.json", doc)
    assert not (tmp_path / "out.json").exists()


def test_not_json_and_no_file(tmp_path):
    (tmp_path / "refined.json").write_text("{not json")
    with pytest.raises(InputFileError, match="refined.json: not valid JSON .*; run zoopraxis refine again"):
        read_refined(tmp_path / "refined.json")
    with pytest.raises(InputFileError, match="nothing.json: no such file; refine the project first"):
        read_refined(tmp_path / "nothing.json")
