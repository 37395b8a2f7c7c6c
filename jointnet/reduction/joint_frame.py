"""A joint's two sides as rows on the reduced DOFs, and the paper's M0 and P.

The geometry of one joint that :mod:`jointnet.reduction.joint_modes` and the decay input
(:mod:`jointnet.decay`) read: the motion of both sides in the joint frame
(:func:`joint_rows`), and the joint moment and shear force of Eqs. (16)-(25) from the
force across the joint (:func:`m0_p`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from jointnet.fe.joints import frame6, rigid_link
from jointnet.model import Model

__all__ = ["joint_rows", "joint_rows_compact", "sparse_row", "member_axis", "m0_p"]


def joint_rows(system, j: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Motion of both sides of joint ``j`` in its frame, as rows on the reduced DOFs.

    .. math::

        g_a = R_6 L(x_b - x_a) T_a, \\qquad g_b = R_6 T_b, \\qquad s_j = (g_b - g_a) q

    so ``g_a q`` is the motion of side a's rigid extension at node b and ``g_b q`` that
    of node b, both in the joint frame.

    Parameters
    ----------
    system : FESystem
    j : int

    Returns
    -------
    G_a, G_b : scipy.sparse.csr_matrix, shape (6, n)

    Examples
    --------
    >>> from jointnet.fe import assemble
    >>> from jointnet.paper import Config2, load_fe_model
    >>> s = assemble(load_fe_model(Config2(), elements=4))
    >>> Ga, Gb = joint_rows(s, 0)
    >>> q = np.arange(s.n, dtype=float)
    >>> bool(np.isclose((Gb[1] - Ga[1]) @ q, q[s.clearance.q_index[0]]))
    True
    """
    n = system.T.shape[1]
    cols, Ga, Gb = joint_rows_compact(system, j)
    c = cols.size
    indptr = np.arange(0, 6 * c + 1, max(c, 1)) if c else np.zeros(7, dtype=int)
    ind = np.tile(cols, 6)
    return (
        sp.csr_matrix((Ga.ravel(), ind, indptr), shape=(6, n)),
        sp.csr_matrix((Gb.ravel(), ind, indptr), shape=(6, n)),
    )


def joint_rows_compact(system, j: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`joint_rows` on the columns that either row set touches, as dense blocks.

    Returns
    -------
    cols : ndarray of int, shape (c,)
        Reduced DOFs, ascending.
    G_a, G_b : ndarray, shape (6, c)
        ``G_a[:, cols]`` and ``G_b[:, cols]`` of :func:`joint_rows` (the rest is zero).

    Notes
    -----
    Reads the twelve rows of the CSR ``T`` directly: no sparse product, so a joint costs
    a few microseconds whatever the model's size.
    """
    joint = system.model.joints[j]
    a, b = int(joint.node_a), int(joint.node_b)
    x = np.asarray(system.model.nodes, float)
    R6 = frame6(np.asarray(joint.axes, float)[None])[0]
    L = rigid_link((x[b] - x[a])[None])[0]
    T = system.T
    ptr = T.indptr
    spans = [(int(ptr[6 * nd]), int(ptr[6 * nd + 6])) for nd in (a, b)]
    cols = np.unique(np.concatenate([T.indices[lo:hi] for lo, hi in spans]))
    blocks = []
    for nd, (lo, hi) in zip((a, b), spans, strict=True):
        D = np.zeros((6, cols.size))
        rows = np.repeat(np.arange(6), np.diff(ptr[6 * nd : 6 * nd + 7]))
        np.add.at(D, (rows, np.searchsorted(cols, T.indices[lo:hi])), T.data[lo:hi])
        blocks.append(D)
    return cols, (R6 @ L) @ blocks[0], R6 @ blocks[1]


def sparse_row(vals: np.ndarray, cols: np.ndarray, n: int) -> sp.csr_matrix:
    """A (1, n) CSR row with ``vals`` at ``cols``, exact zeros dropped."""
    keep = vals != 0
    return sp.csr_matrix(
        (vals[keep], cols[keep], np.array([0, int(np.count_nonzero(keep))])), shape=(1, n)
    )


def member_axis(model: Model, node: int) -> np.ndarray | None:
    """Unit axis (global, -) of the first element at ``node``, None if there is none."""
    conn = np.asarray(model.elements, int)
    hit = np.flatnonzero((conn == node).any(axis=1))
    if not hit.size:
        return None
    e = conn[hit[0]]
    d = model.nodes[e[1]] - model.nodes[e[0]]
    return d / np.linalg.norm(d)


def m0_p(model: Model, j: int, rel: np.ndarray, force: np.ndarray) -> tuple[float, float]:
    """The paper's M0 (N m) and P (N) of joint ``j`` from its joint-frame force.

    Eqs. (16)-(25); the reading is in the Notes of :func:`jointnet.reduction.joint_modes`.

    Parameters
    ----------
    model : Model
    j : int
        Index into ``model.joints``.
    rel : ndarray of int
        The joint's clearance DOFs in its frame (0-2 translations, 3-5 rotations).
    force : ndarray, shape (6,)
        Force (N) and moment (N m) across the joint in its frame.

    Returns
    -------
    M0, P : float
    """
    joint = model.joints[j]
    axes = np.asarray(joint.axes, float)
    rot = rel[rel >= 3]
    if rot.size:
        k = int(rot[0]) - 3
        m0 = abs(float(force[3 + k]))
        t = member_axis(model, joint.node_b)
        t = member_axis(model, joint.node_a) if t is None else t
        if t is None:
            return m0, float(np.linalg.norm(np.delete(force[:3], k)))
        s = np.cross(np.eye(3)[k], axes @ t)
        ns = np.linalg.norm(s)
        p = abs(float(force[:3] @ s / ns)) if ns > 1e-12 else float(np.linalg.norm(force[:3]))
        return m0, p
    return abs(float(force[5])), float(np.linalg.norm(force[rel[rel < 3]]))
