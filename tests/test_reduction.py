"""Per-joint contact / noncontact modes by reduction, checked against closed forms and
against full re-solves (``exact=True``: a new factorisation and eigensolve per state)."""

import numpy as np
import pytest
import scipy.linalg
from frames import (
    AL,
    HINGE,
    _Builder,
    configuration_1,
    configuration_2,
    hex_truss,
    truss_mast,
    tube,
)

import jointnet
from jointnet.fe import assemble
from jointnet.model import JointType, Reference, Support
from jointnet.reduction import joint_modes, nested_states
from jointnet.reduction.joint_modes import contact_vector, joint_rows
from jointnet.reduction.ritz import (
    lowest_eigh,
    nested_cholesky,
    shift_invert,
    small_eig,
    track,
    warm_lowest,
)

BETA1 = 1.8751040687119611  # first root of cos(x) cosh(x) = -1


def cantilever_shape(x, L):
    """First Euler-Bernoulli cantilever mode, normalised to 1 at the tip."""
    b = BETA1 / L
    s = (np.cosh(BETA1) + np.cos(BETA1)) / (np.sinh(BETA1) + np.sin(BETA1))
    phi = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
    tip = np.cosh(BETA1) - np.cos(BETA1) - s * (np.sinh(BETA1) - np.sin(BETA1))
    return phi / tip


def cantilever_freq(E, inertia, rho, A, L):
    return BETA1**2 / (2 * np.pi) * np.sqrt(E * inertia / (rho * A * L**4))


@pytest.fixture(scope="module")
def mast_pair():
    s = assemble(truss_mast(3, n_el=2))
    return s, joint_modes(s), joint_modes(s, exact=True)


@pytest.fixture(scope="module")
def hex_pair():
    s = assemble(hex_truss(n_el=2))
    return s, joint_modes(s), joint_modes(s, exact=True)


def test_lazy_reexport():
    assert jointnet.joint_modes is joint_modes


def test_two_paths_two_result_types(mast_pair):
    # the reduced and the exact path each return their own type (no Optional switch)
    from jointnet.reduction import ExactJointModes, ReducedJointModes

    s, jr, jx = mast_pair
    assert isinstance(jr, ReducedJointModes) and not jr.exact
    assert isinstance(jx, ExactJointModes) and jx.exact
    assert not hasattr(jx, "basis") and not hasattr(jr, "shapes")
    assert len(jr.coords) == jr.joints.size and jx.shapes.shape == (s.n, jx.joints.size)
    for p in range(jr.joints.size):
        a, b = jr.shape(p), jx.shape(p)
        # the same mode (up to sign) by both solvers: measured MAC >= 1 - 2e-7 on this
        # mast (the Ritz basis' shape error); 1e-5 leaves room for other BLAS kernels
        mac = (a @ (s.M @ b)) ** 2 / ((a @ (s.M @ a)) * (b @ (s.M @ b)))
        assert mac > 1 - 1e-5


def test_configuration_1_contact_frequency_and_eps_ref():
    L, theta0, d, t = 0.5, 0.02, 0.02, 0.002
    jm = joint_modes(configuration_1(L=L, n_el=40, theta0=theta0, d=d, t=t))
    A, inertia = d * t, d * t**3 / 12
    f_eb = cantilever_freq(AL.E, inertia, AL.rho, A, L)
    # 40 cubic elements: the FE frequency converges as h^4, ~1e-9 here; 1e-4 is the spec.
    np.testing.assert_allclose(jm.f_contact, f_eb, rtol=1e-4)
    # Released root with k0 = 0: the beam floats as a rigid rotation (the paper's f0 = 0).
    assert jm.mechanism[0] and jm.floating[0]
    assert jm.f_noncontact[0] == 0.0 and jm.k_star[0] == 0.0
    # eps_ref = theta0 * L exactly for a rigid rotation; 1e-3 is the spec.
    np.testing.assert_allclose(jm.eps_ref[0], theta0 * L, rtol=1e-3)
    # Tip-normalised rigid rotation: the root rotates 1/L rad (joint frame e3 = -y).
    # Exact geometry, but the shape comes out of a Ritz problem fed by an ARPACK base
    # solve (random start vector, tol ~1e-10 on the eigenvalue): 1e-8-level scatter seen.
    np.testing.assert_allclose(abs(jm.delta[0, 5]), 1 / L, rtol=1e-7)
    # Side a is the clamped support (cannot move); side b floats with the beam's rotary
    # inertia about the root, rho A L^3 / 3 (consistent mass integrates it exactly).
    assert np.isinf(jm.m_side[0, 0])
    np.testing.assert_allclose(jm.m_side[0, 1], AL.rho * A * L**3 / 3, rtol=1e-9)
    assert jm.f_side[0, 1] == 0.0


