"""Cycle-by-cycle free decay of a single joint: the paper's Sec. II.E, steps 1-4.

One cycle ``i`` (from amplitude ``a^{i-1}`` to ``a^i``):

1. frequency ``f^i`` from Eq. (2) at ``a^{i-1}`` (the paper's step 2), and
   ``t^i = t^{i-1} + 1/f^i``;
2. loss factor (Eq. 33 with the gravity and structural terms of Sec. III): friction
   (Eqs. 17, 23/25, with ``M0`` and ``P`` proportional to ``a^{i-1}``), gravity friction
   (Eq. 37) and structural damping evaluated at ``a^{i-1}``; impact (Eq. 32) at the
   mean amplitude ``(a^{i-1} + a^i)/2`` as Eq. (32) defines it;
3. ``a^i = sqrt(1 - xi) a^{i-1}`` (Eq. 35) and the decrement (Eq. 36).

Because Eq. (32) uses the mean amplitude, step 2-3 is implicit in ``u = a^i/a^{i-1}``.
With ``s = sum C / (f a^{i-1})`` over the impact mechanisms and ``x`` the other loss
factors it is the quadratic ``1 - u^2 = x + s (1 + u)``, solved in closed form:
``u = 2 (1 - s - x) / (s + sqrt((2 - s)^2 - 4 x))`` (the stable root), and the motion in
contact ends (``u = 0``) when ``x + s >= 1``. With impact only this gives exactly
``a^{i-1} - a^i = C / f^i`` (Eq. 29), the linear envelope of Eq. (27).

The per-cycle work is a few plain-float operations (``math``, no numpy), so 1,000
cycles take about a millisecond; a friction mechanism whose effective length is
solved from Eq. (21) each cycle costs about 0.1 ms per cycle more.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from jointnet._deprecated import renamed
from jointnet._validate import number
from jointnet.errors import InputError
from jointnet.laws.friction import Reaction, _effective_length_scalar, printed_reaction
from jointnet.laws.impact import (
    PAPER_IMPACT,
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    ImpactCalibration,
    restitution_factor,
)
from jointnet.laws.transition import _transition_frequency_scalar
from jointnet.model import frozen_array

__all__ = [
    "ConstrictedFriction",
    "SmallClearanceFriction",
    "GravityFriction",
    "Impact",
    "SingleJointDecay",
    "predict_single_joint",
    "decay_time",
]

_MAX_CYCLES = 1_000_000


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
                l = _effective_length_scalar(M0, P, mu, b, h, n, E, I, l_max, law)  # type: ignore[arg-type]
            else:
                l = fixed_l
            den = l + mu * h / 2.0
            q = (M0 - mu * h * P / 2.0 - c * l) / den
            r = (M0 + l * P - c * l) / den
            g = (q + c) / (E * I)
            slip0 = g * h * l * l / 4.0 - mu * n * l / E
            if slip0 <= 0.0 or M0 < c * l / 3.0 + mu * h * max(r, 0.0) / 2.0:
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


@dataclass(frozen=True)
class SingleJointDecay:
    """Result of :func:`predict_single_joint`: arrays with one entry per cycle.

    Entry ``i`` describes cycle ``i + 1``: it starts at amplitude ``a_m[i-1]``
    (``a0`` for the first) and ends at ``a_m[i]``. The names are the glossary's, as in
    :class:`jointnet.decay.structure.Decay` and the CSV columns; the old ones (``t``,
    ``peak``, ``a``, ``xi_by_mechanism``, ``delta_paper``, ``delta_exact``) still read,
    with a ``DeprecationWarning``, for one release.

    Attributes
    ----------
    clearance : float
        Half clearance ``eps`` (m).
    a0, peak0 : float
        Initial overshoot and peak displacement (m), ``peak0 = a0 + eps``.
    cycle : ndarray, shape (n_cycles,)
        Cycle numbers 1..n_cycles.
    t_s : ndarray, shape (n_cycles,)
        Time at the end of each cycle (s), ``t^i = t^{i-1} + 1/f^i``.
    peak_m : ndarray, shape (n_cycles,)
        Peak displacement at the end of each cycle (m), ``a + eps``.
    a_m : ndarray, shape (n_cycles,)
        Overshoot beyond the clearance at the end of each cycle (m).
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle (Hz), Eq. (2) at the cycle's starting amplitude (times
        the frequency ratio of any impact amplitude law, at the cycle's mean amplitude).
    xi : ndarray, shape (n_cycles,)
        Total loss factor of each cycle (-); >= 1 only on a last cycle that ended the
        motion.
    xi_mechanism : Mapping[str, ndarray]
        Loss factor of each mechanism (by its ``name``), shape (n_cycles,) each; they
        sum to ``xi``. ``"structural"`` holds ``xi_SL``.
    delta_a_paper, delta_a_exact : ndarray, shape (n_cycles,)
        Decrement of the overshoot ``a``, ``1 - a^i/a^{i-1}`` and ``ln(a^{i-1}/a^i)``
        (Eq. 36); on a cycle that ended the motion they are 1 and ``inf``. (The
        structure's ``delta_paper, delta_exact`` are those of the peak.)
    n_cycles : int
        Number of cycles computed.
    ended : bool
        True when the motion in contact ended (``xi >= 1`` on the last cycle, ``a = 0``).
        Motion floating inside the clearance after that is outside the model.
    stop_reason : str
        ``"ended"``, ``"n_cycles"``, ``"t_end"``, ``"a_floor"`` or ``"max_cycles"``.
    """

    clearance: float
    a0: float
    peak0: float
    cycle: np.ndarray
    t_s: np.ndarray
    peak_m: np.ndarray
    a_m: np.ndarray
    freq_hz: np.ndarray
    xi: np.ndarray
    xi_mechanism: Mapping[str, np.ndarray] = field(repr=False)
    delta_a_paper: np.ndarray
    delta_a_exact: np.ndarray
    n_cycles: int
    ended: bool
    stop_reason: str

    # the names before the glossary's, for one release
    t = renamed("t_s")
    peak = renamed("peak_m")
    a = renamed("a_m")
    xi_by_mechanism = renamed("xi_mechanism")
    delta_paper = renamed("delta_a_paper")
    delta_exact = renamed("delta_a_exact")


def _next_ratio(x: float, s: float, xi_m: float) -> float:
    """Stable root ``u = a^i / a^{i-1}`` of ``1 - u^2 = x + s (1 + u) + xi_m (1 + u)^2 / 4``.

    0 when the motion in contact ends (no root in (0, 1]).
    """
    if x + s + 0.25 * xi_m >= 1.0:
        return 0.0
    if xi_m == 0.0:
        return 2.0 * (1.0 - s - x) / (s + math.sqrt((2.0 - s) ** 2 - 4.0 * x))
    A = 1.0 + 0.25 * xi_m
    B = 0.5 * xi_m + s
    c = 1.0 - x - s - 0.25 * xi_m
    return 2.0 * c / (B + math.sqrt(B * B + 4.0 * A * c))


def _bilinear_energy(a: float, eps: float, k0: float, k1: float) -> float:
    """Potential of Eq. (1)'s bilinear spring at the peak ``eps + a`` (J per unit k)."""
    w = eps + a
    return 0.5 * k0 * w * w + 0.5 * (k1 - k0) * a * a


def _next_ratio_bilinear(x: float, s: float, a: float, eps: float, k0: float, k1: float) -> float:
    """``u = a^i / a^{i-1}`` from the energy balance of the bilinear spring.

    ``V(a^i) + d F(eps + (a^{i-1} + a^i)/2) = (1 - x) V(a^{i-1})``, ``d = s a^{i-1}`` the
    impact drop (Eq. 29) and ``F(eps + a) = k0 eps + k1 a``: a quadratic in ``a^i``,
    solved in its stable form; 0 when no overshoot is left (the motion in contact ends).
    With ``k0 = 0`` it is :func:`_next_ratio`'s ``1 - u^2 = x + s (1 + u)``.
    """
    d = s * a
    A = 0.5 * k1
    B = k0 * eps + 0.5 * d * k1
    C = (
        0.5 * k0 * eps * eps
        + d * (k0 * eps + 0.5 * k1 * a)
        - (1.0 - x) * _bilinear_energy(a, eps, k0, k1)
    )
    if C >= 0.0:
        return 0.0
    return -2.0 * C / (B + math.sqrt(B * B - 4.0 * A * C)) / a


def predict_single_joint(
    clearance: float,
    f0: float,
    f1: float,
    stiffness: float,
    *,
    peak: float | None = None,
    a0: float | None = None,
    mechanisms: Sequence[Mechanism] = (),
    delta_sl: float = 0.0,
    n_cycles: int | None = None,
    t_end: float | None = None,
    a_floor: float | None = None,
    structural_at_mean: bool = False,
    energy: str = "paper",
) -> SingleJointDecay:
    r"""Free decay of one joint, cycle by cycle (Sec. II.E, steps 1-4).

    .. math::

        f^i = f(\varepsilon, a^{i-1}) \ \text{(Eq. 2)}, \quad t^i = t^{i-1} + 1/f^i,
        \quad a^i = \sqrt{1 - \xi^i}\, a^{i-1} \ \text{(Eq. 35)},

        \xi^i = \frac{4 (E_{FL} + E_{RL} + E_{FLg})}{k (a^{i-1})^2 / 2} + \xi_{SL},
        \qquad E_{RL} = \frac{k C}{4 f^i}\, \frac{a^{i-1} + a^i}{2}

    The implicit impact term is solved exactly (see the module docstring).

    Parameters
    ----------
    clearance : float
        Half clearance ``eps`` (m or rad), >= 0.
    f0, f1 : float
        Noncontact and contact frequencies (Hz); ``f0 >= 0``, ``f1 > 0``.
    stiffness : float
        Equivalent stiffness ``k`` in the amplitude coordinate (N/m), ``E_I = k a^2/2``.
    peak : float, optional
        Initial peak displacement (m), > ``clearance``; then ``a0 = peak - clearance``.
    a0 : float, optional
        Initial overshoot beyond the clearance (m), > 0. Give exactly one of ``peak``
        and ``a0``.
    mechanisms : sequence
        Loss mechanisms (:class:`ConstrictedFriction`, :class:`SmallClearanceFriction`,
        :class:`GravityFriction`, :class:`Impact`), with distinct names.
    delta_sl : float
        Structural decrement (-), ``xi_SL = 1 - (1 - delta_sl)^2``.
    n_cycles : int, optional
        Stop after this many cycles.
    t_end : float, optional
        Stop after the first cycle that ends at or after ``t_end`` (s).
    a_floor : float, optional
        Stop after the first cycle that ends with ``a <= a_floor`` (m).
    structural_at_mean : bool
        False (default, the paper's Eqs. 33-35): ``xi_SL`` is a fraction of the
        cycle's starting energy. True: the structural loss is taken at the cycle's mean
        amplitude, as Eq. (32) takes the impact loss (docs/theory.md),

        .. math::

            1 - u^2 = x + s (1 + u) + \xi'_{SL} \frac{(1 + u)^2}{4}, \qquad
            \xi'_{SL} = \frac{4 \delta_{SL}}{2 - \delta_{SL}}

        (``xi'_SL`` makes a structural-only decay lose exactly ``delta_SL`` per
        cycle); with impact it gives ``a^{i-1} - a^i = C/f + d_m a_mean``,
        ``d_m = 2 delta_SL / (2 - delta_SL)``: the two losses additive at the mean
        amplitude, as the two-tip simulation with viscous damping shows. Matters when
        the impact removes a large part of the amplitude per cycle.
    energy : {"paper", "bilinear"}
        The energy ``E_I`` the loss factors are fractions of. ``"paper"`` (default,
        Eqs. 33-35): ``k a^2 / 2`` of the overshoot. ``"bilinear"``: the potential of
        Eq. (1)'s bilinear spring at the peak ``w = eps + a``,
        ``k0 w^2 / 2 + (k - k0) a^2 / 2`` with ``k0 = k (f0/f1)^2`` (docs/theory.md §R2.5, the
        reading of :mod:`jointnet.decay.structure`), and the next peak from the energy
        balance ``V(a^i) + (C/f) F(eps + a_mean) = (1 - x) V(a^{i-1})``. The two are the
        same when ``f0 = 0``; when ``f0 > 0`` the paper's ``k a^2 / 2`` leaves out the
        energy the floating state stores (``k0 w^2 / 2``), which structural damping acts on
        too. Not with ``structural_at_mean``.

    Returns
    -------
    SingleJointDecay

    Raises
    ------
    InputError
        For a bad argument (``item`` names it), or when no stopping rule is given.

    Notes
    -----
    Cost: O(1) plain-float work per cycle. At most 1,000,000 cycles are computed.

    Examples
    --------
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-3, n_cycles=100,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> d.n_cycles, d.ended
    (1, True)
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-2, n_cycles=100,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> d.n_cycles, round(float(d.a_m[0]), 9)
    (9, 0.008867417)
    """
    eps = _num(clearance, "clearance")
    f0_ = _num(f0, "f0")
    f1_ = _num(f1, "f1", strict=True)
    k = _num(stiffness, "stiffness", strict=True)
    if (peak is None) == (a0 is None):
        raise InputError("give exactly one of peak and a0", item="peak")
    if peak is not None:
        pk = _num(peak, "peak")
        if not pk > eps:
            raise InputError(
                f"the peak ({pk:g}) must exceed the clearance ({eps:g}): the joint must be "
                "in contact to decay by the paper's laws",
                item="peak",
            )
        amp0 = pk - eps
    else:
        amp0 = _num(a0, "a0", strict=True)
    xi_sl_d = _num(delta_sl, "delta_sl")
    if xi_sl_d > 1.0:
        raise InputError(f"must lie in [0, 1], got {xi_sl_d!r}", item="delta_sl")
    xi_sl = 1.0 - (1.0 - xi_sl_d) ** 2
    if not isinstance(structural_at_mean, bool):
        raise InputError("must be true or false", item="structural_at_mean")
    # at the mean amplitude: xi_m (1 + u)^2 / 4 in place of xi_sl (see the docstring)
    xi_m = 4.0 * xi_sl_d / (2.0 - xi_sl_d) if structural_at_mean else 0.0
    x_sl = 0.0 if structural_at_mean else xi_sl
    if energy not in ("paper", "bilinear"):
        raise InputError(f"must be 'paper' or 'bilinear', got {energy!r}", item="energy")
    bilinear = energy == "bilinear"
    if bilinear and structural_at_mean:
        raise InputError("'bilinear' energy does not combine with structural_at_mean",
                         item="energy")  # fmt: skip
    k0 = k * (f0_ / f1_) ** 2
    if n_cycles is None and t_end is None and a_floor is None:
        raise InputError("give a stopping rule: n_cycles, t_end or a_floor", item="n_cycles")
    if n_cycles is not None:
        if isinstance(n_cycles, bool) or not isinstance(n_cycles, int | np.integer) or n_cycles < 1:
            raise InputError(f"must be a positive integer, got {n_cycles!r}", item="n_cycles")
    max_cycles = min(int(n_cycles), _MAX_CYCLES) if n_cycles is not None else _MAX_CYCLES
    t_stop = math.inf if t_end is None else _num(t_end, "t_end")
    a_stop = -math.inf if a_floor is None else _num(a_floor, "a_floor")

    names: list[str] = []
    loss_fns: list[Callable[[float], float]] = []
    gradients: list[float] = []
    impact_names: list[str] = []
    amp_fns: list[tuple[int, Callable[[float, float], float], Callable[[float, float], float]]]
    amp_fns = []
    for mech in mechanisms:
        if not isinstance(
            mech, ConstrictedFriction | SmallClearanceFriction | GravityFriction | Impact
        ):
            raise InputError(f"not a loss mechanism: {mech!r}", item="mechanisms")
        if mech.name in names or mech.name in impact_names or mech.name == "structural":
            raise InputError(f"duplicate mechanism name {mech.name!r}", item="mechanisms")
        if isinstance(mech, Impact):
            fns = mech._amplitude_fns()
            if fns is not None:
                if not eps > 0.0:
                    raise InputError("the amplitude law needs a clearance > 0", item="clearance")
                amp_fns.append((len(gradients), fns[0], fns[1]))
            impact_names.append(mech.name)
            gradients.append(0.0 if fns is not None else mech.gradient(eps))
        else:
            names.append(mech.name)
            loss_fns.append(mech._xi_fn(k))

    n_other = len(loss_fns)
    n_imp = len(gradients)
    c_total = math.fsum(gradients)
    t_l: list[float] = []
    a_l: list[float] = []
    f_l: list[float] = []
    xi_l: list[float] = []
    dp_l: list[float] = []
    de_l: list[float] = []
    other_l: list[list[float]] = [[] for _ in range(n_other)]
    imp_l: list[list[float]] = [[] for _ in range(n_imp)]

    a = amp0
    t = 0.0
    ended = False
    stop_reason = "max_cycles"
    grad_i = list(gradients)
    for i in range(max_cycles):
        f = f_eq2 = _transition_frequency_scalar(f0_, f1_, eps, a)
        parts = [fn(a) for fn in loss_fns]
        if bilinear:
            # the laws' fractions of k a^2 / 2, re-expressed as fractions of V
            v_ratio = 0.5 * k * a * a / _bilinear_energy(a, eps, k0, k)
            parts = [p * v_ratio for p in parts]
        x = math.fsum(parts) + x_sl
        s = c_total / (f * a)
        u = _next_ratio_bilinear(x, s, a, eps, k0, k) if bilinear else _next_ratio(x, s, xi_m)
        if amp_fns:
            # The amplitude law is evaluated at the cycle's mean peak (as Eq. 32 takes
            # the mean amplitude); the mean depends on the cycle's end, so iterate. The
            # decrement changes slowly with a: 4 passes converge to ~1e-8 relative.
            for _ in range(4):
                a_mean = 0.5 * a * (1.0 + u)
                f = f_eq2
                for _j, _da, ratio in amp_fns:
                    f *= ratio(a_mean, eps)
                for j, da, _r in amp_fns:
                    grad_i[j] = f * da(a_mean, eps)
                s = math.fsum(grad_i) / (f * a)
                if bilinear:
                    u = _next_ratio_bilinear(x, s, a, eps, k0, k)
                else:
                    u = _next_ratio(x, s, xi_m)
                if u == 0.0:
                    break
        t += 1.0 / f
        for j in range(n_other):
            other_l[j].append(parts[j])
        if bilinear:
            # the impact's share of V: (C_j / f) F(eps + a_mean) / V(a)
            imp_scale = (k0 * eps + 0.5 * k * a * (1.0 + u)) / _bilinear_energy(a, eps, k0, k)
            for j in range(n_imp):
                imp_l[j].append(grad_i[j] / f * imp_scale)
            xi_l.append(x + s * a * imp_scale)
        else:
            for j in range(n_imp):
                imp_l[j].append(grad_i[j] / (f * a) * (1.0 + u))
            xi_l.append(x + s * (1.0 + u) + xi_m * (1.0 + u) ** 2 / 4.0)
        a = u * a
        t_l.append(t)
        a_l.append(a)
        f_l.append(f)
        dp_l.append(1.0 - u)
        de_l.append(-math.log(u) if u > 0.0 else math.inf)
        if u == 0.0:
            ended, stop_reason = True, "ended"
            break
        if i + 1 == n_cycles:
            stop_reason = "n_cycles"
            break
        if t >= t_stop:
            stop_reason = "t_end"
            break
        if a <= a_stop:
            stop_reason = "a_floor"
            break

    by_mech = {name: frozen_array(v) for name, v in zip(names, other_l, strict=True)}
    by_mech.update({name: frozen_array(v) for name, v in zip(impact_names, imp_l, strict=True)})
    if structural_at_mean:
        u_l = 1.0 - np.asarray(dp_l)
        by_mech["structural"] = frozen_array(xi_m * (1.0 + u_l) ** 2 / 4.0)
    else:
        by_mech["structural"] = frozen_array(np.full(len(a_l), xi_sl))
    a_arr = frozen_array(a_l)
    return SingleJointDecay(
        clearance=eps,
        a0=amp0,
        peak0=amp0 + eps,
        cycle=frozen_array(np.arange(1, len(a_l) + 1), dtype=int),
        t_s=frozen_array(t_l),
        peak_m=frozen_array(a_arr + eps),
        a_m=a_arr,
        freq_hz=frozen_array(f_l),
        xi=frozen_array(xi_l),
        xi_mechanism=MappingProxyType(by_mech),
        delta_a_paper=frozen_array(dp_l),
        delta_a_exact=frozen_array(de_l),
        n_cycles=len(a_l),
        ended=ended,
        stop_reason=stop_reason,
    )


def decay_time(decay: SingleJointDecay, fraction: float, *, quantity: str = "peak") -> float:
    r"""Time for the peak (or the overshoot ``a``) to fall to a fraction of its start value.

    .. math:: t_\phi = \min\{t : y(t) \le \phi\, y(0)\}

    Linear interpolation between the cycle end points ``(0, y0), (t^1, y^1), ...``; the
    envelope of impact decay is linear (Eq. 27), so there the interpolation is exact.

    Parameters
    ----------
    decay : SingleJointDecay
        A result of :func:`predict_single_joint`.
    fraction : float
        Target fraction of the initial value (-), in (0, 1].
    quantity : {"peak", "a"}
        Which envelope: the peak displacement or the overshoot.

    Returns
    -------
    float
        Time (s); ``nan`` when the envelope does not fall that far within the computed
        cycles (for ``"peak"`` it never falls below the clearance).

    Examples
    --------
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-2, n_cycles=20,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> round(decay_time(d, 0.5, quantity="a"), 6)
    0.441469
    """
    if not isinstance(decay, SingleJointDecay):
        raise InputError("must be a SingleJointDecay", item="decay")
    phi = _num(fraction, "fraction", strict=True)
    if phi > 1.0:
        raise InputError(f"must lie in (0, 1], got {phi!r}", item="fraction")
    if quantity == "peak":
        y0, y = decay.peak0, decay.peak_m
    elif quantity == "a":
        y0, y = decay.a0, decay.a_m
    else:
        raise InputError(f'must be "peak" or "a", got {quantity!r}', item="quantity")
    target = phi * y0
    ys = np.concatenate(([y0], y))
    ts = np.concatenate(([0.0], decay.t_s))
    hit = np.nonzero(ys <= target)[0]
    if hit.size == 0:
        return math.nan
    j = int(hit[0])
    if j == 0:
        return 0.0
    y_a, y_b = ys[j - 1], ys[j]
    return float(ts[j - 1] + (ts[j] - ts[j - 1]) * (y_a - target) / (y_a - y_b))
