"""Animating individuals (Xu et al. section 5): each one plays its motion sequence by
morphing between the refined snapshots, from its own pose, moves along its trajectory and
is composited over the background, farther ones first, with motion blur.

- :class:`PoseLibrary`: the refined snapshots on one canvas with their corresponding points
  (the chained correspondences of refinement), so any in-between of two neighbours is one
  :class:`zoopraxis.warp.Morph` call, the morphs prepared once and kept.
- :class:`Individual`: its motion sequence (lead-in through the spanning tree, then the
  loop; ``motion.json``'s ``sequences``), cycle rate, where it stands in the picture, its
  trajectory and speed.
- :func:`render_frame`: one frame at a time ``t``.

Motion blur follows Brostow and Essa (2001): each individual's sprite is accumulated over
several positions within the shutter interval, in premultiplied colour, before it is laid
over the frame.

Conventions: pictures RGBA ``uint8`` ``(H, W, 4)`` indexed ``[row, col]``; backgrounds RGB
float32 in [0, 1]; points ``(x, y)`` float64 pixels; an affine map is ``(2, 3)`` acting on
``[x, y, 1]``, here from the canvas of the refined snapshots to the picture; times in
seconds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.refine import Refined, apply_affine
from zoopraxis.render._anchor import AnchorTrack
from zoopraxis.render._trajectory import Trajectory
from zoopraxis.warp import Morph, premultiply, spline_maps, warp_picture
from zoopraxis.warp._box import reach_box, remap_box, upsample_box, visible_box
from zoopraxis.warp._point_warp import spline_nodes
from zoopraxis.warp._scratch import scratch


COATS = ("morph", "own")


class PoseLibrary:
    """Refined snapshots and their corresponding points; in-betweens on demand.

    Conventions: pictures are indexed ``[row, col]``; points are ``(x, y)`` float64 pixels of
    the canvas.

    Parameters
    ----------
    pictures : mapping of id to (H, W, 4) uint8
        The refined snapshots, all on one canvas.
    points : mapping of id to (k, 2) float
        Corresponding points of every snapshot on that canvas (the same k everywhere).
    smoothing : float, keyword-only
        Thin-plate-spline smoothing of the in-between warps.
    step : int, keyword-only
        Grid step in pixels of the warps (:func:`zoopraxis.warp.spline_maps`; 1: every pixel exact).
    dissolve : float, keyword-only
        Width of the cross-dissolve (:class:`zoopraxis.warp.Morph`; 1 is the paper's).

    Raises
    ------
    ConfigError
        Pictures of different sizes, or a picture without corresponding points.
    """

    def __init__(self, pictures: Mapping[str, np.ndarray], points: Mapping[str, np.ndarray], *,
                 smoothing: float = 10.0, step: int = 8, dissolve: float = 1.0):
        shapes = {p.shape for p in pictures.values()}
        if len(shapes) != 1:
            raise ConfigError(f"pose library: the snapshots must share one canvas, got sizes {sorted(shapes)}")
        missing = sorted(set(pictures) - set(points))
        if missing:
            raise ConfigError(f"pose library: no corresponding points for {', '.join(missing)}")
        self.pictures = dict(pictures)
        self.points = {k: np.asarray(v, dtype=np.float64) for k, v in points.items()}
        self.smoothing = smoothing
        self.step = step
        self.dissolve = dissolve
        self._morphs: dict[tuple[str, str], Morph] = {}
        self._premultiplied: dict[str, np.ndarray] = {}
        self._boxes: dict[str, tuple[int, int, int, int]] = {}

    @classmethod
    def from_refined(cls, refined: Refined, **options) -> "PoseLibrary":
        """The library of a refinement's pictures and carried points (``refined.points``).

        Parameters
        ----------
        refined : Refined
            The refined snapshots, on one canvas.
        **options
            ``smoothing``, ``step``, ``dissolve``, as for :class:`PoseLibrary`.

        Returns
        -------
        PoseLibrary
            Keyed by ``refined.ids``.
        """
        return cls(dict(zip(refined.ids, refined.pictures)), dict(zip(refined.ids, refined.points)), **options)

    @property
    def shape(self) -> tuple[int, int]:
        return next(iter(self.pictures.values())).shape[:2]

    def pose(self, a: str, b: str, t: float, *, premultiplied: bool = False) -> np.ndarray:
        """The in-between of snapshots ``a`` and ``b`` at ``t`` in [0, 1): RGBA ``uint8``,
        or with ``premultiplied`` float32 in premultiplied colour (for compositing; the
        snapshots themselves are converted once and kept).

        Parameters
        ----------
        a, b : str
            Snapshot ids of the library.
        t : float
            Where between ``a`` (0) and ``b`` (1); within 1e-6 of either end, or with
            ``a == b``, the nearer snapshot itself is returned.
        premultiplied : bool, keyword-only
            Return float32 premultiplied colour (alpha in 0-255, :func:`zoopraxis.warp.premultiply`).

        Returns
        -------
        (H, W, 4) uint8 or float32
            RGBA on the canvas, indexed ``[row, col]``. At the ends it is the stored array
            itself: do not modify it.

        Raises
        ------
        ConfigError
            ``a`` or ``b`` not in the library.
        """
        self._known(a, b)
        if t <= 1e-6 or a == b or t >= 1 - 1e-6:
            sid = a if t < 0.5 or a == b else b
            return self._premul(sid) if premultiplied else self.pictures[sid]
        return self._morph(a, b).at(t, premultiplied=premultiplied)

    def _known(self, *ids: str) -> None:
        for sid in ids:
            if sid not in self.pictures:
                raise ConfigError(f"pose library: no refined snapshot {sid!r}")

    def _premul(self, sid: str) -> np.ndarray:
        if sid not in self._premultiplied:
            self._premultiplied[sid] = premultiply(self.pictures[sid])
        return self._premultiplied[sid]

    def _visible(self, sid: str) -> tuple[int, int, int, int]:
        if sid not in self._boxes:
            self._boxes[sid] = visible_box(self.pictures[sid])
        return self._boxes[sid]

    def _snapshot_box(self, sid: str) -> tuple[np.ndarray, tuple[int, int]]:
        x0, y0, x1, y1 = self._visible(sid)
        return self._premul(sid)[y0:y1, x0:x1], (x0, y0)

    def pose_box(self, a: str, b: str, t: float, *, work: str | None = None) -> tuple[np.ndarray, tuple[int, int]]:
        """:meth:`pose` in premultiplied colour on the box of the pixels it can cover
        (:meth:`zoopraxis.warp.Morph.at_box`; transparent black outside), and the box's
        top-left pixel ``(x, y)`` on the canvas.

        Parameters
        ----------
        a, b, t
            As for :meth:`pose`.
        work : str, optional, keyword-only
            As for :meth:`zoopraxis.warp.Morph.at_box`.

        Returns
        -------
        picture : (h, w, 4) float32
            Premultiplied RGBA of the box, indexed ``[row, col]``; at the ends a view of the
            stored snapshot: do not modify it.
        corner : (int, int)
            ``(x, y)`` of the box's top-left pixel on the canvas.

        Raises
        ------
        ConfigError
            ``a`` or ``b`` not in the library.
        """
        self._known(a, b)
        if t <= 1e-6 or a == b or t >= 1 - 1e-6:
            return self._snapshot_box(a if t < 0.5 or a == b else b)
        return self._morph(a, b).at_box(t, work=work)

    def _morph(self, a: str, b: str) -> Morph:
        key = (a, b)
        if key not in self._morphs:
            self._morphs[key] = Morph(self.pictures[a], self.pictures[b], pairs=(self.points[a], self.points[b]),
                                      smoothing=self.smoothing, step=self.step, dissolve=self.dissolve,
                                      names=(a, b))
        return self._morphs[key]

    def shaped(self, own: str, a: str, b: str, t: float) -> np.ndarray:
        """Snapshot ``own``'s picture warped into the shape of the in-between of ``a`` and
        ``b`` at ``t`` (their corresponding points interpolated): the pose of the motion
        with the individual's own coat, no cross-dissolve. Premultiplied float32.

        Parameters
        ----------
        own : str
            The snapshot whose picture is warped.
        a, b : str
            The snapshots whose points are interpolated.
        t : float
            Where between ``a`` (0) and ``b`` (1).

        Returns
        -------
        (H, W, 4) float32
            Premultiplied RGBA on the canvas (alpha in 0-255), indexed ``[row, col]``.

        Raises
        ------
        ConfigError
            ``own``, ``a`` or ``b`` not in the library.
        """
        sprite, (x0, y0) = self.shaped_box(own, a, b, t)
        if sprite.shape[:2] == self.shape:
            return sprite
        out = np.zeros((*self.shape, 4), np.float32)
        out[y0 : y0 + sprite.shape[0], x0 : x0 + sprite.shape[1]] = sprite
        return out

    def shaped_box(self, own: str, a: str, b: str, t: float) -> tuple[np.ndarray, tuple[int, int]]:
        """:meth:`shaped` on the box of the pixels it can cover (transparent black outside;
        :func:`zoopraxis.warp.reach_box`), and the box's top-left pixel ``(x, y)``.

        Parameters
        ----------
        own, a, b, t
            As for :meth:`shaped`.

        Returns
        -------
        picture : (h, w, 4) float32
            Premultiplied RGBA of the box (alpha in 0-255), indexed ``[row, col]``; when
            unwarped a view of the stored snapshot: do not modify it.
        corner : (int, int)
            ``(x, y)`` of the box's top-left pixel on the canvas.

        Raises
        ------
        ConfigError
            ``own``, ``a`` or ``b`` not in the library.
        """
        self._known(own, a, b)
        target = (1 - t) * self.points[a] + t * self.points[b]
        if own == a and t <= 1e-6:
            return self._snapshot_box(own)
        if self.step == 1:
            (xy,) = spline_maps(target, [self.points[own]], self.shape, smoothing=self.smoothing, step=1)
            return warp_picture(self._premul(own), xy, premultiplied=True), (0, 0)
        nodes = spline_nodes(target, [self.points[own]], self.shape, smoothing=self.smoothing, step=self.step)
        box = reach_box(nodes, [self._visible(own)], self.shape, self.step)
        x0, y0, x1, y1 = box
        if x1 <= x0 or y1 <= y0:
            return np.zeros((0, 0, 4), np.float32), (0, 0)
        return remap_box(self._premul(own), upsample_box(nodes[0], box, self.step)), (x0, y0)


@dataclass(frozen=True)
class Individual:
    """One animal of the picture, animated.

    Attributes
    ----------
    id : str
        Its snapshot.
    loop : tuple of str
        Snapshot ids played over and over (``motion.json`` ``sequences[id].loop``).
    lead_in : tuple of str
        Played once first, from its own pose to the motion path.
    placement : (2, 3) float
        Canvas to picture, at rest: where the individual stands in the picture.
    rate : float
        Cycles per second (one pass through ``loop``).
    trajectory : Trajectory or None
        None: it animates in place.
    speed : float
        Pixels per second along the trajectory.
    follow : bool
        Turn with the trajectory's heading (relative to the heading at its start).
    start : float
        Seconds already played at ``t = 0`` (a phase offset).
    offset : float
        Pixels along the trajectory where the individual stands at rest (its placement); it
        moves on from there.
    scale_end : float
        Size at the trajectory's end against its start (perspective: an animal coming
        nearer grows), linear in the distance along it; 1 keeps the size.
    coat : {"morph", "own"}
        ``"morph"`` (the paper): the poses are morphs of the snapshots, each with its own
        appearance (made consistent by the appearance step). ``"own"``: the individual's
        own picture warped into each pose's shape, so in a herd of different colours every
        animal keeps its coat (and no cross-dissolve ghosts its legs).
    anchor : AnchorTrack or None
        Foot anchoring (:class:`zoopraxis.render.AnchorTrack` of ``loop``): the distance along
        the trajectory follows the planted feet, not ``speed`` (it stands still during the
        lead-in).
    """

    id: str
    loop: tuple[str, ...]
    placement: np.ndarray
    lead_in: tuple[str, ...] = ()
    rate: float = 1.0
    trajectory: Trajectory | None = None
    speed: float = 0.0
    follow: bool = False
    start: float = 0.0
    offset: float = 0.0
    anchor: AnchorTrack | None = None
    scale_end: float = 1.0
    coat: str = "morph"

    def __post_init__(self) -> None:
        if not self.loop:
            raise ConfigError(f"individual {self.id}: an empty motion loop")
        if not np.isfinite(self.rate) or self.rate < 0:
            raise ConfigError(f"individual {self.id}: rate must be >= 0 cycles a second, got {self.rate}")
        if not (np.isfinite(self.scale_end) and self.scale_end > 0):
            raise ConfigError(f"individual {self.id}: scale_end must be > 0, got {self.scale_end}")
        if self.coat not in COATS:
            raise ConfigError(f"individual {self.id}: coat must be one of {', '.join(COATS)}, got {self.coat!r}")

    def pose_at(self, t: float) -> tuple[str, str, float]:
        """``(a, b, s)``: the individual shows the in-between of ``a`` and ``b`` at ``s``.

        Parameters
        ----------
        t : float
            Time in seconds (``start`` is added; a negative total counts as 0).

        Returns
        -------
        a, b : str
            Consecutive snapshot ids of ``lead_in + loop`` (the loop wraps from its last to
            its first).
        s : float
            In [0, 1): how far from ``a`` toward ``b``.
        """
        steps = (t + self.start) * self.rate * len(self.loop)
        seq = list(self.lead_in) + list(self.loop)
        if steps < len(self.lead_in):
            i = int(np.floor(max(steps, 0.0)))
            return seq[i], seq[i + 1], float(max(steps, 0.0) - i)
        u = (steps - len(self.lead_in)) % len(self.loop)
        i = int(np.floor(u))
        return self.loop[i], self.loop[(i + 1) % len(self.loop)], float(u - i)

    def transform_at(self, t: float) -> np.ndarray:
        """Canvas to picture at time ``t``: the rest placement, moved along the trajectory by
        the distance travelled (turned with it when ``follow``, grown toward ``scale_end``).

        Conventions: the map is ``(2, 3)`` acting on ``[x, y, 1]``, ``(x, y)`` float64 pixels.

        Parameters
        ----------
        t : float
            Time in seconds (``start`` is added).

        Returns
        -------
        (2, 3) float64
            Canvas ``(x, y)`` to picture ``(x, y)``; a copy of ``placement`` when the individual
            does not move.
        """
        return self.transforms_at([t])[0]

    def transforms_at(self, times) -> np.ndarray:
        """:meth:`transform_at` at each of ``times`` at once (the motion-blur samples of a
        frame): ``(n, 2, 3)``.

        Conventions: each map acts on ``[x, y, 1]``, ``(x, y)`` float64 pixels.

        Parameters
        ----------
        times : sequence of float
            Times in seconds (``start`` is added).

        Returns
        -------
        (n, 2, 3) float64
            Canvas ``(x, y)`` to picture ``(x, y)``, one map a time.
        """
        ts = np.asarray(times, dtype=np.float64).ravel()
        base = np.asarray(self.placement, dtype=np.float64)
        m = np.repeat(base[None], len(ts), axis=0)
        if self.trajectory is None or (self.speed == 0 and self.anchor is None):
            return m
        if self.anchor is not None:
            u = (ts + self.start) * self.rate * len(self.loop) - len(self.lead_in)
            d = self.offset + np.asarray(self.anchor.distance(np.maximum(u, 0.0))) * self.anchor.scale(base)
        else:
            d = self.offset + self.speed * (ts + self.start)
        at = self.trajectory.position(np.append(d, self.offset))  # one look-up for the times and the rest
        shift = at[:-1] - at[-1]
        if self.follow:
            angle = self.trajectory.heading(d) - self.trajectory.heading(self.offset)
            pivot = self.trajectory.position(self.offset)
            c, s = np.cos(angle), np.sin(angle)
            rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (n, 2, 2)
            m[:, :, :2] = rot @ base[:, :2]
            m[:, :, 2] = rot @ (base[:, 2] - pivot) + pivot
        m[:, :, 2] += shift
        if self.scale_end != 1.0:
            size = lambda f: 1.0 + (self.scale_end - 1.0) * f  # noqa: E731
            k = size(self.trajectory.fraction(d)) / size(self.trajectory.fraction(self.offset))
            pivot = self.trajectory.position(d)
            m[:, :, :2] *= k[:, None, None]
            m[:, :, 2] = k[:, None] * (m[:, :, 2] - pivot) + pivot
        return m


def _sprite_box(rgba: np.ndarray) -> np.ndarray:
    """The four corners ``(x, y)`` of the area a sprite's visible pixels cover, ``(4, 2)``
    float64 (none for a sprite with no visible pixel): the closed :func:`mask_box` of its
    alpha made half-open, the far corner ``(x1 + 1, y1 + 1)``, where the last pixels end
    (the affine maps of the placement move areas, not pixel centres)."""
    x0, y0, x1, y1 = visible_box(rgba)  # half-open
    if x1 <= x0:
        return np.zeros((0, 2))
    return np.array([[x0, y0], [x1, y0], [x0, y1], [x1, y1]], float)


def feet_y(rgba: np.ndarray, transform: np.ndarray) -> float:
    """The lowest picture row the placed sprite reaches: its depth key (lower is nearer).

    Parameters
    ----------
    rgba : (H, W, 4) array
        The sprite on the canvas, indexed ``[row, col]``; pixels with alpha > 0 are visible.
    transform : (2, 3) array_like
        Canvas to picture, acting on ``[x, y, 1]`` (``(x, y)`` pixels).

    Returns
    -------
    float
        The largest picture ``y`` of the placed corners of the visible pixels' box (their
        far edge, not centre); ``-inf`` when no pixel is visible.
    """
    box = _sprite_box(rgba)
    return float(apply_affine(transform, box)[:, 1].max()) if len(box) else -np.inf


def _lay_area(box: np.ndarray, transforms: Sequence[np.ndarray], shape: tuple[int, int]) -> tuple[int, int, int, int] | None:
    """The half-open box ``(x0, y0, x1, y1)`` of frame pixels a sprite can touch at any of
    the transforms (canvas to frame), one pixel to spare each side, cut to the frame;
    None when it misses the frame. ``box`` is the sprite's visible corners on the canvas."""
    if not len(box):
        return None
    h, w = shape
    corners = np.asarray(transforms)[:, :, :2] @ box.T + np.asarray(transforms)[:, :, 2:]  # (n, 2, 4)
    x0, y0 = np.floor(corners.min((0, 2))).astype(int) - 1
    x1, y1 = np.ceil(corners.max((0, 2))).astype(int) + 1
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    return None if x1 <= x0 or y1 <= y0 else (int(x0), int(y0), int(x1), int(y1))


