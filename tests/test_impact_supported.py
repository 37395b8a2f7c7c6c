"""A joint with a side held by a support: its floating state is a mechanism.

The measured impact law (jointnet.impact) simulates such a joint's gap system with the
floating state regularised by a weak spring (jointnet.impact.sides, FLOATING_SPRING).
Checked here against the closed-form motion of a bar on a hinge with clearance between
two stops (an unregularised, independent solution), and on the paper's configuration 1,
whose root hinge is now measured (docs/theory.md §4b).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

from jointnet.impact.sides import FLOATING_SPRING, floating_spring
from jointnet.sim._gap1 import HAVE_NUMBA, one_gap_arrays, run_one_gap
from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY, GapSystem

# the bar: rotation r about its hinge (inertia J), a flexible coordinate eta (mass m,
# stiffness k) coupled to it by inertia c; gap |r| <= EPS; Newton restitution E_REST
J, MASS, COUP, STIFF, EPS, E_REST = 1.0, 1.0, 0.5, 100.0, 0.01, 0.6
M = np.array([[J, COUP], [COUP, MASS]])
REF = np.array([1.0, 1.0])  # the reference w = r + eta
W1 = math.sqrt(J * STIFF / (J * MASS - COUP**2))  # floating state's elastic mode (rad/s)
WH = math.sqrt(STIFF / MASS)  # held state's (r fixed)
U1 = np.array([-COUP, J])  # its shape (M-orthogonal to the rigid turn (1, 0))


def _free(z0, v0, t):
    """Closed-form floating state: the rigid turn (1, 0) at constant rate plus the
    elastic mode U1 (no stiffness on r at all)."""
    A = np.column_stack(([1.0, 0.0], U1))
    a, p = np.linalg.solve(A, z0)
    b, q = np.linalg.solve(A, v0)
    q = q / W1
    t = np.asarray(t, dtype=float)[..., None]
    z = (a + b * t) * np.array([1.0, 0.0]) + (p * np.cos(W1 * t) + q * np.sin(W1 * t)) * U1
    v = b * np.array([1.0, 0.0]) + W1 * (-p * np.sin(W1 * t) + q * np.cos(W1 * t)) * U1
    return z, v


def _held(z0, v0, t):
    """Closed-form held state: r on its wall, eta oscillating at WH."""
    t = np.asarray(t, dtype=float)[..., None]
    eta = z0[1] * np.cos(WH * t) + v0[1] / WH * np.sin(WH * t)
    deta = -z0[1] * WH * np.sin(WH * t) + v0[1] * np.cos(WH * t)
    z = np.concatenate((np.broadcast_to(z0[0], eta.shape), eta), axis=-1)
    v = np.concatenate((np.zeros_like(deta), deta), axis=-1)
    return z, v


def _closed_form_peaks(z0, t_end, dt=2e-6):
    """Peaks of w between up-crossings of 0 (as the kernel records them), from the
    event-driven closed-form solution: held states release when the wall force
    ``-c eta''`` turns tensile, free flights end on a wall with Newton restitution."""
    minv = np.linalg.inv(M)[:, 0]
    z, v, held, t0 = np.array(z0, float), np.zeros(2), 1, 0.0
    ts, ws = [], []
    while t0 < t_end:
        grid = np.arange(0.0, 20.0, 1e-3)
        s = float(np.sign(z[0]))
        if held:

            def g(tau, z=z, v=v, s=s):
                return s * COUP * _held(z, v, tau)[0][..., 1]  # >= 0 while pressing
        else:

            def g(tau, z=z, v=v):
                return EPS - np.abs(_free(z, v, tau)[0][..., 0])
        vals = g(grid)
        k = int(np.argmax(vals[1:] < 0))  # vals[0] is 0 on the wall: from the first step
        assert vals[k + 1] < 0 < vals[k], "no event in 20 s, or one within 1 ms"
        tau = scipy.optimize.brentq(g, grid[k], grid[k + 1], xtol=1e-15)
        fine = np.arange(0.0, tau, dt)
        zf = (_held if held else _free)(z, v, fine)[0]
        ts.append(t0 + fine)
        ws.append(zf @ REF)
        z, v = (_held if held else _free)(z, v, tau)
        t0 += tau
        if held:
            held = 0
        else:
            z[0] = math.copysign(EPS, z[0])
            v = v - (1.0 + E_REST) * v[0] * minv / minv[0]
    w = np.concatenate(ws)
    up = np.nonzero((w[:-1] < 0) & (w[1:] >= 0))[0]
    return np.array([w[a:b].max() for a, b in zip(up[:-1], up[1:], strict=True)])


def _bar_system(beta: float) -> GapSystem:
    K = np.diag([0.0, STIFF])
    K[0, 0] = (beta * WH) ** 2 * J  # floating_spring's rule with FLOATING_SPRING = beta
    return GapSystem(
        M=M, K=K, C=np.zeros((2, 2)), f=np.zeros(2), G=np.array([[1.0, 0.0]]),
        eps=np.array([EPS]), restitution=np.array([E_REST]), ref=REF, group=np.zeros(1, int),
    )  # fmt: skip


def test_floating_spring_rule_matches_the_bar():
    K = np.diag([0.0, STIFF])
    assert floating_spring(M, K, 0) == pytest.approx((FLOATING_SPRING * WH) ** 2 * J, rel=1e-12)


@pytest.mark.skipif(not HAVE_NUMBA, reason="the compiled kernel needs numba")
def test_regularised_bar_matches_closed_form():
    """The kernel on the regularised bar against the unregularised closed form: the
    first two cycles' peaks (three impacts, two releases) agree within 5e-4 of the
    clearance (the regulariser changes a flight by about (beta omega t)^2 / 2 ~ 1e-4 of
    it, measured 1.3e-4 and 1.8e-4; the closed form's sampling adds dt^2 w''/8 ~ 1e-9).
    Later cycles are not compared: the impact sequence is chaotic and amplifies any
    difference (the third and fourth peaks differ by 2e-3 of the clearance, the fifth
    by 3e-2). The energy balance closes to 1e-9 (rounding of the events)."""
    sys = _bar_system(FLOATING_SPRING)
    p_tol, f_tol = POS_TOL * EPS, FORCE_TOL * STIFF * EPS
    arrays = one_gap_arrays(sys, p_tol, f_tol)
    period = 2 * math.pi / WH
    z0 = np.array([EPS, 0.02])  # held on +eps with eta pressing it there
    out = run_one_gap(
        sys, arrays, z0, cycles=6, period=period, max_events=10000,
        v_stick=STICK_VELOCITY * WH * EPS, p_tol=p_tol, f_tol=f_tol,
    )  # fmt: skip
    peaks_w, n_imp, imp, damp, e0, e1 = out[1], out[2], out[4], out[5], out[6], out[7]
    ref = _closed_form_peaks(z0, float(out[0][-1]) + period)
    got = np.asarray(peaks_w)[1:]
    n = 2
    assert got.size >= n and ref.size >= n and n_imp >= 3
    np.testing.assert_allclose(got[:n], ref[:n], rtol=0, atol=5e-4 * EPS)
    assert abs(e0 - (e1 + imp + damp)) <= 1e-9 * abs(e0)
    assert imp > 0  # restitution 0.6: the impacts dissipate


def _first_peaks_error(beta: float) -> np.ndarray:
    sys = _bar_system(beta)
    p_tol, f_tol = POS_TOL * EPS, FORCE_TOL * STIFF * EPS
    z0 = np.array([EPS, 0.02])
    out = run_one_gap(
        sys, one_gap_arrays(sys, p_tol, f_tol), z0, cycles=3, period=2 * math.pi / WH,
        max_events=10000, v_stick=STICK_VELOCITY * WH * EPS, p_tol=p_tol, f_tol=f_tol,
    )  # fmt: skip
    ref = _closed_form_peaks(z0, float(out[0][-1]) + 1.0)
    return (np.asarray(out[1])[1:3] - ref[:2]) / EPS


@pytest.mark.skipif(not HAVE_NUMBA, reason="the compiled kernel needs numba")
def test_regulariser_error_vanishes_as_beta_squared():
    """The regularised kernel converges to the unregularised closed form as beta^2 (the
    spring's work over a flight): beta 1e-2 -> 3e-3 divides the first two peaks' error
    by (10/3)^2 = 11.1 (measured 11.1; within 20 %, the closed form's own sampling
    error being 1e-5 of the smaller one)."""
    e_hi, e_lo = _first_peaks_error(1e-2), _first_peaks_error(3e-3)
    assert np.all(np.abs(e_hi) > 0)
    ratio = np.abs(e_hi) / np.abs(e_lo)
    np.testing.assert_allclose(ratio, (1e-2 / 3e-3) ** 2, rtol=0.2)


def test_configuration_1_root_is_measured_with_its_energy_balance_closed(tmp_path):
    """Configuration 1's root hinge (its pinned side on the support, the beam turning
    freely about it when released) gets a measured drop table with the default law and
    none with the paper's (Sec. III: impact negligible). The table's runs close their
    energy balance to 1e-9 (measured 1.5e-15: the regularising spring's energy is in
    the balance); its gap system's floating state is the regularised rigid turn."""
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.from_model import decay_input
    from jointnet.impact.law import _mode_index
    from jointnet.impact.sides import joint_gap, opening_direction
    from jointnet.reduction import joint_modes
    from jointnet.sim.reduced import craig_bampton, modal_damping

    files = write_structure_files(
        "paper-config1-small-clearance", str(tmp_path), options={"elements": 20}
    )
    model = jointnet.load(files["model"])
    jm = joint_modes(model, 1)
    assert np.isinf(jm.m_b[0]) or np.isinf(jm.m_a[0])  # a side on the support
    inp = decay_input(model, jm, 1)
    drop = inp.joints[0].impact_drop
    assert drop is not None and drop.rho.size >= 2
    assert float(drop.drop.max()) > 0
    assert drop.balance_error <= 1e-9
    assert decay_input(model, jm, 1, impact_law="paper").joints[0].impact_drop is None
    # the gap coordinate's floating stiffness is the regulariser's (the FE model's own
    # is rounding: the rigid turn about the root)
    cb = craig_bampton(jm.system)
    ent, d = opening_direction(jm, 0)
    jg = joint_gap(cb, modal_damping(cb, 0.01), ent, d, _mode_index(cb, jm), 0.0)
    k_reg = floating_spring(jg.system.M, jg.system.K, jg.mode_index)
    assert jg.system.K[0, 0] == pytest.approx(k_reg, rel=1e-9)


def test_the_example_script_runs(tmp_path):
    """examples/supported_side.py on a coarse beam: the paper law has no table, the
    measured one has a positive one, keeps the projected period and decays sooner."""
    import json
    import runpy
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "supported_side.py"
    res = runpy.run_path(str(path))["main"](tmp_path / "out", elements=20)
    assert json.loads((tmp_path / "out" / "results.json").read_text())["auto"]["cycles"] > 0
    assert res["paper"]["table_rho"] is None
    assert max(res["auto"]["table_drop_over_eps_ref"]) > 0
    assert res["auto"]["period_source"] == res["paper"]["period_source"] == "projected"
    assert res["auto"]["t50_s"] < res["paper"]["t50_s"]
