"""Tests of the whole-structure time-domain reference (jointnet.sim.penalty & co).

References that do not come from the code under test: the exact period of the
bilinear oscillator (Eq. 2, jointnet.laws.transition_frequency, which was itself checked
against a direct integration, docs/theory.md §R1), the exact contact duration of a harmonic
arc, static condensation (exact for Craig-Bampton), a clamped beam's sag under its own
weight (q L^4 / 8 EI), the FE eigen-solver, and the amplitude ratio 1 - delta_SL that
defines structural damping.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg
from frames import (
    _Builder,
    _jtype,
    configuration_1,
    configuration_2,
    truss_mast,
)

from jointnet.errors import InputError
from jointnet.fe import assemble, with_contact
from jointnet.laws import transition_frequency
from jointnet.model import (
    Analysis,
    Joint,
    JointType,
    Material,
    Model,
    PointMass,
    Reference,
    Section,
    Support,
)
from jointnet.modes import solve_modes
from jointnet.sim.extract import fit_linear_envelope
from jointnet.sim.joint_forces import contact_stiffness
from jointnet.sim.penalty import initial_state, simulate
from jointnet.sim.reduced import craig_bampton

AL = Material("al", 70e9, 26.3e9, 2700.0)


def bilinear_model(*, k_ratio=3.0, eps=1e-3, mass=2.0, e=1.0, amplitude=3e-3) -> Model:
    """Eq. (1) as an FE model: a point mass on an axial bar, stopped by a gap joint.

    Node 1 (the mass) hangs on a bar from the clamped node 0; the joint ties it to the
    clamped node 2 through a translational clearance along x with the user contact
    stiffness ``k_ratio`` times the bar's. One reduced DOF: exactly the bilinear
    oscillator with f0 from the bar and f1 from bar + contact spring.
    """
    A, L = 1e-6, 1.0
    sec = Section("bar", "al", "general", A, 1e-12, 1e-12, 2e-12)
    jt = JointType(
        "gap",
        "clearance",
        np.array([0, 0, 1.0]),
        ("clearance",) + ("rigid",) * 5,
        np.array([eps, 0, 0, 0, 0, 0]),
        np.zeros(6),
        k_ratio * AL.E * A / L,
        {"e": e},
    )
    return Model(
        nodes=np.array([[0, 0, 0], [L, 0, 0], [L, 0, 0.0]]),
        node_ids=np.arange(1, 4),
        elements=np.array([[0, 1]]),
        element_section=np.zeros(1, int),
        sections=(sec,),
        materials={"al": AL},
        supports=(Support("s", np.array([0, 2]), (True,) * 6),),
        masses=(PointMass("m", np.array([1]), mass, np.zeros(3)),),
        joint_types={"gap": jt},
        joints=(Joint("gap", "gap", 2, 1, np.eye(3)),),
        analysis=Analysis(reference=Reference(1, 0), amplitude=amplitude),
    )


def unequal_config2(*, x_pin=0.45, e=0.0, amplitude=3e-3, n_el=20, eps=1e-3) -> Model:
    """The paper's configuration 2 with the pin off centre (unequal cantilevers)."""
    b = _Builder()
    left, mid, right = b.node([0, 0, 0.0]), b.node([x_pin, 0, 0.0]), b.node([1.0, 0, 0.0])
    n1 = max(2, round(n_el * x_pin))
    b.member(left, mid, n1, 0)
    mid_b = b.node([x_pin, 0, 0.0])
    b.member(mid_b, right, max(2, n_el - n1), 0)
    d, t = 0.02, 0.003
    sec = Section(
        "beam",
        "al",
        "rectangle",
        d * t,
        t * d**3 / 12,
        d * t**3 / 12,
        d * t**3 / 3 * (1 - 0.63 * t / d),
        None,
        None,
        np.array([0, 1.0, 0]),
    )
    jt = _jtype("pin", ("rigid", "clearance", "rigid", "rigid", "rigid", "free"), eps)
    jt = dataclasses.replace(jt, params={"e": e})
    b.joints = [Joint("pin", "pin", mid, mid_b, np.eye(3))]
    m = b.model(
        [sec],
        {"pin": jt},
        [Support("ends", np.array([left, right]), (True,) * 6)],
        Reference(mid, 1),
    )
    return dataclasses.replace(m, analysis=dataclasses.replace(m.analysis, amplitude=amplitude))


