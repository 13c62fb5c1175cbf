"""Extracting one individual from a picture: iterated graph cuts on its padded box, coarse to fine.

Xu et al. section 3 extracts each snapshot interactively with GrabCut (Rother, Kolmogorov
and Blake 2004). Here the cut never sees the whole picture: it runs on the box plus a margin
of context (the background model), first on a copy scaled down to ``coarse_side`` pixels,
then at full resolution. Beyond GrabCut:

- the cut starts several ways on the coarse copy (its colour models from the whole box as
  GrabCut does, or from the part of the box the background explains least; two smoothness
  weights; and GrabCut's own start with OpenCV's settings, its weight per full-resolution
  pixel); the two whose outlines follow the picture's edges best (the highest boundary
  contrast, :func:`~zoopraxis.extract._cuts.cut_scores`) are each refined along their boundary at full resolution and
  then cut again by GrabCut over the whole box at full resolution, its colour models started
  from them, the box's own edge (``box_ring`` pixels) held as background; with
  ``cv2.grabCut``'s own cut of the box at full resolution as a third, the one of the highest
  contrast at full resolution wins (:func:`box_only_cut`): the coarse starts give
  robustness against the background GrabCut takes from a loose box, the full-resolution cut
  the detail (legs, ears) the coarse copy has no pixels for, the held edge keeps the cut
  from running out over ground as pale as the animal to the box's edge;
- strokes edit the box-only result instead of restarting: the models start from it, and a
  single click claims the region around it that the box-only result got wrong, up to the
  picture's edges and only through colours like the click's own
  (:func:`zoopraxis.extract._strokes.claim_clicks`), so one click fixes a blob; a re-cut
  that collapses (less than ``min_fill`` of the box, or half the box-only result) is passed
  over as the box-only starts' collapses are, and the strokes and claims then edit the
  box-only result directly; with ``click_local`` (off: mixed results) the re-cut changes
  the box-only result only in the pieces of its change that touch a stroke or a claim;
- after that cut, each click gets a cut of its own at full resolution in a window around it
  (half-size ``local_reach`` times the click's distance to the box-only boundary, at least
  ``local_min`` = 60 pixels: a click near that boundary still sees the whole limb), with
  colour models of that window only and a lighter smoothness, so thin legs survive; the
  window's border keeps its labels, and the window may only move the boundary the click's
  way (a foreground click adds foreground, a background click removes it): the local cut
  of a click on a leg otherwise took the shadow beside it (DAVIS camel). This is the focus
  refinement of FocalClick (Chen et al. 2022), with graph cuts instead of a network;
- the result keeps every substantial piece (at least ``min_piece`` of the largest piece's
  area: a post, a rope or a trunk in front of the animal cuts it into pieces), fills their
  holes (except those a background stroke marks) and gets a soft alpha edge from a guided
  filter (He, Sun and Tang 2013) steered by the picture; with strokes, a hole is filled
  only where the box-only result had it as foreground (a click that closes a loop of legs
  otherwise takes the ground between them).

The box-only half (everything up to the box-only result) is kept by a
:class:`zoopraxis.extract.BoxCut` in a process-wide cache (:mod:`zoopraxis.extract._boxcut`), so
a stroke on a snapshot already cut pays only the strokes' half; the results are the same,
bit for bit.

The box-only settings (the starts, GrabCut's start, the chooser, ``min_piece``,
``refine_top``, ``full_iterations``, ``box_ring``, ``grabcut_full``) were chosen on four of the eight shared DAVIS sequences
(:data:`TUNED_ON`), every 10th frame from frame 5; ``zoopraxis eval extract`` (every 10th
frame from frame 0) reports the other four apart. The click settings (``click_shrink``,
``click_edges``, ``click_colour``, ``local_*``) were chosen earlier on all eight and are not
held out; the holes rule (:func:`~zoopraxis.extract._cuts.keep_animal`) and ``click_local``
were chosen on :data:`TUNED_ON`, every 10th frame from frame 5, 10 simulated clicks
(``zoopraxis.eval.extract.run_clicks``).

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

from zoopraxis.errors import ConfigError
from zoopraxis.extract._graphcut import ColourModel, Palette, edge_weights, iterate_colour_cut
from zoopraxis.extract._strokes import Polyline


#: The DAVIS sequences of ``../shared/data`` the extraction's settings were chosen on; the
#: other four (blackswan, flamingo, mallard-fly, rhino) are held out and reported apart by
#: ``zoopraxis eval extract``.
TUNED_ON = ("bear", "camel", "elephant", "goat")
#: The version of the extraction algorithm, part of the key of ``out/extract.json`` with the
#: settings: raised when the same :class:`ExtractConfig` makes other masks than before
#: (2: the box-only result cut again at full resolution; 3: holes the strokes' result
#: encloses in the box-only background are left open; 4: the box's edge held as background
#: at full resolution, and cv2.grabCut's own cut of the whole box among those chosen from;
#: 5: not where the box reaches the picture's edge).
EXTRACT_VERSION = 5
#: GrabCut's own settings (``cv2.grabCut``): pairwise weight gamma per full-resolution pixel,
#: colour-model fits and cuts, Gaussians of the foreground and the background models.
GRABCUT_SMOOTHNESS = 50.0
GRABCUT_ITERATIONS = 5
GRABCUT_COMPONENTS = (5, 5)


@dataclass(frozen=True)
class ExtractConfig:
    """Settings of the extraction.

    Attributes
    ----------
    margin : float
        Context around the box given to the cut, as a fraction of the box's size.
    coarse_side : int
        Longer side, in pixels, of the scaled-down crop of the first pass.
    iterations : int
        Colour-model fits and cuts of the box-only pass.
    stroke_iterations : int
        Fits and cuts when strokes edit the box-only result.
    components : (int, int)
        Gaussians of the foreground and the background colour models.
    starts : tuple of (float, float)
        The box-only starts, each ``(leave_out, smoothness)``: the fraction of the box left
        out of the first foreground model (the pixels the background explains best; ``0``
        is GrabCut's own start) and the weight of the contrast-sensitive pairwise term
        (GrabCut's gamma; OpenCV's 50 swallows the ground between legs on our data). Checked
        on :data:`TUNED_ON` (every 10th frame from frame 5, box only, with GrabCut's start
        and :func:`choose_cut`): these four give 0.743; no set of up to four drawn from
        leave-outs 0 and 0.5 and weights 10, 20, 35 (and 25 or 50 per full-resolution pixel)
        beats them by more than 0.003.
    grabcut_start : bool
        Also start as GrabCut does (:data:`GRABCUT_SMOOTHNESS`, :data:`GRABCUT_ITERATIONS`,
        :data:`GRABCUT_COMPONENTS`, the whole box as the first foreground model), so that
        ``cv2.grabCut``'s own result is among those chosen from.
    min_fill : float
        Starts whose result fills less of the box than this are not chosen (unless all do).
    min_piece : float
        Pieces of the result (8-connected) with at least this fraction of the largest piece's
        area are kept, with every piece a foreground stroke touches (:func:`keep_animal`).
        On :data:`TUNED_ON` (every 10th frame from frame 5, box only) 0.1 and 1 (the largest
        piece only, the rule before) both give 0.743, 0.02 gives 0.737.
    click_shrink : float
        A click that corrects the box-only result claims up to this fraction of its
        distance to that result's boundary.
    click_edges : float
        How strongly the picture's edges stop a click's claim.
    click_colour : float
        A click's claim only takes pixels within this colour distance of the click's colour
        (in the colour space of the models, 0-255 a channel; 0: no limit).
    local_reach : float
        Half-size of the window of a click's own cut, as a multiple of the click's distance
        to the box-only boundary (in full-resolution pixels).
    local_min : int
        Least half-size, in full-resolution pixels, of that window. DAVIS step 10, after 3
        clicks / NoC@85: 15 gave 0.845 / 3.65, 25 0.846 / 3.62, 40 0.847 / 3.60, 60 0.850 / 3.48
        (a larger window gives the local colour models more of the leg and of the ground).
    local_iterations : int
        Fits and cuts of a click's own cut (0: no local cuts).
    local_smoothness : float
        Its smoothness weight, as a fraction of the chosen start's.
    click_local : bool
        The strokes' re-cut of the whole box changes the box-only result only in the pieces
        of its change that touch a stroke or a claim (grown by ``band`` at full resolution);
        elsewhere the box-only result stays (:func:`zoopraxis.extract._strokes.touching`).
        IoU after 1 / 3 / 5 clicks and NoC@85, off / on: on :data:`TUNED_ON` (every 10th
        frame from frame 5) 0.807 / 0.856 / 0.871 / 3.88 and 0.810 / 0.855 / 0.869 / 3.62
        (frames where a click lowers the IoU by more than 0.05: 11 and 8 of 32); in
        ``zoopraxis eval extract``'s frames (all eight; box-only cuts memoised by a script,
        which changed 3 of 60 frames from the first click) 0.798 / 0.853 / 0.885 / 3.47 and
        0.801 / 0.858 / 0.879 / 3.48 (23 and 20 of 60), held out 0.811 / 0.867 / 0.894 /
        3.06 and 0.805 / 0.869 / 0.895 / 3.00. Mixed (better after 3 clicks, worse after 5:
        DAVIS elephant and goat), so off.
    refine_iterations : int
        Iterations at full resolution in the boundary band (0: upsample the coarse result).
    band : int
        Half-width, in full-resolution pixels, of the band refined around the boundary.
    refine_top : int
        Box-only coarse cuts (those of the highest contrast) brought to full resolution and
        chosen between there (:func:`box_only_cut`).
    full_iterations : int
        GrabCut's fits and cuts (OpenCV's, in the colour space of the models) over the whole
        box at full resolution, from each of those (0: the band refinement only). On
        :data:`TUNED_ON` (every 10th frame from frame 5, box only): the coarse choice with the
        band refinement 0.743; the choice at full resolution among the five band-refined
        starts 0.749; the best 1, 2 or 5 (by contrast) cut again at full resolution with 2
        iterations and chosen between 0.756, 0.756, 0.761 (a cached experiment that took the
        best by contrast at full resolution; the code takes them by coarse contrast, which
        saves the band refinement of the others; five cost about 1 s more per snapshot than
        two); as implemented with 2: 0.754. The tie between 1 and 2 was broken for 2 (a
        second chance for the chooser); 3 iterations were not tried on these frames.
    box_ring : int
        The box's outer ``box_ring`` pixels are held as background in the full-resolution
        cuts of the box-only pass (:func:`~zoopraxis.extract._cuts.box_ring`; 0: only the
        outside of the box). On :data:`TUNED_ON` (every 10th frame from frame 5, box only,
        from memoised candidates), with ``grabcut_full`` 0 / 5: 0 gave 0.753 / 0.759, 2 gave
        0.765 / 0.770, 4 gave 0.769 / 0.779 (elephant 0.706 -> 0.771, plain ``cv2.grabCut``
        0.741); wider rings were not tried (they eat into an animal in a box drawn tight, and
        the protocol's box, padded by 10%, would reward them). In ``zoopraxis eval extract``
        (every 10th frame from frame 0, all eight) 4 with ``grabcut_full`` 5 gave box only
        0.763 (0.754 before; held out 0.766, 0.761), after 1 / 3 / 5 clicks 0.805 / 0.855 /
        0.883 and NoC@85 3.56 (0.801 / 0.853 / 0.885 / 3.55), ahead of plain ``cv2.grabCut``
        on every sequence (elephant 0.733 / 0.716, rhino 0.755 / 0.735). The sides of the
        box on the picture's edge hold no ring (version 5: an animal the frame cuts keeps
        its pixels there); that changed the five eval frames whose box reaches the edge
        (bear 00030-00050 0.870 / 0.859 / 0.902 -> 0.812 / 0.832 / 0.837, mallard-fly
        00040 and 00050 0.722 / 0.772 -> 0.719 / 0.946): box only 0.764, after 1 / 3 / 5
        clicks 0.804 / 0.855 / 0.883, NoC@85 3.59.
    grabcut_full : int
        ``cv2.grabCut``'s fits and cuts over the whole box at full resolution (OpenCV's
        settings, in the colour space of the models, the box's edge held as with
        ``box_ring``), one more cut the full-resolution chooser takes from (0: none); 5 is
        what ``zoopraxis eval extract`` runs plain GrabCut with.
    colour : {"lab", "rgb"}
        Colour space of the colour models.
    brush : float
        Default stroke radius in pixels.
    feather : int
        Guided-filter radius of the soft alpha edge (0: hard edge).
    """

    margin: float = 0.5
    coarse_side: int = 240
    iterations: int = 3
    stroke_iterations: int = 2
    components: tuple[int, int] = (5, 8)
    starts: tuple[tuple[float, float], ...] = ((0.0, 20.0), (0.5, 20.0), (0.0, 35.0), (0.5, 35.0))
    grabcut_start: bool = True
    min_fill: float = 0.1
    min_piece: float = 0.1
    click_shrink: float = 0.8
    click_edges: float = 3.0
    click_colour: float = 25.0
    local_reach: float = 3.0
    local_min: int = 60
    local_iterations: int = 2
    local_smoothness: float = 0.5
    click_local: bool = False
    refine_iterations: int = 1
    band: int = 4
    refine_top: int = 2
    full_iterations: int = 2
    box_ring: int = 4
    grabcut_full: int = 5
    colour: str = "lab"
    brush: float = 4.0
    feather: int = 3

    def __post_init__(self) -> None:
        if self.colour not in ("lab", "rgb"):
            raise ConfigError(f"colour: expected 'lab' or 'rgb', got {self.colour!r}")
        if (self.margin < 0 or self.coarse_side < 16 or self.iterations < 1 or self.stroke_iterations < 1
                or self.refine_iterations < 0 or self.local_iterations < 0 or self.local_reach < 0
                or self.local_min < 1 or self.local_smoothness < 0 or self.click_colour < 0 or not self.starts
                or self.refine_top < 1 or self.full_iterations < 0
                or self.box_ring < 0 or self.grabcut_full < 0
                or any(len(st) != 2 or not 0 <= st[0] < 1 or st[1] < 0 for st in self.starts)):
            raise ConfigError(
                "extract config: expected margin >= 0, coarse_side >= 16, iterations >= 1, "
                "stroke_iterations >= 1, refine_iterations >= 0, refine_top >= 1, full_iterations >= 0, box_ring >= 0, grabcut_full >= 0, "
                "local_iterations >= 0, local_reach >= 0, "
                "local_min >= 1, local_smoothness >= 0, click_colour >= 0 and starts of (leave_out in [0, 1), "
                "smoothness >= 0)"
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

    Parameters
    ----------
    box : sequence of 4 numbers
        ``(x0, y0, x1, y1)``, inclusive ``(x, y)`` pixel corners (y down), rounded to integers.
    shape : (int, int)
        The picture's ``(rows, cols)``, as ``image.shape[:2]`` (images are indexed ``[row, col]``).
    name : str, keyword-only
        How errors name the box.

    Returns
    -------
    tuple of 4 int
        ``(x0, y0, x1, y1)`` clipped to ``0 <= x <= cols - 1``, ``0 <= y <= rows - 1``.

    Raises
    ------
    ConfigError
        Not four numbers, ``x0 >= x1`` or ``y0 >= y1``, or no pixel of the box in the picture.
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


def click_cuts(img: np.ndarray, mask: np.ndarray, box_only: np.ndarray,
               clicks: Sequence[tuple[tuple[float, float], bool]], fixed_fg: np.ndarray, fixed_bg: np.ndarray,
               *, smoothness: float, components: tuple[int, int], reach: float = 3.0, least: int = 15,
               iterations: int = 2, depths: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Correct ``mask`` with a cut of its own in a window around each click, in order.

    A click at ``(x, y)`` (``True``: foreground) where ``box_only`` has the other label sits
    at depth ``d`` in what the box got wrong; its window is the square of half-size
    ``max(least, reach * d)`` around it (``least`` for a click that agrees with
    ``box_only``). In the window: colour models from its current labels (``components``
    Gaussians), ``iterations`` fits and min-cuts with GrabCut's pairwise weight
    ``smoothness``; ``fixed_fg`` / ``fixed_bg`` and the window's border (inside the picture)
    keep their labels. The window then takes the cut's labels only where they move the
    boundary the click's way: a foreground click only adds foreground, a background click
    only removes it. Windows with fewer than 20 pixels of either label are left as they are.
    ``img`` is ``(H, W, 3)`` (0-255); masks ``bool`` ``(H, W)``; clicks in its grid.
    ``depths``: the Euclidean distance transforms of ``box_only`` and of ``~box_only``, when
    already computed (:class:`zoopraxis.extract.BoxCut` keeps them).
    """
    h, w = mask.shape
    out = mask.copy()
    if depths is None:
        depths = ndimage.distance_transform_edt(box_only), ndimage.distance_transform_edt(~box_only)
    depth_in, depth_out = depths
    for (x, y), want in clicks:
        c = int(round(min(max(x, 0), w - 1)))
        r = int(round(min(max(y, 0), h - 1)))
        d = 0.0 if box_only[r, c] == want else (depth_in[r, c] if box_only[r, c] else depth_out[r, c])
        k = int(max(least, reach * d))
        r0, r1, c0, c1 = max(0, r - k), min(h, r + k + 1), max(0, c - k), min(w, c + k + 1)
        lab = out[r0:r1, c0:c1]
        if lab.sum() < 20 or (~lab).sum() < 20:
            continue
        ring = np.zeros(lab.shape, bool)
        ring[0] |= r0 > 0
        ring[-1] |= r1 < h
        ring[:, 0] |= c0 > 0
        ring[:, -1] |= c1 < w
        hard_fg = fixed_fg[r0:r1, c0:c1] | (ring & lab)
        hard_bg = (fixed_bg[r0:r1, c0:c1] | (ring & ~lab)) & ~hard_fg
        win = img[r0:r1, c0:c1]
        pal = Palette(win)
        fg_model = ColourModel.from_pixels(pal.pixels[lab.ravel()], components[0])
        bg_model = ColourModel.from_pixels(pal.pixels[~lab.ravel()], components[1])
        cut = iterate_colour_cut(pal, edge_weights(win, smoothness), np.ones(lab.shape, bool), hard_fg, hard_bg,
                                 fg_model, bg_model, iterations, 0.0, 0.0).mask
        out[r0:r1, c0:c1] = (cut | lab) if want else (cut & lab)
    return out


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
        radius ``brush`` as certain foreground / background. A dot where the box-only
        result has the other label claims the region around it, up to the picture's edges
        (see :func:`zoopraxis.extract._strokes.claim_clicks`), and every dot then gets a cut
        of its own in a window around it (:func:`click_cuts`).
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

    Notes
    -----
    The box-only state (:class:`zoopraxis.extract.BoxCut`) is computed once per picture
    crop, box and ``config`` and kept in a process-wide LRU (:func:`zoopraxis.extract.box_cut`,
    8 states); a later call with the same three pays only the strokes' phase. The result is
    the same either way.

    References
    ----------
    C. Rother, V. Kolmogorov, A. Blake, "GrabCut: interactive foreground extraction using
    iterated graph cuts", SIGGRAPH 2004. K. He, J. Sun, X. Tang, "Guided image filtering",
    TPAMI 2013. X. Chen, Z. Zhao, Y. Zhang, M. Duan, D. Qi, H. Zhao, "FocalClick: towards
    practical interactive image segmentation", CVPR 2022.
    """
    from zoopraxis.extract._boxcut import box_cut

    return box_cut(rgb, box, config=config, name=name).cut(fg, bg, brush=brush, name=name)


def soft_alpha(rgb8: np.ndarray, mask: np.ndarray, radius: int) -> np.ndarray:
    """Feather a hard mask into an alpha matte that follows the picture's edges.

    A guided filter (``cv2.ximgproc.guidedFilter``) of the mask, guided by the picture,
    clipped to [0, 1]; pixels farther than ``2 * radius`` from the boundary keep their hard
    value. ``radius == 0`` returns the hard mask.

    Parameters
    ----------
    rgb8 : (H, W, 3) uint8
        The guide picture, indexed ``[row, col]``.
    mask : (H, W) bool
        The hard mask, on the grid of ``rgb8``.
    radius : int
        The guided filter's radius in pixels; ``<= 0``: no feathering.

    Returns
    -------
    (H, W) float32
        The alpha matte in [0, 1]; the input mask is left as it is.
    """
    hard = mask.astype(np.float32)
    if radius <= 0:
        return hard
    guide = rgb8.astype(np.float32) / 255.0
    soft = cv2.ximgproc.guidedFilter(guide, hard, radius, 1e-3)
    k = np.ones((4 * radius + 1, 4 * radius + 1), np.uint8)
    near = cv2.dilate(mask.astype(np.uint8), k).astype(bool) & ~cv2.erode(mask.astype(np.uint8), k).astype(bool)
    return np.where(near, np.clip(soft, 0.0, 1.0), hard).astype(np.float32)


def extract_many(rgb, boxes, strokes=None, *, brush=None, names=None,
                 config: ExtractConfig = ExtractConfig()) -> list[Extraction]:
    """:func:`extract` for every box (``strokes`` as from :func:`assign_strokes`).

    Parameters
    ----------
    rgb : (H, W, 3) float32 or uint8
        The picture (RGB), indexed ``[row, col]``.
    boxes : sequence of (x0, y0, x1, y1)
        One box per animal, ``(x, y)`` pixels as in :func:`check_box`.
    strokes : sequence of (fg, bg), optional
        One pair of stroke lists per box (polylines of ``(x, y)`` points); None: no strokes.
    brush : float, keyword-only
        Stroke radius in pixels (default ``config.brush``).
    names : sequence of str, keyword-only
        How errors name each box; None: ``"box 0"``, ``"box 1"``, ...
    config : ExtractConfig, keyword-only
        The settings, the same for every box.

    Returns
    -------
    list of Extraction
        One per box, in order, each in the frame of the whole picture.

    Raises
    ------
    ConfigError, MaskError
        As :func:`extract`, for the first box that fails.
    """
    strokes = strokes or [([], [])] * len(boxes)
    names = names or [f"box {k}" for k in range(len(boxes))]
    return [extract(rgb, b, fg=f, bg=g, brush=brush, config=config, name=n)
            for b, (f, g), n in zip(boxes, strokes, names)]
