r"""The paper's experiments (Sec. III, Figs. 12-16) as data and single-joint inputs.

Fig. 13, which gives the dimensions of the test pieces, is missing from the text; the
dimensions below are **ours** (lab-scale aluminium strips, the same numbers as the FE
builders in :mod:`jointnet.builders.paper` for configuration 1). The paper gives only
``E = 71,000 N/mm^2``, ``delta_SL = 0.01``, the constricting stresses
``sigma = n = 0.75, 1.25 N/mm^2``, the rotating-free angles ``theta0 = 0.02, 0.01 rad``
and, for configuration 2, an 8-mm hole with 6- and 7-mm pins (``eps = 1.0, 0.5 mm``).

Configuration 1 (a vertical cantilever whose root is the joint)
---------------------------------------------------------------
The reference coordinate is the tip deflection. ``f1`` is the clamped cantilever's
first frequency and ``f0 = 0`` (floating, the beam turns as a rigid body: Eq. 3).
Modal quantities use the first clamped-free mode ``phi`` normalised to 1 at the tip:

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

- Small-clearance joint (Fig. 15): ``eps = theta0 L`` at the tip; Eqs. (3), (17) with
  ``n = 0`` and (25) (friction), (37) (gravity, the beam's whole weight ``m g`` on the
  joint, which is vertical); structural damping.
- Constricted joint (Fig. 14): Eqs. (3), (17) and (23) with the joint length ``l``
  (the paper caps the effective length of Eq. 21 at the actual length, and the
  reaction law of Eq. 20 needs constants ``k_alpha, k_beta`` that the paper identified
  experimentally and does not print). **What ``eps`` means for a prestressed joint is
  our reading**: the tip travel that the joint's own compliance allows under the
  friction of the prestress alone (``Q = 0`` in Eq. 17), the root deflection of
  Eq. (19) plus the root rotation of Eq. (10) carried to the tip,

  .. math::

      \varepsilon = w_0 + \theta_j L, \quad
      w_0 = \frac{\mu b h n\, l^3}{6 E I} - \frac{\mu n l^2}{h E}, \quad
      \theta_j = \frac{\mu b h n\, l^2}{2 E I} - \frac{2 \mu n l}{h E}

  (0.22 and 0.37 mm here for n = 0.75 and 1.25 N/mm^2). It only sets how the
  frequency of Eq. (3) falls at small amplitudes; ``eps`` can be given instead.

Configuration 2 (a beam fixed at both ends with a pin joint)
------------------------------------------------------------
The pin is off centre (ours: 0.55 of the length) so that the two halves differ:
identical halves have ``f_a = f_b`` and Eq. (28) gives no impact loss. While the pin
floats each half is a clamped-free cantilever with its own tip-normalised modal mass
``m* = rho A L_i / 4`` and frequency; the tips collide across ``eps``. The model is the
two-tip system of :mod:`jointnet.sim.two_cantilever`. The reference coordinate is the
**mass centre of the two tips**, ``(m_a x_a + m_b x_b)/(m_a + m_b)``: its velocity is
continuous through an impact, and it is the displacement whose envelope measured ``C``
in the calibration (:mod:`jointnet.calibration`). The paper takes ``f = f0 = f1``
(Sec. III); we use the stuck pair's frequency
``f1 = sqrt((k_a + k_b)/(m_a + m_b)) / 2 pi``. The clearance lies in the *relative*
coordinate ``x_a - x_b``, not in the reference one, so the peak of the reference
displacement is the amplitude itself (``peak = a``); ``eps`` enters only Eq. (28).
Eq. (28) uses the calibrated constants (``jointnet/data/impact_calibration.json``) by
default, or the paper's.

The references use viscous damping whose per-cycle ratio is ``1 - delta_SL``: the
paper's ``xi_SL = 1 - (1 - delta_SL)^2`` is exact for ``delta_SL = 1 - a1/a0``
(Eq. 36's approximate form), so that is the decrement the reference is given.
"""

# ruff: noqa: E741, E743  (l and I are the paper's symbols)
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from jointnet._validate import number
from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SingleJointDecay,
    SmallClearanceFriction,
    predict_single_joint,
)
from jointnet.errors import InputError
from jointnet.laws.impact import (
    PAPER_IMPACT,
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    ImpactCalibration,
    load_amplitude_law,
    load_amplitude_table,
    load_impact_calibration,
)
from jointnet.model import frozen_array

__all__ = [
    "BETA1L",
    "EXAMPLE_NAMES",
    "RectBeam",
    "CantileverMode",
    "cantilever_mode",
    "Config1",
    "Config2",
    "SingleJointCase",
    "config1_case",
    "config2_case",
    "case_from_config",
    "example_config",
    "calibrated_impact",
    "calibrated_amplitude_law",
    "predict_case",
    "DecayCurves",
    "prediction_curves",
    "reference_curves",
    "Comparison",
    "compare_curves",
    "reference_damping_ratio",
]

#: First root of 1 + cos(x) cosh(x) = 0: beta_1 L of the clamped-free beam.
BETA1L = 1.8751040687119611
#: The paper's Young's modulus of aluminium, 71,000 N/mm^2.
E_ALUMINIUM = 71e9
#: Density of aluminium (ours; the paper does not give it), kg/m^3.
RHO_ALUMINIUM = 2700.0
#: Standard gravity, m/s^2.
G_STANDARD = 9.80665

EXAMPLE_NAMES: tuple[str, ...] = ("config1-constricted", "config1-small-clearance", "config2")


def _pos(value: float, item: str) -> float:
    return number(value, item, strict=True)


