"""The event loop of the exact reference: :func:`integrate_exact` of a :class:`GapSystem`.

From one event to the next, each contact state is propagated by its exact modal solution
(:class:`jointnet.sim.gaps._State`); impacts, sticking and releases are located on it and
applied (:func:`_impulse`); peaks, cycles, samples and contact intervals are recorded on
the way. The equations, the event rules and the tolerances are in the notes of
:mod:`jointnet.sim.exact`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.sim._gap1 import _inside, _root
from jointnet.sim.gaps import FORCE_TOL, GRID_PER_PERIOD, POS_TOL, GapSystem, _State

__all__ = [
    "ExactRun", "integrate_exact", "STICK_VELOCITY", "ACCUMULATION_FRACTION",
    "EXACT_STOP_REASONS",
]

#: Impacts slower than this fraction of ``omega_1 eps`` stick (the accumulation rule),
#: whatever the sign of the wall force (the grazing rule; :mod:`jointnet.sim.exact`).
STICK_VELOCITY = 1e-6
#: A rebound sequence that would accumulate within this fraction of the fastest period of
#: the contact state is collapsed into sticking (the Zeno rule; :mod:`jointnet.sim.exact`).
ACCUMULATION_FRACTION = 1e-3
#: Values of :attr:`ExactRun.stop_reason`.
EXACT_STOP_REASONS = ("cycles", "t_end", "peak_floor", "max_events", "wall_time", "no_crossing")
#: Grid points evaluated at once: the first block after an event, and the largest.
_CHUNK_FIRST = 32
_CHUNK = 256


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
    accumulation_loss : float
        The part of ``impact_loss`` taken by the Zeno rule (J): at each collapsed rebound
        sequence, the kinetic energy its rebounds would have dissipated after the first
        impact (``e^2`` of the first impact's relative kinetic energy).
    n_impacts, n_events : int
    n_collapsed, n_grazing : int
        Rebound sequences collapsed by the Zeno rule; slow impacts held by the grazing
        rule although the wall force was tensile (:mod:`jointnet.sim.exact`).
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
    accumulation_loss: float
    n_collapsed: int
    n_grazing: int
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
    """Post-impact velocity and the gaps that stay held (:mod:`jointnet.sim.exact`: impact)."""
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
    """Integrate a :class:`GapSystem` exactly from ``(z0, v0)`` (:mod:`jointnet.sim.exact`).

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
        Impact speed below which a gap sticks (:mod:`jointnet.sim.exact` notes), gap units
        per s; default :data:`STICK_VELOCITY` ``omega eps``.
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
    if cycles is None and t_end is None and peak_floor is None:
        raise InputError("needs cycles, t_end or peak_floor", item="cycles")
    loop = _ExactLoop(
        sys, z0, v0, w_centre, period_hint, v_stick, samples_per_period, max_samples
    )
    loop.stops(cycles, t_end, peak_floor, max_events, wall_time, t_start, progress)
    return loop.run(t_start)


