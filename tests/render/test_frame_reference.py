"""The fast frame (sprites on the box they reach, float32 spline kernel, one-pass
compositing) against a plain reference written here: each in-between warped on the whole
canvas with float64 splines (:func:`zoopraxis.warp.spline_maps`), and laid with numpy over
every blur position, as the renderer did before."""

import cv2
import numpy as np

from zoopraxis.render._animate import Individual, PoseLibrary, render_frame
from zoopraxis.render._trajectory import Trajectory
from zoopraxis.warp import premultiply, spline_maps, warp_picture

H, W = 90, 120


def _horse(cx, cy, rx, ry, colour, phase):
    yy, xx = np.mgrid[:H, :W]
    pic = np.zeros((H, W, 4), np.uint8)
    body = ((xx - cx) / rx) ** 2 + ((yy - cy) / ry) ** 2 <= 1
    leg = (np.abs(xx - cx - 0.5 * rx * np.cos(phase)) < 3) & (yy > cy) & (yy < cy + 1.8 * ry)
    inside = body | leg
    pic[inside] = [*colour, 255]
    pic[inside, 1] = (xx[inside] * 5 + yy[inside] * 3) % 256  # texture: resampling shows
    theta = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    pts = np.c_[cx + rx * np.cos(theta), cy + ry * np.sin(theta)]
    return pic, pts


def _library():
    pics, pts = {}, {}
    for k, (cx, rx, colour) in enumerate([(55, 25, (220, 90, 30)), (62, 22, (200, 110, 40)),
                                          (58, 28, (180, 80, 60))]):
        pics[f"s{k}"], pts[f"s{k}"] = _horse(cx, 40, rx, 15, colour, k)
    return PoseLibrary(pics, pts, smoothing=10.0, dissolve=0.4)


def _reference_sprite(lib, ind, t):
    a, b, s = ind.pose_at(t)
    if ind.coat == "own":
        if ind.id == a and s <= 1e-6:
            return premultiply(lib.pictures[ind.id])
        target = (1 - s) * lib.points[a] + s * lib.points[b]
        (xy,) = spline_maps(target, [lib.points[ind.id]], lib.shape, smoothing=lib.smoothing, step=lib.step)
        return warp_picture(premultiply(lib.pictures[ind.id]), xy, premultiplied=True)
    if s <= 1e-6 or a == b or s >= 1 - 1e-6:
        return premultiply(lib.pictures[a if s < 0.5 or a == b else b])
    pa, pb = lib.points[a], lib.points[b]
    ma, mb = spline_maps((1 - s) * pa + s * pb, (pa, pb), lib.shape, smoothing=lib.smoothing, step=lib.step)
    w = float(np.clip((s - 0.5) / lib.dissolve + 0.5, 0.0, 1.0))
    w = w * w * (3 - 2 * w)
    return ((1 - w) * warp_picture(premultiply(lib.pictures[a]), ma, premultiplied=True)
            + w * warp_picture(premultiply(lib.pictures[b]), mb, premultiplied=True)).astype(np.float32)


