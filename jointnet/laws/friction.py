"""Friction loss in a joint carrying a bending moment: Eqs. (16)-(25) and (37).

The joint model of Sec. II.C (Figs. 5-6): a joint of width ``b``, height ``h`` and
effective length ``l`` carries a moment ``M0`` and a shear force ``P`` at ``x = 0``.
With full slip (Eq. 14) and the stress model of Eq. (15) (point forces ``Q`` at
``x = l`` and ``R`` at ``x = 0`` plus a uniform constricting stress ``n`` on both
faces) the quarter-cycle friction loss has the closed form of Eq. (23); with
``n = 0`` (a small-clearance joint) it reduces to Eq. (25).

Typos of the printed text corrected here (docs/theory.md §R1): in Eq. (19) "FI" is ``EI``
and "hF" is ``hE``; in Eq. (12b) the lower limit is ``l``.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from jointnet._validate import finite, nonneg, positive
from jointnet.errors import InputError, NoRootError
from jointnet.laws.energy import _out

__all__ = [
    "contact_forces",
    "contact_forces_tip_load",
    "joint_deflection",
    "effective_length",
    "effective_length_scalar",
    "friction_loss_constricted",
    "friction_loss_small_clearance",
    "friction_loss_constricted_from_load",
    "friction_loss_small_clearance_from_load",
    "full_slip_moment",
    "full_slip_moment_unchecked",
    "gravity_friction_loss",
    "printed_reaction",
]

Reaction = Callable[[float, float], float]


def contact_forces(
    M0: object, P: object, mu: object, b: object, h: object, n: object, l: object
) -> tuple[np.ndarray | float, np.ndarray | float]:
    r"""Vertical forces ``Q`` (at ``x = l``) and ``R`` (at ``x = 0``) in the joint, Eq. (17).

    .. math::

        Q = \frac{M_0 - \mu h P/2 - \mu b h n l}{l + \mu h / 2}, \qquad
        R = \frac{M_0 + l P - \mu b h n l}{l + \mu h / 2}

    They solve the balance equations (16): ``P = R - Q`` and
    ``M0 = mu h R / 2 + l Q + mu b h n l``.

    Parameters
    ----------
    M0 : float or array_like
        Bending moment at ``x = 0`` (N m).
    P : float or array_like
        Shear (external) force (N).
    mu : float or array_like
        Friction coefficient (-), >= 0.
    b, h : float or array_like
        Joint width and height (m), > 0.
    n : float or array_like
        Constricting stress (Pa), >= 0.
    l : float or array_like
        Effective joint length (m), > 0. All arguments broadcast together.

    Returns
    -------
    (Q, R) : tuple of float or ndarray
        Forces (N), the broadcast shape.

    Examples
    --------
    >>> Q, R = contact_forces(10.0, 1.0, 0.0, 0.01, 0.01, 0.0, 0.05)
    >>> round(Q, 9), round(R, 9)
    (200.0, 201.0)
    """
    m0 = finite(M0, "M0")
    p = finite(P, "P")
    mu_ = nonneg(mu, "mu")
    b_ = positive(b, "b")
    h_ = positive(h, "h")
    n_ = nonneg(n, "n")
    l_ = positive(l, "l")
    den = l_ + mu_ * h_ / 2.0
    constrict = mu_ * b_ * h_ * n_ * l_
    q = (m0 - mu_ * h_ * p / 2.0 - constrict) / den
    r = (m0 + l_ * p - constrict) / den
    return _out(q), _out(r)


def contact_forces_tip_load(
    P: object, L: object, mu: object, h: object, l: object
) -> tuple[np.ndarray | float, np.ndarray | float]:
    r"""``Q`` and ``R`` for a tip load on a long beam, Eq. (24).

    .. math:: M_0 = P L, \qquad Q \simeq R \simeq \frac{P L}{l + \mu h / 2}

    The limit of Eq. (17) with ``n = 0`` for ``L >> l`` and ``L >> mu h``: the
    relative error against Eq. (17) is ``O(l / L)``.

    Parameters
    ----------
    P : float or array_like
        Tip force (N).
    L : float or array_like
        Beam length from the joint to the load (m), > 0.
    mu : float or array_like
        Friction coefficient (-), >= 0.
    h : float or array_like
        Joint height (m), > 0.
    l : float or array_like
        Effective joint length (m), > 0. All arguments broadcast together.

    Returns
    -------
    (Q, R) : tuple of float or ndarray
        Forces (N); the two are equal in this approximation.

    Examples
    --------
    >>> Q, R = contact_forces_tip_load(1.0, 1.0, 0.0, 0.01, 0.05)
    >>> round(Q, 9), round(R, 9)
    (20.0, 20.0)
    """
    p = finite(P, "P")
    L_ = positive(L, "L")
    mu_ = nonneg(mu, "mu")
    h_ = positive(h, "h")
    l_ = positive(l, "l")
    q = p * L_ / (l_ + mu_ * h_ / 2.0)
    return _out(q), _out(np.array(q, copy=True))


def _constricted_args(
    mu: object, b: object, h: object, n: object, E: object, I: object, l: object
) -> tuple[np.ndarray, ...]:
    """The checked ``mu, b, h, n, E, I, l`` of Eqs. (22)-(23), in that order."""
    mu_ = nonneg(mu, "mu")
    b_ = positive(b, "b")
    h_ = positive(h, "h")
    n_ = nonneg(n, "n")
    E_ = positive(E, "E")
    I_ = positive(I, "I")
    l_ = nonneg(l, "l")
    return mu_, b_, h_, n_, E_, I_, l_


def joint_deflection(
    Q: object, mu: object, b: object, h: object, n: object, E: object, I: object, l: object
) -> np.ndarray | float:
    r"""Bending deflection of the joint at ``x = 0``, Eq. (19) (typos corrected).

    .. math:: w_0 = \frac{Q + \mu b h n}{E I}\,\frac{l^3}{6} - \frac{\mu n}{h E}\, l^2

    The printed text has "FI" for ``EI`` and "hF" for ``hE``. Derived from Eq. (10)
    with the moment of Eq. (18) and ``w = w' = 0`` at ``x = l``.

    Parameters
    ----------
    Q : float or array_like
        Vertical force at ``x = l`` (N).
    mu : float or array_like
        Friction coefficient (-).
    b, h : float or array_like
        Joint width and height (m).
    n : float or array_like
        Constricting stress (Pa).
    E : float or array_like
        Young's modulus of the joint (Pa).
    I : float or array_like
        Second moment of area of the joint (m^4).
    l : float or array_like
        Effective joint length (m). All arguments broadcast together.

    Returns
    -------
    float or ndarray
        ``w0`` (m).

    Examples
    --------
    >>> round(joint_deflection(600.0, 0.0, 0.01, 0.01, 0.0, 1e9, 1e-9, 0.01), 12)
    0.0001
    """
    q = finite(Q, "Q")
    mu_, b_, h_, n_, E_, I_, l_ = _constricted_args(mu, b, h, n, E, I, l)
    return _out((q + mu_ * b_ * h_ * n_) / (E_ * I_) * l_**3 / 6.0 - mu_ * n_ / (h_ * E_) * l_**2)


def friction_loss_constricted(
    mu: object,
    b: object,
    h: object,
    n: object,
    E: object,
    I: object,
    l: object,
    Q: object,
    R: object,
) -> np.ndarray | float:
    r"""Quarter-cycle friction loss of a constricted joint, Eq. (23).

    .. math::

        E_{FL} = \mu R \left(\frac{Q + \mu b h n}{E I}\frac{h l^2}{4}
                 - \frac{\mu n l}{E}\right)
               + 2 \mu b n \left(\frac{Q + \mu b h n}{E I}\frac{h l^3}{12}
                 - \frac{\mu n l^2}{2E}\right)

    Eq. (13) with the slip of Eq. (22): the point force ``R`` at ``x = 0`` times the
    slip there, plus the uniform stress ``n`` on both faces times the mean slip (the
    point force ``Q`` acts at ``x = l`` where the slip is zero).

    The formula is returned as printed: it becomes negative when the friction of the
    constricting stress exceeds what the moment can overcome (the joint sticks, the
    true loss is then 0); callers that need a loss clip it at 0.

    Parameters
    ----------
    mu : float or array_like
        Friction coefficient (-), >= 0.
    b, h : float or array_like
        Joint width and height (m), > 0.
    n : float or array_like
        Constricting stress (Pa), >= 0.
    E : float or array_like
        Young's modulus (Pa), > 0.
    I : float or array_like
        Second moment of area (m^4), > 0.
    l : float or array_like
        Effective joint length (m), >= 0.
    Q, R : float or array_like
        Vertical forces of Eq. (17) (N). All arguments broadcast together.

    Returns
    -------
    float or ndarray
        ``E_FL`` (J).

    Examples
    --------
    >>> round(friction_loss_constricted(0.2, 0.01, 0.01, 0.0, 1e9, 1e-9, 0.01, 100.0, 100.0), 12)
    0.0005
    """
    mu_, b_, h_, n_, E_, I_, l_ = _constricted_args(mu, b, h, n, E, I, l)
    q = finite(Q, "Q")
    r = finite(R, "R")
    g = (q + mu_ * b_ * h_ * n_) / (E_ * I_)
    point = mu_ * r * (g * h_ * l_**2 / 4.0 - mu_ * n_ * l_ / E_)
    uniform = 2.0 * mu_ * b_ * n_ * (g * h_ * l_**3 / 12.0 - mu_ * n_ * l_**2 / (2.0 * E_))
    return _out(point + uniform)


def friction_loss_small_clearance(
    mu: object, h: object, l: object, E: object, I: object, Q: object, R: object
) -> np.ndarray | float:
    r"""Quarter-cycle friction loss of a small-clearance joint, Eq. (25).

    .. math:: E_{FL} = \frac{\mu h l^2 Q R}{4 E I}

    Eq. (23) with ``n = 0``.

    Parameters
    ----------
    mu : float or array_like
        Friction coefficient (-), >= 0.
    h : float or array_like
        Joint height (m), > 0.
    l : float or array_like
        Effective joint length (m), >= 0.
    E : float or array_like
        Young's modulus (Pa), > 0.
    I : float or array_like
        Second moment of area (m^4), > 0.
    Q, R : float or array_like
        Vertical forces of Eq. (17) or (24) (N). All arguments broadcast together.

    Returns
    -------
    float or ndarray
        ``E_FL`` (J).

    Examples
    --------
    >>> round(friction_loss_small_clearance(0.2, 0.01, 0.01, 1e9, 1e-9, 100.0, 100.0), 12)
    0.0005
    """
    mu_ = nonneg(mu, "mu")
    h_ = positive(h, "h")
    l_ = nonneg(l, "l")
    E_ = positive(E, "E")
    I_ = positive(I, "I")
    q = finite(Q, "Q")
    r = finite(R, "R")
    return _out(mu_ * h_ * l_**2 * q * r / (4.0 * E_ * I_))


def friction_loss_constricted_from_load(
    M0: object,
    P: object,
    mu: object,
    b: object,
    h: object,
    n: object,
    E: object,
    I: object,
    l: object,
) -> np.ndarray | float:
    r"""Eq. (23) with ``Q`` and ``R`` from Eq. (17).

    .. math:: E_{FL} = E_{FL}\big(Q(M_0, P, l), R(M_0, P, l)\big)

    Parameters
    ----------
    M0, P : float or array_like
        Moment (N m) and shear force (N) at the joint.
    mu, b, h, n, E, I, l : float or array_like
        As in :func:`friction_loss_constricted` (-, m, m, Pa, Pa, m^4, m).

    Returns
    -------
    float or ndarray
        ``E_FL`` (J).

    Examples
    --------
    >>> round(friction_loss_constricted_from_load(1.0, 0.0, 0.2, 0.01, 0.01, 0.0, 1e9, 1e-9, 0.01),
    ...       12)
    0.00041322314
    """
    q, r = contact_forces(M0, P, mu, b, h, n, l)
    return friction_loss_constricted(mu, b, h, n, E, I, l, q, r)


def friction_loss_small_clearance_from_load(
    M0: object, P: object, mu: object, h: object, E: object, I: object, l: object
) -> np.ndarray | float:
    r"""Eq. (25) with ``Q`` and ``R`` from Eq. (17) at ``n = 0``.

    .. math:: E_{FL} = \frac{\mu h l^2}{4 E I}\, Q(M_0, P, l)\, R(M_0, P, l)

    Parameters
    ----------
    M0, P : float or array_like
        Moment (N m) and shear force (N) at the joint.
    mu, h, E, I, l : float or array_like
        As in :func:`friction_loss_small_clearance` (-, m, Pa, m^4, m).

    Returns
    -------
    float or ndarray
        ``E_FL`` (J).

    Examples
    --------
    >>> round(friction_loss_small_clearance_from_load(1.0, 0.0, 0.2, 0.01, 1e9, 1e-9, 0.01), 12)
    0.00041322314
    """
    # b only ever multiplies n in Eq. (17), so any positive width gives the n = 0 forces
    q, r = contact_forces(M0, P, mu, 1.0, h, 0.0, l)
    return friction_loss_small_clearance(mu, h, l, E, I, q, r)


def full_slip_moment(mu: object, b: object, h: object, n: object, l: object, R: object):
    r"""Least joint moment that keeps a constricted joint in full slip (N m).

    .. math:: M_{slip} = \frac{\mu n b h l}{3} + \frac{\mu h}{2} \max(R, 0)

    Eq. (23) assumes full slip (Eq. 14). In full slip the faces slide by Eq. (22),
    whose leading term is ``lambda(x) = (h/2) (1 - x/l)^2 theta`` for a mouth rotation
    ``theta`` (the moment falls linearly to zero at ``x = l``); by virtual work the joint
    moment then does the friction work of the faces, ``2 mu n b int lambda dx``, and of
    the mouth force, ``mu R lambda(0)``, per unit ``theta``: a moment below this sum
    cannot slide the joint, which sticks (loss 0; docs/theory.md §2). It is a third of
    the faces' friction couple ``mu n b h l`` of the rigid-section balance, Eq. (16),
    because the slip of Eq. (22) falls from the mouth to zero at ``x = l``. The
    micro-slip element of the time reference (Jenkins sliders on the same slip
    distribution, jointnet.sim.microslip) sticks at the same moment when its springs
    are stiff.

    Parameters
    ----------
    mu, b, h, n, l : float or array_like
        Friction coefficient (-), joint width and height (m), constricting stress (Pa),
        effective length (m).
    R : float or array_like
        Mouth force of Eq. (17) (N); negative values count as 0.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> round(full_slip_moment(0.3, 0.02, 0.002, 1.25e6, 0.01, 0.0), 6)  # configuration 1
    0.05
    """
    mu_, b_, h_, n_, l_ = (
        finite(v, k) for v, k in zip((mu, b, h, n, l), ("mu", "b", "h", "n", "l"), strict=True)
    )
    return _out(full_slip_moment_unchecked(mu_, b_, h_, n_, l_, finite(R, "R")))


def full_slip_moment_unchecked(mu, b, h, n, l, R):  # noqa: E741
    """:func:`full_slip_moment` in plain arithmetic, without checks: floats or broadcasting
    arrays alike, for the decay's cycle loop (its callers pass checked joint data).

    >>> round(full_slip_moment_unchecked(0.3, 0.02, 0.002, 1.25e6, 0.01, -1.0), 9)  # R < 0: 0
    0.05
    """
    return mu * b * h * n * l / 3.0 + mu * h * (R + abs(R)) / 4.0  # (R + |R|) / 2 = max(R, 0)


def gravity_friction_loss(
    mu: object, m: object, g: object, d: object, theta0: object
) -> np.ndarray | float:
    r"""Quarter-cycle friction loss caused by gravity, Eq. (37).

    .. math:: E_{FLg} = \mu m g d \theta_0

    Independent of the amplitude, so its loss factor grows as ``1/a^2``.

    Parameters
    ----------
    mu : float or array_like
        Friction coefficient (-), >= 0.
    m : float or array_like
        Mass of the beam (kg), >= 0.
    g : float or array_like
        Gravity acceleration (m/s^2), >= 0.
    d : float or array_like
        Length from the rotation centre to the contact point of the joint (m), >= 0.
    theta0 : float or array_like
        Rotating-free angle (rad), >= 0. All arguments broadcast together.

    Returns
    -------
    float or ndarray
        ``E_FLg`` (J).

    Examples
    --------
    >>> round(gravity_friction_loss(0.2, 1.0, 9.81, 0.01, 0.02), 12)
    0.0003924
    """
    mu_ = nonneg(mu, "mu")
    m_ = nonneg(m, "m")
    g_ = nonneg(g, "g")
    d_ = nonneg(d, "d")
    t_ = nonneg(theta0, "theta0")
    return _out(mu_ * m_ * g_ * d_ * t_)


# --- effective length, Eqs. (19)-(21) -------------------------------------------------


def printed_reaction(k_alpha: float, k_beta: float) -> Reaction:
    r"""The reaction law of Eq. (20) as printed: ``T = k_alpha w0 + k_beta w0 n^3``.

    .. math:: T = k_\alpha w_0 + k_\beta w_0 n^3

    Parameters
    ----------
    k_alpha : float
        Linear reaction stiffness (N/m).
    k_beta : float
        Coefficient of the printed cubic term (N/(m Pa^3)).

    Returns
    -------
    callable
        ``reaction(w0, n) -> T`` (m, Pa -> N).

    Examples
    --------
    >>> printed_reaction(1e6, 0.0)(1e-4, 0.0)
    100.0
    """
    ka = float(k_alpha)
    kb = float(k_beta)
    return lambda w0, n: ka * w0 + kb * w0 * n**3


def _balance(
    l: float,
    M0: float,
    P: float,
    mu: float,
    b: float,
    h: float,
    n: float,
    E: float,
    I: float,
    reaction: Reaction,
) -> float:
    """Eq. (21) residual: vertical forces minus the reaction the joint supplies at ``l``."""
    den = l + mu * h / 2.0
    c = mu * b * h * n
    q = (M0 - mu * h * P / 2.0 - c * l) / den
    r = (M0 + l * P - c * l) / den
    w0 = (q + c) / (E * I) * l**3 / 6.0 - mu * n / (h * E) * l**2
    return q + r + 2.0 * n * b * l - reaction(w0, n)


_SCAN = tuple(10.0 ** (-9.0 + 9.0 * k / 72.0) for k in range(73))


def effective_length_scalar(
    M0: float,
    P: float,
    mu: float,
    b: float,
    h: float,
    n: float,
    E: float,
    I: float,
    l_max: float,
    reaction: Reaction,
) -> float:
    """Smallest root of Eq. (21) in (0, l_max], or l_max when the root lies beyond it.

    The plain-float form of :func:`effective_length` for one load (the single-joint
    stepper solves it every cycle): ``M0, P`` (N m, N), the joint's ``mu, b, h, n, E, I``
    (SI) and the cap ``l_max`` (m) as floats, ``reaction(w0, n) -> T`` (N). Raises
    :class:`~jointnet.errors.NoRootError` as :func:`effective_length` does.
    """
    from scipy.optimize import brentq

    args = (M0, P, mu, b, h, n, E, I, reaction)
    prev_l = l_max * _SCAN[0]
    prev_f = _balance(prev_l, *args)
    if not math.isfinite(prev_f):
        raise NoRootError(f"Eq. (21) is not finite at l = {prev_l:g} m; check the reaction law")
    if prev_f <= 0.0:
        raise NoRootError(
            "Eq. (21) has no root in (0, l_max]: at vanishing length the reaction already "
            f"exceeds the vertical forces (Q + R + 2nbl - T = {prev_f:g} N <= 0), so the load "
            f"does not open a contact length (M0 = {M0:g} N m, P = {P:g} N; the printed "
            "law needs M0 > mu h P / 4)"
        )
    for s in _SCAN[1:]:
        l = l_max * s
        f = _balance(l, *args)
        if not math.isfinite(f):
            raise NoRootError(f"Eq. (21) is not finite at l = {l:g} m; check the reaction law")
        if f <= 0.0:
            if f == 0.0:
                return l
            return float(brentq(_balance, prev_l, l, args=args, xtol=1e-15 * l_max, rtol=1e-14))
        prev_l, prev_f = l, f
    # forces exceed the reaction over the whole joint: the effective length would be
    # longer than the joint, so the actual length is used (Sec. II.C)
    return l_max


def effective_length(
    M0: object,
    P: object,
    mu: object,
    b: object,
    h: object,
    n: object,
    E: object,
    I: object,
    k_alpha: object,
    k_beta: object,
    l_max: object,
    *,
    reaction: Reaction | None = None,
) -> np.ndarray | float:
    r"""Effective joint length from the reaction balance, Eqs. (17), (19)-(21).

    .. math::

        Q(l) + R(l) + 2 n b l = T\big(w_0(l), n\big), \qquad
        T = k_\alpha w_0 + k_\beta w_0 n^3 \ \text{(Eq. 20 as printed)}

    with ``Q, R`` from Eq. (17) and ``w0`` from Eq. (19) (typos "FI" -> ``EI``,
    "hF" -> ``hE`` corrected). The text cannot settle whether the cubic of Eq. (20) is
    on ``w0`` or on ``n``; pass ``reaction(w0, n) -> T`` for another law (``k_alpha``
    and ``k_beta`` are then ignored).

    The residual is scanned on 73 log-spaced lengths from ``1e-9 l_max`` to ``l_max``
    and the first sign change is refined by Brent's method, so the smallest root is
    returned. Meaning of the outcomes:

    - residual > 0 over the whole joint: the forces need a longer contact than the
      joint has, so the actual length ``l_max`` is used (the cap of Sec. II.C);
    - residual <= 0 already at vanishing length: the reaction exceeds the vertical
      forces for every length, i.e. the load does not open the joint (zero or reversed
      moment, ``M0 <= mu h P / 4`` for the printed law, or a reaction law with a
      preload): there is no effective length and :class:`~jointnet.errors.NoRootError`
      is raised.

    Parameters
    ----------
    M0 : float or array_like
        Bending moment at ``x = 0`` (N m).
    P : float or array_like
        Shear force (N).
    mu : float or array_like
        Friction coefficient (-), >= 0.
    b, h : float or array_like
        Joint width and height (m), > 0.
    n : float or array_like
        Constricting stress (Pa), >= 0.
    E : float or array_like
        Young's modulus (Pa), > 0.
    I : float or array_like
        Second moment of area (m^4), > 0.
    k_alpha : float or array_like or None
        Linear reaction stiffness of Eq. (20) (N/m); ignored with ``reaction``.
    k_beta : float or array_like or None
        Cubic coefficient of Eq. (20) as printed (N/(m Pa^3)); ignored with ``reaction``.
    l_max : float or array_like
        Actual joint length (m), > 0. All array arguments broadcast together.
    reaction : callable, optional
        ``reaction(w0, n) -> T`` (m, Pa -> N) replacing the printed Eq. (20).

    Returns
    -------
    float or ndarray
        Effective length ``l`` (m), ``0 < l <= l_max``.

    Raises
    ------
    NoRootError
        When the load does not open a contact length (see above).

    Notes
    -----
    Cost: about 75-90 evaluations of the residual per element (tens of microseconds).

    Examples
    --------
    >>> l = effective_length(1.0, 0.0, 0.0, 0.01, 0.01, 0.0, 1e9, 1e-9, 1.5e6, 0.0, 0.1)
    >>> round(l, 9)
    0.02
    """
    arrays = {
        "M0": finite(M0, "M0"),
        "P": finite(P, "P"),
        "mu": nonneg(mu, "mu"),
        "b": positive(b, "b"),
        "h": positive(h, "h"),
        "n": nonneg(n, "n"),
        "E": positive(E, "E"),
        "I": positive(I, "I"),
        "l_max": positive(l_max, "l_max"),
    }
    if reaction is None:
        if k_alpha is None:
            raise InputError("give k_alpha (and k_beta) or a reaction law", item="k_alpha")
        arrays["k_alpha"] = finite(k_alpha, "k_alpha")
        arrays["k_beta"] = finite(0.0 if k_beta is None else k_beta, "k_beta")
    elif not callable(reaction):
        raise InputError("must be a callable reaction(w0, n) -> T", item="reaction")
    names = list(arrays)
    bcast = np.broadcast_arrays(*arrays.values())
    out = np.empty(bcast[0].shape)
    for idx in np.ndindex(out.shape):
        v = {k: float(arr[idx]) for k, arr in zip(names, bcast, strict=True)}
        law = reaction if reaction is not None else printed_reaction(v["k_alpha"], v["k_beta"])
        out[idx] = effective_length_scalar(
            v["M0"], v["P"], v["mu"], v["b"], v["h"], v["n"], v["E"], v["I"], v["l_max"], law
        )
    return _out(out)
