"""The studio's guards for a server on the user's own machine.

- **DNS rebinding and cross-site requests**: a request whose ``Host`` is not the server's
  own address, whose ``Origin`` (when the browser sends one) is not the server's own
  origin, or that the browser marks as sent by another site (``Sec-Fetch-Site``), is
  refused with 403 before any route runs. A page on another site cannot read or
  change the project even when its domain resolves to 127.0.0.1.
- **Upload sizes**: a request body over its limit is refused with 413 (from its
  ``Content-Length``, or while it streams in); nothing reaches a route.
- **Paths**: :func:`project_path` resolves a path the page names inside the project folder
  and refuses ``..``, absolute paths, odd characters and symlinks that lead out of it.

Every refusal is a JSON ``{"detail": "<one line>"}``; nothing is written.
"""

from __future__ import annotations

import json
import os
from pathlib import Path, PurePosixPath

#: The largest JSON body (a project's edits are small).
JSON_LIMIT = 1 << 20
#: The largest upload (a picture or a mask PNG).
UPLOAD_LIMIT = 32 << 20
#: The folders of a project the page may read from.
READABLE = ("images", "masks", "out")


class Refused(Exception):
    """A request the studio refuses: its HTTP status and a one-line reason."""

    def __init__(self, status: int, detail: str):
        super().__init__(detail)
        self.status = status
        self.detail = " ".join(str(detail).split())


def own_hosts(host: str, port: int) -> frozenset[str]:
    """The ``Host`` header values of the server itself: its address and, for a loopback
    address, ``localhost`` and both loopback spellings, each with the port.

    Parameters
    ----------
    host : str
        The address it is bound to (``127.0.0.1`` by default).
    port : int
        Its port.

    Returns
    -------
    frozenset of str
        ``"host:port"`` values (lower case; IPv6 in brackets).

    Examples
    --------
    >>> sorted(own_hosts("127.0.0.1", 8765))
    ['127.0.0.1:8765', '[::1]:8765', 'localhost:8765']
    """
    names = {host.lower()}
    if host in ("127.0.0.1", "localhost", "::1"):
        names |= {"127.0.0.1", "localhost", "::1"}
    return frozenset(f"[{n}]:{port}" if ":" in n else f"{n}:{port}" for n in names)


async def _send_refusal(send, status: int, detail: str) -> None:
    body = json.dumps({"detail": detail}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


class Guard:
    """ASGI middleware: refuses foreign ``Host`` / ``Origin`` (403) and bodies over their
    limit (413) before the application sees the request; sets headers that keep other
    sites from framing or sniffing the studio's answers.

    Parameters
    ----------
    app : ASGI application
    hosts : collection of str
        The accepted ``Host`` values (:func:`own_hosts`).
    upload_paths : tuple of str
        Path prefixes whose bodies may be up to ``upload_limit`` (others ``json_limit``).
    json_limit, upload_limit : int
        Bytes.
    """

    def __init__(self, app, hosts, *, upload_paths=("/api/upload",), json_limit: int = JSON_LIMIT,
                 upload_limit: int = UPLOAD_LIMIT):
        self.app = app
        self.hosts = frozenset(h.lower() for h in hosts)
        self.origins = frozenset(f"http://{h}" for h in self.hosts)
        self.upload_paths = tuple(upload_paths)
        self.json_limit = json_limit
        self.upload_limit = upload_limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        host = headers.get("host", "").lower()
        if host not in self.hosts:
            return await _send_refusal(send, 403, f"Host {host!r} is not this studio's address "
                                       f"({', '.join(sorted(self.hosts))}); open the URL it printed")
        site = headers.get("sec-fetch-site")
        if site in ("cross-site", "same-site"):  # a browser says another site (or port) asked, even for a picture
            return await _send_refusal(send, 403, f"Sec-Fetch-Site {site!r}: requests from other sites are refused")
        origin = headers.get("origin")
        if origin is not None and origin.lower() not in self.origins:
            return await _send_refusal(send, 403, f"Origin {origin!r} is not this studio's; "
                                       "requests from other sites are refused")
        limit = self.upload_limit if scope["path"].startswith(self.upload_paths) else self.json_limit
        length = headers.get("content-length")
        if length is not None:
            if not (length.isascii() and length.isdigit()):  # "²" is a digit int() refuses
                return await _send_refusal(send, 400, f"Content-Length {length!r} is not a number")
            if int(length) > limit:
                return await _send_refusal(send, 413, f"the body is {int(length)} bytes; at most {limit} are taken "
                                           f"on {scope['path']}")
        chunks, size = [], 0
        while True:  # the body read whole (it is small), counted as it comes
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > limit:
                return await _send_refusal(send, 413, f"the body is over {limit} bytes, the most taken on {scope['path']}")
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        sent = False

        async def replay():
            nonlocal sent
            if sent:
                return await receive()
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}

        async def send_with_headers(message):
            if message["type"] == "http.response.start":
                message = dict(message)
                message["headers"] = list(message.get("headers", [])) + [
                    (b"x-content-type-options", b"nosniff"), (b"x-frame-options", b"DENY"),
                    (b"referrer-policy", b"no-referrer"), (b"cache-control", b"no-store")]
            await send(message)

        await self.app(scope, replay, send_with_headers)


def project_path(root: str | os.PathLike, relative: str, *, folders=READABLE) -> Path:
    """A file of the project folder named by the page, resolved and checked.

    Parameters
    ----------
    root : path-like
        The project folder.
    relative : str
        A POSIX path relative to it (``masks/a.png``).
    folders : tuple of str, keyword-only
        The top-level folders it may lie in.

    Returns
    -------
    Path
        The real path of the file, inside ``root``.

    Raises
    ------
    Refused
        400 for an absolute path, a ``..`` or empty part, a backslash or control
        character, or a folder not in ``folders``; 403 for a path that leaves the folder
        through a symlink; 404 for no such file.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     try:
    ...         project_path(d, "../etc/passwd")
    ...     except Refused as e:
    ...         print(e.status, e.detail)
    400 '../etc/passwd': '..' is not allowed in a path
    """
    text = str(relative)
    if not text or any(ord(c) < 32 or c == "\\" for c in text):
        raise Refused(400, f"{text!r}: not a path inside the project")
    pure = PurePosixPath(text)
    if pure.is_absolute() or text.startswith("/"):
        raise Refused(400, f"{text!r}: an absolute path; give one relative to the project folder")
    parts = text.split("/")
    if ".." in parts:
        raise Refused(400, f"{text!r}: '..' is not allowed in a path")
    if any(p in ("", ".") for p in parts):
        raise Refused(400, f"{text!r}: empty or '.' parts are not allowed in a path")
    if parts[0] not in folders:
        raise Refused(400, f"{text!r}: only files under {', '.join(f + '/' for f in folders)} are served")
    base = Path(root).resolve()
    real = (base / Path(*parts)).resolve()
    if not real.is_relative_to(base):
        raise Refused(403, f"{text!r}: leads out of the project folder (a symlink)")
    if not real.is_file():
        raise Refused(404, f"{text!r}: no such file in the project")
    return real
