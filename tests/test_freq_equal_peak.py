"""The frequency at equal peak (jointnet.validation.frequency) against exact periods.

The reference histories here are a bilinear oscillator (Eq. 1) integrated to 1e-11 by
scipy, read as the time reference reads its displacement (the largest maximum between
up-crossings ends a cycle); the prediction is Eq. (2), the oscillator's exact frequency
at a given peak (jointnet.laws.transition_frequency, checked against the energy
integral in tests/test_laws_transition.py). The metric must find the two equal.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from jointnet.errors import InputError
from jointnet.laws import transition_frequency
from jointnet.validation.frequency import WINDOW_CYCLES, freq_at_equal_peak
from jointnet.validation.structure import compare_metrics

F0, F1, EPS = 4.0, 10.0, 1.0e-3  # Hz, Hz, m: a floating and a contact frequency, clearance


def _bilinear(zeta: float, peak0: float, t_end: float):
    """Dense solution of Eq. (1) with viscous damping ``2 zeta omega1 v`` (s, m)."""
    w0, w1 = 2 * np.pi * F0, 2 * np.pi * F1

    def rhs(t, y):
        x, v = y
        if abs(x) <= EPS:
            force = w0**2 * x
        else:
            force = w1**2 * x - (w1**2 - w0**2) * EPS * np.sign(x)
        return [v, -2 * zeta * w1 * v - force]

    return solve_ivp(
        rhs, (0.0, t_end), [peak0, 0.0], rtol=1e-11, atol=1e-15, max_step=1e-3, dense_output=True
    ).sol


def _peaks(t: np.ndarray, x: np.ndarray):
    """Release and the largest maximum between up-crossings (parabolic refinement)."""
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tk, ak = [0.0], [float(x[0])]
    for i0, i1 in zip(up[:-1], up[1:], strict=True):
        i = i0 + int(np.argmax(x[i0:i1]))
        y0, y1, y2 = x[i - 1 : i + 2]
        d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
        tk.append(float(t[i] + d * (t[1] - t[0])))
        ak.append(float(y1 - 0.25 * (y0 - y2) * d))
    return np.array(tk), np.array(ak)


def _law(w_max: float):
    """Eq. (2) sampled densely in the peak, as a prediction's cycles sample it."""
    w = np.linspace(EPS * (1 + 1e-6), w_max, 4000)
    return w, transition_frequency(F0, F1, EPS, w - EPS)


def test_mean_peak_pairing_is_exact_on_a_decaying_bilinear_oscillator():
    # zeta = 1 %: the peak falls ~6 % a cycle, from 6 eps down to 1.3 eps, where Eq. (2)
    # changes fastest with the peak.
    sol = _bilinear(0.01, 6 * EPS, 3.0)
    t = np.arange(0.0, 3.0, 2e-5)
    tk, ak = _peaks(t, sol(t)[0])
    keep = ak > 1.3 * EPS
    tk, ak = tk[keep], ak[keep]
    n = tk.size - 1
    assert n >= 15
    w, f = _law(6 * EPS)
    one = freq_at_equal_peak(tk, ak, n, w, f, window=1)
    two = freq_at_equal_peak(tk, ak, n, w, f)
    # Paired at the cycle's mean peak the error left is second order in the drop per
    # cycle (measured 1.0e-3 with the 6 % drop) plus the damping's own shift (5e-5).
    assert abs(one.worst) < 2e-3
    assert abs(two.worst) < 2e-3
    assert one.n_outside == 0
    # The start peak (the pairing before this release) misses by f'(a) da / 2: 3.2 %.
    start = np.interp(ak[:-1], w, f) * np.diff(tk) - 1.0
    assert np.max(np.abs(start)) > 2e-2


