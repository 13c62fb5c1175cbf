"""The one checkerboard behind pictures with alpha (contact sheet, refinement sheet)."""

import doctest

import numpy as np

import zoopraxis.viz._checkerboard
from zoopraxis.viz import checkerboard


def test_squares_of_eight_light_first():
    board = checkerboard(20, 30)
    assert board.shape == (20, 30, 3) and board.dtype == np.float64
    assert (board[:8, :8] == 200.0).all() and (board[:8, 8:16] == 150.0).all() and (board[8:16, :8] == 150.0).all()
    assert (board[..., 0] == board[..., 2]).all()  # grey


def test_doctests():
    assert doctest.testmod(zoopraxis.viz._checkerboard).failed == 0
