"""The model: immutable data handed from input to every later stage.

A :class:`Model` is what :func:`jointnet.load` returns: the mesh (nodes and beam
elements) with sections, materials, supports, point masses, joints and analysis
settings, all in SI units. Arrays are read-only; change a model with
:func:`dataclasses.replace`.

Conventions
-----------
- Node *indices* (0-based, contiguous) are used everywhere inside; ``node_ids`` maps an
  index back to the id the mesh file used, for messages and reports.
- DOF names per node, in this order: ``ux uy uz rx ry rz`` (m, m, m, rad, rad, rad).
- A joint's six relative DOFs are in the joint frame (``axes`` rows are the frame's
  unit vectors e1, e2, e3 in global coordinates); relative DOF k of a joint is
  ``u_b - u_a`` projected on the frame: translations k = 0..2, rotations k = 3..5.
- A joint DOF state is one of ``"rigid"`` (locked), ``"free"`` (no stiffness) or
  ``"clearance"`` (locked while in contact, stiffness ``k0`` while floating).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from jointnet._deprecated import RenamedWarning

__all__ = [
    "DOF_NAMES",
    "Material",
    "Section",
    "Support",
    "PointMass",
    "JointType",
    "Joint",
    "Reference",
    "Analysis",
    "Model",
    "frozen_array",
    "read_only",
    "IMPACT_LAWS",
    "JOINT_DOF_NAMES",
]

DOF_NAMES: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")
#: Names of a joint's relative DOFs in its own frame (e1, e2, e3; e3 = axis).
JOINT_DOF_NAMES: tuple[str, ...] = ("u1", "u2", "u3", "r1", "r2", "r3")
#: Values of ``analysis.impact_law`` (docs/theory.md §4b): ``auto`` (the default) measures
#: every impacting joint's drop on its own sides, bridges and joints in loops alike;
#: ``structure`` is the same (its name before the loops were measured too); ``paper`` is
#: Eq. (28) with the share mapping everywhere.
IMPACT_LAWS: tuple[str, ...] = ("auto", "structure", "paper")
JointDofState = Literal["rigid", "free", "clearance"]


def frozen_array(a: Any, dtype: Any = float) -> np.ndarray:
    """Return a read-only copy of ``a`` as an array of ``dtype``."""
    arr = np.array(a, dtype=dtype)
    arr.setflags(write=False)
    return arr


def read_only(a: Any) -> np.ndarray:
    """Return ``a`` as a C-contiguous read-only array, copying only if it is not one.

    For results a stage has just computed and owns (no copy of large arrays); use
    :func:`frozen_array` for data that came from a caller.
    """
    arr = np.ascontiguousarray(a)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class Material:
    """An isotropic material.

    Attributes
    ----------
    name : str
    E : float
        Young's modulus, Pa.
    G : float
        Shear modulus, Pa.
    rho : float
        Density, kg/m^3.
    """

    name: str
    E: float
    G: float
    rho: float


@dataclass(frozen=True)
class Section:
    """A beam cross-section applied to the line cells tagged ``name``.

    Attributes
    ----------
    name : str
        The tag of the line cells it applies to.
    material : str
        Key of the material in ``Model.materials``.
    shape : str
        ``"tube"``, ``"rectangle"``, ``"circle"`` or ``"general"``.
    A : float
        Area, m^2.
    Iy, Iz : float
        Second moments of area about the local y and z axes, m^4.
    J : float
        Torsion constant, m^4.
    shear_area_y, shear_area_z : float or None
        Shear areas, m^2, for the Timoshenko option (None: Euler-Bernoulli).
    orientation : ndarray of shape (3,) or None
        Reference vector that fixes the local y axis (None: automatic choice).
    """

    name: str
    material: str
    shape: str
    A: float
    Iy: float
    Iz: float
    J: float
    shear_area_y: float | None = None
    shear_area_z: float | None = None
    orientation: np.ndarray | None = None


@dataclass(frozen=True)
class Support:
    """Fixed DOFs at a set of nodes.

    Attributes
    ----------
    name : str
    nodes : ndarray of int, shape (k,)
        Node indices.
    fixed : tuple of 6 bool
        Which of ``ux uy uz rx ry rz`` are fixed.
    """

    name: str
    nodes: np.ndarray
    fixed: tuple[bool, bool, bool, bool, bool, bool]


@dataclass(frozen=True)
class PointMass:
    """A lumped mass at each of a set of nodes.

    Attributes
    ----------
    name : str
    nodes : ndarray of int, shape (k,)
    mass : float
        kg, at each node.
    inertia : ndarray of shape (3,)
        Rotary inertia about the global x, y, z axes, kg m^2.
    """

    name: str
    nodes: np.ndarray
    mass: float
    inertia: np.ndarray


@dataclass(frozen=True)
class JointType:
    """A kind of joint and its parameters, shared by all joints tagged ``name``.

    Attributes
    ----------
    name : str
        The tag.
    kind : str
        ``rigid | hinge | clearance | constricted | small_clearance``.
    axis : ndarray of shape (3,)
        Pin axis / joint-frame e3 hint, global coordinates (unit vector).
    dof_states : tuple of 6 str
        State of each relative DOF in the joint frame (see module notes).
    clearance : ndarray of shape (6,)
        Half clearance of each ``"clearance"`` DOF: m for translations (a pin in its
        hole, eps = (hole - pin) / 2), rad for rotations (the rotating-free angle
        theta0); 0 elsewhere.
    k0 : ndarray of shape (6,)
        Stiffness of each clearance DOF while floating (N/m or N m/rad), often 0.
    contact_stiffness : float or None
        Stiffness of a clearance DOF in contact (N/m or N m/rad); None: rigid.
    params : dict
        The paper's joint parameters in SI: ``mu`` (-), ``b``, ``h``, ``l`` (m),
        ``E`` (Pa), ``n`` (constricting stress, Pa), ``e`` (restitution, -),
        ``d`` (m, Eq. 37), ``k_alpha`` (N/m), ``k_beta`` (N/m/Pa^3), ...
    """

    name: str
    kind: str
    axis: np.ndarray
    dof_states: tuple[str, str, str, str, str, str]
    clearance: np.ndarray
    k0: np.ndarray
    contact_stiffness: float | None = None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Joint:
    """One joint: two nodes (possibly coincident) connected through a joint type.

    Attributes
    ----------
    name : str
        Unique label, e.g. ``"hinge:12"``.
    type : str
        Key of the joint type in ``Model.joint_types``.
    node_a, node_b : int
        Node indices; relative DOFs are ``u_b - u_a``.
    axes : ndarray of shape (3, 3)
        Rows e1, e2, e3 of the joint frame, global coordinates.
    """

    name: str
    type: str
    node_a: int
    node_b: int
    axes: np.ndarray


@dataclass(frozen=True)
class Reference:
    """The reference displacement that mode shapes are normalised to.

    Attributes
    ----------
    node : int
        Node index.
    dof : int
        0..5, index into ``DOF_NAMES``.
    """

    node: int
    dof: int


@dataclass(frozen=True)
class Analysis:
    """Analysis settings.

    Attributes
    ----------
    modes : int
        Number of modes to solve.
    reference : Reference or None
    decay_modes : tuple of int
        1-based mode numbers whose decay is predicted.
    amplitude : float or None
        Initial peak of the reference displacement, m (or rad for a rotation DOF).
    cycles : int
        Maximum number of cycles stepped.
    amplitude_floor : float or None
        Stop when the peak falls below this, same unit as ``amplitude``.
    gravity : ndarray of shape (3,) or None
        Gravity acceleration vector, m/s^2 (None: zero gravity).
    delta_sl : float
        Logarithmic decrement of structural damping, -.
    impact_calibration : str or None
        Path of a calibration file written by ``jointnet calibrate-impact`` (used by
        ``impact_law = "paper"``).
    impact_law : str
        ``"auto"`` (default): every impacting joint's drop per cycle measured on its own
        sides by short exact simulations (:mod:`jointnet.impact`), bridges and joints in
        loops alike; ``"structure"``: the same (its earlier name); ``"paper"``: Eq. (28)
        with the paper's (or the calibration file's) constants.
    lumped_mass : bool
    shear_deformation : bool

    The defaults here are the model file's (``[analysis]`` keys left out,
    :mod:`jointnet.io.model_file`): the one place they are set.
    """

    modes: int = 6
    reference: Reference | None = None
    decay_modes: tuple[int, ...] = (1,)
    amplitude: float | None = None
    cycles: int = 1000
    amplitude_floor: float | None = None
    gravity: np.ndarray | None = None
    delta_sl: float = 0.0
    impact_calibration: str | None = None
    impact_law: str = "auto"
    lumped_mass: bool = False
    shear_deformation: bool = False

    @property
    def extra(self) -> dict[str, Any]:
        """Deprecated, always empty: ``[analysis.extra]`` was read by nothing."""
        warnings.warn(
            "Analysis.extra is deprecated and always empty (nothing read it); it will be "
            "removed in the next release",
            RenamedWarning,
            stacklevel=2,
        )
        return {}


@dataclass(frozen=True)
class Model:
    """A whole structural model in SI units.

    Attributes
    ----------
    source : Path or None
        The model file it was read from (for messages).
    nodes : ndarray of float, shape (n_nodes, 3)
        Coordinates, m.
    node_ids : ndarray of int, shape (n_nodes,)
        Ids of the nodes in the mesh file.
    elements : ndarray of int, shape (n_elem, 2)
        Beam elements as node-index pairs.
    element_section : ndarray of int, shape (n_elem,)
        Index into ``sections`` of each element.
    sections : tuple of Section
    materials : dict of str to Material
    supports : tuple of Support
    masses : tuple of PointMass
    joint_types : dict of str to JointType
    joints : tuple of Joint
    analysis : Analysis
    node_tags : dict of str to ndarray of int
        Node sets by tag (physical groups, node sets), node indices.
    element_ids : ndarray of int, shape (n_elem,), or None
        Number of each element's line cell in the mesh file (1-based among the file's
        line cells; both halves of a split ``line3`` share it), for messages.
    title : str
        The model file's ``title``.
    length_unit : str
        The model file's ``[mesh] length_unit`` (``"m"`` or ``"mm"``): the unit in
        which the command line reads lengths (``--amplitude``). Everything in the model
        is SI regardless.
    """

    nodes: np.ndarray
    node_ids: np.ndarray
    elements: np.ndarray
    element_section: np.ndarray
    sections: tuple[Section, ...]
    materials: dict[str, Material]
    supports: tuple[Support, ...] = ()
    masses: tuple[PointMass, ...] = ()
    joint_types: dict[str, JointType] = field(default_factory=dict)
    joints: tuple[Joint, ...] = ()
    analysis: Analysis = field(default_factory=Analysis)
    node_tags: dict[str, np.ndarray] = field(default_factory=dict)
    source: Path | None = None
    element_ids: np.ndarray | None = None
    title: str = ""
    length_unit: str = "m"

    @property
    def n_nodes(self) -> int:
        return int(self.nodes.shape[0])

    @property
    def n_dof(self) -> int:
        return 6 * self.n_nodes
