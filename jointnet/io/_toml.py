"""Reading the values of a parsed TOML table: typed, with one-line errors.

:class:`TomlReader` is bound to one model file: every getter checks the type and range
of one key and raises an :class:`jointnet.errors.InputError` that names the file, the
item (``table.key``) and what is wrong. The model file's tables
(:mod:`jointnet.io.model_file`, :mod:`jointnet.io.section_tables`,
:mod:`jointnet.io.joint_tables`) are read with it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.errors import InputError, did_you_mean
from jointnet.model import frozen_array

__all__ = ["TomlReader"]


class TomlReader:
    """Error helper bound to one model file."""

    def __init__(self, path: Path):
        self.file = str(path)

    def error(self, item: str, message: str) -> InputError:
        return InputError(message, file=self.file, item=item)

    def check_keys(self, table: Mapping[str, Any], allowed: tuple[str, ...], item: str) -> None:
        for key in table:
            if key not in allowed:
                hint = did_you_mean(key, allowed)
                where = f"{item}.{key}" if item else key
                raise self.error(where, f"unknown key{hint} (allowed: {', '.join(allowed)})")

    def table(self, value: Any, item: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.error(item, f"must be a table, got {_typename(value)}")
        return value

    def _lookup(
        self, table: Mapping[str, Any], key: str, item: str, default: Any
    ) -> tuple[str, bool, Any]:
        """``(where, found, value)``: ``table[key]``, else ``default`` (``...``: required)."""
        where = f"{item}.{key}" if item else key
        if key not in table:
            if default is ...:
                raise self.error(where, "missing (required)")
            return where, False, default
        return where, True, table[key]

    def number(
        self,
        table: Mapping[str, Any],
        key: str,
        item: str,
        *,
        default: Any = ...,
        min_value: float | None = None,
        min_inclusive: bool = True,
        max_value: float | None = None,
        max_inclusive: bool = True,
        scale: float = 1.0,
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(where, f"must be a number, got {_typename(value)} {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(where, f"must be finite, got {value}")
        if min_value is not None:
            if value < min_value or (not min_inclusive and value == min_value):
                rel = ">=" if min_inclusive else ">"
                raise self.error(where, f"must be {rel} {min_value:g}, got {value:g}")
        if max_value is not None:
            if value > max_value or (not max_inclusive and value == max_value):
                rel = "<=" if max_inclusive else "<"
                raise self.error(where, f"must be {rel} {max_value:g}, got {value:g}")
        return value * scale

    def integer(
        self, table: Mapping[str, Any], key: str, item: str, *, default: Any = ..., min_value=None
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(where, f"must be an integer, got {_typename(value)} {value!r}")
        if min_value is not None and value < min_value:
            raise self.error(where, f"must be >= {min_value}, got {value}")
        return value

    def boolean(self, table: Mapping[str, Any], key: str, item: str, default: bool) -> bool:
        if key not in table:
            return default
        value = table[key]
        if not isinstance(value, bool):
            raise self.error(f"{item}.{key}", f"must be true or false, got {value!r}")
        return value

    def string(
        self, table: Mapping[str, Any], key: str, item: str, *, default: Any = ..., choices=None
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if not isinstance(value, str):
            raise self.error(where, f"must be a string, got {_typename(value)} {value!r}")
        if choices is not None and value not in choices:
            hint = did_you_mean(value, choices)
            raise self.error(where, f"{value!r} is not one of {', '.join(choices)}{hint}")
        return value

    def vector3(self, table: Mapping[str, Any], key: str, item: str, *, unit: bool) -> Any:
        where = f"{item}.{key}" if item else key
        if key not in table:
            return None
        value = table[key]
        if (
            not isinstance(value, list)
            or len(value) != 3
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
        ):
            raise self.error(where, f"must be a list of 3 numbers, got {value!r}")
        vec = np.array(value, dtype=float)
        if not np.all(np.isfinite(vec)):
            raise self.error(where, f"must be finite, got {value!r}")
        if unit:
            norm = float(np.linalg.norm(vec))
            if norm == 0.0:
                raise self.error(where, "must not be the zero vector")
            vec = vec / norm
        return frozen_array(vec)

    def dof_list(self, value: Any, names: tuple[str, ...], where: str) -> tuple[str, ...]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(where, f"must be a list of DOF names ({' '.join(names)})")
        for v in value:
            if v not in names:
                hint = did_you_mean(v, names)
                raise self.error(where, f"{v!r} is not a DOF name ({' '.join(names)}){hint}")
        if len(set(value)) != len(value):
            raise self.error(where, f"repeated DOF name in {value!r}")
        return tuple(value)


def _typename(value: Any) -> str:
    return {
        dict: "a table",
        list: "a list",
        str: "a string",
        bool: "a boolean",
        int: "an integer",
        float: "a number",
    }.get(type(value), type(value).__name__)
