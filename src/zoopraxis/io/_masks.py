"""Masks as arrays: the checks every stage makes of a mask it is given, its box, its largest
piece and its holes.

Conventions: a mask is a 2-D array indexed ``[row, col]``, ``True`` (or non-zero) the animal;
a picture's shape is ``(rows, cols)``; sizes in messages are ``width x height``. A box is
``(x0, y0, x1, y1)`` in pixels, ``x`` the column and ``y`` the row, closed: both corners
are pixels of the box (slice it as ``[y0 : y1 + 1, x0 : x1 + 1]``).
"""

from __future__ import annotations

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, MaskError


#: A silhouette of fewer pixels than this gives no outline to work on (a stray dot).
MIN_MASK_PIXELS = 16
#: Half the thickness (px) below which a silhouette is a line: no skeleton, no outline with an inside.
MIN_HALF_THICKNESS = 1.5


def check_thickness(mask: np.ndarray, *, name: str, purpose: str) -> np.ndarray:
    """Refuse a silhouette whose thickest part is under ``2 * MIN_HALF_THICKNESS`` pixels (a
    line one or two pixels wide) or one that fills the whole picture, with a
    :class:`MaskError` naming it: ``purpose`` says what needs more (``"a skeleton"``)."""
    import cv2

    m = np.asarray(mask, bool)
    if m.size and m.all():
        raise MaskError(f"{name}: the mask fills the whole picture ({m.shape[1]}x{m.shape[0]}); "
                        f"{purpose} needs the animal's outline inside it")
    if m.any():
        half = float(cv2.distanceTransform(np.pad(m, 1).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE).max())
        if half < MIN_HALF_THICKNESS:
            raise MaskError(f"{name}: the silhouette is at most {max(1, round(2 * half - 1))} px thick; too thin "
                            f"for {purpose} (at least {int(2 * MIN_HALF_THICKNESS)} px)")
    return mask


