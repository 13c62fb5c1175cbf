"""Refinement of snapshots cut into pieces by an occluder (issue 12): DAVIS rhino behind a
tree trunk, the head a separate piece from frame 56 on."""

import numpy as np
from conftest import cut_out

from zoopraxis.io import read_mask, read_picture
from zoopraxis.refine import RefineConfig, refine_sequence
from zoopraxis.shape import mask_contour


def test_rhino_pieces_are_refined_whole(data_dir):
    d = data_dir / "davis" / "rhino"
    frames = range(60, 76, 3)
    snaps = [cut_out(read_picture(d / "frames" / f"{f:05d}.jpg").rgb, read_mask(d / "masks" / f"{f:05d}.png"),
                     f"{f:05d}") for f in frames]
    assert all(mask_contour(s.rgba[..., 3] > 127).pieces >= 2 for s in snaps)
    r = refine_sequence(snaps, config=RefineConfig(pose="similarity"))
    for k, (s, picture) in enumerate(zip(snaps, r.pictures)):
        refined = picture[..., 3] > 127
        c = mask_contour(refined)
        # the head is still its own piece, with about the area it had (the pose step is a similarity)
        assert c.pieces >= 2, s.id
        scale = abs(np.linalg.det(r.affines[k][:, :2])) * r.scale ** 2
        before = np.sort([p.sum() for p in _pieces(s.rgba[..., 3] > 127)])[::-1]
        after = np.sort([p.sum() for p in _pieces(refined)])[::-1]
        assert abs(after[1] / (before[1] * scale) - 1) < 0.25, (s.id, after[:2], before[:2], scale)
        # and the trunk's gap is kept: every in-between column of the head and the body is empty
        cols = np.flatnonzero(refined.any(axis=0))
        assert np.diff(cols).max() > 10, s.id


def _pieces(mask):
    from scipy import ndimage

    lab, n = ndimage.label(mask, np.ones((3, 3)))
    return [lab == k for k in range(1, n + 1)]
