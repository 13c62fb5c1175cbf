"""A clip of animals moving over a terrain, seen by a camera that follows one of them.

Conventions: world metres, right-handed, +Y up (:mod:`zoopraxis.terrain`). The camera is
orthographic, turned ``turn_deg`` about Y and looking down ``tilt_deg``, ``view_m`` metres
wide; it follows the chosen animal's centre (a causal moving average, so it lags a little,
never leads). The terrain near the camera is drawn with its height colours, lit like the
animals (Lambert, light from the upper left), sky behind, with a world grid (``grid_m``) and
height contours (``contour_m``) on it: on a gentle miniature relief seen from above, lighting
alone leaves the ground looking flat and still, while the lines bend over the hills and slide
past as the camera follows.
"""

from __future__ import annotations

import numpy as np

from zoopraxis.export._colours import TAB10
from zoopraxis.viz._model_plot import _rotation
from zoopraxis.viz._motion_preview import SKY
from zoopraxis.viz._raster import rasterise


def world_frames(terrain, rigs, *, follow: int = 0, size: tuple[int, int] = (480, 270), fps: float | None = None,
                 view_m: float | None = None, turn_deg: float = -30.0, tilt_deg: float = 40.0, lag_s: float = 0.5,
                 max_frames: int | None = None, grid_m: float | None = None,
                 contour_m: float | None = None) -> list[np.ndarray]:
    """The frames of a clip of rigs over a terrain mesh.

    Parameters
    ----------
    terrain : TerrainMesh
        :func:`zoopraxis.terrain.terrain_mesh`.
    rigs : sequence of Rig
        The animals (each clamped at its last frame when shorter than the clip).
    follow : int, keyword-only
        Which rig the camera follows; the clip is as long as its motion.
    size : (width, height), keyword-only
        Pixels.
    fps : float, keyword-only
        Of the clip; None: the followed rig's.
    view_m : float, keyword-only
        The view's width, metres; None: five lengths of the followed animal.
    turn_deg, tilt_deg : float, keyword-only
        The camera.
    lag_s : float, keyword-only
        Seconds of the camera's moving average.
    max_frames : int, keyword-only
        At most this many frames (the first).
    grid_m : float, keyword-only
        Spacing of the world grid's lines along X and Z on the terrain, metres; None: a
        seventh of the view's width rounded to 1, 2 or 5 times a power of ten; 0: none.
    contour_m : float, keyword-only
        Height between contour lines, metres; None: a twelfth of the terrain's relief; 0: none.

    Returns
    -------
    list of (H, W, 3) uint8
        RGB, ``[row, col]``.
    """
    lead = rigs[follow]
    fps = lead.fps if fps is None else float(fps)
    n = max(1, int(np.floor((lead.n_frames - 1) / lead.fps * fps)) + 1)
    if max_frames:
        n = min(n, int(max_frames))
    clip_t = np.arange(n) / fps
    rot = _rotation(turn_deg, tilt_deg)
    light = np.array([-0.4, 0.8, 0.45])
    light /= np.linalg.norm(light)
    picks = [np.minimum(np.round(clip_t * r.fps).astype(int), r.n_frames - 1) for r in rigs]
    centres = lead.positions[picks[follow]].mean(axis=1)
    win = max(1, int(round(lag_s * fps)))
    if win > 1:
        c = np.cumsum(np.vstack([np.zeros((1, 3)), centres]), axis=0)
        lo = np.maximum(np.arange(n) + 1 - win, 0)
        centres = (c[np.arange(n) + 1] - c[lo]) / (np.arange(n) + 1 - lo)[:, None]
    length = float(np.ptp(lead.mesh.vertices, axis=0).max())
    view = 5.0 * length if view_m is None else float(view_m)
    w, h = int(size[0]), int(size[1])
    f = 2 * w / view  # pixels per metre, supersampled 2 x 2
    t_lit = terrain.colours * (0.35 + 0.65 * np.clip(terrain.normals @ light, 0.0, 1.0))[:, None]
    grid = _nice(view / 7.0) if grid_m is None else float(grid_m)
    relief = float(np.ptp(terrain.vertices[:, 1]))
    contour = relief / 12.0 if contour_m is None else float(contour_m)
    # extra channels: the world point and 1 on the terrain, 0 on the animals
    t_attr = np.c_[t_lit, terrain.vertices, np.ones(len(terrain.vertices))]
    reach = 0.75 * view / max(np.cos(np.radians(tilt_deg)), 0.3)
    out = []
    for k in range(n):
        near = np.linalg.norm(terrain.vertices[:, [0, 2]] - centres[k, [0, 2]], axis=1) < reach
        faces = terrain.faces[near[terrain.faces].all(axis=1)]
        verts, cols, tris = [terrain.vertices], [t_attr], [faces]
        offset = len(terrain.vertices)
        for rig, pick in zip(rigs, picks):
            mesh = rig.mesh_at(int(pick[k]))
            lit = 0.3 + 0.7 * np.clip(mesh.normals @ light, 0.0, 1.0)
            verts.append(mesh.vertices)
            cols.append(np.c_[TAB10[mesh.vertex_part % len(TAB10)] * lit[:, None], mesh.vertices,
                              np.zeros(len(mesh.vertices))])
            tris.append(mesh.faces + offset)
            offset += len(mesh.vertices)
        v = np.vstack(verts) @ rot.T
        c = centres[k] @ rot.T
        px = (v[:, 0] - c[0]) * f + w
        py = (c[1] - v[:, 1]) * f + h
        img = rasterise(px, py, v[:, 2].copy(), np.ascontiguousarray(np.vstack(cols)), np.vstack(tris).astype(np.int64),
                        2 * w, 2 * h)
        img = np.concatenate([img[..., :3] * _lines(img[..., 3:7], grid, contour)[..., None], img[..., 7:8]], axis=2)
        img[..., :3] *= img[..., 3:4]
        small = 0.25 * (img[0::2, 0::2] + img[1::2, 0::2] + img[0::2, 1::2] + img[1::2, 1::2])
        rgb = small[..., :3] + SKY * (1 - small[..., 3:4])
        out.append(np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8))
    return out


