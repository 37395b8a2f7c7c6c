"""The two sides of a clearance joint for the impact law (Eq. 28): mass and frequency.

Side a of joint ``j`` is the released structure with node b's motion along the opening
direction held; its mode with the largest low-band compliance at node a gives
``m_a`` and ``f_a`` (side b likewise). :func:`sides_reduced` solves it on the Ritz
basis plus the sides' static responses (:func:`side_vectors`), :func:`sides_exact` by
full solves (verification). The reading is in the Notes of
:func:`jointnet.reduction.joint_modes`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from jointnet.reduction.basis import eig_lowest
from jointnet.reduction.ritz import projected, small_eig

__all__ = [
    "SIDE_BAND",
    "side_choice",
    "side_vectors",
    "sides_reduced",
    "sides_exact",
    "ordered",
]

#: Side modes (Eq. 28) are sought up to this multiple of the contact frequency: the
#: sides that impact while the followed mode vibrates are those tuned near it.
SIDE_BAND = 1.5


def side_choice(theta, X, part_row, mech_rtol, lam_c, lam_band) -> tuple[float, float]:
    """Mass and frequency of the side mode that dominates the node's low-band compliance.

    Mode i contributes ``(g x_i)^2 / theta_i`` to the static flexibility of the node
    along ``g`` (``x_i`` mass-normalised). Among the modes up to ``lam_band`` (the top
    of the contact modes kept), the side's own mode is the one with the largest
    contribution, a zero-frequency mode that moves the node first. The band (up to
    :data:`SIDE_BAND` times the contact frequency, and within the lower half of the
    contact modes kept in the basis) keeps out
    the stiff local modes of the members at the joint, which carry most of a rotation's
    flexibility (and the most participation per unit mass) but are not what impacts.
    When no mode of the band moves the node (participation below 1e-12 of the largest,
    the same round-off level as the zero-frequency test below), the side is stiffer than
    the band and its dominant mode over all the modes kept is its own.
    """
    p = (part_row @ X) ** 2
    zero = theta <= mech_rtol * lam_c
    inband = theta <= lam_band
    if not p.size or p.max() <= 0:
        return np.inf, np.nan
    if np.any(inband & (p > 1e-12 * p.max())):
        p = np.where(inband, p, 0.0)
    # else no mode of the band moves the node (a side stiffer than the band: a short
    # member, whose own fundamental lies above it): the side's mode is its dominant one
    # over all the modes kept (configuration 2 with the pin at 0.65 or 0.75 of the beam)
    moving = p > 1e-12 * p.max()
    if np.any(zero & moving):
        i = int(np.flatnonzero(zero & moving)[np.argmax(p[zero & moving])])
        return 1.0 / float(p[i]), 0.0
    score = np.where(zero, 0.0, p / np.where(zero, 1.0, theta))
    i = int(np.argmax(score))
    return 1.0 / float(p[i]), float(np.sqrt(theta[i]) / (2 * np.pi))


def null_space(h: np.ndarray) -> np.ndarray | None:
    """Orthonormal basis of the coordinates with ``h @ y = 0`` (None: no constraint)."""
    nh = np.linalg.norm(h)
    if nh == 0:
        return None
    _, _, vt = np.linalg.svd((h / nh)[None, :])
    return vt[1:].T


#: Bytes of the (n, 2 (1 + side_krylov)) blocks of side vectors solved at once.
_SIDE_CHUNK_BYTES = 64e6


def side_vectors(basis, rows, side_krylov=1):
    """Each joint's side Ritz vectors and their products, solved many joints at a time.

    For joint ``i`` with rows ``(g_a, g_b)``: ``Z_i = [A^{-1} G, (A^{-1} M)^l A^{-1} G]``,
    ``G = [g_a^T, g_b^T]``, ``l = 1 .. side_krylov`` (the side's own mode is dynamic),
    columns scaled to unit norm, with ``K0 Z_i`` and ``M Z_i``. The joints are taken in
    chunks of :data:`_SIDE_CHUNK_BYTES`, so each back-substitution and sparse product
    serves many right-hand sides.

    Yields
    ------
    (Z, KZ, MZ) per joint, in the order of ``rows``: ndarray, shape (n, 2 (1 + side_krylov))
    """
    system = basis.system
    n, M = system.n, system.M
    w = 2 * (1 + side_krylov)
    per_joint = max(1, int(_SIDE_CHUNK_BYTES // (8 * n * w * 3)))
    for start in range(0, len(rows), per_joint):
        chunk = rows[start : start + per_joint]
        G = np.zeros((n, 2 * len(chunk)))
        for i, (ga, gb) in enumerate(chunk):
            G[ga.indices, 2 * i] = ga.data
            G[gb.indices, 2 * i + 1] = gb.data
        blocks = [basis.solve_interior(G)]
        for _ in range(side_krylov):
            blocks.append(basis.solve_interior(np.asarray(M @ blocks[-1])))
        # joint i's columns, block by block: [b0_a, b0_b, b1_a, b1_b, ...]
        order = np.array([[2 * i + c + 2 * len(chunk) * lvl for lvl in range(1 + side_krylov)
                           for c in (0, 1)] for i in range(len(chunk))]).ravel()  # fmt: skip
        Z = np.hstack(blocks)[:, order]
        Z /= np.maximum(np.linalg.norm(Z, axis=0), 1e-300)
        KZ, MZ = np.asarray(basis.K0 @ Z), np.asarray(M @ Z)
        for i in range(len(chunk)):
            sl = slice(w * i, w * (i + 1))
            yield Z[:, sl], KZ[:, sl], MZ[:, sl]


def sides_reduced(basis, S, ga, gb, lam_c, mech_rtol, lam_band, side_krylov=1, vectors=None):
    """Side masses (kg) and frequencies (Hz) from the released Ritz problem.

    Returns ``[(m_a, f_a), (m_b, f_b)]``. ``vectors``: this joint's ``(Z, KZ, MZ)`` from
    :func:`side_vectors` (made here if omitted).
    """
    if vectors is None:
        vectors = next(side_vectors(basis, [(ga, gb)], side_krylov))
    Z, KZ, MZ = vectors
    Kz, Mz = projected(basis, S, extra=Z, extra_products=(KZ, MZ))
    cols = basis.columns(S)

    def row(g):
        # g is a sparse row with a few entries: read only those rows of the basis.
        nz, val = g.indices, g.data
        return np.concatenate([val @ basis.Phi[nz], val @ basis.Psi[nz][:, cols], val @ Z[nz]])

    V_rows_a, V_rows_b = row(ga), row(gb)
    out = []
    for own, other in ((V_rows_a, V_rows_b), (V_rows_b, V_rows_a)):
        if not np.any(own):
            out.append((np.inf, np.nan))
            continue
        N = null_space(other)
        if N is None:
            theta, X = small_eig(Kz, Mz)
            out.append(side_choice(theta, X, own, mech_rtol, lam_c, lam_band))
        else:
            theta, X = small_eig(N.T @ Kz @ N, N.T @ Mz @ N)
            out.append(side_choice(theta, N @ X, own, mech_rtol, lam_c, lam_band))
    return out


def eliminate(g: np.ndarray) -> sp.csr_matrix:
    """Map ``C`` (n, n - 1) onto the DOFs with ``g @ q = 0``: one DOF eliminated exactly."""
    n = g.size
    k = int(np.argmax(np.abs(g)))
    keep = np.delete(np.arange(n), k)
    C = sp.lil_matrix((n, n - 1))
    C[keep, np.arange(n - 1)] = 1.0
    nz = np.flatnonzero(g)
    nz = nz[nz != k]
    cols = np.searchsorted(keep, nz)
    C[k, cols] = -g[nz] / g[k]
    return C.tocsr()


def sides_exact(system, K_rel, ga, gb, n_modes, sigma, lam_c, mech_rtol, lam_band):
    """Side masses (kg) and frequencies (Hz) by full solves, the other node's motion eliminated.

    Returns ``[(m_a, f_a), (m_b, f_b)]`` as :func:`sides_reduced`.
    """
    M = system.M
    out = []
    for own, other in ((ga, gb), (gb, ga)):
        if not np.any(own):
            out.append((np.inf, np.nan))
            continue
        if np.any(other):
            C = eliminate(other)
            theta, X, _ = eig_lowest(
                (C.T @ K_rel @ C).tocsr(), (C.T @ M @ C).tocsr(), n_modes, sigma
            )
            X = C @ X
        else:
            theta, X, _ = eig_lowest(K_rel, M, n_modes, sigma)
        out.append(side_choice(theta, X, own, mech_rtol, lam_c, lam_band))
    return out


def ordered(m_side, f_side):
    """``m_a, m_b, f_a, f_b`` from the per-side ``(J, 2)`` arrays, ordered ``m_a <= m_b``."""
    swap = m_side[:, 0] > m_side[:, 1]
    m_a = np.where(swap, m_side[:, 1], m_side[:, 0])
    m_b = np.where(swap, m_side[:, 0], m_side[:, 1])
    f_a = np.where(swap, f_side[:, 1], f_side[:, 0])
    f_b = np.where(swap, f_side[:, 0], f_side[:, 1])
    return m_a, m_b, f_a, f_b
