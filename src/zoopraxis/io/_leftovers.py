"""What a killed write leaves behind, found and removed.

The atomic writers of :mod:`zoopraxis.io._atomic` write beside their target, under names only
they make (``tempfile``'s eight random characters from ``[a-z0-9_]``):

- ``.<name>.XXXXXXXX.tmp`` and ``.<name>.XXXXXXXX.tmp<suffix>`` (``.clip.mp4.k3j_x9q2.tmp.mp4``):
  a file being written (:func:`atomic_write_bytes`, :func:`atomic_output`), or a folder
  being filled (:func:`atomic_folder`, ``.frames.XXXXXXXX.tmp/``);
- ``.<name>.XXXXXXXX.old/``: the folder ``<name>`` being replaced, moved aside (it holds
  ``<name>`` or nothing).

A process killed with SIGKILL runs no ``finally``: these stay. :func:`remove_leftovers`
removes them, and puts a folder moved aside back when its replacement never arrived (the
kill fell between the two renames of :func:`atomic_folder`), so the previous output is
whole again. It is only safe where no live writer can own them: the commands call it while
they hold the project's lock (:mod:`zoopraxis.project.lock`).
"""

from __future__ import annotations

import os
import re
import shutil
from collections.abc import Collection
from pathlib import Path

_RANDOM = r"[a-z0-9_]{8}"  # tempfile's names: 8 of "abcdefghijklmnopqrstuvwxyz0123456789_"
#: A temporary of the atomic writers: ``.<name>.XXXXXXXX.tmp`` with an optional ``.<suffix>``.
TEMPORARY = re.compile(rf"^\.(?P<name>.+)\.{_RANDOM}\.tmp(\.[A-Za-z0-9]{{1,8}})?$")
#: A folder moved aside while its replacement is put in: ``.<name>.XXXXXXXX.old``.
MOVED_ASIDE = re.compile(rf"^\.(?P<name>.+)\.{_RANDOM}\.old$")


def leftover_kind(path: str | os.PathLike) -> str | None:
    """``"tmp"`` or ``"old"`` when ``path`` is named and shaped as a temporary of the atomic
    writers would be, else None (a link is never one).

    Parameters
    ----------
    path : path-like

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> _ = (d / ".clip.mp4.k3j_x9q2.tmp.mp4").write_bytes(b"")
    >>> _ = (d / ".notes.tmp").write_bytes(b"")  # a user's: no random part
    >>> leftover_kind(d / ".clip.mp4.k3j_x9q2.tmp.mp4"), leftover_kind(d / ".notes.tmp")
    ('tmp', None)
    """
    path = Path(path)
    if path.is_symlink():
        return None
    if TEMPORARY.match(path.name) and (path.is_file() or path.is_dir()):
        return "tmp"
    if MOVED_ASIDE.match(path.name) and path.is_dir():
        inside = os.listdir(path)
        if not inside or inside == [MOVED_ASIDE.match(path.name)["name"]]:  # only ever the folder moved aside
            return "old"
    return None


def remove_leftovers(folder: str | os.PathLike, *, names: Collection[str] | None = None,
                     recursive: bool = True) -> list[Path]:
    """Remove the temporaries a killed write left in ``folder``, and put back a folder moved
    aside whose replacement never arrived.

    Only the names the atomic writers make are touched (:func:`leftover_kind`); links are
    neither followed nor removed. Call it only where no live writer can own them (holding the
    project's lock).

    Parameters
    ----------
    folder : path-like
        Where to look; a missing folder has none.
    names : collection of str, optional, keyword-only
        Only the temporaries of these targets (``{"animation.gif", "frames"}``): for a
        folder that is not the command's own (``render --out``).
    recursive : bool, keyword-only
        Look in the subfolders too (not inside links).

    Returns
    -------
    list of Path
        What was removed, or put back (its name in the folder moved aside), sorted.
    """
    folder = Path(folder)
    if not folder.is_dir():
        return []
    done = []
    for dirpath, dirnames, filenames in os.walk(folder, followlinks=False):
        here = Path(dirpath)
        for name in sorted(dirnames + filenames):
            path = here / name
            kind = leftover_kind(path)
            if kind is None:
                continue
            target = (TEMPORARY if kind == "tmp" else MOVED_ASIDE).match(name)["name"]
            if names is not None and target not in names:
                continue
            if kind == "old" and os.listdir(path) and not os.path.lexists(here / target):
                os.replace(path / target, here / target)  # the kill fell between the two renames
            if path.is_dir():
                shutil.rmtree(path)
            else:
                path.unlink()
            done.append(path)
        dirnames[:] = [d for d in dirnames if recursive and (here / d).exists() and not (here / d).is_symlink()]
    return sorted(done)
