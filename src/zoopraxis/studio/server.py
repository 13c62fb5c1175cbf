"""Running the studio: uvicorn on one address, the URL printed, the browser opened."""

from __future__ import annotations

import errno
import logging
import os
import socket
import threading
import webbrowser
from collections.abc import Callable

log = logging.getLogger(__name__)


def free_port(host: str = "127.0.0.1") -> int:
    """A port free on ``host`` now (the system's choice).

    Parameters
    ----------
    host : str
    """
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def check_address(host: str, port: int) -> None:
    """Refuse, before anything is made or said, an address the server could not listen on:
    a ``--host`` that is no address (``out.png``), one of another machine, a port in use.

    Parameters
    ----------
    host : str
    port : int
        0: any free one.

    Raises
    ------
    ConfigError
        Naming ``--host`` (and ``--port``) and the reason.
    """
    from zoopraxis.errors import ConfigError

    try:
        family, kind, _, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except (OSError, UnicodeError, ValueError) as exc:  # gaierror; a name IDNA cannot encode; a NUL
        raise ConfigError(f"--host: {host!r} is not an address this machine can serve on ({exc})") from None
    with socket.socket(family, kind) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as uvicorn binds
        try:
            s.bind(address)
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise ConfigError(f"--port: {port} is in use on {host} (another server; --port 0 takes a free one)") from None
            raise ConfigError(f"--host: cannot listen on {host} port {port} "
                              f"({(exc.strerror or str(exc)).lower()})") from None


def studio_url(host: str, port: int) -> str:
    """The URL of a studio served at ``host:port``.

    Parameters
    ----------
    host : str
    port : int

    >>> studio_url("127.0.0.1", 8765), studio_url("::1", 80)
    ('http://127.0.0.1:8765/', 'http://[::1]:80/')
    """
    return f"http://[{host}]:{port}/" if ":" in host else f"http://{host}:{port}/"


def serve(root: str | os.PathLike, *, host: str = "127.0.0.1", port: int = 8765, browser: bool = True,
          say: Callable[[str], None] = print) -> None:
    """Serve the studio over the project folder ``root`` until interrupted.

    Parameters
    ----------
    root : path-like
        A project folder.
    host : str, keyword-only
        The address to bind (127.0.0.1: this machine only).
    port : int, keyword-only
        The port (0: a free one).
    browser : bool, keyword-only
        Open the page in the user's browser once the server listens.
    say : callable, keyword-only
        Where the URL is told.

    Raises
    ------
    InputFileError
        No project at ``root``, or a broken one.
    """
    import uvicorn

    from zoopraxis.studio.app import create_app

    port = port or free_port(host)
    app = create_app(root, host=host, port=port)
    url = studio_url(host, port)
    config = uvicorn.Config(app, host=host, port=port, log_level="warning", access_log=False, lifespan="off")
    server = uvicorn.Server(config)
    say(f"studio: {url} (project {os.fspath(root)}; Ctrl-C to stop)")
    if browser:
        def open_when_up():
            import time

            for _ in range(100):
                if server.started:
                    webbrowser.open(url)
                    return
                time.sleep(0.1)
        threading.Thread(target=open_when_up, daemon=True).start()
    server.run()
