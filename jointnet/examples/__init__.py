"""Worked examples: the paper's experiments as data, and the inputs they imply.

- :mod:`~jointnet.examples.paper`: configurations 1 and 2 of the paper's Sec. III
  (Figs. 12-16) as frozen dataclasses, pure functions that turn them into the inputs of
  :func:`jointnet.decay.predict_single_joint`, and the matching time-domain references.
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
