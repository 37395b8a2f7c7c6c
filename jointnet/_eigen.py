"""The generalised eigensolver behind :func:`jointnet.modes.solve_modes`.

Shift-invert Lanczos (ARPACK, ``scipy.sparse.linalg.eigsh``) about a shift just below
zero, so that a singular ``K`` (a free-free structure, a released joint) factorises and
its zero-frequency modes come out as the eigenvalues nearest the shift; LAPACK's dense
solver below :data:`DENSE_MAX` DOFs. The shift is chosen from a trial factorisation
(:func:`choose_shift`); zero-frequency modes are told by their strain energy
(:func:`_is_zero`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg

from jointnet.errors import InputError

__all__ = [
    "DENSE_MAX",
    "arpack_start",
    "eigsh_shift_invert",
    "choose_shift",
    "solve",
    "stiffness_scale",
]


#: Below this many DOFs the eigenproblem is solved densely (LAPACK), all modes at once.
DENSE_MAX = 600


def arpack_start(n: int) -> np.ndarray:
    """A fixed starting vector for ARPACK (``eigsh(..., v0=)``), shape (n,).

    Without one, ARPACK draws its start from a generator whose state persists between
    calls in a process, so the same eigenproblem returns modes that differ at its
    convergence tolerance (~1e-8) depending on what ran before. A contact simulation
    amplifies such a difference (the 6-bay mast's reference moved its time to 10 % from
    17.6 s to 3.4 s between two runs): every solve here starts from this vector instead.

    Examples
    --------
    >>> bool(np.array_equal(arpack_start(4), arpack_start(4)))
    True
    """
    return np.random.default_rng(0).standard_normal(n)


def stiffness_scale(K: sp.spmatrix, M: sp.spmatrix) -> float:
    """Median of K_ii / M_ii: the squared angular frequency of one element, rad^2/s^2."""
    kd, md = K.diagonal(), M.diagonal()
    ok = (kd > 0) & (md > 0)
    if not np.any(ok):
        raise InputError("the mass matrix has no positive diagonal entry", item="M")
    return float(np.median(kd[ok] / md[ok]))


def _eig_dense(K, M, n, sigma):
    """All modes by LAPACK: eigh(M, K - sigma M) gives mu = 1 / (lambda - sigma)."""
    A = (K - sigma * M).toarray()
    B = M.toarray()
    mu, V = scipy.linalg.eigh(B, A)
    order = np.argsort(-mu)[:n]
    mu, V = mu[order], V[:, order]
    return sigma + 1.0 / mu, V


def eigsh_shift_invert(K, M, n, sigma, v0=None, lu=None, ncv=None, maxiter=None):
    """``n`` eigenpairs of ``K x = lam M x`` nearest ``sigma`` by shift-invert ARPACK.

    The one ARPACK call of the package: started from :func:`arpack_start` unless ``v0``
    is given, so the same problem always gives the same modes.

    Parameters
    ----------
    K, M : sparse, shape (N, N)
    n : int
    sigma : float
        Shift, rad^2/s^2.
    v0 : ndarray, shape (N,), optional
    lu : object with ``solve``, optional
        Factorisation of ``K - sigma M`` (made here if omitted).
    ncv, maxiter : int, optional
        ARPACK's Krylov size (default ``max(2 n + 1, 20)``) and iteration limit.

    Returns
    -------
    lam : ndarray, shape (n,)
        Unordered, as ARPACK returns them.
    V : ndarray, shape (N, n)
    """
    N = K.shape[0]
    lu = _factor(K - sigma * M) if lu is None else lu
    op = scipy.sparse.linalg.LinearOperator(K.shape, matvec=lu.solve, dtype=float)
    ncv = min(N, max(2 * n + 1, 20)) if ncv is None else ncv
    v0 = arpack_start(N) if v0 is None else v0
    lam, V = scipy.sparse.linalg.eigsh(
        K, k=n, M=M, sigma=sigma, which="LM", OPinv=op, ncv=ncv, mode="normal", v0=v0,
        maxiter=maxiter,
    )  # fmt: skip
    return lam, V


def _is_zero(K, V, zero_tol):
    """Zero-frequency columns: strain energy at round-off level of the energy sum.

    ``zero_tol = 0`` (a structure that cannot move freely) marks none."""
    if zero_tol <= 0:
        return np.zeros(V.shape[1], dtype=bool)
    strain = np.einsum("im,im->m", V, K @ V)
    gross = np.einsum("im,im->m", np.abs(V), abs(K) @ np.abs(V))
    return strain <= zero_tol * gross


def _factor(A):
    # K - sigma M is symmetric: a symmetric fill-reducing ordering keeps the LU sparse.
    return scipy.sparse.linalg.splu(
        A.tocsc(),
        permc_spec="MMD_AT_PLUS_A",
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )


def _orthonormal(X):
    """Orthonormal basis of the columns of a tall X from its Gram matrix.

    Far cheaper than a Householder QR of a tall matrix here (0.04 s vs 2 s for
    140,000 x 12 on the test machine); the basis is only the start of a Rayleigh-Ritz
    step, so the squared condition number of the Gram matrix does no harm.
    """
    w, U = scipy.linalg.eigh(X.T @ X)
    keep = w > 1e-14 * w.max()
    return X @ (U[:, keep] / np.sqrt(w[keep]))


def choose_shift(K, M, n, shift0, zero_tol, rounds=4, iterations=3):
    """Move the shift to 1 % of the lowest elastic eigenvalue, estimated cheaply.

    ``shift0`` scales with one element's stiffness, which on a fine or slender mesh lies
    many decades above the lowest modes; shift-invert then sees them clustered near
    ``1 / |shift0|``, Lanczos crawls and the residuals grow. A few block inverse
    iterations with the LU of ``K - shift M`` and a Rayleigh-Ritz step give upper bounds
    ``theta`` of the lowest eigenvalues (zero-frequency Ritz vectors left out); the shift
    moves to ``-0.01 min(theta)``, and the estimate is repeated (up to ``rounds``
    times) until the shift is below the estimated lowest eigenvalue. Measured: on a
    494,400-DOF mast one round moved the shift to -386 (lowest eigenvalue 0.055), four
    rounds to -0.0025; on the 1,022,400-DOF mast a one-round shift left ARPACK crawling
    for 400 s.

    Returns the shift, its LU and a start vector for ARPACK (the sum of the Ritz vectors).
    """
    shift = shift0
    lu = _factor(K - shift * M)
    p = min(K.shape[0] - 1, n + 6)
    X = np.random.default_rng(0).standard_normal((K.shape[0], p))
    for _ in range(rounds):
        for _ in range(iterations):
            X = _orthonormal(lu.solve(np.asarray(M @ X)))
        theta, C = scipy.linalg.eigh(X.T @ (K @ X), X.T @ (M @ X))
        X = X @ C
        elastic = ~_is_zero(K, X, zero_tol) & (theta > 0)
        if not np.any(elastic):
            break
        new = -1e-2 * float(theta[elastic].min())
        # A shift below the (estimated) lowest elastic eigenvalue no longer clusters it.
        if abs(shift) <= 100 * abs(new):
            break
        shift = new
        lu = _factor(K - shift * M)
    return shift, lu, X.sum(axis=1)


def solve(K, M, n, shift, zero_tol, v0=None, lu=None):
    """Eigenpairs sorted ascending, M-normalised, and which of them have zero frequency."""
    if K.shape[0] <= DENSE_MAX:
        lam, V = _eig_dense(K, M, n, shift)
    else:
        lam, V = eigsh_shift_invert(K, M, n, shift, v0, lu)
    order = np.argsort(lam)
    lam, V = lam[order], V[:, order]
    V = V / np.sqrt(np.einsum("im,im->m", V, M @ V))
    return lam, V, _is_zero(K, V, zero_tol)
