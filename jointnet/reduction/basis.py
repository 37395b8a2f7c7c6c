"""The reduced basis: fixed-interface contact modes and one static vector per clearance DOF.

Partition the reduced DOFs ``q`` (:mod:`jointnet.fe.assembly`) into the *boundary* ``r``
(the clearance DOFs whose contact is rigid: no user ``contact_stiffness``) and the
*interior* ``i`` (everything else, including clearance DOFs with a finite contact
spring). In contact a rigid clearance DOF is exactly zero, so the contact modes are the
fixed-interface modes of the interior (Craig-Bampton):

.. math::

    (K^0_{ii} - \\lambda M_{ii}) \\Phi_i = 0, \\qquad \\Phi_r = 0

with ``K^0 = K_struct + sum_finite k_contact e_c e_c^T`` (no rigid penalty anywhere).
One static vector per clearance entry ``c``, from one factorisation of
``A = K^0_ii - sigma M_ii``:

.. math::

    \\psi_c = \\begin{bmatrix} -A^{-1}(K^0_{ic} - \\sigma M_{ic}) \\\\ e_c \\end{bmatrix}
    \\;\\text{(rigid: the constraint mode)}, \\qquad
    \\psi_c = \\begin{bmatrix} A^{-1} e_c \\\\ 0 \\end{bmatrix}
    \\;\\text{(finite: the attachment vector)}

In the rigid-penalty limit ``span[Phi, psi_c]`` is ``span[base modes, K_c^{-1} b_c]`` of
docs/theory.md §R2.2, but it is built without the penalty, so releasing a joint never
subtracts two numbers of size ``1e8 K_cc`` (the cancellation would cost ~8 digits).
Each entry also gets ``n_blocks - 1`` Krylov vectors ``(A^{-1} M_ii)^l psi_c``, made
M-orthogonal to ``Phi``: a released member's own dynamics (a batten floating on a pin)
is not static. The products every single-joint release needs (``Phi^T K0 Psi``,
``Phi^T M Psi`` and each joint's own Gram blocks ``Psi_j^T K0 Psi_j``,
``Psi_j^T M Psi_j``) are made here, while the blocks stream past, so a release touches
no array of length n.

The shift ``sigma`` is 0 when the contact structure is supported and has no
zero-frequency mode; otherwise it is ``-SHIFT_FRACTION`` times its lowest elastic
eigenvalue, which keeps ``A`` positive definite while a released mechanism's Ritz
eigenvalue stays at ``~SHIFT_FRACTION^2`` of the contact one (far below
:data:`jointnet.reduction.joint_modes.MECHANISM_RTOL`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from jointnet.errors import InputError
from jointnet.fe.joints import clearance_entries
from jointnet.modes import eigsh_shift_invert

__all__ = [
    "SHIFT_FRACTION",
    "ReducedBasis",
    "reduced_basis",
    "factor",
    "eig_lowest",
    "is_zero",
    "zero_modes",
    "krylov_blocks",
]

#: |sigma| / (lowest elastic eigenvalue) when a shift is needed.
SHIFT_FRACTION = 1e-4
#: A mode is zero-frequency when its strain energy is below this fraction of the energy
#: summed without cancellation (|phi|^T |K| |phi|); as :mod:`jointnet.modes`.
ZERO_TOL = 1e-12
#: Most vectors per clearance entry (static + 2 Krylov steps).
MAX_BLOCKS = 3
#: Below this many DOFs the eigenproblems are solved densely.
DENSE_MAX = 600


def factor(A: sp.spmatrix):
    """Sparse LU of a symmetric matrix with a symmetric fill-reducing ordering."""
    return sla.splu(
        sp.csc_matrix(A),
        permc_spec="MMD_AT_PLUS_A",
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )


def is_zero(K: sp.spmatrix, X: np.ndarray, tol: float = ZERO_TOL) -> np.ndarray:
    """Columns of ``X`` whose strain energy is at round-off level (zero frequency)."""
    strain = np.einsum("im,im->m", X, K @ X)
    gross = np.einsum("im,im->m", np.abs(X), abs(K) @ np.abs(X))
    return strain <= tol * gross


def zero_modes(K: sp.spmatrix, lam: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Zero-frequency modes among eigenpairs: round-off strain energy (:func:`is_zero`)
    and an eigenvalue below 1e-6 of the largest one solved (a slender structure's lowest
    elastic mode can come near the strain-energy threshold; it is never that far below
    the other modes of the band). The strain energy is only evaluated for the modes that
    pass the eigenvalue test (on a supported structure, usually none)."""
    small = np.abs(lam) <= 1e-6 * np.abs(lam).max()
    out = np.zeros(np.shape(lam), dtype=bool)
    if small.any():
        out[small] = is_zero(K, X[:, small])
    return out


