"""The ``zoopraxis`` command: one subcommand per stage.

Exit codes: 0 ok, 1 failed, 2 bad usage or bad input (one line on stderr naming the input).
"""


from __future__ import annotations

import logging
import sys

import typer

from zoopraxis.errors import ZoopraxisError

from zoopraxis.cli import _body, _eval, _scale, _still, _studio, _terrain  # noqa: F401  (they register their commands)
from zoopraxis.cli._app import _INPUT, _names_input, app
from zoopraxis.cli._errors import _one_line, error_line, os_error_line, usage_line

def main(argv: list[str] | None = None) -> int:
    """Entry point: run the app, turning every error a user can cause (bad input, a bad
    option value, a usage error) into one line ``zoopraxis: <input>: <problem>`` on stderr
    and exit code 2, whatever the terminal's width. Help stays rich."""
    from typer._click import exceptions as ce

    argv = list(sys.argv[1:] if argv is None else argv)
    _INPUT.clear()
    logging.basicConfig(level=logging.WARNING, format="zoopraxis: %(message)s")
    try:
        code = app(args=argv, prog_name="zoopraxis", standalone_mode=False)
    except ce.NoArgsIsHelpError as exc:  # a bare command group: its help, not an error
        if exc.message.strip():  # rich help printed itself when the error was made (and gave "")
            typer.echo(exc.message)
        return 0
    except ce.ClickException as exc:
        typer.echo(error_line(usage_line(exc, argv)), err=True)
        return 2 if isinstance(exc, ce.UsageError) else exc.exit_code
    except ZoopraxisError as exc:
        message = _one_line(exc)
        if not _names_input(message) and _INPUT:
            message = f"{_INPUT[0]}: {message}"
        typer.echo(error_line(f"zoopraxis: {message}"), err=True)
        return 2
    except OSError as exc:  # a path the command cannot write (or read): a file where a folder is needed...
        if exc.filename is None:
            raise
        typer.echo(error_line(f"zoopraxis: {os_error_line(exc)}"), err=True)
        return 2
    except typer.Abort:
        typer.echo("zoopraxis: aborted", err=True)
        return 1
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return code if isinstance(code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