def test_configuration_1_joint_moment_and_shear():
    L, d, t = 0.5, 0.02, 0.002
    jm = joint_modes(configuration_1(L=L, n_el=40, d=d, t=t), sides=False)
    A = d * t
    omega = 2 * np.pi * jm.f_contact
    x = np.linspace(0, L, 20001)
    phi = cantilever_shape(x, L)
    # Root shear and moment of free vibration: the inertia load omega^2 rho A phi.
    P = omega**2 * AL.rho * A * np.trapezoid(phi, x)
    M0 = omega**2 * AL.rho * A * np.trapezoid(phi * x, x)
    # Mesh (h^4) and quadrature errors are ~1e-8; 1e-5 leaves room for both.
    np.testing.assert_allclose(jm.P[0], P, rtol=1e-5)
    np.testing.assert_allclose(jm.M0[0], M0, rtol=1e-5)
    # Tip-normalised modal mass of a cantilever: rho A * integral of phi^2.
    np.testing.assert_allclose(
        jm.m_star_contact, AL.rho * A * np.trapezoid(phi**2, x), rtol=1e-6
    )  # mesh convergence h^4 plus quadrature


@pytest.mark.parametrize("exact", [False, True])
def test_configuration_2_sides_are_two_cantilevers(exact):
    L, d, t = 1.0, 0.02, 0.003
    jm = joint_modes(configuration_2(L=L, n_el=40, d=d, t=t), exact=exact)
    A, inertia, half = d * t, d * t**3 / 12, L / 2
    f_cant = cantilever_freq(AL.E, inertia, AL.rho, A, half)
    x = np.linspace(0, half, 20001)
    m_tip = AL.rho * A * np.trapezoid(cantilever_shape(x, half) ** 2, x)
    # 20 elements per half: FE cantilever frequency and modal mass within ~1e-7; the
    # Ritz side problem adds < 1e-5 (measured 3e-6). Spec 1e-3; 1e-5 to catch drift.
    np.testing.assert_allclose(jm.m_side[0], [m_tip, m_tip], rtol=1e-5)
    np.testing.assert_allclose(jm.f_side[0], [f_cant, f_cant], rtol=1e-5)
    np.testing.assert_allclose([jm.m_a[0], jm.m_b[0]], [m_tip, m_tip], rtol=1e-5)
    # The pin transmits no moment about its axis (the paper: M0 = 0).
    assert abs(jm.M0[0]) < 1e-9 * jm.P.max(initial=1.0) + 1e-9


def _check_against_exact(jr, jx, f_tol, nested_tol):
    np.testing.assert_array_equal(jr.joints, jx.joints)
    np.testing.assert_array_equal(jr.floating, jx.floating)
    np.testing.assert_array_equal(jr.mechanism, jx.mechanism)
    np.testing.assert_allclose(jr.f_contact, jx.f_contact, rtol=1e-8)  # penalty 1e-8
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=f_tol)
    # Shape-derived quantities converge as the square root of the eigenvalues: 1e-3.
    np.testing.assert_allclose(jr.k_star, jx.k_star, rtol=1e-3)
    np.testing.assert_allclose(jr.eps_ref, jx.eps_ref, rtol=1e-3)
    np.testing.assert_allclose(jr.mac, jx.mac, atol=1e-3)
    np.testing.assert_allclose(jr.m_side, jx.m_side, rtol=1e-3)  # the spec's target
    np.testing.assert_allclose(jr.f_side, jx.f_side, rtol=1e-3)
    for p in range(jr.joints.size):
        a, b = jr.shape(p), jx.shape(p)
        M = jr.system.M
        mac = (a @ (M @ b)) ** 2 / ((a @ (M @ a)) * (b @ (M @ b)))
        assert mac > 1 - 1e-3  # same shape, up to the Ritz shape error
    ns, nx = nested_states(jr), nested_states(jr, exact=True)
    np.testing.assert_array_equal(ns.order, nx.order)
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=nested_tol)
    np.testing.assert_allclose(ns.k_star, nx.k_star, rtol=nested_tol)


