"""Element matrices of the 3D two-node frame (beam) element, vectorised over elements.

Every function takes arrays of shape ``(n,)`` (one entry per element, scalars
broadcast) and returns stacked matrices of shape ``(n, 12, 12)``.

DOF ordering
------------
Local element DOFs (element axes x = node 1 -> node 2, y, z from the section
orientation), in this order::

    0 u1   1 v1   2 w1   3 tx1   4 ty1   5 tz1
    6 u2   7 v2   8 w2   9 tx2  10 ty2  11 tz2

u, v, w are displacements along local x, y, z (m); tx, ty, tz rotations about them (rad).
Bending in the x-y plane (v, tz; ``tz = dv/dx`` for Euler-Bernoulli) uses ``Iz`` and the
shear area for shear along y; bending in the x-z plane (w, ty; ``ty = -dw/dx``) uses
``Iy`` and the shear area along z. The global element vector has the same layout with
global ``ux uy uz rx ry rz`` per node, and ``u_local = Lambda @ u_global`` with
``Lambda = blockdiag(R, R, R, R)``, ``R`` the element axes as rows.

Timoshenko option
-----------------
Shear deformation enters through the shear parameter
:math:`\\Phi = 12 E I / (G A_s L^2)` of each bending plane with the interdependent
interpolation (exact static shape functions of a Timoshenko beam; Przemieniecki,
*Theory of Matrix Structural Analysis*, 1968, Sec. 5.6 and 11.5). The consistent mass then
includes rotary inertia of the section; ``Phi = 0`` without rotary inertia is the classical
Euler-Bernoulli element.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "VERTICAL_TOL",
    "shear_parameter",
    "local_stiffness",
    "local_mass",
    "lumped_mass_hrz",
    "bending_shape_functions",
    "bending_mass_quadrature",
    "local_axes",
    "transformation",
    "to_global",
]

#: A member whose axis is within this angle (rad, as ``|e_x x Z|``) of global Z counts as
#: vertical for the default orientation.
VERTICAL_TOL = 1e-3

# DOF indices of the two bending planes, in the order (v1, t1, v2, t2).
_XY = np.array([1, 5, 7, 11])
_XZ = np.array([2, 4, 8, 10])
_AXIAL = np.array([0, 6])
_TORSION = np.array([3, 9])
# The x-z plane is the x-y plane with the rotation sign flipped (ty = -dw/dx).
_XZ_SIGN = np.array([1.0, -1.0, 1.0, -1.0])

# 4-point Gauss-Legendre on [0, 1]: exact for the degree-6 products of cubic shapes.
_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


def shear_parameter(E, G, I, shear_area, L):  # noqa: E741 (I is the glossary name)
    """Timoshenko shear parameter of one bending plane.

    .. math::

        \\Phi = \\frac{12 E I}{G A_s L^2}

    Parameters
    ----------
    E, G : array_like, shape (n,)
        Young's and shear modulus, Pa.
    I : array_like, shape (n,)
        Second moment of area of the bending plane, m^4.
    shear_area : array_like, shape (n,)
        Shear area A_s, m^2; ``inf`` or ``nan`` gives 0 (no shear deformation).
    L : array_like, shape (n,)
        Element length, m.

    Returns
    -------
    ndarray, shape (n,)
        Phi, dimensionless.

    Examples
    --------
    >>> float(shear_parameter(1.0, 0.5, 1.0, 2.0, 1.0))
    12.0
    """
    E, G, I, As, L = np.broadcast_arrays(*(np.asarray(a, float) for a in (E, G, I, shear_area, L)))  # noqa: E741 (I is the glossary name)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = 12.0 * E * I / (G * As * L**2)
    return np.where(np.isfinite(phi), phi, 0.0)


def _bending_stiffness(EI, L, phi):
    """(n, 4, 4) stiffness of the x-y bending plane in (v1, t1, v2, t2)."""
    c = EI / ((1.0 + phi) * L**3)
    L2 = L * L
    k = np.empty(EI.shape + (4, 4))
    k[:, 0, 0] = k[:, 2, 2] = 12.0
    k[:, 0, 2] = k[:, 2, 0] = -12.0
    k[:, 0, 1] = k[:, 1, 0] = k[:, 0, 3] = k[:, 3, 0] = 6.0 * L
    k[:, 1, 2] = k[:, 2, 1] = k[:, 2, 3] = k[:, 3, 2] = -6.0 * L
    k[:, 1, 1] = k[:, 3, 3] = (4.0 + phi) * L2
    k[:, 1, 3] = k[:, 3, 1] = (2.0 - phi) * L2
    return k * c[:, None, None]


def local_stiffness(E, G, A, Iy, Iz, J, L, phi_y=0.0, phi_z=0.0):
    """Local stiffness matrices of 3D frame elements (Timoshenko if ``phi > 0``).

    .. math::

        k_{bend} = \\frac{E I}{(1+\\Phi) L^3}
        \\begin{bmatrix} 12 & 6L & -12 & 6L \\\\ 6L & (4+\\Phi)L^2 & -6L & (2-\\Phi)L^2 \\\\
        -12 & -6L & 12 & -6L \\\\ 6L & (2-\\Phi)L^2 & -6L & (4+\\Phi)L^2 \\end{bmatrix},
        \\quad k_{ax} = \\frac{EA}{L}\\begin{bmatrix}1&-1\\\\-1&1\\end{bmatrix},
        \\quad k_{tor} = \\frac{GJ}{L}\\begin{bmatrix}1&-1\\\\-1&1\\end{bmatrix}

    Parameters
    ----------
    E, G : array_like, shape (n,)
        Moduli, Pa.
    A : array_like, shape (n,)
        Area, m^2.
    Iy, Iz : array_like, shape (n,)
        Second moments about local y (x-z bending) and local z (x-y bending), m^4.
    J : array_like, shape (n,)
        Torsion constant, m^4.
    L : array_like, shape (n,)
        Length, m.
    phi_y, phi_z : array_like, shape (n,)
        Shear parameters (:func:`shear_parameter`) of the x-y plane (shear along y,
        with ``Iz``) and of the x-z plane (shear along z, with ``Iy``); 0: Euler-Bernoulli.

    Returns
    -------
    ndarray, shape (n, 12, 12)
        N/m, N/rad, N m/rad blocks in the local DOF order of the module notes.

    Examples
    --------
    >>> k = local_stiffness(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    >>> float(k[0, 1, 1]), float(k[0, 5, 5])
    (12.0, 4.0)
    """
    E, G, A, Iy, Iz, J, L, phi_y, phi_z = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(a, float)) for a in (E, G, A, Iy, Iz, J, L, phi_y, phi_z))
    )
    n = E.shape[0]
    k = np.zeros((n, 12, 12))
    ka = E * A / L
    kt = G * J / L
    for idx, c in ((_AXIAL, ka), (_TORSION, kt)):
        k[:, idx[0], idx[0]] = k[:, idx[1], idx[1]] = c
        k[:, idx[0], idx[1]] = k[:, idx[1], idx[0]] = -c
    k[:, _XY[:, None], _XY[None, :]] = _bending_stiffness(E * Iz, L, phi_y)
    kxz = _bending_stiffness(E * Iy, L, phi_z) * np.outer(_XZ_SIGN, _XZ_SIGN)
    k[:, _XZ[:, None], _XZ[None, :]] = kxz
    return k


def bending_shape_functions(xi, L, phi):
    """Interdependent (Timoshenko) shape functions of one bending plane.

    .. math::

        v(\\xi) = N_v(\\xi) d, \\quad \\psi(\\xi) = N_\\psi(\\xi) d, \\quad
        d = (v_1, \\theta_1, v_2, \\theta_2)

    with :math:`N_\\psi = dN_v/dx` when :math:`\\Phi = 0` (Euler-Bernoulli Hermite cubics).

    Parameters
    ----------
    xi : array_like, shape (g,)
        Positions along the element, x / L.
    L : array_like, shape (n,)
        Length, m.
    phi : array_like, shape (n,)
        Shear parameter.

    Returns
    -------
    Nv, Npsi : ndarray, shape (n, 4, g)
        Deflection (m per unit DOF) and section rotation (rad per unit DOF) shapes.

    Examples
    --------
    >>> Nv, Npsi = bending_shape_functions([0.5], [2.0], [0.0])
    >>> float(Nv[0, 0, 0]), float(Npsi[0, 1, 0])
    (0.5, -0.25)
    """
    x = np.asarray(xi, float)[None, :]
    L = np.atleast_1d(np.asarray(L, float))[:, None]
    p = np.atleast_1d(np.asarray(phi, float))[:, None]
    d = 1.0 / (1.0 + p)
    nv = np.stack(
        [
            d * (2 * x**3 - 3 * x**2 - p * x + 1 + p),
            d * L * (x**3 - (2 + p / 2) * x**2 + (1 + p / 2) * x),
            d * (-2 * x**3 + 3 * x**2 + p * x),
            d * L * (x**3 - (1 - p / 2) * x**2 - (p / 2) * x),
        ],
        axis=1,
    )
    npsi = np.stack(
        [
            d * 6.0 / L * (x**2 - x),
            d * (3 * x**2 - (4 + p) * x + 1 + p),
            d * 6.0 / L * (x - x**2),
            d * (3 * x**2 - (2 - p) * x),
        ],
        axis=1,
    )
    return nv, npsi


def bending_mass_quadrature(rhoA, rhoI, L, phi):
    """Consistent mass of the x-y bending plane by exact Gauss quadrature of the shapes.

    .. math::

        m = \\int_0^L \\left(\\rho A N_v^T N_v + \\rho I N_\\psi^T N_\\psi\\right) dx

    The reference for the closed form used in assembly (tests compare the two).

    Parameters
    ----------
    rhoA : ndarray, shape (n,)
        Mass per length, kg/m.
    rhoI : ndarray, shape (n,)
        Rotary inertia per length, kg m.
    L, phi : ndarray, shape (n,)
        Length (m) and shear parameter.

    Returns
    -------
    ndarray, shape (n, 4, 4)
        In (v1, t1, v2, t2).

    Examples
    --------
    >>> one = np.ones(1)
    >>> m = bending_mass_quadrature(420 * one, 0 * one, one, 0 * one)
    >>> round(float(m[0, 0, 0]), 9)
    156.0
    """
    nv, npsi = bending_shape_functions(_GX, L, phi)
    m = np.einsum("nig,njg,g->nij", nv, nv, _GW) * (rhoA * L)[:, None, None]
    m += np.einsum("nig,njg,g->nij", npsi, npsi, _GW) * (rhoI * L)[:, None, None]
    return m


def _bending_mass(rhoA, rhoI, L, p):
    """(n, 4, 4) consistent mass of the x-y plane, closed form (Przemieniecki 1968)."""
    L2 = L * L
    c = rhoA * L / (1 + p) ** 2
    r = rhoI / ((1 + p) ** 2 * L)
    m11 = c * (13 / 35 + 7 * p / 10 + p**2 / 3) + r * 6 / 5
    m12 = c * (11 / 210 + 11 * p / 120 + p**2 / 24) * L + r * (1 / 10 - p / 2) * L
    m13 = c * (9 / 70 + 3 * p / 10 + p**2 / 6) - r * 6 / 5
    m14 = -c * (13 / 420 + 3 * p / 40 + p**2 / 24) * L + r * (1 / 10 - p / 2) * L
    m22 = c * (1 / 105 + p / 60 + p**2 / 120) * L2 + r * (2 / 15 + p / 6 + p**2 / 3) * L2
    m24 = -c * (1 / 140 + p / 60 + p**2 / 120) * L2 + r * (-1 / 30 - p / 6 + p**2 / 6) * L2
    m = np.empty(L.shape + (4, 4))
    m[:, 0, 0] = m[:, 2, 2] = m11
    m[:, 1, 1] = m[:, 3, 3] = m22
    m[:, 0, 1] = m[:, 1, 0] = m12
    m[:, 2, 3] = m[:, 3, 2] = -m12
    m[:, 0, 2] = m[:, 2, 0] = m13
    m[:, 0, 3] = m[:, 3, 0] = m14
    m[:, 1, 2] = m[:, 2, 1] = -m14
    m[:, 1, 3] = m[:, 3, 1] = m24
    return m


def local_mass(rho, A, Iy, Iz, L, phi_y=0.0, phi_z=0.0, rotary=False, Ip=None):
    """Local consistent mass matrices of 3D frame elements.

    .. math::

        m_{bend} = \\int_0^L \\left(\\rho A N_v^T N_v + \\rho I N_\\psi^T N_\\psi\\right) dx,
        \\quad m_{ax} = \\frac{\\rho A L}{6}\\begin{bmatrix}2&1\\\\1&2\\end{bmatrix},
        \\quad m_{tor} = \\frac{\\rho I_p L}{6}\\begin{bmatrix}2&1\\\\1&2\\end{bmatrix}

    With ``phi = 0`` and ``rotary=False`` the bending block is the classical
    :math:`\\rho A L / 420 \\, [156, 22L, 54, -13L; ...]`.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Density, kg/m^3.
    A : array_like, shape (n,)
        Area, m^2.
    Iy, Iz : array_like, shape (n,)
        Second moments of area, m^4 (rotary inertia of the two bending planes).
    L : array_like, shape (n,)
        Length, m.
    phi_y, phi_z : array_like, shape (n,)
        Shear parameters of the x-y and x-z planes.
    rotary : bool
        Include the rotary inertia of the section in bending (Timoshenko / Rayleigh).
    Ip : array_like, shape (n,), optional
        Polar moment of area for the torsional inertia, m^4; default ``Iy + Iz``.

    Returns
    -------
    ndarray, shape (n, 12, 12)
        kg, kg m, kg m^2 blocks in the local DOF order of the module notes.

    Examples
    --------
    >>> m = local_mass(1.0, 420.0, 1.0, 1.0, 1.0)
    >>> round(float(m[0, 1, 1]), 9), round(float(m[0, 1, 7]), 9)
    (156.0, 54.0)
    """
    rho, A, Iy, Iz, L, phi_y, phi_z = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(a, float)) for a in (rho, A, Iy, Iz, L, phi_y, phi_z))
    )
    Ip = Iy + Iz if Ip is None else np.broadcast_to(np.asarray(Ip, float), L.shape)
    n = L.shape[0]
    m = np.zeros((n, 12, 12))
    ma = rho * A * L / 6.0
    mt = rho * Ip * L / 6.0
    for idx, c in ((_AXIAL, ma), (_TORSION, mt)):
        m[:, idx[0], idx[0]] = m[:, idx[1], idx[1]] = 2.0 * c
        m[:, idx[0], idx[1]] = m[:, idx[1], idx[0]] = c
    r = 1.0 if rotary else 0.0
    m[:, _XY[:, None], _XY[None, :]] = _bending_mass(rho * A, r * rho * Iz, L, phi_y)
    mxz = _bending_mass(rho * A, r * rho * Iy, L, phi_z) * np.outer(_XZ_SIGN, _XZ_SIGN)
    m[:, _XZ[:, None], _XZ[None, :]] = mxz
    return m


def lumped_mass_hrz(m_consistent, rho, A, L, Ip):
    """Diagonal (HRZ) lumping of local consistent mass matrices.

    Each field's diagonal is scaled so that its translational part carries the element
    mass (Hinton, Rock and Zienkiewicz 1976):

    .. math::

        m^{lump}_{ii} = m_{ii} \\frac{\\rho A L}{\\sum_{j \\in field} m_{jj}}

    For the Euler-Bernoulli element this gives :math:`\\rho A L / 2` per translation,
    :math:`\\rho A L^3 / 78` per bending rotation and :math:`\\rho I_p L / 2` in torsion.

    Parameters
    ----------
    m_consistent : ndarray, shape (n, 12, 12)
        From :func:`local_mass`.
    rho, A, L, Ip : array_like, shape (n,)
        Density (kg/m^3), area (m^2), length (m), polar moment (m^4).

    Returns
    -------
    ndarray, shape (n, 12, 12)
        Diagonal local mass, kg and kg m^2.

    Examples
    --------
    >>> m = lumped_mass_hrz(local_mass(1.0, 1.0, 1.0, 1.0, 1.0), 1.0, 1.0, 1.0, 2.0)
    >>> float(m[0, 0, 0]), round(float(m[0, 5, 5]) * 78, 12)
    (0.5, 1.0)
    """
    d = np.diagonal(m_consistent, axis1=1, axis2=2).copy()
    mass = np.broadcast_to(np.asarray(rho * A * L, float), d.shape[:1])
    torsion = np.broadcast_to(np.asarray(rho * Ip * L, float), d.shape[:1])
    # (all DOFs of the field, its translational DOFs, the field's total mass)
    for field, trans, total in (
        (_AXIAL, _AXIAL, mass),
        (_XY, _XY[[0, 2]], mass),
        (_XZ, _XZ[[0, 2]], mass),
        (_TORSION, _TORSION, torsion),
    ):
        d[:, field] *= (total / d[:, trans].sum(axis=1))[:, None]
    out = np.zeros_like(m_consistent)
    i = np.arange(12)
    out[:, i, i] = d
    return out


def local_axes(x1, x2, orientation=None):
    """Element axes from end coordinates and the section orientation vector.

    .. math::

        e_x = \\frac{x_2 - x_1}{|x_2 - x_1|}, \\quad
        e_z = \\frac{e_x \\times v}{|e_x \\times v|}, \\quad e_y = e_z \\times e_x

    so local y lies in the plane of the member and the orientation vector ``v``, on
    its side. Default ``v`` (rows of NaN, or ``orientation=None``): global Z, so local
    y points "up" as far as the member allows; for members within
    :data:`VERTICAL_TOL` of vertical, global X.

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 3)
        End coordinates, m.
    orientation : array_like, shape (n, 3) or (3,), optional
        Orientation vectors (any length), NaN rows for the default.

    Returns
    -------
    ndarray, shape (n, 3, 3)
        Rows e_x, e_y, e_z in global coordinates.

    Raises
    ------
    ValueError
        If an element has zero length or its orientation vector is parallel to it
        (the caller turns this into an InputError naming the item).

    Examples
    --------
    >>> R = local_axes([[0, 0, 0]], [[0, 0, 2.0]])
    >>> R[0].round(12).tolist()
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    x1 = np.atleast_2d(np.asarray(x1, float))
    x2 = np.atleast_2d(np.asarray(x2, float))
    d = x2 - x1
    length = np.linalg.norm(d, axis=1)
    if np.any(length <= 0.0):
        raise ValueError(f"zero-length element(s) {np.flatnonzero(length <= 0.0).tolist()}")
    ex = d / length[:, None]
    v = np.full_like(ex, np.nan) if orientation is None else np.array(orientation, float)
    v = np.broadcast_to(v, ex.shape).copy()
    default = np.isnan(v).any(axis=1)
    vertical = np.linalg.norm(np.cross(ex, [0.0, 0.0, 1.0]), axis=1) < VERTICAL_TOL
    v[default] = [0.0, 0.0, 1.0]
    v[default & vertical] = [1.0, 0.0, 0.0]
    ez = np.cross(ex, v)
    nz = np.linalg.norm(ez, axis=1)
    bad = nz <= 1e-9 * np.linalg.norm(v, axis=1)
    if np.any(bad):
        raise ValueError(f"orientation parallel to element(s) {np.flatnonzero(bad).tolist()}")
    ez /= nz[:, None]
    ey = np.cross(ez, ex)
    return np.stack([ex, ey, ez], axis=1)


