"""Calibration of the decrement-gradient law, Eq. (28), against the two-cantilever model.

The paper's constants ``kappa = 1.5, alpha = 0.35, beta = 1.3`` were fitted to the
author's own time simulations (Fig. 11); they depend on the contact model
(docs/theory.md §R1). This module reproduces Fig. 11 with jointnet's event-driven
two-cantilever reference (:mod:`jointnet.sim.two_cantilever`): it sweeps the mass
ratio, the frequency difference, the clearance and the restitution, measures the
decrement gradient ``C`` of each simulated free decay, and fits the law's constants by
least squares on ``log C``.

Measurement of ``C`` (see ``docs/calibration.md``): both tips are released from rest at
``x0`` (default 20 mm); the positive peaks of the mass-centre displacement
``(m1 x1 + m2 x2) / (m1 + m2)`` are found with parabolic refinement; a straight line
(Eq. 27) is fitted to the peaks down to ``stop_fraction * x0`` (default 0.4, the
top 60 % of the decay, where the envelope is linear); ``C`` is minus its slope.

The work is split by job: :mod:`~jointnet.calibration.measure` (simulations and what is
measured on them), :mod:`~jointnet.calibration.fit` (the fits of Eq. 28 and of the
amplitude law), :mod:`~jointnet.calibration.plots` (figures). Every public name is
importable from ``jointnet.calibration`` as before.
"""

from jointnet.calibration.fit import (
    TABLE_PHI,
    TABLE_RATIO,
    TABLE_S,
    AmplitudeFit,
    CalibrationResult,
    calibrate,
    calibrate_amplitude_law,
    fit_amplitude_law,
    fit_impact_law,
    tabulate_amplitude_law,
)
from jointnet.calibration.measure import (
    BASELINE,
    SWEEP_NAMES,
    CycleDecrements,
    DecrementMeasurement,
    SweepPoint,
    default_sweeps,
    measure_cycle_decrements,
    measure_decrement_gradient,
    run_sweeps,
)
from jointnet.calibration.plots import (
    amplitude_table_figure,
    calibration_sweep_figure,
    calibration_sweep_figures,
    plot_amplitude_table,
    plot_sweeps,
)

__all__ = [
    "BASELINE",
    "DecrementMeasurement",
    "SweepPoint",
    "CalibrationResult",
    "SWEEP_NAMES",
    "measure_decrement_gradient",
    "default_sweeps",
    "run_sweeps",
    "fit_impact_law",
    "calibrate",
    "plot_sweeps",
    "calibration_sweep_figure",
    "calibration_sweep_figures",
    "CycleDecrements",
    "measure_cycle_decrements",
    "AmplitudeFit",
    "fit_amplitude_law",
    "calibrate_amplitude_law",
    "TABLE_PHI",
    "TABLE_RATIO",
    "TABLE_S",
    "tabulate_amplitude_law",
    "plot_amplitude_table",
    "amplitude_table_figure",
]
