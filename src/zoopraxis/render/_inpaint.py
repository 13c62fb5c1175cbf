"""Filling the holes the extracted animals leave in the background: exemplar-based inpainting.

Criminisi, Perez and Toyama (2004) fill a hole from its boundary inwards, one square patch at a
time: the boundary pixel of highest priority ``P = C * D`` (confidence times data term) goes
first, its patch is completed by copying the best-matching patch of the known picture (least
sum of squared differences over the patch's known pixels), and the copied pixels inherit the
patch's confidence. The data term favours boundary pixels that a strong edge (an isophote)
runs into, so straight edges are continued through the hole before flat regions are filled.

What makes it fast here:

- a pyramid, coarse to fine: the search over every patch of the picture (the paper's global
  search, an exact masked SSD that stops a candidate once it exceeds the best so far) runs
  only on a small copy of the picture (``coarse_pixels``); each finer level runs the same
  fill-front algorithm with its own priorities but searches only small windows (``search``
  pixels) around the sources the coarser level chose, scaled up, and around the sources of
  the neighbours already filled at this level (coherence), and judges a candidate over the
  patch's known pixels and, at a quarter of the weight, over its unknown ones against the
  coarser level's fill (so that a coherent source cannot carry an edge where the coarser
  level put none);
- the whole fill-front loop of a level (priorities, heap, searches, copies) is one numba
  kernel (:mod:`zoopraxis.render._inpaint_kernels`): for the bench's 1000x700 picture with
  a 13% hole 0.63 s of CPU instead of 3.3 s for the former Python loop with
  ``cv2.matchTemplate`` (same run, 2026-12-18, a loaded machine), with the same offsets
  before the coarse fill was added to the guided search;
- source patches come only from pixels known in the input (never from pixels filled
  before; optionally only from a ``source`` region), so every filled pixel is a copy of one
  input pixel: the result is exact in the input's dtype and the pixels outside the hole
  are never touched;
- after a fill only the priorities of the boundary pixels near it are recomputed, in an
  indexed heap (each pixel queued once, its entry updated in place).

OpenCV's Telea (fast marching, :func:`cv2.inpaint`) and the frequency-selective
reconstruction of ``cv2.xphoto.inpaint`` (FSR) are offered as quick fallbacks: they smear
colours into the hole instead of continuing texture.

Conventions: pictures are RGB float32 or float64 in [0, 1], shape ``(H, W, 3)``, indexed
``[row, col]``; the hole is an ``(H, W)`` bool mask, True where the picture must be filled.
Offsets are ``(d_row, d_col)`` from a filled pixel to the input pixel it copies.
"""

from __future__ import annotations

import logging

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.render import _inpaint_kernels as _k

log = logging.getLogger(__name__)

#: The methods :func:`inpaint` offers.
METHODS = ("exemplar", "telea", "fsr", "fsr_best")

_LUMA = np.array([0.299, 0.587, 0.114], np.float32)
#: Squared difference per known value within which a coherent source ties with the best one.
_TIE = 1e-4
#: Weight of the guide's own fill in a guided search (per squared difference over a patch's
#: unknown pixels, beside 1 over its known ones): without it a finer level can carry a
#: coherent source (perfect on the pixels it already filled) into pixels where the coarser
#: level put something else, e.g. the hills' edge 30 px down into the demo's meadow.
_PRIOR_WEIGHT = 0.25


