"""Reading JSON documents (``project.json``, ``motion.json``, ``refined.json``, auxiliary
contours): the file decoded or refused in one line that names it (:func:`read_json`), and
typed access to the document with errors that name the file and the key path
(:class:`JsonReader`).

Conventions: points are ``[x, y]`` pixels, read as ``(x, y)`` float tuples.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from zoopraxis.errors import InputFileError


class JsonReader:
    """Typed access to a JSON document with errors that name the key path."""

    def __init__(self, file: Path):
        self.file = file

    def fail(self, where: str, why: str) -> None:
        raise InputFileError(f"{self.file}: {where}: {why}")

    def obj(self, value, where: str, required: set[str], optional: set[str] = frozenset()) -> dict:
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {type(value).__name__}")
        unknown = sorted(set(value) - required - set(optional))
        if unknown:
            key = unknown[0] if str(unknown[0]).isidentifier() else repr(unknown[0])  # a "\n" key stays on one line
            self.fail(f"{where}.{key}" if where else key,
                      f"unknown key (expected {', '.join(sorted(required | set(optional)))})")
        missing = sorted(required - set(value))
        if missing:
            self.fail(f"{where}.{missing[0]}" if where else missing[0], "missing")
        return value

    def typed(self, value, where: str, kind, name: str):
        ok = isinstance(value, kind) and not (kind in (int, (int, float)) and isinstance(value, bool))
        if not ok:
            self.fail(where, f"expected {name}, got {json.dumps(value)[:40]}")
        return value

    def number(self, value, where: str) -> float:
        v = float(self.typed(value, where, (int, float), "a number"))
        if not math.isfinite(v):  # json reads NaN, Infinity and -Infinity
            self.fail(where, f"expected a finite number, got {value}")
        return v

    def points(self, value, where: str) -> tuple[tuple[float, float], ...]:
        self.typed(value, where, list, "a list of [x, y] points")
        out = []
        for k, p in enumerate(value):
            if not (isinstance(p, list) and len(p) == 2):
                self.fail(f"{where}[{k}]", "expected an [x, y] point")
            out.append((self.number(p[0], f"{where}[{k}][0]"), self.number(p[1], f"{where}[{k}][1]")))
        if not out:
            self.fail(where, "expected at least one point")
        return tuple(out)


def read_json(path: str | os.PathLike, *, missing: str | None = None, remedy: str = ""):
    """The decoded contents of a JSON file.

    Parameters
    ----------
    path : path-like
        The file.
    missing : str or None, keyword-only
        The whole message when the file does not exist (None: ``"<path>: no such file"``).
    remedy : str, keyword-only
        Appended to the message when the file is not JSON (e.g. ``"; delete it to order
        again"``).

    Returns
    -------
    object
        What ``json.loads`` gives: for the project's documents a dict, checked by the caller.

    Raises
    ------
    InputFileError
        The file is missing, a folder, unreadable, or not UTF-8 JSON: one line naming it.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "a.json").write_text('{"k": 1}')
    ...     read_json(Path(d) / "a.json")
    {'k': 1}
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputFileError(missing or f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise InputFileError(f"{path}: not valid JSON ({exc}){remedy}") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputFileError(f"{path}: not valid JSON ({exc}){remedy}") from None