def _nonneg(value: float, item: str) -> float:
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
    """

    length: float
    width: float
    thickness: float
    E: float = E_ALUMINIUM
    rho: float = RHO_ALUMINIUM

    def __post_init__(self) -> None:
        for item in ("length", "width", "thickness", "E", "rho"):
            _pos(getattr(self, item), item)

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
    >>> m = cantilever_mode(RectBeam(0.5, 0.02, 0.002))
    >>> round(m.freq_hz, 3), round(m.moment_per_tip * 0.5**2 / beam_ei(0.5, 0.02, 0.002), 4)
    (6.627, 3.516)
    """
    bl = BETA1L
    L = beam.length
    s1 = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))
    phi_l = math.cosh(bl) - math.cos(bl) - s1 * (math.sinh(bl) - math.sin(bl))
    freq = bl**2 / (2.0 * math.pi) * math.sqrt(beam.EI / (beam.rho * beam.area * L**4))
    # int_0^L phi^2 dx = L phi(L)^2 / 4 for every clamped-free mode, so m* = rho A L / 4
    m_star = beam.rho * beam.area * L / 4.0
    k_star = (2.0 * math.pi * freq) ** 2 * m_star
    moment = beam.EI * 2.0 * (bl / L) ** 2 / phi_l
    shear = beam.EI * 2.0 * s1 * (bl / L) ** 3 / phi_l
    return CantileverMode(freq, m_star, k_star, moment, shear)


def beam_ei(length: float, width: float, thickness: float) -> float:
    """``EI`` (N m^2) of an aluminium strip (E = 71 GPa); a helper for the doctests."""
    return RectBeam(length, width, thickness).EI


@dataclass(frozen=True)
class Config1:
    """The paper's configuration 1: a vertical cantilever on a root joint (ours: sizes).

    Attributes
    ----------
    root : str
        ``"small_clearance"`` (Fig. 15) or ``"constricted"`` (Fig. 14).
    beam : RectBeam
        The cantilever (ours: 500 x 20 x 2 mm aluminium).
    theta0 : float
        Rotating-free angle of the small-clearance joint (rad): 0.02 or 0.01.
    n : float
        Constricting stress of the constricted joint (Pa): 0.75e6 or 1.25e6.
    mu : float
        Friction coefficient (-), ours.
    b, h, l : float
        Joint width, height and length (m), ours (the beam's section, 10 mm long).
    joint_E : float
        Young's modulus of the joint (Pa).
    d : float
        Length from the rotation centre to the contact point (m), Eq. (37), ours.
    gravity : float
        Gravity acceleration (m/s^2), along the beam (vertical); 0 removes Eq. (37).
    peak : float
        Initial peak of the tip deflection (m); None: 20 mm for the constricted joint,
        ``eps + 30 mm`` for the small-clearance one (ours).
    delta_sl : float
        Structural decrement (-), 0.01 (the paper's).
    eps : float or None
        Tip clearance (m) replacing ``theta0 L`` or the constricted reading.
    a_floor_fraction : float
        Stop when the overshoot falls below this fraction of its start (-).
    """

    root: str = "small_clearance"
    beam: RectBeam = field(default_factory=lambda: RectBeam(0.5, 0.02, 0.002))
    theta0: float = 0.02
    n: float = 1.25e6
    mu: float = 0.3
    b: float = 0.02
    h: float = 0.002
    l: float = 0.01
    joint_E: float = E_ALUMINIUM
    d: float = 0.01
    gravity: float = G_STANDARD
    peak: float | None = None
    delta_sl: float = 0.01
    eps: float | None = None
    a_floor_fraction: float = 0.01

    def __post_init__(self) -> None:
        if self.root not in ("small_clearance", "constricted"):
            raise InputError(
                f'must be "small_clearance" or "constricted", got {self.root!r}', item="root"
            )
        if not isinstance(self.beam, RectBeam):
            raise InputError("must be a RectBeam", item="beam")
        for item in ("mu", "n", "theta0", "gravity", "d"):
            _nonneg(getattr(self, item), item)
        for item in ("b", "h", "l", "joint_E"):
            _pos(getattr(self, item), item)
        if self.peak is not None:
            _pos(self.peak, "peak")
        if self.root == "small_clearance" and self.eps is None:
            _pos(self.theta0, "theta0")
        if self.eps is not None:
            _nonneg(self.eps, "eps")
        if not 0.0 <= _nonneg(self.delta_sl, "delta_sl") < 1.0:
            raise InputError("must lie in [0, 1)", item="delta_sl")
        if not 0.0 < _pos(self.a_floor_fraction, "a_floor_fraction") < 1.0:
            raise InputError("must lie in (0, 1)", item="a_floor_fraction")

    @property
    def joint_I(self) -> float:
        """Second moment of area of the joint section, ``b h^3 / 12`` (m^4)."""
        return self.b * self.h**3 / 12.0

    def clearance(self) -> float:
        """Tip clearance ``eps`` (m): ``theta0 L``, the constricted reading, or ``eps``."""
        if self.eps is not None:
            return float(self.eps)
        L = self.beam.length
        if self.root == "small_clearance":
            return self.theta0 * L
        mu, b, h, n, l, E, I = self.mu, self.b, self.h, self.n, self.l, self.joint_E, self.joint_I
        c = mu * b * h * n
        w0 = c * l**3 / (6.0 * E * I) - mu * n * l**2 / (h * E)
        theta = c * l**2 / (2.0 * E * I) - 2.0 * mu * n * l / (h * E)
        return max(0.0, w0 + theta * L)


