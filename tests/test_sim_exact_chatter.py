"""Chatter in the exact reference: the Zeno, bracket and grazing rules (jointnet.sim.exact)."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

import jointnet.sim.events as events
from jointnet.sim.exact import GapSystem, integrate_exact


def _riding_pair(e: float, load: float = 5e-3) -> GapSystem:
    """Three unit masses on unit springs to ground, coupled by springs of 100 N/m; the two
    gaps are the relative displacements of neighbours (clearance 10 um), and a load of
    ``load`` N pushes masses 0 and 1 apart, pressing gap 0 on its wall. Started with the
    common motion 1 m from the centre, each gap is a tiny difference of large
    displacements, as a knee of a truss is: the rounding of the modal sums (1e-16 m)
    is not small against the rebounds' flights."""
    K = np.eye(3) + 100.0 * np.array([[1, -1, 0], [-1, 2, -1], [0, -1, 1.0]])
    G = np.array([[1.0, -1.0, 0.0], [0.0, 1.0, -1.0]])
    return GapSystem(np.eye(3), K, np.zeros((3, 3)), np.array([load, -load, 0.0]), G,
                     [1e-5, 1e-5], [e, e], [1.0, 0.0, 0.0], [0, 1])  # fmt: skip


@pytest.mark.parametrize("e", [0.3, 0.5, 0.8])
def test_a_rebound_series_on_a_pressed_gap_ends(e):
    # Before the rules this system stalled: 3000 impacts in 0.09-0.45 s of motion for
    # e = 0.3-0.8 (the series held above the stick velocity by the rounding of the
    # impact location). Now the Zeno rule sums the series in a few impacts (measured 6,
    # 10 and 33 over 10 s).
    sys = _riding_pair(e)
    run = integrate_exact(sys, np.ones(3), np.zeros(3), t_end=10.0, max_events=3000,
                          samples_per_period=0)  # fmt: skip
    assert run.stop_reason == "t_end"
    assert run.n_impacts < 100  # 3x the most measured; the stall is 3000
    assert run.n_collapsed >= 1
    # no damping: T + V + impact loss stays E0 to rounding (measured <= 2e-14)
    assert run.balance_error < 1e-12
    assert 0.0 < run.accumulation_loss <= run.impact_loss


def test_the_zeno_rule_does_not_change_the_motion(monkeypatch):
    # summing the series at 1e-3 of the fastest period against resolving it down to 1e-6
    # of it (more impacts): the gap sticks at most 1e-3 of a period early, which moves
    # the motion after it by a small part of the series' last flights
    for e in (0.3, 0.8):
        sys = _riding_pair(e)
        runs = []
        for frac in (1e-3, 1e-6):
            monkeypatch.setattr(events, "ACCUMULATION_FRACTION", frac)
            runs.append(integrate_exact(sys, np.ones(3), np.zeros(3), t_end=10.0,
                                        max_events=3000))  # fmt: skip
        coarse, fine = runs
        assert fine.stop_reason == coarse.stop_reason == "t_end"
        assert fine.n_impacts > coarse.n_impacts  # measured 11 and 56 against 6 and 33
        m = min(coarse.t.size, fine.t.size)
        np.testing.assert_array_equal(coarse.t[:m], fine.t[:m])  # the same sample times
        # mass 0 (the pressed gap's) sampled over 10 s: within 1e-12 m, 1e-7 of the
        # clearance (measured 4e-15 m: the early sticking moves it by rounding only)
        np.testing.assert_allclose(coarse.w[:m], fine.w[:m], rtol=0, atol=1e-12)
        # the same energy taken, summed or resolved (measured 4e-9 relative)
        assert coarse.impact_loss == pytest.approx(fine.impact_loss, rel=1e-7)


def test_a_summed_series_loses_the_whole_relative_kinetic_energy():
    # a unit mass tied to ground and to a second unit mass, with a load of 1 N that puts
    # its static position 1 m beyond a 1 mm wall, started 1e-9 m from the wall at 1e-4 m/s:
    # its rebounds would end after 2 e v / ((1 - e) a) = 2e-4 s, far below 1e-3 of the
    # fastest period (3.9 ms): one impact, plastic, and held to the end. The rule's share
    # of the loss is e^2 of it (the rebounds after the first).
    e = 0.5
    K = np.array([[2.0, -1.0], [-1.0, 1.0]])
    sys = GapSystem(np.eye(2), K, np.zeros((2, 2)), np.array([1.0, 0.0]),
                    np.array([[1.0, 0.0]]), [1e-3], [e], [1.0, 0.0], [0])  # fmt: skip
    run = integrate_exact(sys, np.array([1e-3 - 1e-9, 0.0]), np.array([1e-4, 0.0]),
                          t_end=5.0, samples_per_period=0)  # fmt: skip
    assert run.n_impacts == 1 and run.n_collapsed == 1
    assert run.intervals[0][-1, 1] == pytest.approx(run.t_end, rel=1e-12)  # held
    # the whole kinetic energy of the gap at the wall, (v0^2 + 2 a d) / 2 with
    # a = 1 m/s^2 (the springs change it by 0.2 % over the 1e-9 m)
    assert run.impact_loss == pytest.approx(0.5 * (1e-8 + 2e-9), rel=5e-3)
    assert run.accumulation_loss == pytest.approx(e**2 * run.impact_loss, rel=1e-9)
    assert run.balance_error < 1e-12


