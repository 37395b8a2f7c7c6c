r"""Uniform beams and the first clamped-free mode: the modal inputs of the paper's examples.

Fig. 13 of the paper, which gives the dimensions of the test pieces, is missing; the
paper gives only ``E = 71,000 N/mm^2`` for the aluminium. The density and Poisson's
ratio below are ours.

The reference coordinate of configuration 1 is the tip deflection; modal quantities
use the first clamped-free mode ``phi`` normalised to 1 at the tip:

.. math::

    m^* = \rho A \int_0^L \phi^2\,dx = \frac{\rho A L}{4}, \qquad
    k^* = (2\pi f_1)^2 m^* = \frac{(\beta_1 L)^4}{4}\frac{EI}{L^3}
    = 3.0906\,\frac{EI}{L^3},

    \frac{M_0}{a} = EI\,\frac{\phi''(0)}{\phi(L)}
    = \frac{2 (\beta_1 L)^2}{\phi(L)} \frac{EI}{L^2} = 3.5160\,\frac{EI}{L^2},
    \qquad
    \frac{P}{a} = EI\,\frac{|\phi'''(0)|}{\phi(L)}
    = \frac{2\sigma_1 (\beta_1 L)^3}{\phi(L)}\frac{EI}{L^3} = 4.8398\,\frac{EI}{L^3}

with ``phi(x) = cosh bx - cos bx - s1 (sinh bx - sin bx)``, ``b L = 1.87510``,
``s1 = 0.73410``, ``phi(L) = 2``. These are the root moment and shear of the contact
mode shape per unit tip amplitude, i.e. what an FE model's element end forces give for
the tip-normalised mode; the static tip-load values ``3 EI/L^2`` and ``3 EI/L^3`` would
be the alternative (Eq. 24's reading), 15 % and 3 % lower. The moment and the
stiffness must come from the same shape for the loss factor ``4 E_FL / E_I`` to be
consistent, so the modal ones are used throughout.
"""

# ruff: noqa: E741, E743  (I is the paper's symbol)
from __future__ import annotations

import math
from dataclasses import dataclass

from jointnet._validate import number
from jointnet.errors import InputError

__all__ = [
    "BETA1L",
    "E_ALUMINIUM",
    "RHO_ALUMINIUM",
    "NU_ALUMINIUM",
    "G_STANDARD",
    "RectBeam",
    "CantileverMode",
    "cantilever_mode",
    "cantilever_frequency",
]

#: First root of 1 + cos(x) cosh(x) = 0: beta_1 L of the clamped-free beam.
BETA1L = 1.8751040687119611
#: The paper's Young's modulus of aluminium, 71,000 N/mm^2, in Pa.
E_ALUMINIUM = 71e9
#: Density of aluminium (ours; the paper does not give it), kg/m^3.
RHO_ALUMINIUM = 2700.0
#: Poisson's ratio of aluminium (ours; only the FE models use it), -.
NU_ALUMINIUM = 0.33
#: Standard gravity, m/s^2.
G_STANDARD = 9.80665


def positive(value: float, item: str) -> float:
    """``value`` as a float, checked finite and > 0 (:class:`InputError` naming ``item``)."""
    return number(value, item, strict=True)


def nonnegative(value: float, item: str) -> float:
    """``value`` as a float, checked finite and >= 0 (:class:`InputError` naming ``item``)."""
    return number(value, item)


@dataclass(frozen=True)
class RectBeam:
    """A uniform beam of rectangular section bending about its width.

    Attributes
    ----------
    length : float
        m.
    width : float
        m, along the bending axis.
    thickness : float
        m, in the bending direction.
    E : float
        Young's modulus, Pa.
    rho : float
        Density, kg/m^3.
    nu : float
        Poisson's ratio (-), in [0, 0.5); only the FE models use it (torsion).
    """

    length: float
    width: float
    thickness: float
    E: float = E_ALUMINIUM
    rho: float = RHO_ALUMINIUM
    nu: float = NU_ALUMINIUM

    def __post_init__(self) -> None:
        for item in ("length", "width", "thickness", "E", "rho"):
            positive(getattr(self, item), item)
        if not nonnegative(self.nu, "nu") < 0.5:
            raise InputError(f"must lie in [0, 0.5), got {self.nu!r}", item="nu")

    @property
    def area(self) -> float:
        """Section area, m^2."""
        return self.width * self.thickness

    @property
    def I(self) -> float:
        """Second moment of area about the bending axis, m^4."""
        return self.width * self.thickness**3 / 12.0

    @property
    def EI(self) -> float:
        """Bending stiffness, N m^2."""
        return self.E * self.I

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return self.rho * self.area * self.length


