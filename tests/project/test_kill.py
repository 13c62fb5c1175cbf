"""Kill tests (issue 17, nothing lost): ``zoopraxis extract``, ``zoopraxis render`` and a loop
of project saves, each killed with SIGKILL at seeded random moments in a child process, 20
times each. After every kill each file of the project is whole: byte for byte the version
before the run or the one the run makes (the latter known from an uncut run), the frame
folder as a whole one or the other; then the next run completes, leaves the project exactly
as an uncut run does, and no temporary and no lock file is left.

The child is forked from this process, which has zoopraxis imported already: a kill lands in
the work, not in Python's start-up (the CLI takes ~1.7 s of CPU to import). Half the kills
fall anywhere in the run, half in its writing (after its first temporary appears), where a
kill can leave something half-done.
"""

from __future__ import annotations

import dataclasses
import json
import os
import random
import signal
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from zoopraxis.cli.main import main
from zoopraxis.io import atomic_write_json, create_project, encode_png, load_project, read_animation, read_mask, read_picture
from zoopraxis.io._leftovers import leftover_kind
from zoopraxis.project.lock import LOCK_FILE

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
STEMS = ("00000", "00003", "00006", "00009")
WIDTH = 120
KILLS = 20
#: Kills that must land in the writing (a temporary left, or some files new and some old): the
#: loop goes on past KILLS (up to twice as many) until that many did.
MID_WRITE = 3


def small_project(root: Path, scratch: Path) -> Path:
    """Four Muybridge plates at ``WIDTH`` pixels, their masks imported (the smallest inputs
    the whole pipeline takes), rendered at 10 fps for 1 s without motion blur."""
    from zoopraxis.project.import_masks import import_masks

    (scratch / "masks").mkdir(parents=True)
    pictures = []
    for stem in STEMS:
        rgb = read_picture(GALLOP / "frames" / f"{stem}.png").rgb
        size = (WIDTH, round(rgb.shape[0] * WIDTH / rgb.shape[1]))
        small = cv2.resize(rgb, size, interpolation=cv2.INTER_AREA)
        (scratch / f"{stem}.png").write_bytes(encode_png((small * 255).round().astype(np.uint8)))
        mask = cv2.resize(read_mask(GALLOP / "masks" / f"{stem}.png").astype(np.uint8), size,
                          interpolation=cv2.INTER_NEAREST)
        (scratch / "masks" / f"{stem}.png").write_bytes(encode_png(mask.astype(bool)))
        pictures.append(scratch / f"{stem}.png")
    create_project(root, pictures)
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": p.stem, "image": p.name} for p in pictures]
    doc["animation"].update({"fps": 10, "seconds": 1, "blur": 1})
    atomic_write_json(root / "project.json", doc)
    import_masks(root, scratch / "masks")  # boxes: the masks' bounding boxes
    return root


def state(root: Path) -> tuple[dict[str, bytes], list[str]]:
    """``{relative path: bytes}`` of every file of the project, and the leftovers of killed
    writes (not descended into); the lock file is a leftover too."""
    files, left = {}, []
    for dirpath, dirnames, filenames in os.walk(root):
        here = Path(dirpath)
        for name in sorted(dirnames + filenames):
            path = here / name
            rel = str(path.relative_to(root))
            if leftover_kind(path) is not None or name == LOCK_FILE:
                left.append(rel)
            elif path.is_file():
                files[rel] = path.read_bytes()
        dirnames[:] = [d for d in dirnames if leftover_kind(here / d) is None]
    return files, left


def writing_now(root: Path) -> bool:
    """Whether a temporary of the atomic writers is in the project now (names only: cheap)."""
    for dirpath, dirnames, filenames in os.walk(root):
        if any(leftover_kind(Path(dirpath) / n) for n in dirnames + filenames if n.startswith(".") and n != LOCK_FILE):
            return True
    return False


