"""Tests of jointnet.decay.force_law: the multi-joint restoring force of one mode.

References used here are independent of the code under test: Eq. (2)/(3) of the paper
as printed (and jointnet.laws.transition where present), the force and energy written
as a sum of hinge functions, a scipy quadrature of the period integral, and a time
integration of m w'' = -F(w).
"""

from __future__ import annotations

import doctest
import importlib.util
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

import jointnet.decay.force_law as fl
from jointnet.decay.force_law import (
    contact_count,
    force,
    force_law,
    frequency_hz,
    peak_for_energy,
    period,
    period_scalar,
    potential_energy,
)
from jointnet.errors import InputError

HAVE_TRANSITION = importlib.util.find_spec("jointnet.laws.transition") is not None
TWO_PI = 2.0 * np.pi


# ---------------------------------------------------------------- independent references


def eq2_frequency(f0, f1, eps, a, dtype=float):
    """Eq. (2) exactly as printed: f = (pi/2) f1 / [acos G + gamma atan(gamma G / sin acos G)]."""
    f0, f1, eps, a = (np.asarray(x, dtype=dtype) for x in (f0, f1, eps, a))
    pi = np.asarray(np.pi, dtype=dtype) if dtype is float else np.arccos(np.asarray(-1, dtype))
    gamma = f1 / f0
    ratio = eps / a
    g = ratio / (ratio + gamma * gamma)
    acos_g = np.arccos(g)
    return pi / 2 * f1 / (acos_g + gamma * np.arctan(gamma * g / np.sin(acos_g)))


def eq3_frequency(f1, eps, a):
    """Eq. (3) as printed: f = f1 / [1 + (2/pi)(eps/a)]."""
    return f1 / (1.0 + (2.0 / np.pi) * (eps / a))


def hinge_force(b, k, w):
    """F(w) = k0 w + sum_i (k_{i+1} - k_i) max(w - b_i, 0), w >= 0."""
    w = np.asarray(w, dtype=float)[..., None]
    return k[0] * w[..., 0] + np.sum(np.diff(k) * np.maximum(w - b, 0.0), axis=-1)


def hinge_energy(b, k, w):
    """V(w) = k0 w^2 / 2 + sum_i (k_{i+1} - k_i) max(w - b_i, 0)^2 / 2, w >= 0."""
    w = np.asarray(w, dtype=float)[..., None]
    return 0.5 * (k[0] * w[..., 0] ** 2 + np.sum(np.diff(k) * np.maximum(w - b, 0.0) ** 2, axis=-1))


def moves(b, k, w):
    """True where F(w) > 0: beyond the end of the leading zero-slope segments.

    Decided from the slopes, not from a hinge sum whose rounding can leave a tiny
    force where the exact one is zero.
    """
    b = np.asarray(b, dtype=float)
    k = np.asarray(k, dtype=float)
    lower = np.concatenate(([0.0], b))
    upper = np.concatenate((b, [np.inf]))
    first = np.flatnonzero((k > 0) & (upper > lower))
    end = lower[first[0]] if first.size else np.inf
    return np.asarray(w) > end


def hinge_scale(b, k, w):
    """The hinge sums with |coefficients|: the size of their own rounding error."""
    w = np.asarray(w, dtype=float)[..., None]
    c = np.abs(np.diff(k))
    f = k[0] * w[..., 0] + np.sum(c * np.maximum(w - b, 0.0), axis=-1)
    v = 0.5 * (k[0] * w[..., 0] ** 2 + np.sum(c * np.maximum(w - b, 0.0) ** 2, axis=-1))
    return f, v


def quad_period(b, k, m, peak):
    """4 int_0^W dw / sqrt(2 (V(W) - V(w)) / m) by quad, with w = W sin(theta).

    The substitution removes the 1/sqrt singularity at the turning point; V(W) - V(w) is
    written without cancellation (W^2 - w^2 = W^2 cos^2, W - w = W cos^2 / (1 + sin)).
    """
    b = np.asarray(b, dtype=float)
    k = np.asarray(k, dtype=float)
    c = np.diff(k)

    def integrand(theta):
        s, co = math.sin(theta), math.cos(theta)
        w = peak * s
        dv = 0.5 * k[0] * peak * peak * co * co
        gap = peak * co * co / (1.0 + s)
        for ci, bi in zip(c, b, strict=True):
            if bi >= peak:
                continue
            if w <= bi:
                dv += 0.5 * ci * (peak - bi) ** 2
            else:
                dv += 0.5 * ci * gap * (peak + w - 2.0 * bi)
        return peak * co / math.sqrt(2.0 * dv / m)

    kinks = [math.asin(bi / peak) for bi in b if 0 < bi < peak]
    val, _ = quad(
        integrand, 0.0, 0.5 * math.pi, points=kinks or None, epsabs=0.0, epsrel=1e-13, limit=400
    )
    return 4.0 * val