def eig_lowest(K: sp.spmatrix, M: sp.spmatrix, m: int, sigma: float, lu: Any = None):
    """Lowest ``m`` eigenpairs of ``K x = lam M x`` about the shift ``sigma``.

    Parameters
    ----------
    K, M : sparse, shape (n, n)
    m : int
    sigma : float
        Shift, rad^2/s^2, below the lowest eigenvalue (``K - sigma M`` positive
        definite, or ``K`` itself at 0 when it is).
    lu : splu object, optional
        Factorisation of ``K - sigma M`` (made here if omitted).

    Returns
    -------
    lam : ndarray, shape (m,)
        Ascending, rad^2/s^2.
    X : ndarray, shape (n, m)
        M-orthonormal.
    lu : the factorisation of ``K - sigma M`` (None on the dense path)

    Raises
    ------
    RuntimeError, numpy.linalg.LinAlgError
        ``K - sigma M`` singular or not positive definite.

    Examples
    --------
    >>> K = sp.csr_matrix(np.diag([4.0, 1.0, 9.0]))
    >>> eig_lowest(K, sp.identity(3, format="csr"), 2, 0.0)[0].tolist()
    [1.0, 4.0]
    """
    n = K.shape[0]
    m = min(m, n)
    if n <= DENSE_MAX:
        # The m largest mu of M x = mu (K - sigma M) x only (LAPACK ?sygvx): the inverted
        # form keeps the lowest modes accurate next to stiff axial ones.
        mu, X = scipy.linalg.eigh(
            M.toarray(), (K - sigma * M).toarray(), subset_by_index=[n - m, n - 1]
        )
        order = np.argsort(-mu)[:m]
        lam, X = sigma + 1.0 / mu[order], X[:, order]
    else:
        if lu is None:
            lu = factor(K - sigma * M)
        try:
            lam, X = eigsh_shift_invert(K, M, m, sigma, lu=lu)
        except sla.ArpackNoConvergence:
            # A cluster of many zero-frequency modes (a released state full of
            # mechanisms) converges slowly with a short Krylov space: widen it.
            lam, X = eigsh_shift_invert(
                K, M, m, sigma, lu=lu, ncv=min(n, 4 * m + 40), maxiter=20 * n
            )
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    X = X / np.sqrt(np.einsum("im,im->m", X, M @ X))
    return lam, X, lu