@dataclass(frozen=True)
class Config2:
    """The paper's configuration 2: a clamped-clamped beam with a pin joint (ours: sizes).

    Attributes
    ----------
    length : float
        Length between the fixed ends (m), ours: 1.0.
    pin_position : float
        Pin position as a fraction of ``length`` from the left end (-); ours 0.55 (as
        :mod:`jointnet.builders.paper`), so the halves are 550 and 450 mm long
        (``f_a / f_b = 0.669``, close to the 10/15 Hz baseline of the calibration).
    width, thickness : float
        Section (m), ours: 20 x 3 mm.
    E, rho : float
        Pa, kg/m^3.
    eps : float
        Half clearance (m): 1.0e-3 (6-mm pin) or 0.5e-3 (7-mm pin) in an 8-mm hole.
    restitution : float
        Coefficient of restitution (-), ours 0 (the calibration's baseline).
    peak : float
        Initial peak of the mass-centre displacement (m), both tips released from it.
    delta_sl : float
        Structural decrement (-), 0.01.
    impact_constants : str
        ``"calibrated"`` (jointnet/data/impact_calibration.json) or ``"paper"``.
    a_floor_fraction : float
        Stop when the amplitude falls below this fraction of its start (-).
    amplitude_law : bool
        With ``impact_constants = "calibrated"``: also use the shipped amplitude law
        (jointnet's extension of Eqs. 27-29: the tabulated two-tip ``G, H``,
        ``"amplitude_table"`` in the calibration file, see ``amplitude_law_kind``),
        which makes the decrement per cycle and the frequency depend on ``a / eps``,
        and takes the structural loss at the cycle's mean amplitude. False (default,
        the paper's reading): Eq. (28)'s constant ``C`` and ``f = f1`` (Sec. III).
        Never used with the paper's constants.
    amplitude_law_kind : str
        ``"table"`` (default) or ``"fit"`` (the closed-form ``G, H``).
    """

    length: float = 1.0
    pin_position: float = 0.55
    width: float = 0.02
    thickness: float = 0.003
    E: float = E_ALUMINIUM
    rho: float = RHO_ALUMINIUM
    eps: float = 1e-3
    restitution: float = 0.0
    peak: float = 0.02
    delta_sl: float = 0.01
    impact_constants: str = "calibrated"
    a_floor_fraction: float = 0.02
    amplitude_law: bool = False
    amplitude_law_kind: str = "table"

    def __post_init__(self) -> None:
        if not isinstance(self.amplitude_law, bool):
            raise InputError("must be true or false", item="amplitude_law")
        if self.amplitude_law_kind not in ("table", "fit"):
            raise InputError('must be "table" or "fit"', item="amplitude_law_kind")
        for item in ("length", "width", "thickness", "E", "rho", "eps", "peak"):
            _pos(getattr(self, item), item)
        if not 0.0 < _pos(self.pin_position, "pin_position") < 1.0:
            raise InputError("must lie in (0, 1)", item="pin_position")
        if not 0.0 <= _nonneg(self.restitution, "restitution") < 1.0:
            raise InputError("must lie in [0, 1)", item="restitution")
        if not 0.0 <= _nonneg(self.delta_sl, "delta_sl") < 1.0:
            raise InputError("must lie in [0, 1)", item="delta_sl")
        if self.impact_constants not in ("calibrated", "paper"):
            raise InputError(
                f'must be "calibrated" or "paper", got {self.impact_constants!r}',
                item="impact_constants",
            )
        if not 0.0 < _pos(self.a_floor_fraction, "a_floor_fraction") < 1.0:
            raise InputError("must lie in (0, 1)", item="a_floor_fraction")

    def halves(self) -> tuple[RectBeam, RectBeam]:
        """The two halves as cantilevers: (left, right) (m)."""
        left = self.length * self.pin_position
        mk = lambda L: RectBeam(L, self.width, self.thickness, self.E, self.rho)  # noqa: E731
        return mk(left), mk(self.length - left)


@dataclass(frozen=True)
class SingleJointCase:
    """Everything :func:`jointnet.decay.predict_single_joint` needs, with its meaning.

    Attributes
    ----------
    name : str
        Short name (used for output folders).
    title : str
        One line for plots and summaries.
    clearance : float
        ``eps`` of Eq. (2) and Eq. (28) (m).
    f0, f1 : float
        Noncontact and contact frequencies (Hz).
    stiffness : float
        Modal stiffness in the reference coordinate (N/m), ``E_I = k a^2 / 2``.
    a0 : float
        Initial amplitude (overshoot beyond the clearance) (m).
    peak_offset : float
        ``peak = a + peak_offset`` (m): the clearance for configuration 1, 0 for
        configuration 2 (the clearance is not in the reference coordinate).
    mechanisms : tuple
        Loss mechanisms (:mod:`jointnet.decay.single`).
    delta_sl : float
        Structural decrement (-).
    n_cycles : int or None
        Cycle cap.
    a_floor : float or None
        Stop below this amplitude (m).
    reference : str
        ``"bilinear"`` (Eq. 1), ``"two_cantilever"`` or ``"none"``.
    reference_system : object
        The reference's system (a ``BilinearOscillator`` or ``TwoCantilever``) or None.
    parameters : Mapping
        The configuration's parameters for reports (SI, named).
    notes : tuple of str
        Readings and choices to print with the results.
    structural_at_mean : bool
        Passed to :func:`jointnet.decay.predict_single_joint` (structural loss at the
        cycle's mean amplitude); False is the paper's Eqs. (33)-(35).
    """

    name: str
    title: str
    clearance: float
    f0: float
    f1: float
    stiffness: float
    a0: float
    peak_offset: float
    mechanisms: tuple[Any, ...]
    delta_sl: float
    n_cycles: int | None
    a_floor: float | None
    reference: str
    reference_system: Any = field(default=None, repr=False)
    parameters: Mapping[str, Any] = field(default_factory=dict, repr=False)
    notes: tuple[str, ...] = ()
    structural_at_mean: bool = False

    @property
    def peak0(self) -> float:
        """Initial peak of the reference displacement (m)."""
        return self.a0 + self.peak_offset


