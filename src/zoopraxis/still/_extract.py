"""Extracting one individual from a picture: GrabCut on its padded box, coarse to fine.

Xu et al. section 3 extracts each snapshot interactively with GrabCut (Rother, Kolmogorov
and Blake 2004). Here GrabCut never sees the whole picture: it runs on the box plus a margin
of context (the background model), first on a copy scaled down to ``coarse_side`` pixels,
then once more at full resolution in a band around the coarse boundary. Strokes are hard
labels; the result keeps the component that holds the animal, fills its holes, and gets a
soft alpha edge from a guided filter (He, Sun and Tang 2013) steered by the picture.

Conventions: pictures are RGB float32 in [0, 1], indexed ``[row, col]``; boxes and strokes
are ``(x, y)`` pixels (origin at the centre of the top-left pixel); a box is
``(x0, y0, x1, y1)``, both corners inside the object's frame, ``x0 < x1``, ``y0 < y1``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.errors import ConfigError, MaskError

Polyline = Sequence[tuple[float, float]]


@dataclass(frozen=True)
class ExtractConfig:
    """Settings of the extraction.

    Attributes
    ----------
    margin : float
        Context around the box given to GrabCut, as a fraction of the box's size.
    coarse_side : int
        Longer side, in pixels, of the scaled-down crop of the first pass.
    iterations : int
        GrabCut iterations of the coarse pass.
    refine_iterations : int
        Iterations at full resolution in the boundary band (0: upsample the coarse result).
    band : int
        Half-width, in full-resolution pixels, of the band refined around the boundary.
    colour : {"lab", "rgb"}
        Colour space of GrabCut's colour models.
    brush : float
        Default stroke radius in pixels.
    feather : int
        Guided-filter radius of the soft alpha edge (0: hard edge).
    """

    margin: float = 0.5
    coarse_side: int = 400
    iterations: int = 5
    refine_iterations: int = 1
    band: int = 4
    colour: str = "lab"
    brush: float = 4.0
    feather: int = 3

    def __post_init__(self) -> None:
        if self.colour not in ("lab", "rgb"):
            raise ConfigError(f"colour: expected 'lab' or 'rgb', got {self.colour!r}")
        if self.margin < 0 or self.coarse_side < 16 or self.iterations < 1 or self.refine_iterations < 0:
            raise ConfigError(
                "extract config: expected margin >= 0, coarse_side >= 16, iterations >= 1, "
                "refine_iterations >= 0"
            )


@dataclass(frozen=True)
class Extraction:
    """One extracted individual, in the frame of the whole picture.

    Attributes
    ----------
    mask : (H, W) bool
    alpha : (H, W) float32
        Soft opacity in [0, 1]; ``alpha > 0.5`` is ``mask`` up to the feathered edge.
    box : tuple of 4 int
        The box used, clipped to the picture.
    """

    mask: np.ndarray
    alpha: np.ndarray
    box: tuple[int, int, int, int]


def check_box(box, shape: tuple[int, int], *, name: str = "box") -> tuple[int, int, int, int]:
    """Validate a box ``(x0, y0, x1, y1)`` against a picture of ``shape = (rows, cols)``.

    Returns it as integers. Raises :class:`ConfigError` for a box outside the picture or of
    zero area.
    """
    try:
        x0, y0, x1, y1 = (int(round(float(v))) for v in box)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected four numbers x0,y0,x1,y1, got {box!r}") from None
    h, w = shape
    if not (x0 < x1 and y0 < y1):
        raise ConfigError(f"{name}: has zero area ({x0},{y0},{x1},{y1}); expected x0 < x1 and y0 < y1")
    if x1 < 0 or y1 < 0 or x0 > w - 1 or y0 > h - 1:
        raise ConfigError(f"{name}: ({x0},{y0},{x1},{y1}) lies outside the {w}x{h} picture")
    return max(0, x0), max(0, y0), min(w - 1, x1), min(h - 1, y1)


def _paint(labels: np.ndarray, strokes, value: int, radius: float, offset, scale: float) -> None:
    r = max(1, int(round(radius * scale)))
    for line in strokes:
        pts = (np.asarray(line, dtype=np.float64).reshape(-1, 2) - offset) * scale
        pts = np.round(pts).astype(np.int32)
        if len(pts) == 1:
            cv2.circle(labels, tuple(int(v) for v in pts[0]), r, value, -1)
        else:
            cv2.polylines(labels, [pts.reshape(-1, 1, 2)], False, value, thickness=2 * r + 1)


def _grabcut(img8: np.ndarray, labels: np.ndarray, iterations: int) -> np.ndarray:
    bgd = np.zeros((1, 65), np.float64)
    fgd = np.zeros((1, 65), np.float64)
    lab = labels.copy()
    if not ((lab == cv2.GC_FGD) | (lab == cv2.GC_PR_FGD)).any():
        return lab
    if not ((lab == cv2.GC_BGD) | (lab == cv2.GC_PR_BGD)).any():
        return lab
    cv2.setRNGSeed(0)  # GrabCut seeds its colour models by k-means: same input, same mask
    cv2.grabCut(img8, lab, None, bgd, fgd, iterations, cv2.GC_INIT_WITH_MASK)
    return lab


def _keep_animal(fg: np.ndarray, fg_seeds: np.ndarray, bg_seeds: np.ndarray) -> np.ndarray:
    """The largest component and every component a foreground stroke touches; holes filled
    unless a background stroke is in them."""
    lab, n = ndimage.label(fg, structure=np.ones((3, 3), bool))
    if n == 0:
        return fg
    sizes = np.bincount(lab.ravel())
    sizes[0] = 0
    keep = np.zeros(n + 1, bool)
    keep[sizes.argmax()] = True
    keep[np.unique(lab[fg_seeds & fg])] = True
    keep[0] = False
    out = keep[lab]
    filled = ndimage.binary_fill_holes(out)
    return filled & ~bg_seeds | out


def extract(
    rgb: np.ndarray,
    box,
    *,
    fg: Sequence[Polyline] = (),
    bg: Sequence[Polyline] = (),
    brush: float | None = None,
    config: ExtractConfig = ExtractConfig(),
    name: str = "snapshot",
) -> Extraction:
    """Cut one animal out of ``rgb`` inside ``box``, honouring strokes.

    Parameters
    ----------
    rgb : (H, W, 3) float32 or uint8
        The picture (RGB).
    box : (x0, y0, x1, y1)
        Around the animal; everything outside it is background.
    fg, bg : sequence of polylines, keyword-only
        Strokes, each a sequence of ``(x, y)`` points (one point is a dot), painted with
        radius ``brush`` as certain foreground / background.
    brush : float, keyword-only
        Stroke radius in pixels (default ``config.brush``).
    name : str, keyword-only
        How errors name the snapshot.

    Raises
    ------
    ConfigError
        A box outside the picture or of zero area, a stroke outside its box.
    MaskError
        Nothing was extracted.

    References
    ----------
    C. Rother, V. Kolmogorov, A. Blake, "GrabCut: interactive foreground extraction using
    iterated graph cuts", SIGGRAPH 2004. K. He, J. Sun, X. Tang, "Guided image filtering",
    TPAMI 2013.
    """
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ConfigError(f"{name}: expected an (H, W, 3) RGB picture, got shape {img.shape}")
    if img.dtype != np.uint8:
        img = np.clip(np.round(img * 255.0), 0, 255).astype(np.uint8)
    h, w = img.shape[:2]
    x0, y0, x1, y1 = check_box(box, (h, w), name=f"{name}: box")
    brush = config.brush if brush is None else float(brush)
    for kind, strokes in (("fg", fg), ("bg", bg)):
        for line in strokes:
            pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
            if ((pts[:, 0] < x0) | (pts[:, 0] > x1) | (pts[:, 1] < y0) | (pts[:, 1] > y1)).any():
                raise ConfigError(f"{name}: a {kind} stroke leaves the box ({x0},{y0},{x1},{y1})")
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    cx0 = max(0, int(x0 - config.margin * bw))
    cy0 = max(0, int(y0 - config.margin * bh))
    cx1 = min(w, int(x1 + config.margin * bw) + 1)
    cy1 = min(h, int(y1 + config.margin * bh) + 1)
    crop = img[cy0:cy1, cx0:cx1]
    crop = cv2.cvtColor(crop, cv2.COLOR_RGB2LAB) if config.colour == "lab" else crop
    ch, cw = crop.shape[:2]
    offset = np.array([cx0, cy0], dtype=np.float64)

    def seeds(scale: float, shape) -> np.ndarray:
        lab = np.full(shape, cv2.GC_BGD, np.uint8)
        rx0, ry0 = int(round((x0 - cx0) * scale)), int(round((y0 - cy0) * scale))
        rx1, ry1 = int(round((x1 - cx0) * scale)), int(round((y1 - cy0) * scale))
        lab[ry0 : ry1 + 1, rx0 : rx1 + 1] = cv2.GC_PR_FGD
        _paint(lab, bg, cv2.GC_BGD, brush, offset, scale)
        _paint(lab, fg, cv2.GC_FGD, brush, offset, scale)
        return lab

    scale = min(1.0, config.coarse_side / max(ch, cw))
    small = crop if scale == 1.0 else cv2.resize(crop, (max(1, round(cw * scale)), max(1, round(ch * scale))),
                                                  interpolation=cv2.INTER_AREA)
    coarse = _grabcut(small, seeds(scale, small.shape[:2]), config.iterations)
    coarse_fg = ((coarse == cv2.GC_FGD) | (coarse == cv2.GC_PR_FGD)).astype(np.uint8)
    if scale != 1.0 and not coarse_fg.any():
        # GrabCut can collapse to all background on a small copy: retry at full resolution
        scale, small = 1.0, crop
        coarse = _grabcut(small, seeds(1.0, small.shape[:2]), config.iterations)
        coarse_fg = ((coarse == cv2.GC_FGD) | (coarse == cv2.GC_PR_FGD)).astype(np.uint8)
    fg_full = cv2.resize(coarse_fg, (cw, ch), interpolation=cv2.INTER_LINEAR) > 0 if scale != 1.0 \
        else coarse_fg.astype(bool)
    full_seeds = seeds(1.0, (ch, cw))
    fixed_fg = full_seeds == cv2.GC_FGD
    fixed_bg = full_seeds == cv2.GC_BGD
    if config.refine_iterations and scale != 1.0:
        k = np.ones((2 * config.band + 1, 2 * config.band + 1), np.uint8)
        inner = cv2.erode(fg_full.astype(np.uint8), k).astype(bool)
        outer = ~cv2.dilate(fg_full.astype(np.uint8), k).astype(bool)
        lab = np.where(fg_full, cv2.GC_PR_FGD, cv2.GC_PR_BGD).astype(np.uint8)
        lab[inner] = cv2.GC_FGD
        lab[outer] = cv2.GC_BGD
        lab[fixed_bg] = cv2.GC_BGD
        lab[fixed_fg] = cv2.GC_FGD
        lab = _grabcut(crop, lab, config.refine_iterations)
        fg_full = (lab == cv2.GC_FGD) | (lab == cv2.GC_PR_FGD)
    fg_full = (fg_full | fixed_fg) & ~fixed_bg
    bg_strokes = np.zeros((ch, cw), np.uint8)
    _paint(bg_strokes, bg, 1, brush, offset, 1.0)
    fg_full = _keep_animal(fg_full, fixed_fg, bg_strokes.astype(bool))
    if not fg_full.any():
        raise MaskError(f"{name}: the extraction is empty; add a foreground stroke on the animal")
    mask = np.zeros((h, w), bool)
    mask[cy0:cy1, cx0:cx1] = fg_full
    alpha = np.zeros((h, w), np.float32)
    alpha[cy0:cy1, cx0:cx1] = soft_alpha(img[cy0:cy1, cx0:cx1], fg_full, config.feather)
    return Extraction(mask=mask, alpha=alpha, box=(x0, y0, x1, y1))


def soft_alpha(rgb8: np.ndarray, mask: np.ndarray, radius: int) -> np.ndarray:
    """Feather a hard mask into an alpha matte that follows the picture's edges.

    A guided filter (``cv2.ximgproc.guidedFilter``) of the mask, guided by the picture,
    clipped to [0, 1]; pixels farther than ``2 * radius`` from the boundary keep their hard
    value. ``radius == 0`` returns the hard mask.
    """
    hard = mask.astype(np.float32)
    if radius <= 0:
        return hard
    guide = rgb8.astype(np.float32) / 255.0
    soft = cv2.ximgproc.guidedFilter(guide, hard, radius, 1e-3)
    k = np.ones((4 * radius + 1, 4 * radius + 1), np.uint8)
    near = cv2.dilate(mask.astype(np.uint8), k).astype(bool) & ~cv2.erode(mask.astype(np.uint8), k).astype(bool)
    return np.where(near, np.clip(soft, 0.0, 1.0), hard).astype(np.float32)


def assign_strokes(boxes, fg=(), bg=()) -> list[tuple[list, list]]:
    """Give each stroke to the box it lies in (the smallest, when boxes overlap).

    Returns ``[(fg_strokes, bg_strokes)]`` per box. Conventions: ``(x, y)`` pixels.

    Raises
    ------
    ConfigError
        A stroke that lies in no box.
    """
    out = [([], []) for _ in boxes]
    for kind, strokes in ((0, fg), (1, bg)):
        for line in strokes:
            pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
            holders = [
                k for k, (x0, y0, x1, y1) in enumerate(boxes)
                if ((pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)).all()
            ]
            if not holders:
                raise ConfigError(
                    f"{'fg' if kind == 0 else 'bg'} stroke {pts.tolist()}: lies in no box; a stroke "
                    "must lie inside the box of the animal it corrects"
                )
            k = min(holders, key=lambda i: (boxes[i][2] - boxes[i][0]) * (boxes[i][3] - boxes[i][1]))
            out[k][kind].append([tuple(p) for p in pts])
    return out


def extract_many(rgb, boxes, strokes=None, *, brush=None, names=None,
                 config: ExtractConfig = ExtractConfig()) -> list[Extraction]:
    """:func:`extract` for every box (``strokes`` as from :func:`assign_strokes`)."""
    strokes = strokes or [([], [])] * len(boxes)
    names = names or [f"box {k}" for k in range(len(boxes))]
    return [extract(rgb, b, fg=f, bg=g, brush=brush, config=config, name=n)
            for b, (f, g), n in zip(boxes, strokes, names)]
