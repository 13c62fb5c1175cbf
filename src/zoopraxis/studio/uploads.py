"""The studio's checks of an uploaded file, before the project layer reads it.

The size is the :class:`~zoopraxis.studio.security.Guard`'s (413); the name is the route's
(a snapshot id, 400; a snapshot the project has, 404); here the content: a mask is uploaded
as a PNG, and a body that is not one (a JPEG, a GIF, text) is refused with 415 by its
signature, whatever the ``Content-Type`` said. What the project layer then refuses (a
truncated PNG, a decompression bomb, a mask of another size than its picture, an empty mask)
is said about the upload, not about the temporary file it was read from.
"""

from __future__ import annotations

from pathlib import Path

from zoopraxis.studio.security import Refused

#: The eight bytes every PNG file starts with.
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_SIGNATURES = [(b"\xff\xd8\xff", "a JPEG"), (b"GIF87a", "a GIF"), (b"GIF89a", "a GIF"), (b"II*\x00", "a TIFF"),
               (b"MM\x00*", "a TIFF"), (b"BM", "a BMP"), (b"%PDF", "a PDF")]


def what_it_is(data: bytes) -> str:
    """A few words on what ``data`` looks like, for a refusal: ``a JPEG``, ``empty``, ``text``.

    Parameters
    ----------
    data : bytes

    Returns
    -------
    str

    Examples
    --------
    >>> what_it_is(b"\\xff\\xd8\\xff\\xe0 JFIF")
    'a JPEG'
    >>> what_it_is(b"hello")
    'text'
    """
    if not data:
        return "empty"
    if data[:4] == b"RIFF" and data[8:12] == b"WEBP":
        return "a WebP"
    for head, name in _SIGNATURES:
        if data.startswith(head):
            return name
    try:
        data[:512].decode("utf-8")
    except UnicodeDecodeError:
        return f"starts {data[:8]!r}"
    return "text"


def check_png(data: bytes, what: str) -> None:
    """Refuse (415) a body that is not a PNG file.

    Parameters
    ----------
    data : bytes
        The body.
    what : str
        The upload, for the message (``the mask of snapshot 'a'``).

    Raises
    ------
    Refused
        415 when ``data`` does not start with the PNG signature.
    """
    if not data.startswith(PNG_SIGNATURE):
        raise Refused(415, f"{what}: the body is not a PNG ({what_it_is(data)}); upload the mask as a PNG file")


def about_upload(exc: Exception, tmp: Path, what: str) -> Refused:
    """The project layer's refusal of the temporary file ``tmp`` said about the upload (422).

    Parameters
    ----------
    exc : Exception
        The error (its message names ``tmp``).
    tmp : Path
        The temporary file the upload was written to.
    what : str
        The upload, named as the user knows it.

    Returns
    -------
    Refused
    """
    text = " ".join(str(exc).split())
    for name in (str(tmp), str(tmp.resolve())):
        text = text.replace(f"'{name}'", what).replace(name, what)
    return Refused(422, text)