def test_two_cycle_window_halves_the_peak_time_jitter_of_a_ripple():
    # A higher mode's ripple (3 % of the clearance at 63.7 Hz, decaying) added to the
    # displacement moves the peak times; Eq. (2) is still the truth.
    sol = _bilinear(0.003, 4 * EPS, 4.0)
    t = np.arange(0.0, 4.0, 1.0 / (200 * 63.7))
    x = sol(t)[0] + 0.03 * EPS * np.sin(2 * np.pi * 63.7 * t + 0.3) * np.exp(-0.5 * t)
    tk, ak = _peaks(t, x)
    keep = ak > 1.2 * EPS
    tk, ak = tk[keep], ak[keep]
    w, f = _law(4.5 * EPS)
    one = freq_at_equal_peak(tk, ak, tk.size - 1, w, f, window=1)
    two = freq_at_equal_peak(tk, ak, tk.size - 1, w, f, window=2)
    assert WINDOW_CYCLES == 2
    # measured: rms 0.68 % per cycle, 0.27 % over two cycles; worst 1.5 % and 0.65 %
    assert two.rms < 0.6 * one.rms
    assert abs(two.worst) < 1e-2
    assert abs(one.worst) > abs(two.worst)


def test_sign_bias_and_the_windows_outside_the_predicted_peaks():
    tk = np.arange(7) * 0.1  # 10 Hz reference cycles
    ak = np.linspace(7.0, 1.0, 7) * EPS
    # the prediction: 9.5 Hz, sampled only down to 2.9 eps
    w = np.array([2.9, 7.0]) * EPS
    r = freq_at_equal_peak(tk, ak, 6, w, [9.5, 9.5])
    # windows (cycle 0-1) ... (4-5); cycle 4's mean peak is 2.5 eps and cycle 5's 1.5:
    # windows 3-4 and 4-5 are outside the predicted range
    assert r.first_cycle.tolist() == [0, 1, 2]
    assert r.n_outside == 2
    np.testing.assert_allclose(r.rel_err, -0.05, rtol=1e-12)  # 9.5 / 10 - 1, exact floats
    assert r.worst == pytest.approx(-0.05, rel=1e-12)
    assert r.median == pytest.approx(-0.05, rel=1e-12)


@pytest.mark.parametrize(
    ("args", "item"),
    [
        ((np.arange(3.0), np.ones(2), 1, [1.0], [1.0]), "ref_peak"),
        ((np.arange(3.0), np.ones(3), 3, [1.0], [1.0]), "n_cycles"),
        ((np.zeros(3), np.ones(3), 2, [1.0], [1.0]), "ref_peak_t"),
        ((np.arange(3.0), np.ones(3), 2, [1.0], [0.0]), "pred_freq_hz"),
        ((np.arange(3.0), np.ones(3), 2, [1.0, 2.0], [1.0]), "pred_freq_hz"),
    ],
)
def test_bad_arguments_name_the_item(args, item):
    with pytest.raises(InputError) as err:
        freq_at_equal_peak(*args)
    assert err.value.item == item


def test_compare_metrics_reports_the_signed_worst_at_equal_peak():
    # a reference at 10 Hz whose peak falls 10 % a cycle; a prediction 2 % below at
    # every peak: the worst is -2 % (signed), its magnitude 2 %
    n = 12
    peak_t = np.arange(n + 1) * 0.1
    peak_w = 0.02 * 0.9 ** np.arange(n + 1)
    hist = SimpleNamespace(
        amplitude=peak_w, peak_t=peak_t, freq_hz=np.full(n, 10.0), n_cycles=n,
        joint_names=(), last_contact_t=np.zeros(0),
    )  # fmt: skip
    pk = 0.02 * 0.9 ** np.arange(n + 2)
    dec = SimpleNamespace(
        t_s=np.cumsum(np.full(n + 1, 1 / 9.8)), peak0=pk[0], peak_m=pk[1:],
        peak_start=pk[:-1], freq_hz=np.full(n + 1, 9.8), n_cycles=n + 1,
        joint_names=(), switch_t_s=np.zeros(0), contact=np.zeros((n + 1, 0), bool),
    )  # fmt: skip
    fr = compare_metrics(hist, dec)["freq"]
    assert fr["worst_rel_err_by_amplitude"] == pytest.approx(-0.02, rel=1e-9)  # 9.8/10 - 1
    assert fr["max_rel_err_by_amplitude"] == pytest.approx(0.02, rel=1e-9)
    assert fr["median_rel_err_by_amplitude"] == pytest.approx(-0.02, rel=1e-9)
    assert fr["by_amplitude_window_cycles"] == WINDOW_CYCLES
