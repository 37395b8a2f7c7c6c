"""Element matrices and beam frequencies against closed-form references."""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from jointnet.fe import assemble, beam_theory
from jointnet.fe import elements as el
from jointnet.model import Material, Model, Section, Support

E, G, RHO = 210e9, 80e9, 7850.0
B_W, H = 0.02, 0.01
A = B_W * H
IZ = B_W * H**3 / 12  # x-y bending (about local z)
IY = H * B_W**3 / 12
PLANE = (True, False, True, True, True, False)  # keep uy, rz: bending in the x-y plane
END = {
    "cantilever": [(0, (True,) * 6)],
    "clamped-clamped": [(0, (True,) * 6), (-1, (True,) * 6)],
    "pinned-pinned": [(0, (True,) * 5 + (False,)), (-1, (True,) * 5 + (False,))],
    "free-free": [],
}


def beam_model(n_elem, bc, *, L=1.0, b=B_W, h=H, shear_area=None):
    """Straight beam along x, restrained to x-y bending, with the given end conditions."""
    x = np.linspace(0.0, L, n_elem + 1)
    nodes = np.c_[x, 0 * x, 0 * x]
    conn = np.c_[np.arange(n_elem), np.arange(1, n_elem + 1)]
    a, iz, iy = b * h, b * h**3 / 12, h * b**3 / 12
    As = None if shear_area is None else shear_area * a
    # orientation +Y: local y = global y, so global x-y bending uses Iz
    sec = Section("s", "steel", "rectangle", a, iy, iz, 1e-9, As, As, np.array([0.0, 1.0, 0.0]))
    sup = [Support("plane", np.arange(n_elem + 1), PLANE)]
    for i, (node, fixed) in enumerate(END[bc]):
        sup.append(Support(f"end{i}", np.array([node % (n_elem + 1)]), fixed))
    return Model(
        nodes,
        np.arange(n_elem + 1),
        conn,
        np.zeros(n_elem, int),
        (sec,),
        {"steel": Material("steel", E, G, RHO)},
        supports=tuple(sup),
    )


def solve_hz(system, k):
    """Lowest k frequencies by shift-invert Lanczos (shift below zero for free beams)."""
    w2 = sla.eigsh(system.K.tocsc(), k=k, M=system.M.tocsc(), sigma=-1.0, which="LM")[0]
    return np.sqrt(np.abs(np.sort(w2))) / (2 * np.pi)


def bending_hz(n_elem, bc, n_modes=5, **kw):
    model = beam_model(
        n_elem, bc, **{k: v for k, v in kw.items() if k in ("L", "b", "h", "shear_area")}
    )
    opts = {k: v for k, v in kw.items() if k in ("lumped", "shear")}
    n_rigid = 2 if bc == "free-free" else 0
    return solve_hz(assemble(model, **opts), n_modes + n_rigid)[n_rigid:]


