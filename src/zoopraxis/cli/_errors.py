"""Every error a user can cause, as one line ``zoopraxis: <input>: <problem>``."""

from __future__ import annotations

import re


def _one_line(text: str) -> str:
    """``text`` on one line: its lines joined, runs of blanks made one space."""
    return " ".join(str(text).split())


def error_line(text: str) -> str:
    """``text`` as the one line the terminal shows: its lines joined (:func:`_one_line`) and
    every control character left in it (an escape sequence, a backspace, a bell) written as
    its Python escape (``\\x1b``), so that a name typed with one stays one visible line."""
    import unicodedata

    return "".join(ascii(c)[1:-1] if unicodedata.category(c) == "Cc" else c for c in _one_line(text))


def os_error_line(exc: OSError) -> str:
    """``<path>: <problem>`` for an operating-system error about a path (the command's
    output under a file, a folder it may not write, a full disk)."""
    path = exc.filename2 or exc.filename  # os.replace(tmp, target): the target
    if isinstance(exc, FileExistsError):
        why = "is a file, not a folder: nothing can be written inside it"
    elif isinstance(exc, NotADirectoryError):
        why = "a file stands where a folder is needed on this path: nothing can be written there"
    elif isinstance(exc, IsADirectoryError):
        why = "is a folder, not a file"
    elif isinstance(exc, PermissionError):
        why = "permission denied"
    else:
        why = (exc.strerror or str(exc)).lower()
    return _one_line(f"{path}: {why}")


def _param_name(param) -> str:
    """How the user wrote a parameter: ``--cycle`` for an option, ``SOURCE`` for an argument."""
    opts = [o for o in getattr(param, "opts", None) or [] if o.startswith("-")]
    if opts:
        return max(opts, key=len)
    return (getattr(param, "name", None) or "argument").upper()


def _command_name(ctx) -> str:
    """The subcommand a usage error is about (``order``, ``eval extract``), or ``zoopraxis``."""
    path = ctx.command_path if ctx is not None else ""
    return path.partition(" ")[2] or "zoopraxis"


def _given(argv: list[str], param) -> str | None:
    """The value the user gave an option on the command line (its last one), if any."""
    opts = [o for o in getattr(param, "opts", None) or [] if o.startswith("-")]
    value = None
    for k, arg in enumerate(argv):
        for opt in opts:
            if arg == opt and k + 1 < len(argv):
                value = argv[k + 1]
            elif arg.startswith(opt + "="):
                value = arg[len(opt) + 1:]
    return value


def usage_line(exc: Exception, argv: list[str] | None = None) -> str:
    """One line ``zoopraxis: <input>: <problem>`` for a command-line usage error: a bad
    option value, a missing argument, an unknown option or command, an extra argument.

    The parser's own rendering (a usage text and a box drawn to the terminal's width) is
    never used: it breaks a long path or message over several lines.
    """
    from typer._click import exceptions as ce

    message = _one_line(getattr(exc, "message", None) or str(exc))
    if message.startswith("Value error, "):
        message = message[len("Value error, "):]
    if message[:2].istitle():  # "No such command": our messages start in lower case
        message = message[0].lower() + message[1:]
    ctx = getattr(exc, "ctx", None)
    command = _command_name(ctx)
    help_hint = f" (see zoopraxis {command} --help)" if command != "zoopraxis" else " (see zoopraxis --help)"
    if isinstance(exc, ce.MissingParameter):
        param = exc.param
        kind = exc.param_type or (getattr(param, "param_type_name", None) if param is not None else None) or "parameter"
        what = _param_name(param) if param is not None else command
        return f"zoopraxis: {what}: missing {kind}{help_hint}"
    if isinstance(exc, ce.BadParameter):
        if exc.param is not None:
            value = _given(argv or [], exc.param)
            if value is not None and value not in message:
                message = f"{message.rstrip('.')} (got {value!r})"
            return f"zoopraxis: {_param_name(exc.param)}: {message}"
        if exc.param_hint is not None:
            hint = exc.param_hint if isinstance(exc.param_hint, str) else " / ".join(exc.param_hint)
            return f"zoopraxis: {hint}: {message}"
        return f"zoopraxis: {message}"  # ours: the message starts with the option or the file
    if isinstance(exc, ce.NoSuchOption):
        also = f"; did you mean {', '.join(sorted(exc.possibilities))}?" if exc.possibilities else ""
        return f"zoopraxis: {exc.option_name}: no such option for zoopraxis {command}{also}{help_hint}"
    if isinstance(exc, ce.BadOptionUsage):
        return f"zoopraxis: {exc.option_name}: {message}"
    if isinstance(exc, ce.FileError):
        return f"zoopraxis: {exc.filename}: {message}"
    unknown = re.fullmatch(r"no such command (['\"])(.*)\1\.", message)
    if command == "zoopraxis" and unknown:  # the input first, as in every other line
        return f"zoopraxis: {unknown[2]}: no such command{help_hint}"
    return f"zoopraxis: {command}: {message}{help_hint if isinstance(exc, ce.UsageError) else ''}"
