"""Morphing silhouettes cut into pieces by an occluder (issue 12): every piece takes part,
each pairs with its own counterpart, and nothing is drawn across the occluder's gap."""

import numpy as np
from conftest import disk

from zoopraxis.eval.metrics import mask_iou
from zoopraxis.io import read_mask, read_picture, to_uint8
from zoopraxis.shape import build_shape, mask_contour
from zoopraxis.shape._matching import piece_pairs
from zoopraxis.warp import morph


def _rgba(mask, value=120):
    return np.dstack([np.full(mask.shape + (3,), value, np.uint8), mask.astype(np.uint8) * 255])


def _walker(x, shape=(90, 160)):
    """A head and a body walking left behind a post at columns 80-89: three pieces."""
    m = disk(shape, (x, 40.0), 12.0) | disk(shape, (x + 50.0, 45.0), 28.0)
    m[:, 80:90] = False
    return m


def test_pieces_pair_with_their_counterparts():
    a, b = (build_shape(mask_contour(_walker(x), n_points=120)) for x in (40.0, 34.0))
    pairs = dict(piece_pairs(a, b))
    assert len(pairs) == 3 and len(set(pairs.values())) == 3
    # a piece's centre in one silhouette pairs with the nearest piece centre in the other
    for i, j in pairs.items():
        ca = a.xy[a.pieces == i].mean(0)
        cb = [b.xy[b.pieces == k].mean(0) for k in range(3)]
        assert j == int(np.argmin([np.linalg.norm(ca - c) for c in cb]))


def test_nothing_is_drawn_across_the_gap():
    a, b = _walker(40.0), _walker(32.0)
    mid = morph(_rgba(a), _rgba(b), [0.5])[0]
    gap = mid[:, 82:88, 3]
    assert gap.max() < 40, gap.max()  # the post's columns stay empty (both inputs are empty there)
    truth = _walker(36.0)
    assert mask_iou(mid[..., 3] > 127, truth) > 0.93


def test_rhino_behind_the_trunk(data_dir):
    """DAVIS rhino 64 and 70 (head and body on either side of a tree trunk) morphed: the
    middle in-between against frame 67 beats the nearer input by a clear margin, and the
    trunk's columns between head and body stay empty."""
    d = data_dir / "davis" / "rhino"

    def rgba(i):
        m = read_mask(d / "masks" / f"{i:05d}.png")
        return np.dstack([to_uint8(read_picture(d / "frames" / f"{i:05d}.jpg").rgb), m.astype(np.uint8) * 255]), m

    (a, ma), (b, mb) = rgba(64), rgba(70)
    assert mask_contour(ma).pieces == 2 and mask_contour(mb).pieces == 2
    mid = morph(a, b, [0.5])[0]
    truth = read_mask(d / "masks" / "00067.png")
    ours = mask_iou(mid[..., 3] > 127, truth)
    nearest = max(mask_iou(ma, truth), mask_iou(mb, truth))
    assert ours > nearest + 0.05, (ours, nearest)  # measured 0.959 against 0.871
    # the trunk: the columns between the head's right end and the body's left end in all three
    used = np.flatnonzero((ma | mb | truth).any(axis=0))
    gaps = np.flatnonzero(np.diff(used) > 1)
    assert len(gaps) == 1
    cols = np.arange(used[gaps[0]] + 1, used[gaps[0] + 1])
    assert len(cols) > 10
    assert mid[:, cols, 3].max() < 64