def test_mast_reduced_matches_full_resolves(mast_pair):
    _, jr, jx = mast_pair
    assert jr.joints.size == 15
    # The spec: 1e-4 on f0 for every joint, 1e-3 on the nested states.
    _check_against_exact(jr, jx, 1e-4, 1e-3)


def test_hex_looped_truss_matches_full_resolves(hex_pair):
    _, jr, jx = hex_pair
    assert jr.joints.size == 12
    _check_against_exact(jr, jx, 1e-4, 1e-3)


def test_finite_contact_and_floating_stiffness():
    m = truss_mast(2, n_el=2, k0=50.0, contact_stiffness=5e5)
    s = assemble(m)
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    assert not jr.mechanism.any()
    # Finite springs stay interior: a plain Ritz problem, same spec as the rigid case.
    np.testing.assert_allclose(jr.f_contact, jx.f_contact, rtol=1e-10)
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)
    # Nested states with finite springs: a contact entry's row is not zero on the
    # earlier states' vectors, so the springs enter only as each entry is released.
    ns, nx = nested_states(jr), nested_states(jr, exact=True)
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=1e-3)  # the spec (1.2e-6 seen)


def _arm_model(free=False):
    """A cantilever post with a short arm hinged to its middle (rotational clearance,
    k0 = 0): releasing the hinge lets the arm swing as a mechanism, and a rigid joint
    half-way up the post never switches. ``free``: no support (rigid-body modes)."""
    b = _Builder()
    base = b.node([0, 0, 0.0])
    mid = b.node([0, 0, 0.5])
    top = b.node([0, 0, 1.0])
    b.member(base, mid, 6, 0)
    mid2 = b.joint("weld", "weld", mid, [0, 1.0, 0])
    b.member(mid2, top, 6, 0)
    arm_root = b.joint("arm", "hinge", mid2, [0.6, 0.8, 0])
    b.member(arm_root, b.node([0.15, 0, 0.5]), 3, 1)
    types = {
        "weld": JointType(
            "weld", "rigid", np.array([0, 0, 1.0]), ("rigid",) * 6, np.zeros(6), np.zeros(6)
        ),
        "hinge": JointType(
            "hinge",
            "clearance",
            np.array([0, 0, 1.0]),
            HINGE,
            np.r_[np.zeros(5), 1e-3],
            np.zeros(6),
        ),
    }
    sections = (tube("post", 0.03, 2e-3, [1.0, 0.2, 0]), tube("arm", 0.01, 1e-3, [0, 0, 1.0]))
    supports = () if free else (Support("base", np.array([base]), (True,) * 6),)
    return b.model(sections, types, supports, Reference(top, 0))


def test_mechanism_that_is_not_the_followed_mode():
    s = assemble(_arm_model())
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    np.testing.assert_array_equal(jr.not_switching, [0])  # the weld has no clearance
    assert jr.names == ("arm",)
    assert jr.mechanism[0] and not jr.floating[0]
    assert jx.mechanism[0] and not jx.floating[0]
    assert jr.f_noncontact[0] > 0.5 * jr.f_contact
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)  # the spec


def test_free_structure_skips_rigid_body_modes():
    s = assemble(_arm_model(free=True))
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    assert jr.basis.sigma < 0 and np.count_nonzero(jr.basis.zero) == 6
    np.testing.assert_allclose(jr.f_contact, jx.f_contact, rtol=1e-8)  # penalty 1e-8
    assert jr.f_contact > 1.0  # elastic, not a rigid-body mode
    np.testing.assert_array_equal(jr.mechanism, jx.mechanism)
    np.testing.assert_array_equal(jr.floating, jx.floating)
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)  # the spec


