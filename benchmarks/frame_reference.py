"""The references of ``bench_frame``, to time and compare beside it.

``reference_frame``: the frame as the renderer made it before the box warps (issue 19), from
the package's public pieces. Each in-between is warped on the whole canvas with float64
splines (:func:`zoopraxis.warp.spline_maps` and two :func:`zoopraxis.warp.warp_picture`) and
blended; each sprite is laid with numpy, its blur positions accumulated by ``cv2.warpAffine``
into its box of the frame.

``main_frame``: the frame as main made it with the box warps, before the one-pass loops (see
there): main's frames on the demo herd to within 1 level. It calls this branch's spline fit
and trajectory look-ups, which give main's floats a little faster, so its time is somewhat
under main's own (time main's checkout for that).
"""

import cv2
import numpy as np

from zoopraxis.render._composite import over
from zoopraxis.warp import premultiply, spline_maps, warp_picture
from zoopraxis.warp._box import remap_box, upsample_box
from zoopraxis.warp._point_warp import spline_nodes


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


# The frame as main made it before the one-pass loops (issue 19's first part): the same box
# warps, but the reach box and the visible boxes in numpy, the enlarged maps copied before
# each cv2.remap, every blur placement summed by cv2.add and the whole frame composited.


def numpy_visible_box(picture):
    """``zoopraxis.warp._box.visible_box`` as main had it (numpy)."""
    alpha = picture[..., 3] > 0
    cols, rows = np.flatnonzero(alpha.any(0)), np.flatnonzero(alpha.any(1))
    if not len(cols):
        return 0, 0, 0, 0
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def numpy_reach_box(nodes, sources, shape, step):
    """``zoopraxis.warp._box.reach_box`` as main had it (numpy)."""
    h, w = shape
    live = None
    for g, (bx0, by0, bx1, by1) in zip(nodes, sources):
        if bx1 <= bx0 or by1 <= by0:
            continue
        gx, gy = g[..., 0], g[..., 1]
        quads = [(gx[:-1, :-1], gy[:-1, :-1]), (gx[:-1, 1:], gy[:-1, 1:]), (gx[1:, :-1], gy[1:, :-1]),
                 (gx[1:, 1:], gy[1:, 1:])]
        lo_x = np.minimum.reduce([q[0] for q in quads])
        hi_x = np.maximum.reduce([q[0] for q in quads])
        lo_y = np.minimum.reduce([q[1] for q in quads])
        hi_y = np.maximum.reduce([q[1] for q in quads])
        cells = (hi_x > bx0 - 2.0) & (lo_x < bx1 + 1.0) & (hi_y > by0 - 2.0) & (lo_y < by1 + 1.0)
        live = cells if live is None else live | cells
    if live is None or not live.any():
        return 0, 0, 0, 0
    ri, ci = np.flatnonzero(live.any(1)), np.flatnonzero(live.any(0))
    half = (step - 1) / 2 - step
    y0, y1 = int(np.floor(ri[0] * step + half)), int(np.ceil((ri[-1] + 1) * step + half)) + 1
    x0, x1 = int(np.floor(ci[0] * step + half)), int(np.ceil((ci[-1] + 1) * step + half)) + 1
    return max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)


def main_at_box(morph, t):
    """``Morph.at_box`` as main had it: ``(picture, corner)`` of the reach box."""
    pa, pb = morph.pairs
    to = (1 - t) * pa + t * pb
    w = t
    if morph.dissolve < 1:
        w = float(np.clip((t - 0.5) / morph.dissolve + 0.5, 0.0, 1.0))
        w = w * w * (3 - 2 * w)
    used = [k for k, weight in enumerate((1 - w, w)) if weight > 0]
    pictures, boxes = (morph._a, morph._b), [numpy_visible_box(p) for p in (morph._a, morph._b)]
    nodes = spline_nodes(to, [morph.pairs[k] for k in used], morph.shape, smoothing=morph.smoothing, step=morph.step)
    box = numpy_reach_box(nodes, [boxes[k] for k in used], morph.shape, morph.step)
    x0, y0, x1, y1 = box
    if x1 <= x0 or y1 <= y0:
        return np.zeros((0, 0, 4), np.float32), (0, 0)
    warped = [remap_box(pictures[k], np.ascontiguousarray(upsample_box(g, box, morph.step)))
              for k, g in zip(used, nodes)]
    if len(used) == 1:
        return warped[0], (x0, y0)
    return cv2.addWeighted(warped[0], 1 - w, warped[1], w, 0.0), (x0, y0)


def main_frame(background, individuals, lib, t, *, fps=25.0, blur=1, shutter=0.5, cache=None):
    """One RGB ``uint8`` frame as main made it (``coat="morph"`` individuals)."""
    cache = {} if cache is None else cache
    frame = np.multiply(np.asarray(background, np.float32), 255.0, dtype=np.float32)
    h, w = frame.shape[:2]
    laid = []
    for ind in individuals:
        a, b, s = ind.pose_at(t)
        if s <= 1e-6 or a == b or s >= 1 - 1e-6:
            sid = a if s < 0.5 or a == b else b
            if sid not in cache:
                cache[sid] = premultiply(lib.pictures[sid])
            x0, y0, x1, y1 = numpy_visible_box(cache[sid])
            sprite, corner = cache[sid][y0:y1, x0:x1], (x0, y0)
        else:
            sprite, corner = main_at_box(lib._morph(a, b), s)
        offsets = [0.0] if blur == 1 or shutter == 0 else (np.linspace(0.0, 1.0, blur) - 0.5) * shutter / fps
        transforms = ind.transforms_at(t + np.asarray(offsets))
        bx0, by0, bx1, by1 = numpy_visible_box(sprite)
        if bx1 <= bx0:
            continue
        box = np.array([[bx0, by0], [bx1, by0], [bx0, by1], [bx1, by1]], float) + corner
        mid = transforms[len(transforms) // 2]
        laid.append(((box @ mid[:, :2].T + mid[:, 2])[:, 1].max(), sprite, transforms, box, corner))
    for _, sprite, transforms, box, corner in sorted(laid, key=lambda x: x[0]):
        corners = np.vstack([box @ m[:, :2].T + m[:, 2] for m in transforms])
        x0, y0 = np.floor(corners.min(0)).astype(int) - 1
        x1, y1 = np.ceil(corners.max(0)).astype(int) + 1
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if x1 <= x0 or y1 <= y0:
            continue
        acc = tmp = None
        for k, m in enumerate(transforms):
            local = m.copy()
            local[:, 2] += m[:, :2] @ np.asarray(corner, float) - (x0, y0)
            warped = cv2.warpAffine(sprite, local, (x1 - x0, y1 - y0), dst=tmp, flags=cv2.INTER_LINEAR,
                                    borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            if k == 0:
                acc, tmp = warped.copy(), warped
            else:
                cv2.add(acc, warped, dst=acc)
        over(frame, acc, (x0, y0), 1.0 / len(transforms))
    return cv2.convertScaleAbs(frame)
