"""Reading input pictures: any common format and mode, normalised to RGB in [0, 1]; and the
one PNG encoder of the package (:func:`encode_png`).

Conventions: images are indexed ``[row, col]``; colour is RGB float32 in [0, 1]; alpha, when
the picture has one, is a separate float32 ``(H, W)`` array in [0, 1]. EXIF orientation is
applied, so row 0 is the top of the picture as a person sees it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path

import numpy as np
from PIL import Image, ImageOps

from zoopraxis.io._images import DEFAULT_MAX_PIXELS, load_image

#: Formats accepted as input pictures (Pillow's names; MPO is a multi-picture JPEG).
PICTURE_FORMATS = ("JPEG", "PNG", "WEBP", "TIFF", "MPO")


@dataclass(frozen=True)
class Picture:
    """A decoded input picture.

    Attributes
    ----------
    rgb : (H, W, 3) float32
        Colour in [0, 1] (greyscale is repeated into the three channels).
    alpha : (H, W) float32 or None
        Opacity in [0, 1] when the file has an alpha channel or a transparent palette entry.
    source_mode : str
        The Pillow mode the file had (``"L"``, ``"P"``, ``"I;16"``, ``"CMYK"``...).
    """

    rgb: np.ndarray
    alpha: np.ndarray | None
    source_mode: str

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return self.rgb.shape[:2]

    def rgba8(self) -> np.ndarray:
        """``(H, W, 4)`` uint8 RGBA; opaque where the file has no alpha."""
        alpha = np.ones(self.shape, np.float32) if self.alpha is None else self.alpha
        return to_uint8(np.dstack([self.rgb, alpha]))


def to_uint8(unit: np.ndarray) -> np.ndarray:
    """Values in [0, 1] to ``uint8`` 0-255, rounded and saturated.

    Parameters
    ----------
    unit : array of float
        A picture (or any values) in [0, 1].

    Returns
    -------
    array of uint8
        The shape of ``unit``.

    Examples
    --------
    >>> to_uint8(np.array([0.0, 0.5, 1.2]))
    array([  0, 128, 255], dtype=uint8)
    """
    return np.clip(np.round(np.asarray(unit) * 255.0), 0, 255).astype(np.uint8)


def encode_png(array: np.ndarray) -> bytes:
    """PNG bytes of a mask or a picture.

    Parameters
    ----------
    array : (H, W) bool, or (H, W), (H, W, 3) or (H, W, 4) uint8
        A ``bool`` mask is written 1-bit; any other array as ``uint8`` grey, RGB or RGBA
        (other dtypes are cast to ``uint8`` as NumPy casts them: convert first with
        :func:`to_uint8`).

    Returns
    -------
    bytes
        The PNG file's contents.

    Examples
    --------
    >>> encode_png(np.zeros((2, 3), bool))[:8]
    b'\\x89PNG\\r\\n\\x1a\\n'
    """
    a = np.asarray(array)
    if a.dtype != bool:
        a = np.asarray(a, dtype=np.uint8)
    buf = BytesIO()
    Image.fromarray(np.ascontiguousarray(a)).save(buf, format="PNG")
    return buf.getvalue()


def _to_unit(a: np.ndarray) -> np.ndarray:
    if a.dtype == np.uint8:
        return a.astype(np.float32) / 255.0
    if a.dtype in (np.uint16, np.dtype(">u2"), np.dtype("<u2")):
        return a.astype(np.float32) / 65535.0
    if a.dtype == np.int32:  # Pillow's "I": 16-bit data promoted to int32 when above 255
        top = 65535.0 if a.max() > 255 else 255.0
        return np.clip(a.astype(np.float32) / top, 0.0, 1.0)
    if a.dtype == bool:
        return a.astype(np.float32)
    return np.clip(a.astype(np.float32), 0.0, 1.0)  # "F": already a fraction


def decode_picture(im: Image.Image) -> Picture:
    """Normalise a decoded Pillow image to a :class:`Picture` (orientation applied).

    Parameters
    ----------
    im : PIL.Image.Image
        Any mode: greyscale, palette, 16-bit, CMYK, with or without alpha.

    Returns
    -------
    Picture
        ``(H, W, 3)`` float32 RGB in [0, 1] indexed ``[row, col]``, alpha apart.
    """
    mode = im.mode
    im = ImageOps.exif_transpose(im)
    alpha = None
    if mode in ("RGBA", "LA", "PA", "RGBa", "La") or (mode == "P" and "transparency" in im.info):
        rgba = im.convert("RGBA")
        arr = np.asarray(rgba)
        alpha = arr[..., 3].astype(np.float32) / 255.0
        rgb = arr[..., :3].astype(np.float32) / 255.0
    elif mode in ("I;16", "I;16B", "I;16L", "I;16N", "I", "F"):
        grey = _to_unit(np.asarray(im))
        rgb = np.repeat(grey[..., None], 3, axis=2)
    elif mode == "RGB":
        rgb = np.asarray(im).astype(np.float32) / 255.0
    else:  # 1, L, P, CMYK, YCbCr, LAB, HSV: Pillow's conversion to RGB
        rgb = np.asarray(im.convert("RGB")).astype(np.float32) / 255.0
    return Picture(rgb=np.ascontiguousarray(rgb), alpha=alpha, source_mode=mode)


def read_picture(path: str | os.PathLike, *, max_pixels: int = DEFAULT_MAX_PIXELS) -> Picture:
    """Read a JPEG, PNG, WebP or TIFF picture as RGB in [0, 1] (and alpha, if any).

    Greyscale, palette, 16-bit, CMYK and alpha pictures are all normalised; the EXIF
    orientation is applied.

    Parameters
    ----------
    path : path-like
        The picture file.
    max_pixels : int, keyword-only
        Pictures with more pixels are refused before they are decoded (decompression bombs).

    Returns
    -------
    Picture
        ``(H, W, 3)`` float32 RGB in [0, 1] indexed ``[row, col]``, alpha apart.

    Raises
    ------
    InputFileError
        Missing file, an unreadable or unsupported picture, or one over the pixel limit; the
        message names the file.
    """
    im = load_image(Path(path), max_pixels, PICTURE_FORMATS)
    return decode_picture(im)
