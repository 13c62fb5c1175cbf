"""Triangle rasterisation with a depth buffer (numba): the inner loop of the previews.

Conventions: screen points ``(px, py)`` in pixels of the picture, ``px`` right and ``py``
down, pixel centres at integers + 0.5; a larger ``z`` is nearer the eye. Pictures are
``[row, col]``.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def rasterise(px, py, z, colour, faces, width, height):  # pragma: no cover - compiled
    """``(height, width, C + 1)`` float64: each triangle's ``C`` channels (RGB, or RGB and
    more, such as world coordinates) interpolated from its vertices' (Gouraud), the nearest
    triangle kept per pixel, then coverage (1 where a triangle lies, 0 where none does).

    Parameters
    ----------
    px, py, z : (V,) float64
        Screen position and depth of each vertex.
    colour : (V, C) float64
        The channels per vertex (RGB first, for a picture).
    faces : (F, 3) int64
        Vertex indices.
    width, height : int
        The picture's size.

    Returns
    -------
    (height, width, C + 1) float64
    """
    nc = colour.shape[1]
    out = np.zeros((height, width, nc + 1))
    depth = np.full((height, width), -np.inf)
    for f in range(faces.shape[0]):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        x0, x1, x2 = px[a], px[b], px[c]
        y0, y1, y2 = py[a], py[b], py[c]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        if abs(area) < 1e-12:
            continue
        c0 = max(int(np.floor(min(x0, x1, x2))), 0)
        c1 = min(int(np.ceil(max(x0, x1, x2))), width)
        r0 = max(int(np.floor(min(y0, y1, y2))), 0)
        r1 = min(int(np.ceil(max(y0, y1, y2))), height)
        for r in range(r0, r1):
            gy = r + 0.5
            for col in range(c0, c1):
                gx = col + 0.5
                w1 = ((gx - x0) * (y2 - y0) - (x2 - x0) * (gy - y0)) / area
                w2 = ((x1 - x0) * (gy - y0) - (gx - x0) * (y1 - y0)) / area
                w0 = 1.0 - w1 - w2
                if w0 < 0 or w1 < 0 or w2 < 0:
                    continue
                zz = w0 * z[a] + w1 * z[b] + w2 * z[c]
                if zz <= depth[r, col]:
                    continue
                depth[r, col] = zz
                for k in range(nc):
                    out[r, col, k] = w0 * colour[a, k] + w1 * colour[b, k] + w2 * colour[c, k]
                out[r, col, nc] = 1.0
    return out
