"""Sweep specifications: which parameter varies, and how (``docs/sweep.md``).

A variation is ``PATH=DISTRIBUTION``, for example
``joints.knee_*.clearance=uniform(10e-6, 40e-6)``:

- ``PATH`` names a parameter. Joint parameters are ``joints.PATTERN.KEY`` with ``KEY`` one of
  :data:`JOINT_KEYS` and ``PATTERN`` a joint-type name (the ``[joints.NAME]`` table of the
  model file), a joint name, or a shell pattern over either (``*``, ``?``, ``[...]``); a
  plain name that is neither matches the types named ``NAME_*`` (a family: ``knee``
  matches ``knee_b0_c0``, ...). ``analysis.amplitude`` and ``analysis.delta_sl`` vary the
  analysis; ``sections.NAME.KEY`` and ``materials.NAME.KEY`` vary the geometry and the
  material (the FE model is rebuilt per sample); ``builder.OPTION`` varies a geometry
  option of the bundled builder that wrote the model file (its ``[builder]`` table: a
  mast's ``bay_length`` or ``width``, an antenna's ``scale``), which rebuilds the mesh
  with the same joints and members.
- ``DISTRIBUTION`` is ``uniform(lo, hi)``, ``normal(mean, sd)`` (truncated to the
  parameter's range, see below), ``truncnormal(mean, sd, lo, hi)``, ``loguniform(lo, hi)``,
  a list ``[a, b, c]`` (one of the values, equally likely) or ``grid(lo, hi, k)`` (one of
  ``k`` equally spaced values).

Every value is SI (m for a translation clearance, rad for a rotation one, Pa, kg/m^3).
Each parameter has a range (:data:`RANGES`); a distribution that reaches outside it is an
:class:`~jointnet.errors.InputError`. A ``normal`` on a bounded parameter is truncated to the
range when the mass outside it is below :data:`NORMAL_TAIL_MAX`, and refused beyond.
"""

from __future__ import annotations

import ast
import fnmatch
import math
import re
from dataclasses import dataclass

import numpy as np
from scipy import special

from jointnet.errors import InputError, did_you_mean

__all__ = [
    "Distribution",
    "Variation",
    "JOINT_KEYS",
    "RANGES",
    "BUILDER_RANGE",
    "NORMAL_TAIL_MAX",
    "parse_distribution",
    "parse_variation",
]

#: Joint parameters a sweep can vary: friction coefficient, restitution, half clearance.
JOINT_KEYS: tuple[str, ...] = ("mu", "e", "clearance")
#: Section and material keys (the model file's, SI).
SECTION_KEYS: tuple[str, ...] = (
    "outer_diameter", "inner_diameter", "wall", "diameter", "width", "height",
    "A", "Iy", "Iz", "J",
)  # fmt: skip
MATERIAL_KEYS: tuple[str, ...] = ("E", "G", "nu", "rho")
ANALYSIS_KEYS: tuple[str, ...] = ("amplitude", "delta_sl")
#: Range of a builder's geometry option (lengths and scales, > 0).
BUILDER_RANGE: tuple[float, float, bool, bool] = (0.0, math.inf, False, False)

#: (low, high, low inclusive, high inclusive) of each parameter key, SI.
RANGES: dict[str, tuple[float, float, bool, bool]] = {
    "mu": (0.0, math.inf, True, False),
    "e": (0.0, 1.0, True, True),
    "clearance": (0.0, math.inf, False, False),
    "amplitude": (0.0, math.inf, False, False),
    "delta_sl": (0.0, 1.0, True, False),
    "nu": (-1.0, 0.5, False, False),
    **{k: (0.0, math.inf, False, False) for k in SECTION_KEYS + ("E", "G", "rho")},
}
#: A ``normal`` on a bounded parameter is truncated to the range up to this mass outside.
NORMAL_TAIL_MAX = 1e-3

_KINDS = ("uniform", "normal", "truncnormal", "loguniform", "grid", "list")