def fork(argv: list[str]) -> int:
    """``zoopraxis ARGV`` in a child process (forked: zoopraxis is imported already); its pid."""
    pid = os.fork()
    if pid == 0:  # the child: the command, quiet, then out without any of pytest's teardown
        code = 70
        try:
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, 1)
            os.dup2(null, 2)
            code = main(argv)
        finally:
            os._exit(code if isinstance(code, int) else 1)
    return pid


def exited(pid: int) -> int | None:
    done, status = os.waitpid(pid, os.WNOHANG)
    return None if done == 0 else os.waitstatus_to_exitcode(status)


def measure(root: Path, argv: list[str]) -> tuple[float, float]:
    """Run ``argv`` uncut; its duration and when its first temporary appeared (seconds)."""
    t0, first = time.perf_counter(), None
    pid = fork(argv)
    while (code := exited(pid)) is None:
        if first is None and writing_now(root):
            first = time.perf_counter() - t0
        time.sleep(0.002)
    assert code == 0, argv
    total = time.perf_counter() - t0
    return total, total if first is None else first


def kill(root: Path, argv: list[str], rng: random.Random, k: int, total: float, first: float) -> bool:
    """Run ``argv`` and SIGKILL it: the ``k``-th kill, when even, at a random moment of the
    run (``total`` seconds uncut), when odd at a random moment of its writing (which began
    ``first`` seconds in); whether it was still running when killed."""
    t0 = time.perf_counter()
    pid = fork(argv)
    code = None
    if k % 2 == 0:
        deadline = t0 + rng.uniform(0.0, 0.9 * total)
    else:
        while not writing_now(root) and (code := exited(pid)) is None and time.perf_counter() - t0 < 10 * total:
            time.sleep(0.002)
        deadline = time.perf_counter() + rng.uniform(0.0, 0.5 * max(total - first, 0.01))
    while code is None and time.perf_counter() < deadline:
        time.sleep(0.002)
        code = exited(pid)
    if code is not None:
        assert code == 0, argv
        return False
    os.kill(pid, signal.SIGKILL)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status) == -signal.SIGKILL


#: out/extract.json while masks are being written: the keys of the snapshots not being rewritten.
CACHE = "out/extract.json"


def whole(files: dict[str, bytes], versions: list[dict[str, bytes]], folders=()) -> None:
    """Every file is byte for byte one of ``versions`` (or absent from it), and each of
    ``folders`` as a whole is one version's; ``out/extract.json`` may also be the one written
    before the masks (each of its keys one version's: the snapshots rewritten left out)."""
    for rel, data in files.items():
        if rel == CACHE and not any(v.get(rel) == data for v in versions):
            keys = json.loads(data)
            assert all(any(json.loads(v.get(rel, b"{}")).get(k) == key for v in versions) for k, key in keys.items())
            continue
        assert any(v.get(rel) == data for v in versions), f"{rel}: neither the previous nor the new version"
    for folder in folders:
        inside = {r: d for r, d in files.items() if r.startswith(folder + "/")}
        assert any(inside == {r: d for r, d in v.items() if r.startswith(folder + "/")} for v in versions), \
            f"{folder}: a mix of versions"