def _reference_frame(bg, individuals, lib, t, blur, fps=25.0, shutter=0.5):
    frame = bg.astype(np.float32) * 255
    laid = []
    for ind in individuals:
        sprite = _reference_sprite(lib, ind, t)
        offsets = [0.0] if blur == 1 else (np.linspace(0, 1, blur) - 0.5) * shutter / fps
        transforms = [_reference_transform(ind, t + dt) for dt in offsets]
        ys, xs = np.nonzero(sprite[..., 3] > 0)
        box = np.array([[xs.min(), ys.min()], [xs.max() + 1, ys.min()], [xs.min(), ys.max() + 1],
                        [xs.max() + 1, ys.max() + 1]], float)
        mid = transforms[len(transforms) // 2]
        laid.append(((box @ mid[:, :2].T + mid[:, 2])[:, 1].max(), sprite, transforms))
    for _, sprite, transforms in sorted(laid, key=lambda x: x[0]):
        acc = np.zeros_like(frame[..., :1].repeat(4, -1))
        for m in transforms:
            acc += cv2.warpAffine(sprite, m, (frame.shape[1], frame.shape[0]), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        acc /= len(transforms)
        frame = frame * (1 - acc[..., 3:4] / 255) + acc[..., :3]
    return np.clip(np.round(frame), 0, 255).astype(np.uint8)


def _herd():
    track = Trajectory.from_points([[-60, 0], [260, 0]], end="wrap")
    curve = Trajectory.from_points([[20, 150], [120, 110], [220, 160]], smooth=True)
    out = []
    for k in range(7):
        k_scale = 0.5 + 0.12 * k
        placement = np.array([[k_scale, 0, 10 + 25 * k], [0, k_scale, 20 + 12 * k]])
        out.append(Individual(f"s{k % 3}", loop=("s0", "s1", "s2"), lead_in=("s1",) if k == 2 else (),
                              placement=placement, rate=1.3 + 0.2 * k, start=0.11 * k,
                              trajectory=curve if k in (3, 5) else track, speed=40.0 + 9 * k, follow=k == 3,
                              scale_end=1.4 if k == 5 else 1.0, coat="own" if k == 4 else "morph"))
    return out


def test_frames_match_the_whole_canvas_float64_reference():
    lib, herd = _library(), _herd()
    yy, xx = np.mgrid[:220, :320]
    bg = np.dstack([xx / 320, yy / 220, 0.5 + 0 * xx]).astype(np.float32)
    diffs = []
    for blur in (1, 5):
        for t in np.linspace(0, 2, 9):
            got = render_frame(bg, herd, lib, float(t), blur_samples=blur)
            ref = _reference_frame(bg, herd, lib, float(t), blur)
            d = np.abs(got.astype(int) - ref.astype(int))
            diffs.append(d)
            assert d.max() <= 3, (blur, t, d.max())
            assert (d > 0).mean() < 0.01
    d = np.stack(diffs)
    assert d.mean() < 0.01
    moved = np.abs(render_frame(bg, herd, lib, 0.0).astype(int) - render_frame(bg, herd, lib, 0.5).astype(int))
    assert moved.mean() > 1.0  # the herd shows and moves: the comparison is not of empty frames


def _reference_transform(ind, t):
    """The canvas-to-picture map at ``t``, one time at a time (the renderer's former code)."""
    m = np.asarray(ind.placement, dtype=np.float64).copy()
    d = ind.offset + ind.speed * (t + ind.start)
    traj = ind.trajectory
    shift = traj.position(d) - traj.position(ind.offset)
    if ind.follow:
        angle = float(traj.heading(d) - traj.heading(ind.offset))
        pivot = traj.position(ind.offset)
        c, s = np.cos(angle), np.sin(angle)
        rot = np.array([[c, -s], [s, c]])
        m = np.hstack([rot @ m[:, :2], (rot @ (m[:, 2] - pivot) + pivot)[:, None]])
    m[:, 2] += shift
    if ind.scale_end != 1.0:
        size = lambda f: 1.0 + (ind.scale_end - 1.0) * f  # noqa: E731
        k = float(size(traj.fraction(d)) / size(traj.fraction(ind.offset)))
        pivot = traj.position(d)
        m = np.hstack([k * m[:, :2], (k * (m[:, 2] - pivot) + pivot)[:, None]])
    return m


def test_blur_transforms_at_once_are_the_one_at_a_time_maps():
    for ind in _herd():
        times = 0.7 + np.linspace(-0.01, 0.01, 5)
        ref = [_reference_transform(ind, float(t)) for t in times]
        assert np.allclose(ind.transforms_at(times), ref, atol=1e-9)
        assert np.allclose(ind.transform_at(0.7), ref[2], atol=1e-9)


def test_a_stack_laid_by_over_equals_cv2_add_then_over():
    from zoopraxis.render._composite import over

    rng = np.random.default_rng(3)
    stack = (rng.random((5, 12, 17, 4)) * 60).astype(np.float32)
    stack[:, :4] = 0  # fully transparent rows: left as they are
    stack[..., :3] = np.minimum(stack[..., :3], stack[..., 3:])  # premultiplied
    base = (rng.random((30, 40, 3)) * 255).astype(np.float32)
    summed = stack[0].copy()
    for s in stack[1:]:
        cv2.add(summed, s, dst=summed)  # the renderer's former accumulation
    one, many = base.copy(), base.copy()
    over(one, summed, (9, 7), 0.2)
    over(many, stack, (9, 7), 0.2)
    assert np.array_equal(one, many)
    a = summed[..., 3:] * np.float32(0.2) / 255
    expect = base[7:19, 9:26] * (1 - a) + summed[..., :3] * np.float32(0.2)
    assert np.abs(many[7:19, 9:26] - expect).max() < 1e-3  # the over formula itself
    assert np.array_equal(many[:7], base[:7]) and np.array_equal(many[7:11, 9:26], base[7:11, 9:26])


def test_backdrop_made_once_gives_the_same_frames_and_the_rest_is_its_rounding():
    from zoopraxis.render import Backdrop

    lib, herd = _library(), _herd()
    yy, xx = np.mgrid[:220, :320]
    bg = np.dstack([xx / 320, yy / 220, 0.5 + 0 * xx]).astype(np.float32)
    ready = Backdrop.of(bg)
    assert ready.levels.dtype == np.float32 and np.array_equal(ready.levels, bg * np.float32(255))
    assert np.array_equal(ready.rgb8, np.clip(np.round(bg * 255.0), 0, 255).astype(np.uint8))
    for t in (0.0, 0.7, 1.3):
        plain = render_frame(bg, herd, lib, t, blur_samples=3)
        assert np.array_equal(render_frame(ready, herd, lib, t, blur_samples=3), plain)
        empty = render_frame(ready, [], lib, t)
        assert np.array_equal(empty, ready.rgb8) and empty is not ready.rgb8  # a copy: frames are the caller's
        assert (plain != ready.rgb8).any()


def test_a_scene_converts_its_still_background_once_and_never_reuses_another():
    from dataclasses import replace
    from pathlib import Path

    from zoopraxis.io import Animation
    from zoopraxis.project.render import Scene

    lib, herd = _library(), _herd()[:3]
    bg = np.full((220, 320, 3), 0.25, np.float32)
    scene = Scene(bg, herd, lib, Animation(blur=3), Path("."))
    first = scene.frame(0.4)
    kept = scene._ready["still"][1]
    assert np.array_equal(scene.frame(0.4), first) and scene._ready["still"][1] is kept
    assert np.array_equal(first, render_frame(bg, herd, lib, 0.4, blur_samples=3))
    other = replace(scene, background=np.full((220, 320, 3), 0.75, np.float32))
    assert np.array_equal(other.frame(0.4), render_frame(other.background, herd, lib, 0.4, blur_samples=3))
    assert not np.array_equal(other.frame(0.4), first)
