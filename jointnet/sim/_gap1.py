r"""Compiled kernel of :func:`jointnet.sim.exact.integrate_exact` for one gap.

The impact law (:mod:`jointnet.impact`) simulates every joint alone at a few peaks: a
one-gap system with three contact states (free, held at ``+eps``, held at ``-eps``).
This module runs the same exact event-driven integration as ``integrate_exact`` (the
same states, grid, Newton-located events, Newton restitution and sticking rules, and
the same Zeno, grazing and bracket rules that keep chatter from stalling it, stated in
the notes of :mod:`jointnet.sim.exact`; for one gap the Zeno rule's acceleration and
the grazing rule's wall-force rate come from the held state's own arrays),
compiled with numba: the Python loop costs about a millisecond an event, the kernel a
few microseconds. ``tests/test_impact.py`` checks that both give the same peaks.

Differences from the general integrator, all in what is recorded: no samples, no
contact intervals (the impact law needs the peaks only); the grid's exponentials are
advanced by the one-step factor ``e^{lambda h}`` and re-evaluated every
``_RESYNC`` points (the recurrence's rounding grows by about an ulp a step).
"""

from __future__ import annotations

import math

import numpy as np

try:  # numba is a dependency; the general integrator is the fallback without it
    from numba import njit

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    HAVE_NUMBA = False

    def njit(*args, **kwargs):  # type: ignore[no-redef]
        def wrap(f):
            return f

        return wrap if not args or not callable(args[0]) else args[0]


__all__ = ["HAVE_NUMBA", "one_gap_arrays", "run_one_gap"]

_RESYNC = 128


def one_gap_arrays(sys, p_tol: float, f_tol: float) -> dict:
    """The three states of a one-gap :class:`~jointnet.sim.exact.GapSystem` as arrays."""
    from jointnet.sim.events import ACCUMULATION_FRACTION
    from jointnet.sim.gaps import GRID_PER_PERIOD, _State

    n = sys.n
    nc = 2 * n
    lam = np.zeros((3, nc), complex)
    A = np.zeros((3, nc, 2 * n), complex)
    a = np.zeros((3, nc), complex)
    F = np.zeros((3, 2 * n, nc), complex)
    Zs = np.zeros((3, 2 * n))
    R = np.zeros((3, 4, nc), complex)
    o = np.zeros((3, 4))
    lim = np.full((3, 2), np.inf)
    at = np.zeros((3, 2))
    h = np.zeros(3)
    mu = np.zeros((3, 2 * n))  # s mu = mu @ (z, v) + mu_c for the held states
    mu_c = np.zeros(3)
    pt = np.array([p_tol])
    ft = np.array([f_tol])
    for q, active in enumerate(((), ((0, 1),), ((0, -1),))):
        st = _State(sys, active, pt, ft)
        k = st.lam.size
        lam[q, :k] = st.lam
        Pt = np.zeros((k, 2 * n))
        m = st.N.shape[1]
        Pt[:m, :n] = st.N.T
        Pt[m:, n:] = st.N.T
        A[q, :k] = st.Vinv @ Pt
        a[q, :k] = -st.Vinv @ (st.Ys + np.concatenate((st.N.T @ st.zp, np.zeros(m))))
        F[q, :, :k] = st.full
        Zs[q] = st.Zs
        rows = st.RV.shape[0]
        R[q, :rows, :k] = st.RV
        o[q, :rows] = st.o_s
        lim[q, : rows - 2] = st.lim
        at[q, : rows - 2] = st.root_at
        h[q] = st.h
        if active:
            s = float(active[0][1])
            mr = st.mu_rows[0]
            mu[q, :n] = s * (mr @ sys.K)
            mu[q, n:] = s * (mr @ sys.C)
            mu_c[q] = -s * float(mr @ sys.f)
    return {
        "lam": lam, "A": A, "a": a, "F": F, "Zs": Zs, "R": R, "o": o, "lim": lim,
        "at": at, "h": h, "mu": mu, "mu_c": mu_c,
        "acc_t": ACCUMULATION_FRACTION * GRID_PER_PERIOD * h, "p_tol": float(p_tol),
    }  # fmt: skip


@njit(cache=True, nogil=True)
def _value(R, c, e, o):
    s = 0.0
    for k in range(c.size):
        s += (R[k] * c[k] * e[k]).real
    return s + o


