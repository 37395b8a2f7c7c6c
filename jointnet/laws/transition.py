"""Natural-frequency transition of a joint with clearance: Eqs. (1)-(3).

The joint is the bilinear oscillator of Eq. (1): stiffness ``k0`` (frequency ``f0``)
while floating inside the clearance ``|w| <= eps`` and ``k1`` (frequency ``f1``) in
contact. Its period depends on the overshoot ``a = w_peak - eps`` (docs/theory.md §R1: with
that reading Eq. 2 is exact).
"""

from __future__ import annotations

import math

import numpy as np

from jointnet._validate import nonneg, positive
from jointnet.laws.energy import _out

__all__ = ["transition_frequency", "transition_frequency_scalar", "bilinear_period"]


def transition_frequency(
    f0: object, f1: object, clearance: object, amplitude: object, speed_ratio: object = 1.0
) -> np.ndarray | float:
    r"""Free-vibration frequency of the bilinear joint oscillator, Eq. (2) and Eq. (3).

    .. math::

        f = \frac{\pi}{2}\, f_1 \Big/ \left[\cos^{-1} G
            + \gamma \tan^{-1}\!\left(\frac{\gamma G}{\sin \cos^{-1} G}\right)\right],
        \qquad \gamma = \frac{f_1}{f_0},\quad
        G = \frac{\varepsilon/a}{\varepsilon/a + \gamma^2}

    and, for a joint with no stiffness while floating (``f0 = 0``), Eq. (3)

    .. math:: f\big|_{f_0=0} = f_1 \big/ \left[1 + (2/\pi)(\varepsilon/a)\right]

    Evaluated as the quarter period: the contact arc ``atan2(y, c) / omega1`` plus the
    floating time ``atan2(eps omega0, v) / omega0`` with ``c = eps (f0/f1)^2``,
    ``y = sqrt(a (a + 2c))``, ``v = omega1 y`` the speed at contact. This is Eq. (2)
    rewritten without the ``1/f0`` and the ill-conditioned ``acos`` near ``G = 1``,
    and it tends to Eq. (3) continuously as ``f0 -> 0`` (``eps / v`` floating time).

    ``speed_ratio`` ``c`` (jointnet's extension, docs/theory.md §1, *The crossing
    speed*): the floating arc starts at ``c v`` instead of ``v``, the floating time is
    ``atan2(eps omega0, c v) / omega0`` (``eps / (c v)`` for ``f0 = 0``), the contact
    arc is unchanged. ``c = 1`` is Eq. (2) itself; a structure whose floating mode is
    not its contact mode crosses its clearance at the contact mode's projected speed
    ``c = psi^T M phi / psi^T M psi`` (:mod:`jointnet.decay.inputs`).

    Parameters
    ----------
    f0 : float or array_like
        Noncontact frequency (Hz), >= 0; zeros allowed (a floating mechanism).
    f1 : float or array_like
        Contact frequency (Hz), > 0. Normally ``f1 >= f0`` (contact stiffens the joint);
        ``f1 < f0`` is accepted and solved by the same exact arcs.
    clearance : float or array_like
        Half clearance ``eps`` (m, or rad for a rotation), >= 0.
    amplitude : float or array_like
        Overshoot beyond the clearance ``a = w_peak - eps`` (same unit as
        ``clearance``), >= 0.
    speed_ratio : float or array_like
        ``c`` (-), > 0: the speed at which the floating arc starts over the contact
        arc's speed at the contact point; 1 (the default) is Eq. (2). All five
        arguments broadcast together.

    Returns
    -------
    float or ndarray
        Frequency ``f`` (Hz), the broadcast shape. ``f0`` where ``a = 0`` (no contact),
        ``f1`` where ``f0 == f1`` (one oscillator: ``speed_ratio`` does not apply) or
        the clearance is 0.

    Examples
    --------
    >>> round(transition_frequency(0.0, 20.0, 1e-3, 1e-3), 6)
    12.220309
    >>> round(transition_frequency(0.0, 20.0, 1e-3, 1e-3, speed_ratio=0.5), 6)  # f1 / (1 + 4/pi)
    8.798017
    """
    f0a = nonneg(f0, "f0")
    f1a = positive(f1, "f1")
    eps = nonneg(clearance, "clearance")
    a = nonneg(amplitude, "amplitude")
    sr = positive(speed_ratio, "speed_ratio")
    f0a, f1a, eps, a, sr = np.broadcast_arrays(f0a, f1a, eps, a, sr)

    w0 = 2.0 * np.pi * f0a
    w1 = 2.0 * np.pi * f1a
    c = eps * (f0a / f1a) ** 2
    y = np.sqrt(a * (a + 2.0 * c))
    v = w1 * y * sr
    with np.errstate(divide="ignore", invalid="ignore"):
        t_contact = np.arctan2(y, c) / w1
        floating = w0 > 0
        t_float = np.where(
            floating,
            np.arctan2(eps * w0, v) / np.where(floating, w0, 1.0),
            np.where(eps > 0, eps / v, 0.0),
        )
        f = 1.0 / (4.0 * (t_contact + t_float))
    f = np.where(a == 0, f0a, f)
    # no clearance (eps = 0), or no change of stiffness: the linear spring of f1 (without
    # this, an overshoot whose square underflows gives 0/0 in the contact time)
    f = np.where((f0a == f1a) | (eps == 0), f1a, f)
    return _out(f)


def bilinear_period(
    f0: object, f1: object, clearance: object, amplitude: object
) -> np.ndarray | float:
    r"""Period of the bilinear joint oscillator, ``1 / f`` of Eq. (2).

    .. math:: T = 1 / f

    Parameters
    ----------
    f0, f1, clearance, amplitude : float or array_like
        As in :func:`transition_frequency` (Hz, Hz, m, m).

    Returns
    -------
    float or ndarray
        Period (s); ``inf`` where ``f0 = 0`` and ``a = 0``.

    Examples
    --------
    >>> round(bilinear_period(10.0, 10.0, 1e-3, 5e-3), 12)
    0.1
    """
    f = np.asarray(transition_frequency(f0, f1, clearance, amplitude), dtype=float)
    with np.errstate(divide="ignore"):
        return _out(1.0 / f)


def transition_frequency_scalar(
    f0: float, f1: float, eps: float, a: float, speed_ratio: float = 1.0
) -> float:
    """Plain-float kernel of :func:`transition_frequency` (Eq. 2) for the cycle loop.

    No checks: the caller passes finite floats that :func:`transition_frequency` would
    accept (the single-joint stepper does, once before its loop); the same value to
    rounding (tested).
    """
    if a == 0.0:
        return f0
    if f0 == f1:
        return f1
    w1 = 2.0 * math.pi * f1
    c = eps * (f0 / f1) ** 2
    y = math.sqrt(a * (a + 2.0 * c))
    t_contact = math.atan2(y, c) / w1
    if f0 > 0.0:
        w0 = 2.0 * math.pi * f0
        t_float = math.atan2(eps * w0, speed_ratio * w1 * y) / w0
    else:
        t_float = eps / (speed_ratio * w1 * y)
    return 1.0 / (4.0 * (t_contact + t_float))