def _bilinear_f0_f1(model: Model) -> tuple[float, float]:
    s = assemble(model)
    k1, m = s.K.toarray()[0, 0], s.M.toarray()[0, 0]
    k0 = with_contact(s, [False]).K.toarray()[0, 0]
    return math.sqrt(k0 / m) / (2 * math.pi), math.sqrt(k1 / m) / (2 * math.pi)


@pytest.mark.parametrize("method", ["explicit", "implicit"])
@pytest.mark.parametrize("peak_over_eps", [1.5, 3.0, 10.0])
def test_bilinear_frequency_matches_eq2(peak_over_eps, method):
    eps = 1e-3
    model = bilinear_model(eps=eps, amplitude=peak_over_eps * eps)
    f0, f1 = _bilinear_f0_f1(model)
    h = simulate(model, cycles=6, method=method)
    expected = transition_frequency(f0, f1, eps, (peak_over_eps - 1.0) * eps)
    # Eq. (2) is exact for this one-DOF model; 1e-4 leaves room for the integrator
    # (explicit, rtol 1e-7: measured < 5e-6; implicit, 400 steps per cycle: its phase
    # error (2 pi / 400)^2 / 12 = 2e-5, measured 1.7e-5) and the Hermite peak location.
    np.testing.assert_allclose(h.freq_hz, expected, rtol=1e-4)
    # Elastic contact (e = 1, no dashpot): no loss, the peaks stay put.
    np.testing.assert_allclose(h.peak_w, peak_over_eps * eps, rtol=1e-4)  # same tolerance


def test_bilinear_contact_intervals_are_the_harmonic_arcs():
    eps, peak = 1e-3, 3e-3
    model = bilinear_model(eps=eps, amplitude=peak)
    s = assemble(model)
    k1, m = s.K.toarray()[0, 0], s.M.toarray()[0, 0]
    k0 = s.K_struct.toarray()[0, 0]
    # In contact the mass moves harmonically about eps (1 - k0/k1) with omega1.
    centre = eps * (1.0 - k0 / k1)
    arc = 2.0 * math.acos((eps - centre) / (peak - centre)) / math.sqrt(k1 / m)
    h = simulate(model, cycles=3)
    iv = h.contact_intervals[0]
    assert iv.shape[0] >= 5  # two contacts per cycle (both sides of the clearance)
    # Contact onsets are located by root-finding on the dense output: 1e-5 relative.
    np.testing.assert_allclose(iv[1:, 1] - iv[1:, 0], arc, rtol=1e-5)
    np.testing.assert_allclose(iv[0, 1], arc / 2, rtol=1e-5)  # released mid-contact
    np.testing.assert_allclose(h.last_contact_t[0], iv[-1, 1], rtol=0)  # by definition


def test_craig_bampton_static_condensation_is_exact():
    model = truss_mast(bays=2)
    system = assemble(model)
    cb = craig_bampton(system, n_modes=4)
    cs = system.clearance
    rng = np.random.default_rng(1)
    f_r = rng.normal(size=cs.k)
    f = cs.B @ f_r
    q_full = scipy.sparse.linalg.spsolve(system.K.tocsc(), f)
    Kc = np.array(cb.K)
    Kc[np.arange(cb.n_r), np.arange(cb.n_r)] += cs.k_contact
    z = np.linalg.solve(Kc, np.asarray(cb.V).T @ f)
    # Loads on the boundary only: Craig-Bampton is exact up to round-off (the penalty
    # contact stiffness 1e8 K_cc costs about 8 digits of conditioning).
    np.testing.assert_allclose(
        np.asarray(cb.V) @ z, q_full, rtol=0, atol=1e-6 * np.abs(q_full).max()
    )


