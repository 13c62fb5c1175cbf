"""Edge mattes of cut-outs: a soft alpha in a narrow band along a mask's boundary, and the
animal's own colours there.

A binary mask cuts an animal out with the old background in its edge pixels: a pixel the
boundary crosses is partly animal and partly background, and a cut-out laid over another
background carries a line of the old one (a light outline of a white page on a green field).
:func:`edge_matte` turns the mask into a trimap (definite foreground: the mask eroded by
``inside`` pixels; definite background: outside the mask dilated by ``outside`` pixels; the
band between unknown), solves closed-form alpha matting (Levin, Lischinski and Weiss 2008) for
the band only, and estimates the foreground colours with the multilevel method of Germer et
al. (2020), both from ``pymatting``. The work is done on tiles of the mask's bounding box
that hold band pixels, so its cost follows the outline's length, not the picture's size.

Conventions: pictures are RGB float in [0, 1] indexed ``[row, col]``; masks are ``bool``
``[row, col]``, the picture's size.

References
----------
A. Levin, D. Lischinski and Y. Weiss, "A closed-form solution to natural image matting",
IEEE TPAMI 30(2), 2008 (Eq. 12, the matting Laplacian; the trimap as hard constraints).
T. Germer, T. Uelwer, S. Conrad and S. Harmeling, "Fast multi-level foreground estimation",
ICPR 2020.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import scipy.sparse.linalg

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io import mask_box

#: Side of the tiles the band is solved on, and the context each tile sees beyond its core.
TILE, HALO = 160, 8


@dataclass(frozen=True)
class Matte:
    """A soft edge for a binary mask.

    Attributes
    ----------
    alpha : (H, W) float32
        Opacity in [0, 1]: 1 on the mask eroded by ``inside`` pixels, 0 outside it dilated
        by ``outside`` pixels, soft only in the band between.
    foreground : (H, W, 3) float32
        The animal's colours, RGB in [0, 1]: the picture's own where alpha is 1, estimated
        in the band and carried on beyond it (so a resampling that is not premultiplied
        does not bleed the old background in).
    band : (H, W) bool
        The unknown band of the trimap.
    """

    alpha: np.ndarray
    foreground: np.ndarray
    band: np.ndarray

    def rgba(self) -> np.ndarray:
        """``(H, W, 4)`` float32: the foreground colours and the alpha (straight, not
        premultiplied)."""
        return np.dstack([self.foreground, self.alpha]).astype(np.float32)


def trimap(mask: np.ndarray, *, inside: int = 4, outside: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """``(known_fg, known_bg)`` bool ``[row, col]`` of a mask: the mask eroded by ``inside``
    pixels (a disc), plus the middle line of parts too thin to keep an eroded core (so a
    thin leg stays anchored to opaque); and the outside of the mask dilated by ``outside``
    pixels.

    Parameters
    ----------
    mask : (H, W) array_like of bool
        The hard mask, indexed ``[row, col]``.
    inside : int, keyword-only
        Depth in pixels (Euclidean distance to the outside) a pixel must exceed to be known
        foreground; ``0``: the whole mask, without the middle lines.
    outside : int, keyword-only
        Distance in pixels from the mask a pixel must exceed to be known background.

    Returns
    -------
    known_fg, known_bg : (H, W) bool
        Disjoint; ``known_fg`` lies inside the mask, ``known_bg`` outside it (the whole
        picture for an empty mask). The unknown band is the rest. The input is not changed.
    """
    m = np.asarray(mask, bool)
    u8 = m.astype(np.uint8)
    inner = cv2.distanceTransform(np.pad(u8, 1), cv2.DIST_L2, 5)[1:-1, 1:-1]
    fg = inner > inside
    if inside > 0:
        # the ridge of the distance: pixels at least as deep as their 8 neighbours
        ridge = (inner >= cv2.dilate(inner, np.ones((3, 3), np.uint8))) & (inner > 1.0)
        fg |= ridge
    outer = cv2.distanceTransform(1 - u8, cv2.DIST_L2, 5) if m.any() else np.full(m.shape, np.inf, np.float32)
    bg = outer > outside
    return fg & m, bg & ~m


def _solve_alpha(img: np.ndarray, fg: np.ndarray, bg: np.ndarray, epsilon: float) -> np.ndarray:
    """Closed-form alpha of one tile with the known pixels as hard constraints: the matting
    Laplacian restricted to the unknown pixels, ``L_uu a_u = -L_uk a_k`` (Levin et al. Eq. 12
    with lambda to infinity)."""
    from pymatting import cf_laplacian

    h, w = fg.shape
    known = fg | bg
    alpha = fg.astype(np.float64)
    unknown = np.flatnonzero(~known.ravel())
    if unknown.size == 0:
        return alpha
    lap = cf_laplacian(np.ascontiguousarray(img, np.float64), epsilon=epsilon, radius=1, is_known=known).tocsr()
    kn = np.flatnonzero(known.ravel())
    rows = lap[unknown]
    a_uu = rows[:, unknown].tocsc()
    b = -(rows[:, kn] @ alpha.ravel()[kn])
    # a pixel no window reaches (a lone unknown pixel at the tile's edge) keeps the mask
    diag = a_uu.diagonal()
    free = diag > 1e-12
    sol = np.zeros(unknown.size)
    if free.any():
        idx = np.flatnonzero(free)
        sol[idx] = scipy.sparse.linalg.spsolve(a_uu[idx][:, idx].tocsc(), b[idx])
    flat = alpha.ravel()
    flat[unknown] = sol
    return np.clip(flat.reshape(h, w), 0.0, 1.0)


def _unit(img: np.ndarray) -> np.ndarray:
    """float64 in [0, 1] of a uint8 (0-255) or float picture."""
    return img.astype(np.float64) / 255.0 if img.dtype == np.uint8 else np.clip(img.astype(np.float64), 0.0, 1.0)


def edge_matte(rgb: np.ndarray, mask: np.ndarray, *, inside: int = 4, outside: int = 3,
               epsilon: float = 1e-5) -> Matte:
    """A soft alpha in a narrow band along ``mask``'s boundary and the foreground colours.

    Parameters
    ----------
    rgb : (H, W, 3) float or uint8
        The picture (uint8 is read as 0-255).
    mask : (H, W) bool
        The animal; it is not changed (the matte is a separate result).
    inside, outside : int, keyword-only
        Widths in pixels of the unknown band inside and outside the mask's boundary (parts
        thinner than ``2 * inside`` keep their middle line opaque). A photograph blurs an
        edge over a few pixels and a mask drawn at a threshold sits in that blur, so the band
        reaches farther in: on the 13 shipped gallop photographs with their masks, ring minus
        interior (the issue 12 figure) is 0.049 with ``inside=3``, 0.009 with 4, -0.018 with 5.
    epsilon : float, keyword-only
        Regularisation of the matting Laplacian (larger: smoother alpha).

    Returns
    -------
    Matte
        Alpha 1 on the definite foreground, 0 on the definite background, soft only in the
        band; the picture's colours where alpha is 1 and estimated foreground colours
        elsewhere.

    Raises
    ------
    MaskError
        An empty mask.
    ConfigError
        A mask of another size than the picture, or negative band widths.
    """
    img = np.asarray(rgb)
    m = np.asarray(mask, bool)
    if img.ndim != 3 or img.shape[2] != 3 or m.shape != img.shape[:2]:
        raise ConfigError(f"edge_matte: expected an (H, W, 3) picture and an (H, W) mask, got {img.shape} "
                          f"and {m.shape}")
    if inside < 0 or outside < 0:
        raise ConfigError(f"edge_matte: band widths must be >= 0, got inside={inside}, outside={outside}")
    if not m.any():
        raise MaskError("edge_matte: the mask is empty")
    x0, y0, x1, y1 = mask_box(m)
    pad = outside + HALO + 2
    r0, r1 = max(0, y0 - pad), min(m.shape[0], y1 + 1 + pad)
    c0, c1 = max(0, x0 - pad), min(m.shape[1], x1 + 1 + pad)
    a, f, b = _matte_crop(_unit(img[r0:r1, c0:c1]), m[r0:r1, c0:c1], inside, outside, epsilon)
    alpha = np.zeros(m.shape, np.float32)
    foreground = _unit(img).astype(np.float32)
    band = np.zeros(m.shape, bool)
    alpha[r0:r1, c0:c1], foreground[r0:r1, c0:c1], band[r0:r1, c0:c1] = a, f, b
    return Matte(alpha=alpha, foreground=foreground, band=band)


def _matte_crop(img: np.ndarray, m: np.ndarray, inside: int, outside: int, epsilon: float):
    """:func:`edge_matte` on a crop that holds the mask and its band with a margin."""
    from pymatting import estimate_foreground_ml

    h, w = m.shape
    fg, bg = trimap(m, inside=inside, outside=outside)
    band = ~(fg | bg)
    alpha = fg.astype(np.float64)
    colours = img.copy()
    if band.any():
        x0, y0, x1, y1 = mask_box(band)
        x1, y1 = x1 + 1, y1 + 1  # half-open, for the tiles' ranges and slices
        for ty in range(y0, y1, TILE):
            for tx in range(x0, x1, TILE):
                cy0, cy1, cx0, cx1 = ty, min(ty + TILE, y1), tx, min(tx + TILE, x1)
                if not band[cy0:cy1, cx0:cx1].any():
                    continue
                sy0, sy1 = max(0, cy0 - HALO), min(h, cy1 + HALO)
                sx0, sx1 = max(0, cx0 - HALO), min(w, cx1 + HALO)
                tile = img[sy0:sy1, sx0:sx1]
                a = _solve_alpha(tile, fg[sy0:sy1, sx0:sx1], bg[sy0:sy1, sx0:sx1], epsilon)
                f = estimate_foreground_ml(tile, a)
                core = (slice(cy0 - sy0, cy1 - sy0), slice(cx0 - sx0, cx1 - sx0))
                alpha[cy0:cy1, cx0:cx1] = a[core]
                colours[cy0:cy1, cx0:cx1] = f[core]
        alpha = np.where(band, alpha, fg)
    # beyond the band, outside the mask: the nearest band or animal colour carried on
    outside_px = ~(fg | band)
    if outside_px.any():
        src = (~outside_px).astype(np.uint8)
        _, labels = cv2.distanceTransformWithLabels(1 - src, cv2.DIST_L2, 5, labelType=cv2.DIST_LABEL_PIXEL)
        ys, xs = np.nonzero(src)
        lut = np.zeros((labels.max() + 1, 3))
        lut[labels[ys, xs]] = colours[ys, xs]
        colours[outside_px] = lut[labels[outside_px]]
    colours[fg] = img[fg]
    return alpha.astype(np.float32), np.clip(colours, 0, 1).astype(np.float32), band
