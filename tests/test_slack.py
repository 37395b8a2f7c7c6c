"""The contact branch's offset (jointnet.decay.slack, docs/force-law.md §1.1)."""

from __future__ import annotations

import dataclasses
import json
import runpy
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import jointnet
from jointnet._reference import reference_row
from jointnet.catalogue import write_structure_files
from jointnet.decay.force_law import force_law, frequency_hz
from jointnet.decay.from_model import decay_input
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput
from jointnet.decay.slack import joint_slack, law_slack, offset_consistent
from jointnet.errors import InputError
from jointnet.fe import with_contact
from jointnet.reduction import joint_modes
from jointnet.reduction.basis import eig_lowest
from jointnet.reduction.joint_modes import gap_groups, gap_norm

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def mast2(tmp_path_factory):
    files = write_structure_files("mast", tmp_path_factory.mktemp("m2"), options={"bays": 2})
    model = jointnet.load(files["model"])
    return model, joint_modes(model, 1)


@pytest.fixture(scope="module")
def config2(tmp_path_factory):
    files = write_structure_files(
        "paper-config2", tmp_path_factory.mktemp("c2"), options={"elements": 20}
    )
    model = jointnet.load(files["model"])
    return model, joint_modes(model, 1)


def _offset_by_static_solve(jm) -> float:
    """The contact branch's centre along the contact mode, by an independent static
    solve: the penalty contact state with every gap taken up in the direction of the
    contact mode's force across it, ``K_c q0 = sum_e k_e d_e B_e`` (``d`` against the
    force, which is the spring's ``-k s``), projected on the
    exact contact mode (1 at the reference) with the mass matrix."""
    system = jm.system
    cs = system.clearance
    K = with_contact(system, np.ones(cs.k, bool)).K
    lam, X, _ = eig_lowest(K, system.M, 8, -1.0)
    f = np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi)
    phi = X[:, int(np.argmin(np.abs(f - jm.f_contact)))]
    t = reference_row(system, jm.reference)
    phi = phi / (t @ phi)
    d = np.zeros(cs.k)
    for p, ent in enumerate(jm.entries):
        ent = np.asarray(ent)
        force = jm.joint_force[p, cs.rel_dof[ent]]
        for e, i in gap_groups(cs.eps[ent], cs.rel_dof[ent]):
            # pressed: the relative displacement against the force (a spring's -k s)
            d[ent[i]] = -e * force[i] / gap_norm(force, i)
    q0 = spla.spsolve(K.tocsc(), cs.B @ (cs.k_contact * d))
    Mphi = system.M @ phi
    return float(Mphi @ q0 / (Mphi @ phi))


@pytest.mark.parametrize("case", ["mast2", "config2"])
def test_slack_is_the_contact_branch_centre(case, request):
    # Virtual work against an independent static solve of the pressed contact state:
    # the same penalty FE, so they differ by the penalty's compliance and the Ritz
    # contact mode's (measured 1.5e-7 relative on the mast, 1.5e-12 on configuration 2):
    # 1e-5.
    _, jm = request.getfixturevalue(case)
    s = joint_slack(jm)
    assert s.shape == (len(jm.names),) and np.all(s >= 0)
    assert s.sum() == pytest.approx(_offset_by_static_solve(jm), rel=1e-5)


def test_large_amplitude_frequency_is_set_by_the_offset():
    # f(W) -> f1 / (1 + (2/pi) S_law / W): the error is O((b/W)^2); at W = 1e4 b_max
    # the relative error is below 1e-7 for any inner slopes.
    rng = np.random.default_rng(3)
    for _ in range(5):
        b = np.sort(rng.uniform(1e-4, 1e-3, 4))
        k = np.sort(rng.uniform(0.0, 1.0, 5)) * 1e4
        law = force_law(b, k, 2.0)
        w = 1e4 * b[-1]
        f1 = np.sqrt(k[-1] / 2.0) / (2 * np.pi)
        f_asym = f1 / (1.0 + (2.0 / np.pi) * law_slack(law) / w)
        assert float(frequency_hz(law, w)) == pytest.approx(f_asym, rel=1e-7)


def test_offset_consistent_scales_the_breakpoints():
    law = force_law([1e-3, 3e-3, 4e-3], [0.0, 200.0, 900.0, 1000.0], 1.5)
    new, alpha = offset_consistent(law, 2.5e-3)
    # exact up to rounding of the cumulative sums (a few ulps of S)
    assert law_slack(new) == pytest.approx(2.5e-3, rel=1e-12)
    np.testing.assert_allclose(new.breakpoints, alpha * law.breakpoints, rtol=1e-15)
    np.testing.assert_array_equal(new.stiffness, law.stiffness)
    # undefined: one breakpoint, a law without slack, no slack
    one = force_law([1e-3], [0.0, 1000.0], 1.0)
    assert offset_consistent(one, 5e-4) == (one, 1.0)
    flat = force_law([1e-3, 2e-3], [1000.0, 1000.0, 1000.0], 1.0)
    assert offset_consistent(flat, 5e-4) == (flat, 1.0)
    assert offset_consistent(law, 0.0) == (law, 1.0)


