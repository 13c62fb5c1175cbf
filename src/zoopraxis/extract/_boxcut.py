"""The box-only state of one extraction and the strokes' phase that edits it.

:func:`zoopraxis.extract.extract` is two phases: everything that depends only on the
picture, the box and the settings (the padded crop and its coarse copy, the box-only cut of
:func:`~zoopraxis.extract._cuts.box_only_cut` and the smoothness of the start it came from,
and what the strokes' phase derives from them: the coarse copy's colour bins, pairwise
weights and walking costs, the distance transforms of the box-only result, its soft alpha),
held by a :class:`BoxCut`; and the strokes' phase (:meth:`BoxCut.cut`), which reads it and
never changes it. A process-wide LRU of :class:`BoxCut` (:func:`box_cut`, keyed by a hash of
the crop's bytes, the box, the picture's size and the settings) lets the studio's repeated
calls on one snapshot skip the box-only cut: a stroke then costs only its own phase. The
results are those of the one-pass extraction, bit for bit.

Conventions: pictures are ``[row, col]``; boxes and strokes ``(x, y)`` pixels (origin at the
centre of the top-left pixel); a box is ``(x0, y0, x1, y1)``, both corners inside.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from collections.abc import Sequence
from functools import cached_property

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.extract._cuts import band_refine, box_only_cut, keep_animal, to_grid
from zoopraxis.extract._extract import (GRABCUT_COMPONENTS, GRABCUT_ITERATIONS, GRABCUT_SMOOTHNESS, ExtractConfig,
                                        Extraction, check_box, click_cuts, soft_alpha)
from zoopraxis.extract._graphcut import Palette, colour_cut, colour_cuts, edge_weights
from zoopraxis.extract._strokes import Polyline, claim_clicks, edge_cost, stroke_mask, touching
from zoopraxis.io import to_uint8

#: Box-only states kept by :func:`box_cut` (least recently used dropped first).
CACHE_SIZE = 8
#: Bytes the states kept by :func:`box_cut` may hold together (the newest is always kept): a
#: 200x200 box holds about 6.4 MB (its 400x400 crop), a box of a whole 4000x3000 photograph
#: about 0.3 GB.
CACHE_BYTES = 512 * 2**20


def _frozen(a: np.ndarray) -> np.ndarray:
    """``a`` made read-only: the state is shared by every call that hits the cache."""
    a.setflags(write=False)
    return a


class BoxCut:
    """The box-only extraction of one box of one picture, and the strokes' phase on it.

    Everything here depends only on the picture, the box and ``config``; :meth:`cut` applies
    strokes and returns what :func:`zoopraxis.extract.extract` returns for them. The arrays
    are read-only: one state serves any number of calls, from any thread.

    Parameters
    ----------
    img : (H, W, 3) uint8
        The picture (RGB), indexed ``[row, col]``.
    box : (x0, y0, x1, y1)
        Around the animal, ``(x, y)`` pixels (:func:`zoopraxis.extract.check_box`).
    config : ExtractConfig, keyword-only
    name : str, keyword-only
        How errors name the snapshot.

    Attributes
    ----------
    box : tuple of 4 int
        The box, clipped to the picture.
    window : tuple of 4 int
        The padded crop ``(cx0, cy0, cx1, cy1)``, ``cx1`` and ``cy1`` exclusive.
    scale : float
        The coarse copy's size over the crop's.
    pick : int
        The start the box-only result came from (``config.starts``, then GrabCut's).
    smoothness : float
        That start's pairwise weight on the coarse grid.
    box_only : (ch, cw) bool
        The box-only result on the crop.

    Raises
    ------
    ConfigError
        A box outside the picture or of zero area.
    """

    def __init__(self, img: np.ndarray, box, *, config: ExtractConfig = ExtractConfig(), name: str = "snapshot"):
        h, w = img.shape[:2]
        self.shape = (h, w)
        self.config = config
        x0, y0, x1, y1 = self.box = check_box(box, (h, w), name=f"{name}: box")
        bw, bh = x1 - x0 + 1, y1 - y0 + 1
        cx0 = max(0, int(x0 - config.margin * bw))
        cy0 = max(0, int(y0 - config.margin * bh))
        cx1 = min(w, int(x1 + config.margin * bw) + 1)
        cy1 = min(h, int(y1 + config.margin * bh) + 1)
        self.window = (cx0, cy0, cx1, cy1)
        self.rgb8 = _frozen(np.ascontiguousarray(img[cy0:cy1, cx0:cx1]))
        crop = cv2.cvtColor(self.rgb8, cv2.COLOR_RGB2LAB) if config.colour == "lab" else self.rgb8.copy()
        self.crop = _frozen(crop)
        ch, cw = crop.shape[:2]
        self.offset = _frozen(np.array([cx0, cy0], dtype=np.float64))
        scale = self.scale = min(1.0, config.coarse_side / max(ch, cw))
        small = crop if scale == 1.0 else cv2.resize(crop, (max(1, round(cw * scale)), max(1, round(ch * scale))),
                                                      interpolation=cv2.INTER_AREA)
        self.small = _frozen(small)
        sh, sw = small.shape[:2]
        inside = np.zeros((sh, sw), bool)
        inside[int(round((y0 - cy0) * scale)) : int(round((y1 - cy0) * scale)) + 1,
               int(round((x0 - cx0) * scale)) : int(round((x1 - cx0) * scale)) + 1] = True
        self.inside = _frozen(inside)
        runs = colour_cuts(small, inside, config.starts, iterations=config.iterations, components=config.components)
        weights = [st[1] for st in config.starts]
        if config.grabcut_start:
            weights.append(GRABCUT_SMOOTHNESS * scale)  # per full-resolution pixel: the same energy at this scale
            none = np.zeros((sh, sw), bool)
            runs.append(colour_cut(small, inside, none, none, smoothness=weights[-1], iterations=GRABCUT_ITERATIONS,
                                   components=GRABCUT_COMPONENTS))
        outside = np.ones((ch, cw), bool)  # everything outside the box is background
        outside[y0 - cy0 : y1 - cy0 + 1, x0 - cx0 : x1 - cx0 + 1] = False
        self.outside = _frozen(outside)
        self.pick, box_only = box_only_cut(crop, small, inside, outside, runs, config)
        self.box_only = _frozen(box_only)
        self.smoothness = weights[self.pick]

    # what the strokes' phase derives from the box-only state, computed on its first stroke

    @cached_property
    def coarse_base(self) -> np.ndarray:
        """The box-only result on the coarse grid, inside the box."""
        return _frozen(to_grid(self.box_only, self.inside.shape) & self.inside)

    @cached_property
    def coarse_depths(self) -> tuple[np.ndarray, np.ndarray]:
        """Distance transforms of :attr:`coarse_base` and of its complement."""
        b = self.coarse_base
        return _frozen(ndimage.distance_transform_edt(b)), _frozen(ndimage.distance_transform_edt(~b))

    @cached_property
    def box_only_depths(self) -> tuple[np.ndarray, np.ndarray]:
        """Distance transforms of :attr:`box_only` and of its complement (full resolution)."""
        b = self.box_only
        return _frozen(ndimage.distance_transform_edt(b)), _frozen(ndimage.distance_transform_edt(~b))

    @cached_property
    def walk_cost(self) -> np.ndarray:
        """The coarse copy's walking cost of the clicks' claims (:func:`edge_cost`)."""
        return _frozen(edge_cost(self.small, self.config.click_edges))

    @cached_property
    def palette(self) -> Palette:
        """The coarse copy's colour bins."""
        pal = Palette(self.small)
        for a in (pal.pixels, pal.index, pal.colours):
            _frozen(a)
        return pal

    @cached_property
    def coarse_weights(self) -> dict:
        """The coarse copy's pairwise weights at :attr:`smoothness`."""
        return {o: _frozen(v) for o, v in edge_weights(self.small, self.smoothness).items()}

    @cached_property
    def _box_only_result(self) -> tuple[np.ndarray, np.ndarray]:
        return self._finish(self.box_only, None, None, strokes=False, name=None)

    def nbytes(self) -> int:
        """Bytes held by the state's arrays (those computed so far)."""
        arrays = [self.rgb8, self.crop, self.small, self.inside, self.outside, self.box_only, self.offset]
        for attr in ("coarse_base", "walk_cost", "_box_only_result"):
            v = self.__dict__.get(attr)
            arrays += list(v) if isinstance(v, tuple) else [v]
        for attr in ("coarse_depths", "box_only_depths"):
            arrays += list(self.__dict__.get(attr, ()))
        arrays += list(self.__dict__.get("coarse_weights", {}).values())
        pal = self.__dict__.get("palette")
        if pal is not None:
            arrays += [pal.pixels, pal.index, pal.colours]
        return int(sum(a.nbytes for a in arrays if a is not None))

    def cut(self, fg: Sequence[Polyline] = (), bg: Sequence[Polyline] = (), *, brush: float | None = None,
            name: str = "snapshot") -> Extraction:
        """The extraction with strokes: :func:`zoopraxis.extract.extract`'s result for this
        picture, box and config.

        Parameters
        ----------
        fg, bg : sequence of polylines
            Strokes, each a sequence of ``(x, y)`` points (one point is a dot).
        brush : float, keyword-only
            Stroke radius in pixels (default ``config.brush``).
        name : str, keyword-only
            How errors name the snapshot.

        Raises
        ------
        ConfigError
            A stroke outside the box.
        MaskError
            Nothing was extracted.
        """
        config = self.config
        x0, y0, x1, y1 = self.box
        brush = config.brush if brush is None else float(brush)
        for kind, strokes in (("fg", fg), ("bg", bg)):
            for line in strokes:
                pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
                if ((pts[:, 0] < x0) | (pts[:, 0] > x1) | (pts[:, 1] < y0) | (pts[:, 1] > y1)).any():
                    raise ConfigError(f"{name}: a {kind} stroke leaves the box ({x0},{y0},{x1},{y1})")
        if not (fg or bg):
            mask, alpha = self._box_only_result
            return self._extraction(mask, alpha, name)
        fg_full, fixed_fg, fixed_bg = self._strokes_cut(fg, bg, brush)
        mask, alpha = self._finish(fg_full, fixed_fg, fixed_bg, strokes=True, name=name)
        return self._extraction(mask, alpha, name)

    def _strokes_cut(self, fg, bg, brush: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The strokes edit the box-only result, on the coarse grid first (see
        :mod:`zoopraxis.extract._extract`): the crop's mask and its fixed labels."""
        config, scale, offset, inside, small = self.config, self.scale, self.offset, self.inside, self.small
        sh, sw = small.shape[:2]
        ch, cw = self.crop.shape[:2]
        coarse_fg = stroke_mask((sh, sw), fg, brush, offset, scale)
        coarse_bg = stroke_mask((sh, sw), bg, brush, offset, scale) & ~coarse_fg
        fixed_fg = stroke_mask((ch, cw), fg, brush, offset)
        fixed_bg = stroke_mask((ch, cw), bg, brush, offset)
        base = self.coarse_base

        def clicks(strokes):
            return [tuple((np.asarray(line[0], np.float64) - offset) * scale) for line in strokes if len(line) == 1]

        claim_fg = claim_clicks(self.walk_cost, base, clicks(fg), True, brush * scale, config.click_shrink,
                                img=small, tol=config.click_colour, depths=self.coarse_depths)
        claim_bg = claim_clicks(self.walk_cost, base, clicks(bg), False, brush * scale, config.click_shrink,
                                img=small, tol=config.click_colour, depths=self.coarse_depths)
        coarse_fg |= claim_fg
        coarse_bg = (coarse_bg | claim_bg) & ~coarse_fg
        recut = colour_cut(small, inside, coarse_fg, coarse_bg, iterations=config.stroke_iterations,
                           init=base, smoothness=self.smoothness, components=config.components,
                           palette=self.palette, weights=self.coarse_weights).mask
        # a collapse (the contrast term's pull to a short outline wins on a low-contrast animal:
        # DAVIS rhino 00010 after three background clicks) is passed over, as the box-only
        # starts' are: the strokes and claims then edit the box-only result directly
        fill = min(config.min_fill * inside.sum(), 0.5 * base.sum())
        recut = recut if recut.sum() >= fill else (base | coarse_fg) & ~coarse_bg
        # the re-cut's changes far from every stroke and claim are its colour models drifting:
        # there the box-only result stays (at full resolution, below)
        kept = touching(recut ^ base, coarse_fg | coarse_bg) if config.click_local else None
        base = recut if kept is None else np.where(kept, recut, base)
        fixed_fg |= to_grid(coarse_fg, (ch, cw), nearest=True)
        fixed_bg |= to_grid(coarse_bg, (ch, cw), nearest=True)
        fixed_bg &= ~fixed_fg
        fixed_bg |= self.outside & ~fixed_fg
        fg_full = to_grid(base, (ch, cw))
        if config.refine_iterations and scale != 1.0 and fg_full.any():
            fg_full = band_refine(self.crop, fg_full, fixed_fg, fixed_bg, config.band, config.refine_iterations)
        if kept is not None:
            grown = cv2.dilate(to_grid(kept, (ch, cw), nearest=True).astype(np.uint8),
                               np.ones((2 * config.band + 1,) * 2, np.uint8)).astype(bool)
            fg_full = np.where(grown, fg_full, self.box_only)
        fg_full = (fg_full | fixed_fg) & ~fixed_bg
        dots = [(tuple(np.asarray(line[0], np.float64) - offset), want)
                for strokes, want in ((fg, True), (bg, False)) for line in strokes if len(line) == 1]
        if config.local_iterations and dots:
            fg_full = click_cuts(self.crop, fg_full, self.box_only, dots, fixed_fg, fixed_bg,
                                 smoothness=config.local_smoothness * self.smoothness, components=config.components,
                                 reach=config.local_reach, least=config.local_min, iterations=config.local_iterations,
                                 depths=self.box_only_depths)
        return fg_full, fixed_fg, fixed_bg

    def _finish(self, fg_full: np.ndarray, fixed_fg, fixed_bg, *, strokes: bool,
                name: str | None) -> tuple[np.ndarray, np.ndarray]:
        """The pieces kept, holes filled (:func:`keep_animal`) and the soft alpha, on the crop."""
        if fixed_fg is None:
            fixed_fg = fixed_bg = np.zeros(fg_full.shape, bool)
        fg_full = keep_animal(fg_full, fixed_fg, fixed_bg, least=self.config.min_piece,
                              fill_within=self.box_only if strokes else None)
        alpha = soft_alpha(self.rgb8, fg_full, self.config.feather) if fg_full.any() else None
        return _frozen(fg_full), alpha if alpha is None else _frozen(alpha)

    def _extraction(self, crop_mask: np.ndarray, crop_alpha: np.ndarray | None, name: str) -> Extraction:
        """The crop's mask and alpha in the frame of the whole picture."""
        if crop_alpha is None:
            raise MaskError(f"{name}: the extraction is empty; add a foreground stroke on the animal")
        cx0, cy0, cx1, cy1 = self.window
        mask = np.zeros(self.shape, bool)
        mask[cy0:cy1, cx0:cx1] = crop_mask
        alpha = np.zeros(self.shape, np.float32)
        alpha[cy0:cy1, cx0:cx1] = crop_alpha
        return Extraction(mask=mask, alpha=alpha, box=self.box)


class BoxCutCache:
    """A thread-safe LRU of :class:`BoxCut`, keyed by what decides the box-only cut: a hash of
    the crop's bytes, the picture's size, the box (as :func:`check_box` makes it) and the
    settings.

    A state is computed once: a thread asking for one another thread is computing waits for
    it. The lock only guards the table; states are computed outside it.

    Parameters
    ----------
    size : int
        States kept at most (>= 0; 0 keeps none).
    max_bytes : int
        Bytes the states may hold together (:meth:`BoxCut.nbytes`, counted as they grow);
        the least recently used go first, the newest always stays.
    """

    def __init__(self, size: int = CACHE_SIZE, max_bytes: int = CACHE_BYTES):
        if size < 0 or max_bytes < 0:
            raise ConfigError(f"box-cut cache: expected size >= 0 and max_bytes >= 0, got {size} and {max_bytes}")
        self.size = size
        self.max_bytes = max_bytes
        self.hits = 0
        self.misses = 0
        self._states: OrderedDict = OrderedDict()
        self._pending: dict = {}
        self._lock = threading.Lock()

    def key(self, img: np.ndarray, box: tuple[int, int, int, int], config: ExtractConfig) -> tuple:
        """The key of a state: the crop the box-only cut reads, hashed, with its place and the settings."""
        h, w = img.shape[:2]
        x0, y0, x1, y1 = box
        bw, bh = x1 - x0 + 1, y1 - y0 + 1
        cx0, cy0 = max(0, int(x0 - config.margin * bw)), max(0, int(y0 - config.margin * bh))
        cx1, cy1 = min(w, int(x1 + config.margin * bw) + 1), min(h, int(y1 + config.margin * bh) + 1)
        digest = hashlib.blake2b(np.ascontiguousarray(img[cy0:cy1, cx0:cx1]).data, digest_size=16).hexdigest()
        return digest, (h, w), box, config

    def get(self, img: np.ndarray, box, config: ExtractConfig = ExtractConfig(), *, name: str = "snapshot") -> BoxCut:
        """The state of ``box`` in the uint8 picture ``img``, from the table or computed.

        A state asked for while another thread computes it is waited for, not computed twice."""
        box = check_box(box, img.shape[:2], name=f"{name}: box")
        key = self.key(img, box, config)
        while True:
            with self._lock:
                state = self._states.get(key)
                if state is not None:
                    self._states.move_to_end(key)
                    self._trim()
                    self.hits += 1
                    return state
                busy = self._pending.get(key)
                if busy is None:
                    busy = self._pending[key] = threading.Event()
                    self.misses += 1
                    break
            busy.wait()  # then a hit, or (the other thread failed, or keeps nothing) computed here
        try:
            state = BoxCut(img, box, config=config, name=name)
            with self._lock:
                self._states[key] = state
                self._states.move_to_end(key)
                self._trim()
        finally:
            with self._lock:
                del self._pending[key]
            busy.set()
        return state

    def _trim(self) -> None:
        """Drop the least recently used states beyond :attr:`size` or :attr:`max_bytes` (lock held)."""
        while len(self._states) > self.size:
            self._states.popitem(last=False)
        total = sum(st.nbytes() for st in self._states.values())
        while len(self._states) > 1 and total > self.max_bytes:
            _, old = self._states.popitem(last=False)
            total -= old.nbytes()

    def nbytes(self) -> int:
        """Bytes the states kept hold together."""
        with self._lock:
            return sum(st.nbytes() for st in self._states.values())

    def clear(self) -> None:
        """Forget every state (and the counts)."""
        with self._lock:
            self._states.clear()
            self.hits = self.misses = 0

    def __len__(self) -> int:
        with self._lock:
            return len(self._states)


#: The process-wide cache :func:`zoopraxis.extract.extract` uses.
CACHE = BoxCutCache()


def box_cut(rgb: np.ndarray, box, *, config: ExtractConfig = ExtractConfig(), name: str = "snapshot") -> BoxCut:
    """The box-only state of ``box`` in ``rgb``, from the process-wide cache (:data:`CACHE`).

    Parameters
    ----------
    rgb : (H, W, 3) float32 or uint8
        The picture (RGB), indexed ``[row, col]``.
    box : (x0, y0, x1, y1)
        ``(x, y)`` pixels, as :func:`zoopraxis.extract.check_box`.
    config : ExtractConfig, keyword-only
    name : str, keyword-only
        How errors name the snapshot.

    Raises
    ------
    ConfigError
        Not an ``(H, W, 3)`` picture; a box outside it or of zero area.
    """
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ConfigError(f"{name}: expected an (H, W, 3) RGB picture, got shape {img.shape}")
    if img.dtype != np.uint8:
        img = to_uint8(img)
    return CACHE.get(img, box, config, name=name)
