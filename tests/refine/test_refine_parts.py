"""Pose, morphology and appearance consistency, against independent references."""

import numpy as np
import pytest
from scipy.interpolate import make_lsq_spline
from skimage.transform import SimilarityTransform

from zoopraxis.errors import ConfigError
from zoopraxis.refine import apply_affine, fit_affine, invert_affine, region_mask, regress, sequence_params, transfer
from zoopraxis.refine._morphology import DEGREE, control_point_count, design_matrix


def _random_points(n=30, seed=0):
    return np.random.default_rng(seed).uniform(0, 200, (n, 2))


def test_affine_fit_matches_skimage_and_recovers_exact_maps():
    src = _random_points()
    truth = np.array([[1.2, 0.3, 10.0], [-0.2, 0.9, -5.0]])
    dst = apply_affine(truth, src) + np.random.default_rng(1).normal(0, 0.5, src.shape)
    ours = fit_affine(src, dst)
    ref = np.linalg.lstsq(np.c_[src, np.ones(len(src))], dst, rcond=None)[0].T  # ordinary least squares
    assert np.abs(ours - ref).max() < 1e-9
    assert np.abs(fit_affine(src, apply_affine(truth, src)) - truth).max() < 1e-9
    assert np.abs(invert_affine(truth) @ np.r_[apply_affine(truth, [3.0, 4.0]), 1] - [3, 4]).max() < 1e-12


def test_similarity_fit_matches_skimage():
    src = _random_points(seed=2)
    a = np.deg2rad(20)
    truth = np.array([[1.3 * np.cos(a), -1.3 * np.sin(a), 4.0], [1.3 * np.sin(a), 1.3 * np.cos(a), 7.0]])
    dst = apply_affine(truth, src) + np.random.default_rng(3).normal(0, 1.0, src.shape)
    ref = SimilarityTransform.from_estimate(src, dst).params[:2]
    assert np.abs(fit_affine(src, dst, model="similarity") - ref).max() < 1e-9


def test_pose_fit_refuses_collinear_or_too_few_points():
    line = np.c_[np.arange(10.0), 2 * np.arange(10.0)]
    with pytest.raises(ConfigError, match="one line"):
        fit_affine(line, line + 1)
    with pytest.raises(ConfigError, match="at least 3"):
        fit_affine(line[:2], line[:2])


def test_design_matrix_is_scipys_least_squares_spline():
    # one IRLS iteration is plain least squares: the same curve as scipy's make_lsq_spline
    t = sequence_params(np.random.default_rng(4).uniform(0.5, 2.0, 19))
    y = np.sin(4 * t) * 30 + np.random.default_rng(5).normal(0, 2, t.shape)
    m = control_point_count(len(t))
    assert m == 10
    knots = np.r_[[0.0] * DEGREE, np.linspace(0, 1, m - DEGREE + 1), [1.0] * DEGREE]
    ref = make_lsq_spline(t, y, knots, k=DEGREE)(t)
    tracks = np.stack([np.c_[y, -y]], axis=1)  # (n, 1, 2)
    ours = regress(tracks, np.diff(t), iterations=1).smoothed[:, 0]
    assert np.abs(ours[:, 0] - ref).max() < 1e-6 and np.abs(ours[:, 1] + ref).max() < 1e-6  # values ~30
    assert np.allclose(design_matrix(t, m).sum(1), 1.0)


def test_params_are_spaced_by_the_shape_distances():
    t = sequence_params([1.0, 3.0, 0.0, 2.0])
    assert t[0] == 0 and t[-1] == 1 and np.all(np.diff(t) > 0)
    assert np.isclose((t[2] - t[1]) / (t[1] - t[0]), 3.0)
    with pytest.raises(ConfigError):
        sequence_params([1.0, -1.0])


def test_irls_resists_an_outlier_that_pulls_least_squares():
    t = np.linspace(0, 1, 16)
    clean = np.stack([np.c_[100 * t, 20 * np.sin(3 * t)]] * 3, axis=1)
    noisy = clean + np.random.default_rng(6).normal(0, 0.5, clean.shape)
    noisy[7, 1] += [0, 40]  # one point of one snapshot mismatched
    robust = regress(noisy, np.diff(t))
    plain = regress(noisy, np.diff(t), iterations=1)
    err_robust = np.linalg.norm(robust.smoothed[7, 1] - clean[7, 1])
    err_plain = np.linalg.norm(plain.smoothed[7, 1] - clean[7, 1])
    assert err_robust < 0.5 * err_plain and err_robust < 4.0
    assert robust.weights[7, 1] < 0.2 and robust.weights[:, 0].min() > 0.5
    # too few snapshots: nothing to smooth, the input comes back
    short = regress(noisy[:4], np.diff(t[:4]))
    assert short.control_points == 0 and np.array_equal(short.smoothed, noisy[:4])


def test_appearance_transfer_moves_the_region_and_keeps_the_silhouette():
    h, w = 80, 120
    yy, xx = np.mgrid[:h, :w]
    body = ((xx - 60) / 45.0) ** 2 + ((yy - 40) / 25.0) ** 2 <= 1
    ref = np.zeros((h, w, 4), np.uint8)
    ref[body] = [200, 40, 40, 255]
    target = np.zeros((h, w, 4), np.uint8)
    target[np.roll(body, 6, axis=1)] = [40, 40, 200, 255]  # the same body, 6 px to the right
    theta = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    outline = np.c_[60 + 45 * np.cos(theta), 40 + 25 * np.sin(theta)]
    region = region_mask((h, w), [np.array([[30.0, 25], [55, 25], [55, 55], [30, 55]])])
    out, weight = transfer(ref, target, region, outline, outline + [6, 0], feather=1.5)
    assert np.array_equal(out[..., 3], target[..., 3])
    assert (out[30:50, 40:57, 0] > 180).all()        # the region, moved 6 px, is red now
    assert (out[30:50, 75:95] == target[30:50, 75:95]).all()  # the rest is untouched
    assert weight.max() <= 1.0 and weight[~target[..., 3].astype(bool)].max() == 0


def test_scale_model_and_the_auto_fallbacks():
    from zoopraxis.refine import anisotropy, pose_affines, turn_deg

    src = _random_points(seed=7)
    dst = 1.4 * (src - 100) + [120, 90] + np.random.default_rng(8).normal(0, 0.3, src.shape)
    ours = fit_affine(src, dst, model="scale")
    # least squares of [x - mx, y - my] s = [x' - mx', y' - my'], solved independently
    cs, cd = src - src.mean(0), dst - dst.mean(0)
    s = np.linalg.lstsq(cs.reshape(-1, 1), cd.reshape(-1), rcond=None)[0][0]
    assert np.allclose(ours[:, :2], s * np.eye(2)) and abs(turn_deg(ours)) < 1e-12
    a = np.deg2rad(30)
    rot = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0]])
    assert abs(turn_deg(rot) - 30) < 1e-9 and abs(anisotropy(rot) - 1) < 1e-12
    # auto: a sheared match falls back to a similarity, a turned one to a scale
    ref = src
    sheared = apply_affine(np.array([[1.0, 0.35, 0], [0, 1.0, 0]]), src)  # stretch 1.42, turn 10 degrees
    turned = apply_affine(rot, src)
    affines, used = pose_affines(np.stack([ref, sheared, turned, 1.1 * src]), 0, np.arange(len(src)), model="auto")
    assert used == ("identity", "similarity", "scale", "affine")
    assert abs(turn_deg(affines[2])) < 1e-9
