"""A picture of a 3D model: the mesh rendered from two viewpoints, each part in its own colour.

Conventions: the mesh is in metres, right-handed, Y up, +Z toward the viewer of the source
picture (:mod:`zoopraxis.body._mesh`). The first view looks along -Z, as the camera of the
picture did; the second turns the model ``turn_deg`` degrees about Y and looks down on it a little.
"""

from __future__ import annotations

import io

import numpy as np

from zoopraxis.body._mesh import Mesh
from zoopraxis.export._colours import TAB10
from zoopraxis.viz._raster import rasterise


def _render(mesh: Mesh, rotation: np.ndarray, light: np.ndarray, width: int, height: int,
            fit: tuple[np.ndarray, float] | None = None) -> np.ndarray:
    """An ``(height, width, 4)`` float RGBA picture of ``mesh`` turned by ``rotation`` (rows:
    screen right, screen up, toward the eye), orthographic: a depth buffer, Gouraud-shaded
    Lambert light, each part in its own colour (:mod:`zoopraxis.export._colours`); alpha 0 off
    the model. ``fit``: the screen point ``(x, y)`` (metres, rotated) at the picture's centre
    and the pixels per metre; None: the model fitted to the picture."""
    v = mesh.vertices @ rotation.T
    nrm = mesh.normals @ rotation.T
    lit = 0.3 + 0.7 * np.clip(nrm @ light, 0.0, 1.0)
    base = TAB10[mesh.vertex_part % len(TAB10)]
    colour = base * lit[:, None]
    if fit is None:
        lo, hi = v[:, :2].min(axis=0), v[:, :2].max(axis=0)
        f = 0.92 * min(width / max(hi[0] - lo[0], 1e-9), height / max(hi[1] - lo[1], 1e-9))
        centre = 0.5 * (lo + hi)
    else:
        centre, f = np.asarray(fit[0], np.float64), float(fit[1])
    px = (v[:, 0] - centre[0]) * f + 0.5 * width   # x right, pixel centres at integers + 0.5
    py = (centre[1] - v[:, 1]) * f + 0.5 * height  # rows down
    out = rasterise(px.astype(np.float64), py.astype(np.float64), v[:, 2].astype(np.float64),
                    np.ascontiguousarray(colour, np.float64), np.ascontiguousarray(mesh.faces, np.int64),
                    int(width), int(height))
    return np.clip(out, 0.0, 1.0)


def _rotation(turn_deg: float, tilt_deg: float) -> np.ndarray:
    """Turn about Y then tilt about X, both in degrees (the view a person picks)."""
    a, b = np.radians(turn_deg), np.radians(tilt_deg)
    about_y = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    about_x = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    return about_x @ about_y


def model_preview(mesh: Mesh, *, size: tuple[int, int] = (960, 420), turn_deg: float = 55.0,
                  tilt_deg: float = 25.0) -> bytes:
    """PNG bytes: ``mesh`` shaded from the source picture's viewpoint and from a turned one.

    Parameters
    ----------
    mesh : Mesh
        The model (metres, right-handed, Y up).
    size : (int, int), keyword-only
        Width and height of the picture in pixels.
    turn_deg, tilt_deg : float, keyword-only
        The second view: degrees turned about the vertical axis, then tilted to look down
        (degrees, as a person picks a view).

    Returns
    -------
    bytes
        An RGB PNG with a title per view and the model's size in metres.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    light = np.array([-0.5, 0.7, 0.5])
    light /= np.linalg.norm(light)
    views = [("as photographed", np.eye(3)),
             (f"turned {turn_deg:g}°, from {tilt_deg:g}° above", _rotation(turn_deg, tilt_deg))]
    dpi = 100
    fig, axes = plt.subplots(1, 2, figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    w, h = size[0] // 2, int(size[1] * 0.85)
    for ax, (title, rot) in zip(axes, views):
        big = _render(mesh, rot, light, 2 * w, 2 * h)  # twice the size, then averaged: smooth edges
        small = big.reshape(h, 2, w, 2, 4).mean(axis=(1, 3))
        ax.imshow(small, interpolation="none")
        ax.set_axis_off()
        ax.set_title(title, fontsize=9)
    extent = mesh.bounds[1] - mesh.bounds[0]
    fig.suptitle(f"{mesh.name}: {len(mesh.parts)} part(s), {len(mesh.faces)} triangles, "
                 f"{extent[0]:.2f} x {extent[1]:.2f} x {extent[2]:.2f} m", fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()