@dataclass(frozen=True)
class Distribution:
    """One parameter's distribution; :meth:`ppf` maps uniform numbers in [0, 1) to values.

    Attributes
    ----------
    kind : str
        One of ``uniform normal truncnormal loguniform grid list``.
    args : tuple of float
        ``(lo, hi)``, ``(mean, sd)``, ``(mean, sd, lo, hi)``, ``(lo, hi)``, ``(lo, hi, k)``
        or the list's values.
    text : str
        As written, for reports.
    """

    kind: str
    args: tuple[float, ...]
    text: str

    def support(self) -> tuple[float, float]:
        """Smallest and largest value the distribution gives."""
        a = self.args
        if self.kind in ("uniform", "loguniform", "grid"):
            return a[0], a[1]
        if self.kind == "truncnormal":
            return a[2], a[3]
        if self.kind == "normal":
            return -math.inf, math.inf
        return min(a), max(a)

    def ppf(self, u: np.ndarray, lo: float = -math.inf, hi: float = math.inf) -> np.ndarray:
        """Values at the uniform numbers ``u`` (inverse CDF); ``normal`` truncated to [lo, hi]."""
        u = np.asarray(u, dtype=float)
        a = self.args
        if self.kind == "uniform":
            return a[0] + (a[1] - a[0]) * u
        if self.kind == "loguniform":
            return np.exp(math.log(a[0]) + (math.log(a[1]) - math.log(a[0])) * u)
        if self.kind in ("grid", "list"):
            vals = np.linspace(a[0], a[1], int(a[2])) if self.kind == "grid" else np.array(a)
            return vals[np.minimum((u * vals.size).astype(int), vals.size - 1)]
        mean, sd = a[0], a[1]
        if self.kind == "truncnormal":
            lo, hi = a[2], a[3]
        p_lo = special.ndtr((lo - mean) / sd) if math.isfinite(lo) else 0.0
        p_hi = special.ndtr((hi - mean) / sd) if math.isfinite(hi) else 1.0
        x = mean + sd * special.ndtri(p_lo + (p_hi - p_lo) * u)
        # the clip only absorbs rounding at the ends of the truncated range
        return np.clip(x, lo, hi)


@dataclass(frozen=True)
class Variation:
    """``PATH=DISTRIBUTION`` parsed, before it is matched against a model.

    Attributes
    ----------
    path : str
        As written.
    table : str
        ``joints``, ``analysis``, ``sections``, ``materials`` or ``builder``.
    pattern : str
        The name or shell pattern (``""`` for ``analysis``).
    key : str
    dist : Distribution
    """

    path: str
    table: str
    pattern: str
    key: str
    dist: Distribution

    @property
    def geometry(self) -> bool:
        """The FE model must be rebuilt for this parameter."""
        return self.table in ("sections", "materials", "builder")


_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def _numbers(text: str, where: str | None, item: str) -> tuple[float, ...]:
    try:
        val = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        raise InputError(f"cannot read {text!r} as numbers", file=where, item=item) from None
    vals = val if isinstance(val, tuple | list) else (val,)
    out = []
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise InputError(f"{v!r} is not a finite number", file=where, item=item)
        out.append(float(v))
    return tuple(out)


def parse_distribution(text: str, *, item: str = "", where: str | None = None) -> Distribution:
    """Read ``uniform(lo, hi)``, ``normal(m, sd)``, ``[a, b]``, ``grid(lo, hi, k)``, ...

    Examples
    --------
    >>> parse_distribution("uniform(1e-5, 4e-5)").args
    (1e-05, 4e-05)
    >>> parse_distribution("[1e-3, 3e-3]").kind
    'list'
    """
    s = text.strip()
    if s.startswith("[") and s.endswith("]"):
        args = _numbers(s, where, item)
        if not args:
            raise InputError("an empty list", file=where, item=item)
        return Distribution("list", args, s)
    m = re.fullmatch(r"([a-z_]+)\s*\((.*)\)", s)
    if not m:
        try:
            return Distribution("list", _numbers(s, where, item), s)  # a single number
        except InputError:
            raise InputError(
                f"cannot read the distribution {text!r} (expected e.g. uniform(lo, hi), "
                "normal(mean, sd), truncnormal(mean, sd, lo, hi), loguniform(lo, hi), "
                "grid(lo, hi, k) or [a, b, c])",
                file=where,
                item=item,
            ) from None
    kind, inner = m.group(1), m.group(2)
    if kind not in _KINDS or kind == "list":
        hint = did_you_mean(kind, _KINDS)
        raise InputError(
            f"unknown distribution {kind!r}{hint} (known: {', '.join(_KINDS[:-1])}, [a, b, ...])",
            file=where,
            item=item,
        )
    args = _numbers(f"({inner},)" if inner.strip() else "()", where, item)
    want = {"uniform": 2, "normal": 2, "truncnormal": 4, "loguniform": 2, "grid": 3}[kind]
    if len(args) != want:
        raise InputError(f"{kind} takes {want} numbers, got {len(args)}", file=where, item=item)
    if kind in ("uniform", "loguniform", "grid") and not args[0] < args[1]:
        raise InputError(f"{kind}: needs lo < hi, got {args[0]:g}, {args[1]:g}", file=where,
                         item=item)  # fmt: skip
    if kind == "loguniform" and not args[0] > 0:
        raise InputError("loguniform: needs lo > 0", file=where, item=item)
    if kind == "grid" and (args[2] != int(args[2]) or args[2] < 2):
        raise InputError("grid: k must be an integer >= 2", file=where, item=item)
    if kind in ("normal", "truncnormal") and not args[1] > 0:
        raise InputError(f"{kind}: the standard deviation must be > 0", file=where, item=item)
    if kind == "truncnormal" and not args[2] < args[3]:
        raise InputError("truncnormal: needs lo < hi", file=where, item=item)
    return Distribution(kind, args, s)


