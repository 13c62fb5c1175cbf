"""Many projects and long renders on Dask (a LocalCluster of 2 processes): the same bytes as
the serial run, a failing project reported while the others finish, and the refusals."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from zoopraxis.cli.main import main

HERD = Path(__file__).resolve().parents[2] / "examples" / "herd"


@pytest.fixture(scope="module")
def demo_project(tmp_path_factory) -> Path:
    """The demo's project, small (480x270, 8 frames a second, one second, no blur)."""
    from zoopraxis.project.demo import run_demo

    out = tmp_path_factory.mktemp("demo")
    return Path(run_demo(out, seconds=1.0, fps=8.0, width=480, height=270, blur=1)["project"])


def _stale_copy(src: Path, dst: Path) -> Path:
    """A copy of a made project whose ordering, refinement and clips are gone."""
    shutil.copytree(src, dst)
    for name in ("motion.json", "graph.png", "animation.gif", "animation.mp4"):
        (dst / "out" / name).unlink(missing_ok=True)
    shutil.rmtree(dst / "out" / "refined", ignore_errors=True)
    return dst


def _herd(data_dir: Path, dst: Path) -> Path:
    (dst / "images").mkdir(parents=True)
    shutil.copy(HERD / "project.json", dst / "project.json")
    shutil.copy(data_dir / "groups" / "darknet_horses.jpg", dst / "images")
    return dst


def _broken(demo: Path, dst: Path) -> Path:
    shutil.copytree(demo, dst)
    picture = next((dst / "images").iterdir())
    picture.write_bytes(b"not a picture")
    shutil.rmtree(dst / "out" / "refined")
    return dst


def _files(root: Path) -> dict[str, object]:
    """Every file under ``root`` by its path: the bytes, except the stage timings of
    ``refined.json`` (seconds measured, not made)."""
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_file():
            key = str(p.relative_to(root))
            if p.name == "refined.json":
                doc = json.loads(p.read_text())
                doc.pop("seconds", None)
                out[key] = doc
            else:
                out[key] = p.read_bytes()
    return out


def test_batch_on_two_workers_writes_what_the_serial_run_writes(dask_client, demo_project, data_dir, tmp_path):
    from zoopraxis.project.batch import batch_projects

    runs = {}
    for name, c in (("serial", None), ("dask", dask_client)):
        base = tmp_path / name
        projects = [_stale_copy(demo_project, base / "demo-a"), _broken(demo_project, base / "broken"),
                    _stale_copy(demo_project, base / "demo-b")]
        seen = []
        outcomes = batch_projects([str(p) for p in projects], formats=("gif", "mp4"), client=c,
                                  progress=lambda done, total, message: seen.append((done, total, message)))
        herd = batch_projects([str(_herd(data_dir, base / "herd"))], stage="extract", client=c)
        runs[name] = (base, outcomes + herd, seen)
    for name, (base, outcomes, seen) in runs.items():
        a, broken, b, herd = outcomes
        assert (a.status, b.status) == ("ran", "ran") and a.ran == ("order", "refine", "render"), (name, a)
        assert a.fresh == ("extract",)
        # the broken project fails with its one-line reason, naming the picture; the others finish
        assert broken.status == "failed" and "herd.png" in broken.reason and "\n" not in broken.reason
        assert not (base / "broken" / "out" / "refined").exists()
        assert herd.status == "ran" and herd.ran == ("extract",)
        assert [d for d, _, _ in seen] == [1, 2, 3] and all(t == 3 for _, t, _ in seen)
    serial, dask = runs["serial"][0], runs["dask"][0]
    for project in ("demo-a", "demo-b", "herd", "broken"):
        mine, theirs = _files(serial / project), _files(dask / project)
        assert mine.keys() == theirs.keys(), project
        assert len(mine) > (2 if project == "broken" else 5), project
        for key in mine:
            assert mine[key] == theirs[key], f"{project}/{key}"


