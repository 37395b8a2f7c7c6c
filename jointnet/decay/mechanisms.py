"""The loss mechanisms of one joint: the inputs of the cycle stepping.

Each is a frozen dataclass that checks its values on construction and gives, in the
paper's notation, the loss factor of a cycle at its starting amplitude (``_xi_fn``) or
the impact decrement gradient ``C`` (:meth:`Impact.gradient`):

- :class:`ConstrictedFriction` -- friction in a constricted joint (Eqs. 17, 19-21, 23);
- :class:`SmallClearanceFriction` -- friction in a small-clearance joint (Eq. 25);
- :class:`GravityFriction` -- friction caused by gravity (Eq. 37);
- :class:`Impact` -- impact across the clearance (Eqs. 28, 29, 32).

:func:`jointnet.decay.single.predict_single_joint` steps them cycle by cycle and
:mod:`jointnet.decay.inputs` reuses them per joint; :mod:`jointnet.decay.single`
re-exports every public name here, so imports from it keep working.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from jointnet._validate import number
from jointnet.errors import InputError
from jointnet.laws.friction import (
    Reaction,
    effective_length_scalar,
    full_slip_moment_unchecked,
    printed_reaction,
)
from jointnet.laws.impact import (
    PAPER_IMPACT,
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    ImpactCalibration,
    restitution_factor,
)

__all__ = [
    "ConstrictedFriction",
    "SmallClearanceFriction",
    "GravityFriction",
    "Impact",
    "Mechanism",
]

_num = number  # the one scalar validator (jointnet._validate)


@dataclass(frozen=True)
class ConstrictedFriction:
    """Friction in a constricted joint, Eqs. (17), (19)-(21) and (23).

    The joint's moment and shear force scale with the amplitude:
    ``M0 = moment_per_amplitude * a`` and ``P = force_per_amplitude * a``
    (``moment_per_amplitude >= 0``: give the moment as a magnitude and ``P`` with its
    sign relative to it, Eq. 4's convention).

    Eq. (23) assumes full slip (Eq. 14, "M0 relatively large"). The joint is taken as
    stuck, and this mechanism's loss is 0, when the moment is below the least moment of
    full slip, :func:`jointnet.laws.friction.full_slip_moment` (the friction work of the
    faces and the mouth force over Eq. 22's slip, by virtual work), or when Eq. (22)
    gives no forward slip at the loaded end, ``lambda(0) <= 0``; a negative value of
    Eq. (23) is also clipped to 0. These are jointnet's readings: the paper does not
    treat partial slip.
    The effective length is ``l`` when ``k_alpha`` and ``reaction`` are both ``None``;
    otherwise it is solved each cycle from Eq. (21) (printed Eq. 20 with ``k_alpha``,
    ``k_beta``, or ``reaction(w0, n) -> T``) and capped at ``l_max``.

    Attributes
    ----------
    mu : float
        Friction coefficient (-).
    b, h : float
        Joint width and height (m).
    n : float
        Constricting stress (Pa).
    E : float
        Young's modulus (Pa).
    I : float
        Second moment of area (m^4).
    moment_per_amplitude : float
        ``M0 / a`` (N m/m).
    force_per_amplitude : float
        ``P / a`` (N/m).
    l : float or None
        Effective length (m) when not solved.
    k_alpha, k_beta : float or None
        Reaction law of Eq. (20) as printed (N/m, N/(m Pa^3)).
    l_max : float or None
        Actual joint length (m), the cap of the solved length; required when solving.
    reaction : callable or None
        ``reaction(w0, n) -> T`` replacing the printed Eq. (20).
    name : str
        Name of the mechanism in the results.
    """

    mu: float
    b: float
    h: float
    n: float
    E: float
    I: float
    moment_per_amplitude: float
    force_per_amplitude: float = 0.0
    l: float | None = None
    k_alpha: float | None = None
    k_beta: float = 0.0
    l_max: float | None = None
    reaction: Reaction | None = None
    name: str = "constricted_friction"

    def __post_init__(self) -> None:
        _num(self.mu, "mu")
        _num(self.b, "b", strict=True)
        _num(self.h, "h", strict=True)
        _num(self.n, "n")
        _num(self.E, "E", strict=True)
        _num(self.I, "I", strict=True)
        _num(self.moment_per_amplitude, "moment_per_amplitude")
        _num(self.force_per_amplitude, "force_per_amplitude", low=-math.inf)
        solving = self.k_alpha is not None or self.reaction is not None
        if solving:
            if self.l_max is None:
                raise InputError("needed to solve the effective length (Eq. 21)", item="l_max")
            _num(self.l_max, "l_max", strict=True)
            if self.k_alpha is not None:
                _num(self.k_alpha, "k_alpha", low=-math.inf)
            _num(self.k_beta, "k_beta", low=-math.inf)
            if self.reaction is not None and not callable(self.reaction):
                raise InputError("must be a callable reaction(w0, n) -> T", item="reaction")
        elif self.l is None:
            raise InputError("give the effective length l, or k_alpha/reaction and l_max", item="l")
        else:
            _num(self.l, "l", strict=True)

    def _xi_fn(self, stiffness: float) -> Callable[[float], float]:
        mu, b, h, n, E, I = self.mu, self.b, self.h, self.n, self.E, self.I
        mpa, fpa = self.moment_per_amplitude, self.force_per_amplitude
        c = mu * b * h * n
        if self.k_alpha is None and self.reaction is None:
            fixed_l: float | None = float(self.l)  # type: ignore[arg-type]
            law: Reaction | None = None
        else:
            fixed_l = None
            law = self.reaction or printed_reaction(self.k_alpha, self.k_beta)  # type: ignore[arg-type]
        l_max = self.l_max

        def xi(a: float) -> float:
            M0, P = mpa * a, fpa * a
            if fixed_l is None:
                l = effective_length_scalar(M0, P, mu, b, h, n, E, I, l_max, law)  # type: ignore[arg-type]
            else:
                l = fixed_l
            den = l + mu * h / 2.0
            q = (M0 - mu * h * P / 2.0 - c * l) / den
            r = (M0 + l * P - c * l) / den
            g = (q + c) / (E * I)
            slip0 = g * h * l * l / 4.0 - mu * n * l / E
            if slip0 <= 0.0 or M0 < full_slip_moment_unchecked(mu, b, h, n, l, r):
                # Eq. (22) gives no forward slip at the loaded end, or the moment cannot
                # do the friction work of full slip (laws.friction.full_slip_moment):
                # the joint sticks, and Eq. (23) (derived for full slip) would return a
                # spurious value
                return 0.0
            e_fl = mu * r * slip0 + 2.0 * mu * b * n * (
                g * h * l**3 / 12.0 - mu * n * l * l / (2.0 * E)
            )
            return max(0.0, 8.0 * e_fl / (stiffness * a * a))

        return xi


@dataclass(frozen=True)
class SmallClearanceFriction:
    """Friction in a small-clearance (unconstricted) joint, Eq. (25).

    ``Q, R`` from Eq. (17) with ``n = 0``, or from Eq. (24) (``Q = R = M0/(l + mu h/2)``)
    when ``tip_load`` is true; ``M0 = moment_per_amplitude * a`` (``>= 0``),
    ``P = force_per_amplitude * a``. The loss factor does not depend on the amplitude.
    ``Q <= 0`` (no forward slip) or a negative Eq. (25) gives 0 (see
    :class:`ConstrictedFriction`).

    Attributes
    ----------
    mu : float
        Friction coefficient (-).
    h : float
        Joint height (m).
    E : float
        Young's modulus (Pa).
    I : float
        Second moment of area (m^4).
    l : float
        Effective joint length (m).
    moment_per_amplitude : float
        ``M0 / a`` (N m/m).
    force_per_amplitude : float
        ``P / a`` (N/m).
    tip_load : bool
        Use Eq. (24) instead of Eq. (17).
    name : str
        Name of the mechanism in the results.
    """

    mu: float
    h: float
    E: float
    I: float
    l: float
    moment_per_amplitude: float
    force_per_amplitude: float = 0.0
    tip_load: bool = False
    name: str = "small_clearance_friction"

    def __post_init__(self) -> None:
        _num(self.mu, "mu")
        _num(self.h, "h", strict=True)
        _num(self.E, "E", strict=True)
        _num(self.I, "I", strict=True)
        _num(self.l, "l", strict=True)
        _num(self.moment_per_amplitude, "moment_per_amplitude")
        _num(self.force_per_amplitude, "force_per_amplitude", low=-math.inf)

    def _xi_fn(self, stiffness: float) -> Callable[[float], float]:
        mu, h, l, E, I = self.mu, self.h, self.l, self.E, self.I
        den = l + mu * h / 2.0
        mpa, fpa = self.moment_per_amplitude, self.force_per_amplitude
        if self.tip_load:
            q = r = mpa / den
        else:
            q = (mpa - mu * h * fpa / 2.0) / den
            r = (mpa + l * fpa) / den
        # Q and R are proportional to a, so E_FL ~ a^2 and xi is a constant; Q <= 0 means
        # no forward slip at the loaded end (stuck, see ConstrictedFriction)
        xi_const = 0.0 if q <= 0.0 else max(0.0, 2.0 * mu * h * l * l * q * r / (E * I * stiffness))
        return lambda a: xi_const


@dataclass(frozen=True)
class GravityFriction:
    """Friction loss caused by gravity, Eq. (37): ``E_FLg = mu m g d theta0`` (J).

    Attributes
    ----------
    mu : float
        Friction coefficient (-).
    m : float
        Mass of the beam (kg).
    g : float
        Gravity acceleration (m/s^2).
    d : float
        Length from the rotation centre to the contact point (m).
    theta0 : float
        Rotating-free angle (rad).
    name : str
        Name of the mechanism in the results.
    """

    mu: float
    m: float
    g: float
    d: float
    theta0: float
    name: str = "gravity"

    def __post_init__(self) -> None:
        for item in ("mu", "m", "g", "d", "theta0"):
            _num(getattr(self, item), item)

    def _xi_fn(self, stiffness: float) -> Callable[[float], float]:
        c = 8.0 * self.mu * self.m * self.g * self.d * self.theta0 / stiffness
        return lambda a: c / (a * a)


@dataclass(frozen=True)
class Impact:
    """Impact loss, Eqs. (28) and (32), with the joint's clearance as ``eps``.

    Attributes
    ----------
    mass_ratio : float
        ``m_a / m_b <= 1`` (-).
    f_a, f_b : float
        Noncontact frequencies of the two sides (Hz), either order.
    restitution : float
        Coefficient of restitution (-).
    calibration : ImpactCalibration
        Constants of Eq. (28); the paper's by default.
    name : str
        Name of the mechanism in the results.
    amplitude_law : ImpactAmplitudeLaw, ImpactAmplitudeTable or None
        jointnet's amplitude-dependent extension (docs/theory.md): when given (with
        ``pair``), the decrement per cycle is ``amplitude_law`` at the cycle's mean
        amplitude times ``gamma_e`` of ``calibration``, instead of the constant
        ``C / f`` of Eq. (28), and the cycle's frequency is multiplied by the law's
        frequency ratio. None (default): the paper's constant ``C``.
    pair : tuple of 4 floats or None
        ``(m1, f1, m2, f2)``: the two sides' masses (kg) and noncontact frequencies
        (Hz), paired (the amplitude law needs which mass goes with which frequency).
    """

    mass_ratio: float
    f_a: float
    f_b: float
    restitution: float
    calibration: ImpactCalibration = PAPER_IMPACT
    name: str = "impact"
    amplitude_law: ImpactAmplitudeLaw | ImpactAmplitudeTable | None = None
    pair: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.calibration, ImpactCalibration):
            raise InputError("must be an ImpactCalibration", item="calibration")
        # validates mass_ratio, f_a, f_b and restitution now, naming the bad one
        self.gradient(1.0)
        if self.amplitude_law is not None:
            if not isinstance(self.amplitude_law, ImpactAmplitudeLaw | ImpactAmplitudeTable):
                raise InputError(
                    "must be an ImpactAmplitudeLaw or ImpactAmplitudeTable", item="amplitude_law"
                )
            if self.pair is None or len(self.pair) != 4:
                raise InputError("the amplitude law needs (m1, f1, m2, f2)", item="pair")
            for value, item in zip(self.pair, ("m1", "f1", "m2", "f2"), strict=True):
                _num(value, f"pair.{item}", strict=True)
            object.__setattr__(self, "pair", tuple(float(v) for v in self.pair))

    def _amplitude_fns(self):
        """``(delta_a(a, eps), freq_ratio(a, eps))`` plain-float closures, or None."""
        if self.amplitude_law is None:
            return None
        delta_a, ratio = self.amplitude_law._scalar(*self.pair)  # type: ignore[misc]
        cal = self.calibration
        gam = float(restitution_factor(self.restitution, cal.e_knee, cal.gamma_power))
        return (lambda a, eps: gam * delta_a(a, eps)), ratio

    def gradient(self, clearance: float) -> float:
        """Decrement gradient ``C`` of Eq. (28) at this clearance (m/s)."""
        return float(
            self.calibration.decrement_gradient(
                clearance, self.mass_ratio, self.f_a, self.f_b, self.restitution
            )
        )


Mechanism = ConstrictedFriction | SmallClearanceFriction | GravityFriction | Impact
