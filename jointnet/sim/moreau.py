r"""Moreau-Jean time stepping of a :class:`~jointnet.sim.gaps.GapSystem`: many chattering gaps.

The exact event-driven integrator (:mod:`jointnet.sim.exact`) resolves every impact and
release of every gap. That is what a reference needs, but a whole truss (tens of gaps,
thousands of micro-impacts a cycle) stalls it: on the masts' 48 and 144 gaps it completed
no cycle in 600 s. This module steps the same system by Moreau's time-stepping scheme
(J. J. Moreau, "Unilateral contact and dry friction in finite freedom dynamics", 1988;
M. Jean, "The non-smooth contact dynamics method", 1999; the scheme of Acary and
Brogliato's *Numerical Methods for Nonsmooth Dynamical Systems*, 2008, Sec. 10.1, and of
the Siconos solver): fixed steps, no event location, the impacts of a step resolved
together as impulses at the velocity level. Chatter and accumulations of impacts cost no
more than free flight.

One step from ``(q_k, v_k)`` (the theta-method with ``theta = 1/2`` for the smooth part):

.. math::

    \hat M (v_{k+1} - v_k) = h\,(f - C v_k - K q_k)
        - h^2 \theta K v_k + G_a^T \lambda, \qquad
    \hat M = M + h \theta C + h^2 \theta^2 K, \qquad
    q_{k+1} = q_k + h\,(v_k + v_{k+1})/2

The walls ``g_i = +eps_i`` and ``g_i = -eps_i`` of a gap enter the active set ``a`` when
the gap is predicted on or beyond them half a step ahead (``eps - s g - (h/2) s \dot g
<= 0``, ``s = +-1``); for the active walls, Newton's impact law at the velocity level,

.. math::

    0 \le u_{k+1} + e\, \min(u_k, 0) \;\perp\; \lambda \ge 0, \qquad u = -s \dot g

(``u`` the separating velocity), a linear complementarity problem with the symmetric
positive definite Delassus matrix ``W = G_a \hat M^{-1} G_a^T``, solved exactly by an
active-set (principal pivoting) loop, projected Gauss-Seidel as the fallback.

**Energy.** With ``theta = 1/2`` the step is the implicit midpoint rule, which keeps the
quadratic energy of the linear part exactly: ``E_{k+1} - E_k = -h v_m^T C v_m + v_m^T
G_a^T \lambda`` with ``v_m = (v_k + v_{k+1})/2``. The first term is the damping loss,
the second the impact loss (``<= 0`` for ``e <= 1``); both are summed, and the balance
``E_0 - (E_end + D_damp + D_imp)`` is rounding only (tests/test_sim_moreau.py).

**Accuracy.** First order in ``h`` at impacts (the scheme's known property: an impact
is resolved within the step it falls in); between impacts second order. The step is
set per contact period of the followed mode (``steps_per_period``); what that means for
a measured drop is stated where it is used (:mod:`jointnet.impact.collective`).

Only selection rows are supported in ``G`` (every gap one coordinate, as
:func:`jointnet.sim.gaps.gap_system` and :func:`jointnet.impact.sides.joint_gap` build
them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from jointnet.errors import InputError
from jointnet.sim._gap1 import njit

__all__ = ["MoreauRun", "run_moreau", "THETA"]

#: The theta of the smooth part: 1/2, the implicit midpoint rule (module notes).
THETA = 0.5
#: Plane walls a round hole is stepped with: tangent to its circle, so that the hole is
#: exact along their normals and at most ``1 / cos(pi / 16) - 1 = 1.9 %`` wider between
#: them (module notes).
POLYGON_SIDES = 16
#: Block pivoting passes of the LCP solver before its one-wall-at-a-time loop.
_BLOCK_ITER = 12
#: Largest active set whose Cholesky factor is kept between steps.
_CACHE_MAX = 400
#: Projected Gauss-Seidel sweeps of the fallback LCP solver.
_PGS_SWEEPS = 2000


@dataclass(frozen=True)
class MoreauRun:
    """What :func:`run_moreau` returns (times in s, ``w`` in the reference's unit).

    Attributes
    ----------
    peak_t, peak_w : ndarray
        Largest maximum of each cycle about the centre (up-crossing to up-crossing;
        entry 0 the largest before the first up-crossing, the release), parabola-refined
        between steps.
    energy0, energy_end : float
        Energy at the start and the end (J).
    impact_loss, damping_loss : float
        Energy lost at the walls and to damping (J).
    n_steps, n_contact_steps : int
        Steps taken; steps with at least one active wall.
    stop_reason : str
        ``"cycles"``, ``"peak_floor"`` or ``"max_steps"``.
    n_lcp_iterations : int
        Pivoting passes of the impact problems summed over the steps (a fallback to
        projected Gauss-Seidel counts -1).
    z_end, v_end : ndarray
        The state at the end.
    """

    peak_t: np.ndarray
    peak_w: np.ndarray
    energy0: float
    energy_end: float
    impact_loss: float
    damping_loss: float
    n_steps: int
    n_contact_steps: int
    stop_reason: str
    n_lcp_iterations: int = 0
    z_end: np.ndarray | None = field(default=None, repr=False)
    v_end: np.ndarray | None = field(default=None, repr=False)

    @property
    def n_cycles(self) -> int:
        return int(self.peak_t.size - 1)

    @property
    def balance_error(self) -> float:
        """``|E_0 - (E_end + D_impact + D_damping)| / E_0`` (-)."""
        tot = self.energy_end + self.impact_loss + self.damping_loss
        return abs(self.energy0 - tot) / max(abs(self.energy0), 1e-300)


@njit(cache=True, nogil=True)
def _cholesky(S):
    """Lower Cholesky factor of ``S + delta I``, ``delta = 1e-10 max(diag S)``: walls of one
    round hole whose normals span less than the set (three active sides of its polygon in
    a plane) make ``S`` only semi-definite; the shift picks the least-norm impulses among
    the equivalent ones and changes nothing measurable elsewhere (LAPACK's factorisation)."""
    m = S.shape[0]
    d = 0.0
    for i in range(m):
        d = max(d, S[i, i])
    T = S.copy()
    shift = 1e-10 * d if d > 0.0 else 1e-300
    for i in range(m):
        T[i, i] += shift
    return np.linalg.cholesky(T)


@njit(cache=True, nogil=True)
def _chol_solve(L, b):
    """``x`` with ``L L^T x = b`` (``L`` lower triangular)."""
    m = b.size
    y = np.empty(m)
    for i in range(m):
        s = b[i]
        for j in range(i):
            s -= L[i, j] * y[j]
        y[i] = s / L[i, i]
    x = np.empty(m)
    for i in range(m - 1, -1, -1):
        s = y[i]
        for j in range(i + 1, m):
            s -= L[j, i] * x[j]
        x[i] = s / L[i, i]
    return x


@njit(cache=True, nogil=True)
def _solve_on(W, qv, lam, on, key, cache_key, cache_L):
    """``lam`` on the set ``on`` (``W_on lam_on = -qv_on``, 0 off it), the set's Cholesky
    factor reused from the last solve when the walls are the same."""
    idx = np.flatnonzero(on)
    lam[:] = 0.0
    if idx.size == 0:
        return
    rhs = np.empty(idx.size)
    for a in range(idx.size):
        rhs[a] = -qv[idx[a]]
    fits = idx.size <= cache_L.shape[0]
    same = fits and cache_key[0] == idx.size
    if same:
        for a in range(idx.size):
            if cache_key[1 + a] != key[idx[a]]:
                same = False
                break
    if same:
        x = _chol_solve(cache_L[: idx.size, : idx.size], rhs)
    else:
        sub = np.empty((idx.size, idx.size))
        for a in range(idx.size):
            for b in range(idx.size):
                sub[a, b] = W[idx[a], idx[b]]
        L = _cholesky(sub)
        x = _chol_solve(L, rhs)
        if fits:
            cache_key[0] = idx.size
            for a in range(idx.size):
                cache_key[1 + a] = key[idx[a]]
                for b in range(a + 1):
                    cache_L[a, b] = L[a, b]
    for a in range(idx.size):
        lam[idx[a]] = x[a]


@njit(cache=True, nogil=True)
def _lcp(W, qv, lam, on, key, cache_key, cache_L):
    """``0 <= W lam + qv  _|_  lam >= 0`` for a symmetric positive definite ``W``, from
    the guess ``on`` (updated in place: the walls that push; the previous step's set, so
    that a persistent contact costs one solve): block principal pivoting, then the
    one-wall-at-a-time active-set loop if it has not settled (dropping the most negative
    ``lam``, adding the most violated ``w``), then projected Gauss-Seidel. ``key`` names
    each row's wall; the
    Cholesky factor of the last set solved is kept in ``cache_key`` / ``cache_L`` (``W``
    of a set of walls does not change between steps), so a persistent set is not
    factored again. Returns the iterations taken (negative: the fallback ran)."""
    m = qv.size
    scale = 0.0
    for i in range(m):
        scale = max(scale, abs(qv[i]))
    tol = 1e-13 * scale
    # block principal pivoting (Judice and Pires, 1994): every negative lam leaves the set
    # and every violated wall enters it at once; it settles in a few solves where the
    # one-at-a-time loop after it would take one per wall that changes
    for it in range(_BLOCK_ITER):
        _solve_on(W, qv, lam, on, key, cache_key, cache_L)
        changed = False
        for i in range(m):
            if on[i]:
                if lam[i] < 0.0:
                    on[i] = False
                    changed = True
            else:
                w = qv[i]
                for j in range(m):
                    w += W[i, j] * lam[j]
                if w < -tol:
                    on[i] = True
                    changed = True
        if not changed:
            for i in range(m):
                lam[i] = max(lam[i], 0.0)
            return it + 1
    for it in range(4 * m + 4):
        # one wall at a time: the most negative impulse leaves the set, else the most
        # violated wall enters it
        _solve_on(W, qv, lam, on, key, cache_key, cache_L)
        worst, wi = 0.0, -1
        for i in range(m):
            if on[i] and lam[i] < worst:
                worst, wi = lam[i], i
        if wi >= 0:
            on[wi] = False
            continue
        worst, wi = -tol, -1
        for i in range(m):
            if not on[i]:
                w = qv[i]
                for j in range(m):
                    w += W[i, j] * lam[j]
                if w < worst:
                    worst, wi = w, i
        if wi < 0:
            return it + 1
        on[wi] = True
    # fallback: projected Gauss-Seidel from the last iterate
    for _ in range(_PGS_SWEEPS):
        change = 0.0
        for i in range(m):
            r = qv[i]
            for j in range(m):
                r += W[i, j] * lam[j]
            new = max(0.0, lam[i] - r / W[i, i])
            change = max(change, abs(new - lam[i]) * W[i, i])
            lam[i] = new
        if change <= tol:
            break
    return -1


@njit(cache=True, nogil=True)
def _kernel(A, B, c, Mhi, C, c_diag, ptr, idx, eps, e, ref, q, v, h, centre, cycles, floor,
            max_steps):  # fmt: skip
    n = q.size
    ng = eps.size
    peaks_t = np.empty(cycles + 2)
    peaks_w = np.empty(cycles + 2)
    n_pk = 0
    wm1 = ref @ q - centre  # the reference about the centre one and two steps back
    wm2 = wm1
    cur_max = wm1  # the release is the first cycle's peak candidate
    cur_t = 0.0
    e_imp = 0.0
    e_damp = 0.0
    n_iter = 0  # pivoting passes, summed
    n_contact = 0
    # walls: two per box gap (keys 2 gap + side), POLYGON_SIDES per round hole (after the
    # box walls); wall_gap names each wall's gap
    n_walls_box = 2 * ng
    n_walls = n_walls_box + POLYGON_SIDES * ng
    wall_gap = np.empty(n_walls, dtype=np.int64)
    for gp in range(ng):
        wall_gap[2 * gp] = gp
        wall_gap[2 * gp + 1] = gp
        for side in range(POLYGON_SIDES):
            wall_gap[n_walls_box + POLYGON_SIDES * gp + side] = gp
    cos_t = np.empty(POLYGON_SIDES)
    sin_t = np.empty(POLYGON_SIDES)
    for side in range(POLYGON_SIDES):
        cos_t[side] = math.cos(2.0 * math.pi * side / POLYGON_SIDES)
        sin_t[side] = math.sin(2.0 * math.pi * side / POLYGON_SIDES)
    # active walls: up to 3 coordinates each, with the weights of the separating velocity
    # u = sum_i w_i v[c_i] (and of the impulse, P[c_i] += w_i lambda)
    max_act = 2 * ng + POLYGON_SIDES * ng
    act_c = np.zeros((max_act, 3), dtype=np.int64)
    act_w = np.zeros((max_act, 3))
    act_n = np.zeros(max_act, dtype=np.int64)
    act_key = np.zeros(max_act, dtype=np.int64)
    pushing = np.zeros(n_walls, dtype=np.bool_)  # walls that pushed at the last contact
    cache_key = np.full(max_act + 1, -1, dtype=np.int64)
    cache_L = np.zeros((min(max_act, _CACHE_MAX), min(max_act, _CACHE_MAX)))
    w_keys = np.full(max_act + 1, -1, dtype=np.int64)
    w_prev = np.zeros((min(max_act, _CACHE_MAX), min(max_act, _CACHE_MAX)))
    reason = 2  # max_steps
    k = 0
    for k in range(1, max_steps + 1):
        vf = A @ v - B @ q + c  # the free step
        na = 0
        for gp in range(ng):
            p0, p1 = ptr[gp], ptr[gp + 1]
            if p1 - p0 == 1:
                i = idx[p0]
                for side in range(2):
                    sg = 1.0 if side == 0 else -1.0  # wall at +eps (0) or -eps (1)
                    if eps[gp] - sg * q[i] - 0.5 * h * sg * v[i] <= 0.0:
                        act_c[na, 0] = i
                        act_w[na, 0] = -sg
                        act_n[na] = 1
                        act_key[na] = 2 * gp + side
                        na += 1
            else:
                # a round hole as POLYGON_SIDES plane walls tangent to its circle (module
                # notes); only the first two coordinates span it
                i0, i1 = idx[p0], idx[p0 + 1]
                for side in range(POLYGON_SIDES):
                    cx, cy = cos_t[side], sin_t[side]
                    dist = eps[gp] - cx * q[i0] - cy * q[i1]
                    if dist - 0.5 * h * (cx * v[i0] + cy * v[i1]) <= 0.0:
                        act_c[na, 0] = i0
                        act_c[na, 1] = i1
                        act_w[na, 0] = -cx
                        act_w[na, 1] = -cy
                        act_n[na] = 2
                        act_key[na] = n_walls_box + POLYGON_SIDES * gp + side
                        na += 1
        v_new = vf
        if na:
            qv = np.empty(na)
            gid = np.empty(na, dtype=np.int64)
            for a in range(na):
                u0 = 0.0
                uf = 0.0
                for t in range(act_n[a]):
                    u0 += act_w[a, t] * v[act_c[a, t]]
                    uf += act_w[a, t] * vf[act_c[a, t]]
                gid[a] = wall_gap[act_key[a]]
                qv[a] = uf + e[gid[a]] * min(u0, 0.0)
            need = False
            for a in range(na):
                if qv[a] < 0.0:
                    need = True
            if need:
                n_contact += 1
                # the Delassus matrix of the active walls: the last step's when the walls are
                # the same (plane walls: fixed normals)
                same = na <= w_prev.shape[0] and w_keys[0] == na
                if same:
                    for a in range(na):
                        if w_keys[1 + a] != act_key[a]:
                            same = False
                            break
                if same:
                    W = w_prev[:na, :na]
                else:
                    W = np.zeros((na, na))
                    for a in range(na):
                        for b in range(a + 1):
                            s = 0.0
                            for t in range(act_n[a]):
                                for u in range(act_n[b]):
                                    s += act_w[a, t] * act_w[b, u] * Mhi[act_c[a, t], act_c[b, u]]
                            W[a, b] = s
                            W[b, a] = s
                    if na <= w_prev.shape[0]:
                        w_keys[0] = na
                        for a in range(na):
                            w_keys[1 + a] = act_key[a]
                            for b in range(na):
                                w_prev[a, b] = W[a, b]
                lam = np.zeros(na)
                on = np.empty(na, dtype=np.bool_)
                key = np.empty(na, dtype=np.int64)
                for a in range(na):
                    key[a] = act_key[a]
                    on[a] = pushing[act_key[a]] or qv[a] < 0.0
                n_iter += _lcp(W, qv, lam, on, key, cache_key, cache_L)
                pushing[:] = False
                for a in range(na):
                    pushing[act_key[a]] = lam[a] > 0.0
                v_new = vf.copy()
                for a in range(na):
                    if lam[a] != 0.0:
                        for t in range(act_n[a]):
                            col = act_c[a, t]
                            pw = act_w[a, t] * lam[a]
                            for i in range(n):
                                v_new[i] += Mhi[i, col] * pw
                # energy of the impulse: v_mid . G^T lambda (<= 0: lost)
                for a in range(na):
                    if lam[a] != 0.0:
                        for t in range(act_n[a]):
                            i = act_c[a, t]
                            e_imp -= 0.5 * (v[i] + v_new[i]) * act_w[a, t] * lam[a]
        # damping loss h v_m^T C v_m and the position update
        vm = 0.5 * (v + v_new)
        if c_diag:
            s = 0.0
            for i in range(n):
                s += C[i, i] * vm[i] * vm[i]
            e_damp += h * s
        else:
            e_damp += h * (vm @ (C @ vm))
        q += h * vm
        v[:] = v_new
        w = ref @ q - centre
        # peaks: the largest maximum between up-crossings of the centre (parabola through
        # the three last steps)
        if k >= 2 and wm1 >= wm2 and wm1 > w:
            den = wm2 - 2.0 * wm1 + w
            d = 0.5 * (wm2 - w) / den if den != 0.0 else 0.0
            pk = wm1 - 0.25 * (wm2 - w) * d
            if pk > cur_max:
                cur_max = pk
                cur_t = (k - 1 + d) * h
        if wm1 < 0.0 <= w:
            peaks_t[n_pk] = cur_t
            peaks_w[n_pk] = cur_max
            n_pk += 1
            if n_pk > 1 and cur_max <= floor:
                reason = 1
                break
            if n_pk == cycles + 1:
                reason = 0
                break
            cur_max = -np.inf
        wm2 = wm1
        wm1 = w
    return (peaks_t[:n_pk].copy(), peaks_w[:n_pk].copy(), e_imp, e_damp, k, n_contact, reason,
            n_iter)  # fmt: skip


def run_moreau(
    sys, z0: np.ndarray, v0: np.ndarray | None = None, *, h: float, cycles: int,
    max_steps: int, w_centre: float = 0.0, peak_floor: float = -math.inf,
    radial: list[np.ndarray] | None = None,
) -> MoreauRun:
    """Step a :class:`~jointnet.sim.gaps.GapSystem` from ``(z0, v0)`` (module notes).

    Parameters
    ----------
    sys : GapSystem
        ``G`` must be selection rows (one coordinate per gap).
    z0, v0 : ndarray, shape (n,)
        Start; gaps beyond a wall are put on it.
    h : float
        Step (s), > 0.
    cycles : int
        Stop after this many cycles about ``w_centre`` (>= 1).
    max_steps : int
        Stop after this many steps.
    w_centre : float
        The reference coordinate's oscillation centre (m).
    peak_floor : float
        Stop after the first cycle whose peak about the centre is at or below it (m).
    radial : list of ndarray, optional
        Gap rows (2 or 3, one ``eps``) that form one round hole: a pin whose translations
        share the clearance, with the wall ``|r| = eps`` instead of a box (module notes);
        every other gap has its two plane walls.

    Returns
    -------
    MoreauRun
    """
    G = np.asarray(sys.G, dtype=float)
    gi = np.argmax(np.abs(G), axis=1)
    sel = np.zeros_like(G)
    sel[np.arange(G.shape[0]), gi] = 1.0
    if not np.array_equal(G, sel):
        raise InputError("needs selection rows (one coordinate per gap)", item="G")
    if not (h > 0 and math.isfinite(h)):
        raise InputError(f"must be finite and > 0, got {h!r}", item="h")
    if int(cycles) < 1 or int(max_steps) < 1:
        raise InputError("cycles and max_steps must be >= 1", item="cycles")
    eps_rows = np.asarray(sys.eps, dtype=float)
    e_rows = np.asarray(sys.restitution, dtype=float)
    groups: list[np.ndarray] = []
    seen = np.zeros(gi.size, dtype=bool)
    for rows in radial or []:
        rows = np.asarray(rows, dtype=int)
        if rows.size < 2 or rows.size > 3 or np.any(seen[rows]):
            raise InputError("a round hole takes 2 or 3 distinct gaps", item="radial")
        if not np.allclose(eps_rows[rows], eps_rows[rows[0]], rtol=1e-9, atol=0.0):
            raise InputError("a round hole's gaps need one clearance", item="radial")
        seen[rows] = True
        groups.append(rows)
    groups += [np.array([r]) for r in np.flatnonzero(~seen)]
    ptr = np.concatenate(([0], np.cumsum([g.size for g in groups]))).astype(np.int64)
    idx = (np.concatenate([gi[g] for g in groups]) if groups else np.zeros(0)).astype(np.int64)
    g_eps = np.array([eps_rows[g[0]] for g in groups], dtype=float)
    g_e = np.array([e_rows[g[0]] for g in groups], dtype=float)
    M, K, C = (np.asarray(a, dtype=float) for a in (sys.M, sys.K, sys.C))
    f = np.asarray(sys.f, dtype=float)
    th = THETA
    Mh = M + h * th * C + h * h * th * th * K
    Mhi = np.linalg.inv(Mh)
    Mhi = 0.5 * (Mhi + Mhi.T)
    A = Mhi @ (M - h * (1 - th) * C - h * h * th * (1 - th) * K)
    B = Mhi @ (h * K)
    c = Mhi @ (h * f)
    q = np.array(z0, dtype=float)
    v = np.zeros_like(q) if v0 is None else np.array(v0, dtype=float)
    for g, ep in zip(groups, g_eps, strict=True):  # the start inside its walls
        cols = gi[g]
        r = float(np.linalg.norm(q[cols]))
        if g.size == 1:
            q[cols] = np.clip(q[cols], -ep, ep)
        elif r > ep:
            q[cols] *= ep / r
    e0 = sys.energy(q, v)
    pt, pw, e_imp, e_damp, k, n_c, reason, n_it = _kernel(
        A, B, c, Mhi, np.ascontiguousarray(C), bool(np.count_nonzero(C - np.diag(np.diag(C))) == 0),
        ptr, idx, g_eps, g_e,
        np.asarray(sys.ref, dtype=float), q, v, float(h), float(w_centre), int(cycles),
        float(peak_floor), int(max_steps),
    )  # fmt: skip
    return MoreauRun(
        pt, pw, float(e0), float(sys.energy(q, v)), float(e_imp), float(e_damp), int(k),
        int(n_c), ("cycles", "peak_floor", "max_steps")[int(reason)], int(n_it), q, v,
    )  # fmt: skip
