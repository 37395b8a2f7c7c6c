"""Tests of jointnet.sim.two_cantilever: the impact reference of Figs. 8-9."""

from __future__ import annotations

import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.sim.extract import find_peaks, fit_linear_envelope
from jointnet.sim.two_cantilever import (
    TwoCantilever,
    clipped_dashpot_restitution,
    penalty_damping_ratio,
    simulate_impact_events,
    simulate_impact_rk4,
)

X0 = 0.02  # 20 mm release, 20 x the 1 mm half clearance


def _pair(e: float = 0.0, m1: float = 1.0, m2: float = 1.0) -> TwoCantilever:
    return TwoCantilever(m1=m1, m2=m2, f1=10.0, f2=15.0, eps=1e-3, restitution=e)


@pytest.fixture(scope="module")
def bouncy():
    s = _pair(e=0.5, m1=0.4, m2=1.0)
    return s, simulate_impact_events(s, X0, 1.0)


def test_momentum_conserved_across_impulses(bouncy):
    s, h = bouncy
    p_before = s.m1 * h.v_before[:, 0] + s.m2 * h.v_before[:, 1]
    p_after = s.m1 * h.v_after[:, 0] + s.m2 * h.v_after[:, 1]
    assert h.impact_times.size > 20
    # The impulse conserves momentum exactly; only round-off (1e-16 of ~1 kg m/s).
    np.testing.assert_allclose(p_after, p_before, rtol=0, atol=1e-13)


def test_relative_energy_ratio_is_e_squared(bouncy):
    s, h = bouncy
    u_b = h.v_before[:, 0] - h.v_before[:, 1]
    u_a = h.v_after[:, 0] - h.v_after[:, 1]
    ke = lambda v: 0.5 * (s.m1 * v[:, 0] ** 2 + s.m2 * v[:, 1] ** 2)  # noqa: E731
    loss = ke(h.v_before) - ke(h.v_after)
    mu = s.reduced_mass
    # Collapsed bounce sequences set the relative velocity to 0; all others rebound
    # with -e u. Check both against Eq. (26) and the (1 - e^2) energy loss.
    stuck = np.abs(u_a) < 1e-12
    assert np.any(~stuck)
    # Round-off: relative velocities are differences of ~1 m/s tip velocities.
    np.testing.assert_allclose(u_a[~stuck], -0.5 * u_b[~stuck], rtol=1e-12, atol=1e-15)
    expected = 0.5 * mu * u_b**2 * np.where(stuck, 1.0, 1.0 - 0.5**2)
    # Kinetic energy differences of ~1 J-scale terms: round-off 1e-15 absolute.
    np.testing.assert_allclose(loss, expected, rtol=1e-9, atol=1e-15)


def test_total_energy_balance(bouncy):
    # Undamped: the mechanical energy drops only at impulses, by their losses.
    s, h = bouncy
    energy = 0.5 * (s.m1 * h.v1**2 + s.m2 * h.v2**2 + s.k1 * h.x1**2 + s.k2 * h.x2**2)
    u_b = h.v_before[:, 0] - h.v_before[:, 1]
    u_a = h.v_after[:, 0] - h.v_after[:, 1]
    lost = np.cumsum(0.5 * s.reduced_mass * (u_b**2 - u_a**2))
    k = np.searchsorted(h.impact_times, h.t, side="right")
    predicted = energy[0] - np.concatenate([[0.0], lost])[k]
    # DOP853 at rtol 1e-10 over 1 s of free flights; samples within ~1e-9 of
    # an impact are ambiguous, so compare with 1e-6 relative of the initial energy.
    np.testing.assert_allclose(energy, predicted, rtol=0, atol=1e-6 * energy[0])


def test_clearance_is_respected():
    s = _pair()
    h = simulate_impact_events(s, X0, 1.0)
    # Rigid contact: |x1 - x2| never exceeds eps beyond solver tolerance.
    assert np.max(np.abs(h.x1 - h.x2)) <= s.eps * (1 + 1e-6)
    assert h.stick_intervals.shape[0] > 10  # e = 0 sticks at (nearly) every impact


def test_sticking_phase_moves_as_one_oscillator():
    s = _pair()
    h = simulate_impact_events(s, X0, 0.5)
    t0, t1 = h.stick_intervals[2]
    inside = (h.t > t0 + 1e-4) & (h.t < t1 - 1e-4)
    g = h.x1[inside] - h.x2[inside]
    # While stuck, the gap stays on the contact surface (solver tolerance).
    np.testing.assert_allclose(np.abs(g), s.eps, rtol=1e-7)
    np.testing.assert_allclose(h.v1[inside], h.v2[inside], atol=1e-8)