def reference_damping_ratio(delta_sl: float) -> float:
    """Viscous damping ratio whose free decay loses the fraction ``delta_sl`` per cycle.

    .. math:: \\zeta = \\frac{d}{\\sqrt{4\\pi^2 + d^2}}, \\quad d = -\\ln(1 - \\delta_{SL})

    The paper's ``xi_SL = 1 - (1 - delta_SL)^2`` is exact for ``a1 = (1 - delta_SL) a0``.

    Examples
    --------
    >>> round(reference_damping_ratio(0.01), 8)
    0.00159956
    """
    from jointnet.sim.bilinear import damping_ratio_from_log_decrement

    d = _nonneg(delta_sl, "delta_sl")
    if d >= 1.0:
        raise InputError("must lie in [0, 1)", item="delta_sl")
    return damping_ratio_from_log_decrement(-math.log1p(-d))


def config1_case(cfg: Config1) -> SingleJointCase:
    """Single-joint inputs of configuration 1 (module notes).

    Parameters
    ----------
    cfg : Config1

    Returns
    -------
    SingleJointCase

    Examples
    --------
    >>> c = config1_case(Config1(theta0=0.02))
    >>> round(c.clearance * 1e3, 3), c.f0, round(c.f1, 3)
    (10.0, 0.0, 6.627)
    """
    from jointnet.sim.bilinear import BilinearOscillator

    if not isinstance(cfg, Config1):
        raise InputError("must be a Config1", item="cfg")
    mode = cantilever_mode(cfg.beam)
    eps = cfg.clearance()
    if cfg.peak is not None:
        peak0 = cfg.peak
    else:
        peak0 = 0.02 if cfg.root == "constricted" else eps + 0.03
    a0 = peak0 - eps
    if not a0 > 0.0:
        raise InputError(
            f"the initial peak ({peak0:g} m) must exceed the tip clearance ({eps:g} m)",
            item="peak",
        )
    mechs: list[Any] = []
    notes = [
        "dimensions are ours: Fig. 13 of the paper is missing",
        "f0 = 0 (Eq. 3); f1 = clamped cantilever (Euler-Bernoulli)",
        "modal root moment EI phi''(0)/phi(L) = 3.516 EI/L^2 and shear 4.840 EI/L^3 per "
        "unit tip amplitude; modal stiffness k* = (2 pi f1)^2 rho A L / 4",
    ]
    if cfg.root == "small_clearance":
        mechs.append(
            SmallClearanceFriction(
                mu=cfg.mu,
                h=cfg.h,
                E=cfg.joint_E,
                I=cfg.joint_I,
                l=cfg.l,
                moment_per_amplitude=mode.moment_per_tip,
                force_per_amplitude=mode.shear_per_tip,
                name="friction",
            )
        )
        if cfg.gravity > 0.0:
            mechs.append(
                GravityFriction(
                    mu=cfg.mu,
                    m=cfg.beam.mass,
                    g=cfg.gravity,
                    d=cfg.d,
                    theta0=eps / cfg.beam.length,
                    name="gravity",
                )
            )
        notes.append("eps = theta0 L (tip); Eqs. (3), (17) n = 0, (25), (37)")
        title = f"configuration 1, small-clearance joint, theta0 = {eps / cfg.beam.length:g} rad"
        name = "config1-small-clearance"
    else:
        mechs.append(
            ConstrictedFriction(
                mu=cfg.mu,
                b=cfg.b,
                h=cfg.h,
                n=cfg.n,
                E=cfg.joint_E,
                I=cfg.joint_I,
                moment_per_amplitude=mode.moment_per_tip,
                force_per_amplitude=mode.shear_per_tip,
                l=cfg.l,
                name="friction",
            )
        )
        notes.append(
            "Eqs. (3), (17), (23) with l = the joint length (Eq. 20's k_alpha, k_beta "
            "are not printed); eps = tip travel of the joint's compliance under the "
            "prestress friction alone (our reading)"
            if cfg.eps is None
            else "Eqs. (3), (17), (23) with l = the joint length; eps given"
        )
        title = f"configuration 1, constricted joint, n = {cfg.n / 1e6:g} N/mm^2"
        name = "config1-constricted"
    osc = BilinearOscillator(
        f0=0.0,
        f1=mode.freq_hz,
        eps=eps,
        mass=mode.m_star,
        damping_ratio=reference_damping_ratio(cfg.delta_sl),
    )
    params = {
        "configuration": 1,
        "root": cfg.root,
        "beam_length_m": cfg.beam.length,
        "beam_width_m": cfg.beam.width,
        "beam_thickness_m": cfg.beam.thickness,
        "E_Pa": cfg.beam.E,
        "rho_kg_m3": cfg.beam.rho,
        "beam_mass_kg": cfg.beam.mass,
        "theta0_rad": eps / cfg.beam.length if cfg.root == "small_clearance" else None,
        "n_Pa": cfg.n if cfg.root == "constricted" else None,
        "mu": cfg.mu,
        "joint_b_m": cfg.b,
        "joint_h_m": cfg.h,
        "joint_l_m": cfg.l,
        "d_m": cfg.d,
        "gravity_m_s2": cfg.gravity,
        "m_star": mode.m_star,
        "k_star": mode.k_star,
        "moment_per_amplitude_Nm_m": mode.moment_per_tip,
        "force_per_amplitude_N_m": mode.shear_per_tip,
    }
    return SingleJointCase(
        name=name,
        title=title,
        clearance=eps,
        f0=0.0,
        f1=mode.freq_hz,
        stiffness=mode.k_star,
        a0=a0,
        peak_offset=eps,
        mechanisms=tuple(mechs),
        delta_sl=cfg.delta_sl,
        n_cycles=100_000,
        a_floor=cfg.a_floor_fraction * a0,
        reference="bilinear",
        reference_system=osc,
        parameters=MappingProxyType(params),
        notes=tuple(notes),
    )


