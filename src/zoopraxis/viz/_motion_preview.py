"""A clip of a body in motion: the skinned mesh of every frame over a checkered ground,
seen by a camera that follows the animal.

Conventions: the rig is in metres, right-handed, +Y up, the ground y = 0
(:mod:`zoopraxis.motion._rig`). The camera is orthographic, turned ``turn_deg`` about Y and
looking down ``tilt_deg``; it keeps one scale for the whole clip and follows the animal's
centre smoothly. Its defaults depend on how the animal was seen (:data:`CAMERAS`): a body on
the ground (a snake, a lizard: view ``"top"``) is seen from well above, an animal standing on
its legs (view ``"side"``) in a three-quarter view from low down, larger in the frame, so that
its legs and their steps show.
"""

from __future__ import annotations

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.viz._model_plot import _render, _rotation

#: Ground colours (sRGB) of the checker's two squares, and the sky's.
GROUND = (np.array([0.80, 0.78, 0.70]), np.array([0.70, 0.68, 0.60]))
SKY = np.array([0.93, 0.95, 0.98])
#: Default camera per view: (turn_deg, tilt_deg, zoom, tiles), zoom the share of the frame the
#: body's bind pose spans along its tighter side, tiles the ground's squares per body length
#: (fewer from low down, where more would shimmer).
CAMERAS = {"top": (-30.0, 35.0, 0.6, 4.0), "side": (-35.0, 12.0, 0.8, 2.0)}


def guess_view(rig) -> str:
    """``"side"`` for a rig that stands up (its bind mesh at least a quarter as tall as it is
    long: legs), else ``"top"`` (a body lying on the ground).

    Parameters
    ----------
    rig : Rig
        Metres, Y up.

    Returns
    -------
    {"top", "side"}
    """
    ext = np.ptp(rig.mesh.vertices, axis=0)
    return "side" if ext[1] >= 0.25 * max(ext[0], ext[2], 1e-12) else "top"


def _ground(rotation: np.ndarray, centre: np.ndarray, f: float, width: int, height: int, tile: float) -> np.ndarray:
    """``(height, width, 3)``: the checkered plane y = 0 seen by the camera (sky above it)."""
    gx, gy = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    sx = (gx - 0.5 * width) / f + centre[0]
    sy = (0.5 * height - gy) / f + centre[1]
    r = rotation  # screen = r @ world, so world = r.T @ screen
    denom = r[2, 1]
    out = np.broadcast_to(SKY, (height, width, 3)).copy()
    if abs(denom) < 1e-9:
        return out
    d = -(r[0, 1] * sx + r[1, 1] * sy) / denom
    wx = r[0, 0] * sx + r[1, 0] * sy + r[2, 0] * d
    wz = r[0, 2] * sx + r[1, 2] * sy + r[2, 2] * d
    odd = (np.floor(wx / tile) + np.floor(wz / tile)).astype(np.int64) % 2 == 1
    return np.where(odd[..., None], GROUND[1], GROUND[0])


def motion_frames(rig, *, size: tuple[int, int] = (480, 270), fps: float | None = None, turn_deg: float | None = None,
                  tilt_deg: float | None = None, follow: float = 0.5, max_frames: int | None = None,
                  view: str | None = None, zoom: float | None = None) -> list[np.ndarray]:
    """The frames of a preview clip of a rig (:func:`zoopraxis.motion.rig`).

    Parameters
    ----------
    rig : Rig
        The body and its joints per frame (metres, Y up).
    size : (width, height), keyword-only
        Pixels.
    fps : float, keyword-only
        Frames per second of the clip (the rig's frames are sampled at it); None: the rig's.
    turn_deg, tilt_deg : float, keyword-only
        The camera: degrees turned about the vertical, then tilted to look down; None: the
        view's (:data:`CAMERAS`).
    follow : float, keyword-only
        Seconds over which the camera catches up with the animal (a moving average of its
        centre; 0: locked on it).
    max_frames : int, keyword-only
        At most this many frames (the first ones).
    view : {"top", "side"}, keyword-only
        How the motion's source saw the animal (:attr:`zoopraxis.motion.BodyMotion.view`), for
        the camera's defaults; None: :func:`guess_view`.
    zoom : float, keyword-only
        The share of the frame the bind pose spans along its tighter side; None: the view's.

    Returns
    -------
    list of (H, W, 3) uint8
        RGB, ``[row, col]``.
    """
    view = guess_view(rig) if view is None else view
    if view not in CAMERAS:
        raise ConfigError(f"view: expected one of {', '.join(CAMERAS)}, got {view!r}")
    d_turn, d_tilt, d_zoom, tiles = CAMERAS[view]
    turn_deg = d_turn if turn_deg is None else float(turn_deg)
    tilt_deg = d_tilt if tilt_deg is None else float(tilt_deg)
    zoom = d_zoom if zoom is None else float(zoom)
    fps = rig.fps if fps is None else float(fps)
    n = max(1, int(np.floor((rig.n_frames - 1) / rig.fps * fps)) + 1)
    if max_frames:
        n = min(n, int(max_frames))
    picks = np.minimum(np.round(np.arange(n) * rig.fps / fps).astype(int), rig.n_frames - 1)
    rot = _rotation(turn_deg, tilt_deg)
    light = np.array([-0.4, 0.8, 0.45])
    light /= np.linalg.norm(light)
    centres = np.array([rig.positions[t].mean(axis=0) for t in picks]) @ rot.T
    win = max(1, int(round(follow * fps)))
    if win > 1:  # a causal moving average: the camera lags a little behind, never ahead
        c = np.cumsum(np.vstack([np.zeros((1, 3)), centres]), axis=0)
        lo = np.maximum(np.arange(n) + 1 - win, 0)
        centres = (c[np.arange(n) + 1] - c[lo]) / (np.arange(n) + 1 - lo)[:, None]
    extent = np.ptp(rig.mesh.vertices @ rot.T, axis=0)[:2]
    length = float(np.ptp(rig.mesh.vertices, axis=0).max())
    w, h = int(size[0]), int(size[1])
    f = zoom * min(w / max(extent[0], 1e-9), h / max(extent[1], 1e-9), w / max(length, 1e-9))
    tile = max(length / tiles, 1e-6)
    out = []
    for t, c in zip(picks, centres):
        body = _render(rig.mesh_at(int(t)), rot, light, 2 * w, 2 * h, fit=(c[:2], 2 * f)).astype(np.float32)
        body[..., :3] *= body[..., 3:4]  # premultiplied, then averaged 2 x 2: smooth edges
        small = 0.25 * (body[0::2, 0::2] + body[1::2, 0::2] + body[0::2, 1::2] + body[1::2, 1::2])
        rgb = small[..., :3] + _ground(rot, c[:2], f, w, h, tile) * (1 - small[..., 3:4])
        out.append(np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8))
    return out
