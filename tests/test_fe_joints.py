"""Joint connectors: rigid, hinge and clearance DOFs against continuous and analytic beams."""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from jointnet.errors import InputError
from jointnet.fe import assemble, beam_theory, joint_forces, with_contact
from jointnet.model import Joint, JointType, Material, Model, Section, Support

E, G, RHO = 210e9, 80e9, 7850.0
B_W, H = 0.02, 0.01
A, IZ, IY = B_W * H, B_W * H**3 / 12, H * B_W**3 / 12
PLANE = (True, False, True, True, True, False)
CLAMP = (True,) * 6
SEC = Section("s", "steel", "rectangle", A, IY, IZ, 1e-9, orientation=np.array([0.0, 1.0, 0.0]))
MAT = {"steel": Material("steel", E, G, RHO)}
STATES = {
    "rigid": ("rigid",) * 6,
    "hinge": ("rigid",) * 5 + ("free",),
    "clearance": ("rigid",) * 5 + ("clearance",),
}


def joint_type(kind, k0=0.0, contact_stiffness=None):
    return JointType(
        kind,
        kind,
        np.array([0.0, 0, 1]),
        STATES[kind],
        np.array([0, 0, 0, 0, 0, 0.01]),
        np.array([0, 0, 0, 0, 0, k0]),
        contact_stiffness,
    )


def beam(n_half, joint=None, *, L=1.0, ends=(CLAMP, CLAMP), axes=None, k0=0.0, kc=None):
    """x-y bending beam of span L; with a joint, the two halves meet at coincident nodes."""
    axes = np.eye(3) if axes is None else axes
    n = 2 * n_half
    x = np.linspace(0.0, L, n + 1)
    if joint is None:
        nodes, conn, joints, jt = x, [(i, i + 1) for i in range(n)], (), {}
        free_nodes = np.arange(n + 1)
    else:
        nodes = np.r_[x[: n_half + 1], x[n_half:]]
        conn = [(i, i + 1) for i in range(n_half)] + [(i, i + 1) for i in range(n_half + 1, n + 1)]
        joints = (Joint("j", joint, n_half, n_half + 1, axes),)
        jt = {joint: joint_type(joint, k0, kc)}
        # the plane restraint on the dependent node is implied by the joint's rigid DOFs
        free_nodes = np.arange(n + 2)
    nodes = np.c_[nodes, 0 * nodes, 0 * nodes]
    sup = [Support("plane", free_nodes, PLANE)]
    sup += [Support("a", np.array([0]), ends[0]), Support("b", np.array([len(nodes) - 1]), ends[1])]
    return Model(
        nodes,
        np.arange(len(nodes)),
        np.array(conn),
        np.zeros(len(conn), int),
        (SEC,),
        MAT,
        supports=tuple(sup),
        joint_types=jt,
        joints=joints,
    )


def hz(system, k=5, sigma=-1.0):
    w2 = sla.eigsh(system.K.tocsc(), k=k, M=system.M.tocsc(), sigma=sigma, which="LM", tol=0)[0]
    return np.sqrt(np.abs(np.sort(w2))) / (2 * np.pi)


def random_frame(seed=3):
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def test_rigid_joint_equals_continuous_member():
    f_cont = hz(assemble(beam(20)))
    f_joint = hz(assemble(beam(20, "rigid", axes=random_frame())))
    # exact elimination: only round-off differs (measured ~1e-13)
    np.testing.assert_allclose(f_joint, f_cont, rtol=1e-6)


def test_hinge_matches_clamped_hinge_clamped_beam():
    f = hz(assemble(beam(40, "hinge")))
    ref = beam_theory.clamped_hinge_clamped_hz(5, E, IZ, RHO, A, 1.0)
    # 40 cubic elements per half-span: discretisation error < 3e-5 on mode 5
    np.testing.assert_allclose(f, ref, rtol=1e-4)


def test_clearance_in_contact_is_rigid_and_floating_is_hinge():
    rigid = hz(assemble(beam(20, "rigid")))
    hinge = hz(assemble(beam(20, "hinge")))
    s = assemble(beam(20, "clearance"))
    # default penalty 1e8 x the DOF's own stiffness: eigenvalue error <= 1e-8 (docs/fe.md)
    np.testing.assert_allclose(hz(s), rigid, rtol=1e-7)
    floating = with_contact(s, [False])
    # k0 = 0 floating DOF is the hinge's free DOF: identical matrices
    np.testing.assert_allclose(hz(floating), hinge, rtol=1e-10)
    np.testing.assert_array_equal(
        assemble(beam(20, "clearance"), contact=[False]).K.toarray(), floating.K.toarray()
    )


