"""Amplitude-dependent impact decay: jointnet's extension of Eqs. (27)-(29).

Eq. (27) takes the envelope as straight. In the two-tip model of configuration 2 it is
not quite: the decrement per cycle depends on ``a / eps`` (docs/theory.md, "Amplitude
dependence of the impact decay"). The functions here give that dependence in the
dimensionless variables in which the two-tip model's decays collapse: a fitted law
(:class:`ImpactAmplitudeLaw`) and a tabulated one (:class:`ImpactAmplitudeTable`), both
stored in a calibration file next to Eq. (28)'s constants (:mod:`jointnet.laws.impact`).
"""

from __future__ import annotations

import bisect
import math
import os
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from jointnet._validate import finite, nonneg, positive, real
from jointnet.errors import InputError
from jointnet.laws.energy import _out
from jointnet.laws.impact import _from_json_object, _json_section

__all__ = [
    "GAP_CLOSING_CONSTANT",
    "AMPLITUDE_LAW_KEY",
    "AMPLITUDE_TABLE_KEY",
    "pair_frequency",
    "pair_offset_ratio",
    "gap_closing_parameter",
    "ImpactAmplitudeLaw",
    "load_amplitude_law",
    "pair_shape_variables",
    "ImpactAmplitudeTable",
    "load_amplitude_table",
]

#: Large-amplitude limit of ``G(s) s^{1/3}``: ``12^{4/3} / 4`` (docs/theory.md).
GAP_CLOSING_CONSTANT = 12.0 ** (4.0 / 3.0) / 4.0


def _pair(m1: float, f1: float, m2: float, f2: float) -> tuple[float, float, float]:
    """(q, spread = |w2^2 - w1^2| / wc^2, f_c) of a pair, plain floats."""
    mt = m1 + m2
    w1, w2 = (2.0 * math.pi * f1) ** 2, (2.0 * math.pi * f2) ** 2
    wc2 = (m1 * w1 + m2 * w2) / mt
    spread = abs(w2 - w1) / wc2
    return m1 * m2 / (mt * mt) * spread, spread, math.sqrt(wc2) / (2.0 * math.pi)


def _check_pair(m1: object, f1: object, m2: object, f2: object) -> tuple[float, ...]:
    out = []
    for value, item in ((m1, "m1"), (f1, "f1"), (m2, "m2"), (f2, "f2")):
        x = float(positive(value, item))
        out.append(x)
    return tuple(out)


def pair_frequency(m1: float, f1: float, m2: float, f2: float) -> float:
    r"""Frequency of the stuck pair (both tips moving as one), Hz.

    .. math:: f_c = \frac{1}{2\pi}\sqrt{\frac{k_1 + k_2}{m_1 + m_2}}, \quad
        k_i = m_i (2\pi f_i)^2

    Parameters
    ----------
    m1, m2 : float
        Tip (impact) masses (kg), > 0.
    f1, f2 : float
        Noncontact frequencies of the two sides (Hz), > 0, paired with ``m1, m2``.

    Returns
    -------
    float
        ``f_c`` (Hz).

    Examples
    --------
    >>> round(pair_frequency(1.0, 10.0, 1.0, 15.0), 6)
    12.747549
    """
    return _pair(*_check_pair(m1, f1, m2, f2))[2]


def pair_offset_ratio(m1: float, f1: float, m2: float, f2: float) -> float:
    r"""Shift of the stuck pair's equilibrium per unit clearance, ``q`` (-).

    Stuck on one side (``x1 - x2 = +-eps``) the pair's mass centre oscillates about
    ``+-q eps`` instead of 0:

    .. math::

        q = \frac{m_1 m_2}{(m_1 + m_2)^2}\,
            \frac{|\omega_2^2 - \omega_1^2|}{\omega_c^2}

    It is also the scale of the per-cycle impact decrement (``Delta a = eps q G(s)``).

    Parameters
    ----------
    m1, m2 : float
        Tip masses (kg), > 0.
    f1, f2 : float
        Noncontact frequencies (Hz), > 0, paired with the masses.

    Returns
    -------
    float
        ``q`` (-).

    Examples
    --------
    >>> round(pair_offset_ratio(1.0, 10.0, 1.0, 15.0), 6)
    0.192308
    """
    return _pair(*_check_pair(m1, f1, m2, f2))[0]


