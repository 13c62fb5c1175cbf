"""zoopraxis render PROJECT: a clip of the project's picture, decoded again."""

import numpy as np

from conftest import where_the_motion_says

from zoopraxis.cli.main import main
from zoopraxis.errors import InputFileError
from zoopraxis.io import read_animation


def test_render_writes_clips_that_move_and_loop(gallop, capsys):
    # 6 gallop frames on the path (a full cycle of ~3 steps a frame), 1 cycle a second,
    # 2 seconds at 10 fps: the clip holds whole cycles, so it loops seamlessly
    assert main(["render", str(gallop), "--format", "gif,apng,png", "--fps", "10", "--seconds", "2",
                 "--rate", "1", "--blur", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("wrote:") == 3
    frames, fps = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 20 and abs(fps - 10) < 1e-6 and frames[0].shape[:2] == (300, 400)
    seq, _ = read_animation(gallop / "out" / "frames")
    assert len(seq) == 20 and all(np.array_equal(a, b) for a, b in zip(seq, frames))  # the same frames
    steps = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-1], frames[1:])]
    assert min(steps) > 0  # every frame moves
    wrap = np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean()
    # the last-to-first step is an ordinary step: as large as the first one, which covers the
    # same stretch of the cycle, and no larger than the others (they vary, because frames
    # that fall on a snapshot are sharp and in-betweens carry some cross-dissolve)
    assert abs(wrap - steps[0]) <= 0.1 * steps[0] and wrap <= 1.05 * max(steps)
    gif, _ = read_animation(gallop / "out" / "animation.gif")
    assert len(gif) == 20
    # the GIF holds the same pictures in the same order (a palette of 256 colours: a little
    # off): each of its frames is nearest its own, and far from the frames half a cycle away
    off = np.array([[np.abs(g[..., :3].astype(int) - f[..., :3].astype(int)).mean() for f in frames] for g in gif])
    own = np.diag(off)
    assert own.max() < 4.0, own  # measured 2.6-2.7 levels of 255
    for k in range(20):
        assert own[k] <= off[k].min() + 1e-9 and own[k] < 0.25 * off[k, (k + 5) % 20], (k, off[k])
    # no trajectory: the horse gallops where it stands, so frames a whole cycle apart (10)
    # show the same pose at the same place
    assert max(np.abs(frames[k].astype(int) - frames[k + 10].astype(int)).mean() for k in range(10)) < 0.5


def test_render_refuses_an_unknown_format(gallop, capsys):
    assert main(["render", str(gallop), "--format", "avi"]) == 2
    assert "unknown format 'avi'" in capsys.readouterr().err
    assert not (gallop / "out" / "animation.avi").exists()


def test_render_follows_the_project_trajectory(gallop, capsys):
    import json
    from dataclasses import replace

    from zoopraxis.io import Animation, Motion, load_project, parse_project, save_project

    project = load_project(gallop)
    assert main(["refine", str(gallop)]) == 0
    ref = json.loads((gallop / "out" / "refined" / "refined.json").read_text())["reference"]
    walk = Motion(trajectory=((0.0, 150.0), (400.0, 150.0)), end="wrap", speed=40.0, offset=100.0)
    save_project(replace(project, animation=Animation(fps=10, seconds=1.1, rate=1.0, blur=1, individuals={ref: walk})))
    assert main(["render", str(gallop), "--format", "apng"]) == 0
    frames, _ = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 11

    def tail_x(f):  # the tail's end: the horse is dark on the (white, inpainted) background
        return np.flatnonzero((f[..., :3].mean(-1) < 128).sum(0) > 3)[0]  # (its head leaves the frame)

    # one whole cycle later the pose is the same again, 40 px further along
    assert abs(tail_x(frames[10]) - tail_x(frames[0]) - 40.0) <= 1.0
    # a bad key in the animation settings names itself
    doc = json.loads((gallop / "project.json").read_text())
    doc["animation"]["individuals"][ref]["end"] = "bounce"
    import pytest

    with pytest.raises(InputFileError, match=f"animation.individuals.{ref}.end"):
        parse_project(doc, gallop)
    doc["animation"]["individuals"] = {"nobody": {}}
    with pytest.raises(InputFileError, match="no snapshot has this id"):
        parse_project(doc, gallop)


