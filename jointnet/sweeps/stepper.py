r"""Many samples of one mode's decay stepped in lockstep, and the per-sample results.

:func:`step_many` steps samples that share one force law (friction, restitution, damping
and amplitude samples: the law depends on the clearances and the structure only) together,
one numpy pass over the samples per cycle. It is
:func:`jointnet.decay.structure.step_decay` cycle for cycle, with the scalar Python loop
turned into array operations over the samples still moving:

- period, energy and force of the shared law at every sample's peak (vectorised
  :mod:`jointnet.decay.force_law`);
- Eqs. (23)/(25) friction, (37) gravity and the structural loss per sample and joint;
- the impact drop of Eq. (32) with its per-joint contact fractions ``tau_j`` (the same
  crossing rule: joints stop adding as the peak falls through their ``eps_ref``);
- measured drop tables (docs/theory.md §4b) as per-sample piecewise-linear segments
  (:class:`_Segments`: a restitution sample's blend of the grid tables is formed once, on
  the union of their levels), each sample and joint keeping its current segment, which
  only moves down as the peaks fall: a cycle's lookup is a compare and a multiply-add;
- the next peak from ``V(W^i) + D F(\bar W) = (1 - x) V(W)`` by a vectorised safeguarded
  Newton iteration (the scalar stepper solves the same equation; the roots agree to
  rounding, tested).

Samples whose inputs use the effective-length closure of Eq. (21) (``k_alpha``) or whose
laws differ go through :func:`step_decay` one by one (:func:`metrics_from_decay`); both
paths return the same :class:`Metrics` fields.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from jointnet.decay.force_law import ForceLaw, force, peak_for_energy, period, potential_energy
from jointnet.decay.structure import (
    Decay,
    ModeDecayInput,
    _constricted_loss,
    _ConstrictedGroup,
    step_decay,
)

__all__ = [
    "Metrics",
    "Batch",
    "batch_from_inputs",
    "step_many",
    "metrics_from_decay",
    "lockstep_ok",
    "STOP_REASONS",
]

STOP_REASONS = ("ended", "cycles", "peak_floor", "no_loss", "max_cycles")
_NEWTON_MAX = 60


@dataclass
class Metrics:
    """Per-sample results (one entry per sample; ``[s, j]`` arrays per sample and joint).

    Attributes
    ----------
    peak0, t50, t10, f_first, f_last, t_end, peak_end : ndarray (n,)
        m, s, s, Hz, Hz, s, m.
    n_cycles : ndarray of int (n,)
    stop : ndarray of int (n,)
        Index into :data:`STOP_REASONS`.
    energy : ndarray (n, 4)
        Energy dissipated by friction, impact, gravity and structural damping (J).
    eps_ref, switch_t : ndarray (n, J)
        Contact points (m) and when each joint stops making contact (s, nan: never in
        contact or still in contact at the end).
    e_friction, e_impact, e_gravity : ndarray (n, J)
        Energy each joint dissipated (J).
    envelope : ndarray (n, G)
        ``W(t) / W0`` on the sweep's time grid (nan after a cycle-limited end).
    """

    peak0: np.ndarray
    t50: np.ndarray
    t10: np.ndarray
    f_first: np.ndarray
    f_last: np.ndarray
    t_end: np.ndarray
    peak_end: np.ndarray
    n_cycles: np.ndarray
    stop: np.ndarray
    energy: np.ndarray
    eps_ref: np.ndarray
    switch_t: np.ndarray
    e_friction: np.ndarray
    e_impact: np.ndarray
    e_gravity: np.ndarray
    envelope: np.ndarray

    @staticmethod
    def concat(parts: list[Metrics]) -> Metrics:
        return Metrics(
            **{
                f: np.concatenate([getattr(p, f) for p in parts])
                for f in Metrics.__dataclass_fields__
            }
        )


def lockstep_ok(inps: list[ModeDecayInput]) -> bool:
    """The inputs can be stepped together: one law object, no Eq. (21) closures, the
    same measured impact tables (or none; inputs whose tables differ, a restitution
    sample of a measured joint, go through :func:`step_decay`), and the force law's
    period or one collective period factor they share (a single-clearance mode that
    steps with a corrected period, measured or projected,
    ``ModeDecayInput.period_source``, goes through :func:`step_decay` too)."""
    first = inps[0]
    return all(
        i.law is first.law
        and (i._period is None or (i._coll is not None and i._period is first._period))
        and i._solved[0].size == 0
        and np.array_equal(i.eps_ref, first.eps_ref)
        and _same_tables(i, first)
        for i in inps
    )


def _same_tables(a: ModeDecayInput, b: ModeDecayInput) -> bool:
    ta, tb = a._tab, b._tab
    if ta is tb:
        return True
    return (
        np.array_equal(ta.index, tb.index)
        and np.array_equal(ta.rho, tb.rho)
        and np.array_equal(ta.drop, tb.drop)
        and np.array_equal(ta.eps_ref, tb.eps_ref)
    )


def _slope(law, x):
    return law.stiffness[np.searchsorted(law.breakpoints, x, side="left")]


def _dead(law) -> float:
    fb = law.force_at_breakpoints
    zero = np.flatnonzero(fb == 0.0)
    return float(law.breakpoints[zero[-1]]) if zero.size else 0.0


def _next_peaks(law, dead, w, v, fw, x, dsum):
    """Vectorised ``V(w2) + dsum F((w + w2)/2) = (1 - x) V(w)`` (see step_decay's _next_peak)."""
    target = (1.0 - x) * v
    w2 = np.full(w.size, dead)
    fbar = np.zeros(w.size)
    plain = dsum == 0.0
    ok = plain & (target > 0.0)
    if ok.any():
        w2[ok] = peak_for_energy(law, target[ok])
    imp = np.flatnonzero(~plain)
    if imp.size:
        wi, ti, di = w[imp], target[imp], dsum[imp]
        f_dead = np.atleast_1d(force(law, 0.5 * (wi + dead)))
        gone = ti - di * f_dead <= 0.0
        fbar[imp[gone]] = f_dead[gone]
        live = np.flatnonzero(~gone)
        if live.size:
            wi, ti, di = wi[live], ti[live], di[live]
            e0 = ti - di * np.atleast_1d(force(law, wi))
            lo = np.full(wi.size, dead)
            pos = e0 > 0.0
            if pos.any():
                lo[pos] = np.maximum(dead, peak_for_energy(law, e0[pos]))
            hi = wi.copy()
            cur = lo.copy()
            todo = np.arange(wi.size)
            for _ in range(_NEWTON_MAX):
                if not todo.size:
                    break
                c, ww, dd, tt = cur[todo], wi[todo], di[todo], ti[todo]
                mid = 0.5 * (ww + c)
                g = (
                    np.atleast_1d(potential_energy(law, c))
                    + dd * np.atleast_1d(force(law, mid))
                    - tt
                )
                lo_t = np.where(g < 0.0, c, lo[todo])
                hi_t = np.where(g > 0.0, c, hi[todo])
                lo[todo], hi[todo] = lo_t, hi_t
                slope = np.atleast_1d(force(law, c)) + 0.5 * dd * _slope(law, mid)
                with np.errstate(divide="ignore", invalid="ignore"):
                    wn = np.where(slope > 0.0, c - g / slope, np.inf)
                wn = np.where((lo_t <= wn) & (wn <= hi_t), wn, 0.5 * (lo_t + hi_t))
                done = (g == 0.0) | (np.abs(wn - c) <= 4e-16 * ww)
                cur[todo] = np.where(g == 0.0, c, wn)
                todo = todo[~done]
            w2[imp[live]] = cur
            fbar[imp[live]] = np.atleast_1d(force(law, 0.5 * (wi + cur)))
    return w2, fbar


@dataclass(frozen=True)
class _Segments:
    """Measured drop tables of every sample and joint as piecewise-linear segments.

    Joint ``t``'s levels ``U[t]`` are the union of its tables' (each table linear between
    its levels and held outside, so a blend of them is exact on the union:
    :func:`jointnet.impact.law.blend_drops`). Segment ``k`` of ``P + 1`` holds
    ``eps_ref U[k-1] <= W < eps_ref U[k]`` (``k = 0``: below the first level, ``k = P``:
    above the last, both held); on it the drop per cycle is ``D0 + B (W - W0)`` (m).
    ``D0``, ``B`` are ``(n, t, P + 1)`` per sample (restitution samples, the weights fixed
    per sample) or ``(1, t, P + 1)`` shared; ``LO`` and ``W0`` ``(t, P + 1)`` (m).
    """

    D0: np.ndarray
    B: np.ndarray
    W0: np.ndarray
    LO: np.ndarray
    shared: bool

    @classmethod
    def of(cls, sets: list, weights: np.ndarray | None) -> _Segments:
        """From :class:`~jointnet.decay.structure._DropTables` with the same joints and
        each sample's and joint's weights ``(n, t, len(sets))`` on them (None: one set,
        shared by every sample)."""
        first = sets[0]
        eps = np.asarray(first.eps_ref, dtype=float)
        t = eps.size

        def levels(tb, q):
            r, d = tb.rho[q], tb.drop[q]
            keep = np.concatenate(([True], np.diff(r) > 0))  # the padded levels dropped
            return r[keep], d[keep]

        us = [np.unique(np.concatenate([levels(tb, q)[0] for tb in sets])) for q in range(t)]
        P = max(u.size for u in us)
        U = np.array([np.pad(u, (0, P - u.size), mode="edge") for u in us])
        vals = np.empty((len(sets), t, P))
        for g, tb in enumerate(sets):
            for q in range(t):
                r, d = levels(tb, q)
                vals[g, q] = np.interp(U[q], r, d)
        D = vals[:1] if weights is None else np.einsum("stg,gtp->stp", weights, vals)
        span = np.diff(U, axis=1)
        ok = span > 0
        b = np.where(ok, np.diff(D, axis=2) / np.where(ok, span, 1.0), 0.0)
        m = D.shape[0]
        D0 = np.concatenate([D[:, :, :1], D], axis=2) * eps[None, :, None]
        B = np.concatenate([np.zeros((m, t, 1)), b, np.zeros((m, t, 1))], axis=2)
        Ue = U * eps[:, None]
        W0 = np.concatenate([np.zeros((t, 1)), Ue], axis=1)
        LO = np.concatenate([np.full((t, 1), -np.inf), Ue], axis=1)
        return cls(D0, B, W0, LO, weights is None)

    def start(self, w: np.ndarray) -> np.ndarray:
        """The segment of every sample and joint at peaks ``w`` (n,): ``(n, t)`` int."""
        return np.sum(w[:, None, None] >= self.LO[None, :, 1:], axis=2)

    def pick(self, k: np.ndarray, rows: np.ndarray | slice, cols: np.ndarray | slice):
        """``(D0, B, W0, LO)`` of segments ``k`` at sample ``rows`` and joint ``cols``."""
        s = 0 if self.shared else rows
        return self.D0[s, cols, k], self.B[s, cols, k], self.W0[cols, k], self.LO[cols, k]


@dataclass
class Batch:
    """Samples that share one force law, as arrays (one row per sample).

    ``c2`` (n, J_sc) Eq. (25) loss per overshoot squared (J/m^2); ``cs`` the constricted
    group with per-sample rows (or None); ``grav`` (n, J) Eq. (37) loss per cycle in
    contact (J); ``cref`` (n, J) impact decrement gradient in the reference coordinate
    (m/s); ``xi_sl`` (n,); ``peak0`` (n,) initial peaks (m); ``tab`` the measured impact
    tables the samples share (``ModeDecayInput._tab``; None or empty: Eq. 28 only), or,
    for restitution samples of measured joints, ``tab_grid`` (a list of such tables with
    the same joints: the nominal ones, then one per restitution grid value) and ``tab_w``
    (n, t, len(tab_grid)) each sample's and joint's weights on them (linear in ``e``,
    :func:`jointnet.impact.law.blend_drops`).
    """

    law: ForceLaw
    eps_ref: np.ndarray
    sc_index: np.ndarray
    sc_eps: np.ndarray
    c2: np.ndarray
    cs: _ConstrictedGroup | None
    grav: np.ndarray
    cref: np.ndarray
    xi_sl: np.ndarray
    peak0: np.ndarray
    tab: Any = None
    tab_grid: Any = None
    tab_w: np.ndarray | None = None
    #: The collective measurement's period factor the samples share (``at_array``), or None.
    period_rule: Any = None
    #: The collective measurement's factor on the measured drops (``share_at``), or None.
    share_rule: Any = None

    @property
    def n(self) -> int:
        return int(self.peak0.size)


def batch_from_inputs(inps: list[ModeDecayInput], peak0) -> Batch:
    """A :class:`Batch` from decay inputs that pass :func:`lockstep_ok`."""
    n = len(inps)
    first = inps[0]
    J = first.n_joints
    cs0 = first._cs
    cs = None
    if cs0.index.size:
        cs = _ConstrictedGroup(
            **{
                k: (getattr(cs0, k) if k in ("index", "eps_ref")
                    else np.array([getattr(i._cs, k) for i in inps]))
                for k in cs0.__dataclass_fields__
            }
        )  # fmt: skip
    return Batch(
        law=first.law,
        eps_ref=np.asarray(first.eps_ref, dtype=float),
        sc_index=first._sc.index,
        sc_eps=first._sc.eps_ref,
        c2=np.array([i._sc.c2 for i in inps]).reshape(n, first._sc.index.size),
        cs=cs,
        grav=np.array([i.gravity_loss_j for i in inps]).reshape(n, J),
        cref=np.array([i.impact_gradient_ref for i in inps]).reshape(n, J),
        xi_sl=np.array([i.xi_sl for i in inps], dtype=float),
        peak0=np.asarray(peak0, dtype=float).reshape(n),
        tab=first._tab,
        period_rule=first._period,
        share_rule=first._coll,
    )


def step_many(batch: Batch, *, cycles: int, peak_floor: float | None, grid: np.ndarray) -> Metrics:
    """Step samples sharing one force law in lockstep (module notes); see :class:`Metrics`.

    Parameters
    ----------
    batch : Batch
    cycles : int
    peak_floor : float or None
    grid : ndarray (G,)
        Times of the envelope (s).
    """
    n = batch.n
    law = batch.law
    eref = batch.eps_ref
    J = eref.size
    dead = _dead(law)
    w_floor = -math.inf if peak_floor is None else float(peak_floor)
    sc_idx, sc_eps, c2 = batch.sc_index, batch.sc_eps, batch.c2
    cs = batch.cs
    cs_idx = cs.index if cs is not None else np.zeros(0, dtype=int)
    grav = batch.grav
    g_idx = np.flatnonzero(np.any(grav > 0, axis=0))
    cref = batch.cref
    tab = batch.tab if batch.tab is not None and batch.tab.index.size else None
    tab_grid, tab_w = batch.tab_grid, batch.tab_w
    if tab_grid is not None and tab_w is not None:
        # sets no sample weighs (the nominal tables when every measured joint varies) are
        # not evaluated
        used_sets = [g for g in range(len(tab_grid)) if np.any(tab_w[:, :, g])]
        tab_grid = [tab_grid[g] for g in used_sets]
        tab_w = tab_w[:, :, used_sets]
    im_sel = np.any(cref > 0, axis=0)
    if tab is not None:
        im_sel[tab.index] = True
    im_idx = np.flatnonzero(im_sel)
    im_idx = im_idx[np.argsort(eref[im_idx], kind="stable")]
    im_eps = eref[im_idx]
    im_c = cref[:, im_idx]
    im_cum = np.concatenate([np.zeros((n, 1)), np.cumsum(im_c, axis=1)], axis=1)
    if tab is not None:
        # the measured drops D_j(W) per cycle: the rates are computed cycle by cycle, and
        # each joint's impact energy sum_i tau_ij F(W_bar_i) D_ij accumulated on the way.
        # Each sample's tables (its restitution blend fixed for the run) become segments,
        # and each sample and joint keeps its current one: peaks fall, so a segment only
        # moves down, and a cycle's lookup is one compare and a multiply-add
        pos = {int(j): q for q, j in enumerate(im_idx)}
        tab_cols = np.array([pos[int(j)] for j in tab.index], dtype=int)
        e_tab = np.zeros((n, im_idx.size))
        if tab_grid is None or tab_w is None:
            seg = _Segments.of([tab], None)
        else:
            seg = _Segments.of(tab_grid, tab_w)
        # current segment per sample and impact column (columns without a table: none,
        # a zero drop that never moves); q_of maps an impact column to its table
        q_of = np.full(im_idx.size, -1)
        q_of[tab_cols] = np.arange(tab.index.size)
        s_d0, s_b, s_w0 = (np.zeros((n, im_idx.size)) for _ in range(3))
        s_lo = np.full((n, im_idx.size), -np.inf)
        seg_k = np.zeros((n, im_idx.size), dtype=np.intp)
        seg_k[:, tab_cols] = seg.start(np.asarray(batch.peak0, dtype=float))
        first = seg.pick(seg_k[:, tab_cols], np.arange(n)[:, None], q_of[tab_cols][None, :])
        s_d0[:, tab_cols], s_b[:, tab_cols], s_w0[:, tab_cols], s_lo[:, tab_cols] = first
    xi_sl = batch.xi_sl
    peak0 = batch.peak0

    w = np.asarray(peak0, dtype=float).copy()
    w0 = w.copy()
    t = np.zeros(n)
    e_fr_j = np.zeros((n, J))
    e_gr_j = np.zeros((n, J))
    energy = np.zeros((n, 4))
    stop = np.full(n, STOP_REASONS.index("max_cycles"))
    n_cyc = np.zeros(n, dtype=int)
    f_first = np.full(n, np.nan)
    f_last = np.full(n, np.nan)
    hist_a: list[np.ndarray] = []
    hist_t: list[np.ndarray] = []
    hist_w: list[np.ndarray] = []
    hist_g: list[np.ndarray] = []
    cross: list[tuple[np.ndarray, np.ndarray, int, np.ndarray]] = []
    act = np.arange(n)
    max_cycles = min(int(cycles), 1_000_000)
    for i in range(max_cycles):
        if not act.size:
            break
        # all samples moving (the usual case): slices are views, no gathers
        sel = slice(None) if act.size == n else act
        wa = w[sel]
        fw = np.atleast_1d(force(law, wa))
        v = np.atleast_1d(potential_energy(law, wa))
        f = 1.0 / np.atleast_1d(period(law, wa))
        if batch.period_rule is not None:
            f = f / batch.period_rule.at_array(wa)
        t[sel] += 1.0 / f
        e_fr = np.zeros(act.size)
        if sc_idx.size:
            a = np.maximum(wa[:, None] - sc_eps[None, :], 0.0)
            efl = c2[sel] * (a * a)
            e_fr += efl.sum(axis=1)
            e_fr_j[act[:, None], sc_idx[None, :]] += 4.0 * efl
        if cs_idx.size:
            assert cs is not None  # cs_idx is empty without it
            sub = _ConstrictedGroup(
                **{k: (getattr(cs, k) if k in ("index", "eps_ref") else getattr(cs, k)[sel])
                   for k in cs.__dataclass_fields__}
            )  # fmt: skip
            efl = _constricted_loss(wa[:, None] - cs.eps_ref[None, :], sub)
            e_fr += efl.sum(axis=1)
            e_fr_j[act[:, None], cs_idx[None, :]] += 4.0 * efl
        e_g = np.zeros(act.size)
        if g_idx.size:
            cg = (wa[:, None] > eref[None, g_idx]) * grav[sel][:, g_idx]
            e_g = cg.sum(axis=1)
            e_gr_j[act[:, None], g_idx[None, :]] += 4.0 * cg
        x = 4.0 * (e_fr + e_g) / v + xi_sl[sel]
        dsum = np.zeros(act.size)
        stop_at = np.full(act.size, -1.0)
        if im_idx.size:
            k = np.searchsorted(im_eps, wa, side="left")
            w_cur = wa.copy()
            used = np.zeros(act.size)
            live = k > 0
            if tab is None:
                cum = im_cum[sel] / f[:, None]
            else:
                wc = wa[:, None]
                down = wc < s_lo[sel]
                if down.any():
                    r_, c_ = np.nonzero(down)
                    r_ = act[r_]
                    while r_.size:
                        seg_k[r_, c_] -= 1
                        (s_d0[r_, c_], s_b[r_, c_], s_w0[r_, c_],
                         s_lo[r_, c_]) = seg.pick(seg_k[r_, c_], r_, q_of[c_])  # fmt: skip
                        again = w[r_] < s_lo[r_, c_]
                        r_, c_ = r_[again], c_[again]
                drops = s_d0[sel] + s_b[sel] * (wc - s_w0[sel])
                if batch.share_rule is not None:
                    drops = drops * batch.share_rule.share_at(wa)[:, None]
                rates = im_c[sel] / f[:, None] + drops
                # joints in contact (j < k): the others add nothing
                rates *= wc > im_eps[None, :]
                # the drop rate of the joints still in contact: all of a row (the others
                # are 0), then less the joints crossed (positive terms: no cancellation)
                rate_k = rates.sum(axis=1)
                crossed: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
            while live.any():
                ii = np.flatnonzero(live)
                kk = k[ii]
                rate = cum[ii, kk] if tab is None else rate_k[ii]
                e = im_eps[kk - 1]
                with np.errstate(divide="ignore", invalid="ignore"):
                    need = (w_cur[ii] - e) / rate
                done = used[ii] + need >= 1.0
                d_i = ii[done]
                w_cur[d_i] -= rate[done] * (1.0 - used[d_i])
                live[d_i] = False
                n_i, e_n = ii[~done], e[~done]
                used[n_i] += need[~done]
                w_cur[n_i] = e_n
                stop_at[n_i] = e_n
                k[n_i] -= 1
                # joint k of sample n_i was in contact for the fraction used of cycle i
                cross.append((act[n_i], k[n_i].copy(), i, used[n_i].copy()))
                if tab is not None:
                    crossed.append((n_i, k[n_i].copy(), used[n_i].copy()))
                    rows = rates[n_i]
                    rate_k[n_i] = np.where(
                        np.arange(im_idx.size)[None, :] < k[n_i, None], rows, 0.0
                    ).sum(axis=1)
                live[n_i] = k[n_i] > 0
            dsum = wa - w_cur
        w2, fbar = _next_peaks(law, dead, wa, v, fw, x, dsum)
        if tab is not None and im_idx.size:
            # sum_i tau_ij F(W_bar_i) D_ij: tau = 1 in contact (rates are 0 out of it), the
            # fraction used in the cycle where the drop crosses the joint's eps_ref
            part = rates * fbar[:, None]
            for r_, c_, u_ in crossed:
                part[r_, c_] = (u_ * rates[r_, c_]) * fbar[r_]
            e_tab[sel] += part
        w2 = np.minimum(w2, wa)
        snap = (w2 - stop_at > 0.0) & (w2 - stop_at <= 8.0 * np.spacing(np.abs(stop_at)))
        w2 = np.where(snap, stop_at, w2)
        w2 = np.where(w2 - dead <= 8.0 * np.spacing(wa), dead, w2)
        energy[sel, 0] += 4.0 * e_fr
        energy[sel, 1] += fbar * dsum
        energy[sel, 2] += 4.0 * e_g
        energy[sel, 3] += xi_sl[sel] * v
        if i == 0:
            f_first[sel] = f
        f_last[sel] = f
        n_cyc[sel] += 1
        hist_a.append(act)
        hist_t.append(t[sel].copy())
        hist_w.append(w2)
        hist_g.append(fbar / f)
        w[sel] = w2
        v2 = np.atleast_1d(potential_energy(law, w2))
        ended = (w2 <= dead) & (v2 <= 0.0)
        reason = np.full(act.size, -1)
        reason[(x == 0.0) & (dsum == 0.0)] = STOP_REASONS.index("no_loss")
        reason[w2 <= w_floor] = STOP_REASONS.index("peak_floor")
        if i + 1 == cycles:
            reason[:] = STOP_REASONS.index("cycles")
        reason[ended] = STOP_REASONS.index("ended")
        out = reason >= 0
        stop[act[out]] = reason[out]
        act = act[~out]

    # histories per sample: (cycles, n) with nan where a sample had stopped
    nc = len(hist_a)
    T = np.full((nc, n), np.nan)
    W = np.full((nc, n), np.nan)
    G = np.zeros((nc, n))
    for c, (a_, t_, w_, g_) in enumerate(zip(hist_a, hist_t, hist_w, hist_g, strict=True)):
        T[c, a_], W[c, a_], G[c, a_] = t_, w_, g_
    # Impact energy of joint j: C_j sum_i tau_ij F(W_bar_i)/f_i over its cycles in contact
    # (the leading cycles: peaks fall), with tau < 1 in the cycle where the drop crosses it.
    e_im_j = np.zeros((n, J))
    if tab is not None and im_idx.size:
        e_im_j[:, im_idx] = e_tab
    elif im_idx.size:
        e_s = np.zeros((n, im_idx.size))
        cg = np.vstack([np.zeros((1, n)), np.cumsum(G, axis=0)])
        ws = np.vstack([w0[None, :], W[:-1]]) if nc else np.zeros((0, n))
        for s_ in range(n):
            m = int(n_cyc[s_])
            n_in = np.searchsorted(-ws[:m, s_], -im_eps, side="left")
            e_s[s_] = cg[n_in, s_]
        for smp, kk, cyc, used in cross:
            e_s[smp, kk] -= (1.0 - used) * G[cyc, smp]
        e_im_j[:, im_idx] = e_s * im_c
    return _finish(w0, T, W, n_cyc, stop, f_first, f_last, energy, eref, e_fr_j, e_im_j,
                   e_gr_j, grid)  # fmt: skip


def _finish(w0, T, W, n_cyc, stop, f_first, f_last, energy, eref, e_fr_j, e_im_j, e_gr_j,
            grid) -> Metrics:  # fmt: skip
    n = w0.size
    J = eref.size
    t50 = np.full(n, np.nan)
    t10 = np.full(n, np.nan)
    switch = np.full((n, J), np.nan)
    env = np.full((n, grid.size), np.nan)
    t_end = np.zeros(n)
    p_end = w0.copy()
    for s in range(n):
        m = int(n_cyc[s])
        ts = np.concatenate(([0.0], T[:m, s]))
        ys = np.concatenate(([w0[s]], W[:m, s]))
        t_end[s], p_end[s] = ts[-1], ys[-1]
        for frac, out in ((0.5, t50), (0.1, t10)):
            target = frac * w0[s]
            hit = np.flatnonzero(ys <= target)
            if hit.size:
                j = int(hit[0])
                out[s] = 0.0 if j == 0 else (
                    ts[j - 1] + (ts[j] - ts[j - 1]) * (ys[j - 1] - target) / (ys[j - 1] - ys[j])
                )  # fmt: skip
        if m:
            we = ys[1:]
            first = np.searchsorted(-we, -eref, side="left")
            hit = (eref < w0[s]) & (first < m)
            i = first[hit]
            t0 = ts[i]
            frac = (ys[i] - eref[hit]) / (ys[i] - ys[i + 1])
            switch[s, hit] = t0 + (ts[i + 1] - t0) * frac
        right = np.nan if STOP_REASONS[stop[s]] in ("cycles", "max_cycles") else ys[-1] / w0[s]
        env[s] = np.interp(grid, ts, ys / w0[s], right=right)
    return Metrics(
        peak0=w0, t50=t50, t10=t10, f_first=f_first, f_last=f_last, t_end=t_end,
        peak_end=p_end, n_cycles=n_cyc, stop=stop, energy=energy,
        eps_ref=np.broadcast_to(eref, (n, J)).copy(), switch_t=switch,
        e_friction=e_fr_j, e_impact=e_im_j, e_gravity=e_gr_j, envelope=env,
    )  # fmt: skip


def metrics_from_decay(decay: Decay, inp: ModeDecayInput, grid: np.ndarray) -> Metrics:
    """The :class:`Metrics` of one :func:`step_decay` result (the one-by-one path)."""
    v = np.asarray(potential_energy(inp.law, decay.peak_start), dtype=float).reshape(-1)
    mech = decay.xi_mechanism
    energy = np.array([[float(np.sum(mech[k] * v)) for k in
                        ("friction", "impact", "gravity", "structural")]])  # fmt: skip
    reason = decay.stop_reason if decay.stop_reason in STOP_REASONS else "max_cycles"
    nc = decay.n_cycles
    ej = decay.energy_joint
    return _finish(
        np.array([decay.peak0]), np.asarray(decay.t_s)[:, None], np.asarray(decay.peak_m)[:, None],
        np.array([nc]), np.array([STOP_REASONS.index(reason)]),
        np.array([decay.freq_hz[0] if nc else np.nan]),
        np.array([decay.freq_hz[-1] if nc else np.nan]), energy,
        np.asarray(inp.eps_ref, dtype=float), np.asarray(ej["friction"])[None, :],
        np.asarray(ej["impact"])[None, :], np.asarray(ej["gravity"])[None, :], grid,
    )  # fmt: skip


def step_each(inps, peak0, *, cycles, peak_floor, grid) -> Metrics:
    """Samples one by one through :func:`step_decay`."""
    return Metrics.concat(
        [
            metrics_from_decay(
                step_decay(inp, float(p), cycles=int(cycles), peak_floor=peak_floor), inp, grid
            )
            for inp, p in zip(inps, peak0, strict=True)
        ]
    )
