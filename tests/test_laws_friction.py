"""Tests of jointnet.laws.friction: Eqs. (16)-(25), (37) and the effective length."""

# ruff: noqa: E741  (l and I are the paper's symbols)
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from jointnet.errors import InputError, NoRootError
from jointnet.laws import (
    contact_forces,
    contact_forces_tip_load,
    effective_length,
    friction_loss_constricted,
    friction_loss_constricted_from_load,
    friction_loss_small_clearance,
    friction_loss_small_clearance_from_load,
    gravity_friction_loss,
    joint_deflection,
    printed_reaction,
)

# a joint like the paper's configuration 1: aluminium, 20 mm x 5 mm section
E = 71e9
b, h = 0.02, 0.005
I = b * h**3 / 12


def _eq13_by_quadrature(M0: float, P: float, mu: float, n: float, l: float) -> float:
    """Eq. (13) from Eqs. (7), (12), (14), (15) by numerical quadrature.

    The moment comes from integrating Eq. (7) from x = 0 (M(0) = M0, the point friction
    mu R at x = 0 acting at the lever h/2, then the uniform shear N = -Q and the uniform
    friction 2 mu n); the slip from Eq. (12) with sigma from Eq. (6) (h0 = 0) and the
    friction stress mu q, mu r of Eq. (14) away from the point forces.
    """
    Q, R = contact_forces(M0, P, mu, b, h, n, l)

    def M(x: float) -> float:
        return M0 - mu * h * R / 2 - (Q + mu * b * h * n) * x

    def slip_upper(x: float) -> float:
        # Eq. (12a): sigma(y = -h/2) = M h / (2 I), f_u = mu n
        return -quad(lambda s: M(s) * h / (2 * I) - mu * n, l, x, epsabs=0, epsrel=1e-12)[0] / E

    def slip_bottom(x: float) -> float:
        # Eq. (12b) with the lower limit l: -sigma(y = h/2) = M h / (2 I), f_b = mu n
        return -quad(lambda s: M(s) * h / (2 * I) - mu * n, l, x, epsabs=0, epsrel=1e-12)[0] / E

    # q = q_l + n: the point force Q sits at x = l; r = r_0 + n: R sits at x = 0
    point = mu * Q * slip_upper(l) + mu * R * slip_bottom(0.0)
    uniform = quad(
        lambda x: mu * b * n * (slip_upper(x) + slip_bottom(x)), 0, l, epsabs=0, epsrel=1e-11
    )[0]
    return point + uniform


@pytest.mark.parametrize(
    ("M0", "P", "mu", "n", "l"),
    [
        (5.0, 20.0, 0.2, 0.75e6, 0.01),
        (5.0, 20.0, 0.3, 1.25e6, 0.02),
        (2.0, -10.0, 0.1, 0.5e6, 0.005),
        (8.0, 0.0, 0.25, 0.0, 0.015),
    ],
)
def test_eq23_equals_quadrature_of_eq13(M0: float, P: float, mu: float, n: float, l: float) -> None:
    Q, R = contact_forces(M0, P, mu, b, h, n, l)
    closed = friction_loss_constricted(mu, b, h, n, E, I, l, Q, R)
    numeric = _eq13_by_quadrature(M0, P, mu, n, l)
    # brief: 1e-8; the nested quad is converged to ~1e-13 and the integrands are
    # polynomials, so only rounding in the difference of the two terms remains
    np.testing.assert_allclose(closed, numeric, rtol=1e-8)


def test_eq22_slip_matches_eq12() -> None:
    M0, P, mu, n, l = 5.0, 20.0, 0.2, 0.75e6, 0.01
    Q, R = contact_forces(M0, P, mu, b, h, n, l)
    x = np.linspace(0, l, 7)
    eq22 = (Q + mu * b * h * n) / (E * I) * h / 2 * (l**2 / 2 - l * x + x**2 / 2) - mu * n * (
        l - x
    ) / E

    def M(s: float) -> float:
        return M0 - mu * h * R / 2 - (Q + mu * b * h * n) * s

    eq12 = [-quad(lambda s: M(s) * h / (2 * I) - mu * n, l, xi)[0] / E for xi in x]
    scale = np.max(np.abs(eq22))
    # quad of a linear integrand is exact up to rounding; atol relative to the slip scale
    np.testing.assert_allclose(eq12, eq22, rtol=1e-10, atol=1e-12 * scale)


