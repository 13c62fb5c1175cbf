"""Atomic file writes: a temporary file in the same folder, fsync, rename.

A crash or a full disk never leaves a half-written file under the final name.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path.

    The parent folder is created if needed. The bytes go to a temporary file beside the
    target, are flushed and fsynced, then renamed over the target in one step.

    Parameters
    ----------
    path : str or path-like
        The file to write.
    data : bytes
        Its whole content.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:  # a folder that may not be written: the error names the file asked for, not a temporary
        raise type(exc)(exc.errno, exc.strerror, str(path)) from None
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically.

    Parameters
    ----------
    path : str or path-like
        The file to write.
    text : str
        Its whole content.

    Returns
    -------
    Path
        ``path``.
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def encode_json(obj: Any) -> bytes:
    """Encode ``obj`` as deterministic JSON: sorted keys, two-space indent, final newline."""
    return (json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n").encode("utf-8")


def atomic_write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Write ``obj`` as deterministic JSON to ``path`` atomically.

    Parameters
    ----------
    path : str or path-like
        The file to write.
    obj : JSON-serialisable
        Written with sorted keys, a two-space indent and a final newline; NaN is refused.

    Returns
    -------
    Path
        ``path``, now holding the JSON.

    Raises
    ------
    ValueError
        ``obj`` holds NaN or infinity.
    TypeError
        ``obj`` holds something JSON cannot encode.
    """
    return atomic_write_bytes(path, encode_json(obj))


def _fsync_folder(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_output(path: str | os.PathLike, *, suffix: str = "") -> Iterator[Path]:
    """Give a temporary path beside ``path`` to write to; rename it over ``path`` on success.

    For encoders that write a file themselves (ffmpeg) rather than hand back bytes. The
    temporary name ends with ``suffix`` (say ``".mp4"``) for tools that pick the container
    from the name. When the block raises, the temporary file is removed and ``path`` is left
    as it was; otherwise the file is fsynced and renamed over ``path`` in one step.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "clip.bin"
    >>> with atomic_output(out, suffix=".bin") as tmp:
    ...     _ = tmp.write_bytes(b"frames")  # an encoder writing its file
    >>> out.read_bytes(), sorted(p.name for p in out.parent.iterdir())
    (b'frames', ['clip.bin'])
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp{suffix}", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


@contextmanager
def atomic_folder(path: str | os.PathLike) -> Iterator[Path]:
    """Give a temporary folder beside ``path`` to fill; move it to ``path`` on success.

    When the block raises, the temporary folder is removed and ``path`` is left as it was.
    Otherwise every file in it is fsynced and it is renamed to ``path``. An existing folder at
    ``path`` is replaced in two renames (old one aside, new one in) and then deleted, so at
    every moment ``path`` holds either the whole old folder, nothing, or the whole new one;
    callers check beforehand that the old folder is theirs to replace.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())
        for item in tmp.rglob("*"):
            if item.is_file():
                with open(item, "rb") as fh:
                    os.fsync(fh.fileno())
        _fsync_folder(tmp)
        if path.is_dir():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=path.parent))
            os.replace(path, old / path.name)
            try:
                os.replace(tmp, path)
            except BaseException:
                os.replace(old / path.name, path)  # put the old folder back
                old.rmdir()
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
        _fsync_folder(path.parent)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