def test_anchored_walkers_cover_their_stride_and_pick_the_direction(gallop, capsys):
    import json
    from dataclasses import replace

    from zoopraxis.io import Animation, Motion, load_project, save_project
    from zoopraxis.project.render import anchored_loop, played, refined_library
    from zoopraxis.render import Trajectory

    assert played(("a", "b", "c", "d"), True) == ("a", "d", "c", "b") and played(("a", "b"), True) == ("a", "b")
    save_project(replace(load_project(gallop), cycle="full"))  # a half cycle's ping-pong reads the same both ways
    assert main(["refine", str(gallop)]) == 0
    refined, library = refined_library(gallop)
    motion = json.loads((gallop / "out" / "motion.json").read_text())
    ref = refined.reference
    loop = tuple(motion["sequences"][ref]["loop"])
    placement = refined.snapshots[ref].rest
    right = Trajectory.from_points([(0.0, 150.0), (1000.0, 150.0)])
    left = Trajectory.from_points([(1000.0, 150.0), (0.0, 150.0)])
    cache = {}
    to_right, track = anchored_loop(library, loop, right, 0.0, placement, cache)
    to_left, _ = anchored_loop(library, loop, left, 0.0, placement, cache)
    assert to_right[0] == to_left[0] == loop[0] and to_right != to_left  # one of the two is played backwards
    stride = track.stride * track.scale(placement)
    assert stride > 20
    # one whole cycle later: one stride further along the trajectory, whatever the rate
    from zoopraxis.render import Individual

    horse = Individual(ref, loop=to_right, placement=placement, rate=2.0, trajectory=right, anchor=track)
    moved = horse.transform_at(0.75)[:, 2] - horse.transform_at(0.25)[:, 2]
    assert np.allclose(moved, [stride, 0.0], atol=1e-6)
    half = horse.transform_at(0.5)[0, 2] - horse.transform_at(0.25)[0, 2]
    assert 0 < half < stride  # and on the way, monotone
    # the render runs with anchored feet
    walk = Motion(trajectory=((0.0, 150.0), (1000.0, 150.0)), anchor=True, offset=100.0)
    save_project(replace(load_project(gallop), animation=Animation(fps=10, seconds=0.5, rate=1.0, blur=1,
                                                                   individuals={ref: walk})))
    assert main(["render", str(gallop), "--format", "apng"]) == 0
    frames, _ = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 5 and min(np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames, frames[1:])) > 0


def test_render_over_a_given_background(gallop, capsys):
    from dataclasses import replace

    from zoopraxis.io import Animation, load_project, save_project

    project = load_project(gallop)
    # a second picture of the project as the backdrop: another gallop frame, so the frame
    # shows two horses where the inpainted photograph shows one
    backdrop = project.images[-1]
    save_project(replace(project, animation=Animation(fps=5, seconds=0.4, blur=1, background=backdrop)))
    assert main(["render", str(gallop), "--format", "apng"]) == 0
    frames, _ = read_animation(gallop / "out" / "animation.apng")
    from zoopraxis.io import read_picture

    back = (read_picture(gallop / "images" / backdrop).rgb * 255).astype(np.uint8)
    dark_back = (back.mean(-1) < 128).sum()
    assert (frames[0][..., :3].mean(-1) < 128).sum() > dark_back  # the backdrop's horse, and ours on it
    doc = {**load_project(gallop).to_json(), "animation": {"background": "../elsewhere.png"}}
    import pytest

    from zoopraxis.io import parse_project

    with pytest.raises(InputFileError, match="animation.background"):
        parse_project(doc, gallop)


