"""Joint connectors: joint frames, rigid links, DOF states and clearance selectors.

A joint connects node ``a`` to node ``b`` (coincident or not). Its six relative DOFs,
in the joint frame (``Joint.axes`` rows e1, e2, e3), are

.. math::

    s = R_6 \\left(u_b - L(x_b - x_a)\\, u_a\\right), \\quad
    L(r) = \\begin{bmatrix} I & -[r]_\\times \\\\ 0 & I \\end{bmatrix}, \\quad
    R_6 = \\mathrm{diag}(R, R)

i.e. the motion of node b relative to the point of a's rigid extension (a rigid link
with lever arm ``r = x_b - x_a``) that sits at b: translations s_0..s_2 (m), rotations
s_3..s_5 (rad). ``[r]_x`` is the cross-product matrix, ``[r]_x v = r x v``.

Each relative DOF is ``"rigid"`` (eliminated exactly in the DOF map), ``"free"``
(independent, no stiffness) or ``"clearance"`` (independent, with a spring of stiffness
``k_contact`` in contact and ``k0`` while floating). A clearance spring sits on a single
reduced DOF, so releasing it is the rank-one change
:math:`K_{nc} = K_c - (k_{contact} - k_0) b b^T` with ``b`` a unit vector.

Contact stiffness
-----------------
When the user gives no ``contact_stiffness`` the joint must be rigid for practical
purposes. With ``k22`` the structural stiffness on the relative DOF itself (the diagonal
of the reduced structural stiffness there), a spring ``P`` lowers any Rayleigh quotient by
at most the fraction ``k22 / (k22 + P)`` of its value: eliminating the DOF gives the
Schur complement ``K11 - k12 k21 / (k22 + P)`` and ``(k21 x)^2 <= k22 x^T K11 x`` for a
positive semi-definite stiffness. ``P = RIGID_PENALTY * k22`` thus keeps every contact
eigenvalue within ``1 / RIGID_PENALTY = 1e-8`` (frequencies within 5e-9) of the exactly
rigid joint, while the penalty is one diagonal entry of moderate size relative to its
own row, which a pivoting sparse LU handles without loss (see docs/fe.md).
"""

from __future__ import annotations

import numpy as np

from jointnet.errors import InputError
from jointnet.model import Model

__all__ = [
    "RIGID_PENALTY",
    "STATES",
    "joint_states",
    "joint_frames",
    "frame6",
    "rigid_link",
    "clearance_entries",
    "default_contact_stiffness",
]

#: Default contact stiffness as a multiple of the structure's own stiffness on the DOF.
RIGID_PENALTY = 1e8
STATES = ("rigid", "free", "clearance")


def _file(model: Model) -> str | None:
    return str(model.source) if model.source is not None else None


def joint_states(model: Model) -> np.ndarray:
    """State of every relative DOF of every joint.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray of str, shape (n_joints, 6)
        ``"rigid" | "free" | "clearance"`` per joint and relative DOF.

    Raises
    ------
    InputError
        Unknown joint type or DOF state.

    Examples
    --------
    >>> from jointnet.model import Model
    >>> empty = Model(np.zeros((0, 3)), np.zeros(0), np.zeros((0, 2)), np.zeros(0), (), {})
    >>> joint_states(empty).shape
    (0, 6)
    """
    out = np.empty((len(model.joints), 6), dtype=object)
    for j, joint in enumerate(model.joints):
        jt = model.joint_types.get(joint.type)
        if jt is None:
            raise InputError(
                f"joint type {joint.type!r} is not defined",
                file=_file(model),
                item=f"joint {joint.name}",
            )
        for k, state in enumerate(jt.dof_states):
            if state not in STATES:
                raise InputError(
                    f"DOF state {state!r} must be one of {', '.join(STATES)}",
                    file=_file(model),
                    item=f"joint_types.{jt.name}.dof_states[{k}]",
                )
        out[j] = jt.dof_states
    return out.astype(str)


def joint_frames(model: Model) -> np.ndarray:
    """Joint frames as rotation matrices, checked for orthonormality.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray, shape (n_joints, 3, 3)
        Rows e1, e2, e3 of each joint frame in global coordinates.

    Raises
    ------
    InputError
        A frame that is not orthonormal to 1e-6 or joint nodes that are the same node.

    Examples
    --------
    >>> from jointnet.model import Model
    >>> empty = Model(np.zeros((0, 3)), np.zeros(0), np.zeros((0, 2)), np.zeros(0), (), {})
    >>> joint_frames(empty).shape
    (0, 3, 3)
    """
    R = np.zeros((len(model.joints), 3, 3))
    for j, joint in enumerate(model.joints):
        a = np.asarray(joint.axes, float)
        if a.shape != (3, 3) or not np.allclose(a @ a.T, np.eye(3), atol=1e-6):
            raise InputError(
                "joint axes must be an orthonormal 3x3 frame (rows e1, e2, e3)",
                file=_file(model),
                item=f"joint {joint.name}",
            )
        if joint.node_a == joint.node_b:
            raise InputError(
                "a joint must connect two different nodes",
                file=_file(model),
                item=f"joint {joint.name}",
            )
        R[j] = a
    return R