def test_decay_input_scales_only_the_law(mast2):
    model, jm = mast2
    inp = decay_input(model, jm, 1, slack_offset=True)
    own = decay_input(model, jm, 1)  # the default: the joints' own eps_ref
    s = np.array([jt.slack_ref for jt in inp.joints])
    # the scaled law's branch is centred at the joints' offset (cumulative sums: 1e-12)
    assert law_slack(inp.law) == pytest.approx(s.sum(), rel=1e-12)
    assert inp.slack_scale == pytest.approx(s.sum() / law_slack(own.law), rel=1e-12)
    assert inp.slack_scale > 1.0 and own.slack_scale == 1.0
    # the joints keep their own contact points; the breakpoints are alpha times them
    np.testing.assert_array_equal(inp.eps_ref, own.eps_ref)
    fin = np.sort(inp.eps_ref[np.isfinite(inp.eps_ref) & (inp.eps_ref > 0)])
    np.testing.assert_allclose(inp.law.breakpoints, inp.slack_scale * fin, rtol=1e-15)
    np.testing.assert_array_equal(inp.law.stiffness, own.law.stiffness)


def test_single_clearance_mode_is_not_scaled(config2):
    # one clearance: its period is measured in its own gap system (docs/theory.md §4b)
    model, jm = config2
    inp = decay_input(model, jm, 1, slack_offset=True)
    assert inp.slack_scale == 1.0
    np.testing.assert_array_equal(inp.law.breakpoints, inp.eps_ref)
    assert 0.0 < inp.joints[0].slack_ref < inp.eps_ref[0]


def test_mode_input_checks_the_scale():
    law = force_law([2e-3], [0.0, 1000.0], 1.0)
    joint = JointDecayInput("pin", 1e-3, 1e-3, slack_ref=5e-4)
    assert ModeDecayInput(law, [joint], slack_scale=2.0).slack_scale == 2.0
    with pytest.raises(InputError, match="breakpoints"):
        ModeDecayInput(law, [joint])  # 2 mm is not the joint's 1 mm
    for bad in (0.0, -1.0, float("nan"), float("inf"), True):
        with pytest.raises(InputError, match="slack_scale"):
            ModeDecayInput(law, [joint], slack_scale=bad)
    with pytest.raises(InputError, match="pin.slack_ref"):
        JointDecayInput("pin", 1e-3, 1e-3, slack_ref=-1.0)
    # a replaced input keeps its scale
    inp = ModeDecayInput(law, [joint], slack_scale=2.0)
    assert dataclasses.replace(inp, delta_sl=0.01).slack_scale == 2.0


def test_example_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["slack_offset.py", str(tmp_path)])
    runpy.run_path(str(ROOT / "examples" / "slack_offset.py"), run_name="__main__")
    res = json.loads((tmp_path / "results.json").read_text())
    # the 2-bay mast: S from the contact mode, alpha = S / S_law (both > 0); the scaled
    # law is softer at every peak (its branch is centred further out)
    assert res["alpha"] == pytest.approx(res["slack_m"] / res["law_slack_own_m"], rel=1e-12)
    assert res["law_slack_scaled_m"] == pytest.approx(res["slack_m"], rel=1e-12)
    assert all(a < b for a, b in zip(res["f_scaled_hz"], res["f_own_hz"], strict=True))


def test_blend_rescales_to_the_blended_offset():
    from jointnet.sweeps.blend import NotBlendable, blend_inputs

    def node(e1, e2, s1, s2, k):
        joints = [JointDecayInput("a", 1e-3, e1, slack_ref=s1),
                  JointDecayInput("b", 1e-3, e2, slack_ref=s2)]  # fmt: skip
        law, alpha = offset_consistent(force_law([e1, e2], [0.0, k, 1000.0], 1.0), s1 + s2)
        return ModeDecayInput(law, joints, slack_scale=alpha)

    x, y = node(1e-3, 2e-3, 4e-4, 6e-4, 500.0), node(1.2e-3, 2.4e-3, 5e-4, 7e-4, 600.0)
    c = blend_inputs([x, y], [0.25, 0.75])
    # the blend obeys the direct rule: its branch at the blended joints' offset
    assert law_slack(c.law) == pytest.approx(0.25 * 1e-3 + 0.75 * 1.2e-3, rel=1e-12)
    fin = np.sort(c.eps_ref)
    np.testing.assert_allclose(c.law.breakpoints, c.slack_scale * fin, rtol=1e-15)
    unscaled = ModeDecayInput(force_law([1e-3, 2e-3], [0.0, 500.0, 1000.0], 1.0),
                              x.joints)  # fmt: skip
    with pytest.raises(NotBlendable, match="offset"):
        blend_inputs([x, unscaled], [0.5, 0.5])
