"""Zero-frequency modes of a structure, named: rigid-body motions and mechanisms.

Which bodies (parts held together by beams alone, :func:`bodies_of`) can move, whether
the topology allows zero-frequency modes at all (:func:`can_move_freely`), the rigid-body
modes made canonical (translations and rotations about the mass centre) and each
mechanism named by the body that floats and the joint DOF that moves
(:class:`Mechanism`). Used by :func:`jointnet.modes.solve_modes`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.csgraph

from jointnet.model import JOINT_DOF_NAMES, Model

__all__ = [
    "Mechanism",
    "bodies_of",
    "can_move_freely",
    "canonical_rigid",
    "joint_relative",
    "name_zero_mode",
]


@dataclass(frozen=True)
class Mechanism:
    """A zero-frequency mode, named.

    Attributes
    ----------
    mode : int
        Index (0-based) of the mode in :class:`jointnet.modes.Modes`.
    kind : str
        ``"rigid_body"`` (a body, or the whole structure, moves rigidly and no joint
        opens) or ``"mechanism"`` (a joint's relative DOF moves).
    body : int
        Body (connected component of the beam elements, joints cut) that moves most.
    body_nodes : int
        Number of nodes of that body.
    joint : str or None
        Name of the joint whose relative DOF moves most (``kind == "mechanism"``).
    rel_dof : str or None
        That relative DOF in the joint frame: ``u1 u2 u3 r1 r2 r3``.
    description : str
        One line for a user.
    """

    mode: int
    kind: str
    body: int
    body_nodes: int
    joint: str | None
    rel_dof: str | None
    description: str


def bodies_of(model: Model) -> np.ndarray:
    """Body index of every node: connected components of the beam elements, joints cut.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray of int, shape (n_nodes,)
        Body label of each node, 0-based, ordered by the lowest node index in the body.

    Examples
    --------
    >>> from jointnet.model import Model, Section, Material
    >>> m = Model(nodes=np.zeros((4, 3)), node_ids=np.arange(1, 5),
    ...           elements=np.array([[0, 1], [2, 3]]), element_section=np.zeros(2, int),
    ...           sections=(), materials={})
    >>> bodies_of(m).tolist()
    [0, 0, 1, 1]
    """
    from jointnet.graph import bodies

    labels = np.empty(model.n_nodes, dtype=np.int64)
    for k, nodes in enumerate(bodies(model)):  # ordered by their smallest node
        labels[nodes] = k
    return labels


def joint_relative(system, model: Model | None, q: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Relative DOFs of every joint in its frame, shape (n_joints, 6): m and rad."""
    if model is None or not model.joints:
        return np.zeros((0, 6))
    dofs = getattr(system, "dofs", None)
    if dofs is not None:
        # The assembly keeps each joint's relative DOFs as reduced DOFs (0 where rigid).
        qi = dofs.q_of_slot[dofs.joint_slot]
        return np.where(qi >= 0, q[np.maximum(qi, 0)], 0.0)
    rel = np.zeros((len(model.joints), 6))
    for j, joint in enumerate(model.joints):
        a, b = joint.node_a, joint.node_b
        arm = model.nodes[b] - model.nodes[a]
        rel[j, :3] = joint.axes @ (u[b, :3] - u[a, :3] - np.cross(u[a, 3:], arm))
        rel[j, 3:] = joint.axes @ (u[b, 3:] - u[a, 3:])
    return rel


def can_move_freely(system: Any, model: Model | None) -> bool:
    """Whether the system can have zero-frequency modes at all, from its topology.

    A frame of rigidly connected beams (joints locked or in contact) is stable as soon as
    each connected piece has one node with all six DOFs fixed. Only then is the answer
    ``False``; a free joint DOF, a floating clearance without stiffness, a piece without
    a clamped node or an unknown model give ``True``. This settles the zero-frequency
    question where the strain-energy test cannot: on very fine, slender meshes the lowest
    elastic modes sit within a few decades of round-off (docs/modes.md).

    Parameters
    ----------
    system : FESystem
    model : Model or None

    Returns
    -------
    bool
    """
    if model is None or system.T.shape[0] != 6 * model.n_nodes:
        return True
    for joint in model.joints:
        jt = model.joint_types.get(joint.type)
        if jt is None or "free" in jt.dof_states:
            return True
    clearance = getattr(system, "clearance", None)
    contact = getattr(system, "contact", None)
    if clearance is not None and contact is not None and len(contact):
        floating = ~np.asarray(contact, bool)
        if np.any(floating & (np.asarray(clearance.k0, float) <= 0)):
            return True
    n = model.n_nodes
    edges = [np.asarray(model.elements, np.int64).reshape(-1, 2)]
    if model.joints:
        edges.append(np.array([[j.node_a, j.node_b] for j in model.joints], np.int64))
    e = np.concatenate(edges)
    g = sp.coo_matrix((np.ones(e.shape[0]), (e[:, 0], e[:, 1])), shape=(n, n))
    n_comp, labels = scipy.sparse.csgraph.connected_components(g, directed=False)
    clamped = np.zeros(n, dtype=bool)
    for sup in model.supports:
        if all(sup.fixed):
            clamped[np.asarray(sup.nodes, np.int64)] = True
    return bool(np.bincount(labels, weights=clamped, minlength=n_comp).min() == 0)


_RIGID_NAMES = (
    "translation along x",
    "translation along y",
    "translation along z",
    "rotation about x",
    "rotation about y",
    "rotation about z",
)


def canonical_rigid(system, model, M, V, zero):
    """For an unsupported single-body structure, replace the six rigid-body modes (an
    arbitrary basis from the eigensolver) by the pure motions: translations along x, y,
    z, then rotations about x, y, z through the centre of mass (M-orthonormal). Returns
    the new shapes and the name of each replaced column, or ``None`` if not applicable.
    """
    if model is None or model.supports or np.count_nonzero(zero) < 6:
        return None
    if not hasattr(system, "dofs") or int(bodies_of(model).max()) != 0:
        return None
    from jointnet.fe import rigid_body_q

    R = np.asarray(rigid_body_q(system), float)
    Z = V[:, zero]
    # The six rigid motions must lie in the zero-frequency eigenspace (M-orthonormal Z).
    C = Z.T @ (M @ R)
    miss = R - Z @ C
    if np.any(np.einsum("ij,ij->j", miss, M @ miss) > 1e-12 * np.einsum("ij,ij->j", R, M @ R)):
        return None
    # Gram-Schmidt in the M inner product, in this order: rotations lose their
    # translation part, i.e. turn about the centre of mass.
    Q = np.empty_like(R)
    for k in range(6):
        q = R[:, k] - Q[:, :k] @ (Q[:, :k].T @ (M @ R[:, k]))
        Q[:, k] = q / np.sqrt(q @ (M @ q))
    cols = np.flatnonzero(zero)
    out = V.copy()
    out[:, cols[:6]] = Q
    if cols.size > 6:
        # What remains of the zero space beyond the rigid motions (M-orthogonal to them).
        rest = Z - Q @ (Q.T @ (M @ Z))
        w, U = scipy.linalg.eigh(rest.T @ (M @ rest))
        keep = np.argsort(w)[::-1][: cols.size - 6]
        B = rest @ U[:, keep] / np.sqrt(w[keep])
        out[:, cols[6:]] = B
    return out, {int(c): _RIGID_NAMES[k] for k, c in enumerate(cols[:6])}


def name_zero_mode(model: Model | None, u: np.ndarray, rel: np.ndarray, mode: int, body):
    """Name a zero-frequency mode from its full shape ``u`` (n_nodes, 6) and the joints'
    relative DOFs ``rel`` (n_joints, 6)."""
    trans = np.linalg.norm(u[:, :3], axis=1)
    rot = np.linalg.norm(u[:, 3:], axis=1)
    t_max, r_max = trans.max(), rot.max()
    joint_name, rel_dof, share = None, None, 0.0
    if rel.size:
        # Translations compare with the largest nodal translation, rotations likewise.
        scale = np.array([t_max] * 3 + [r_max] * 3)
        with np.errstate(divide="ignore", invalid="ignore"):
            shares = np.where(scale > 0, np.abs(rel) / scale, 0.0)
        j, k = np.unravel_index(int(np.argmax(shares)), shares.shape)
        # joints' relative DOFs exist only for a model with joints
        assert model is not None
        joint_name, rel_dof, share = model.joints[j].name, JOINT_DOF_NAMES[k], float(shares[j, k])
    if body is None:
        body = np.zeros(u.shape[0], dtype=np.int64)
    motion = trans / (t_max or 1.0) + rot / (r_max or 1.0)
    per_body = np.bincount(body, weights=motion**2)
    b = int(np.argmax(per_body))
    nb = int(np.count_nonzero(body == b))
    who = "the whole structure" if int(body.max()) == 0 else f"body {b} ({nb} nodes)"
    # A joint DOF that moves by more than 1 % of the largest motion is what is free.
    if joint_name is not None and share > 1e-2:
        desc = (
            f"mechanism: joint {joint_name} relative DOF {rel_dof} moves freely ({who} moves most)"
        )
        return Mechanism(mode, "mechanism", b, nb, joint_name, rel_dof, desc)
    desc = f"rigid-body mode: {who} moves rigidly"
    return Mechanism(mode, "rigid_body", b, nb, None, None, desc)