def _nice(x: float) -> float:
    """``x`` rounded down to 1, 2 or 5 times a power of ten."""
    p = 10.0 ** np.floor(np.log10(x))
    return float(max(m for m in (1.0, 2.0, 5.0) if m * p <= x) * p)


def _lines(world: np.ndarray, grid: float, contour: float) -> np.ndarray:
    """Shade factor (1: none) of the grid and contour lines at each pixel of ``world``, an
    ``(H, W, 4)`` picture of the world point ``(X, Y, Z)`` seen there and whether it is
    terrain (1) or not (0). A line is about one pixel wide whatever the slope: the distance
    to the nearest line, in world units, over the pixel's footprint (the coordinate's
    change to the next pixel); pixels next to a non-terrain pixel get none."""
    terrain = world[..., 3] > 0.999
    keep = terrain.copy()
    keep[1:] &= terrain[:-1]
    keep[:-1] &= terrain[1:]
    keep[:, 1:] &= terrain[:, :-1]
    keep[:, :-1] &= terrain[:, 1:]
    shade = np.ones(world.shape[:2])
    for channel, step, strength in ((0, grid, 0.15), (2, grid, 0.15), (1, contour, 0.4)):
        if step <= 0:
            continue
        u = world[..., channel] / step
        gy, gx = np.gradient(u)
        foot = np.maximum(np.hypot(gx, gy), 1e-6)
        d = np.abs(u - np.round(u)) / foot  # pixels to the nearest line
        line = np.clip(1.0 - d / 1.2, 0.0, 1.0) * keep
        shade *= 1.0 - strength * line
    return shade
