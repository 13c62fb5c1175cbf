"""Foot anchoring (paper section 5, Fig. 7b) on Muybridge's gallop and on DAVIS camel with
BADJA paw joints as ground truth."""

import json

import cv2
import numpy as np
import pytest
from conftest import cut_out

from zoopraxis.errors import ConfigError
from zoopraxis.io import read_mask, read_picture
from zoopraxis.refine import RefineConfig, apply_affine, invert_affine, refine_sequence
from zoopraxis.render import PoseLibrary
from zoopraxis.render._anchor import AnchorTrack
from zoopraxis.render._feet import find_feet, foot_tip


@pytest.fixture(scope="module")
def gallop(data_dir):
    """The 13 gallop frames refined in time order (one cycle) and their pose library."""
    d = data_dir / "muybridge" / "horse_gallop"
    snaps = [cut_out(read_picture(d / "frames" / f"{f:05d}.png").rgb, read_mask(d / "masks" / f"{f:05d}.png"), f"{f:05d}")
             for f in range(13)]
    # on the reference's scale: the tolerances below are pixels of the pictures
    r = refine_sequence(snaps, config=RefineConfig(full_resolution=False))
    lib = PoseLibrary.from_refined(r)
    return r.ids, lib, AnchorTrack.from_library(lib, r.ids)


def _legs():
    mask = np.zeros((100, 120), bool)
    mask[20:50, 10:110] = True
    mask[50:90, 15:22] = mask[50:80, 95:102] = True
    mask[50:88, 40:44] = True
    return mask


def test_feet_are_the_lowest_extremities():
    mask = _legs()
    feet = find_feet(None, mask)
    assert feet.xy.tolist() == [[18.0, 89.0], [41.5, 87.0], [98.0, 79.0]]
    assert feet.index.tolist() == [-1, -1, -1]
    # n_feet keeps the lowest; reach drops feet high above the bottom
    assert find_feet(None, mask, n_feet=2).xy[:, 0].tolist() == [18.0, 41.5]
    assert find_feet(None, mask, reach=0.05).xy.tolist() == [[18.0, 89.0], [41.5, 87.0]]
    # two legs closer than `separation` are one foot (the toe and heel of one hoof)
    assert len(find_feet(None, mask, separation=0.4)) == 2
    # with corresponding points, each foot names the nearest one
    pts = np.array([[10, 20], [110, 20], [100, 80], [42, 86], [18, 88], [10, 50]], float)
    assert find_feet(pts, np.dstack([np.zeros((100, 120, 3), np.uint8), mask.astype(np.uint8) * 255])).index.tolist() \
        == [4, 3, 2]
    # a belly bump 3 px deep (0.04 of the height) between the legs is not a foot
    belly = mask.copy()
    belly[50:53, 60:80] = True
    assert find_feet(None, belly).xy.tolist() == feet.xy.tolist()
    assert len(find_feet(None, belly, prominence=0.01, reach=1.0)) == 4
    with pytest.raises(ConfigError, match="empty"):
        find_feet(None, np.zeros((10, 10), bool))
    with pytest.raises(ConfigError, match=r"\(k, 2\)"):
        find_feet(np.zeros((3, 3)), mask)
    with pytest.raises(ConfigError, match="n_feet"):
        find_feet(None, mask, n_feet=0)
    assert foot_tip(mask, [[18.0, 86.0]]).tolist() == [[18.0, 89.0]]


def test_gallop_support_feet_stand_on_the_silhouettes_bottom(gallop):
    ids, lib, track = gallop
    assert np.allclose(track.heading, [1, 0])  # the horse faces +x: auto found it
    contact = track.contact
    # Muybridge's gallop: flight with the legs gathered under the body (frames 0-3), then
    # contact; 8 of the 13 steps have a foot on the ground
    assert contact.sum() >= 6 and not contact[1:3].any()
    lowest = 0
    for i, step in enumerate(track.steps):
        if not step.contact:
            continue
        alpha = lib.pictures[ids[i]][..., 3] > 127
        bottom = np.flatnonzero(alpha.any(1))[-1]
        tips = step.tips[:, 0]
        # the support is (or, for a pair, holds) the lowest foot, within 3 px of the lowest
        # opaque row, except where that foot is lifting off (frame 10: the hind hoof at the
        # bottom moves forward 18 px to frame 11, and the landing fore hoof 11 px higher
        # anchors); every support tip is on the ground line and on the silhouette's edge
        lowest += bottom - tips[:, 1].max() <= 3
        assert np.all(tips[:, 1] >= track.ground - track.tolerance)
        opaque = np.argwhere(alpha)[:, ::-1]
        for x, y in tips:
            assert np.linalg.norm(opaque - (x, y), axis=1).min() <= 1.0
            assert not alpha[int(y) + 1 : int(y) + 4, int(round(x))].any()
    assert lowest >= contact.sum() - 1