def test_eq25_is_eq23_at_n_zero() -> None:
    mu, l = 0.2, np.array([0.005, 0.01, 0.03])
    Q, R = contact_forces(4.0, 15.0, mu, b, h, 0.0, l)
    # same closed form with the n-terms zero; only rounding
    np.testing.assert_allclose(
        friction_loss_small_clearance(mu, h, l, E, I, Q, R),
        friction_loss_constricted(mu, b, h, 0.0, E, I, l, Q, R),
        rtol=1e-13,
    )
    np.testing.assert_allclose(
        friction_loss_small_clearance_from_load(4.0, 15.0, mu, h, E, I, l),
        friction_loss_constricted_from_load(4.0, 15.0, mu, b, h, 0.0, E, I, l),
        rtol=1e-13,
    )


@settings(max_examples=80, deadline=None)
@given(
    M0=st.floats(-100, 100),
    P=st.floats(-1000, 1000),
    mu=st.floats(0, 1),
    n=st.floats(0, 5e6),
    l=st.floats(1e-4, 0.1),
)
def test_eq17_satisfies_eq16(M0: float, P: float, mu: float, n: float, l: float) -> None:
    Q, R = contact_forces(M0, P, mu, b, h, n, l)
    scale_f = abs(P) + abs(Q) + abs(R) + 1.0
    scale_m = abs(M0) + mu * h * abs(R) + l * abs(Q) + mu * b * h * n * l + 1.0
    # residuals of the linear balance (16) relative to its largest term: rounding only
    assert abs(R - Q - P) <= 1e-12 * scale_f
    assert abs(mu * h * R / 2 + l * Q + mu * b * h * n * l - M0) <= 1e-12 * scale_m


def test_eq24_is_the_long_beam_limit_of_eq17() -> None:
    P, mu, l = 3.0, 0.2, 0.01
    errors = []
    for L in (1.0, 10.0, 100.0, 1000.0):
        q17, r17 = contact_forces(P * L, P, mu, b, h, 0.0, l)
        q24, r24 = contact_forces_tip_load(P, L, mu, h, l)
        assert q24 == r24
        errors.append(max(abs(q17 / q24 - 1), abs(r17 / r24 - 1)))
    errors = np.array(errors)
    # the error of Eq. (24) is O(l / L): it must fall by 10x per decade of L
    np.testing.assert_allclose(errors[1:] / errors[:-1], 0.1, rtol=1e-3)
    assert errors[-1] < 2e-5


def test_joint_deflection_eq19_from_eq10() -> None:
    mu, n, l = 0.2, 1e6, 0.01
    Q, _ = contact_forces(5.0, 20.0, mu, b, h, n, l)
    # Eq. (10): w'' = M / EI - (f_u + f_b) / (h E) with w(l) = w'(l) = 0, so
    # w(0) = int_0^l x w''(x) dx
    curv = lambda x: (Q + mu * b * h * n) * (l - x) / (E * I) - 2 * mu * n / (h * E)  # noqa: E731
    w0 = quad(lambda x: x * curv(x), 0, l, epsabs=0, epsrel=1e-11)[0]
    # quadratic integrand, exact up to rounding
    np.testing.assert_allclose(joint_deflection(Q, mu, b, h, n, E, I, l), w0, rtol=1e-10)


def _residual(l: float, M0: float, P: float, mu: float, n: float, ka: float, kb: float) -> float:
    Q, R = contact_forces(M0, P, mu, b, h, n, l)
    w0 = joint_deflection(Q, mu, b, h, n, E, I, l)
    return Q + R + 2 * n * b * l - (ka * w0 + kb * w0 * n**3)


def test_effective_length_recovers_a_constructed_root() -> None:
    M0, P, mu, n, l_true = 5.0, 20.0, 0.2, 0.0, 0.012
    Q, R = contact_forces(M0, P, mu, b, h, n, l_true)
    w0 = joint_deflection(Q, mu, b, h, n, E, I, l_true)
    ka = (Q + R) / w0
    l = effective_length(M0, P, mu, b, h, n, E, I, ka, 0.0, 0.05)
    # brentq is run to 1e-14 relative
    np.testing.assert_allclose(l, l_true, rtol=1e-10)
    # the actual joint length caps the result
    assert effective_length(M0, P, mu, b, h, n, E, I, ka, 0.0, 0.01) == 0.01


