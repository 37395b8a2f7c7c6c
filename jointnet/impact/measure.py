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

**Where the peaks do not fall.** A release from the static shape can also ring a mode
close to the followed one; their beat then sets the reference's peaks over the eleven
cycles (the antenna's module-connection hinges: peaks 3.2, 3.0, 4.5, 3.0, 3.1, 4.4 eps_ref
from a release at 4.5), and the secant can come out zero or negative while the impacts
dissipate 5 % of the energy. Such a level used to say nothing, and a joint all of whose
levels beat got no impact loss at all (13 of the antenna's 120 joints). There the drop is
read from the energy the impacts dissipated instead (:func:`energy_drop`): the run's
impact loss per cycle over its mean energy, read as the followed mode's (``E ~ W^2``).
That is the joint's own dissipation only, not the energy its impacts pass to other modes,
so it is no larger than what the peaks would show without the beat. Not with a constant
load (gravity), whose energy is not about the unloaded state: such a level still says
nothing. The peaks stay the reading wherever they fall, because on configuration 2 the
energy reading is 15-50 % above the peaks' (the impacts also dissipate the energy the
release put into the higher modes), and the references measure the reference's peaks.

**Several runs per level** (``runs``, chosen by :func:`jointnet.impact.law.runs_per_level`):
the eleven cycles of one release are one sample of a chaotic impact sequence, and a
rounding difference (another BLAS kernel) gives another sample. A level measured by
``runs`` releases at ``rho (1 +- RUN_SPREAD (runs - 1) / 2)`` (:func:`release_levels`;
4 % apart, well inside the levels' own spacing) takes the mean of their mean peaks,
drops and periods; each release starts its own sequence. Shorter runs were tried and not
kept: four runs of seven cycles (six measured) instead of two of twelve put configuration
2's undamped 0.5 mm pin at +24 % against the exact reference instead of -6 % (the cycles
right after a release are not yet the decay's impact sequence).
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
    "release_levels",
    "energy_drop",
    "CYCLES_PER_LEVEL",
    "RUN_SPREAD",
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
#: Relative spacing of the release peaks when a level is measured by several runs
#: (:func:`release_levels`): far below the levels' own spacing, so the runs sample the
#: same level, and enough to start each on its own impact sequence.
RUN_SPREAD = 0.04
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
    consistent start, fewer than two measured cycles, or peaks that did not fall and
    impacts that dissipated nothing);
    ``n_impacts`` and ``balance_error`` are the run's; ``period`` the mean period of
    the measured cycles over the contact period (-), NaN where ``drop`` is;
    ``by_energy`` True where the drop is the impacts' energy reading
    (:func:`energy_drop`) because the peaks did not fall.
    """

    rho: float
    drop: float
    n_impacts: int
    balance_error: float
    period: float = math.nan
    by_energy: bool = False

    @property
    def measured(self) -> bool:
        return math.isfinite(self.drop)


class _Run(NamedTuple):
    """One release (:func:`_release_run`): peaks (s, m), impacts, energy-balance error,
    and the energies (J) the energy reading needs."""

    peak_t: np.ndarray
    peak_w: np.ndarray
    n_impacts: int
    balance_error: float
    impact_loss: float
    energy0: float
    energy_end: float


def _release_run(jg, z0, cycles, period_s, v_stick, p_tol, f_tol, arrays) -> _Run:
    """Integrate one release from ``z0`` (the compiled kernel, else the event loop)."""
    if arrays is not None:
        from jointnet.sim._gap1 import run_one_gap

        out = run_one_gap(
            jg.system, arrays, z0, cycles=cycles, period=period_s,
            max_events=_EVENTS_PER_CYCLE * cycles, v_stick=v_stick, p_tol=p_tol,
            f_tol=f_tol,
        )  # fmt: skip
        peak_t, peak_w, ni, imp, damp, e0, e1 = (out[k] for k in (0, 1, 2, 4, 5, 6, 7))
        err = abs(e0 - (e1 + imp + damp)) / max(abs(e0), 1e-300)
        return _Run(
            np.asarray(peak_t, float), np.asarray(peak_w, float), int(ni), float(err),
            float(imp), float(e0), float(e1),
        )  # fmt: skip
    run = integrate_exact(
        jg.system, z0, cycles=cycles, period_hint=period_s,
        max_events=_EVENTS_PER_CYCLE * cycles, samples_per_period=0,
    )  # fmt: skip
    return _Run(
        np.asarray(run.peak_t, float), np.asarray(run.peak_w, float), int(run.n_impacts),
        float(run.balance_error), float(run.impact_loss), float(run.energy0),
        float(run.energy_end),
    )  # fmt: skip


def energy_drop(mean_peak: float, impact_loss: float, n_cycles: int, e0: float, e1: float):
    r"""Drop of the peak per cycle (m) that the impacts' dissipation alone accounts for.

    The impact energy lost per cycle over the run, as a fraction of the run's mean energy,
    ``q = (D_imp / n) / ((E_0 + E_1) / 2)``, read as the followed mode's energy
    (``E ~ W^2``): ``D_E = a (1 - sqrt(1 - q))`` at the mean peak ``a`` (module notes).
    NaN when the energies say nothing (no cycle, no positive energy).

    >>> round(energy_drop(1.0, 0.19, 1, 1.0, 1.0), 6)  # 19 % of the energy: 10 % of W
    0.1
    """
    e_mean = 0.5 * (float(e0) + float(e1))
    if not (n_cycles >= 1 and e_mean > 0 and impact_loss >= 0):
        return math.nan
    q = min(1.0, float(impact_loss) / n_cycles / e_mean)
    return float(mean_peak) * (1.0 - math.sqrt(1.0 - q))


def release_levels(rho: float, runs: int) -> np.ndarray:
    """The ``runs`` release peaks (over ``eps_ref``) that measure level ``rho``: ``rho``
    itself for one run, else spread evenly over ``rho (1 +- RUN_SPREAD (runs - 1) / 2)``
    (module notes).

    >>> release_levels(10.0, 1).tolist(), release_levels(10.0, 2).tolist()
    ([10.0], [9.8, 10.2])
    """
    k = np.arange(int(runs), dtype=float) - (int(runs) - 1) / 2.0
    return float(rho) * (1.0 + RUN_SPREAD * k)


def measure_levels(
    jg: JointGap,
    eps_ref: float,
    levels: np.ndarray,
    delta_sl: float,
    period_s: float,
    *,
    cycles: int = CYCLES_PER_LEVEL,
    runs: int = 1,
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
        Cycles per run (>= 2; the first is not measured).
    runs : int
        Releases averaged per level (:func:`release_levels`; >= 1).

    Returns
    -------
    list of LevelDrop
        One per level, in the order of ``levels``.
    """
    from jointnet.sim._gap1 import HAVE_NUMBA, one_gap_arrays
    from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY

    if int(runs) < 1:
        raise InputError(f"must be >= 1, got {runs!r}", item="runs")
    out: list[LevelDrop] = []
    s = jg.system
    eps = float(s.eps[0])
    p_tol = POS_TOL * eps
    f_tol = FORCE_TOL * abs(float(s.K[0, 0])) * eps
    v_stick = STICK_VELOCITY * 2.0 * math.pi / period_s * eps
    arrays = one_gap_arrays(s, p_tol, f_tol) if HAVE_NUMBA else None
    # the energies are about the unloaded state only without a constant load
    gravity = bool(np.any(np.asarray(s.f) != 0.0))
    for rho in np.asarray(levels, dtype=float):
        # each run: the mean peak of its measured cycles, their drop per cycle (impact
        # part, not yet checked for sign), the impacts' energy reading of it, and the
        # cycles' mean period
        got: list[tuple[float, float, float, float]] = []
        n_imp, err, started = 0, 0.0, False
        for r in release_levels(float(rho), runs):
            z0 = release_state(jg, float(r) * eps_ref)
            if z0 is None:
                continue
            started = True
            run = _release_run(jg, z0, cycles, period_s, v_stick, p_tol, f_tol, arrays)
            n_imp += run.n_impacts
            err = max(err, run.balance_error)
            a, tp = run.peak_w[1:], run.peak_t[1:]
            if a.size >= 2:
                mean_a = float(np.mean(a[:-1]))
                drop = (a[0] - a[-1]) / (a.size - 1) - delta_sl * mean_a
                d_e = math.nan
                if not gravity:
                    d_e = energy_drop(
                        mean_a, run.impact_loss, run.peak_w.size - 1, run.energy0,
                        run.energy_end,
                    )  # fmt: skip
                got.append((mean_a, drop, d_e, (tp[-1] - tp[0]) / (tp.size - 1) / period_s))
        if not started:
            out.append(LevelDrop(math.nan, math.nan, 0, 0.0))
            continue
        rho_m = d = per = math.nan
        by_energy = False
        if got:
            mean_a, drop, d_e, p = (float(np.mean(col)) for col in zip(*got, strict=True))
            if not drop > 0.0 and d_e > 0.0:
                # the peaks did not fall over the cycles measured (the release also rings
                # a mode close to the followed one, and their beat sets the peaks): the
                # impacts' dissipation is read instead (module notes)
                drop, by_energy = d_e, True
            if drop > 0.0:
                rho_m, d, per = mean_a / eps_ref, drop / eps_ref, p
        out.append(LevelDrop(rho_m, d, n_imp, err, per, by_energy))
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
    runs: int = 1,
) -> ImpactDrop:
    """A joint's :class:`ImpactDrop` from the levels ``rho = levels``
    (:func:`measure_levels`, then :func:`drop_table`)."""
    points = measure_levels(jg, eps_ref, levels, delta_sl, period_s, cycles=cycles, runs=runs)
    return drop_table(points, eps_ref)
