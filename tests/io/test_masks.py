"""The checks of masks as arrays (zoopraxis.io._masks)."""

import doctest

import numpy as np
import pytest

import zoopraxis.io._masks
from zoopraxis.errors import MaskError
from zoopraxis.io import check_mask, mask_box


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


def test_doctests():
    assert doctest.testmod(zoopraxis.io._masks).failed == 0
