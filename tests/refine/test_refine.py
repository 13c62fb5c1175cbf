"""Consistency refinement of real snapshots (DAVIS camel) and of snapshots whose poses are known."""

import cv2
import numpy as np
import pytest
from conftest import cut_out

from zoopraxis.errors import ConfigError
from zoopraxis.eval.metrics import mask_iou
from zoopraxis.io import read_mask, read_picture
from zoopraxis.refine import RefineConfig, SnapshotCrop, apply_affine, refine_sequence


def _back_in_place(r, k, crop) -> float:
    """IoU of refined snapshot ``k`` put back by ``r.rest(k)`` with its own cut-out, in the picture."""
    x0, y0 = (int(v) for v in crop.origin)
    size = (x0 + crop.rgba.shape[1] + 20, y0 + crop.rgba.shape[0] + 20)
    placed = cv2.warpAffine(r.pictures[k], r.rest(k), size)[..., 3] > 127
    truth = np.zeros(size[::-1], bool)
    truth[y0 : y0 + crop.rgba.shape[0], x0 : x0 + crop.rgba.shape[1]] = crop.rgba[..., 3] > 127
    return mask_iou(placed, truth)


@pytest.fixture(scope="module")
def camel(data_dir):
    d = data_dir / "davis" / "camel"
    return [cut_out(read_picture(d / "frames" / f"{f:05d}.jpg").rgb, read_mask(d / "masks" / f"{f:05d}.png"), f"{f:05d}")
            for f in range(0, 24, 3)]


def test_known_poses_are_undone(camel):
    # one real cut-out under 5 known affine maps (scale 0.75-1.25, rotation, shear, shift):
    # after the pose step every snapshot must lie on the reference again
    base = camel[0]
    rng = np.random.default_rng(0)
    h, w = base.rgba.shape[:2]
    snaps = [SnapshotCrop("ref", base.rgba, (100.0, 50.0))]
    for k in range(5):
        a = rng.uniform(-0.2, 0.2)
        s = rng.uniform(0.75, 1.25)
        lin = s * np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]) @ np.array([[1, rng.uniform(-0.1, 0.1)], [0, 1]])
        corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], float) @ lin.T
        m = np.hstack([lin, (-corners.min(0) + 5)[:, None]])
        size = tuple(int(v) for v in np.ceil(corners.max(0) - corners.min(0) + 10))
        snaps.append(SnapshotCrop(f"s{k}", cv2.warpAffine(base.rgba, m, size, flags=cv2.INTER_LINEAR), (300.0 * k, 20.0)))
    r = refine_sequence(snaps, config=RefineConfig(pose="affine", morphology=False))
    ref = r.pictures[0][..., 3] > 127
    for k in range(1, 6):
        assert mask_iou(r.pictures[k][..., 3] > 127, ref) > 0.93, snaps[k].id  # 0.83-0.92 without rotation invariance
    # the reference's pose map is the identity; the canvas is drawn at the scale of the
    # largest snapshot (the smallest random scale was 0.75, so up to 1 / 0.75 larger)
    assert np.allclose(r.affines[0], [[1, 0, 0], [0, 1, 0]])
    assert 1.1 < r.scale < 1.0 / 0.75 + 0.1
    small = refine_sequence(snaps, config=RefineConfig(pose="affine", morphology=False, full_resolution=False))
    assert small.scale == 1.0 and small.pictures[0].shape[0] < r.pictures[0].shape[0]
    # with the morphology step as well the silhouettes still agree
    r2 = refine_sequence(snaps, config=RefineConfig(pose="affine"))
    assert min(mask_iou(p[..., 3] > 127, r2.pictures[0][..., 3] > 127) for p in r2.pictures[1:]) > 0.93


def test_real_sequence_gets_smoother_and_keeps_its_animals(camel):
    r = refine_sequence(camel)
    n = len(camel)
    assert len(r.pictures) == n and len({p.shape for p in r.pictures}) == 1
    assert r.pose[0] == "identity" and set(r.pose[1:]) <= {"affine", "similarity"}
    assert r.stable_from == "auto" and r.regression.control_points == 4

    def bumpiness(tracks):  # mean second difference of the trajectories
        return float(np.linalg.norm(np.diff(tracks, 2, axis=0), axis=2).mean())

    assert bumpiness(r.points) < 0.7 * bumpiness(r.tracks)
    # the refined pictures put the carried points where the regression says: the outline
    # of each refined silhouette passes within 2 px of its smoothed points (median)
    for k, pic in enumerate(r.pictures):
        edge = cv2.Canny((pic[..., 3] > 127).astype(np.uint8) * 255, 50, 150) > 0
        dist = cv2.distanceTransform((~edge).astype(np.uint8), cv2.DIST_L2, 5)
        xy = np.clip(np.round(r.points[k]).astype(int), 0, [pic.shape[1] - 1, pic.shape[0] - 1])
        assert np.median(dist[xy[:, 1], xy[:, 0]]) < 2.0, r.ids[k]
    # every animal keeps its size within 15% (the pose step only evens out small differences)
    areas = np.array([(p[..., 3] > 127).sum() for p in r.pictures])
    originals = np.array([(c.rgba[..., 3] > 127).sum() for c in camel])
    assert np.all(np.abs(areas / originals - 1) < 0.15)
    # rest() puts every refined snapshot back where its individual stands in its picture
    for k in (1, n - 1):
        assert _back_in_place(r, k, camel[k]) > 0.85, r.ids[k]
    # the placements put the reference's cut-out on the canvas unchanged
    back = cv2.warpAffine(camel[0].rgba, r.placements[0], r.pictures[0].shape[1::-1])
    assert mask_iou(back[..., 3] > 127, r.pictures[0][..., 3] > 127) > 0.9


