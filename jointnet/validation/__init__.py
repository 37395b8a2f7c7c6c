"""Validation metrics: how far a prediction is from its time-domain reference.

- :mod:`~jointnet.validation.structure`: a structure's decay prediction against its FE
  time simulation (``jointnet compare``): times to 50 % and 10 %, frequency per cycle,
  each joint's last contact; :data:`TARGETS`.
- :mod:`~jointnet.validation.frequency`: the predicted frequency against the
  reference's at equal peak (:func:`freq_at_equal_peak`).
- :mod:`~jointnet.validation.curves`: decays as curves (:class:`DecayCurves`) and their
  envelope and frequency errors (:func:`compare_curves`).
- :mod:`~jointnet.validation.single`: a single-joint run (prediction, reference,
  comparison) and its outputs (``jointnet decay-single``, the example scripts).
"""

from jointnet.validation.curves import Comparison, DecayCurves, compare_curves, leading_run
from jointnet.validation.frequency import WINDOW_CYCLES, EqualPeakFrequency, freq_at_equal_peak
from jointnet.validation.single import (
    SingleJointRun,
    columns,
    csv_text,
    json_safe,
    run_case,
    summary,
    write_run,
)
from jointnet.validation.structure import (
    PRED_REPEATS,
    TARGETS,
    compare_metrics,
    time_prediction,
    time_to_fraction,
)

__all__ = [
    "Comparison",
    "DecayCurves",
    "compare_curves",
    "leading_run",
    "WINDOW_CYCLES",
    "EqualPeakFrequency",
    "freq_at_equal_peak",
    "SingleJointRun",
    "columns",
    "csv_text",
    "json_safe",
    "run_case",
    "summary",
    "write_run",
    "PRED_REPEATS",
    "TARGETS",
    "compare_metrics",
    "time_prediction",
    "time_to_fraction",
]
