"""Time-domain reference for the impact model of the paper's Figs. 8-9.

Two linear oscillators stand for the tips of two cantilevers that meet across a joint
clearance (the paper's configuration 2: a clamped-clamped beam with a pin joint at its
centre; each half is a cantilever). Tip ``i`` has mass ``m_i`` (kg) and noncontact
frequency ``f_i`` (Hz), so stiffness ``k_i = m_i (2 pi f_i)^2``. The relative
displacement ``g = x1 - x2`` is free inside ``|g| <= eps`` (``eps`` = half clearance, m);
at ``|g| = eps`` the tips collide with coefficient of restitution ``e`` (Eq. 26).

.. math::

    m_1 \\ddot x_1 + c_1 \\dot x_1 + k_1 x_1 = F, \\qquad
    m_2 \\ddot x_2 + c_2 \\dot x_2 + k_2 x_2 = -F

with ``F`` the contact force on tip 1. This module knows nothing of the decrement
gradient law (Eq. 28); it is the reference that law is calibrated against.

Two integrators:

- :func:`simulate_impact_events` -- adaptive ``solve_ivp`` (DOP853) between contacts,
  ``|g| = eps`` located as an event, an instantaneous impulse that conserves momentum
  and sets the relative velocity to ``-e`` times its approach value. Sustained contact
  is a *sticking* phase: the two tips move as one oscillator ``(m1 + m2, k1 + k2)``
  while the contact force is compressive, and separate at the event where it changes
  sign. A bouncing sequence whose remaining duration (geometric series of bounces
  under the current relative acceleration) is negligible is collapsed into sticking,
  which is what the infinite sequence converges to, instead of chattering forever.
- :func:`simulate_impact_rk4` -- fixed-step RK4 with a penalty contact, as the paper
  integrated its model (Fig. 10): a linear spring-dashpot on the penetration
  ``delta = |g| - eps``, the force clipped at zero so the contact never pulls. The
  spring makes the contact frequency ``stiffness_factor`` times the highest free
  frequency; the dashpot's damping ratio is solved so that a single impact of the
  clipped spring-dashpot rebounds with exactly ``e``
  (:func:`penalty_damping_ratio`).

Initial condition (configuration 2 in its fundamental mode): both tips displaced by the
same amount and released at rest, ``x1 = x2 = x0``; both halves move the same way and
only the frequency difference ``f1 != f2`` makes them meet.

Structural damping (optional) is viscous per tip, ``c_i = 2 zeta m_i omega_i``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq

from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.sim._ivp import dop853_piece

__all__ = [
    "TwoCantilever",
    "ImpactHistory",
    "simulate_impact_events",
    "simulate_impact_rk4",
    "penalty_damping_ratio",
    "clipped_dashpot_restitution",
]


@dataclass(frozen=True)
class TwoCantilever:
    """Two cantilever tips across a joint clearance.

    Attributes
    ----------
    m1, m2 : float
        Tip (impact) masses (kg), > 0.
    f1, f2 : float
        Noncontact natural frequencies of the two cantilevers (Hz), > 0.
    eps : float
        Half clearance: free travel of ``x1 - x2`` on either side of 0 (m), > 0.
    restitution : float
        Coefficient of restitution ``e`` of Eq. (26), 0 <= e < 1.
    damping_ratio : float
        Viscous structural damping ratio of each cantilever (-), >= 0.
    """

    m1: float
    m2: float
    f1: float
    f2: float
    eps: float
    restitution: float = 0.0
    damping_ratio: float = 0.0

    def __post_init__(self) -> None:
        for name in ("m1", "m2", "f1", "f2", "eps"):
            val = getattr(self, name)
            if not (math.isfinite(val) and val > 0.0):
                raise InputError("must be finite and > 0", item=name)
        if not 0.0 <= self.restitution < 1.0:
            raise InputError("must be in [0, 1)", item="restitution")
        if not self.damping_ratio >= 0.0:
            raise InputError("must be >= 0", item="damping_ratio")

    @property
    def k1(self) -> float:
        """Stiffness of cantilever 1 at its tip (N/m)."""
        return self.m1 * (2.0 * math.pi * self.f1) ** 2

    @property
    def k2(self) -> float:
        """Stiffness of cantilever 2 at its tip (N/m)."""
        return self.m2 * (2.0 * math.pi * self.f2) ** 2

    @property
    def c1(self) -> float:
        """Structural damping coefficient of cantilever 1 (N s/m)."""
        return 2.0 * self.damping_ratio * self.m1 * 2.0 * math.pi * self.f1

    @property
    def c2(self) -> float:
        """Structural damping coefficient of cantilever 2 (N s/m)."""
        return 2.0 * self.damping_ratio * self.m2 * 2.0 * math.pi * self.f2

    @property
    def reduced_mass(self) -> float:
        """``m1 m2 / (m1 + m2)`` (kg): the mass of the relative motion."""
        return self.m1 * self.m2 / (self.m1 + self.m2)


@dataclass(frozen=True)
class ImpactHistory:
    """A sampled free response of the two-cantilever impact model.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times (s), uniformly spaced from 0.
    x1, x2 : ndarray, shape (n,)
        Tip displacements (m).
    v1, v2 : ndarray, shape (n,)
        Tip velocities (m/s).
    impact_times : ndarray, shape (k,)
        Times (s) of the impacts (event model: the impulses; penalty model: the
        starts of contact).
    v_before, v_after : ndarray, shape (k, 2)
        Tip velocities ``(v1, v2)`` (m/s) just before and just after each impulse
        (event model); for the penalty model, at the last step before and the first step
        after each contact.
    stick_intervals : ndarray, shape (s, 2)
        Start and end times (s) of the sticking phases (event model only; empty for
        the penalty model, whose sustained contacts are contacts like any other).
    method : str
        ``"event"`` or ``"rk4-penalty"``.
    """

    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    impact_times: np.ndarray
    v_before: np.ndarray
    v_after: np.ndarray
    stick_intervals: np.ndarray
    method: str

    def mass_centre(self, system: TwoCantilever) -> np.ndarray:
        """Mass-weighted mean displacement ``(m1 x1 + m2 x2) / (m1 + m2)`` (m), shape (n,).

        Its velocity is continuous through an impact (momentum is conserved), so its
        peaks are clean: it is the displacement whose envelope measures ``C``.
        """
        m1, m2 = system.m1, system.m2
        return (m1 * self.x1 + m2 * self.x2) / (m1 + m2)


def _check(system: TwoCantilever, t_end: float) -> None:
    if not isinstance(system, TwoCantilever):
        raise InputError("must be a TwoCantilever", item="system")
    if not (math.isfinite(t_end) and t_end > 0.0):
        raise InputError("must be finite and > 0", item="t_end")


def _initial_state(system: TwoCantilever, x0: float, state0) -> np.ndarray:
    y = np.array([x0, 0.0, x0, 0.0] if state0 is None else state0, dtype=float)
    if y.shape != (4,) or not np.all(np.isfinite(y)):
        raise InputError("must be 4 finite numbers (x1, v1, x2, v2)", item="state0")
    if abs(y[0] - y[2]) > system.eps:
        raise InputError("the tips start in penetration: |x1 - x2| > eps", item="state0")
    return y


def simulate_impact_events(
    system: TwoCantilever,
    x0: float,
    t_end: float,
    *,
    state0: tuple[float, float, float, float] | None = None,
    dt_out: float | None = None,
    rtol: float = 1e-10,
    max_impacts: int = 1_000_000,
) -> ImpactHistory:
    """Event-driven integration with instantaneous impulses and sticking phases.

    At an impact (``|x1 - x2| = eps``, approaching) the velocities jump to

    .. math::

        v_1^+ = \\bar v - \\frac{m_2}{m_1 + m_2} e\\,u, \\qquad
        v_2^+ = \\bar v + \\frac{m_1}{m_1 + m_2} e\\,u, \\qquad
        \\bar v = \\frac{m_1 v_1 + m_2 v_2}{m_1 + m_2}

    with ``u = v1 - v2`` before the impact: momentum is conserved and the relative
    velocity becomes ``-e u`` (Eq. 26), so the kinetic energy of the relative motion
    drops by ``(1 - e^2) mu u^2 / 2``, ``mu = m1 m2 / (m1 + m2)``.

    If, after an impulse, the relative velocity is zero (``e = 0``) or the rest of the
    bouncing sequence would last less than ``1e-9`` of a period, and the free relative
    acceleration pushes the tips together, they stick: one oscillator of mass
    ``m1 + m2``. The contact force on tip 1 is then ``-mu (a1 - a2)`` with ``a_i`` the
    free accelerations; the tips separate at the event where it stops being compressive.

    Parameters
    ----------
    system : TwoCantilever
        Masses, frequencies, clearance, restitution, damping.
    x0 : float
        Initial displacement of both tips (m), released at rest; ignored if ``state0``
        is given.
    t_end : float
        End time (s).
    state0 : tuple of 4 floats, optional
        Initial ``(x1, v1, x2, v2)`` (m, m/s, m, m/s) instead of the default release.
    dt_out : float, optional
        Output sample spacing (s); default ``1 / (64 max(f1, f2))``.
    rtol : float, optional
        Relative tolerance of DOP853 on each smooth piece.
    max_impacts : int, optional
        Safety stop on the number of impacts.

    Returns
    -------
    ImpactHistory

    Notes
    -----
    Events are found from sign changes between solver steps; a grazing contact that
    enters and leaves within one step is caught by scanning, on 16 points of the dense
    output, every step in which the relative velocity changes sign.

    Cost: one ``solve_ivp`` call per free flight or sticking phase; with ``e = 0`` about
    four per cycle while the tips still impact.

    Examples
    --------
    >>> s = TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3)
    >>> h = simulate_impact_events(s, x0=0.02, t_end=0.5)
    >>> bool(h.impact_times.size > 0 and h.impact_times[0] < 0.05)
    True
    """
    _check(system, t_end)
    y = _initial_state(system, x0, state0)
    m1, m2, k1, k2, c1, c2 = system.m1, system.m2, system.k1, system.k2, system.c1, system.c2
    eps, e = system.eps, system.restitution
    mt = m1 + m2
    f_max = max(system.f1, system.f2)
    omega_max = 2.0 * math.pi * f_max
    if dt_out is None:
        dt_out = 1.0 / (64.0 * f_max)
    x_scale = max(abs(y[0]), abs(y[2]), eps)
    atol = np.array([x_scale, x_scale * omega_max, x_scale, x_scale * omega_max]) * rtol
    # A bounce sequence shorter than t_chatter is collapsed into sticking; first_step
    # must be far below it so that no flight is stepped over whole.
    t_chatter = 1e-4 / f_max
    first_step = 1e-9 / f_max
    missed = None

    def free_acc(y: np.ndarray) -> tuple[float, float]:
        return (-k1 * y[0] - c1 * y[1]) / m1, (-k2 * y[2] - c2 * y[3]) / m2

    def rhs_free(_t: float, y: np.ndarray) -> list[float]:
        a1, a2 = free_acc(y)
        return [y[1], a1, y[3], a2]

    def rhs_stick(_t: float, y: np.ndarray) -> list[float]:
        a = -(k1 * y[0] + c1 * y[1] + k2 * y[2] + c2 * y[3]) / mt
        return [y[1], a, y[3], a]

    def make_contact_event(side: float, slack: float = 0.0):
        def ev(_t: float, y: np.ndarray) -> float:
            return side * (y[0] - y[2]) - eps - slack

        ev.terminal = True  # type: ignore[attr-defined]
        ev.direction = 1.0  # type: ignore[attr-defined]
        return ev

    def make_separation_event(side: float):
        def ev(_t: float, y: np.ndarray) -> float:
            a1, a2 = free_acc(y)
            return side * (a1 - a2)

        ev.terminal = True  # type: ignore[attr-defined]
        ev.direction = -1.0  # type: ignore[attr-defined]
        return ev

    contact_events = [make_contact_event(1.0), make_contact_event(-1.0)]
    # A flight starts on the contact surface it just left (after a rebound or a
    # separation), where the event function is 0: a first step that returns into
    # contact would "find" the event at the start again, and after a separation the
    # gap opens only as -t^3, so round-off can put the state a hair inside. A slack of
    # 1e-9 eps on that side for that one flight removes both.
    slack = 1e-9 * eps
    after_contact = {
        1.0: [make_contact_event(1.0, slack), make_contact_event(-1.0)],
        -1.0: [make_contact_event(1.0), make_contact_event(-1.0, slack)],
    }
    last_side = 0.0
    t_out = np.arange(0.0, t_end + 0.5 * dt_out, dt_out)
    t_out = t_out[t_out <= t_end]
    out = np.empty((4, t_out.size))
    impacts: list[float] = []
    vb: list[tuple[float, float]] = []
    va: list[tuple[float, float]] = []
    sticks: list[tuple[float, float]] = []
    t = 0.0
    stuck = 0.0  # 0: free; +1 / -1: stuck at x1 - x2 = +eps / -eps

    while t < t_end:
        if stuck:
            fun, events = rhs_stick, [make_separation_event(stuck)]
        else:
            fun = rhs_free
            events = after_contact[last_side] if last_side else contact_events
        sol = dop853_piece(
            fun, t, t_end, y, rtol=rtol, atol=atol, events=events, first_step=first_step
        )
        t_stop = float(sol.t[-1])
        hit = [k for k, te in enumerate(sol.t_events) if te.size]
        if not stuck:
            missed = _grazing_contact(sol, t, t_stop, eps)
            if missed is not None:
                t_stop, side_missed = missed
                hit = [0 if side_missed > 0 else 1]
        sel = (t_out >= t) & (t_out <= t_stop)
        if np.any(sel):
            out[:, sel] = sol.sol(t_out[sel])
        if not hit or (sol.status != 1 and t_stop >= t_end):
            t = t_stop
            break
        y = np.array(sol.sol(t_stop) if stuck or missed else sol.y_events[hit[0]][-1], dtype=float)
        if stuck:
            sticks.append((t, t_stop))
            last_side, stuck = stuck, 0.0
        else:
            side = 1.0 if hit[0] == 0 else -1.0
            last_side = side
            y[0] = y[2] + side * eps  # on the contact surface exactly
            u = y[1] - y[3]
            vbar = (m1 * y[1] + m2 * y[3]) / mt
            vb.append((y[1], y[3]))
            y[1] = vbar - m2 / mt * e * u
            y[3] = vbar + m1 / mt * e * u
            va.append((y[1], y[3]))
            impacts.append(t_stop)
            a1, a2 = free_acc(y)
            push = side * (a1 - a2)  # > 0: the free motion presses the tips together
            rebound = abs(e * u)
            if push > 0.0 and (rebound == 0.0 or 2.0 * rebound / (push * (1.0 - e)) < t_chatter):
                # The bounces converge to sticking; collapse them (relative KE -> 0).
                y[1] = y[3] = vbar
                stuck = side
            if len(impacts) >= max_impacts:
                raise RuntimeError(f"more than {max_impacts} impacts before t_end")
        t = t_stop
    return _impact_history(t_out, out, impacts, vb, va, np.reshape(sticks, (-1, 2)), "event")


def _impact_history(
    t: np.ndarray,
    out: np.ndarray,
    impacts: list[float],
    vb: list[tuple[float, float]],
    va: list[tuple[float, float]],
    sticks: np.ndarray,
    method: str,
) -> ImpactHistory:
    """Freeze a run into an :class:`ImpactHistory`; ``out`` rows are x1, v1, x2, v2."""
    return ImpactHistory(
        t=frozen_array(t),
        x1=frozen_array(out[0]),
        v1=frozen_array(out[1]),
        x2=frozen_array(out[2]),
        v2=frozen_array(out[3]),
        impact_times=frozen_array(impacts),
        v_before=frozen_array(np.reshape(vb, (-1, 2))),
        v_after=frozen_array(np.reshape(va, (-1, 2))),
        stick_intervals=frozen_array(sticks),
        method=method,
    )


def _grazing_contact(sol, t0: float, t1: float, eps: float):
    """First contact inside a free flight that the step-end event check missed.

    A graze enters and leaves contact within one solver step, so both step ends are
    inside; the gap then has an extremum in that step (the relative velocity changes
    sign), and only such steps are scanned, on 16 points of the dense output.
    """
    ts, ys = sol.t, sol.y
    gd = ys[1] - ys[3]
    steps = np.nonzero(np.signbit(gd[1:]) != np.signbit(gd[:-1]))[0]
    for j in steps:
        grid = np.linspace(ts[j], ts[j + 1], 17)
        yy = sol.sol(grid)
        g = yy[0] - yy[2]
        k = np.nonzero((np.abs(g[1:]) > eps) & (np.abs(g[:-1]) < eps))[0]
        if k.size == 0:
            continue
        i = int(k[0])
        if grid[i + 1] >= t1 and sol.status == 1:
            return None  # that is the located event itself
        side = 1.0 if g[i + 1] > 0 else -1.0

        def gap(tt: float, side: float = side) -> float:
            z = sol.sol(tt)
            return side * (z[0] - z[2]) - eps

        return float(brentq(gap, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15)), side
    return None


@lru_cache(maxsize=64)
def clipped_dashpot_restitution(zeta: float) -> float:
    """Coefficient of restitution of one impact on a clipped linear spring-dashpot.

    The penetration obeys ``delta'' + 2 zeta w delta' + w^2 delta = 0`` from
    ``delta = 0, delta' = u``; the contact ends when the force ``k delta + c delta'``
    first returns to 0 (the clipped contact never pulls), and

    .. math::

        e = -\\dot\\delta(t^*) / \\dot\\delta(0), \\qquad
        \\omega^2 \\delta(t^*) + 2\\zeta\\omega\\dot\\delta(t^*) = 0

    Parameters
    ----------
    zeta : float
        Damping ratio of the contact (-), >= 0.

    Returns
    -------
    float
        Coefficient of restitution (-).

    Examples
    --------
    >>> round(clipped_dashpot_restitution(0.0), 12)
    1.0
    """
    if zeta == 0.0:
        return 1.0
    a = np.array([[0.0, 1.0], [-1.0, -2.0 * zeta]])
    y0 = np.array([0.0, 1.0])

    def force(t: float) -> float:
        d, dd = expm(a * t) @ y0
        return d + 2.0 * zeta * dd

    # The clipped force vanishes before the half period of the undamped spring; march
    # the exact propagator on a grid to bracket the first zero, then refine.
    n = 256
    step = expm(a * (math.pi / n))
    y, k = step @ y0, 1
    while k < n and y[0] + 2.0 * zeta * y[1] > 0.0:
        y, k = step @ y, k + 1
    lo, hi = (k - 1) * math.pi / n, k * math.pi / n
    t_star = brentq(force, max(lo, 1e-12), hi, xtol=1e-14)
    return float(-(expm(a * t_star) @ y0)[1])


def penalty_damping_ratio(restitution: float, zeta_max: float = 8.0) -> float:
    """Damping ratio of the clipped linear spring-dashpot that rebounds with ``e``.

    Inverts :func:`clipped_dashpot_restitution` (monotone decreasing in ``zeta``).
    The clipped dashpot reaches ``e = 0`` only as ``zeta -> inf``; targets below
    ``clipped_dashpot_restitution(zeta_max)`` get ``zeta_max``.

    Parameters
    ----------
    restitution : float
        Target coefficient of restitution (-), in [0, 1].
    zeta_max : float, optional
        Largest damping ratio used (-); it limits the stiffness of the RK4 problem.

    Returns
    -------
    float
        Damping ratio (-).

    Examples
    --------
    >>> z = penalty_damping_ratio(0.5)
    >>> round(clipped_dashpot_restitution(z), 9)
    0.5
    """
    if not 0.0 <= restitution <= 1.0:
        raise InputError("must be in [0, 1]", item="restitution")
    if restitution >= 1.0:
        return 0.0
    if restitution <= clipped_dashpot_restitution(zeta_max):
        return zeta_max
    return float(
        brentq(lambda z: clipped_dashpot_restitution(z) - restitution, 0.0, zeta_max, xtol=1e-12)
    )


def simulate_impact_rk4(
    system: TwoCantilever,
    x0: float,
    t_end: float,
    *,
    state0: tuple[float, float, float, float] | None = None,
    stiffness_factor: float = 30.0,
    steps_per_contact: int = 40,
    zeta_max: float = 8.0,
    dt_out: float | None = None,
) -> ImpactHistory:
    """Fixed-step RK4 with a penalty spring-dashpot contact (the paper's method).

    .. math::

        F = -\\mathrm{sgn}(g)\\max\\left(0,\\ k_c\\delta + c_c\\dot\\delta\\right),
        \\quad \\delta = |g| - \\varepsilon > 0, \\quad
        k_c = \\mu\\,(s\\,\\omega_{max})^2, \\quad c_c = 2\\zeta_c\\sqrt{k_c\\mu}

    with ``g = x1 - x2``, ``mu`` the reduced mass, ``s = stiffness_factor`` and
    ``zeta_c = penalty_damping_ratio(e)`` so that one impact rebounds with ``e``.
    The step is ``dt = min(T_c / steps_per_contact, 1 / (2 zeta_c omega_c))`` with
    ``T_c = 2 pi / omega_c``, ``omega_c = s omega_max``: it resolves the contact and keeps
    RK4 stable on the fast dashpot mode.

    Parameters
    ----------
    system : TwoCantilever
        Masses, frequencies, clearance, restitution, damping.
    x0 : float
        Initial displacement of both tips (m), released at rest.
    t_end : float
        End time (s).
    state0 : tuple of 4 floats, optional
        Initial ``(x1, v1, x2, v2)`` instead of the default release.
    stiffness_factor : float, optional
        Contact frequency over the highest free frequency (-).
    steps_per_contact : int, optional
        RK4 steps per period of the contact spring.
    zeta_max : float, optional
        Cap on the contact damping ratio (``e = 0`` would need an infinite one);
        ``zeta_max = 8`` rebounds with ``e`` of about 0.004.
    dt_out : float, optional
        Output sample spacing (s), rounded to a multiple of the step; default about
        ``1 / (64 max(f1, f2))``.

    Returns
    -------
    ImpactHistory

    Notes
    -----
    Cost: ``t_end / dt`` RK4 steps in pure Python, about
    ``t_end * f_max * stiffness_factor * steps_per_contact`` (18,000 per simulated
    second at 15 Hz with the defaults; 45,000 for ``e`` below about 0.015, where the
    dashpot's stability limit sets the step). A 1.5 s baseline decay (``e = 0``) took
    1.6x the time of :func:`simulate_impact_events`.

    Examples
    --------
    >>> s = TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3)
    >>> h = simulate_impact_rk4(s, x0=0.02, t_end=0.1)
    >>> bool(h.impact_times.size > 0)
    True
    """
    _check(system, t_end)
    y0 = _initial_state(system, x0, state0)
    m1, m2, k1, k2, c1, c2 = system.m1, system.m2, system.k1, system.k2, system.c1, system.c2
    eps, mu = system.eps, system.reduced_mass
    f_max = max(system.f1, system.f2)
    omega_c = stiffness_factor * 2.0 * math.pi * f_max
    kc = mu * omega_c**2
    zeta_c = penalty_damping_ratio(system.restitution, zeta_max)
    cc = 2.0 * zeta_c * mu * omega_c
    dt = 2.0 * math.pi / omega_c / steps_per_contact
    if zeta_c > 0.0:
        dt = min(dt, 1.0 / (2.0 * zeta_c * omega_c))
    if dt_out is None:
        dt_out = 1.0 / (64.0 * f_max)
    stride = max(1, int(round(dt_out / dt)))
    n = int(math.ceil(t_end / dt))

    def deriv(x1: float, v1: float, x2: float, v2: float) -> tuple[float, float]:
        g = x1 - x2
        f = 0.0
        if g > eps:
            f = -max(0.0, kc * (g - eps) + cc * (v1 - v2))
        elif g < -eps:
            f = max(0.0, kc * (-g - eps) - cc * (v1 - v2))
        return (-k1 * x1 - c1 * v1 + f) / m1, (-k2 * x2 - c2 * v2 - f) / m2

    n_out = n // stride + 1
    out = np.empty((4, n_out))
    t_s = np.arange(n_out) * stride * dt
    x1, v1, x2, v2 = (float(q) for q in y0)
    out[:, 0] = x1, v1, x2, v2
    impacts: list[float] = []
    vb: list[tuple[float, float]] = []
    va: list[tuple[float, float]] = []
    h = dt
    in_contact = abs(x1 - x2) > eps
    for i in range(1, n + 1):
        a1, b1 = deriv(x1, v1, x2, v2)
        p1, q1, p2, q2 = x1 + 0.5 * h * v1, v1 + 0.5 * h * a1, x2 + 0.5 * h * v2, v2 + 0.5 * h * b1
        a2, b2 = deriv(p1, q1, p2, q2)
        r1, s1, r2, s2 = x1 + 0.5 * h * q1, v1 + 0.5 * h * a2, x2 + 0.5 * h * q2, v2 + 0.5 * h * b2
        a3, b3 = deriv(r1, s1, r2, s2)
        u1, w1, u2, w2 = x1 + h * s1, v1 + h * a3, x2 + h * s2, v2 + h * b3
        a4, b4 = deriv(u1, w1, u2, w2)
        g_old, v1_old, v2_old = x1 - x2, v1, v2
        x1 += h / 6.0 * (v1 + 2.0 * q1 + 2.0 * s1 + w1)
        x2 += h / 6.0 * (v2 + 2.0 * q2 + 2.0 * s2 + w2)
        v1 += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        v2 += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
        g = x1 - x2
        now = abs(g) > eps
        if now and not in_contact:
            # Linear interpolation of the crossing inside the step.
            frac = (eps - abs(g_old)) / (abs(g) - abs(g_old)) if abs(g) != abs(g_old) else 0.0
            impacts.append((i - 1 + frac) * h)
            vb.append((v1_old, v2_old))  # the last free state: velocities before contact
        elif in_contact and not now and len(va) < len(vb):
            va.append((v1, v2))
        in_contact = now
        if i % stride == 0:
            out[:, i // stride] = x1, v1, x2, v2
    if len(va) < len(vb):
        va.append((v1, v2))
    return _impact_history(t_s, out, impacts, vb, va, np.empty((0, 2)), "rk4-penalty")