def kill_loop(root: Path, runs, seed: int, *, folders=()) -> dict:
    """Alternate between the two versions ``runs`` makes, killing each run once, then
    completing it; returns the counts."""
    rng = random.Random(seed)
    versions = []
    timings = []
    for argv, prepare in runs:  # each version once uncut: what a run makes
        prepare()
        timings.append(measure(root, argv))
        versions.append(state(root)[0])
        assert not state(root)[1]
    counts = {"kills": 0, "mid-write": 0, "left temporaries": 0, "finished first": 0}
    k = 0
    while counts["kills"] < KILLS or (counts["mid-write"] < MID_WRITE and counts["kills"] < 2 * KILLS):
        which = k % 2  # the state now is the other version's
        argv, prepare = runs[which]
        prepare()
        before = state(root)[0]
        if not kill(root, argv, rng, counts["kills"], *timings[which]):
            counts["finished first"] += 1
            assert state(root) == (versions[which], [])
            k += 1
            continue
        counts["kills"] += 1
        files, left = state(root)
        temporaries = bool([p for p in left if p != LOCK_FILE])
        counts["left temporaries"] += temporaries
        counts["mid-write"] += temporaries or (files != before and files != versions[which])
        whole(files, [before, versions[which]], folders)
        load_project(root)  # project.json whole and valid
        timings[which] = measure(root, argv)  # the next run completes (its timing: the next kills')
        files, left = state(root)
        assert left == [], left
        assert files == versions[which]
        k += 1
    return counts


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    base = tmp_path_factory.mktemp("kill")
    root = small_project(base / "herd", base / "scratch")
    assert main(["refine", str(root)]) == 0
    return root


@pytest.fixture
def project(built, tmp_path) -> Path:
    import shutil

    return Path(shutil.copytree(built, tmp_path / "p", symlinks=True))


def test_render_killed_anywhere_leaves_every_clip_whole(project, capsys):
    fmt = ["--format", "gif,mp4,png"]
    runs = [(["render", str(project), *fmt, "--fps", "10"], lambda: None),
            (["render", str(project), *fmt, "--fps", "6"], lambda: None)]
    counts = kill_loop(project, runs, seed=17, folders=("out/frames",))
    with capsys.disabled():
        print("\nrender", counts)
    assert counts["kills"] >= KILLS and counts["mid-write"] >= MID_WRITE, counts
    n = json.loads((project / "out" / "frames" / "sequence.json").read_text())["frame_count"]
    assert n in (6, 10)
    for name in ("animation.gif", "animation.mp4", "frames"):  # the last version, loadable, moving
        frames = read_animation(project / "out" / name)[0]
        assert len(frames) == n and 150 < frames[0].mean() < 250
        assert min(np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames, frames[1:])) > 0.5


def test_extract_killed_anywhere_leaves_every_mask_whole(project, capsys):
    doc = json.loads((project / "project.json").read_text())
    moved = json.loads(json.dumps(doc))
    for s in moved["snapshots"][:2]:  # the user's edit: two boxes a little larger
        x0, y0, x1, y1 = s["box"]
        s["box"] = [max(x0 - 3, 0), max(y0 - 3, 0), x1 + 3, y1 + 3]
    assert main(["extract", str(project), "--force"]) == 0  # every mask made by GrabCut

    def edit(d):
        return lambda: atomic_write_json(project / "project.json", d)

    runs = [(["extract", str(project)], edit(moved)), (["extract", str(project)], edit(doc))]
    counts = kill_loop(project, runs, seed=17)
    with capsys.disabled():
        print("\nextract", counts)
    assert counts["kills"] >= KILLS and counts["mid-write"] >= MID_WRITE, counts
    for stem in STEMS:
        assert read_mask(project / "masks" / f"{stem}.png").any()


