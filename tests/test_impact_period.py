"""The period measured in a joint's exact gap system (jointnet.impact.measure), and its use
by the stepper where the joint is the mode's only clearance (jointnet.decay.inputs)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from jointnet.decay.cycle_stepper import step_decay
from jointnet.decay.force_law import force_law, period
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput
from jointnet.errors import InputError
from jointnet.impact.law import mix_drops
from jointnet.impact.measure import ImpactDrop, drop_table, measure_levels
from jointnet.impact.sides import JointGap
from jointnet.sim.exact import GapSystem

#: The bilinear oscillator: a mass M on a spring K0, striking a stop of stiffness KS at
#: +-EPS. The stop is a mass MY << M on its spring, so that the contact is a rigid gap
#: of the exact integrator; the motion is then the bilinear one up to O(MY / M).
M, K0, KS, MY, EPS = 1.0, 1000.0, 3000.0, 1e-5, 1e-3


def bilinear_gap() -> JointGap:
    """The oscillator as a one-gap system in ``z = (r, x)``: the gap ``r = x - y`` and the
    mass's displacement ``x`` (the reference; ``x = y`` is the contact mode)."""
    T = np.array([[0.0, 1.0], [-1.0, 1.0]])  # (x, y) = T (r, x)
    Mz = T.T @ np.diag([M, MY]) @ T
    Kz = T.T @ np.diag([K0, KS]) @ T
    s = GapSystem(
        Mz, Kz, np.zeros((2, 2)), np.zeros(2), np.array([[1.0, 0.0]]), np.array([EPS]),
        np.array([0.0]), np.array([0.0, 1.0]), np.array([0]),
    )  # fmt: skip
    return JointGap(s, 0, EPS)


def test_measured_period_is_the_bilinear_oscillators():
    jg = bilinear_gap()
    t_c = 2 * math.pi * math.sqrt((M + MY) / (K0 + KS))  # s, the contact period
    law = force_law([EPS], [K0, K0 + KS], M)  # F = K0 w + KS (|w| - EPS): Eq. (2)'s oscillator
    pts = measure_levels(jg, EPS, np.array([1.5, 4.5, 13.5]), 0.0, t_c)
    for p in pts:
        assert p.measured and p.balance_error < 1e-9
        # the level's mean peak: the stop's plastic impacts lose a fraction ~MY/M a cycle
        exact = float(period(law, p.rho * EPS))
        # 5e-5: the stop's mass moves with M in contact (MY/M = 1e-5; measured 3.5e-6 -
        # 5.5e-6 from rho 1.2 to 40); the floating and contact periods differ by a factor
        # 2, so a period of the wrong segment or cycle count would miss by percents
        assert p.period * t_c == pytest.approx(exact, rel=5e-5)
    tab = drop_table(pts, EPS)
    assert tab.period is not None and tab.period.size == tab.rho.size
    # the factor on the law that the stepper applies: 1 here, the gap system being the law's
    inp = ModeDecayInput(law, [JointDecayInput("stop", EPS, EPS, impact_drop=tab)])
    assert inp.period_source == "measured"
    np.testing.assert_allclose(inp._period.ratio, 1.0, rtol=5e-5)


def test_stepper_uses_the_measured_period_of_a_single_clearance():
    law = force_law([1e-3], [2000.0, 4000.0], 1.0)
    t_c = 1.0 / float(law.segment_frequency_hz[-1])
    rho = np.array([1.5, 4.5, 13.5])
    # a table whose periods are 5 % longer than the law's at each level
    per = 1.05 * np.asarray(period(law, rho * 1e-3)) / t_c
    tab = ImpactDrop(rho, np.array([0.05, 0.1, 0.2]), 1e-3, period=per)
    pin = JointDecayInput("pin", 1e-3, 1e-3, impact_drop=tab)
    rigid = JointDecayInput("rigid", 0.0, 0.0)  # no clearance: does not count
    meas = ModeDecayInput(law, [pin, rigid])
    plain = dataclasses.replace(meas, measured_period=False)
    assert meas.period_source == "measured" and plain.period_source == "law"
    a = step_decay(meas, 12e-3, cycles=200)
    b = step_decay(plain, 12e-3, cycles=200)
    # the period does not enter the measured drop per cycle: the same peaks, cycle by cycle
    np.testing.assert_array_equal(a.peak_m, b.peak_m)
    # each cycle's period 1.05x the law's while the peak is above the contact point
    # (1e-12: the factor is 1.05 at every level, so interpolation adds rounding only),
    # the law's below it
    above = a.peak_start > 1e-3
    np.testing.assert_allclose(a.freq_hz[above] * 1.05, b.freq_hz[above], rtol=1e-12)
    np.testing.assert_allclose(a.freq_hz[~above], b.freq_hz[~above], rtol=1e-12)
    assert above.any() and (~above).any()


