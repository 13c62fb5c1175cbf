import json
import shutil

import numpy as np
import pytest
from conftest import disk, one_line_error
from PIL import Image

from zoopraxis.cli.main import main


def _save(folder, name, mask):
    folder.mkdir(parents=True, exist_ok=True)
    Image.fromarray(mask.astype(np.uint8) * 255).save(folder / name)


def _ellipses(folder, n=6):
    for k in range(n):
        rr, cc = np.mgrid[:80, :100]
        a, b = 20 + 3 * np.cos(2 * np.pi * k / n), 12 + 3 * np.sin(2 * np.pi * k / n)
        _save(folder, f"{k:02d}.png", ((cc - 50) / a) ** 2 + ((rr - 40) / b) ** 2 <= 1)


def test_order_writes_motion_json_and_plot(data_dir, tmp_path, capsys):
    src = tmp_path / "gallop"
    shutil.copytree(data_dir / "muybridge" / "horse_gallop" / "masks", src)
    out = tmp_path / "motion.json"
    plot = tmp_path / "graph.png"
    assert main(["order", str(src), "--json", str(out), "--plot", str(plot), "--seed", "1"]) == 0
    doc = json.loads(out.read_text())
    assert doc["cycle"] == "full" and doc["seed"] == 1 and doc["converged"] is True
    assert set(doc) >= {"cycle", "order", "outliers", "extremes", "energy", "converged", "seed"}
    assert set(doc["energy"]) == {"total", "local", "uniformity", "distinction"}
    png = np.asarray(Image.open(plot))
    assert png.shape[0] > 300 and png.shape[1] > 300 and png.std() > 10  # a real picture
    assert "cycle:     full" in capsys.readouterr().out
    # same seed, same bytes
    out2 = tmp_path / "again.json"
    assert main(["order", str(src), "--json", str(out2), "--seed", "1"]) == 0
    assert out2.read_bytes() == out.read_bytes()


def test_project_folder_default_output(tmp_path):
    _ellipses(tmp_path / "proj" / "masks")
    assert main(["order", str(tmp_path / "proj"), "--cycle", "half"]) == 0
    doc = json.loads((tmp_path / "proj" / "out" / "motion.json").read_text())
    assert doc["cycle"] == "half" and len(doc["order"]) >= 2