def test_reduced_models_do_not_depend_on_earlier_eigensolves():
    # ARPACK's own random start persists between calls: without a fixed v0 the same
    # model's modes differed at the solver tolerance from one call to the next, which
    # the contact simulation then amplifies. 2,000 DOF: the sparse (ARPACK) path.
    system = assemble(truss_mast(bays=8, n_el=3, width=0.8))
    a = craig_bampton(system, n_modes=12)
    scipy.sparse.linalg.eigsh(system.K, k=3, M=system.M, sigma=0.0)  # moves ARPACK's seed
    b = craig_bampton(system, n_modes=12)
    np.testing.assert_array_equal(np.asarray(a.V), np.asarray(b.V))  # the same, bit for bit
    np.testing.assert_array_equal(np.asarray(a.K), np.asarray(b.K))
    from jointnet.reduction import joint_modes

    j1 = joint_modes(system, sides=False)
    scipy.sparse.linalg.eigsh(system.K, k=3, M=system.M, sigma=0.0)
    j2 = joint_modes(system, sides=False)
    np.testing.assert_array_equal(j1.f_noncontact, j2.f_noncontact)


@pytest.mark.parametrize("builder", [configuration_1, truss_mast])
def test_craig_bampton_frequencies_converge_from_above(builder):
    # Joint springs of the order of the structure's own stiffness (well conditioned);
    # the same springs in the full model and in the reduced one.
    system = assemble(builder())
    cs = system.clearance
    k = system.K_struct.diagonal()[cs.q_index]
    full = dataclasses.replace(
        system, K=(system.K_struct + cs.B @ scipy.sparse.diags(k) @ cs.B.T).tocsr()
    )
    f_fe = solve_modes(full, 2).freq_hz[:2]
    prev = None
    for n in (4, 8, 16):
        cb = craig_bampton(system, n_modes=n)
        K = np.array(cb.K)
        K[np.arange(cb.n_r), np.arange(cb.n_r)] += k
        f = np.sqrt(scipy.linalg.eigh(K, cb.M, eigvals_only=True)[:2]) / (2 * np.pi)
        # Rayleigh-Ritz: never below the full model (1e-9: eigen-solver round-off).
        assert np.all(f >= f_fe * (1 - 1e-9))
        if prev is not None:  # more modes, a larger subspace: never higher
            assert np.all(f <= prev * (1 + 1e-9))
        prev = f
    # 16 fixed-interface modes + constraint modes: the first two modes to 1e-4.
    np.testing.assert_allclose(prev, f_fe, rtol=1e-4)


def test_contact_stiffness_meets_its_tolerance_and_scales_as_one_over_k():
    cb = craig_bampton(configuration_1(n_el=20), n_modes=6)
    user = np.array([np.nan])
    k3, a3, e3 = contact_stiffness(cb, user, tol=1e-3, hardness=0.0)
    k4, a4, e4 = contact_stiffness(cb, user, tol=1e-4, hardness=0.0)
    assert e3 <= 1e-3 and e4 <= 1e-4
    # error ~ A / alpha: ten times the tolerance, ten times the stiffness (within the
    # 0.3-1 x tol window that the search accepts).
    assert 3.0 < a4 / a3 < 30.0


def test_structural_damping_gives_the_decrement():
    # Symmetric configuration 2: the pin never opens in mode 1 (pure fixed-interface mode).
    model = configuration_2()
    model = dataclasses.replace(
        model, analysis=dataclasses.replace(model.analysis, amplitude=1e-3, delta_sl=0.02)
    )
    h = simulate(model, cycles=5, n_modes=4)
    # delta_SL is the paper's 1 - a1/a0 per cycle; modal damping of that mode gives it
    # up to the integrator's tolerance.
    np.testing.assert_allclose(h.delta_paper, 0.02, rtol=1e-3)
    assert not h.contact_intervals[0].size


def test_gravity_preload_seats_the_joint():
    # Configuration 1 with gravity across the beam: the root rotates onto its seat
    # (theta0 L) and the cantilever sags by q L^4 / (8 E I).
    L, theta0, d, t, n_el = 0.5, 0.02, 0.02, 0.002, 20
    model = configuration_1(L=L, theta0=theta0, d=d, t=t, n_el=n_el)
    g = 9.81
    model = dataclasses.replace(
        model,
        analysis=dataclasses.replace(model.analysis, gravity=np.array([-g, 0, 0]), amplitude=0.02),
    )
    h = simulate(model, t_end=1e-3, n_modes=4, contact_tol=1e-6)
    q = AL.rho * d * t * g
    sag = q * L**4 / (8 * AL.E * (d * t**3 / 12))
    # Hermite beams are exact at the nodes for a uniform load; the finite contact
    # stiffness (frequency tolerance 1e-6) softens the seat by about 1e-6 of the sag.
    np.testing.assert_allclose(h.w_centre, -(theta0 * L + sag), rtol=1e-5)


