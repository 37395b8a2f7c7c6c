"""The collective measurement (jointnet.impact.collective) and its use by the decay."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from jointnet.decay.cycle_stepper import step_decay
from jointnet.decay.force_law import force_law, period
from jointnet.decay.from_model import decay_input
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput
from jointnet.errors import InputError
from jointnet.impact.collective import CollectiveDrop
from jointnet.impact.measure import ImpactDrop

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
from make_looped_exact import substructure  # noqa: E402


def _two_joint_input(coll=None):
    law = force_law([1e-3, 2e-3], [100.0, 400.0, 900.0], 1.0)
    tab = ImpactDrop(np.array([1.5, 3.0, 9.0]), np.array([0.05, 0.1, 0.2]), 1e-3)
    joints = [
        JointDecayInput("a", 1e-3, 1e-3, impact_drop=tab),
        JointDecayInput("b", 2e-3, 2e-3, impact_drop=tab.scaled(2e-3)),
    ]
    return ModeDecayInput(law, joints, collective=coll)


def test_bad_measurements_are_refused():
    ok = dict(peak=[1e-3, 2e-3], drop=[1e-4, 1e-4], period_peak=[1e-3, 2e-3], period=[1.1, 1.0])
    CollectiveDrop(**{k: np.array(v) for k, v in ok.items()})
    for key, bad in (("peak", [2e-3, 1e-3]), ("drop", [-1e-4, 1e-4]), ("period", [0.0, 1.0]),
                     ("period_peak", [1e-3, np.nan])):  # fmt: skip
        args = {k: np.array(v) for k, v in ok.items()}
        args[key] = np.array(bad)
        with pytest.raises(InputError, match="collective"):
            CollectiveDrop(**args)


def test_the_factors_scale_the_drops_and_the_period():
    base = _two_joint_input()
    w = np.array([3e-3, 5e-3, 8e-3])  # above both contact points
    raw = base.impact_drop_at(w, np.ones(3)).sum(axis=1)
    t_law = np.asarray(period(base.law, w))
    t_c = 1.0 / base.f_contact_hz
    coll = CollectiveDrop(w, 0.5 * raw, w, 1.1 * t_law / t_c)
    inp = _two_joint_input(coll)
    assert inp.period_source == "collective"
    # at the measurement's peaks: exactly its drop and its period (rounding: 1e-12)
    got = inp.impact_drop_at(w, np.ones(3)).sum(axis=1)
    np.testing.assert_allclose(got, 0.5 * raw, rtol=1e-12)
    np.testing.assert_allclose(inp.period_s(w), 1.1 * t_law, rtol=1e-12)
    # each joint keeps its part of the drop (the share is one factor per peak)
    per = inp.impact_drop_at(w, np.ones(3)) / base.impact_drop_at(w, np.ones(3))
    np.testing.assert_allclose(per, 0.5, rtol=1e-12)
    # outside its peaks the factors are held: below, the lowest point's
    np.testing.assert_allclose(inp.period_s(np.array([2.5e-3]))[0] / period(inp.law, 2.5e-3),
                               inp.period_s(w[:1])[0] / t_law[0], rtol=1e-12)  # fmt: skip
    d_half = step_decay(inp, 8e-3, cycles=200)
    d_sum = step_decay(base, 8e-3, cycles=200)
    assert d_half.t_s[-1] > d_sum.t_s[-1]  # half the impact loss, 1.1 x the period


@pytest.mark.parametrize(
    "bays, keep, t50_exact, t10_exact",
    [
        # exact references (the event-driven integrator, docs/validation-series.md §1):
        # the sums of the two drops are -8.2 / -13.0 % and -20.6 / -36.0 % off
        (2, ("knee_b0_c0", "knee_b1_c0"), 0.220, 0.410),
        (6, ("knee_b3_c0", "knee_b4_c0"), 1.082, 2.601),
    ],
)
def test_two_knees_of_a_longeron_against_the_exact_reference(tmp_path, bays, keep, t50_exact,
                                                              t10_exact):  # fmt: skip
    # two knees in one load path: measured one by one their drops add to too much; the
    # collective measurement has them both free. Measured +2.3 / +0.0 % (2 bays) and
    # +3.6 / -2.4 % (6 bays); 10 % checked (one sample of a chaotic impact sequence:
    # about 5 % between rounding differences on configuration 2, docs/theory.md §4b)
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.reduction import joint_modes
    from jointnet.validation import time_to_fraction

    files = write_structure_files("mast", tmp_path, options={"bays": bays})
    model = substructure(jointnet.load(files["model"]), keep)
    jm = joint_modes(model, 1)
    inp = decay_input(model, jm, 1)
    assert inp.period_source == "collective" and inp._coll is not None
    d = step_decay(inp, float(model.analysis.amplitude), cycles=int(model.analysis.cycles),
                   peak_floor=model.analysis.amplitude_floor)  # fmt: skip
    t, a = np.asarray(d.t_s), np.asarray(d.peak_m)
    assert time_to_fraction(t, a, 0.5) == pytest.approx(t50_exact, rel=0.10)
    assert time_to_fraction(t, a, 0.1) == pytest.approx(t10_exact, rel=0.10)
    # and the sum alone, for comparison, is off by more than the target
    alone = decay_input(model, jm, 1, collective=False)
    assert alone.period_source == "law" and alone._coll is None


def test_one_clearance_has_no_collective_measurement(tmp_path):
    # configuration 2: the pin is the mode's only clearance; its own gap system is the
    # whole structure already (the measured period, docs/theory.md §4b)
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.reduction import joint_modes

    files = write_structure_files("paper-config2", tmp_path, options={"elements": 20})
    model = jointnet.load(files["model"])
    inp = decay_input(model, joint_modes(model, 1))
    assert inp._coll is None and inp.period_source == "measured"


def test_example_runs(tmp_path, monkeypatch):
    import json
    import runpy

    root = Path(__file__).resolve().parents[1]
    monkeypatch.setattr(sys, "argv", ["collective.py", str(tmp_path)])
    runpy.run_path(str(root / "examples" / "collective.py"), run_name="__main__")
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["sum"]["period_source"] == "law"
    c = res["collective"]
    assert c["period_source"] == "collective" and c["moreau_steps"] > 0
    # the measured points cover the decay from the start down to the 10 % floor
    assert max(c["measured_peak_m"]) <= res["peak0_m"]
    assert min(c["measured_peak_m"]) < 0.2 * res["peak0_m"]
    assert all(s > 0 and np.isfinite(s) for s in c["share"])
    assert all(r > 0 and np.isfinite(r) for r in c["period_ratio"])