def _bad(tmp_path, capsys, args, needle):
    out = tmp_path / "motion.json"
    code = main(["order", *args, "--json", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()
    return err


def test_bad_inputs_exit_2_with_one_line(tmp_path, capsys):
    good = tmp_path / "good"
    _ellipses(good)
    # empty mask
    d = tmp_path / "empty"
    shutil.copytree(good, d)
    _save(d, "03.png", np.zeros((80, 100), bool))
    assert "03.png" in _bad(tmp_path, capsys, [str(d)], "empty")
    # cut in half by the picture's edge (a nose a few pixels into it is accepted: see below)
    d = tmp_path / "border"
    shutil.copytree(good, d)
    _save(d, "01.png", disk((80, 100), (1.0, 40.0), 15.0))
    assert "01.png" in _bad(tmp_path, capsys, [str(d)], "picture's edge")
    assert "--max-border" in _bad(tmp_path, capsys, [str(d)], "at most 25%")
    # two animals in one mask
    d = tmp_path / "two"
    shutil.copytree(good, d)
    _save(d, "02.png", disk((80, 100), (20.0, 40.0), 10.0) | disk((80, 100), (80.0, 40.0), 10.0))
    assert "--one-animal" in _bad(tmp_path, capsys, [str(d)], "02.png: two pieces")
    # fewer than 3
    d = tmp_path / "few"
    _ellipses(d, n=2)
    _bad(tmp_path, capsys, [str(d)], "at least 3")
    # identical snapshots
    d = tmp_path / "same"
    for k in range(4):
        _save(d, f"{k}.png", disk((80, 100), (50.0, 40.0), 20.0))
    _bad(tmp_path, capsys, [str(d)], "same shape")
    # not an image
    d = tmp_path / "junk"
    shutil.copytree(good, d)
    (d / "04.png").write_text("not a picture")
    assert "04.png" in _bad(tmp_path, capsys, [str(d)], "not a readable image")
    # no masks at all
    (tmp_path / "nothing").mkdir()
    _bad(tmp_path, capsys, [str(tmp_path / "nothing")], "no masks found")
    # not a folder
    _bad(tmp_path, capsys, [str(tmp_path / "missing")], "not a folder")


def test_pieces_and_the_edge_are_accepted_and_said_once(tmp_path, capsys):
    """A mask cut by an occluder, one a few pixels into the picture's edge, and two far
    pieces with --one-animal: ordered, each said once in the output and in motion.json."""
    d = tmp_path / "m"
    _ellipses(d)
    post = disk((80, 100), (50.0, 40.0), 22.0)
    post[:, 48:53] = False
    _save(d, "01.png", post)
    _save(d, "02.png", disk((80, 100), (12.0, 40.0), 15.0))  # 3 px into the left edge
    out = tmp_path / "motion.json"
    assert main(["order", str(d), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    notes = json.loads(out.read_text())["settings"]["silhouettes"]
    assert set(notes) == {"01", "02"}
    assert "2 pieces" in notes["01"] and "picture's edge left out" in notes["02"]
    assert text.count("silhouette 01:") == 1 and text.count("silhouette 02:") == 1
    _save(d, "03.png", disk((80, 100), (20.0, 40.0), 10.0) | disk((80, 100), (75.0, 40.0), 10.0))
    assert main(["order", str(d), "--json", str(out)]) == 2
    capsys.readouterr()
    assert main(["order", str(d), "--json", str(out), "--one-animal"]) == 0
    assert "2 pieces" in json.loads(out.read_text())["settings"]["silhouettes"]["03"]


def test_usage_errors_exit_2(deep, capsys):
    _ellipses(deep / "m")
    assert main(["order", str(deep / "m"), "--cycle", "sideways"]) == 2
    one_line_error(capsys, "--cycle", "sideways")
    assert main(["order", str(deep / "m"), "--points", "many"]) == 2
    one_line_error(capsys, "--points", "many")
    for bad in ("5", "-0.1", "1", "nan"):  # the option's own name, not the Python keyword's
        assert main(["order", str(deep / "m"), "--trim", bad]) == 2
        one_line_error(capsys, "--trim", bad)


def test_aux_file(tmp_path, capsys):
    _ellipses(tmp_path / "m")
    aux = tmp_path / "aux.json"
    aux.write_text(json.dumps({"00": [{"label": "legs", "xy": [[40, 40], [60, 40]]}]}))
    assert main(["order", str(tmp_path / "m"), "--aux", str(aux), "--json", str(tmp_path / "o.json")]) == 0
    aux.write_text(json.dumps({"00": [{"label": "legs"}]}))
    assert main(["order", str(tmp_path / "m"), "--aux", str(aux)]) == 2
    assert "00[0]" in capsys.readouterr().err


COMMANDS = ["order", "new", "extract", "import-masks", "morph", "refine", "render", "animate", "demo", "skeleton",
            "model3d", "eval order", "eval extract", "eval interp", "eval bullseye"]


@pytest.mark.parametrize("args", [[], ["eval"], *([*c.split(), ] for c in COMMANDS)], ids=["zoopraxis", "eval", *COMMANDS])
def test_help_shows_an_example(args, capsys):
    assert main([*args, "--help"]) == 0
    out = capsys.readouterr().out
    assert "Example: zoopraxis " in " ".join(out.split()), out  # (rich may wrap the line)
    assert "Usage: zoopraxis" in out


def test_order_of_a_project_uses_its_own_auxiliary_contours(gallop, monkeypatch):
    # without --aux, `zoopraxis order PROJECT` passed auxiliary=None explicitly, and the
    # project's own contours (project.json "auxiliary") were never used
    from zoopraxis.io import load_project, save_project
    from zoopraxis.project import order as order_module

    project = load_project(gallop)
    sid = project.snapshots[0].id
    x0, y0, x1, y1 = project.snapshots[0].box
    doc = project.to_json()
    doc["auxiliary"] = {sid: [{"label": "left", "xy": [[x0 + 5, y1 - 5], [x0 + 15, y1 - 20]]}]}
    from zoopraxis.io import parse_project

    save_project(parse_project(doc, gallop))
    seen = {}
    real = order_module.order_masks

    def spy(masks, **options):
        seen.update(options)
        return real(masks, **options)

    monkeypatch.setattr(order_module, "order_masks", spy)
    assert main(["order", str(gallop)]) == 0
    assert set(seen["auxiliary"]) == {sid} and seen["auxiliary"][sid][0]["label"] == "left"
