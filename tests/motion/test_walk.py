"""The prototype walk (paper 2.3.2, eq. 9 and 10) on a DAVIS camel's side-view articulation:
eq. 10 exactly, static paws still, c(t) the mean of the paws, knees inside their limits, a
paw always down, the phase rule for the default gait, the same bytes for a seed."""

from __future__ import annotations

import json

import numpy as np
import pytest

from zoopraxis.body import articulate
from zoopraxis.errors import ConfigError
from zoopraxis.io import read_mask
from zoopraxis.motion import LEGS, BodyMotion, default_gait, gait_from_badja, quadruped_motion

from tests.conftest import need_folder


@pytest.fixture(scope="module")
def camel_dir(data_dir):
    return need_folder(data_dir / "davis" / "camel", "DAVIS camel")


@pytest.fixture(scope="module")
def camel_art(camel_dir):
    """Frame 10 of the DAVIS camel: a side view facing +x with three legs in its silhouette."""
    return articulate(read_mask(camel_dir / "masks" / "00010.png"), n_points=30, head="right")


@pytest.fixture(scope="module")
def camel_gait(camel_dir):
    return gait_from_badja(camel_dir / "badja_joints.json", camel_dir / "frames", camel_dir / "masks")


@pytest.fixture(scope="module")
def walks(camel_art, camel_gait):
    return {"default": quadruped_motion(camel_art, default_gait(), seconds=4.0, fps=30.0, seed=0),
            "camel": quadruped_motion(camel_art, camel_gait, seconds=6.0, fps=24.0, seed=1)}


def paws_and_centre(m: BodyMotion):
    """The four paws' x (T, 4) in LEGS order, the table (4, T) and the body's x shift (T,)."""
    parts = m.info["leg_parts"]
    paws = np.stack([m.frames[m.names.index(parts[leg])][:, -1] for leg in LEGS], axis=1)
    body = m.frames[0][:, :, 0] - m.rest[0][None, :, 0]
    assert np.ptp(body, axis=1).max() < 1e-9  # the body moves rigidly
    return paws, np.array(m.info["table"]), body[:, 0]


@pytest.mark.parametrize("which", ["default", "camel"])
def test_eq9_eq10_balance(walks, which):
    m = walks[which]
    assert m.view == "side" and m.n_frames == int(round((4.0 if which == "default" else 6.0) * m.fps))
    paws, table, shift = paws_and_centre(m)
    x = paws[:, :, 0]
    assert table.shape == (4, m.n_frames)
    c = x.mean(axis=1)  # balance: c(t) = E(X_i(t)), the body moving with it
    np.testing.assert_allclose(shift, c - c[0], atol=1e-9)
    u = np.diff(c)
    dx = np.diff(x, axis=0)
    moving = table[:, 1:].T == 1
    # eq. 9: a static paw keeps its x; it stands on the ground line
    assert np.abs(dx[~moving]).max() < 1e-9
    ground = m.info["ground_y"]
    static_y = np.concatenate([paws[t, ~(table[:, t] == 1), 1] for t in range(m.n_frames)])
    assert np.abs(static_y - ground).max() < 1e-9
    assert (paws[:, :, 1] <= ground + 1e-9).all()  # swinging paws above it (y down)
    # eq. 10: sum of the moving paws' v_i = N(t) u(t), v_i = dX_i - u
    v = np.where(moving, dx - u[:, None], 0.0)
    n_static = (~moving).sum(axis=1)
    np.testing.assert_allclose(v.sum(axis=1), n_static * u, atol=1e-9)
    assert n_static.min() >= 1 and m.info["static_legs_min"] >= 1
    assert (u >= -1e-12).all() and c[-1] - c[0] > 0  # it walks toward +x
    json.dumps(m.info)


@pytest.mark.parametrize("which", ["default", "camel"])
def test_knees_inside_limits(walks, which):
    m = walks[which]
    lim, seen = m.info["flexion_limits_deg"], m.info["flexion_seen_deg"]
    for leg in LEGS:
        assert lim[leg][0] - 1e-6 <= seen[leg][0] <= seen[leg][1] <= lim[leg][1] + 1e-6, leg
    # the camel's measured limits are used, not widened
    if which == "camel":
        assert m.info["flexion_widened_deg"] == {}


def test_default_gait_phase_rule_and_pattern(walks):
    m = walks["default"]
    table = np.array(m.info["table"])
    h = 15  # T/2 at 30 fps for T = 1 s
    assert m.info["period_frames"] == 30.0
    assert (table[2, h:] == table[0, :-h]).all() and (table[3, h:] == table[1, :-h]).all()  # L3, L4 rule
    assert m.info["phase_rule_disagreement"] == 0.0
    assert m.info["pattern_disagreement"] == 0.0
    assert m.info["limit_rule_disagreement"] == 0.0  # the legs switch at their hip-angle limits
    assert m.info["duty"] == pytest.approx(0.75, abs=0.01)
    assert ((table == 0).sum(axis=0) == 3).all()  # one paw up at a time


def test_legs_copied_to_four(walks, camel_art):
    m = walks["default"]
    assert len(camel_art.limbs) == 3 and m.info["n_legs_in_model"] == 3
    parts = m.info["leg_parts"]
    assert sorted(parts) == sorted(LEGS) and len(set(parts.values())) == 4
    (copy,) = m.info["copied_legs"]
    assert copy["copy"] == parts[copy["leg"]] and copy["copy"] not in [p.name for p in camel_art.parts]
    z = {leg: m.rest[m.names.index(p)][:, 2] for leg, p in parts.items()}
    assert z["FR"].min() > 0 > z["FL"].max() and z["HR"].min() > 0 > z["HL"].max()  # right side near