def gap_closing_parameter(
    amplitude: object, clearance: object, m1: float, f1: float, m2: float, f2: float
) -> np.ndarray | float:
    r"""Gap-closing amplitude ``s``: how far the free halves' motion overruns the clearance.

    After separating near the mass centre's zero crossing at speed ``V = omega_c a``, the
    tips' relative displacement grows as ``V |omega_2^2 - omega_1^2| t^3 / 6``: the
    clearance is crossed early in the cycle when

    .. math:: s = \frac{a}{\varepsilon}\,\frac{|\omega_2^2 - \omega_1^2|}{\omega_c^2}

    is large, and not at all when ``s`` is below about 0.3.

    Parameters
    ----------
    amplitude : float or array_like
        Peak of the mass-centre displacement (m), >= 0, any shape.
    clearance : float
        Half clearance ``eps`` (m), > 0.
    m1, f1, m2, f2 : float
        Paired tip masses (kg) and noncontact frequencies (Hz).

    Returns
    -------
    float or ndarray
        ``s`` (-), the shape of ``amplitude``.

    Examples
    --------
    >>> round(gap_closing_parameter(0.01, 1e-3, 1.0, 10.0, 1.0, 15.0), 6)
    7.692308
    """
    a = nonneg(amplitude, "amplitude")
    eps = float(positive(clearance, "clearance"))
    spread = _pair(*_check_pair(m1, f1, m2, f2))[1]
    return _out(a / eps * spread)


class _PairLawMethods:
    """What the amplitude law and its table share: both give, through ``_scalar``, the
    per-cycle drop and the frequency ratio of a pair ``(m1, f1, m2, f2)``."""

    def _scalar(self, m1: float, f1: float, m2: float, f2: float) -> Any:
        raise NotImplementedError

    def decrement_per_cycle(
        self, amplitude: object, clearance: float, m1: float, f1: float, m2: float, f2: float
    ) -> np.ndarray | float:
        raise NotImplementedError

    def frequency_ratio(
        self, amplitude: object, clearance: float, m1: float, f1: float, m2: float, f2: float
    ) -> np.ndarray | float:
        """``f / f_c = max(1 - q eps H(s) / a, f_low / f_c)`` (-) at the mass-centre peak
        ``amplitude`` (m) > 0."""
        a = positive(amplitude, "amplitude")
        _, ratio = self._scalar(*_check_pair(m1, f1, m2, f2))
        eps = float(positive(clearance, "clearance"))
        return _out(np.vectorize(lambda x: ratio(float(x), eps), otypes=[float])(a))

    def __call__(
        self, amplitude: object, clearance: float, m1: float, f1: float, m2: float, f2: float
    ) -> np.ndarray | float:
        """The law evaluated: :meth:`decrement_per_cycle` (m)."""
        return self.decrement_per_cycle(amplitude, clearance, m1, f1, m2, f2)


