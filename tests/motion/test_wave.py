"""Body waves (paper section 2.3.1): skeleton angles, the periodic extension, the kept
Fourier coefficients, checked against numpy/scipy and on the real lamprey and worm."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.fft

from zoopraxis.motion import (
    angles_from_coefficients,
    energy_share,
    fit_wave,
    periodic_extension,
    segment_angles,
    skeleton_from_angles,
    wave_coefficients,
)
from zoopraxis.motion._wave import extended_length

def _sine_body(k=30, amp=0.6, waves=1.3):
    s = np.arange(k - 1) / (k - 1)
    return amp * np.sin(2 * np.pi * waves * s) + 0.4  # a rotation of 0.4 rad


def test_angles_and_skeleton_round_trip():
    a = _sine_body()
    p = skeleton_from_angles(a, 2.5, (10.0, -3.0))
    back, r = segment_angles(p)
    assert np.allclose(back, a, atol=1e-12) and r == pytest.approx(2.5)
    assert np.allclose(np.linalg.norm(np.diff(p, axis=0), axis=1), 2.5)
    assert np.allclose(p[0], (10.0, -3.0))


def test_extension_closes_the_jump():
    a = _sine_body()
    x = periodic_extension(a, 0.5)
    assert len(x) == extended_length(len(a), 0.5) == len(a) + round(0.5 * len(a))
    steps = np.abs(np.diff(np.r_[x, x[0]]))
    # the periodic repetition has no jump larger than the signal's own steps or the ramp's
    ramp = abs(a[-1] - a[0]) / (len(x) - len(a) + 1)
    assert steps.max() <= max(np.abs(np.diff(a)).max(), ramp) + 1e-12
    assert np.array_equal(x[: len(a)], a)


def test_coefficients_against_scipy():
    a = _sine_body()
    c = wave_coefficients(a, n_coefficients=8, extension=0.25)
    ref = scipy.fft.rfft(periodic_extension(a, 0.25))[:8] / extended_length(len(a), 0.25)
    assert np.allclose(c, ref, atol=1e-12)
    assert c[0].real == pytest.approx(periodic_extension(a, 0.25).mean())  # u = 0: the mean direction


def test_energy_share_by_parseval():
    rng = np.random.default_rng(1)
    a = np.cumsum(rng.normal(0, 0.2, 40))
    x = periodic_extension(a, 0.25)
    f = np.abs(scipy.fft.fft(x)) ** 2
    kept = f[:8].sum() + f[-7:].sum()
    assert energy_share(a, extension=0.25) == pytest.approx(kept / f.sum(), rel=1e-12)
    assert energy_share(a, n_coefficients=len(x) // 2 + 1, extension=0.25) == pytest.approx(1.0)


def test_all_coefficients_give_the_signal_back():
    a = _sine_body(k=25)
    n = len(a)
    full = wave_coefficients(a, n_coefficients=extended_length(n, 0.25) // 2 + 1, extension=0.25)
    assert np.allclose(angles_from_coefficients(full, n, extension=0.25), a, atol=1e-10)


def test_lamprey_energy_and_reconstruction(lamprey):
    """The sea lamprey's 20-point midline (a water swimmer, not used to choose anything):
    the periodic extension raises the energy share of 8 coefficients (paper: 99% against 94%
    on its snake) and the skeleton comes back within 1% of the body length."""
    assert lamprey.points.shape == (78, 20, 2) and lamprey.fps == pytest.approx(50.0)
    fit = fit_wave(lamprey.points)
    s = fit.summary()
    assert s["energy_share_extended"] > s["energy_share_plain"] > 0.98
    assert s["shape_energy_share_extended"] > s["shape_energy_share_plain"]
    assert s["max_error_over_length_worst"] < 0.01


def test_worm_masks_energy_and_reconstruction(worm):
    """The crawling worm's 150 masks (the extension's 0.25 was chosen here): skeletons of 30
    points, the coil frames left out, reconstruction within 2% of the body length."""
    seq = worm
    # the coils of its SOURCE.md (frames 13-27, 100-109, 131-133; 28 frames) are left out,
    # and said why; no other frame is (24 of the 28 here: the others' axis is not shortened)
    coils = set(range(13, 28)) | set(range(100, 110)) | set(range(131, 134))
    assert set(seq.skipped) <= coils and len(set(seq.skipped) & coils) >= 22
    assert all("coil" in why for why in seq.skipped.values())
    assert seq.fps == pytest.approx(13.2)
    s = fit_wave(seq.points).summary()
    assert s["energy_share_extended"] >= s["energy_share_plain"] and s["energy_share_extended"] > 0.99
    assert s["max_error_over_length_worst"] < 0.02