def check_mask(mask: np.ndarray, shape: tuple[int, ...] | None = None, *, name: str,
               picture: str = "its picture", least: int = 1, full: bool = True) -> np.ndarray:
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
    least : int, keyword-only
        Fewest pixels set (:data:`MIN_MASK_PIXELS` for a snapshot's mask: a dot is no animal).
    full : bool, keyword-only
        Whether a mask with every pixel set is accepted (False for a snapshot's mask: the
        animal cannot be the whole picture).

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
    count = int(np.count_nonzero(mask))
    if count < least:
        raise MaskError(f"{name}: the mask has only {count} pixel(s) set; an animal needs at least {least}")
    if not full and count == mask.size:
        raise MaskError(f"{name}: every pixel of the mask is set; the animal cannot fill its whole picture")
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


def fill_holes(mask: np.ndarray) -> np.ndarray:
    """A mask with its holes filled.

    Parameters
    ----------
    mask : (H, W) array
        ``bool`` or 0/1, indexed ``[row, col]``.

    Returns
    -------
    (H, W) bool
        ``mask`` with every background region that does not reach the picture's edge set;
        the background is 4-connected (the complement of an 8-connected silhouette), as in
        :func:`scipy.ndimage.binary_fill_holes`. A new array.

    Examples
    --------
    >>> ring = np.ones((3, 3), bool)
    >>> ring[1, 1] = False
    >>> bool(fill_holes(ring).all())
    True
    """
    return _filled(np.asarray(mask, dtype=bool))


def _filled(m: np.ndarray) -> np.ndarray:
    """:func:`fill_holes` of a ``bool`` mask: a flood of the background from outside it."""
    flood = np.pad(m, 1).astype(np.uint8)
    ff = np.zeros((flood.shape[0] + 2, flood.shape[1] + 2), np.uint8)
    cv2.floodFill(flood, ff, (0, 0), 2, flags=4)
    return (flood != 2)[1:-1, 1:-1]


def label_pieces(mask: np.ndarray, *, connectivity: int = 8) -> tuple[np.ndarray, int]:
    """The connected pieces of a mask, numbered as :func:`scipy.ndimage.label` numbers them
    (OpenCV's labelling, without importing SciPy: the command line's start-up).

    Parameters
    ----------
    mask : (H, W) array
        ``bool`` or 0/1, indexed ``[row, col]``.
    connectivity : {8, 4}, keyword-only
        8: pixels touching at a corner are one piece (ndimage's ``structure=np.ones((3, 3))``);
        4: only along an edge (ndimage's default cross).

    Returns
    -------
    labels : (H, W) int32
        0 off the mask, ``1..count`` on it, the pieces numbered in the order of their first
        pixel in a row-by-row scan.
    count : int

    Examples
    --------
    >>> m = np.array([[0, 1, 0, 1], [1, 0, 0, 1]], bool)
    >>> label_pieces(m)[0]
    array([[0, 1, 0, 2],
           [1, 0, 0, 2]], dtype=int32)
    """
    if connectivity not in (8, 4):
        raise ConfigError(f"connectivity: expected 8 or 4, got {connectivity!r}")
    m = np.ascontiguousarray(np.asarray(mask, dtype=bool), dtype=np.uint8)
    # Grana's block-based scan (SAUF for 4-connectivity): the pieces are renumbered below, so
    # the algorithm does not show; on one OpenCV thread it takes 0.4 ms for a 480x270 mask
    # instead of 1 ms (with more threads OpenCV's parallel scan takes about 1 ms of CPU either way)
    count, labels, stats, _ = cv2.connectedComponentsWithStatsWithAlgorithm(m, connectivity, cv2.CV_32S,
                                                                            cv2.CCL_GRANA)
    count -= 1
    if count > 1:  # renumber by first pixel: the top row of each piece, then its first column there
        top = stats[1:, cv2.CC_STAT_TOP]
        first = np.array([np.argmax(labels[top[k]] == k + 1) for k in range(count)])
        rank = np.empty(count + 1, np.int32)
        rank[0] = 0
        rank[1 + np.lexsort((first, top))] = np.arange(1, count + 1, dtype=np.int32)
        labels = rank[labels]
    return labels, count


def largest_piece(mask: np.ndarray, *, fill_holes: bool = True, connectivity: int = 8) -> np.ndarray:
    """The largest connected piece of a mask, its holes filled.

    Parameters
    ----------
    mask : (H, W) array
        ``bool`` or 0/1, indexed ``[row, col]``.
    fill_holes : bool, keyword-only
        Fill the piece's holes (:func:`fill_holes`), after it is chosen: a piece that lies
        in its hole joins it, but does not count towards its size.
    connectivity : {8, 4}, keyword-only
        Pixels that touch at a corner (8) or only at a side (4) are of one piece.

    Returns
    -------
    (H, W) bool
        The piece with the most pixels; of pieces of one size, the one whose first pixel
        comes first row by row from the top left. All ``False`` for an empty mask. A new
        array.

    Raises
    ------
    ConfigError
        ``connectivity`` is neither 8 nor 4.

    Examples
    --------
    >>> m = np.zeros((4, 9), bool)
    >>> m[:, :3] = m[:2, 5:] = True
    >>> m[1, 1] = False
    >>> largest_piece(m).astype(int)
    array([[1, 1, 1, 0, 0, 0, 0, 0, 0],
           [1, 1, 1, 0, 0, 0, 0, 0, 0],
           [1, 1, 1, 0, 0, 0, 0, 0, 0],
           [1, 1, 1, 0, 0, 0, 0, 0, 0]])
    """
    labels, count = label_pieces(mask, connectivity=connectivity)
    if count == 0:
        return np.zeros(labels.shape, bool)
    piece = labels == 1 + int(np.argmax(np.bincount(labels.ravel())[1:]))  # labels count row by row
    return _filled(piece) if fill_holes else piece
