"""Drawing the snapshot graph: thumbnails, motion path, spanning tree, outliers.

Conventions: masks are ``bool`` arrays indexed ``[row, col]``; node positions are a 2-D
classical multidimensional scaling of the snapshot distances (only the layout, not a metric
claim).
"""

from __future__ import annotations

import io
from collections.abc import Mapping

import numpy as np

from zoopraxis.cycle import MotionCycle
from zoopraxis.io import mask_box


def mds_layout(distances: np.ndarray) -> np.ndarray:
    """Classical MDS of a distance matrix to ``(n, 2)`` positions (largest two eigenvalues).

    Parameters
    ----------
    distances : (n, n) array
        Symmetric distances.

    Returns
    -------
    (n, 2) float64
        Plot positions ``(x, y)``, centred on 0, in the distances' unit (the sign of each
        axis is arbitrary).
    """
    d = np.asarray(distances, dtype=np.float64)
    n = d.shape[0]
    j = np.eye(n) - 1.0 / n
    b = -0.5 * j @ (d**2) @ j
    vals, vecs = np.linalg.eigh(b)
    top = np.argsort(vals)[::-1][:2]
    return vecs[:, top] * np.sqrt(np.maximum(vals[top], 1e-12))


def declutter(pos: np.ndarray, min_sep: float, *, iterations: int = 200) -> np.ndarray:
    """Push apart points closer than ``min_sep`` (so thumbnails do not cover each other),
    moving each as little as possible; the layout keeps its overall shape."""
    p = np.array(pos, dtype=np.float64)
    for _ in range(iterations):
        diff = p[:, None, :] - p[None, :, :]
        dist = np.hypot(diff[..., 0], diff[..., 1]) + np.eye(len(p))
        overlap = np.clip(min_sep - dist, 0.0, None)
        np.fill_diagonal(overlap, 0.0)
        if overlap.max() < 1e-4:
            break
        p += 0.5 * (diff / dist[..., None] * overlap[..., None]).sum(axis=1)
    return p


def _thumbnail(mask: np.ndarray, size: int = 64) -> np.ndarray:
    if not mask.any():
        return np.zeros((size, size, 4))
    x0, y0, x1, y1 = mask_box(mask)
    crop = mask[y0 : y1 + 1, x0 : x1 + 1]
    step = max(1, int(np.ceil(max(crop.shape) / size)))
    crop = crop[::step, ::step]
    rgba = np.zeros(crop.shape + (4,))
    rgba[crop] = (0.15, 0.15, 0.2, 1.0)
    return rgba


def render_graph_png(
    result: MotionCycle,
    masks: Mapping[str, np.ndarray] | None = None,
    *,
    title: str | None = None,
    dpi: int = 110,
) -> bytes:
    """Draw the snapshot graph of ``result`` and return it as PNG bytes.

    Nodes sit at a 2-D MDS layout of the distances, each drawn as its silhouette thumbnail
    (when ``masks`` is given). The motion path is a thick black line (closed for a full
    cycle) with numbered steps, spanning-tree edges are dashed blue, the extremes are ringed
    green and outliers red.

    Parameters
    ----------
    result : MotionCycle
        The ordering (:func:`zoopraxis.cycle.order_snapshots`).
    masks : mapping of id to (H, W) bool, optional
        Silhouettes, indexed ``[row, col]``, drawn as the nodes' thumbnails.
    title : str, keyword-only
        Above the plot.
    dpi : int, keyword-only
        Resolution of the PNG.

    Returns
    -------
    bytes
        A PNG.
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.offsetbox import AnnotationBbox, OffsetImage

    ids = list(result.ids)
    index = {s: i for i, s in enumerate(ids)}
    pos = mds_layout(result.distances)
    span = np.ptp(pos, axis=0).max() or 1.0
    crowd = float(np.clip(np.sqrt(12.0 / len(ids)), 0.5, 1.0))  # smaller thumbnails when many
    pos = declutter(pos / span, 0.13 * crowd)
    fig = Figure(figsize=(9, 7.5), dpi=dpi)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.set_axis_off()
    for child, par in result.parent.items():
        p, q = pos[index[child]], pos[index[par]]
        ax.plot([p[0], q[0]], [p[1], q[1]], "--", color="tab:blue", lw=1.2, zorder=1)
    path = [index[s] for s in result.order]
    loop = path + path[:1] if result.closed else path
    ax.plot(pos[loop, 0], pos[loop, 1], "-", color="black", lw=3, zorder=2, alpha=0.85)
    for k, i in enumerate(path):
        ax.annotate(str(k + 1), pos[i], xytext=(0, -24), textcoords="offset points", ha="center",
                    fontsize=9, color="black", fontweight="bold", zorder=6)
    zoom = 0.75 * crowd
    for s, i in index.items():
        ring = "tab:green" if s in result.extremes else ("tab:red" if s in result.outliers else
                                                         ("black" if s in result.order else "tab:blue"))
        if masks is not None and s in masks:
            box = AnnotationBbox(OffsetImage(_thumbnail(masks[s]), zoom=zoom), pos[i], frameon=True,
                                 pad=0.15, zorder=4,
                                 bboxprops={"edgecolor": ring, "linewidth": 2.2, "facecolor": "white"})
            ax.add_artist(box)
        else:
            ax.scatter(*pos[i], s=120, color="white", edgecolor=ring, linewidth=2.2, zorder=4)
        ax.annotate(s, pos[i], xytext=(0, 24), textcoords="offset points", ha="center", fontsize=8,
                    color=ring, zorder=6)
    pad = 0.12
    ax.set_xlim(pos[:, 0].min() - pad, pos[:, 0].max() + pad)
    ax.set_ylim(pos[:, 1].min() - pad, pos[:, 1].max() + pad)
    how = f", auto {result.decision.confidence:.2f}" if result.decision else ""
    ax.set_title(
        title or f"{result.cycle} cycle{how}: {len(result.order)} of {len(ids)} snapshots on the "
        f"motion path, energy {result.energy.total:.3f}"
        + ("" if result.converged else " (NOT converged)"),
        fontsize=11,
    )
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color="black", lw=3, label="motion path"),
        Line2D([], [], color="tab:blue", lw=1.2, ls="--", label="spanning tree"),
        Line2D([], [], color="tab:green", marker="s", ls="", mfc="white", mew=2, label="extremes"),
        Line2D([], [], color="tab:red", marker="s", ls="", mfc="white", mew=2, label="outliers"),
    ]
    ax.legend(handles=handles, loc="lower right", fontsize=8, frameon=False)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Software": None})
    return buf.getvalue()
