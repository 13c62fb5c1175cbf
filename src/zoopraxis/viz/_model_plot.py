"""A picture of a 3D model: the mesh rendered from two viewpoints, each part in its own colour.

Conventions: the mesh is in metres, right-handed, Y up, +Z toward the viewer of the source
picture (:mod:`zoopraxis.body._mesh`). The first view looks along -Z, as the camera of the
picture did; the second turns the model ``turn_deg`` degrees about Y and looks down on it a little.
"""

from __future__ import annotations

import io

import numpy as np

from zoopraxis.body._mesh import Mesh


def _render(mesh: Mesh, rotation: np.ndarray, light: np.ndarray, width: int, height: int) -> np.ndarray:
    """An ``(height, width, 4)`` float RGBA picture of ``mesh`` turned by ``rotation`` (rows:
    screen right, screen up, toward the eye), orthographic, fitted to the picture: a depth
    buffer, Gouraud-shaded Lambert light, each part in its own colour; alpha 0 off the model."""
    from matplotlib import colormaps

    v = mesh.vertices @ rotation.T
    nrm = mesh.normals @ rotation.T
    lit = 0.3 + 0.7 * np.clip(nrm @ light, 0.0, 1.0)
    base = np.asarray(colormaps["tab10"](mesh.vertex_part % 10))[:, :3]
    colour = base * lit[:, None]
    lo, hi = v[:, :2].min(axis=0), v[:, :2].max(axis=0)
    f = 0.92 * min(width / max(hi[0] - lo[0], 1e-9), height / max(hi[1] - lo[1], 1e-9))
    centre = 0.5 * (lo + hi)
    px = (v[:, 0] - centre[0]) * f + 0.5 * width   # x right, pixel centres at integers + 0.5
    py = (centre[1] - v[:, 1]) * f + 0.5 * height  # rows down
    depth = np.full((height, width), -np.inf)
    out = np.zeros((height, width, 4))
    for a, b, c in mesh.faces:
        x = px[[a, b, c]]
        y = py[[a, b, c]]
        area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
        if abs(area) < 1e-12:
            continue
        c0, c1 = max(int(np.floor(x.min())), 0), min(int(np.ceil(x.max())), width)
        r0, r1 = max(int(np.floor(y.min())), 0), min(int(np.ceil(y.max())), height)
        if c0 >= c1 or r0 >= r1:
            continue
        gx, gy = np.meshgrid(np.arange(c0, c1) + 0.5, np.arange(r0, r1) + 0.5)
        w1 = ((gx - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (gy - y[0])) / area
        w2 = ((x[1] - x[0]) * (gy - y[0]) - (gx - x[0]) * (y[1] - y[0])) / area
        w0 = 1.0 - w1 - w2
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0)
        if not inside.any():
            continue
        z = w0 * v[a, 2] + w1 * v[b, 2] + w2 * v[c, 2]
        win = depth[r0:r1, c0:c1]
        near = inside & (z > win)
        if not near.any():
            continue
        win[near] = z[near]
        rgb = w0[near, None] * colour[a] + w1[near, None] * colour[b] + w2[near, None] * colour[c]
        out[r0:r1, c0:c1][near] = np.column_stack([rgb, np.ones(len(rgb))])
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
