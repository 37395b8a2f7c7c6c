"""Envelope, frequency and decrement extraction from a sampled displacement history.

Pure functions on arrays, used on the time-domain references (:mod:`jointnet.sim`) and on
measured data alike: peaks refined by parabolic interpolation, the peak envelope, the
cycle-by-cycle frequency, the logarithmic decrement per cycle (exact and the paper's
Eq. 36 form) and the straight-line envelope fit of Eq. (27) that measures the
decrement gradient ``C``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = [
    "Peaks",
    "LinearEnvelopeFit",
    "find_peaks",
    "zero_crossings",
    "cycle_frequency",
    "log_decrement",
    "fit_linear_envelope",
]


@dataclass(frozen=True)
class Peaks:
    """Peaks of a sampled signal.

    Attributes
    ----------
    t : ndarray, shape (k,)
        Peak times (s).
    value : ndarray, shape (k,)
        Peak values (the signal's unit, m for a displacement); for ``kind="min"`` the
        (negative) minima themselves.
    index : ndarray of int, shape (k,)
        Index of the sample nearest each peak.
    """

    t: np.ndarray
    value: np.ndarray
    index: np.ndarray


@dataclass(frozen=True)
class LinearEnvelopeFit:
    """Least-squares straight line through envelope points, Eq. (27): ``a = a0 - C t``.

    Attributes
    ----------
    slope_c : float
        Decrement gradient ``C`` (m/s): minus the slope, positive for a decay.
    intercept : float
        ``a0`` (m), the line's value at ``t = 0``.
    r2 : float
        Coefficient of determination of the line (-); 1 for exactly linear points.
    n : int
        Number of points fitted.
    """

    slope_c: float
    intercept: float
    r2: float
    n: int


def _as_series(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or t.shape != x.shape:
        raise InputError("t and x must be 1-D arrays of the same length", item="t")
    if t.size >= 2 and not np.all(np.diff(t) > 0.0):
        raise InputError("must be strictly increasing", item="t")
    return t, x


def find_peaks(t: np.ndarray, x: np.ndarray, *, kind: str = "max") -> Peaks:
    """Interior peaks of ``x(t)``, refined by a parabola through three samples.

    .. math::

        x \\approx x_i + b\\,s + c\\,s^2,\\ s = t - t_i, \\qquad
        t^* = t_i - \\frac{b}{2c}, \\quad x^* = x_i - \\frac{b^2}{4c}

    The parabola's error is ``O(h^3)`` in the peak value for sample spacing ``h``
    (``O(h^2)`` in its time), far below linear interpolation's ``O(h^2)``.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times (s), strictly increasing (need not be uniform).
    x : ndarray, shape (n,)
        Signal (e.g. displacement, m).
    kind : {"max", "min"}
        Local maxima with ``x > 0`` or local minima with ``x < 0``: the positive or
        negative peaks of an oscillation about zero.

    Returns
    -------
    Peaks

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 101)
    >>> p = find_peaks(t, np.cos(2 * np.pi * 3.0 * t - 0.1))
    >>> round(float(p.t[0]), 4), round(float(p.value[0]), 4)  # exact: 0.1 / (6 pi), 1
    (0.0053, 1.0)
    """
    t, x = _as_series(t, x)
    if kind not in ("max", "min"):
        raise InputError('must be "max" or "min"', item="kind")
    sgn = 1.0 if kind == "max" else -1.0
    y = sgn * x
    if y.size < 3:
        return Peaks(frozen_array([]), frozen_array([]), frozen_array([], dtype=int))
    mid = y[1:-1]
    i = np.nonzero((mid > y[:-2]) & (mid >= y[2:]) & (mid > 0.0))[0] + 1
    d1 = t[i - 1] - t[i]
    d2 = t[i + 1] - t[i]
    y0, y1, y2 = y[i - 1] - y[i], y[i], y[i + 1] - y[i]
    det = d1 * d2 * (d2 - d1)
    b = (y0 * d2**2 - y2 * d1**2) / det
    c = (y2 * d1 - y0 * d2) / det
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(c < 0.0, -b / (2.0 * c), 0.0)
    s = np.clip(s, d1, d2)
    tp = t[i] + s
    vp = y1 + b * s + c * s**2
    return Peaks(frozen_array(tp), frozen_array(sgn * vp), frozen_array(i, dtype=int))


def zero_crossings(
    t: np.ndarray,
    x: np.ndarray,
    v: np.ndarray | None = None,
    *,
    direction: str = "up",
) -> np.ndarray:
    """Times at which ``x(t)`` crosses zero, interpolated between samples.

    With the velocity ``v`` the crossing is the root of the cubic Hermite interpolant

    .. math::

        x(s) = h_{00}(s) x_i + h_{10}(s) \\Delta t\\, v_i + h_{01}(s) x_{i+1}
        + h_{11}(s) \\Delta t\\, v_{i+1}

    (error ``O(dt^4)``); without it, linear interpolation (error ``O(dt^2)``).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times (s), strictly increasing.
    x : ndarray, shape (n,)
        Signal (m).
    v : ndarray, shape (n,), optional
        Its time derivative (m/s).
    direction : {"up", "down", "both"}
        Which crossings.

    Returns
    -------
    ndarray, shape (k,)
        Crossing times (s), increasing.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 41)
    >>> w = 2 * np.pi * 2.0
    >>> z = zero_crossings(t, np.sin(w * t - 0.3), w * np.cos(w * t - 0.3))
    >>> round(float(z[0]), 6), round(0.3 / w, 6)
    (0.023873, 0.023873)
    """
    t, x = _as_series(t, x)
    if direction not in ("up", "down", "both"):
        raise InputError('must be "up", "down" or "both"', item="direction")
    neg = x < 0.0
    up = neg[:-1] & ~neg[1:]
    down = ~neg[:-1] & neg[1:]
    sel = {"up": up, "down": down, "both": up | down}[direction]
    i = np.nonzero(sel)[0]
    x0, x1 = x[i], x[i + 1]
    dt = t[i + 1] - t[i]
    s = np.where(x0 != x1, x0 / (x0 - x1), 0.0)
    if v is not None:
        v = np.asarray(v, dtype=float)
        if v.shape != x.shape:
            raise InputError("must have the shape of x", item="v")
        m0, m1 = v[i] * dt, v[i + 1] * dt
        # Newton on the Hermite cubic from the linear estimate; clipped to the bracket.
        for _ in range(8):
            s2, s3 = s * s, s * s * s
            p = (
                (2 * s3 - 3 * s2 + 1) * x0
                + (s3 - 2 * s2 + s) * m0
                + (-2 * s3 + 3 * s2) * x1
                + (s3 - s2) * m1
            )
            dp = (
                (6 * s2 - 6 * s) * x0
                + (3 * s2 - 4 * s + 1) * m0
                + (-6 * s2 + 6 * s) * x1
                + (3 * s2 - 2 * s) * m1
            )
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.where(dp != 0.0, p / dp, 0.0)
            s = np.clip(s - step, 0.0, 1.0)
    return t[i] + s * dt


def cycle_frequency(
    t: np.ndarray,
    x: np.ndarray,
    v: np.ndarray | None = None,
    *,
    method: str = "zero",
) -> tuple[np.ndarray, np.ndarray]:
    """Per-cycle frequency from successive up-going zero crossings or positive peaks.

    .. math::

        f_i = 1 / (t_{i+1} - t_i)

    Parameters
    ----------
    t : ndarray, shape (n,)
        Sample times (s).
    x : ndarray, shape (n,)
        Displacement (m), oscillating about zero.
    v : ndarray, shape (n,), optional
        Velocity (m/s); sharpens the zero crossings (see :func:`zero_crossings`).
    method : {"zero", "peaks"}
        Up-going zero crossings (default: exact for a symmetric oscillator) or
        positive peaks.

    Returns
    -------
    t_mid : ndarray, shape (k,)
        Mid time of each cycle (s).
    freq_hz : ndarray, shape (k,)
        Frequency of each cycle (Hz).

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 201)
    >>> _, f = cycle_frequency(t, np.sin(2 * np.pi * 5.0 * t + 0.2))
    >>> round(float(f[0]), 3)
    5.0
    """
    if method == "zero":
        tc = zero_crossings(t, x, v, direction="up")
    elif method == "peaks":
        tc = find_peaks(t, x).t
    else:
        raise InputError('must be "zero" or "peaks"', item="method")
    tc = np.asarray(tc)
    return 0.5 * (tc[1:] + tc[:-1]), 1.0 / np.diff(tc)


def log_decrement(peaks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Logarithmic decrement per cycle from successive peak amplitudes, Eq. (36).

    .. math::

        \\delta_{exact} = \\ln(a_0/a_1), \\qquad \\delta_{paper} = 1 - a_1/a_0

    Parameters
    ----------
    peaks : ndarray, shape (k,)
        Successive amplitudes, one per cycle (m), > 0.

    Returns
    -------
    delta_exact, delta_paper : ndarray, shape (k - 1,)
        Decrement of each cycle (-).

    Examples
    --------
    >>> de, dp = log_decrement(np.array([1.0, 0.9, 0.81]))
    >>> round(float(de[0]), 6), round(float(dp[1]), 6)
    (0.105361, 0.1)
    """
    a = np.asarray(peaks, dtype=float)
    if a.ndim != 1 or np.any(a <= 0.0):
        raise InputError("must be a 1-D array of positive amplitudes", item="peaks")
    ratio = a[1:] / a[:-1]
    return -np.log(ratio), 1.0 - ratio


