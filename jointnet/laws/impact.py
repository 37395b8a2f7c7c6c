"""Impact loss of a joint with clearance: Eqs. (26)-(32).

The impact damping of a clearance joint gives a linear free-decay envelope
``a = a0 - C t`` (Eq. 27). The decrement gradient ``C`` is the empirical law of
Eq. (28), whose constants the author fitted to his own time simulations (Fig. 11):
they are model-dependent (docs/theory.md §R1), so they travel as an
:class:`ImpactCalibration` that can be saved and loaded as JSON.
"""

from __future__ import annotations

import bisect
import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._atomic import write_json
from jointnet._validate import nonneg, positive, unit
from jointnet.errors import InputError
from jointnet.laws.energy import _out

__all__ = [
    "restitution_factor",
    "decrement_gradient",
    "impact_loss",
    "ImpactCalibration",
    "PAPER_IMPACT",
    "save_impact_calibration",
    "load_impact_calibration",
    "pair_frequency",
    "pair_offset_ratio",
    "gap_closing_parameter",
    "ImpactAmplitudeLaw",
    "load_amplitude_law",
    "pair_shape_variables",
    "ImpactAmplitudeTable",
    "load_amplitude_table",
]


def restitution_factor(e: object, e_knee: float = 0.4, power: float = 1.0) -> np.ndarray | float:
    r"""Restitution dependence ``gamma_e`` of the decrement gradient, Eq. (28).

    .. math::

        \gamma_e(e) = \begin{cases} 1 & 0 \le e \le e_{knee} \\
        \left(\dfrac{1 - e}{1 - e_{knee}}\right)^{p} & e_{knee} < e \le 1 \end{cases}

    The paper states only that ``C`` is constant for ``0 <= e <= 0.4`` (Fig. 11d). Above
    the knee this form is jointnet's choice: it is continuous at the knee and vanishes
    at ``e = 1`` (a perfectly elastic impact dissipates nothing); ``power`` (and
    ``e_knee``) are to be calibrated.

    Parameters
    ----------
    e : float or array_like
        Coefficient of restitution (-), in [0, 1], any shape.
    e_knee : float
        Upper end of the constant range (-), in [0, 1).
    power : float
        Exponent ``p`` above the knee (-), >= 0.

    Returns
    -------
    float or ndarray
        ``gamma_e`` (-), the shape of ``e``.

    Examples
    --------
    >>> round(restitution_factor(0.7), 12)
    0.5
    """
    e_ = unit(e, "restitution")
    knee = float(unit(e_knee, "e_knee"))
    if knee >= 1.0:
        raise InputError(f"must be < 1, got {knee!r}", item="e_knee")
    p = float(nonneg(power, "gamma_power"))
    above = np.clip((1.0 - e_) / (1.0 - knee), 0.0, 1.0) ** p
    return _out(np.where(e_ <= knee, 1.0, above))


def decrement_gradient(
    clearance: object,
    mass_ratio: object,
    f_a: object,
    f_b: object,
    restitution: object,
    kappa: float = 1.5,
    alpha: float = 0.35,
    beta: float = 1.3,
    e_knee: float = 0.4,
    gamma_power: float = 1.0,
) -> np.ndarray | float:
    r"""Decrement gradient ``C`` of the linear impact envelope, Eq. (28).

    .. math::

        C = \kappa\, \varepsilon\, \rho^{\alpha}
            \left(f_b^{\beta} - f_a^{\beta}\right)^{1/\beta} \gamma_e(e),
        \qquad \rho = m_a / m_b \le 1,\ f_a \le f_b

    ``kappa = 1.5, alpha = 0.35, beta = 1.3`` are the paper's values, fitted to its own
    simulations; they need calibration for another contact model (docs/theory.md §R1).
    ``f_a`` and ``f_b`` may be given in either order (they are sorted).

    Parameters
    ----------
    clearance : float or array_like
        Half clearance ``eps`` (m), >= 0.
    mass_ratio : float or array_like
        ``rho = m_a / m_b`` (-), in [0, 1].
    f_a, f_b : float or array_like
        Noncontact frequencies of the two impacting sides (Hz), >= 0.
    restitution : float or array_like
        Coefficient of restitution ``e`` (-), in [0, 1]. All array arguments broadcast.
    kappa, alpha, beta : float
        Constants of Eq. (28) (-); ``beta > 0``.
    e_knee, gamma_power : float
        Parameters of :func:`restitution_factor`.

    Returns
    -------
    float or ndarray
        ``C`` (m/s), the broadcast shape.

    Examples
    --------
    >>> round(decrement_gradient(1e-3, 1.0, 10.0, 15.0, 0.0), 9)
    0.011325826
    """
    eps = nonneg(clearance, "clearance")
    rho = unit(mass_ratio, "mass_ratio")
    fa = nonneg(f_a, "f_a")
    fb = nonneg(f_b, "f_b")
    k_ = float(nonneg(kappa, "kappa"))
    al = float(nonneg(alpha, "alpha"))
    be = float(positive(beta, "beta"))
    lo, hi = np.minimum(fa, fb), np.maximum(fa, fb)
    gam = restitution_factor(restitution, e_knee, gamma_power)
    spread = (hi**be - lo**be) ** (1.0 / be)
    return _out(k_ * eps * rho**al * spread * gam)


