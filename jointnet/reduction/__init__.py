"""Per-joint contact / noncontact modes by modal reduction (docs/theory.md §R2, items 1-4).

>>> from jointnet.reduction import joint_modes, nested_states
"""

from jointnet.reduction.joint_modes import (
    ExactJointModes,
    JointModes,
    ReducedJointModes,
    joint_modes,
)
from jointnet.reduction.nested import NestedStates, nested_states

__all__ = [
    "JointModes",
    "ReducedJointModes",
    "ExactJointModes",
    "joint_modes",
    "NestedStates",
    "nested_states",
]