def test_a_render_split_across_workers_is_the_serial_render(dask_client, demo_project, tmp_path):
    from zoopraxis.project.render import RenderConfig, prepare_scene, render_frames, render_project

    scene = prepare_scene(demo_project)
    n = 13  # not a multiple of the 6 runs: the runs are of unequal length
    serial = render_frames(scene, n)
    seen = []
    split = render_frames(prepare_scene(demo_project), n, client=dask_client,
                          progress=lambda done, total, message: seen.append((done, total)))
    assert len(split) == n
    for k, (a, b) in enumerate(zip(serial, split)):
        assert a.dtype == b.dtype == np.uint8 and np.array_equal(a, b), f"frame {k}"
    assert all(np.abs(a.astype(int) - b.astype(int)).mean() > 0.2 for a, b in zip(serial[:-1], serial[1:]))
    assert [t for _, t in seen] == [n] * 6 and [d for d, _ in seen][-1] == n
    assert all(d1 < d2 for (d1, _), (d2, _) in zip(seen[:-1], seen[1:]))
    # the clips written are the same bytes
    config = RenderConfig(seconds=1.5, size=(240, 136))
    here = render_project(demo_project, ("gif", "mp4", "png"), config=config, out=tmp_path / "serial")
    there = render_project(demo_project, ("gif", "mp4", "png"), config=config, out=tmp_path / "dask", client=dask_client)
    for a, b in zip(here, there):
        if a.is_dir():
            names = sorted(p.name for p in a.iterdir())
            assert len(names) >= 12 and names == sorted(p.name for p in b.iterdir())
            assert all((a / m).read_bytes() == (b / m).read_bytes() for m in names)
        else:
            assert a.read_bytes() == b.read_bytes(), a.name


def test_batch_refuses_what_it_cannot_run(demo_project, tmp_path):
    from zoopraxis.errors import ConfigError
    from zoopraxis.project.batch import batch_projects

    with pytest.raises(ConfigError, match="given twice"):
        batch_projects([str(demo_project), str(demo_project / ".." / demo_project.name)])
    with pytest.raises(ConfigError, match="--stage: expected one of"):
        batch_projects([str(demo_project)], stage="paint")
    with pytest.raises(ConfigError, match="no project"):
        batch_projects([])


def test_batch_command(demo_project, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "40")
    good = _stale_copy(demo_project, tmp_path / "good")
    missing = tmp_path / "nowhere"
    report = tmp_path / "batch.json"
    assert main(["batch", str(good), str(missing), "--stage", "order", "--json", str(report)]) == 1
    out = capsys.readouterr().out
    assert "1 of 2 projects done, 1 failed" in out
    assert f"{missing}: not a zoopraxis project" in out
    doc = json.loads(report.read_text())
    assert [p["status"] for p in doc["projects"]] == ["ran", "failed"] and doc["failed"] == 1
    assert doc["projects"][0]["ran"] == ["order"] and (good / "out" / "motion.json").is_file()
    assert not (good / "out" / "refined").exists()  # --stage order stops there
    assert main(["batch", str(good), "--stage", "order"]) == 0
    assert "fresh" in capsys.readouterr().out  # nothing out of date: nothing ran


@pytest.mark.parametrize("args, words", [
    (["--workers", "0"], ["--workers", ">= 1"]),
    (["--workers", "100000"], ["--workers", "a core", "--scheduler"]),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:9"], ["--scheduler", "give one of them"]),
    (["--scheduler", "tcp://127.0.0.1:9"], ["--scheduler tcp://127.0.0.1:9", "no Dask scheduler answered"]),
    (["--stage", "paint"], ["--stage", "expected one of"]),
    (["--format", "bmp"], ["--format", "unknown format"]),
])
def test_batch_bad_options_are_one_line(demo_project, capsys, monkeypatch, args, words):
    monkeypatch.setenv("COLUMNS", "40")
    monkeypatch.setattr("zoopraxis.cluster.CONNECT_TIMEOUT", 1.0)
    before = _files(demo_project)
    assert main(["batch", str(demo_project), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("zoopraxis:") and all(w in err[0] for w in words), err
    assert _files(demo_project) == before
