"""Closed-form natural frequencies of uniform beams, for verification and docs.

Euler-Bernoulli beams of length L: :math:`\\omega_n = (\\beta_n L)^2 \\sqrt{EI / (\\rho A L^4)}`
with :math:`\\beta_n L` the n-th root of the characteristic equation of the end
conditions; the simply supported Timoshenko beam from its exact frequency equation.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "BOUNDARY_CONDITIONS",
    "beta_l",
    "frequencies_hz",
    "timoshenko_pinned_hz",
    "clamped_hinge_clamped_hz",
]

BOUNDARY_CONDITIONS = (
    "cantilever",
    "clamped-clamped",
    "pinned-pinned",
    "free-free",
    "clamped-pinned",
)


def _root(f, lo, hi):
    return brentq(f, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)


def beta_l(bc: str, n_modes: int) -> np.ndarray:
    """Roots :math:`\\beta_n L` of the Euler-Bernoulli characteristic equations.

    .. math::

        \\text{cantilever: } \\cos x \\cosh x = -1, \\quad
        \\text{clamped-clamped, free-free: } \\cos x \\cosh x = 1 \\; (x > 0),

        \\text{pinned-pinned: } \\sin x = 0, \\quad \\text{clamped-pinned: } \\tan x = \\tanh x

    (written with ``1/cosh`` so that large roots stay accurate). Free-free excludes the
    two rigid-body modes.

    Parameters
    ----------
    bc : str
        One of :data:`BOUNDARY_CONDITIONS`.
    n_modes : int

    Returns
    -------
    ndarray, shape (n_modes,)
        Dimensionless roots.

    Examples
    --------
    >>> beta_l("cantilever", 2).round(6).tolist()
    [1.875104, 4.694091]
    """
    n = np.arange(1, n_modes + 1)
    pi = np.pi
    if bc == "cantilever":
        return np.array(
            [_root(lambda x: np.cos(x) + 1 / np.cosh(x), (k - 1) * pi, k * pi) for k in n]
        )
    if bc in ("clamped-clamped", "free-free"):
        return np.array(
            [_root(lambda x: np.cos(x) - 1 / np.cosh(x), k * pi, (k + 1) * pi) for k in n]
        )
    if bc == "pinned-pinned":
        return n * pi
    if bc == "clamped-pinned":
        return np.array(
            [_root(lambda x: np.sin(x) - np.cos(x) * np.tanh(x), k * pi, (k + 0.5) * pi) for k in n]
        )
    raise ValueError(f"bc must be one of {BOUNDARY_CONDITIONS}, got {bc!r}")


def frequencies_hz(bc: str, n_modes: int, E, I, rho, A, L) -> np.ndarray:  # noqa: E741 (I is the glossary name)
    """Euler-Bernoulli bending frequencies of a uniform beam.

    .. math::

        f_n = \\frac{(\\beta_n L)^2}{2 \\pi L^2} \\sqrt{\\frac{E I}{\\rho A}}

    Parameters
    ----------
    bc : str
        One of :data:`BOUNDARY_CONDITIONS`.
    n_modes : int
    E : float
        Young's modulus, Pa.
    I : float
        Second moment of area of the bending plane, m^4.
    rho : float
        Density, kg/m^3.
    A : float
        Area, m^2.
    L : float
        Length, m.

    Returns
    -------
    ndarray, shape (n_modes,)
        Hz.

    Examples
    --------
    >>> round(float(frequencies_hz("pinned-pinned", 1, 1.0, 1.0, 1.0, 1.0, 1.0)[0]), 6)
    1.570796
    """
    return beta_l(bc, n_modes) ** 2 / (2 * np.pi * L**2) * np.sqrt(E * I / (rho * A))


def timoshenko_pinned_hz(n_modes: int, E, G, I, rho, A, shear_area, L) -> np.ndarray:  # noqa: E741 (I is the glossary name)
    """Bending frequencies of a simply supported Timoshenko beam (exact).

    With :math:`w = \\sin(k x) e^{i \\omega t}`, :math:`k = n\\pi/L`, the Timoshenko
    equations give, for the lower (bending) branch,

    .. math::

        \\frac{\\rho^2 I}{\\kappa G} \\omega^4
        - \\left(\\rho A + \\rho I \\left(1 + \\frac{E}{\\kappa G}\\right) k^2\\right) \\omega^2
        + E I k^4 = 0, \\quad \\kappa = A_s / A

    Parameters
    ----------
    n_modes : int
    E, G : float
        Pa.
    I : float
        m^4.
    rho : float
        kg/m^3.
    A, shear_area : float
        Area and shear area, m^2.
    L : float
        m.

    Returns
    -------
    ndarray, shape (n_modes,)
        Hz.

    Examples
    --------
    >>> f_eb = frequencies_hz("pinned-pinned", 1, 1.0, 1e-9, 1.0, 1.0, 1.0)[0]
    >>> f_t = timoshenko_pinned_hz(1, 1.0, 0.4, 1e-9, 1.0, 1.0, 0.8, 1.0)[0]
    >>> bool(abs(f_t / f_eb - 1) < 1e-7)
    True
    """
    k = np.arange(1, n_modes + 1) * np.pi / L
    kappa = shear_area / A
    a = rho**2 * I / (kappa * G)
    b = rho * A + rho * I * (1 + E / (kappa * G)) * k**2
    c = E * I * k**4
    # Smaller root of a w^4 - b w^2 + c = 0 in the cancellation-free form.
    omega2 = 2 * c / (b + np.sqrt(b * b - 4 * a * c))
    return np.sqrt(omega2) / (2 * np.pi)


def clamped_hinge_clamped_hz(n_modes: int, E, I, rho, A, L) -> np.ndarray:  # noqa: E741 (I is the glossary name)
    """Frequencies of a beam clamped at both ends with a frictionless hinge at midspan.

    Symmetric modes have zero shear and moment at the hinge (each half is a cantilever
    of length L/2); antisymmetric ones zero deflection and moment (each half is
    clamped-pinned):

    .. math::

        \\{f\\} = \\mathrm{sort}\\left(f^{cantilever}(L/2) \\cup f^{clamped-pinned}(L/2)\\right)

    Parameters
    ----------
    n_modes : int
    E, I, rho, A, L : float
        As in :func:`frequencies_hz`; L is the whole span.

    Returns
    -------
    ndarray, shape (n_modes,)
        Hz.

    Examples
    --------
    >>> f = clamped_hinge_clamped_hz(2, 1.0, 1.0, 1.0, 1.0, 2.0)
    >>> bool(f[0] == frequencies_hz("cantilever", 1, 1.0, 1.0, 1.0, 1.0, 1.0)[0])
    True
    """
    half = L / 2
    both = np.concatenate(
        [
            frequencies_hz("cantilever", n_modes, E, I, rho, A, half),
            frequencies_hz("clamped-pinned", n_modes, E, I, rho, A, half),
        ]
    )
    return np.sort(both)[:n_modes]