def inpaint(rgb: np.ndarray, hole: np.ndarray, *, method: str = "exemplar", source: np.ndarray | None = None,
            patch: int = 9, search: int = 2, coarse_pixels: int = 50_000, radius: float = 3.0) -> np.ndarray:
    """Fill the hole of a picture.

    Parameters
    ----------
    rgb : (H, W, 3) float32 or float64 array
        The picture, RGB in [0, 1]. Values inside the hole are ignored (they may be anything,
        NaN included).
    hole : (H, W) bool array
        True where the picture must be filled (the animals, dilated a little so that no
        fringe of fur is copied around).
    method : {"exemplar", "telea", "fsr", "fsr_best"}
        ``"exemplar"``: Criminisi et al. (2004), continues texture and straight edges.
        ``"telea"``: OpenCV's fast marching (Telea 2004), per channel in float32 (0-255).
        ``"fsr"`` / ``"fsr_best"``: ``cv2.xphoto.inpaint`` with ``INPAINT_FSR_FAST`` /
        ``INPAINT_FSR_BEST`` (Seiler and Kaup; Genser et al.), computed on 8-bit BGR.
    source : (H, W) bool array, optional
        ``"exemplar"``: the pixels that may be copied into the hole (the paper's source
        region); default everything outside the hole. Leave out the animals that stay in
        the picture, or their fur is copied into the grass. Pixels outside ``source`` are
        still matched against where they border the hole.
    patch : int
        Side of the square patches of ``"exemplar"``, odd, at least 3 (the paper: 9).
    search : int
        ``"exemplar"``: half-width in pixels of the windows searched at the finer pyramid
        levels, around the sources the coarser level chose.
    coarse_pixels : int
        ``"exemplar"``: the picture is halved (its shorter side not below ``4 * patch``)
        until it has at most this many pixels; that level searches every patch of the
        picture, the finer ones only around the sources it chose. ``0``, or at least the
        picture's size: one level, the paper's own global search at full size (slow: 3.5 s
        of CPU for 400x300 with its middle half missing, against 0.66 s on the pyramid; 36 s
        and 1.4 s with the former search). Besides
        speed, the coarse level sees structure larger than a patch: a checkerboard of
        16 px squares comes back whole on the pyramid, not with one 9x9 level.
    radius : float
        ``"telea"``: the neighbourhood radius in pixels.

    Returns
    -------
    (H, W, 3) array
        A new picture of the input's dtype: equal to ``rgb`` outside the hole (exactly), the
        hole filled. An empty hole gives an unchanged copy: nothing to fill is not an error
        (every animal of a picture may be excluded).

    Raises
    ------
    ConfigError
        ``rgb`` not an ``(H, W, 3)`` float picture with finite values outside the hole, an
        unknown ``method``, a ``patch`` that is even or below 3, a negative ``search``.
    MaskError
        ``hole`` or ``source`` not a bool mask of shape ``(H, W)``; a hole covering the whole
        picture (nothing to copy from); for ``"exemplar"``, no ``patch`` x ``patch`` square of
        known ``source`` pixels anywhere (use a smaller patch, a smaller hole or
        ``method="telea"``).

    Conventions
    -----------
    Images are indexed ``[row, col]``; the hole is True where unknown. The exemplar method's
    priority is ``P = C * (D + 0.001)``: ``C`` the mean confidence over the patch (the
    patch's pixels inside the picture), ``D`` the largest ``|isophote . normal|`` over the
    patch's known pixels whose four neighbours are known (central differences of the luma;
    the normal from a Sobel of the unknown mask). Sources are patches whose every pixel is
    known in the input.

    References
    ----------
    A. Criminisi, P. Perez and K. Toyama, "Region filling and object removal by
    exemplar-based image inpainting", IEEE Trans. Image Processing 13(9), 2004, Eq. 1-2 and
    Table 1. A. Telea, "An image inpainting technique based on the fast marching method",
    J. Graphics Tools 9(1), 2004.

    Examples
    --------
    >>> import numpy as np
    >>> rgb = np.zeros((40, 40, 3), np.float32)
    >>> rgb[:, ::4] = 1.0                               # vertical stripes
    >>> hole = np.zeros((40, 40), bool)
    >>> hole[15:25, 15:25] = True
    >>> out = inpaint(rgb, hole, patch=7)
    >>> bool(np.array_equal(out, rgb))                  # the stripes continue through the hole
    True
    """
    img = _check_rgb(rgb)
    hole = _check_hole(hole, img.shape[:2])
    if source is not None:
        source = _check_hole(source, img.shape[:2], name="source", meaning="True = may be copied")
    if method not in METHODS:
        raise ConfigError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if not isinstance(patch, (int, np.integer)) or patch < 3 or patch % 2 == 0:
        raise ConfigError(f"patch: expected an odd integer >= 3, got {patch!r}")
    if not isinstance(search, (int, np.integer)) or search < 0:
        raise ConfigError(f"search: expected an integer >= 0, got {search!r}")
    if radius <= 0:
        raise ConfigError(f"radius: expected a positive number of pixels, got {radius!r}")
    if not np.isfinite(img[~hole]).all():
        raise ConfigError("rgb: has NaN or infinite values outside the hole; expected a finite picture in [0, 1]")
    out = img.copy()
    if not hole.any():
        return out
    if hole.all():
        raise MaskError("hole: covers the whole picture, so there is nothing to fill it from; "
                        "expected some known pixels")
    if method == "exemplar":
        d_row, d_col = exemplar_offsets(img, hole, source=source, patch=int(patch), search=int(search),
                                        coarse_pixels=int(coarse_pixels))
        rr, cc = np.nonzero(hole)
        out[rr, cc] = img[rr + d_row[rr, cc], cc + d_col[rr, cc]]
        return out
    if method == "telea":
        mask8 = hole.astype(np.uint8)
        # float32 on the 0-255 scale: on [0, 1] OpenCV's Telea overshoots to -1 and 2
        src = (np.where(hole[..., None], 0, img) * 255).astype(np.float32)
        filled = np.dstack([cv2.inpaint(np.ascontiguousarray(src[..., c]), mask8, float(radius), cv2.INPAINT_TELEA)
                            for c in range(3)]) / 255.0
    else:
        kind = cv2.xphoto.INPAINT_FSR_FAST if method == "fsr" else cv2.xphoto.INPAINT_FSR_BEST
        src = np.where(hole[..., None], 0, img)
        bgr8 = np.ascontiguousarray(np.clip(np.round(src[..., ::-1] * 255), 0, 255).astype(np.uint8))
        dst = np.zeros_like(bgr8)
        cv2.xphoto.inpaint(bgr8, (~hole).astype(np.uint8), dst, kind)  # mask: non-zero = valid
        filled = dst[..., ::-1].astype(np.float32) / 255.0
    out[hole] = filled[hole]
    return out