def test_stable_region_and_its_errors(camel):
    ref = camel[2]
    # a region around the camel's back and head, in the reference's picture coordinates
    x0, y0 = ref.origin
    h, w = ref.rgba.shape[:2]
    top = np.array([[x0 - 5, y0 - 5], [x0 + w + 5, y0 - 5], [x0 + w + 5, y0 + 0.35 * h], [x0 - 5, y0 + 0.35 * h]])
    r = refine_sequence(camel, reference=2, stable=[top])
    assert r.stable_from == "region" and "affine" in r.pose and len(r.stable) >= 10
    assert np.all((r.tracks[2][r.stable][:, 1] + r.origin[1]) / r.scale <= y0 + 0.35 * h + 1)
    nowhere = np.array([[0.0, 0.0], [3, 0], [3, 3]])
    with pytest.raises(ConfigError, match="holds 0 outline points"):
        refine_sequence(camel, reference=2, stable=[nowhere])
    with pytest.raises(ConfigError, match="at least 2"):
        refine_sequence(camel[:1])
    with pytest.raises(ConfigError, match="pose"):
        RefineConfig(pose="projective")


def test_apply_affine_is_row_vector_convention():
    a = np.array([[2.0, 0.0, 1.0], [0.0, 3.0, -1.0]])
    assert np.allclose(apply_affine(a, [[1.0, 1.0], [0.0, 2.0]]), [[3, 2], [1, 5]])


def test_appearance_regions_carry_the_reference_coat(camel):
    # every other camel gets a redder, darker coat (another individual); the reference's
    # hump and back, marked as the appearance region, must come back on them
    snaps = [s if k % 2 == 0 else SnapshotCrop(s.id, np.dstack([np.clip(s.rgba[..., :3] * [1.1, 0.75, 0.6], 0, 255)
                                                                 .astype(np.uint8), s.rgba[..., 3]]), s.origin)
             for k, s in enumerate(camel)]
    ref = snaps[0]
    x0, y0 = ref.origin
    h, w = ref.rgba.shape[:2]
    hump = np.array([[x0 + 0.25 * w, y0], [x0 + 0.75 * w, y0], [x0 + 0.75 * w, y0 + 0.45 * h], [x0 + 0.25 * w, y0 + 0.45 * h]])
    plain = refine_sequence(snaps)
    r = refine_sequence(snaps, appearance=[hump])
    assert r.appearance == tuple(s.id for s in snaps[1:])
    canvas_hump = hump - r.origin
    cx0, cy0 = canvas_hump.min(0).astype(int) + 10
    cx1, cy1 = canvas_hump.max(0).astype(int) - 10
    for k in range(1, len(snaps), 2):
        inside = r.pictures[k][..., 3] > 200
        box = np.zeros_like(inside)
        box[cy0:cy1, cx0:cx1] = True
        sel = inside & box
        # red/blue ratio inside the region: the reference's coat (about 1.2), not the red one (about 2)
        rb = lambda pic: pic[..., 0][sel].mean() / max(1.0, pic[..., 2][sel].mean())
        assert rb(r.pictures[k]) < 0.5 * (rb(plain.pictures[k]) + rb(plain.pictures[0])), r.ids[k]
        # the silhouette is the snapshot's own, and the legs (below the region) keep their coat
        assert np.array_equal(r.pictures[k][..., 3], plain.pictures[k][..., 3])
        legs = np.zeros_like(inside)
        legs[int(cy1 + 0.3 * h):] = True
        assert np.array_equal(r.pictures[k][legs], plain.pictures[k][legs])


def test_branches_off_the_path_are_refined_from_their_parent(camel):
    # the last two camels as snapshots off the path, hanging from the path's 3rd and from each other
    n = len(camel)
    r = refine_sequence(camel, branches={n - 2: 2, n - 1: n - 2})
    assert r.path == n - 2 and r.branches == {camel[n - 2].id: camel[2].id, camel[n - 1].id: camel[n - 2].id}
    assert r.points.shape == r.tracks.shape == (n, 100, 2) and r.regression.smoothed.shape[0] == n - 2
    assert np.array_equal(r.points[n - 2 :], r.tracks[n - 2 :])  # posed, not regressed
    for k in (n - 2, n - 1):
        assert _back_in_place(r, k, camel[k]) > 0.9, r.ids[k]
    with pytest.raises(ConfigError, match="branches"):
        refine_sequence(camel, branches={1: 0})
