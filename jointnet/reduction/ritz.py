"""Small dense Rayleigh-Ritz problems on the reduced basis, and mode tracking by MAC.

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

from dataclasses import dataclass

import numpy as np

__all__ = ["projected", "small_eig", "Tracked", "track", "CLUSTER_RTOL", "ORTH_TOL"]

#: Eigenvalues within this relative distance form one (repeated) cluster. 1e-5: a
#: square mast's two bending modes are split by ~2e-6 and their shapes inside the pair
#: swing with perturbations of that size (the rigid penalty's 1e-8 rotates them by 1e-3).
CLUSTER_RTOL = 1e-5
#: Directions of the projected mass below this fraction of its largest eigenvalue (after
#: Jacobi scaling) are dropped: the basis vectors are nearly dependent there.
ORTH_TOL = 1e-10


def projected(basis, S: np.ndarray, extra: np.ndarray | None = None):
    """Projected stiffness and mass of the release state ``S`` (module notes).

    Parameters
    ----------
    basis : ReducedBasis
    S : ndarray of int, shape (s,)
        Clearance entries that float.
    extra : ndarray, shape (n, p), optional
        Further Ritz vectors appended after ``Psi_S``.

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
        KZ, MZ = np.asarray(b.K0 @ Z), np.asarray(b.system.M @ Z)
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
class Tracked:
    """The mode of a state that continues a given mode.

    Attributes
    ----------
    y : ndarray, shape (d,)
        Its shape in the state's coordinates, unit modal mass.
    theta : float
        Its eigenvalue, rad^2/s^2 (0 when ``floating``).
    mac : float
        MAC against the mode followed.
    floating : bool
        It is a zero-frequency mode (the released joint floats as a mechanism).
    mechanism : bool
        The state has more zero-frequency modes than the contact state.
    """

    y: np.ndarray
    theta: float
    mac: float
    floating: bool
    mechanism: bool


def track(theta, X, c, lam_ref: float, n_zero_contact: int, mech_rtol: float) -> Tracked:
    """Follow a mode into a state by MAC, cluster by cluster.

    .. math::

        \\mathrm{MAC}_i = \\frac{(x_i^T M x_{ref})^2}{(x_i^T M x_i)(x_{ref}^T M x_{ref})}
        = c_i^2

    Repeated eigenvalues (within :data:`CLUSTER_RTOL`, or all below the mechanism
    threshold) are one cluster: its MAC is the sum of its members' and the tracked
    shape is the M-projection of the followed mode onto it, so that the choice does not
    depend on the arbitrary basis the eigensolver returns inside a cluster.

    Parameters
    ----------
    theta : ndarray, shape (p,)
        Eigenvalues of the state, ascending, rad^2/s^2.
    X : ndarray, shape (d, p)
        Eigenvectors, M-orthonormal.
    c : ndarray, shape (p,)
        ``X^T M x_ref / |x_ref|_M``.
    lam_ref : float
        Eigenvalue of the followed contact mode, rad^2/s^2 (scale of the zero test).
    n_zero_contact : int
        Zero-frequency modes of the contact state (rigid-body modes).
    mech_rtol : float
        A mode is zero-frequency when ``theta <= mech_rtol * lam_ref``.

    Returns
    -------
    Tracked

    Examples
    --------
    >>> t = track(np.array([1.0, 2.0]), np.eye(2), np.array([0.6, 0.8]), 1.0, 0, 1e-6)
    >>> round(t.mac, 2), t.theta
    (0.64, 2.0)
    """
    theta = np.asarray(theta, float)
    zero = theta <= mech_rtol * lam_ref
    label = np.zeros(theta.size, int)
    for i in range(1, theta.size):
        same = (zero[i] and zero[i - 1]) or (
            abs(theta[i] - theta[i - 1]) <= CLUSTER_RTOL * max(abs(theta[i]), abs(theta[i - 1]))
        )
        label[i] = label[i - 1] + (0 if same else 1)
    weight = np.bincount(label, weights=c**2)
    best = int(np.argmax(weight))
    sel = label == best
    y = X[:, sel] @ c[sel]
    y = y / np.linalg.norm(c[sel])
    floating = bool(zero[sel].all())
    return Tracked(
        y=y,
        theta=0.0 if floating else float(np.mean(theta[sel])),
        mac=float(min(1.0, weight[best])),
        floating=floating,
        mechanism=bool(np.count_nonzero(zero) > n_zero_contact),
    )
