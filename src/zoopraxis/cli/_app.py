"""The ``zoopraxis`` application, its command groups and the helpers its commands share."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from enum import Enum
from pathlib import Path

import typer


app = typer.Typer(
    add_completion=False,
    pretty_exceptions_enable=False,
    no_args_is_help=True,
    help="Bring animals in pictures to life.\n\nExample: zoopraxis order masks/ --plot graph.png",
)
eval_app = typer.Typer(no_args_is_help=True, help="Evaluations on real data.\n\n"
                       "Example: zoopraxis eval order ../shared/data/muybridge/horse_gallop --draws 40")
app.add_typer(eval_app, name="eval")


class Cycle(str, Enum):
    auto = "auto"
    half = "half"
    full = "full"


class Metric(str, Enum):
    hellinger = "hellinger"
    euclidean = "euclidean"
    chi2 = "chi2"


class Schedule(str, Enum):
    default = "default"
    paper = "paper"


_INPUT: list[Path] = []  # the input of the command running now, for errors that do not name one


def _about(path: Path) -> None:
    """Record the command's main input: an error whose message names no input of its own
    (``expected at least 3 snapshots``) is said about this one."""
    _INPUT[:] = [path]


def _names_input(message: str) -> bool:
    """Whether a message starts with what it is about (``masks/03.png: ...``, ``--box: ...``)."""
    head, sep, _ = message.partition(": ")
    first = head.strip().split(" ", 1)[0]
    return bool(sep) and (" " not in head.strip() or "/" in first)  # "masks/a.png (snapshot 'a'): ..." too


def _writes(project: Path, command: str) -> None:
    """The command writes the project folder ``project`` (when it is one): hold its lock
    until the command ends, having removed what killed runs left in it
    (:func:`zoopraxis.project.lock.writing`); a second writer waits, then is refused in one line."""
    from zoopraxis.io import is_project

    if is_project(project):
        from zoopraxis.project.lock import writing

        from typer._click.globals import get_current_context

        get_current_context().with_resource(writing(project, f"zoopraxis {command}"))


def _check(ok: bool, option: str, expected: str, value) -> None:
    """Refuse an option's value before any work, in one line naming the option."""
    if not ok:
        raise typer.BadParameter(f"{option}: expected {expected}, got {value}")


def _writable(path: Path | None, option: str, *, folder: bool = False) -> None:
    """Refuse an output before any work when it cannot be written: ``path`` is a folder where
    a file is wanted (or a file where a folder is, with ``folder``), or a file stands where
    one of its folders should be. Missing folders are fine: the writes make them."""
    if path is None:
        return
    p = Path(path)
    if p.exists() and p.is_dir() != folder:
        raise typer.BadParameter(f"{p}: {option}: is {'a file, not a folder' if folder else 'a folder, not a file'}")
    for parent in p.parents:
        if parent.exists():
            if not parent.is_dir():
                raise typer.BadParameter(f"{parent}: is a file, not a folder: {option} {p} cannot be written")
            break


def _finite(v) -> bool:
    import math

    return v is not None and math.isfinite(v)


def _write_report(json_out: Path | None, report: dict) -> None:
    if json_out is not None:
        from zoopraxis.io import atomic_write_json

        atomic_write_json(json_out, report)


def _parse_head(head: str) -> str | tuple[float, float]:
    """``--head``: a side name, or ``X,Y`` (the end nearer that point)."""
    if "," not in head:
        return head
    try:
        x, y = (float(v) for v in head.split(","))
    except ValueError:
        from zoopraxis.errors import ConfigError

        raise ConfigError(f"--head: expected left, right, top, bottom or X,Y, got {head!r}") from None
    return (x, y)


@contextmanager
def _progress(label: str):
    """A progress bar on stderr, as a ``progress(done, total, message)`` callback
    (:mod:`zoopraxis.progress`; the bar shows the counts).

    The bar (and its label) appears with the first report, so that a stage refusing its
    input before any work says only its one-line error.
    """
    state: dict = {"bar": None, "shown": 0}

    def progress(done: int, total: int, message: str = "") -> None:
        if state["bar"] is None:
            state["bar"] = typer.progressbar(length=100, label=label, file=sys.stderr).__enter__()
        now = int(100 * done / max(total, 1))
        state["bar"].update(now - state["shown"])
        state["shown"] = now

    try:
        yield progress
    finally:
        if state["bar"] is not None:
            state["bar"].__exit__(None, None, None)


def _formats(text: str) -> list[str]:
    """``--format``: comma-separated clip formats, each one the render writes."""
    from zoopraxis.project.render import FORMATS

    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = [f for f in formats if f not in FORMATS]
    if unknown or not formats:
        got = f"unknown format {unknown[0]!r}" if unknown else f"no format in {text!r}"
        raise typer.BadParameter(f"--format: {got} (expected a comma-separated list of {', '.join(FORMATS)})")
    return formats


def _sequences(dirs: list[Path], need: str) -> list[Path]:
    """Sequence folders for an evaluation, each checked before any is scored (so that a bad
    one is refused in one line, not after the others' progress): ``need`` is ``cycle.json``
    or ``frames``."""
    from zoopraxis.errors import InputFileError

    for d in dirs:
        if not d.is_dir():
            raise InputFileError(f"{d}: not a folder (expected a sequence folder with frames/ and masks/)")
        if need == "cycle.json" and not (d / "cycle.json").is_file():
            raise InputFileError(f"{d / 'cycle.json'}: no such file (a sequence needs cycle.json to be scored)")
        if need == "frames" and not any((d / "frames").glob("*.jpg")):
            raise InputFileError(f"{d}: no frames/*.jpg found")
    return dirs


def _read_aux(path: Path | None):
    from zoopraxis.io import read_auxiliary

    return read_auxiliary(path) if path is not None else None