def test_envelope_is_linear_eq27():
    s = _pair()
    h = simulate_impact_events(s, X0, 2.5)
    pk = find_peaks(h.t, h.mass_centre(s))
    keep = pk.value > 0.4 * X0
    fit = fit_linear_envelope(pk.t[keep], pk.value[keep])
    # The paper's finding (Eq. 27): a straight envelope. Measured R^2 = 0.99953 over
    # 24 peaks; an exponential decay through the same first and last peaks gives 0.986.
    assert fit.r2 > 0.999
    assert fit.n >= 20


def test_rk4_penalty_agrees_with_event_model():
    s = _pair()
    ev = simulate_impact_events(s, X0, 1.5)
    rk = simulate_impact_rk4(s, X0, 1.5)
    fits = []
    for h in (ev, rk):
        pk = find_peaks(h.t, h.mass_centre(s))
        fits.append(fit_linear_envelope(pk.t, pk.value))
    # The penalty spring (30x the highest frequency) and the clipped dashpot
    # (e = 0.004 at zeta = 8, not 0) change the contact slightly: the slopes differ
    # by 0.3 % (measured); 1 % allows for the penalty model's step resolution.
    np.testing.assert_allclose(fits[1].slope_c, fits[0].slope_c, rtol=0.01)


def test_penalty_restitution_inverse():
    for e in (0.1, 0.5, 0.9):
        z = penalty_damping_ratio(e)
        # brentq to 1e-12 in zeta; the map is smooth, so e to ~1e-10.
        np.testing.assert_allclose(clipped_dashpot_restitution(z), e, rtol=1e-8)


def test_clipped_restitution_against_direct_integration():
    from scipy.integrate import solve_ivp

    zeta = 0.3

    def rhs(_t, y):
        return [y[1], -y[0] - 2 * zeta * y[1]]

    def force_zero(_t, y):
        return y[0] + 2 * zeta * y[1]

    force_zero.terminal = True
    force_zero.direction = -1
    sol = solve_ivp(rhs, (0, 10), [0.0, 1.0], events=force_zero, rtol=1e-12, atol=1e-14)
    # Independent integration of the same contact to rtol 1e-12.
    np.testing.assert_allclose(clipped_dashpot_restitution(zeta), -sol.y_events[0][0][1], rtol=1e-9)
    # Clipping ends the contact before the tensile phase, so it dissipates less than
    # the unclipped textbook value exp(-pi zeta / sqrt(1 - zeta^2)).
    assert clipped_dashpot_restitution(zeta) > np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2))


@pytest.mark.parametrize(("steps", "rtol"), [(40, 0.015), (640, 1.5e-3)])
def test_penalty_single_impact_restitution(steps, rtol):
    # Two free masses (negligible springs) meeting once: the rebound must be e.
    s = TwoCantilever(m1=1.0, m2=2.0, f1=0.01, f2=0.01, eps=1e-3, restitution=0.6)
    h = simulate_impact_rk4(
        s,
        0.0,
        0.02,
        state0=(0.0, 1.0, 0.0, 0.0),
        stiffness_factor=3e4,
        steps_per_contact=steps,
    )
    u_b = h.v_before[0, 0] - h.v_before[0, 1]
    u_a = h.v_after[0, 0] - h.v_after[0, 1]
    # The dashpot force jumps on at contact: a step straddling the onset makes RK4
    # first order there, so e is off by O(zeta omega_c dt): measured 1 % at the
    # default 40 steps per contact period, 0.06 % at 640 (convergence ~1/steps).
    np.testing.assert_allclose(-u_a / u_b, 0.6, rtol=rtol)


def test_structural_damping_without_impacts():
    # A clearance far larger than the motion: two independent damped oscillators.
    zeta = 0.01
    s = TwoCantilever(m1=1.0, m2=0.5, f1=10.0, f2=15.0, eps=1.0, damping_ratio=zeta)
    h = simulate_impact_events(s, 0.01, 1.0, dt_out=1e-4)
    assert h.impact_times.size == 0
    pk = find_peaks(h.t, h.x1)
    delta = np.log(pk.value[:-1] / pk.value[1:])
    # Linear viscous decay: ln decrement 2 pi zeta / sqrt(1 - zeta^2) exactly; the
    # parabolic peaks on T/1000 samples are good to ~1e-9 relative.
    np.testing.assert_allclose(delta, 2 * np.pi * zeta / np.sqrt(1 - zeta**2), rtol=1e-5)


def test_bad_input():
    with pytest.raises(InputError):
        TwoCantilever(m1=0.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3)
    with pytest.raises(InputError):
        TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3, restitution=1.0)
    with pytest.raises(InputError):
        simulate_impact_events(_pair(), X0, 1.0, state0=(0.0, 0.0, 0.01, 0.0))