@dataclass(frozen=True)
class ReducedBasis:
    """Contact modes and static vectors, with their projections (module notes).

    Attributes
    ----------
    system : FESystem
        The assembled system (all in contact).
    interior : ndarray of int, shape (n_i,)
        Interior reduced DOFs.
    rigid : ndarray of bool, shape (k,)
        Clearance entries whose contact is rigid (boundary DOFs).
    K0 : scipy.sparse.csr_matrix, shape (n, n)
        ``K_struct`` plus the finite contact springs, N/m ... N m/rad.
    dk : ndarray, shape (k,)
        Change of the spring on entry c when it is released: ``k0`` (rigid entries,
        whose spring is not in ``K0``) or ``k0 - k_contact`` (finite ones).
    lam : ndarray, shape (m,)
        Contact (fixed-interface) eigenvalues, rad^2/s^2, ascending.
    zero : ndarray of bool, shape (m,)
        Zero-frequency contact modes (rigid-body modes of a free structure).
    Phi : ndarray, shape (n, m)
        Contact modes, M-orthonormal, zero on the boundary.
    Psi : ndarray, shape (n, k n_blocks)
        Static (and Krylov) vectors of the clearance entries.
    KPhi, MPhi : ndarray, shape (n, m)
        ``K0 Phi``, ``M Phi``.
    joint_of_entry : ndarray of int, shape (k,)
        Position of each entry's joint among the joints with clearance entries.
    gram_K, gram_M : tuple of ndarray
        Per joint (same positions), ``Psi_j^T K0 Psi_j`` and ``Psi_j^T M Psi_j`` over
        the joint's columns ``columns(entries)``: all a single release needs, so a
        joint's release touches no array of length n.
    PKP, PMP : ndarray, shape (m, m)
        ``Phi^T K0 Phi``, ``Phi^T M Phi``.
    PKS, PMS : ndarray, shape (m, k n_blocks)
        ``Phi^T K0 Psi``, ``Phi^T M Psi``.
    row_Phi : ndarray, shape (k, m)
        ``Phi[q_c]``: each clearance DOF in each contact mode.
    row_Psi : ndarray, shape (k, k n_blocks)
        ``Psi[q_c]``.
    sigma : float
        Shift of the factorisation, rad^2/s^2.
    n_blocks : int
        Static vectors per clearance entry: ``psi_c`` and then ``n_blocks - 1`` Krylov
        vectors ``(A^{-1} M_ii)^l psi_c`` (interior, zero on the boundary).
    colmap : ndarray of int, shape (k, n_blocks)
        Column of ``Psi`` of entry c's vector l: ``l k + c``.
    lu : object
        ``solve(b)`` with ``A = K0_ii - sigma M_ii`` (splu, or a dense Cholesky).
    """

    system: Any
    interior: np.ndarray
    rigid: np.ndarray
    K0: sp.csr_matrix
    dk: np.ndarray
    lam: np.ndarray
    zero: np.ndarray
    Phi: np.ndarray
    Psi: np.ndarray
    KPhi: np.ndarray
    MPhi: np.ndarray
    joint_of_entry: np.ndarray
    gram_K: tuple
    gram_M: tuple
    PKP: np.ndarray
    PMP: np.ndarray
    PKS: np.ndarray
    PMS: np.ndarray
    row_Phi: np.ndarray
    row_Psi: np.ndarray
    sigma: float
    n_blocks: int
    colmap: np.ndarray
    lu: Any

    @property
    def m(self) -> int:
        return int(self.Phi.shape[1])

    def columns(self, S: np.ndarray) -> np.ndarray:
        """Columns of ``Psi`` of the entries ``S``: block by block, entry by entry."""
        S = np.asarray(S, int)
        return self.colmap[S].T.reshape(-1)

    def products(self, cols: np.ndarray):
        """``K0 Psi[:, cols]`` and ``M Psi[:, cols]``, shape (n, len(cols)) each."""
        P = np.ascontiguousarray(self.Psi[:, cols])
        return np.asarray(self.K0 @ P), np.asarray(self.system.M @ P)

    def solve_interior(self, b: np.ndarray) -> np.ndarray:
        """``A^{-1} b`` on the interior, embedded with zeros on the boundary, shape (n, p)."""
        b = np.asarray(b, float)
        b2 = b[:, None] if b.ndim == 1 else b
        out = np.zeros((self.system.n, b2.shape[1]))
        # SuperLU solves column by column: Fortran order avoids a strided copy.
        out[self.interior] = self.lu.solve(np.asfortranarray(b2[self.interior]))
        return out[:, 0] if b.ndim == 1 else out


class _DenseLU:
    """Cholesky of a small dense positive-definite matrix with splu's ``solve``."""

    def __init__(self, A):
        self.cho = scipy.linalg.cho_factor(np.asarray(A.toarray() if sp.issparse(A) else A))

    def solve(self, b):
        return scipy.linalg.cho_solve(self.cho, b)


def _factor_any(A):
    return _DenseLU(A) if A.shape[0] <= DENSE_MAX else factor(A)


def _pair_products(P, Q, d, lo, hi):
    """``out[e - lo] = P[:, e] . Q[:, e + d]``, ``e`` in ``lo .. hi - 1``: the column
    products of the entry pairs ``(e, e + d)`` a joint's Gram block reads."""
    return np.einsum("ij,ij->j", P[:, lo:hi], Q[:, lo + d : hi + d])


