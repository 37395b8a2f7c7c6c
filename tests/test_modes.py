"""Tests of jointnet.modes: the modal solve, normalisation, zero-frequency modes, MAC."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse as sp

import jointnet.modes as jm
from jointnet.errors import InputError
from jointnet.model import (
    Analysis,
    Joint,
    JointType,
    Material,
    Model,
    Reference,
    Section,
    Support,
)
from jointnet.modes import mac, shapes_full, solve_modes

# ---------------------------------------------------------------- spring chains


def chain(n: int, fixed: bool, k: float = 3.0, m: float = 2.0) -> SimpleNamespace:
    """n equal masses joined by equal springs, the first one tied to ground if ``fixed``."""
    main = np.full(n, 2 * k)
    main[-1] = k
    if not fixed:
        main[0] = k
    K = sp.diags([main, np.full(n - 1, -k), np.full(n - 1, -k)], [0, -1, 1], format="csr")
    eye = sp.identity(n, format="csr")
    return SimpleNamespace(K=K, M=m * eye, T=eye)


@pytest.mark.parametrize("n", [40, 900])  # dense path and sparse (ARPACK) path
def test_fixed_free_chain_matches_closed_form(n):
    k, m = 3.0, 2.0
    modes = solve_modes(chain(n, True, k, m), 5)
    j = np.arange(1, 6)
    exact = 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1)))
    # Exact discrete eigenvalues; only round-off separates them (ARPACK tol = eps).
    np.testing.assert_allclose(modes.omega, exact, rtol=1e-9)
    assert modes.kind == ("elastic",) * 5
    assert modes.normalisation == ("mass",) * 5  # no model, so no reference DOF
    # Mass-normalised: phi^T M phi = 1 up to round-off.
    np.testing.assert_allclose(modes.modal_mass, 1.0, rtol=1e-12)
    np.testing.assert_allclose(modes.modal_stiffness, modes.omega**2, rtol=1e-12)
    assert modes.residual.max() < 1e-8


@pytest.mark.parametrize("n", [40, 900])
def test_free_free_chain_has_one_rigid_mode(n):
    k, m = 3.0, 2.0
    modes = solve_modes(chain(n, False, k, m), 4)
    assert modes.kind[0] == "rigid_body"
    assert modes.kind[1:] == ("elastic",) * 3
    assert modes.freq_hz[0] == 0.0 and modes.modal_stiffness[0] == 0.0
    assert len(modes.mechanisms) == 1 and modes.mechanisms[0].mode == 0
    j = np.arange(1, 4)
    exact = 2 * np.sqrt(k / m) * np.sin(j * np.pi / (2 * n))
    # Round-off only, but the shift-invert operator holds 1/sigma for the rigid mode.
    np.testing.assert_allclose(modes.omega[1:], exact, rtol=1e-8)
    # The rigid mode is a uniform translation.
    np.testing.assert_allclose(modes.shapes[:, 0], modes.shapes[0, 0], rtol=1e-8)


def test_user_shift_gives_the_same_modes():
    s = chain(900, True)
    a = solve_modes(s, 4)
    b = solve_modes(s, 4, sigma=-1e-3)
    assert b.sigma == -1e-3
    np.testing.assert_allclose(a.omega, b.omega, rtol=1e-10)  # the shift only changes round-off


def test_bad_mode_count_is_input_error():
    s = chain(10, True)
    for n in (0, -1, 11, 2.5):
        with pytest.raises(InputError):
            solve_modes(s, n)


# ---------------------------------------------------------------- beams and masts

E, NU, RHO = 70e9, 0.3, 2700.0
D, WALL = 0.02, 0.001


def tube_section(name="tube", orientation=None) -> Section:
    d = D - 2 * WALL
    A = np.pi / 4 * (D**2 - d**2)
    Iy = np.pi / 64 * (D**4 - d**4)
    return Section(name, "al", "tube", A, Iy, Iy, 2 * Iy, orientation=orientation)


def beam_model(n_el=40, length=1.0, supports=True, joint_at=None, reference=None) -> Model:
    """A straight tube along x, clamped at x = 0; optionally a hinge (free about z)."""
    x = np.linspace(0.0, length, n_el + 1)
    nodes = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    elements = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
    joints, joint_types = (), {}
    if joint_at is not None:
        # Split node joint_at: elements to its right use a new coincident node.
        nodes = np.vstack([nodes, nodes[joint_at]])
        new = nodes.shape[0] - 1
        elements = elements.copy()
        elements[joint_at:, 0] = np.where(
            elements[joint_at:, 0] == joint_at, new, elements[joint_at:, 0]
        )
        jt = JointType(
            "pin", "hinge", np.array([0.0, 0.0, 1.0]),
            ("rigid",) * 5 + ("free",), np.zeros(6), np.zeros(6),
        )  # fmt: skip
        joint_types = {"pin": jt}
        joints = (Joint("hinge:mid", "pin", joint_at, new, np.eye(3)),)
    sup = (Support("root", np.array([0]), (True,) * 6),) if supports else ()
    return Model(
        nodes=nodes,
        node_ids=np.arange(1, nodes.shape[0] + 1),
        elements=elements,
        element_section=np.zeros(elements.shape[0], int),
        sections=(tube_section(),),
        materials={"al": Material("al", E, E / (2 * (1 + NU)), RHO)},
        supports=sup,
        joint_types=joint_types,
        joints=joints,
        analysis=Analysis(modes=4, reference=reference),
    )


def test_cantilever_bending_matches_euler_bernoulli():
    L = 1.0
    modes = solve_modes(beam_model(40, L), 4)
    sec = tube_section()
    beta = np.array([1.8751040687, 4.6940911330])  # roots of cos(b) cosh(b) = -1
    f = beta**2 / (2 * np.pi * L**2) * np.sqrt(E * sec.Iz / (RHO * sec.A))
    # Bending pairs (y and z planes) are degenerate for a tube. Hermite cubics converge as
    # (beta h)^4: with 40 elements the second mode is ~1.3e-7 high, the first ~1e-9.
    np.testing.assert_allclose(modes.freq_hz, np.repeat(f, 2), rtol=1e-6)


def test_free_free_beam_six_rigid_modes_and_elastic_matches_dense():
    model = beam_model(30, 1.0, supports=False)
    modes = solve_modes(model, 10)
    assert modes.kind[:6] == ("rigid_body",) * 6
    assert modes.kind[6:] == ("elastic",) * 4
    assert all("whole structure" in m.description for m in modes.mechanisms)
    assert modes.mechanisms[0].description.endswith("translation along x")
    assert modes.mechanisms[5].description.endswith("rotation about z")
    u = shapes_full(modes)
    # Mode 1 is the pure x translation: every node moves the same, nothing else moves.
    np.testing.assert_allclose(u[:, 0, 0], u[0, 0, 0], rtol=1e-12)
    assert np.abs(u[:, 1:, 0]).max() < 1e-12 * abs(u[0, 0, 0])
    # Rotation about z through the centre of mass (x = 0.5): the mid node only turns.
    assert abs(u[15, 1, 5]) < 1e-9 * np.abs(u[:, 1, 5]).max()
    assert modes.residual[:6].max() < 1e-12  # K phi is round-off for the rigid motions
    from jointnet.fe import assemble

    s = assemble(model)
    lam = scipy.linalg.eigh(s.K.toarray(), s.M.toarray(), eigvals_only=True)
    # LAPACK on the same matrices: round-off only (LAPACK's zero modes are +-1e-7 noise).
    np.testing.assert_allclose(modes.omega[6:] ** 2, lam[6:10], rtol=1e-9)
    beta = 4.7300407448  # free-free beam: cos(b) cosh(b) = 1
    sec = tube_section()
    f = beta**2 / (2 * np.pi) * np.sqrt(E * sec.Iz / (RHO * sec.A))
    # First bending pair; 30 Hermite elements converge to ~1e-8.
    np.testing.assert_allclose(modes.freq_hz[6:8], f, rtol=1e-6)


def test_free_free_mast_on_sparse_path(tmp_path):
    from jointnet.builders import MastSpec, write_mast
    from jointnet.fe import assemble
    from jointnet.io import load

    model = load(write_mast(MastSpec(bays=8, elements_per_member=2), tmp_path)[0])
    model = dataclasses.replace(model, supports=())
    s = assemble(model)
    assert s.K.shape[0] > jm._DENSE_MAX
    modes = solve_modes(s, 9)
    assert modes.kind == ("rigid_body",) * 6 + ("elastic",) * 3
    lam = scipy.linalg.eigh(s.K.toarray(), s.M.toarray(), eigvals_only=True, subset_by_index=[0, 8])
    # ARPACK vs LAPACK on the same matrices, round-off only.
    np.testing.assert_allclose(modes.eigenvalue[6:], lam[6:], rtol=1e-8)


def test_free_hinge_is_named_as_mechanism():
    model = beam_model(20, 1.0, joint_at=10)
    modes = solve_modes(model, 4)
    assert modes.kind[0] == "mechanism" and modes.freq_hz[0] == 0.0
    mech = modes.mechanisms[0]
    assert (mech.joint, mech.rel_dof) == ("hinge:mid", "r3")
    # The outer half (nodes 11..20 and the split copy of node 10) is what swings.
    assert mech.body_nodes == 11
    assert modes.kind[1:] == ("elastic",) * 3


def test_reference_normalisation_and_modal_mass():
    tip = 40
    model = beam_model(40, 1.0, reference=Reference(node=tip, dof=1))  # uy at the tip
    modes = solve_modes(model, 4)
    u = shapes_full(modes)
    # Bending in x-y moves uy: scaled to 1 exactly; bending in x-z does not: scaled to its
    # largest translation instead.
    ref_modes = [i for i in range(4) if modes.normalisation[i] == "reference"]
    assert len(ref_modes) == 2 and set(modes.normalisation) == {"reference", "largest"}
    np.testing.assert_allclose(u[tip, 1, ref_modes], 1.0, rtol=1e-12)  # division by itself
    s = modes.system
    m_star = np.einsum("im,im->m", modes.shapes, s.M @ modes.shapes)
    np.testing.assert_allclose(modes.modal_mass, m_star, rtol=1e-12)
    np.testing.assert_allclose(modes.modal_stiffness, modes.omega**2 * m_star, rtol=1e-12)
    # Cantilever first mode in the tip coordinate: m* = 0.25 rho A L (Blevins, Table 8-1),
    # to the accuracy of the 40-element mesh.
    sec = tube_section()
    np.testing.assert_allclose(modes.modal_mass[ref_modes[0]], 0.25 * RHO * sec.A, rtol=1e-4)


def test_reference_that_does_not_move_falls_back_to_the_largest_dof():
    model = beam_model(20, 1.0, reference=Reference(node=20, dof=0))  # ux: axial only
    modes = solve_modes(model, 4)  # all four are bending modes
    assert modes.normalisation == ("largest",) * 4
    u = shapes_full(modes)
    span = 1.0  # the beam's length, m: rotations are weighed by it
    w = np.abs(u) * np.array([1.0, 1.0, 1.0, span, span, span])[None, :, None]
    for i, (node, dof) in enumerate(modes.norm_dof):
        assert dof != 0  # not the axial reference
        # the named DOF is the largest (weighed) and equals 1: a division by itself
        np.testing.assert_allclose(u[node, dof, i], 1.0, rtol=1e-12)
        np.testing.assert_allclose(w[:, :, i].max(), w[node, dof, i], rtol=1e-12)
    assert np.all(modes.reference_fraction < 1e-6)


def test_torsion_mode_does_not_count_as_moving_a_translation_reference():
    # A straight beam along x: its torsion modes move no node sideways; the tip's uy
    # is round-off in them and must not be used to scale them (modal mass 1e29 kg).
    model = beam_model(20, 1.0, reference=Reference(node=20, dof=1))
    modes = solve_modes(model, 10)
    u = shapes_full(modes)
    torsion = [
        i for i in range(10) if np.abs(u[:, 3, i]).max() > 10 * np.abs(u[:, [4, 5], i]).max()
    ]
    assert torsion, "no torsion mode among the first 10"
    for i in torsion:
        assert modes.normalisation[i] == "largest"
        assert modes.norm_dof[i][1] == 3  # scaled to its twist rx, not to round-off
        assert modes.modal_mass[i] < 1.0  # kg m^2 per rad^2 of a thin tube: small, not 1e29
    assert all(
        modes.normalisation[i] == "reference" or i in torsion or modes.reference_fraction[i] < 1e-6
        for i in range(10)
    )


def test_element_forces_balance_inertia():
    modes = solve_modes(beam_model(20, 1.0, reference=Reference(node=20, dof=1)), 2)
    i = modes.normalisation.index("reference")
    f = jm.element_forces(modes, i)
    assert f.shape == (20, 12)
    s = modes.system
    u = (s.T @ modes.shapes[:, i]).reshape(-1, 6)
    inertia_y = modes.omega[i] ** 2 * (s.M_full @ u.ravel()).reshape(-1, 6)[:, 1].sum()
    # Root element, base end: it carries the whole inertia force -omega^2 sum(M u)_y.
    # Equilibrium of the discrete model: round-off only.
    f_global = s.elements.axes[0].T @ f[0, :3]
    np.testing.assert_allclose(f_global[1], -inertia_y, rtol=1e-8)
    assert jm.joint_forces(modes, i).shape == (0, 6)
    with pytest.raises(InputError):
        jm.element_forces(modes, 5)


def test_degenerate_pair_is_rotated_to_the_reference():
    model = beam_model(20, 1.0, reference=Reference(node=20, dof=2))  # uz at the tip
    modes = solve_modes(model, 2)
    u = shapes_full(modes)
    assert modes.normalisation == ("reference", "largest")
    # The second mode of the pair is rotated so that it does not move the reference.
    assert abs(u[20, 2, 1]) < 1e-9 * np.abs(u[:, :3, 1]).max()
    assert mac(modes.shapes[:, 0], modes.shapes[:, 1], modes.system.M)[0, 0] < 1e-12


def test_mac_properties():
    rng = np.random.default_rng(1)
    a = rng.standard_normal((30, 3))
    m = mac(a, 2.5 * a)
    np.testing.assert_allclose(np.diag(m), 1.0, rtol=1e-12)  # scale-invariant
    M = sp.diags(rng.uniform(1, 2, 30))
    q, _ = np.linalg.qr(np.sqrt(M.diagonal())[:, None] * a)
    b = q / np.sqrt(M.diagonal())[:, None]  # M-orthonormal columns
    np.testing.assert_allclose(mac(b, b, M), np.eye(3), atol=1e-12)
    assert mac(a[:, 0], a[:, 1]).shape == (1, 1)


def test_topology_decides_whether_zero_modes_are_possible():
    from jointnet.fe import assemble

    for model, expected in (
        (beam_model(4), False),  # clamped, rigidly connected
        (beam_model(4, supports=False), True),
        (beam_model(4, joint_at=2), True),  # a free hinge DOF
    ):
        assert jm.can_move_freely(assemble(model), model) is expected
    # A clamped structure is all elastic even with an absurd zero tolerance.
    modes = solve_modes(beam_model(10), 3, zero_tol=1.0)
    assert modes.kind == ("elastic",) * 3


# ---------------------------------------------------------------- mast builder


def test_mast_builder_mesh_and_mass(tmp_path):
    import meshio

    from jointnet.builders import MastSpec, mast_geometry, write_mast
    from jointnet.fe import assemble
    from jointnet.io import load

    spec = MastSpec(bays=5, bay_length=0.5, width=0.4, elements_per_member=3)
    g = mast_geometry(spec)
    # 4 corners per level, 2 interior nodes on each of 12 members per bay.
    assert g.nodes.shape[0] == 4 * 6 + 12 * 5 * 2
    assert g.elements.shape[0] == 12 * 5 * 3
    model_path, mesh_path = write_mast(spec, tmp_path)
    mesh = meshio.read(mesh_path)
    assert {"longeron", "batten", "diagonal", "base", "tip"} <= set(mesh.field_data)
    model = load(model_path)
    # node i is gmsh tag i + 1; repr() floats round-trip exactly
    np.testing.assert_array_equal(model.nodes, g.nodes)
    np.testing.assert_array_equal(np.sort(mesh.points, axis=0), np.sort(g.nodes, axis=0))
    s = assemble(model)
    ones = np.zeros((model.n_nodes, 6))
    ones[:, 0] = 1.0
    total = ones.ravel() @ (s.M_full @ ones.ravel())
    # Member lengths times rho A, summed independently of the FE code.
    length = {"longeron": 0.5, "batten": 0.4, "diagonal": np.hypot(0.5, 0.4)}
    expected = 0.0
    for name in ("longeron", "batten", "diagonal"):
        tube = getattr(spec, name)
        area = np.pi / 4 * (tube.outer_diameter**2 - (tube.outer_diameter - 2 * tube.wall) ** 2)
        expected += 4 * 5 * length[name] * spec.rho * area
    # Consistent mass sums to the exact element masses: round-off only.
    np.testing.assert_allclose(total, expected, rtol=1e-12)