def test_euler_bernoulli_mass_is_textbook_matrix():
    m = el.local_mass(1.0, 420.0, 0.0, 0.0, 2.0)[0]
    L = 2.0
    ref = (
        np.array(
            [
                [156, 22 * L, 54, -13 * L],
                [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                [54, 13 * L, 156, -22 * L],
                [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
            ]
        )
        * L
    )  # rho A L / 420 = L with rho A = 420
    xy = [1, 5, 7, 11]
    # Gauss quadrature of cubics: exact up to round-off
    np.testing.assert_allclose(m[np.ix_(xy, xy)], ref, rtol=1e-13, atol=1e-12)
    xz = [2, 4, 8, 10]
    sign = np.array([1, -1, 1, -1])
    np.testing.assert_allclose(
        m[np.ix_(xz, xz)], ref * np.outer(sign, sign), rtol=1e-13, atol=1e-12
    )
    np.testing.assert_allclose(m[0, [0, 6]], [2 * L / 6 * 420, L / 6 * 420], rtol=1e-14)


def test_closed_form_mass_matches_quadrature_of_shape_functions():
    n = 4
    rhoA, rhoI = np.full(n, 2.0), np.full(n, 0.7)
    L, phi = np.full(n, 1.3), np.array([0.0, 0.3, 2.5, 40.0])
    m = el.local_mass(1.0, rhoA, 0.0, rhoI, L, phi_y=phi, rotary=True)
    xy = [1, 5, 7, 11]
    # both exact (degree-6 products, 4-point Gauss): round-off only
    np.testing.assert_allclose(
        m[:, xy][:, :, xy], el.bending_mass_quadrature(rhoA, rhoI, L, phi), rtol=1e-12, atol=1e-14
    )


def test_timoshenko_stiffness_matches_energy_of_shape_functions():
    L, EI, GAs = 1.7, 3.0, 5.0
    phi = 12 * EI / (GAs * L**2)
    xg, wg = np.polynomial.legendre.leggauss(6)
    xg, wg = 0.5 * (xg + 1), 0.5 * wg
    h = 1e-6
    _, npsi = el.bending_shape_functions(xg, [L], [phi])
    nv_p, npsi_p = el.bending_shape_functions(xg + h, [L], [phi])
    nv_m, npsi_m = el.bending_shape_functions(xg - h, [L], [phi])
    dpsi = (npsi_p - npsi_m)[0] / (2 * h * L)
    gamma = (nv_p - nv_m)[0] / (2 * h * L) - npsi[0]
    k_energy = L * (
        EI * np.einsum("ig,jg,g->ij", dpsi, dpsi, wg)
        + GAs * np.einsum("ig,jg,g->ij", gamma, gamma, wg)
    )
    k = el.local_stiffness(1.0, 1.0, 1.0, 1.0, EI, 1.0, L, phi_y=phi)[0]
    xy = [1, 5, 7, 11]
    # central differences with h = 1e-6 carry ~1e-9 relative error
    np.testing.assert_allclose(
        k[np.ix_(xy, xy)], k_energy, rtol=1e-7, atol=1e-7 * np.abs(k_energy).max()
    )
    # shear strain of the interdependent shapes is constant along the element
    assert np.ptp(gamma, axis=1).max() < 1e-7


def test_lumped_mass_keeps_total_mass_and_is_diagonal():
    m = el.local_mass(RHO, A, IY, IZ, 0.3)
    ml = el.lumped_mass_hrz(m, RHO, A, 0.3, IY + IZ)
    assert np.count_nonzero(ml[0] - np.diag(np.diag(ml[0]))) == 0
    # HRZ: translations carry the element mass, exactly
    np.testing.assert_allclose(ml[0, [1, 7], [1, 7]].sum(), RHO * A * 0.3, rtol=1e-14)
    np.testing.assert_allclose(ml[0, 5, 5], RHO * A * 0.3**3 / 78, rtol=1e-12)


def test_local_axes_orthonormal_and_defaults():
    rng = np.random.default_rng(1)
    x1 = rng.normal(size=(50, 3))
    x2 = x1 + rng.normal(size=(50, 3))
    for ori in (None, rng.normal(size=(50, 3))):
        R = el.local_axes(x1, x2, ori)
        # rotation matrices to round-off
        np.testing.assert_allclose(
            R @ np.transpose(R, (0, 2, 1)), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
        )
        np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=1e-14)
    R = el.local_axes([[0, 0, 0], [0, 0, 0]], [[1.0, 1.0, 0.0], [0, 0, -3.0]])
    # horizontal member: default y is global Z, exactly
    np.testing.assert_allclose(R[0, 1], [0, 0, 1], atol=1e-15)
    # vertical member: default v = global X
    np.testing.assert_allclose(R[1, 1], [1, 0, 0], atol=1e-15)
    with pytest.raises(ValueError, match="parallel"):
        el.local_axes([[0, 0, 0]], [[1.0, 0, 0]], [[2.0, 0, 0]])


def test_to_global_preserves_spectrum():
    k = el.local_stiffness(E, G, A, IY, IZ, 1e-9, 0.5)
    R = el.local_axes([[0, 0, 0]], [[0.3, -0.2, 0.4]], [[0.1, 0.9, 0.2]])
    kg = el.to_global(k, R)
    # similarity transform by an orthogonal matrix
    np.testing.assert_allclose(
        np.linalg.eigvalsh(kg[0]), np.linalg.eigvalsh(k[0]), rtol=1e-9, atol=1e-6
    )


def test_characteristic_roots_match_tables():
    # Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1 (7-8 digits)
    tab = {
        "cantilever": [1.87510407, 4.69409113, 7.85475744, 10.99554073],
        "clamped-clamped": [4.73004074, 7.85320462, 10.99560784, 14.13716549],
        "free-free": [4.73004074, 7.85320462, 10.99560784, 14.13716549],
        "clamped-pinned": [3.92660231, 7.06858275, 10.21017612, 13.35176878],
        "pinned-pinned": [np.pi, 2 * np.pi, 3 * np.pi, 4 * np.pi],
    }
    for bc, ref in tab.items():
        # tables give 9 significant digits
        np.testing.assert_allclose(beam_theory.beta_l(bc, 4), ref, rtol=2e-9)


@pytest.mark.parametrize("bc", ["cantilever", "clamped-clamped", "pinned-pinned", "free-free"])
def test_first_five_bending_frequencies_at_40_elements(bc):
    f = bending_hz(40, bc)
    ref = beam_theory.frequencies_hz(bc, 5, E, IZ, RHO, A, 1.0)
    # cubic element, consistent mass: error ~ (beta h)^4 / 1000, worst 5e-5 for mode 5
    np.testing.assert_allclose(f, ref, rtol=1e-4)


@pytest.mark.parametrize("bc", ["cantilever", "clamped-clamped", "pinned-pinned", "free-free"])
def test_convergence_rate_is_four(bc):
    sizes = np.array([8, 12, 16, 24])
    ref = beam_theory.frequencies_hz(bc, 3, E, IZ, RHO, A, 1.0)[2]
    err = np.array([bending_hz(n, bc, 3)[2] / ref - 1 for n in sizes])
    assert np.all(err > 0)  # consistent mass: upper bounds
    slope = np.polyfit(np.log(1.0 / sizes), np.log(err), 1)[0]
    # mode 3, errors 1e-3 .. 2e-5, far above round-off; h^4 asymptotic rate of cubics
    assert abs(slope - 4.0) < 0.3, slope


def test_lumped_mass_converges():
    ref = beam_theory.frequencies_hz("cantilever", 3, E, IZ, RHO, A, 1.0)
    err = [np.abs(bending_hz(n, "cantilever", 3, lumped=True) / ref - 1) for n in (40, 80)]
    # HRZ lumping is O(h^2): 5.6e-4 at 80 elements for mode 3 (measured)
    np.testing.assert_allclose(bending_hz(80, "cantilever", 3, lumped=True), ref, rtol=1e-3)
    # second order: halving h divides the error by ~4
    np.testing.assert_allclose(err[0] / err[1], 4.0, rtol=0.05)


def test_timoshenko_reduces_to_euler_bernoulli_for_slender_beam():
    f_t = bending_hz(40, "pinned-pinned", 3, shear=True, shear_area=5 / 6, L=10.0)
    f_eb = bending_hz(40, "pinned-pinned", 3, L=10.0)
    ref = beam_theory.frequencies_hz("pinned-pinned", 3, E, IZ, RHO, A, 10.0)
    # L/h = 1000: shear and rotary inertia change f by ~(n pi h/L)^2 ~ 1e-5 relative
    np.testing.assert_allclose(f_t, f_eb, rtol=1e-4)
    np.testing.assert_allclose(f_t, ref, rtol=1e-4)
    assert np.all(f_t < f_eb)


def test_timoshenko_stocky_beam_matches_exact_solution():
    L = 0.05  # L/h = 5
    ref = beam_theory.timoshenko_pinned_hz(4, E, G, IZ, RHO, A, 5 / 6 * A, L)
    f_eb = beam_theory.frequencies_hz("pinned-pinned", 4, E, IZ, RHO, A, L)
    # the shear correction is large (>5 % on mode 1) and must be reproduced
    assert f_eb[0] / ref[0] - 1 > 0.05
    err = [
        bending_hz(n, "pinned-pinned", 4, shear=True, shear_area=5 / 6, L=L) / ref - 1
        for n in (120, 240)
    ]
    # constant shear strain per element makes the rate O(h^2): 6e-5 on mode 4 at 240
    np.testing.assert_allclose(err[1], 0.0, atol=1e-4)
    np.testing.assert_allclose(err[0] / err[1], 4.0, rtol=0.05)
