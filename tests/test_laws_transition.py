"""Tests of jointnet.laws.transition: Eqs. (1)-(3) against independent period integrals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from jointnet.errors import InputError
from jointnet.laws import bilinear_period, transition_frequency
from jointnet.laws.transition import transition_frequency_scalar


def _quarter_period_quad(f0: float, f1: float, eps: float, a: float) -> float:
    """Quarter period of Eq. (1) as the energy integral of dw / v(w), unit mass.

    Written from the potential of Eq. (1) alone (no arc formulas): the floating segment
    0..eps is integrated directly, the contact segment eps..peak with w = peak - s^2 to
    remove the 1/sqrt singularity at the turning point.
    """
    assert a > 0
    k0 = (2 * math.pi * f0) ** 2
    k1 = (2 * math.pi * f1) ** 2
    peak = eps + a

    def V(w: float) -> float:
        if w <= eps:
            return 0.5 * k0 * w * w
        return 0.5 * k0 * eps * eps + k0 * eps * (w - eps) + 0.5 * k1 * (w - eps) ** 2

    energy = V(peak)
    opts = {"epsabs": 0.0, "epsrel": 1e-13, "limit": 500}
    t_float = quad(lambda w: 1.0 / math.sqrt(2.0 * (energy - V(w))), 0.0, eps, **opts)[0]

    def contact(s: float) -> float:
        # E - V(peak - s^2) factored by hand, s^2 [k0 eps + k1 (a - s^2/2)], so that the
        # turning point has no cancellation; 2 s ds / v then has no singularity
        return 2.0 / math.sqrt(2.0 * (k0 * eps + k1 * (a - 0.5 * s * s)))

    t_contact = quad(contact, 0.0, math.sqrt(a), **opts)[0]
    return t_float + t_contact


RATIOS = [1.05, 1.3, 2.0, 4.0, 10.0]
EPS_OVER_A = [0.01, 0.1, 1.0, 10.0, 100.0]


@pytest.mark.parametrize("ratio", RATIOS)
def test_matches_energy_integral_of_eq1(ratio: float) -> None:
    f1 = 20.0
    f0 = f1 / ratio
    eps = 1e-3
    a = eps / np.array(EPS_OVER_A)
    got = transition_frequency(f0, f1, eps, a)
    ref = np.array([1.0 / (4.0 * _quarter_period_quad(f0, f1, eps, ai)) for ai in a])
    # required accuracy of the brief; quad runs at 1e-13 so the reference is far tighter
    np.testing.assert_allclose(got, ref, rtol=1e-6)


def test_f0_zero_matches_energy_integral_and_eq3() -> None:
    f1 = 15.0
    eps = 2e-3
    a = eps / np.array(EPS_OVER_A)
    got = transition_frequency(0.0, f1, eps, a)
    ref = np.array([1.0 / (4.0 * _quarter_period_quad(0.0, f1, eps, ai)) for ai in a])
    # brief's requirement; the reference integral is converged to ~1e-13
    np.testing.assert_allclose(got, ref, rtol=1e-6)
    eq3 = f1 / (1.0 + (2.0 / math.pi) * eps / a)
    # Eq. (3) is exact for f0 = 0; only rounding separates the two forms
    np.testing.assert_allclose(got, eq3, rtol=1e-12)


def test_matches_time_integration_with_event() -> None:
    f0, f1, eps, a = 7.0, 21.0, 1e-3, 0.5e-3
    k0, k1 = (2 * math.pi * f0) ** 2, (2 * math.pi * f1) ** 2

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        w = y[0]
        force = k0 * w if abs(w) <= eps else k1 * w - (k1 - k0) * eps * math.copysign(1.0, w)
        return [y[1], -force]

    def crossing(_t: float, y: np.ndarray) -> float:
        return y[0]

    crossing.direction = -1.0  # type: ignore[attr-defined]
    sol = solve_ivp(
        rhs, (0.0, 1.0), [eps + a, 0.0], events=crossing, rtol=1e-12, atol=1e-16, method="DOP853"
    )
    quarter = sol.t_events[0][0]
    # the event is located to the integrator tolerance (1e-12); the kink at |w| = eps
    # costs a few digits, 1e-8 is still far below the 1e-6 requirement
    np.testing.assert_allclose(transition_frequency(f0, f1, eps, a), 1 / (4 * quarter), rtol=1e-8)


def test_printed_eq2_form() -> None:
    # the printed Eq. (2) with acos / atan, written out independently
    f0, f1, eps = 8.0, 20.0, 1e-3
    a = np.array([1e-4, 1e-3, 1e-2])
    gam = f1 / f0
    G = (eps / a) / (eps / a + gam**2)
    printed = (math.pi / 2) * f1 / (np.arccos(G) + gam * np.arctan(gam * G / np.sin(np.arccos(G))))
    # two algebraic forms of the same closed form; differences are rounding only
    np.testing.assert_allclose(transition_frequency(f0, f1, eps, a), printed, rtol=1e-12)


def test_vectorised_f0_with_zeros_and_limits() -> None:
    f0 = np.array([0.0, 5.0, 0.0, 10.0])
    out = transition_frequency(f0, 10.0, 1e-3, np.array([[1e-3], [0.0]]))
    assert out.shape == (2, 4)
    assert np.all(np.isfinite(out[0]))
    # amplitude 0 returns f0 exactly (documented), f0 == f1 returns f1
    np.testing.assert_array_equal(out[1], f0)
    assert out[0, 3] == 10.0
    assert transition_frequency(10.0, 10.0, 1e-3, 5e-3) == 10.0


def test_f0_to_zero_is_continuous() -> None:
    eps, a, f1 = 1e-3, 3e-4, 12.0
    small = transition_frequency(1e-7, f1, eps, a)
    # Eq. (3) is the f0 -> 0 limit; the deviation is O((f0/f1)^2) = 1e-16 here
    np.testing.assert_allclose(small, transition_frequency(0.0, f1, eps, a), rtol=1e-10)


def test_limits_large_and_small_amplitude() -> None:
    f0, f1, eps = 4.0, 16.0, 1e-3
    # eps/a = 1e-8: the contact arc dominates; the deviation from f1 is O(eps/a)
    np.testing.assert_allclose(transition_frequency(f0, f1, eps, 1e5), f1, rtol=1e-6)
    # eps/a = 1e8: floating dominates; the deviation from f0 is O(sqrt(a/eps)) = 1e-4
    np.testing.assert_allclose(transition_frequency(f0, f1, eps, 1e-11), f0, rtol=1e-3)


def test_period_is_reciprocal() -> None:
    f = transition_frequency(3.0, 9.0, 1e-3, 2e-3)
    # same computation inverted; only rounding
    np.testing.assert_allclose(bilinear_period(3.0, 9.0, 1e-3, 2e-3), 1 / f, rtol=1e-15)
    assert bilinear_period(0.0, 9.0, 1e-3, 0.0) == math.inf


def test_scalar_kernel_matches_vectorised() -> None:
    for args in [(0.0, 10.0, 1e-3, 2e-4), (3.0, 10.0, 1e-3, 2e-4), (10.0, 10.0, 1e-3, 1e-3)]:
        # the plain-float loop kernel must be the same formula
        np.testing.assert_allclose(
            transition_frequency_scalar(*args), transition_frequency(*args), rtol=1e-14
        )


@pytest.mark.parametrize(
    ("kwargs", "item"),
    [
        ({"f0": -1.0}, "f0"),
        ({"f1": 0.0}, "f1"),
        ({"clearance": -1e-3}, "clearance"),
        ({"amplitude": np.array([1e-3, -1e-3])}, "amplitude"),
        ({"amplitude": math.nan}, "amplitude"),
    ],
)
def test_validation(kwargs: dict, item: str) -> None:
    args = {"f0": 5.0, "f1": 10.0, "clearance": 1e-3, "amplitude": 1e-3} | kwargs
    with pytest.raises(InputError) as info:
        transition_frequency(**args)
    assert info.value.item == item


@settings(max_examples=60, deadline=None)
@given(
    ratio=st.floats(1.01, 50.0),
    log_ea=st.floats(-3.0, 3.0),
)
def test_frequency_between_f0_f1_and_rising_with_amplitude(ratio: float, log_ea: float) -> None:
    f1, eps = 10.0, 1e-3
    f0 = f1 / ratio
    a = eps / 10.0**log_ea
    f_a = transition_frequency(f0, f1, eps, a)
    f_2a = transition_frequency(f0, f1, eps, 2 * a)
    assert f0 <= f_a <= f1
    assert f_2a > f_a


def test_softening_contact_also_exact() -> None:
    # f1 < f0 is accepted (documented); the same energy integral must agree
    f0, f1, eps = 20.0, 10.0, 1e-3
    a = eps / np.array([0.1, 1.0, 10.0])
    ref = np.array([1.0 / (4.0 * _quarter_period_quad(f0, f1, eps, ai)) for ai in a])
    # reference converged to ~1e-13; same requirement as the hardening case
    np.testing.assert_allclose(transition_frequency(f0, f1, eps, a), ref, rtol=1e-6)
