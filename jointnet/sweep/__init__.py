"""Tolerance and mode-switch studies: many variants of one structure (``docs/sweep.md``).

>>> from jointnet.sweep import sweep, prepare, apply_sample
"""

from jointnet.sweep.base import SweepBase, apply_batch, apply_sample, prepare
from jointnet.sweep.run import SweepResult, design, sweep

__all__ = ["sweep", "SweepResult", "design", "prepare", "apply_sample", "apply_batch", "SweepBase"]