def calibrated_impact() -> ImpactCalibration:
    """The calibrated constants of Eq. (28) shipped in ``jointnet/data/impact_calibration.json``.

    Raises
    ------
    InputError
        When the file is missing or invalid (naming it).
    """
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "data" / "impact_calibration.json"
    return load_impact_calibration(path)


def calibrated_amplitude_law(
    kind: str = "table",
) -> ImpactAmplitudeLaw | ImpactAmplitudeTable | None:
    """The amplitude law shipped in ``jointnet/data/impact_calibration.json`` (or None).

    Parameters
    ----------
    kind : {"table", "fit"}
        ``"table"``: the tabulated ``G, H`` of the two-tip model (falls back to the fit
        when the file has no table); ``"fit"``: the closed-form fit.
    """
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "data" / "impact_calibration.json"
    if kind == "table":
        table = load_amplitude_table(path)
        if table is not None:
            return table
    elif kind != "fit":
        raise InputError(f'must be "table" or "fit", got {kind!r}', item="kind")
    return load_amplitude_law(path)


def config2_case(cfg: Config2, calibration: ImpactCalibration | None = None) -> SingleJointCase:
    """Single-joint inputs of configuration 2 (module notes).

    Parameters
    ----------
    cfg : Config2
    calibration : ImpactCalibration, optional
        Constants of Eq. (28); default from ``cfg.impact_constants``.

    Returns
    -------
    SingleJointCase

    Examples
    --------
    >>> c = config2_case(Config2(), calibration=PAPER_IMPACT)
    >>> round(c.f1, 3), c.peak_offset, round(c.mechanisms[0].mass_ratio, 4)
    (10.242, 0.0, 0.8182)
    """
    from jointnet.sim.two_cantilever import TwoCantilever

    if not isinstance(cfg, Config2):
        raise InputError("must be a Config2", item="cfg")
    if calibration is None:
        calibration = calibrated_impact() if cfg.impact_constants == "calibrated" else PAPER_IMPACT
    left, right = cfg.halves()
    ma_, mb_ = cantilever_mode(left), cantilever_mode(right)
    k_sum = ma_.k_star + mb_.k_star
    m_sum = ma_.m_star + mb_.m_star
    f_c = math.sqrt(k_sum / m_sum) / (2.0 * math.pi)
    rho_m = min(ma_.m_star, mb_.m_star) / max(ma_.m_star, mb_.m_star)
    law = None
    if cfg.impact_constants == "calibrated" and cfg.amplitude_law:
        law = calibrated_amplitude_law(cfg.amplitude_law_kind)
    impact = Impact(
        mass_ratio=rho_m,
        f_a=ma_.freq_hz,
        f_b=mb_.freq_hz,
        restitution=cfg.restitution,
        calibration=calibration,
        name="impact",
        amplitude_law=law,
        pair=(ma_.m_star, ma_.freq_hz, mb_.m_star, mb_.freq_hz),
    )
    system = TwoCantilever(
        m1=ma_.m_star,
        m2=mb_.m_star,
        f1=ma_.freq_hz,
        f2=mb_.freq_hz,
        eps=cfg.eps,
        restitution=cfg.restitution,
        # delta_SL is the decrement of the structure in contact (the pinned beam: the
        # stuck pair, Sec. III); viscous c_i = 2 zeta m_i w_i per tip gives the pair the
        # ratio zeta (m_a w_a + m_b w_b) / (M w_c) (0.98 zeta here), so scale it back
        damping_ratio=reference_damping_ratio(cfg.delta_sl)
        * m_sum
        * f_c
        / (ma_.m_star * ma_.freq_hz + mb_.m_star * mb_.freq_hz),
    )
    params = {
        "configuration": 2,
        "length_m": cfg.length,
        "pin_position": cfg.pin_position,
        "half_lengths_m": [left.length, right.length],
        "width_m": cfg.width,
        "thickness_m": cfg.thickness,
        "E_Pa": cfg.E,
        "rho_kg_m3": cfg.rho,
        "eps_m": cfg.eps,
        "restitution": cfg.restitution,
        "f_a_hz": ma_.freq_hz,
        "f_b_hz": mb_.freq_hz,
        "m_a_kg": ma_.m_star,
        "m_b_kg": mb_.m_star,
        "mass_ratio": rho_m,
        "impact_calibration": calibration.to_dict(),
        "decrement_gradient_m_s": impact.gradient(cfg.eps),
        "amplitude_law": None if law is None else law.source,
    }
    notes = (
        "dimensions are ours: Fig. 13 of the paper is missing; the pin is off centre so "
        "that f_a != f_b (identical halves give no impact by Eq. 28)",
        "reference coordinate: mass centre of the two tips; peak = a (the clearance is "
        "in the relative coordinate)",
        "f = f0 = f1 = stuck pair's frequency sqrt((k_a + k_b)/(m_a + m_b))/(2 pi) (Sec. III)"
        + ("" if law is None else ", times the amplitude law's frequency ratio"),
        f"Eq. (28) constants: {calibration.source}",
    ) + (
        ()
        if law is None
        else (
            "amplitude law (jointnet's extension of Eqs. 27-29, docs/theory.md): "
            f"decrement per cycle eps q G(s) and f = f1 (1 - q eps H(s)/a); {law.source}",
            "structural loss taken at the cycle's mean amplitude (as Eq. 32 takes the "
            "impact loss); the reference's per-tip damping is scaled so that the stuck "
            "pair decays by delta_SL per cycle",
        )
    )
    return SingleJointCase(
        name="config2",
        title=f"configuration 2, pin joint, eps = {cfg.eps * 1e3:g} mm",
        clearance=cfg.eps,
        f0=f_c,
        f1=f_c,
        stiffness=(2.0 * math.pi * f_c) ** 2 * m_sum,
        a0=cfg.peak,
        peak_offset=0.0,
        mechanisms=(impact,),
        delta_sl=cfg.delta_sl,
        n_cycles=100_000,
        a_floor=cfg.a_floor_fraction * cfg.peak,
        reference="two_cantilever",
        reference_system=system,
        parameters=MappingProxyType(params),
        notes=notes,
        structural_at_mean=law is not None,
    )