def test_initial_state_is_the_pressed_contact_shape():
    cb, z0 = initial_state(configuration_1(n_el=10), amplitude=0.015, n_modes=3)
    np.testing.assert_allclose(cb.ref @ z0, 0.015, rtol=1e-12)  # the solve's constraint
    assert abs(z0[0]) > 0.02  # past theta0: the joint starts in contact


def test_static_paths_agree():
    # The active-set iteration and the energy minimisation (its fallback when the
    # contact set cycles) solve the same piecewise-linear static problem.
    from jointnet.sim.setup import _setup
    from jointnet.sim.static import _static, _static_energy

    st = _setup(truss_mast(bays=2), 1, 5e-3, 4, None, 1e-3)
    cb, jf = st.cb, st.jf
    K = np.array(cb.K)
    K[np.arange(cb.n_r), np.arange(cb.n_r)] += jf.k_contact
    phi = scipy.linalg.eigh(K, cb.M)[1][:, 0]
    p = np.asarray(cb.M) @ (phi / (cb.ref @ phi))
    za, sa = _static(cb, jf, np.asarray(cb.gravity), p=p, target=5e-3)
    ze, se = _static_energy(cb, jf, np.asarray(cb.gravity), p, 5e-3)
    # Both converge to round-off of the contact penalty's conditioning (measured 1e-11).
    np.testing.assert_allclose(ze, za, rtol=0, atol=1e-8 * np.abs(za).max())
    np.testing.assert_allclose(se, sa, rtol=1e-8)  # same reason


def test_unequal_configuration_2_has_a_linear_impact_envelope():
    model = unequal_config2(e=0.0)
    h = simulate(model, cycles=40, n_modes=4)
    a = h.amplitude
    # The impacting part: peaks above 40 % of the start (later the cantilevers separate).
    sel = a > 0.4 * a[0]
    fit = fit_linear_envelope(h.peak_t[sel], a[sel])
    # Eq. (27): a straight line. The reference rattles (higher modes), so the points
    # scatter about it; R^2 = 0.96 measured (docs/simulate.md).
    assert fit.r2 > 0.9, fit
    assert fit.slope_c > 0
    assert h.contact_intervals[0].size


def test_explicit_and_implicit_integrators_agree_on_impacts():
    model = unequal_config2(e=0.0)
    he = simulate(model, cycles=2, n_modes=2, method="explicit")
    hi = simulate(model, cycles=2, n_modes=2, method="implicit")
    # Two independent integrators through the same impacts. Before the rattling of the
    # higher modes makes the histories diverge, the cycle frequencies and peaks agree to
    # the implicit method's phase error with resolved contacts (measured 1e-4 .. 6e-4).
    np.testing.assert_allclose(hi.freq_hz, he.freq_hz, rtol=2e-3)
    # The peaks carry the impact losses, which depend on how each contact's rebound is
    # resolved: 2.1e-3 measured.
    np.testing.assert_allclose(hi.peak_w, he.peak_w, rtol=5e-3)
    assert he.settings["integrator"] == "explicit" and hi.settings["integrator"] == "implicit"


def test_wall_time_stops_cleanly():
    h = simulate(configuration_1(n_el=10), amplitude=0.015, cycles=1000, n_modes=6, wall_time=0.2)
    assert h.stopped_early and h.stop_reason == "wall_time"
    assert h.t.size == h.w.size and h.t.size > 1
    assert h.peak_t.size == h.freq_hz.size + 1


def test_samples_are_bounded():
    h = simulate(bilinear_model(), cycles=20, max_samples=100)
    assert h.t.size <= 100
    assert np.all(np.diff(h.t) > 0)
    assert h.n_cycles == 20


def test_progress_bar_runs():
    h = simulate(bilinear_model(), cycles=2, progress=True)
    assert h.n_cycles == 2


def test_bad_input_is_named():
    model = bilinear_model()
    no_amp = dataclasses.replace(
        model, analysis=dataclasses.replace(model.analysis, amplitude=None)
    )
    with pytest.raises(InputError, match="amplitude"):
        simulate(no_amp)
    with pytest.raises(InputError, match="mode"):
        simulate(model, mode=0)
    with pytest.raises(InputError, match="cycles"):
        simulate(model, cycles=0)


