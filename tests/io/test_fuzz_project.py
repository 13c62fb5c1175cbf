"""Fuzzing the project loader: any JSON document is either a Project or one InputFileError."""

from __future__ import annotations

import copy
import json
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from zoopraxis.errors import ZoopraxisError
from zoopraxis.io import parse_project

ROOT = Path("/nonexistent/project")
VALID = {"schema_version": 1, "images": ["herd.jpg"],
         "snapshots": [{"id": "a", "image": "herd.jpg", "box": [1, 2, 30, 40]},
                       {"id": "b", "image": "herd.jpg", "box": [5, 5, 50, 60], "fg": [[[10, 10]]], "bg": []}],
         "animation": {"fps": 25, "seconds": 2}}

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=12)


def _paths(doc, prefix=()):
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, prefix + (i,))


PATHS = [p for p in _paths(VALID) if p]


def _check(doc):
    try:
        parse_project(doc, ROOT)
    except ZoopraxisError as exc:
        assert "\n" not in str(exc) and str(exc).strip()


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(json_values)
def test_any_document(doc):
    _check(doc)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PATHS), json_values)
def test_one_value_replaced(path, value):
    doc = copy.deepcopy(VALID)
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    _check(doc)