def test_camel_gait_in_walk(walks, camel_gait):
    m = walks["camel"]
    assert m.info["gait_source"].endswith("badja_joints.json") and m.info["filled_from_default"] == []
    assert m.info["period_frames"] == pytest.approx(camel_gait.period_s * 24.0)
    assert m.info["pattern_disagreement"] == 0.0
    assert m.info["limit_rule_disagreement"] < 0.1
    assert m.info["phase_rule_disagreement"] < 0.15


def test_seed_determinism_and_mirror(camel_art, camel_dir):
    a = quadruped_motion(camel_art, seconds=1.0, seed=3)
    b = quadruped_motion(camel_art, seconds=1.0, seed=3)
    c = quadruped_motion(camel_art, seconds=1.0, seed=4)
    assert all(np.array_equal(p, q) for p, q in zip(a.frames, b.frames)) and a.info == b.info
    assert not all(np.array_equal(p, q) for p, q in zip(a.frames, c.frames))
    # the same camel facing -x is mirrored first and still walks toward +x
    left = articulate(np.fliplr(read_mask(camel_dir / "masks" / "00010.png")), n_points=30, head="left")
    m = quadruped_motion(left, seconds=1.0, seed=3)
    assert m.info["mirrored"] is True
    head = m.frames[m.names.index("head")]
    assert head[0, -1, 0] > head[0, 0, 0]  # the head's tip ahead of its joint
    assert m.frames[0][-1, 0, 0] > m.frames[0][0, 0, 0]


def test_gait_without_period_filled(camel_art, data_dir):
    d = need_folder(data_dir / "davis" / "bear", "DAVIS bear")
    bear = gait_from_badja(d / "badja_joints.json", d / "frames", d / "masks")
    m = quadruped_motion(camel_art, bear, seconds=1.0)
    assert m.info["filled_from_default"] == ["period", "phases"]
    with pytest.raises(ConfigError, match="seconds"):
        quadruped_motion(camel_art, seconds=0)


def test_no_legs_is_an_error():
    from tests.conftest import disk

    with pytest.raises(ConfigError, match="limbs"):
        quadruped_motion(articulate(disk((80, 120), (60.0, 40.0), 25.0), n_points=20), seconds=1.0)


def test_muybridge_horse_legs(data_dir):
    """Muybridge's galloping horse, frame 00000: three legs in the silhouette (one front, both
    hind, a short limb hanging on a hind leg); the walk copies the front leg and keeps eq. 10."""
    d = need_folder(data_dir / "muybridge" / "horse_gallop", "Muybridge horse gallop")
    art = articulate(read_mask(d / "masks" / "00000.png"), n_points=30, head="right")
    m = quadruped_motion(art, seconds=1.0)
    assert m.info["n_legs_in_model"] == 3 and len(m.info["copied_legs"]) == 1
    paws, table, shift = paws_and_centre(m)
    x = paws[:, :, 0]
    np.testing.assert_allclose(shift, x.mean(axis=1) - x[0].mean(), atol=1e-9)
    moving = table[:, 1:].T == 1
    u = np.diff(x.mean(axis=1))
    v = np.where(moving, np.diff(x, axis=0) - u[:, None], 0.0)
    np.testing.assert_allclose(v.sum(axis=1), (~moving).sum(axis=1) * u, atol=1e-9)
    # the short limb on the hind leg moves with the leg, not rigidly with the body
    legs = set(m.info["leg_parts"].values())
    hanging = [k for k, p in enumerate(m.parents) if p is not None and m.names[p] in legs and m.names[k] not in legs]
    assert hanging
    for k in hanging:
        moved = m.frames[k][:, 0, 0] - m.rest[k][0, 0]
        assert np.ptp(moved - shift) > 1.0


def test_a_leg_hung_on_a_leg_is_a_whole_leg(data_dir):
    """Muybridge's horse, frame 00006 (the mask ``synth quadruped`` picks): the second front
    leg hangs on the first in the silhouette; its part is the whole leg, hip on the body to paw,
    not a piece floating at the far leg's depth."""
    d = need_folder(data_dir / "muybridge" / "horse_gallop", "Muybridge horse gallop")
    art = articulate(read_mask(d / "masks" / "00006.png"), n_points=30, head="right")
    hung = [p.name for p in art.parts if p.parent is not None and art.parts[p.parent].name.startswith("limb")]
    assert hung
    m = quadruped_motion(art, seconds=1.0)
    legs = m.info["leg_parts"]
    assert set(m.info["whole_legs"]) & set(hung)
    body = m.frames[0]
    for leg, part in legs.items():
        k = m.names.index(part)
        assert not m.names[m.parents[k]].startswith("limb")  # hung on the body
        pts = m.frames[k]
        # the leg's hip stays on the body's axis point it leaves from, the paw on the ground or above
        near = np.linalg.norm(body[0, :, :2] - pts[0, 0, :2], axis=1).min()
        assert near < 0.2 * np.linalg.norm(body[0, 0, :2] - body[0, -1, :2])
        steps = np.linalg.norm(np.diff(pts[..., :2], axis=1), axis=2)
        assert steps.max() < 0.25 * np.linalg.norm(pts[0, -1, :2] - pts[0, 0, :2])  # no gap along the leg