def ivp_period(b, k, m, peak):
    """Period from a time integration of m w'' = -F(w) released at rest from w = W.

    The speed changes sign from negative to positive at w = -W, half a period later.
    """
    b = np.asarray(b, dtype=float)
    k = np.asarray(k, dtype=float)

    def rhs(_t, y):
        return [y[1], -np.sign(y[0]) * hinge_force(b, k, abs(y[0])) / m]

    def turn(_t, y):
        return y[1]

    turn.direction = 1.0
    turn.terminal = True
    t_guess = 4.0 * TWO_PI * math.sqrt(m / max(k[k > 0].min(), 1e-300))
    sol = solve_ivp(
        rhs,
        (0.0, t_guess + 10.0 * peak),
        [peak, 0.0],
        method="DOP853",
        rtol=1e-13,
        atol=1e-16 * peak,
        events=turn,
    )
    assert sol.status == 1, sol.message
    return 2.0 * sol.t_events[0][0]


# ---------------------------------------------------------------- one joint: Eq. (2) / (3)


def one_joint(f0, f1, eps, m=1.7):
    return force_law([eps], [m * (TWO_PI * f0) ** 2, m * (TWO_PI * f1) ** 2], m)


GAMMAS = np.geomspace(1.05, 10.0, 13)
RATIOS = np.geomspace(0.01, 100.0, 25)


def test_one_joint_period_is_eq2():
    f1, eps = 20.0, 1e-3
    peak = eps + eps / RATIOS
    a = peak - eps  # the overshoot the peak really holds (exact subtraction)
    for gamma in GAMMAS:
        law = one_joint(f1 / gamma, f1, eps)
        ref = 1.0 / eq2_frequency(f1 / gamma, f1, eps, a)
        # Eq. (2) is exact for Eq. (1) (docs/theory.md §R1); both sides are closed forms in
        # double precision, so only rounding separates them
        np.testing.assert_allclose(period(law, peak), ref, rtol=1e-9, atol=0)
        scalar = [period_scalar(law, w) for w in peak]
        np.testing.assert_allclose(scalar, ref, rtol=1e-9, atol=0)  # same reason


def test_one_joint_k0_zero_is_eq3():
    f1, eps = 20.0, 1e-3
    law = force_law([eps], [0.0, 1.3 * (TWO_PI * f1) ** 2], 1.3)
    peak = eps + eps / RATIOS
    a = peak - eps
    # Eq. (3) is the exact f0 -> 0 limit of Eq. (2): rounding only
    np.testing.assert_allclose(frequency_hz(law, peak), eq3_frequency(f1, eps, a), rtol=1e-12)
    scalar = [1.0 / period_scalar(law, w) for w in peak]
    np.testing.assert_allclose(scalar, eq3_frequency(f1, eps, a), rtol=1e-12)  # same reason


def test_one_joint_extreme_ratios_against_long_double_eq2():
    """eps/a from 1e-8 to 1e8: no cancellation against Eq. (2) in 80-bit arithmetic."""
    f1, eps = 20.0, 1e-3
    ratios = np.geomspace(1e-8, 1e8, 33)
    # the law sees only the peak: use the overshoot the double W = eps + a really holds
    # (W - eps is exact by Sterbenz' lemma), else eps/a = 1e8 misstates a by 1e-8
    peak = eps + eps / ratios
    a = peak - eps
    for gamma in (1.05, 2.0, 10.0, 1e3):
        f0 = f1 / gamma
        law = one_joint(f0, f1, eps, m=1.0)
        ref = eq2_frequency(f0, f1, eps, a, dtype=np.longdouble).astype(float)
        # the long-double reference has ~1e-19 rounding (1e-12 worst at G -> 1 in its
        # acos, where that term is ~1e-4 of the total); ours is stable: a few ulps
        np.testing.assert_allclose(frequency_hz(law, peak), ref, rtol=1e-13)
    law = force_law([eps], [0.0, (TWO_PI * f1) ** 2], 1.0)
    # Eq. (3) has no cancellation at all in double: rounding only
    np.testing.assert_allclose(frequency_hz(law, peak), eq3_frequency(f1, eps, a), rtol=1e-13)


