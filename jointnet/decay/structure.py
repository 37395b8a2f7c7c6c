r"""Cycle-by-cycle free decay of one structural mode with many joints (docs/theory.md §R2.4-6).

The paper's Sec. II.E generalised from one joint to a whole structure, in three stages,
one module each (this module re-exports their names, public and private, so that
``jointnet.decay.structure`` keeps every name it had):

1. :mod:`jointnet.decay.from_model`: a model and one mode's joint modes to the mode's
   decay input, one helper per loss mechanism (:func:`decay_input`), and the whole
   path :func:`predict_decay`;
2. :mod:`jointnet.decay.inputs`: the per-joint and per-mode data
   (:class:`JointDecayInput`, :class:`ModeDecayInput`, :func:`impact_share`,
   :func:`impact_gradient_ref`) and the vectorised loss groups the stepper reads;
3. :mod:`jointnet.decay.cycle_stepper`: the cycle stepper (:func:`step_decay`) and its
   result (:class:`Decay`); its docstring gives every reading of the paper (Eqs. 23/25,
   28, 32, 35, 37) that the stepping relies on.

Examples
--------
>>> from jointnet.decay import cycle_stepper, from_model, inputs, structure
>>> structure.step_decay is cycle_stepper.step_decay
True
>>> structure.decay_input is from_model.decay_input
True
>>> structure._DropTables is inputs._DropTables
True
"""

from __future__ import annotations

from jointnet.decay.cycle_stepper import (  # noqa: F401  (re-exported)
    _MAX_CYCLES,
    _NEWTON_MAX,
    MECHANISMS,
    Decay,
    _assemble,
    _Law,
    _next_peak,
    _readonly,
    _slice,
    step_decay,
)
from jointnet.decay.from_model import (  # noqa: F401  (re-exported)
    _constricted_m0_p,
    _contact_psi,
    _friction_input,
    _param,
    _side_mass,
    decay_input,
    predict_decay,
)
from jointnet.decay.inputs import (  # noqa: F401  (re-exported)
    _SCALAR_MAX,
    Friction,
    JointDecayInput,
    ModeDecayInput,
    _constricted_loss,
    _constricted_loss_scalar,
    _constricted_terms,
    _ConstrictedGroup,
    _DropTables,
    _small_clearance_c2,
    _SmallClearanceGroup,
    impact_gradient_ref,
    impact_share,
)
from jointnet.model import IMPACT_LAWS  # noqa: F401  (re-exported, as before)

#: The friction helper's name before the split (now ``from_model._friction_input``).
_friction = _friction_input

__all__ = [
    "JointDecayInput",
    "ModeDecayInput",
    "Decay",
    "step_decay",
    "decay_input",
    "predict_decay",
    "MECHANISMS",
    "impact_share",
    "impact_gradient_ref",
]
