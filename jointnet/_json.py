"""JSON-ready values: numpy arrays and scalars as lists and numbers, non-finite as null.

The one helper for every JSON writer (:func:`jointnet._atomic.write_json`, the CLI's
``--json``): JSON has no NaN or infinity, so a value that is not finite (a time never
reached, a joint that never opens) is written as ``null``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["finite_or_none", "json_safe"]


def finite_or_none(x: Any) -> Any:
    """``x`` as a Python float, or None when it is not finite (NaN, inf) or None.

    Non-numbers are returned as they are.

    Examples
    --------
    >>> finite_or_none(np.float64(2.5)), finite_or_none(float("nan")), finite_or_none("a")
    (2.5, None, 'a')
    """
    if x is None:
        return None
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(float(x)) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def json_safe(obj: Any) -> Any:
    """``obj`` with mappings, lists, tuples and arrays walked; numbers by :func:`finite_or_none`.

    Paths become strings, tuples lists.

    Examples
    --------
    >>> json_safe({"t": np.array([1.0, np.inf]), "n": np.int64(3), "p": Path("a")})
    {'t': [1.0, None], 'n': 3, 'p': 'a'}
    """
    if isinstance(obj, Mapping):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist())
    if isinstance(obj, Path):
        return str(obj)
    return finite_or_none(obj)
