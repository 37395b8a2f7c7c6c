"""Energy bookkeeping of one cycle: Eqs. (30) and (33)-(36) and the structural term.

The loss factor ``xi`` is the fraction of the internal energy at the start of a cycle
that the joint dissipates during that cycle. All functions are pure and broadcast
their arguments with numpy. The private ``_check_*`` helpers are shared by the other
law modules so that every argument is validated the same way.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from jointnet._validate import finite, nonneg, positive, unit

__all__ = [
    "LogDecrement",
    "internal_energy",
    "loss_factor",
    "next_amplitude",
    "log_decrement",
    "structural_loss_factor",
]


def _out(arr: np.ndarray) -> np.ndarray | float:
    """Return a Python float for a 0-d result, the array otherwise."""
    return float(arr) if np.ndim(arr) == 0 else arr


class LogDecrement(NamedTuple):
    """Logarithmic decrement of one cycle (Eq. 36) in both forms.

    Attributes
    ----------
    paper : float or ndarray
        The paper's approximation ``1 - a1/a0`` (-).
    exact : float or ndarray
        The definition ``ln(a0/a1)`` (-); ``inf`` when ``a1 = 0``.
    """

    paper: np.ndarray | float
    exact: np.ndarray | float


def internal_energy(stiffness: object, amplitude: object) -> np.ndarray | float:
    r"""Internal (potential) energy at the peak of a cycle, Eq. (30).

    .. math:: E_I = \tfrac{1}{2} k a^2

    Parameters
    ----------
    stiffness : float or array_like
        Equivalent stiffness ``k`` in the amplitude coordinate (N/m), any shape.
    amplitude : float or array_like
        Overshoot beyond the clearance ``a = peak - eps`` (m), broadcast with
        ``stiffness``.

    Returns
    -------
    float or ndarray
        ``E_I`` (J), the broadcast shape.

    Examples
    --------
    >>> internal_energy(1000.0, 0.01)
    0.05
    """
    k = nonneg(stiffness, "stiffness")
    a = nonneg(amplitude, "amplitude")
    return _out(0.5 * k * a**2)


def loss_factor(
    E_FL: object, E_RL: object, E_I: object, E_FLg: object = 0.0, xi_sl: object = 0.0
) -> np.ndarray | float:
    r"""Energy loss factor of one cycle, Eq. (33) with the terms of Sec. III.

    .. math:: \xi = \frac{4\,(E_{FL} + E_{RL} + E_{FLg})}{E_I} + \xi_{SL}

    Sec. III adds the gravity friction ``E_FLg`` (Eq. 37) to the quarter-cycle losses
    and the structural loss factor ``xi_SL`` to the right-hand side.

    Parameters
    ----------
    E_FL, E_RL, E_FLg : float or array_like
        Quarter-cycle friction, impact and gravity-friction losses (J), broadcast.
    E_I : float or array_like
        Internal energy at the start of the cycle (J), > 0.
    xi_sl : float or array_like
        Structural loss factor (-), >= 0.

    Returns
    -------
    float or ndarray
        ``xi`` (-). Values >= 1 mean the cycle dissipates all the energy.

    Examples
    --------
    >>> round(loss_factor(0.001, 0.002, 0.1, xi_sl=0.02), 12)
    0.14
    """
    efl = finite(E_FL, "E_FL")
    erl = finite(E_RL, "E_RL")
    eflg = finite(E_FLg, "E_FLg")
    ei = positive(E_I, "E_I")
    xs = nonneg(xi_sl, "xi_sl")
    return _out(4.0 * (efl + erl + eflg) / ei + xs)


def next_amplitude(a0: object, xi: object) -> np.ndarray | float:
    r"""Amplitude at the end of a cycle from its loss factor, Eq. (35).

    .. math:: a_1 = \sqrt{1 - \xi}\; a_0, \qquad a_1 = 0 \text{ for } \xi \ge 1

    Parameters
    ----------
    a0 : float or array_like
        Amplitude (overshoot) at the start of the cycle (m), >= 0.
    xi : float or array_like
        Loss factor of the cycle (-), broadcast with ``a0``.

    Returns
    -------
    float or ndarray
        ``a1`` (m); 0 where ``xi >= 1`` (the motion in contact has ended).

    Examples
    --------
    >>> round(next_amplitude(0.01, 0.19), 12)
    0.009
    """
    a = nonneg(a0, "a0")
    x = finite(xi, "xi")
    return _out(np.sqrt(np.clip(1.0 - x, 0.0, None)) * a)


def log_decrement(a0: object, a1: object) -> LogDecrement:
    r"""Logarithmic decrement of one cycle, Eq. (36), exact and as the paper uses it.

    .. math:: \delta = \ln(a_0 / a_1) \simeq 1 - a_1 / a_0

    Parameters
    ----------
    a0 : float or array_like
        Amplitude at the start of the cycle (m), > 0.
    a1 : float or array_like
        Amplitude at the end of the cycle (m), >= 0, broadcast with ``a0``.

    Returns
    -------
    LogDecrement
        ``(paper, exact)``: ``1 - a1/a0`` and ``ln(a0/a1)`` (``inf`` where ``a1 = 0``).

    Examples
    --------
    >>> d = log_decrement(1.0, 0.9)
    >>> round(d.paper, 12), round(d.exact, 6)
    (0.1, 0.105361)
    """
    x0 = positive(a0, "a0")
    x1 = nonneg(a1, "a1")
    ratio = x1 / x0
    with np.errstate(divide="ignore"):
        exact = -np.log(ratio)
    return LogDecrement(_out(1.0 - ratio), _out(exact))


def structural_loss_factor(delta_sl: object) -> np.ndarray | float:
    r"""Loss factor of the structural damping from its decrement, Sec. III.

    .. math:: \xi_{SL} = 1 - (1 - \delta_{SL})^2

    Uses the paper's approximate decrement ``delta ~ 1 - a1/a0`` (Eq. 36), as the paper
    does; the exact form would be ``1 - exp(-2 delta_SL)``.

    Parameters
    ----------
    delta_sl : float or array_like
        Logarithmic decrement of the fixed-end (jointless) structure (-), in [0, 1].

    Returns
    -------
    float or ndarray
        ``xi_SL`` (-).

    Examples
    --------
    >>> round(structural_loss_factor(0.01), 12)
    0.0199
    """
    d = unit(delta_sl, "delta_sl")
    return _out(1.0 - (1.0 - d) ** 2)