def impact_loss(
    stiffness: object, amplitude: object, C: object, freq_hz: object
) -> np.ndarray | float:
    r"""Quarter-cycle impact loss, Eq. (32).

    .. math:: E_{RL} = \frac{k\, a\, C}{4 f}

    From Eq. (31) with equal stiffnesses: ``4 E_RL = k (a1^2 - a2^2) / 2`` and
    ``a1 - a2 = C / f`` (Eq. 29), so ``a`` is the mean ``(a1 + a2) / 2`` of the cycle.

    Parameters
    ----------
    stiffness : float or array_like
        Equivalent stiffness ``k`` in the amplitude coordinate (N/m), >= 0.
    amplitude : float or array_like
        Mean overshoot ``a = (a1 + a2)/2`` of the cycle (m), >= 0.
    C : float or array_like
        Decrement gradient (m/s), >= 0.
    freq_hz : float or array_like
        Frequency of the cycle (Hz), > 0. All arguments broadcast together.

    Returns
    -------
    float or ndarray
        ``E_RL`` (J).

    Examples
    --------
    >>> round(impact_loss(1000.0, 0.01, 0.02, 10.0), 12)
    0.005
    """
    k = nonneg(stiffness, "stiffness")
    a = nonneg(amplitude, "amplitude")
    c = nonneg(C, "C")
    f = positive(freq_hz, "freq_hz")
    return _out(k * a * c / (4.0 * f))


@dataclass(frozen=True)
class ImpactCalibration:
    """Constants of Eq. (28) and of ``gamma_e``, with where they came from.

    Attributes
    ----------
    kappa, alpha, beta : float
        Constants of Eq. (28) (-).
    e_knee : float
        Restitution up to which ``gamma_e = 1`` (-).
    gamma_power : float
        Exponent of ``gamma_e`` above the knee (-).
    source : str
        Where the values come from (``"paper"``, a simulation id, a file).

    Examples
    --------
    >>> round(ImpactCalibration().decrement_gradient(1e-3, 1.0, 10.0, 15.0, 0.0), 9)
    0.011325826
    """

    kappa: float = 1.5
    alpha: float = 0.35
    beta: float = 1.3
    e_knee: float = 0.4
    gamma_power: float = 1.0
    source: str = "paper"

    def __post_init__(self) -> None:
        for name in ("kappa", "alpha", "beta", "e_knee", "gamma_power"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not math.isfinite(value)
            ):
                raise InputError(f"must be a finite number, got {value!r}", item=name)
            object.__setattr__(self, name, float(value))
        if self.kappa < 0 or self.alpha < 0 or self.gamma_power < 0:
            bad = next(k for k in ("kappa", "alpha", "gamma_power") if getattr(self, k) < 0)
            raise InputError(f"must be >= 0, got {getattr(self, bad)!r}", item=bad)
        if self.beta <= 0:
            raise InputError(f"must be > 0, got {self.beta!r}", item="beta")
        if not 0.0 <= self.e_knee < 1.0:
            raise InputError(f"must lie in [0, 1), got {self.e_knee!r}", item="e_knee")
        if not isinstance(self.source, str):
            raise InputError(f"must be a string, got {self.source!r}", item="source")

    def decrement_gradient(
        self, clearance: object, mass_ratio: object, f_a: object, f_b: object, restitution: object
    ) -> np.ndarray | float:
        """Eq. (28) with these constants; see :func:`decrement_gradient` (m/s)."""
        return decrement_gradient(
            clearance,
            mass_ratio,
            f_a,
            f_b,
            restitution,
            kappa=self.kappa,
            alpha=self.alpha,
            beta=self.beta,
            e_knee=self.e_knee,
            gamma_power=self.gamma_power,
        )

    def to_dict(self) -> dict[str, float | str]:
        """The calibration as a JSON-ready dict (the keys of the saved file)."""
        return asdict(self)