@dataclass(frozen=True)
class ImpactAmplitudeLaw(_PairLawMethods):
    r"""Amplitude dependence of the impact decay of a two-tip pair (jointnet's extension).

    Per cycle, the mass-centre peak of the pair falls by, and the cycle's frequency is,

    .. math::

        \Delta a = \varepsilon\, q\, G(s)\, \gamma_e(e), \qquad
        G(s) = K s^{-1/3}\,
            \frac{1 - \exp[-(s/s_t)^{n}]}{1 + b\, s^{-m}}, \quad K = 12^{4/3}/4,

        f = \max\left(f_c \left[1 - \frac{q \varepsilon}{a} H(s)\right],
            f_{low}\right), \qquad
        H(s) = h_0 + h_1 \ln^2(s / s_h)

    with ``q`` :func:`pair_offset_ratio`, ``s`` :func:`gap_closing_parameter`, ``f_c``
    :func:`pair_frequency`. ``K s^{-1/3}`` is the large-``s`` limit derived from the
    gap-closing argument (docs/theory.md); ``b, m`` (approach to it), ``s_t, n`` (the
    gap-closing threshold) and ``h0, h1, s_h`` are fitted to the calibration sweeps
    (:func:`jointnet.calibration.fit_amplitude_law`). ``Delta a / (1/f)`` is the
    decrement gradient ``C`` of Eq. (29), now amplitude dependent; Eq. (28)'s constant
    ``C`` is the special case of no amplitude law.

    Attributes
    ----------
    b, m : float
        Approach to the large-``s`` limit (-), ``b >= 0``, ``m > 0``.
    s_t, n : float
        Threshold of gap closing (-), ``> 0``.
    h0, h1, s_h : float
        Frequency shape (-), ``s_h > 0``.
    source : str
        Where the values come from.

    Examples
    --------
    >>> law = ImpactAmplitudeLaw(b=0.0, m=1.0, s_t=1e-6, n=1.0, h0=0.5, h1=0.0, s_h=1.0)
    >>> round(law.decrement_per_cycle(0.064, 1e-3, 1.0, 10.0, 1.0, 15.0) * 1e3, 6)
    0.360385
    """

    b: float
    m: float
    s_t: float
    n: float
    h0: float
    h1: float
    s_h: float
    source: str = "user"

    def __post_init__(self) -> None:
        for name in ("b", "m", "s_t", "n", "h0", "h1", "s_h"):
            object.__setattr__(self, name, real(getattr(self, name), name))
        if self.b < 0:
            raise InputError(f"must be >= 0, got {self.b!r}", item="b")
        for name in ("m", "s_t", "n", "s_h"):
            if getattr(self, name) <= 0:
                raise InputError(f"must be > 0, got {getattr(self, name)!r}", item=name)
        if not isinstance(self.source, str):
            raise InputError(f"must be a string, got {self.source!r}", item="source")

    def shape(self, s: object) -> np.ndarray | float:
        """``G(s)`` (-), any shape of ``s >= 0``; ``G(0) = 0``."""
        s_ = nonneg(s, "s")
        with np.errstate(divide="ignore", invalid="ignore"):
            g = (
                GAP_CLOSING_CONSTANT
                * s_ ** (-1.0 / 3.0)
                * -np.expm1(-((s_ / self.s_t) ** self.n))
                / (1.0 + self.b * s_ ** (-self.m))
            )
        return _out(np.where(s_ > 0.0, g, 0.0))

    def frequency_shape(self, s: object) -> np.ndarray | float:
        """``H(s)`` (-), ``s > 0``."""
        s_ = positive(s, "s")
        return _out(self.h0 + self.h1 * np.log(s_ / self.s_h) ** 2)

    def decrement_per_cycle(
        self, amplitude: object, clearance: float, m1: float, f1: float, m2: float, f2: float
    ) -> np.ndarray | float:
        """``Delta a = eps q G(s)`` (m) at the mass-centre peak ``amplitude`` (m), e = 0."""
        q = pair_offset_ratio(m1, f1, m2, f2)
        s = gap_closing_parameter(amplitude, clearance, m1, f1, m2, f2)
        return _out(float(clearance) * q * np.asarray(self.shape(s)))

    def _scalar(self, m1: float, f1: float, m2: float, f2: float):
        """Plain-float ``(delta_a(a, eps), ratio(a, eps))`` for the cycle loop."""
        q, spread, f_c = _pair(m1, f1, m2, f2)
        floor = min(f1, f2) / f_c
        b, m, st, n, h0, h1, sh = self.b, self.m, self.s_t, self.n, self.h0, self.h1, self.s_h
        K = GAP_CLOSING_CONSTANT

        def delta_a(a: float, eps: float) -> float:
            s = a / eps * spread
            if s <= 0.0:
                return 0.0
            return (
                eps
                * q
                * K
                * s ** (-1.0 / 3.0)
                * -math.expm1(-((s / st) ** n))
                / (1.0 + b * s ** (-m))
            )

        def ratio(a: float, eps: float) -> float:
            s = a / eps * spread
            if s <= 0.0:
                return 1.0
            # floating free, the mass centre cannot run slower than the slower side
            return max(floor, 1.0 - q * eps / a * (h0 + h1 * math.log(s / sh) ** 2))

        return delta_a, ratio

    def to_dict(self) -> dict[str, float | str]:
        """The law as a JSON-ready dict."""
        return asdict(self)


#: Key of the amplitude law inside a calibration file (optional; ignored by
#: :func:`load_impact_calibration`).
AMPLITUDE_LAW_KEY = "amplitude_law"
_LAW_KEYS = ("b", "m", "s_t", "n", "h0", "h1", "s_h")


