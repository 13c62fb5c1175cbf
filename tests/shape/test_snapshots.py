"""auxiliary_contours and describe_silhouettes: labelled contours from a file's form."""

import numpy as np
import pytest
from conftest import disk

from zoopraxis.errors import ConfigError
from zoopraxis.shape import AuxiliaryContour, auxiliary_contours, describe_silhouettes


def test_the_files_form_gives_the_same_contours():
    legs = AuxiliaryContour("legs", [[35, 30], [35, 45]])
    made = auxiliary_contours({"a": [{"label": "legs", "xy": [[35, 30], [35, 45]]}, legs], "b": []})
    assert set(made) == {"a", "b"} and made["b"] == ()
    assert [c.label for c in made["a"]] == ["legs", "legs"] and made["a"][1] is legs
    assert made["a"][0].xy.dtype == np.float64 and np.array_equal(made["a"][0].xy, legs.xy)
    assert auxiliary_contours(None) == {}


def test_describe_silhouettes_takes_either_form():
    masks = {"a": disk(radius=20), "b": disk(radius=15)}
    raw = {"a": [{"label": "legs", "xy": [[35, 30], [35, 45]]}]}
    built = {"a": [AuxiliaryContour("legs", [[35, 30], [35, 45]])]}
    from_raw, _ = describe_silhouettes(masks, n_points=40, auxiliary=raw)
    from_built, _ = describe_silhouettes(masks, n_points=40, auxiliary=built)
    assert from_raw["a"].shape.label_names == ("outline", "legs")
    assert np.array_equal(from_raw["a"].histograms, from_built["a"].histograms)


@pytest.mark.parametrize("item, why", [
    ({"label": "outline", "xy": [[0, 0], [1, 1]]}, "outline"),
    ({"label": "leg", "xy": [[0, 0]]}, "k >= 2"),
    ({"label": "leg", "xy": [[0, 0], [np.nan, 1]]}, "finite"),
    ({"label": "leg"}, "expected an AuxiliaryContour"),
])
def test_unusable_contours_are_named(item, why):
    with pytest.raises(ConfigError, match=rf"b\[1\]: .*{why}"):
        auxiliary_contours({"b": [{"label": "ok", "xy": [[0, 0], [2, 2]]}, item]})
