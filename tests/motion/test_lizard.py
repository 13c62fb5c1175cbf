"""The lizard (paper 2.3): the land snake's body wave with four sprawling legs: planted feet
still, links of constant length, feet on their side of the body, the gait's pattern, the same
motion for a seed, and its files clean in the Khronos validator and tovrmlx3d."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.export.gltf_skin import encode_skinned_glb
from zoopraxis.export.vrml_anim import encode_animated_vrml
from zoopraxis.motion import LEGS, default_gait, learn_wave, lizard_motion, pattern_table, rig, two_link
from zoopraxis.motion._lizard import GIRDLES

from conftest import khronos_reports, tovrmlx3d_check


@pytest.fixture(scope="module")
def model(worm):
    return learn_wave(worm)


@pytest.fixture(scope="module")
def lizard(model):
    return lizard_motion(model, seconds=4.0, fps=20.0, n_states=200, seed=3)


def legs(m):
    return {leg: m.frames[m.names.index(m.info["leg_parts"][leg])] for leg in LEGS}


def test_parts_and_units(lizard, model):
    m = lizard
    assert m.view == "top" and m.names == ("body", "limb1", "limb2", "limb3", "limb4")
    assert m.parents == (None, 0, 0, 0, 0) and m.n_frames == 80
    assert m.scale == pytest.approx(0.3 / model.length)
    body = m.frames[0]
    seg = np.linalg.norm(np.diff(body[..., :2], axis=1), axis=2)
    assert np.allclose(seg, model.spacing)  # the body keeps its length
    assert body[-1, :, 0].mean() > body[0, :, 0].mean()  # it travels along +x
    # each leg hangs from its girdle's skeleton point
    k = body.shape[1]
    for leg, pts in legs(m).items():
        g = int(round(GIRDLES[0 if leg[0] == "F" else 1] * (k - 1)))
        assert np.linalg.norm(pts[:, 0, :2] - body[:, g, :2], axis=1).max() < 0.1 * model.length


def test_static_feet_stay_and_moving_feet_swing_forward(lizard):
    table = np.array(lizard.info["table"])
    for i, (leg, pts) in enumerate(legs(lizard).items()):
        foot = pts[:, -1]
        row = table[i]
        still = (row[1:] == 0) & (row[:-1] == 0)
        assert still.any() and (row == 1).any()
        assert np.abs(np.diff(foot, axis=0)[still]).max() < 1e-9  # eq. 9: X_i(t) = X_i(t - 1)
        assert np.abs(foot[row == 0, 2]).max() < 1e-12  # planted feet on the ground
        swing = row[1:] == 1
        assert (np.diff(foot[:, 0])[swing] >= -1e-9).all()  # forward, along the travel
        assert foot[row == 1, 2].max() > 0  # lifted
        assert (foot[:, 2] >= -1e-12).all()


def test_links_keep_their_lengths(lizard):
    length = 0.3 / lizard.scale  # the body's length in the model's unit
    l1, l2 = (f * length for f in lizard.info["leg_links_over_body"])  # 4 decimals
    for pts in legs(lizard).values():
        hip, knee, foot = pts[:, 0], pts[:, 2], pts[:, 4]
        upper, lower = np.linalg.norm(knee - hip, axis=1), np.linalg.norm(foot - knee, axis=1)
        assert np.ptp(upper) < 1e-9 and np.ptp(lower) < 1e-9  # every frame
        assert upper[0] == pytest.approx(l1, rel=1e-3) and lower[0] == pytest.approx(l2, rel=1e-3)
        assert upper[0] == pytest.approx(np.linalg.norm(lizard.rest[1][2] - lizard.rest[1][0]))
        assert np.allclose(pts[:, 1], 0.5 * (hip + knee)) and np.allclose(pts[:, 3], 0.5 * (knee + foot))
        assert (knee[:, 2] > foot[:, 2]).all()  # the knee above the foot


def test_feet_never_cross_the_body_axis(lizard):
    body = lizard.frames[0][..., :2]
    for leg, pts in legs(lizard).items():
        side = -1.0 if leg[1] == "L" else 1.0  # facing +x, y down: right is +y
        for t in range(lizard.n_frames):
            foot = pts[t, -1, :2]
            j = int(np.argmin(np.linalg.norm(body[t] - foot, axis=1)))
            a, b = body[t, max(j - 1, 0)], body[t, min(j + 1, len(body[t]) - 1)]
            f = (a - b) / np.linalg.norm(a - b)  # toward the head
            right = np.array([-f[1], f[0]])
            assert side * float((foot - body[t, j]) @ right) > 0, (leg, t)


def test_gait_table_follows_the_pattern(lizard, model):
    info = lizard.info
    g = default_gait()
    assert info["phases"] == list(g.phases) and info["duty"] == g.duty
    table = np.array(info["table"])
    expect = pattern_table(g.phases, g.duty, info["period_frames"], lizard.n_frames, start=info["start_phase"])
    assert np.array_equal(table, expect)
    assert info["static_legs_min"] == 3  # a lateral-sequence walk: three feet down
    # T from the body's speed: one stride (1.3 girdle distances) per period
    speed = model.speed * model.length
    assert info["stride_units"] == pytest.approx(speed * info["period_s"], rel=1e-3)
    assert info["stride_over_girdle_distance"] == pytest.approx(g.stride, rel=1e-3)


def test_same_seed_same_motion(model, lizard):
    again = lizard_motion(model, seconds=4.0, fps=20.0, n_states=200, seed=3)
    other = lizard_motion(model, seconds=4.0, fps=20.0, n_states=200, seed=4)
    assert all(np.array_equal(a, b) for a, b in zip(lizard.frames, again.frames))
    assert not np.array_equal(lizard.frames[1], other.frames[1])


def test_two_link_is_exact():
    rng = np.random.default_rng(0)
    hip = rng.normal(size=(50, 3))
    foot = hip + rng.normal(size=(50, 3)) * 0.5
    knee = two_link(hip, foot, 1.0, 0.8, np.array([0.0, 0.0, 1.0]))
    d = np.linalg.norm(foot - hip, axis=1)
    ok = (d > 0.2) & (d < 1.8)
    assert np.allclose(np.linalg.norm(knee - hip, axis=1)[ok], 1.0)
    assert np.allclose(np.linalg.norm(foot - knee, axis=1)[ok], 0.8)


def test_bad_settings(model):
    with pytest.raises(ConfigError, match="amplitude"):
        lizard_motion(model, seconds=1.0, amplitude=0.0)
    with pytest.raises(ConfigError, match="length_m"):
        lizard_motion(model, seconds=1.0, length_m=-1.0)


def test_khronos_and_tovrmlx3d_find_nothing(lizard, tmp_path):
    r = rig(lizard, n_ring_points=10)
    glb = tmp_path / "lizard.glb"
    glb.write_bytes(encode_skinned_glb(r, info=lizard.info))
    (report,) = khronos_reports([glb])
    assert (report["errors"], report["warnings"], report["infos"], report["hints"]) == (0, 0, 0, 0), report
    wrl = tmp_path / "lizard.wrl"
    wrl.write_bytes(encode_animated_vrml(r))
    assert wrl.read_text().count("CoordinateInterpolator") == 5
    x3d = tovrmlx3d_check(wrl)
    assert "CoordinateInterpolator" in x3d