@pytest.mark.skipif(not HAVE_TRANSITION, reason="jointnet.laws.transition not written yet")
def test_one_joint_matches_laws_transition_frequency():
    from jointnet.laws.transition import transition_frequency

    eps = 0.5e-3
    peak = eps + eps / RATIOS
    for f0 in (0.0, 3.0, 10.0, 19.0):
        law = one_joint(f0, 20.0, eps)
        ref = transition_frequency(f0, 20.0, eps, peak - eps)
        # two independent closed forms of the same exact period: rounding only
        np.testing.assert_allclose(frequency_hz(law, peak), ref, rtol=1e-12, err_msg=f"f0={f0}")


def test_one_joint_energy_is_eq1_integral():
    k0, k1, eps = 100.0, 400.0, 1e-3
    law = force_law([eps], [k0, k1], 1.0)
    w = np.linspace(0, 5e-3, 11)
    expected_f = np.where(w <= eps, k0 * w, k1 * w - (k1 - k0) * eps)  # Eq. (1)
    np.testing.assert_allclose(force(law, w), expected_f, rtol=1e-14, atol=1e-18)  # rounding
    np.testing.assert_allclose(force(law, -w), -expected_f, rtol=1e-14, atol=1e-18)  # odd
    a = np.maximum(w - eps, 0.0)
    expected_v = 0.5 * k0 * np.minimum(w, eps) ** 2 + k0 * eps * a + 0.5 * k1 * a * a
    np.testing.assert_allclose(potential_energy(law, w), expected_v, rtol=1e-14, atol=1e-20)
    # with k0 = 0 the paper's E_I = k a^2 / 2 (docs/theory.md §R2.5): rounding only
    law0 = force_law([eps], [0.0, k1], 1.0)
    np.testing.assert_allclose(potential_energy(law0, eps + a), 0.5 * k1 * a * a, rtol=1e-13)


# ---------------------------------------------------------------- several joints

LAWS = [
    # (breakpoints m, slopes N/m, modal mass kg)
    ([1e-3, 2e-3, 3.5e-3], [50.0, 200.0, 900.0, 4000.0], 0.8),
    ([0.4e-3, 0.5e-3, 2e-3, 2e-3, 7e-3], [0.0, 10.0, 10.0, 3e3, 3e3, 2e5], 3.0),
    ([1e-3, 2e-3, 3e-3], [100.0, 0.0, 400.0, 50.0], 1.0),  # softening and a flat segment
    ([1e-3, 4e-3], [0.0, 0.0, 1e4], 2.0),  # mechanism over two segments
]
PEAKS = [0.3e-3, 1e-3, 1.7e-3, 2e-3, 3.2e-3, 5e-3, 9e-3, 0.1]


@pytest.mark.parametrize("b, k, m", LAWS)
def test_period_against_quadrature(b, k, m):
    law = force_law(b, k, m)
    for w in PEAKS:
        if not moves(b, k, w):
            continue
        ref = quad_period(b, k, m, w)
        # quad at epsrel 1e-13 on a smooth bounded integrand split at the kinks
        np.testing.assert_allclose(period(law, w), ref, rtol=1e-8, err_msg=f"W={w}")
        np.testing.assert_allclose(period_scalar(law, w), ref, rtol=1e-8, err_msg=f"W={w}")


@pytest.mark.parametrize("b, k, m", LAWS[:3])
def test_period_against_time_integration(b, k, m):
    law = force_law(b, k, m)
    for w in (1.7e-3, 5e-3):
        ref = ivp_period(b, k, m, w)
        # DOP853 at rtol 1e-13: the kinks of F drop its order locally, and event
        # location adds ~1e-10; 1e-7 leaves two decades of margin
        np.testing.assert_allclose(period(law, w), ref, rtol=1e-7, err_msg=f"W={w}")


def test_mechanism_free_flight_against_time_integration():
    """k_inner = 0: floating at constant speed, then a harmonic arc; Eq. (3) in effect."""
    b, k, m = [2e-3, 3e-3], [0.0, 500.0, 2e3], 1.0
    law = force_law(b, k, m)
    ref = ivp_period(b, k, m, 4e-3)
    np.testing.assert_allclose(period(law, 4e-3), ref, rtol=1e-7)  # as above