def krylov_blocks(R: np.ndarray, lam_ref: float) -> int:
    """Vectors per clearance entry needed, from the static vectors' Rayleigh quotients.

    A static correction misses the inertia of what it moves; its error on a mode of
    eigenvalue ``lam`` falls fast with ``R / lam``, ``R = psi^T K psi / psi^T M psi``
    (measured on a 4-bay mast: ``R / lam`` = 31 gave f0 errors <= 4e-7 with the static
    vector alone, ``R / lam`` = 0.6 gave 2e-3, cured by two Krylov steps to 6e-9).

    .. math::

        n_{blocks} = \\begin{cases} 1 & \\min R \\ge 100 \\lambda \\\\
        2 & \\min R \\ge 10 \\lambda \\\\ 3 & \\text{else} \\end{cases}

    Parameters
    ----------
    R : ndarray, shape (k,)
        Rayleigh quotient of each static vector, rad^2/s^2.
    lam_ref : float
        Contact eigenvalue followed, rad^2/s^2.

    Returns
    -------
    int

    Examples
    --------
    >>> krylov_blocks(np.array([50.0, 400.0]), 1.0)
    2
    """
    low = float(np.min(R)) / lam_ref if np.size(R) else np.inf
    return 1 if low >= 100 else (2 if low >= 10 else MAX_BLOCKS)