def _check_range(dist: Distribution, key: str, item: str, where: str | None,
                 rng_: tuple[float, float, bool, bool] | None = None) -> None:  # fmt: skip
    lo, hi, lo_in, hi_in = RANGES[key] if rng_ is None else rng_
    a, b = dist.support()
    rng = f"{'[' if lo_in else '('}{lo:g}, {hi:g}{']' if hi_in else ')'}"
    if dist.kind == "normal":
        mean, sd = dist.args
        tail = special.ndtr((lo - mean) / sd) + special.ndtr((mean - hi) / sd)
        if not lo <= mean <= hi or tail > NORMAL_TAIL_MAX:
            raise InputError(
                f"{dist.text} puts {100 * tail:.3g} % of the samples outside the range {rng} of "
                f"{key}; use truncnormal(mean, sd, lo, hi) or a narrower distribution",
                file=where,
                item=item,
            )
        return
    bad_lo = a < lo or (a == lo and not lo_in)
    bad_hi = b > hi or (b == hi and not hi_in)
    if bad_lo or bad_hi:
        raise InputError(
            f"{dist.text} reaches {a if bad_lo else b:g}, outside the range {rng} of {key}",
            file=where,
            item=item,
        )


def parse_variation(text: str, *, where: str | None = None, item: str = "--vary") -> Variation:
    """Read ``PATH=DISTRIBUTION`` (syntax and ranges; names are checked against the model later).

    Examples
    --------
    >>> v = parse_variation("joints.*.mu=normal(0.2, 0.05)")
    >>> v.table, v.pattern, v.key, v.dist.kind
    ('joints', '*', 'mu', 'normal')
    """
    if "=" not in text:
        raise InputError(f"expected PATH=DISTRIBUTION, got {text!r}", file=where, item=item)
    path, dist_text = (s.strip() for s in text.split("=", 1))
    return variation(path, dist_text, where=where, item=item)


def variation(path: str, dist_text: str, *, where: str | None = None, item: str = "") -> Variation:
    """A :class:`Variation` from its path and distribution text (see :func:`parse_variation`)."""
    it = path if not item else f"{item} {path}"
    parts = path.split(".")
    tables = ("joints", "analysis", "sections", "materials", "builder")
    if parts[0] not in tables:
        hint = did_you_mean(parts[0], tables)
        raise InputError(
            f"unknown parameter table {parts[0]!r}{hint} (known: {', '.join(tables)})",
            file=where,
            item=it,
        )
    if parts[0] == "analysis":
        if len(parts) != 2 or parts[1] not in ANALYSIS_KEYS:
            key = parts[-1]
            hint = did_you_mean(key, ANALYSIS_KEYS, "analysis.")
            raise InputError(
                f"unknown parameter{hint} (analysis keys a sweep varies: "
                f"{', '.join(ANALYSIS_KEYS)})",
                file=where,
                item=it,
            )
        table, pattern, key = "analysis", "", parts[1]
    elif parts[0] == "builder":
        if len(parts) != 2 or not parts[1]:
            raise InputError(f"expected builder.OPTION, got {path!r}", file=where, item=it)
        table, pattern, key = "builder", "", parts[1]  # the option is checked on the model
        dist = parse_distribution(dist_text, item=it, where=where)
        _check_range(dist, key, it, where, BUILDER_RANGE)
        return Variation(path, table, pattern, key, dist)
    else:
        if len(parts) < 3:
            raise InputError(
                f"expected {parts[0]}.NAME.KEY, got {path!r}", file=where, item=it
            )
        table, pattern, key = parts[0], ".".join(parts[1:-1]), parts[-1]
        keys = {"joints": JOINT_KEYS, "sections": SECTION_KEYS, "materials": MATERIAL_KEYS}[table]
        if key not in keys:
            hint = did_you_mean(key, keys, f"{table}.{pattern}.")
            raise InputError(
                f"unknown parameter {key!r}{hint} (keys a sweep varies in {table}: "
                f"{', '.join(keys)})",
                file=where,
                item=it,
            )
    dist = parse_distribution(dist_text, item=it, where=where)
    _check_range(dist, key, it, where)
    return Variation(path, table, pattern, key, dist)


def match_names(pattern: str, names: list[str], what: str, item: str,
                where: str | None) -> list[str]:  # fmt: skip
    """Names matched by ``pattern``: exact, shell pattern, or the family ``pattern_*``.

    Raises InputError with a did-you-mean when nothing matches.
    """
    if pattern in names:
        return [pattern]
    hits = fnmatch.filter(names, pattern)
    if not hits and not any(c in pattern for c in "*?["):
        hits = fnmatch.filter(names, pattern + "_*")
    if hits:
        return hits
    hint = did_you_mean(pattern, names)
    listed = ", ".join(names[:8]) + (", ..." if len(names) > 8 else "")
    raise InputError(
        f"no {what} matches {pattern!r}{hint} ({what}s: {listed or 'none'})", file=where, item=item
    )
