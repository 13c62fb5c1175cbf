"""One writer at a time in a project folder: its lock file.

Every command that writes a project (extract, import-masks, order, refine, render, animate)
and the studio while it writes hold ``PROJECT/.zoopraxis.lock`` (:func:`writing`): an
``fcntl.flock`` on it, so a holder that is killed releases it with its last file descriptor,
and the holder's pid and command written in it for the message a second writer gets. The
second one waits up to :data:`WAIT_SECONDS` (``ZOOPRAXIS_LOCK_WAIT`` in the environment
overrides it), then is refused with :class:`ProjectBusy`: ``<project>: busy: zoopraxis render
(pid 4242) is writing it; try again when it is done``. Read-only commands take no lock.

Once it holds the lock, a writer removes what killed writers left behind
(:func:`zoopraxis.io._leftovers.remove_leftovers`): no live process can own a temporary then.
The lock file is removed on release (a waiter that opened the removed file sees that it is
no longer the one at the path and opens it again), so a project holds none at rest.

Within one process the lock is re-entrant (``animate`` runs the stages under one hold; the
studio's worker threads take it in turn).
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from zoopraxis.errors import ZoopraxisError

#: The lock file, in the project folder.
LOCK_FILE = ".zoopraxis.lock"
#: How long a second writer waits for the first, seconds.
WAIT_SECONDS = 5.0


class ProjectBusy(ZoopraxisError):
    """Another process is writing the project (it holds the lock)."""


class _Hold:
    """This process's hold on one project's lock: a thread lock and the file's descriptor."""

    def __init__(self):
        self.thread = threading.RLock()
        self.fd: int | None = None
        self.depth = 0


_HOLDS: dict[str, _Hold] = {}
_HOLDS_GUARD = threading.Lock()


def _wait_seconds(wait: float | None) -> float:
    if wait is not None:
        return float(wait)
    try:
        return max(0.0, float(os.environ.get("ZOOPRAXIS_LOCK_WAIT", WAIT_SECONDS)))
    except ValueError:
        return WAIT_SECONDS


def holder(root: str | os.PathLike) -> dict | None:
    """What the lock file of ``root`` says of its holder (``{"pid", "command", "since"}``), or
    None when there is no lock file or it cannot be read (being written, or stale).

    Parameters
    ----------
    root : path-like
        The project folder.
    """
    try:
        doc = json.loads((Path(root) / LOCK_FILE).read_text("utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else None


def _busy(root: Path, who: dict | None) -> ProjectBusy:
    if who and isinstance(who.get("pid"), int):
        what = f"{who.get('command') or 'another zoopraxis process'} (pid {who['pid']})"
    else:
        what = "another zoopraxis process"
    return ProjectBusy(f"{root}: busy: {what} is writing it; try again when it is done")


def _take(root: Path, command: str, wait: float, name: Path) -> int | None:
    """The lock file's descriptor, locked and naming this process; None when the folder
    cannot take a file (read-only: nothing of ours can be written there either). ``name``:
    the project as the user gave it, for the message."""
    path = root / LOCK_FILE
    deadline = time.monotonic() + wait
    while True:
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        except OSError as exc:
            if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
                return None
            raise
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            if time.monotonic() >= deadline:
                raise _busy(name, holder(root)) from None
            time.sleep(0.05)
            continue
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if not same:  # its holder removed it as we waited: lock the one at the path now
            os.close(fd)
            continue
        os.ftruncate(fd, 0)
        doc = {"pid": os.getpid(), "command": command, "since": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        os.write(fd, json.dumps(doc).encode("utf-8") + b"\n")
        return fd


def _give_back(root: Path, fd: int) -> None:
    try:
        os.unlink(root / LOCK_FILE)  # still held: a waiter then finds it gone and opens a new one
    except FileNotFoundError:
        pass
    os.close(fd)  # releases the flock


@contextmanager
def writing(root: str | os.PathLike, command: str, *, wait: float | None = None) -> Iterator[list[Path]]:
    """Hold the lock of the project ``root`` for ``command``, having removed what killed
    writers left in it.

    Parameters
    ----------
    root : path-like
        The project folder.
    command : str
        What holds it, for the message a second writer gets (``"zoopraxis render"``).
    wait : float, optional, keyword-only
        Seconds to wait for another holder (default :data:`WAIT_SECONDS`, or
        ``ZOOPRAXIS_LOCK_WAIT``).

    Yields
    ------
    list of Path
        The leftovers removed (or put back) on taking it; empty when this process already
        held it.

    Raises
    ------
    ProjectBusy
        Another process (or, after ``wait``, another thread of this one) holds it.
    """
    from zoopraxis.io._leftovers import remove_leftovers

    root = Path(root)
    key = os.path.realpath(root)
    seconds = _wait_seconds(wait)
    with _HOLDS_GUARD:
        hold = _HOLDS.setdefault(key, _Hold())
    if not hold.thread.acquire(timeout=seconds):
        raise _busy(root, {"pid": os.getpid(), "command": "another request of this process"})
    try:
        removed: list[Path] = []
        if hold.depth == 0:
            hold.fd = _take(Path(key), command, seconds, root)
            if hold.fd is not None:
                try:
                    removed = remove_leftovers(root)
                except BaseException:
                    _give_back(Path(key), hold.fd)
                    hold.fd = None
                    raise
        hold.depth += 1
        try:
            yield removed
        finally:
            hold.depth -= 1
            if hold.depth == 0 and hold.fd is not None:
                _give_back(Path(key), hold.fd)
                hold.fd = None
    finally:
        hold.thread.release()