def example_config(name: str, **overrides: Any) -> Config1 | Config2:
    """The configuration of a named example, with field overrides.

    Parameters
    ----------
    name : str
        One of :data:`EXAMPLE_NAMES`.
    **overrides
        Fields of :class:`Config1` or :class:`Config2` (``theta0``, ``n``, ``eps``,
        ``peak``, ...); ``None`` values are ignored.

    Returns
    -------
    Config1 or Config2

    Examples
    --------
    >>> example_config("config1-small-clearance", theta0=0.01).theta0
    0.01
    """
    over = {k: v for k, v in overrides.items() if v is not None}
    if name == "config1-constricted":
        base: Config1 | Config2 = Config1(root="constricted")
    elif name == "config1-small-clearance":
        base = Config1(root="small_clearance")
    elif name == "config2":
        base = Config2()
    else:
        raise InputError(
            f"unknown example {name!r}; one of {', '.join(EXAMPLE_NAMES)}", item="name"
        )
    bad = [k for k in over if not hasattr(base, k)]
    if bad:
        raise InputError(f"not a parameter of {name}: {', '.join(bad)}", item=bad[0])
    return replace(base, **over)


def case_from_config(
    cfg: Config1 | Config2, calibration: ImpactCalibration | None = None
) -> SingleJointCase:
    """:func:`config1_case` or :func:`config2_case`, whichever fits ``cfg``."""
    if isinstance(cfg, Config1):
        return config1_case(cfg)
    if isinstance(cfg, Config2):
        return config2_case(cfg, calibration)
    raise InputError("must be a Config1 or Config2", item="cfg")


def predict_case(case: SingleJointCase) -> SingleJointDecay:
    """Run :func:`jointnet.decay.predict_single_joint` on a case.

    Examples
    --------
    >>> d = predict_case(config1_case(Config1()))
    >>> d.ended, bool(d.freq_hz[-1] < 0.5 * d.freq_hz[0])
    (True, True)
    """
    return predict_single_joint(
        case.clearance,
        case.f0,
        case.f1,
        case.stiffness,
        a0=case.a0,
        mechanisms=case.mechanisms,
        delta_sl=case.delta_sl,
        n_cycles=case.n_cycles,
        a_floor=case.a_floor,
        structural_at_mean=case.structural_at_mean,
    )


@dataclass(frozen=True)
class DecayCurves:
    """A decay as curves for plots and comparisons (prediction or reference).

    Attributes
    ----------
    label : str
    t_peak, peak : ndarray, shape (k,)
        Times (s) and values (m) of the positive peaks of the reference displacement,
        starting with the release ``(0, peak0)``.
    t_freq, freq_hz : ndarray, shape (j,)
        End time (s) and frequency (Hz) of each cycle.
    peak_at_freq : ndarray, shape (j,)
        Peak (m) at the start of each of those cycles.
    delta_peak, delta : ndarray, shape (i,)
        Peak at the start of a cycle (m) and the cycle's log decrement ``ln(a0/a1)``
        (-) of the amplitude (for configuration 1 the overshoot ``peak - eps``).
    t, x : ndarray, shape (n,) or None
        A displacement history (s, m): the reference's, or the one the prediction
        implies (the envelope times a cosine at the predicted frequency).
    """

    label: str
    t_peak: np.ndarray
    peak: np.ndarray
    t_freq: np.ndarray
    freq_hz: np.ndarray
    peak_at_freq: np.ndarray
    delta_peak: np.ndarray
    delta: np.ndarray
    t: np.ndarray | None = None
    x: np.ndarray | None = None


def prediction_curves(
    case: SingleJointCase, decay: SingleJointDecay, label: str = "prediction"
) -> DecayCurves:
    """Curves of a prediction, with the displacement it implies (see :class:`DecayCurves`).

    The implied displacement is ``peak(t) cos(theta(t))`` with ``theta`` advancing by
    ``2 pi`` per predicted cycle, the peak interpolated linearly between cycle ends; it
    shows the envelope and the phase the prediction implies, not the waveform.
    """
    peak = np.concatenate(([case.peak0], np.asarray(decay.a_m) + case.peak_offset))
    t_peak = np.concatenate(([0.0], np.asarray(decay.t_s)))
    n = decay.n_cycles
    per_cycle = 48
    s = np.linspace(0.0, float(n), n * per_cycle + 1)
    t_imp = np.interp(s, np.arange(n + 1), t_peak)
    env = np.interp(s, np.arange(n + 1), peak)
    x = env * np.cos(2.0 * np.pi * s)
    ok = np.isfinite(decay.delta_a_exact)
    return DecayCurves(
        label=label,
        t_peak=frozen_array(t_peak),
        peak=frozen_array(peak),
        t_freq=frozen_array(decay.t_s),
        freq_hz=frozen_array(decay.freq_hz),
        peak_at_freq=frozen_array(peak[:-1]),
        delta_peak=frozen_array(peak[:-1][ok]),
        delta=frozen_array(np.asarray(decay.delta_a_exact)[ok]),
        t=frozen_array(t_imp),
        x=frozen_array(x),
    )


