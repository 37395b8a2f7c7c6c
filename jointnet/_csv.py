"""CSV text of a header and rows: the one writer of jointnet's tables.

Floats are written in full (``repr``: the shortest text that reads back to the same
double), NaN as an empty cell (missing), infinities as ``inf`` / ``-inf``; numpy
scalars as Python numbers; everything else as ``str``. Lines end in ``\\n`` on every
platform.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from typing import IO, Any

import numpy as np

__all__ = ["csv_text", "write_csv", "cell"]


def cell(v: Any) -> Any:
    """One value as it is written (module notes).

    Examples
    --------
    >>> cell(0.1), cell(float("nan")), cell(np.float64(-np.inf)), cell(np.int64(3)), cell("x")
    ('0.1', '', '-inf', 3, 'x')
    """
    if isinstance(v, bool | np.bool_):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, float | np.floating):
        x = float(v)
        if math.isnan(x):
            return ""
        return repr(x)
    return v


def csv_text(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """The CSV text of ``header`` and ``rows`` (each in the header's order).

    Examples
    --------
    >>> print(csv_text(["t_s", "w_m"], [[0.0, 1e-3], [0.5, float("nan")]]), end="")
    t_s,w_m
    0.0,0.001
    0.5,
    """
    buf = io.StringIO()
    write_csv(buf, header, rows)
    return buf.getvalue()


def write_csv(fh: IO[str], header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    """Stream ``header`` and ``rows`` to the text file ``fh`` as :func:`csv_text` writes
    them (for tables too large to hold as one string; open ``fh`` with ``newline=""``,
    e.g. through :func:`jointnet._atomic.atomic_open`).

    Examples
    --------
    >>> buf = io.StringIO()
    >>> write_csv(buf, ["n", "x"], [[1, 0.25]])
    >>> buf.getvalue() == csv_text(["n", "x"], [[1, 0.25]])
    True
    """
    w = csv.writer(fh, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([cell(v) for v in r])