def test_effective_length_constricted_root_is_a_root_of_eq21() -> None:
    M0, P, mu, n, ka, kb = 5.0, 20.0, 0.2, 0.75e6, 2e8, 1e-12
    l = effective_length(M0, P, mu, b, h, n, E, I, ka, kb, 0.1)
    assert 0 < l < 0.1
    scale = abs(contact_forces(M0, P, mu, b, h, n, l)[1])
    # root of Eq. (21) to the solver's tolerance, relative to the force scale
    assert abs(_residual(l, M0, P, mu, n, ka, kb)) < 1e-8 * scale
    # no smaller root: the residual is positive on a fine grid below it
    grid = np.geomspace(1e-9 * 0.1, l * (1 - 1e-6), 400)
    assert all(_residual(x, M0, P, mu, n, ka, kb) > 0 for x in grid)


def test_effective_length_custom_reaction_and_broadcast() -> None:
    ka = 3e8
    law = printed_reaction(ka, 0.0)
    l1 = effective_length(5.0, 20.0, 0.2, b, h, 0.0, E, I, None, None, 0.05, reaction=law)
    l2 = effective_length(5.0, 20.0, 0.2, b, h, 0.0, E, I, ka, 0.0, 0.05)
    assert l1 == l2
    # a reaction cubic in w0 (the other reading of Eq. 20) gives a different length
    l3 = effective_length(
        5.0,
        20.0,
        0.2,
        b,
        h,
        0.0,
        E,
        I,
        None,
        None,
        0.05,
        reaction=lambda w, n: ka * w + 1e12 * w**3,
    )
    assert l3 <= l1
    arr = effective_length(np.array([1.0, 5.0, 10.0]), 20.0, 0.2, b, h, 0.0, E, I, ka, 0.0, 0.05)
    assert arr.shape == (3,)
    assert arr[1] == l2


def test_effective_length_no_root() -> None:
    # zero load: the reaction balances nothing, there is no contact length
    with pytest.raises(NoRootError, match="no root"):
        effective_length(0.0, 0.0, 0.2, b, h, 0.0, E, I, 1e8, 0.0, 0.05)
    # a reversed moment does not open the joint
    with pytest.raises(NoRootError):
        effective_length(-5.0, 0.0, 0.2, b, h, 0.0, E, I, 1e8, 0.0, 0.05)
    # a preloaded reaction that exceeds the forces at every length
    with pytest.raises(NoRootError):
        effective_length(
            1.0, 0.0, 0.2, b, h, 0.0, E, I, None, None, 0.05, reaction=lambda w, n: 1e6 + w
        )


def test_gravity_friction_loss_eq37() -> None:
    mu, m, g, d, th = 0.3, 0.8, 9.80665, 0.012, np.array([0.01, 0.02])
    # a product of five numbers in another order: 4 roundings each, <= 8 ulp (1.8e-15)
    np.testing.assert_allclose(
        gravity_friction_loss(mu, m, g, d, th), mu * m * g * d * th, rtol=4e-15
    )


def test_loss_scales_as_amplitude_squared_at_n_zero() -> None:
    a = np.array([1e-4, 1e-3, 1e-2])
    e_fl = friction_loss_small_clearance_from_load(50.0 * a, 200.0 * a, 0.2, h, E, I, 0.01)
    # Q, R proportional to a -> E_FL proportional to a^2 (docs/theory.md §R1): exact up to rounding
    np.testing.assert_allclose(e_fl / a**2, e_fl[0] / a[0] ** 2, rtol=1e-12)


@pytest.mark.parametrize(
    ("func", "kwargs", "item"),
    [
        (contact_forces, {"M0": 1, "P": 1, "mu": -0.1, "b": b, "h": h, "n": 0, "l": 0.01}, "mu"),
        (contact_forces, {"M0": 1, "P": 1, "mu": 0.1, "b": b, "h": h, "n": -1, "l": 0.01}, "n"),
        (contact_forces, {"M0": 1, "P": 1, "mu": 0.1, "b": b, "h": 0, "n": 0, "l": 0.01}, "h"),
        (
            friction_loss_small_clearance,
            {"mu": 0.1, "h": h, "l": 0.01, "E": -1, "I": I, "Q": 1, "R": 1},
            "E",
        ),
        (gravity_friction_loss, {"mu": 0.1, "m": 1, "g": 9.8, "d": 0.01, "theta0": -1}, "theta0"),
        (
            effective_length,
            {
                "M0": 1, "P": 0, "mu": 0.1, "b": b, "h": h, "n": 0, "E": E, "I": I,
                "k_alpha": 1e8, "k_beta": 0, "l_max": 0.0,
            },
            "l_max",
        ),
    ],
)  # fmt: skip
def test_validation(func, kwargs: dict, item: str) -> None:
    with pytest.raises(InputError) as info:
        func(**kwargs)
    assert info.value.item == item


