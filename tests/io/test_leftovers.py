"""What a killed write leaves (issue 17, nothing lost): the atomic writers' own temporaries
found and removed, a folder moved aside put back, and nothing else touched: a user's file
that looks similar stays, links are neither followed nor removed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np

from zoopraxis.io import atomic_write_bytes, create_project, encode_png
from zoopraxis.io._animation import write_animation
from zoopraxis.io._leftovers import leftover_kind, remove_leftovers

#: What killed writers leave, as the writers name them (tempfile: 8 of [a-z0-9_]).
OURS_FILES = [".project.json.k3j_x9q2.tmp", "out/.animation.mp4.ab_c1234.tmp.mp4", "out/.animation.gif.zz99zz99.tmp",
              "masks/.a.png.q1w2e3r4.tmp", "out/refined/.refined.json.abcdefgh.tmp",
              "out/studio/history/.000003.json.0000_000.tmp"]
OURS_FOLDERS = ["out/.frames.m4n5b6v7.tmp", "out/refined/.deep.abcdefgh.tmp"]
#: A user's files and folders that look like ours but are not.
USERS = [".notes.tmp", "out/.animation.gif.tmp", "out/.clip.mp4.ABCDEFGH.tmp", "out/clip.mp4.abcdefgh.tmp",
         "out/.clip.abcdefg.tmp", "out/.clip.abcdefghi.tmp", "out/.x.abcdefgh.tmp.txt.bak", "masks/.a.png.old",
         "out/.a.abcdefgh.tmp.much-too-long-suffix", "out/.plans.abcdefgh.OLD", "images/.b.abcdefgh.tmpx"]


def plant(root: Path) -> None:
    for rel in OURS_FILES + USERS:
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_bytes(b"half a file")
    for rel in OURS_FOLDERS:
        (root / rel).mkdir(parents=True)
        (root / rel / "frame-00000.png").write_bytes(b"half")
        (root / rel / "sub").mkdir()


def test_the_writers_own_temporaries_go_and_a_users_lookalikes_stay(tmp_path):
    root = tmp_path / "p"
    root.mkdir()
    plant(root)
    before_users = {rel: (root / rel).read_bytes() for rel in USERS}
    removed = remove_leftovers(root)
    assert sorted(str(p.relative_to(root)) for p in removed) == sorted(OURS_FILES + OURS_FOLDERS)
    for rel in OURS_FILES + OURS_FOLDERS:
        assert not os.path.lexists(root / rel), rel
    for rel, data in before_users.items():
        assert (root / rel).read_bytes() == data, rel
    assert remove_leftovers(root) == []  # nothing more


def test_names_and_depth_limit_what_goes(tmp_path):
    plant(tmp_path)
    removed = remove_leftovers(tmp_path / "out", names={"animation.gif", "frames"}, recursive=False)
    assert [p.name for p in removed] == [".animation.gif.zz99zz99.tmp", ".frames.m4n5b6v7.tmp"]
    assert (tmp_path / "out" / ".animation.mp4.ab_c1234.tmp.mp4").exists()  # not one of the names
    assert (tmp_path / "out" / "refined" / ".refined.json.abcdefgh.tmp").exists()  # not this deep


def test_links_are_neither_followed_nor_removed(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / ".mine.abcdefgh.tmp").write_bytes(b"a user's file outside the project")
    root = tmp_path / "p"
    (root / "out").mkdir(parents=True)
    os.symlink(elsewhere, root / "out" / "linked")
    os.symlink(elsewhere / ".mine.abcdefgh.tmp", root / "out" / ".link.abcdefgh.tmp")
    assert remove_leftovers(root) == []
    assert (elsewhere / ".mine.abcdefgh.tmp").read_bytes() == b"a user's file outside the project"
    assert (root / "out" / ".link.abcdefgh.tmp").is_symlink()


def test_a_folder_moved_aside_comes_back_when_its_replacement_never_arrived(tmp_path):
    # atomic_folder replaces out/frames in two renames: frames -> .frames.XXXXXXXX.old/frames,
    # then the new one in; a kill between them leaves no out/frames at all
    out = tmp_path / "out"
    frames = [np.full((6, 8, 3), k * 40, np.uint8) for k in range(3)]
    write_animation(frames, out / "frames", fps=5, format="png")
    old_bytes = {p.name: p.read_bytes() for p in (out / "frames").iterdir()}
    aside = out / ".frames.abcdefgh.old"
    aside.mkdir()
    os.replace(out / "frames", aside / "frames")
    (out / ".frames.zyxwvuts.tmp").mkdir()  # the new one, filled, never moved in
    (out / ".frames.zyxwvuts.tmp" / "frame-00000.png").write_bytes(encode_png(frames[0]))
    assert leftover_kind(aside) == "old"
    removed = remove_leftovers(out)
    assert [p.name for p in removed] == [".frames.abcdefgh.old", ".frames.zyxwvuts.tmp"]
    assert {p.name: p.read_bytes() for p in (out / "frames").iterdir()} == old_bytes
    assert sorted(p.name for p in out.iterdir()) == ["frames"]
    # when the new one did arrive, the old one is only removed
    aside.mkdir()
    (aside / "frames").mkdir()
    (aside / "frames" / "frame-00000.png").write_bytes(b"old")
    assert remove_leftovers(out) == [aside]
    assert {p.name: p.read_bytes() for p in (out / "frames").iterdir()} == old_bytes
    # a folder named like one moved aside but holding something else is a user's
    (out / ".plans.abcdefgh.old").mkdir()
    (out / ".plans.abcdefgh.old" / "notes.txt").write_text("mine")
    assert leftover_kind(out / ".plans.abcdefgh.old") is None and remove_leftovers(out) == []


def test_the_names_are_the_ones_the_writers_make(tmp_path):
    """Each writer, stopped mid-write by SIGKILL (it sleeps inside the write), leaves a name
    :func:`leftover_kind` knows; the target is left as it was."""
    atomic_write_bytes(tmp_path / "a.json", b"old")
    script = f"""