def exemplar_offsets(rgb: np.ndarray, hole: np.ndarray, *, source: np.ndarray | None = None, patch: int = 9,
                     search: int = 2, coarse_pixels: int = 50_000) -> tuple[np.ndarray, np.ndarray]:
    """Where each hole pixel copies from: the exemplar fill of :func:`inpaint` as offsets.

    Parameters are those of :func:`inpaint` (``rgb`` float, values in the hole ignored,
    ``hole`` a non-empty bool mask that leaves known pixels; not validated here).

    Returns
    -------
    d_row, d_col : (H, W) int32 arrays
        For a hole pixel ``(r, c)``, the input pixel ``(r + d_row, c + d_col)`` it copies,
        always outside the hole and inside ``source``; zero outside the hole.

    Raises
    ------
    MaskError
        No ``patch`` x ``patch`` square of known ``source`` pixels in the picture.
    """
    img = np.where(hole[..., None], 0.0, rgb).astype(np.float32)
    copyable = ~hole if source is None else source & ~hole
    levels = [(img, hole, copyable)]
    min_side = 4 * patch
    while coarse_pixels > 0 and levels[-1][1].size > coarse_pixels and min(levels[-1][1].shape) >= 2 * min_side:
        im, ho, co = levels[-1]
        h2, w2 = (ho.shape[0] + 1) // 2, (ho.shape[1] + 1) // 2
        im2 = cv2.pyrDown(im, dstsize=(w2, h2))
        ho2, co2 = _halve_any(ho, h2, w2), ~_halve_any(~co, h2, w2)
        if ho2.all() or not _sources(co2, patch).any():
            break
        levels.append((im2, ho2, co2))
    guide, filled = None, None
    for k, (im, ho, co) in enumerate(reversed(levels)):
        prior = None
        if guide is not None:
            d_row, d_col = guide
            up = np.s_[: ho.shape[0], : ho.shape[1]]
            guide = (2 * np.repeat(np.repeat(d_row, 2, 0), 2, 1)[up], 2 * np.repeat(np.repeat(d_col, 2, 0), 2, 1)[up])
            prior = _guide_fill(im, ho, guide, filled)
        log.debug("exemplar level %d of %d: %dx%d, %d hole pixels", k + 1, len(levels), ho.shape[1], ho.shape[0],
                  int(ho.sum()))
        level = _Level(im, ho, co, patch)
        guide = level.fill(guide, search, prior, _PRIOR_WEIGHT)
        filled = level.img[level.inner]
    return guide


