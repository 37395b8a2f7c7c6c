"""Cycle-by-cycle free-decay prediction (the paper's Sec. II.E).

- :mod:`~jointnet.decay.single`: one joint, the paper's own setting.
"""

from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SingleJointDecay,
    SmallClearanceFriction,
    decay_time,
    predict_single_joint,
)

__all__ = [
    "ConstrictedFriction",
    "GravityFriction",
    "Impact",
    "SingleJointDecay",
    "SmallClearanceFriction",
    "decay_time",
    "predict_single_joint",
]
