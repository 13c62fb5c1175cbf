"""The world grid and height contours drawn on the terrain of the world preview."""

import numpy as np

from zoopraxis.viz._world_preview import _lines, _nice


def _ramp(h=60, w=200, per_px=0.01):
    """World points of a plane seen from above: X along the columns, Z along the rows, Y = X / 2."""
    rows, cols = np.mgrid[0:h, 0:w].astype(float)
    x, z = cols * per_px, rows * per_px
    return np.stack([x, 0.5 * x, z, np.ones_like(x)], axis=2)


def test_grid_lines_where_the_world_coordinate_crosses_a_multiple():
    world = _ramp()
    shade = _lines(world, 0.25, 0.0)  # X lines every 25 px, Z lines every 25 px
    row = shade[30]
    dark = np.flatnonzero(row < 0.95)
    # columns 0, 25, 50, ... (and their neighbours, the line about a pixel wide)
    centres = [c for c in range(0, 200, 25) if 0 < c < 199]
    for c in centres:
        assert row[c] < 0.9 and row[c + 12] == 1.0
    assert set(dark) <= {c + d for c in range(0, 200, 25) for d in (-1, 0, 1)}
    assert shade[25, 12] < 0.9 and shade[12, 12] == 1.0  # the Z line at row 25


def test_contours_follow_height_and_none_off_the_terrain():
    world = _ramp()
    shade = _lines(world, 0.0, 0.1)  # Y = X / 2 crosses 0.1 every 20 px
    assert shade[10, 20] < 0.8 and shade[10, 30] == 1.0 and shade[10, 40] < 0.8
    world[:, 100:, 3] = 0  # an animal: no lines on it nor on the terrain pixel beside it
    shade = _lines(world, 0.25, 0.1)
    assert (shade[:, 99:] == 1.0).all()
    assert np.array_equal(_lines(world, 0.0, 0.0), np.ones(world.shape[:2]))


def test_nice_spacing():
    assert [_nice(v) for v in (0.5, 0.7, 1.9, 3.0, 12.0)] == [0.5, 0.5, 1.0, 2.0, 10.0]
