"""Assembly properties on a free, non-planar 3D frame and a static cantilever."""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from jointnet.errors import InputError
from jointnet.fe import assemble, element_end_forces, rigid_body_q
from jointnet.model import Material, Model, PointMass, Section, Support

E, G, RHO = 70e9, 26e9, 2700.0
CORNERS = np.array([[0, 0, 0], [1.0, 0, 0], [0.3, 1.1, 0.2], [0.2, 0.4, 1.3], [0.2, 0.4, 0.0]])
EDGES = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3), (3, 4)]  # (3, 4) is vertical
SECTIONS = (
    Section("tube", "al", "tube", 3e-4, 2e-8, 2e-8, 4e-8, orientation=np.array([0.3, -0.5, 0.8])),
    Section(
        "bar", "al", "rectangle", 2e-4, 1e-8, 3e-8, 1.5e-8, orientation=np.array([0.9, 0.2, -0.1])
    ),
)


def frame_model(rotation=None, n_sub=3, orientation=True):
    """Tetrahedral frame plus a vertical post, each member in ``n_sub`` elements."""
    rotation = np.eye(3) if rotation is None else rotation
    nodes = list(CORNERS)
    conn, sec = [], []
    for m, (a, b) in enumerate(EDGES):
        chain = [a]
        for t in np.linspace(0, 1, n_sub + 1)[1:-1]:
            nodes.append(CORNERS[a] + t * (CORNERS[b] - CORNERS[a]))
            chain.append(len(nodes) - 1)
        chain.append(b)
        conn += list(zip(chain[:-1], chain[1:], strict=True))
        sec += [m % 2] * n_sub
    sections = tuple(
        Section(
            s.name,
            s.material,
            s.shape,
            s.A,
            s.Iy,
            s.Iz,
            s.J,
            orientation=(rotation @ s.orientation if orientation else None),
        )
        for s in SECTIONS
    )
    nodes = np.array(nodes) @ rotation.T
    return Model(
        nodes,
        np.arange(len(nodes)) + 100,
        np.array(conn),
        np.array(sec),
        sections,
        {"al": Material("al", E, G, RHO)},
        masses=(PointMass("tip", np.array([3, 4]), 0.25, np.full(3, 1e-3)),),
    )


def lowest_eigenvalues(system, k, sigma=1e3):
    """Shift-invert Lanczos; a shift between the rigid and the first elastic w2 keeps the
    operator's spectrum narrow, so that the elastic eigenvalues converge to ~1e-12."""
    w2 = sla.eigsh(system.K.tocsc(), k=k, M=system.M.tocsc(), sigma=sigma, which="LM", tol=0)[0]
    return np.sort(w2)


def test_free_frame_has_six_rigid_body_modes():
    w2 = lowest_eigenvalues(assemble(frame_model()), 10)
    # zero eigenvalues come out at round-off level (|w2| ~ 1e-6 vs 1e4 and up)
    assert np.all(np.abs(w2[:6]) < 1e-8 * w2[6])
    assert w2[6] > 1.0


def test_rigid_body_vectors_carry_no_force_and_total_mass():
    model = frame_model()
    s = assemble(model)
    R = rigid_body_q(s)
    # K R = 0 up to round-off of entries ~ EA/L ~ 1e8
    np.testing.assert_allclose(s.K @ R, 0.0, atol=1e-6 * abs(s.K).max())
    lengths = np.linalg.norm(
        CORNERS[[b for _, b in EDGES]] - CORNERS[[a for a, _ in EDGES]], axis=1
    )
    area = np.array([SECTIONS[m % 2].A for m in range(len(EDGES))])
    expected = RHO * np.sum(area * lengths) + 2 * 0.25
    for d in range(3):
        # sum(rho A L) + point masses, exact up to round-off
        np.testing.assert_allclose(R[:, d] @ s.M @ R[:, d], expected, rtol=1e-12)
    for lumped in (True,):
        sl = assemble(model, lumped=lumped)
        np.testing.assert_allclose(R[:, 0] @ sl.M @ R[:, 0], expected, rtol=1e-12)


def test_symmetry():
    for opts in ({}, {"lumped": True}, {"shear": True}):
        s = assemble(frame_model(), **opts)
        for A in (s.K, s.M):
            # exactly symmetric element matrices summed in the same order: round-off only
            assert abs(A - A.T).max() <= 1e-12 * abs(A).max()


