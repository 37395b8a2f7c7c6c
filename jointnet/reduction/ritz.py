"""Small dense Rayleigh-Ritz problems on the reduced basis and their eigensolvers.

Mode tracking by MAC is :mod:`jointnet.reduction.tracking` (its names are importable
from here too).

A release state is a set ``S`` of clearance entries that float. Its Ritz basis is
``V = [Phi, Psi_S]`` (:mod:`jointnet.reduction.basis`), whose projected matrices are
assembled from precomputed blocks plus the springs of the state,

.. math::

    K_V = \\begin{bmatrix} \\Phi^T K^0 \\Phi & \\Phi^T K^0 \\Psi_S \\\\
          \\cdot & \\Psi_S^T K^0 \\Psi_S \\end{bmatrix}
          + \\sum_{c \\in S} \\Delta k_c \\, v_c v_c^T, \\qquad
    v_c = V^T e_c, \\qquad
    M_V = \\begin{bmatrix} \\Phi^T M \\Phi & \\Phi^T M \\Psi_S \\\\
          \\cdot & \\Psi_S^T M \\Psi_S \\end{bmatrix}

never through a difference of the rigid penalty and ``k0`` (``Delta k_c = k0_c`` for a
rigid entry, whose contact is not in ``K^0`` at all).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.linalg.lapack

from jointnet.reduction.tracking import (
    CLUSTER_RTOL,
    PAIR_RTOL,
    TRACK_RTOL,
    Tracked,
    TrackingError,
    cluster_labels,
    group_of,
    track,
)

__all__ = [
    "projected",
    "small_eig",
    "NestedRitz",
    "nested_cholesky",
    "lowest_eigh",
    "ShiftInvert",
    "shift_invert",
    "warm_lowest",
    "Tracked",
    "TrackingError",
    "track",
    "group_of",
    "cluster_labels",
    "TRACK_RTOL",
    "PAIR_RTOL",
    "CLUSTER_RTOL",
    "ORTH_TOL",
]

#: Directions of the projected mass below this fraction of its largest eigenvalue (after
#: Jacobi scaling) are dropped: the basis vectors are nearly dependent there.
ORTH_TOL = 1e-10
#: Residual tolerance of :func:`warm_lowest`, relative to the larger of the wanted
#: eigenvalues and the followed one. The eigenvalue error is about the residual squared
#: over the gap and the shape error the residual over the gap, so 1e-9 keeps both far
#: below the dense solve's own differences that matter (measured: tracked eigenvalues
#: within 1.3e-12 of ``?syevx`` on all 120 antenna states).
WARM_RTOL = 1e-9
#: Vectors beyond the wanted ones in :func:`warm_lowest`'s block: the subspace iteration
#: converges like ``theta_wanted / theta_(q+1)``, and a few more vectors widen that gap.
#: 8 was the fastest of 4, 8, 16, 24 on the antenna (the count hardly matters there).
WARM_GUARD = 8
#: Iterations before :func:`warm_lowest` gives up (its caller then solves densely).
WARM_MAXITER = 40


def projected(
    basis,
    S: np.ndarray,
    extra: np.ndarray | None = None,
    extra_products: tuple[np.ndarray, np.ndarray] | None = None,
):
    """Projected stiffness and mass of the release state ``S`` (module notes).

    Parameters
    ----------
    basis : ReducedBasis
    S : ndarray of int, shape (s,)
        Clearance entries that float.
    extra : ndarray, shape (n, p), optional
        Further Ritz vectors appended after ``Psi_S``.
    extra_products : (ndarray, ndarray), optional
        ``K0 @ extra`` and ``M @ extra`` when the caller has them (made here otherwise).

    Returns
    -------
    Kv, Mv : ndarray, shape (m + s n_blocks + p, m + s n_blocks + p)
        In the coordinates ``[Phi, Psi[:, basis.columns(S)], extra]``.

    Notes
    -----
    Cost: for one whole joint and no ``extra``, O((m + s)^2) from the blocks made with
    the basis (no array of length n); otherwise O(nnz(K) s + n s^2) for the products,
    and O(n (m + s) p) for ``extra``.
    """
    S = np.asarray(S, int)
    b = basis
    cols = b.columns(S)
    jp = np.unique(b.joint_of_entry[S])
    if jp.size == 1 and np.array_equal(S, np.flatnonzero(b.joint_of_entry == jp[0])):
        # One whole joint: its Gram blocks were made with the basis.
        SKS, SMS = b.gram_K[int(jp[0])], b.gram_M[int(jp[0])]
    else:
        KPs, MPs = b.products(cols)
        Ps = b.Psi[:, cols]
        SKS, SMS = Ps.T @ KPs, Ps.T @ MPs
    Kv = np.block([[b.PKP, b.PKS[:, cols]], [b.PKS[:, cols].T, SKS]])
    Mv = np.block([[b.PMP, b.PMS[:, cols]], [b.PMS[:, cols].T, SMS]])
    rows = np.hstack([b.row_Phi[S], b.row_Psi[S][:, cols]])
    if extra is not None and extra.shape[1]:
        Z = extra
        if extra_products is None:
            KZ, MZ = np.asarray(b.K0 @ Z), np.asarray(b.system.M @ Z)
        else:
            KZ, MZ = extra_products
        V = (b.Phi, b.Psi[:, cols])
        kz = np.vstack([V[0].T @ KZ, V[1].T @ KZ])
        mz = np.vstack([V[0].T @ MZ, V[1].T @ MZ])
        Kv = np.block([[Kv, kz], [kz.T, Z.T @ KZ]])
        Mv = np.block([[Mv, mz], [mz.T, Z.T @ MZ]])
        rows = np.hstack([rows, Z[b.system.clearance.q_index[S]]])
    if S.size:
        Kv = Kv + (rows.T * b.dk[S]) @ rows
    return 0.5 * (Kv + Kv.T), 0.5 * (Mv + Mv.T)


def small_eig(Kv: np.ndarray, Mv: np.ndarray, tol: float = ORTH_TOL):
    """All eigenpairs of a small projected problem, by canonical orthogonalisation.

    .. math::

        D^{-1} M_V D^{-1} = U W U^T, \\quad X = D^{-1} U_+ W_+^{-1/2} Y, \\quad
        (X^T K_V X) \\text{ diagonal}, \\; X^T M_V X = I

    where ``D = diag(M_V)^{1/2}`` and ``+`` keeps the eigenvalues above ``tol`` times
    the largest.

    Parameters
    ----------
    Kv, Mv : ndarray, shape (d, d)
    tol : float

    Returns
    -------
    theta : ndarray, shape (p,)
        Ascending Ritz values, rad^2/s^2 (``p <= d``).
    X : ndarray, shape (d, p)
        Ritz vectors, ``X^T Mv X = I``.

    Examples
    --------
    >>> theta, X = small_eig(np.diag([4.0, 1.0]), np.eye(2))
    >>> theta.tolist()
    [1.0, 4.0]
    """
    d = np.sqrt(np.abs(np.diag(Mv)))
    d[d == 0] = 1.0
    Ms = Mv / np.outer(d, d)
    Ks = Kv / np.outer(d, d)
    w, U = np.linalg.eigh(0.5 * (Ms + Ms.T))
    keep = w > tol * w.max()
    W = U[:, keep] / np.sqrt(w[keep])
    Kt = W.T @ Ks @ W
    theta, Y = np.linalg.eigh(0.5 * (Kt + Kt.T))
    return theta, (W @ Y) / d[:, None]


@dataclass(frozen=True)
class NestedRitz:
    """Orthonormal coordinates of a nested family of Ritz bases (:func:`nested_cholesky`).

    Attributes
    ----------
    keep : ndarray of bool, shape (d,)
        Basis vectors kept (the others are numerically dependent on earlier ones).
    n_kept : ndarray of int, shape (d + 1,)
        ``n_kept[j]``: kept vectors among the first ``j``; the leading ``j`` basis
        vectors have the leading ``n_kept[j]`` orthonormal coordinates.
    L : ndarray, shape (p, p)
        Lower Cholesky factor of the kept, Jacobi-scaled mass ``D^-1 M_V D^-1``.
    scale : ndarray, shape (p,)
        ``D`` on the kept vectors: ``sqrt(diag(M_V))``.
    A : ndarray, shape (p, p)
        ``L^-1 D^-1 K_V D^-1 L^-T``: the stiffness in the orthonormal coordinates.
    """

    keep: np.ndarray
    n_kept: np.ndarray
    L: np.ndarray
    scale: np.ndarray
    A: np.ndarray

    def transform(self, r: np.ndarray) -> np.ndarray:
        """A row functional ``r . y`` in orthonormal coordinates: ``L^-1 D^-1 r``.

        ``r`` has shape (d,) or (d, q); the result (p,) or (p, q). Lower triangular,
        so its leading entries depend only on the leading entries of ``r``.
        """
        rk = np.asarray(r, float)[self.keep]
        rk = rk / (self.scale if rk.ndim == 1 else self.scale[:, None])
        return scipy.linalg.solve_triangular(self.L, rk, lower=True, check_finite=False)

    def coords(self, y: np.ndarray) -> np.ndarray:
        """Orthonormal coordinates ``z = L^T D y`` of a vector ``y`` (shape (d,)) that
        has no component along the dropped basis vectors."""
        return self.L.T @ (np.asarray(y, float)[self.keep] * self.scale)


def nested_cholesky(Kv: np.ndarray, Mv: np.ndarray, tol: float = ORTH_TOL) -> NestedRitz:
    """M-orthonormal coordinates of every leading block of a Ritz basis at once.

    .. math::

        D^{-1} M_V D^{-1} = L L^T, \\quad A = L^{-1} D^{-1} K_V D^{-1} L^{-T}, \\quad
        y = D^{-1} L^{-T} z

    The Cholesky factor of a leading block of a matrix is the leading block of its
    factor, and ``L^-1`` is lower triangular too: the first ``j`` basis vectors have as
    coordinates the first ``n_kept[j]`` of ``z``, with stiffness ``A[:p, :p]``. So a
    family of nested states ``S_1 ⊂ S_2 ⊂ ...`` needs one factorisation, not one
    eigendecomposition of the mass per state. Pivoting would break the nesting; a basis
    vector whose residual (squared M-distance from the span of the ones before it,
    after Jacobi scaling) is at most ``tol`` is dropped instead (canonical
    orthogonalisation, :func:`small_eig`, drops the same kind of direction).

    Parameters
    ----------
    Kv, Mv : ndarray, shape (d, d)
        Projected stiffness and mass, symmetric (units of ``K`` and ``M``).
    tol : float

    Returns
    -------
    NestedRitz

    Examples
    --------
    >>> V = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1e-9]])
    >>> nr = nested_cholesky(V.T @ np.diag([1.0, 2.0, 3.0]) @ V, V.T @ V)
    >>> nr.keep.tolist(), np.linalg.eigvalsh(nr.A).round(6).tolist()
    ([True, True, False], [1.0, 2.0])
    """
    d = Kv.shape[0]
    D = np.sqrt(np.abs(np.diag(Mv)))
    D[D == 0] = 1.0
    Ms = Mv / np.outer(D, D)
    keep = np.ones(d, bool)
    try:
        L = np.linalg.cholesky(Ms)
        ok = bool(np.all(np.diag(L) ** 2 > tol))
    except np.linalg.LinAlgError:
        ok = False
    if not ok:
        # Left-looking Cholesky, one column at a time, skipping dependent columns.
        L = np.zeros((d, d))
        nk = 0
        for j in range(d):
            lj = L[j, :nk]
            r = Ms[j, j] - lj @ lj
            if r <= tol:
                keep[j] = False
                continue
            ljj = np.sqrt(r)
            L[j, nk] = ljj
            L[j + 1 :, nk] = (Ms[j + 1 :, j] - L[j + 1 :, :nk] @ lj) / ljj
            nk += 1
        L = L[keep][:, :nk]
    Dk = D[keep]
    Ks = Kv[np.ix_(keep, keep)] / np.outer(Dk, Dk)
    B = scipy.linalg.solve_triangular(L, Ks, lower=True, check_finite=False)
    A = scipy.linalg.solve_triangular(L, B.T, lower=True, check_finite=False)
    n_kept = np.concatenate([[0], np.cumsum(keep)])
    return NestedRitz(keep=keep, n_kept=n_kept, L=L, scale=Dk, A=0.5 * (A + A.T))


def lowest_eigh(A: np.ndarray, p: int):
    """The ``p`` lowest eigenpairs of a dense symmetric matrix.

    .. math::

        A z_i = \\theta_i z_i, \\quad i = 1 \\dots p

    Parameters
    ----------
    A : ndarray, shape (d, d)
    p : int
        ``1 <= p <= d``.

    Returns
    -------
    theta : ndarray, shape (p,)
        Ascending (units of ``A``).
    Z : ndarray, shape (d, p)
        Orthonormal eigenvectors.

    Notes
    -----
    A subset costs the tridiagonal reduction and ``p`` eigenvectors (LAPACK ``?syevx``:
    on a d = 448, p = 66 state, 26 ms against 37 ms for the full ``?syevd`` and 72 ms
    for ``?syevr``).

    Examples
    --------
    >>> lowest_eigh(np.diag([3.0, 1.0, 2.0]), 2)[0].tolist()
    [1.0, 2.0]
    """
    d = A.shape[0]
    if p >= d or d < 64:
        theta, Z = np.linalg.eigh(A)
        return theta[:p], Z[:, :p]
    return scipy.linalg.eigh(
        A, subset_by_index=[0, p - 1], driver="evx", check_finite=False, overwrite_a=False
    )


@dataclass(frozen=True)
class ShiftInvert:
    """The inverse Cholesky factor of ``A - sigma I``, valid for every leading block.

    The factor of a leading block is the leading block of the factor, and so is its
    inverse (lower triangular), so one factorisation of the largest state serves every
    nested state (:func:`shift_invert`). The inverse is kept rather than the factor:
    applying a leading block of it is a matrix product on a view, where a triangular
    solve would copy the block each time. Springs of the states
    (``Delta k_c w_c w_c^T``, nonzero only for entries with a floating stiffness or a
    finite contact spring) enter by the Woodbury identity through ``G = L^-1 W``, whose
    leading rows are those of every leading block too.

    Attributes
    ----------
    Linv : ndarray, shape (d, d)
        ``L^-1`` (lower), ``L L^T = A - sigma I``.
    sigma : float
        The shift (units of ``A``), below the spectrum.
    norm : float
        An upper bound of ``|A|_2`` (its largest absolute row sum): the scale of
        rounding in residuals.
    G : ndarray, shape (d, r)
        ``L^-1 W`` for the ``r`` springs (empty when there are none).
    dk : ndarray, shape (r,)
        Their stiffness changes, in the units of ``A``.
    """

    Linv: np.ndarray
    sigma: float
    norm: float
    G: np.ndarray
    dk: np.ndarray

    def operator(self, d: int, springs: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """``X -> (A_s - sigma I)^-1 X`` for the leading ``d`` block with ``springs`` on.

        .. math::

            (L L^T + W C W^T)^{-1} = L^{-T} \\left[I - G (C^{-1} + G^T G)^{-1} G^T\\right] L^{-1}

        ``springs`` indexes the columns of ``G`` (and ``dk``) released in the state; the
        capacitance matrix is factored once here, for every application.
        """
        Li = self.Linv[:d, :d]
        if not springs.size:
            return lambda X: Li.T @ (Li @ X)
        G = self.G[:d, springs]
        cap = scipy.linalg.lu_factor(np.diag(1.0 / self.dk[springs]) + G.T @ G)

        def apply(X: np.ndarray) -> np.ndarray:
            Y = Li @ X
            return Li.T @ (Y - G @ scipy.linalg.lu_solve(cap, G.T @ Y))

        return apply

    def apply(self, d: int, X: np.ndarray, springs: np.ndarray) -> np.ndarray:
        """``(A_s - sigma I)^-1 X``: :meth:`operator` applied once."""
        return self.operator(d, springs)(X)


def shift_invert(A: np.ndarray, sigma: float, W: np.ndarray | None = None, dk=None):
    """Factor ``A - sigma I`` once for all its leading blocks (:class:`ShiftInvert`).

    Parameters
    ----------
    A : ndarray, shape (d, d)
        Symmetric, without the springs.
    sigma : float
        Below the lowest eigenvalue of every state (units of ``A``).
    W : ndarray, shape (d, r), optional
        Spring vectors (columns) in the coordinates of ``A``.
    dk : ndarray, shape (r,), optional
        Their nonzero stiffness changes.

    Returns
    -------
    ShiftInvert or None
        None when ``A - sigma I`` is not positive definite (the caller then solves each
        state densely).

    Notes
    -----
    Cost: one Cholesky factorisation and one triangular inverse, ``2 d^3 / 3``, and
    ``d^2 r`` for ``G``. The explicit inverse costs accuracy only in the iteration's
    operator, about ``cond(L) eps``: the Ritz values and residuals use ``A`` itself.
    """
    d = A.shape[0]
    try:
        L = np.linalg.cholesky(A - sigma * np.eye(d))
    except np.linalg.LinAlgError:
        return None
    Linv, info = scipy.linalg.lapack.dtrtri(L, lower=1)
    if info != 0 or not np.all(np.isfinite(Linv)):
        return None
    Linv = np.ascontiguousarray(np.tril(Linv))
    if W is None or not W.shape[1]:
        G, dks = np.zeros((d, 0)), np.zeros(0)
    else:
        G = Linv @ W
        dks = np.asarray(dk, float)
    return ShiftInvert(
        Linv=Linv, sigma=float(sigma), norm=float(np.abs(A).sum(axis=1).max()), G=G, dk=dks
    )


def warm_lowest(
    A: np.ndarray,
    op: ShiftInvert,
    springs: np.ndarray,
    X0: np.ndarray,
    p: int,
    prev: np.ndarray,
    lam_ref: float,
    n_zero_contact: int,
    mech_rtol: float,
    rng: np.random.Generator,
    *,
    rtol: float = WARM_RTOL,
    guard: int = WARM_GUARD,
    maxiter: int = WARM_MAXITER,
    bound: float | None = None,
    top: float | None = None,
    prev_group: np.ndarray | None = None,
):
    """The lowest eigenpairs of a state by shift-invert subspace iteration from a start.

    .. math::

        Y = (A - \\sigma I)^{-1} X, \\quad Q = \\mathrm{orth}(Y), \\quad
        (Q^T A Q) S = S \\Theta, \\quad X \\leftarrow Q S

    until the mode that follows ``prev`` (:func:`track`) is settled: every Ritz pair up
    to and one past its cluster (or past the zero-frequency modes when it floats) has
    a residual ``|A x - theta x|`` within ``rtol`` of the wanted eigenvalues' scale,
    and its cluster's MAC exceeds 1/2, so that no other cluster can outweigh it. A
    tracked MAC at or below 1/2 needs all ``p`` pairs converged. Used on nested states
    (:mod:`jointnet.reduction.nested`), whose previous eigenvectors and new coordinates
    span nearly all of the new ones: most states settle in one to a few iterations,
    against a full tridiagonal reduction for the dense solve (:func:`lowest_eigh`).

    Parameters
    ----------
    A : ndarray, shape (d, d)
        The state's symmetric matrix (units of rad^2/s^2 here).
    op : ShiftInvert
        Factor of the largest state's ``A - sigma I``.
    springs : ndarray of int
        Columns of ``op.G`` released in this state.
    X0 : ndarray, shape (d, q0)
        Start vectors (previous eigenvectors, new coordinates); filled up to
        ``p + guard`` with seeded random vectors.
    p : int
        Pairs returned.
    prev : ndarray, shape (d,)
        The followed mode, unit norm.
    lam_ref, n_zero_contact, mech_rtol
        As in :func:`track`.
    rng : numpy.random.Generator
        Source of the guard vectors (seeded by the caller: the result is reproducible).
    rtol, guard, maxiter
        Module constants by default.
    bound, top : float, optional
        Passed to :func:`track`.
    prev_group : ndarray, shape (d, q), optional
        Orthonormal vectors of the followed mode's group in the state before (for
        :func:`track`'s ``group``: ``sum((Z^T prev_group)^2, axis=1)``).

    Returns
    -------
    (theta, Z, tracked, iterations) or None
        ``theta`` (p,) ascending and ``Z`` (d, p) orthonormal Ritz pairs, the
        :class:`Tracked` mode; None when not settled within ``maxiter`` iterations.

    Notes
    -----
    Cost per iteration for a block of ``q`` vectors: two products with the inverse
    factor and one with ``A``, ``3 d^2 q``, and a QR and a ``q``-sized eigenproblem.
    Rounding bounds the residuals at about ``eps |A|``, so the tolerance is at least
    ``eps |A|`` (with ``|A|`` bounded by its largest row sum).

    Examples
    --------
    >>> A = np.diag(np.arange(1.0, 101.0))
    >>> op = shift_invert(A, -0.1)
    >>> e = np.eye(100)
    >>> out = warm_lowest(A, op, np.zeros(0, int), e[:, :3], 3, e[:, 1], 1.0, 0, 1e-6,
    ...                   np.random.default_rng(0))
    >>> out[0].round(9).tolist(), out[2].theta
    ([1.0, 2.0, 3.0], 2.0)
    """
    d = A.shape[0]
    q = min(d, max(p + guard, X0.shape[1]))
    X = X0[:, :q]
    if X.shape[1] < q:
        X = np.hstack([X, rng.standard_normal((d, q - X.shape[1]))])
    inverse = op.operator(d, springs)
    for it in range(1, maxiter + 1):
        Q, _ = np.linalg.qr(inverse(X))
        AQ = A @ Q
        H = Q.T @ AQ
        theta, S = np.linalg.eigh(0.5 * (H + H.T))
        X = Q @ S
        grp = None if prev_group is None else np.sum((X[:, :p].T @ prev_group) ** 2, axis=1)
        tr = track(
            theta[:p], X[:, :p], X[:, :p].T @ prev, lam_ref, n_zero_contact, mech_rtol,
            bound=bound, top=top, group=grp,
        )  # fmt: skip
        window = mech_rtol * lam_ref if tr.floating else tr.theta_mode * (1.0 + 1e-3)
        k = p if tr.mac <= 0.5 else int(np.count_nonzero(theta[:p] <= window))
        kk = min(k + 1, p)
        r = np.linalg.norm(AQ @ S[:, :kk] - X[:, :kk] * theta[:kk], axis=0)
        scale = max(abs(float(theta[max(k, 1) - 1])), lam_ref)
        tol = max(rtol * scale, np.finfo(float).eps * op.norm)
        # The pair past the window need not converge, only stay out of it: an
        # eigenvalue lies within its residual of its Ritz value (Krylov-Weinstein).
        settled = bool(np.all(r[:k] <= tol)) and (
            kk == k or float(theta[k] - r[k]) > window * (1.0 + CLUSTER_RTOL)
        )
        if settled:
            return theta[:p], X[:, :p], tr, it
    return None
