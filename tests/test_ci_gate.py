"""In CI (CI=true) what a test needs and lacks is a failure; on a user's machine a skip."""

from __future__ import annotations

import pytest

import conftest


@pytest.mark.parametrize("ci, outcome", [(True, pytest.fail.Exception), (False, pytest.skip.Exception)])
def test_missing_data_fails_in_ci_and_skips_elsewhere(tmp_path, monkeypatch, ci, outcome):
    monkeypatch.setattr(conftest, "IN_CI", ci)
    with pytest.raises(outcome, match="the data not found at .*nowhere"):
        conftest.need_folder(tmp_path / "nowhere", "the data")
    assert conftest.need_folder(tmp_path, "the data") == tmp_path