def test_constricted_loss_can_be_negative_when_stuck() -> None:
    # documented: Eq. (23) as printed goes negative when the constriction sticks the joint
    mu, n, l = 0.3, 5e6, 0.02
    Q, R = contact_forces(0.01, 0.0, mu, b, h, n, l)
    assert friction_loss_constricted(mu, b, h, n, E, I, l, Q, R) < 0
    assert math.isfinite(Q)


def test_full_slip_moment_is_where_the_slip_element_starts_to_slide() -> None:
    # The time reference's micro-slip element (Jenkins sliders on Eq. 22's slip
    # distribution) with stiff springs is rigid-plastic: once every slider slides, its
    # moment less the zone's elastic part K theta is the friction work per unit rotation,
    # i.e. full_slip_moment. Midpoint rule with N = 256: -1/(4 N^2) = 4e-6 of the face
    # term; the springs (1e6 x E b / h) stretch by 1e-6 of the slip; bound 1e-4.
    from jointnet.laws.friction import full_slip_moment
    from jointnet.sim.microslip import microslip_joint

    mu, b, h, n, E, l = 0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01  # configuration 1 (SI)
    for R in (0.0, 5.0, 40.0):
        el = microslip_joint(mu, b, h, n, E, l, segments=256, R_fixed=R, k_t=1e6 * E * b / h)
        theta = 1e-6  # rad: far beyond the springs' stick range (1e-14 rad)
        m, _, _ = el.response(theta, np.zeros(el.n_sliders))
        want = float(full_slip_moment(mu, b, h, n, l, R))
        assert m - el.K * theta == pytest.approx(want, rel=1e-4)
    # a third of the rigid-section couple mu n b h l of Eq. (16) (exact arithmetic)
    third = mu * n * b * h * l / 3
    assert float(full_slip_moment(mu, b, h, n, l, -3.0)) == pytest.approx(third, rel=1e-12)


def test_constricted_joint_sticks_below_the_full_slip_moment() -> None:
    # the single-joint law and the structure stepper's vectorised one give no loss below
    # the least full-slip moment and Eq. (23)'s loss just above it
    from jointnet.decay.single import ConstrictedFriction
    from jointnet.decay.structure import _constricted_loss, _ConstrictedGroup
    from jointnet.laws.friction import contact_forces, full_slip_moment

    mu, b, h, n, E, l = 0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01
    I = b * h**3 / 12  # noqa: E741
    mpa = 12.0  # N m per m of overshoot
    # the overshoot at which M0 = mpa a equals full_slip_moment with R of Eq. (17) (P = 0)
    from scipy.optimize import brentq

    def gap(a: float) -> float:
        _, R = contact_forces(mpa * a, 0.0, mu, b, h, n, l)
        return mpa * a - float(full_slip_moment(mu, b, h, n, l, R))

    a_stick = brentq(gap, 1e-6, 1.0, xtol=1e-15)
    fr = ConstrictedFriction(mu=mu, b=b, h=h, n=n, E=E, I=I, moment_per_amplitude=mpa, l=l)
    xi = fr._xi_fn(1.0)
    g = _ConstrictedGroup(*(np.array([v]) for v in (0, 0.0, mu, b, h, n, E, I, l, mpa, 0.0)))
    below, above = a_stick * (1 - 1e-6), a_stick * (1 + 1e-6)
    assert xi(below) == 0.0 and float(_constricted_loss(np.array([[below]]), g)[0, 0]) == 0.0
    assert xi(above) > 0.0 and float(_constricted_loss(np.array([[above]]), g)[0, 0]) > 0.0
    # the stick point lies well above Eq. (22)'s own lambda(0) = 0, the rule used before:
    # there lambda(0)'s leading term is still 5x its -mu n l / E (exact arithmetic: 3x)
    Q, _ = contact_forces(mpa * a_stick, 0.0, mu, b, h, n, l)
    assert (Q + mu * b * h * n) / (E * I) * h * l * l / 4 > 3 * mu * n * l / E