def test_joint_rows_give_the_relative_dofs(mast_pair):
    s = mast_pair[0]
    rng = np.random.default_rng(1)
    q = rng.standard_normal(s.n)
    cs = s.clearance
    for c in range(cs.k):
        Ga, Gb = joint_rows(s, int(cs.joint[c]))
        rel = int(cs.rel_dof[c])
        # s_k = (g_b - g_a) q is the definition of the relative DOF: round-off only.
        np.testing.assert_allclose((Gb[rel] - Ga[rel]) @ q, q[cs.q_index[c]], atol=1e-12)


def test_nested_single_joint_states_match_joint_modes(hex_pair):
    _, jr, _ = hex_pair
    ns = nested_states(jr)
    assert np.all(np.diff(ns.eps_ref) <= 0)
    first = jr.index(int(ns.order[0]))
    # State 1 releases only the joint with the largest eps_ref: the same Ritz problem.
    np.testing.assert_allclose(ns.freq_hz[1], jr.f_noncontact[first], rtol=1e-10)
    np.testing.assert_allclose(ns.freq_hz[0], jr.f_contact, rtol=0)
    assert ns.freq_hz.size == jr.joints.size + 1


def test_small_eig_drops_a_dependent_direction():
    rng = np.random.default_rng(2)
    V = rng.standard_normal((30, 4))
    K = np.diag(np.arange(1.0, 31.0))
    Vd = np.column_stack([V, V[:, 1] + V[:, 2]])
    theta_ref, _ = small_eig(V.T @ K @ V, V.T @ V)
    theta, X = small_eig(Vd.T @ K @ Vd, Vd.T @ Vd)
    assert theta.size == 4  # the dependent column is dropped
    np.testing.assert_allclose(theta, theta_ref, rtol=1e-8)  # conditioning of the basis
    np.testing.assert_allclose(X.T @ (Vd.T @ Vd) @ X, np.eye(4), atol=1e-8)


def test_nested_cholesky_leading_blocks_are_the_leading_states():
    rng = np.random.default_rng(3)
    V = rng.standard_normal((40, 6))
    # Column 3 depends on columns 0 and 1: dropped, and every later block still works.
    V = np.column_stack([V[:, :3], V[:, 0] - 2 * V[:, 1], V[:, 3:]])
    K = np.diag(np.linspace(1.0, 9.0, 40))
    Kv, Mv = V.T @ K @ V, V.T @ V
    nr = nested_cholesky(Kv, Mv)
    assert nr.keep.tolist() == [True, True, True, False, True, True, True]
    for j in (2, 3, 5, 7):
        p = int(nr.n_kept[j])
        Vj = V[:, :j][:, nr.keep[:j]]
        ref = scipy.linalg.eigh(Vj.T @ K @ Vj, Vj.T @ Vj, eigvals_only=True)
        # Leading block of one factor = the factor of the leading block: round-off of a
        # well-conditioned basis (residuals >= 1e-2) only.
        np.testing.assert_allclose(np.linalg.eigvalsh(nr.A[:p, :p]), ref, rtol=1e-10)
    # A row functional and a vector's coordinates: t . y = transform(t) . coords(y).
    y = np.zeros(7)
    y[[0, 2, 5]] = [0.3, -1.0, 2.0]
    t = rng.standard_normal(7)
    np.testing.assert_allclose(nr.transform(t) @ nr.coords(y), t @ y, rtol=1e-12)  # round-off
    # coords are M-orthonormal: |z|^2 = y^T Mv y (round-off).
    np.testing.assert_allclose(nr.coords(y) @ nr.coords(y), y @ Mv @ y, rtol=1e-12)


def test_lowest_eigh_matches_the_full_decomposition():
    rng = np.random.default_rng(4)
    B = rng.standard_normal((120, 120))
    A = B @ B.T
    w, _ = np.linalg.eigh(A)
    theta, Z = lowest_eigh(A, 7)
    # Two LAPACK routines on a well-separated spectrum: round-off relative to |A|.
    np.testing.assert_allclose(theta, w[:7], atol=1e-10 * w[-1])
    np.testing.assert_allclose(A @ Z, Z * theta, atol=1e-9 * w[-1])  # residual, round-off