def _lay(frame: np.ndarray, sprite: np.ndarray, transforms: Sequence[np.ndarray], area: tuple[int, int, int, int],
         corner: tuple[int, int] = (0, 0)) -> None:
    """Lay a premultiplied float32 RGBA sprite over ``frame`` (opaque RGB float32 in 0-255,
    in place) on the frame pixels ``area`` (:func:`_lay_area`), averaged over the
    transforms (one, or several for motion blur): each placement warped into a kept work
    array, then summed and laid in one pass (:func:`zoopraxis.render._composite.over`).
    The sprite may be a box of the canvas whose top-left pixel is ``corner`` (``(x, y)``)."""
    from zoopraxis.render._composite import over  # numba, imported when a frame is first laid

    x0, y0, x1, y1 = area
    stack = scratch("lay.stack", (len(transforms), y1 - y0, x1 - x0, 4))  # kept: fresh ones cost page faults
    for k, m in enumerate(transforms):
        local = m.copy()
        local[:, 2] += m[:, :2] @ np.asarray(corner, float) - (x0, y0)
        cv2.warpAffine(sprite, local, (x1 - x0, y1 - y0), dst=stack[k], flags=cv2.INTER_LINEAR,
                       borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    over(frame, stack, (x0, y0), 1.0 / len(transforms))


@dataclass(frozen=True)
class Backdrop:
    """A background made ready for frames once: its levels in 0-255 (float32) and those
    rounded to ``uint8``, the frame wherever no sprite lands.

    Attributes
    ----------
    levels : (H, W, 3) float32
        RGB in 0-255, indexed ``[row, col]``.
    rgb8 : (H, W, 3) uint8
        ``levels`` rounded and saturated.
    """

    levels: np.ndarray
    rgb8: np.ndarray

    @classmethod
    def of(cls, background: np.ndarray) -> "Backdrop":
        """The backdrop of an RGB float picture in [0, 1].

        Parameters
        ----------
        background : (H, W, 3) float array
            Indexed ``[row, col]``.
        """
        levels = np.multiply(np.asarray(background, np.float32), 255.0, dtype=np.float32)
        return cls(levels, cv2.convertScaleAbs(levels))


def render_frame(background: np.ndarray | Backdrop, individuals: Sequence[Individual], library: PoseLibrary,
                 t: float, *, fps: float = 25.0, blur_samples: int = 1, shutter: float = 0.5) -> np.ndarray:
    """One frame at time ``t``: RGB ``uint8`` the size of ``background``.

    Only the frame pixels a sprite can touch are composited (in float32, from the
    backdrop's levels); the others are the backdrop's ``uint8`` rounding, the same bytes.

    Parameters
    ----------
    background : (H, W, 3) float32 in [0, 1], or Backdrop
        The picture with the animals removed (inpainted) or any backdrop; a
        :class:`Backdrop` made once for many frames saves converting it each frame.
    individuals : sequence of Individual
    library : PoseLibrary
    fps : float
        Frame rate, for the shutter interval.
    blur_samples : int
        Positions accumulated per individual within the shutter (1: no motion blur).
    shutter : float
        Shutter interval as a fraction of the frame interval (0.5: a 180-degree shutter).
    """
    if blur_samples < 1 or not 0 <= shutter <= 1 or fps <= 0:
        raise ConfigError(f"render: expected blur_samples >= 1, shutter in [0, 1] and fps > 0, "
                          f"got {blur_samples}, {shutter}, {fps}")
    backdrop = background if isinstance(background, Backdrop) else Backdrop.of(background)
    shape = backdrop.levels.shape
    laid = []
    for i, ind in enumerate(individuals):
        a, b, s = ind.pose_at(t)
        sprite, corner = (library.shaped_box(ind.id, a, b, s) if ind.coat == "own"
                          else library.pose_box(a, b, s, work=f"frame.sprite{i}"))
        if blur_samples == 1 or shutter == 0:
            transforms = ind.transforms_at([t])
        else:
            transforms = ind.transforms_at(t + (np.linspace(0.0, 1.0, blur_samples) - 0.5) * shutter / fps)
        box = _sprite_box(sprite)
        box = box + corner if len(box) else box  # on the canvas
        depth = float(apply_affine(transforms[len(transforms) // 2], box)[:, 1].max()) if len(box) else -np.inf
        area = _lay_area(box, transforms, shape[:2])
        if area is not None:
            laid.append((depth, sprite, transforms, area, corner))
    laid.sort(key=lambda item: item[0])
    frame = scratch("frame", shape)  # opaque: RGB is enough; only the areas laid are read
    for *_, (x0, y0, x1, y1), _ in laid:
        frame[y0:y1, x0:x1] = backdrop.levels[y0:y1, x0:x1]
    for _, sprite, transforms, area, corner in laid:
        _lay(frame, sprite, transforms, area, corner)
    out = backdrop.rgb8.copy()
    for *_, (x0, y0, x1, y1), _ in laid:
        out[y0:y1, x0:x1] = cv2.convertScaleAbs(frame[y0:y1, x0:x1])  # rounds and saturates
    return out
