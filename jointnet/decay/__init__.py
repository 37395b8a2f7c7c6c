"""Cycle-by-cycle free-decay prediction (the paper's Sec. II.E).

- :mod:`~jointnet.decay.single`: one joint, the paper's own setting.
- a whole structure, one mode at a time, in three stages
  (:mod:`~jointnet.decay.structure` re-exports their names):
  :mod:`~jointnet.decay.from_model` (a model's joint modes to the mode's input, and
  ``predict_decay``), :mod:`~jointnet.decay.inputs` (the per-joint and per-mode data)
  and :mod:`~jointnet.decay.cycle_stepper` (``step_decay`` and its ``Decay``), on the
  force law of :mod:`~jointnet.decay.force_law`.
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