def load_amplitude_law(path: str | os.PathLike[str]) -> ImpactAmplitudeLaw | None:
    """The ``"amplitude_law"`` object of a calibration file, or None if it has none.

    Raises
    ------
    InputError
        Naming the file and key, for an unreadable file or an invalid law.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "impact.json"
    >>> _ = p.write_text('{"kappa": 1.0}')
    >>> load_amplitude_law(p) is None
    True
    """
    name, law = _json_section(path, AMPLITUDE_LAW_KEY)
    if law is None:
        return None
    return _from_json_object(ImpactAmplitudeLaw, law, _LAW_KEYS, name, f"{AMPLITUDE_LAW_KEY}.")


def pair_shape_variables(m1: float, f1: float, m2: float, f2: float) -> tuple[float, float]:
    r"""The two shape variables of a pair besides ``s``: ``(phi, r_f)`` (-).

    .. math::

        \varphi = \frac{m_{low}}{m_1 + m_2}, \qquad r_f = \frac{f_{low}}{f_{high}}

    with ``m_low`` the mass of the lower-frequency side. With ``e = 0`` the two-tip
    model's per-cycle decrement over ``eps q`` is a function of ``(s, phi, r_f)`` only
    (its only length is ``eps`` and its only time ``1/f_c``).

    Examples
    --------
    >>> pair_shape_variables(1.0, 15.0, 3.0, 10.0)
    (0.75, 0.6666666666666666)
    """
    m1, f1, m2, f2 = _check_pair(m1, f1, m2, f2)
    lo_m = m1 if f1 <= f2 else m2
    return lo_m / (m1 + m2), min(f1, f2) / max(f1, f2)


def _cubic_along(grid: np.ndarray, values: np.ndarray, x: float, axis: int) -> np.ndarray:
    """Cubic interpolation of ``values`` along ``axis`` at ``x`` (clamped to the grid)."""
    from scipy.interpolate import CubicSpline

    x = min(max(x, float(grid[0])), float(grid[-1]))
    return np.asarray(CubicSpline(grid, values, axis=axis)(x))


