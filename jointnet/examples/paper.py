"""Deprecated: the paper's experiments are :mod:`jointnet.paper`, the curves and their
comparison :mod:`jointnet.validation`.

Every name of jointnet 0.1 still imports from here for one release (this module warns,
:class:`~jointnet.errors.JointnetDeprecationWarning`); ``example_config`` is
:func:`jointnet.paper.configuration` (which also takes the old names ``config2``,
``config1-constricted``, ``config1-small-clearance``, with a warning).
"""

from __future__ import annotations

import warnings

from jointnet.errors import JointnetDeprecationWarning
from jointnet.paper import (
    BETA1L,
    CantileverMode,
    Config1,
    Config2,
    RectBeam,
    SingleJointCase,
    calibrated_amplitude_law,
    calibrated_impact,
    cantilever_mode,
    case_from_config,
    config1_case,
    config2_case,
    predict_case,
    prediction_curves,
    reference_curves,
    reference_damping_ratio,
)
from jointnet.paper import configuration as example_config
from jointnet.paper.configurations import OLD_NAMES
from jointnet.validation import Comparison, DecayCurves, compare_curves

warnings.warn(
    "jointnet.examples.paper is deprecated and will be removed in the next release; "
    "use jointnet.paper (configurations, cases, references) and jointnet.validation "
    "(DecayCurves, compare_curves)",
    JointnetDeprecationWarning,
    stacklevel=2,
)

#: The old names of the configurations (deprecated: :data:`jointnet.paper.CONFIGURATION_NAMES`).
EXAMPLE_NAMES: tuple[str, ...] = tuple(OLD_NAMES)

__all__ = [
    "BETA1L",
    "EXAMPLE_NAMES",
    "RectBeam",
    "CantileverMode",
    "cantilever_mode",
    "Config1",
    "Config2",
    "SingleJointCase",
    "config1_case",
    "config2_case",
    "case_from_config",
    "example_config",
    "calibrated_impact",
    "calibrated_amplitude_law",
    "predict_case",
    "DecayCurves",
    "prediction_curves",
    "reference_curves",
    "Comparison",
    "compare_curves",
    "reference_damping_ratio",
]