def test_a_save_loop_killed_anywhere_leaves_project_json_whole(project, capsys):
    """A child saves project.json over and over (seed 1, 2, 3...); killed, the file is one
    save's bytes exactly, and the next save completes and leaves no temporary."""
    from zoopraxis.io._atomic import encode_json
    from zoopraxis.project.folder import ProjectFolder
    from zoopraxis.project.lock import writing

    rng = random.Random(17)
    folder = ProjectFolder(project)
    first = folder.project
    expected = {}
    counts = {"kills": 0, "left temporaries": 0}
    # at least KILLS kills, and on until 3 of them left a temporary (a kill lands mid-write
    # by chance: 2 to 10 of 20 were seen), up to 4 KILLS
    while counts["kills"] < KILLS or (counts["left temporaries"] < 3 and counts["kills"] < 4 * KILLS):
        pid = os.fork()
        if pid == 0:
            try:
                f = ProjectFolder(project)
                for seed in range(1, 10**6):
                    with writing(project, "zoopraxis test-save"):
                        f.save(dataclasses.replace(f.project, seed=seed))
            finally:
                os._exit(1)
        time.sleep(rng.uniform(0.05, 0.4))
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        counts["kills"] += 1
        files, left = state(project)
        counts["left temporaries"] += bool([p for p in left if p != LOCK_FILE])
        seed = json.loads(files["project.json"])["seed"]
        if seed not in expected:
            expected[seed] = encode_json(dataclasses.replace(first, seed=seed).to_json())
        assert files["project.json"] == expected[seed]  # one save's bytes, whole
        with writing(project, "zoopraxis test-save") as removed:  # the next save
            assert sorted(str(p.relative_to(project)) for p in removed) == sorted(p for p in left if p != LOCK_FILE)
            ProjectFolder(project).save(first)
        assert state(project)[1] == [] and load_project(project).seed == 0
    with capsys.disabled():
        print("\nsave", counts)
    assert counts["left temporaries"] >= 3, counts


def test_extract_stopped_between_any_two_files_is_redone_by_the_next_run(project, monkeypatch):
    """Found by the kill tests' reasoning, not their luck: a kill between a snapshot's new mask
    and its cut-out (or before out/extract.json) left an imported mask's cut-out with a
    GrabCut mask, and ``out/extract.json`` still called both up to date. Now the keys of what
    is being rewritten are dropped before the first file, so the next run makes them again.
    Each stop here is deterministic: the n-th file write raises as a kill would stop it."""
    import shutil

    import zoopraxis.project.folder as folder_module

    reference = project.parent / "reference"
    shutil.copytree(project, reference)
    assert main(["extract", str(reference), "--force"]) == 0
    made = {r: d for r, d in state(reference)[0].items() if r.startswith(("masks/", "out/snapshots/"))}
    imported = {r: d for r, d in state(project)[0].items() if r.startswith(("masks/", "out/snapshots/"))}
    assert set(made) == set(imported) and all(made[r] != imported[r] for r in made)
    real = folder_module.atomic_write_bytes
    for n in (1, 3, 6):  # after the first mask, between a mask and its cut-out, the last cut-out
        trial = project.parent / f"stopped-{n}"
        shutil.copytree(project, trial)
        calls = []

        def stopping(path, data, n=n, calls=calls):
            if len(calls) == n:
                raise KeyboardInterrupt("killed")
            calls.append(path)
            return real(path, data)

        monkeypatch.setattr(folder_module, "atomic_write_bytes", stopping)
        assert main(["extract", str(trial), "--force"]) == 130  # interrupted
        monkeypatch.setattr(folder_module, "atomic_write_bytes", real)
        after = {r: d for r, d in state(trial)[0].items() if r in made}
        assert any(after[r] != imported[r] for r in made) and any(after[r] != made[r] for r in made)  # stopped midway
        assert main(["extract", str(trial)]) == 0  # the next run, not forced
        files, left = state(trial)
        assert left == [] and {r: files[r] for r in made} == made, n


def test_render_elsewhere_removes_only_its_own_temporaries_there(project, tmp_path):
    """``render --out FOLDER`` (not the project's): the temporaries of the files it writes go,
    anything else there stays."""
    out = tmp_path / "clips"
    out.mkdir()
    ours = [".animation.gif.k3j_x9q2.tmp", ".frames.abcdefgh.tmp"]
    theirs = [".animation.mp4.abcdefgh.tmp.mp4", ".other.abcdefgh.tmp", "animation.webp"]
    (out / ours[1]).mkdir()
    for name in [ours[0], *theirs]:
        (out / name).write_bytes(b"not this render's")
    assert main(["render", str(project), "--format", "gif,png", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted([*theirs, "animation.gif", "frames"])
