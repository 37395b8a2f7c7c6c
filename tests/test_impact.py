"""The impact law measured on a joint's own sides (jointnet.impact)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.errors import InputError
from jointnet.impact.law import (
    WORKERS_ENV,
    DropCache,
    blend_drops,
    levels_for,
    measure_workers,
    structure_drops,
)
from jointnet.impact.measure import (
    RHO_MAX,
    ImpactDrop,
    gap_signature,
    measure_drop,
    release_state,
)
from jointnet.impact.sides import JointGap, joint_gap
from jointnet.sim._gap1 import one_gap_arrays, run_one_gap
from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY, GapSystem, integrate_exact
from jointnet.sim.reduced import craig_bampton, modal_damping


@pytest.fixture(scope="module")
def config2(tmp_path_factory):
    files = write_structure_files("paper-config2", tmp_path_factory.mktemp("c2"))
    return jointnet.load(files["model"])


@pytest.fixture(scope="module")
def pin_gap(config2):
    cb = craig_bampton(config2)
    C = modal_damping(cb, config2.analysis.delta_sl)
    return joint_gap(cb, C, np.array([0]), np.array([1.0]), 0, 0.0)


def test_drop_table_interpolates_and_is_zero_below_contact():
    d = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.3]), 1e-3)
    # linear in rho between levels (m per cycle), constant above, 0 at or below eps_ref
    assert d(5e-3) == pytest.approx(1e-3 * (0.1 + 0.2 * (5 - 1.5) / 8.5), rel=1e-14)
    assert d(50e-3) == pytest.approx(0.3e-3, rel=1e-14)
    assert d(1e-3) == 0.0 and d(0.5e-3) == 0.0
    # the dimensionless table scales with the contact point (scale invariance)
    assert d.scaled(2e-3)(10e-3) == pytest.approx(2 * d(5e-3), rel=1e-14)


def test_drop_table_refuses_bad_levels():
    with pytest.raises(InputError, match="ascending"):
        ImpactDrop(np.array([2.0, 1.5]), np.array([0.1, 0.1]), 1e-3)
    with pytest.raises(InputError, match=">= 0"):
        ImpactDrop(np.array([1.5]), np.array([-0.1]), 1e-3)


def test_levels_cover_the_start_on_a_shared_grid():
    assert levels_for(1.2) == [1.5]
    lv = levels_for(20.0)
    # a factor sqrt(3) apart up to LEVEL_DENSE_TO, the coarse levels exactly 1.5 * 3^k
    # (no arithmetic drift: the coarse grid's measurements are shared with old caches)
    assert lv[0::2][:3] == [1.5, 4.5, 13.5] and lv[-1] >= 20.0
    np.testing.assert_allclose(np.diff(np.log(lv[:5])), 0.5 * np.log(3.0), rtol=1e-12)
    hi = levels_for(1e4)
    assert hi[hi.index(40.5) + 1 :][:3] == [121.5, 364.5, 1093.5]
    # joints of one signature with nearby starts share the top level (1.25 grid)
    assert levels_for(19.0)[-1] == levels_for(20.0)[-1]
    # capped: above RHO_MAX the table is held (exact: a constant, no arithmetic)
    assert levels_for(1e6)[-1] == RHO_MAX


def test_runs_per_level_and_their_release_peaks():
    from jointnet.impact.law import runs_per_level
    from jointnet.impact.measure import release_levels

    assert [runs_per_level(n) for n in (1, 2, 3, 100)] == [2, 1, 1, 1]
    # symmetric about the level, so the runs' mean peak is the level (rounding only)
    r = release_levels(13.5, 2)
    assert r.size == 2 and r.mean() == pytest.approx(13.5, rel=1e-15)
    np.testing.assert_allclose(r, [13.23, 13.77], rtol=1e-14)


def test_two_runs_average_the_single_runs(pin_gap, config2):
    # a level measured by two releases is the mean of the two releases measured alone
    from jointnet.impact.measure import measure_levels, release_levels

    lv = np.array([13.5])
    dsl = config2.analysis.delta_sl
    (two,) = measure_levels(pin_gap, 1e-3, lv, dsl, 1 / 10.2, runs=2)
    ones = measure_levels(pin_gap, 1e-3, release_levels(13.5, 2), dsl, 1 / 10.2)
    assert all(p.measured for p in ones) and two.measured
    # the same runs averaged: equal to rounding (a few ulps of the peaks)
    assert two.drop == pytest.approx(np.mean([p.drop for p in ones]), rel=1e-12)
    assert two.rho == pytest.approx(np.mean([p.rho for p in ones]), rel=1e-12)
    assert two.n_impacts == sum(p.n_impacts for p in ones)


def test_signature_ignores_the_sign_of_the_gap_coordinate(pin_gap):
    s = pin_gap.system
    F = np.ones(s.n)
    F[0] = -1.0
    flipped = GapSystem(
        F[:, None] * s.M * F[None, :], F[:, None] * s.K * F[None, :],
        F[:, None] * s.C * F[None, :], s.f * F, s.G * F[None, :], s.eps, s.restitution,
        s.ref * F, s.group,
    )  # fmt: skip
    assert gap_signature(JointGap(flipped, 0, pin_gap.eps)) == gap_signature(pin_gap)
    other = dataclasses.replace(pin_gap, mode_index=1)
    assert gap_signature(other) != gap_signature(pin_gap)


@pytest.mark.parametrize("e", [0.0, 0.3])
def test_compiled_kernel_follows_the_python_event_loop(pin_gap, e):
    # the same states, grid and rules: the peaks agree until the chaotic impact sequence
    # amplifies the recurrence's rounding (measured 1e-4 relative after six cycles)
    jg = dataclasses.replace(pin_gap, system=dataclasses.replace(pin_gap.system))
    s = GapSystem(jg.system.M, jg.system.K, jg.system.C, jg.system.f, jg.system.G,
                  jg.system.eps, [e], jg.system.ref, jg.system.group)  # fmt: skip
    jg = JointGap(s, 0, jg.eps)
    period = 1 / 10.2
    eps = float(s.eps[0])
    p_tol, f_tol = POS_TOL * eps, FORCE_TOL * float(s.K[0, 0]) * eps
    vst = STICK_VELOCITY * 2 * math.pi / period * eps
    z0 = release_state(jg, 4.5e-3)
    run = integrate_exact(s, z0, cycles=3, period_hint=period, samples_per_period=0, v_stick=vst)
    out = run_one_gap(s, one_gap_arrays(s, p_tol, f_tol), z0, cycles=3, period=period,
                      max_events=100_000, v_stick=vst, p_tol=p_tol, f_tol=f_tol)  # fmt: skip
    np.testing.assert_allclose(out[1], run.peak_w, rtol=1e-3)
    balance = abs(out[6] - (out[7] + out[4] + out[5])) / out[6]
    assert balance < 1e-10  # projections onto the walls: rounding only (measured 1e-14)


def test_measured_drop_on_the_paper_pin(pin_gap, config2):
    # configuration 2's pin: a drop of 0.05-0.3 eps per cycle over rho 3-20 (the exact
    # whole-beam solution gives about 0.19 on average, docs/theory.md R5); Eq. (28) with
    # the paper's constants gives 0.86
    d = measure_drop(pin_gap, 1e-3, np.array([4.5, 13.5]), config2.analysis.delta_sl, 1 / 10.2)
    assert d.rho.size == 2
    assert np.all((d.drop > 0.05) & (d.drop < 0.3))
    assert d.balance_error < 1e-9


def test_prediction_meets_the_exact_reference_on_configuration_2(config2):
    # docs/validation-exact.md: +13 % against the exact reference; over OpenBLAS's
    # Haswell, Prescott and Sandybridge kernels with one thread +11 to +20 % (t50
    # 3.51-3.80 s against 3.16 s), +32 % with Prescott and two threads (4.18 s, CI's
    # second run): the averaged impact sequence is chaotic and the kernel's rounding
    # changes it (docs/theory.md §4b). The bound is that measured spread with a margin,
    # not the 15 %; Eq. (28) is -69 % here.
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scripts" / "make_exact_validation.py"
    spec = importlib.util.spec_from_file_location("mev", path)
    mev = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mev)
    amp = float(config2.analysis.amplitude)
    tx, ax, _, _, bal = mev.exact_reference(config2, amp, float(config2.analysis.amplitude_floor))
    d = jointnet.predict_decay(config2, 1)
    tp = np.r_[0.0, d.t_s]
    ap = np.r_[d.peak0, d.peak_m]
    t50_exact = mev._t_frac(tx, ax, 0.5)
    t50_pred = mev._t_frac(tp, ap, 0.5)
    assert bal < 1e-9
    assert abs(t50_pred - t50_exact) / t50_exact < 0.45


def test_the_example_script_runs(tmp_path):
    # examples/impact_measured.py on a coarse beam and a few cycles: every law reports
    # finite numbers, and the measured law decays more slowly than Eq. (28) (docs/
    # validation-exact.md: Eq. (28) is 4-10x too lossy on this beam)
    import runpy
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "impact_measured.py"
    mod = runpy.run_path(str(path))
    res = mod["main"](tmp_path / "out", elements=20, cycles=30)
    assert (tmp_path / "out" / "results.json").is_file()
    assert res["exact"]["cycles"] == 30 and res["exact"]["balance_error"] < 1e-9
    # 30 cycles: Eq. (28) reaches 50 % within them, the measured law does not
    assert np.isfinite(res["paper"]["t50_s"])
    assert not np.isfinite(res["auto"]["t50_s"]) or res["auto"]["t50_s"] > res["paper"]["t50_s"]
    # the measured law also steps with the pin's measured period (the paper's law with the
    # force law's): a different first frequency, within the few percent the two differ by
    # on configuration 2 (0.5 % at the 20 mm start, docs/theory.md §4b)
    f_a, f_p = res["auto"]["f1_hz"], res["paper"]["f1_hz"]
    assert f_a != f_p and abs(f_a / f_p - 1) < 0.05


@pytest.fixture(scope="module")
def mast2(tmp_path_factory):
    files = write_structure_files(
        "mast", tmp_path_factory.mktemp("m2"), options={"bays": 2, "elements_per_member": 1}
    )
    model = jointnet.load(files["model"])
    from jointnet.reduction import joint_modes

    return model, joint_modes(model, 1)


def test_measurement_threads_do_not_change_the_tables(mast2):
    # looped joints of the 2-bay mast, each its own signature: measured on 1 and 2 threads
    model, jm = mast2
    joints = [p for p in range(len(jm.joints)) if np.isfinite(jm.eps_ref[p])][:4]
    e = [0.2] * len(joints)
    one = structure_drops(model, jm, 2e-3, joints, e, workers=1)
    c = DropCache()
    two = structure_drops(model, jm, 2e-3, joints, e, workers=2, cache=c)
    assert c.n_simulated + c.n_reused == len(joints)
    for p in joints:
        # the same arithmetic in another thread (independent jobs): equal to rounding
        np.testing.assert_allclose(two[p].rho, one[p].rho, rtol=1e-12)
        np.testing.assert_allclose(two[p].drop, one[p].drop, rtol=1e-12)
    # a second call with the cache simulates nothing
    again = structure_drops(model, jm, 2e-3, joints, e, workers=2, cache=c)
    assert c.n_simulated + c.n_reused == 2 * len(joints)
    assert c.n_reused >= len(joints)
    for p in joints:
        np.testing.assert_allclose(again[p].drop, two[p].drop, rtol=1e-12)


def test_measure_workers_rules(monkeypatch):
    assert measure_workers(8, 3) == 3 and measure_workers(1, 5) == 1
    monkeypatch.setenv(WORKERS_ENV, "2")
    assert measure_workers(None, 10) == 2
    monkeypatch.setenv(WORKERS_ENV, "two")
    with pytest.raises(InputError, match=WORKERS_ENV):
        measure_workers(None, 10)
    monkeypatch.delenv(WORKERS_ENV)
    assert measure_workers(None, 1) == 1


def test_blend_drops_between_grid_tables():
    a = ImpactDrop(np.array([1.5, 4.5, 13.5]), np.array([0.02, 0.1, 0.15]), 2e-4)
    b = ImpactDrop(np.array([1.2, 4.0, 13.5]), np.array([0.03, 0.12, 0.17]), 2e-4)
    g = np.array([0.0, 0.3])
    # at the grid values: the grid tables (evaluated on the union of their rho)
    for w, t in ((0.0, a), (0.3, b), (-1.0, a), (2.0, b)):
        x = blend_drops([a, b], g, w)
        np.testing.assert_allclose(
            x(np.array([4e-4, 1e-3, 3e-3])), t(np.array([4e-4, 1e-3, 3e-3])), rtol=1e-12
        )
    # half way: the mean of the two at every rho (linear blend; rounding)
    m = blend_drops([a, b], g, 0.15)
    w = np.array([5e-4, 9e-4, 2e-3, 2.6e-3])
    np.testing.assert_allclose(m(w), 0.5 * (a(w) + b(w)), rtol=1e-12)
    assert blend_drops([a], np.array([0.2]), 0.9) is a


def test_energy_drop_reads_the_dissipation_as_the_modes_energy():
    from jointnet.impact.measure import energy_drop

    # 19 % of the mean energy per cycle is 10 % of the peak (E ~ W^2): exact to rounding
    assert energy_drop(2.0, 0.19 * 3, 3, 1.2, 0.8) == pytest.approx(0.2, rel=1e-12)
    assert energy_drop(1.0, 0.0, 5, 1.0, 1.0) == 0.0
    assert energy_drop(1.0, 5.0, 1, 1.0, 1.0) == 1.0  # all of it: the whole peak
    assert math.isnan(energy_drop(1.0, 0.1, 0, 1.0, 1.0))
    assert math.isnan(energy_drop(1.0, 0.1, 3, -1.0, 0.5))


def _fake_runs(monkeypatch, peaks, impact_loss):
    """measure._release_run returning fixed peaks (m) and energies (J)."""
    import jointnet.impact.measure as meas

    def fake(jg, z0, cycles, period_s, v_stick, p_tol, f_tol, arrays):
        w = np.asarray(peaks, dtype=float)
        return meas._Run(np.arange(w.size) * period_s, w, 7, 0.0, impact_loss, 1.0, 0.9)

    monkeypatch.setattr(meas, "_release_run", fake)


def test_a_level_whose_peaks_beat_reads_the_impacts_energy(monkeypatch, pin_gap):
    # the antenna's hinges: the release also rings a close mode, the peaks beat and their
    # secant is negative though the impacts dissipate energy (jointnet.impact.measure)
    from jointnet.impact.measure import energy_drop, measure_levels

    beat = [4.5, 3.24, 2.97, 4.51, 2.96, 3.10, 4.35, 2.45, 3.09, 3.94, 2.36, 2.79, 3.91]
    peaks = np.array(beat) * 1e-3
    _fake_runs(monkeypatch, peaks, 0.06)
    (lv,) = measure_levels(pin_gap, 1e-3, np.array([4.5]), 0.0, 0.1)
    mean_a = float(np.mean(peaks[1:-1]))
    assert lv.by_energy and lv.measured
    assert lv.drop * 1e-3 == pytest.approx(energy_drop(mean_a, 0.06, 12, 1.0, 0.9), rel=1e-12)
    assert lv.rho == pytest.approx(mean_a / 1e-3, rel=1e-12)
    # falling peaks keep the peaks' reading (the secant), whatever the energy says
    fall = np.linspace(4.5, 3.3, 13) * 1e-3
    _fake_runs(monkeypatch, fall, 0.06)
    (lv,) = measure_levels(pin_gap, 1e-3, np.array([4.5]), 0.0, 0.1)
    assert not lv.by_energy
    assert lv.drop * 1e-3 == pytest.approx(0.1e-3, rel=1e-9)  # 1.2 mm over 12 cycles
    # no dissipation and no fall: the level says nothing, as before
    _fake_runs(monkeypatch, peaks, 0.0)
    (lv,) = measure_levels(pin_gap, 1e-3, np.array([4.5]), 0.0, 0.1)
    assert not lv.measured


def test_no_energy_reading_under_a_constant_load(monkeypatch, pin_gap):
    # with gravity the energy is not about the unloaded state: a beating level says nothing
    from jointnet.impact.measure import measure_levels

    beat = np.array([4.5, 3.24, 2.97, 4.51, 2.96, 3.10, 4.35, 2.45, 3.09, 3.94]) * 1e-3
    _fake_runs(monkeypatch, beat, 0.06)
    s = pin_gap.system
    loaded = dataclasses.replace(pin_gap, system=dataclasses.replace(s, f=np.full(s.n, 1e-3)))
    (lv,) = measure_levels(loaded, 1e-3, np.array([4.5]), 0.0, 0.1)
    assert not lv.measured and not lv.by_energy
