"""Undo and redo of ``project.json``: an edit history kept beside the project.

``out/studio/history/`` holds one full copy of ``project.json`` per step (``000001.json``,
...) and ``state.json`` (``{"at": k, "top": n}``: the step the project is at, and the last
one). Every write is atomic, so a killed server loses nothing: undo writes step ``k - 1``'s
bytes over ``project.json`` (byte for byte), redo step ``k + 1``'s; an edit after an undo
drops the steps above. When ``project.json`` was changed outside the studio (an editor,
``zoopraxis extract --auto``), that state is taken as a new step first, so it too can be
undone to and from.
"""

from __future__ import annotations

import os
from pathlib import Path

from zoopraxis.errors import InputFileError
from zoopraxis.io import atomic_write_bytes, atomic_write_json, read_json

#: Where the history lies in a project.
HISTORY_DIR = Path("out") / "studio" / "history"
#: The most steps kept (the oldest are dropped).
MAX_STEPS = 200


class History:
    """The edit history of one project folder.

    Parameters
    ----------
    root : path-like
        The project folder.
    max_steps : int, keyword-only
        Steps kept.

    Examples
    --------
    >>> import tempfile
    >>> from zoopraxis.io import create_project, encode_png
    >>> import numpy as np
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "a.png").write_bytes(encode_png(np.zeros((4, 6, 3), np.uint8)))
    ...     root = create_project(Path(d) / "p", [Path(d) / "a.png"]).root
    ...     h = History(root)
    ...     before = (root / "project.json").read_bytes()
    ...     _ = (root / "project.json").write_bytes(before.replace(b'"seed": 0', b'"seed": 3'))
    ...     h.record()
    ...     h.undo()
    ...     (root / "project.json").read_bytes() == before, h.can_undo, h.can_redo
    (True, False, True)
    """

    def __init__(self, root: str | os.PathLike, *, max_steps: int = MAX_STEPS):
        self.root = Path(root)
        self.dir = self.root / HISTORY_DIR
        self.max_steps = max_steps
        self.at, self.top = self._read_state()
        self.sync()

    # state -------------------------------------------------------------------------------
    def _read_state(self) -> tuple[int, int]:
        try:
            doc = read_json(self.dir / "state.json")
            at, top = int(doc["at"]), int(doc["top"])
        except (InputFileError, KeyError, TypeError, ValueError):
            return 0, 0
        if not (0 < at <= top) or not all(self._step(k).is_file() for k in (at, top)):
            return 0, 0
        return at, top

    def _step(self, k: int) -> Path:
        return self.dir / f"{k:06d}.json"

    def _write_state(self) -> None:
        atomic_write_json(self.dir / "state.json", {"at": self.at, "top": self.top})

    @property
    def file(self) -> Path:
        return self.root / "project.json"

    @property
    def can_undo(self) -> bool:
        return self.at > 1 and self._step(self.at - 1).is_file()

    @property
    def can_redo(self) -> bool:
        return self.at < self.top

    def to_json(self) -> dict:
        """``{"undo": bool, "redo": bool, "step": k, "steps": n}`` for the page."""
        return {"undo": self.can_undo, "redo": self.can_redo, "step": self.at, "steps": self.top}

    # changes -----------------------------------------------------------------------------
    def sync(self) -> None:
        """Take ``project.json`` as a new step when it differs from the step the history is
        at (the first state, or a change made outside the studio)."""
        current = self.file.read_bytes()
        if self.at and self._step(self.at).read_bytes() == current:
            return
        self._push(current)

    def record(self) -> None:
        """Take the ``project.json`` just saved as the next step (dropping any redo steps)."""
        self._push(self.file.read_bytes())

    def _push(self, data: bytes) -> None:
        for k in range(self.at + 1, self.top + 1):
            self._step(k).unlink(missing_ok=True)
        self.at += 1
        self.top = self.at
        atomic_write_bytes(self._step(self.at), data)
        for k in range(self.at - self.max_steps, 0, -1):  # the oldest beyond the limit
            if not self._step(k).is_file():
                break
            self._step(k).unlink()
        self._write_state()

    def _go(self, k: int) -> None:
        data = self._step(k).read_bytes()
        load_project_bytes_ok(self.root, data)
        atomic_write_bytes(self.file, data)
        self.at = k
        self._write_state()

    def undo(self) -> None:
        """Write the previous step over ``project.json``.

        Raises
        ------
        InputFileError
            Nothing to undo.
        """
        self.sync()
        if not self.can_undo:
            raise InputFileError(f"{self.file}: nothing to undo")
        self._go(self.at - 1)

    def redo(self) -> None:
        """Write the next step over ``project.json``.

        Raises
        ------
        InputFileError
            Nothing to redo.
        """
        self.sync()
        if not self.can_redo:
            raise InputFileError(f"{self.file}: nothing to redo")
        self._go(self.at + 1)


def load_project_bytes_ok(root: Path, data: bytes) -> None:
    """Refuse a history step that would not load as this project (a newer schema, a
    picture gone), before it is written over ``project.json``.

    Parameters
    ----------
    root : Path
        The project folder.
    data : bytes
        The step's ``project.json``.
    """
    import json

    from zoopraxis.io import parse_project

    try:
        doc = json.loads(data)
    except ValueError as exc:
        raise InputFileError(f"{root / HISTORY_DIR}: a history step is not JSON ({exc})") from None
    parse_project(doc, root)