def _psd_with_zero_modes(rng, d, n_zero):
    """A symmetric PSD matrix with ``n_zero`` zero eigenvalues and a wide spectrum
    (1 to 1e6, like a Ritz problem's soft modes under its stiff static vectors)."""
    Q, _ = np.linalg.qr(rng.standard_normal((d, d)))
    w = np.r_[np.zeros(n_zero), np.geomspace(1.0, 1e6, d - n_zero)]
    return (Q * w) @ Q.T


def test_warm_lowest_matches_the_dense_solve_with_springs():
    rng = np.random.default_rng(7)
    d, p = 150, 12
    W = rng.standard_normal((d, 4))
    # A finite contact spring (0.8) in the base, partly removed on release (-0.5),
    # and three stiffening springs: the state stays positive semidefinite.
    A0 = _psd_with_zero_modes(rng, d, 3) + 0.8 * np.outer(W[:, 2], W[:, 2])
    dk = np.array([2.0, 30.0, -0.5, 5.0])
    A = A0 + (W * dk) @ W.T
    A = 0.5 * (A + A.T)
    assert np.linalg.eigvalsh(A)[0] > -1e-8  # PSD up to round-off (|A| = 1e6)
    op = shift_invert(A0, -1.0, W, dk)
    theta_d, Z_d = lowest_eigh(A, p)
    prev = Z_d[:, 5] + 0.05 * Z_d[:, 6]
    prev /= np.linalg.norm(prev)
    # A poor start (random): the iteration must still find the lowest pairs.
    out = warm_lowest(A, op, np.arange(4), np.zeros((d, 0)), p, prev, 10.0, 0, 1e-6, rng)
    assert out is not None
    theta, Z, tr, it = out
    ref = track(theta_d, Z_d, Z_d.T @ prev, 10.0, 0, 1e-6)
    # Converged to WARM_RTOL on the residual: the eigenvalues to the round-off of
    # either solve, eps |A| = 2e-10 (1e-9 bounds it); the followed shape to
    # residual / gap (~1e-9 here).
    np.testing.assert_allclose(theta[:6], theta_d[:6], atol=1e-9)
    np.testing.assert_allclose(tr.theta, ref.theta, atol=1e-9)
    np.testing.assert_allclose(abs(tr.y @ ref.y), 1.0, atol=1e-9)
    # A start of the exact pairs settles in one iteration.
    out1 = warm_lowest(A, op, np.arange(4), Z_d, p, prev, 10.0, 0, 1e-6, rng)
    assert out1 is not None and out1[3] == 1
    # The Woodbury operator is the inverse of the state's shifted matrix, also on a
    # leading block. cond(A + I) = 1e6, so either solve holds the solution to about
    # cond * eps = 2.2e-10 of its largest entry (normwise, not entry by entry: a small
    # entry's relative error can be larger, measured 1.6e-9 with the Sandybridge kernel
    # on 2 threads): 1e-9 relative plus 1e-9 of the largest entry (4.5x that bound)
    X = rng.standard_normal((d, 3))
    ref_x = np.linalg.solve(A + np.eye(d), X)
    np.testing.assert_allclose(
        op.apply(d, X, np.arange(4)), ref_x, rtol=1e-9, atol=1e-9 * np.abs(ref_x).max()
    )
    dl = 100
    Al = (A0 + (W[:, :2] * dk[:2]) @ W[:, :2].T)[:dl, :dl]
    ref_l = np.linalg.solve(Al + np.eye(dl), X[:dl])
    np.testing.assert_allclose(
        op.apply(dl, X[:dl], np.arange(2)),
        ref_l,
        rtol=1e-9,
        atol=1e-9 * np.abs(ref_l).max(),  # the same normwise bound
    )
    # Not settled within maxiter: None, and the caller solves densely.
    assert (
        warm_lowest(A, op, np.arange(4), np.zeros((d, 0)), p, prev, 10.0, 0, 1e-6, rng, maxiter=1)
        is None
    )


def test_shift_invert_refuses_a_shift_inside_the_spectrum():
    A = np.diag([1.0, 2.0, 3.0])
    assert shift_invert(A, 1.5) is None  # A - 1.5 I is indefinite: the caller goes dense


