"""Pictures of consistency refinement: a before/after sheet and the morphology trajectories
(as the paper's Fig. 9).

Conventions: pictures are RGBA ``uint8`` indexed ``[row, col]``; points ``(x, y)`` pixels of
the refinement canvas.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import cv2
import numpy as np
from PIL import Image, ImageDraw

from zoopraxis.refine import Refined
from zoopraxis.viz._checkerboard import checkerboard


def _over(rgba: np.ndarray, background: np.ndarray) -> np.ndarray:
    a = rgba[..., 3:].astype(np.float32) / 255.0
    return rgba[..., :3].astype(np.float32) * a + background * (1 - a)


def pose_only(crops: Sequence[np.ndarray], refined: Refined) -> list[np.ndarray]:
    """Each cut-out on the refinement canvas by its pose map alone (before the morphology
    and appearance steps).

    Parameters
    ----------
    crops : sequence of (h, w, 4) uint8
        The cut-outs, RGBA indexed ``[row, col]``, in the order of ``refined.ids``.
    refined : Refined
        The refinement; its ``placements`` map each cut-out's ``(x, y)`` onto the canvas.

    Returns
    -------
    list of (H, W, 4) uint8
        Canvas-size pictures.
    """
    h, w = refined.pictures[0].shape[:2]
    return [cv2.warpAffine(c, p, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            for c, p in zip(crops, refined.placements)]


def as_found(crops: Sequence[np.ndarray], refined: Refined) -> list[np.ndarray]:
    """Each cut-out at its own size, shifted onto the canvas so that its centre lands where
    its refined version's is: the snapshots as the picture has them, side by side.

    Parameters
    ----------
    crops : sequence of (h, w, 4) uint8
        The cut-outs, RGBA indexed ``[row, col]``, in the order of ``refined.ids``.
    refined : Refined
        The refinement whose placements give the centres.

    Returns
    -------
    list of (H, W, 4) uint8
        Canvas-size pictures.
    """
    h, w = refined.pictures[0].shape[:2]
    out = []
    for crop, placed in zip(crops, refined.placements):
        hc, wc = crop.shape[:2]
        centre = placed[:, :2] @ np.array([(wc - 1) / 2, (hc - 1) / 2]) + placed[:, 2]
        shift = np.array([[1.0, 0.0, centre[0] - (wc - 1) / 2], [0.0, 1.0, centre[1] - (hc - 1) / 2]])
        out.append(cv2.warpAffine(crop, shift, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                                  borderValue=0))
    return out


def _caption(sid: str, width: int = 26) -> str:
    """An id cut to ``width`` characters from the left, so the distinguishing end stays."""
    return sid if len(sid) <= width else "..." + sid[-(width - 3):]


def refine_sheet(rows: dict[str, Sequence[np.ndarray]], ids: Sequence[str], *, cell: int = 180,
                 columns: int = 10) -> np.ndarray:
    """RGB ``uint8`` sheet: one band per entry of ``rows`` (label to canvas-size pictures),
    the snapshots side by side in path order at one common scale, over a checkerboard.

    Parameters
    ----------
    rows : dict of str to sequence of (H, W, 4) uint8
        Label of each band to its RGBA pictures (all of one size), one per id.
    ids : sequence of str
        The snapshots' captions, in order.
    cell : int, keyword-only
        Side of each picture's square cell, pixels.
    columns : int, keyword-only
        Cells per line; more snapshots wrap onto further lines of the band.

    Returns
    -------
    (rows, cols, 3) uint8
        RGB indexed ``[row, col]``.
    """
    h, w = next(iter(rows.values()))[0].shape[:2]
    scale = (cell - 8) / max(h, w)
    th, tw = max(1, int(round(h * scale))), max(1, int(round(w * scale)))
    n = len(ids)
    cols = min(columns, n)
    bands = -(-n // cols)
    label_w, caption_h = 64, 14
    band_h = cell + caption_h
    sheet = np.full((len(rows) * bands * band_h, label_w + cols * cell, 3), 255.0)
    for r, pictures in enumerate(rows.values()):
        for k, pic in enumerate(pictures):
            b, c = divmod(k, cols)
            y0 = (r * bands + b) * band_h + caption_h + (cell - th) // 2
            x0 = label_w + c * cell + (cell - tw) // 2
            small = cv2.resize(pic, (tw, th), interpolation=cv2.INTER_AREA)
            sheet[y0 : y0 + th, x0 : x0 + tw] = _over(small, checkerboard(th, tw))
    out = Image.fromarray(sheet.astype(np.uint8))
    draw = ImageDraw.Draw(out)
    for r, label in enumerate(rows):
        for b in range(bands):
            draw.text((4, (r * bands + b) * band_h + caption_h + cell // 2), label, fill=(0, 0, 0))
        for k, sid in enumerate(ids):
            b, c = divmod(k, cols)
            draw.text((label_w + c * cell + 4, (r * bands + b) * band_h), _caption(str(sid), cell // 7), fill=(0, 0, 0))
    return np.asarray(out)


def trajectory_png(before: Sequence[np.ndarray], refined: Refined, *, n_points: int = 16, dpi: int = 110) -> bytes:
    """PNG of two panels: (a) the pose-normalised snapshots superimposed with the
    trajectories of ``n_points`` outline points over the sequence, (b) the refined snapshots
    with the regressed trajectories (Xu et al. Fig. 9).

    Parameters
    ----------
    before : sequence of (H, W, 4) uint8
        The pose-normalised snapshots (:func:`pose_only`), RGBA indexed ``[row, col]``.
    refined : Refined
        The refinement; its tracks and points are ``(x, y)`` canvas pixels.
    n_points : int, keyword-only
        Trajectories drawn, spread evenly over the outline.
    dpi : int, keyword-only
        Resolution of the PNG.

    Returns
    -------
    bytes
        An RGB(A) PNG.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h, w = refined.pictures[0].shape[:2]
    n = refined.path  # the trajectories run along the motion path; branches are left out
    pick = np.linspace(0, refined.tracks.shape[1], n_points, endpoint=False).astype(int)
    fig, axes = plt.subplots(1, 2, figsize=(2 * 5.0, 5.0 * h / w + 0.6), dpi=dpi)
    panels = ((axes[0], before[:n], refined.tracks[:n], "(a) pose only: trajectories as matched"),
              (axes[1], refined.pictures[:n], refined.points[:n],
               f"(b) refined: B-spline, m = {refined.regression.control_points}"))
    for ax, pictures, tracks, title in panels:
        ghost = np.mean([_over(p, np.full((h, w, 3), 255.0)) for p in pictures], axis=0)
        ax.imshow(ghost.astype(np.uint8))
        for j in pick:
            ax.plot(tracks[:, j, 0], tracks[:, j, 1], "-", color="#1f4fd1", lw=1.2)
            ax.plot(tracks[:, j, 0], tracks[:, j, 1], ".", color="#1f4fd1", ms=3)
        ref = tracks[refined.reference]
        ax.plot(ref[refined.stable, 0], ref[refined.stable, 1], "o", mfc="none", mec="#e07000", ms=4)
        ax.set_title(title, fontsize=10)
        ax.set_xlim(0, w - 1)
        ax.set_ylim(h - 1, 0)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{n} snapshots on the path, reference {refined.ids[refined.reference]}; "
                 f"orange: stable points ({refined.stable_from})", fontsize=9)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()