def test_the_law_is_kept_where_the_mode_has_several_clearances():
    law = force_law([1e-3, 2e-3], [1000.0, 2000.0, 4000.0], 1.0)
    rho = np.array([1.5, 4.5])
    tab = ImpactDrop(rho, np.array([0.05, 0.1]), 1e-3, period=np.array([1.2, 1.1]))
    a = JointDecayInput("a", 1e-3, 1e-3, impact_drop=tab)
    b = JointDecayInput("b", 1e-3, 2e-3, impact_drop=tab.scaled(2e-3))
    assert ModeDecayInput(law, [a, b]).period_source == "law"
    # a clearance joint that this mode never closes still makes the gap system partial
    law1 = force_law([1e-3], [1000.0, 4000.0], 1.0)
    c = JointDecayInput("c", 1e-3, math.inf)
    assert ModeDecayInput(law1, [a, c]).period_source == "law"
    # a single clearance without a measured period: the law
    bare = dataclasses.replace(tab, period=None)
    assert ModeDecayInput(law1, [dataclasses.replace(a, impact_drop=bare)]).period_source == "law"
    with pytest.raises(InputError, match="measured_period"):
        ModeDecayInput(law1, [a], measured_period=1)


def test_period_tables_are_checked_and_carried():
    with pytest.raises(InputError, match="period"):
        ImpactDrop(np.array([1.5, 4.5]), np.array([0.1, 0.1]), 1e-3, period=np.array([1.1]))
    with pytest.raises(InputError, match="period"):
        ImpactDrop(np.array([1.5]), np.array([0.1]), 1e-3, period=np.array([0.0]))
    a = ImpactDrop(np.array([1.5, 4.5]), np.array([0.1, 0.2]), 1e-3, period=np.array([1.2, 1.1]))
    b = ImpactDrop(np.array([3.0]), np.array([0.3]), 1e-3, period=np.array([1.0]))
    assert a.scaled(2e-3).period.tolist() == [1.2, 1.1]
    m = mix_drops([a, b], [0.5, 0.5], 1e-3)
    # on the union of the levels, each table read linearly and held at its ends
    np.testing.assert_allclose(m.period, [1.1, 1.075, 1.05], rtol=1e-12)
    assert mix_drops([a, dataclasses.replace(b, period=None)], [0.5, 0.5], 1e-3).period is None