class _ExactLoop:
    """The state of one :func:`integrate_exact` run, and its stages.

    :meth:`run` goes from event to event: :meth:`_phase` propagates one contact state
    (:meth:`_first_event` on its grid, :meth:`_peaks` and :meth:`_samples` on the way)
    and :meth:`_apply_event` applies the event that ends it.
    """

    def __init__(
        self, sys: GapSystem, z0, v0, w_centre: float, period_hint: float | None,
        v_stick: float | None, samples_per_period: int, max_samples: int,
    ) -> None:
        self.sys = sys
        n = sys.n
        self.z = np.array(z0, dtype=float).reshape(n)
        self.v = np.zeros(n) if v0 is None else np.array(v0, dtype=float).reshape(n)
        kdiag = np.einsum("ij,jk,ik->i", sys.G, sys.K, sys.G)
        self.f_tol = FORCE_TOL * np.maximum(np.abs(kdiag), 1e-300) * sys.eps
        self.p_tol = POS_TOL * sys.eps
        self.cache: dict[tuple, _State] = {}
        free0 = self.state_of(())
        lam_im = np.abs(free0.lam.imag)
        slow = float(np.min(lam_im[lam_im > 0], initial=0.0))
        period = period_hint if period_hint is not None else (2 * math.pi / slow if slow else 1.0)
        omega = 2 * math.pi / period
        self.vst = (
            STICK_VELOCITY * omega * sys.eps if v_stick is None else np.full(sys.n_gaps, v_stick)
        )
        self.period = period
        self.h_cap = period / 16
        self.w_centre = w_centre
        self._initial_contacts()
        z, v = self.z, self.v
        self.E0 = sys.energy(z, v)
        self.imp_loss = 0.0
        self.damp_loss = 0.0
        self.acc_loss = 0.0
        self.at_start = False  # the last event at its state's start (tau = 0)
        self.n_collapsed = self.n_grazing = 0
        self.t = 0.0
        self.sampling = samples_per_period > 0
        self.dt_out = period / samples_per_period if self.sampling else math.inf
        self.max_samples = max_samples
        self.ts_out: list[float] = [0.0]
        self.ws_out: list[float] = [float(sys.ref @ z)]
        self.next_sample = self.dt_out
        self.peak_t = [0.0]
        self.peak_w = [float(sys.ref @ z)]
        self.cur_max: tuple[float, float] | None = None
        self.started = False
        self.last_cross = 0.0
        self.n_imp = self.n_ev = 0
        self.reason = ""
        self.x_last = float(sys.ref @ z) - w_centre
        self.wd_last = float(sys.ref @ v)

    def stops(self, cycles, t_end, peak_floor, max_events, wall_time, t_start, progress) -> None:
        """The stop rules (as :func:`integrate_exact`'s arguments) and the progress call."""
        self.cycles, self.t_end, self.peak_floor = cycles, t_end, peak_floor
        self.max_events, self.wall_time, self.t_start = max_events, wall_time, t_start
        self.progress = progress

    def state_of(self, active) -> _State:
        key = tuple(sorted(active))
        st = self.cache.get(key)
        if st is None:
            st = _State(self.sys, key, self.p_tol, self.f_tol)
            self.cache[key] = st
        return st

    def wall_force(self, active, z_, v_) -> np.ndarray:
        """``s mu`` of each held gap in sorted order (> 0: the wall pulls)."""
        sys = self.sys
        st_ = self.state_of(active)
        mu = st_.mu_rows @ (sys.C @ v_ + sys.K @ z_ - sys.f)
        return np.array([s_ for _, s_ in st_.active]) * mu

    def _initial_contacts(self) -> None:
        """Gaps at or beyond a wall put on it, and held if the structure presses them on it."""
        sys, z, v = self.sys, self.z, self.v
        g = sys.G @ z
        active: list[tuple[int, int]] = [
            (int(k), 1 if g[k] > 0 else -1)
            for k in np.flatnonzero(np.abs(g) >= sys.eps * (1 - 1e-9))
        ]
        for k, s_ in active:
            gk = sys.G[k]
            z = z + gk * ((s_ * sys.eps[k] - gk @ z) / (gk @ gk))
        while active:
            srt = sorted(active)
            bad = np.flatnonzero(self.wall_force(srt, z, v) > 0)
            if not bad.size:
                break
            active = [a_ for i, a_ in enumerate(srt) if i not in set(bad.tolist())]
        if active:
            GA = sys.G[[k for k, _ in sorted(active)]]
            v = v - GA.T @ np.linalg.lstsq(GA @ GA.T, GA @ v, rcond=None)[0]
        J = int(np.max(sys.group, initial=-1)) + 1
        self.open_at = np.full(J, np.nan)
        self.intervals: list[list[list[float]]] = [[] for _ in range(J)]
        for k, _s in active:
            self.open_at[sys.group[k]] = 0.0
        self.z, self.v, self.active = z, v, active

    def run(self, t_start: float) -> ExactRun:
        """Event to event until a stop; the :class:`ExactRun`."""
        while not self.reason:
            self._phase()
        sys, z, v, t = self.sys, self.z, self.v, self.t
        intervals, open_at = self.intervals, self.open_at
        for gi in range(open_at.size):
            if not np.isnan(open_at[gi]):
                intervals[gi].append([float(open_at[gi]), t])
        return ExactRun(
            t=frozen_array(self.ts_out),
            w=frozen_array(self.ws_out),
            peak_t=frozen_array(self.peak_t),
            peak_w=frozen_array(self.peak_w),
            intervals=tuple(frozen_array(np.array(iv, float).reshape(-1, 2)) for iv in intervals),
            energy0=self.E0,
            energy_end=sys.energy(z, v),
            impact_loss=float(self.imp_loss),
            damping_loss=float(self.damp_loss),
            n_impacts=self.n_imp,
            n_events=self.n_ev,
            accumulation_loss=float(self.acc_loss),
            n_collapsed=self.n_collapsed,
            n_grazing=self.n_grazing,
            stop_reason=self.reason,
            t_end=t,
            run_time_s=time.perf_counter() - t_start,
            z_end=frozen_array(z),
            v_end=frozen_array(v),
        )

    def _phase(self) -> None:
        """One contact state, from the current state to its first event or a stop."""
        sys, n = self.sys, self.sys.n
        st = self.state_of(self.active)
        c = st.coefficients(self.z, self.v)
        B = st.RV * c[None, :]
        ones = np.ones(c.size, dtype=complex)
        off = st.o_s
        E_phase = sys.energy(self.z, self.v)
        h = min(st.h, self.h_cap)
        chunk = _CHUNK_FIRST
        tau0 = 0.0
        t = self.t
        while True:
            taus = tau0 + h * np.arange(1, chunk + 1)
            chunk = min(2 * chunk, _CHUNK)
            out = (B @ np.exp(np.outer(st.lam, taus))).real
            out += off[:, None]
            event, upto = self._first_event(st, B, ones, off, out, taus, tau0)
            tg = taus[:upto]
            wg = out[0, :upto]
            wdg = out[1, :upto]
            if event is not None:
                e_t = np.exp(st.lam * event[0])
                tg = np.append(tg[:-1], event[0])
                wg = np.append(wg[:-1], float((B[0] @ e_t).real) + off[0])
                wdg = np.append(wdg[:-1], float((B[1] @ e_t).real) + off[1])
            self._peaks(st, B, ones, off, tg, wg, wdg, tau0)
            tau_end = float(tg[-1])
            self._samples(st, B, off, tau_end)
            tau0 = tau_end
            if not self.reason:
                if self.t_end is not None and t + tau0 >= self.t_end:
                    self.reason = "t_end"
                elif t + tau0 - self.last_cross > 20.0 * self.period:
                    self.reason = "no_crossing"
                elif (
                    self.wall_time is not None
                    and time.perf_counter() - self.t_start > self.wall_time
                ):
                    self.reason = "wall_time"
            if self.reason or event is not None:
                break
        Zt = st.state(c, tau0)
        self.z, self.v = Zt[:n], Zt[n:]
        self.t = t + tau0
        self.damp_loss += E_phase - sys.energy(self.z, self.v)
        if self.reason:
            return
        assert event is not None  # no reason: the search stopped on an event
        self.at_start = tau0 == 0.0
        self._apply_event(st, event[1])
        if self.n_ev >= self.max_events:
            self.reason = "max_events"

    @staticmethod
    def _first_event(st: _State, B, ones, off, out, taus, tau0) -> tuple[tuple | None, int]:
        """The first event on a grid block ``(tau, row)`` or None, and the points up to it."""
        over = out[2:] > st.lim[:, None]
        hit = over.any(axis=0)
        if not hit.any():
            return None, taus.size
        first = int(np.argmax(hit))
        a_tau = float(taus[first - 1]) if first else tau0
        b_tau = float(taus[first])
        best = (math.inf, -1)
        for r in np.flatnonzero(over[:, first]):
            row = 2 + r
            lo = a_tau
            o_r = off[row] - st.root_at[r]
            fa = float((B[row] @ np.exp(st.lam * lo)).real) + o_r
            tol = float(st.lim[r] - st.root_at[r])
            if fa > -tol:
                # on the wall to within its tolerance (the state's start after an impact
                # or a release): the bracket's left end is the first point of (a, b)
                # inside by more than the tolerance (else a root at the rounding of the
                # start would be taken: the grazing re-contacts of the module notes)
                lo = _inside(B[row], ones, st.lam, o_r + tol, lo, b_tau)
            tr = lo if math.isnan(lo) else _root(
                B[row], ones, st.lam, o_r, lo, b_tau, bool(st.kind[r] == 1)
            )
            if math.isnan(tr):
                tr = a_tau
            if tr < best[0]:
                best = (tr, int(r))
        return best, first + 1

    def _peaks(self, st: _State, B, ones, off, tg, wg, wdg, tau0: float) -> None:
        """Peaks (largest maximum per cycle) and up-crossings of the centre on the points."""
        w_centre, t = self.w_centre, self.t
        wd_all = np.concatenate(([self.wd_last], wdg))
        x_all = np.concatenate(([self.x_last], wg - w_centre))
        falls = np.flatnonzero((wd_all[:-1] > 0) & (wd_all[1:] <= 0))
        ups = np.flatnonzero((x_all[:-1] < 0) & (x_all[1:] >= 0))
        if falls.size or ups.size:
            tl = np.concatenate(([tau0], tg))
            marks = sorted([(int(i), 0) for i in falls] + [(int(i), 1) for i in ups])
            for i, kind in marks:
                if kind == 0:
                    if not self.started:
                        continue
                    cur_max = self.cur_max
                    cand = max(x_all[i], x_all[i + 1]) + w_centre
                    if cur_max is not None and cand < cur_max[1] - 1e-3 * abs(cand - w_centre):
                        continue
                    tp = _root(
                        -B[1], ones, st.lam, -off[1], float(tl[i]), float(tl[i + 1]), False
                    ) if wd_all[i + 1] < 0 else tl[i + 1]
                    wp = float((B[0] @ np.exp(st.lam * tp)).real) + off[0]
                    if cur_max is None or wp > cur_max[1]:
                        self.cur_max = (t + tp, wp)
                else:
                    self._up_crossing(t + float(tl[i + 1]))
        self.x_last, self.wd_last = float(x_all[-1]), float(wd_all[-1])

    def _up_crossing(self, t_cross: float) -> None:
        """A cycle boundary at ``t_cross`` (s): the cycle's peak recorded, the stops checked."""
        cur_max, peak_t = self.cur_max, self.peak_t
        if self.started and cur_max is not None:
            peak_t.append(cur_max[0])
            self.peak_w.append(cur_max[1])
            if len(peak_t) > 2:
                self.period = peak_t[-1] - peak_t[-2]
            if self.progress is not None:
                self.progress(len(peak_t) - 1)
            if self.cycles is not None and len(peak_t) - 1 >= self.cycles:
                self.reason = "cycles"
            if self.peak_floor is not None and cur_max[1] - self.w_centre <= self.peak_floor:
                self.reason = "peak_floor"
        self.started = True
        self.cur_max = None
        self.last_cross = t_cross

    def _samples(self, st: _State, B, off, tau_end: float) -> None:
        """Uniform samples of the reference up to ``t + tau_end``, thinned beyond the bound."""
        t = self.t
        if self.sampling and self.next_sample <= t + tau_end:
            tt = np.arange(self.next_sample, t + tau_end + 1e-15, self.dt_out)
            if tt.size:
                ws = (B[0] @ np.exp(np.outer(st.lam, tt - t))).real + off[0]
                self.ts_out.extend(tt.tolist())
                self.ws_out.extend(ws.tolist())
                self.next_sample = float(tt[-1]) + self.dt_out
                if len(self.ts_out) > self.max_samples:
                    self.ts_out, self.ws_out = self.ts_out[::2], self.ws_out[::2]
                    self.dt_out *= 2
                    self.next_sample = self.ts_out[-1] + self.dt_out

    def _accumulates(self, st: _State, z, v_stop, held_stop, k: int, s_: int, vk: float,
                     e_k: float) -> bool:
        """The Zeno rule (:mod:`jointnet.sim.exact`): would gap ``k``'s rebounds at speed
        ``vk`` accumulate within ``ACCUMULATION_FRACTION`` of ``st``'s fastest period?

        ``v_stop, held_stop``: the velocity and held gaps after a plastic impact. The gap's
        acceleration is taken with it free and ``held_stop`` held (the state its
        rebounds fly in), at the stopped velocity; ``s_ a > 0`` presses it on the wall.
        """  # fmt: skip
        sys = self.sys
        F = sys.f - sys.K @ z - sys.C @ v_stop
        if held_stop:
            sh = self.state_of(held_stop)
            F = F - sys.G[[kk for kk, _ in sh.active]].T @ (sh.mu_rows @ F)
        a_k = s_ * float(sys.G[k] @ (sys.Minv @ F))
        if not a_k > 0.0:
            return False
        t_acc = 2.0 * e_k * abs(vk) / ((1.0 - e_k) * a_k) if e_k < 1.0 else math.inf
        return t_acc <= ACCUMULATION_FRACTION * st.h * GRID_PER_PERIOD

    def _grazes(self, trial, k: int, s_: int, z, v) -> bool:
        """The grazing rule (:mod:`jointnet.sim.exact`): would gap ``k``, at rest on its
        wall with a tensile wall force ``mu_0`` that falls at the rate ``-mu_1``, leave
        it by less than its position tolerance, ``(2/3) W mu_0^3 / mu_1^2 <= POS_TOL
        eps_k``? ``W``: the gap's inverse effective mass with the others of ``trial``
        held; ``mu_0, mu_1`` from the held state ``trial``'s own solution."""
        sys = self.sys
        sh = self.state_of(trial)
        i = sh.active.index((k, s_))
        row = 2 + 2 * sh.free.size + i
        B = sh.RV[row] * sh.coefficients(z, v)
        mu0 = float(B.sum().real) + float(sh.o_s[row])
        mu1 = float((B * sh.lam).sum().real)
        if not (mu0 > 0.0 and mu1 < 0.0):
            return False
        GA = sys.G[[kk for kk, _ in sh.active]]
        w_k = 1.0 / float(np.linalg.inv(GA @ sys.Minv @ GA.T)[i, i])
        return (2.0 / 3.0) * w_k * mu0**3 / mu1**2 <= self.p_tol[k]

    def _apply_event(self, st: _State, r_ev: int) -> None:
        """The impact (with sticking) or release of event row ``r_ev``, at the current state."""
        sys, z, v, t, active = self.sys, self.z, self.v, self.t, self.active
        intervals, open_at = self.intervals, self.open_at
        k = int(st.gap[r_ev])
        self.n_ev += 1
        grp = int(sys.group[k])
        before = {int(sys.group[kk]) for kk, _ in active}
        if st.kind[r_ev] == 0:  # impact
            s_ = 1 if sys.G[k] @ z > 0 else -1
            gk = sys.G[k]
            z = z + gk * ((s_ * sys.eps[k] - gk @ z) / (gk @ gk))
            T0 = 0.5 * v @ sys.M @ v
            e_k = float(sys.restitution[k])
            vk = float(gk @ v)
            slow = abs(vk) < self.vst[k] or s_ * vk <= 0.0
            if slow:
                # too slow to rebound (the accumulation rule), or not approaching the wall
                # at all (a wall reached within rounding): the gap stops on it
                e_k = 0.0
            v_stop, held_stop = _impulse(sys, v, sorted(active), k, 0.0)
            if e_k > 0.0 and self._accumulates(st, z, v_stop, held_stop, k, s_, vk, e_k):
                # the Zeno rule: the rebounds would accumulate at once; the gap sticks
                e_k = 0.0
                self.n_collapsed += 1
                # what the rebounds after the first would have dissipated
                v_reb = _impulse(sys, v, sorted(active), k, float(sys.restitution[k]))[0]
                self.acc_loss += 0.5 * (v_reb @ sys.M @ v_reb - v_stop @ sys.M @ v_stop)
            v, held = (v_stop, held_stop) if e_k == 0.0 else _impulse(
                sys, v, sorted(active), k, e_k
            )
            self.imp_loss += T0 - 0.5 * v @ sys.M @ v
            self.n_imp += 1
            active = list(held)
            if e_k == 0.0:
                # the stopped gap's velocity exactly 0 (the impulse leaves rounding)
                mg = sys.Minv @ gk
                v = v - mg * (float(gk @ v) / float(gk @ mg))
                trial = sorted([*active, (k, s_)])
                tensile = self.wall_force(trial, z, v)[trial.index((k, s_))] > self.f_tol[k]
                # (or the gap re-met its wall at the very start of its free state)
                if slow and tensile and (self.at_start or self._grazes(trial, k, s_, z, v)):
                    # the grazing rule: the flight it would start stays within the
                    # position tolerance of the wall; the gap is held
                    self.n_grazing += 1
                    tensile = False
                if not tensile:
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
        if self.wd_last > 0 >= wd_new and self.started:
            # the reference's rate reverses at the event itself: a maximum there
            w_ev = float(sys.ref @ z)
            if self.cur_max is None or w_ev > self.cur_max[1]:
                self.cur_max = (t, w_ev)
        self.wd_last = wd_new
        self.z, self.v, self.active = z, v, active
