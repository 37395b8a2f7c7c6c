"""Checks of numeric inputs: finite, non-negative, positive, in [0, 1].

The one set of validators behind the laws (:mod:`jointnet.laws`), the decay steppers
and the command line. A bad value is an :class:`jointnet.errors.InputError` naming the
item and what is wrong, in one line; NaN fails every check (each is written so that a
NaN comparison rejects).
"""

from __future__ import annotations

import math

import numpy as np

from jointnet.errors import InputError

__all__ = ["floats", "finite", "nonneg", "positive", "unit", "number", "real", "show"]


def show(arr: np.ndarray) -> str:
    """A value for a message: the number, or an array's shape and first entries."""
    if arr.ndim == 0:
        return repr(float(arr))
    return f"an array of shape {arr.shape} starting {arr.ravel()[:3].tolist()}"


def floats(value: object, item: str) -> np.ndarray:
    """``value`` as a float array (a 0-d one for a number)."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(
            f"must be a number or an array of numbers, got {value!r}", item=item
        ) from exc


def finite(value: object, item: str) -> np.ndarray:
    """``value`` as floats, every entry finite.

    Examples
    --------
    >>> finite([1.0, 2.0], "x").tolist()
    [1.0, 2.0]
    >>> finite(float("inf"), "x")
    Traceback (most recent call last):
    ...
    jointnet.errors.InputError: x: must be finite
    """
    arr = floats(value, item)
    if not np.all(np.isfinite(arr)):
        raise InputError("must be finite", item=item)
    return arr


def nonneg(value: object, item: str) -> np.ndarray:
    """``value`` as floats, every entry finite and >= 0."""
    arr = floats(value, item)
    if not np.all(arr >= 0) or not np.all(np.isfinite(arr)):
        raise InputError(f"must be finite and >= 0, got {show(arr)}", item=item)
    return arr


def positive(value: object, item: str) -> np.ndarray:
    """``value`` as floats, every entry finite and > 0."""
    arr = floats(value, item)
    if not np.all(arr > 0) or not np.all(np.isfinite(arr)):
        raise InputError(f"must be finite and > 0, got {show(arr)}", item=item)
    return arr


def unit(value: object, item: str) -> np.ndarray:
    """``value`` as floats, every entry in [0, 1]."""
    arr = floats(value, item)
    if not np.all((arr >= 0) & (arr <= 1)):
        raise InputError(f"must lie in [0, 1], got {show(arr)}", item=item)
    return arr


def number(value: object, item: str, *, low: float = 0.0, strict: bool = False) -> float:
    """One number (not a bool), finite and ``>= low`` (``> low`` when ``strict``).

    Examples
    --------
    >>> number(2, "n", strict=True)
    2.0
    >>> number(-1.0, "mu")
    Traceback (most recent call last):
    ...
    jointnet.errors.InputError: mu: must be finite and >= 0, got -1.0
    """
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise InputError(f"must be a number, got {value!r}", item=item)
    x = float(value)
    if not math.isfinite(x) or x < low or (strict and x == low):
        rel = ">" if strict else ">="
        raise InputError(f"must be finite and {rel} {low:g}, got {x!r}", item=item)
    return x


def real(value: object, item: str) -> float:
    """One finite number (not a bool), of any sign: the fields of the law dataclasses.

    Examples
    --------
    >>> real(-2, "h0")
    -2.0
    >>> real(float("nan"), "kappa")
    Traceback (most recent call last):
    ...
    jointnet.errors.InputError: kappa: must be a finite number, got nan
    """
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float | np.floating | np.integer)
        or not math.isfinite(value)
    ):
        raise InputError(f"must be a finite number, got {value!r}", item=item)
    return float(value)