def _leading(mask: np.ndarray) -> np.ndarray:
    keep = np.array(mask, dtype=bool)
    if keep.size and not np.all(keep):
        keep[int(np.argmin(keep)) :] = False
    return keep


def reference_curves(
    case: SingleJointCase,
    t_end: float,
    *,
    decay: SingleJointDecay | None = None,
    samples_per_cycle: int = 64,
    max_cycles: int = 120,
) -> DecayCurves:
    """Run the case's time-domain reference and extract its curves.

    - ``"bilinear"`` (configuration 1): the bilinear oscillator of Eq. (1) with the
      case's ``f0, f1, eps`` gives the **frequency** reference. Its viscous damping is
      not the joint friction, and viscous damping would also act while the beam floats
      as a rigid body (where the beam's structural damping does not), so the reference
      is undamped and is run at the *predicted* amplitudes: for each predicted cycle
      ``i`` (at most ``max_cycles`` of them, evenly spread), Eq. (1) is integrated
      piecewise exactly (:func:`jointnet.sim.bilinear.simulate_bilinear`) from rest at
      the cycle's starting peak ``eps + a^{i-1}`` and the time to the next peak is its
      period. It needs ``decay``. There is no time-domain reference of the friction
      envelope: ``t`` and ``x`` are None and the peaks are the prediction's.
    - ``"two_cantilever"`` (configuration 2): the event-driven two-tip impact model
      (:func:`jointnet.sim.two_cantilever.simulate_impact_events`) for ``t_end``, both
      tips released from rest at ``peak0``; the displacement is their mass centre;
      peaks are parabola-refined (:func:`jointnet.sim.extract.find_peaks`); cycles run
      between up-going zero crossings (cubic Hermite with the velocity); decrements are
      ``ln`` of successive peaks.

    Parameters
    ----------
    case : SingleJointCase
    t_end : float
        Simulated span (s), configuration 2.
    decay : SingleJointDecay, optional
        The prediction whose amplitudes the bilinear reference is run at.
    samples_per_cycle : int
        Output samples per cycle (of ``f1``, or of the faster tip).
    max_cycles : int
        Most predicted cycles given a bilinear run.

    Returns
    -------
    DecayCurves

    Notes
    -----
    Cost: a bilinear run is a few ``solve_ivp`` pieces (~10 ms); the two-tip model
    takes ~10 ms per cycle while impacting.
    """
    from jointnet.sim.extract import find_peaks, zero_crossings

    if case.reference == "bilinear":
        from jointnet.sim.bilinear import BilinearOscillator, simulate_bilinear

        if decay is None:
            raise InputError("the bilinear reference needs the prediction", item="decay")
        osc = replace(case.reference_system, damping_ratio=0.0)
        assert isinstance(osc, BilinearOscillator)
        starts = np.concatenate(([case.a0], np.asarray(decay.a_m)[:-1]))
        pick = np.unique(
            np.linspace(0, decay.n_cycles - 1, min(max_cycles, decay.n_cycles)).astype(int)
        )
        pick = pick[starts[pick] > 0.0]
        freq = np.empty(pick.size)
        for j, i in enumerate(pick):
            w0 = case.clearance + float(starts[i])
            period_guess = 1.0 / float(decay.freq_hz[i])
            span = 1.3 * period_guess
            h = simulate_bilinear(osc, w0, span, n_out=4 * samples_per_cycle + 1)
            pk = find_peaks(np.asarray(h.t), np.asarray(h.w))
            if pk.t.size == 0:  # pragma: no cover - the span holds one full period
                raise RuntimeError("no peak in the bilinear reference run")
            freq[j] = 1.0 / float(pk.t[0])
        peak_pred = np.concatenate(([case.peak0], np.asarray(decay.a_m) + case.peak_offset))
        t_pred = np.concatenate(([0.0], np.asarray(decay.t_s)))
        return DecayCurves(
            label="bilinear Eq. (1) at the predicted amplitudes",
            t_peak=frozen_array(t_pred),
            peak=frozen_array(peak_pred),
            t_freq=frozen_array(np.asarray(decay.t_s)[pick]),
            freq_hz=frozen_array(freq),
            peak_at_freq=frozen_array(peak_pred[pick]),
            delta_peak=frozen_array([]),
            delta=frozen_array([]),
        )
    if case.reference != "two_cantilever":
        raise InputError(f"no time-domain reference for this case ({case.reference})", item="case")
    from jointnet.sim.two_cantilever import simulate_impact_events

    t_end = _pos(t_end, "t_end")
    sys_ = case.reference_system
    ev = simulate_impact_events(
        sys_, case.peak0, t_end, dt_out=1.0 / (samples_per_cycle * max(sys_.f1, sys_.f2))
    )
    t = np.asarray(ev.t)
    mt = sys_.m1 + sys_.m2
    x = (sys_.m1 * np.asarray(ev.x1) + sys_.m2 * np.asarray(ev.x2)) / mt
    v = (sys_.m1 * np.asarray(ev.v1) + sys_.m2 * np.asarray(ev.v2)) / mt
    pk = find_peaks(t, x)
    t_peak = np.concatenate(([0.0], pk.t))
    peak = np.concatenate(([case.peak0], pk.value))
    tc = zero_crossings(t, x, v, direction="up")
    freq = 1.0 / np.diff(tc)
    t_freq = tc[1:]
    peak_at_freq = np.interp(tc[:-1], t_peak, peak)
    label = "two-cantilever impact simulation (mass centre)"
    amp = peak - case.peak_offset
    pos = _leading(amp > 0.0)
    amp_p = amp[pos]
    delta = np.log(amp_p[:-1] / amp_p[1:]) if amp_p.size > 1 else np.empty(0)
    return DecayCurves(
        label=label,
        t_peak=frozen_array(t_peak),
        peak=frozen_array(peak),
        t_freq=frozen_array(t_freq),
        freq_hz=frozen_array(freq),
        peak_at_freq=frozen_array(peak_at_freq),
        delta_peak=frozen_array(peak[pos][:-1]),
        delta=frozen_array(delta),
        t=frozen_array(t),
        x=frozen_array(x),
    )


