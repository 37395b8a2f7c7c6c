"""The DOF map: supports and rigid joint DOFs eliminated exactly by master-slave constraints.

Full DOFs ``u`` (length ``6 n_nodes``; node i has ``6i..6i+5 = ux uy uz rx ry rz``,
global) are written as ``u = T_full @ p``, where ``p`` has one *slot* per full DOF:

- the slots ``6i..6i+5`` of an *independent* node hold its own global DOFs;
- the slots of the *dependent* node of a joint hold that joint's six relative DOFs
  (joint frame, :mod:`jointnet.fe.joints`), and the node follows its parent node through
  the rigid link plus those relative DOFs.

The joints form a forest over the nodes (each connected group of jointed nodes is a
tree); the root of a group is its most-supported node if it has one, else its lowest
index. A support on a dependent node is accepted where it is already implied (for
example a plane restraint on both nodes of a joint that is rigid out of the plane) and
refused otherwise.
A dependent node ``c`` with parent ``p`` through joint ``j`` moves as

.. math::

    u_c = L(x_c - x_p) u_p + R_6^T s_j \\quad (c = b_j), \\qquad
    u_c = L(x_c - x_p) (u_p - R_6^T s_j) \\quad (c = a_j)

which is the definition ``s_j = R_6 (u_b - L(x_b - x_a) u_a)`` solved for the dependent
node. The reduced DOFs ``q`` are the slots that survive: unsupported DOFs of independent
nodes and the non-rigid relative DOFs; ``u = T @ q`` with ``T = T_full[:, slots]``.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from jointnet.errors import InputError
from jointnet.fe.joints import frame6, joint_frames, joint_states, rigid_link
from jointnet.model import Model

__all__ = ["DofMap", "dof_map", "fixed_dofs"]


@dataclass(frozen=True)
class DofMap:
    """How reduced DOFs map onto full nodal DOFs.

    Attributes
    ----------
    T_full : scipy.sparse.csr_matrix, shape (6 n_nodes, 6 n_nodes)
        ``u = T_full @ p`` over all slots (also the eliminated ones).
    slots : ndarray of int, shape (n,)
        Slot of each reduced DOF: ``slots // 6`` is a node, ``slots % 6`` a DOF (global
        for an independent node, joint-frame relative DOF for a dependent node).
    q_of_slot : ndarray of int, shape (6 n_nodes,)
        Reduced DOF of each slot, -1 where eliminated.
    dependent_joint : ndarray of int, shape (n_nodes,)
        The joint whose relative DOFs occupy the node's slots, -1 for independent nodes.
    joint_slot : ndarray of int, shape (n_joints, 6)
        Slots of each joint's six relative DOFs.
    """

    T_full: sp.csr_matrix
    slots: np.ndarray
    q_of_slot: np.ndarray
    dependent_joint: np.ndarray
    joint_slot: np.ndarray

    @property
    def T(self) -> sp.csr_matrix:
        """``(6 n_nodes, n)`` map from reduced to full DOFs."""
        return self.T_full.tocsc()[:, self.slots].tocsr()


def _file(model: Model) -> str | None:
    return str(model.source) if model.source is not None else None


def fixed_dofs(model: Model) -> np.ndarray:
    """Fixed DOFs of all nodes from the supports (union of all supports).

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray of bool, shape (n_nodes, 6)

    Examples
    --------
    >>> from jointnet.model import Model, Support
    >>> m = Model(np.zeros((2, 3)), np.arange(2), np.zeros((0, 2), int), np.zeros(0, int), (), {},
    ...           supports=(Support("s", np.array([1]), (True,) * 3 + (False,) * 3),))
    >>> int(fixed_dofs(m).sum())
    3
    """
    fixed = np.zeros((model.n_nodes, 6), dtype=bool)
    for s in model.supports:
        nodes = np.asarray(s.nodes, int)
        if nodes.size and (nodes.min() < 0 or nodes.max() >= model.n_nodes):
            raise InputError("support node out of range", file=_file(model), item=s.name)
        fixed[nodes] |= np.asarray(s.fixed, bool)
    return fixed


def _joint_forest(model: Model, fixed: np.ndarray):
    """Parent, joint and depth of each jointed node (BFS from each group's root)."""
    n = model.n_nodes
    adj: dict[int, list[tuple[int, int]]] = {}
    for j, joint in enumerate(model.joints):
        a, b = int(joint.node_a), int(joint.node_b)
        for node in (a, b):
            if not 0 <= node < n:
                raise InputError("joint node out of range", file=_file(model), item=joint.name)
        adj.setdefault(a, []).append((b, j))
        adj.setdefault(b, []).append((a, j))
    parent = np.full(n, -1)
    via = np.full(n, -1)
    depth = np.zeros(n, dtype=int)
    seen = np.zeros(n, dtype=bool)
    for start in sorted(adj):
        if seen[start]:
            continue
        group = [start]
        seen[start] = True
        queue = deque([start])
        while queue:
            node = queue.popleft()
            for other, _ in adj[node]:
                if not seen[other]:
                    seen[other] = True
                    group.append(other)
                    queue.append(other)
        n_edges = sum(len(adj[v]) for v in group) // 2
        names = sorted({model.joints[j].name for v in group for _, j in adj[v]})
        if n_edges != len(group) - 1:
            raise InputError(
                "joints form a closed loop (or two joints join the same nodes); "
                "a group of jointed nodes must be a tree",
                file=_file(model),
                item="joints " + ", ".join(names),
            )
        # The most-supported node is the root; supports on other nodes of the group are
        # checked against the constraints once the DOF map is known (dof_map).
        supported = [v for v in group if fixed[v].any()]
        root = max(supported, key=lambda v: (fixed[v].sum(), -v)) if supported else min(group)
        queue = deque([root])
        done = {root}
        while queue:
            node = queue.popleft()
            for other, j in adj[node]:
                if other not in done:
                    done.add(other)
                    parent[other] = node
                    via[other] = j
                    depth[other] = depth[node] + 1
                    queue.append(other)
    return parent, via, depth


def _blocks(rows, cols, blocks, n):
    """Sparse (n, n) matrix from 6x6 blocks at node-block positions (rows, cols)."""
    i = np.arange(6)
    r = (6 * np.asarray(rows)[:, None, None] + i[None, :, None]) + 0 * i[None, None, :]
    c = (6 * np.asarray(cols)[:, None, None] + i[None, None, :]) + 0 * i[None, :, None]
    return sp.csr_matrix((blocks.ravel(), (r.ravel(), c.ravel())), shape=(n, n))


def dof_map(model: Model, states: np.ndarray | None = None) -> DofMap:
    """Build the DOF map of a model (supports and rigid joint DOFs eliminated).

    .. math::

        u = T q, \\quad T = (I - A)^{-1} S' \\;\\text{restricted to the kept slots}

    where ``A`` holds the rigid links from parent to dependent node and ``S'`` the
    identity (independent nodes) or the relative-DOF blocks (dependent nodes); the
    Neumann series ends after the depth of the deepest joint tree.

    Parameters
    ----------
    model : Model
    states : ndarray of str, shape (n_joints, 6), optional
        From :func:`jointnet.fe.joints.joint_states`.

    Returns
    -------
    DofMap

    Raises
    ------
    InputError
        Joints that form a loop, a support on a dependent node that the joint does not
        imply, nodes out of range.

    Notes
    -----
    Cost: O(n_joints) Python work for the joint trees, and ``depth`` sparse products of
    size ``6 n_nodes``; nothing per element.

    Examples
    --------
    >>> from jointnet.model import Model
    >>> m = Model(np.zeros((2, 3)), np.arange(2), np.array([[0, 1]]), np.zeros(1, int), (), {})
    >>> dof_map(m).slots.size
    12
    """
    states = joint_states(model) if states is None else states
    frames = joint_frames(model)
    n = model.n_dof
    fixed = fixed_dofs(model)
    parent, via, depth = _joint_forest(model, fixed)
    child = np.flatnonzero(parent >= 0)
    dependent_joint = np.full(model.n_nodes, -1)
    dependent_joint[child] = via[child]
    independent = np.flatnonzero(parent < 0)
    eye = np.broadcast_to(np.eye(6), (independent.size, 6, 6))
    j = via[child]
    x = np.asarray(model.nodes, float)
    link = rigid_link(x[child] - x[parent[child]])
    r6t = np.transpose(frame6(frames[j]), (0, 2, 1))
    is_b = np.array([model.joints[jj].node_b == c for jj, c in zip(j, child, strict=True)], bool)
    s_blocks = np.where(is_b[:, None, None], r6t, -link @ r6t)
    S = _blocks(
        np.concatenate([independent, child]),
        np.concatenate([independent, child]),
        np.concatenate([eye, s_blocks]) if child.size else eye,
        n,
    )
    X = S
    if child.size:
        A = _blocks(child, parent[child], link, n)
        for _ in range(int(depth.max())):
            X = S + A @ X
    X = sp.csr_matrix(X)
    X.eliminate_zeros()

    keep = ~fixed.reshape(-1)
    joint_slot = np.zeros((len(model.joints), 6), dtype=int)
    # In a tree every joint is the link to exactly one dependent node.
    joint_slot[j] = 6 * child[:, None] + np.arange(6)
    if len(model.joints):
        keep[joint_slot.reshape(-1)] = (states != "rigid").reshape(-1)
    slots = np.flatnonzero(keep)
    # A support on a dependent node is a constraint on the kept slots; accept it only
    # where the joint's rigid DOFs and the root's supports already enforce it.
    dep_fixed = (6 * child[:, None] + np.arange(6))[fixed[child]]
    if dep_fixed.size:
        rows = X[dep_fixed][:, slots]
        scale = abs(X).max()
        loose = np.flatnonzero(abs(rows).max(axis=1).toarray().ravel() > 1e-12 * scale)
        if loose.size:
            node = dep_fixed[loose[0]] // 6
            raise InputError(
                f"support on node {model.node_ids[node]} (DOF {dep_fixed[loose[0]] % 6}) "
                f"is not implied by joint {model.joints[via[node]].name} and the support of "
                "the other side: support only one side of a joint, or make the joint "
                "rigid in that direction",
                file=_file(model),
                item="supports",
            )
    q_of_slot = np.full(n, -1)
    q_of_slot[slots] = np.arange(slots.size)
    return DofMap(X, slots, q_of_slot, dependent_joint, joint_slot)
