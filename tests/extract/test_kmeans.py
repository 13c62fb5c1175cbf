"""kmeans_labels: the one k-means of extraction (colour-model starts, background clusters)."""

import cv2
import numpy as np
import pytest
from scipy.cluster.vq import kmeans2

from zoopraxis.errors import ConfigError
from zoopraxis.extract._kmeans import kmeans_labels


def _blobs(seed=0, n=200, centres=((0, 0, 0), (40, 5, -10), (10, 60, 30))):
    rng = np.random.default_rng(seed)
    return np.vstack([rng.normal(c, 3.0, (n, 3)) for c in centres])


def _same_partition(a, b):
    """Labels equal up to renaming the clusters."""
    pairs = set(zip(a.tolist(), b.tolist()))
    return len(pairs) == len(set(a.tolist())) == len(set(b.tolist()))


def test_is_opencv_kmeans_plus_plus_with_the_seed():
    pts = _blobs(seed=1) + np.random.default_rng(2).normal(0, 8, (600, 3))  # overlapping: the start matters
    for seed, iterations, tolerance in ((0, 10, 0.5), (3, 25, 0.0)):
        cv2.setRNGSeed(seed)
        crit = (cv2.TERM_CRITERIA_MAX_ITER + cv2.TERM_CRITERIA_EPS, iterations, tolerance)
        _, ref, _ = cv2.kmeans(pts.astype(np.float32), 5, None, crit, 1, cv2.KMEANS_PP_CENTERS)
        labels = kmeans_labels(pts, 5, seed=seed, iterations=iterations, tolerance=tolerance)
        assert labels.dtype == np.intp and np.array_equal(labels, ref.ravel())
        assert np.array_equal(labels, kmeans_labels(pts, 5, seed=seed, iterations=iterations, tolerance=tolerance))


def test_separated_clusters_agree_with_scipy():
    pts = _blobs(seed=4)
    _, ref = kmeans2(pts, 3, minit="++", seed=np.random.default_rng(0))
    labels = kmeans_labels(pts, 3, iterations=25, tolerance=0.0)
    assert _same_partition(labels, ref)
    assert _same_partition(labels, np.repeat([0, 1, 2], 200))


def test_few_distinct_values_and_few_points():
    flat = np.zeros((1000, 3))
    flat[500:] = 10.0
    counts = np.sort(np.bincount(kmeans_labels(flat, 5, iterations=25, tolerance=0.0), minlength=5))[::-1]
    assert (counts[:2] >= 495).all()  # the two values, each one cluster ...
    assert (counts[2:] <= 2).all()  # ... and the rest a point or two, which callers drop
    assert np.array_equal(kmeans_labels(flat, 1), np.zeros(1000, np.intp))
    assert set(kmeans_labels(flat[498:502], 10).tolist()) <= {0, 1, 2, 3}  # k is capped at N


def test_bad_points():
    with pytest.raises(ConfigError, match="k-means"):
        kmeans_labels(np.zeros(10), 2)
    with pytest.raises(ConfigError, match="k-means"):
        kmeans_labels(np.zeros((10, 3)), 2, iterations=0)