def _nested_cases():
    return {
        "mast": truss_mast(3, n_el=2),
        "hex": hex_truss(n_el=2),
        "finite springs": truss_mast(2, n_el=2, k0=50.0, contact_stiffness=5e5),
        "floating stiffness": truss_mast(2, n_el=2, k0=50.0),
        "mechanism": _arm_model(),
    }


@pytest.mark.parametrize("case", list(_nested_cases()))
def test_nested_warm_solver_matches_the_dense_one(case, monkeypatch):
    import jointnet.reduction.nested as nested

    # Every state through the warm solver, however small (the default solves states
    # under WARM_MIN_SIZE coordinates densely).
    monkeypatch.setattr(nested, "WARM_MIN_SIZE", 0)
    jr = joint_modes(assemble(_nested_cases()[case]))
    w, d = nested_states(jr), nested_states(jr, eigensolver="dense")
    np.testing.assert_array_equal(w.n_zero, d.n_zero)
    np.testing.assert_array_equal(w.floating, d.floating)
    np.testing.assert_array_equal(w.mechanism, d.mechanism)
    # Residuals within WARM_RTOL of the eigenvalue, or eps |A| where |A| (the stiff
    # static vectors, ~1e10 here) makes that the floor: shapes then agree to about
    # eps |A| / gap. 1e-6 bounds both (1e-7 seen on the 6-bay example mast).
    np.testing.assert_allclose(w.freq_hz, d.freq_hz, rtol=1e-6)
    np.testing.assert_allclose(w.k_star, d.k_star, rtol=1e-6)
    np.testing.assert_allclose(w.mac_previous, d.mac_previous, atol=1e-6)
    np.testing.assert_allclose(w.mac_contact, d.mac_contact, atol=1e-6)


def test_nested_eigensolver_name_is_checked(mast_pair):
    with pytest.raises(ValueError, match="eigensolver"):
        nested_states(mast_pair[1], eigensolver="lanczos")


def test_track_follows_the_shape_across_a_crossing():
    # Mode a (2 rad^2/s^2) becomes the higher of two after a change: order swaps.
    theta = np.array([1.5, 2.2])
    X = np.array([[0.1, 0.995], [0.995, -0.1]])  # columns: mostly b, mostly a
    c = X.T @ np.array([1.0, 0.0])  # following a = e_0
    tr = track(theta, X, c, 2.0, 0, 1e-6)
    assert tr.theta == 2.2 and tr.mac > 0.98 and not tr.floating


def test_contact_vector_rotates_a_repeated_pair():
    lam = np.array([0.0, 4.0, 4.0 * (1 + 1e-9), 9.0])
    zero = np.array([True, False, False, False])
    tX = np.array([0.3, 0.6, 0.8, 0.1])
    lam_c, coef = contact_vector(lam, zero, tX, 1)
    # Inside the pair, the chosen vector carries all of the reference motion.
    np.testing.assert_allclose(abs(coef[1:3]), [0.6, 0.8], rtol=1e-12)
    lam2, coef2 = contact_vector(lam, zero, tX, 2)
    assert abs(tX @ coef2) < 1e-12 and abs(coef @ coef2) < 1e-12


def test_mode_out_of_range_is_an_input_error():
    from jointnet.errors import InputError

    with pytest.raises(InputError):
        joint_modes(configuration_1(n_el=6), mode=0)
    with pytest.raises(InputError):
        joint_modes(configuration_1(n_el=6), mode=10_000)