@njit(cache=True, nogil=True)
def _inside(R, c, lam, o, a, b):
    """A point of ``(a, b)`` where ``Re(sum R c e^{lam t}) + o < 0`` (the gap inside its
    wall, the wall still pressing): 32 equal steps, then ``a + (b - a) 2^-k`` down to
    rounding (a rebound whose excursion is shorter than a grid step). NaN if none.
    Shared by this kernel and :func:`jointnet.sim.exact.integrate_exact`."""
    for j in range(1, 33):
        x = a + (b - a) * j / 33.0
        if _value(R, c, np.exp(lam * x), o) < 0:
            return x
    for k in range(6, 52):
        x = a + (b - a) * 2.0 ** (-k)
        if x <= a:
            break
        if _value(R, c, np.exp(lam * x), o) < 0:
            return x
    return np.nan


@njit(cache=True, nogil=True)
def _root(R, c, lam, o, a, b, late):
    """Root of ``f = Re(sum R c e^{lam t}) + o`` in ``[a, b]`` (<= 0 at a, > 0 at b).

    Newton on the exact derivative, bisection when a step leaves the bracket; converged
    when the step or the bracket is below a few ulps of ``b``, or ``f`` is within the
    rounding of its terms. ``late``: then return the bracket's right end, where ``f > 0``
    for sure (a release: the wall force has turned tensile, so the free flight that
    follows leaves the wall instead of re-impacting on rounding). Shared by this kernel
    and :func:`jointnet.sim.exact.integrate_exact` (with ``c = 1``).
    """
    nc = c.size
    tol = 8.0 * 2.220446049250313e-16 * max(1.0, abs(b))
    noise = 0.0
    for k in range(nc):
        noise += abs(R[k] * c[k])
    noise = 64.0 * 2.220446049250313e-16 * (noise + abs(o))
    fa = 0.0
    fb = 0.0
    for k in range(nc):
        fa += (R[k] * c[k] * np.exp(lam[k] * a)).real
        fb += (R[k] * c[k] * np.exp(lam[k] * b)).real
    fa += o
    fb += o
    x = a + (b - a) * (-fa / (fb - fa)) if fb > fa else 0.5 * (a + b)
    for _ in range(80):
        fx = o
        d = 0.0
        for k in range(nc):
            t = R[k] * c[k] * np.exp(lam[k] * x)
            fx += t.real
            d += (t * lam[k]).real
        if fx > 0:
            b = x
        else:
            a = x
        if b - a <= tol or abs(fx) <= noise:
            return b if (late or fx > 0) else x
        xn = x - fx / d if d != 0 else 0.5 * (a + b)
        if not (a < xn < b):
            xn = 0.5 * (a + b)
        if abs(xn - x) <= tol:
            return xn
        x = xn
    return b


@njit(cache=True, nogil=True)
def _coef(A, a, Z, c):
    """``c = A Z + a`` (complex ``A``, real ``Z``)."""
    for k in range(c.size):
        s = a[k]
        for i in range(Z.size):
            s += A[k, i] * Z[i]
        c[k] = s


@njit(cache=True, nogil=True)
def _energy(z, v, M, K, f):
    return 0.5 * (v @ (M @ v)) + 0.5 * (z @ (K @ z)) - f @ z


