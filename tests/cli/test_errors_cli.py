"""Every error of the command line is one line ``zoopraxis: <input>: <problem>`` on stderr
and exit code 2, whatever the terminal's width and however long the paths: bad option
values, usage errors (a missing argument, an unknown option or command, an extra
argument) and our own errors. Nothing is printed before it (no progress bar, no report)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import one_line_error
from PIL import Image

from zoopraxis.cli.main import main


def _masks(folder, n=4):
    folder.mkdir(parents=True, exist_ok=True)
    rr, cc = np.mgrid[:80, :100]
    for k in range(n):
        m = ((cc - 50) / (20 + 3 * k)) ** 2 + ((rr - 40) / 12) ** 2 <= 1
        Image.fromarray(m.astype(np.uint8) * 255).save(folder / f"{k:02d}.png")
    return folder


USAGE = [  # (arguments, words the line must hold); {d} is the deep folder
    (["order", "{d}/m", "--cycle", "sideways"], ["--cycle", "'sideways'", "half", "full"]),
    (["order"], ["SOURCE", "missing argument", "zoopraxis order --help"]),
    (["order", "{d}/m", "--bogus"], ["--bogus", "no such option"]),
    (["order", "{d}/m", "--seed", "abc"], ["--seed", "integer"]),
    (["order", "{d}/m", "{d}/extra"], ["order", "extra argument", "{d}/extra"]),
    (["eval", "nosuch"], ["eval", "no such command 'nosuch'"]),
    (["nosuch"], ["zoopraxis: nosuch: no such command", "zoopraxis --help"]),  # once "zoopraxis: zoopraxis: ..."
    (["model3d", "{d}/x.png", "--out"], ["--out", "requires an argument"]),
    (["morph", "{d}/a.png", "{d}/b.png", "--frames", "0", "--out", "{d}/o"], ["--frames", "at least 1"]),
    (["render", "{d}/p", "--size", "big"], ["--size", "WxH", "'big'"]),
    (["demo", "--seconds", "0", "--out", "{d}/demo"], ["--seconds", "more than 0"]),
    (["extract", "{d}/herd.jpg"], ["{d}/herd.jpg", "--box"]),
    (["skeleton", "{d}/m/00.png", "--head", "up,down", "--json", "{d}/s.json"], ["--head", "'up,down'"]),
]

INPUT = [  # our own errors: the input they name
    (["order", "{d}/missing"], ["{d}/missing", "not a folder"]),
    (["render", "{d}/nonexist"], ["{d}/nonexist", "not a zoopraxis project"]),
    (["animate", "{d}/nonexist"], ["{d}/nonexist", "not a zoopraxis project"]),
    (["refine", "{d}/nonexist"], ["{d}/nonexist", "not a zoopraxis project"]),
    (["import-masks", "{d}/nonexist", "{d}/m"], ["{d}/nonexist", "not a zoopraxis project"]),
    (["extract", "{d}/nonexist.jpg", "--box", "1,2,30,40", "--out", "{d}/o"], ["{d}/nonexist.jpg", "no such file"]),
    (["new", "{d}/proj", "{d}/nonexist.jpg"], ["{d}/nonexist.jpg", "no such file"]),
    (["skeleton", "{d}/nonexist.png", "--json", "{d}/s.json"], ["{d}/nonexist.png", "no such file"]),
    (["model3d", "{d}/nonexist.png", "--mask", "{d}/m/00.png", "--out", "{d}/a.glb"], ["{d}/nonexist.png"]),
    (["eval", "order", "{d}/m"], ["{d}/m/cycle.json"]),
    (["eval", "extract", "{d}/m"], ["{d}/m", "frames"]),
    (["eval", "interp", "{d}/m"], ["{d}/m", "frames"]),
    (["eval", "bullseye", "{d}/m"], ["{d}/m", "shapes"]),
]


def test_an_evaluation_checks_every_sequence_before_scoring_any(data_dir, deep, capsys):
    """A good sequence then a bad one: refused in one line, before the good one's progress."""
    good = data_dir / "davis" / "bear"  # cycle.json, frames/*.jpg
    for cmd, words in (("order", ["cycle.json"]), ("extract", ["frames/*.jpg"]), ("interp", ["frames/*.jpg"])):
        assert main(["eval", cmd, str(good), str(deep)]) == 2
        one_line_error(capsys, str(deep), *words)
    assert main(["eval", "order", str(good), str(deep / "missing")]) == 2
    one_line_error(capsys, str(deep / "missing"), "not a folder")


@pytest.mark.parametrize("args, words", USAGE + INPUT, ids=[" ".join(a[:2]) for a, _ in USAGE + INPUT])
def test_every_error_is_one_line_naming_its_input(deep, capsys, args, words):
    _masks(deep / "m")
    fill = [a.replace("{d}", str(deep)) for a in args]
    assert main(fill) == 2
    line = one_line_error(capsys, *(w.replace("{d}", str(deep)) for w in words))
    assert "rendering" not in line and "Usage" not in line and "│" not in line
    assert not (deep / "o").exists() and not (deep / "demo").exists() and not (deep / "s.json").exists()


def test_the_installed_command_at_40_columns(deep):
    """The real entry point, in a terminal 40 columns wide (the parser's own usage box
    would wrap the message over several lines)."""
    _masks(deep / "m")
    env = {**os.environ, "COLUMNS": "40", "TERM": "xterm-256color", "FORCE_COLOR": "1"}
    code = "import sys; from zoopraxis.cli.main import main; sys.exit(main())"
    for args, words in ((["order", str(deep / "m"), "--cycle", "sideways"], ["--cycle", "sideways"]),
                        (["render", str(deep / "nonexist")], [str(deep / "nonexist")])):
        run = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, timeout=120)
        assert run.returncode == 2 and run.stdout == "", run.stdout
        assert run.stderr.count("\n") == 1 and run.stderr.startswith("zoopraxis: "), run.stderr
        assert all(w in run.stderr for w in words), run.stderr


def test_help_stays_rich_and_bare_groups_show_it(capsys):
    assert main(["order", "--help"]) == 0
    out = capsys.readouterr().out
    assert "--cycle" in out and "Example" in out
    for argv, word in (([], "order"), (["eval"], "bullseye")):  # a bare group's help, once (it was printed twice)
        assert main(argv) == 0
        out = capsys.readouterr().out
        assert word in out and out.count("Usage:") == 1, out


def test_the_studio_on_an_address_it_cannot_serve_on(tmp_path, capsys, monkeypatch):
    """A port in use or a host of another machine: one line naming the option, before
    anything is made (found by fuzzing: the URL was printed, then uvicorn's own error, exit 3)."""
    import socket

    from zoopraxis.io import create_project

    served = []
    monkeypatch.setattr("zoopraxis.studio.serve", lambda root, **kw: served.append(root))
    root = create_project(tmp_path / "p", [Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data"
                                           / "horse_gallop" / "frames" / "00000.png"]).root
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["studio", str(root), "--no-browser", "--port", str(port)]) == 2
        one_line_error(capsys, "--port", str(port), "in use")
        assert main(["studio", str(tmp_path / "new"), "--create", "--picture", str(root / "images" / "00000.png"),
                     "--no-browser", "--port", str(port)]) == 2
        one_line_error(capsys, "--port")
    assert not (tmp_path / "new").exists()
    assert main(["studio", str(root), "--no-browser", "--host", "192.0.2.1", "--port", "0"]) == 2  # TEST-NET-1
    one_line_error(capsys, "--host", "192.0.2.1")
    assert served == []