def _guide_fill(img: np.ndarray, hole: np.ndarray, guide: tuple[np.ndarray, np.ndarray],
                coarse: np.ndarray) -> np.ndarray:
    """What the coarser level's fill looks like at this level: each hole pixel the pixel its
    scaled-up offset points at, where that one is known here, else the coarse fill enlarged
    (``cv2.pyrUp``); ``img`` outside the hole. ``[row, col]``, (H, W, 3) float32."""
    H, W = hole.shape
    out = cv2.pyrUp(coarse, dstsize=(2 * coarse.shape[1], 2 * coarse.shape[0]))[:H, :W]
    out[~hole] = img[~hole]
    rr, cc = np.nonzero(hole)
    sr, sc = rr + guide[0][rr, cc], cc + guide[1][rr, cc]
    ok = (sr >= 0) & (sr < H) & (sc >= 0) & (sc < W)
    rr, cc, sr, sc = rr[ok], cc[ok], sr[ok], sc[ok]
    ok = ~hole[sr, sc]
    out[rr[ok], cc[ok]] = img[sr[ok], sc[ok]]
    return out


def _check_rgb(rgb) -> np.ndarray:
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype not in (np.float32, np.float64):
        raise ConfigError(f"rgb: expected an (H, W, 3) float32 or float64 RGB picture in [0, 1], got "
                          f"shape {img.shape} of {img.dtype}")
    return img


def _check_hole(hole, shape: tuple[int, int], *, name: str = "hole", meaning: str = "True = to fill") -> np.ndarray:
    m = np.asarray(hole)
    if m.dtype != bool:
        raise MaskError(f"{name}: expected a bool mask ({meaning}), got {m.dtype}; convert it with mask != 0")
    if m.shape != tuple(shape):
        raise MaskError(f"{name}: expected shape {tuple(shape)} (the picture's rows, cols), got {m.shape}")
    return m


def _halve_any(mask: np.ndarray, h2: int, w2: int) -> np.ndarray:
    """The mask at the next pyramid level: a coarse pixel is set where any of its 2x2 block is,
    and one pixel around (pyrDown's 5x5 kernel spreads each pixel that far)."""
    block = np.zeros((2 * h2, 2 * w2), bool)
    block[: mask.shape[0], : mask.shape[1]] = mask
    half = block.reshape(h2, 2, w2, 2).any(axis=(1, 3))
    return cv2.dilate(half.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)


def _sources(known: np.ndarray, patch: int) -> np.ndarray:
    """Centres of the patches that lie inside the picture with every pixel known."""
    k = cv2.erode(known.astype(np.uint8), np.ones((patch, patch), np.uint8), borderType=cv2.BORDER_CONSTANT,
                  borderValue=0)
    return k.astype(bool)