def test_frequencies_invariant_under_rigid_rotation():
    th = 0.7
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    Kx = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rot = np.eye(3) + np.sin(th) * Kx + (1 - np.cos(th)) * Kx @ Kx
    w_ref = lowest_eigenvalues(assemble(frame_model()), 12)[6:]
    w_rot = lowest_eigenvalues(assemble(frame_model(rot)), 12)[6:]
    # same structure in other coordinates: round-off of assembly and solve (~1e-11)
    np.testing.assert_allclose(np.sqrt(w_rot), np.sqrt(w_ref), rtol=1e-9)


def test_default_orientation_handles_vertical_members():
    s = assemble(frame_model(orientation=False))
    assert np.all(np.isfinite(s.K.data))
    R = s.elements.axes
    np.testing.assert_allclose(
        R @ np.transpose(R, (0, 2, 1)), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
    )


def test_static_cantilever_end_forces_exact():
    L, P, n = 2.0, 150.0, 10
    x = np.linspace(0, L, n + 1)
    sec = Section("s", "al", "tube", 3e-4, 2e-8, 5e-8, 7e-8, orientation=np.array([0.0, 1.0, 0.0]))
    model = Model(
        np.c_[x, 0 * x, 0 * x],
        np.arange(n + 1),
        np.c_[np.arange(n), np.arange(1, n + 1)],
        np.zeros(n, int),
        (sec,),
        {"al": Material("al", E, G, RHO)},
        supports=(Support("root", np.array([0]), (True,) * 6),),
    )
    s = assemble(model)
    F = np.zeros(model.n_dof)
    F[6 * n + 1] = P
    q = sla.spsolve(s.K.tocsc(), s.T.T @ F)
    u = s.expand(q)
    # cubic elements are nodally exact for a tip load
    np.testing.assert_allclose(u[n, 1], P * L**3 / (3 * E * 5e-8), rtol=1e-10)
    f = element_end_forces(s, q)
    # static equilibrium: exact up to the solve's round-off
    np.testing.assert_allclose(f[0, 1], -P, rtol=1e-10)
    np.testing.assert_allclose(f[0, 5], -P * L, rtol=1e-10)
    # internal moment along the beam: end-1 moment of element e is -P (L - x_e)
    np.testing.assert_allclose(f[:, 5], -P * (L - x[:-1]), rtol=1e-9)


def test_bad_input_names_the_item():
    model = frame_model()
    bad = Model(
        model.nodes, model.node_ids, model.elements, model.element_section, model.sections, {}
    )
    with pytest.raises(InputError, match="material"):
        assemble(bad)
    sec = Section("para", "al", "tube", 3e-4, 2e-8, 2e-8, 4e-8, orientation=np.array([2.0, 0, 0]))
    par = Model(
        np.array([[0, 0, 0], [1.0, 0, 0]]),
        np.arange(2),
        np.array([[0, 1]]),
        np.zeros(1, int),
        (sec,),
        model.materials,
    )
    with pytest.raises(InputError, match="para"):
        assemble(par)


@pytest.mark.slow
def test_assembly_scales_to_1e5_dof():
    # Its time is measured by benchmarks/bench_fe.py, not asserted here.
    n = 100_000 // 6
    x = np.linspace(0, 100.0, n)
    nodes = np.c_[x, np.sin(x), np.cos(x)]
    model = Model(
        nodes,
        np.arange(n),
        np.c_[np.arange(n - 1), np.arange(1, n)],
        np.zeros(n - 1, int),
        (SECTIONS[0],),
        {"al": Material("al", E, G, RHO)},
        supports=(Support("root", np.array([0]), (True,) * 6),),
    )
    s = assemble(model)
    assert s.n == 6 * n - 6
    # A helix of beams: symmetric stiffness, and the clamped root leaves it nonsingular.
    assert abs(s.K - s.K.T).max() <= 1e-9 * abs(s.K).max()


def test_options_from_analysis_and_expand_shapes():
    from dataclasses import replace

    from jointnet.model import Analysis

    model = frame_model()
    s = assemble(replace(model, analysis=Analysis(lumped_mass=True)))
    assert s.lumped and not s.shear
    # analysis.lumped_mass is the default of lumped=: identical matrices
    np.testing.assert_array_equal(s.M.toarray(), assemble(model, lumped=True).M.toarray())
    q = np.ones((s.n, 3))
    assert s.expand(q).shape == (model.n_nodes, 6, 3)
    assert s.expand(q[:, 0]).shape == (model.n_nodes, 6)
