r"""A joint and its two sides as a small gap system: the structure reduced onto one gap.

The Craig-Bampton model of the whole structure (:func:`jointnet.sim.reduced.craig_bampton`,
every clearance entry a boundary DOF ``r``, fixed-interface modes ``eta``) is restricted
to joint ``j`` along its opening direction ``d`` (a unit vector over the joint's
clearance entries), with every other joint held in contact (its entries locked at
``r = 0``; locking at ``±eps`` only shifts the statics of a linear structure):

.. math::

    z_j = \begin{bmatrix} r_d \\ \eta \end{bmatrix}, \qquad
    r = d\, r_d, \qquad
    M_j = T^T M_{cb} T, \quad K_j = T^T K_{cb} T + d^T k_0 d, \quad C_j = T^T C T

so the joint's sides are the structure itself, loops included: no side has to be cut
out of a looped truss. With every mode of the Craig-Bampton model kept, the pair of a
graph bridge (the paper's configuration 2) is its two cantilevers exactly. The gap
is ``|r_d| <= eps_d`` with ``eps_d`` the joint's clearance along ``d``: a pin in a round
hole (the same ``eps`` on its two translations) moves along ``d`` in a straight line
through the hole, so ``eps_d = eps``; a box of different clearances is crossed at
``min_k eps_k / |d_k|``.

**A floating state that is a mechanism.** Where one side of the joint is held by a
support and nothing else holds the other (the paper's configuration 1: the beam turns
freely about its root hinge), the gap coordinate has no stiffness of its own in the
floating state (``K_j[0, 0] = 0``: Craig-Bampton's constraint modes do not couple to
``eta`` in ``K``), and the exact method, which solves each state by its modes, refuses
it. There the floating state is regularised by a spring on the gap coordinate,

.. math::

    k_{reg} = (\beta\, \omega_c)^2\, M_j[0, 0], \qquad \beta = \texttt{FLOATING\_SPRING}
    = 10^{-2}

with ``omega_c`` the followed mode's frequency in contact: the rigid turn's own period
is then 100 contact periods. A flight across the clearance lasts less than half a
contact period at the levels measured (``rho >= 1.5``), over which the spring changes
the gap's motion by about ``(beta omega_c t)^2 / 2 <= 5e-4`` of it, and it is
conservative (its energy is in the balance and returned at the next contact). Tested
against the closed-form free flight of a bar on a hinge between two stops
(tests/test_impact_supported.py). The spring is applied only where the floating
stiffness is below it, so joints whose sides both move are unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jointnet.sim.exact import GapSystem

__all__ = [
    "JointGap", "joint_gap", "opening_direction", "clearance_along", "floating_spring",
    "FLOATING_SPRING",
]

#: The regularising spring's frequency over the followed mode's (module notes).
FLOATING_SPRING = 1e-2


@dataclass(frozen=True)
class JointGap:
    """One joint's gap system and what maps it to the decay's reference coordinate.

    Attributes
    ----------
    system : GapSystem
        Coordinates ``(r_d, eta_1..eta_m)`` (module notes).
    mode_index : int
        Index in ``eta`` of the followed all-contact mode (0-based).
    eps : float
        ``eps_d`` (m or rad).
    """

    system: GapSystem
    mode_index: int
    eps: float


def opening_direction(jm, p: int) -> tuple[np.ndarray, np.ndarray]:
    """Joint ``p``'s clearance entries and its opening direction over them: its contact
    mode's relative motion there (``jm.delta``), or all ones where that is zero or not
    finite (not normalised).

    Parameters
    ----------
    jm : JointModes
    p : int
        Position of the joint in ``jm``.

    Returns
    -------
    (entries, d) : tuple of ndarray
    """
    ent = np.asarray(jm.entries[p], dtype=int)
    rel = np.asarray(jm.system.clearance.rel_dof[ent], dtype=int)
    d = np.asarray(jm.delta[p, rel], dtype=float)
    if not (np.all(np.isfinite(d)) and np.linalg.norm(d) > 0):
        d = np.ones(ent.size)
    return ent, d


def clearance_along(eps_entries: np.ndarray, d: np.ndarray) -> float:
    """The gap ``eps_d`` along a unit direction ``d`` over a joint's entries (module notes):
    a round pin (the same ``eps`` on every entry) crosses ``eps``, a box of different
    clearances ``min_k eps_k / |d_k|``.

    >>> clearance_along(np.array([1e-3, 1e-3]), np.array([0.6, 0.8]))
    0.001
    >>> round(clearance_along(np.array([1e-3, 2e-3]), np.array([0.6, 0.8])), 9)
    0.001666667
    """
    eps_e = np.asarray(eps_entries, dtype=float)
    if np.allclose(eps_e, eps_e[0], rtol=1e-12, atol=0.0):
        return float(eps_e[0])
    big = np.abs(d) > 1e-12
    return float(np.min(eps_e[big] / np.abs(d[big])))


def floating_spring(M: np.ndarray, K: np.ndarray, mode_index: int) -> float:
    """The regularising spring ``k_reg = (FLOATING_SPRING omega_c)^2 M[0, 0]`` on the gap
    coordinate of a joint system (module notes; N/m or N m/rad), ``omega_c^2`` the
    followed fixed-interface mode's ``K[i, i] / M[i, i]`` (``i = 1 + mode_index``).

    >>> floating_spring(np.diag([2.0, 1.0]), np.diag([0.0, 1e4]), 0)  # 0.01^2 * 1e4 * 2
    2.0
    """
    i = 1 + int(mode_index)
    w2 = float(K[i, i]) / float(M[i, i])
    return FLOATING_SPRING**2 * w2 * float(M[0, 0])


def joint_gap(
    cb, damping: np.ndarray, entries: np.ndarray, direction: np.ndarray, mode_index: int,
    restitution: float,
) -> JointGap:
    """The gap system of one joint (module notes).

    Parameters
    ----------
    cb : ReducedModel
        Craig-Bampton model of the structure on every clearance entry.
    damping : ndarray, shape (cb.nz, cb.nz)
        Its damping matrix (modal damping of the fixed-interface modes).
    entries : ndarray of int
        The joint's clearance entries (columns of ``cb``'s boundary block).
    direction : ndarray, shape (len(entries),)
        Opening direction over the entries (normalised here).
    mode_index : int
        The followed all-contact mode among the fixed-interface modes (0-based).
    restitution : float
        The joint's ``e`` (-).

    Returns
    -------
    JointGap
    """
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    nr, nz = cb.n_r, cb.nz
    m = nz - nr
    T = np.zeros((nz, 1 + m))
    T[np.asarray(entries, int), 0] = d
    T[nr:, 1:] = np.eye(m)
    M = T.T @ np.asarray(cb.M) @ T
    K = T.T @ np.asarray(cb.K) @ T
    cs = cb.system.clearance
    k0 = np.asarray(cs.k0, dtype=float)[np.asarray(entries, int)]
    K[0, 0] += float(d @ (k0 * d))
    k_reg = floating_spring(M, K, int(mode_index))
    if K[0, 0] < k_reg:
        # the floating state is (nearly) a mechanism: regularised (module notes)
        K[0, 0] = k_reg
    C = T.T @ np.asarray(damping) @ T
    eps = clearance_along(np.asarray(cs.eps, dtype=float)[np.asarray(entries, int)], d)
    G = np.zeros((1, 1 + m))
    G[0, 0] = 1.0
    sys = GapSystem(
        M=0.5 * (M + M.T),
        K=0.5 * (K + K.T),
        C=0.5 * (C + C.T),
        f=np.asarray(cb.gravity) @ T,
        G=G,
        eps=np.array([eps]),
        restitution=np.array([float(restitution)]),
        ref=np.asarray(cb.ref) @ T,
        group=np.zeros(1, int),
    )
    return JointGap(sys, int(mode_index), eps)