def test_release_is_rank_one_update():
    s = assemble(beam(10, "clearance", k0=5.0))
    c = s.clearance
    b = c.B[:, 0].toarray()
    dK = (s.K - with_contact(s, [False]).K).toarray()
    # the spring sits on one reduced DOF: (K + kc) - (K + k0) with K << kc, <= 2 ulp of kc
    np.testing.assert_allclose(dK, (c.k_contact[0] - c.k0[0]) * b @ b.T, rtol=1e-15, atol=0)
    assert c.k_contact[0] == pytest.approx(1e8 * s.K_struct[c.q_index[0], c.q_index[0]], rel=1e-12)
    user = assemble(beam(10, "clearance", kc=1234.0))
    assert user.clearance.k_contact[0] == 1234.0


def test_chain_of_joints_equals_continuous_member():
    """Three coincident nodes, a connector node in the middle joined to both halves."""
    base = beam(20, "rigid", axes=random_frame(5))
    n_half = 20
    nodes = np.insert(base.nodes, n_half + 1, base.nodes[n_half], axis=0)
    conn = np.where(base.elements > n_half, base.elements + 1, base.elements)
    joints = (
        Joint("j1", "rigid", n_half, n_half + 1, random_frame(6)),
        Joint("j2", "rigid", n_half + 2, n_half + 1, random_frame(7)),  # connector is node b
    )
    sup = (
        Support("plane", np.r_[np.arange(n_half + 1), np.arange(n_half + 3, len(nodes))], PLANE),
        Support("a", np.array([0]), CLAMP),
        Support("b", np.array([len(nodes) - 1]), CLAMP),
    )
    chain = Model(
        nodes,
        np.arange(len(nodes)),
        conn,
        base.element_section,
        base.sections,
        MAT,
        supports=sup,
        joint_types=base.joint_types,
        joints=joints,
    )
    # exact elimination through a two-level joint tree
    np.testing.assert_allclose(hz(assemble(chain)), hz(assemble(beam(20))), rtol=1e-6)


def free_bars(joint_kind, offset):
    """Two non-collinear bars joined at their ends through a (possibly offset) joint."""
    p = [np.array([0.0, 0, 0]), np.array([0.8, 0.1, 0.2])]
    q0 = p[1] + offset
    q = [q0, q0 + np.array([0.1, 0.7, -0.3])]
    nodes, conn = [], []
    for a, b in (p, q):
        start = len(nodes)
        nodes += [a + t * (b - a) for t in np.linspace(0, 1, 6)]
        conn += [(start + i, start + i + 1) for i in range(5)]
    R = random_frame(11)
    jt = {joint_kind: joint_type(joint_kind)}
    sec = Section("s", "steel", "tube", A, IY, IZ, IY + IZ, orientation=np.array([0.2, 0.3, 1.0]))
    return Model(
        np.array(nodes),
        np.arange(12),
        np.array(conn),
        np.zeros(10, int),
        (sec,),
        MAT,
        joint_types=jt,
        joints=(Joint("j", joint_kind, 5, 6, R),),
    )


@pytest.mark.parametrize("offset", [np.zeros(3), np.array([0.05, -0.03, 0.04])])
def test_free_jointed_bars_have_right_number_of_zero_modes(offset):
    for kind, n_zero in (("rigid", 6), ("hinge", 7)):
        s = assemble(free_bars(kind, offset))
        w2 = np.sort(sla.eigsh(s.K.tocsc(), k=9, M=s.M.tocsc(), sigma=-1.0, which="LM")[0])
        # a wrong lever arm would strain the bars in a rigid rotation: no zero there
        assert np.all(np.abs(w2[:n_zero]) < 1e-8 * w2[n_zero]), (kind, w2)


@pytest.mark.parametrize("gap", [0.0, 0.1])
def test_root_joint_forces_and_tip_deflection(gap):
    L, P, n = 1.0, 40.0, 8
    x = np.linspace(0, L, n + 1)
    nodes = np.c_[np.r_[-gap, x], np.zeros(n + 2), np.zeros(n + 2)]
    R = random_frame(2)
    model = Model(
        nodes,
        np.arange(n + 2),
        np.c_[np.arange(1, n + 1), np.arange(2, n + 2)],
        np.zeros(n, int),
        (SEC,),
        MAT,
        supports=(Support("ground", np.array([0]), CLAMP),),
        joint_types={"rigid": joint_type("rigid")},
        joints=(Joint("root", "rigid", 0, 1, R),),
    )
    s = assemble(model)
    F = np.zeros((n + 2, 6))
    F[-1, 1] = P
    q = sla.spsolve(s.K.tocsc(), s.T.T @ F.ravel())
    # the rigid link keeps the root clamped: nodally exact cantilever deflection
    np.testing.assert_allclose(s.expand(q)[-1, 1], P * L**3 / (3 * E * IZ), rtol=1e-10)
    f = joint_forces(s, q, load=F)
    # the ground holds the beam with -P and -P L (about node b), in the joint frame
    np.testing.assert_allclose(f[0, :3], R @ [0, -P, 0], atol=1e-9 * P)
    np.testing.assert_allclose(f[0, 3:], R @ [0, 0, -P * L], atol=1e-9 * P * L)


