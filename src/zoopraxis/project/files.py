"""Writing extractions: ``masks/<id>.png`` (1-bit) and ``snapshots/<id>.png`` (RGBA cut-out
with a soft alpha and the animal's own colours in a narrow band along the mask's edge).

Everything is encoded in memory first, then written atomically, so a failure leaves no
half-written file.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from zoopraxis.io import atomic_write_bytes, encode_png, mask_box, to_uint8


def cutout_rgba(rgb: np.ndarray, mask: np.ndarray, *, margin: int = 0) -> np.ndarray:
    """uint8 RGBA cut-out of the animal ``mask`` marks in the picture ``rgb``, cropped to the
    box of the mask and its band (the mask's box grown by the band's outside width, 3 px;
    then by ``margin`` transparent pixels, within the picture).

    The alpha is the edge matte of :func:`zoopraxis.extract.edge_matte`: 1 inside, 0 outside,
    soft only in a narrow band along the mask's boundary; the colours are the picture's
    inside and the estimated foreground colours in the band and beyond it, so the cut-out
    laid over another background carries none of the old one. ``mask`` is not changed.

    Parameters
    ----------
    rgb : (H, W, 3) array
        The picture, float in [0, 1] or uint8, ``[row, col]``.
    mask : (H, W) bool array
        The animal, the picture's size.
    margin : int, keyword-only
        Transparent pixels kept around the crop.

    Returns
    -------
    (h, w, 4) uint8 array
    """
    from zoopraxis.extract import edge_matte

    matte = edge_matte(rgb, mask)
    extent = matte.band | (matte.alpha > 0)  # the mask and its band: the mask's box grown by 3 px
    x0, y0, x1, y1 = mask_box(extent)
    h, w = mask.shape
    sl = (slice(max(0, y0 - margin), min(h, y1 + 1 + margin)), slice(max(0, x0 - margin), min(w, x1 + 1 + margin)))
    return to_uint8(matte.rgba()[sl])


def extraction_files(
    mask_dir: str | os.PathLike, cut_dir: str | os.PathLike, rgb: np.ndarray | dict, results: dict
) -> dict[Path, bytes]:
    """The encoded files of extractions: each one's mask (in the picture's frame) as
    ``mask_dir/<id>.png`` (1-bit, as it is) and its cropped RGBA cut-out with an edge matte
    (:func:`cutout_rgba`) as ``cut_dir/<id>.png``; ``{path: bytes}``, nothing written.

    Parameters
    ----------
    mask_dir, cut_dir : path-like
        Where the masks and the cut-outs go.
    rgb : (H, W, 3) array or dict
        One picture for all results, or a dict of pictures keyed like ``results``.
    results : dict
        ``{id: Extraction}``.

    Returns
    -------
    dict
        ``{path: bytes}``.
    """
    files = {}
    for sid, r in results.items():
        picture = rgb[sid] if isinstance(rgb, dict) else rgb
        files[Path(mask_dir) / f"{sid}.png"] = encode_png(r.mask)
        files[Path(cut_dir) / f"{sid}.png"] = encode_png(cutout_rgba(picture, r.mask))
    return files


def write_extractions(
    mask_dir: str | os.PathLike, cut_dir: str | os.PathLike, rgb: np.ndarray | dict, results: dict
) -> None:
    """Write :func:`extraction_files`, every file encoded before any is written, each atomically.

    Parameters
    ----------
    mask_dir, cut_dir, rgb, results
        As :func:`extraction_files`'.
    """
    for path, data in extraction_files(mask_dir, cut_dir, rgb, results).items():
        atomic_write_bytes(path, data)


def contact_sheet(cutouts: dict, *, cell: int = 240, columns: int = 5, captions: bool = True) -> np.ndarray:
    """uint8 RGB grid of RGBA cut-outs over a grey checkerboard (so alpha shows), in the
    order given: each cut-out cropped to its opaque part (alpha > 0.02, with a 4-pixel
    margin), fitted in a ``cell`` square and, with ``captions``, labelled with its key.

    Parameters
    ----------
    cutouts : dict
        ``{caption: (h, w, 4) uint8}``.
    cell : int, keyword-only
        The side of each square, pixels.
    columns : int, keyword-only
        Squares a row at most.
    captions : bool, keyword-only
        Each cut-out labelled with its key (at most 36 characters).

    Returns
    -------
    (rows, cols, 3) uint8 array
    """
    from zoopraxis.viz import checkerboard

    n = max(1, len(cutouts))
    cols = min(columns, n)
    rows = -(-n // cols)
    caption_h = 16 if captions else 0
    sheet = checkerboard(rows * (cell + caption_h), cols * cell).astype(np.float32)
    for k, rgba in enumerate(cutouts.values()):
        rgba = np.asarray(rgba)
        if (rgba[..., 3] > 5).any():
            x0, y0, x1, y1 = mask_box(rgba[..., 3] > 5)
            rgba = rgba[max(0, y0 - 4) : y1 + 5, max(0, x0 - 4) : x1 + 5]
        im = Image.fromarray(rgba)
        im.thumbnail((cell - 8, cell - 8))
        a = np.asarray(im).astype(np.float32) / 255.0
        r, c = divmod(k, cols)
        y0 = r * (cell + caption_h) + (cell - a.shape[0]) // 2
        x0 = c * cell + (cell - a.shape[1]) // 2
        region = sheet[y0 : y0 + a.shape[0], x0 : x0 + a.shape[1]]
        region[:] = region * (1 - a[..., 3:]) + 255.0 * a[..., :3] * a[..., 3:]
    out = Image.fromarray(np.clip(sheet, 0, 255).astype(np.uint8))
    if captions:
        draw = ImageDraw.Draw(out)
        for k, key in enumerate(cutouts):
            r, c = divmod(k, cols)
            draw.text((c * cell + 4, r * (cell + caption_h) + cell), str(key)[:36], fill=(0, 0, 0))
    return np.asarray(out)
