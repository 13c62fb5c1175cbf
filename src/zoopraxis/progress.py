"""One progress callback for every long call: ``progress(done, total, message)``.

``done`` of ``total`` steps are finished (``done == total`` at the end); ``message`` says in a
few words what was just done (``"frame 12"``, ``"bear: 6 frames, ours 0.858"``). The command
line draws a bar from the counts (``zoopraxis render``) or prints the messages (``zoopraxis
eval``); the studio will stream them. A callback may ignore what it does not need.
"""

from __future__ import annotations

from collections.abc import Callable

#: The callback's type.
Progress = Callable[[int, int, str], None]


def notify(progress: Progress | None, done: int, total: int, message: str = "") -> None:
    """Call ``progress(done, total, message)`` unless ``progress`` is None.

    Parameters
    ----------
    progress : callable or None
    done, total : int
        Steps finished, and in all.
    message : str
        What was just done.

    >>> notify(lambda d, t, m: print(f"{d}/{t} {m}"), 1, 3, "bear")
    1/3 bear
    >>> notify(None, 1, 3)
    """
    if progress is not None:
        progress(done, total, message)