def test_large_law_vectorised_equals_scalar_and_quadrature():
    rng = np.random.default_rng(7)
    n = 120
    b = np.sort(rng.uniform(1e-4, 1e-2, n))
    k = np.sort(rng.uniform(0.0, 1e4, n + 1))
    law = force_law(b, k, 2.0)
    w = rng.uniform(b[0], 1.2e-2, 300)
    t_vec = period(law, w)
    t_sca = np.array([period_scalar(law, x) for x in w])
    # same formulas, different summation order: rounding only
    np.testing.assert_allclose(t_sca, t_vec, rtol=1e-13)
    for x in w[:4]:
        # as in test_period_against_quadrature
        np.testing.assert_allclose(period(law, x), quad_period(b, k, 2.0, x), rtol=1e-8)
    # many peaks take the loop over segments instead of the blocks: same values
    many = rng.uniform(0.0, 1.2e-2, 3 * fl._FEW_PEAKS)
    np.testing.assert_allclose(period(law, many)[:200], period(law, many[:200]), rtol=1e-13)


# ---------------------------------------------------------------- hypothesis properties


@st.composite
def laws(draw, nondecreasing=False):
    n = draw(st.integers(0, 7))
    pool = draw(st.lists(st.floats(1e-4, 1e-2), min_size=max(n, 1), max_size=max(n, 1)))
    # repeats on purpose: ties between joints are a real case (symmetric structures)
    b = sorted(draw(st.sampled_from(pool)) for _ in range(n))
    k = draw(st.lists(st.one_of(st.just(0.0), st.floats(1.0, 1e5)), min_size=n + 1, max_size=n + 1))
    if nondecreasing:
        k = sorted(k)
    k[-1] = max(k[-1], 1.0)  # all in contact: a stiff structure
    m = draw(st.floats(0.1, 10.0))
    return np.array(b), np.array(k), m


peaks = st.floats(1e-5, 3e-2)


@settings(max_examples=60, deadline=None)
@given(laws(), peaks)
def test_property_period_matches_quadrature(blm, w):
    b, k, m = blm
    # the hinge-sum reference cancels to nothing where the force at the peak is tiny
    # beside its terms (near-ties followed by zero slopes): no reference there
    assume(moves(b, k, w) and hinge_force(b, k, w) > 1e-6 * hinge_scale(b, k, w)[0])
    law = force_law(b, k, m)
    # as in test_period_against_quadrature
    np.testing.assert_allclose(period(law, w), quad_period(b, k, m, w), rtol=1e-8)
    np.testing.assert_allclose(period_scalar(law, w), period(law, w), rtol=1e-13)  # rounding


@settings(max_examples=150, deadline=None)
@given(laws(), peaks)
def test_property_frequency_between_segment_frequencies(blm, w):
    b, k, m = blm
    assume(moves(b, k, w))
    law = force_law(b, k, m)
    f = frequency_hz(law, w)
    # k_min w <= F(w) <= k_max w over the segments the motion reaches bounds T by the
    # linear periods (compare V(W) - V(w) under the integral)
    reached = k[: np.searchsorted(b, w, side="left") + 1]
    lo, hi = np.sqrt(reached.min() / m) / TWO_PI, np.sqrt(reached.max() / m) / TWO_PI
    assert lo * (1 - 1e-12) <= f <= hi * (1 + 1e-12)  # 1e-12: rounding at equality


@settings(max_examples=150, deadline=None)
@given(laws(nondecreasing=True), st.lists(peaks, min_size=2, max_size=20))
def test_property_hardening_frequency_monotone_and_bounded(blm, ws):
    b, k, m = blm
    law = force_law(b, k, m)
    ws = np.sort(ws)
    f = frequency_hz(law, ws)
    f_inner, f_star = law.segment_frequency_hz[0], law.segment_frequency_hz[-1]
    # F convex with F(0) = 0 makes F(w)/w nondecreasing, hence f nondecreasing in W;
    # 1e-12 allows rounding where f is constant (W inside the innermost segment)
    assert np.all(np.diff(f) >= -1e-12 * f[1:])
    assert np.all(f >= f_inner * (1 - 1e-12)) and np.all(f <= f_star * (1 + 1e-12))