def test_a_gap_met_at_rest_while_its_wall_force_turns_is_held():
    # the gap on its wall at rest, its wall force tensile by 1e-9 N and turning
    # compressive (mass 2 moving towards mass 1): the flight it would start is far
    # shallower than the position tolerance (1e-15 m), so its free state meets the wall
    # at once; the grazing rule holds it there instead of a re-contact every rounding
    # of its position
    eps, delta = 1e-5, 1e-9
    K = np.eye(3) + 100.0 * np.array([[1, -1, 0], [-1, 2, -1], [0, -1, 1.0]])
    z0 = np.array([1.0 + eps / 2, 1.0 - eps / 2, 1.0 - eps / 2])
    r0 = K @ z0
    load = (r0[0] - r0[1]) / 2 - delta  # s mu = ((K z - f)_0 - (K z - f)_1) / 2 = delta
    sys = GapSystem(np.eye(3), K, np.zeros((3, 3)), np.array([load, -load, 0.0]),
                    np.array([[1.0, -1.0, 0.0]]), [eps], [0.0], [1 / 3] * 3, [0])  # fmt: skip
    run = integrate_exact(sys, z0, np.array([0.0, 0.0, -1e-3]), t_end=5.0, max_events=3000,
                          samples_per_period=0)  # fmt: skip
    assert run.stop_reason == "t_end"
    assert run.n_grazing == 1
    # held from the start: the re-contact is at its free state's start (1e-12 s: rounding)
    assert run.intervals[0][0, 0] == pytest.approx(0.0, abs=1e-12)
    assert run.intervals[0][0, 1] > 0.1  # until its wall force turns tensile (0.26 s)
    assert run.n_events < 100  # measured 26
    assert run.balance_error < 1e-12  # the held gap does not move: rounding only
    # the force turning the other way (mass 2 moving away): the gap leaves, no hold
    run = integrate_exact(sys, z0, np.array([0.0, 0.0, 1e-3]), t_end=5.0, max_events=3000,
                          samples_per_period=0)  # fmt: skip
    assert run.n_grazing == 0 and run.intervals[0][0, 0] > 0.1  # first contact at 0.12 s


@pytest.fixture(scope="module")
def mev():
    path = Path(__file__).resolve().parents[1] / "scripts" / "make_exact_validation.py"
    spec = importlib.util.spec_from_file_location("mev_chatter", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _config2(tmp_path, eps: float, e: float, delta_sl: float):
    import dataclasses

    import jointnet
    from jointnet.catalogue import write_structure_files

    files = write_structure_files("paper-config2", tmp_path, force=True, options={"eps": eps})
    model = jointnet.load(files["model"])
    jt = {k: dataclasses.replace(v, params={**v.params, "e": e})
          for k, v in model.joint_types.items()}  # fmt: skip
    an = dataclasses.replace(model.analysis, delta_sl=delta_sl)
    return dataclasses.replace(model, joint_types=jt, analysis=an)


def test_the_pin_that_chattered_decays_to_its_floor(tmp_path, mev):
    # configuration 2, eps 0.5 mm, e = 0, delta_sl = 0.01: the compiled kernel made
    # 5 million impacts and no t10 (with several BLAS threads: the start of the stall
    # is a matter of rounding). Now it reaches the floor in about 1400 impacts; t50
    # 5.41 s as before the rules (the stall began after it), t10 11.06 s against the
    # 11.16 s one BLAS thread gave before (the chaotic sequence: docs/theory.md §4b)
    model = _config2(tmp_path, 0.5e-3, 0.0, 0.01)
    amp = float(model.analysis.amplitude)
    tx, ax, _, n_imp, bal = mev.exact_reference(model, amp, float(model.analysis.amplitude_floor))
    assert n_imp < 20_000  # 14x the measured; the stall is 5e6
    assert ax[-1] <= float(model.analysis.amplitude_floor)  # reached the floor
    assert bal < 1e-12  # measured 5e-15
    # 2 % is two cycles of 0.098 s on 5.4 s: the spread of the chaotic impact sequence
    assert mev._t_frac(tx, ax, 0.5) == pytest.approx(5.41, rel=0.02)
    assert mev._t_frac(tx, ax, 0.1) == pytest.approx(11.1, rel=0.05)  # +-0.5 s: the same


def test_the_python_loop_follows_the_kernel_through_the_chatter(tmp_path):
    # the same rules in both: the same t50 (a cycle, 2 %, of the chaotic sequence)
    from jointnet.sim._gap1 import one_gap_arrays, run_one_gap
    from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY, gap_system
    from jointnet.sim.joint_forces import CONTACT_FREQ_TOL
    from jointnet.sim.setup import _setup

    model = _config2(tmp_path, 0.5e-3, 0.0, 0.01)
    amp = float(model.analysis.amplitude)
    st = _setup(model, 1, amp, None, None, CONTACT_FREQ_TOL, constricted="rigid")
    gs = gap_system(st.cb, st.C, st.jf, st.joint_entries)
    period = 2 * math.pi / st.omega_contact
    eps = float(gs.eps[0])
    p_tol, f_tol = POS_TOL * eps, FORCE_TOL * abs(float(gs.K[0, 0])) * eps
    vst = STICK_VELOCITY * 2 * math.pi / period * eps
    z0 = np.array(st.z0, dtype=float)
    floor = 0.5 * amp
    out = run_one_gap(gs, one_gap_arrays(gs, p_tol, f_tol), z0, cycles=5000, period=period,
                      max_events=100_000, v_stick=vst, p_tol=p_tol, f_tol=f_tol,
                      w_centre=st.w_centre, floor=floor)  # fmt: skip
    run = integrate_exact(gs, z0, w_centre=st.w_centre, cycles=5000, peak_floor=floor,
                          max_events=100_000, samples_per_period=0, period_hint=period,
                          v_stick=vst)  # fmt: skip
    assert out[8] == 4 and run.stop_reason == "peak_floor"
    assert float(out[0][-1]) == pytest.approx(float(run.peak_t[-1]), rel=0.02)
