"""The checks of masks as arrays (zoopraxis.io._masks)."""

import doctest

import numpy as np
import pytest

import zoopraxis.io._masks
from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io import check_mask, fill_holes, largest_piece, mask_box


def test_check_mask_names_the_input_and_the_problem():
    m = np.zeros((4, 6), bool)
    m[1, 2] = True
    assert check_mask(m, (4, 6), name="a.png") is m
    assert check_mask(m, (4, 6, 3), name="a.png") is m  # a picture's shape with channels
    assert check_mask(m, name="a.png") is m  # emptiness only
    with pytest.raises(MaskError, match=r"^b\.png: the mask is 6x4 but its picture sky\.png is 8x5 \(width x height\)"):
        check_mask(m, (5, 8), name="b.png", picture="its picture sky.png")
    with pytest.raises(MaskError, match=r"^c\.png: the mask is empty \(no pixel is set\)$"):
        check_mask(np.zeros((4, 6), np.uint8), (4, 6), name="c.png")


def test_mask_box_is_closed_columns_then_rows():
    m = np.zeros((5, 8), bool)
    m[1:3, 2:7] = True
    assert mask_box(m) == (2, 1, 6, 2)  # (x0, y0, x1, y1): columns then rows, both corners inside
    x0, y0, x1, y1 = mask_box(m)
    assert m[y0 : y1 + 1, x0 : x1 + 1].sum() == m.sum()
    assert all(type(v) is int for v in mask_box(m.astype(np.uint8)))
    with pytest.raises(MaskError, match="empty"):
        mask_box(np.zeros((5, 5), bool))


def test_largest_piece_then_its_holes():
    m = np.zeros((12, 20), bool)
    m[1:9, 1:9] = True
    m[3:6, 3:6] = False  # a hole, 9 px
    m[4, 4] = True  # a speck in it: joins the piece when the hole is filled
    m[1:11, 12:18] = True  # 60 px: more than the ring (55 px), less than the square filled (64 px)
    assert largest_piece(m).sum() == 60  # chosen by its own pixels, then filled
    ring = m.copy()
    ring[:, 10:] = False
    assert largest_piece(ring).sum() == 64 and largest_piece(ring, fill_holes=False).sum() == 55
    assert (fill_holes(ring) == largest_piece(ring)).all()


def test_largest_piece_ties_connectivity_and_empty():
    m = np.zeros((6, 8), bool)
    m[4, 0] = m[0, 5] = True  # one pixel each: the one met first row by row wins
    assert np.argwhere(largest_piece(m)).tolist() == [[0, 5]]
    d = np.zeros((4, 4), bool)
    d[0, 0] = d[1, 1] = d[3, 3] = True  # two touch at a corner
    assert largest_piece(d).sum() == 2 and largest_piece(d, connectivity=4).sum() == 1
    assert not largest_piece(np.zeros((3, 3), bool)).any()
    with pytest.raises(ConfigError, match="connectivity"):
        largest_piece(d, connectivity=6)


def test_doctests():
    assert doctest.testmod(zoopraxis.io._masks).failed == 0
