r"""A joint's decrement gradient measured on its own sides (the paper's Fig. 11 route).

The paper obtained the decrement gradient ``C`` of the linear impact envelope (Eq. 27)
numerically, from time simulations of its joint model, and fitted Eq. (28) to them.
This module does the same on the joint's actual sides: the structure reduced onto the
joint (:func:`jointnet.impact.sides.joint_gap`, every other joint in contact), released
from the followed mode's shape at a few peaks ``W`` of the reference coordinate, and
integrated exactly (:func:`jointnet.sim.exact.integrate_exact`: rigid walls, Newton
restitution with the mass matrix, chatter resolved). The drop of the reference peak per
cycle,

.. math::

    D(W) = \overline{a_k - a_{k+1}} - \delta_{SL}\, \overline{a_k}
    \qquad (k = 1 \ldots n-1,\ a_k \text{ the peaks about the centre})

is the impact's share of it: the structural part (a fraction ``delta_SL`` of the peak
per cycle) is taken out, since the decay stepper adds ``xi_SL`` itself. The first cycle
after release is left out (it carries the release transient). ``D`` per cycle is the
paper's ``C / f`` in the reference coordinate (Eq. 29).

The same cycles give the **period** at no extra cost: the mean time from peak to peak
over the measured cycles, ``P = (t_n - t_1) / (n - 1)``, stored over the followed mode's
contact period ``T_c`` (``P / T_c``), at the same level (the cycles' mean starting peak).
Like ``D / eps_ref`` it depends on ``rho`` alone (rigid walls scale lengths, not times),
and dividing by ``T_c`` keeps it valid for joints whose matrices differ by a factor
(the signature compares normalised matrices). Where the joint is the only clearance of
the mode, its gap system is the whole structure and the stepper uses this period
instead of the force law's (:mod:`jointnet.decay.inputs`, docs/theory.md §4b).

Scale invariance: with rigid walls, no gravity and linear damping, the motion from
``W`` with clearance ``eps`` is ``eps`` times the motion from ``W/eps`` with a unit
clearance, so ``D / eps_ref`` is a function of ``rho = W / eps_ref`` alone. The table
is stored in that form (:class:`ImpactDrop`); joints whose reduced systems are the same
(the symmetric joints of a truss) are simulated once (:func:`gap_signature`), and a
clearance changed in a tolerance study needs no new simulation. With gravity the
invariance does not hold and the joint is simulated at its own clearance.

Which settings, and why (docs/theory.md §4b): ``CYCLES_PER_LEVEL = 12`` cycles from each
level (eleven measured): on the paper's configuration 2 the measured drop per cycle
scatters by about 30 % from cycle to cycle (the impact sequence of a ringing beam), so
eleven are averaged. The levels themselves are chosen by
:func:`jointnet.impact.law.levels_for` (up to ``RHO_MAX``).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from jointnet.errors import InputError
from jointnet.impact.sides import JointGap
from jointnet.model import frozen_array
from jointnet.sim.exact import integrate_exact

__all__ = [
    "ImpactDrop",
    "measure_drop",
    "measure_levels",
    "drop_table",
    "LevelDrop",
    "gap_signature",
    "release_state",
    "CYCLES_PER_LEVEL",
    "RHO_MAX",
]

#: Cycles simulated from each level (the first one is the release transient).
CYCLES_PER_LEVEL = 12
#: Largest ``W / eps_ref`` simulated; above it the table is held constant. Joints in
#: loops start far above the paper's configuration 2 (``rho_0 = 20``): up to 920 on the
#: 2-bay mast. The drop is not constant in ``rho`` there; holding it from 40 made a top
#: batten pin's t50 18 % short of the exact reference's (docs/validation-looped.md),
#: measuring up to its start 2 %.
RHO_MAX = 3000.0
#: Events allowed per simulated cycle before a level is given up as chattering without end.
_EVENTS_PER_CYCLE = 2000


@dataclass(frozen=True)
class ImpactDrop:
    """Measured impact drop of the reference peak per cycle (module notes).

    Attributes
    ----------
    rho : ndarray, shape (p,)
        ``W / eps_ref`` where it was measured, ascending (-).
    drop : ndarray, shape (p,)
        ``D / eps_ref`` there (-), >= 0.
    eps_ref : float
        The joint's contact point in the reference coordinate (m) the table is scaled by.
    n_impacts : int
        Impacts simulated for the table.
    balance_error : float
        Largest relative energy-balance error of the runs (-).
    period : ndarray, shape (p,), or None
        The mean period of the measured cycles over the followed mode's contact period
        at each level (-), > 0; None where it was not recorded.

    Examples
    --------
    >>> d = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.3]), 1e-3)
    >>> round(d(5e-3), 9), d(0.5e-3)  # m per cycle; none below the contact point
    (0.000182353, 0.0)
    """

    rho: np.ndarray
    drop: np.ndarray
    eps_ref: float
    n_impacts: int = 0
    balance_error: float = 0.0
    period: np.ndarray | None = None

    def __post_init__(self) -> None:
        rho = np.asarray(self.rho, dtype=float).reshape(-1)
        drop = np.asarray(self.drop, dtype=float).reshape(-1)
        if rho.size == 0 or rho.size != drop.size:
            raise InputError("needs one drop per level, at least one", item="impact_drop")
        if not (np.all(np.isfinite(rho)) and np.all(np.diff(rho) > 0) and rho[0] > 0):
            raise InputError("levels must be finite, positive and ascending", item="impact_drop")
        if not (np.all(np.isfinite(drop)) and np.all(drop >= 0)):
            raise InputError("drops must be finite and >= 0", item="impact_drop")
        if not (math.isfinite(self.eps_ref) and self.eps_ref > 0):
            raise InputError(f"must be finite and > 0, got {self.eps_ref!r}", item="eps_ref")
        object.__setattr__(self, "rho", frozen_array(rho))
        object.__setattr__(self, "drop", frozen_array(drop))
        if self.period is not None:
            per = np.asarray(self.period, dtype=float).reshape(-1)
            if per.size != rho.size or not (np.all(np.isfinite(per)) and np.all(per > 0)):
                raise InputError(
                    "needs one finite period > 0 per level (or none)", item="impact_drop.period"
                )
            object.__setattr__(self, "period", frozen_array(per))

    def scaled(self, eps_ref: float) -> ImpactDrop:
        """The same dimensionless table for a joint whose contact point is ``eps_ref``."""
        return ImpactDrop(
            self.rho, self.drop, float(eps_ref), self.n_impacts, self.balance_error, self.period
        )

    def __call__(self, w: float | np.ndarray) -> float | np.ndarray:
        """Drop per cycle (m) at peak(s) ``w`` (m): linear in ``rho`` between levels,
        constant outside, 0 at or below the contact point."""
        x = np.asarray(w, dtype=float) / self.eps_ref
        d = np.interp(x, self.rho, self.drop) * self.eps_ref
        d = np.where(x > 1.0, d, 0.0)
        return float(d) if np.ndim(d) == 0 else d


def gap_signature(jg: JointGap, decimals: int = 7) -> str:
    """A key that identical joint systems share (up to the sign of the gap coordinate).

    The gap coordinate's sign is fixed by its coupling to the followed mode; the
    matrices and the reference row are compared to ``decimals`` significant digits
    relative to their largest entry.
    """
    s = jg.system
    i = 1 + jg.mode_index
    sign = 1.0 if (s.K[0, i] + s.M[0, i]) >= 0 else -1.0
    flip = np.ones(s.n)
    flip[0] = sign
    parts = []
    for a in (s.M, s.K, s.C):
        b = flip[:, None] * a * flip[None, :]
        scale = float(np.max(np.abs(b), initial=0.0)) or 1.0
        parts.append(np.round(b / scale, decimals))
    r = s.ref * flip
    parts.append(np.round(r / (float(np.max(np.abs(r), initial=0.0)) or 1.0), decimals))
    parts.append(np.array([s.eps[0] if np.any(s.f) else 0.0, s.restitution[0], jg.mode_index]))
    parts.append(np.round(s.f * flip / (float(np.max(np.abs(s.f), initial=0.0)) or 1.0), 5))
    h = hashlib.sha1()
    for p in parts:
        h.update(np.ascontiguousarray(p + 0.0).tobytes())
    return h.hexdigest()


def release_state(jg: JointGap, w: float) -> np.ndarray | None:
    """Static shape at the peak ``w`` of the reference under the followed mode's inertia
    load (as the reference simulation starts): the gap free where the load leaves it
    inside its clearance, else held on the wall it is pushed to (the active set of one
    gap). None if the load cannot produce the peak (a singular system).
    """
    s = jg.system
    n = s.n
    i = 1 + jg.mode_index
    phi = np.zeros(n)
    phi[i] = 1.0
    p = s.M @ phi
    K = s.K
    eps = float(s.eps[0])
    A = np.zeros((n + 1, n + 1))
    A[:n, :n] = K
    A[:n, n] = -p
    A[n, :n] = s.ref
    try:
        x = np.linalg.solve(A, np.concatenate((s.f, [w])))
    except np.linalg.LinAlgError:
        return None
    if abs(x[0]) <= eps:
        return x[:n]
    # pushed beyond a wall: held on it; unknowns eta (n - 1) and the load factor q
    r = float(np.sign(x[0])) * eps
    B = np.zeros((n, n))
    B[: n - 1, : n - 1] = K[1:, 1:]
    B[: n - 1, n - 1] = -p[1:]
    B[n - 1, : n - 1] = s.ref[1:]
    b = np.concatenate((s.f[1:] - K[1:, 0] * r, [w - s.ref[0] * r]))
    try:
        y = np.linalg.solve(B, b)
    except np.linalg.LinAlgError:
        return None
    return np.concatenate(([r], y[: n - 1]))


class LevelDrop(NamedTuple):
    """One level's measurement (:func:`measure_levels`).

    ``rho`` is the mean ``W / eps_ref`` of the measured cycles and ``drop`` the impact
    drop per cycle over ``eps_ref``, both NaN where the level says nothing (no
    consistent start, fewer than two measured cycles, or peaks that did not fall);
    ``n_impacts`` and ``balance_error`` are the run's; ``period`` the mean period of
    the measured cycles over the contact period (-), NaN where ``drop`` is.
    """

    rho: float
    drop: float
    n_impacts: int
    balance_error: float
    period: float = math.nan

    @property
    def measured(self) -> bool:
        return math.isfinite(self.drop)


def measure_levels(
    jg: JointGap,
    eps_ref: float,
    levels: np.ndarray,
    delta_sl: float,
    period_s: float,
    *,
    cycles: int = CYCLES_PER_LEVEL,
) -> list[LevelDrop]:
    """Measure a joint's impact drop from each of ``rho = levels`` (module notes).

    Parameters
    ----------
    jg : JointGap
    eps_ref : float
        The joint's contact point in the reference coordinate (m).
    levels : ndarray
        ``W / eps_ref`` to start from (-).
    delta_sl : float
        Structural decrement per cycle (-) of the damping in ``jg`` (taken out).
    period_s : float
        Period of the followed mode in contact (s).
    cycles : int
        Cycles per level (>= 2; the first is not measured).

    Returns
    -------
    list of LevelDrop
        One per level, in the order of ``levels``.
    """
    from jointnet.sim._gap1 import HAVE_NUMBA, one_gap_arrays, run_one_gap
    from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY

    out: list[LevelDrop] = []
    s = jg.system
    eps = float(s.eps[0])
    p_tol = POS_TOL * eps
    f_tol = FORCE_TOL * abs(float(s.K[0, 0])) * eps
    v_stick = STICK_VELOCITY * 2.0 * math.pi / period_s * eps
    arrays = one_gap_arrays(s, p_tol, f_tol) if HAVE_NUMBA else None
    for rho in np.asarray(levels, dtype=float):
        z0 = release_state(jg, float(rho) * eps_ref)
        if z0 is None:
            out.append(LevelDrop(math.nan, math.nan, 0, 0.0))
            continue
        if arrays is not None:
            peak_t, peak_w, ni, _, imp, damp, e0, e1, _, _, e_cross = run_one_gap(
                s, arrays, z0, cycles=cycles, period=period_s,
                max_events=_EVENTS_PER_CYCLE * cycles, v_stick=v_stick, p_tol=p_tol,
                f_tol=f_tol,
            )  # fmt: skip
            err = abs(e0 - (e1 + imp + damp)) / max(abs(e0), 1e-300)
        else:
            run = integrate_exact(
                s, z0, cycles=cycles, period_hint=period_s,
                max_events=_EVENTS_PER_CYCLE * cycles, samples_per_period=0,
            )  # fmt: skip
            peak_t, peak_w = run.peak_t, run.peak_w
            ni, err = run.n_impacts, run.balance_error
        a = np.asarray(peak_w, dtype=float)[1:]
        tp = np.asarray(peak_t, dtype=float)[1:]
        rho_m = d = per = math.nan
        if a.size >= 2:
            mean_a = float(np.mean(a[:-1]))
            drop = (a[0] - a[-1]) / (a.size - 1) - delta_sl * mean_a
            if drop > 0.0:
                # a level whose peaks did not fall (energy lent to the higher modes over
                # the cycles measured) says nothing: the neighbours' values are used there
                rho_m, d = mean_a / eps_ref, drop / eps_ref
                # the same cycles' mean period (peak to peak), over the contact period
                per = (tp[-1] - tp[0]) / (tp.size - 1) / period_s
        out.append(LevelDrop(rho_m, d, int(ni), float(err), per))
    return out


def drop_table(points: list[LevelDrop], eps_ref: float) -> ImpactDrop:
    """The :class:`ImpactDrop` of a joint's measured levels (unmeasured ones left out)."""
    got = sorted((p.rho, p.drop, p.period) for p in points if p.measured)
    n_imp = sum(p.n_impacts for p in points)
    bal = max((p.balance_error for p in points), default=0.0)
    if not got:
        return ImpactDrop(np.array([1.0]), np.array([0.0]), eps_ref, n_imp, bal)
    rho = np.array([g[0] for g in got])
    drop = np.array([g[1] for g in got])
    per = np.array([g[2] for g in got])
    keep = np.concatenate(([True], np.diff(rho) > 0))
    # levels measured before periods were recorded (an older cache) have none
    per_k = per[keep] if np.all(np.isfinite(per[keep]) & (per[keep] > 0)) else None
    return ImpactDrop(rho[keep], drop[keep], eps_ref, n_imp, bal, per_k)


def measure_drop(
    jg: JointGap,
    eps_ref: float,
    levels: np.ndarray,
    delta_sl: float,
    period_s: float,
    *,
    cycles: int = CYCLES_PER_LEVEL,
) -> ImpactDrop:
    """A joint's :class:`ImpactDrop` from the levels ``rho = levels``
    (:func:`measure_levels`, then :func:`drop_table`)."""
    points = measure_levels(jg, eps_ref, levels, delta_sl, period_s, cycles=cycles)
    return drop_table(points, eps_ref)
