"""The paper's experiments (Yoshida, Sec. III, Figs. 12-16): one definition, used everywhere.

- :mod:`~jointnet.paper.configurations`: configurations 1 and 2 as frozen dataclasses
  (:class:`Config1`, :class:`Config2`), their names (:data:`CONFIGURATION_NAMES`, the
  same on every command) and :func:`configuration`;
- :mod:`~jointnet.paper.beams`: the beams and their first clamped-free mode (the modal
  inputs);
- :mod:`~jointnet.paper.cases`: the single-joint inputs of
  :func:`jointnet.decay.predict_single_joint` and their references
  (:class:`SingleJointCase`, :func:`config1_case`, :func:`config2_case`);
- :mod:`~jointnet.paper.impact_data`: the shipped calibration of Eq. (28);
- :mod:`~jointnet.paper.references`: the time-domain references as curves;
- :mod:`~jointnet.paper.models`: the FE models (mesh + model file) of the same
  configurations (:func:`fe_model`, :func:`load_fe_model`).

The comparison of curves is :mod:`jointnet.validation`.
"""

from jointnet.paper.beams import (
    BETA1L,
    E_ALUMINIUM,
    G_STANDARD,
    NU_ALUMINIUM,
    RHO_ALUMINIUM,
    CantileverMode,
    RectBeam,
    cantilever_frequency,
    cantilever_mode,
)
from jointnet.paper.cases import (
    SingleJointCase,
    case_from_config,
    config1_case,
    config2_case,
    predict_case,
    reference_damping_ratio,
)
from jointnet.paper.configurations import (
    CONFIGURATION_NAMES,
    Config1,
    Config2,
    canonical_name,
    configuration,
)
from jointnet.paper.impact_data import calibrated_amplitude_law, calibrated_impact
from jointnet.paper.models import fe_model, load_fe_model, peak_floor, write_fe_model
from jointnet.paper.references import prediction_curves, reference_curves

__all__ = [
    "BETA1L",
    "E_ALUMINIUM",
    "G_STANDARD",
    "NU_ALUMINIUM",
    "RHO_ALUMINIUM",
    "CantileverMode",
    "RectBeam",
    "cantilever_frequency",
    "cantilever_mode",
    "SingleJointCase",
    "case_from_config",
    "config1_case",
    "config2_case",
    "predict_case",
    "reference_damping_ratio",
    "CONFIGURATION_NAMES",
    "Config1",
    "Config2",
    "canonical_name",
    "configuration",
    "calibrated_amplitude_law",
    "calibrated_impact",
    "fe_model",
    "load_fe_model",
    "peak_floor",
    "write_fe_model",
    "prediction_curves",
    "reference_curves",
]
