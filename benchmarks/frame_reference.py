"""The reference of ``bench_frame``: the frame as the renderer made it before the box warps
(issue 19), from the package's public pieces, to time and compare beside it.

Each in-between is warped on the whole canvas with float64 splines
(:func:`zoopraxis.warp.spline_maps` and two :func:`zoopraxis.warp.warp_picture`) and blended;
each sprite is laid with numpy, its blur positions accumulated by ``cv2.warpAffine`` into its
box of the frame.
"""

import cv2
import numpy as np

from zoopraxis.warp import premultiply, spline_maps, warp_picture


def reference_sprite(lib, a, b, s, cache):
    """The whole-canvas premultiplied in-between of ``a`` and ``b`` at ``s`` (the library's
    settings), the snapshots premultiplied once into ``cache``."""
    for sid in (a, b):
        if sid not in cache:
            cache[sid] = premultiply(lib.pictures[sid])
    if s <= 1e-6 or a == b or s >= 1 - 1e-6:
        return cache[a if s < 0.5 or a == b else b]
    pa, pb = lib.points[a], lib.points[b]
    ma, mb = spline_maps((1 - s) * pa + s * pb, (pa, pb), lib.shape, smoothing=lib.smoothing, step=lib.step)
    w = s
    if lib.dissolve < 1:
        w = float(np.clip((s - 0.5) / lib.dissolve + 0.5, 0.0, 1.0))
        w = w * w * (3 - 2 * w)
    return cv2.addWeighted(warp_picture(cache[a], ma, premultiplied=True), 1 - w,
                           warp_picture(cache[b], mb, premultiplied=True), w, 0.0)


def reference_frame(background, individuals, lib, t, *, fps=25.0, blur=1, shutter=0.5, cache=None):
    """One RGB ``uint8`` frame the former way (``coat="morph"`` individuals)."""
    cache = {} if cache is None else cache
    frame = np.multiply(np.asarray(background, np.float32), 255.0, dtype=np.float32)
    h, w = frame.shape[:2]
    laid = []
    for ind in individuals:
        a, b, s = ind.pose_at(t)
        sprite = reference_sprite(lib, a, b, s, cache)
        offsets = [0.0] if blur == 1 else (np.linspace(0.0, 1.0, blur) - 0.5) * shutter / fps
        transforms = [ind.transform_at(t + dt) for dt in offsets]
        ys, xs = np.nonzero(sprite[..., 3] > 0)
        box = np.array([[xs.min(), ys.min()], [xs.max() + 1, ys.min()], [xs.min(), ys.max() + 1],
                        [xs.max() + 1, ys.max() + 1]], float)
        mid = transforms[len(transforms) // 2]
        laid.append(((box @ mid[:, :2].T + mid[:, 2])[:, 1].max(), sprite, transforms, box))
    for _, sprite, transforms, box in sorted(laid, key=lambda x: x[0]):
        corners = np.vstack([box @ m[:, :2].T + m[:, 2] for m in transforms])
        x0, y0 = np.floor(corners.min(0)).astype(int) - 1
        x1, y1 = np.ceil(corners.max(0)).astype(int) + 1
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if x1 <= x0 or y1 <= y0:
            continue
        acc = np.zeros((y1 - y0, x1 - x0, 4), np.float32)
        for m in transforms:
            local = m.copy()
            local[:, 2] -= (x0, y0)
            acc += cv2.warpAffine(sprite, local, (x1 - x0, y1 - y0), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        acc /= len(transforms)
        roi = frame[y0:y1, x0:x1]
        roi *= 1.0 - acc[..., 3:4] / 255.0
        roi += acc[..., :3]
    return cv2.convertScaleAbs(frame)
