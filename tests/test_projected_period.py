"""The crossing speed of a single clearance with a supported side (docs/theory.md §1,
*The crossing speed*): Eq. (2)/(3) with the floating arc started at the contact mode's
projected speed ``c``, ``ModeDecayInput``'s period rule, and ``c`` from a model."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.decay.force_law import force_law
from jointnet.decay.from_model import decay_input
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput, _ProjectedPeriod
from jointnet.errors import InputError
from jointnet.impact.measure import ImpactDrop
from jointnet.laws.transition import transition_frequency, transition_frequency_scalar
from jointnet.reduction import joint_modes


def test_speed_ratio_one_is_eq2_itself():
    # the default and c = 1 take the same arithmetic: bitwise equal
    f0 = np.array([0.0, 3.0, 9.0])
    a = np.array([1e-4, 1e-3, 5e-2])
    for x in f0:
        assert np.array_equal(
            transition_frequency(x, 10.0, 1e-3, a),
            transition_frequency(x, 10.0, 1e-3, a, speed_ratio=1.0),
        )
        assert transition_frequency_scalar(x, 10.0, 1e-3, 2e-3) == transition_frequency_scalar(
            x, 10.0, 1e-3, 2e-3, 1.0
        )


@pytest.mark.parametrize("c", [0.3, 0.853, 1.7])
def test_eq3_with_the_crossing_speed_in_closed_form(c):
    # f0 = 0: the floating time is eps / (c v), v = omega1 a, so
    # f = f1 / (1 + (2/pi) (eps/a) / c); rounding only (1e-13)
    ratio = np.logspace(-3, 3, 41)  # eps / a
    a = 1e-3 / ratio
    f = transition_frequency(0.0, 10.0, 1e-3, a, speed_ratio=c)
    np.testing.assert_allclose(f, 10.0 / (1.0 + (2.0 / math.pi) * ratio / c), rtol=1e-13)
    for ai in a[::8]:
        got = transition_frequency_scalar(0.0, 10.0, 1e-3, float(ai), c)
        assert got == pytest.approx(float(transition_frequency(0.0, 10.0, 1e-3, ai, c)), rel=1e-14)


@pytest.mark.parametrize("c", [0.5, 0.853, 1.4])
def test_floating_arc_against_the_energy_integral(c):
    # f0 > 0: the quarter period is the contact arc (unchanged) plus the floating arc
    # from the speed c v at the contact point to the centre, int_0^eps dw / u(w) with
    # u^2 = (c v)^2 + omega0^2 (eps^2 - w^2); scipy quad at epsrel 1e-12 (tolerance 1e-10)
    f0, f1, eps = 4.0, 10.0, 1e-3
    w0, w1 = 2 * math.pi * f0, 2 * math.pi * f1
    for a in (2e-4, 1e-3, 8e-3):
        cc = eps * (f0 / f1) ** 2
        y = math.sqrt(a * (a + 2 * cc))
        t_contact = math.atan2(y, cc) / w1
        u0 = c * w1 * y
        t_float = quad(
            lambda w, u0=u0: 1.0 / math.sqrt(u0**2 + w0**2 * (eps**2 - w**2)),
            0.0,
            eps,
            epsrel=1e-12,
        )[0]
        f = float(transition_frequency(f0, f1, eps, a, speed_ratio=c))
        assert f == pytest.approx(1.0 / (4 * (t_contact + t_float)), rel=1e-10)


def test_speed_ratio_must_be_positive():
    with pytest.raises(InputError, match="speed_ratio"):
        transition_frequency(0.0, 10.0, 1e-3, 1e-3, speed_ratio=0.0)
    with pytest.raises(InputError, match="pin.speed_ratio"):
        JointDecayInput("pin", 1e-3, 1e-3, speed_ratio=-1.0)


def _one_joint(c=None, drop=None, eps=1e-3):
    law = force_law([eps], [0.0, 4000.0], 1.0)
    return law, JointDecayInput("pin", eps, eps, speed_ratio=c, impact_drop=drop)


def test_the_period_rule_of_a_single_clearance():
    law, jt = _one_joint(0.8)
    inp = ModeDecayInput(law, [jt])
    assert inp.period_source == "projected"
    w = np.array([0.5e-3, 1.5e-3, 4e-3, 2e-2])
    f1 = inp.f_contact_hz
    f_want = transition_frequency(0.0, f1, 1e-3, np.maximum(w - 1e-3, 0.0), speed_ratio=0.8)
    want = 1.0 / np.asarray(f_want)[1:]
    # above the contact point: Eq. (3) with c (the law's period is Eq. 3, rounding 1e-13);
    # at or below it the floating state's own (a mechanism: inf)
    np.testing.assert_allclose(inp.period_s(w)[1:], want, rtol=1e-13)
    assert np.isinf(inp.period_s(w)[0])
    pp = inp._period
    assert isinstance(pp, _ProjectedPeriod)
    np.testing.assert_allclose(pp.at_array(w), [pp.at(float(x)) for x in w], rtol=1e-14)
    # off: the law's period everywhere; no speed ratio: the law's
    assert dataclasses.replace(inp, measured_period=False).period_source == "law"
    assert ModeDecayInput(law, [_one_joint()[1]]).period_source == "law"
    # a measured period (both sides move) wins over the projection
    drop = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.2]), 1e-3, period=np.ones(2))
    assert ModeDecayInput(law, [_one_joint(0.8, drop)[1]]).period_source == "measured"
    # two clearance joints: the law (docs/theory.md §4b)
    law2 = force_law([1e-3, 2e-3], [0.0, 1000.0, 4000.0], 1.0)
    two = [jt, JointDecayInput("b", 2e-3, 2e-3, speed_ratio=0.8)]
    assert ModeDecayInput(law2, two).period_source == "law"


def test_the_stepper_steps_with_the_projected_period():
    # the same losses per cycle, the period of Eq. (3) with c: the peaks are identical
    # and the times stretched cycle by cycle (rounding 1e-12)
    from jointnet.decay.cycle_stepper import step_decay
    from jointnet.decay.single import SmallClearanceFriction

    law = force_law([1e-3], [0.0, 4000.0], 1.0)
    fr = SmallClearanceFriction(0.3, 2e-3, 71e9, 1.3e-11, 0.01, 0.5, 0.0)
    proj = ModeDecayInput(law, [JointDecayInput("pin", 1e-3, 1e-3, fr, speed_ratio=0.85)],
                          delta_sl=0.01)  # fmt: skip
    plain = dataclasses.replace(proj, measured_period=False)
    d1 = step_decay(proj, 2e-2, cycles=40)
    d0 = step_decay(plain, 2e-2, cycles=40)
    np.testing.assert_array_equal(d1.peak_m, d0.peak_m)
    a = d0.peak_start - 1e-3
    ratio = transition_frequency(0.0, proj.f_contact_hz, 1e-3, a) / transition_frequency(
        0.0, proj.f_contact_hz, 1e-3, a, speed_ratio=0.85
    )
    np.testing.assert_allclose(d1.freq_hz * ratio, d0.freq_hz, rtol=1e-12)
    assert np.all(d1.t_s > d0.t_s)


def _cantilever_c() -> float:
    """``c`` of a clamped Euler-Bernoulli cantilever released into a rigid rotation about
    its root: ``3 int_0^1 xi phi(xi) dxi / phi(1)`` with the first clamped-free mode."""
    b = brentq(lambda x: math.cos(x) * math.cosh(x) + 1.0, 1.5, 2.2)
    s = (math.cosh(b) + math.cos(b)) / (math.sinh(b) + math.sin(b))

    def phi(x):
        return math.cosh(b * x) - math.cos(b * x) - s * (math.sinh(b * x) - math.sin(b * x))

    return 3.0 * quad(lambda x: x * phi(x), 0.0, 1.0, epsrel=1e-12)[0] / phi(1.0)


def test_configuration_1_crossing_speed_is_the_beams(tmp_path):
    # from the FE model's nested states against the analytic beam (0.85324): the FE
    # mode and the section's rotary inertia differ at 1e-5 (tolerance 1e-4)
    files = write_structure_files("paper-config1-small-clearance", str(tmp_path / "c1"))
    model = jointnet.load(files["model"])
    inp = decay_input(model, joint_modes(model, 1))
    assert inp.period_source == "projected"
    assert inp.joints[0].speed_ratio == pytest.approx(_cantilever_c(), rel=1e-4)
    # configuration 2's pin has two moving sides: no speed ratio, its measured period
    files2 = write_structure_files("paper-config2", str(tmp_path / "c2"), options={"elements": 20})
    m2 = jointnet.load(files2["model"])
    inp2 = decay_input(m2, joint_modes(m2, 1), impact_law="paper")
    assert inp2.joints[0].speed_ratio is None and inp2.period_source == "law"


def test_a_tip_mass_on_a_light_beam_is_the_bilinear_oscillator(tmp_path):
    # Independent check: configuration 1 with a 1 kg tip mass on a beam of 5.4e-4 of it
    # (density 27 kg/m^3) and no gravity is the one-DOF bilinear oscillator of
    # Eq. (1) with k0 = 0, whose exact period is Eq. (3): the floating mode is then the
    # contact mode at the mass, so c = 1 - O(beam / tip mass) and the projected period
    # is Eq. (3)'s. Measured: c - 1 = -3.1e-5 and the frequency within 2.7e-5 of Eq. (3)
    # at three peaks (tolerance 1e-4, a factor 3 above); the contact frequency within
    # 1e-4 of sqrt(3 E I / (m L^3)) / 2 pi (measured -6.4e-5: the beam's own mass).
    files = write_structure_files(
        "paper-config1-small-clearance", str(tmp_path), force=True, options={"elements": 20}
    )
    p = Path(files["model"])
    t = p.read_text().replace("rho = 2700.0", "rho = 27.0")
    ref = re.search(r"reference = \{ node = (\d+)", t).group(1)
    t = t.replace("[joints.root]", f"[masses.tip]\nnodes = [{ref}]\nmass = 1.0\n\n[joints.root]")
    t = re.sub(r"(?m)^gravity = .*$", "", t)
    p.write_text(t)
    model = jointnet.load(p)
    inp = decay_input(model, joint_modes(model, 1))
    assert inp.period_source == "projected"
    assert abs(inp.joints[0].speed_ratio - 1.0) < 1e-4
    k1 = 3 * 71e9 * (0.02 * 0.002**3 / 12) / 0.5**3
    assert inp.f_contact_hz == pytest.approx(math.sqrt(k1 / 1.0) / (2 * math.pi), rel=1e-4)
    eps = float(inp.eps_ref[0])
    w = np.array([1.1, 2.0, 4.0]) * eps
    f = 1.0 / inp.period_s(w)
    np.testing.assert_allclose(
        f, transition_frequency(0.0, inp.f_contact_hz, eps, w - eps), rtol=1e-4
    )


def test_the_example_script_runs(tmp_path):
    # examples/crossing_speed.py on a coarse beam: c is the beam's (20 elements: 1e-4),
    # the projected frequency is Eq. (3)'s with c at every peak (rounding, 1e-12), and
    # the slower period stretches t50 (the losses per cycle are the same)
    import runpy

    path = Path(__file__).resolve().parents[1] / "examples" / "crossing_speed.py"
    res = runpy.run_path(str(path))["main"](tmp_path / "out", elements=20)
    assert (tmp_path / "out" / "results.json").is_file()
    c = res["speed_ratio"]
    assert c == pytest.approx(_cantilever_c(), rel=1e-4)
    assert res["projected"]["period_source"] == "projected"
    assert res["law"]["period_source"] == "law"
    eps, f1 = res["eps_ref_m"], res["f_contact_hz"]
    a = np.array(res["peaks_m"]) - eps
    np.testing.assert_allclose(
        res["projected"]["f_at_peaks_hz"],
        transition_frequency(0.0, f1, eps, a, speed_ratio=c),
        rtol=1e-12,
    )
    np.testing.assert_allclose(
        res["law"]["f_at_peaks_hz"], transition_frequency(0.0, f1, eps, a), rtol=1e-12
    )
    assert res["projected"]["cycles"] == res["law"]["cycles"]
    assert res["projected"]["t50_s"] > res["law"]["t50_s"]


@pytest.mark.parametrize("f0", [0.0, 3.0, 9.0])
def test_projected_factor_is_the_ratio_of_the_two_frequencies(f0):
    # _ProjectedPeriod evaluates the arcs of transition_frequency itself: the factor is
    # f(a) / f_c(a) to rounding (1e-13), 1 at or below the contact point and for f0 = f1
    pp = _ProjectedPeriod(1e-3, f0, 10.0, 0.7)
    w = 1e-3 + np.logspace(-7, -1, 25)
    want = np.asarray(transition_frequency(f0, 10.0, 1e-3, w - 1e-3)) / np.asarray(
        transition_frequency(f0, 10.0, 1e-3, w - 1e-3, speed_ratio=0.7)
    )
    np.testing.assert_allclose(pp.at_array(w), want, rtol=1e-13)
    np.testing.assert_allclose([pp.at(float(x)) for x in w], want, rtol=1e-13)
    assert pp.at(0.9e-3) == 1.0 and pp.at_array(np.array([1e-3]))[0] == 1.0
    assert _ProjectedPeriod(1e-3, 10.0, 10.0, 0.7).at(5e-3) == 1.0
