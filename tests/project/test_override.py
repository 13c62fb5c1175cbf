"""The user's motion path (the studio's override): its energy against Eq. 2-5 on the
ordering's own distances, the optimiser's path giving the optimiser's energy, the motion
file rebuilt for the path, the refusals, and current_motion keeping or dropping it."""

from __future__ import annotations

import json
import logging
import shutil
from pathlib import Path

import numpy as np
import pytest

from zoopraxis.cycle import find_outliers, motion_sequence, path_energy
from zoopraxis.errors import ConfigError
from zoopraxis.io import atomic_write_json, create_project, read_motion
from zoopraxis.project.import_masks import import_masks

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"


@pytest.fixture(scope="module")
def ordered(tmp_path_factory):
    """The 13 Muybridge plates, masks imported, ordered once (motion.json and graph.json),
    and the ordering's own result (its distances straight from the ordering)."""
    from zoopraxis.project.order import current_motion, order_folder

    frames = sorted((GALLOP / "frames").glob("*.png"))
    root = create_project(tmp_path_factory.mktemp("gallop") / "gallop", frames).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": f.stem, "image": f.name} for f in frames]
    atomic_write_json(root / "project.json", doc)
    import_masks(root, GALLOP / "masks")
    motion, ran = current_motion(root)
    assert ran and (root / "out" / "graph.json").is_file()
    result, _ = order_folder(root)  # the same ordering (same seed), for its distance matrix
    assert list(result.order) == list(motion.order)
    return root, result


@pytest.fixture
def project(ordered, tmp_path):
    root, result = ordered
    copy = tmp_path / "gallop"
    shutil.copytree(root, copy)
    return copy, result


def independent_energy(result, order, closed):
    """Eq. 5 with the ordering's matrix and its normalisation worked out here: the largest
    distance between the inliers of find_outliers (c = 2)."""
    d = result.distances
    inl = np.flatnonzero(~find_outliers(d, c=2.0))
    index = {s: k for k, s in enumerate(result.ids)}
    return path_energy(d, [index[s] for s in order], closed=closed, scale=d[np.ix_(inl, inl)].max())


def test_the_energy_of_a_path_is_eq5_on_the_orderings_distances(project):
    from zoopraxis.project.override import path_energy_of

    root, result = project
    rng = np.random.default_rng(3)
    for cycle, n in (("full", 13), ("full", 5), ("half", 8), ("half", 2)):
        order = list(rng.permutation(result.ids)[:n])
        got, _ = path_energy_of(root, order, cycle)
        want = independent_energy(result, order, cycle == "full")
        for term in ("total", "local", "uniformity", "distinction"):
            assert abs(getattr(got, term) - getattr(want, term)) < 1e-12, (cycle, n, term)


def test_the_optimisers_path_gives_the_optimisers_energy_and_a_worse_one_more(project):
    from zoopraxis.project.override import path_energy_of

    root, result = project
    motion = read_motion(root / "out" / "motion.json")
    got, graph = path_energy_of(root, motion.order, motion.cycle)
    assert abs(got.total - result.energy.total) < 1e-12 and abs(got.local - result.energy.local) < 1e-12
    assert abs(got.total - motion.energy["total"]) < 1e-6  # motion.json rounds to 6 places
    assert graph.optimised["order"] == list(motion.order) and graph.optimised["cycle"] == motion.cycle
    swapped = list(motion.order)
    swapped[1], swapped[7] = swapped[7], swapped[1]  # two poses far apart in the gallop
    worse, _ = path_energy_of(root, swapped, motion.cycle)
    assert worse.total > got.total + 0.01 and worse.local > got.local


def test_the_energy_answers_from_the_recorded_graph_and_makes_it_again_from_the_masks(project, monkeypatch):
    import zoopraxis.project.order as order_module
    from zoopraxis.project.graph import project_graph

    root, result = project

    def never(*a, **k):
        raise AssertionError("distances computed again")

    monkeypatch.setattr(order_module, "snapshot_distances", never)
    graph = project_graph(root)  # from out/graph.json: no distances computed
    assert np.array_equal(graph.distances, result.distances) and graph.ids == result.ids
    monkeypatch.undo()
    (root / "out" / "graph.json").unlink()
    again = project_graph(root)  # from the masks, as ordering computes them
    assert again.ids == result.ids and np.abs(again.distances - result.distances).max() < 1e-12
    assert again.optimised is None and (root / "out" / "graph.json").is_file()
    (root / "out" / "graph.json").write_text("{not json")  # a broken cache is made again, not an error
    assert project_graph(root).ids == result.ids


