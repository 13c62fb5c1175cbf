"""Reading a JSON file or failing in one line that names it: the first step of every reader
of the project folder's documents (``project.json``, ``motion.json``, ``refined.json``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from zoopraxis.errors import InputFileError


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