@pytest.mark.slow
def test_frequency_and_decay_converge_in_the_modes_kept():
    # docs/simulate.md, "Convergence in the number of modes kept".
    from jointnet.validation import time_to_fraction

    model = unequal_config2(e=0.0)
    model = dataclasses.replace(model, analysis=dataclasses.replace(model.analysis, delta_sl=0.01))
    out = {}
    for n in (8, 16):
        h = simulate(model, n_modes=n)
        out[n] = (h.freq_hz[:10].mean(), time_to_fraction(h.peak_t, h.amplitude, 0.5))
    # Frequency: converged to the scatter of the rattling cycles (measured 8e-3 on this
    # 20-element beam, 4e-4 on the paper's configuration 2 example).
    np.testing.assert_allclose(out[16][0], out[8][0], rtol=2e-2)
    # Decay: impacts excite higher modes whose phases change each impact's loss; t50
    # scatters by about 7 % from 8 modes on (docs/simulate.md): 15 % bound.
    np.testing.assert_allclose(out[16][1], out[8][1], rtol=0.15)


def test_motion_settled_off_the_centre_stops_as_no_crossing(tmp_path) -> None:
    # configuration 1 with a very rough root (mu = 3): friction holds the cantilever off
    # its gravity centre after a few cycles; without the stop the run went on to its wall
    # time integrating a motion that has no more cycles (1,000 s in docs/validation.md)
    import jointnet
    from jointnet.catalogue import write_structure_files
    from jointnet.sim import penalty as S

    files = write_structure_files(
        "paper-config1-small-clearance", tmp_path, options={"elements": 10}
    )
    m = jointnet.load(files["model"])
    jt = {k: dataclasses.replace(v, params={**dict(v.params), "mu": 3.0})
          for k, v in m.joint_types.items()}  # fmt: skip
    h = simulate(dataclasses.replace(m, joint_types=jt), n_modes=4, wall_time=120)
    assert h.stop_reason == "no_crossing" and not h.stopped_early
    assert 2 <= h.n_cycles < 20
    # the last up-crossing in the samples; after it the structure ends held still off its
    # centre (here above it, by friction), and the run stopped one stall span later
    x = h.w - h.w_centre
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    t_up = float(h.t[up[-1] + 1]) if up.size else 0.0
    assert abs(x[-1]) > 0.1 * h.amplitude[-1] and np.ptp(x[-50:]) < 1e-3 * abs(x[-1])
    span = h.settings["t_final_s"] - t_up
    # the stall span is 20 times the last cycle's period between up-crossings (at least
    # the contact period); the samples place each crossing within one sample interval
    # (1/32 of a contact cycle): the period to 2/32 of one, the span to 20 x that + 1/32
    period = max(float(np.diff(h.t[up[-2:] + 1])[0]), 1.0 / h.f_contact_hz)
    tol = (2 * S._STALL_PERIODS + 1) / (32 * h.f_contact_hz)
    np.testing.assert_allclose(span, S._STALL_PERIODS * period, atol=tol)


def test_public_names_stay_where_users_import_them():
    # sim.penalty and sim.exact were split along their stages; what users import from
    # them is the stage modules' own object, not a copy
    from jointnet.sim import events, exact, gaps, history, penalty, setup

    assert penalty.TimeHistory is history.TimeHistory
    assert penalty.history_from is history.history_from
    assert penalty.initial_state is setup.initial_state
    assert penalty.DEFAULT_FLOOR == setup.DEFAULT_FLOOR
    assert exact.GapSystem is gaps.GapSystem and exact.gap_system is gaps.gap_system
    assert exact.integrate_exact is events.integrate_exact and exact.ExactRun is events.ExactRun
    for mod in (penalty, exact):
        assert all(hasattr(mod, name) for name in mod.__all__), mod.__name__
    # the old module name (jointnet.sim.structure) gives the same objects, with a warning
    from jointnet.errors import JointnetDeprecationWarning
    from jointnet.sim import structure

    for name in penalty.__all__:
        with pytest.warns(JointnetDeprecationWarning, match=f"jointnet.sim.penalty.{name}"):
            assert getattr(structure, name) is getattr(penalty, name)
    with pytest.raises(AttributeError):
        _ = structure.no_such_name
