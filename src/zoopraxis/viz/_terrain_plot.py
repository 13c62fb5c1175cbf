"""A map of a planned path: the world's shaded relief, its unsafe ground, the safe graph's
nodes, the path and the waypoints.

Conventions: world metres, +Y up, ground points ``(X, Z)``; the map has X to the right and
Z down, which for a DEM (X east, Z south) is north-up. The relief is lit from the
north-west (matplotlib's :class:`~matplotlib.colors.LightSource`, azimuth 315 deg, altitude
45 deg), heights coloured by the ``gist_earth`` map.
"""

from __future__ import annotations

import io

import numpy as np


def plan_png(world, plan=None, *, graph=None, paths=(), size: tuple[float, float] = (8.0, 7.0), dpi: int = 110,
             title: str | None = None) -> bytes:
    """The PNG of a plan over the world's shaded relief.

    Parameters
    ----------
    world : World
        With a grid (a DEM) for the relief; a point cloud is drawn as points coloured by height.
    plan : Plan or sequence of Plan, optional
        Each one's path (white line), nodes and waypoints (numbered red discs).
    graph : SafeGraph, keyword-only
        Also shades the unsafe ground (Eq. 11) and dots the graph's nodes.
    paths : sequence of (D, 2) array_like, keyword-only
        Smooth paths ``(X, Z)`` to draw (the transformed motion's path), as blue lines.
    size : (width, height), keyword-only
        Inches.
    dpi : int, keyword-only
    title : str, keyword-only

    Returns
    -------
    bytes
        The PNG file.
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import colormaps
    from matplotlib.colors import LightSource
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=dpi)
    ax = fig.add_subplot(1, 1, 1)
    grid = world.grid
    if grid is not None:
        x0, x1, z0, z1 = grid.extent
        dx, dz = grid.spacing
        ls = LightSource(azdeg=315, altdeg=45)
        rgb = ls.shade(grid.elevation, cmap=colormaps["gist_earth"], blend_mode="overlay", vert_exag=1.0, dx=dx, dy=dz)
        ax.imshow(rgb, extent=(x0 - dx / 2, x1 + dx / 2, z1 + dz / 2, z0 - dz / 2), interpolation="bilinear")
        if graph is not None:
            unsafe = (~graph.safe).reshape(grid.shape)
            over = np.zeros(grid.shape + (4,))
            over[unsafe] = (0.85, 0.1, 0.1, 0.45)
            ax.imshow(over, extent=(x0 - dx / 2, x1 + dx / 2, z1 + dz / 2, z0 - dz / 2), interpolation="nearest")
    else:
        p = world.points
        ax.scatter(p[:, 0], p[:, 2], c=p[:, 1], s=2, cmap="gist_earth")
        if graph is not None:
            bad = ~graph.safe
            ax.scatter(p[bad, 0], p[bad, 2], s=3, color=(0.85, 0.1, 0.1))
        ax.invert_yaxis()
    if graph is not None:
        n = world.points[graph.nodes]
        ax.scatter(n[:, 0], n[:, 2], s=2.5, color="k", alpha=0.5, linewidths=0)
    plans = [] if plan is None else [plan] if hasattr(plan, "points") else list(plan)
    for one in plans:
        pts = one.points
        ax.plot(pts[:, 0], pts[:, 2], "-", color="white", lw=2.2, alpha=0.9)
        ax.plot(pts[:, 0], pts[:, 2], ".", color="k", ms=3)
    for xz in paths:
        xz = np.asarray(xz)
        ax.plot(xz[:, 0], xz[:, 1], "-", color="#1f5fd0", lw=1.4)
    for one in plans:
        for k, (x, z) in enumerate(one.waypoints):
            ax.plot([x], [z], "o", color="#d62728", ms=9, mec="white", mew=1.2)
            ax.annotate(str(k + 1), (x, z), color="white", fontsize=7, ha="center", va="center", weight="bold")
    ax.set_aspect("equal")
    ax.set_xlabel("X (m, east)")
    ax.set_ylabel("Z (m, south)")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
