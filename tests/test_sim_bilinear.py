"""Tests of jointnet.sim.bilinear: the time-domain reference for Eq. (1)."""

from __future__ import annotations

import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.laws import transition_frequency
from jointnet.sim.bilinear import (
    BilinearOscillator,
    damping_ratio_from_log_decrement,
    simulate_bilinear,
    simulate_bilinear_rk4,
)
from jointnet.sim.extract import find_peaks, zero_crossings

EPS = 1e-3


def _sim_frequency(f0: float, f1: float, eps_over_a: float) -> tuple[float, float]:
    a = EPS / eps_over_a
    osc = BilinearOscillator(f0=f0, f1=f1, eps=EPS)
    f_law = float(transition_frequency(f0, f1, EPS, a))
    h = simulate_bilinear(osc, EPS + a, 2.3 / f_law)
    up = h.zero_times[1::2]  # released at +peak: the first crossing goes down
    return 1.0 / (up[1] - up[0]), f_law


CASES = [
    (10.0, 20.0, 1.0),
    (10.0, 10.5, 100.0),
    (1.0, 10.0, 0.01),
    (5.0, 50.0, 3.0),
    (0.0, 10.0, 1.0),
    (0.0, 10.0, 100.0),
    (0.0, 10.0, 0.01),
]


@pytest.mark.parametrize(("f0", "f1", "eps_over_a"), CASES)
def test_period_matches_eq2(f0, f1, eps_over_a):
    f_sim, f_law = _sim_frequency(f0, f1, eps_over_a)
    # Eq. (2)/(3) is exact for Eq. (1) with a = peak - eps (docs/theory.md §R1); the
    # event-located zero crossings carry DOP853's rtol 1e-12, so 1e-6 is a wide margin.
    np.testing.assert_allclose(f_sim, f_law, rtol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [1.05, 1.5, 2.0, 4.0, 10.0])
@pytest.mark.parametrize("eps_over_a", [0.01, 0.1, 1.0, 10.0, 100.0])
def test_period_matches_eq2_grid(ratio, eps_over_a):
    for f0 in (10.0, 0.0):
        f1 = ratio * 10.0
        f_sim, f_law = _sim_frequency(f0, f1, eps_over_a)
        # Same reason as test_period_matches_eq2.
        np.testing.assert_allclose(f_sim, f_law, rtol=1e-6)


def test_frequency_from_sampled_history():
    # The uniformly sampled output (not the events) through extract's Hermite zero
    # crossings must give the same period.
    osc = BilinearOscillator(f0=10.0, f1=20.0, eps=EPS)
    f_law = float(transition_frequency(10.0, 20.0, EPS, 2e-3))
    h = simulate_bilinear(osc, 3e-3, 2.3 / f_law, n_out=4001)
    up = zero_crossings(h.t, h.w, h.v, direction="up")
    # Hermite error O(dt^4) with dt = T/1700 is ~1e-10 of a period.
    np.testing.assert_allclose(1.0 / np.diff(up), f_law, rtol=1e-8)


def test_energy_conserved_and_peak_returns():
    osc = BilinearOscillator(f0=3.0, f1=12.0, eps=EPS)
    h = simulate_bilinear(osc, 4e-3, 1.0, n_out=20001)
    pk = find_peaks(h.t, h.w)
    # Undamped: every peak returns to the release point; the parabolic refinement
    # on a T/4000 grid is exact to ~1e-10 relative.
    np.testing.assert_allclose(pk.value, 4e-3, rtol=1e-8)
    # Two switches per crossing of the clearance, four per cycle.
    assert h.switch_times.size >= 4 * (pk.value.size)


def test_switch_times_are_at_the_clearance():
    osc = BilinearOscillator(f0=0.0, f1=10.0, eps=EPS)
    h = simulate_bilinear(osc, 2e-3, 0.5, n_out=50001)
    w_at = np.interp(h.switch_times, h.t, np.abs(h.w))
    # Linear interpolation on a 1e-5 s grid at speed ~0.06 m/s: error < 1e-8 m.
    np.testing.assert_allclose(w_at, EPS, atol=1e-8)


def test_free_flight_inside_is_uniform_motion():
    osc = BilinearOscillator(f0=0.0, f1=10.0, eps=EPS)
    h = simulate_bilinear(osc, 2e-3, 0.2, n_out=20001)
    inside = np.abs(h.w) < 0.9 * EPS
    v_in = h.v[inside]
    # f0 = 0: no force inside the clearance, the velocity is constant in each
    # passage (up to the solver tolerance 1e-12).
    np.testing.assert_allclose(np.abs(v_in), np.abs(v_in[0]), rtol=1e-9)


def test_rk4_converges_to_event_solution():
    osc = BilinearOscillator(f0=10.0, f1=20.0, eps=EPS)
    ref = simulate_bilinear(osc, 3e-3, 0.3, n_out=6001)  # samples every 5e-5 s
    dts, errs = [], []
    for stride in (16, 8, 4, 2, 1):
        dt = 5e-5 * stride
        r = simulate_bilinear_rk4(osc, 3e-3, 0.3, dt)
        ref_w = ref.w[::stride]
        n = min(ref_w.size, r.w.size)
        dts.append(dt)
        errs.append(np.max(np.abs(r.w[:n] - ref_w[:n])))
    order = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    # RK4 is 4th order, but the force's slope jumps at the switches and a step that
    # straddles one is locally O(dt^3); where the switch falls in the step varies
    # with dt, so the error is erratic: the fitted order over a 16x range (measured
    # 2.9) must lie in [2.5, 4.5].
    assert 2.5 < order < 4.5, order
    # 1000 steps per contact period: the error is below 1e-6 of the 3 mm release.
    assert errs[-1] < 1e-6 * 3e-3


def test_damping_ratio_gives_log_decrement():
    # With eps = 0 the oscillator is linear; its decay must have the decrement asked.
    delta = 0.05
    zeta = damping_ratio_from_log_decrement(delta)
    osc = BilinearOscillator(f0=5.0, f1=5.0, eps=0.0, damping_ratio=zeta)
    h = simulate_bilinear(osc, 1e-2, 2.0, n_out=20001)
    pk = find_peaks(h.t, h.w)
    # Exact for linear viscous damping; parabolic peaks on T/2000 grid ~1e-7.
    np.testing.assert_allclose(np.log(pk.value[:-1] / pk.value[1:]), delta, rtol=1e-5)


def test_bad_input():
    with pytest.raises(InputError):
        BilinearOscillator(f0=-1.0, f1=10.0, eps=EPS)
    with pytest.raises(InputError):
        BilinearOscillator(f0=1.0, f1=0.0, eps=EPS)
    with pytest.raises(InputError):
        simulate_bilinear(BilinearOscillator(1.0, 2.0, EPS), 2e-3, -1.0)
