"""A body in motion: the skeleton points of every part, frame by frame.

Every synthesiser of :mod:`zoopraxis.motion` (snakes, lizards, quadrupeds) makes a
:class:`BodyMotion`, and every exporter and the preview read one. It stays in the frame of
the picture the model was built from, so a body from :func:`zoopraxis.body.skeleton` or
:func:`zoopraxis.body.articulate` moves without a change of units.

Conventions: points are ``(x, y, z)`` float64 pixels, ``(x, y)`` as in the source picture
(origin at the centre of the top-left pixel, y down) and ``z`` toward the picture's viewer.
``view`` says how the picture saw the animal: ``"top"`` looks down on the ground (a snake,
a lizard: the picture plane is the ground), ``"side"`` looks at it from the side (a
quadruped: the picture's y is down to the ground). The 3D model of a motion
(:func:`zoopraxis.motion.rig`) is in metres, right-handed, +Y up, the animal on y = 0 and
facing +X at the start.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.errors import ConfigError

VIEWS = ("top", "side")


@dataclass(frozen=True, eq=False)
class BodyMotion:
    """Skeleton points of every part of a body over time, with its rest pose.

    Attributes
    ----------
    names : tuple of str
        Part names (``"body"``, ``"head"``, ``"limb1"`` ...), as in
        :class:`zoopraxis.body.Articulation`; a snake has the one part ``"body"``.
    parents : tuple of (int or None)
        Each part's parent; None for the root (the first part).
    rest : tuple of (K_p, 3) float64
        Each part's skeleton points in the rest (bind) pose, pixels; a part's first point is
        its joint with its parent (the root's: its head end).
    radii : tuple of (K_p,) float64
        d(p) at each rest point, pixels: the ellipse section's half-width.
    frames : tuple of (T, K_p, 3) float64
        Each part's skeleton points in every frame, pixels. The rings of the 3D model follow
        them; the distance between consecutive points may change (a limb's knee) but a part
        keeps its number of points.
    fps : float
        Frames per second.
    view : {"top", "side"}
        How the source picture saw the animal (module conventions).
    scale : float
        Metres per pixel.
    name : str
        The animal's name (the exported scene's and animation's).
    info : dict
        JSON-ready facts about how the motion was made (what it was learned from, the
        model's settings, the states it passed): written by ``synth --json``.
    """

    names: tuple[str, ...]
    parents: tuple[int | None, ...]
    rest: tuple[np.ndarray, ...]
    radii: tuple[np.ndarray, ...]
    frames: tuple[np.ndarray, ...]
    fps: float
    view: str = "top"
    scale: float = 0.01
    name: str = "animal"
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.names)
        if not n or any(len(x) != n for x in (self.parents, self.rest, self.radii, self.frames)):
            raise ConfigError("motion: names, parents, rest, radii and frames need one entry per part")
        if self.view not in VIEWS:
            raise ConfigError(f"motion: view must be one of {', '.join(VIEWS)}, got {self.view!r}")
        if not (np.isfinite(self.fps) and self.fps > 0):
            raise ConfigError(f"motion: fps must be > 0, got {self.fps!r}")
        if not (np.isfinite(self.scale) and self.scale > 0):
            raise ConfigError(f"motion: scale must be metres per pixel > 0, got {self.scale!r}")
        counts = {f.shape[0] for f in self.frames}
        if len(counts) != 1:
            raise ConfigError(f"motion: every part needs the same number of frames, got {sorted(counts)}")
        for name, rest, radii, frames in zip(self.names, self.rest, self.radii, self.frames):
            k = rest.shape[0]
            if rest.shape != (k, 3) or k < 2 or radii.shape != (k,) or frames.shape[1:] != (k, 3):
                raise ConfigError(f"motion: part {name!r} needs (K, 3) rest points (K >= 2), (K,) radii and "
                                  f"(T, K, 3) frames, got {rest.shape}, {radii.shape}, {frames.shape}")
            if not (np.isfinite(rest).all() and np.isfinite(frames).all() and np.isfinite(radii).all()):
                raise ConfigError(f"motion: part {name!r} has NaN or infinite points")

    @property
    def n_frames(self) -> int:
        """T, the number of frames."""
        return int(self.frames[0].shape[0])

    @property
    def seconds(self) -> float:
        """The motion's duration, ``T / fps``."""
        return self.n_frames / self.fps


def as_points3(xy: np.ndarray, z: float | np.ndarray = 0.0) -> np.ndarray:
    """``(..., 2)`` ``(x, y)`` pixels with a depth ``z`` appended: ``(..., 3)`` float64.

    Parameters
    ----------
    xy : (..., 2) array_like
        Points, ``(x, y)`` pixels, y down.
    z : float or array_like, optional
        Depth toward the picture's viewer in pixels, broadcast over the points.

    Returns
    -------
    (..., 3) float64
        ``(x, y, z)``.
    """
    xy = np.asarray(xy, dtype=np.float64)
    zz = np.broadcast_to(np.asarray(z, dtype=np.float64), xy.shape[:-1])
    return np.concatenate([xy, zz[..., None]], axis=-1)


def still_motion(names: Sequence[str], parents: Sequence[int | None], points: Sequence[np.ndarray],
                 radii: Sequence[np.ndarray], *, n_frames: int = 1, fps: float = 30.0, **kw) -> BodyMotion:
    """A :class:`BodyMotion` that holds its rest pose for ``n_frames`` frames (a test's or a
    static model's motion).

    Parameters
    ----------
    names, parents : sequences
        One per part, as in :class:`BodyMotion`.
    points : sequence of (K_p, 2) or (K_p, 3) array_like
        Each part's skeleton points, pixels (``(x, y)`` gets ``z = 0``).
    radii : sequence of (K_p,) array_like
        d(p) per point, pixels.
    n_frames : int, keyword-only
        T (at least 1).
    fps : float, keyword-only
        Frames per second.
    **kw
        ``view``, ``scale``, ``name``, ``info`` of :class:`BodyMotion`.

    Returns
    -------
    BodyMotion
        Every frame equal to the rest pose.
    """
    rest = tuple(np.asarray(p, np.float64) if np.shape(p)[-1] == 3 else as_points3(p) for p in points)
    return BodyMotion(names=tuple(names), parents=tuple(parents), rest=rest,
                      radii=tuple(np.asarray(r, np.float64) for r in radii),
                      frames=tuple(np.repeat(p[None], int(n_frames), axis=0) for p in rest), fps=float(fps), **kw)
