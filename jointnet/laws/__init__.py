"""The paper's closed-form joint laws: pure, vectorised, SI.

- :mod:`~jointnet.laws.transition`: frequency transition, Eqs. (1)-(3).
- :mod:`~jointnet.laws.friction`: friction loss, Eqs. (16)-(25) and gravity, Eq. (37).
- :mod:`~jointnet.laws.impact`: decrement gradient and impact loss, Eqs. (28)-(32).
- :mod:`~jointnet.laws.energy`: internal energy, loss factor and decrement,
  Eqs. (30), (33)-(36), and the structural loss factor of Sec. III.

See ``docs/theory.md`` for the equations, their readings and assumptions.
"""

from jointnet.laws.energy import (
    LogDecrement,
    internal_energy,
    log_decrement,
    loss_factor,
    next_amplitude,
    structural_loss_factor,
)
from jointnet.laws.friction import (
    contact_forces,
    contact_forces_tip_load,
    effective_length,
    friction_loss_constricted,
    friction_loss_constricted_from_load,
    friction_loss_small_clearance,
    friction_loss_small_clearance_from_load,
    full_slip_moment,
    gravity_friction_loss,
    joint_deflection,
    printed_reaction,
)
from jointnet.laws.impact import (
    PAPER_IMPACT,
    ImpactCalibration,
    decrement_gradient,
    impact_loss,
    load_impact_calibration,
    restitution_factor,
    save_impact_calibration,
)
from jointnet.laws.transition import bilinear_period, transition_frequency

__all__ = [
    "LogDecrement",
    "internal_energy",
    "log_decrement",
    "loss_factor",
    "next_amplitude",
    "structural_loss_factor",
    "contact_forces",
    "contact_forces_tip_load",
    "effective_length",
    "friction_loss_constricted",
    "friction_loss_constricted_from_load",
    "full_slip_moment",
    "friction_loss_small_clearance",
    "friction_loss_small_clearance_from_load",
    "gravity_friction_loss",
    "joint_deflection",
    "printed_reaction",
    "PAPER_IMPACT",
    "ImpactCalibration",
    "decrement_gradient",
    "impact_loss",
    "load_impact_calibration",
    "restitution_factor",
    "save_impact_calibration",
    "bilinear_period",
    "transition_frequency",
]
