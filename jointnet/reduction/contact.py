"""The contact mode followed: all joints in contact, repeated eigenvalues resolved.

:func:`contact_vector` picks the ``mode``-th elastic contact mode as a combination of
eigenvectors (a cluster of repeated modes rotated so that its first vector alone moves
the reference DOF), :func:`contact_group` its near-degenerate group, and
:func:`exact_contact_modes` solves the penalty-contact system in full for the exact
path of :func:`jointnet.reduction.joint_modes`.
"""

from __future__ import annotations

import numpy as np

from jointnet.errors import InputError
from jointnet.reduction.basis import eig_lowest, zero_modes
from jointnet.reduction.tracking import CLUSTER_RTOL, group_of

__all__ = ["contact_vector", "contact_group", "exact_contact_modes"]


def contact_vector(lam, zero, tX, mode: int) -> tuple[float, np.ndarray]:
    """The contact mode ``mode`` as a combination of eigenvectors, clusters resolved.

    Inside a cluster of repeated eigenvalues (a symmetric structure's pairs) the
    eigensolver's basis is arbitrary; as :mod:`jointnet.modes` does, the cluster is
    rotated so that its first vector alone moves the reference DOF, and the others
    follow orthogonally. Both the reduced and the exact solvers then follow the same
    contact shape.

    Parameters
    ----------
    lam : ndarray, shape (m,)
        Ascending eigenvalues, rad^2/s^2.
    zero : ndarray of bool, shape (m,)
    tX : ndarray, shape (m,)
        Reference DOF of each (mass-normalised) eigenvector.
    mode : int
        1-based among the elastic ones.

    Returns
    -------
    lam_c : float
    coef : ndarray, shape (m,)
        Unit-norm coefficients: the contact mode is ``X @ coef``.

    Examples
    --------
    >>> lam = np.array([4.0, 4.0, 9.0])
    >>> _, coef = contact_vector(lam, np.zeros(3, bool), np.array([3.0, 4.0, 1.0]), 1)
    >>> np.abs(coef).round(2).tolist()
    [0.6, 0.8, 0.0]
    """
    elastic = np.flatnonzero(~zero)
    idx = int(elastic[mode - 1])
    near = np.abs(lam - lam[idx]) <= CLUSTER_RTOL * abs(lam[idx])
    cl = np.flatnonzero(near & ~zero)
    coef = np.zeros(lam.size)
    r = tX[cl]
    if cl.size == 1 or not np.any(r):
        coef[idx] = 1.0
        return float(lam[idx]), coef
    Q, _ = np.linalg.qr(np.column_stack([r, np.eye(cl.size)])[:, : cl.size])
    coef[cl] = Q[:, int(np.searchsorted(cl, idx))]
    return float(np.mean(lam[cl])), coef


def contact_group(lam, zero, mode: int) -> np.ndarray:
    """Elastic contact modes in the (near-)degenerate group of mode ``mode``.

    The chain of neighbours within :data:`jointnet.reduction.tracking.PAIR_RTOL` of the
    ``mode``-th elastic eigenvalue (:func:`jointnet.reduction.tracking.group_of`).

    Examples
    --------
    >>> contact_group(np.array([0.0, 1.0, 1.01, 2.0]), np.array([1, 0, 0, 0], bool), 1).tolist()
    [1, 2]
    """
    lam = np.asarray(lam, float)
    elastic = np.flatnonzero(~np.asarray(zero, bool))
    idx = int(elastic[mode - 1])
    g = group_of(lam, idx)
    return g[~np.asarray(zero, bool)[g]]


def exact_contact_modes(system, m: int, sigma: float | None):
    """Lowest ``m`` modes of the penalty-contact system and the shift for re-solves.

    The shift of the re-solves is ``-1e-4`` times the lowest elastic eigenvalue, so
    that released mechanisms and rigid-body modes factorise; the contact solve itself
    starts at 0 for a supported structure (else at ``-1e-6`` of an element's squared
    frequency) and is repeated about the final shift when it finds zero modes.
    """
    K, M = system.K, system.M
    kd, md = K.diagonal(), M.diagonal()
    ok = (kd > 0) & (md > 0)
    scale = float(np.median(kd[ok] / md[ok])) if ok.any() else 1.0
    model = system.model
    supported = any(np.any(sp_.fixed) and np.size(sp_.nodes) for sp_ in model.supports)
    s0 = (0.0 if supported else -1e-6 * scale) if sigma is None else float(sigma)
    m = min(m, K.shape[0] - (0 if K.shape[0] <= 600 else 2))
    try:
        lam, X, _ = eig_lowest(K, M, m, s0)
    except (RuntimeError, np.linalg.LinAlgError):
        s0 = -1e-6 * scale
        lam, X, _ = eig_lowest(K, M, m, s0)
    zero = zero_modes(K, lam, X)
    if not np.any(~zero):
        raise InputError(f"the contact structure has no elastic mode among its {m} lowest")
    shift = -1e-4 * float(lam[~zero].min())
    if zero.any() and s0 == 0.0:
        lam, X, _ = eig_lowest(K, M, m, shift)
        zero = zero_modes(K, lam, X)
    return lam, X, zero, shift

