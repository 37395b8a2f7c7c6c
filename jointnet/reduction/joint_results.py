"""What :func:`jointnet.reduction.joint_modes` returns: :class:`JointModes` and its two kinds.

:class:`ReducedJointModes` (Rayleigh-Ritz on the basis ``[Phi, Psi_S]``, the default)
holds the basis and each released shape's Ritz coordinates; :class:`ExactJointModes`
(full re-solves, for verification) holds the released shapes in reduced DOFs. Both
give the same fields and :meth:`JointModes.shape`.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Any

import numpy as np

from jointnet.errors import InputError
from jointnet.model import Reference
from jointnet.reduction.basis import ReducedBasis

__all__ = ["JointModes", "ReducedJointModes", "ExactJointModes"]


@dataclass(frozen=True)
class JointModes(abc.ABC):
    """Contact mode and per-joint noncontact modes, per unit reference amplitude.

    What both solvers give: :class:`ReducedJointModes` (Rayleigh-Ritz, the default)
    and :class:`ExactJointModes` (full re-solves) add how the released shapes are held.
    Arrays indexed ``[p]`` run over the joints that have clearance entries, in model
    order (``joints[p]`` is the index into ``model.joints``). Rigid or hinge joints
    without a clearance DOF never switch: they are listed in ``not_switching``.

    Attributes
    ----------
    mode : int
        1-based number of the contact mode among the elastic contact modes.
    joints : ndarray of int, shape (J,)
    names : tuple of str, length J
    not_switching : ndarray of int
        Joints without clearance entries.
    entries : tuple of ndarray of int, length J
        Clearance entries (columns of ``system.clearance.B``) of each joint.
    f_contact : float
        Hz.
    m_star_contact, k_star_contact : float
        Modal mass (kg, or kg m^2 for a rotation reference) and stiffness (N/m or
        N m/rad) in the reference coordinate.
    shape_contact : ndarray, shape (n,)
        Contact mode in reduced DOFs, reference DOF = 1 (or unit modal mass, see
        ``normalisation_contact``).
    normalisation_contact : str
        ``"reference"`` or ``"mass"``.
    f_noncontact : ndarray, shape (J,)
        Hz; 0 when the tracked mode is a mechanism (``floating``).
    m_star, k_star : ndarray, shape (J,)
        Modal mass and stiffness of each noncontact mode in the reference coordinate.
    mac : ndarray, shape (J,)
        MAC of each noncontact shape against the contact shape.
    mechanism : ndarray of bool, shape (J,)
        Releasing the joint adds a zero-frequency mode.
    floating : ndarray of bool, shape (J,)
        The tracked mode is that zero-frequency mode (the paper's f0 = 0).
    normalisation : tuple of str, length J
    delta : ndarray, shape (J, 6)
        Relative displacement across the joint in its frame (m or rad) per unit
        reference amplitude in its own noncontact shape; NaN on non-clearance DOFs.
    eps : ndarray, shape (J, 6)
        Half clearances, NaN on non-clearance DOFs.
    eps_ref : ndarray, shape (J,)
        Reference amplitude at which the joint reaches contact, m (or rad), read in
        the released mode that carries the contact mode's reference motion
        (:func:`joint_modes` Notes): ``inf`` when the joint does not open in it, NaN
        only without a reference DOF that moves in the contact mode.
    f_switch : ndarray, shape (J,)
        Frequency (Hz) of that released mode (``f_noncontact`` when it is the
        followed one; 0 for a mechanism).
    joint_force : ndarray, shape (J, 6)
        Force (N) and moment (N m) across the joint in its frame in the contact mode
        per unit reference amplitude, inertia included (:func:`jointnet.fe.joint_forces`).
    M0, P : ndarray, shape (J,)
        The paper's joint moment (N m) and shear force (N) per unit reference
        amplitude (Eqs. 16-25): see :func:`joint_modes` Notes.
    m_side, f_side : ndarray, shape (J, 2)
        Mass (kg) and noncontact frequency (Hz) of the side of node a and of node b
        (Notes); ``inf`` and NaN for a side that cannot move (a support).
    m_a, m_b, f_a, f_b : ndarray, shape (J,)
        The same ordered for Eq. (28): ``m_a <= m_b``.
    system : FESystem
    reference : Reference or None
    """

    mode: int
    joints: np.ndarray
    names: tuple[str, ...]
    not_switching: np.ndarray
    entries: tuple[np.ndarray, ...]
    f_contact: float
    m_star_contact: float
    k_star_contact: float
    shape_contact: np.ndarray
    normalisation_contact: str
    f_noncontact: np.ndarray
    m_star: np.ndarray
    k_star: np.ndarray
    mac: np.ndarray
    mechanism: np.ndarray
    floating: np.ndarray
    normalisation: tuple[str, ...]
    delta: np.ndarray
    eps: np.ndarray
    eps_ref: np.ndarray
    f_switch: np.ndarray
    joint_force: np.ndarray
    M0: np.ndarray
    P: np.ndarray
    m_side: np.ndarray
    f_side: np.ndarray
    m_a: np.ndarray
    m_b: np.ndarray
    f_a: np.ndarray
    f_b: np.ndarray
    system: Any
    reference: Reference | None

    @property
    @abc.abstractmethod
    def exact(self) -> bool:
        """Whether the released states were solved by full re-solves."""

    @abc.abstractmethod
    def shape(self, p: int) -> np.ndarray:
        """Noncontact shape of joint position ``p`` in reduced DOFs, shape (n,)."""

    def index(self, joint: int | str) -> int:
        """Position ``p`` of a joint given by name or model index."""
        key = self.names.index(joint) if isinstance(joint, str) else None
        if key is None:
            hits = np.flatnonzero(self.joints == int(joint))
            if not hits.size:
                raise InputError(f"joint {joint} has no clearance entry", item="joint")
            key = int(hits[0])
        return key

    def nodal_shape(self, p: int) -> np.ndarray:
        """Noncontact shape on all nodes, shape (n_nodes, 6): m and rad per unit reference."""
        return self.system.expand(self.shape(p))


@dataclass(frozen=True)
class ReducedJointModes(JointModes):
    """:class:`JointModes` solved on the Ritz basis ``[Phi, Psi_S]`` (the default).

    Attributes
    ----------
    contact_coef : ndarray, shape (m,)
        The contact mode as a combination of the basis' contact modes ``Phi`` (one 1
        unless it lies in a cluster of repeated modes).
    coords : tuple of ndarray, length J
        Noncontact shapes in the coordinates of ``[Phi, Psi_S]`` of each joint's ``S``.
    basis : ReducedBasis
    """

    contact_coef: np.ndarray
    coords: tuple[np.ndarray, ...]
    basis: ReducedBasis

    @property
    def exact(self) -> bool:
        """False: Rayleigh-Ritz."""
        return False

    def shape(self, p: int) -> np.ndarray:
        """Noncontact shape of joint position ``p`` in reduced DOFs, shape (n,)."""
        y, b = self.coords[p], self.basis
        return b.Phi @ y[: b.m] + b.Psi[:, b.columns(self.entries[p])] @ y[b.m :]


@dataclass(frozen=True)
class ExactJointModes(JointModes):
    """:class:`JointModes` from full re-solves of every released state (verification).

    Attributes
    ----------
    shapes : ndarray, shape (n, J)
        Noncontact shapes in reduced DOFs.
    """

    shapes: np.ndarray

    @property
    def exact(self) -> bool:
        """True: full re-solves."""
        return True

    def shape(self, p: int) -> np.ndarray:
        """Noncontact shape of joint position ``p`` in reduced DOFs, shape (n,)."""
        return self.shapes[:, p]

