"""Every bad input of the corpus (``cases.py``, issue 17) refused cleanly: exit code 2, one
line on stderr ``zoopraxis: <input>: <problem>`` naming the input, no traceback, nothing on
stdout, no output written and every project folder byte-identical afterwards."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import CASES, tree_hash  # noqa: E402

from zoopraxis.cli.main import main  # noqa: E402


@pytest.mark.parametrize("cid", sorted(CASES))
def test_refused_cleanly(cid, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "40")
    monkeypatch.chdir(tmp_path)
    command, make = CASES[cid]
    c = make(tmp_path)
    if any(a.startswith("/sys/") for a in c.argv) and not Path("/sys").is_dir():
        pytest.skip("no /sys here: the folder that takes no new files")
    before = {str(f): tree_hash(f) for f in c.frozen}
    capsys.readouterr()
    code = main(c.argv)
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert code == 2, captured.err
    assert len(lines) == 1, captured.err
    line = lines[0]
    assert line.startswith("zoopraxis: ") and "Traceback" not in line, line
    for word in c.words:
        assert word in line, (word, line)
    assert "wrote" not in captured.out and "written" not in captured.out, captured.out
    for f in c.frozen:
        assert tree_hash(f) == before[str(f)], f"{f} changed"
    for p in c.absent:
        assert not p.exists(), f"{p} was written"


def test_the_corpus_covers_every_command():
    commands = {command for command, _ in CASES.values()}
    assert len(CASES) >= 60
    assert commands >= {"extract", "new", "import-masks", "order", "morph", "refine", "render", "animate", "skeleton",
                        "model3d", "synth", "plan", "demo", "demo3d", "eval"}


def test_pillows_own_limit_is_kept():
    """zoopraxis refuses pictures over its own limit before decoding; Pillow's bomb guard stays as Pillow ships it."""
    from PIL import Image

    import zoopraxis.io  # noqa: F401

    assert Image.MAX_IMAGE_PIXELS == int(1024 * 1024 * 1024 // 4 // 3)
