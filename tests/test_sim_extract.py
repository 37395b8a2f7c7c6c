"""Tests of jointnet.sim.extract: peaks, envelopes, frequencies, decrements."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointnet.errors import InputError
from jointnet.sim.extract import (
    cycle_frequency,
    find_peaks,
    fit_linear_envelope,
    log_decrement,
    zero_crossings,
)


def test_parabolic_peaks_converge_third_order():
    f, phase = 3.0, 0.37
    errs = []
    for n in (200, 400, 800):
        t = np.linspace(0.0, 1.0, n + 1)
        p = find_peaks(t, np.cos(2 * np.pi * f * t - phase))
        errs.append(np.max(np.abs(p.value - 1.0)))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    # A parabola through three samples of a smooth peak errs by O(h^4) in value for
    # symmetric sampling and O(h^3) otherwise: the rate must be >= 2.8.
    assert np.all(rates > 2.8), rates


def test_peak_times_of_damped_sine():
    zeta, f = 0.02, 5.0
    wd = 2 * np.pi * f * np.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 2.0, 4001)
    x = np.exp(-zeta * 2 * np.pi * f * t) * np.cos(wd * t)
    p = find_peaks(t, x)
    # Successive maxima of a damped cosine are exactly one damped period apart;
    # parabolic peak times on T/400 samples are good to ~1e-7 s.
    np.testing.assert_allclose(np.diff(p.t), 2 * np.pi / wd, rtol=1e-5)
    m = find_peaks(t, x, kind="min")
    assert np.all(m.value < 0) and m.t.size == p.t.size + 1  # t = 0 is no interior max


def test_hermite_zero_crossings_beat_linear():
    w = 2 * np.pi * 4.0
    t = np.linspace(0.0, 1.0, 101)
    x, v = np.sin(w * t + 0.4), w * np.cos(w * t + 0.4)
    exact = (np.arange(1, 5) * 2 * np.pi - 0.4) / w
    herm = zero_crossings(t, x, v, direction="up")
    lin = zero_crossings(t, x, direction="up")
    # 25 samples per period: Hermite O(dt^4) ~1e-6 s, linear O(dt^2) ~1e-4 s.
    np.testing.assert_allclose(herm, exact, atol=5e-6)
    assert np.max(np.abs(lin - exact)) > 10 * np.max(np.abs(herm - exact))
    both = zero_crossings(t, x, v, direction="both")
    assert both.size == 8


def test_cycle_frequency_of_chirp_free_sine():
    t = np.linspace(0.0, 2.0, 2001)
    x = np.sin(2 * np.pi * 7.0 * t + 0.1)
    _, f = cycle_frequency(t, x, 2 * np.pi * 7.0 * np.cos(2 * np.pi * 7.0 * t + 0.1))
    # Hermite crossings on 140 samples per period: ~1e-9 relative.
    np.testing.assert_allclose(f, 7.0, rtol=1e-7)
    _, fp = cycle_frequency(t, x, method="peaks")
    # Parabolic peak times carry O(h^2) ~1e-5 relative error.
    np.testing.assert_allclose(fp, 7.0, rtol=1e-4)


@settings(max_examples=30, deadline=None)
@given(
    a0=st.floats(1e-3, 1.0),
    c=st.floats(1e-4, 0.5),
    t0=st.floats(0.0, 10.0),
)
def test_linear_fit_recovers_exact_lines(a0, c, t0):
    t = t0 + np.linspace(0.0, 1.0, 12)
    fit = fit_linear_envelope(t, a0 - c * t)
    # An exact line: only round-off (values ~1, 12 points).
    np.testing.assert_allclose(fit.slope_c, c, rtol=1e-8)
    np.testing.assert_allclose(fit.intercept, a0, rtol=1e-8, atol=1e-10)
    assert fit.r2 > 1 - 1e-12


def test_linear_fit_r2_of_exponential_is_lower():
    t = np.linspace(0.0, 3.0, 30)
    fit = fit_linear_envelope(t, np.exp(-t))
    # Independent check of R^2 against numpy's correlation coefficient.
    np.testing.assert_allclose(fit.r2, np.corrcoef(t, np.exp(-t))[0, 1] ** 2, rtol=1e-12)
    assert fit.r2 < 0.95


def test_log_decrement_forms():
    a = 0.02 * 0.95 ** np.arange(6)
    de, dp = log_decrement(a)
    # Geometric decay: ln(1/0.95) and 1 - 0.95 exactly (round-off only).
    np.testing.assert_allclose(de, -np.log(0.95), rtol=1e-12)
    np.testing.assert_allclose(dp, 0.05, rtol=1e-10)
    with pytest.raises(InputError):
        log_decrement(np.array([1.0, -1.0]))


def test_bad_input():
    with pytest.raises(InputError):
        find_peaks(np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]))
    with pytest.raises(InputError):
        fit_linear_envelope(np.array([0.0, 1.0]), np.array([1.0, 0.5]))