def frame6(R):
    """Six-DOF rotation ``R6 = diag(R, R)`` (global -> joint frame).

    .. math::

        R_6 = \\begin{bmatrix} R & 0 \\\\ 0 & R \\end{bmatrix}

    Parameters
    ----------
    R : ndarray, shape (n, 3, 3)

    Returns
    -------
    ndarray, shape (n, 6, 6)

    Examples
    --------
    >>> float(frame6(np.eye(3)[None]).sum())
    6.0
    """
    R = np.asarray(R, float)
    out = np.zeros(R.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    return out


def rigid_link(r):
    """Rigid-link matrix: motion at ``x + r`` of a rigid body moving as ``u`` at ``x``.

    .. math::

        L(r) = \\begin{bmatrix} I & -[r]_\\times \\\\ 0 & I \\end{bmatrix}, \\quad
        L(r) u = (u_t + u_r \\times r,\\; u_r)

    Parameters
    ----------
    r : array_like, shape (n, 3)
        Lever arm, m.

    Returns
    -------
    ndarray, shape (n, 6, 6)

    Examples
    --------
    >>> L = rigid_link([[1.0, 0, 0]])
    >>> (L[0] @ [0, 0, 0, 0, 0, 0.1])[:3].tolist()
    [0.0, 0.1, 0.0]
    """
    r = np.atleast_2d(np.asarray(r, float))
    out = np.zeros((r.shape[0], 6, 6))
    i = np.arange(6)
    out[:, i, i] = 1.0
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    # the -[r]_x block
    out[:, 0, 4], out[:, 0, 5] = z, -y
    out[:, 1, 3], out[:, 1, 5] = -z, x
    out[:, 2, 3], out[:, 2, 4] = y, -x
    return out


def clearance_entries(model: Model, states: np.ndarray | None = None):
    """The clearance relative DOFs of all joints, in joint order then DOF order.

    Parameters
    ----------
    model : Model
    states : ndarray of str, shape (n_joints, 6), optional
        From :func:`joint_states`.

    Returns
    -------
    joint : ndarray of int, shape (k,)
        Index into ``model.joints``.
    rel_dof : ndarray of int, shape (k,)
        Relative DOF 0..5.
    eps : ndarray, shape (k,)
        Half clearance, m or rad.
    k0 : ndarray, shape (k,)
        Floating stiffness, N/m or N m/rad.
    k_user : ndarray, shape (k,)
        The user's contact stiffness, NaN where none was given (rigid).

    Examples
    --------
    >>> from jointnet.model import Model
    >>> empty = Model(np.zeros((0, 3)), np.zeros(0), np.zeros((0, 2)), np.zeros(0), (), {})
    >>> clearance_entries(empty)[0].size
    0
    """
    states = joint_states(model) if states is None else states
    joint, rel = np.nonzero(states == "clearance")
    eps = np.empty(joint.size)
    k0 = np.empty(joint.size)
    k_user = np.empty(joint.size)
    for c, (j, k) in enumerate(zip(joint, rel, strict=True)):
        jt = model.joint_types[model.joints[j].type]
        eps[c] = np.asarray(jt.clearance, float)[k]
        k0[c] = np.asarray(jt.k0, float)[k]
        k_user[c] = np.nan if jt.contact_stiffness is None else float(jt.contact_stiffness)
        if eps[c] < 0 or k0[c] < 0 or not (np.isnan(k_user[c]) or k_user[c] > k0[c]):
            raise InputError(
                "clearance needs eps >= 0, k0 >= 0 and contact_stiffness > k0",
                file=_file(model),
                item=f"joint_types.{jt.name}",
            )
    return joint.astype(int), rel.astype(int), eps, k0, k_user


def default_contact_stiffness(diag, k_user, penalty=RIGID_PENALTY):
    """Contact stiffness of clearance DOFs: the user's value, or a rigid penalty.

    .. math::

        k_{contact} = P \\, K^{struct}_{cc}

    with ``P = RIGID_PENALTY`` and ``K^struct_cc`` the structural stiffness on the
    relative DOF (module notes: the eigenvalue error is at most ``1/P``).

    Parameters
    ----------
    diag : ndarray, shape (k,)
        Structural stiffness diagonal on each clearance DOF, N/m or N m/rad (the
        caller replaces zeros, where nothing is attached, by a typical diagonal).
    k_user : ndarray, shape (k,)
        User values, NaN for "rigid".
    penalty : float

    Returns
    -------
    ndarray, shape (k,)

    Examples
    --------
    >>> default_contact_stiffness(np.array([2.0]), np.array([np.nan]))
    array([2.e+08])
    """
    return np.where(np.isnan(k_user), penalty * np.asarray(diag, float), k_user)