def _phases(track):
    """Runs of contact steps anchored by one foot that goes on (b's tip = next a's tip)."""
    out, cur = [], []
    for i, st in enumerate(track.steps):
        if st.contact and cur and np.allclose(track.steps[cur[-1]].tips[0, 1], st.tips[0, 0]):
            cur.append(i)
            continue
        if cur:
            out.append(cur)
        cur = [i] if st.contact else []
    return out + [cur] if cur else out


def test_gallop_feet_do_not_drift(gallop):
    """Render the in-betweens of every contact phase, find the support foot's tip in each
    rendered silhouette, and place it in the picture with the anchored advance: it stays
    within 6 px (measured 3.5-4.5 px; 0 at the snapshots themselves, the rest is the morph's
    ghosting between the two snapshots' feet), while at a constant speed of the same average
    it slides 13-21 px, more than 2.5 times as far."""
    ids, lib, track = gallop
    n = len(ids)
    phases = _phases(track)
    assert len(phases) >= 2 and max(len(p) for p in phases) >= 3
    for phase in phases:
        anchored, constant = [], []
        for i in phase:
            ta, tb = track.steps[i].tips[0]
            for s in np.linspace(0, 1, 5):
                alpha = lib.pose(ids[i], ids[(i + 1) % n], s)[..., 3] > 127
                x = foot_tip(alpha, ((1 - s) * ta + s * tb)[None], snap=6)[0, 0]
                anchored.append(x + track.distance(i + s))
                constant.append(x + track.stride / n * (i + s))
        drift, slide = np.ptp(anchored), np.ptp(constant)
        assert drift < 6.0, (phase, drift)
        assert slide > 2.5 * drift, (phase, drift, slide)


def test_track_is_monotone_and_periodic_and_gives_matching_rates(gallop):
    ids, lib, track = gallop
    n = len(ids)
    u = np.linspace(-2 * n, 3 * n, 1001)
    d = track.distance(u)
    assert np.all(np.diff(d) >= 0) and track.distance(0.0) == 0.0
    assert np.allclose(track.distance(u + n) - d, track.stride)
    assert np.allclose(track.lift(u + n), track.lift(u))
    # the horse's stride: about 1.2 body lengths a cycle (its canvas is ~390 px wide)
    assert 300 < track.stride < 600
    assert np.allclose(track.offset(u, lift=False), np.c_[d, np.zeros_like(d)])
    assert track.offset(1.5).shape == (2,)
    # flight steps take an advance between their contact neighbours'
    adv = np.diff(track.knots)
    assert adv.min() > 0.3 * adv.max()
    # cycles per second = speed / stride, through the placement's scale
    place = np.array([[0.5, 0, 10], [0, 0.5, 20]])
    rate = track.rate_for_speed(100.0, placement=place)
    assert rate == pytest.approx(100.0 / (0.5 * track.stride))
    assert track.speed_for_rate(rate, placement=place) == pytest.approx(100.0)
    assert track.rate_for_time(4.0, 400.0) == pytest.approx(100.0 / track.stride)
    with pytest.raises(ConfigError, match="speed"):
        track.rate_for_speed(-1.0)
    with pytest.raises(ConfigError, match="placement"):
        track.scale(np.eye(3))


def test_marked_feet_and_diagonal_pairs(gallop):
    ids, lib, track = gallop
    # mark, in every snapshot, the two lowest automatic feet (padding flight poses) as feet
    # 0 and 1, in left-to-right order: with the pair (0, 1) allowed, the track anchors
    marked = {}
    for sid, f in zip(ids, track.feet):
        low = f.xy[np.argsort(-f.xy[:, 1])[:2]] if len(f) >= 2 else np.repeat(f.xy[:1], 2, 0)
        marked[sid] = low[np.argsort(low[:, 0])]
    t2 = AnchorTrack.from_library(lib, ids, feet=marked, pairs=[(0, 1)])
    assert t2.contact.any() and np.all(np.diff(t2.knots) >= 0)
    with pytest.raises(ConfigError, match="missing"):
        AnchorTrack.from_library(lib, ids, feet={ids[0]: marked[ids[0]]})
    with pytest.raises(ConfigError, match="pair"):
        AnchorTrack.from_library(lib, ids, feet=marked, pairs=[(0, 5)])
    with pytest.raises(ConfigError, match="marked feet"):
        AnchorTrack.from_library(lib, ids, pairs=[(0, 1)])
    with pytest.raises(ConfigError, match="at least 2"):
        AnchorTrack.from_library(lib, ids[:1])
    with pytest.raises(ConfigError, match="no refined snapshot"):
        AnchorTrack.from_library(lib, (ids[0], "nope"))
    with pytest.raises(ConfigError, match="heading"):
        AnchorTrack.from_library(lib, ids, heading=(0.0, 0.0))
    with pytest.raises(ConfigError, match="no foot touches"):
        AnchorTrack.from_library(lib, ids, ground=1e4)
    # walking backwards: with the heading forced to -x the feet push the wrong way
    with pytest.raises(ConfigError, match="forward"):
        AnchorTrack.from_library(lib, ids, heading=(-1.0, 0.0))


