"""Formatting shared by the scripts that generate the validation pages (docs/validation-*.md).

Imported by ``scripts/make_exact_validation.py``, ``scripts/make_looped_exact.py`` and
``scripts/make_series_validation.py`` (run as ``python scripts/<name>.py``, which puts
this folder on ``sys.path``).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

__all__ = ["pct", "write_page"]


def pct(pred: float, ref: float) -> str:
    """Relative error of ``pred`` against ``ref`` as ``"+12.3 %"``; ``"n/a"`` if either is
    not finite.

    Examples
    --------
    >>> pct(1.1, 1.0), pct(float("nan"), 1.0)
    ('+10.0 %', 'n/a')
    """
    if not (math.isfinite(pred) and math.isfinite(ref)):
        return "n/a"
    return f"{100 * (pred - ref) / ref:+.1f} %"


def write_page(page: str | os.PathLike[str], lines: list[str]) -> Path:
    """Write the Markdown ``lines`` to ``page``, atomically (jointnet._atomic)."""
    from jointnet._atomic import write_text

    return write_text(page, "\n".join(lines))