def test_clearance_joint_force_is_spring_force():
    s = assemble(beam(10, "clearance", k0=0.0, kc=1e4, ends=(CLAMP, (False,) * 6)))
    F = np.zeros(s.model.n_dof)
    F[6 * (s.model.n_nodes - 1) + 1] = 3.0
    q = sla.spsolve(s.K.tocsc(), s.T.T @ F)
    c = s.clearance
    f = joint_forces(s, q, load=F.reshape(-1, 6))
    # equilibrium of the spring DOF: f = -k s to solve round-off
    np.testing.assert_allclose(f[0, 5], -1e4 * q[c.q_index[0]], rtol=1e-9)
    # moment across the hinge = load x lever arm 0.5 m
    np.testing.assert_allclose(f[0, 5], -3.0 * 0.5, rtol=1e-9)


def test_joint_errors():
    m = beam(4, "rigid")
    loop = Model(
        m.nodes,
        m.node_ids,
        m.elements,
        m.element_section,
        m.sections,
        MAT,
        supports=m.supports,
        joint_types=m.joint_types,
        joints=m.joints + (Joint("j2", "rigid", 5, 4, np.eye(3)),),
    )
    with pytest.raises(InputError, match="loop"):
        assemble(loop)
    hinge = beam(4, "hinge")
    both = Model(
        hinge.nodes,
        hinge.node_ids,
        hinge.elements,
        hinge.element_section,
        hinge.sections,
        MAT,
        supports=hinge.supports + (Support("x", np.array([4, 5]), CLAMP),),
        joint_types=hinge.joint_types,
        joints=hinge.joints,
    )
    # clamping both sides of a hinge contradicts its free rotation
    with pytest.raises(InputError, match="not implied"):
        assemble(both)
    # clamping both sides of a rigid joint is implied, and accepted
    rigid = Model(
        m.nodes,
        m.node_ids,
        m.elements,
        m.element_section,
        m.sections,
        MAT,
        supports=m.supports + (Support("x", np.array([4, 5]), CLAMP),),
        joint_types=m.joint_types,
        joints=m.joints,
    )
    assert assemble(rigid).n == assemble(m).n - 2  # uy, rz of node 4 (the rest is in-plane)


def test_joint_frame_that_permutes_dofs():
    """Root joint whose frame maps the released rotation onto another global DOF (+1).

    With a clamped ground node, T is then a 0/1 matrix with one entry per column, but
    not a plain selection of the slots; the cantilever must still bend about global z.
    """
    n = 20
    x = np.linspace(0, 1.0, n + 1)
    nodes = np.c_[np.r_[0.0, x], np.zeros(n + 2), np.zeros(n + 2)]
    # e1 = y, e2 = z, e3 = x: relative DOF 4 (about e2) is the global rz, set free
    frame = np.array([[0.0, 1, 0], [0, 0, 1.0], [1.0, 0, 0]])
    jt = JointType("pin", "hinge", np.array([0, 0, 1.0]), ("rigid",) * 4 + ("free", "rigid"),
                   np.zeros(6), np.zeros(6))  # fmt: skip
    model = Model(
        nodes, np.arange(n + 2), np.c_[np.arange(1, n + 1), np.arange(2, n + 2)],
        np.zeros(n, int), (SEC,), MAT,
        supports=(Support("ground", np.array([0]), CLAMP),
                  Support("plane", np.arange(1, n + 2), PLANE)),
        joint_types={"pin": jt}, joints=(Joint("root", "pin", 0, 1, frame),),
    )  # fmt: skip
    s = assemble(model)
    T = s.T.tocsc()
    assert T.nnz == T.shape[1]  # the case the selection shortcut must not take
    # pinned-free beam: rigid rotation about the pin, then the pinned-free roots of
    # tan(bL) = tanh(bL), the same as clamped-pinned
    f = hz(s, 4)
    assert f[0] < 1e-3 * f[1]
    ref = beam_theory.frequencies_hz("clamped-pinned", 3, E, IZ, RHO, A, 1.0)
    # 20 cubic elements: discretisation error < 1e-5 on mode 3
    np.testing.assert_allclose(f[1:], ref, rtol=1e-4)
