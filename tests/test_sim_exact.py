"""The exact event-driven reference (jointnet.sim.exact) against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.sim.exact import GapSystem, integrate_exact


def _oscillator(k=1.0, m=1.0, eps=1e-3, e=1.0, c=0.0):
    """A mass on a spring whose displacement is the gap coordinate (one DOF)."""
    return GapSystem(
        np.array([[m]]), np.array([[k]]), np.array([[c]]), np.zeros(1), np.array([[1.0]]),
        [eps], [e], [1.0], [0],
    )  # fmt: skip


def _two_mass(e=0.0, c=0.0):
    """Two masses on springs to ground; the gap is their relative displacement."""
    M = np.diag([1.0, 2.0])
    K = np.diag([4.0, 9.0])
    C = c * K
    G = np.array([[1.0, -1.0]])
    return GapSystem(M, K, C, np.zeros(2), G, [1e-3], [e], [1.0, 0.0], [0])


def test_elastic_wall_period_is_the_truncated_harmonic():
    # x = A sin(w t) reaches the wall at t1 = asin(eps/A)/w and reverses (e = 1): the
    # motion between the walls is periodic with 4 t1, and no energy is lost.
    A, eps = 5e-3, 1e-3
    sys = _oscillator(eps=eps, e=1.0)
    run = integrate_exact(sys, np.zeros(1), np.array([A]), t_end=20.0, samples_per_period=0)
    # events: 2 impacts a period (4 t1) over 20 s
    t1 = math.asin(eps / A)
    n_expected = 20.0 / (4 * t1) * 2
    # one impact either way: the count of a window that does not end on an impact
    assert abs(run.n_impacts - n_expected) <= 1.0
    # elastic impacts and an exact linear flight: energy kept to rounding (1e-12 of
    # E0 is some thousand ulps over ~10^4 impacts and projections)
    assert run.impact_loss == pytest.approx(0.0, abs=1e-12 * run.energy0)
    assert run.balance_error < 1e-10


def test_restitution_scales_the_gap_velocity():
    # Newton's law with the mass matrix: after one impact the relative velocity of
    # the two masses is -e times what it was; the loss is (1 - e^2) of the relative
    # kinetic energy m_red v^2 / 2 with m_red = m1 m2 / (m1 + m2).
    e = 0.4
    sys = _two_mass(e=e)
    v0 = np.array([1.0, -0.5])  # closing at 1.5 m/s from the centre
    run = integrate_exact(sys, np.zeros(2), v0, t_end=1e-3 / 1.5 * 1.01, samples_per_period=0)
    assert run.n_impacts == 1
    # the flight to the wall is 0.67 ms: the springs change the speed by < 1e-5
    m_red = 1.0 * 2.0 / 3.0
    v_rel = 1.5
    expected = 0.5 * m_red * v_rel**2 * (1 - e**2)
    assert run.impact_loss == pytest.approx(expected, rel=1e-4)  # the spring work in flight
    gv = float(sys.G[0] @ run.v_end)
    assert gv == pytest.approx(-e * v_rel, rel=1e-4)  # the same spring work


def test_plastic_impact_sticks_while_the_structure_presses_on_the_wall():
    # e = 0 and a constant load that presses the gap on its wall (its static position
    # is beyond it): one impact, then the gap stays held to the end
    base = _two_mass(e=0.0)
    sys = GapSystem(base.M, base.K, base.C, np.array([0.02, 0.0]), base.G, base.eps,
                    base.restitution, base.ref, base.group)  # fmt: skip
    run = integrate_exact(sys, np.zeros(2), t_end=3.0, samples_per_period=0)
    assert run.n_impacts == 1
    iv = run.intervals[0]
    assert iv.shape == (1, 2)
    assert iv[0, 1] == pytest.approx(run.t_end, rel=1e-12)  # held until the end
    assert float(sys.G[0] @ run.z_end) == pytest.approx(1e-3, rel=1e-9)  # on the wall


def test_plastic_impact_releases_when_the_wall_would_pull():
    # two masses whose springs pull them apart after closing: after a plastic impact
    # the wall would have to pull, so the gap leaves it at once (no sticking contact)
    sys = _two_mass(e=0.0)
    run = integrate_exact(sys, np.zeros(2), np.array([1.0, -0.5]), t_end=3.0,
                          samples_per_period=0)  # fmt: skip
    assert run.n_impacts >= 1
    assert np.all(run.intervals[0][:, 1] - run.intervals[0][:, 0] < 1e-12)
    assert run.balance_error < 1e-9  # projections onto the wall: rounding only


def test_energy_balance_with_damping():
    # damping loss is the energy drop of each state; the impact loss is counted apart;
    # the sum closes to rounding
    sys = _two_mass(e=0.3, c=0.01)
    run = integrate_exact(sys, np.zeros(2), np.array([1.0, -0.5]), t_end=10.0,
                          samples_per_period=0)  # fmt: skip
    assert run.damping_loss > 0 and run.impact_loss > 0
    assert run.balance_error < 1e-9


def test_peaks_of_a_linear_oscillator():
    # no contact (the clearance is never reached): the peaks are the release amplitude
    # and the period is 2 pi sqrt(m/k), to the root finder's accuracy (1e-10 relative)
    sys = _oscillator(k=4.0, eps=1.0)
    run = integrate_exact(sys, np.array([0.5]), cycles=5, samples_per_period=0)
    np.testing.assert_allclose(run.peak_w, 0.5, rtol=1e-12)
    np.testing.assert_allclose(np.diff(run.peak_t[1:]), math.pi, rtol=1e-10)


def test_a_mechanism_state_is_refused():
    sys = GapSystem(np.eye(1), np.zeros((1, 1)), np.zeros((1, 1)), np.zeros(1),
                    np.eye(1), [1e-3], [0.0], [1.0], [0])  # fmt: skip
    with pytest.raises(InputError, match="mechanism"):
        integrate_exact(sys, np.zeros(1), np.ones(1), t_end=1.0)


def test_bad_gap_systems_are_refused():
    with pytest.raises(InputError, match="clearance"):
        GapSystem(np.eye(1), np.eye(1), np.zeros((1, 1)), np.zeros(1), np.eye(1), [0.0],
                  [0.0], [1.0], [0])  # fmt: skip
    with pytest.raises(InputError, match="restitution"):
        GapSystem(np.eye(1), np.eye(1), np.zeros((1, 1)), np.zeros(1), np.eye(1), [1e-3],
                  [1.5], [1.0], [0])  # fmt: skip


def test_simulate_exact_on_the_paper_configuration_2(tmp_path):
    # the model-level exact reference: the same Craig-Bampton model and start as the
    # penalty reference, a TimeHistory with its cycles, contacts and energy balance
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.sim.exact import simulate_exact

    files = write_structure_files("paper-config2", tmp_path, options={"elements": 20})
    model = jointnet.load(files["model"])
    h = simulate_exact(model, cycles=3, n_modes=6)
    assert h.n_cycles == 3 and h.stop_reason == "cycles"
    assert h.settings["method"] == "exact" and h.settings["n_impacts"] > 0
    assert h.settings["balance_error"] < 1e-9  # projections onto the walls: rounding only
    # the pin impacts from the start and the peaks fall (impact and structural damping)
    assert h.contact_intervals[0].shape[0] >= 1
    assert np.all(np.diff(h.peak_w) < 0)
    # about 10 Hz (the paper's 10.2 Hz in contact, lower while floating): 5 % bounds
    # the 20-element mesh's and the floating part's share
    assert 9.0 < float(np.median(h.freq_hz)) < 10.5