@njit(cache=True, nogil=True)
def _kernel(lam, A, a, F, Zs, R, o, lim, at, h, mu, mu_c, acc_t, M, K, f, minv_g, eps, e,
            vst, f_tol, p_tol, z0, v0, q0, w_centre, cycles, max_events, period,
            floor):  # fmt: skip
    n = z0.size
    nc = lam.shape[1]
    Z = np.empty(2 * n)
    Z[:n] = z0
    Z[n:] = v0
    q = q0
    peaks_t = np.zeros(cycles + 1)
    peaks_w = np.zeros(cycles + 1)
    cross_E = np.zeros(cycles + 2)
    n_cross = 0
    Zx = np.empty(2 * n)
    ones = np.ones(nc, np.complex128)
    c = np.empty(nc, np.complex128)
    _coef(A[q], a[q], Z, c)
    peaks_w[0] = _value(R[q, 0], c, ones, o[q, 0])
    n_peaks = 1
    started = False
    has_max = False
    max_t = 0.0
    max_w = -np.inf
    t = 0.0
    last_cross = 0.0
    n_imp = 0
    n_ev = 0
    imp_loss = 0.0
    damp_loss = 0.0
    E0 = _energy(Z[:n], Z[n:], M, K, f)
    stop = 0  # 1 cycles, 2 max_events, 3 no_crossing, 4 floor
    e_cur = np.empty(nc, np.complex128)
    step = np.empty(nc, np.complex128)
    wd_last = _value(R[q, 1], c, ones, o[q, 1])  # the reference's rate at the start
    x_last = peaks_w[0] - w_centre
    while stop == 0:
        _coef(A[q], a[q], Z, c)
        E_phase = _energy(Z[:n], Z[n:], M, K, f)
        hq = min(h[q], period / 16.0)
        for k in range(nc):
            step[k] = np.exp(lam[q, k] * hq)
            e_cur[k] = 1.0
        tau0 = 0.0
        i_step = 0
        ev_tau = -1.0
        nrow = 2 if q == 0 else 1
        while True:
            i_step += 1
            tau = i_step * hq
            if i_step % _RESYNC == 0:
                for k in range(nc):
                    e_cur[k] = np.exp(lam[q, k] * tau)
            else:
                for k in range(nc):
                    e_cur[k] *= step[k]
            hit = False
            for r in range(nrow):
                val = _value(R[q, 2 + r], c, e_cur, o[q, 2 + r])
                if val > lim[q, r]:
                    hit = True
            if hit:
                best = np.inf
                for r in range(nrow):
                    val = _value(R[q, 2 + r], c, e_cur, o[q, 2 + r])
                    if val > lim[q, r]:
                        off = o[q, 2 + r] - at[q, r]
                        lo = tau0
                        fa = off
                        for k in range(nc):
                            fa += (R[q, 2 + r, k] * c[k] * np.exp(lam[q, k] * lo)).real
                        ok = True
                        tol = lim[q, r] - at[q, r]
                        if fa > -tol:
                            # on the wall to within its tolerance: the first point
                            # inside by more than it (as integrate_exact)
                            lo = _inside(R[q, 2 + r], c, lam[q], off + tol, tau0, tau)
                            ok = not np.isnan(lo)
                        tr = _root(R[q, 2 + r], c, lam[q], off, lo, tau, q != 0) if ok else tau0
                        if tr < best:
                            best = tr
                ev_tau = best
                tau = ev_tau
                for k in range(nc):
                    e_cur[k] = np.exp(lam[q, k] * tau)
            w = _value(R[q, 0], c, e_cur, o[q, 0])
            wd = _value(R[q, 1], c, e_cur, o[q, 1])
            x = w - w_centre
            if wd_last > 0 and wd <= 0 and started:
                tp = _root(-R[q, 1], c, lam[q], -o[q, 1], tau0, tau, False) if wd < 0 else tau
                ep = np.empty(nc, np.complex128)
                for k in range(nc):
                    ep[k] = np.exp(lam[q, k] * tp)
                wp = _value(R[q, 0], c, ep, o[q, 0])
                if (not has_max) or wp > max_w:
                    has_max = True
                    max_w = wp
                    max_t = t + tp
            if x_last < 0 and x >= 0:
                # the energy at each up-crossing of the centre (a cycle boundary)
                if n_cross < cross_E.size:
                    for i in range(2 * n):
                        acc = 0.0
                        for k in range(nc):
                            acc += (F[q, i, k] * c[k] * e_cur[k]).real
                        Zx[i] = acc + Zs[q, i]
                    cross_E[n_cross] = _energy(Zx[:n], Zx[n:], M, K, f)
                    n_cross += 1
                if started and has_max:
                    peaks_t[n_peaks] = max_t
                    peaks_w[n_peaks] = max_w
                    n_peaks += 1
                    if n_peaks > 2:
                        period = peaks_t[n_peaks - 1] - peaks_t[n_peaks - 2]
                    if n_peaks - 1 >= cycles:
                        stop = 1
                    if max_w - w_centre <= floor:
                        stop = 4
                started = True
                has_max = False
                max_w = -np.inf
                last_cross = t + tau
            x_last = x
            wd_last = wd
            tau0 = tau
            if stop == 0 and t + tau - last_cross > 20.0 * period:
                stop = 3
            if stop != 0 or ev_tau >= 0:
                break
        # the state at tau0
        Zn = np.empty(2 * n)
        for i in range(2 * n):
            s = 0.0
            for k in range(nc):
                s += (F[q, i, k] * c[k] * e_cur[k]).real
            Zn[i] = s + Zs[q, i]
        Z[:] = Zn
        t += tau0
        damp_loss += E_phase - _energy(Z[:n], Z[n:], M, K, f)
        if stop != 0:
            break
        n_ev += 1
        if q == 0:  # impact on the wall the gap reached
            sgn = 1.0 if Z[0] > 0 else -1.0
            Z[0] = sgn * eps
            vg = Z[n]
            T0 = 0.5 * (Z[n:] @ (M @ Z[n:]))
            # too slow to rebound (the accumulation rule), or not approaching the wall
            # (reached within rounding): the gap stops on it
            slow = not (abs(vg) >= vst and sgn * vg > 0)
            ee = 0.0 if slow else e
            qh = 1 if sgn > 0 else 2
            if ee > 0.0 and ee < 1.0:
                # the Zeno rule: the gap's acceleration at the stopped velocity,
                # s a = -W s mu (W = minv_g[0]); rebounds that would accumulate within
                # acc_t stick at once
                for i in range(2 * n):
                    Zx[i] = Z[i]
                for i in range(n):
                    Zx[n + i] -= vg * minv_g[i] / minv_g[0]
                a_k = -minv_g[0] * (mu[qh] @ Zx + mu_c[qh])
                if a_k > 0.0 and 2.0 * ee * abs(vg) <= (1.0 - ee) * a_k * acc_t[0]:
                    ee = 0.0
            for i in range(n):
                Z[n + i] -= (1.0 + ee) * vg * minv_g[i] / minv_g[0]
            imp_loss += T0 - 0.5 * (Z[n:] @ (M @ Z[n:]))
            n_imp += 1
            if ee == 0.0:
                Z[n] = 0.0
                hold = mu[qh] @ Z + mu_c[qh] <= f_tol
                if slow and not hold and tau0 == 0.0:
                    hold = True  # re-met its wall at the very start of its free state
                if slow and not hold:
                    # the grazing rule: the wall force s mu = m0 > 0 falling at m1 < 0
                    # (the held state's own solution) would let the gap leave the wall
                    # by (2/3) W m0^3 / m1^2: held if that is within p_tol
                    _coef(A[qh], a[qh], Z, c)
                    m0 = o[qh, 2]
                    m1 = 0.0
                    for k in range(nc):
                        tk = R[qh, 2, k] * c[k]
                        m0 += tk.real
                        m1 += (tk * lam[qh, k]).real
                    if m0 > 0.0 and m1 < 0.0:
                        hold = 2.0 * minv_g[0] * m0**3 <= 3.0 * p_tol * m1 * m1
                if hold:
                    q = qh
        else:  # release
            q = 0
        # the reference's rate after the event (an impact may reverse it: a maximum)
        _coef(A[q], a[q], Z, c)
        wd_new = _value(R[q, 1], c, ones, o[q, 1])
        if wd_last > 0 and wd_new <= 0 and started:
            w_ev = _value(R[q, 0], c, ones, o[q, 0])
            if (not has_max) or w_ev > max_w:
                has_max = True
                max_w = w_ev
                max_t = t
        wd_last = wd_new
        if n_ev >= max_events:
            stop = 2
    E_end = _energy(Z[:n], Z[n:], M, K, f)
    pt, pw = peaks_t[:n_peaks], peaks_w[:n_peaks]
    return pt, pw, n_imp, n_ev, imp_loss, damp_loss, E0, E_end, stop, t, cross_E[:n_cross]