def test_loaded_configuration_2(tmp_path):
    """The paper's configuration 2 through jointnet.load: a pin in a hole (u1, u2)."""
    n, L = 21, 1000.0  # mm
    inp = ["*NODE"] + [f"{i + 1}, {L * i / (n - 1)}, 0.0, 0.0" for i in range(n)]
    inp += ["*ELEMENT, TYPE=B31, ELSET=beam"] + [f"{i + 1}, {i + 1}, {i + 2}" for i in range(n - 1)]
    inp += ["*NSET, NSET=pin", "11", "*NSET, NSET=clamped", "1, 21"]
    (tmp_path / "beam.inp").write_text("\n".join(inp) + "\n")
    (tmp_path / "model.toml").write_text(
        '[mesh]\nfile = "beam.inp"\nlength_unit = "mm"\n'
        "[materials.al]\nE = 70e9\nnu = 0.33\nrho = 2700\n"
        '[sections.beam]\nmaterial = "al"\nshape = "rectangle"\nwidth = 20\nheight = 3\n'
        '[supports.ends]\nnodes = "clamped"\nfix = "all"\n'
        '[joints.pin]\ntype = "clearance"\naxis = [0, 0, 1]\n'
        "hole_diameter = 8\npin_diameter = 6\n"
        '[analysis]\nmodes = 6\nreference = { node = 6, direction = "uy" }\n'
    )
    model = jointnet.load(tmp_path / "model.toml")
    jm = joint_modes(model)
    np.testing.assert_array_equal(jm.eps[0, :2], [1e-3, 1e-3])  # (8 - 6) / 2 mm
    # The loader's section is the same beam: the sides are the two 0.5 m cantilevers.
    sec = model.sections[0]
    inertia = min(sec.Iy, sec.Iz)
    f_cant = cantilever_freq(70e9, inertia, 2700.0, sec.A, 0.5)
    x = np.linspace(0, 0.5, 20001)
    m_tip = 2700.0 * sec.A * np.trapezoid(cantilever_shape(x, 0.5) ** 2, x)
    # 10 elements per half: the FE cantilever is within ~1e-5 (h^4); Ritz adds 3e-6.
    np.testing.assert_allclose(jm.f_side[0], [f_cant, f_cant], rtol=1e-4)
    np.testing.assert_allclose(jm.m_side[0], [m_tip, m_tip], rtol=1e-4)


@pytest.mark.slow
def test_larger_mast_matches_full_resolves():
    s = assemble(truss_mast(8, n_el=3, width=0.8))
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    # The spec: 1e-4 on f0 for every joint (40 joints, 2,000 DOF).
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)
    ns, nx = nested_states(jr), nested_states(jr, exact=True)
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=1e-3)  # the spec


def _built(tmp_path, writer, spec, name):
    path, _ = writer(spec, tmp_path, name)
    return assemble(jointnet.load(path))


def test_builders_antenna_module_matches_full_resolves(tmp_path):
    from jointnet.builders.antenna import AntennaSpec, write_antenna

    s = _built(tmp_path, write_antenna, AntennaSpec(rings=0, elements_per_member=1), "ant")
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    assert jr.joints.size == 12
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)  # the spec
    ns, nx = nested_states(jr), nested_states(jr, exact=True)
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=1e-3)  # the spec
    # k* is shape-derived: near-repeated modes of the hexagon make it ~1e-3 sensitive
    # to the exact solve's rigid penalty (measured 1.4e-3); 5e-3 bounds that.
    np.testing.assert_allclose(ns.k_star, nx.k_star, rtol=5e-3)


@pytest.mark.slow
def test_builders_hinged_mast_matches_full_resolves(tmp_path):
    from jointnet.builders.mast import deployable_mast, write_mast

    s = _built(tmp_path, write_mast, deployable_mast(), "mast")
    jr, jx = joint_modes(s), joint_modes(s, exact=True)
    np.testing.assert_allclose(jr.f_noncontact, jx.f_noncontact, rtol=1e-4)  # the spec
    ns, nx = nested_states(jr), nested_states(jr, exact=True)
    # Later states are full of mechanisms (up to 48 zero modes): still the spec's 1e-3.
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=1e-3)
    np.testing.assert_array_equal(ns.floating, nx.floating)


def test_no_clearance_joint_gives_empty_arrays():
    import dataclasses

    m = configuration_1(n_el=10)
    rigid = dataclasses.replace(m.joint_types["root"], dof_states=("rigid",) * 6)
    jm = joint_modes(dataclasses.replace(m, joint_types={"root": rigid}))
    assert jm.joints.size == 0 and jm.f_noncontact.shape == (0,) and jm.m_a.shape == (0,)
    np.testing.assert_array_equal(jm.not_switching, [0])  # a rigid joint never switches
    # The same clamped cantilever as before: its contact frequency is unchanged (1e-6:
    # 10 elements, both the same mesh).
    np.testing.assert_allclose(jm.f_contact, joint_modes(m).f_contact, rtol=1e-6)
    assert nested_states(jm).freq_hz.shape == (1,)
