"""Skeleton sequences from frames with their empty scene, from masks, and from midline files."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.errors import ConfigError, InputFileError, MaskError
from zoopraxis.motion import load_sequence, read_midlines, skeletons_from_masks


def test_frames_with_their_empty_scene(data_dir):
    """The free-swimming zebrafish larva (real empty background): it comes in at frame 5, so
    frames 0-4 are left out, and its head stays the same end from frame to frame."""
    seq = load_sequence(data_dir / "undulation/stytra_zebrafish/freeswim", n_points=20, head="right", fps=500,
                        limit=30)
    assert {0, 1, 2, 3, 4} <= set(seq.skipped) and seq.skipped[0] == "no animal in the frame"
    assert seq.points.shape[1:] == (20, 2) and len(seq.frames) >= 15
    heads, tails = seq.points[:, 0], seq.points[:, -1]
    # tracked head: each frame's head is nearer the previous head than the previous tail is
    step = np.linalg.norm(np.diff(heads, axis=0), axis=1)
    swap = np.linalg.norm(heads[1:] - tails[:-1], axis=1)
    assert (step < swap).all()


def test_head_tracking_on_synthetic_masks():
    """A bar that slides right: the head (started at the right end) stays at the right end."""
    masks = []
    for t in range(5):
        m = np.zeros((40, 120), bool)
        m[18:23, 10 + 5 * t: 70 + 5 * t] = True
        masks.append(m)
    seq = skeletons_from_masks(masks, n_points=10, head="right", fps=10)
    assert (seq.points[:, 0, 0] > seq.points[:, -1, 0]).all()
    assert np.allclose(np.diff(seq.points[:, 0, 0]), 5.0, atol=1.0)
    assert seq.speed() == pytest.approx(50.0 / 59.0, rel=0.1)  # 5 px a frame at 10 fps, 59 px long


def test_refusals(tmp_path):
    with pytest.raises(MaskError, match="usable skeletons"):
        skeletons_from_masks([np.zeros((10, 10), bool)] * 4, fps=10)
    bad = tmp_path / "m.csv"
    bad.write_text("frame,x,y\n1,2,3\n")
    with pytest.raises(InputFileError, match="expected the columns"):
        read_midlines(bad)
    with pytest.raises(InputFileError, match="expected a folder"):
        load_sequence(tmp_path / "none")
    (tmp_path / "masks").mkdir()
    with pytest.raises(InputFileError, match="no mask pictures"):
        load_sequence(tmp_path)
    from PIL import Image

    for i in range(3):
        m = np.zeros((20, 40), np.uint8)
        m[8:12, 5 + i: 30 + i] = 255
        Image.fromarray(m).save(tmp_path / "masks" / f"{i:05d}.png")
    with pytest.raises(ConfigError, match="--fps"):
        load_sequence(tmp_path)
    assert load_sequence(tmp_path, fps=12, n_points=5).points.shape == (3, 5, 2)


def test_frame_numbers_take_decimal_digits_only():
    """A superscript or circled digit is a digit (``str.isdigit``) that ``int`` refuses: a
    file named ``02².png`` is frame 2, not a crash (found by fuzzing, issue 17)."""
    from pathlib import Path

    from zoopraxis.motion._sequence import _frame_number

    assert _frame_number(Path("02\u00b2.png"), 7) == 2
    assert _frame_number(Path("\u2460\u00b3.png"), 7) == 7  # no decimal digit: the fallback
    assert _frame_number(Path("frame_0\u0663.png"), 7) == 3  # an Arabic-Indic three is decimal