def transformation(axes):
    """Block-diagonal 12x12 transformation ``u_local = Lambda @ u_global``.

    .. math::

        \\Lambda = \\mathrm{diag}(R, R, R, R), \\quad R = [e_x; e_y; e_z]

    Parameters
    ----------
    axes : ndarray, shape (n, 3, 3)
        From :func:`local_axes`.

    Returns
    -------
    ndarray, shape (n, 12, 12)

    Examples
    --------
    >>> float(transformation(np.eye(3)[None]).trace(axis1=1, axis2=2)[0])
    12.0
    """
    axes = np.asarray(axes, float)
    lam = np.zeros((axes.shape[0], 12, 12))
    for b in range(4):
        lam[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = axes
    return lam


def to_global(k_local, axes):
    """Rotate local element matrices to global axes.

    .. math::

        k_{global} = \\Lambda^T k_{local} \\Lambda

    Parameters
    ----------
    k_local : ndarray, shape (n, 12, 12)
    axes : ndarray, shape (n, 3, 3)

    Returns
    -------
    ndarray, shape (n, 12, 12)

    Examples
    --------
    >>> k = np.eye(12)[None]
    >>> bool(np.allclose(to_global(k, local_axes([[0, 0, 0]], [[1.0, 1, 1]])), k))
    True
    """
    n = k_local.shape[0]
    R = np.asarray(axes, float)
    # Right then left product, one 3x3 block at a time (10x faster than a 12x12 matmul).
    X = (k_local.reshape(n, 12, 4, 3) @ R[:, None]).reshape(n, 4, 3, 12)
    return (np.swapaxes(R, 1, 2)[:, None] @ X).reshape(n, 12, 12)