def test_the_override_motion_file_has_the_path_its_energy_and_a_tree_to_it(project):
    from zoopraxis.project.override import override_motion

    root, result = project
    order = list(result.order)
    user = order[:4] + order[6:9]  # four left off: 4, 5, 9..12
    user[0], user[1] = user[1], user[0]
    m = override_motion(root, user, "half")
    root_motion = root / "out" / "motion.json"
    before = root_motion.read_bytes()
    assert root_motion.read_bytes() == before  # not written by override_motion
    doc = m.to_json()
    assert doc["override"] is True and doc["order"] == user and doc["cycle"] == "half"
    assert "converged" not in doc and doc["filled"] == []
    assert abs(doc["energy"]["total"] - independent_energy(result, user, False).total) < 1e-6
    off = set(result.ids) - set(user)
    assert set(doc["tree"]) == off and set(doc["sequences"]) == set(result.ids)
    index = {s: k for k, s in enumerate(result.ids)}
    parent = {index[c]: index[p] for c, p in doc["tree"].items()}
    for sid in result.ids:  # every snapshot reaches the path through the tree, then plays it
        seq = doc["sequences"][sid]
        want = motion_sequence(index[sid], [index[s] for s in user], parent, closed=False)
        assert [index[s] for s in seq["lead_in"]] == list(want.lead_in)
        assert set(seq["loop"]) == set(user) and (sid in user) == (not seq["lead_in"])
        if seq["lead_in"]:
            assert doc["tree"][seq["lead_in"][-1]] == seq["loop"][0]
    d = result.distances  # each left-off snapshot hangs from its nearest tree node
    for c, p in parent.items():
        assert d[c, p] <= d[c, [index[s] for s in user]].min() + 1e-12
    from zoopraxis.io import MotionFile

    assert MotionFile.from_json(json.loads(json.dumps(doc))) == m  # what read_motion reads back


@pytest.mark.parametrize("order, cycle, words", [
    (["00000", "nope"], "half", "order[1]: 'nope' is not a snapshot"),
    (["00000", "00003", "00000"], "half", "order[2]: '00000' is already order[0]"),
    (["00000"], "half", "order: a half cycle needs at least 2 snapshots, got 1"),
    (["00000", "00005"], "full", "order: a full cycle needs at least 3 snapshots, got 2"),
    (["00000", "00005", "00007"], "auto", "cycle: expected 'half' or 'full', got 'auto'"),
    (["00000", 5], "half", "order[1]: expected a snapshot id, got 5"),
    ("00000", "half", "order: expected a list of snapshot ids, got str"),
])
def test_bad_paths_are_refused_in_one_line(project, order, cycle, words):
    from zoopraxis.project.override import override_motion, path_energy_of

    root, _ = project
    for fn in (path_energy_of, override_motion):
        with pytest.raises(ConfigError) as e:
            fn(root, order, cycle)
        assert words in str(e.value) and "\n" not in str(e.value)


def test_an_excluded_snapshot_or_one_without_a_mask_is_refused(project):
    from zoopraxis.project.override import override_motion

    root, _ = project
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"][3]["excluded"] = True
    atomic_write_json(root / "project.json", doc)
    with pytest.raises(ConfigError, match=r"order\[1\]: snapshot '00003' is excluded"):
        override_motion(root, ["00000", "00003"], "half")
    (root / "masks" / "00004.png").unlink()
    with pytest.raises(ConfigError, match=r"order\[2\]: snapshot '00004' has no mask yet"):
        override_motion(root, ["00000", "00001", "00004"], "half")


def test_current_motion_keeps_an_override_through_an_unrelated_change(project):
    from zoopraxis.project.order import current_motion
    from zoopraxis.project.override import override_motion
    from zoopraxis.project.folder import ProjectFolder

    root, result = project
    user = list(result.order)[::-1][:9]
    folder = ProjectFolder(root)
    saved = override_motion(folder, user, "full")
    folder.write_motion(saved)
    motion, ran = current_motion(root)
    assert not ran and motion == saved
    doc = json.loads((root / "project.json").read_text())
    doc["seed"], doc["cycle"] = 11, "half"  # what ordering reads changed, nothing on the path
    atomic_write_json(root / "project.json", doc)
    motion, ran = current_motion(root)
    assert ran and motion.override and list(motion.order) == user and motion.cycle == "full"
    assert motion.energy == saved.energy and motion.seed == 11  # the same distances
    assert read_motion(root / "out" / "motion.json") == motion
    assert current_motion(root) == (motion, False)


def test_current_motion_drops_an_override_when_a_snapshot_on_it_is_excluded(project, caplog):
    from zoopraxis.project.order import current_motion
    from zoopraxis.project.override import override_motion
    from zoopraxis.project.folder import ProjectFolder

    root, result = project
    folder = ProjectFolder(root)
    folder.write_motion(override_motion(folder, ["00000", "00006", "00002", "00009"], "half"))
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"][6]["excluded"] = True
    atomic_write_json(root / "project.json", doc)
    with caplog.at_level(logging.WARNING, logger="zoopraxis.project.order"):
        motion, ran = current_motion(root)
    assert ran and not motion.override and "00006" not in motion.snapshots
    assert len(motion.order) >= 3 and motion.converged is not None
    assert any("override is dropped" in r.getMessage() and "'00006'" in r.getMessage() for r in caplog.records)


def test_motion_json_reads_the_override_key_and_refuses_one_of_the_wrong_type(tmp_path):
    from zoopraxis.errors import InputFileError
    from zoopraxis.io import MotionFile, SnapshotSequence, write_motion

    m = MotionFile(cycle="half", order=("a", "b"), outliers=(), extremes=("a", "b"), filled=(), seed=0,
                   snapshots=("a", "b"), tree={}, sequences={"a": SnapshotSequence((), ("a", "b")),
                                                             "b": SnapshotSequence((), ("b", "a"))}, override=True)
    path = write_motion(tmp_path / "motion.json", m)
    assert json.loads(path.read_text())["override"] is True and read_motion(path) == m
    doc = {**m.to_json(), "override": "yes"}
    with pytest.raises(InputFileError, match="override: expected true or false"):
        MotionFile.from_json(doc)