@settings(max_examples=200, deadline=None)
@given(laws(), st.lists(peaks, min_size=3, max_size=20))
def test_property_energy_force_and_inverse(blm, ws):
    b, k, m = blm
    law = force_law(b, k, m)
    ws = np.sort(ws)
    v = potential_energy(law, ws)
    scale_f, scale_v = hinge_scale(b, k, ws)
    # independent hinge-sum forms; the hinge sum cancels where slopes fall (softening,
    # ties), so its own rounding is ~1e-16 of the sum of |terms|: 1e-13 of that
    assert np.all(np.abs(v - hinge_energy(b, k, ws)) <= 1e-13 * scale_v + 1e-300)
    assert np.all(np.abs(force(law, ws) - hinge_force(b, k, ws)) <= 1e-13 * scale_f + 1e-300)
    scale_v = scale_v[-1]
    assert np.all(np.diff(v) >= 0)  # V increasing: F >= 0 on w >= 0
    mid = potential_energy(law, 0.5 * (ws[:-1] + ws[1:]))
    # V convex (V'' = k >= 0); 1e-13 of the scale for rounding
    assert np.all(mid <= 0.5 * (v[:-1] + v[1:]) + 1e-13 * scale_v)
    moving = moves(b, k, ws)
    back = peak_for_energy(law, v[moving])
    np.testing.assert_allclose(back, ws[moving], rtol=1e-12)  # exact per-segment root


@settings(max_examples=100, deadline=None)
@given(laws(), st.lists(st.floats(-3e-2, 3e-2), min_size=1, max_size=10))
def test_property_symmetry_and_contact_count(blm, ws):
    b, k, m = blm
    law = force_law(b, k, m)
    ws = np.array(ws)
    np.testing.assert_array_equal(force(law, -ws), -force(law, ws))  # odd by construction
    np.testing.assert_array_equal(potential_energy(law, -ws), potential_energy(law, ws))
    np.testing.assert_array_equal(period(law, -ws), period(law, ws))
    expected = np.array([np.sum(b < abs(x)) for x in ws])
    np.testing.assert_array_equal(contact_count(law, ws), expected)


# ---------------------------------------------------------------- degenerate cases


def test_no_breakpoints_is_linear_oscillator():
    law = force_law([], [250.0], 0.4)
    w = np.array([0.0, 1e-9, 1e-3, 1.0, 1e6])
    # harmonic arc from 0 to the peak is exactly pi/2 / omega: rounding only
    # a few roundings (a sqrt, divisions, the arc's arcsin(1)): 4e-15 is ~18 ulp
    np.testing.assert_allclose(period(law, w), TWO_PI * math.sqrt(0.4 / 250.0), rtol=4e-15)
    assert period_scalar(law, 0.0) == pytest.approx(TWO_PI * math.sqrt(0.4 / 250.0), rel=4e-15)
    np.testing.assert_array_equal(contact_count(law, w), 0)
    assert period(force_law([], [0.0], 1.0), 1e-3) == math.inf


def test_ties_and_zero_breakpoint_are_merged():
    m = 1.2
    tied = force_law([1e-3, 1e-3, 2e-3], [10.0, 1e9, 300.0, 800.0], m)  # 1e9 never used
    merged = force_law([1e-3, 2e-3], [10.0, 300.0, 800.0], m)
    w = np.linspace(0, 4e-3, 41)
    # the tie segment has zero width: identical arithmetic
    np.testing.assert_allclose(period(tied, w), period(merged, w), rtol=1e-15)
    np.testing.assert_allclose(potential_energy(tied, w), potential_energy(merged, w), rtol=1e-15)
    assert contact_count(tied, 1.5e-3) == 2 and contact_count(merged, 1.5e-3) == 1
    at_zero = force_law([0.0, 1e-3], [1e9, 10.0, 300.0], m)  # a joint without clearance
    inner = force_law([1e-3], [10.0, 300.0], m)
    np.testing.assert_allclose(period(at_zero, w), period(inner, w), rtol=1e-15)  # same
    np.testing.assert_allclose(
        quad_period([1e-3], [10.0, 300.0], m, 1e-3), period(inner, 1e-3), rtol=1e-8
    )