@dataclass(frozen=True)
class Comparison:
    """Agreement of a prediction with a reference, down to a fraction of the start.

    Attributes
    ----------
    down_to : float
        The comparison covers the reference's peaks ``>= down_to * peak0`` (the leading
        run) and the cycles that end before the last of them (-).
    t_stop : float
        Time of the last compared peak (s).
    n_peaks, n_cycles : int
        Compared peaks and frequency cycles.
    envelope_error : ndarray, shape (n_peaks,)
        ``peak_pred(t_k) / peak_ref(t_k) - 1`` at the reference peak times (-), the
        prediction interpolated linearly between its cycle ends.
    envelope_error_of_peak0 : ndarray, shape (n_peaks,)
        ``(peak_pred - peak_ref) / peak0`` (-).
    freq_error : ndarray, shape (n_cycles,)
        ``f_pred / f_ref - 1`` per reference cycle (-), the prediction's frequency of
        the cycle in which the reference cycle ends.
    max_envelope_error, max_envelope_error_of_peak0, max_freq_error : float
        Largest absolute values (-).
    """

    down_to: float
    t_stop: float
    n_peaks: int
    n_cycles: int
    envelope_error: np.ndarray
    envelope_error_of_peak0: np.ndarray
    freq_error: np.ndarray
    max_envelope_error: float
    max_envelope_error_of_peak0: float
    max_freq_error: float

    def to_dict(self) -> dict[str, float | int]:
        """The scalar numbers, JSON-ready."""
        return {
            "down_to": self.down_to,
            "t_stop_s": self.t_stop,
            "n_peaks": self.n_peaks,
            "n_cycles": self.n_cycles,
            "max_envelope_error": self.max_envelope_error,
            "max_envelope_error_of_peak0": self.max_envelope_error_of_peak0,
            "max_freq_error": self.max_freq_error,
        }


def compare_curves(pred: DecayCurves, ref: DecayCurves, *, down_to: float = 0.1) -> Comparison:
    """Envelope and per-cycle frequency errors of ``pred`` against ``ref``.

    .. math::

        e_k = \\frac{\\hat p(t_k)}{p_k} - 1, \\qquad
        e^f_j = \\frac{\\hat f(t_j)}{f_j} - 1

    over the reference's leading run of peaks ``p_k >= down_to p_0`` and the reference
    cycles ending by the last of them. A reference without a displacement history
    (``ref.t is None``: configuration 1's frequency reference) gives no envelope errors
    (empty, ``nan``). ``\\hat p`` interpolates the predicted peaks
    linearly in time; ``\\hat f(t)`` is the frequency of the predicted cycle that
    contains ``t`` (the first cycle ending at or after ``t``).

    Parameters
    ----------
    pred, ref : DecayCurves
    down_to : float
        Fraction of the initial peak (-), in (0, 1).

    Returns
    -------
    Comparison

    Examples
    --------
    >>> t = np.array([0.0, 1.0, 2.0]); p = np.array([1.0, 0.8, 0.6])
    >>> c = DecayCurves("a", t, p, t[1:], np.array([1.0, 1.0]), p[:-1], p[:-1], p[:-1],
    ...                 t=t, x=p)
    >>> compare_curves(c, c).max_envelope_error
    0.0
    """
    if not 0.0 < down_to < 1.0:
        raise InputError("must lie in (0, 1)", item="down_to")
    p0 = float(ref.peak[0])
    keep = _leading(np.asarray(ref.peak) >= down_to * p0)
    tk, pk = np.asarray(ref.t_peak)[keep], np.asarray(ref.peak)[keep]
    t_stop = float(tk[-1])
    if ref.t is None:
        # a frequency-only reference (configuration 1): its peaks are the prediction's
        env = env0 = np.empty(0)
    else:
        pred_pk = np.interp(tk, pred.t_peak, pred.peak)
        env = pred_pk / pk - 1.0
        env0 = (pred_pk - pk) / p0
    sel = np.asarray(ref.t_freq) <= t_stop
    tf, ff = np.asarray(ref.t_freq)[sel], np.asarray(ref.freq_hz)[sel]
    idx = np.clip(np.searchsorted(pred.t_freq, tf), 0, len(pred.t_freq) - 1)
    fe = np.asarray(pred.freq_hz)[idx] / ff - 1.0

    def amax(a: np.ndarray) -> float:
        return float(np.max(np.abs(a))) if a.size else math.nan

    return Comparison(
        down_to=float(down_to),
        t_stop=t_stop,
        n_peaks=int(tk.size),
        n_cycles=int(tf.size),
        envelope_error=frozen_array(env),
        envelope_error_of_peak0=frozen_array(env0),
        freq_error=frozen_array(fe),
        max_envelope_error=amax(env),
        max_envelope_error_of_peak0=amax(env0),
        max_freq_error=amax(fe),
    )
