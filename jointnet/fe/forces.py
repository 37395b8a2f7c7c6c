"""Element end forces and the forces transmitted across joints.

Sign conventions
----------------
- Element end forces are the forces and moments the nodes exert *on the element*, in
  the element's local axes, ``[N1 Vy1 Vz1 T1 My1 Mz1 N2 Vy2 Vz2 T2 My2 Mz2]``
  (N, N, N, N m, N m, N m, twice). A cantilever along +x with a tip load ``P`` along +y
  has ``Vy1 = -P`` and ``Mz1 = -P L`` at its root (the support holds it back).
- Joint forces are the force and moment that side ``a`` exerts on side ``b`` through
  the joint, at node b, in the joint frame (N for DOFs 0..2, N m for 3..5): the
  generalised force conjugate to each relative DOF ``s_k``.
"""

from __future__ import annotations

import numpy as np

from jointnet.fe.assembly import CHUNK, FESystem, element_matrices

__all__ = ["element_end_forces", "joint_forces"]


def element_end_forces(system: FESystem, q: np.ndarray, *, omega: float = 0.0) -> np.ndarray:
    """Local end forces of every element for a reduced displacement vector.

    .. math::

        f_e = (k_e - \\omega^2 m_e) \\, \\Lambda_e u_e, \\quad u = T q

    Parameters
    ----------
    system : FESystem
    q : ndarray, shape (n,)
        Reduced displacements (m, rad).
    omega : float
        Angular frequency, rad/s, for the inertia of a mode shape; 0: static
        (elastic) end forces.

    Returns
    -------
    ndarray, shape (n_elem, 12)
        End forces in local axes, N and N m (module notes for the signs).

    Notes
    -----
    Cost: one sparse product ``T @ q`` and O(n_elem) vectorised element work.

    Examples
    --------
    >>> from jointnet.fe.assembly import assemble
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> s = assemble(m)
    >>> q = np.zeros(s.n); q[6] = 1e-3  # stretch by 1 mm
    >>> round(float(element_end_forces(s, q)[0, 6]))  # EA/L * 1 mm
    3500
    """
    u = (system.T @ np.asarray(q, float)).reshape(-1, 6)
    conn = np.asarray(system.model.elements, int).reshape(-1, 2)
    ne = conn.shape[0]
    out = np.empty((ne, 12))
    for start in range(0, ne, CHUNK):
        sel = slice(start, min(start + CHUNK, ne))
        k, m, axes = element_matrices(
            system.elements, shear=system.shear, lumped=system.lumped, sel=sel
        )
        ug = u[conn[sel]].reshape(-1, 4, 3)
        ul = np.einsum("nij,nbj->nbi", axes, ug).reshape(-1, 12)
        kd = k - omega**2 * m if omega else k
        out[sel] = np.einsum("nij,nj->ni", kd, ul)
    return out


def joint_forces(
    system: FESystem, q: np.ndarray, *, omega: float = 0.0, load: np.ndarray | None = None
) -> np.ndarray:
    """Force and moment transmitted across each joint, in its frame.

    The generalised force conjugate to each relative DOF ``s_jk`` (also the eliminated,
    rigid ones), from the virtual work of the subtree of nodes that moves with it:

    .. math::

        f_{jk} = t_{jk}^T \\left( (K_{full} - \\omega^2 M_{full}) u - F \\right),
        \\quad u = T q

    with ``t_jk`` the column of the full DOF map for ``s_jk``. For a clearance DOF in
    equilibrium this is the spring force ``-k s``.

    Parameters
    ----------
    system : FESystem
    q : ndarray, shape (n,)
        Reduced displacements (m, rad).
    omega : float
        Angular frequency, rad/s, for a mode shape (inertia of the nodes that move
        with the joint DOF); 0: static.
    load : ndarray, shape (n_nodes, 6), optional
        External nodal loads (N, N m) in global axes, for a static case.

    Returns
    -------
    ndarray, shape (n_joints, 6)
        Force (N) on side b from side a along e1, e2, e3 and moment (N m) about them.

    Examples
    --------
    >>> from jointnet.fe.assembly import assemble
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> joint_forces(assemble(m), np.zeros(12)).shape
    (0, 6)
    """
    nj = len(system.model.joints)
    if nj == 0:
        return np.zeros((0, 6))
    u = system.T @ np.asarray(q, float)
    r = system.K_full @ u
    if omega:
        r = r - omega**2 * (system.M_full @ u)
    if load is not None:
        r = r - np.asarray(load, float).reshape(-1)
    cols = system.dofs.joint_slot.reshape(-1)
    t = system.dofs.T_full.tocsc()[:, cols]
    return (t.T @ r).reshape(nj, 6)
