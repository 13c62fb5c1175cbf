"""Masks as arrays: the checks every stage makes of a mask it is given, and its box.

Conventions: a mask is a 2-D array indexed ``[row, col]``, ``True`` (or non-zero) the animal;
a picture's shape is ``(rows, cols)``; sizes in messages are ``width x height``. A box is
``(x0, y0, x1, y1)`` in pixels, ``x`` the column and ``y`` the row, closed: both corners
are pixels of the box (slice it as ``[y0 : y1 + 1, x0 : x1 + 1]``).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.errors import MaskError


def check_mask(mask: np.ndarray, shape: tuple[int, ...] | None = None, *, name: str,
               picture: str = "its picture") -> np.ndarray:
    """Check that a mask has its picture's size and is not empty.

    Parameters
    ----------
    mask : (H, W) array
        The mask, ``bool`` or 0/1, indexed ``[row, col]``.
    shape : tuple of int or None
        The picture's shape, ``(rows, cols)`` or ``(rows, cols, channels)``; None checks
        emptiness only.
    name : str, keyword-only
        How the message names the mask (a file, an option and its file, ``masks[3]``).
    picture : str, keyword-only
        How the message names the picture.

    Returns
    -------
    (H, W) array
        ``mask`` itself, unchanged.

    Raises
    ------
    MaskError
        A mask of another size than ``shape``, or one with no pixel set: one line that
        names the mask and the problem.

    Examples
    --------
    >>> check_mask(np.ones((2, 3), bool), (2, 3), name="m.png").shape
    (2, 3)
    >>> check_mask(np.zeros((2, 3), bool), (2, 3), name="m.png")
    Traceback (most recent call last):
    ...
    zoopraxis.errors.MaskError: m.png: the mask is empty (no pixel is set)
    """
    if shape is not None and tuple(mask.shape) != tuple(shape[:2]):
        raise MaskError(f"{name}: the mask is {mask.shape[1]}x{mask.shape[0]} but {picture} is "
                        f"{shape[1]}x{shape[0]} (width x height); a mask must have its picture's size")
    if not mask.any():
        raise MaskError(f"{name}: the mask is empty (no pixel is set)")
    return mask


def mask_box(mask: np.ndarray) -> tuple[int, int, int, int]:
    """The bounding box of a mask's pixels.

    Parameters
    ----------
    mask : (H, W) array
        ``bool`` or 0/1, indexed ``[row, col]``; at least one pixel set.

    Returns
    -------
    (x0, y0, x1, y1) : tuple of int
        The closed box: ``x0``, ``x1`` the first and last column and ``y0``, ``y1`` the
        first and last row holding a pixel of the mask (both corners inside, so the box is
        ``x1 - x0 + 1`` wide and ``mask[y0 : y1 + 1, x0 : x1 + 1]`` holds every pixel).

    Raises
    ------
    MaskError
        An empty mask (it has no box).

    Examples
    --------
    >>> m = np.zeros((4, 8), bool)
    >>> m[1:3, 2:7] = True
    >>> mask_box(m)
    (2, 1, 6, 2)
    """
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        raise MaskError("the mask is empty; it has no bounding box")
    return int(cols[0]), int(rows[0]), int(cols[-1]), int(rows[-1])