def run_one_gap(sys, arrays: dict, z0, *, cycles: int, period: float, max_events: int,
                v_stick: float, p_tol: float, f_tol: float, w_centre: float = 0.0,
                floor: float = -math.inf):  # fmt: skip
    """Integrate a one-gap system from rest at ``z0`` (on or inside its clearance).

    Returns ``(peak_t, peak_w, n_impacts, n_events, impact_loss, damping_loss, E0, E_end,
    stop, t_end, E_cross)`` (``E_cross``: the energy ``T + V`` at each up-crossing of the
    centre, J); ``stop`` 1 cycles, 2 max_events, 3 no_crossing, 4 a cycle's peak about
    ``w_centre`` at or below ``floor``.
    """
    z = np.array(z0, dtype=float)
    eps = float(sys.eps[0])
    q0 = 0
    if abs(z[0]) >= eps * (1 - 1e-9):
        z[0] = math.copysign(eps, z[0])
        qh = 1 if z[0] > 0 else 2
        Z = np.concatenate((z, np.zeros(sys.n)))
        if float(arrays["mu"][qh] @ Z + arrays["mu_c"][qh]) <= 0.0:
            q0 = qh
    minv_g = np.ascontiguousarray(sys.Minv[:, 0])
    return _kernel(
        arrays["lam"], arrays["A"], arrays["a"], arrays["F"], arrays["Zs"], arrays["R"],
        arrays["o"], arrays["lim"], arrays["at"], arrays["h"], arrays["mu"], arrays["mu_c"],
        arrays["acc_t"],
        np.ascontiguousarray(sys.M), np.ascontiguousarray(sys.K), np.ascontiguousarray(sys.f),
        minv_g, eps, float(sys.restitution[0]), float(v_stick), float(f_tol),
        float(arrays["p_tol"]), z,
        np.zeros(sys.n), q0, float(w_centre), int(cycles), int(max_events), float(period),
        float(floor),
    )  # fmt: skip
