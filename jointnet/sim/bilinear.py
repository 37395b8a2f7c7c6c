"""Time-domain reference for the bilinear joint oscillator of Eq. (1).

The paper's single-joint model is a mass on a symmetric bilinear spring: stiffness
``k0`` while the joint floats inside its clearance ``|w| <= eps`` and ``k1`` once it is
in contact. This module integrates that equation of motion directly, knowing nothing of
the closed-form frequency of Eq. (2): it is the reference the law is checked against.

Two integrators are given:

- :func:`simulate_bilinear` -- piecewise exact: ``solve_ivp`` (DOP853, tight
  tolerances) on each smooth piece, with the switches ``|w| = eps`` and the zero
  crossings located as events, so no step straddles a change of stiffness.
- :func:`simulate_bilinear_rk4` -- classical fixed-step fourth-order Runge-Kutta, as the
  paper integrated its models.

Structural damping is viscous, ``c = 2 zeta m omega1`` with the damping ratio ``zeta``
referred to the *contact* frequency ``f1`` (``f0`` may be zero). A logarithmic decrement
``delta_sl = ln(a_n / a_{n+1})`` of the locked system converts with
:func:`damping_ratio_from_log_decrement`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.sim._ivp import dop853_piece

__all__ = [
    "BilinearHistory",
    "BilinearOscillator",
    "damping_ratio_from_log_decrement",
    "simulate_bilinear",
    "simulate_bilinear_rk4",
]


def damping_ratio_from_log_decrement(delta_sl: float) -> float:
    """Viscous damping ratio whose free decay has logarithmic decrement ``delta_sl``.

    .. math::

        \\zeta = \\frac{\\delta}{\\sqrt{4\\pi^2 + \\delta^2}},
        \\qquad \\delta = \\ln(a_n / a_{n+1})

    ``delta_sl`` here is the exact decrement ``ln(a0/a1)``, not the paper's
    ``1 - a1/a0`` of Eq. (36).

    Parameters
    ----------
    delta_sl : float
        Logarithmic decrement per cycle (-), >= 0.

    Returns
    -------
    float
        Damping ratio (-).

    Examples
    --------
    >>> round(damping_ratio_from_log_decrement(0.01), 8)
    0.00159155
    """
    if not delta_sl >= 0.0:
        raise InputError("must be >= 0", item="delta_sl")
    return float(delta_sl / math.sqrt(4.0 * math.pi**2 + delta_sl**2))


@dataclass(frozen=True)
class BilinearOscillator:
    """The bilinear oscillator of Eq. (1), symmetric in ``w``.

    .. math::

        m\\ddot w + c\\dot w + k_0 w = 0 \\quad (|w| \\le \\varepsilon), \\qquad
        m\\ddot w + c\\dot w + k_1 w = \\pm (k_1 - k_0)\\varepsilon \\quad (w \\gtrless
        \\pm\\varepsilon)

    Attributes
    ----------
    f0 : float
        Noncontact frequency (Hz), >= 0; 0 is free flight inside the clearance.
    f1 : float
        Contact frequency (Hz), > 0.
    eps : float
        Half clearance (m), >= 0.
    mass : float
        Mass (kg); the motion does not depend on it, only the stiffnesses do.
    damping_ratio : float
        Viscous damping ratio referred to ``f1`` (-): ``c = 2 zeta m (2 pi f1)``.
    """

    f0: float
    f1: float
    eps: float
    mass: float = 1.0
    damping_ratio: float = 0.0

    def __post_init__(self) -> None:
        if not (self.f0 >= 0.0 and math.isfinite(self.f0)):
            raise InputError("must be finite and >= 0", item="f0")
        if not (self.f1 > 0.0 and math.isfinite(self.f1)):
            raise InputError("must be finite and > 0", item="f1")
        if not (self.eps >= 0.0 and math.isfinite(self.eps)):
            raise InputError("must be finite and >= 0", item="eps")
        if not self.mass > 0.0:
            raise InputError("must be > 0", item="mass")
        if not self.damping_ratio >= 0.0:
            raise InputError("must be >= 0", item="damping_ratio")

    @property
    def k0(self) -> float:
        """Noncontact stiffness (N/m)."""
        return self.mass * (2.0 * math.pi * self.f0) ** 2

    @property
    def k1(self) -> float:
        """Contact stiffness (N/m)."""
        return self.mass * (2.0 * math.pi * self.f1) ** 2

    @property
    def c(self) -> float:
        """Viscous damping coefficient (N s/m)."""
        return 2.0 * self.damping_ratio * self.mass * 2.0 * math.pi * self.f1

    def force(self, w: float | np.ndarray) -> float | np.ndarray:
        """Restoring force of the spring (N) at displacement ``w`` (m), any shape."""
        w = np.asarray(w, dtype=float)
        inside = self.k0 * w
        outside = self.k1 * w - np.sign(w) * (self.k1 - self.k0) * self.eps
        out = np.where(np.abs(w) <= self.eps, inside, outside)
        return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class BilinearHistory:
    """A sampled free response of the bilinear oscillator.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times (s), increasing, starting at 0.
    w : ndarray, shape (n,)
        Displacement (m).
    v : ndarray, shape (n,)
        Velocity (m/s).
    switch_times : ndarray, shape (k,)
        Times (s) at which ``|w|`` crosses ``eps`` (contact made or lost).
    zero_times : ndarray, shape (j,)
        Times (s) at which ``w`` crosses 0. Located as events by
        :func:`simulate_bilinear`; interpolated between steps by
        :func:`simulate_bilinear_rk4`.
    method : str
        ``"event"`` or ``"rk4"``.
    """

    t: np.ndarray
    w: np.ndarray
    v: np.ndarray
    switch_times: np.ndarray
    zero_times: np.ndarray
    method: str


def _check_run(osc: BilinearOscillator, t_end: float, n_out: int) -> None:
    if not isinstance(osc, BilinearOscillator):
        raise InputError("must be a BilinearOscillator", item="osc")
    if not (t_end > 0.0 and math.isfinite(t_end)):
        raise InputError("must be finite and > 0", item="t_end")
    if n_out < 2:
        raise InputError("must be >= 2", item="n_out")


def simulate_bilinear(
    osc: BilinearOscillator,
    w0: float,
    t_end: float,
    *,
    v0: float = 0.0,
    n_out: int = 2001,
    rtol: float = 1e-12,
) -> BilinearHistory:
    """Integrate Eq. (1) piecewise exactly, locating every stiffness switch.

    .. math::

        m\\ddot w + c\\dot w + F(w) = 0, \\quad
        F(w) = k_0 w \\ (|w| \\le \\varepsilon), \\
        k_1 w - \\mathrm{sgn}(w)(k_1 - k_0)\\varepsilon \\ (|w| > \\varepsilon)

    Each piece between switches is smooth and integrated with DOP853 at ``rtol``;
    the switches ``|w| = eps`` are terminal events, so the integrator restarts on the
    other side of each kink. Zero crossings are located as non-terminal events.

    Parameters
    ----------
    osc : BilinearOscillator
        The oscillator.
    w0 : float
        Initial displacement (m); a release from rest at ``w0 = eps + a`` starts a free
        decay with overshoot ``a``.
    t_end : float
        End time (s).
    v0 : float, optional
        Initial velocity (m/s).
    n_out : int, optional
        Number of uniformly spaced output samples on ``[0, t_end]``.
    rtol : float, optional
        Relative tolerance of each smooth piece.

    Returns
    -------
    BilinearHistory

    Notes
    -----
    Cost: a few hundred right-hand-side evaluations per smooth piece, two to four
    pieces per cycle.

    Examples
    --------
    >>> osc = BilinearOscillator(f0=0.0, f1=10.0, eps=1e-3)
    >>> h = simulate_bilinear(osc, w0=2e-3, t_end=0.3)
    >>> up = h.zero_times[1::2]  # released at +w0: down-crossings come first
    >>> round(float(1.0 / (up[1] - up[0])), 6)
    6.110155
    """
    _check_run(osc, t_end, n_out)
    m, k0, k1, c, eps = osc.mass, osc.k0, osc.k1, osc.c, osc.eps
    scale = max(abs(w0), eps, abs(v0) / (2.0 * math.pi * osc.f1), 1e-300)
    atol = [rtol * scale, rtol * scale * 2.0 * math.pi * osc.f1]

    def rhs_inside(_t: float, y: np.ndarray) -> list[float]:
        return [y[1], -(k0 * y[0] + c * y[1]) / m]

    def make_rhs_outside(side: float):
        def rhs(_t: float, y: np.ndarray) -> list[float]:
            return [y[1], -(k1 * y[0] - side * (k1 - k0) * eps + c * y[1]) / m]

        return rhs

    def ev_zero(_t: float, y: np.ndarray) -> float:
        return y[0]

    # Signed boundary events, one per side: an unsigned |w| - eps would be 0 at the
    # start of every piece and a first step across the whole region would "find" it
    # there again.
    def make_ev_boundary(side: float, direction: float):
        def ev(_t: float, y: np.ndarray) -> float:
            return side * y[0] - eps

        ev.terminal = True  # type: ignore[attr-defined]
        ev.direction = direction  # type: ignore[attr-defined]
        return ev

    leave = [make_ev_boundary(1.0, 1.0), make_ev_boundary(-1.0, 1.0)]
    first_step = 1e-7 / osc.f1

    t_out = np.linspace(0.0, t_end, n_out)
    w_out = np.empty(n_out)
    v_out = np.empty(n_out)
    switches: list[float] = []
    zeros: list[float] = []
    t, y = 0.0, np.array([float(w0), float(v0)])
    # A piece's region is fixed at its start; on the boundary the velocity decides.
    while t < t_end:
        w, v = y
        if abs(w) < eps or (abs(w) == eps and np.sign(w) * v <= 0.0 and eps > 0.0):
            side = 0.0
        else:
            side = 1.0 if (w > 0.0 or (w == 0.0 and v > 0.0)) else -1.0
        if side == 0.0:
            fun, events = rhs_inside, [*leave, ev_zero]
        else:
            fun, events = make_rhs_outside(side), [make_ev_boundary(side, -1.0), ev_zero]
        sol = dop853_piece(
            fun, t, t_end, y, rtol=rtol, atol=atol, events=events, first_step=first_step
        )
        t_stop = float(sol.t[-1])
        sel = (t_out >= t) & (t_out <= t_stop)
        if np.any(sel):
            yy = sol.sol(t_out[sel])
            w_out[sel], v_out[sel] = yy[0], yy[1]
        zeros.extend(float(tz) for tz in sol.t_events[-1] if tz > t)
        hit = [k for k in range(len(events) - 1) if sol.t_events[k].size]
        if sol.status == 1 and hit:
            switches.append(t_stop)
            y = np.array(sol.y_events[hit[0]][-1], dtype=float)
            # Put the state exactly on the boundary so the next piece starts cleanly.
            y[0] = math.copysign(eps, y[0]) if eps > 0.0 else 0.0
            if t_stop <= t:  # pragma: no cover - guards a zero-length piece
                raise RuntimeError("event-driven integration made no progress")
            t = t_stop
        else:
            break
    zt = np.unique(np.round(np.asarray(zeros), 15))
    return BilinearHistory(
        t=frozen_array(t_out),
        w=frozen_array(w_out),
        v=frozen_array(v_out),
        switch_times=frozen_array(switches),
        zero_times=frozen_array(zt),
        method="event",
    )


def simulate_bilinear_rk4(
    osc: BilinearOscillator,
    w0: float,
    t_end: float,
    dt: float,
    *,
    v0: float = 0.0,
) -> BilinearHistory:
    """Integrate Eq. (1) with classical fixed-step RK4, as the paper did.

    .. math::

        y_{n+1} = y_n + \\tfrac{\\Delta t}{6}(k_1 + 2k_2 + 2k_3 + k_4)

    The force is continuous but its slope jumps at ``|w| = eps``; a step that straddles
    a switch loses one order of accuracy locally, so the global error is between
    ``O(dt^3)`` and ``O(dt^4)``. Switch and zero times are interpolated linearly
    between steps.

    Parameters
    ----------
    osc : BilinearOscillator
        The oscillator.
    w0 : float
        Initial displacement (m).
    t_end : float
        End time (s).
    dt : float
        Time step (s); every step is stored.
    v0 : float, optional
        Initial velocity (m/s).

    Returns
    -------
    BilinearHistory

    Examples
    --------
    >>> osc = BilinearOscillator(f0=5.0, f1=10.0, eps=1e-3)
    >>> h = simulate_bilinear_rk4(osc, 3e-3, 0.5, dt=1e-4)
    >>> round(float(h.w[0]), 6)
    0.003
    """
    _check_run(osc, t_end, 2)
    if not (dt > 0.0 and dt < t_end):
        raise InputError("must be > 0 and < t_end", item="dt")
    m, k0, k1, c, eps = osc.mass, osc.k0, osc.k1, osc.c, osc.eps
    dk_eps = (k1 - k0) * eps

    def acc(w: float, v: float) -> float:
        if w > eps:
            f = k1 * w - dk_eps
        elif w < -eps:
            f = k1 * w + dk_eps
        else:
            f = k0 * w
        return -(f + c * v) / m

    n = int(math.ceil(t_end / dt))
    t = np.arange(n + 1) * dt
    w = np.empty(n + 1)
    v = np.empty(n + 1)
    wi, vi = float(w0), float(v0)
    w[0], v[0] = wi, vi
    h = dt
    for i in range(n):
        a1 = acc(wi, vi)
        w2, v2 = wi + 0.5 * h * vi, vi + 0.5 * h * a1
        a2 = acc(w2, v2)
        w3, v3 = wi + 0.5 * h * v2, vi + 0.5 * h * a2
        a3 = acc(w3, v3)
        w4, v4 = wi + h * v3, vi + h * a3
        a4 = acc(w4, v4)
        wi = wi + h / 6.0 * (vi + 2.0 * v2 + 2.0 * v3 + v4)
        vi = vi + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        w[i + 1], v[i + 1] = wi, vi
    return BilinearHistory(
        t=frozen_array(t),
        w=frozen_array(w),
        v=frozen_array(v),
        switch_times=frozen_array(_crossings(t, np.abs(w) - eps)),
        zero_times=frozen_array(_crossings(t, w)),
        method="rk4",
    )


def _crossings(t: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Times where the sampled ``g`` changes sign, by linear interpolation."""
    s = np.signbit(g)
    i = np.nonzero(s[1:] != s[:-1])[0]
    g0, g1 = g[i], g[i + 1]
    return t[i] + (t[i + 1] - t[i]) * g0 / (g0 - g1)
