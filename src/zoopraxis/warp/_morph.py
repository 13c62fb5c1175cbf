"""Morphing between two snapshots: thin-plate-spline warps toward interpolated outlines,
then a cross-dissolve (Xu et al. Appendix B).

The outlines of the two silhouettes (``alpha > 0.5``) are traced with the same number of
points and paired by shape context with their contour order kept (the best cyclic shift,
then a monotone alignment that lets a leg pair with a longer or shorter leg), so the warp
does not fold the outline over itself. On Muybridge's gallop (``k`` and ``k + 2`` morphed,
compared with ``k + 1``) the middle in-between's silhouette scores IoU 0.776, beside 0.712
for the nearest frame, 0.675 for a plain cross-dissolve and 0.714 with the rigid shift. For ``t`` in (0, 1) both pictures are
warped so that their outline points land on ``(1 - t) a + t b``, and blended with weights
``1 - t`` and ``t`` in premultiplied colour. The picture's corners and edge midpoints are
extra control points that stay put, so the warp stays tame away from the animal.

Conventions: pictures are RGBA ``uint8`` ``(H, W, 4)`` indexed ``[row, col]``; points are
``(x, y)`` float64 pixels.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.shape import build_shape, correspondences, describe, mask_contour
from zoopraxis.warp._box import reach_box, remap_box, upsample_box, visible_box
from zoopraxis.warp._grid import premultiply, unpremultiply, warp_picture
from zoopraxis.warp._point_warp import spline_maps, spline_nodes
from zoopraxis.warp._scratch import scratch


def outline_pairs(src: np.ndarray, dst: np.ndarray, *, n_points: int = 100, pairing: str = "ordered",
                  one_animal: bool = False, names: tuple[str, str] = ("SRC", "DST")) -> tuple[np.ndarray, np.ndarray]:
    """Corresponding outline points ``(n, 2)`` of two RGBA pictures' silhouettes, in contour
    order (:func:`zoopraxis.shape.correspondences` with ``pairing``). A silhouette in pieces
    (an animal behind a post) is every piece's outline (:func:`zoopraxis.shape.mask_contour`);
    the picture's edge is outline like any other, since the whole silhouette is warped.

    Parameters
    ----------
    src, dst : (H, W, 4) uint8
        RGBA pictures indexed ``[row, col]``; the silhouette is ``alpha > 127``.
    n_points : int, keyword-only
        Outline points traced on each silhouette.
    pairing : {"ordered", "cyclic", "assignment"}, keyword-only
        How the points are paired (:func:`zoopraxis.shape.correspondences`).
    one_animal : bool, keyword-only
        Take a silhouette whose pieces look like two animals as one.
    names : (str, str), keyword-only
        How errors name the two pictures.

    Returns
    -------
    src_xy, dst_xy : (n, 2) float64
        Paired points, ``(x, y)`` pixels; ``src_xy[i]`` corresponds to ``dst_xy[i]``.

    Raises
    ------
    MaskError
        An empty silhouette, or one whose pieces look like two animals.
    """
    from zoopraxis.io._masks import check_thickness

    for p, n in zip((src, dst), names):  # a line's outline points lie on it: the spline would be degenerate
        check_thickness(p[..., 3] > 127, name=n, purpose="a thin-plate-spline morph")
    contours = [mask_contour(p[..., 3] > 127, n_points=n_points, border="keep", one_animal=one_animal, name=n)
                for p, n in zip((src, dst), names)]
    da, db = (describe(build_shape(c)) for c in contours)
    pairs = correspondences(da, db, pairing=pairing)
    return contours[0].xy[pairs.index_a], contours[1].xy[pairs.index_b]


class Morph:
    """A morph between two RGBA pictures, prepared once: :meth:`at` gives the in-between at
    ``t`` in (0, 1).

    The outline pairs and both pictures in premultiplied colour (with the boxes of their
    visible pixels) are kept, so an in-between costs one thin-plate-spline fit with both
    backward maps side by side and one float32 evaluation at the grid nodes
    (:func:`zoopraxis.warp.spline_nodes`), then two resamplings and the blend on the box of
    pixels the pictures can reach (:meth:`at_box`; one resampling where a narrow dissolve
    gives a picture weight 0).

    Parameters
    ----------
    src, dst : (H, W, 4) uint8
        RGBA pictures of the same size; alpha is the silhouette.
    n_points : int, keyword-only
        Outline points paired between the two.
    smoothing : float, keyword-only
        Thin-plate-spline smoothing (shape-context pairs are noisy; 1 gives 0.69 on the
        gallop test above, 10 to 1000 about 0.775).
    step : int, keyword-only
        Grid step of the dense warp (:func:`zoopraxis.warp.grid_map`).
    pairing : {"ordered", "cyclic"}, keyword-only
        How outline points are paired (:func:`zoopraxis.shape.correspondences`).
    dissolve : float, keyword-only
        Width, in ``t``, of the colour and alpha transition around ``t = 1/2``: 1 is the
        paper's linear cross-dissolve (weight ``t``); smaller values keep each picture
        dominant for longer (a smoothstep over ``[1/2 - dissolve/2, 1/2 + dissolve/2]``),
        so thin parts that do not overlap (a leg and where the next snapshot has it) are
        not both shown half transparent. The shape always moves linearly.
    pairs : ((n, 2), (n, 2)) arrays, optional, keyword-only
        Corresponding points ``(x, y)`` to use instead of pairing the outlines (e.g. the
        chained correspondences of a refined sequence).
    one_animal : bool, keyword-only
        Take a silhouette whose pieces look like two animals as one.
    names : (str, str), keyword-only
        How errors name the two pictures.

    Raises
    ------
    ConfigError
        Pictures that are not RGBA or differ in size.
    MaskError
        An empty silhouette, or one whose pieces look like two animals.
    """

    def __init__(self, src: np.ndarray, dst: np.ndarray, *, n_points: int = 100, smoothing: float = 100.0,
                 step: int = 8, pairing: str = "ordered", pairs: tuple[np.ndarray, np.ndarray] | None = None,
                 dissolve: float = 1.0, one_animal: bool = False, names: tuple[str, str] = ("SRC", "DST")):
        for p, n in zip((src, dst), names):
            if p.ndim != 3 or p.shape[2] != 4:
                raise ConfigError(f"{n}: expected an RGBA picture (alpha = the animal), got shape {p.shape}")
        if src.shape != dst.shape:
            raise ConfigError(f"{names[0]} is {src.shape[1]}x{src.shape[0]} but {names[1]} is "
                              f"{dst.shape[1]}x{dst.shape[0]}; morphing needs pictures of one size")
        if not 0 < dissolve <= 1:
            raise ConfigError(f"morph: dissolve must lie in (0, 1], got {dissolve}")
        self.dissolve = float(dissolve)
        if pairs is None:
            pairs = outline_pairs(src, dst, n_points=n_points, pairing=pairing, one_animal=one_animal, names=names)
        self.pairs = (np.asarray(pairs[0], np.float64), np.asarray(pairs[1], np.float64))
        self.shape = src.shape[:2]
        self.smoothing = float(smoothing)
        self.step = int(step)
        self.dtype = src.dtype
        self._a, self._b = premultiply(src), premultiply(dst)
        self._boxes = (visible_box(src), visible_box(dst))

    def at(self, t: float, *, premultiplied: bool = False) -> np.ndarray:
        """The in-between at ``t`` (0 < t < 1): both pictures warped so that their paired
        points land on ``(1 - t) a + t b``, blended ``1 - t`` and ``t`` in premultiplied
        colour. Same size and dtype as the pictures; with ``premultiplied``, float32 in
        premultiplied colour (:func:`zoopraxis.warp.premultiply`'s scale), for compositing.

        Parameters
        ----------
        t : float
            Where between the two pictures, in (0, 1).
        premultiplied : bool, keyword-only
            Return float32 premultiplied colour instead of the pictures' dtype.

        Returns
        -------
        (H, W, 4) array
            RGBA indexed ``[row, col]``.

        Raises
        ------
        ConfigError
            ``t`` outside (0, 1).
        """
        blend, (x0, y0) = self.at_box(t)
        h, w = self.shape
        out = np.zeros((h, w, 4), np.float32 if premultiplied else self.dtype)
        if blend.size:
            out[y0 : y0 + blend.shape[0], x0 : x0 + blend.shape[1]] = (
                blend if premultiplied else unpremultiply(blend, dtype=self.dtype))
        return out

    def at_box(self, t: float, *, work: str | None = None) -> tuple[np.ndarray, tuple[int, int]]:
        """The in-between at ``t`` as :meth:`at` with ``premultiplied``, on the box of the
        pixels it can cover (:func:`zoopraxis.warp.reach_box`; every pixel outside is
        transparent black), with the box's top-left pixel.

        With a grid step above 1 the splines are evaluated at the grid nodes in float32
        (:func:`zoopraxis.warp.spline_nodes`, within 0.01 px of float64) and the maps,
        both resamplings and the blend are computed on the box alone.

        Parameters
        ----------
        t : float
            Where between the two pictures, in (0, 1).
        work : str, optional, keyword-only
            Write the picture into this thread's work array of that name
            (:func:`zoopraxis.warp._scratch.scratch`), valid until the next use of the name,
            instead of a new array (a renderer's sprites: no page faults for fresh memory).

        Returns
        -------
        picture : (h, w, 4) float32
            Premultiplied RGBA of the box, indexed ``[row, col]`` (``h`` or ``w`` 0 when
            nothing is visible).
        corner : (int, int)
            ``(x, y)`` of the box's top-left pixel in the pictures.

        Raises
        ------
        ConfigError
            ``t`` outside (0, 1).
        """
        if not 0 < t < 1:
            raise ConfigError(f"morph: every t must lie in (0, 1), got {t}")
        pa, pb = self.pairs
        to = (1 - t) * pa + t * pb
        w = t
        if self.dissolve < 1:
            w = float(np.clip((t - 0.5) / self.dissolve + 0.5, 0.0, 1.0))
            w = w * w * (3 - 2 * w)
        if self.step == 1:
            map_a, map_b = spline_maps(to, (pa, pb), self.shape, smoothing=self.smoothing, step=1)
            wa = warp_picture(self._a, map_a, premultiplied=True)
            wb = warp_picture(self._b, map_b, premultiplied=True)
            return cv2.addWeighted(wa, 1 - w, wb, w, 0.0), (0, 0)
        # a picture of weight 0 (outside a narrow dissolve) is neither mapped nor resampled
        used = [k for k, weight in enumerate((1 - w, w)) if weight > 0]
        nodes = spline_nodes(to, [self.pairs[k] for k in used], self.shape, smoothing=self.smoothing, step=self.step)
        box = reach_box(nodes, [self._boxes[k] for k in used], self.shape, self.step)
        x0, y0, x1, y1 = box
        if x1 <= x0 or y1 <= y0:
            return np.zeros((0, 0, 4), np.float32), (0, 0)
        size = (y1 - y0, x1 - x0, 4)
        out = np.empty(size, np.float32) if work is None else scratch(work, size)
        if len(used) == 1:  # its weight is 1
            return remap_box((self._a, self._b)[used[0]], upsample_box(nodes[0], box, self.step), out=out), (x0, y0)
        wa = remap_box(self._a, upsample_box(nodes[0], box, self.step), out=scratch("morph.a", size))
        wb = remap_box(self._b, upsample_box(nodes[1], box, self.step), out=scratch("morph.b", size))
        return cv2.addWeighted(wa, 1 - w, wb, w, 0.0, dst=out), (x0, y0)


def morph(src: np.ndarray, dst: np.ndarray, times: Sequence[float], *, n_points: int = 100,
          smoothing: float = 100.0, step: int = 8, pairing: str = "ordered", one_animal: bool = False,
          names: tuple[str, str] = ("SRC", "DST")) -> list[np.ndarray]:
    """In-between pictures of ``src`` and ``dst`` at each ``t`` of ``times`` (0 < t < 1):
    :meth:`Morph.at` for each.

    Parameters
    ----------
    src, dst : (H, W, 4) uint8
        RGBA pictures of the same size, indexed ``[row, col]``; alpha is the silhouette.
    times : sequence of float
        Each in (0, 1).
    n_points, smoothing, step, pairing, one_animal, names : keyword-only
        As for :class:`Morph`.

    Returns
    -------
    list of (H, W, 4) uint8
        One in-between per ``t``.

    Raises
    ------
    ConfigError
        Pictures that are not RGBA or differ in size, a ``t`` outside (0, 1).
    MaskError
        An empty silhouette, or one whose pieces look like two animals.
    """
    if any(not 0 < t < 1 for t in times):
        raise ConfigError(f"morph: every t must lie in (0, 1), got {list(times)}")
    m = Morph(src, dst, n_points=n_points, smoothing=smoothing, step=step, pairing=pairing,
              one_animal=one_animal, names=names)
    return [m.at(t) for t in times]


def cross_dissolve(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """``(1 - t) a + t b`` of two RGBA ``uint8`` pictures in premultiplied colour.

    Parameters
    ----------
    a, b : (H, W, 4) uint8
        RGBA pictures of the same size, indexed ``[row, col]``.
    t : float
        Weight of ``b``, in [0, 1].

    Returns
    -------
    (H, W, 4) uint8
    """
    return unpremultiply(cv2.addWeighted(premultiply(a), 1 - t, premultiply(b), t, 0.0), dtype=a.dtype)
