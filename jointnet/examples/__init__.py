"""Deprecated: the paper's experiments are :mod:`jointnet.paper` (and the comparison of
curves :mod:`jointnet.validation`); "examples" are the runnable scripts under the
repository's ``examples/``. Kept for one release; importing it warns.
"""

from jointnet.examples.paper import (
    EXAMPLE_NAMES,
    CantileverMode,
    Comparison,
    Config1,
    Config2,
    DecayCurves,
    RectBeam,
    SingleJointCase,
    cantilever_mode,
    case_from_config,
    compare_curves,
    config1_case,
    config2_case,
    example_config,
    predict_case,
    prediction_curves,
    reference_curves,
)

__all__ = [
    "EXAMPLE_NAMES",
    "CantileverMode",
    "Comparison",
    "Config1",
    "Config2",
    "DecayCurves",
    "RectBeam",
    "SingleJointCase",
    "cantilever_mode",
    "case_from_config",
    "compare_curves",
    "config1_case",
    "config2_case",
    "example_config",
    "predict_case",
    "prediction_curves",
    "reference_curves",
]
