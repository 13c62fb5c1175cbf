"""The cuts of one box and the choice among them (Xu et al. section 3, GrabCut): the
boundary contrast that scores a cut (:func:`cut_scores`, :func:`choose_cut`), GrabCut at full
resolution over the whole box or in a band along a boundary (:func:`full_cut`,
:func:`band_refine`), the box's edge held as background (:func:`box_ring`), the pieces of
the animal kept (:func:`keep_animal`), and the box-only result they make together
(:func:`box_only_cut`). :func:`zoopraxis.extract.extract` runs them.

Conventions: pictures are ``[row, col]``; masks ``bool`` of their grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.extract._graphcut import Cut, gradient_magnitude

if TYPE_CHECKING:
    from zoopraxis.extract._extract import ExtractConfig


def cut_scores(img: np.ndarray, inside: np.ndarray, runs: Sequence, min_fill: float = 0.1) -> np.ndarray:
    """Boundary contrast of each of several cuts of one picture: the mean colour gradient
    (after a 1-pixel Gaussian) on the mask's boundary over the median gradient of the picture.

    ``runs`` are :class:`Cut` results or ``(H, W)`` bool masks in the grid of ``img``. The
    score takes no weight and compares cuts of any smoothness and any colour models alike
    (energies do not: they depend on the smoothness weight). Cuts filling less than
    ``min_fill`` of ``inside`` (collapses) score ``-inf``.
    """
    mag = gradient_magnitude(img)
    scale = np.median(mag) + 1e-9
    area = max(int(inside.sum()), 1)
    scores = []
    for run in runs:
        m = getattr(run, "mask", run)
        if m.sum() < min_fill * area:
            scores.append(-np.inf)
            continue
        edge = m & ~ndimage.binary_erosion(m, np.ones((3, 3), bool), border_value=0)
        scores.append(mag[edge].mean() / scale)
    return np.asarray(scores, np.float64)


def choose_cut(img: np.ndarray, inside: np.ndarray, runs: Sequence, min_fill: float = 0.1) -> int:
    """Index of the cut, among several of one picture, whose outline follows the picture's
    edges best: the highest :func:`cut_scores`.

    Chosen on DAVIS bear, camel, elephant and goat (:data:`zoopraxis.extract.TUNED_ON`), every 10th frame from
    frame 5, box-only IoU of the cut chosen among ``ExtractConfig.starts`` and GrabCut's own
    start on the coarse grid: contrast 0.743, contrast times colour margin (the rule before)
    0.709, the lowest GrabCut energy with OpenCV's weight 0.734 (even with one weight the
    lower energy picked the worse start on 4 of 8 DAVIS elephant frames). Cuts filling less
    than ``min_fill`` of the box are passed over unless all do; then the largest wins.
    """
    scores = cut_scores(img, inside, runs, min_fill)
    if np.all(scores == -np.inf):
        return int(np.argmax([getattr(r, "mask", r).sum() for r in runs]))
    return int(np.argmax(scores))


def grabcut_labels(img8: np.ndarray, labels: np.ndarray, iterations: int) -> np.ndarray:
    """``cv2.grabCut`` from the labels (``cv2.GC_*``, a copy), seeded so that the same input
    gives the same labels; the labels unchanged when one side is empty."""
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


def keep_animal(fg: np.ndarray, fg_seeds: np.ndarray, bg_seeds: np.ndarray, *, least: float = 1.0,
                fill_within: np.ndarray | None = None) -> np.ndarray:
    """The pieces of the animal: every 8-connected piece of ``fg`` with at least ``least``
    times the area of the largest, and every piece a foreground stroke touches, with their
    holes filled except the holes a background stroke is in and, given ``fill_within``, the
    holes less than half inside it (the strokes' result keeps the background it encloses
    that the box-only result did not take: a foreground click on a camel's hoof closed the
    ground between its legs into a hole, DAVIS camel 00045, IoU 0.89 -> 0.63). On
    :data:`zoopraxis.extract.TUNED_ON` (every 10th frame from frame 5, 10 clicks), IoU after
    1 / 3 / 5 clicks and NoC@85 without / with the rule: 0.806 / 0.854 / 0.870 / 3.97 and
    0.807 / 0.856 / 0.871 / 3.88; in ``zoopraxis eval extract`` 0.801 / 0.853 / 0.884 / 3.56
    and 0.801 / 0.853 / 0.885 / 3.55 (late clicks mend: camel 00040 after 6 clicks 0.64 ->
    0.85); box only unchanged.

    A post, a rope or a trunk in front of an animal cuts it into pieces (DAVIS rhino from
    frame 36: a tree trunk); they all stay. ``least = 1`` keeps the largest piece only."""
    lab, n = ndimage.label(fg, structure=np.ones((3, 3), bool))
    if n == 0:
        return fg
    sizes = np.bincount(lab.ravel())
    sizes[0] = 0
    keep = sizes >= least * sizes.max()
    keep[sizes.argmax()] = True
    keep[np.unique(lab[fg_seeds & fg])] = True
    keep[0] = False
    out = keep[lab]
    holes, nh = ndimage.label(ndimage.binary_fill_holes(out) & ~out)
    if nh:
        marked = np.zeros(nh + 1, bool)
        marked[np.unique(holes[bg_seeds])] = True
        if fill_within is not None:
            inside = np.bincount(holes.ravel(), weights=fill_within.ravel(), minlength=nh + 1)
            marked |= inside < 0.5 * np.bincount(holes.ravel(), minlength=nh + 1)
        marked[0] = True
        out = out | ~marked[holes]
    return out


def to_grid(mask: np.ndarray, shape: tuple[int, int], *, nearest: bool = False) -> np.ndarray:
    """``mask`` resized to ``shape = (rows, cols)`` (bilinear, then above one half; or nearest)."""
    if mask.shape == tuple(shape):
        return mask.copy()
    interp = cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR
    if nearest or shape[0] > mask.shape[0]:
        return cv2.resize(mask.astype(np.uint8), (shape[1], shape[0]), interpolation=interp) > 0
    return cv2.resize(mask.astype(np.float32), (shape[1], shape[0]), interpolation=cv2.INTER_AREA) > 0.5


def band_refine(crop: np.ndarray, fg: np.ndarray, fixed_fg: np.ndarray, fixed_bg: np.ndarray, band: int,
                 iterations: int) -> np.ndarray:
    """GrabCut at full resolution in a band of half-width ``band`` around the boundary of ``fg``
    (inside it foreground, outside it background, the fixed labels kept)."""
    k = np.ones((2 * band + 1, 2 * band + 1), np.uint8)
    inner = cv2.erode(fg.astype(np.uint8), k).astype(bool) & ~fixed_bg
    outer = ~cv2.dilate(fg.astype(np.uint8), k).astype(bool)
    return full_cut(crop, fg, fixed_fg | inner, fixed_bg | outer, iterations)


def full_cut(crop: np.ndarray, fg: np.ndarray, fixed_fg: np.ndarray, fixed_bg: np.ndarray,
              iterations: int) -> np.ndarray:
    """GrabCut over the whole of ``crop`` from the labels ``fg`` (its colour models from them),
    the fixed labels kept."""
    lab = np.where(fg, cv2.GC_PR_FGD, cv2.GC_PR_BGD).astype(np.uint8)
    lab[fixed_bg] = cv2.GC_BGD
    lab[fixed_fg] = cv2.GC_FGD
    lab = grabcut_labels(crop, lab, iterations)
    return (lab == cv2.GC_FGD) | (lab == cv2.GC_PR_FGD)


def box_ring(outside: np.ndarray, width: int) -> np.ndarray:
    """The pixels of the box within ``width`` pixels of its drawn edges (the box is
    ``~outside``; ``width <= 0``: none), as a mask of the grid of ``outside``.

    Only the edges that have ``outside`` beyond them count: where the box reaches the
    border of the grid (the crop stops at the picture's edge), the animal may go on past
    the picture, and that side is no edge a user drew round it."""
    box = ~outside
    if width <= 0:
        return np.zeros(box.shape, bool)
    return box & ~ndimage.binary_erosion(box, iterations=width, border_value=1)


def box_only_cut(crop: np.ndarray, small: np.ndarray, inside: np.ndarray, outside: np.ndarray, runs: Sequence[Cut],
              config: "ExtractConfig") -> tuple[int, np.ndarray]:
    """The box-only result: the start it came from and its full-resolution mask.

    The ``config.refine_top`` coarse cuts of the highest boundary contrast (:func:`cut_scores`
    on the coarse grid ``small``) are each brought to the full-resolution ``crop``: refined in
    a band around their boundary, then cut again by GrabCut over the whole box
    (``config.full_iterations`` fits and cuts, its colour models from that result) with the
    box's own edge (its outer ``config.box_ring`` pixels, :func:`box_ring`) held as
    background, and rid of specks (:func:`keep_animal`). With ``config.grabcut_full``,
    ``cv2.grabCut`` over the whole box at full resolution (that many fits and cuts, OpenCV's
    settings, the same edge held) is one more of them. The one of the highest contrast at full
    resolution wins. ``inside`` is the box on the coarse grid, ``outside`` its complement on
    the full one. The start returned is the index in ``runs`` of the coarse cut the winner
    came from; for ``cv2.grabCut``'s cut, GrabCut's own start (the last of ``runs`` when
    ``config.grabcut_start``, else the first chosen). Where every one of them fills less than
    ``config.min_fill`` of the box (a box drawn tight, its edge the animal's colour: the
    colour then joins the background model), they are cut again with only the outside of the
    box held.

    The box's edge is background because a box is drawn around the animal (GrabCut's
    premise): the cuts otherwise run out to it over ground as pale as the animal (the sand
    behind an elephant's legs, DAVIS elephant); held there, the ground's colour joins the
    background model.
    """
    none = np.zeros(outside.shape, bool)
    coarse = cut_scores(small, inside, runs, config.min_fill)
    if np.all(coarse == -np.inf):
        top = [int(np.argmax([r.mask.sum() for r in runs]))]
    else:
        top = [int(k) for k in np.argsort(-coarse, kind="stable")[: config.refine_top] if coarse[k] > -np.inf]
    starts = list(top) + ([len(runs) - 1 if config.grabcut_start else top[0]] if config.grabcut_full else [])
    least = config.min_fill * (~outside).sum()
    refined = []  # each chosen coarse cut at full resolution, refined along its boundary
    for k in top:
        fg = to_grid(runs[k].mask, outside.shape) & ~outside
        if config.refine_iterations and fg.shape != runs[k].mask.shape and fg.any():
            fg = band_refine(crop, fg, none, outside, config.band, config.refine_iterations)
        refined.append(fg)
    for held in (outside | box_ring(outside, config.box_ring), outside):
        full = []
        for fg in refined:
            if config.full_iterations and fg.any():
                fg = full_cut(crop, fg, none, held, config.full_iterations)
            full.append(keep_animal(fg, none, none, least=config.min_piece))
        if config.grabcut_full:
            fg = full_cut(crop, ~held, none, held, config.grabcut_full)
            full.append(keep_animal(fg, none, none, least=config.min_piece))
        if not config.box_ring or any(m.sum() >= least for m in full):
            break  # else a box drawn tight: its edge is the animal's colour, and every cut collapsed
    best = choose_cut(crop, ~outside, full, config.min_fill) if len(full) > 1 else 0
    return starts[best], full[best]