@pytest.mark.parametrize("b, k, m", LAWS)
def test_peak_on_a_breakpoint_is_continuous(b, k, m):
    law = force_law(b, k, m)
    for bp in b:
        if not moves(b, k, bp):
            continue
        at = period(law, bp)
        below, above = period(law, bp * (1 - 1e-12)), period(law, bp * (1 + 1e-12))
        # T is continuous with dT/dW bounded except as sqrt(W - b) on entering contact
        # (Eq. 2 at small a): a jump of 1e-12 in W moves T by at most ~1e-6
        np.testing.assert_allclose([below, above], at, rtol=1e-5)
        np.testing.assert_allclose(at, quad_period(b, k, m, bp), rtol=1e-8)  # as above
        assert contact_count(law, bp) == np.sum(np.array(b) < bp)


def test_mechanism_peak_has_no_turning_point():
    law = force_law([1e-3, 4e-3], [0.0, 0.0, 1e4], 2.0)
    w = np.array([0.0, 0.5e-3, 1e-3, 3e-3, 4e-3])
    assert np.all(np.isinf(period(law, w)))
    np.testing.assert_array_equal(frequency_hz(law, w), 0.0)
    assert all(math.isinf(period_scalar(law, x)) for x in w)
    np.testing.assert_array_equal(potential_energy(law, w), 0.0)
    assert peak_for_energy(law, 0.0) == 0.0
    assert math.isfinite(period(law, 4.1e-3))


def test_zero_peak_is_small_amplitude_limit():
    law = force_law([1e-3], [300.0, 900.0], 3.0)
    expected = TWO_PI * math.sqrt(3.0 / 300.0)
    # pi/2 / omega0 four times: a few roundings, 4e-15 is ~18 ulp
    assert period(law, 0.0) == pytest.approx(expected, rel=4e-15)
    assert period_scalar(law, 0.0) == pytest.approx(expected, rel=4e-15)
    assert period(law, 1e-300) == pytest.approx(expected, rel=4e-15)


@pytest.mark.parametrize(
    "b, k, m",
    [
        ([2e-3, 1e-3], [1.0, 2.0, 3.0], 1.0),
        ([1e-3], [1.0, -2.0], 1.0),
        ([1e-3], [1.0], 1.0),
        ([np.nan], [1.0, 2.0], 1.0),
        ([-1e-3], [1.0, 2.0], 1.0),
        ([1e-3], [1.0, np.inf], 1.0),
        ([1e-3], [1.0, 2.0], 0.0),
        ([[1e-3]], [1.0, 2.0], 1.0),
        ([1e-3], [[1.0, 2.0]], 1.0),
        (["x"], [1.0, 2.0], 1.0),
    ],
)
def test_bad_input_raises(b, k, m):
    with pytest.raises(InputError):
        force_law(b, k, m)


def test_bad_peaks_and_energies_raise():
    law = force_law([1e-3], [0.0, 1.0], 1.0)
    with pytest.raises(InputError):
        period(law, np.nan)
    with pytest.raises(InputError):
        period_scalar(law, math.inf)
    with pytest.raises(InputError):
        peak_for_energy(law, -1.0)
    with pytest.raises(InputError):
        peak_for_energy(force_law([], [0.0], 1.0), 1.0)


def test_law_is_immutable():
    law = force_law([1e-3], [1.0, 2.0], 1.0)
    with pytest.raises(ValueError):
        law.stiffness[0] = 5.0
    with pytest.raises(AttributeError):
        law.modal_mass = 2.0  # type: ignore[misc]


# ---------------------------------------------------------------- cost and examples


def test_period_10k_peaks_500_breakpoints_match_the_scalar_path():
    rng = np.random.default_rng(3)
    b = np.sort(rng.uniform(1e-4, 1e-2, 500))
    k = np.sort(rng.uniform(0.0, 1e4, 501))
    law = force_law(b, k, 2.0)
    w = rng.uniform(0.0, 2e-2, 10_000)
    # Its speed is measured by benchmarks/bench_decay.py (the exact periods' share of
    # the stepper); here the vectorised path must agree with the scalar one.
    T = period(law, w)
    pick = rng.choice(w.size, 20, replace=False)
    np.testing.assert_allclose(
        T[pick], [period_scalar(law, x) for x in w[pick]], rtol=1e-12
    )  # the same closed form evaluated twice: round-off


def test_docstring_examples():
    result = doctest.testmod(fl, raise_on_error=False)
    assert result.attempted >= 9 and result.failed == 0