import os, time
from pathlib import Path
from zoopraxis.io._atomic import atomic_folder, atomic_output
import zoopraxis.io._atomic as atomic
root = Path({str(tmp_path)!r})
with atomic_output(root / "clip.mp4", suffix=".mp4") as tmp:
    tmp.write_bytes(b"half")
    with atomic_folder(root / "frames") as folder:
        (folder / "frame-00000.png").write_bytes(b"half")
        os.fsync = lambda fd: (print("in", flush=True), time.sleep(60))  # stopped in the next write
        atomic.atomic_write_bytes(root / "a.json", b"new")
"""
    with subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}) as p:
        assert p.stdout.readline() == "in\n"
        p.send_signal(signal.SIGKILL)
        p.wait()
    left = sorted(q.name for q in tmp_path.iterdir() if q.name != "a.json")
    assert len(left) == 3 and all(leftover_kind(tmp_path / n) == "tmp" for n in left), left
    assert (tmp_path / "a.json").read_bytes() == b"old"
    assert len(remove_leftovers(tmp_path)) == 3
    assert sorted(q.name for q in tmp_path.iterdir()) == ["a.json"]


def test_a_command_that_writes_the_project_removes_them_first(tmp_path):
    from zoopraxis.cli.main import main

    picture = tmp_path / "sky.png"
    picture.write_bytes(encode_png(np.full((40, 60, 3), 120, np.uint8)))
    root = create_project(tmp_path / "p", [picture]).root
    plant(root)
    assert main(["extract", str(root)]) == 0  # a project of no snapshots: nothing to extract
    for rel in OURS_FILES + OURS_FOLDERS:
        assert not os.path.lexists(root / rel), rel
    for rel in USERS:
        assert (root / rel).read_bytes() == b"half a file", rel
    assert not (root / ".zoopraxis.lock").exists()
