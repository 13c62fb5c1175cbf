"""Shared fixtures: the real data in ../shared/data beside the checkout."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


@pytest.fixture(scope="session")
def data_dir() -> Path:
    if not DATA.is_dir():
        pytest.skip(f"real data not found at {DATA}")
    return DATA


def disk(shape=(60, 80), centre=(40.0, 30.0), radius=15.0) -> np.ndarray:
    """A filled disc mask; centre is (x, y)."""
    rr, cc = np.mgrid[: shape[0], : shape[1]]
    return (cc - centre[0]) ** 2 + (rr - centre[1]) ** 2 <= radius**2
