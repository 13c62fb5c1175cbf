"""Long work of the studio (render, animate) in a thread, with its progress.

A :class:`Job` runs one call of the project layer that takes ``progress(done, total,
message)`` (:mod:`zoopraxis.progress`); work of several stages (a render: extract, order,
refine, render) also names the ``stage`` the counts are of. The page polls ``GET
/api/jobs/<id>`` or listens to ``GET /api/jobs/<id>/events`` (Server-Sent Events) and shows a
bar with the stage's name.
"""

from __future__ import annotations

import itertools
import logging
import threading
import time
import traceback
from collections.abc import Callable

from zoopraxis.errors import ZoopraxisError

log = logging.getLogger(__name__)


class Job:
    """One piece of long work and what is known of it.

    Parameters
    ----------
    jid : str
        Its id.
    kind : str
        What it does (``"render"``).
    work : callable
        ``work(progress) -> dict``: the result the page gets; ``progress(done, total,
        message, *, stage=None)``, ``done`` of ``total`` steps of ``stage`` (kept until
        another is named).
    lock : threading.Lock
        Held while it runs (the project folder is the studio's one shared state).
    """

    def __init__(self, jid: str, kind: str, work: Callable[[Callable], dict], lock: threading.Lock):
        self.id, self.kind = jid, kind
        self.state = "queued"
        self.done, self.total, self.message, self.stage = 0, 0, "", ""
        self.stages: list[dict] = []  # each stage named so far: its counts now, when it began
        self.result: dict | None = None
        self.error: str | None = None
        self.started = time.monotonic()
        self.seconds = 0.0
        self._work, self._lock = work, lock
        self._changed = threading.Condition()
        self._version = 0

    def _progress(self, done: int, total: int, message: str = "", *, stage: str | None = None) -> None:
        with self._changed:
            self.done, self.total, self.message = int(done), int(total), str(message)
            if stage is not None and (not self.stages or self.stages[-1]["stage"] != str(stage)):
                self.stage = str(stage)
                self.stages.append({"stage": self.stage, "started": round(time.monotonic() - self.started, 3)})
            if stage is not None:
                self.stages[-1].update(done=self.done, total=self.total)
            self._version += 1
            self._changed.notify_all()

    def run(self) -> None:
        """Run the work (in the calling thread), recording its result or its error."""
        with self._lock:
            self._progress(0, 0, "started")
            self.state = "running"
            try:
                self.result = self._work(self._progress)
                self.state = "done"
            except ZoopraxisError as exc:
                self.error, self.state = " ".join(str(exc).split()), "failed"
            except Exception as exc:  # noqa: BLE001 - said to the page, logged in full
                log.error("%s job %s failed:\n%s", self.kind, self.id, traceback.format_exc())
                self.error, self.state = f"{type(exc).__name__}: {' '.join(str(exc).split())}", "failed"
            self.seconds = time.monotonic() - self.started
            self._progress(self.done, self.total, self.message)

    def to_json(self) -> dict:
        """What the page shows: state, progress (``stage``, ``done`` of ``total``,
        ``message``; ``stages``: each stage so far, in order, with its last counts and when
        it began, in seconds), result or error."""
        with self._changed:  # the counts of one moment
            stages = [dict(s) for s in self.stages]
        return {"id": self.id, "kind": self.kind, "state": self.state, "stage": self.stage, "done": self.done,
                "total": self.total, "message": self.message, "stages": stages, "result": self.result, "error": self.error,
                "seconds": round(self.seconds or time.monotonic() - self.started, 3)}

    def wait(self, version: int, timeout: float) -> int:
        """Block until the progress changes past ``version`` or ``timeout`` seconds pass;
        returns the version now.

        Parameters
        ----------
        version : int
        timeout : float
        """
        with self._changed:
            if self._version == version and self.state not in ("done", "failed"):
                self._changed.wait(timeout)
            return self._version

    @property
    def finished(self) -> bool:
        return self.state in ("done", "failed")


class Jobs:
    """The studio's jobs, by id; one runs at a time (they share ``lock``).

    Parameters
    ----------
    lock : threading.Lock
    keep : int, keyword-only
        Finished jobs remembered.
    """

    def __init__(self, lock: threading.Lock, *, keep: int = 20):
        self.lock = lock
        self.keep = keep
        self._jobs: dict[str, Job] = {}
        self._ids = itertools.count(1)

    def start(self, kind: str, work: Callable[[Callable], dict], *, thread: bool = True) -> Job:
        """Start ``work`` as a job (in a daemon thread, or at once with ``thread=False``).

        Parameters
        ----------
        kind : str
        work : callable
            ``work(progress) -> dict``.
        thread : bool, keyword-only
        """
        job = Job(f"{kind}-{next(self._ids)}", kind, work, self.lock)
        self._jobs[job.id] = job
        for old in [j for j in self._jobs.values() if j.finished][:-self.keep]:
            del self._jobs[old.id]
        if thread:
            threading.Thread(target=job.run, name=job.id, daemon=True).start()
        else:
            job.run()
        return job

    def get(self, jid: str) -> Job | None:
        """The job ``jid``, or None.

        Parameters
        ----------
        jid : str
        """
        return self._jobs.get(jid)

    def running(self) -> Job | None:
        """The job running now, if any."""
        return next((j for j in self._jobs.values() if not j.finished), None)
