"""The terrain of a grid world as a triangle mesh with height-shaded vertex colours.

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)``; faces
counter-clockwise seen from above (+Y), so their normals point up; colours sRGB in [0, 1].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError

#: The colour map of heights (matplotlib's), as in :func:`zoopraxis.viz.plan_png`.
CMAP = "gist_earth"


@dataclass(frozen=True, eq=False)
class TerrainMesh:
    """A terrain surface.

    Attributes
    ----------
    vertices : (V, 3) float64
        World metres, +Y up.
    normals : (V, 3) float64
        Unit, upward.
    faces : (F, 3) int64
        Counter-clockwise seen from above.
    colours : (V, 3) float64
        sRGB in [0, 1], by height (:data:`CMAP`, the grid's range).
    shape : (rows, cols)
        The grid's.
    """

    vertices: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    colours: np.ndarray
    shape: tuple[int, int]


def terrain_mesh(world, *, step: int = 1) -> TerrainMesh:
    """The mesh of a grid world (two triangles per cell).

    Parameters
    ----------
    world : World
        With a grid (a DEM).
    step : int, keyword-only
        Keep every ``step``-th row and column (a lighter mesh).

    Returns
    -------
    TerrainMesh
    """
    from matplotlib import colormaps

    if world.grid is None:
        raise ConfigError(f"{world.name}: a terrain mesh needs a grid world (a DEM), not a point cloud")
    g = world.grid
    step = int(step)
    elev = g.elevation[::step, ::step]
    r, c = elev.shape
    xs = g.origin[0] + np.arange(0, g.shape[1], step) * g.spacing[0]
    zs = g.origin[1] + np.arange(0, g.shape[0], step) * g.spacing[1]
    gx, gz = np.meshgrid(xs, zs)
    v = np.column_stack([gx.ravel(), elev.ravel(), gz.ravel()])
    i = (np.arange(r - 1)[:, None] * c + np.arange(c - 1)[None, :]).ravel()
    # (X right, Z down the rows): a, a+1, a+c seen from +Y is counter-clockwise
    faces = np.concatenate([np.stack([i, i + c, i + 1], 1), np.stack([i + 1, i + c, i + c + 1], 1)]).astype(np.int64)
    dzdx = np.gradient(elev, xs, axis=1) if c > 1 else np.zeros_like(elev)
    dzdz = np.gradient(elev, zs, axis=0) if r > 1 else np.zeros_like(elev)
    n = np.column_stack([-dzdx.ravel(), np.ones(r * c), -dzdz.ravel()])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    lo, hi = float(elev.min()), float(elev.max())
    t = (elev.ravel() - lo) / max(hi - lo, 1e-12)
    colours = colormaps[CMAP](0.15 + 0.8 * t)[:, :3]
    return TerrainMesh(vertices=v, normals=n, faces=faces, colours=np.asarray(colours, np.float64), shape=(r, c))
