"""Moreau-Jean time stepping (jointnet.sim.moreau) against closed forms and the exact
event-driven integrator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.sim.exact import GapSystem, integrate_exact
from jointnet.sim.moreau import POLYGON_SIDES, run_moreau


def _oscillator(k=1.0, m=1.0, eps=1e-3, e=1.0, c=0.0):
    """A mass on a spring whose displacement is the gap coordinate (one DOF)."""
    return GapSystem(
        np.array([[m]]), np.array([[k]]), np.array([[c]]), np.zeros(1), np.array([[1.0]]),
        [eps], [e], [1.0], [0],
    )  # fmt: skip


def _chain(e=0.3, zeta=0.002):
    """Two gap coordinates and two modal coordinates, coupled (a small Craig-Bampton-like
    system: gaps first, stiff coupling, modal damping on the modes only)."""
    rng = np.random.default_rng(7)
    A = rng.normal(size=(4, 4))
    M = A @ A.T + 4.0 * np.eye(4)
    B = rng.normal(size=(4, 4))
    K = 40.0 * (B @ B.T + 4.0 * np.eye(4))
    C = np.zeros((4, 4))
    C[2, 2] = 2 * zeta * math.sqrt(K[2, 2] / M[2, 2]) * M[2, 2]
    C[3, 3] = 2 * zeta * math.sqrt(K[3, 3] / M[3, 3]) * M[3, 3]
    G = np.eye(4)[:2]
    return GapSystem(M, K, C, np.zeros(4), G, [2e-3, 3e-3], [e, e], [0.3, 0.2, 1.0, 0.5],
                     [0, 1])  # fmt: skip


def test_elastic_wall_period_is_the_truncated_harmonic():
    # x = A sin(t) reaches the wall at t1 = asin(eps/A) and reverses (e = 1): the motion
    # between the walls is periodic with 4 t1. The scheme is first order at impacts (an
    # impact is resolved within the step it falls in): the bounce period is off by at
    # most a step per impact (two a period), and a shorter step shrinks the error (by
    # how much depends on where the impacts fall in their steps: 5x from 4000 to 8000).
    A, eps = 5e-3, 1e-3
    sys = _oscillator(eps=eps, e=1.0)
    t1 = math.asin(eps / A)
    errs = []
    for steps in (4000, 8000):
        h = 2 * math.pi / steps
        run = run_moreau(sys, np.zeros(1), np.array([A]), h=h, cycles=40, max_steps=800_000)
        per = np.diff(run.peak_t[1:])
        err = float(np.max(np.abs(per / (4 * t1) - 1)))
        assert err <= 2 * h / (4 * t1)
        errs.append(err)
        # elastic walls and the midpoint rule: no energy lost but the Delassus matrix's
        # 1e-10 shift (jointnet.sim.moreau._cholesky; about 4e-10 of the kinetic energy an
        # impact, measured 3e-8 of E0 over 80)
        assert run.impact_loss == pytest.approx(0.0, abs=1e-7 * run.energy0)
        assert run.balance_error < 1e-9
    assert errs[1] < errs[0]


def test_restitution_scales_the_rebound():
    # a free mass (no spring) bouncing between two walls: each impact multiplies its speed
    # by e exactly (Newton's law at the velocity level), so after n impacts the kinetic
    # energy is e^(2n) of the start
    e = 0.6
    sys = GapSystem(np.array([[2.0]]), np.array([[0.0]]), np.array([[0.0]]), np.zeros(1),
                    np.array([[1.0]]), [1e-3], [e], [1.0], [0])  # fmt: skip
    v0 = 1.0
    h = 1e-6
    # a flight of 2 mm at speed v takes 2e-3 / v s: three impacts fit in 2e-3 (1 + 1/e + 1/e^2)
    t3 = 1e-3 / v0 + 2e-3 / (v0 * e) + 2e-3 / (v0 * e * e)
    run = run_moreau(sys, np.zeros(1), np.array([v0]), h=h, cycles=1,
                     max_steps=int(t3 / h) + 10)  # fmt: skip
    e_end = 0.5 * 2.0 * (v0 * e**3) ** 2
    # speed e^3 v0 but for the Delassus matrix's 1e-10 shift (jointnet.sim.moreau._cholesky:
    # about 2e-10 of the speed an impact, measured 1.6e-9 of the energy after three)
    assert run.energy_end == pytest.approx(e_end, rel=1e-8)
    assert run.impact_loss == pytest.approx(run.energy0 - e_end, rel=1e-8)


def test_energy_balance_and_peaks_against_the_exact_integrator():
    # the same coupled system with restitution and damping, from the same start: the
    # event-driven integrator resolves every impact exactly; the scheme's peaks agree to
    # its first-order error over the first six cycles (measured 0.25 % of the start at
    # 2000 steps a period of the slowest mode; 1 % checked: later the impact sequences
    # part, as two runs of a chaotic sequence do), and its energy balance closes
    sys = _chain()
    z0 = np.array([2e-3, -3e-3, 4e-3, 1e-3])
    ex = integrate_exact(sys, z0, cycles=6, samples_per_period=0)
    import scipy.linalg

    lam = scipy.linalg.eigh(sys.K, sys.M, eigvals_only=True)
    period = 2 * math.pi / math.sqrt(lam.min())  # the slowest mode's, gaps held
    mj = run_moreau(sys, z0, h=period / 2000, cycles=6, max_steps=2_000_000)
    n = min(ex.peak_w.size, mj.peak_w.size)
    assert n == 7
    scale = abs(float(sys.ref @ z0))
    np.testing.assert_allclose(mj.peak_w[:n], ex.peak_w[:n], rtol=0, atol=1e-2 * scale)
    assert mj.balance_error < 1e-8
    assert mj.impact_loss > 0 and mj.damping_loss > 0


def test_round_hole_walls_hold_the_pin_on_its_circle():
    # a free pin of two translations launched at 20 degrees from the centre of its hole,
    # e = 0: in a box it hits the u1 wall, slides along it and stops in the corner, at
    # sqrt(2) eps; in a round hole (the 16-gon of tangent walls) it hits the wall at
    # 22.5 degrees and slides round the hole (frictionless), never further out than the
    # polygon's vertices, eps / cos(pi / 16) (1.9 % outside the circle)
    eps = 1e-3
    sys = GapSystem(np.eye(2), np.zeros((2, 2)), np.zeros((2, 2)), np.zeros(2), np.eye(2),
                    [eps, eps], [0.0, 0.0], [1.0, 0.0], [0, 0])  # fmt: skip
    ang = math.radians(20.0)
    v0 = np.array([math.cos(ang), math.sin(ang)])
    box = run_moreau(sys, np.zeros(2), v0, h=1e-6, cycles=1, max_steps=40_000)
    # positions to the steps' drift (the walls are enforced on velocities: a step of
    # 1 us at 1 m/s moves 1e-6 m, 1e-3 of eps)
    np.testing.assert_allclose(np.abs(box.z_end), eps, rtol=2e-3)
    assert np.linalg.norm(box.v_end) < 1e-9  # stopped in the corner
    lim = eps / math.cos(math.pi / POLYGON_SIDES)
    for n in (1100, 3000, 6000, 40_000):  # on its way round the hole
        rnd = run_moreau(sys, np.zeros(2), v0, h=1e-6, cycles=1, max_steps=n,
                         radial=[np.array([0, 1])])  # fmt: skip
        r = float(np.linalg.norm(rnd.z_end))
        assert eps * (1 - 2e-3) <= r <= lim * (1 + 2e-3)
        assert rnd.balance_error < 1e-9


def test_bad_inputs_are_refused():
    sys = _oscillator()
    with pytest.raises(InputError, match="h"):
        run_moreau(sys, np.zeros(1), h=0.0, cycles=1, max_steps=10)
    two = GapSystem(np.eye(2), np.eye(2), np.zeros((2, 2)), np.zeros(2),
                    np.array([[1.0, -1.0]]), [1e-3], [0.0], [1.0, 0.0], [0])  # fmt: skip
    with pytest.raises(InputError, match="selection rows"):
        run_moreau(two, np.zeros(2), h=1e-3, cycles=1, max_steps=10)
    pins = GapSystem(np.eye(2), np.eye(2), np.zeros((2, 2)), np.zeros(2), np.eye(2),
                     [1e-3, 2e-3], [0.0, 0.0], [1.0, 0.0], [0, 0])  # fmt: skip
    with pytest.raises(InputError, match="one clearance"):
        run_moreau(pins, np.zeros(2), h=1e-3, cycles=1, max_steps=10, radial=[np.array([0, 1])])
