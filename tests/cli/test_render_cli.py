"""zoopraxis render PROJECT: a clip of the project's picture, decoded again."""

import numpy as np

from zoopraxis.cli.main import main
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
    assert len(seq) == 20 and np.array_equal(seq[0], frames[0])
    steps = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-1], frames[1:])]
    assert min(steps) > 0  # every frame moves
    wrap = np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean()
    # the last-to-first step is an ordinary step: as large as the first one, which covers the
    # same stretch of the cycle, and no larger than the others (they vary, because frames
    # that fall on a snapshot are sharp and in-betweens carry some cross-dissolve)
    assert abs(wrap - steps[0]) <= 0.1 * steps[0] and wrap <= 1.05 * max(steps)
    gif, _ = read_animation(gallop / "out" / "animation.gif")
    assert len(gif) == 20


def test_render_refuses_an_unknown_format(gallop, capsys):
    assert main(["render", str(gallop), "--format", "avi"]) == 2
    assert "unknown format 'avi'" in capsys.readouterr().err
    assert not (gallop / "out" / "animation.avi").exists()