PAPER_IMPACT = ImpactCalibration()

_NUMERIC_KEYS = ("kappa", "alpha", "beta", "e_knee", "gamma_power")


def save_impact_calibration(cal: ImpactCalibration, path: str | os.PathLike[str]) -> Path:
    """Write a calibration as JSON, atomically, and return the path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "impact.json"
    >>> load_impact_calibration(save_impact_calibration(PAPER_IMPACT, p)) == PAPER_IMPACT
    True
    """
    if not isinstance(cal, ImpactCalibration):
        raise InputError("must be an ImpactCalibration", item="cal")
    return write_json(path, cal.to_dict())


def load_impact_calibration(path: str | os.PathLike[str]) -> ImpactCalibration:
    """Read a calibration written by :func:`save_impact_calibration`.

    The numeric keys ``kappa, alpha, beta, e_knee, gamma_power`` are required;
    ``source`` is optional (defaults to the file name); other keys (fit metadata)
    are ignored.

    Raises
    ------
    InputError
        Naming the file and the key, for an unreadable file, a missing key or an
        invalid value.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "impact.json"
    >>> text = '{"kappa": 1.0, "alpha": 0.3, "beta": 1.2, "e_knee": 0.4, "gamma_power": 2}'
    >>> _ = p.write_text(text)
    >>> load_impact_calibration(p).gamma_power
    2.0
    """
    name, data = _read_json(path)
    if not isinstance(data, dict):
        raise InputError("must hold a JSON object", file=name)
    return _from_json_object(ImpactCalibration, data, _NUMERIC_KEYS, name)


def _read_json(path: str | os.PathLike[str]) -> tuple[str, object]:
    """``(file name, parsed JSON)``; an unreadable file or bad JSON is an InputError."""
    name = os.fspath(path)
    try:
        return name, json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror})", file=name) from exc
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON ({exc.msg}, line {exc.lineno})", file=name) from exc


def _json_section(path: str | os.PathLike[str], key: str) -> tuple[str, dict | None]:
    """``(file name, the object under key)`` of a calibration file; None if absent."""
    name, data = _read_json(path)
    sec = data.get(key) if isinstance(data, dict) else None
    if sec is not None and not isinstance(sec, dict):
        raise InputError("must be a JSON object", file=name, item=key)
    return name, sec


def _from_json_object(cls, obj: dict, keys, name: str, prefix: str = "", catch=(InputError,)):
    """``cls(**obj[keys], source=...)``; errors name the file and ``prefix + item``."""
    values: dict[str, object] = {}
    for key in keys:
        if key not in obj:
            raise InputError("missing key", file=name, item=f"{prefix}{key}")
        values[key] = obj[key]
    values["source"] = obj.get("source", name)
    try:
        return cls(**values)
    except catch as exc:
        reason = exc.reason if isinstance(exc, InputError) else str(exc)
        item = exc.item if isinstance(exc, InputError) else None
        raise InputError(reason, file=name, item=f"{prefix}{item}" if prefix else item) from exc


# -- Amplitude-dependent impact decay (jointnet's extension of Eqs. 27-29) -------------
#
# Eq. (27) takes the envelope as straight. In the two-tip model of configuration 2 it is
# not quite: the decrement per cycle depends on a / eps (docs/theory.md, "Amplitude
# dependence of the impact decay"). The functions below give that dependence in the
# dimensionless variables in which the two-tip model's decays collapse.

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
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not math.isfinite(value)
            ):
                raise InputError(f"must be a finite number, got {value!r}", item=name)
            object.__setattr__(self, name, float(value))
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
            arr = np.array(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(arr)):
                raise InputError("must be finite numbers", item=name)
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