def test_marked_feet_anchor_the_walk(gallop, capsys):
    import json
    from dataclasses import replace

    import pytest

    from zoopraxis.io import Animation, Motion, load_project, parse_project, read_mask, save_project
    from zoopraxis.project.render import anchor_track, marked_feet, refined_library

    project = replace(load_project(gallop), cycle="full")
    feet = {}
    for s in project.snapshots:  # two feet a snapshot: the lowest points of its back and front halves
        m = read_mask(gallop / s.mask)
        ys, xs = np.nonzero(m)
        mid = np.median(xs)
        feet[s.id] = tuple((float(xs[half][np.argmax(ys[half])]), float(ys[half].max()))
                           for half in (xs < mid, xs >= mid))
    save_project(replace(project, feet=feet))
    assert main(["refine", str(gallop)]) == 0
    project = load_project(gallop)
    refined, library = refined_library(gallop)
    canvas = marked_feet(project, refined)
    loop = refined.order
    track = anchor_track(library, loop, {}, feet=canvas)
    for k, sid in enumerate(loop):  # the track uses the marked feet, moved at most a few px onto the silhouette
        assert len(track.feet[k]) == 2
        assert np.abs(np.sort(track.feet[k].xy[:, 0]) - np.sort(canvas[sid][:, 0])).max() < 6.0
    ref = refined.reference
    # every frame on a snapshot: as many frames a second as the loop has steps (rate 1)
    steps = len(json.loads((gallop / "out" / "motion.json").read_text())["sequences"][ref]["loop"])
    walk = Motion(trajectory=((0.0, 150.0), (1000.0, 150.0)), anchor=True, offset=100.0)
    save_project(replace(project, animation=Animation(fps=steps, seconds=1.0, blur=1, individuals={ref: walk})))
    assert main(["render", str(gallop), "--format", "apng"]) == 0
    frames, fps = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == steps
    # the horse is where its anchored walk puts it: each frame's horse has the extent of
    # its snapshot moved along the trajectory (measured: within 1 px while it is in the
    # picture, up to 9 px at the tail once its head has left it)
    checks = where_the_motion_says(gallop, frames, fps)
    inside = [(e, seen) for e, seen, whole in checks if whole]
    assert len(inside) >= 2
    for e, seen in inside:
        assert np.abs(np.subtract(e, seen)).max() <= 2, (e, seen)
    tails = [(e[0], seen[0]) for e, seen, _ in checks if e is not None and e[0] < frames[0].shape[1] - 60]
    assert len(tails) >= 4 and all(abs(a - b) <= 12 for a, b in tails), tails
    assert all(b[1] > a[1] for a, b in zip(tails, tails[1:]))  # on to the right, frame by frame
    # bad marks name the key
    raw = json.loads((gallop / "project.json").read_text())
    raw["feet"][ref] = raw["feet"][ref][:1]
    with pytest.raises(InputFileError, match="same number of feet"):
        parse_project(raw, gallop)
    raw = json.loads((gallop / "project.json").read_text())
    raw["feet_pairs"] = [[0, 5]]
    with pytest.raises(InputFileError, match="feet_pairs"):
        parse_project(raw, gallop)


def test_loop_lengthens_the_clip_to_whole_cycles(gallop, capsys):
    from dataclasses import replace

    from zoopraxis.io import Animation, Motion, load_project, save_project

    project = load_project(gallop)
    assert main(["refine", str(gallop)]) == 0
    import json

    ref = json.loads((gallop / "out" / "refined" / "refined.json").read_text())["reference"]
    # 1.25 cycles a second and a 400 px wrapping track at 250 px/s: whole cycles and laps
    # first meet at 1.6 s (2 cycles, 1 lap); asked for 1 s
    track = Motion(trajectory=((0.0, 150.0), (400.0, 150.0)), end="wrap", speed=250.0, offset=100.0)
    save_project(replace(project, animation=Animation(fps=10, seconds=1.0, rate=1.25, blur=1, individuals={ref: track})))
    assert main(["render", str(gallop), "--format", "apng", "--loop"]) == 0
    frames, _ = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 16
    steps = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-1], frames[1:])]
    wrap = np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean()
    # about a typical step (they vary 7-27 here: frames on a snapshot are sharper) ...
    assert wrap <= 1.25 * max(steps)
    assert main(["render", str(gallop), "--format", "apng", "--no-loop"]) == 0
    plain, _ = read_animation(gallop / "out" / "animation.apng")
    assert len(plain) == 10

    def tail(f):  # the horse's left end: it is dark on the inpainted white
        return np.flatnonzero((f[..., :3].mean(-1) < 128).sum(0) > 3)[0]

    # ... and the horse steps on by one frame's 25 px from the last frame to the first,
    # where the 1 s clip jumps back 225 px
    assert abs(tail(frames[0]) - tail(frames[-1]) - 25) <= 6
    assert tail(plain[0]) - tail(plain[-1]) < -150


def test_render_over_a_background_clip(gallop, capsys):
    from dataclasses import replace

    from zoopraxis.io import Animation, load_project, save_project, write_animation

    project = load_project(gallop)
    # a 4-frame clip of plain colours as the backdrop, 2 frames a second: it plays on
    clip = [np.full((30, 40, 3), c, np.uint8) for c in (40, 90, 140, 190)]
    write_animation(clip, gallop / "images" / "sky.gif", fps=2)
    save_project(replace(project, animation=Animation(fps=4, seconds=1.0, blur=1, background="sky.gif")))
    assert main(["render", str(gallop), "--format", "apng"]) == 0
    frames, _ = read_animation(gallop / "out" / "animation.apng")
    corner = [int(f[2, 2, 0]) for f in frames]  # a corner no horse reaches
    assert corner == [40, 40, 90, 90]