# BADJA joints 10, 14, 20, 24: front right, front left, hind right, hind left paws
PAWS = [10, 14, 20, 24]
CAMEL_FRAMES = [2, 7, 12, 17, 23, 28]


def _ground_pan(d, fa, fb):
    """The camera's pan between two DAVIS frames: median shift of ORB matches on the
    ground (rows 150 and below) away from the camel, (x, y) pixels."""
    orb = cv2.ORB_create(2000)
    grey, masks = [], []
    for f in (fa, fb):
        grey.append(cv2.imread(str(d / "frames" / f"{f:05d}.jpg"), cv2.IMREAD_GRAYSCALE))
        keep = (cv2.dilate(read_mask(d / "masks" / f"{f:05d}.png").astype(np.uint8), np.ones((15, 15), np.uint8)) == 0)
        keep[:150] = False
        masks.append(keep.astype(np.uint8))
    (ka, da), (kb, db) = (orb.detectAndCompute(g, m) for g, m in zip(grey, masks))
    matches = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(da, db)
    assert len(matches) > 50
    return np.median([np.subtract(kb[m.trainIdx].pt, ka[m.queryIdx].pt) for m in matches], axis=0)


def test_camel_support_feet_are_planted_badja_paws(data_dir):
    """DAVIS camel walking side-on (BADJA frames 2-23): snapshots made pose-consistent (the
    pose step of refinement only, so canvas and picture map exactly), their carried outline
    points, and the track's support feet mapped back into each picture. BADJA's paw joints,
    minus the camera's pan (measured on the ground), say which paws stand still between the
    two frames (2-4 px) and which swing (20-50 px). Every support foot must be the sole of a
    planted paw: within 22 px of it (the joint sits at the fetlock, 7-20 px above the sole
    at 480x270) and that paw moves less than 5 px in the world. The camel paces (lateral
    pairs as well as diagonal ones anchor), which automatic any-two-feet pairing allows."""
    d = data_dir / "davis" / "camel"
    joints = {int(e["image_path"][-9:-4]): np.array(e["joints"], float)[PAWS][:, ::-1] * 0.25  # [row, col] -> (x, y)
              for e in json.loads((d / "badja_joints.json").read_text())}
    snaps = [cut_out(read_picture(d / "frames" / f"{f:05d}.jpg").rgb, read_mask(d / "masks" / f"{f:05d}.png"), f"{f:05d}")
             for f in CAMEL_FRAMES]
    r = refine_sequence(snaps, config=RefineConfig(full_resolution=False))
    h, w = r.pictures[0].shape[:2]
    lib = PoseLibrary({s.id: cv2.warpAffine(s.rgba, r.placements[k], (w, h)) for k, s in enumerate(snaps)},
                      {s.id: r.tracks[k] for k, s in enumerate(snaps)})
    track = AnchorTrack.from_library(lib, r.ids)
    assert np.allclose(track.heading, [1, 0])
    checked = 0
    for i in range(4):  # 2-23 side-on (the last step closes the loop: not a real one)
        fa, fb = CAMEL_FRAMES[i], CAMEL_FRAMES[i + 1]
        world = np.linalg.norm(joints[fb] - joints[fa] - _ground_pan(d, fa, fb), axis=1)
        assert world.max() > 20  # a paw swings in every step
        step = track.steps[i]
        assert step.contact, fa
        to_picture = invert_affine(r.placements[i])
        for tip in step.tips[:, 0]:
            xy = apply_affine(to_picture, tip) + snaps[i].origin
            gap = np.linalg.norm(joints[fa] - xy, axis=1)
            paw = int(np.argmin(gap))
            assert gap[paw] < 22, (fa, xy, gap)
            assert world[paw] < 5, (fa, paw, world)  # measured 1.5-3.5 px
            checked += 1
    assert checked >= 6