@dataclass(frozen=True)
class ImpactAmplitudeTable(_PairLawMethods):
    r"""Tabulated ``G(s, phi, r_f)`` and ``H(s, phi, r_f)`` of the two-tip model (e = 0).

    The same decrement and frequency as :class:`ImpactAmplitudeLaw`,

    .. math::

        \Delta a = \varepsilon\, q\, G(s, \varphi, r_f)\, \gamma_e(e), \qquad
        f = f_c \left[1 - \frac{q\varepsilon}{a} H(s, \varphi, r_f)\right]

    (and not below the slower side's ``f_low``: floating free the mass centre cannot run
    slower), with ``G`` and ``H`` measured on a regular grid of the pair's shape variables
    (:func:`pair_shape_variables`) by :func:`jointnet.calibration.tabulate_amplitude_law`:
    cubic splines in ``phi`` and ``r_f`` (clamped to the grid), linear in ``ln s``; above
    the grid ``G`` follows the derived ``s^{-1/3}`` and ``H`` stays at its last value,
    below it ``G = 0`` and ``f = f_c`` (no impact: the gap does not close).

    Attributes
    ----------
    phi : ndarray, shape (n_p,)
        Grid of ``phi`` (-), increasing.
    ratio : ndarray, shape (n_r,)
        Grid of ``r_f`` (-), increasing.
    s : ndarray, shape (n_s,)
        Grid of ``s`` (-), increasing, > 0.
    G, H : ndarray, shape (n_p, n_r, n_s)
        The tabulated shapes (-).
    source : str

    Examples
    --------
    >>> g = np.ones((2, 2, 2)); t = ImpactAmplitudeTable([0.2, 0.8], [0.5, 0.9], [1.0, 10.0],
    ...                                                  g, 0 * g)
    >>> round(t.decrement_per_cycle(0.01, 1e-3, 1.0, 10.0, 1.0, 15.0) * 1e3, 6)
    0.192308
    """

    phi: np.ndarray
    ratio: np.ndarray
    s: np.ndarray
    G: np.ndarray
    H: np.ndarray
    source: str = "user"

    def __post_init__(self) -> None:
        for name in ("phi", "ratio", "s", "G", "H"):
            arr = np.array(finite(getattr(self, name), name))
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        for name in ("phi", "ratio", "s"):
            arr = getattr(self, name)
            if arr.ndim != 1 or arr.size < 2 or np.any(np.diff(arr) <= 0):
                raise InputError("must be an increasing 1-D grid of >= 2 values", item=name)
        if self.s[0] <= 0:
            raise InputError("must be > 0", item="s")
        shape = (self.phi.size, self.ratio.size, self.s.size)
        for name in ("G", "H"):
            if getattr(self, name).shape != shape:
                raise InputError(f"must have shape {shape}", item=name)
        if not isinstance(self.source, str):
            raise InputError(f"must be a string, got {self.source!r}", item="source")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ImpactAmplitudeTable):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def curves(self, m1: float, f1: float, m2: float, f2: float) -> tuple[np.ndarray, ...]:
        """``(s, G, H)`` on the ``s`` grid for this pair (interpolated in phi, r_f)."""
        phi, rf = pair_shape_variables(m1, f1, m2, f2)
        g = _cubic_along(self.ratio, _cubic_along(self.phi, self.G, phi, 0), rf, 0)
        h = _cubic_along(self.ratio, _cubic_along(self.phi, self.H, phi, 0), rf, 0)
        return self.s, np.maximum(g, 0.0), h

    def _scalar(self, m1: float, f1: float, m2: float, f2: float):
        """Plain-float ``(delta_a(a, eps), ratio(a, eps))`` for the cycle loop."""
        q, spread, f_c = _pair(m1, f1, m2, f2)
        floor = min(f1, f2) / f_c
        s_grid, g, h = self.curves(m1, f1, m2, f2)
        ls = np.log(s_grid)
        ls_list, g_list, h_list = ls.tolist(), g.tolist(), h.tolist()
        lo, hi = ls_list[0], ls_list[-1]
        g_top, s_top = g_list[-1], float(s_grid[-1])

        n_last = len(ls_list) - 1

        def interp(x: float, ys: list[float]) -> float:
            # plain-float linear interpolation (np.interp on lists costs ~20 us a call)
            k = min(max(bisect.bisect_right(ls_list, x) - 1, 0), n_last - 1)
            x0, x1 = ls_list[k], ls_list[k + 1]
            w = min(max((x - x0) / (x1 - x0), 0.0), 1.0)
            return ys[k] + w * (ys[k + 1] - ys[k])

        def delta_a(a: float, eps: float) -> float:
            s = a / eps * spread
            if s <= 0.0 or math.log(s) < lo:
                return 0.0
            if math.log(s) > hi:
                return eps * q * g_top * (s / s_top) ** (-1.0 / 3.0)
            return eps * q * interp(math.log(s), g_list)

        def ratio(a: float, eps: float) -> float:
            s = a / eps * spread
            if s <= 0.0 or math.log(s) < lo:
                return 1.0
            # floating free, the mass centre cannot run slower than the slower side
            return max(floor, 1.0 - q * eps / a * interp(min(math.log(s), hi), h_list))

        return delta_a, ratio

    def decrement_per_cycle(
        self, amplitude: object, clearance: float, m1: float, f1: float, m2: float, f2: float
    ) -> np.ndarray | float:
        """``Delta a`` (m) at the mass-centre peak ``amplitude`` (m), e = 0."""
        a = nonneg(amplitude, "amplitude")
        da, _ = self._scalar(*_check_pair(m1, f1, m2, f2))
        eps = float(positive(clearance, "clearance"))
        return _out(np.vectorize(lambda x: da(float(x), eps), otypes=[float])(a))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dict (nested lists)."""
        return {
            "phi": self.phi.tolist(),
            "ratio": self.ratio.tolist(),
            "s": self.s.tolist(),
            "G": self.G.tolist(),
            "H": self.H.tolist(),
            "source": self.source,
        }


#: Key of the tabulated amplitude law inside a calibration file (optional).
AMPLITUDE_TABLE_KEY = "amplitude_table"


def load_amplitude_table(path: str | os.PathLike[str]) -> ImpactAmplitudeTable | None:
    """The ``"amplitude_table"`` object of a calibration file, or None if it has none.

    Raises
    ------
    InputError
        Naming the file and key, for an unreadable file or an invalid table.
    """
    name, tab = _json_section(path, AMPLITUDE_TABLE_KEY)
    if tab is None:
        return None
    return _from_json_object(
        ImpactAmplitudeTable, tab, ("phi", "ratio", "s", "G", "H"), name,
        f"{AMPLITUDE_TABLE_KEY}.", catch=(InputError, ValueError),
    )  # fmt: skip
