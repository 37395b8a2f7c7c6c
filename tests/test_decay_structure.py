"""Tests of jointnet.decay.structure: whole-structure cycle stepping (docs/theory.md §R2.4-2.6)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jointnet.decay.cycle_stepper import MECHANISMS, step_decay
from jointnet.decay.force_law import force_law, period, potential_energy
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput
from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SmallClearanceFriction,
    predict_single_joint,
)
from jointnet.errors import InputError
from jointnet.laws import decrement_gradient, transition_frequency

E_AL = 71e9


def _one_joint(eps, f1, m, f0=0.0, *, delta_sl=0.0, **mechs):
    k1 = m * (2 * np.pi * f1) ** 2
    k0 = m * (2 * np.pi * f0) ** 2
    law = force_law([eps], [k0, k1], m)
    return ModeDecayInput(law, [JointDecayInput("j", eps, eps, **mechs)], delta_sl=delta_sl), k1


def _prefix(s, n):
    from dataclasses import replace

    mech = {k: v[:n] for k, v in s.xi_mechanism.items()}
    cut = {f: getattr(s, f)[:n] for f in ("t_s", "peak_m", "a_m", "freq_hz", "xi")}
    return replace(s, xi_mechanism=mech, n_cycles=n, **cut)


def _xi_resolution(w, a):
    """The smallest loss factor one cycle of the structure stepper can resolve.

    With one joint and f0 = 0 the energy is k a^2/2 and the force k a, so a loss factor
    xi moves the peak W = eps + a by xi a/2; below 8 ulp(W) that move is rounding of W
    (and a loss term's own cancellation, ~1e-14, may fall on either side of zero).
    """
    return 16.0 * np.spacing(w) / a


def _assert_xi_close(actual, desired, resolution):
    """Loss factors of the two steppers: 1e-9 relative (their a's differ by up to that
    late in a decay, see the frequency check) or within the structure's resolution."""
    err = np.abs(actual - desired)
    assert np.all(err <= 1e-9 * np.abs(desired) + resolution), (err - 1e-9 * desired).max()


# --- one joint: the single-joint stepper -----------------------------------------------

mech_st = st.fixed_dictionaries(
    {
        "friction": st.one_of(
            st.none(),
            st.builds(
                SmallClearanceFriction,
                mu=st.floats(0.05, 0.5),
                h=st.floats(1e-3, 1e-2),
                E=st.just(E_AL),
                I=st.floats(1e-11, 1e-9),
                l=st.floats(1e-3, 2e-2),
                moment_per_amplitude=st.floats(0.0, 50.0),
                force_per_amplitude=st.floats(-50.0, 50.0),
            ),
            st.builds(
                ConstrictedFriction,
                mu=st.floats(0.05, 0.5),
                b=st.floats(5e-3, 3e-2),
                h=st.floats(1e-3, 1e-2),
                n=st.floats(0.0, 2e6),
                E=st.just(E_AL),
                I=st.floats(1e-11, 1e-9),
                moment_per_amplitude=st.floats(0.0, 500.0),
                force_per_amplitude=st.floats(-100.0, 100.0),
                l=st.floats(1e-3, 2e-2),
            ),
        ),
        "gravity": st.one_of(
            st.none(),
            st.builds(
                GravityFriction,
                mu=st.floats(0.05, 0.5),
                m=st.floats(0.01, 2.0),
                g=st.just(9.81),
                d=st.floats(1e-3, 2e-2),
                theta0=st.floats(1e-3, 2e-2),
            ),
        ),
        "impact": st.one_of(
            st.none(),
            st.builds(
                Impact,
                mass_ratio=st.floats(0.1, 1.0),
                f_a=st.floats(2.0, 20.0),
                f_b=st.floats(2.0, 40.0),
                restitution=st.floats(0.0, 0.9),
            ),
        ),
    }
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    mechs=mech_st,
    eps=st.floats(1e-4, 1e-2),
    f1=st.floats(3.0, 60.0),
    m=st.floats(0.1, 10.0),
    ratio=st.floats(0.2, 50.0),
    delta_sl=st.sampled_from([0.0, 0.005, 0.02]),
)
def test_one_joint_equals_the_single_joint_stepper(mechs, eps, f1, m, ratio, delta_sl) -> None:
    inp, k1 = _one_joint(eps, f1, m, delta_sl=delta_sl, **mechs)
    peak0 = eps * (1.0 + ratio)
    d = step_decay(inp, peak0, cycles=300)
    mech_list = [v for v in mechs.values() if v is not None]
    s = predict_single_joint(
        eps, 0.0, f1, k1, peak=peak0, mechanisms=mech_list, delta_sl=delta_sl, n_cycles=300
    )
    if d.stop_reason == "no_loss":
        # nothing dissipates that the peak W = eps + a can resolve: every later cycle
        # repeats the first, so the stepper stops. The single stepper, on a itself, may
        # still see a loss below that resolution (Eq. 23 at its slip onset cancels to
        # ~1e-14): below _xi_resolution, and moving its peak by < 8 ulp a cycle
        tail = slice(d.n_cycles - 1, None)
        w_tail, a_tail = s.peak_m[tail], s.a_m[tail]
        assert np.all(s.xi[tail] <= _xi_resolution(w_tail, a_tail))
        n_tail = w_tail.size
        assert np.all(np.abs(w_tail - w_tail[-1]) <= 8 * n_tail * np.spacing(w_tail[-1]))
        s_n = d.n_cycles
    elif d.ended and d.n_cycles < s.n_cycles:
        # the overshoot fell below what the peak W = eps + a can hold (a few ulp of eps):
        # the structure stepper ends there, the single one goes on with a ~ 1e-16 eps
        assert s.a_m[d.n_cycles - 1] <= 1e-14 * eps
        s_n = d.n_cycles
    else:
        # two computations of a cycle count: within one cycle (a last cycle may end on
        # rounding in one and not the other); compare the shared prefix
        assert abs(d.n_cycles - s.n_cycles) <= 1
        if d.n_cycles == s.n_cycles:
            assert d.ended == s.ended
        s_n = min(d.n_cycles, s.n_cycles)
    s = _prefix(s, s_n)
    n = s_n
    # the same cycle recursion; the structure stepper works on the peak W = a + eps and
    # solves the impact step by a quadratic on the segment, the single one on u = a1/a0:
    # rounding only, accumulated over at most 300 cycles (measured <= 9.3e-13 over 4,000
    # examples: 10x margin)
    np.testing.assert_allclose(d.peak_m[:n], s.peak_m, rtol=1e-11)
    np.testing.assert_allclose(d.a_m[:n], s.a_m, rtol=1e-9, atol=1e-12 * eps)
    # the force law takes the peak W, which holds a only to ulp(W): relative ulp(W)/a
    # (docs/force-law.md); compare where a >= 1e-4 eps (a geometric friction decay
    # takes a far below that in 300 cycles, where both lose the digits differently)
    a_start = np.concatenate(([peak0 - eps], s.a_m[:-1]))
    w_start = a_start + eps
    ok = a_start >= 1e-4 * eps
    # the frequency is a function of a with |d ln f / d ln a| < 1 (Eq. 2 with f0 = 0: the
    # period 2 pi/w1 + 4 eps/(w1 a)), so it agrees as well as the two a's that enter do:
    # their measured difference plus W's resolution, x2 margin, + 1e-12 for the
    # transition formula's own rounding. (A fixed 1e-10 failed at 7.1e-10 late in a
    # decay, where the peaks' 1e-13 agreement is a 1e-9 agreement of a.)
    a_start_d = np.concatenate(([peak0 - eps], d.a_m[: n - 1]))
    rel_a = np.abs(a_start_d - a_start) / a_start + np.spacing(w_start) / a_start
    f_tol = 1e-12 + 2 * rel_a
    df = np.abs(d.freq_hz[:n] - s.freq_hz) / s.freq_hz
    assert np.all(df[ok] <= f_tol[ok]), (df[ok] / f_tol[ok]).max()
    # the time is the running sum of the periods: within the largest period error so far
    n_ok = int(np.argmin(ok)) if not ok.all() else ok.size
    dt = np.abs(d.t_s[:n_ok] - s.t_s[:n_ok]) / s.t_s[:n_ok]
    assert np.all(dt <= np.maximum.accumulate(f_tol[:n_ok])), dt.max()
    # on a cycle that ended the motion the single stepper reports the uncapped impact
    # term, this one the part that reaches the contact point: compare the others
    # (loss factors also only where a >= 1e-4 eps: they depend on a, see above)
    live = ok.copy()
    if d.ended and d.n_cycles == n:
        live[-1] = False
    xi_res = _xi_resolution(w_start, a_start)
    _assert_xi_close(d.xi[:n][live], s.xi[live], xi_res[live])
    for name in ("gravity", "structural"):  # the same keys in both results
        if name in s.xi_mechanism:
            _assert_xi_close(  # identical formulas, rounding only
                d.xi_mechanism[name][:n][ok], s.xi_mechanism[name][ok], xi_res[ok]
            )
    fr = mechs["friction"]
    if fr is not None:
        _assert_xi_close(  # same formulas vectorised, rounding only
            d.xi_mechanism["friction"][:n][ok], s.xi_mechanism[fr.name][ok], xi_res[ok]
        )


def test_solved_effective_length_uses_the_single_joint_law() -> None:
    fr = ConstrictedFriction(
        mu=0.3, b=0.02, h=0.005, n=0.75e6, E=E_AL, I=0.02 * 0.005**3 / 12,
        moment_per_amplitude=400.0, force_per_amplitude=200.0, k_alpha=5e8, l_max=0.03,
    )  # fmt: skip
    eps, f1, m = 0.0, 20.0, 0.5
    k1 = m * (2 * np.pi * f1) ** 2
    inp = ModeDecayInput(force_law([], [k1], m), [JointDecayInput("j", eps, eps, friction=fr)])
    d = step_decay(inp, 5e-3, cycles=40)
    s = predict_single_joint(eps, 0.0, f1, k1, peak=5e-3, mechanisms=[fr], n_cycles=40)
    # the same closure evaluates Eq. (21)-(23) in both: rounding only
    np.testing.assert_allclose(d.peak_m, s.peak_m, rtol=1e-12)
    np.testing.assert_allclose(d.xi, s.xi, rtol=1e-10)


@pytest.mark.parametrize("f0", [0.0, 4.0, 9.0, 14.9])
@pytest.mark.parametrize("ratio", [0.01, 0.5, 3.0, 100.0])
def test_one_joint_frequency_is_eq2(f0, ratio) -> None:
    eps, f1 = 1e-3, 15.0
    inp, _ = _one_joint(eps, f1, 1.3, f0=f0)
    d = step_decay(inp, eps * (1 + ratio), cycles=1)
    expected = transition_frequency(f0, f1, eps, eps * ratio)
    np.testing.assert_allclose(d.freq_hz[0], expected, rtol=1e-9)  # exact period, brief's 1e-9


def test_floating_stiffness_keeps_the_energy_stored_while_floating() -> None:
    # k0 > 0: E_I = V(W) = k0 eps^2/2 + k0 eps a + k1 a^2/2, not the paper's k1 a^2/2;
    # with structural damping only, V falls by (1 - xi_SL) per cycle
    eps, f0, f1, m = 1e-3, 8.0, 15.0, 1.0
    inp, k1 = _one_joint(eps, f1, m, f0=f0, delta_sl=0.02)
    d = step_decay(inp, 4e-3, cycles=5)
    k0 = m * (2 * np.pi * f0) ** 2
    a = 3e-3
    v0 = 0.5 * k0 * eps**2 + k0 * eps * a + 0.5 * k1 * a**2
    xi_sl = 1 - 0.98**2
    np.testing.assert_allclose(  # closed form of V; rounding only
        potential_energy(inp.law, d.peak_m), v0 * (1 - xi_sl) ** np.arange(1, 6), rtol=1e-12
    )


# --- many joints --------------------------------------------------------------------------


def test_impact_envelope_is_linear_and_joints_switch_in_order() -> None:
    # linear law (contact does not change the stiffness): f is constant; two impact
    # joints lower the peak by (C1 + C2)/f per cycle, then by C1/f once the second opens
    m, f = 1.0, 10.0
    k = m * (2 * np.pi * f) ** 2
    e1, e2 = 1e-3, 3e-3
    law = force_law([e1, e2], [k, k, k], m)
    imp1 = Impact(1.0, 8.0, 9.0, 0.9)
    imp2 = Impact(0.5, 8.0, 9.5, 0.9)
    near = JointDecayInput("near", 1e-4, e1, impact=imp1)
    far = JointDecayInput("far", 2e-4, e2, impact=imp2)
    inp = ModeDecayInput(law, [near, far])
    w0 = 6e-3
    d = step_decay(inp, w0, cycles=10_000)
    c1 = decrement_gradient(e1, 1.0, 8.0, 9.0, 0.9)
    c2 = decrement_gradient(e2, 0.5, 8.0, 9.5, 0.9)
    np.testing.assert_allclose(d.freq_hz, f, rtol=1e-12)  # linear law, period exact
    drop = d.peak_start - d.peak_m
    both = d.contact.all(axis=1)
    near_only = d.contact[:, 0] & ~d.contact[:, 1]
    full1 = near_only & (d.peak_start - e1 > c1 / f)
    full2 = both & (d.peak_start - e2 > c2 / f)
    assert full2.sum() > 5 and full1.sum() > 5
    np.testing.assert_allclose(drop[full2], (c1 + c2) / f, rtol=1e-9)  # Eq. 29, rounding only
    np.testing.assert_allclose(drop[full1], c1 / f, rtol=1e-9)  # Eq. 29, rounding only
    # the mode-switch history: the far joint opens first, interpolated on the envelope
    assert d.switch_cycle[1] < d.switch_cycle[0]
    i = d.switch_cycle[1] - 1
    t_exp = d.t_start[i] + (d.peak_start[i] - e2) / (d.peak_start[i] - d.peak_m[i]) / f
    np.testing.assert_allclose(d.switch_t_s[1], t_exp, rtol=1e-12)  # same interpolation
    # on the linear envelope W = w0 - (c1 + c2) t the far joint opens at
    # (w0 - e2)/(c1 + c2), up to the last partial cycle
    assert abs(d.switch_t_s[1] - (w0 - e2) / (c1 + c2)) < 1.0 / f
    # with a linear law no joint closes the energy, the last impact leaves the peak at e1
    # and the motion goes on undamped: no loss left
    assert d.stop_reason == "no_loss"
    np.testing.assert_allclose(d.peak_m[-1], e1, rtol=1e-12)  # capped at the contact point


@st.composite
def mode_inputs(draw):
    n = draw(st.integers(1, 12))
    eps_ref = np.sort(np.array(draw(st.lists(st.floats(1e-4, 5e-3), min_size=n, max_size=n))))
    m = draw(st.floats(0.1, 5.0))
    # all floating: a mechanism or a physical frequency (not 1e-84 Hz)
    f_in = draw(st.one_of(st.just(0.0), st.floats(0.01, 10.0)))
    f_out = draw(st.floats(max(f_in, 1.0) * 1.01, 40.0))
    # nondecreasing slopes from all floating to all in contact
    k = m * (2 * np.pi * np.linspace(f_in, f_out, n + 1)) ** 2
    joints = []
    for j in range(n):
        mechs = draw(mech_st)
        joints.append(JointDecayInput(f"j{j}", float(eps_ref[j]) / 3, float(eps_ref[j]), **mechs))
    delta_sl = draw(st.sampled_from([0.0, 0.01]))
    return ModeDecayInput(force_law(eps_ref, k, m), tuple(joints), delta_sl=delta_sl)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(inp=mode_inputs(), over=st.floats(1.05, 20.0))
def test_properties_of_random_joint_sets(inp, over) -> None:
    peak0 = float(inp.eps_ref.max()) * over
    d = step_decay(inp, peak0, cycles=400)
    f_lo, f_hi = inp.f_floating_hz, inp.f_contact_hz
    # k_in w <= F(w) <= k* w for nondecreasing slopes: f between the two extremes
    assert np.all(d.freq_hz >= f_lo * (1 - 1e-12))
    assert np.all(d.freq_hz <= f_hi * (1 + 1e-12))
    v_start = potential_energy(inp.law, d.peak_start)
    v_end = potential_energy(inp.law, d.peak_m)
    assert np.all(v_end <= v_start)  # energy never rises
    assert np.all(d.peak_m <= d.peak_start)
    assert np.all(d.xi_joint >= 0)
    for name in MECHANISMS:
        assert np.all(d.xi_mechanism[name] >= 0)
    total = sum(d.xi_mechanism[name] for name in MECHANISMS)
    np.testing.assert_allclose(d.xi, total, rtol=1e-12)  # same numbers summed
    np.testing.assert_allclose(  # per joint shares sum to the joint mechanisms; rounding
        d.xi_joint.sum(axis=1), d.xi - d.xi_mechanism["structural"], rtol=1e-10, atol=1e-15
    )
    live = slice(None, -1) if d.ended else slice(None)
    np.testing.assert_allclose(  # Eq. 35 generalised holds to rounding of V and its inverse
        v_end[live], (1 - d.xi[live]) * v_start[live], rtol=1e-9, atol=1e-13 * v_start[0]
    )
    np.testing.assert_array_equal(d.contact, d.peak_start[:, None] > inp.eps_ref[None, :])
    assert np.all(d.xi_joint[~d.contact] == 0)  # no loss out of contact
    # the mode-switch time lies inside its cycle, and a joint that switched is open after
    sw = d.switch_cycle > 0
    i = d.switch_cycle[sw] - 1
    assert np.all(d.t_start[i] <= d.switch_t_s[sw]) and np.all(d.switch_t_s[sw] <= d.t_s[i])
    assert np.all(d.peak_m[i] <= inp.eps_ref[sw])
    assert np.all(np.isnan(d.switch_t_s[~sw]))


def test_frequency_steps_down_as_joints_open() -> None:
    m = 1.0
    eps = np.array([1e-3, 2e-3, 4e-3])
    k = m * (2 * np.pi * np.array([3.0, 6.0, 9.0, 12.0])) ** 2
    law = force_law(eps, k, m)
    joints = [
        JointDecayInput(f"j{i}", e, e, impact=Impact(1.0, 5.0, 9.0, 0.0)) for i, e in enumerate(eps)
    ]
    d = step_decay(ModeDecayInput(law, joints, delta_sl=0.01), 2e-2, cycles=5000)
    np.testing.assert_allclose(d.freq_hz, period(law, d.peak_start) ** -1, rtol=1e-12)  # same law
    assert np.all(np.diff(d.freq_hz) <= 1e-12)  # convex law: f falls with the peak
    assert np.all(d.switch_cycle > 0)
    order = np.argsort(d.switch_t_s)
    np.testing.assert_array_equal(order, [2, 1, 0])  # largest eps_ref opens first


def test_stop_rules() -> None:
    inp, _ = _one_joint(1e-3, 10.0, 1.0, delta_sl=0.01)
    d = step_decay(inp, 5e-3, cycles=10)
    assert d.n_cycles == 10 and d.stop_reason == "cycles"
    d = step_decay(inp, 5e-3, cycles=10_000, t_end=0.5)
    assert d.stop_reason == "t_end" and d.t_s[-1] >= 0.5 > d.t_s[-2]
    d = step_decay(inp, 5e-3, cycles=10_000, peak_floor=3e-3)
    assert d.stop_reason == "peak_floor" and d.peak_m[-1] <= 3e-3 < d.peak_m[-2]


def test_bad_input_is_named() -> None:
    law = force_law([1e-3], [0.0, 100.0], 1.0)
    with pytest.raises(InputError, match="breakpoints"):
        ModeDecayInput(law, [JointDecayInput("j", 1e-3, 2e-3)])
    with pytest.raises(InputError, match="duplicate"):
        ModeDecayInput(
            force_law([1e-3, 1e-3], [0.0, 50.0, 100.0], 1.0),
            [JointDecayInput("j", 1e-3, 1e-3), JointDecayInput("j", 1e-3, 1e-3)],
        )
    inp = ModeDecayInput(law, [JointDecayInput("j", 1e-3, 1e-3)])
    with pytest.raises(InputError, match="stores no energy"):
        step_decay(inp, 0.5e-3, cycles=10)
    with pytest.raises(InputError, match="cycles"):
        step_decay(inp, 2e-3, cycles=0)


def test_never_closed_joint_stays_out() -> None:
    law = force_law([1e-3], [0.0, 400.0], 1.0)
    joints = [
        JointDecayInput("a", 1e-3, 1e-3, impact=Impact(1.0, 5.0, 9.0, 0.0)),
        JointDecayInput("b", 1e-3, math.inf, impact=Impact(1.0, 5.0, 9.0, 0.0)),
    ]
    d = step_decay(ModeDecayInput(law, joints), 3e-3, cycles=100)
    assert not d.contact[:, 1].any() and np.all(d.xi_joint[:, 1] == 0)
    assert d.switch_cycle[1] == 0 and math.isnan(d.switch_t_s[1])


# --- from the model: the paper's configurations built as FE models ------------------------


def _paper_model(tmp_path, name, **spec_changes):
    import dataclasses

    import jointnet
    from jointnet.catalogue import write_structure_files

    files = write_structure_files(name, tmp_path / name, options={"elements": 20})
    model = jointnet.load(files["model"])
    # the comparison runs both steppers to their own end: no amplitude floor
    changes = {"amplitude_floor": None, **spec_changes}
    return dataclasses.replace(model, analysis=dataclasses.replace(model.analysis, **changes))


def _cantilever_mode(sp, L):
    """Analytic first mode of a clamped-free beam, tip-normalised: m*, f1, M0, P at the root."""
    from jointnet.paper import BETA1L as BETA1
    from jointnet.paper import cantilever_frequency

    A = sp.width * sp.thickness
    I = sp.width * sp.thickness**3 / 12  # noqa: E741
    EI = sp.E * I
    f1 = cantilever_frequency(sp.E, I, sp.rho, A, L)
    m_star = sp.rho * A * L / 4  # tip-normalised modal mass of the first mode
    beta = BETA1 / L
    sigma = (np.cosh(BETA1) + np.cos(BETA1)) / (np.sinh(BETA1) + np.sin(BETA1))
    # tip value of (cosh - cos) - sigma (sinh - sin) is 2; root EI w'' = 2 EI beta^2,
    # root EI w''' = -2 sigma EI beta^3
    return m_star, f1, EI * beta**2, EI * sigma * beta**3


@pytest.mark.parametrize("root", ["small_clearance", "constricted"])
def test_paper_configuration_1_fe_equals_the_single_joint_laws(tmp_path, root) -> None:
    import dataclasses

    from jointnet.decay.from_model import decay_input, predict_decay
    from jointnet.paper import Config1
    from jointnet.reduction import joint_modes

    name = f"paper-config1-{root.replace('_', '-')}"
    model = _paper_model(tmp_path, name)
    sp = Config1(root=root)
    # the single-joint laws are the paper's: no impact loss at the supported root (Sec.
    # III's reading, the "paper" impact law; the default measures the root's state
    # switches, docs/theory.md §4b: checked at the end)
    d_default = predict_decay(model, 1, cycles=300, impact_law="paper")
    # the single-joint laws take Eq. (3) as printed: the structure's input with the force
    # law's period (by default a supported side's clearance is crossed at the projected
    # speed, docs/theory.md §1: checked at the end)
    inp = decay_input(model, joint_modes(model, 1), 1, impact_law="paper")
    an = model.analysis
    d = step_decay(
        dataclasses.replace(inp, measured_period=False), float(an.amplitude), cycles=300,
        peak_floor=an.amplitude_floor,
    )  # fmt: skip
    m_star, f1, M0, P = _cantilever_mode(sp.beam, sp.beam.length)
    k = m_star * (2 * np.pi * f1) ** 2
    I_joint = sp.b * sp.h**3 / 12
    if root == "small_clearance":
        mechs = [
            SmallClearanceFriction(sp.mu, sp.h, sp.joint_E, I_joint, sp.l, M0, P),
            GravityFriction(sp.mu, 4 * m_star, sp.gravity, sp.d, sp.theta0),
        ]
        eps = sp.theta0 * sp.beam.length  # docs/theory.md §R2.3: eps_ref = theta0 L
    else:
        mechs = [ConstrictedFriction(sp.mu, sp.b, sp.h, sp.n, sp.joint_E, I_joint, M0, P, l=sp.l)]
        eps = 0.0
    s = predict_single_joint(
        eps, 0.0, f1, k, peak=model.analysis.amplitude, mechanisms=mechs,
        delta_sl=sp.delta_sl, n_cycles=300,
    )  # fmt: skip
    # two computations of a cycle count: within one cycle, then the shared prefix
    assert abs(d.n_cycles - s.n_cycles) <= 1
    n = min(d.n_cycles, s.n_cycles)
    if d.n_cycles == s.n_cycles:
        assert d.ended == s.ended
    # brief: the whole prediction equals the single-joint one to 1 %; measured 1e-6 with
    # 20 elements (the FE frequency, eps_ref, M0 and P against the Euler-beam values)
    np.testing.assert_allclose(d.peak_m[:n], s.peak_m[:n], rtol=1e-2)
    np.testing.assert_allclose(d.freq_hz[:n], s.freq_hz[:n], rtol=1e-2)
    np.testing.assert_allclose(d.t_s[:n], s.t_s[:n], rtol=1e-2)
    np.testing.assert_allclose(d.xi[:n], s.xi[:n], rtol=1e-2)
    # the default: the same peaks (the losses per cycle do not depend on the period), the
    # frequency Eq. (3) with the crossing speed c (rounding, 1e-12)
    np.testing.assert_array_equal(d_default.peak_m, d.peak_m)
    if root == "small_clearance":
        assert inp.period_source == "projected"
        c = inp.joints[0].speed_ratio
        er = float(inp.eps_ref[0])
        f_c = transition_frequency(0.0, inp.f_contact_hz, er, d.peak_start - er, speed_ratio=c)
        np.testing.assert_allclose(d_default.freq_hz, f_c, rtol=1e-12)
        # the measured law (the default) adds the root's state-switch loss: a table with
        # drops but no period (the projected period stays), and a faster decay
        inp_m = decay_input(model, joint_modes(model, 1), 1)
        drop = inp_m.joints[0].impact_drop
        assert drop is not None and float(drop.drop.max()) > 0 and drop.period is None
        assert inp_m.period_source == "projected"
        d_m = predict_decay(model, 1, cycles=300)
        n_m = min(d_m.n_cycles, d_default.n_cycles)
        assert np.all(d_m.peak_m[1:n_m] < d_default.peak_m[1:n_m])
    else:
        assert inp.period_source == "law"
        np.testing.assert_array_equal(d_default.freq_hz, d.freq_hz)
        # no clearance at the constricted root: nothing to measure, the default is the same
        d_m = predict_decay(model, 1, cycles=300)
        np.testing.assert_array_equal(d_m.peak_m, d_default.peak_m)


@pytest.mark.parametrize("delta_sl", [0.0, 0.01])
def test_paper_configuration_2_fe_equals_the_single_joint_laws(tmp_path, delta_sl) -> None:
    from jointnet.decay.from_model import decay_input, predict_decay
    from jointnet.paper import Config2, cantilever_frequency
    from jointnet.reduction import joint_modes

    # with the paper's delta_sl = 0.01 the single-joint stepper takes E_I as the energy
    # of Eq. (1)'s bilinear spring (energy="bilinear", docs/theory.md §R2.5): in the pin-node
    # coordinate f0 > 0, and the paper's k a^2/2 of the overshoot leaves out what the
    # floating half stores (checked below: it is off by several %)
    model = _paper_model(tmp_path, "paper-config2", delta_sl=delta_sl)
    sp = Config2()
    # Eq. (28) through the whole FE path against the single-joint stepper's Eq. (28)
    d = predict_decay(model, 1, impact_law="paper")
    A, I = sp.width * sp.thickness, sp.width * sp.thickness**3 / 12  # noqa: E741
    L_ref = sp.pin_position * sp.length
    f_ref = cantilever_frequency(sp.E, I, sp.rho, A, L_ref)  # floating: the reference half
    f_other = cantilever_frequency(sp.E, I, sp.rho, A, sp.length - L_ref)
    # the contact frequency (two cantilevers linked by the pin) is taken from the FE model
    jm = joint_modes(model, 1)
    f1 = jm.f_contact
    k = (sp.rho * A * L_ref / 4) * (2 * np.pi * f1) ** 2  # does not enter: impact only
    imp = Impact((sp.length - L_ref) / L_ref, f_ref, f_other, sp.restitution)
    kw = dict(peak=model.analysis.amplitude, mechanisms=[imp], n_cycles=1000, delta_sl=delta_sl)
    s = predict_single_joint(sp.eps, f_ref, f1, k, energy="bilinear", **kw)
    assert s.ended
    # the single joint ends at contact; the structure goes on floating (without loss, or
    # decaying by structural damping alone)
    # the pin is a bridge: its two sides are the whole beam and carry the whole mode
    # (share 1); the side-mass estimate (m_a + m_b)/m* would give 0.989, the shape of the
    # pinned pair against the two free cantilevers' (docs/decay.md)
    inp = decay_input(model, jm, impact_law="paper")
    # the structure's contact point is the clearance mapped to the reference DOF by the
    # FE mode's shape ratio: eigenvector round-off, measured 4.9e-13 to 7.0e-13 relative
    # across OpenBLAS kernels (Haswell, Sandybridge, Prescott); 1e-10 leaves a wide margin
    eps_ref = inp.joints[0].eps_ref
    np.testing.assert_allclose(eps_ref, sp.eps, rtol=1e-10)
    # the structure's contact cycles: those starting above its contact point. Two
    # computations of a cycle count agree within one cycle (a peak may land within
    # round-off of eps); measured equal on every kernel tried. Compare the shared prefix.
    n_d = int(np.count_nonzero(d.peak_start > eps_ref))
    assert abs(n_d - s.n_cycles) <= 1
    assert d.n_cycles > n_d
    if delta_sl == 0.0:
        # after the last contact the floating mode repeats one lossless cycle and stops
        assert d.stop_reason == "no_loss" and d.n_cycles == n_d + 1  # one computation
    n = min(n_d, s.n_cycles)
    if delta_sl > 0:
        paper = predict_single_joint(sp.eps, f_ref, f1, k, **kw)
        m = min(n, paper.n_cycles)
        assert np.max(np.abs(paper.peak_m[:m] / d.peak_m[:m] - 1)) > 0.02  # measured 8 %
    assert inp.impact_share.tolist() == [1.0] and inp.joints[0].impact_psi == 1.0
    np.testing.assert_allclose((jm.m_a + jm.m_b) / jm.m_star_contact, 1.0, rtol=2e-2)  # 1.1 %
    # brief's 1 %; measured 1.4e-5 with 20 elements (FE sides vs Euler beams)
    np.testing.assert_allclose(d.peak_m[: n - 1], s.peak_m[: n - 1], rtol=1e-2)
    np.testing.assert_allclose(d.freq_hz[:n], s.freq_hz, rtol=1e-2)
    if n_d == s.n_cycles:
        # the same last contact cycle: the opening times agree (a cycle apart they
        # would differ by a period, ~4 %)
        np.testing.assert_allclose(d.switch_t_s[0], s.t_s[-1], rtol=1e-2)
    # the last contact cycle: the single stepper ends it at the clearance (a = 0: its
    # overshoot coordinate cannot go inside); the structure lets that cycle's structural
    # loss take the peak on below eps, by about xi_SL V / F(eps) (measured 1.6 % of eps)
    assert s.peak_m[-1] == sp.eps  # set, not computed: the stepper ends with a = 0, eps + 0
    xi_sl = 1 - (1 - delta_sl) ** 2
    # measured against that contact point, not sp.eps: the stepper snaps a peak within
    # 8 ulp above it onto it (decay.structure), so it is never more than 8 ulp above
    drop = eps_ref - d.peak_m[n_d - 1]
    assert -8 * math.ulp(eps_ref) <= drop <= 1e-12 + 1.5 * xi_sl * sp.eps


def test_a_peak_an_ulp_above_the_contact_point_is_not_contact(tmp_path) -> None:
    # configuration 2 with 40 elements: the last impact drop ends on eps and the energy
    # balance returns eps + 1 ulp; without the snap the pin counted as in contact for one
    # more cycle (its opening time 5.5 % late against the single-joint stepper)
    import dataclasses

    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.from_model import predict_decay

    files = write_structure_files("paper-config2", tmp_path / "c2", options={"elements": 40})
    m = jointnet.load(files["model"])
    an = dataclasses.replace(m.analysis, amplitude_floor=None, delta_sl=0.0)
    d = predict_decay(dataclasses.replace(m, analysis=an), 1)
    last = int(np.flatnonzero(d.contact[:, 0])[-1])
    # the cycle that ends on eps_ref is the last in contact (eps_ref is eps = 1 mm to the
    # FE eigenvectors' rounding, measured 2e-12)
    np.testing.assert_allclose(d.peak_m[last], 1e-3, rtol=1e-9)
    assert not d.contact[last + 1 :, 0].any()
    # nothing is lost after it: the energy balance returns the same peak to 8 ulp (the
    # stepper's own snap width); 4e-15 is 18 ulp
    np.testing.assert_allclose(d.peak_m[last + 1 :], d.peak_m[last], rtol=4e-15)
    # the opening time is the end of that cycle: the same sum of periods, to a few ulp of t
    np.testing.assert_allclose(d.switch_t_s[0], d.t_s[last], rtol=4e-15)


def test_impact_drop_stops_at_each_contact_point_within_a_cycle() -> None:
    # a linear law (f constant) and three impact joints closing at 1.0, 1.05, 1.1 mm with
    # gradients large enough that one cycle's drop passes all three contact points
    m, f = 1.0, 10.0
    k = m * (2 * np.pi * f) ** 2
    eps = np.array([1.0e-3, 1.05e-3, 1.1e-3])
    law = force_law(eps, [k] * 4, m)
    imps = [Impact(1.0, 5.0, 40.0, 0.0), Impact(0.8, 5.0, 35.0, 0.0), Impact(0.6, 5.0, 30.0, 0.0)]
    joints = [
        JointDecayInput(f"j{i}", e, e, impact=imp)
        for i, (e, imp) in enumerate(zip(eps, imps, strict=True))
    ]
    w0 = 1.2e-3
    d = step_decay(ModeDecayInput(law, joints), w0, cycles=5)
    c = np.array(
        [
            decrement_gradient(e, imp.mass_ratio, 5.0, imp.f_b, 0.0)
            for e, imp in zip(eps, imps, strict=True)
        ]
    )
    # independent: the peak falls at sum C/f of the joints still in contact
    s3 = (w0 - eps[2]) / (c.sum() / f)
    s2 = (eps[2] - eps[1]) / (c[:2].sum() / f)
    s1 = (eps[1] - eps[0]) / (c[0] / f)
    assert s1 + s2 + s3 < 1.0  # the drop passes every contact point in cycle 1
    np.testing.assert_allclose(d.peak_m[0], eps[0], rtol=1e-12)  # stops at the last one
    tau = np.array([s1 + s2 + s3, s2 + s3, s3])
    share = tau * c / np.sum(tau * c)
    np.testing.assert_allclose(  # per-joint drops tau_j C_j / f; rounding only
        d.xi_joint[0] / d.xi_joint[0].sum(), share, rtol=1e-12
    )
    # linear law, no other loss: the energy drop is F(mean) x drop, Eq. (32) generalised
    v0, v1 = 0.5 * k * w0**2, 0.5 * k * eps[0] ** 2
    np.testing.assert_allclose(d.xi[0], 1 - v1 / v0, rtol=1e-12)  # exact for a linear law
    assert d.stop_reason == "no_loss"  # then no joint is in contact and nothing is lost


def test_fe_configurations_against_the_single_joint_examples(tmp_path) -> None:
    """The FE models of jointnet.paper.models against jointnet.paper.cases, one definition."""
    import dataclasses

    import jointnet
    from jointnet import paper as P
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.from_model import decay_input, predict_decay
    from jointnet.reduction import joint_modes

    # configuration 1, small clearance: the same problem in both, with the force law's
    # period (Eq. 3 as printed; the default's crossing speed: the test above)
    case = P.case_from_config(P.configuration("paper-config1-small-clearance"))
    s = P.predict_case(case)
    files = write_structure_files("paper-config1-small-clearance", tmp_path / "c1")
    m = jointnet.load(files["model"])
    m = dataclasses.replace(m, analysis=dataclasses.replace(m.analysis, amplitude_floor=None))
    inp = decay_input(m, joint_modes(m, 1), 1, impact_law="paper")
    inp = dataclasses.replace(inp, measured_period=False)
    d = step_decay(inp, float(m.analysis.amplitude), cycles=case.n_cycles or 1000)
    n = min(d.n_cycles, s.n_cycles)
    assert abs(d.n_cycles - s.n_cycles) <= 1  # two computations of a count: within one
    # brief's 1 %; measured 3.7e-8 (40 elements against the Euler-beam mode)
    np.testing.assert_allclose(d.peak_m[:n], s.a_m[:n] + case.peak_offset, rtol=1e-2)
    np.testing.assert_allclose(d.freq_hz[:n], s.freq_hz[:n], rtol=1e-2)
    # configuration 2, impact only: the example reads the reference as the tips' mass
    # centre (peak = a, f0 = f1), the FE model as the pin node (peak = a + eps, f0 of the
    # floating half); the linear envelope's slope is C in both (Eq. 27)
    case = P.case_from_config(P.configuration("paper-config2", delta_sl=0.0))
    s = P.predict_case(case)
    files = write_structure_files("paper-config2", tmp_path / "c2")
    m = jointnet.load(files["model"])
    m = dataclasses.replace(
        m, analysis=dataclasses.replace(m.analysis, delta_sl=0.0, amplitude_floor=None)
    )
    d = predict_decay(m, 1, calibration=case.mechanisms[0].calibration, impact_law="paper")
    tw = np.concatenate(([0.0], d.t_s))
    ww = np.concatenate(([d.peak0], d.peak_m))
    live = ww > 1.5 * case.clearance
    slope_fe = np.polyfit(tw[live], ww[live], 1)[0]
    ta = np.concatenate(([0.0], s.t_s))[:-1]
    aa = np.concatenate(([s.a0], s.a_m))[:-1]
    slope_single = np.polyfit(ta, aa, 1)[0]
    np.testing.assert_allclose(slope_fe, slope_single, rtol=1e-2)  # brief's 1 %; measured 8e-8


# --- the pair's share of the mode (energy-consistent impact, docs/decay.md §1) -----------


def test_impact_share_is_the_pairs_kinetic_energy_share_capped_at_one() -> None:
    from jointnet.decay.inputs import impact_gradient_ref, impact_share

    m_star = 2.0
    # (m_a + m_b) psi^2 / m*: 0.3 * 0.25 / 2; capped at 1; a bridge holds the whole mode
    s = impact_share([0.1, 30.0, 0.1, 0.1], [0.2, 30.0, 0.2, 0.2], [0.5, 0.5, 0.0, 0.5],
                     m_star, [False, False, False, True])  # fmt: skip
    # 3 roundings of decimal inputs: 4e-15 is ~18 ulp
    np.testing.assert_allclose(s, [0.0375, 1.0, 0.0, 1.0], rtol=4e-15)
    assert float(impact_share(np.inf, 1.0, 0.1, m_star)) == 1.0  # a wall on one side
    # sides capped at the structure's mass M: (min(m_a, M) + min(m_b, M)) psi^2 / m*
    np.testing.assert_allclose(  # rounding only
        impact_share(0.5, 1e5, 0.5, m_star, m_cap=3.0),
        3.5 * 0.25 / m_star,
        rtol=4e-15,  # ~18 ulp
    )
    # below the cap the energy per cycle is (m_a + m_b) omega^2 u C / f with u = psi A:
    # C_ref = s C / psi = (m_a + m_b) psi C / m*
    c = 3e-3
    np.testing.assert_allclose(  # the same product reordered: rounding only
        impact_gradient_ref(c, s[0], 0.5),
        0.3 * 0.5 * c / m_star,
        rtol=4e-15,  # ~18 ulp
    )


def _pair_mode(shares, psi=0.5, eps_ref=1e-3, f1=10.0, m=1.0):
    """A mode with one impact joint per entry of ``shares``, all at the same place."""
    k1 = m * (2 * np.pi * f1) ** 2
    n = len(shares)
    law = force_law([eps_ref] * n, [0.0] * n + [k1], m)
    imp = Impact(0.6, 8.0, 14.0, 0.0)
    joints = [
        JointDecayInput(f"j{i}", psi * eps_ref, eps_ref, impact=imp, impact_psi=psi,
                        impact_share=float(s))
        for i, s in enumerate(shares)
    ]  # fmt: skip
    return ModeDecayInput(law, joints)


def test_splitting_a_joint_into_two_half_mass_joints_keeps_the_loss() -> None:
    from jointnet.decay.inputs import impact_share

    # one joint, sides of 0.4 and 0.8 kg, against two at the same place with half the
    # masses each (same mass ratio, same frequencies: the same C): the property the
    # share guarantees below its cap is additivity in the side masses
    psi, m_star = 0.5, 1.0
    whole = float(impact_share(0.4, 0.8, psi, m_star))
    half = float(impact_share(0.2, 0.4, psi, m_star))
    assert whole < 1.0
    np.testing.assert_allclose(2 * half, whole, rtol=4e-15)  # linear below the cap; ~18 ulp
    d1 = step_decay(_pair_mode([whole], psi), 6e-3, cycles=2000)
    d2 = step_decay(_pair_mode([half, half], psi), 6e-3, cycles=2000)
    assert abs(d1.n_cycles - d2.n_cycles) <= 1  # two computations of a count: within one
    n = min(d1.n_cycles, d2.n_cycles)
    np.testing.assert_allclose(d2.peak_m[:n], d1.peak_m[:n], rtol=1e-12)  # same drop; rounding
    np.testing.assert_allclose(  # the two halves share the joint's energy equally
        d2.energy_joint["impact"], 0.5 * d1.energy_joint["impact"][0], rtol=1e-12
    )
    # the old reading (each joint as if its sides held the whole mode) doubles it
    d_old = step_decay(_pair_mode([1.0, 1.0], psi), 6e-3, cycles=2000)
    assert d_old.t_s[np.argmax(d_old.peak_m <= 3e-3)] < 0.6 * d1.t_s[np.argmax(d1.peak_m <= 3e-3)]


def test_a_pair_with_a_vanishing_share_dissipates_vanishingly_little() -> None:
    from jointnet.decay.inputs import impact_share

    m_star, psi, eps_ref, f1, w0 = 1.0, 0.4, 1e-3, 10.0, 6e-3
    # Eq. (28) at the joint's own clearance psi eps_ref, the paper's constants
    c = decrement_gradient(psi * eps_ref, 0.6, 8.0, 14.0, 0.0)
    for m_sides in (1e-3, 1e-6, 1e-9):
        s = float(impact_share(m_sides / 3, 2 * m_sides / 3, psi, m_star))
        np.testing.assert_allclose(s, m_sides * psi**2 / m_star, rtol=4e-15)  # rounding: ~18 ulp
        d = step_decay(_pair_mode([s], psi, eps_ref, f1), w0, cycles=5)
        # the first cycle's loss factor is the paper's 2C/(f a) (k0 = 0) times s/psi: the
        # pair's share of the mode, its local drop mapped to the reference; the mean
        # peak moves with the drop, a relative s C/(f psi a) < 1e-3 of it
        a = w0 - eps_ref
        f = transition_frequency(0.0, f1, eps_ref, a)  # Eq. (3): the pin floats freely
        expected = 2.0 * s * c / (psi * f * a)
        np.testing.assert_allclose(d.xi_mechanism["impact"][0], expected, rtol=1e-3)
    # psi -> 0 (the joint does not move in the mode): the share falls as psi^2 and the
    # reference gradient C s/psi as psi, whatever the masses below the cap
    s = impact_share(0.5, 0.5, np.array([1e-2, 1e-4]), m_star)
    np.testing.assert_allclose(s / np.array([1e-2, 1e-4]), [1e-2, 1e-4], rtol=1e-12)


def test_model_shares_are_the_side_masses_share_of_the_contact_mode(tmp_path) -> None:
    """A looped truss: decay_input's C_ref against the shares recomputed from JointModes."""
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.from_model import decay_input
    from jointnet.graph import joint_sides, structural_mass
    from jointnet.reduction import joint_modes
    from jointnet.reduction.joint_modes import joint_rows

    files = write_structure_files(
        "mast", tmp_path / "m", options={"bays": 2, "elements_per_member": 1}
    )
    model = jointnet.load(files["model"])
    jm = joint_modes(model, 1)
    inp = decay_input(model, jm, impact_law="paper")  # the share mapping is Eq. (28)'s
    cs = jm.system.clearance
    q = np.asarray(jm.shape_contact)
    m_total = sum(structural_mass(model))
    n_imp = n_capped = 0
    for p in range(len(jm.joints)):
        jt = inp.joints[p]
        assert not joint_sides(model, int(jm.joints[p])).is_bridge  # every joint in loops
        if jt.impact is None:
            continue
        n_imp += 1
        rel = cs.rel_dof[jm.entries[p]]
        d = jm.delta[p, rel] / np.linalg.norm(jm.delta[p, rel])
        ga, gb = joint_rows(jm.system, int(jm.joints[p]))
        # in contact both sides move together along the clearance entries
        np.testing.assert_allclose(d @ (ga @ q)[rel], d @ (gb @ q)[rel], atol=1e-9)
        psi = abs(d @ (gb @ q)[rel])
        # the sides as lumped masses at the joint, capped at the structure's mass
        m_a, m_b = min(jm.m_a[p], m_total), min(jm.m_b[p], m_total)
        n_capped += max(jm.m_a[p], jm.m_b[p]) > m_total
        np.testing.assert_allclose(  # Eq. (28)'s ratio of the capped masses; rounding
            jt.impact.mass_ratio, min(m_a, m_b) / max(m_a, m_b), rtol=1e-12
        )
        est = (m_a + m_b) * psi**2 / jm.m_star_contact
        c_own = jt.impact.gradient(float(np.nanmax(jm.eps[p])))
        expected = min(est, 1.0) * c_own / psi
        np.testing.assert_allclose(  # same numbers, different order: rounding
            inp.impact_gradient_ref[p], expected, rtol=1e-9
        )
        # never more than the old reading's whole-mode share would give at the same psi
        assert inp.impact_gradient_ref[p] <= c_own / psi * (1 + 1e-12)
    assert n_imp > 10 and n_capped > 0
    assert np.all((inp.impact_share >= 0) & (inp.impact_share <= 1))
    assert 0 < np.count_nonzero(inp.impact_share < 1)


def _time_to(t, w, w0, frac):
    """First time the peak envelope (linear between cycle peaks) reaches ``frac w0``."""
    t = np.concatenate(([0.0], t))
    w = np.concatenate(([w0], w))
    i = int(np.argmax(w <= frac * w0))
    assert w[i] <= frac * w0
    return t[i - 1] + (t[i] - t[i - 1]) * (w[i - 1] - frac * w0) / (w[i - 1] - w[i])


@pytest.mark.slow
def test_looped_mast_decay_against_the_time_domain_reference(tmp_path) -> None:
    """2-bay hinged mast (24 clearance pins in loops): prediction against jointnet.sim."""
    import dataclasses

    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.from_model import decay_input
    from jointnet.reduction import joint_modes
    from jointnet.sim.penalty import simulate

    files = write_structure_files("mast", tmp_path / "m", options={"bays": 2})
    model = jointnet.load(files["model"])
    w0 = float(model.analysis.amplitude)
    th = simulate(model, mode=1, cycles=300)
    t50_sim = _time_to(th.peak_t[1:], th.peak_w[1:], w0, 0.5)
    jm = joint_modes(model, 1)
    inp = decay_input(model, jm, impact_law="paper")  # Eq. (28)'s share mapping
    d = step_decay(inp, w0, cycles=1000)
    t50 = _time_to(d.t_s, d.peak_m, w0, 0.5)
    # the old reading: every pair as if it held the whole mode (s = 1, psi = eps/eps_ref)
    old = ModeDecayInput(
        inp.law,
        [dataclasses.replace(j, impact_psi=None, impact_share=1.0) for j in inp.joints],
        delta_sl=inp.delta_sl,
    )
    d_old = step_decay(old, w0, cycles=1000)
    t50_old = _time_to(d_old.t_s, d_old.peak_m, w0, 0.5)
    # measured: simulation 0.116 s, this reading 0.171 s (+48 %), the old one 0.040 s
    # (-65 %), in log ratio 0.39 against 1.06 (docs/decay.md §1.2); the bound leaves room
    # for the simulation's settings, not for the old reading
    assert abs(math.log(t50 / t50_sim)) < 0.6
    assert abs(math.log(t50_old / t50_sim)) > 2 * abs(math.log(t50 / t50_sim))


def test_constricted_loss_scalar_equals_the_vectorised_one() -> None:
    # the stepper sums the first few constricted joints in plain floats: same numbers
    from jointnet.decay.inputs import (
        _constricted_loss,
        _constricted_loss_scalar,
        _ConstrictedGroup,
    )

    rng = np.random.default_rng(3)
    k = 200
    g = _ConstrictedGroup(
        index=np.arange(k), eps_ref=np.zeros(k), mu=rng.uniform(0.1, 0.5, k),
        b=rng.uniform(5e-3, 3e-2, k), h=rng.uniform(1e-3, 1e-2, k),
        n=rng.uniform(1e5, 5e7, k), E=rng.uniform(5e10, 2e11, k),
        I=rng.uniform(1e-11, 1e-9, k), l=rng.uniform(1e-3, 3e-2, k),
        mpa=rng.uniform(10, 5e3, k), fpa=rng.uniform(10, 5e4, k),
    )  # fmt: skip
    a = rng.uniform(-1e-3, 5e-2, k)  # some negative: no contact, no loss
    vec = _constricted_loss(a, g)
    fields = ("mu", "b", "h", "n", "E", "I", "l", "mpa", "fpa")
    rows = [tuple(getattr(g, f)[i] for f in fields) for i in range(k)]
    sca = [_constricted_loss_scalar(a[i], rows[i]) for i in range(k)]
    assert np.count_nonzero(vec) > 20 and np.count_nonzero(vec == 0) > 20  # both branches
    # the same arithmetic, measured bit-equal; 1e-13 (450 ulp) leaves room for numpy's
    # SIMD ufuncs (<= 4 ulp) amplified by Eq. (23)'s cancellation. The zero branches (a < 0
    # and the slip onset) sit >= 1e-9 from their sign change here, far beyond rounding
    np.testing.assert_allclose(sca, vec, rtol=1e-13, atol=0)
