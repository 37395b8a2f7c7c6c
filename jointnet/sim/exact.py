r"""Exact event-driven reference for joints that are gaps with rigid contact.

A linear structure (mass ``M``, stiffness ``K``, damping ``C``, constant load ``f``)
whose joints are **box gaps**: gap coordinates ``g = G z`` with ``|g_k| <= eps_k``,
rigid walls at ``g_k = ±eps_k``, Newton restitution ``e_k`` at each impact.
Between events the motion is linear, so each contact state (the set ``A`` of gaps held
at a wall, with their sides ``s``) is integrated **exactly** by superposition of its own
modes:

.. math::

    M \ddot z + C \dot z + K z = f + G_A^T \mu, \qquad G_A z = s\,\varepsilon_A,

    z = z_p + N y, \quad G_A N = 0: \qquad
    N^T M N \ddot y + N^T C N \dot y + N^T K N y = N^T (f - K z_p)

solved through the complex eigenpairs of its first-order form
(``Y(t) = Re(V e^{\Lambda t} V^{-1} (Y_0 - Y_s)) + Y_s``). The wall force
``mu = W^{-1} G_A M^{-1} (C \dot z + K z - f)`` (``W = G_A M^{-1} G_A^T``) is linear in
the state too.

Events, located on each state's own modal solution:

- **impact**: a free gap reaches a wall. Newton's law with the mass matrix: the impulse
  ``P`` on the impacting gap and on the gaps already held (sticking) solves
  ``G_k \dot z^+ = -e_k G_k \dot z^-`` and ``G_A \dot z^+ = 0`` with
  ``\dot z^+ = \dot z^- + M^{-1} G^T P``; a held gap whose impulse would pull is released
  and the impulse solved again. The energy lost, ``T^- - T^+``, is recorded.
- **sticking**: with ``e_k = 0``, or an impact slower than ``v_stick`` (the
  accumulation rule that ends a Zeno sequence of ever smaller rebounds: below
  ``v_stick`` the rebound would carry less than ``(v_stick/v_0)^2`` of the energy), the
  gap stays at the wall as a constraint.
- **release**: a held gap's wall force turns tensile (``s mu > 0``).

Root location: each state's gap positions and wall forces are evaluated on a grid of
``1/GRID_PER_PERIOD`` of its fastest mode's period (vectorised) and the first sign change
is refined by Brent's method on the exact solution. A grazing contact that enters and
leaves the wall between two grid points (less than a twelfth of the fastest period) is
missed; its impact velocity would be below ``omega_max eps / 12``. Tolerances:
positions ``POS_TOL`` of the clearance, forces ``FORCE_TOL`` of the gap's stiffness
times its clearance.

Energy balance: ``E_0 = T + V + D_impact + D_damping`` with ``V = z^T K z / 2 - f^T z``;
the damping loss of each state is its energy drop (the walls do no work: a held gap
does not move), so the check that means something is ``C = 0``: then
``T + V + D_impact`` stays ``E_0`` to rounding, which tests the modal propagation and
the impulse bookkeeping (tests/test_sim_exact.py).

Notes
-----
Cost: one eigendecomposition of a ``2 m x 2 m`` matrix per distinct contact state
(cached), then per state visited a grid evaluation (``O(m)`` per point and output) and a
few root refinements. Chatter (many micro-impacts as higher modes ring at the walls)
costs one state change each.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.sim._gap1 import _inside, _root

__all__ = [
    "GapSystem",
    "gap_system",
    "simulate_exact",
    "MECHANISM_SPRING",
    "ExactRun",
    "integrate_exact",
    "GRID_PER_PERIOD",
    "POS_TOL",
    "FORCE_TOL",
    "STICK_VELOCITY",
    "EXACT_STOP_REASONS",
]

#: Grid points per period of a state's fastest mode for the event search.
GRID_PER_PERIOD = 12
#: Gap position tolerance, relative to the gap's clearance (-).
POS_TOL = 1e-10
#: Wall-force tolerance, relative to the gap's stiffness times its clearance (-).
FORCE_TOL = 1e-10
#: Impacts slower than this fraction of ``omega_1 eps`` stick (the accumulation rule).
STICK_VELOCITY = 1e-6
#: Values of :attr:`ExactRun.stop_reason`.
EXACT_STOP_REASONS = ("cycles", "t_end", "peak_floor", "max_events", "wall_time", "no_crossing")
#: Grid points evaluated at once: the first block after an event, and the largest.
_CHUNK_FIRST = 32
_CHUNK = 256


@dataclass(frozen=True)
class GapSystem:
    """A linear structure with box-gap joints (module notes).

    Attributes
    ----------
    M, K, C : ndarray, shape (n, n)
        Mass, stiffness (floating joint springs included) and damping, in the units of
        the coordinates ``z``.
    f : ndarray, shape (n,)
        Constant load (gravity), N (or the coordinates' force units).
    G : ndarray, shape (g, n)
        Gap coordinate rows: ``g = G z`` (m or rad).
    eps : ndarray, shape (g,)
        Half clearance of each gap, > 0 (m or rad).
    restitution : ndarray, shape (g,)
        Newton's coefficient of each gap, in [0, 1].
    ref : ndarray, shape (n,)
        The reference coordinate ``w = ref @ z`` (m).
    group : ndarray of int, shape (g,)
        Joint of each gap (contact intervals are recorded per joint).
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    f: np.ndarray
    G: np.ndarray
    eps: np.ndarray
    restitution: np.ndarray
    ref: np.ndarray
    group: np.ndarray
    Minv: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = np.asarray(self.M).shape[0]
        for name in ("M", "K", "C"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != (n, n) or not np.all(np.isfinite(a)):
                raise InputError(f"must be a finite ({n}, {n}) matrix", item=name)
            object.__setattr__(self, name, frozen_array(a))
        G = np.atleast_2d(np.asarray(self.G, dtype=float))
        if G.shape[1] != n:
            raise InputError(f"must have {n} columns, got {G.shape[1]}", item="G")
        eps = np.asarray(self.eps, dtype=float).reshape(-1)
        e = np.asarray(self.restitution, dtype=float).reshape(-1)
        if eps.size != G.shape[0] or e.size != G.shape[0]:
            raise InputError("needs one eps and one restitution per gap row", item="eps")
        if not np.all(eps > 0) or not np.all(np.isfinite(eps)):
            raise InputError("every clearance must be finite and > 0", item="eps")
        if not np.all((e >= 0) & (e <= 1)):
            raise InputError("every restitution must lie in [0, 1]", item="restitution")
        grp = np.asarray(self.group, dtype=int).reshape(-1)
        if grp.size != G.shape[0]:
            raise InputError("needs one joint index per gap row", item="group")
        object.__setattr__(self, "G", frozen_array(G))
        object.__setattr__(self, "eps", frozen_array(eps))
        object.__setattr__(self, "restitution", frozen_array(e))
        object.__setattr__(self, "group", frozen_array(grp, dtype=int))
        object.__setattr__(self, "f", frozen_array(np.asarray(self.f, float).reshape(n)))
        object.__setattr__(self, "ref", frozen_array(np.asarray(self.ref, float).reshape(n)))
        object.__setattr__(self, "Minv", frozen_array(np.linalg.inv(self.M)))

    @property
    def n(self) -> int:
        return int(self.M.shape[0])

    @property
    def n_gaps(self) -> int:
        return int(self.G.shape[0])

    def energy(self, z: np.ndarray, v: np.ndarray) -> float:
        """Kinetic plus potential energy ``v^T M v / 2 + z^T K z / 2 - f^T z`` (J)."""
        return float(0.5 * v @ self.M @ v + 0.5 * z @ self.K @ z - self.f @ z)


class _State:
    """One contact state's exact solution (module notes); built once, reused.

    Output rows over the modal coefficients: ``0`` the reference ``w``, ``1`` its rate,
    then the event rows: ``+g_k`` and ``-g_k`` of each free gap (an impact when above
    ``eps_k``) and ``s mu_k`` of each held gap (a release when above ``FORCE_TOL``).
    """

    def __init__(self, sys: GapSystem, active: tuple[tuple[int, int], ...], p_tol, f_tol):
        n = sys.n
        self.active = active
        ks = [k for k, _ in active]
        ss = np.array([s for _, s in active], dtype=float)
        M, K, C, Minv = sys.M, sys.K, sys.C, sys.Minv
        if ks:
            GA = sys.G[ks]
            N = scipy.linalg.null_space(GA)
            zp = np.linalg.lstsq(GA, ss * sys.eps[ks], rcond=None)[0]
            W = GA @ Minv @ GA.T
            mu_rows = np.linalg.solve(W, GA @ Minv)  # mu = mu_rows (C v + K z - f)
        else:
            N = np.eye(n)
            zp = np.zeros(n)
            mu_rows = np.zeros((0, n))
        m = N.shape[1]
        Mr, Kr, Cr = N.T @ M @ N, N.T @ K @ N, N.T @ C @ N
        fr = N.T @ (sys.f - K @ zp)
        ys = None
        if np.linalg.cond(Kr) < 1e13:
            ys = np.linalg.solve(Kr, fr)
        if ys is None or not np.all(np.isfinite(ys)):
            raise InputError(
                "a contact state is a mechanism (singular stiffness): the exact method "
                "needs every state statically stable",
                item="joints",
            )
        A = np.zeros((2 * m, 2 * m))
        A[:m, m:] = np.eye(m)
        A[m:, :m] = -np.linalg.solve(Mr, Kr)
        A[m:, m:] = -np.linalg.solve(Mr, Cr)
        lam, V = np.linalg.eig(A)
        self.lam = lam
        self.Vinv = np.linalg.inv(V)
        Pm = np.zeros((2 * n, 2 * m))
        Pm[:n, :m] = N
        Pm[n:, m:] = N
        self.N = N
        self.zp = zp
        self.Ys = np.concatenate((ys, np.zeros(m)))
        Zs = Pm @ self.Ys
        Zs[:n] += zp
        self.Zs = Zs
        self.full = Pm @ V  # (2n, 2m) complex
        self.free = np.array([k for k in range(sys.n_gaps) if k not in ks], dtype=int)
        zn = np.zeros(n)
        rows = [np.concatenate((sys.ref, zn)), np.concatenate((zn, sys.ref))]
        consts = [0.0, 0.0]
        lim, at, kind, gap = [], [], [], []
        for k in self.free:
            for sg in (1.0, -1.0):
                rows.append(sg * np.concatenate((sys.G[k], zn)))
                consts.append(0.0)
                lim.append(sys.eps[k] + p_tol[k])
                at.append(sys.eps[k])
                kind.append(0)
                gap.append(int(k))
        for i, (k, s) in enumerate(active):
            rows.append(s * np.concatenate((mu_rows[i] @ K, mu_rows[i] @ C)))
            consts.append(-s * float(mu_rows[i] @ sys.f))
            lim.append(f_tol[k])
            at.append(0.0)
            kind.append(1)
            gap.append(int(k))
        R = np.array(rows)
        self.RV = R @ self.full
        self.o_s = R @ Zs + np.array(consts)
        self.lim = np.array(lim)  # detection thresholds
        self.root_at = np.array(at)  # where the event is located: the wall, or mu = 0
        self.kind = np.array(kind, dtype=int)
        self.gap = np.array(gap, dtype=int)
        self.mu_rows = mu_rows
        wmax = float(np.max(np.abs(lam), initial=0.0))
        self.h = (2.0 * math.pi / wmax) / GRID_PER_PERIOD if wmax > 0 else math.inf

    def coefficients(self, z: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Modal coefficients of a state ``(z, v)`` that lies on this state's constraints."""
        Y = np.concatenate((self.N.T @ (z - self.zp), self.N.T @ v))
        return self.Vinv @ (Y - self.Ys)

    def state(self, c: np.ndarray, tau: float) -> np.ndarray:
        return (self.full @ (c * np.exp(self.lam * tau))).real + self.Zs


@dataclass(frozen=True)
class ExactRun:
    """What :func:`integrate_exact` returns (times in s, ``w`` in the reference's unit).

    Attributes
    ----------
    t, w : ndarray
        Samples of the reference coordinate (decimated to at most ``max_samples``).
    peak_t, peak_w : ndarray, shape (n_cycles + 1,)
        Largest maximum of each cycle (up-crossing of the centre to the next); entry 0
        is the release.
    intervals : tuple of ndarray
        Per joint (``GapSystem.group`` value ``0..J-1``), ``(n_i, 2)`` contact intervals
        (s); an impact that rebounds is an interval of zero length.
    energy0, energy_end : float
        ``T + V`` at the start and at the end (J).
    impact_loss, damping_loss : float
        Energy lost at impacts and to damping (J).
    n_impacts, n_events : int
    stop_reason : str
        One of :data:`EXACT_STOP_REASONS`.
    t_end : float
        Time reached (s).
    run_time_s : float
    z_end, v_end : ndarray
    """

    t: np.ndarray
    w: np.ndarray
    peak_t: np.ndarray
    peak_w: np.ndarray
    intervals: tuple[np.ndarray, ...]
    energy0: float
    energy_end: float
    impact_loss: float
    damping_loss: float
    n_impacts: int
    n_events: int
    stop_reason: str
    t_end: float
    run_time_s: float
    z_end: np.ndarray = field(repr=False)
    v_end: np.ndarray = field(repr=False)

    @property
    def n_cycles(self) -> int:
        return int(self.peak_t.size - 1)

    @property
    def balance_error(self) -> float:
        """``|E_0 - (T + V + D_impact + D_damping)| / E_0`` at the end (-)."""
        tot = self.energy_end + self.impact_loss + self.damping_loss
        return abs(self.energy0 - tot) / max(abs(self.energy0), 1e-300)


def _impulse(
    sys: GapSystem, v: np.ndarray, held: list[tuple[int, int]], k: int, e_k: float
) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Post-impact velocity and the gaps that stay held (module notes: impact)."""
    held = list(held)
    g_v = sys.G @ v
    while True:
        idx = [kk for kk, _ in held] + [k]
        GS = sys.G[idx]
        W = GS @ sys.Minv @ GS.T
        target = np.zeros(len(idx))
        target[-1] = -e_k * g_v[k]
        P = np.linalg.solve(W, target - GS @ v)
        # a held gap at side s is pushed by a wall impulse with s P <= 0
        bad = [i for i, (_kk, s) in enumerate(held) if s * P[i] > 0]
        if not bad:
            return v + sys.Minv @ (GS.T @ P), held
        held = [h for i, h in enumerate(held) if i not in bad]


def integrate_exact(
    sys: GapSystem,
    z0: np.ndarray,
    v0: np.ndarray | None = None,
    *,
    w_centre: float = 0.0,
    cycles: int | None = None,
    t_end: float | None = None,
    peak_floor: float | None = None,
    max_events: int = 2_000_000,
    wall_time: float | None = None,
    samples_per_period: int = 32,
    max_samples: int = 200_000,
    period_hint: float | None = None,
    v_stick: float | None = None,
    progress=None,
) -> ExactRun:
    """Integrate a :class:`GapSystem` exactly from ``(z0, v0)`` (module notes).

    Parameters
    ----------
    sys : GapSystem
    z0, v0 : ndarray, shape (n,)
        Initial displacement and velocity; gaps at or beyond a wall are put on it, and
        held there if the structure presses them on it.
    w_centre : float
        The reference coordinate's oscillation centre (cycles run from one up-crossing
        of it to the next), m.
    cycles, t_end, peak_floor : optional
        Stop after this many cycles, at this time (s), or after the first cycle whose
        peak about the centre is at or below ``peak_floor`` (m).
    max_events : int
        Stop after this many impacts and releases.
    wall_time : float, optional
        Stop after this many seconds of computing.
    samples_per_period : int
        Output samples per ``period_hint`` (0: none).
    max_samples : int
        Samples kept (thinned by 2 beyond).
    period_hint : float, optional
        Typical period (s), for the sampling and the ``no_crossing`` stop; default the
        free state's slowest mode.
    v_stick : float, optional
        Impact speed below which a gap sticks (module notes), gap units per s; default
        :data:`STICK_VELOCITY` ``omega eps``.
    progress : callable, optional
        Called with the number of cycles completed after each cycle.

    Returns
    -------
    ExactRun

    Examples
    --------
    Two masses on springs, the second in a gap of +-1 mm with a plastic stop (``e = 0``),
    started at the centre at 0.1 m/s: it reaches the wall, and the impact takes its
    speed.

    >>> s = GapSystem(np.eye(2), np.array([[2.0, -1.0], [-1.0, 1.0]]), np.zeros((2, 2)),
    ...               np.zeros(2), np.array([[0.0, 1.0]]), [1e-3], [0.0], [0.0, 1.0], [0])
    >>> run = integrate_exact(s, np.zeros(2), np.array([0.0, 0.1]), t_end=2.0,
    ...                       samples_per_period=0)
    >>> run.n_impacts >= 1, run.balance_error < 1e-12
    (True, True)
    """
    t_start = time.perf_counter()
    n = sys.n
    z = np.array(z0, dtype=float).reshape(n)
    v = np.zeros(n) if v0 is None else np.array(v0, dtype=float).reshape(n)
    if cycles is None and t_end is None and peak_floor is None:
        raise InputError("needs cycles, t_end or peak_floor", item="cycles")
    kdiag = np.einsum("ij,jk,ik->i", sys.G, sys.K, sys.G)
    f_tol = FORCE_TOL * np.maximum(np.abs(kdiag), 1e-300) * sys.eps
    p_tol = POS_TOL * sys.eps
    cache: dict[tuple, _State] = {}

    def state_of(active) -> _State:
        key = tuple(sorted(active))
        st = cache.get(key)
        if st is None:
            st = _State(sys, key, p_tol, f_tol)
            cache[key] = st
        return st

    def wall_force(active, z_, v_) -> np.ndarray:
        """``s mu`` of each held gap in sorted order (> 0: the wall pulls)."""
        st_ = state_of(active)
        mu = st_.mu_rows @ (sys.C @ v_ + sys.K @ z_ - sys.f)
        return np.array([s_ for _, s_ in st_.active]) * mu

    free0 = state_of(())
    lam_im = np.abs(free0.lam.imag)
    slow = float(np.min(lam_im[lam_im > 0], initial=0.0))
    period = period_hint if period_hint is not None else (2 * math.pi / slow if slow else 1.0)
    omega = 2 * math.pi / period
    vst = STICK_VELOCITY * omega * sys.eps if v_stick is None else np.full(sys.n_gaps, v_stick)

    # initial contact set: gaps at or beyond a wall that the structure presses on it
    g = sys.G @ z
    active: list[tuple[int, int]] = [
        (int(k), 1 if g[k] > 0 else -1) for k in np.flatnonzero(np.abs(g) >= sys.eps * (1 - 1e-9))
    ]
    for k, s_ in active:
        gk = sys.G[k]
        z = z + gk * ((s_ * sys.eps[k] - gk @ z) / (gk @ gk))
    while active:
        srt = sorted(active)
        bad = np.flatnonzero(wall_force(srt, z, v) > 0)
        if not bad.size:
            break
        active = [a_ for i, a_ in enumerate(srt) if i not in set(bad.tolist())]
    if active:
        GA = sys.G[[k for k, _ in sorted(active)]]
        v = v - GA.T @ np.linalg.lstsq(GA @ GA.T, GA @ v, rcond=None)[0]

    J = int(np.max(sys.group, initial=-1)) + 1
    open_at = np.full(J, np.nan)
    intervals: list[list[list[float]]] = [[] for _ in range(J)]
    for k, _s in active:
        open_at[sys.group[k]] = 0.0

    E0 = sys.energy(z, v)
    imp_loss = 0.0
    damp_loss = 0.0
    t = 0.0
    sampling = samples_per_period > 0
    dt_out = period / samples_per_period if sampling else math.inf
    ts_out: list[float] = [0.0]
    ws_out: list[float] = [float(sys.ref @ z)]
    next_sample = dt_out
    peak_t = [0.0]
    peak_w = [float(sys.ref @ z)]
    cur_max: tuple[float, float] | None = None
    started = False
    last_cross = 0.0
    n_imp = n_ev = 0
    reason = ""
    x_last = float(sys.ref @ z) - w_centre
    wd_last = float(sys.ref @ v)
    h_cap = period / 16

    while not reason:
        st = state_of(active)
        c = st.coefficients(z, v)
        B = st.RV * c[None, :]
        ones = np.ones(c.size, dtype=complex)
        off = st.o_s
        E_phase = sys.energy(z, v)
        h = min(st.h, h_cap)
        chunk = _CHUNK_FIRST
        tau0 = 0.0
        event = None
        while True:
            taus = tau0 + h * np.arange(1, chunk + 1)
            chunk = min(2 * chunk, _CHUNK)
            out = (B @ np.exp(np.outer(st.lam, taus))).real
            out += off[:, None]
            over = out[2:] > st.lim[:, None]
            hit = over.any(axis=0)
            upto = taus.size
            if hit.any():
                first = int(np.argmax(hit))
                a_tau = float(taus[first - 1]) if first else tau0
                b_tau = float(taus[first])
                best = (math.inf, -1)
                for r in np.flatnonzero(over[:, first]):
                    row = 2 + r
                    lo = a_tau
                    o_r = off[row] - st.root_at[r]
                    fa = float((B[row] @ np.exp(st.lam * lo)).real) + o_r
                    if fa >= 0:
                        # at the state's start on the wall (released, or just stuck):
                        # the first point of (a, b) inside is the bracket's left end
                        lo = _inside(B[row], ones, st.lam, o_r, lo, b_tau)
                    tr = lo if math.isnan(lo) else _root(
                        B[row], ones, st.lam, o_r, lo, b_tau, bool(st.kind[r] == 1)
                    )
                    if math.isnan(tr):
                        tr = a_tau
                    if tr < best[0]:
                        best = (tr, int(r))
                event = best
                upto = first + 1
            tg = taus[:upto]
            wg = out[0, :upto]
            wdg = out[1, :upto]
            if event is not None:
                e_t = np.exp(st.lam * event[0])
                tg = np.append(tg[:-1], event[0])
                wg = np.append(wg[:-1], float((B[0] @ e_t).real) + off[0])
                wdg = np.append(wdg[:-1], float((B[1] @ e_t).real) + off[1])
            # peaks (largest maximum per cycle) and up-crossings of the centre
            wd_all = np.concatenate(([wd_last], wdg))
            x_all = np.concatenate(([x_last], wg - w_centre))
            falls = np.flatnonzero((wd_all[:-1] > 0) & (wd_all[1:] <= 0))
            ups = np.flatnonzero((x_all[:-1] < 0) & (x_all[1:] >= 0))
            if falls.size or ups.size:
                tl = np.concatenate(([tau0], tg))
                marks = sorted([(int(i), 0) for i in falls] + [(int(i), 1) for i in ups])
                for i, kind in marks:
                    if kind == 0:
                        if not started:
                            continue
                        cand = max(x_all[i], x_all[i + 1]) + w_centre
                        if cur_max is not None and cand < cur_max[1] - 1e-3 * abs(cand - w_centre):
                            continue
                        tp = _root(
                            -B[1], ones, st.lam, -off[1], float(tl[i]), float(tl[i + 1]), False
                        ) if wd_all[i + 1] < 0 else tl[i + 1]
                        wp = float((B[0] @ np.exp(st.lam * tp)).real) + off[0]
                        if cur_max is None or wp > cur_max[1]:
                            cur_max = (t + tp, wp)
                    else:
                        if started and cur_max is not None:
                            peak_t.append(cur_max[0])
                            peak_w.append(cur_max[1])
                            if len(peak_t) > 2:
                                period = peak_t[-1] - peak_t[-2]
                            if progress is not None:
                                progress(len(peak_t) - 1)
                            if cycles is not None and len(peak_t) - 1 >= cycles:
                                reason = "cycles"
                            if peak_floor is not None and cur_max[1] - w_centre <= peak_floor:
                                reason = "peak_floor"
                        started = True
                        cur_max = None
                        last_cross = t + float(tl[i + 1])
            x_last, wd_last = float(x_all[-1]), float(wd_all[-1])
            tau_end = float(tg[-1])
            if sampling and next_sample <= t + tau_end:
                tt = np.arange(next_sample, t + tau_end + 1e-15, dt_out)
                if tt.size:
                    ws = (B[0] @ np.exp(np.outer(st.lam, tt - t))).real + off[0]
                    ts_out.extend(tt.tolist())
                    ws_out.extend(ws.tolist())
                    next_sample = float(tt[-1]) + dt_out
                    if len(ts_out) > max_samples:
                        ts_out, ws_out = ts_out[::2], ws_out[::2]
                        dt_out *= 2
                        next_sample = ts_out[-1] + dt_out
            tau0 = tau_end
            if not reason:
                if t_end is not None and t + tau0 >= t_end:
                    reason = "t_end"
                elif t + tau0 - last_cross > 20.0 * period:
                    reason = "no_crossing"
                elif wall_time is not None and time.perf_counter() - t_start > wall_time:
                    reason = "wall_time"
            if reason or event is not None:
                break
        Zt = st.state(c, tau0)
        z, v = Zt[:n], Zt[n:]
        t += tau0
        damp_loss += E_phase - sys.energy(z, v)
        if reason:
            break
        assert event is not None  # no reason: the search stopped on an event
        r_ev = event[1]
        k = int(st.gap[r_ev])
        n_ev += 1
        grp = int(sys.group[k])
        before = {int(sys.group[kk]) for kk, _ in active}
        if st.kind[r_ev] == 0:  # impact
            s_ = 1 if sys.G[k] @ z > 0 else -1
            gk = sys.G[k]
            z = z + gk * ((s_ * sys.eps[k] - gk @ z) / (gk @ gk))
            T0 = 0.5 * v @ sys.M @ v
            e_k = float(sys.restitution[k])
            vk = float(gk @ v)
            if abs(vk) < vst[k] or s_ * vk <= 0.0:
                # too slow to rebound (the accumulation rule), or not approaching the wall
                # at all (a wall reached within rounding): the gap stops on it
                e_k = 0.0
            v, held = _impulse(sys, v, sorted(active), k, e_k)
            imp_loss += T0 - 0.5 * v @ sys.M @ v
            n_imp += 1
            active = list(held)
            if e_k == 0.0:
                # the stopped gap's velocity exactly 0 (the impulse leaves rounding)
                mg = sys.Minv @ gk
                v = v - mg * (float(gk @ v) / float(gk @ mg))
                trial = sorted([*active, (k, s_)])
                if wall_force(trial, z, v)[trial.index((k, s_))] <= f_tol[k]:
                    active = trial
            if e_k > 0.0 or (k, s_) not in active:
                if grp not in {int(sys.group[kk]) for kk, _ in active}:
                    intervals[grp].append([t, t])
        else:  # release
            active = [a_ for a_ in active if a_[0] != k]
        after = {int(sys.group[kk]) for kk, _ in active}
        for gi in after - before:
            open_at[gi] = t
        for gi in before - after:
            intervals[gi].append([float(open_at[gi]), t])
            open_at[gi] = np.nan
        wd_new = float(sys.ref @ v)
        if wd_last > 0 >= wd_new and started:
            # the reference's rate reverses at the event itself: a maximum there
            w_ev = float(sys.ref @ z)
            if cur_max is None or w_ev > cur_max[1]:
                cur_max = (t, w_ev)
        wd_last = wd_new
        if n_ev >= max_events:
            reason = "max_events"
    for gi in range(J):
        if not np.isnan(open_at[gi]):
            intervals[gi].append([float(open_at[gi]), t])
    return ExactRun(
        t=frozen_array(ts_out),
        w=frozen_array(ws_out),
        peak_t=frozen_array(peak_t),
        peak_w=frozen_array(peak_w),
        intervals=tuple(frozen_array(np.array(iv, float).reshape(-1, 2)) for iv in intervals),
        energy0=E0,
        energy_end=sys.energy(z, v),
        impact_loss=float(imp_loss),
        damping_loss=float(damp_loss),
        n_impacts=n_imp,
        n_events=n_ev,
        stop_reason=reason,
        t_end=t,
        run_time_s=time.perf_counter() - t_start,
        z_end=frozen_array(z),
        v_end=frozen_array(v),
    )


#: Stiffness added to every free gap, relative to the structure's own stiffness on it, so
#: that a state in which released joints form a mechanism (``k0 = 0``) stays statically
#: stable: the mechanism's period is then 10^4 times the structure's, far longer than any
#: decay simulated, so it does not change the motion measurably.
MECHANISM_SPRING = 1e-8


def gap_system(cb, damping: np.ndarray, jf, groups) -> GapSystem:
    """The :class:`GapSystem` of a Craig-Bampton model: every clearance entry a box gap.

    A pin in a round hole (two translations with one ``eps``) becomes its square: each
    translation keeps its ``eps`` independently (the exact method needs plane walls).
    """
    nr = cb.n_r
    K = np.array(cb.K, dtype=float)
    idx = np.arange(nr)
    K[idx, idx] += np.asarray(jf.k0, dtype=float) + MECHANISM_SPRING * np.diag(K)[:nr]
    G = np.eye(cb.nz)[:nr]
    grp = np.zeros(nr, dtype=int)
    for p, ent in enumerate(groups):
        grp[np.asarray(ent, int)] = p
    return GapSystem(
        np.asarray(cb.M), K, damping, np.asarray(cb.gravity), G, np.asarray(jf.eps),
        np.asarray(jf.restitution), np.asarray(cb.ref), grp,
    )  # fmt: skip


def simulate_exact(
    model,
    mode: int = 1,
    amplitude: float | None = None,
    t_end: float | None = None,
    cycles: int | None = None,
    n_modes: int | None = None,
    wall_time: float | None = None,
    progress: bool = False,
    *,
    peak_floor: float | None = None,
    samples_per_cycle: int = 32,
    max_samples: int = 200_000,
    max_events: int = 2_000_000,
):
    """Exact event-driven reference of a model whose joints are gaps with rigid contact.

    The same Craig-Bampton model, damping, initial shape and cycle extraction as
    :func:`jointnet.sim.structure.simulate`, with the penalty contact replaced by rigid
    walls and Newton restitution (module notes). Friction is not modelled (a
    small-clearance joint's Coulomb friction, or a constricted joint's micro-slip, make
    the model refuse the method), nor round holes (box gaps, :func:`gap_system`).

    Parameters
    ----------
    model : Model or path
    mode, amplitude, t_end, cycles, n_modes, wall_time, progress :
        As :func:`jointnet.sim.structure.simulate`.
    peak_floor : float, optional
        Stop below this peak about the centre (m); default ``analysis.amplitude_floor``,
        else ``DEFAULT_FLOOR`` of the start.
    samples_per_cycle, max_samples : int
        Output samples.
    max_events : int
        Stop after this many impacts and releases (stop reason ``max_events``).

    Returns
    -------
    TimeHistory
        ``settings["method"] = "exact"``, with the energy balance (``energy0_J``,
        ``impact_loss_J``, ``damping_loss_J``, ``energy_end_J``, ``balance_error``) and
        the counts of impacts and events.
    """
    from pathlib import Path

    from jointnet.sim.history import history_from
    from jointnet.sim.joint_forces import CONTACT_FREQ_TOL
    from jointnet.sim.setup import DEFAULT_FLOOR, _amplitude, _setup

    if isinstance(model, str | Path):
        from jointnet.io import load

        model = load(model)
    if not isinstance(mode, int | np.integer) or isinstance(mode, bool) or mode < 1:
        raise InputError(f"must be a positive integer, got {mode!r}", item="mode")
    amp = _amplitude(model, amplitude)
    n_cyc = int(model.analysis.cycles if cycles is None else cycles)
    if n_cyc < 1:
        raise InputError(f"must be >= 1, got {n_cyc}", item="cycles")
    t0 = time.perf_counter()
    st = _setup(model, int(mode), amp, n_modes, None, CONTACT_FREQ_TOL, constricted="rigid")
    if st.jf.has_friction:
        raise InputError(
            "the exact method has no friction (a small_clearance joint's Coulomb friction): "
            "use the penalty method",
            file=str(model.source) if model.source else None,
            item="method",
        )
    cb = st.cb
    if cb.n_r == 0:
        raise InputError("no clearance joint: nothing to simulate exactly", item="method")
    gs = gap_system(cb, st.C, st.jf, st.joint_entries)
    floor = model.analysis.amplitude_floor if peak_floor is None else peak_floor
    if floor is None:
        floor = DEFAULT_FLOOR * abs(amp - st.w_centre)
    period = 2 * math.pi / st.omega_contact
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_cyc, unit="cycle", leave=False)
    setup_s = time.perf_counter() - t0
    try:
        run = integrate_exact(
            gs, st.z0, w_centre=st.w_centre, cycles=n_cyc, t_end=t_end, peak_floor=floor,
            max_events=max_events, wall_time=wall_time, samples_per_period=samples_per_cycle,
            max_samples=max_samples, period_hint=period,
            progress=(lambda k: bar.update(1)) if bar is not None else None,
        )  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    in_contact = np.array(
        [iv.size > 0 and abs(iv[-1, 1] - run.t_end) <= 1e-12 * max(1.0, run.t_end)
         for iv in run.intervals], dtype=bool,
    )  # fmt: skip
    settings = {
        "method": "exact",
        "n_modes": cb.n_modes,
        "n_joint_dofs": cb.n_r,
        "nz": cb.nz,
        "zeta_structural": st.zeta_sl,
        "restitution": np.asarray(st.jf.restitution).tolist(),
        "mechanism_spring": MECHANISM_SPRING,
        "stick_velocity": STICK_VELOCITY,
        "grid_per_period": GRID_PER_PERIOD,
        "amplitude": amp,
        "n_impacts": run.n_impacts,
        "n_events": run.n_events,
        "energy0_J": run.energy0,
        "impact_loss_J": run.impact_loss,
        "damping_loss_J": run.damping_loss,
        "energy_end_J": run.energy_end,
        "balance_error": run.balance_error,
        "t_final_s": run.t_end,
        "setup_s": setup_s,
        "integrator": "exact",
        "contact_hardness": None,
        "contact_freq_error": 0.0,
        "friction_not_modelled": list(st.friction_missing),
    }
    reason = run.stop_reason
    return history_from(
        int(mode), run.t, run.w, run.peak_t, run.peak_w, st.w_centre, st.joint_names,
        list(run.intervals), in_contact, st.omega_contact / (2 * math.pi), settings,
        run.run_time_s, run.n_events, reason == "wall_time", reason,
    )  # fmt: skip
