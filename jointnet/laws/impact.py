"""Impact loss of a joint with clearance: Eqs. (26)-(32).

The impact damping of a clearance joint gives a linear free-decay envelope
``a = a0 - C t`` (Eq. 27). The decrement gradient ``C`` is the empirical law of
Eq. (28), whose constants the author fitted to his own time simulations (Fig. 11):
they are model-dependent (docs/theory.md §R1), so they travel as an
:class:`ImpactCalibration` that can be saved and loaded as JSON.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from jointnet._atomic import write_json
from jointnet._validate import nonneg, positive, real, unit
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
            object.__setattr__(self, name, real(getattr(self, name), name))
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


# The amplitude law (jointnet's extension of Eqs. 27-29) lives in
# jointnet.laws.impact_amplitude; its names are importable from here as before.
from jointnet.laws.impact_amplitude import (  # noqa: E402
    AMPLITUDE_LAW_KEY,
    AMPLITUDE_TABLE_KEY,
    GAP_CLOSING_CONSTANT,
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    gap_closing_parameter,
    load_amplitude_law,
    load_amplitude_table,
    pair_frequency,
    pair_offset_ratio,
    pair_shape_variables,
)
