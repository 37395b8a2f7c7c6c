"""Tests of jointnet.decay.single: the paper's cycle stepping (Sec. II.E)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointnet.decay import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SmallClearanceFriction,
    decay_time,
    predict_single_joint,
)
from jointnet.errors import InputError
from jointnet.laws import (
    contact_forces,
    decrement_gradient,
    effective_length,
    friction_loss_constricted_from_load,
    friction_loss_small_clearance_from_load,
    gravity_friction_loss,
    impact_loss,
    internal_energy,
    structural_loss_factor,
    transition_frequency,
)

E, b, h = 71e9, 0.02, 0.005
I_AREA = b * h**3 / 12
K = 1500.0  # N/m, equivalent stiffness in the amplitude coordinate


def _starts(d) -> np.ndarray:
    return np.concatenate(([d.a0], d.a_m[:-1]))


def test_impact_only_gives_the_linear_envelope_eq27() -> None:
    eps, f = 1e-3, 12.0
    imp = Impact(0.6, 8.0, 14.0, 0.0)
    C = decrement_gradient(eps, 0.6, 8.0, 14.0, 0.0)
    d = predict_single_joint(eps, f, f, K, a0=2e-2, mechanisms=[imp], n_cycles=10_000)
    assert d.ended and d.stop_reason == "ended"
    a_start = _starts(d)
    # Eq. (32) with the mean amplitude solved exactly gives Eq. (29) exactly: a drop of
    # C / f per cycle, to rounding (relative to a0)
    np.testing.assert_allclose((a_start - d.a_m)[:-1], C / f, rtol=1e-9)
    # with f0 = f1 the period is fixed, so a(t) = a0 - C t (Eq. 27): fit the slope
    t_start = np.concatenate(([0.0], d.t_s[:-1]))
    slope = np.polyfit(t_start, np.concatenate(([d.a0], d.a_m[:-1])), 1)[0]
    np.testing.assert_allclose(-slope, C, rtol=1e-9)  # least squares on exact data
    # the number of cycles until the motion ends is ceil(a0 f / C): within one cycle (the
    # ceiling of a computed ratio, and the steps' rounding, may land either side of an integer)
    assert abs(d.n_cycles - math.ceil(d.a0 * f / C)) <= 1


def test_impact_xi_matches_eq32_at_mean_amplitude() -> None:
    eps = 1e-3
    d = predict_single_joint(
        eps, 4.0, 16.0, K, a0=5e-3, mechanisms=[Impact(1.0, 6.0, 12.0, 0.2)], n_cycles=50
    )
    C = decrement_gradient(eps, 1.0, 6.0, 12.0, 0.2)
    a0 = _starts(d)
    mean = 0.5 * (a0 + d.a_m)
    xi = 4 * impact_loss(K, mean, C, d.freq_hz) / internal_energy(K, a0)
    ok = ~np.isinf(d.delta_a_exact)
    # the stepping is Eq. (33) with Eq. (32) at the mean of the cycle; only rounding
    np.testing.assert_allclose(d.xi_mechanism["impact"][ok], xi[ok], rtol=1e-12)
    # impact loss factor 2 C / (f a) (1 + u)/2 grows as 1/a (docs/theory.md §R1)
    assert np.all(np.diff(d.xi_mechanism["impact"][ok]) > 0)


def test_frequency_and_time_follow_step_2() -> None:
    eps = 1e-3
    d = predict_single_joint(
        eps,
        3.0,
        15.0,
        K,
        peak=eps + 8e-3,
        mechanisms=[Impact(0.8, 3.0, 9.0, 0.0)],
        delta_sl=0.01,
        n_cycles=200,
    )
    assert d.a0 == pytest.approx(8e-3, rel=1e-12)  # a0 = peak - eps, rounding only
    # f^i from Eq. (2) at a^{i-1}; t^i = t^{i-1} + 1/f^i (same formulas, rounding only)
    np.testing.assert_allclose(
        d.freq_hz, transition_frequency(3.0, 15.0, eps, _starts(d)), rtol=1e-13
    )
    np.testing.assert_allclose(d.t_s, np.cumsum(1 / d.freq_hz), rtol=1e-12)
    # the same sum: 1 rounding at most
    np.testing.assert_allclose(d.peak_m, d.a_m + eps, rtol=1e-15)
    # the frequency steps down towards f0 as the amplitude decays
    assert np.all(np.diff(d.freq_hz) < 0)


def test_small_clearance_friction_only_has_constant_xi() -> None:
    fr = SmallClearanceFriction(
        0.2, h, E, I_AREA, 0.01, moment_per_amplitude=40.0, force_per_amplitude=150.0
    )
    d = predict_single_joint(1e-3, 0.0, 10.0, K, a0=1e-2, mechanisms=[fr], n_cycles=30)
    xi = d.xi_mechanism["small_clearance_friction"]
    # n = 0 and M0 ~ a: amplitude-independent loss factor (docs/theory.md §R1); rounding only
    np.testing.assert_allclose(xi, xi[0], rtol=1e-14)
    ref = 4 * friction_loss_small_clearance_from_load(
        40.0 * 1e-2, 150.0 * 1e-2, 0.2, h, E, I_AREA, 0.01
    )
    # cross-check with the public laws at the first cycle
    np.testing.assert_allclose(xi[0], ref / internal_energy(K, 1e-2), rtol=1e-12)
    # geometric decay: constant ratio a^i / a^{i-1}
    np.testing.assert_allclose(d.a_m / _starts(d), math.sqrt(1 - xi[0]), rtol=1e-12)


def test_constricted_friction_matches_public_laws_per_cycle() -> None:
    fr = ConstrictedFriction(0.25, b, h, 0.75e6, E, I_AREA, moment_per_amplitude=400.0, l=0.01)
    d = predict_single_joint(1e-3, 0.0, 10.0, K, a0=1e-2, mechanisms=[fr], n_cycles=40)
    a0 = _starts(d)
    e_fl = friction_loss_constricted_from_load(400.0 * a0, 0.0, 0.25, b, h, 0.75e6, E, I_AREA, 0.01)
    # the loop's float kernel is Eq. (17) + Eq. (23) (all cycles here slip forward)
    np.testing.assert_allclose(
        d.xi_mechanism["constricted_friction"], 4 * e_fl / internal_energy(K, a0), rtol=1e-11
    )
    # with n > 0 the loss factor depends on the amplitude
    xi = d.xi_mechanism["constricted_friction"]
    assert np.ptp(xi) > 1e-3 * xi.max()


def test_constricted_friction_with_solved_length() -> None:
    ka = 3e8
    fr = ConstrictedFriction(
        0.25, b, h, 0.5e6, E, I_AREA, moment_per_amplitude=500.0, force_per_amplitude=2000.0,
        k_alpha=ka, l_max=0.05,
    )  # fmt: skip
    d = predict_single_joint(1e-3, 0.0, 10.0, K, a0=1e-2, mechanisms=[fr], n_cycles=10)
    a0 = _starts(d)
    l_eff = effective_length(500.0 * a0, 2000.0 * a0, 0.25, b, h, 0.5e6, E, I_AREA, ka, 0.0, 0.05)
    e_fl = friction_loss_constricted_from_load(
        500.0 * a0, 2000.0 * a0, 0.25, b, h, 0.5e6, E, I_AREA, l_eff
    )
    # same root solve and laws as the public functions; only rounding
    np.testing.assert_allclose(
        d.xi_mechanism["constricted_friction"],
        np.maximum(0.0, 4 * e_fl / internal_energy(K, a0)),
        rtol=1e-10,
    )


def test_gravity_friction_grows_as_inverse_square() -> None:
    g = GravityFriction(0.2, 0.5, 9.80665, 0.01, 0.01)
    d = predict_single_joint(1e-2, 0.0, 10.0, K, a0=1e-2, mechanisms=[g], n_cycles=10_000)
    xi = d.xi_mechanism["gravity"]
    a0 = _starts(d)
    # E_FLg constant: xi a^2 = 8 E_FLg / k (docs/theory.md §R1); rounding only
    ok = ~np.isinf(d.delta_a_exact)
    np.testing.assert_allclose(
        (xi * a0**2)[ok], 8 * gravity_friction_loss(0.2, 0.5, 9.80665, 0.01, 0.01) / K, rtol=1e-12
    )
    assert d.ended  # the 1/a^2 term ends the motion in finite cycles


def test_xi_at_least_one_ends_cleanly() -> None:
    eps = 1e-3
    d = predict_single_joint(
        eps, 0.0, 10.0, K, a0=1e-3, mechanisms=[Impact(1.0, 5.0, 15.0, 0.0)], t_end=100.0
    )
    assert d.ended and d.stop_reason == "ended"
    assert d.a_m[-1] == 0.0 and d.peak_m[-1] == eps
    assert d.xi[-1] >= 1.0
    assert d.delta_a_paper[-1] == 1.0 and d.delta_a_exact[-1] == math.inf
    for arr in (d.t_s, d.a_m, d.peak_m, d.freq_hz, d.xi, d.delta_a_paper, *d.xi_mechanism.values()):
        assert not np.any(np.isnan(arr))
    assert d.n_cycles == len(d.a_m) == len(d.cycle) and d.cycle[-1] == d.n_cycles


def test_eq35_eq36_identities_and_mechanism_sum() -> None:
    mechs = [
        SmallClearanceFriction(0.2, h, E, I_AREA, 0.01, moment_per_amplitude=30.0),
        GravityFriction(0.2, 0.5, 9.81, 0.01, 0.005),
        Impact(0.5, 5.0, 9.0, 0.3),
    ]
    d = predict_single_joint(
        1e-3, 2.0, 12.0, K, a0=1e-2, mechanisms=mechs, delta_sl=0.01, n_cycles=500
    )
    a0 = _starts(d)
    live = d.a_m > 0
    # Eq. (35): a^i = sqrt(1 - xi) a^{i-1} on every cycle that did not end the motion
    np.testing.assert_allclose(d.a_m[live], np.sqrt(1 - d.xi[live]) * a0[live], rtol=1e-12)
    # Eq. (36), exact and paper forms
    np.testing.assert_allclose(d.delta_a_exact[live], np.log(a0[live] / d.a_m[live]), rtol=1e-12)
    np.testing.assert_allclose(d.delta_a_paper, 1 - d.a_m / a0, rtol=1e-12, atol=1e-15)
    total = sum(d.xi_mechanism.values())
    # the mechanisms add up to Eq. (33); rounding only
    np.testing.assert_allclose(total, d.xi, rtol=1e-13)
    np.testing.assert_allclose(
        d.xi_mechanism["structural"],
        structural_loss_factor(0.01),
        rtol=1e-15,  # same call
    )


@settings(max_examples=40, deadline=None)
@given(
    mpa=st.floats(0.0, 200.0),
    grav=st.floats(0.0, 0.02),
    rho=st.floats(0.05, 1.0),
    e=st.floats(0.0, 1.0),
    f0=st.floats(0.0, 9.0),
    n=st.floats(0.0, 2e6),
    log_a0=st.floats(-4.0, -1.5),
)
def test_energy_never_rises(mpa, grav, rho, e, f0, n, log_a0) -> None:
    mechs = [
        ConstrictedFriction(0.2, b, h, n, E, I_AREA, moment_per_amplitude=mpa, l=0.01),
        GravityFriction(0.2, 0.5, 9.81, 0.01, grav),
        Impact(rho, f0, 10.0, e),
    ]
    d = predict_single_joint(1e-3, f0, 10.0, K, a0=10.0**log_a0, mechanisms=mechs, n_cycles=300)
    a = np.concatenate(([d.a0], d.a_m))
    assert np.all(np.diff(a) <= 0)
    assert np.all(d.xi >= 0) and np.all(np.isfinite(d.t_s))
    for arr in d.xi_mechanism.values():
        assert np.all(arr >= 0)


def test_stopping_rules() -> None:
    fr = SmallClearanceFriction(0.2, h, E, I_AREA, 0.01, moment_per_amplitude=40.0)
    kw = {"a0": 1e-2, "mechanisms": [fr]}
    d = predict_single_joint(1e-3, 5.0, 10.0, K, n_cycles=7, **kw)
    assert d.n_cycles == 7 and d.stop_reason == "n_cycles"
    d = predict_single_joint(1e-3, 5.0, 10.0, K, t_end=1.0, **kw)
    assert d.stop_reason == "t_end" and d.t_s[-1] >= 1.0 > d.t_s[-2]
    d = predict_single_joint(1e-3, 5.0, 10.0, K, a_floor=1e-3, **kw)
    assert d.stop_reason == "a_floor" and d.a_m[-1] <= 1e-3 < d.a_m[-2]
    with pytest.raises(InputError) as info:
        predict_single_joint(1e-3, 5.0, 10.0, K, **kw)
    assert info.value.item == "n_cycles"


def test_decay_time_linear_envelope() -> None:
    eps, f = 1e-3, 10.0
    imp = Impact(1.0, 6.0, 13.0, 0.0)
    C = decrement_gradient(eps, 1.0, 6.0, 13.0, 0.0)
    d = predict_single_joint(eps, f, f, K, a0=1e-2, mechanisms=[imp], n_cycles=1000)
    # linear envelope a = a0 - C t (Eq. 27), so the interpolation is exact up to rounding
    np.testing.assert_allclose(decay_time(d, 0.5, quantity="a"), 0.5 * 1e-2 / C, rtol=1e-9)
    peak_target = 0.5 * (1e-2 + eps)
    np.testing.assert_allclose(decay_time(d, 0.5), (1e-2 + eps - peak_target) / C, rtol=1e-9)
    assert math.isnan(decay_time(d, 0.05))  # the peak never falls below the clearance
    assert decay_time(d, 1.0) == 0.0


@pytest.mark.parametrize(
    ("kwargs", "item"),
    [
        ({"peak": 1e-3}, "peak"),
        ({"a0": -1e-3}, "a0"),
        ({"a0": 1e-3, "peak": 2e-3}, "peak"),
        ({"a0": 1e-3, "delta_sl": 1.5}, "delta_sl"),
        ({"a0": 1e-3, "stiffness": 0.0}, "stiffness"),
        ({"a0": 1e-3, "mechanisms": [Impact(1, 1, 2, 0), Impact(1, 1, 3, 0)]}, "mechanisms"),
        ({"a0": 1e-3, "n_cycles": 0}, "n_cycles"),
    ],
)
def test_validation(kwargs: dict, item: str) -> None:
    args = {"clearance": 1e-3, "f0": 5.0, "f1": 10.0, "stiffness": K, "n_cycles": 10} | kwargs
    with pytest.raises(InputError) as info:
        predict_single_joint(**args)
    assert info.value.item == item


def test_mechanism_validation() -> None:
    with pytest.raises(InputError) as info:
        ConstrictedFriction(0.2, b, h, 1e5, E, I_AREA, moment_per_amplitude=1.0)
    assert info.value.item == "l"
    with pytest.raises(InputError) as info:
        ConstrictedFriction(0.2, b, h, 1e5, E, I_AREA, moment_per_amplitude=1.0, k_alpha=1e8)
    assert info.value.item == "l_max"
    with pytest.raises(InputError) as info:
        GravityFriction(-0.2, 1.0, 9.81, 0.01, 0.01)
    assert info.value.item == "mu"


def test_thousand_cycles_run_to_the_end() -> None:
    # Speed is measured by benchmarks/bench_single_joint.py, not asserted here.
    mechs = [
        SmallClearanceFriction(0.2, h, E, I_AREA, 0.01, moment_per_amplitude=1.0),
        GravityFriction(0.2, 0.5, 9.81, 0.01, 1e-6),
        Impact(0.5, 5.0, 5.5, 0.0),
    ]
    d = predict_single_joint(
        1e-3, 5.0, 20.0, K, a0=0.5, mechanisms=mechs, delta_sl=1e-4, n_cycles=1000
    )
    assert d.n_cycles == 1000
    assert np.all(np.diff(d.peak_m) < 0)  # every cycle loses energy


def test_stuck_constricted_joint_dissipates_nothing() -> None:
    mu, n, length, mpa = 0.3, 5e6, 0.02, 1.0
    fr = ConstrictedFriction(mu, b, h, n, E, I_AREA, moment_per_amplitude=mpa, l=length)
    d = predict_single_joint(1e-3, 0.0, 10.0, K, a0=1e-2, mechanisms=[fr], n_cycles=5)
    # Eq. (22) at x = 0 with Eq. (17): no forward slip at the loaded end for this load
    Q, _ = contact_forces(mpa * 1e-2, 0.0, mu, b, h, n, length)
    slip0 = (Q + mu * b * h * n) / (E * I_AREA) * h * length**2 / 4 - mu * n * length / E
    assert slip0 < 0
    np.testing.assert_array_equal(d.xi_mechanism["constricted_friction"], 0.0)
    np.testing.assert_array_equal(d.a_m, d.a0)


def test_impact_amplitude_law_steps_the_law() -> None:
    from jointnet.laws.impact import ImpactAmplitudeLaw

    law = ImpactAmplitudeLaw(b=0.9, m=0.6, s_t=0.5, n=0.6, h0=0.3, h1=0.01, s_h=0.5)
    pair = (1.0, 10.0, 1.0, 15.0)
    imp = Impact(1.0, 10.0, 15.0, 0.0, amplitude_law=law, pair=pair)
    eps, fc = 1e-3, math.sqrt(325.0 / 2.0)
    d = predict_single_joint(eps, fc, fc, 1000.0, a0=0.02, mechanisms=[imp], n_cycles=30)
    a = np.concatenate(([0.02], d.a_m))
    mean = 0.5 * (a[1:] + a[:-1])
    # impact only: each cycle drops by the law's decrement at the cycle's mean amplitude
    # (4 fixed-point passes on a slowly varying law converge to ~1e-9 of the drop)
    np.testing.assert_allclose(-np.diff(a), law.decrement_per_cycle(mean, eps, *pair), rtol=1e-6)
    np.testing.assert_allclose(
        d.freq_hz, fc * np.asarray(law.frequency_ratio(mean, eps, *pair)), rtol=1e-6
    )
    with pytest.raises(InputError):
        Impact(1.0, 10.0, 15.0, 0.0, amplitude_law=law)


def test_structural_at_mean_amplitude() -> None:
    # structural only: exactly delta_SL per cycle either way
    for at_mean in (False, True):
        d = predict_single_joint(
            1e-3,
            10.0,
            10.0,
            1000.0,
            a0=0.02,
            delta_sl=0.01,
            n_cycles=5,
            structural_at_mean=at_mean,
        )
        # closed form (1 - delta)^n; rounding only
        np.testing.assert_allclose(d.a_m, 0.02 * 0.99 ** np.arange(1, 6), rtol=1e-12)
    imp = Impact(1.0, 10.0, 15.0, 0.0)
    c = imp.gradient(1e-3)
    d = predict_single_joint(
        1e-3,
        10.0,
        10.0,
        1000.0,
        a0=0.02,
        delta_sl=0.01,
        n_cycles=10,
        mechanisms=[imp],
        structural_at_mean=True,
    )
    assert d.n_cycles == 10  # the motion has not ended (that cycle would be excluded)
    a = np.concatenate(([0.02], d.a_m))
    # the two losses add at the cycle's mean amplitude: a0 - a1 = C/f + d_m a_mean with
    # d_m = 2 delta/(2 - delta) (so that structural alone loses delta a0); an algebraic
    # identity of the quadratic, rounding only
    d_m = 2 * 0.01 / (2 - 0.01)
    np.testing.assert_allclose(-np.diff(a), c / 10.0 + d_m * 0.5 * (a[1:] + a[:-1]), rtol=1e-10)
    np.testing.assert_allclose(d.xi_mechanism["structural"] + d.xi_mechanism["impact"], d.xi)


# --- energy="bilinear": E_I as the potential of Eq. (1)'s spring (docs/theory.md §R2.5) ------


def _bilinear_v(a, eps, k0, k1):
    w = eps + a
    return 0.5 * k0 * w**2 + 0.5 * (k1 - k0) * a**2


def test_bilinear_energy_equals_the_paper_when_f0_is_zero() -> None:
    # k0 = 0: V = k a^2 / 2, the same stepping to rounding (friction, impact, structural)
    mechs = [
        SmallClearanceFriction(0.3, 0.01, 70e9, 1e-9, 0.02, 50.0, 20.0),
        Impact(0.5, 4.0, 9.0, 0.2),
    ]
    kw = dict(a0=2e-3, mechanisms=mechs, delta_sl=0.01, n_cycles=200)
    p = predict_single_joint(1e-3, 0.0, 10.0, 4e3, **kw)
    b = predict_single_joint(1e-3, 0.0, 10.0, 4e3, energy="bilinear", **kw)
    assert abs(p.n_cycles - b.n_cycles) <= 1  # two computations of a count: within one
    n = min(p.n_cycles, b.n_cycles)
    np.testing.assert_allclose(b.a_m[:n], p.a_m[:n], rtol=1e-12, atol=1e-18)  # rounding only
    np.testing.assert_allclose(b.xi[:n], p.xi[:n], rtol=1e-10)


def test_bilinear_structural_loss_is_a_fraction_of_the_spring_energy() -> None:
    # structural damping only, f0 > 0: each cycle keeps (1 - xi_SL) of V exactly
    eps, f0, f1, k, dsl = 1e-3, 6.0, 10.0, 4e3, 0.02
    d = predict_single_joint(eps, f0, f1, k, a0=5e-3, delta_sl=dsl, n_cycles=50,
                             energy="bilinear")  # fmt: skip
    k0 = k * (f0 / f1) ** 2
    v = _bilinear_v(np.r_[d.a0, d.a_m], eps, k0, k)
    np.testing.assert_allclose(v[1:] / v[:-1], (1 - dsl) ** 2, rtol=1e-12)
    np.testing.assert_allclose(d.xi, 1 - (1 - dsl) ** 2, rtol=1e-12)
    # the paper's reading loses the same fraction of k a^2 / 2 only: a slower decay of V
    p = predict_single_joint(eps, f0, f1, k, a0=5e-3, delta_sl=dsl, n_cycles=50)
    assert np.all(p.a_m > d.a_m)


def test_bilinear_impact_drop_is_eq29() -> None:
    # impact only: V(a) - V(a2) = (a - a2) F(eps + a_mean) exactly, so the energy balance
    # gives a - a2 = C/f (Eq. 29) in both readings
    imp = Impact(0.7, 5.0, 12.0, 0.1)
    kw = dict(a0=8e-3, mechanisms=[imp], n_cycles=400)
    p = predict_single_joint(1e-3, 6.0, 10.0, 4e3, **kw)
    b = predict_single_joint(1e-3, 6.0, 10.0, 4e3, energy="bilinear", **kw)
    assert abs(p.n_cycles - b.n_cycles) <= 1 and p.ended and b.ended  # counts: within one
    n = min(p.n_cycles, b.n_cycles)
    # rounding of the quadratic
    np.testing.assert_allclose(b.a_m[:n], p.a_m[:n], rtol=1e-9, atol=1e-15)
    # the same Eq. (2) on a's that agree to ~1e-12 relative (|d ln f / d ln a| < 1): 1e-11
    np.testing.assert_allclose(b.freq_hz[:n], p.freq_hz[:n], rtol=1e-11)


def test_bilinear_energy_bad_input_is_named() -> None:
    with pytest.raises(InputError) as e:
        predict_single_joint(1e-3, 6.0, 10.0, 4e3, a0=1e-3, n_cycles=2, energy="kinetic")
    assert e.value.item == "energy"
    with pytest.raises(InputError) as e:
        predict_single_joint(1e-3, 6.0, 10.0, 4e3, a0=1e-3, n_cycles=2, energy="bilinear",
                             structural_at_mean=True)  # fmt: skip
    assert e.value.item == "energy"