def reduced_basis(
    system,
    n_base: int,
    *,
    sigma: float | None = None,
    n_blocks: int | str = "auto",
    ref_mode: int = 1,
) -> ReducedBasis:
    """Build the reduced basis of an assembled system (module notes).

    Parameters
    ----------
    system : FESystem
        From :func:`jointnet.fe.assemble` (its contact state is ignored: the basis is
        always built about all joints in contact).
    n_base : int
        Number of contact modes ``m``.
    sigma : float, optional
        Shift, rad^2/s^2; default automatic (module notes).
    n_blocks : int or "auto"
        Vectors per clearance entry (1: the static vector only; each more adds a
        Krylov step, which a released member's own dynamics needs: a batten floating
        on a pin resonates near the global mode, and on a 4-bay mast the static
        vector alone leaves 2e-3 errors in f0, one step 3e-6, two steps 6e-9).
        ``"auto"``: :func:`krylov_blocks` against the contact mode ``ref_mode``.
    ref_mode : int
        1-based elastic contact mode whose eigenvalue ``"auto"`` compares with.

    Returns
    -------
    ReducedBasis

    Raises
    ------
    InputError
        The contact structure has no elastic mode among the ``n_base`` lowest.

    Examples
    --------
    >>> from jointnet.fe import assemble
    >>> from jointnet.paper import Config1, load_fe_model
    >>> b = reduced_basis(assemble(load_fe_model(Config1(gravity=0.0), elements=10)), 12)
    >>> b.m, b.Psi.shape[1], b.sigma  # the released root floats: R = 0, 3 vectors
    (12, 3, 0.0)

    Notes
    -----
    Cost: one sparse LU of the interior (two for a free structure), one shift-invert
    eigensolve for ``m`` modes, ``n_blocks`` solves with ``k`` right-hand sides, one
    sparse product with ``M`` per block and O(n m k n_blocks) dense products. ``K0 Psi``
    needs no product with ``K0``: on the interior rows ``A psi_i = f_i`` gives
    ``(K0 psi)_i = sigma (M psi)_i + g_i`` (``g`` = 0 for a constraint mode, ``e_c`` for
    an attachment vector, the load for a Krylov vector).
    """
    model = system.model
    cs = system.clearance
    k = cs.k
    n = system.n
    k_user = clearance_entries(model)[4] if k else np.zeros(0)
    rigid = np.isnan(k_user)
    finite = ~rigid
    K0 = system.K_struct
    if finite.any():
        K0 = (
            K0
            + sp.csr_matrix(
                (cs.k_contact[finite], (cs.q_index[finite], cs.q_index[finite])), shape=(n, n)
            )
        ).tocsr()
    M = sp.csr_matrix(system.M)
    dk = np.where(rigid, cs.k0, cs.k0 - cs.k_contact)
    inside = np.ones(n, dtype=bool)
    inside[cs.q_index[rigid]] = False
    interior = np.flatnonzero(inside)
    Kii = K0[interior][:, interior].tocsc()
    Mii = M[interior][:, interior].tocsc()
    m = min(int(n_base), interior.size - (0 if interior.size <= DENSE_MAX else 2))

    kd, md = Kii.diagonal(), Mii.diagonal()
    ok = (kd > 0) & (md > 0)
    scale = float(np.median(kd[ok] / md[ok])) if ok.any() else 1.0
    supported = any(np.any(s.fixed) and np.size(s.nodes) for s in model.supports)
    s0 = 0.0 if (supported and sigma is None) else (-1e-6 * scale if sigma is None else sigma)
    try:
        lam, X, lu = eig_lowest(Kii, Mii, m, s0)
        zero = zero_modes(Kii, lam, X)
    except (RuntimeError, np.linalg.LinAlgError, sla.ArpackError):
        s0 = -1e-6 * scale
        lam, X, lu = eig_lowest(Kii, Mii, m, s0)
        zero = zero_modes(Kii, lam, X)
    if np.all(zero):
        raise InputError(
            f"the contact structure has no elastic mode among its {m} lowest", item="n_base"
        )
    shift = s0
    if sigma is None and zero.any():
        target = -SHIFT_FRACTION * float(lam[~zero].min())
        if s0 == 0.0:
            # A singular factorisation at 0: solve the modes again about the new shift.
            lam, X, lu = eig_lowest(Kii, Mii, m, target)
            zero = zero_modes(Kii, lam, X)
            s0 = shift = target
        elif abs(s0) > abs(target):
            shift = target
    if lu is None or shift != s0:
        lu = _factor_any(Kii - shift * Mii)

    Phi = np.zeros((n, m))
    Phi[interior] = X
    rhs = np.zeros((interior.size, k), order="F")
    pos = np.full(n, -1)
    pos[interior] = np.arange(interior.size)
    rc = np.flatnonzero(rigid)
    if rc.size:
        # K0 and M are symmetric: their rows at the boundary DOFs are the columns.
        cols = cs.q_index[rc]
        R = (K0[cols] - shift * M[cols]).tocoo()
        keep = pos[R.col] >= 0
        rhs[pos[R.col[keep]], rc[R.row[keep]]] = -R.data[keep]
    fc = np.flatnonzero(finite)
    if fc.size:
        rhs[pos[cs.q_index[fc]], fc] = 1.0
    joints_u, joint_of_entry = np.unique(cs.joint, return_inverse=True)
    # Same-joint entry pairs (e, e + d): clearance entries are listed joint by joint.
    width = int(np.bincount(joint_of_entry).max()) if k else 1
    offsets = range(-(width - 1), width)
    auto = n_blocks == "auto"
    nb = MAX_BLOCKS if auto else int(n_blocks)
    lam_ref = float(lam[~zero][min(int(ref_mode), int(np.count_nonzero(~zero))) - 1])
    Psi = PKS = PMS = np.zeros((n, 0))
    # pair[(b1, b2, d)][e] = psi_{b1, e}^T K0 psi_{b2, e + d} (and the same with M).
    pair_K: dict = {}
    pair_M: dict = {}
    MPhi = np.asarray(M @ Phi)
    KPhi = np.asarray(K0 @ Phi)
    bnd = cs.q_index[rc]
    K0_r = K0[bnd].tocsr()
    if k:
        # K0 Psi without a product with K0: on the interior rows A psi_i = f_i gives
        # (K0 psi)_i = sigma (M psi)_i + g_i, with g = 0 for a constraint mode (the
        # Craig-Bampton decoupling), e_c for an attachment vector, the load for a Krylov
        # vector; the boundary rows are a product with the few rows K0_r.
        g = np.zeros((interior.size, k), order="F")
        if fc.size:
            g[pos[cs.q_index[fc]], fc] = 1.0
        blk = np.zeros((n, k))
        blk[interior] = lu.solve(rhs)
        blk[bnd, rc] = 1.0
        Mblk = np.zeros((n, k))
        q_fc = cs.q_index[fc]
        for b in range(nb):
            if b >= nb:  # "auto" chose fewer blocks after the static ones
                break
            if b:
                g = np.asfortranarray(Mblk[interior])
                blk = np.zeros((n, k))
                blk[interior] = lu.solve(g)
            Mblk = np.asarray(M @ blk)
            if b == 0:
                # The static block's K0 Psi is sigma M Psi plus a sparse part: the
                # boundary rows Kb_r and the unit entries of the attachment vectors.
                # Its products are formed from those, never as an n x k array.
                Kb_r = np.asarray(K0_r @ blk)
                PMS0 = Phi.T @ Mblk
                PKS0 = shift * PMS0
                if fc.size:
                    PKS0[:, fc] += Phi[q_fc].T
                for d in offsets:
                    lo, hi = max(0, -d), min(k, k - d)
                    pm = _pair_products(blk, Mblk, d, lo, hi)
                    pk = shift * pm + _pair_products(blk[bnd], Kb_r, d, lo, hi)
                    # The attachment entries' unit loads: psi_e^T e_{q(e+d)}.
                    cf = np.flatnonzero(finite[lo + d : hi + d])
                    if cf.size:
                        pk[cf] += blk[cs.q_index[lo + d + cf], lo + cf]
                    pair_K[0, 0, d], pair_M[0, 0, d] = pk, pm
                if auto:
                    mk, kk = pair_M[0, 0, 0], pair_K[0, 0, 0]
                    nb = krylov_blocks(kk / np.maximum(mk, 1e-300), lam_ref)
                Psi = blk if nb == 1 else np.zeros((n, k * nb))
                if nb > 1:
                    Psi[:, :k] = blk
                PKS = np.zeros((m, k * nb))
                PMS = np.zeros((m, k * nb))
                PKS[:, :k], PMS[:, :k] = PKS0, PMS0
                continue
            Kblk = np.zeros((n, k))
            Kblk[interior] = shift * Mblk[interior] + g
            Kblk[bnd] = np.asarray(K0_r @ blk)
            # Taking the contact modes out of the Krylov vectors (M-orthogonally)
            # leaves the span of [Phi, Psi] as it is but keeps them, as they converge
            # towards the lowest modes, from becoming numerically dependent on Phi
            # (the static vectors are far from it).
            C = MPhi.T @ blk
            blk -= Phi @ C
            Mblk -= MPhi @ C
            Kblk -= KPhi @ C
            norm = np.sqrt(np.maximum(np.einsum("ij,ij->j", blk, Mblk), 0.0))
            norm = np.where(norm > 0, norm, 1.0)
            blk /= norm
            Mblk /= norm
            Kblk /= norm
            sl = slice(b * k, (b + 1) * k)
            Psi[:, sl] = blk
            PKS[:, sl] = Phi.T @ Kblk
            PMS[:, sl] = Phi.T @ Mblk
            for b1 in range(b + 1):
                P1 = blk if b1 == b else Psi[:, b1 * k : (b1 + 1) * k]
                for d in offsets:
                    lo, hi = max(0, -d), min(k, k - d)
                    pair_K[b1, b, d] = _pair_products(P1, Kblk, d, lo, hi)
                    pair_M[b1, b, d] = _pair_products(P1, Mblk, d, lo, hi)
    n_blocks = nb if k else (1 if auto else int(n_blocks))
    colmap = (np.arange(n_blocks)[None, :] * k + np.arange(k)[:, None]).astype(int)
    if not k:
        Psi, PKS, PMS = np.zeros((n, 0)), np.zeros((m, 0)), np.zeros((m, 0))
    gram_K, gram_M = [], []
    for jp in range(joints_u.size):
        E = np.flatnonzero(joint_of_entry == jp)
        s_ = E.size * n_blocks
        GK, GM = np.zeros((s_, s_)), np.zeros((s_, s_))
        for b2 in range(n_blocks):
            for b1 in range(b2 + 1):
                for i, e in enumerate(E):
                    for i2, e2 in enumerate(E):
                        d = int(e2 - e)
                        lo = max(0, -d)
                        r, c = b1 * E.size + i, b2 * E.size + i2
                        GK[r, c] = GK[c, r] = pair_K[b1, b2, d][e - lo]
                        GM[r, c] = GM[c, r] = pair_M[b1, b2, d][e - lo]
        gram_K.append(GK)
        gram_M.append(GM)
    return ReducedBasis(
        system=system,
        interior=interior,
        rigid=rigid,
        K0=K0,
        dk=dk,
        lam=lam,
        zero=zero,
        Phi=Phi,
        Psi=Psi,
        KPhi=KPhi,
        MPhi=MPhi,
        joint_of_entry=joint_of_entry,
        gram_K=tuple(gram_K),
        gram_M=tuple(gram_M),
        PKP=Phi.T @ KPhi,
        PMP=Phi.T @ MPhi,
        PKS=PKS,
        PMS=PMS,
        row_Phi=Phi[cs.q_index],
        row_Psi=Psi[cs.q_index],
        sigma=float(shift),
        n_blocks=int(n_blocks),
        colmap=colmap,
        lu=lu,
    )