def fit_linear_envelope(t: np.ndarray, a: np.ndarray) -> LinearEnvelopeFit:
    """Least-squares line ``a = a0 - C t`` through envelope points, Eq. (27).

    .. math::

        a = -C t + a_0, \\qquad R^2 = 1 - \\frac{\\sum (a_i - \\hat a_i)^2}
        {\\sum (a_i - \\bar a)^2}

    Parameters
    ----------
    t : ndarray, shape (k,)
        Times of the envelope points (s), k >= 3.
    a : ndarray, shape (k,)
        Envelope values (m).

    Returns
    -------
    LinearEnvelopeFit

    Examples
    --------
    >>> fit = fit_linear_envelope(np.array([0.0, 0.1, 0.2]), np.array([0.02, 0.019, 0.018]))
    >>> round(fit.slope_c, 9), round(fit.r2, 9)
    (0.01, 1.0)
    """
    t, a = _as_series(t, a)
    if t.size < 3:
        raise InputError("needs at least 3 envelope points", item="a")
    tm, am = t.mean(), a.mean()
    stt = np.sum((t - tm) ** 2)
    slope = float(np.sum((t - tm) * (a - am)) / stt)
    intercept = float(am - slope * tm)
    resid = a - (intercept + slope * t)
    sst = float(np.sum((a - am) ** 2))
    r2 = 1.0 - float(np.sum(resid**2)) / sst if sst > 0.0 else 1.0
    return LinearEnvelopeFit(slope_c=-slope, intercept=intercept, r2=r2, n=int(t.size))