class _Level:
    """The fill-front state of one pyramid level, on arrays padded by ``patch // 2 + 2``.

    Flat indices address the padded arrays; a patch is ``centre + self.off``.
    """

    def __init__(self, img: np.ndarray, hole: np.ndarray, copyable: np.ndarray, patch: int):
        h = patch // 2
        self.h = h
        self.pad = pad = h + 2
        self.shape = hole.shape
        H, W = hole.shape
        self.Wp = Wp = W + 2 * pad
        inner = np.s_[pad: pad + H, pad: pad + W]
        self.inner = inner
        self.img = np.zeros((H + 2 * pad, Wp, 3), np.float32)
        self.img[inner] = img
        self.inside = np.zeros(self.img.shape[:2], bool)
        self.inside[inner] = True
        self.unknown = np.zeros_like(self.inside)
        self.unknown[inner] = hole
        self.known = self.inside & ~self.unknown
        self.src_ok = np.zeros_like(self.inside)
        self.src_ok[inner] = _sources(copyable, patch)
        if not self.src_ok.any():
            raise MaskError(f"hole: leaves no {patch}x{patch} square of known source pixels to copy from; "
                            "use a smaller patch, a smaller hole, a larger source or method='telea'")
        self.grey = self.img @ _LUMA
        self.conf = self.known.astype(np.float32)
        self.gx = np.zeros_like(self.grey)
        self.gy = np.zeros_like(self.grey)
        dr, dc = np.mgrid[-h: h + 1, -h: h + 1]
        self.off = (dr * Wp + dc).ravel().astype(np.int64)
        self.patch = patch
        self.d_row = np.zeros(self.inside.shape, np.int32)
        self.d_col = np.zeros(self.inside.shape, np.int32)
        self.flat_off = np.zeros(self.inside.size, np.int64)
        self.here = np.zeros_like(self.inside)  # filled at this level (its offsets are coherent guesses)
        self.cur_conf = np.zeros(self.inside.size, np.float32)
        n = int(hole.sum())  # each unknown pixel is queued at most once (its entry updated in place)
        self.heap = (np.zeros(n, np.float64), np.zeros(n, np.int64), np.zeros(n, np.int64),
                     np.full(self.inside.size, -1, np.int64))
        self.state = np.zeros(4, np.int64)
        _k.gradients(self.grey.ravel(), self.known.ravel(), self.gx.ravel(), self.gy.ravel(), Wp, pad, pad + H, pad,
                     pad + W)

    # --- the fill ---------------------------------------------------------------------------
    def fill(self, guide: tuple[np.ndarray, np.ndarray] | None, search: int,
             prior: np.ndarray | None = None, weight: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Fill the level's hole; ``guide`` holds (d_row, d_col) at this level's size or None
        (then every source patch is searched), ``prior`` an (H, W, 3) picture the unknown
        pixels of a candidate are compared with (times ``weight``), or None. Returns
        (d_row, d_col) at this level's size."""
        pad, H, W, Wp = self.pad, *self.shape, self.Wp
        goff = np.zeros(0, np.int64)
        if guide is not None:
            goff = np.zeros(self.inside.shape, np.int64)
            goff[self.inner] = guide[0].astype(np.int64) * Wp + guide[1]
            goff = goff.ravel()
        pri = np.zeros((0, 3), np.float32)
        if prior is not None and guide is not None:
            pri = np.zeros(self.img.shape, np.float32)
            pri[self.inner] = prior
            pri = pri.reshape(-1, 3)
        wr, wc = np.mgrid[-search: search + 1, -search: search + 1]
        near = np.argsort((wr ** 2 + wc ** 2).ravel(), kind="stable")
        window = (wr * Wp + wc).ravel()[near].astype(np.int64)
        img, grey, conf = self.img.reshape(-1, 3), self.grey.ravel(), self.conf.ravel()
        inside, unknown, known, here = (a.ravel() for a in (self.inside, self.unknown, self.known, self.here))
        d_row, d_col = self.d_row.ravel(), self.d_col.ravel()
        gx, gy = self.gx.ravel(), self.gy.ravel()
        key, tick, item, pos = self.heap
        st = self.state
        src_ok = self.src_ok.ravel()
        geometry = (Wp, pad, H, W, self.h)
        _k.push_front(conf, inside, unknown, known, gx, gy, self.cur_conf, self.off, key, tick, item, pos, st, Wp,
                      pad, pad + H, pad, pad + W)
        _k.run(img, grey, conf, inside, unknown, known, here, src_ok, np.flatnonzero(src_ok), gx, gy, self.cur_conf,
               self.flat_off, d_row, d_col, goff, pri, float(weight), _TIE, self.off, window, key, tick, item, pos, st,
               *geometry)
        if self.unknown.any():  # cannot happen: every hole component touches a known pixel
            raise MaskError("hole: some pixels could not be reached from the known region")
        log.debug("exemplar level %dx%d: %d patches, %d global fallbacks", W, H, st[_k.STEPS],
                  st[_k.FALLBACKS] if guide is not None else 0)
        return self.d_row[self.inner].copy(), self.d_col[self.inner].copy()
