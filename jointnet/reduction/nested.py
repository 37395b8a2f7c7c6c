"""Nested release states: the slopes of the mode's piecewise-linear force law (docs/theory.md
§R2.4).

Sort the joints by ``eps_ref`` descending. While the reference amplitude lies between
the s-th and (s+1)-th breakpoint, the ``s`` joints with the largest ``eps_ref`` are
still floating and the rest are in contact: state ``s`` releases exactly those. State 0
is the contact state. Each state's frequency and modal stiffness in the reference
coordinate come from the same Ritz machinery with all the floating joints' static
vectors at once,

.. math::

    V_s = [\\Phi, \\Psi_{S_1 \\cup \\dots \\cup S_s}], \\qquad
    k^*_s = \\theta_s \\frac{\\phi_s^T M \\phi_s}{\\phi_s(\\mathrm{ref})^2}

with the full ``Psi^T K0 Psi`` and ``Psi^T M Psi`` computed once. The mode is followed
from state to state by MAC (each state against the previous one), so it is the same
physical mode all along the force law, and at or below the previous state's eigenvalue
(each state releases more: interlacing, :func:`jointnet.reduction.ritz.track`), so the
frequencies never rise as joints release; a state whose followed shape has split
ranks its candidates by their overlap with the contact mode's near-degenerate group.

The states are nested, ``S_1 ⊂ S_2 ⊂ ...``, and with the Ritz vectors ordered state by
state the basis of state ``s`` is the leading ``d_s`` columns of the largest state's.
One Cholesky factorisation of the largest state's (Jacobi-scaled) projected mass,
``M_V = D L L^T D``, therefore gives every state's M-orthonormal coordinates at once:
the factor of a leading block is the leading block of the factor
(:func:`jointnet.reduction.ritz.nested_cholesky`, which drops a numerically dependent
vector instead of pivoting). In those coordinates

.. math::

    A_s = \\left[ L^{-1} D^{-1} K^0_V D^{-1} L^{-T}
          + \\sum_{c \\in S_s} \\Delta k_c \\, w_c w_c^T \\right]_{[:p_s, :p_s]},
    \\qquad w_c = L^{-1} D^{-1} v_c

(``L^-1`` is lower triangular, so the leading entries of ``w_c`` are those of state
``s``), the previous state's tracked mode is the same coordinate vector padded with
zeros, and only the lowest ``m`` + (zero modes) eigenpairs of ``A_s`` are computed
(:func:`jointnet.reduction.ritz.lowest_eigh`), as many as the exact re-solve asks for.
Per state: one partial symmetric eigensolve of size ``p_s``, no factorisation of the
mass and no generalised problem. On the 72-joint hinged-mast example (1,008 DOF, up to
448 Ritz vectors) this took the states from 1.37 s to 0.37 s of CPU with one BLAS
thread, and from 19 s to 0.6-4 s wall with the default threads on a loaded machine.

Even a partial dense solve pays a full tridiagonal reduction per state. By default each
state is instead iterated from the previous one
(:func:`jointnet.reduction.ritz.warm_lowest`): shift-invert subspace iteration whose
operator is a leading block of one inverse Cholesky factor of the largest state's
``A - sigma I`` (:func:`jointnet.reduction.ritz.shift_invert`, with the released springs
by Woodbury), started from the previous state's eigenvectors and the new coordinates.
Most states settle in one iteration. On the antenna example (120 states, up to 736
coordinates) the states went from 1.30 s to 0.46 s; on the 72-joint mast, whose wide
blocks of zero modes take 3-6 iterations, they are 8 % slower than the dense solve. They
agree with it to 2.5e-10 in k* on the antenna and 3e-8 on the mast, where the residuals
reach their rounding floor ``eps |A|``. Small states (under :data:`WARM_MIN_SIZE`
coordinates) and any state that does not settle are solved densely.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jointnet._reference import reference_row
from jointnet._threads import limits_blas
from jointnet.fe import with_contact
from jointnet.model import Model, read_only
from jointnet.reduction.basis import eig_lowest, zero_modes
from jointnet.reduction.joint_modes import (
    MECHANISM_RTOL,
    REF_TOL,
    JointModes,
    ReducedJointModes,
    contact_group,
    contact_vector,
    joint_modes,
)
from jointnet.reduction.ritz import (
    group_of,
    lowest_eigh,
    nested_cholesky,
    shift_invert,
    track,
    warm_lowest,
)

__all__ = [
    "NestedStates",
    "Projection",
    "nested_states",
    "projection",
    "EIGENSOLVERS",
    "WARM_SHIFT",
    "WARM_MIN_SIZE",
]

#: ``eigensolver`` choices of :func:`nested_states`.
EIGENSOLVERS = ("warm", "dense")

#: Shift of the warm solver, ``sigma = -WARM_SHIFT * lambda_contact``: below the zero
#: modes by far more than rounding (``~eps |A|``), and small enough that the zero modes
#: still dominate the shift-inverted spectrum.
WARM_SHIFT = 1e-3
#: States with fewer Ritz coordinates are solved densely: below ~100 the dense solve
#: costs about what one iteration's Python overhead does.
WARM_MIN_SIZE = 96


@dataclass(frozen=True)
class NestedStates:
    """Frequencies and modal stiffnesses of the nested release states.

    Attributes
    ----------
    order : ndarray of int, shape (J,)
        Joint indices (into ``model.joints``) by ``eps_ref`` descending.
    names : tuple of str, length J
    eps_ref : ndarray, shape (J,)
        The breakpoints, descending, m (or rad).
    freq_hz : ndarray, shape (J + 1,)
        State s (s joints floating) frequency, Hz; ``freq_hz[0]`` is the contact one.
    m_star, k_star : ndarray, shape (J + 1,)
        Modal mass and stiffness in the reference coordinate (kg, N/m).
    mac_previous : ndarray, shape (J + 1,)
        MAC of each state's mode against the previous state's (1 for state 0).
    mac_contact : ndarray, shape (J + 1,)
        MAC against the contact mode.
    mechanism, floating : ndarray of bool, shape (J + 1,)
        As in :class:`jointnet.reduction.JointModes`, per state.
    n_zero : ndarray of int, shape (J + 1,)
        Zero-frequency modes of each state (rigid-body modes and mechanisms).
    exact : bool
    """

    order: np.ndarray
    names: tuple[str, ...]
    eps_ref: np.ndarray
    freq_hz: np.ndarray
    m_star: np.ndarray
    k_star: np.ndarray
    mac_previous: np.ndarray
    mac_contact: np.ndarray
    mechanism: np.ndarray
    floating: np.ndarray
    n_zero: np.ndarray
    exact: bool


@dataclass(frozen=True)
class Projection:
    """``Psi^T K0 Psi`` and ``Psi^T M Psi`` of every static vector of a basis, once.

    The largest state's projected matrices are these blocks in the release order's
    column order (module notes); a caller that solves the states of many release orders
    on one basis (a clearance sweep, :mod:`jointnet.sweeps`) computes them once and
    passes them to :func:`nested_states`, which then only permutes them.

    Attributes
    ----------
    KSS, MSS : ndarray, shape (k n_blocks, k n_blocks)
        In the basis' column order (``Psi``'s), N/m and kg in the basis' units.
    """

    KSS: np.ndarray
    MSS: np.ndarray


def projection(jm: JointModes) -> Projection:
    """The :class:`Projection` of ``jm``'s reduced basis.

    Cost: two sparse products with all ``k n_blocks`` static vectors and two dense
    ``(k n_blocks)^2 n`` products (about 50 ms on the 72-joint mast, 1,008 DOF).
    """
    b = getattr(jm, "basis", None)  # a ReducedJointModes' (the exact path has none)
    if b is None:
        raise ValueError("projection needs joint modes with a reduced basis")
    cols = np.arange(b.Psi.shape[1])
    KPs, MPs = b.products(cols)
    Ps = np.ascontiguousarray(b.Psi)
    return Projection(KSS=read_only(Ps.T @ KPs), MSS=read_only(Ps.T @ MPs))


def _followed_group(theta, tr, lam_c: float, mech_rtol: float) -> np.ndarray:
    """Indices of the followed mode's group among a state's ascending ``theta``.

    The zero-frequency modes when it floats; else the chain of neighbours within
    :data:`jointnet.reduction.ritz.PAIR_RTOL` of its eigenvalue.
    """
    theta = np.asarray(theta, float)
    zero = theta <= mech_rtol * lam_c
    if tr.floating:
        return np.flatnonzero(zero)
    i = int(np.argmin(np.abs(theta - tr.theta_mode)))
    g = group_of(theta, i)
    return g[~zero[g]]


def _next_bounds(theta, gi, tr, ceiling: float) -> tuple[float, float]:
    """Bound and top (:func:`jointnet.reduction.ritz.track`) for the state after this.

    The bound is this state's followed eigenvalue (as reported, capped or not); the
    top is its group's highest eigenvalue, never above the contact mode's group
    (``ceiling``): a turned pair may trade shape up to its partner, no further.
    """
    bound = float(tr.theta)
    if tr.floating or not np.size(gi):
        return bound, bound
    return bound, max(bound, min(float(np.max(np.asarray(theta)[gi])), float(ceiling)))


@limits_blas
def nested_states(
    jm: JointModes | Model,
    mode: int = 1,
    *,
    exact: bool = False,
    n_base: int | None = None,
    mech_rtol: float = MECHANISM_RTOL,
    eigensolver: str = "warm",
    progress=None,
    projected: Projection | None = None,
    stats: dict | None = None,
) -> NestedStates:
    """Each nested release state's tracked frequency and modal stiffness (module notes).

    .. math::

        K_{V_s} y = \\theta M_{V_s} y, \\quad f_s = \\sqrt{\\theta_s} / 2\\pi

    Parameters
    ----------
    jm : JointModes or Model
        From :func:`jointnet.reduction.joint_modes` (reduced, for its basis and
        ``eps_ref``), or a model (solved here for ``mode``).
    mode : int
        1-based elastic contact mode, used only when ``jm`` is a model.
    exact : bool
        Full re-solves per state instead of the Ritz solve.
    n_base : int, optional
        Passed to :func:`joint_modes` when ``jm`` is a model.
    mech_rtol : float
    progress : callable, optional
        ``progress(done, total)`` before each release state (a bar on large models).
    eigensolver : {"warm", "dense"}
        Reduced states' eigensolver: ``"warm"`` (default) iterates from the previous
        state (:func:`jointnet.reduction.ritz.warm_lowest`, dense where it does not
        settle); ``"dense"`` solves every state from scratch
        (:func:`jointnet.reduction.ritz.lowest_eigh`), for verification and for
        bases whose warm states take many iterations (``stats``).
    projected : Projection, optional
        :func:`projection` of ``jm``'s basis, computed once by a caller that solves
        many release orders on it; the same matrices as computed here, permuted.
    stats : dict, optional
        Filled with ``warm_iterations``: the subspace iterations of each state the warm
        solver settled (empty for ``"dense"``), and ``dense_states``: states solved
        densely.

    Returns
    -------
    NestedStates

    Notes
    -----
    Cost (reduced): ``Psi^T K0 Psi`` and ``Psi^T M Psi`` once, O(nnz(K) k + n k^2), one
    Cholesky factorisation and two triangular solves of the largest state's size
    ``d = m + k n_blocks``, O(d^3), then per state a partial eigensolve of the leading
    block, O(d_s^3) with a small constant (the tridiagonal reduction) plus
    O(d_s^2 p_s) for the ``p_s`` eigenvectors (module notes). Exact: one factorisation
    and eigensolve per state.

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> ns = nested_states(load_fe_model(Config1(gravity=0.0), elements=10))
    >>> ns.freq_hz.shape, bool(ns.floating[1])
    ((2,), True)
    """
    if eigensolver not in EIGENSOLVERS:
        raise ValueError(f"eigensolver must be one of {EIGENSOLVERS}, not {eigensolver!r}")

    if not isinstance(jm, ReducedJointModes):
        model = jm if isinstance(jm, Model) else jm.system.model
        jm = joint_modes(model, mode, n_base=n_base, sides=False, mech_rtol=mech_rtol)
    assert isinstance(jm, ReducedJointModes)  # exact=False: the reduced path
    b = jm.basis
    system = jm.system
    cs = system.clearance
    order_p = np.argsort(-jm.eps_ref, kind="stable")
    J = order_p.size
    elastic = np.flatnonzero(~b.zero)
    coef = np.asarray(jm.contact_coef)
    lam_c = float(b.lam @ coef**2)
    n_zero = int(np.count_nonzero(b.zero))
    t = reference_row(system, jm.reference)
    r_c = float(t @ (b.Phi @ coef))

    freq = np.zeros(J + 1)
    mstar = np.zeros(J + 1)
    kstar = np.zeros(J + 1)
    mac_prev = np.ones(J + 1)
    mac_con = np.ones(J + 1)
    mech = np.zeros(J + 1, bool)
    floating = np.zeros(J + 1, bool)
    zeros = np.zeros(J + 1, int)
    zeros[0] = n_zero
    freq[0] = jm.f_contact
    mstar[0] = jm.m_star_contact
    kstar[0] = jm.k_star_contact

    def normalise(r):
        ok = jm.reference is not None and abs(r) > REF_TOL * abs(r_c)
        return (1.0 / r**2) if ok else 1.0

    if exact:
        # The exact solve of state s asks for as many modes as the reduced one found
        # zero-frequency modes, plus the basis' m: the followed mode must be among them.
        red = nested_states(jm, exact=False, mech_rtol=mech_rtol)
        n_zero_red = red.n_zero
        sig = -1e-4 * float(b.lam[elastic[0]])
        lamx, Xc, _ = eig_lowest(system.K, system.M, b.m, sig)
        zc = zero_modes(system.K, lamx, Xc)
        lam_c, coef_x = contact_vector(lamx, zc, t @ Xc, jm.mode)
        q_c = Xc @ coef_x
        n_zero = int(np.count_nonzero(zc))
        freq[0] = np.sqrt(lam_c) / (2 * np.pi)
        m0 = normalise(float(t @ q_c))
        mstar[0], kstar[0] = m0, lam_c * m0
        prev = last = q_c
        bound = lam_c
        gc = contact_group(lamx, zc, jm.mode)
        ceiling = top = float(np.max(lamx[gc]))
        MG = np.asarray(system.M @ Xc[:, gc])  # the contact group, times M
        contact = np.ones(cs.k, bool)
        for s in range(1, J + 1):
            if progress is not None:
                progress(s - 1, J)
            contact[jm.entries[order_p[s - 1]]] = False
            K = with_contact(system, contact).K
            n_want = min(b.m + int(n_zero_red[s]), system.n - 2)
            theta, X, _ = eig_lowest(K, system.M, n_want, sig)
            Mp = system.M @ prev
            c = X.T @ Mp / np.sqrt(prev @ Mp)
            gw = np.sum((X.T @ MG) ** 2, axis=1)
            tr = track(theta, X, c, lam_c, n_zero, mech_rtol, bound=bound, top=top, group=gw)
            # the next state releases more: its followed eigenvalue is at most this one
            gi = _followed_group(theta, tr, lam_c, mech_rtol)
            bound, top = _next_bounds(theta, gi, tr, ceiling)
            zeros[s] = int(np.count_nonzero(theta <= mech_rtol * lam_c))
            Mq = system.M @ q_c
            mac_con[s] = float((tr.y @ Mq) ** 2 / (q_c @ Mq))
            Ml = system.M @ last
            mac_prev[s] = float((tr.y @ Ml) ** 2 / (last @ Ml))
            last = tr.y

            mstar[s] = normalise(float(t @ tr.y))
            kstar[s] = tr.theta * mstar[s]
            freq[s] = np.sqrt(tr.theta) / (2 * np.pi)
            mech[s], floating[s] = tr.mechanism, tr.floating
            prev = tr.y
    elif J:
        S_all = np.concatenate([jm.entries[p] for p in order_p])
        cols_all = np.concatenate([b.columns(jm.entries[p]) for p in order_p])
        Ps = b.Psi[:, cols_all]
        if projected is None:
            KPs, MPs = b.products(cols_all)
            KSS, MSS = Ps.T @ KPs, Ps.T @ MPs
        else:
            sel = np.ix_(cols_all, cols_all)
            KSS, MSS = projected.KSS[sel], projected.MSS[sel]
        m = b.m
        # The largest state's projected matrices, ordered state by state: state s is a
        # leading block of them (springs aside, added below as each entry is released).
        Kv = np.block([[b.PKP, b.PKS[:, cols_all]], [b.PKS[:, cols_all].T, KSS]])
        Mv = np.block([[b.PMP, b.PMS[:, cols_all]], [b.PMS[:, cols_all].T, MSS]])
        rows_all = np.hstack([b.row_Phi[S_all], b.row_Psi[S_all][:, cols_all]])
        tv_all = np.concatenate([t @ b.Phi, t @ Ps])
        nb = nested_cholesky(0.5 * (Kv + Kv.T), 0.5 * (Mv + Mv.T))
        W = nb.transform(rows_all.T)  # (d_kept, entries): each spring's vector
        tz = nb.transform(tv_all)
        cz = nb.coords(np.concatenate([coef, np.zeros(Kv.shape[0] - m)]))
        A = nb.A.copy()
        dk_all = b.dk[S_all]
        spr = np.flatnonzero(dk_all != 0)  # entries whose release changes a spring
        op = (
            shift_invert(nb.A, -WARM_SHIFT * lam_c, W[:, spr], dk_all[spr])
            if eigensolver == "warm"
            else None
        )
        rng = np.random.default_rng(0)
        prev = last = cz
        bound = lam_c
        grp_c = contact_group(b.lam, b.zero, jm.mode)
        ceiling = top = float(np.max(b.lam[grp_c]))
        E = np.zeros((Kv.shape[0], grp_c.size))
        E[grp_c, np.arange(grp_c.size)] = 1.0
        G = nb.L.T @ (E[nb.keep] * nb.scale[:, None])  # the contact group's coordinates
        Zp = np.zeros((m, 0))
        iterations: list[int] = []
        n_dense = 0
        ns = 0
        d_full = m
        for s in range(1, J + 1):
            if progress is not None:
                progress(s - 1, J)
            new = np.arange(ns, ns + jm.entries[order_p[s - 1]].size)
            ns += new.size
            d_full += new.size * b.n_blocks
            if np.any(dk_all[new]):
                Wn = W[:, new]
                A += (Wn * dk_all[new]) @ Wn.T
            dk_ = int(nb.n_kept[d_full])
            # The lowest m + (zero modes) eigenpairs, as the exact re-solve asks for: a
            # state has at most one zero mode more per newly released entry.
            p = min(dk_, m + int(zeros[s - 1]) + new.size)
            out = None
            if op is not None and dk_ >= WARM_MIN_SIZE:
                # Start from the previous state's pairs and the state's new coordinates
                # (and its new springs' vectors): they span nearly all of its modes.
                d0 = Zp.shape[0]
                X0 = np.zeros((dk_, Zp.shape[1] + dk_ - d0))
                X0[:d0, : Zp.shape[1]] = Zp
                X0[np.arange(d0, dk_), Zp.shape[1] + np.arange(dk_ - d0)] = 1.0
                with_spring = new[dk_all[new] != 0]
                if with_spring.size:
                    X0 = np.hstack([X0, W[:dk_, with_spring]])
                out = warm_lowest(
                    A[:dk_, :dk_],
                    op,
                    np.arange(int(np.count_nonzero(spr < ns))),
                    X0,
                    p,
                    prev[:dk_],
                    lam_c,
                    n_zero,
                    mech_rtol,
                    rng,
                    bound=bound,
                    top=top,
                    prev_group=G[:dk_],
                )
            if out is not None and np.count_nonzero(out[0] <= mech_rtol * lam_c) <= p - m:
                theta, Z, tr = out[0], out[1], out[2]
                iterations.append(int(out[3]))
            else:
                n_dense += 1
                theta, Z = lowest_eigh(A[:dk_, :dk_], p)
                while p < dk_ and np.count_nonzero(theta <= mech_rtol * lam_c) > p - m:
                    # More near-zero modes than released entries (soft springs): widen.
                    p = min(dk_, 2 * p)
                    theta, Z = lowest_eigh(A[:dk_, :dk_], p)
                c = Z.T @ prev[:dk_]
                gw = np.sum((Z.T @ G[:dk_]) ** 2, axis=1)
                tr = track(theta, Z, c, lam_c, n_zero, mech_rtol, bound=bound, top=top, group=gw)
            Zp = Z
            gi = _followed_group(theta, tr, lam_c, mech_rtol)
            bound, top = _next_bounds(theta, gi, tr, ceiling)
            zeros[s] = int(np.count_nonzero(theta <= mech_rtol * lam_c))
            mac_con[s] = float(tr.y @ cz[:dk_]) ** 2
            mac_prev[s] = float(tr.y @ last[:dk_]) ** 2
            last = np.zeros(nb.A.shape[0])
            last[:dk_] = tr.y
            mstar[s] = normalise(float(tz[:dk_] @ tr.y))
            kstar[s] = tr.theta * mstar[s]
            freq[s] = np.sqrt(tr.theta) / (2 * np.pi)
            mech[s], floating[s] = tr.mechanism, tr.floating
            prev = last
        if stats is not None:
            stats.update(warm_iterations=iterations, dense_states=n_dense)
    return NestedStates(
        order=read_only(jm.joints[order_p]),
        names=tuple(jm.names[p] for p in order_p),
        eps_ref=read_only(jm.eps_ref[order_p]),
        freq_hz=read_only(freq),
        m_star=read_only(mstar),
        k_star=read_only(kstar),
        mac_previous=read_only(mac_prev),
        mac_contact=read_only(mac_con),
        mechanism=read_only(mech),
        floating=read_only(floating),
        n_zero=read_only(zeros),
        exact=bool(exact),
    )
