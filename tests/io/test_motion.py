"""motion.json read and written in one place: the same bytes, every read validated."""

import json

import numpy as np
import pytest

from zoopraxis.cycle import order_snapshots
from zoopraxis.errors import InputFileError
from zoopraxis.io import MotionFile, SnapshotSequence, atomic_write_json, read_motion, write_motion


def _doc() -> dict:
    rng = np.random.default_rng(0)
    xy = rng.uniform(0, 1, (7, 2))
    d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
    doc = order_snapshots(d, [f"s{k}" for k in range(7)], seed=0).to_json()
    return {**doc, "inputs": "0" * 32}


def test_written_as_before_and_read_back(tmp_path):
    doc = _doc()
    atomic_write_json(tmp_path / "before.json", doc)
    write_motion(tmp_path / "after.json", doc)
    assert (tmp_path / "after.json").read_bytes() == (tmp_path / "before.json").read_bytes()
    motion = read_motion(tmp_path / "after.json")
    assert motion.to_json() == json.loads((tmp_path / "before.json").read_text())
    assert motion.order == tuple(doc["order"]) and motion.inputs == doc["inputs"]
    sid = doc["snapshots"][0]
    assert motion.sequences[sid] == SnapshotSequence(tuple(doc["sequences"][sid]["lead_in"]),
                                                     tuple(doc["sequences"][sid]["loop"]))
    write_motion(tmp_path / "again.json", motion)  # a MotionFile as it is
    assert (tmp_path / "again.json").read_bytes() == (tmp_path / "before.json").read_bytes()


def test_the_two_snapshot_motion_keeps_its_keys(tmp_path):
    trivial = MotionFile(cycle="half", order=("a", "b"), outliers=(), extremes=("a", "b"), filled=(), seed=0,
                         snapshots=("a", "b"), tree={},
                         sequences={"a": SnapshotSequence((), ("a", "b")), "b": SnapshotSequence((), ("b", "a"))},
                         trivial=True)
    write_motion(tmp_path / "m.json", trivial)
    doc = json.loads((tmp_path / "m.json").read_text())
    assert set(doc) == {"cycle", "order", "outliers", "extremes", "trivial", "snapshots", "tree", "seed", "filled",
                        "sequences"}
    assert read_motion(tmp_path / "m.json") == trivial


@pytest.mark.parametrize("change, needle", [
    (lambda d: d.pop("sequences"), "sequences: missing"),
    (lambda d: d.update(order="s1 s2"), "order: expected a list of snapshot ids"),
    (lambda d: d.update(order=["s1", 3]), r"order\[1\]: expected a snapshot id"),
    (lambda d: d.update(order=["nobody"]), r"order\[0\]: 'nobody' is not one of snapshots"),
    (lambda d: d.update(cycle="round"), "cycle: expected 'half' or 'full', got 'round'"),
    (lambda d: d.update(seed=True), "seed: expected an integer"),
    (lambda d: d.update(colour="red"), "colour: unknown key"),
    (lambda d: d["sequences"]["s0"].pop("loop"), "sequences.s0.loop: missing"),
    (lambda d: d["tree"].update(s0=1), "tree.s0: expected a parent snapshot id"),
    (lambda d: d["energy"].update(total="low"), "energy.total: expected a number"),
    (lambda d: d.update(inputs=7), "inputs: expected a fingerprint string"),
])
def test_every_read_names_the_file_and_the_key(tmp_path, change, needle):
    doc = _doc()
    change(doc)
    path = tmp_path / "motion.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(InputFileError, match=f"^{path}: {needle}.*; delete it to order again$"):
        read_motion(path)
    with pytest.raises(InputFileError, match=needle):  # nothing refused on reading is written
        write_motion(tmp_path / "out.json", doc)
    assert not (tmp_path / "out.json").exists()


def test_not_json_and_no_file(tmp_path):
    (tmp_path / "motion.json").write_text("{not json")
    with pytest.raises(InputFileError, match="motion.json: not valid JSON .*; delete it to order again"):
        read_motion(tmp_path / "motion.json")
    (tmp_path / "motion.json").write_text("[]")
    with pytest.raises(InputFileError, match="expected a JSON object, got list"):
        read_motion(tmp_path / "motion.json")
    with pytest.raises(InputFileError, match="nothing.json: no such file"):
        read_motion(tmp_path / "nothing.json")
