"""Iterated colour-model graph cuts: the GrabCut energy, solved by our own min-cut.

GrabCut (Rother, Kolmogorov and Blake 2004) alternates between fitting Gaussian mixtures to
the foreground and background colours and a min-cut of a Markov random field on the pixel
grid. OpenCV's ``cv2.grabCut`` hides the energy: it cannot take extra per-pixel costs (the
soft pull of a click), report the energy it reached (to choose between starts), or start its
colour models from anything but the labels. This module owns the energy so the extraction
can do all three; the min-cut is Boykov-Kolmogorov max-flow from PyMaxflow.

Conventions: pictures are ``(H, W, 3)`` arrays (Lab or RGB, 0-255) indexed ``[row, col]``;
masks are ``bool`` ``(H, W)``.
"""

from __future__ import annotations

import copy

from dataclasses import dataclass

import cv2
import maxflow
import numpy as np

from zoopraxis.extract._kmeans import kmeans_labels

#: A cost that no cut pays: hard labels.
HARD = 1e9
#: Neighbour offsets ``(d_row, d_col)`` of the 8-connected grid, each pair once.
OFFSETS = ((0, 1), (1, 0), (1, 1), (1, -1))


class ColourModel:
    """A Gaussian mixture of colours with full covariances, fitted by hard EM as in GrabCut.

    Built with :meth:`from_pixels` (a k-means++ start, :func:`kmeans_labels`, seeded so the
    same pixels give the same model); :meth:`refit` re-estimates it from pixels and their
    component labels.
    """

    def __init__(self) -> None:
        self.log_weight = np.zeros(0)
        self.mean = np.zeros((0, 3))
        self.inv_chol = np.zeros((0, 3, 3))
        self.log_det = np.zeros(0)

    @classmethod
    def from_pixels(cls, pixels: np.ndarray, components: int) -> "ColourModel":
        """Fit ``components`` Gaussians (fewer for few pixels) to ``(N, 3)`` colours."""
        model = cls()
        pixels = np.asarray(pixels, np.float64).reshape(-1, 3)
        k = max(1, min(components, len(pixels) // 20))
        if len(pixels) >= 2 * k and k > 1:
            labels = kmeans_labels(pixels, k, seed=0, iterations=10, tolerance=0.5)
        else:
            labels = np.zeros(len(pixels), np.int64)
        model.fit(pixels, labels, k)
        return model

    def fit(self, pixels: np.ndarray, labels: np.ndarray, components: int) -> None:
        """Mean, covariance (plus a unit ridge) and weight of each labelled component.

        Components with fewer than 4 pixels are dropped; with no pixels at all the model is
        left as it was (or, if empty, becomes one broad Gaussian)."""
        w, mu, ic, ld = [], [], [], []
        for j in range(components):
            sel = pixels[labels == j]
            if len(sel) < 4:
                continue
            cov = np.cov(sel.T) + np.eye(3)
            chol = np.linalg.cholesky(cov)
            w.append(len(sel))
            mu.append(sel.mean(axis=0))
            ic.append(np.linalg.inv(chol))
            ld.append(2.0 * np.log(np.diag(chol)).sum())
        if not w:
            if len(self.mean):
                return
            centre = pixels.mean(axis=0) if len(pixels) else np.full(3, 128.0)
            w, mu, ic, ld = [1.0], [centre], [np.eye(3) / 50.0], [6 * np.log(50.0)]
        weight = np.asarray(w, np.float64)
        self.log_weight = np.log(weight / weight.sum())
        self.mean = np.asarray(mu)
        self.inv_chol = np.asarray(ic)
        self.log_det = np.asarray(ld)

    def component_log_likelihood(self, colours: np.ndarray) -> np.ndarray:
        """``(N, K)`` log of weight times density of each component."""
        d = colours[:, None, :] - self.mean[None]
        z = np.einsum("kij,nkj->nki", self.inv_chol, d)
        return self.log_weight - 0.5 * (z * z).sum(-1) - 0.5 * self.log_det - 1.5 * np.log(2 * np.pi)

    def log_likelihood(self, colours: np.ndarray) -> np.ndarray:
        """``(N,)`` log density of the mixture."""
        c = self.component_log_likelihood(colours)
        top = c.max(axis=1)
        return top + np.log(np.exp(c - top[:, None]).sum(axis=1))


class Palette:
    """The pixels of a picture binned to 5 bits a channel (32,768 bins at most, a few
    thousand in practice), so that colour models are evaluated once per bin, not per pixel.

    Each bin stands for the mean colour of its pixels; the binning error (at most 4 levels a
    channel) is far below the spread of GrabCut's Gaussians.
    """

    def __init__(self, pixels: np.ndarray):
        self.pixels = np.asarray(pixels, np.float64).reshape(-1, 3)
        q = self.pixels.astype(np.int64) >> 3
        codes = (q[:, 0] << 10) | (q[:, 1] << 5) | q[:, 2]
        _, self.index = np.unique(codes, return_inverse=True)
        count = np.bincount(self.index).astype(np.float64)
        self.colours = np.stack([np.bincount(self.index, self.pixels[:, k]) for k in range(3)], 1) / count[:, None]

    def cost(self, model: ColourModel) -> np.ndarray:
        """Per-pixel ``-log p(colour | model)``, ``(N,)``."""
        return -model.log_likelihood(self.colours)[self.index]

    def refit(self, model: ColourModel, select: np.ndarray) -> None:
        """One hard-EM step of ``model`` on the selected pixels (``(N,)`` bool)."""
        if not select.any():
            return
        labels = model.component_log_likelihood(self.colours).argmax(axis=1)[self.index[select]]
        model.fit(self.pixels[select], labels, len(model.mean))


def gradient_magnitude(img: np.ndarray) -> np.ndarray:
    """``(H, W)`` colour gradient magnitude of an ``(H, W, 3)`` picture after a 1-pixel
    Gaussian (central differences, summed over the channels in quadrature)."""
    g = cv2.GaussianBlur(np.asarray(img, np.float64), (0, 0), 1.0)
    gy, gx = np.gradient(g, axis=(0, 1))
    return np.sqrt((gx**2 + gy**2).sum(-1))


def edge_weights(img: np.ndarray, smoothness: float) -> dict[tuple[int, int], np.ndarray]:
    """GrabCut's contrast-sensitive pairwise weights on the 8-connected grid.

    ``w(p, q) = smoothness * exp(-beta * |I_p - I_q|^2) / |p - q|`` with ``beta`` the inverse
    of twice the mean squared neighbour difference. Returns, for each offset of
    :data:`OFFSETS`, an ``(H, W)`` array whose ``[r, c]`` is the weight of the edge from
    ``(r, c)`` to ``(r + dr, c + dc)`` (zero where that neighbour is outside the grid).
    """
    im = np.asarray(img, np.float64)
    h, w = im.shape[:2]
    sq = {}
    for dr, dc in OFFSETS:
        d = np.zeros((h, w))
        src_c = slice(0, w - dc) if dc >= 0 else slice(-dc, w)
        dst_c = slice(dc, w) if dc >= 0 else slice(0, w + dc)
        d[: h - dr, src_c] = ((im[: h - dr, src_c] - im[dr:, dst_c]) ** 2).sum(-1)
        valid = np.zeros((h, w), bool)
        valid[: h - dr, src_c] = True
        sq[(dr, dc)] = (d, valid)
    mean_sq = np.mean(np.concatenate([d[v] for d, v in sq.values()])) if h > 1 and w > 1 else 1.0
    beta = 1.0 / (2.0 * mean_sq + 1e-9)
    return {o: smoothness * np.exp(-beta * d) / np.hypot(*o) * v for o, (d, v) in sq.items()}


def _pairs(h: int, w: int, dr: int, dc: int) -> tuple[tuple[slice, slice], tuple[slice, slice]]:
    """Index pairs of the edges of offset ``(dr, dc)`` (``dr >= 0``) on an ``h`` x ``w`` grid:
    the slices of their first and second pixels."""
    src_c = slice(0, w - dc) if dc >= 0 else slice(-dc, w)
    dst_c = slice(dc, w) if dc >= 0 else slice(0, w + dc)
    return (slice(0, h - dr), src_c), (slice(dr, h), dst_c)


def min_cut(weights: dict[tuple[int, int], np.ndarray], cost_fg: np.ndarray,
            cost_bg: np.ndarray) -> tuple[np.ndarray, float]:
    """Exact minimiser of ``sum cost(label) + sum_{cut edges} weight`` on the grid.

    Pixels whose label is forced (a cost of :data:`HARD` or more for one label only: the
    context outside the box, strokes) are left out of the graph: an edge from a free pixel to
    a forced one becomes a cost of the free pixel's other label, so the cut and its energy are
    those of the whole grid. With half the crop outside the box, the graph is a quarter of it.

    Returns the foreground mask and the energy (the max-flow value plus what the forced
    pixels pay).
    """
    h, w = cost_fg.shape
    cf = np.array(cost_fg, np.float64)
    cb = np.array(cost_bg, np.float64)
    to_bg = (cf >= HARD) & (cb < HARD)
    to_fg = (cb >= HARD) & (cf < HARD)
    free = ~(to_bg | to_fg)
    const = float(cb[to_bg].sum() + cf[to_fg].sum())
    n = int(free.sum())
    idx = np.full((h, w), -1, np.int64)
    idx[free] = np.arange(n)
    g = maxflow.Graph[float](n, 4 * n)
    g.add_nodes(n)
    for (dr, dc), wgt in weights.items():
        a, b = _pairs(h, w, dr, dc)
        wab = wgt[a]
        fa, fb = free[a], free[b]
        both = fa & fb & (wab > 0)
        g.add_edges(idx[a][both], idx[b][both], wab[both], wab[both])
        for here, there in ((a, b), (b, a)):  # one end forced: cut when the other differs
            sel = free[here] & to_bg[there]
            cf[here][sel] += wab[sel]
            sel = free[here] & to_fg[there]
            cb[here][sel] += wab[sel]
        const += float(wab[(to_bg[a] & to_fg[b]) | (to_fg[a] & to_bg[b])].sum())
    fg = to_fg.copy()
    if n:
        # a pixel cut from the source (foreground) pays its source capacity: the background cost
        g.add_grid_tedges(idx[free], cb[free], cf[free])
        const += g.maxflow()
        fg[free] = ~g.get_grid_segments(idx[free])
    return fg, float(const)


@dataclass(frozen=True)
class Cut:
    """The result of :func:`colour_cut`.

    Attributes
    ----------
    mask : (H, W) bool
        Foreground of the last cut.
    energy : float
        Its energy (comparable only between runs with the same smoothness on one picture).
    margin : float
        How well the final colour models tell the two sides apart: the mean, over the box,
        of ``log p(c | own side) - log p(c | other side)`` (nats; 0 when nothing was cut).
    """

    mask: np.ndarray
    energy: float
    margin: float


def colour_cut(
    img: np.ndarray,
    inside: np.ndarray,
    fixed_fg: np.ndarray,
    fixed_bg: np.ndarray,
    *,
    smoothness: float,
    iterations: int,
    components: tuple[int, int] = (5, 8),
    init: np.ndarray | None = None,
    init_quantile: float = 0.0,
    extra_fg: np.ndarray | float = 0.0,
    extra_bg: np.ndarray | float = 0.0,
    palette: Palette | None = None,
    weights: dict | None = None,
) -> Cut:
    """GrabCut's alternation of colour models and min-cuts, from one start.

    Parameters
    ----------
    img : (H, W, 3)
        Colours (Lab or RGB, 0-255).
    inside : (H, W) bool
        The box: pixels outside are background.
    fixed_fg, fixed_bg : (H, W) bool
        Hard labels (strokes).
    smoothness : float
        Weight of the pairwise term (:func:`edge_weights`).
    iterations : int
        Model fits and cuts.
    components : (int, int)
        Gaussians of the foreground and background models.
    init : (H, W) bool, optional
        A previous result to start the colour models from (foreground = ``init``).
    init_quantile : float
        Without ``init``: leave out of the first foreground model this fraction of the
        box's pixels, those the background model (fitted outside the box) explains best.
        ``0`` is GrabCut's start (the whole box). A loose box holds much background; this
        keeps its colours out of the animal's model, so they are not carried along.
    extra_fg, extra_bg : (H, W) float or float
        Added costs of labelling a pixel foreground / background (soft user input).
    palette, weights : optional
        ``Palette(img)`` and ``edge_weights(img, smoothness)`` when already computed (they
        are only read).

    Returns
    -------
    Cut
        The last cut's mask, energy and colour margin.
    """
    h, w = inside.shape
    pal = Palette(img) if palette is None else palette
    outside = ~inside | fixed_bg
    if init is not None:
        start = ((init & inside) | fixed_fg) & ~fixed_bg
        bg_model = ColourModel.from_pixels(pal.pixels[~start.ravel()], components[1])
    else:
        start = inside & ~fixed_bg
        bg_model = ColourModel.from_pixels(pal.pixels[outside.ravel()], components[1])
        if init_quantile > 0 and start.any():
            cost = pal.cost(bg_model).reshape(h, w)
            start = start & (cost > np.quantile(cost[start], init_quantile)) | fixed_fg
    fg_model = ColourModel.from_pixels(pal.pixels[start.ravel()], components[0])
    weights = edge_weights(img, smoothness) if weights is None else weights
    return iterate_colour_cut(pal, weights, inside, fixed_fg, fixed_bg, fg_model, bg_model, iterations, extra_fg, extra_bg)


def colour_cuts(img: np.ndarray, inside: np.ndarray, starts, *, iterations: int,
                components: tuple[int, int] = (5, 8)) -> list[Cut]:
    """:func:`colour_cut` from the box alone, once per start ``(init_quantile, smoothness)``:
    the same cuts, with what the starts share (the colour bins, the contrast of the edges,
    the first colour models) computed once."""
    h, w = inside.shape
    pal = Palette(img)
    none = np.zeros((h, w), bool)
    bg_first = ColourModel.from_pixels(pal.pixels[(~inside).ravel()], components[1])
    unit = edge_weights(img, 1.0)
    cost = pal.cost(bg_first).reshape(h, w) if inside.any() else None
    fg_first: dict[float, ColourModel] = {}
    runs = []
    for quantile, smoothness in starts:
        if quantile not in fg_first:
            start = inside
            if quantile > 0 and cost is not None:
                start = inside & (cost > np.quantile(cost[inside], quantile))
            fg_first[quantile] = ColourModel.from_pixels(pal.pixels[start.ravel()], components[0])
        weights = {o: smoothness * wgt for o, wgt in unit.items()}
        runs.append(iterate_colour_cut(pal, weights, inside, none, none, copy.deepcopy(fg_first[quantile]),
                             copy.deepcopy(bg_first), iterations, 0.0, 0.0))
    return runs


def iterate_colour_cut(pal: Palette, weights: dict, inside: np.ndarray, fixed_fg: np.ndarray, fixed_bg: np.ndarray,
             fg_model: ColourModel, bg_model: ColourModel, iterations: int,
             extra_fg: np.ndarray | float, extra_bg: np.ndarray | float) -> Cut:
    """GrabCut's alternation of min-cuts and refits from the first colour models (refitted in
    place). ``weights`` from :func:`edge_weights`; pixels outside ``inside`` or in
    ``fixed_bg`` are background, those in ``fixed_fg`` foreground; ``extra_*`` as for
    :func:`colour_cut`."""
    h, w = inside.shape
    outside = ~inside | fixed_bg
    fg, energy = None, np.inf
    for _ in range(max(1, iterations)):
        cost_fg = pal.cost(fg_model).reshape(h, w) + extra_fg
        cost_bg = pal.cost(bg_model).reshape(h, w) + extra_bg
        cost_fg[outside] = HARD
        cost_bg[outside] = 0.0
        cost_bg[fixed_fg] = HARD
        cost_fg[fixed_fg] = 0.0
        fg, energy = min_cut(weights, cost_fg, cost_bg)
        if not fg.any() or fg.all():
            return Cut(fg, energy, 0.0)
        pal.refit(fg_model, fg.ravel())
        pal.refit(bg_model, ~fg.ravel())
    gain = pal.cost(bg_model) - pal.cost(fg_model)  # log p_fg - log p_bg per pixel
    margin = float(np.where(fg.ravel(), gain, -gain)[inside.ravel()].mean())
    return Cut(fg, energy, margin)