@pytest.mark.parametrize("pos", [0.45, 0.75])
def test_measured_period_on_pin_positions_it_was_not_developed_on(tmp_path, pos):
    # configuration 2 with the pin at 0.45 and 0.75 of the beam, no structural damping,
    # against the exact reference (scripts/make_exact_validation.py): the frequency at
    # equal peak with the measured period against the force law's (measured: median
    # +0.1 / +0.1 %, rms 1.2 / 4.1 %; the law -0.9 / -2.4 %, rms 3.8 / 5.8 %)
    import importlib.util
    from pathlib import Path

    import jointnet
    from jointnet.decay.from_model import decay_input
    from jointnet.paper import Config2, write_fe_model
    from jointnet.reduction import joint_modes
    from jointnet.validation.frequency import freq_at_equal_peak

    path = Path(__file__).resolve().parents[1] / "scripts" / "make_exact_validation.py"
    spec = importlib.util.spec_from_file_location("mev", path)
    mev = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mev)
    model = jointnet.load(write_fe_model(Config2(pin_position=pos), tmp_path)[0])
    model = dataclasses.replace(model, analysis=dataclasses.replace(model.analysis, delta_sl=0.0))
    amp = float(model.analysis.amplitude)
    floor = float(model.analysis.amplitude_floor)
    tx, ax, _, _, bal = mev.exact_reference(model, amp, floor)
    assert bal < 1e-9 and ax.size > 50
    inp = decay_input(model, joint_modes(model, 1))
    assert inp.period_source == "measured"
    res = {}
    for key, i in (("measured", inp), ("law", dataclasses.replace(inp, measured_period=False))):
        d = step_decay(i, amp, cycles=100_000, peak_floor=floor)
        res[key] = freq_at_equal_peak(tx, ax, ax.size - 1, d.peak_start, d.freq_hz)
    # 1 %: the median two-cycle window of the measured period (0.1 % measured), where the
    # law is 0.9 and 2.4 % low; the rms over the decay falls with it
    assert abs(res["measured"].median) < 0.01
    assert res["measured"].rms < res["law"].rms


def test_a_sweep_steps_a_measured_period_one_by_one():
    # a tolerance sweep's lockstep stepper has the force law's period only: a mode that
    # steps with its measured period goes through step_decay, as jointnet run does
    from jointnet.sweeps.stepper import lockstep_ok

    law = force_law([1e-3], [2000.0, 4000.0], 1.0)
    tab = ImpactDrop(np.array([1.5, 4.5]), np.array([0.05, 0.1]), 1e-3,
                     period=np.array([1.2, 1.1]))  # fmt: skip
    meas = ModeDecayInput(law, [JointDecayInput("pin", 1e-3, 1e-3, impact_drop=tab)])
    assert meas.period_source == "measured" and not lockstep_ok([meas])
    plain = dataclasses.replace(meas, measured_period=False)
    assert lockstep_ok([plain])


def test_a_side_stiffer_than_the_band_still_impacts(tmp_path):
    # configuration 2 with the pin at 0.65 of the beam: the short side's own fundamental
    # (20.3 Hz) lies above the side band (18.7 Hz), where the side rule used to find no
    # mode and gave the side an infinite mass, so the pin got no impact loss (t50 +185 %
    # against the exact reference). The side's mode is now its dominant one over all the
    # modes kept (jointnet.reduction.sides.side_choice)
    import importlib.util
    from pathlib import Path

    import jointnet
    from jointnet.decay.from_model import decay_input
    from jointnet.paper import Config2, write_fe_model
    from jointnet.reduction import joint_modes
    from jointnet.report.decay_writers import time_to_fraction

    path = Path(__file__).resolve().parents[1] / "scripts" / "make_exact_validation.py"
    spec = importlib.util.spec_from_file_location("mev", path)
    mev = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mev)
    model = jointnet.load(write_fe_model(Config2(pin_position=0.65), tmp_path)[0])
    jm = joint_modes(model, 1)
    # the two halves' apparent masses in their own first modes scale with their lengths,
    # 0.35 and 0.65 m of one uniform beam: the short side's share 0.35 (measured 0.350;
    # 10 %: the halves' mode shapes differ a little with the pin's mass)
    m = np.array([jm.m_a[0], jm.m_b[0]], dtype=float)
    assert np.all(np.isfinite(m)) and m.min() / m.sum() == pytest.approx(0.35, rel=0.1)
    amp, floor = float(model.analysis.amplitude), float(model.analysis.amplitude_floor)
    tx, ax, _, _, bal = mev.exact_reference(model, amp, floor)
    d = step_decay(decay_input(model, jm), amp, cycles=100_000, peak_floor=floor)

    def t_ref(frac):
        return float(tx[np.flatnonzero(ax <= frac * ax[0])[0]])

    # issue 11's targets, 15 % and 20 % (measured +3.3 % and -4.4 %)
    assert time_to_fraction(d, 0.5) == pytest.approx(t_ref(0.5), rel=0.15)
    assert time_to_fraction(d, 0.1) == pytest.approx(t_ref(0.1), rel=0.20)
