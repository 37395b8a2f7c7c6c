"""Tolerance and mode-switch studies: many variants of one structure (``docs/sweep.md``).

``jointnet.sweep`` is the function :func:`jointnet.sweeps.run.sweep`.

>>> from jointnet.sweeps import sweep, prepare, apply_sample
"""

from jointnet.sweeps.base import SweepBase, apply_batch, apply_sample, prepare
from jointnet.sweeps.run import SweepResult, design, sweep

__all__ = ["sweep", "SweepResult", "design", "prepare", "apply_sample", "apply_batch", "SweepBase"]
