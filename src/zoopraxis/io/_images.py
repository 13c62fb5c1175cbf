"""Reading masks (and, later, pictures) with clear errors and a decompression-bomb limit.

Conventions: a mask is a 2-D ``bool`` array indexed ``[row, col]``; ``True`` is the animal.
"""

from __future__ import annotations

import io
import os
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from zoopraxis.errors import InputFileError, SnapshotSetError

#: Pictures larger than this many pixels are refused (decompression bombs).
DEFAULT_MAX_PIXELS = 50_000_000

#: File name endings read as masks in a folder.
MASK_SUFFIXES = (".png", ".gif", ".bmp", ".tif", ".tiff", ".webp")


def load_image(path: Path, max_pixels: int, formats: tuple[str, ...] | None = None, *,
               data: bytes | None = None) -> Image.Image:
    """Decode a picture fully into memory (the file is closed on return).

    Refuses a missing file, an unreadable one, a format outside ``formats`` (when given)
    and a picture of more than ``max_pixels`` pixels, before decoding it, with an
    :class:`InputFileError` naming the file. With ``data`` (the file's bytes, already
    read), the file is not opened again and ``path`` only names it.
    """
    path = Path(path)
    if data is None and not path.is_file():
        raise InputFileError(f"{path}: no such file")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a decoder's complaint (corrupt EXIF...) is no second line on stderr
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(path if data is None else io.BytesIO(data)) as im:
                if formats is not None and im.format not in formats:
                    raise InputFileError(
                        f"{path}: {im.format} pictures are not supported; expected "
                        f"{', '.join(formats)}"
                    )
                w, h = im.size
                if w * h > max_pixels:
                    raise InputFileError(
                        f"{path}: {w}x{h} = {w * h} pixels is over the limit of {max_pixels} "
                        "(a guard against decompression bombs); scale the picture down, or raise max_pixels "
                        "if it is genuine"
                    )
                im.load()
                return im.copy()
    except InputFileError:
        raise
    except (Image.DecompressionBombWarning, Image.DecompressionBombError) as exc:  # a header that claims gigapixels
        raise InputFileError(f"{path}: refused as a possible decompression bomb ({exc})") from None
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError,
            Image.DecompressionBombWarning, Image.DecompressionBombError) as exc:
        raise InputFileError(f"{path}: not a readable image ({exc.__class__.__name__}: {exc})") from None


#: An alpha channel opaque on more than this share of the pixels is not a silhouette.
OPAQUE_SHARE = 0.999


def read_mask(path: str | os.PathLike, *, max_pixels: int = DEFAULT_MAX_PIXELS, data: bytes | None = None) -> np.ndarray:
    """Read a silhouette mask as a 2-D ``bool`` array (``[row, col]``, ``True`` = animal).

    Parameters
    ----------
    path : path-like
        A 1-bit, greyscale, palette, RGB or RGBA picture. Pictures with an alpha channel use
        ``alpha > 127`` (unless it is opaque on more than :data:`OPAQUE_SHARE` of the pixels: an
        opaque drawing, like scikit-image's ``horse.png``, whose alpha holds no silhouette); the
        others are converted to greyscale and thresholded at 127.
    max_pixels : int, keyword-only
        Pictures with more pixels are refused.
    data : bytes, optional, keyword-only
        The file's bytes when they were read already (``path`` then only names it).

    Returns
    -------
    (H, W) bool
        Indexed ``[row, col]``.

    Raises
    ------
    InputFileError
        The file is missing, not an image, or too large.
    """
    path = Path(path)
    im = load_image(path, max_pixels, data=data)
    if im.mode == "1":
        return np.array(im, dtype=bool)
    if im.mode in ("RGBA", "LA", "PA") or (im.mode == "P" and "transparency" in im.info):
        alpha = np.asarray(im.convert("RGBA"))[..., 3]
        if alpha.min() < alpha.max() and np.mean(alpha > 127) < OPAQUE_SHARE:
            return alpha > 127
    grey = np.asarray(im.convert("L"))
    return grey > 127


def list_mask_files(source: str | os.PathLike) -> dict[str, Path]:
    """The mask pictures of a folder, keyed by file stem (the snapshot id), in sorted order.

    ``source`` is a folder of mask pictures, or a folder with a ``masks/`` subfolder (a
    project folder). Hidden files are skipped.

    Parameters
    ----------
    source : str or path-like
        The folder.

    Returns
    -------
    dict of str to Path
        Snapshot id to file, ids sorted.

    Raises
    ------
    InputFileError
        ``source`` is not a folder.
    SnapshotSetError
        The folder holds no mask, or two files share a stem.
    """
    source = Path(source)
    if not source.is_dir():
        raise InputFileError(f"{source}: not a folder (expected a folder of mask PNGs or a project)")
    folder = source / "masks" if (source / "masks").is_dir() else source
    files = sorted(
        p for p in folder.iterdir()
        if p.is_file() and not p.name.startswith(".") and p.suffix.lower() in MASK_SUFFIXES
    )
    if not files:
        raise SnapshotSetError(
            f"{folder}: no masks found (expected files ending in {', '.join(MASK_SUFFIXES)})"
        )
    out: dict[str, Path] = {}
    for p in files:
        if p.stem in out:
            raise SnapshotSetError(f"{p}: two masks share the id {p.stem!r}; rename one")
        out[p.stem] = p
    return out


def read_masks_folder(
    source: str | os.PathLike, *, max_pixels: int = DEFAULT_MAX_PIXELS
) -> dict[str, np.ndarray]:
    """Read every mask of a folder (see :func:`list_mask_files`), keyed by snapshot id.

    Parameters
    ----------
    source : str or path-like
        A folder of masks, or a project folder with ``masks/``.
    max_pixels : int, keyword-only
        Pictures with more pixels are refused.

    Returns
    -------
    dict of str to (H, W) bool
        Masks indexed ``[row, col]``, ids sorted.

    Raises
    ------
    InputFileError
        One file is not a readable picture (named in the message).
    SnapshotSetError
        The folder holds no mask.
    """
    return {sid: read_mask(p, max_pixels=max_pixels) for sid, p in list_mask_files(source).items()}
