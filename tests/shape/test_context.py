import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from zoopraxis.shape import ShapeContextConfig, shape_context


def _star(n=60):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.3 * np.cos(5 * t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)]), t


def _tangents(xy):
    d = np.roll(xy, -1, 0) - np.roll(xy, 1, 0)
    return np.arctan2(d[:, 1], d[:, 0])


def _loop_reference(xy, cfg=ShapeContextConfig()):
    """Per-point loop, straight from Belongie et al.'s description."""
    m = len(xy)
    dist = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    mean = dist.sum() / (m * (m - 1))
    edges = np.logspace(np.log10(cfg.r_inner), np.log10(cfg.r_outer), cfg.n_radial + 1)
    out = np.zeros((m, cfg.n_bins))
    for i in range(m):
        for j in range(m):
            if i == j:
                continue
            r = dist[i, j] / mean
            if r >= cfg.r_outer:
                continue
            ring = int(np.sum(r >= edges[1:]))
            ang = np.arctan2(xy[j, 1] - xy[i, 1], xy[j, 0] - xy[i, 0]) % (2 * np.pi)
            sector = min(int(ang / (2 * np.pi / cfg.n_angular)), cfg.n_angular - 1)
            out[i, ring * cfg.n_angular + sector] += 1
        out[i] /= out[i].sum()
    return out


def test_matches_loop_reference():
    xy, _ = _star(40)
    xy = xy + np.random.default_rng(0).normal(0, 0.01, xy.shape)
    assert np.allclose(shape_context(xy), _loop_reference(xy), atol=1e-12)


def test_rows_are_distributions():
    xy, _ = _star()
    h = shape_context(xy)
    assert h.shape == (60, 60)
    assert np.allclose(h.sum(1), 1)


@settings(max_examples=30, deadline=None)
@given(dx=st.floats(-100, 100), dy=st.floats(-100, 100), s=st.floats(0.2, 20))
def test_translation_and_scale_invariance(dx, dy, s):
    xy, _ = _star()
    xy = xy + np.random.default_rng(1).normal(0, 0.01, xy.shape)
    assert np.allclose(shape_context(xy), shape_context(xy * s + [dx, dy]), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(theta=st.floats(0, 2 * np.pi))
def test_rotation_invariance_with_tangents(theta):
    xy, _ = _star()
    xy = xy + np.random.default_rng(2).normal(0, 0.003, xy.shape)
    c, s = np.cos(theta), np.sin(theta)
    rot = xy @ np.array([[c, s], [-s, c]])
    cfg = ShapeContextConfig(rotation_invariant=True)
    a = shape_context(xy, config=cfg, tangents=_tangents(xy))
    b = shape_context(rot, config=cfg, tangents=_tangents(rot))
    # a point sitting on a bin edge may flip bins under round-off: allow a few counts
    assert np.abs(a - b).sum() / len(xy) < 0.05
