"""One writer at a time (issue 17): two real processes on one project, the second waits or
is refused in one line naming the holder; a killed holder releases the lock; the studio holds
it only while it writes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from zoopraxis.io import create_project, encode_png
from zoopraxis.project.lock import LOCK_FILE, ProjectBusy, holder, writing

ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}

HOLD = """
import sys, time
from zoopraxis.project.lock import writing
with writing(sys.argv[1], "zoopraxis render"):
    print("in", flush=True)
    time.sleep(float(sys.argv[2]))
print("out", time.time(), flush=True)
"""

SAVE_LOOP = """
import dataclasses, sys
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.project.lock import writing
root, n, log = sys.argv[1], int(sys.argv[2]), open(sys.argv[3], "w")
for _ in range(n):
    with writing(root, "zoopraxis test-save"):  # read, change, write: one step
        folder = ProjectFolder(root)
        seed = folder.project.seed + 1
        folder.save(dataclasses.replace(folder.project, seed=seed))
    print(seed, file=log, flush=True)
"""


@pytest.fixture
def project(tmp_path) -> Path:
    picture = tmp_path / "sky.png"
    picture.write_bytes(encode_png(np.full((40, 60, 3), 120, np.uint8)))
    return create_project(tmp_path / "p", [picture]).root


def zoopraxis(*args, wait: float = 0.5) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "zoopraxis", *map(str, args)], capture_output=True, text=True,
                          env={**ENV, "ZOOPRAXIS_LOCK_WAIT": str(wait)}, timeout=120)


def holding(root: Path, seconds: float) -> subprocess.Popen:
    p = subprocess.Popen([sys.executable, "-c", HOLD, str(root), str(seconds)], stdout=subprocess.PIPE, text=True,
                         env=ENV)
    assert p.stdout.readline() == "in\n"
    return p


def test_two_processes_saving_in_a_loop_never_interleave(project, tmp_path):
    n = 25
    logs = [tmp_path / "a.log", tmp_path / "b.log"]
    workers = [subprocess.Popen([sys.executable, "-c", SAVE_LOOP, str(project), str(n), str(log)], env=ENV)
               for log in logs]
    seen = set()
    while any(w.poll() is None for w in workers):  # meanwhile project.json is always whole
        seed = json.loads((project / "project.json").read_text())["seed"]
        assert 0 <= seed <= 2 * n
        seen.add(seed)
    assert [w.returncode for w in workers] == [0, 0]
    written = [int(v) for log in logs for v in log.read_text().split()]
    # each read-change-write saw the other's last write: no update lost, every value once
    assert sorted(written) == list(range(1, 2 * n + 1))
    assert json.loads((project / "project.json").read_text())["seed"] == 2 * n
    assert seen <= set(range(2 * n + 1)) and not (project / LOCK_FILE).exists()


def test_a_second_command_is_refused_in_one_line_naming_the_holder(project):
    before = (project / "project.json").read_bytes()
    with holding(project, 60) as p:
        assert holder(project)["pid"] == p.pid
        r = zoopraxis("extract", project, wait=0.5)
        assert r.returncode == 2, r.stderr
        assert r.stderr.splitlines() == [f"zoopraxis: {project}: busy: zoopraxis render (pid {p.pid}) is writing it; "
                                         "try again when it is done"]
        assert r.stdout == ""
        r = zoopraxis("order", project, wait=0.2)  # every command that writes the project
        assert r.returncode == 2 and "busy: zoopraxis render" in r.stderr
        p.send_signal(signal.SIGKILL)  # a killed holder releases it
        p.wait()
    assert (project / "project.json").read_bytes() == before
    r = zoopraxis("extract", project, wait=0.5)
    assert r.returncode == 0, r.stderr
    assert not (project / LOCK_FILE).exists()


def test_a_second_command_waits_for_the_first(project):
    with holding(project, 1.0) as p:
        r = zoopraxis("extract", project, wait=30)
        ended = time.time()
        released = float(p.stdout.readline().split()[1])
        p.wait()
    assert r.returncode == 0, r.stderr
    assert released < ended


def test_commands_that_only_read_take_no_lock(project, tmp_path):
    mask = tmp_path / "m.png"
    m = np.zeros((40, 60), np.uint8)
    m[10:30, 10:50] = 255
    mask.write_bytes(encode_png(m))
    with holding(project, 60) as p:
        r = zoopraxis("skeleton", mask, "--json", tmp_path / "s.json", wait=0)
        assert r.returncode == 0, r.stderr
        p.kill()
        p.wait()


def test_within_one_process_it_is_re_entrant_and_threads_take_turns(project):
    order, entered, leave = [], threading.Event(), threading.Event()

    def other_thread():
        with writing(project, "thread"):
            order.append("thread")
            entered.set()
            leave.wait(10)

    with writing(project, "outer"):
        with writing(project, "inner"):  # animate runs the stages under one hold
            assert holder(project)["command"] == "outer"
        t = threading.Thread(target=other_thread)
        t.start()
        time.sleep(0.3)
        order.append("outer done")
    assert entered.wait(10)
    with pytest.raises(ProjectBusy, match="busy: another request of this process"):
        with writing(project, "again", wait=0.1):
            pass
    leave.set()
    t.join(10)
    assert order == ["outer done", "thread"] and not (project / LOCK_FILE).exists()


def test_the_studio_holds_it_only_while_writing(project, monkeypatch):
    from fastapi.testclient import TestClient

    from zoopraxis.studio import create_app

    monkeypatch.setenv("ZOOPRAXIS_LOCK_WAIT", "0.3")
    (project / "out" / ".animation.gif.k3j_x9q2.tmp.gif").write_bytes(b"a killed render's")
    (project / "out" / ".notes.tmp").write_bytes(b"a user's")
    client = TestClient(create_app(project, port=8765), base_url="http://127.0.0.1:8765")
    assert sorted(p.name for p in (project / "out").iterdir() if p.name.startswith(".")) == [".notes.tmp"]  # opening cleans
    assert not (project / LOCK_FILE).exists()  # open but idle: a command may write
    r = zoopraxis("extract", project, wait=0.3)
    assert r.returncode == 0, r.stderr
    with holding(project, 60) as p:
        assert client.get("/api/project").status_code == 200  # reading needs no lock
        r = client.put("/api/settings", json={"seed": 7})
        assert r.status_code == 409
        assert r.json() == {"detail": f"{project}: busy: zoopraxis render (pid {p.pid}) is writing it; "
                                      "try again when it is done"}
        assert json.loads((project / "project.json").read_text())["seed"] == 0
        p.kill()
        p.wait()
    r = client.put("/api/settings", json={"seed": 7})
    assert r.status_code == 200, r.text
    assert json.loads((project / "project.json").read_text())["seed"] == 7


def test_a_batch_reports_a_project_being_written_as_busy_and_goes_on(project, tmp_path, monkeypatch):
    from zoopraxis.project.batch import batch_projects

    monkeypatch.setenv("ZOOPRAXIS_LOCK_WAIT", "0.2")
    picture = tmp_path / "sky.png"
    free = create_project(tmp_path / "free", [picture]).root
    with holding(project, 60) as p:
        busy, done = batch_projects([str(project), str(free)], stage="extract")
        p.kill()
        p.wait()
    assert busy.status == "failed" and busy.reason == (f"{project}: busy: zoopraxis render (pid {p.pid}) is writing it; "
                                                      "try again when it is done")
    assert done.status != "failed", done.reason
