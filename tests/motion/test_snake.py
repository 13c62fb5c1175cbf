"""Snakes synthesised from the worm (a land crawler) and the lamprey (a water swimmer):
the head-to-tail rule (Eq. 7-8), continuity, determinism, the tongue chain."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.motion import follow_head, head_weight, learn_wave, segment_angles, synthesise_wave, wave_motion
from zoopraxis.motion._tongue import TongueChain, default_chain, flick_pattern, quantise


@pytest.fixture(scope="module")
def worm_model(worm):
    return learn_wave(worm)


def test_head_weight_is_one_at_the_head_and_zero_past_p():
    m = head_weight(30, 5.0)
    assert m[0] == 1.0 and m[-1] < 1e-6 and (np.diff(m) <= 0).all()
    assert m[6] == pytest.approx(np.exp(-1.0))  # s = N / c: 1/e


def test_follow_head_is_eq8():
    rng = np.random.default_rng(0)
    ac = rng.normal(size=(6, 12))
    c = np.full(6, 4.0)
    af = follow_head(ac, 1.0, c)
    m = head_weight(12, 4.0)
    for t in range(1, 6):
        delayed = np.r_[af[t - 1, 0], af[t - 1, :-1]]  # A_f(t - 1, s - 1), the head holding its own
        assert np.allclose(af[t], m * ac[t] + (1 - m) * delayed)


def test_land_snake_trails_its_front(worm_model):
    pts, info = synthesise_wave(worm_model, seconds=6, fps=30, kind="snake", n_states=300, seed=1)
    assert pts.shape == (180, 30, 2) and info["frames"] == 180
    # the body moves along +x at the learned speed
    travelled = pts[-1].mean(axis=0) - pts[0].mean(axis=0)
    expect = worm_model.speed * worm_model.length * (179 / 30)
    assert travelled[0] == pytest.approx(expect, rel=0.15) and abs(travelled[1]) < 0.3 * expect
    # every point behind p follows the trail: the tail point of a frame lies on the path the
    # body's middle took earlier (its nearest distance to the middle's trail is small)
    mid = pts[:, 15]
    gaps = [np.min(np.linalg.norm(mid[:t] - pts[t, -1], axis=1)) for t in range(120, 180)]
    assert np.median(gaps) < 0.1 * worm_model.length
    # spacing kept
    _, r = segment_angles(pts)
    assert np.allclose(r, worm_model.spacing)


def test_continuity_is_bounded_and_reported(worm_model, lamprey):
    for model, kind in ((worm_model, "snake"), (learn_wave(lamprey), "water-snake")):
        pts, info = synthesise_wave(model, seconds=5, fps=30, kind=kind, n_states=300, seed=2)
        a, _ = segment_angles(pts)
        change = np.abs(np.angle(np.exp(1j * np.diff(a, axis=0)))).max()  # wrapped: a turn is a turn
        assert change == pytest.approx(info["largest_angle_change_per_frame_rad"], abs=1e-4)
        # the roadmap's own change per frame is bounded by the learned rate; the land rule
        # adds the wave's travel (delta points per frame over the largest bend)
        bound = info["angle_change_bound_per_frame_rad"]
        if kind == "water-snake":
            assert change <= bound + 1e-9
        assert change < 0.6


def test_same_seed_same_motion(worm_model):
    a, _ = synthesise_wave(worm_model, seconds=2, kind="snake", n_states=200, seed=7)
    b, _ = synthesise_wave(worm_model, seconds=2, kind="snake", n_states=200, seed=7)
    c, _ = synthesise_wave(worm_model, seconds=2, kind="snake", n_states=200, seed=8)
    assert np.array_equal(a, b) and not np.allclose(a, c)


def test_bad_settings(worm_model):
    with pytest.raises(ConfigError, match="seconds"):
        synthesise_wave(worm_model, seconds=0)
    with pytest.raises(ConfigError, match="kind"):
        synthesise_wave(worm_model, seconds=1, kind="eel")


def test_wave_motion_units_and_tongue(worm_model):
    mo = wave_motion(worm_model, seconds=2, length_m=1.5, n_states=200)
    assert mo.names == ("body", "tongue") and mo.view == "top"
    body = mo.frames[0]
    length = np.linalg.norm(np.diff(body, axis=1), axis=2).sum(axis=1) * mo.scale
    assert np.allclose(length, 1.5)
    t = mo.frames[1]
    assert np.allclose(t[:, 0, :2], body[:, 0, :2])  # the tongue starts at the head
    reach = np.linalg.norm(t[:, 1] - t[:, 0], axis=1) * mo.scale
    assert reach.min() > 0 and reach.max() <= 0.06 * 1.02 * 1.5 + 1e-9


def test_tongue_chain_counts():
    h = np.array([0, 0, 1, 2, 1, 0, 0, 1, 2, 2, 1, 0]) / 2
    chain = TongueChain.fit(h, levels=3)
    q = quantise(h, 3)
    # counts against a plain loop over the triples
    ref = np.zeros((3, 3, 3), int)
    for z, y, x in zip(q[:-2], q[1:-1], q[2:]):
        ref[z, y, x] += 1
    assert np.array_equal(chain.counts, ref)
    seen = ref.sum(2) > 0
    assert np.allclose(chain.p2[seen], ref[seen] / ref.sum(2)[seen][:, None])
    assert np.allclose(chain.p2.sum(2), 1.0)
    # an unseen pair (2, 0) falls back to P(x | y = 0)
    assert np.allclose(chain.p2[2, 0], chain.p1[0])


def test_tongue_samples_follow_the_chain():
    chain = default_chain(30.0)
    s = chain.sample(20000, seed=1)
    # every transition drawn has a probability above 0 in the chain
    assert (chain.p2[s[:-2], s[1:-1], s[2:]] > 0).all()
    # and the levels come as often as in the pattern the chain was fitted to (5 %)
    ref = np.bincount(quantise(flick_pattern(60.0, 30.0)), minlength=chain.levels) / 1800
    got = np.bincount(s, minlength=chain.levels) / len(s)
    assert np.abs(got - ref).max() < 0.05