@dataclass(frozen=True)
class CantileverMode:
    """First clamped-free mode of a beam, normalised to 1 at the tip.

    Attributes
    ----------
    freq_hz : float
        ``f1`` (Hz).
    m_star, k_star : float
        Modal mass (kg) and stiffness (N/m) in the tip coordinate.
    moment_per_tip : float
        Root bending moment per unit tip deflection, ``EI phi''(0)/phi(L)`` (N m/m).
    shear_per_tip : float
        Root shear force per unit tip deflection, ``EI |phi'''(0)|/phi(L)`` (N/m).
    """

    freq_hz: float
    m_star: float
    k_star: float
    moment_per_tip: float
    shear_per_tip: float


def cantilever_frequency(E: float, I: float, rho: float, A: float, L: float) -> float:
    r"""First bending frequency of a clamped-free Euler-Bernoulli beam, Hz.

    .. math::

        f_1 = \frac{\beta_1^2}{2\pi} \sqrt{\frac{E I}{\rho A L^4}}, \quad
        \beta_1 = 1.87510

    Parameters
    ----------
    E : float
        Pa.
    I : float
        Second moment of area about the bending axis, m^4.
    rho : float
        kg/m^3.
    A : float
        m^2.
    L : float
        m.

    Examples
    --------
    >>> round(cantilever_frequency(71e9, 0.02 * 0.002**3 / 12, 2700.0, 0.02 * 0.002, 0.5), 3)
    6.627
    """
    return BETA1L**2 / (2.0 * math.pi) * math.sqrt(E * I / (rho * A * L**4))


def cantilever_mode(beam: RectBeam) -> CantileverMode:
    r"""First mode of a clamped-free Euler-Bernoulli beam, tip-normalised (module notes).

    .. math::

        f_1 = \frac{(\beta_1 L)^2}{2\pi}\sqrt{\frac{EI}{\rho A L^4}}, \quad
        m^* = \frac{\rho A L}{4}, \quad k^* = (2\pi f_1)^2 m^*, \quad
        \frac{M_0}{a} = EI\frac{\phi''(0)}{\phi(L)}, \quad
        \frac{P}{a} = EI\frac{|\phi'''(0)|}{\phi(L)}

    Parameters
    ----------
    beam : RectBeam

    Returns
    -------
    CantileverMode

    Examples
    --------
    >>> beam = RectBeam(0.5, 0.02, 0.002)
    >>> m = cantilever_mode(beam)
    >>> round(m.freq_hz, 3), round(m.moment_per_tip * 0.5**2 / beam.EI, 4)
    (6.627, 3.516)
    """
    bl = BETA1L
    L = beam.length
    s1 = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))
    phi_l = math.cosh(bl) - math.cos(bl) - s1 * (math.sinh(bl) - math.sin(bl))
    freq = cantilever_frequency(beam.E, beam.I, beam.rho, beam.area, L)
    # int_0^L phi^2 dx = L phi(L)^2 / 4 for every clamped-free mode, so m* = rho A L / 4
    m_star = beam.rho * beam.area * L / 4.0
    k_star = (2.0 * math.pi * freq) ** 2 * m_star
    moment = beam.EI * 2.0 * (bl / L) ** 2 / phi_l
    shear = beam.EI * 2.0 * s1 * (bl / L) ** 3 / phi_l
    return CantileverMode(freq, m_star, k_star, moment, shear)
