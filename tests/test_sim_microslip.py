"""Tests of the constricted joint's micro-slip element (jointnet.sim.microslip) and its
place in the time-domain reference.

References that do not come from the code under test: Eq. (13) evaluated by numerical
quadrature (scipy.integrate.quad) of the friction stress times the slip of Eq. (12)
with the moment integrated from Eq. (7) (Euler-Bernoulli surface strain), the closed
form Eq. (23) (jointnet.laws.friction_loss_constricted), and the energy balance of a
rate-independent element (work in = energy stored + energy dissipated).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from jointnet.errors import InputError
from jointnet.laws import friction_loss_constricted
from jointnet.sim.microslip import SlipElements, microslip_joint, quasi_static_loop

# the paper's configuration 1 joint (SI): mu, b, h, n, E, l
MU, B, H, N_, E, L = 0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01
I = B * H**3 / 12.0  # noqa: E741
THETA_A = 1.4e-3  # rad: the mouth rotation of configuration 1 near its initial peak


def _full_slip_forces(theta_a: float) -> tuple[float, float]:
    """``Q, R`` of the paper's statics for the zone's moment slope at rotation theta_a."""
    A = 2.0 * E * I / L**2 * theta_a  # Q + mu b h n
    Q = A - MU * B * H * N_
    return Q, Q  # R = Q + P, P = 0


def _eq13_quadrature(Q: float, R: float, surface_term: bool) -> float:
    """Quarter-cycle Eq. (13) by quadrature: Eq. (7) for M, Eq. (12) for the slip."""
    f = MU * N_  # friction stress of the uniform n on each face (Eq. 14)

    def moment(x: float) -> float:
        # Eq. (7) from x = 0: N = -Q on (0, l), dM/dx = N - (b h / 2) 2 f, M(0+) = M0 - mu h R / 2
        m0 = MU * H * R / 2.0 + L * Q + MU * B * H * N_ * L  # Eq. (16)
        return m0 - MU * H * R / 2.0 + (-Q - B * H * f) * x

    def slip(x: float) -> float:
        # Eq. (12a): surface stress M h / 2I, minus f when the paper's term is kept
        def strain_e(xx: float) -> float:
            return moment(xx) * H / (2.0 * I) - (f if surface_term else 0.0)

        return quad(strain_e, x, L, epsabs=0, epsrel=1e-12)[0] / E

    uniform = quad(lambda x: 2.0 * MU * B * N_ * slip(x), 0.0, L, epsabs=0, epsrel=1e-10)[0]
    return MU * R * slip(0.0) + uniform


def _cycle_energy(el, theta_a: float = THETA_A, m: int = 4001) -> tuple[float, float]:
    """Energy per steady cycle: (dissipated by the sliders, loop integral of M dtheta)."""
    _, _, s = quasi_static_loop(el, np.linspace(0.0, theta_a, m))
    th = theta_a * np.cos(np.linspace(0.0, 2.0 * np.pi, m))
    _, _, s = quasi_static_loop(el, th, s)  # one cycle to settle
    M, d, _ = quasi_static_loop(el, th, s)
    return float(d[-1]), float(np.trapezoid(M, th))


def test_eq13_quadrature_matches_eq23_and_the_surface_term():
    # the quadrature with the paper's -f/E term is Eq. (23) (a check of the reference);
    # without it the loss exceeds Eq. (23) by the term's closed form
    Q, R = _full_slip_forces(THETA_A)
    e23 = float(friction_loss_constricted(MU, B, H, N_, E, I, L, Q, R))
    with_term = _eq13_quadrature(Q, R, True)
    eb = _eq13_quadrature(Q, R, False)
    # quadrature of polynomials: agreement to 1e-9 (measured 1e-15)
    assert with_term == pytest.approx(e23, rel=1e-9)
    term = MU * R * MU * N_ * L / E + 2 * MU * B * N_ * MU * N_ * L**2 / (2 * E)
    assert eb - e23 == pytest.approx(term, rel=1e-7)
    # on configuration 1 that term is 5.9 % of Eq. (23) (docs/simulate.md)
    assert 0.05 < term / e23 < 0.07


def test_loop_energy_balance():
    # work in over a closed cycle = dissipated by the sliders (stored energy returns).
    # Both sides are sums over 4000 steps of a moment with up to 17 kinks per branch and
    # a mouth limit that moves within a step: first-order in the step at the kinks,
    # measured agreement 4e-5, bound 2e-4
    el = microslip_joint(MU, B, H, N_, E, L, segments=16)
    d, w = _cycle_energy(el)
    assert d > 0
    assert w == pytest.approx(d, rel=2e-4)


def test_loop_converges_to_eq13_in_segments():
    # with the mouth force held at Eq. (13)'s peak value and stiff springs, the element's
    # cycle energy tends to 4 x Eq. (13) (Euler-Bernoulli slip) as the midpoint rule of
    # int (1 - x/l)^2: error -1/(4 N^2) of the face term, i.e. falling 4x per doubling
    Q, R = _full_slip_forces(THETA_A)
    ref = 4.0 * _eq13_quadrature(Q, R, False)
    errs = []
    for n in (8, 16, 32):
        el = microslip_joint(MU, B, H, N_, E, L, segments=n, R_fixed=R, k_t=1e6 * E * B / H)
        errs.append(_cycle_energy(el)[0] / ref - 1.0)
    face_share = 1.0 - MU * R * H / 2 / (MU * R * H / 2 + MU * N_ * B * H * L / 3)
    for n, e in zip((8, 16, 32), errs, strict=True):
        # the midpoint rule's leading term; 2 % of it left for the springs (k_t 1e6 E b/h:
        # stick slip 1e-14 m against 1e-6 m)
        assert e == pytest.approx(-face_share / (4 * n * n), rel=0.02)
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.02)


def test_loop_converges_in_tangential_stiffness():
    # each slider loses 2 L / k of slip per reversal: the deficit falls as 1 / k_t
    Q, R = _full_slip_forces(THETA_A)
    ref = 4.0 * _eq13_quadrature(Q, R, False)
    errs = []
    for kf in (10.0, 100.0):
        el = microslip_joint(MU, B, H, N_, E, L, segments=256, R_fixed=R, k_t=kf * E * B / H)
        errs.append(_cycle_energy(el)[0] / ref - 1.0)
    assert errs[0] < errs[1] < 0
    # 1/k_t plus the N = 256 midpoint error (-4e-6): measured ratio 9.7
    assert errs[0] / errs[1] == pytest.approx(10.0, rel=0.1)


def test_default_element_against_eq23():
    # the element as the reference uses it (32 segments, k_t = E b / h, the mouth force
    # from the state): within 1 % of Eq. (13) with Euler-Bernoulli slip (measured +0.2 %:
    # -2 % from the sticking springs, +2 % from R growing with the moment on the way in),
    # and 6 % above Eq. (23), whose -f/E term it does not have (measured +6.1 %)
    Q, R = _full_slip_forces(THETA_A)
    el = microslip_joint(MU, B, H, N_, E, L)
    d, _ = _cycle_energy(el)
    assert d / (4 * _eq13_quadrature(Q, R, False)) == pytest.approx(1.0, abs=0.01)
    e23 = 4 * float(friction_loss_constricted(MU, B, H, N_, E, I, L, Q, R))
    assert 0.04 < d / e23 - 1.0 < 0.08


def test_virgin_response_and_tangent():
    el = microslip_joint(MU, B, H, N_, E, L, segments=8)
    m, s, t = el.response(0.0, np.zeros(el.n_sliders))
    assert m == 0.0
    # a small rotation inside the faces' stick range: linear with the stick stiffness
    th = 1e-10
    m, s, _ = el.response(th, np.zeros(el.n_sliders))
    assert m == pytest.approx(el.stick_stiffness() * th, rel=1e-9)
    # away from kinks the tangent is the derivative (finite difference, step 1e-12 rad
    # on a piecewise-linear function: exact up to rounding, 1e-6 relative)
    s = np.zeros(el.n_sliders)
    for th in np.linspace(0.0, 1.5e-3, 40)[1:]:
        m, s_new, t = el.response(th, s)
        m2, _, _ = el.response(th + 1e-12, s)
        m1, _, _ = el.response(th - 1e-12, s)
        if math.isclose((m2 - m) / 1e-12, (m - m1) / 1e-12, rel_tol=1e-6):
            assert t == pytest.approx((m2 - m) / 1e-12, rel=1e-5)
        s = s_new


def test_slip_elements_commit_and_bad_input():
    el = microslip_joint(MU, B, H, N_, E, L, segments=8)
    se = SlipElements([1], [el], ["root"])
    r = np.array([0.0, 1e-3])
    m1, _ = se.moments(r)
    assert se.moments(r)[0][0] == m1[0]  # evaluation does not change the state
    se.commit(r)
    se.commit(np.array([0.0, -1e-3]))
    assert se.dissipated > 0
    with pytest.raises(InputError, match="joint.n"):
        microslip_joint(MU, B, H, -1.0, E, L)
    with pytest.raises(InputError, match="segments"):
        microslip_joint(MU, B, H, N_, E, L, segments=0)


def _small_config1(tmp_path, delta_sl=0.0, elements=8):
    from jointnet.io import load
    from jointnet.paper import Config1, write_fe_model

    cfg = Config1(root="constricted", delta_sl=delta_sl, gravity=0.0)
    return load(write_fe_model(cfg, tmp_path, elements=elements, name="c1")[0])


def test_reference_energy_balance(tmp_path):
    # no structural damping: from the first to the fourth peak the structure loses
    # 1/2 k a^2 of its contact mode, k = 3.0905 EI/L^3 (a continuous cantilever's first
    # mode, unit tip) lowered as the measured frequency squared against the stuck joint's,
    # and the sliders dissipate it. Measured 3.5 % short (the element's stored energy and
    # the higher-mode ripple at the peaks are not in 1/2 k a^2); bound 6 %. The first
    # cycle is left out: the release also sheds the joint's stick-mode energy there.
    from jointnet.sim.penalty import simulate

    model = _small_config1(tmp_path)
    h1 = simulate(model, cycles=1, n_modes=4)
    h = simulate(model, cycles=4, n_modes=4)
    assert h.settings["constricted"] == "microslip"
    assert h.settings["friction_not_modelled"] == []
    assert h.settings["microslip"][0]["joint"] == h.joint_names[0]
    diss = h.settings["microslip"][0]["dissipated_J_all"]
    diss -= h1.settings["microslip"][0]["dissipated_J_all"]
    a = h.amplitude
    assert np.all(np.diff(a) < 0)
    f = float(np.mean(h.freq_hz[1:]))
    k = 3.0905 * 71e9 * (0.02 * 0.002**3 / 12) / 0.5**3 * (f / h.f_contact_hz) ** 2
    assert 0.5 * k * (a[1] ** 2 - a[4] ** 2) == pytest.approx(diss, rel=0.06)


def test_reference_rigid_option_is_lossless_without_damping(tmp_path):
    from jointnet.sim.penalty import simulate

    model = _small_config1(tmp_path)
    h = simulate(model, cycles=3, n_modes=4, constricted="rigid")
    assert h.settings["microslip"] == []
    assert len(h.settings["friction_not_modelled"]) == 1
    a = h.amplitude
    # no friction, no damping: the implicit rule keeps the peak to 1e-4 in 3 cycles
    assert a[-1] == pytest.approx(a[0], rel=1e-3)
    with pytest.raises(InputError, match="constricted"):
        simulate(model, cycles=1, n_modes=4, constricted="elastic")
