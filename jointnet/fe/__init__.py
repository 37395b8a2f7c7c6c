"""The 3D frame finite-element model: element matrices, DOF map, sparse assembly.

Full DOF ordering: node i has DOFs ``6i..6i+5 = ux uy uz rx ry rz`` (global, m and rad).
A joint's relative DOFs are ``u_b - u_a`` (with a rigid link between non-coincident
nodes) in the joint frame, translations 0..2 and rotations 3..5. Rigid relative DOFs are
eliminated exactly, free ones are independent DOFs without stiffness, clearance ones are
independent DOFs with a spring (``k_contact`` in contact, ``k0`` floating).

>>> from jointnet.fe import assemble, with_contact, element_end_forces, joint_forces
"""

from jointnet.fe.assembly import (
    ClearanceSet,
    FESystem,
    assemble,
    rigid_body_q,
    with_contact,
)
from jointnet.fe.forces import element_end_forces, joint_forces
from jointnet.fe.joints import RIGID_PENALTY

__all__ = [
    "ClearanceSet",
    "FESystem",
    "RIGID_PENALTY",
    "assemble",
    "with_contact",
    "element_end_forces",
    "joint_forces",
    "rigid_body_q",
]
