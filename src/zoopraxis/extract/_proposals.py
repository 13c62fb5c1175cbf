"""Box proposals for pictures with a simple background (sky, water, a plain wall, a white page).

The background is whatever the picture's border shows: a strip along the four edges is taken
as background, modelled in CIE Lab (a smooth low-order polynomial trend over the picture, so a
sky gradient or uneven lighting is absorbed, plus a few robust Gaussian clusters of what is
left, so a background of two or three materials is modelled too). Every pixel gets its
Mahalanobis distance to the nearest cluster; pixels far from the background, cleaned up
morphologically and grouped into connected components, become one box each. Components that
clearly belong to one animal (a wing tip a few pixels off its body) are merged; specks are
dropped. The boxes are a starting point for :func:`zoopraxis.extract.extract` (GrabCut), which
the user then accepts, corrects or excludes.

This is the classic background-subtraction recipe with the background estimated from the
frame border, the assumption behind border-based saliency (Wei et al., "Geodesic saliency
using background priors", ECCV 2012). It fails, by design, on cluttered pictures whose
border is not representative of the background; :func:`propose_boxes` then gives few or no
boxes, or refuses (an empty list and a logged warning) when most of the picture differs from
its border.

Conventions: pictures are RGB float32 in [0, 1] indexed ``[row, col]``; boxes are
``(x0, y0, x1, y1)`` pixels, ``x`` the column and ``y`` the row, origin at the centre of the
top-left pixel, both corners inside the box (``x0 < x1``, ``y0 < y1``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage
from scipy.stats import chi2
from skimage.filters import apply_hysteresis_threshold, threshold_otsu

from zoopraxis.errors import ConfigError
from zoopraxis.extract._kmeans import kmeans_labels
from zoopraxis.io import mask_box

log = logging.getLogger(__name__)

#: Share of a cluster's border pixels kept when its covariance is estimated robustly.
_TRIM = 0.975



#: The least margin, in pixels, a proposal leaves round what it found: more than the box's
#: edge that the box-only cut holds as background (``ExtractConfig.box_ring``, 4 pixels),
#: so that the edge is ground, not the animal's rim (with 2 pixels, a disc of radius 25
#: proposed on a sky lost its rim: IoU 0.967).
MIN_PAD = 6

@dataclass(frozen=True)
class ProposalConfig:
    """Settings of :func:`propose_boxes`. Lengths are fractions of the picture's diagonal
    (so a setting means the same on a thumbnail and on the original), areas fractions of its
    area.

    Attributes
    ----------
    border : float
        Width of the strip along the edges taken as background, as a fraction of the shorter
        side.
    degree : int
        Degree of the polynomial colour trend fitted over the picture (0: none; 1, a plane,
        absorbs a sky gradient or a lighting ramp; 2 a vignette too, but it is fitted on
        the border only and bends more between the edges).
    clusters : int
        Gaussian clusters of the trend-free border colours (several materials: water and
        reeds, a wall and its shadow).
    min_share : float
        Clusters holding less of the border are ignored: an animal cut by the border must not
        become background.
    min_spread : float
        Floor, in Lab units, on a cluster's standard deviation (a flat white page has none;
        2.3 is one just-noticeable difference).
    blur : float
        Gaussian sigma applied to the picture before modelling (suppresses fine texture:
        ripples, grass, JPEG noise).
    smooth : float
        Gaussian sigma applied to the distance map (an animal is a coherent region, isolated
        outliers of the background are not).
    min_threshold : float
        Lowest foreground threshold, in units of background spread (Mahalanobis distance).
    border_quantile : float
        The threshold is at least this quantile of the border's own distances (adapts it to
        the background's texture).
    low : float
        Hysteresis: pixels above ``low * threshold`` join a component that reaches the
        threshold (keeps faint wing tips and legs attached).
    open_radius : float
        Radius of the morphological opening and closing that clean the foreground.
    merge_gap : float
        Components closer than this are one animal.
    min_area : float
        Smaller proposals are dropped.
    max_border_contact : float
        Components covering more than this share of the picture's outermost pixel ring are
        background the border model missed (the far bank of a river), not animals.
    max_foreground : float
        Above this share of the picture in the foreground, the background is not simple and
        nothing is proposed.
    pad : float
        Margin added around each box, as a fraction of its side (at least :data:`MIN_PAD`
        pixels).
    max_side : int
        Pictures with a longer side are analysed on a scaled-down copy.
    seed : int
        Seed of the k-means initialisation (same picture and seed, same boxes).
    """

    border: float = 0.04
    degree: int = 1
    clusters: int = 5
    min_share: float = 0.03
    min_spread: float = 1.0
    blur: float = 0.004
    smooth: float = 0.004
    min_threshold: float = 3.0
    border_quantile: float = 0.995
    low: float = 0.75
    open_radius: float = 0.002
    merge_gap: float = 0.01
    min_area: float = 0.001
    max_border_contact: float = 0.15
    max_foreground: float = 0.5
    pad: float = 0.02
    max_side: int = 1600
    seed: int = 0

    def __post_init__(self) -> None:
        checks = {
            "border": 0 < self.border < 0.5,
            "degree": isinstance(self.degree, int) and 0 <= self.degree <= 4,
            "clusters": isinstance(self.clusters, int) and 1 <= self.clusters <= 16,
            "min_share": 0 <= self.min_share < 1,
            "min_spread": self.min_spread > 0,
            "blur": self.blur >= 0,
            "smooth": self.smooth >= 0,
            "min_threshold": self.min_threshold > 0,
            "border_quantile": 0 < self.border_quantile <= 1,
            "low": 0 < self.low <= 1,
            "open_radius": self.open_radius >= 0,
            "merge_gap": self.merge_gap >= 0,
            "min_area": 0 <= self.min_area < 1,
            "max_border_contact": 0 < self.max_border_contact <= 1,
            "max_foreground": 0 < self.max_foreground <= 1,
            "pad": self.pad >= 0,
            "max_side": isinstance(self.max_side, int) and self.max_side >= 64,
        }
        bad = [k for k, ok in checks.items() if not ok]
        if bad:
            raise ConfigError(
                f"proposal config: {bad[0]}={getattr(self, bad[0])!r} is out of range "
                "(see ProposalConfig for the allowed values)"
            )


@dataclass(frozen=True)
class Proposal:
    """One proposed animal.

    Attributes
    ----------
    box : tuple of 4 int
        ``(x0, y0, x1, y1)`` around the component plus a margin, clipped to the picture;
        ``x`` is the column, ``y`` the row, both corners inside.
    area : int
        Foreground pixels of the component (in the picture's own resolution).
    contrast : float
        Median distance of the component's pixels to the background, in units of the
        background's spread (higher: a clearer animal).
    """

    box: tuple[int, int, int, int]
    area: int
    contrast: float


def _lab(rgb: np.ndarray) -> np.ndarray:
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ConfigError(f"picture: expected an (H, W, 3) RGB array, got shape {img.shape}")
    if img.dtype == np.uint8:
        img = img.astype(np.float32) / 255.0
    return cv2.cvtColor(np.clip(img, 0.0, 1.0).astype(np.float32), cv2.COLOR_RGB2LAB).astype(np.float64)


def _trend_terms(x: np.ndarray, y: np.ndarray, shape: tuple[int, int], degree: int) -> np.ndarray:
    """Monomials ``u**i * v**j`` (``i + j <= degree``) of the coordinates scaled to [-1, 1].

    ``x`` are columns and ``y`` rows (pixel centres), ``shape = (rows, cols)``.
    """
    rows, cols = shape
    u = 2.0 * x / max(cols - 1, 1) - 1.0
    v = 2.0 * y / max(rows - 1, 1) - 1.0
    return np.stack([u**i * v**j for i in range(degree + 1) for j in range(degree + 1 - i)], axis=-1)


@dataclass(frozen=True)
class BackgroundModel:
    """A picture's background colour, fitted on its border strip, in CIE Lab.

    ``colour(x, y) = trend(x, y) + residual``, the trend a polynomial over the picture and
    the residual drawn from one of a few Gaussian clusters. Use :meth:`from_border`.

    Attributes
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the picture it was fitted on.
    degree : int
        Degree of the trend.
    trend : (T, 3) float64
        Coefficients of the trend's monomials (see ``_trend_terms``) for L, a, b.
    means : (K, 3) float64
        Cluster means of the residual colour.
    precisions : (K, 3, 3) float64
        Inverse covariances of the clusters.
    shares : (K,) float64
        Share of the border pixels in each cluster.
    """

    shape: tuple[int, int]
    degree: int
    trend: np.ndarray
    means: np.ndarray
    precisions: np.ndarray
    shares: np.ndarray

    @classmethod
    def from_border(cls, lab: np.ndarray, config: ProposalConfig = ProposalConfig()) -> "BackgroundModel":
        """Fit the model on the border strip of ``lab``, an ``(H, W, 3)`` Lab picture.

        The trend is fitted by iteratively reweighted least squares (Tukey-like weights, so an
        animal touching the border does not pull it); the clusters are k-means clusters of
        the residual, each with a robust covariance (the ``_TRIM`` share of its points
        closest to its mean, rescaled for consistency, Croux and Haesbroeck 1999) plus
        ``min_spread**2`` on the diagonal.

        Parameters
        ----------
        lab : (H, W, 3) float64
            The picture in CIE Lab (L in [0, 100]), indexed ``[row, col]``; the trend's
            coordinates are pixel centres ``(x, y) = (col, row)`` scaled to [-1, 1].
        config : ProposalConfig
            Uses ``border`` (the strip's width as a share of the shorter side, at least 2
            pixels), ``degree``, ``clusters``, ``min_share``, ``min_spread`` and ``seed``.

        Returns
        -------
        BackgroundModel
            Clusters holding less than ``min_share`` of the border (or under 4 of its
            pixels) are left out. At most 20000 border pixels, drawn with ``seed``, are
            clustered.
        """
        rows, cols = lab.shape[:2]
        b = max(2, int(round(config.border * min(rows, cols))))
        strip = np.zeros((rows, cols), bool)
        strip[:b] = strip[-b:] = True
        strip[:, :b] = strip[:, -b:] = True
        rr, cc = np.nonzero(strip)
        values = lab[rr, cc]
        terms = _trend_terms(cc.astype(np.float64), rr.astype(np.float64), (rows, cols), config.degree)
        weights = np.ones(len(values))
        for _ in range(4):
            coef = np.linalg.lstsq(terms * weights[:, None], values * weights[:, None], rcond=None)[0]
            res = values - terms @ coef
            spread = np.maximum(1.4826 * np.median(np.abs(res - np.median(res, axis=0)), axis=0),
                                config.min_spread)
            z = np.sqrt(((res / spread) ** 2).mean(axis=1))
            weights = np.clip(1.0 - (z / 3.0) ** 2, 0.0, None)
        res = values - terms @ coef
        rng = np.random.default_rng(config.seed)
        sample = res if len(res) <= 20000 else res[rng.choice(len(res), 20000, replace=False)]
        labels = kmeans_labels(sample, config.clusters, seed=config.seed, iterations=25, tolerance=0.0)
        cut = chi2.ppf(_TRIM, 3)
        consistency = _TRIM / chi2.cdf(cut, 5)
        floor = config.min_spread**2 * np.eye(3)
        means, precisions, shares = [], [], []
        for j in range(labels.max() + 1):
            pts = sample[labels == j]
            share = len(pts) / len(sample)
            if share < config.min_share or len(pts) < 4:
                continue
            mu = pts.mean(axis=0)
            cov = np.cov(pts.T) + floor
            for _ in range(2):
                d2 = np.einsum("ij,jk,ik->i", pts - mu, np.linalg.inv(cov), pts - mu)
                kept = pts[d2 <= cut] if (d2 <= cut).sum() >= 4 else pts
                mu = kept.mean(axis=0)
                cov = consistency * np.cov(kept.T) + floor
            means.append(mu)
            precisions.append(np.linalg.inv(cov))
            shares.append(share)
        return cls(shape=(rows, cols), degree=config.degree, trend=coef, means=np.array(means),
                   precisions=np.array(precisions), shares=np.array(shares))

    def distance(self, lab: np.ndarray) -> np.ndarray:
        """``(H, W)`` float64 Mahalanobis distance of each pixel's trend-free colour to the
        nearest cluster (about 1.6 on average for background pixels, far more on an animal).

        Parameters
        ----------
        lab : (H, W, 3) float64
            A picture in CIE Lab, indexed ``[row, col]``, normally the one the model was fitted
            on; the trend is evaluated over its own ``(rows, cols)``.

        Returns
        -------
        (H, W) float64
            The distance of each pixel; ``inf`` everywhere when the model kept no cluster.
        """
        rows, cols = lab.shape[:2]
        yy, xx = np.mgrid[:rows, :cols]
        terms = _trend_terms(xx.ravel().astype(np.float64), yy.ravel().astype(np.float64),
                             (rows, cols), self.degree)
        res = lab.reshape(-1, 3) - terms @ self.trend
        best = np.full(len(res), np.inf)
        for mu, prec in zip(self.means, self.precisions):
            d = res - mu
            best = np.minimum(best, np.einsum("ij,jk,ik->i", d, prec, d))
        return np.sqrt(best).reshape(rows, cols)


def _disk(radius: int) -> np.ndarray:
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))


def propose_boxes(rgb: np.ndarray, *, config: ProposalConfig = ProposalConfig()) -> list[Proposal]:
    """Boxes around the animals of a picture with a simple background.

    Steps: Lab colour, lightly blurred; :class:`BackgroundModel` fitted on the border strip;
    per-pixel distance to it, smoothed; a threshold ``t`` = the largest of Otsu's threshold
    on the distances (separates a clear figure from its ground), the ``border_quantile`` of
    the border's own distances (adapts to a textured background) and ``min_threshold``
    (Otsu alone would split pure noise); hysteresis down to ``low * t``; opening, closing,
    hole filling; components closer than ``merge_gap`` grouped into one animal; groups that
    are specks (``min_area``) or that run along the picture's border (``max_border_contact``)
    dropped; each remaining group's bounding box, padded by ``pad``.

    Conventions: boxes are ``(x0, y0, x1, y1)`` pixels, ``x`` the column, ``y`` the row,
    origin at the centre of the top-left pixel, both corners inside.

    Parameters
    ----------
    rgb : (H, W, 3) float32 in [0, 1] or uint8
        The picture, RGB, indexed ``[row, col]``.
    config : ProposalConfig, keyword-only

    Returns
    -------
    list of Proposal
        Sorted left to right (then top to bottom). Empty when nothing stands out, or when
        more than ``max_foreground`` of the picture does (the background is not simple; a
        warning is logged).

    References
    ----------
    N. Otsu, "A threshold selection method from gray-level histograms", IEEE TSMC 1979.
    Y. Wei, F. Wen, W. Zhu, J. Sun, "Geodesic saliency using background priors", ECCV 2012.
    C. Croux, G. Haesbroeck, "Influence function and efficiency of the minimum covariance
    determinant scatter matrix estimator", J. Multivariate Analysis 1999.
    """
    lab = _lab(rgb)
    full_rows, full_cols = lab.shape[:2]
    scale = min(1.0, config.max_side / max(full_rows, full_cols))
    if scale < 1.0:
        size = (max(1, round(full_cols * scale)), max(1, round(full_rows * scale)))
        lab = cv2.resize(lab, size, interpolation=cv2.INTER_AREA)
    rows, cols = lab.shape[:2]
    if min(rows, cols) < 8:
        raise ConfigError(f"picture: {full_cols}x{full_rows} is too small to propose boxes in")
    diag = float(np.hypot(rows, cols))
    sharp = lab
    if config.blur > 0:
        lab = cv2.GaussianBlur(lab, (0, 0), config.blur * diag)
    model = BackgroundModel.from_border(lab, config)
    dist = model.distance(lab)
    if config.smooth > 0:
        dist = cv2.GaussianBlur(dist, (0, 0), config.smooth * diag)

    b = max(2, int(round(config.border * min(rows, cols))))
    strip = np.zeros((rows, cols), bool)
    strip[:b] = strip[-b:] = True
    strip[:, :b] = strip[:, -b:] = True
    clipped = np.minimum(dist, np.percentile(dist, 99.5))  # a few extreme pixels must not set Otsu's range
    otsu = threshold_otsu(clipped) if clipped.max() > clipped.min() else np.inf
    t = max(otsu, config.min_threshold, float(np.quantile(dist[strip], config.border_quantile)))
    fg = apply_hysteresis_threshold(dist, config.low * t, t)
    r = int(round(config.open_radius * diag))
    if r > 0:
        fg = cv2.morphologyEx(fg.astype(np.uint8), cv2.MORPH_OPEN, _disk(r))
        fg = cv2.morphologyEx(fg, cv2.MORPH_CLOSE, _disk(r))
    fg = ndimage.binary_fill_holes(fg.astype(bool))
    share = float(fg.mean())
    if share > config.max_foreground:
        log.warning("%.0f%% of the picture differs from its border: not a simple background, "
                    "no boxes proposed; draw the boxes by hand", 100 * share)
        return []

    # blur, smoothing and opening shave thin parts (wing tips, legs, tails); the unblurred
    # distance gives them back, so a box holds the whole animal (GrabCut keeps nothing
    # outside its box): pixels above the threshold connected to the foreground, and those
    # above the hysteresis level within 3 * merge_gap of it (a textured background must not
    # leak in through them)
    gap = int(round(config.merge_gap * diag))
    reach = cv2.dilate(fg.astype(np.uint8), _disk(3 * gap)).astype(bool) if gap > 0 else fg
    sharp_dist = model.distance(sharp)
    fine = (sharp_dist > t) | ((sharp_dist > config.low * t) & reach)
    extended = ndimage.binary_propagation(fg, mask=fine | fg)
    grown = cv2.dilate(fg.astype(np.uint8), _disk(gap)).astype(bool) if gap > 0 else fg
    groups, _ = ndimage.label(grown | extended, structure=np.ones((3, 3), bool))
    extent = np.where(extended, groups, 0)
    groups = np.where(fg, groups, 0)
    ring = np.zeros((rows, cols), bool)
    ring[[0, -1], :] = True
    ring[:, [0, -1]] = True
    ring_len = ring.sum()
    proposals = []
    for label, sl in enumerate(ndimage.find_objects(groups), start=1):
        if sl is None:
            continue
        member = groups[sl] == label
        area = int(member.sum())
        if area < config.min_area * rows * cols:
            continue
        if (member & ring[sl]).sum() > config.max_border_contact * ring_len:
            continue
        x0, y0, x1, y1 = mask_box(extent == label)
        # back to the picture's resolution: a working pixel covers [k / scale, (k + 1) / scale)
        fx0, fy0 = int(np.floor(x0 / scale)), int(np.floor(y0 / scale))
        fx1, fy1 = int(np.ceil((x1 + 1) / scale)) - 1, int(np.ceil((y1 + 1) / scale)) - 1
        px = max(MIN_PAD, int(round(config.pad * (fx1 - fx0 + 1))))
        py = max(MIN_PAD, int(round(config.pad * (fy1 - fy0 + 1))))
        box = (max(0, fx0 - px), max(0, fy0 - py), min(full_cols - 1, fx1 + px), min(full_rows - 1, fy1 + py))
        if not (box[0] < box[2] and box[1] < box[3]):
            continue
        proposals.append(Proposal(box=box, area=int(round(area / scale**2)),
                                  contrast=float(np.median(dist[sl][member]))))
    proposals.sort(key=lambda p: (p.box[0], p.box[1]))
    log.debug("threshold %.2f (Otsu %.2f), %d proposals", t, otsu, len(proposals))
    return proposals
