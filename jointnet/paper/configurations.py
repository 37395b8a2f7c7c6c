r"""The paper's two test configurations (Sec. III, Figs. 12-16): the one definition.

Every other part of jointnet that needs configuration 1 or 2 uses these dataclasses:
the single-joint cases (:mod:`jointnet.paper.cases`), the FE models
(:mod:`jointnet.paper.models`), the bundled structures behind ``jointnet example``
(:mod:`jointnet.catalogue`) and the example scripts.

Fig. 13, which gives the dimensions of the test pieces, is missing from the text; the
dimensions below are **ours** (lab-scale aluminium strips). The paper gives only
``E = 71,000 N/mm^2``, ``delta_SL = 0.01``, the constricting stresses
``sigma = n = 0.75, 1.25 N/mm^2``, the rotating-free angles ``theta0 = 0.02, 0.01 rad``
and, for configuration 2, an 8-mm hole with 6- and 7-mm pins (``eps = 1.0, 0.5 mm``).

- **Configuration 1**: a vertical cantilever whose root is the joint, small-clearance
  (Fig. 15) or constricted (Fig. 14). What ``eps`` means for a prestressed joint is
  our reading (:meth:`Config1.clearance`):

  .. math::

      \varepsilon = w_0 + \theta_j L, \quad
      w_0 = \frac{\mu b h n\, l^3}{6 E I} - \frac{\mu n l^2}{h E}, \quad
      \theta_j = \frac{\mu b h n\, l^2}{2 E I} - \frac{2 \mu n l}{h E}

  the root deflection of Eq. (19) plus the root rotation of Eq. (10) carried to the
  tip, under the friction of the prestress alone (``Q = 0`` in Eq. 17): 0.22 and
  0.37 mm for n = 0.75 and 1.25 N/mm^2.
- **Configuration 2**: a beam fixed at both ends with a pin joint, off centre (ours:
  0.55 of the length) so that the two halves differ (identical halves have
  ``f_a = f_b`` and Eq. (28) gives no impact loss).

The configurations have names, the same on every command (``jointnet example``,
``jointnet run --example``, ``jointnet decay-single --example``):
:data:`CONFIGURATION_NAMES`; :func:`configuration` returns one with overrides.
"""

# ruff: noqa: E741, E743  (l and I are the paper's symbols)
from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace
from typing import Any

from jointnet.errors import InputError, JointnetDeprecationWarning
from jointnet.paper.beams import (
    E_ALUMINIUM,
    G_STANDARD,
    NU_ALUMINIUM,
    RHO_ALUMINIUM,
    RectBeam,
)
from jointnet.paper.beams import nonnegative as _nonneg
from jointnet.paper.beams import positive as _pos

__all__ = [
    "Config1",
    "Config2",
    "CONFIGURATION_NAMES",
    "OLD_NAMES",
    "configuration",
    "canonical_name",
]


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

    def initial_peak(self) -> float:
        """Initial peak of the tip deflection (m): ``peak``, or 20 mm (constricted) or
        ``eps + 30 mm`` (small clearance)."""
        if self.peak is not None:
            return float(self.peak)
        return 0.02 if self.root == "constricted" else self.clearance() + 0.03


@dataclass(frozen=True)
class Config2:
    """The paper's configuration 2: a clamped-clamped beam with a pin joint (ours: sizes).

    Attributes
    ----------
    length : float
        Length between the fixed ends (m), ours: 1.0.
    pin_position : float
        Pin position as a fraction of ``length`` from the left end (-); ours 0.55 (as
        the FE model), so the halves are 550 and 450 mm long
        (``f_a / f_b = 0.669``, close to the 10/15 Hz baseline of the calibration).
    width, thickness : float
        Section (m), ours: 20 x 3 mm.
    E, rho, nu : float
        Pa, kg/m^3, - (``nu`` only for the FE model).
    hole_diameter : float
        Diameter of the hole (m), 8 mm in the paper; the pin's is ``hole_diameter - 2 eps``
        (only the FE model uses it).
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
    nu: float = NU_ALUMINIUM
    hole_diameter: float = 8e-3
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
        for item in ("length", "width", "thickness", "E", "rho", "eps", "peak", "hole_diameter"):
            _pos(getattr(self, item), item)
        if not 2.0 * self.eps < self.hole_diameter:
            raise InputError("must be smaller than hole_diameter / 2", item="eps")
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

        def half(L: float) -> RectBeam:
            return RectBeam(L, self.width, self.thickness, self.E, self.rho, self.nu)

        return half(left), half(self.length - left)


#: The named configurations, as on every command.
CONFIGURATION_NAMES: tuple[str, ...] = (
    "paper-config1-small-clearance",
    "paper-config1-constricted",
    "paper-config2",
)
#: Names used by ``decay-single --example`` before 0.2 (deprecated, kept one release).
OLD_NAMES: dict[str, str] = {
    "config1-small-clearance": "paper-config1-small-clearance",
    "config1-constricted": "paper-config1-constricted",
    "config2": "paper-config2",
}


def canonical_name(name: str) -> str:
    """The configuration name of ``name``; an old name warns and is mapped to the new.

    Examples
    --------
    >>> canonical_name("paper-config2")
    'paper-config2'
    """
    if name in OLD_NAMES:
        new = OLD_NAMES[name]
        warnings.warn(
            f"example name {name!r} is deprecated and will be removed in the next release; "
            f"use {new!r}",
            JointnetDeprecationWarning,
            stacklevel=3,
        )
        return new
    if name not in CONFIGURATION_NAMES:
        raise InputError(
            f"unknown configuration {name!r}; one of {', '.join(CONFIGURATION_NAMES)}",
            item="name",
        )
    return name


def configuration(name: str, **overrides: Any) -> Config1 | Config2:
    """The configuration called ``name``, with field overrides.

    Parameters
    ----------
    name : str
        One of :data:`CONFIGURATION_NAMES` (an old name of :data:`OLD_NAMES` warns).
    **overrides
        Fields of :class:`Config1` or :class:`Config2` (``theta0``, ``n``, ``eps``,
        ``peak``, ...); ``None`` values are ignored.

    Returns
    -------
    Config1 or Config2

    Examples
    --------
    >>> configuration("paper-config1-small-clearance", theta0=0.01).theta0
    0.01
    """
    name = canonical_name(name)
    over = {k: v for k, v in overrides.items() if v is not None}
    base: Config1 | Config2
    if name == "paper-config1-constricted":
        base = Config1(root="constricted")
    elif name == "paper-config1-small-clearance":
        base = Config1(root="small_clearance")
    else:
        base = Config2()
    bad = [k for k in over if not hasattr(base, k)]
    if bad:
        raise InputError(f"not a parameter of {name}: {', '.join(bad)}", item=bad[0])
    return replace(base, **over)
