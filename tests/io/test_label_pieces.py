"""label_pieces: OpenCV's labelling numbered as scipy.ndimage.label numbers it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage

from zoopraxis.errors import ConfigError
from zoopraxis.io._masks import label_pieces

STRUCTURE = {8: np.ones((3, 3), bool), 4: None}  # None: ndimage's cross


@settings(max_examples=200, deadline=None)
@given(arrays(bool, st.tuples(st.integers(1, 24), st.integers(1, 24))), st.sampled_from([8, 4]))
def test_same_labels_as_ndimage(mask, connectivity):
    want, want_count = ndimage.label(mask, structure=STRUCTURE[connectivity])
    got, count = label_pieces(mask, connectivity=connectivity)
    assert count == want_count
    np.testing.assert_array_equal(got, want)


def test_many_pieces_of_a_real_size_picture():
    rng = np.random.default_rng(3)
    mask = ndimage.binary_opening(rng.random((480, 854)) < 0.45)
    want, want_count = ndimage.label(mask, structure=np.ones((3, 3), bool))
    got, count = label_pieces(mask)
    assert count == want_count > 100
    np.testing.assert_array_equal(got, want)


def test_bad_connectivity_is_refused():
    with pytest.raises(ConfigError, match="connectivity: expected 8 or 4, got 6"):
        label_pieces(np.ones((3, 3), bool), connectivity=6)
