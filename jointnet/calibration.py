"""Calibration of the decrement-gradient law, Eq. (28), against the two-cantilever model.

The paper's constants ``kappa = 1.5, alpha = 0.35, beta = 1.3`` were fitted to the
author's own time simulations (Fig. 11); they depend on the contact model
(docs/theory.md §R1). This module reproduces Fig. 11 with jointnet's event-driven
two-cantilever reference (:mod:`jointnet.sim.two_cantilever`): it sweeps the mass
ratio, the frequency difference, the clearance and the restitution, measures the
decrement gradient ``C`` of each simulated free decay, and fits the law's constants by
least squares on ``log C``.

Measurement of ``C`` (see ``docs/calibration.md``): both tips are released from rest at
``x0`` (default 20 mm); the positive peaks of the mass-centre displacement
``(m1 x1 + m2 x2) / (m1 + m2)`` are found with parabolic refinement; a straight line
(Eq. 27) is fitted to the peaks down to ``stop_fraction * x0`` (default 0.4, the
top 60 % of the decay, where the envelope is linear); ``C`` is minus its slope.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from jointnet.errors import InputError
from jointnet.laws import PAPER_IMPACT, ImpactCalibration, decrement_gradient
from jointnet.laws.impact import (
    GAP_CLOSING_CONSTANT,
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    gap_closing_parameter,
    pair_frequency,
    pair_offset_ratio,
)
from jointnet.model import frozen_array
from jointnet.sim.extract import (
    LinearEnvelopeFit,
    find_peaks,
    fit_linear_envelope,
    zero_crossings,
)
from jointnet.sim.two_cantilever import TwoCantilever, simulate_impact_events

__all__ = [
    "DecrementMeasurement",
    "SweepPoint",
    "CalibrationResult",
    "SWEEP_NAMES",
    "measure_decrement_gradient",
    "default_sweeps",
    "run_sweeps",
    "fit_impact_law",
    "calibrate",
    "plot_sweeps",
    "CycleDecrements",
    "measure_cycle_decrements",
    "AmplitudeFit",
    "fit_amplitude_law",
    "calibrate_amplitude_law",
    "TABLE_PHI",
    "TABLE_RATIO",
    "TABLE_S",
    "tabulate_amplitude_law",
    "plot_amplitude_table",
]

#: The four sweeps of Fig. 11, in the paper's order (a)-(d).
SWEEP_NAMES: tuple[str, ...] = ("mass", "frequency", "clearance", "restitution")

#: Baseline of the sweeps: tip a (10 Hz) and tip b (15 Hz), 1 kg each, eps = 1 mm, e = 0.
BASELINE = {"m1": 1.0, "m2": 1.0, "f1": 10.0, "f2": 15.0, "eps": 1e-3, "restitution": 0.0}


@dataclass(frozen=True)
class DecrementMeasurement:
    """A decrement gradient measured on one simulated free decay.

    Attributes
    ----------
    C : float
        Decrement gradient (m/s): minus the slope of the fitted envelope line.
    fit : LinearEnvelopeFit
        The line through the peaks (slope, intercept, R^2, number of peaks).
    peak_t, peak_value : ndarray, shape (k,)
        The fitted peaks of the mass-centre displacement (s, m).
    n_impacts : int
        Impacts in the simulated span.
    t_end : float
        Simulated span (s).
    """

    C: float
    fit: LinearEnvelopeFit
    peak_t: np.ndarray
    peak_value: np.ndarray
    n_impacts: int
    t_end: float


@dataclass(frozen=True)
class SweepPoint:
    """One simulation of a sweep and its measured ``C``.

    Attributes
    ----------
    sweep : str
        One of :data:`SWEEP_NAMES`.
    system : TwoCantilever
        The simulated pair.
    C : float
        Measured decrement gradient (m/s).
    r2 : float
        R^2 of the envelope line (-).
    n_peaks : int
        Peaks in the fit.
    """

    sweep: str
    system: TwoCantilever
    C: float
    r2: float
    n_peaks: int

    def law_arguments(self) -> tuple[float, float, float, float, float]:
        """``(clearance, mass_ratio, f_a, f_b, restitution)`` for Eq. (28)."""
        s = self.system
        return (
            s.eps,
            min(s.m1, s.m2) / max(s.m1, s.m2),
            min(s.f1, s.f2),
            max(s.f1, s.f2),
            s.restitution,
        )


@dataclass(frozen=True)
class CalibrationResult:
    """Fitted constants of Eq. (28) and how well they reproduce the simulations.

    Attributes
    ----------
    calibration : ImpactCalibration
        The fitted constants.
    points : tuple of SweepPoint
        The simulations fitted.
    log_residuals : ndarray, shape (n,)
        ``ln C_law - ln C_sim`` per point with the fitted constants (-).
    paper_log_residuals : ndarray, shape (n,)
        The same with the paper's constants (-).
    x0 : float
        Initial displacement of the simulations (m).
    stop_fraction : float
        Lower end of the envelope fit, as a fraction of ``x0`` (-).
    """

    calibration: ImpactCalibration
    points: tuple[SweepPoint, ...]
    log_residuals: np.ndarray
    paper_log_residuals: np.ndarray
    x0: float
    stop_fraction: float

    @property
    def rms_log_residual(self) -> float:
        """Root-mean-square of :attr:`log_residuals` (-)."""
        return float(np.sqrt(np.mean(self.log_residuals**2)))

    @property
    def max_abs_log_residual(self) -> float:
        """Largest ``|ln C_law - ln C_sim|`` (-)."""
        return float(np.max(np.abs(self.log_residuals)))

    def summary(self) -> dict[str, object]:
        """JSON-ready summary: fitted and paper constants, residuals, the points."""
        cal = self.calibration
        return {
            "fitted": cal.to_dict(),
            "paper": PAPER_IMPACT.to_dict(),
            "rms_log_residual": self.rms_log_residual,
            "max_abs_log_residual": self.max_abs_log_residual,
            "paper_rms_log_residual": float(np.sqrt(np.mean(self.paper_log_residuals**2))),
            "sim_over_paper_law": {
                "min": float(np.exp(-np.max(self.paper_log_residuals))),
                "max": float(np.exp(-np.min(self.paper_log_residuals))),
            },
            "x0_m": self.x0,
            "stop_fraction": self.stop_fraction,
            "points": [
                {
                    "sweep": p.sweep,
                    "m1": p.system.m1,
                    "m2": p.system.m2,
                    "f1": p.system.f1,
                    "f2": p.system.f2,
                    "eps": p.system.eps,
                    "restitution": p.system.restitution,
                    "C": p.C,
                    "r2": p.r2,
                    "n_peaks": p.n_peaks,
                    "C_fitted_law": p.C * math.exp(r),
                }
                for p, r in zip(self.points, self.log_residuals, strict=True)
            ],
        }


def _peaks_fit(system: TwoCantilever, x0: float, t_end: float, stop_fraction: float):
    h = simulate_impact_events(system, x0, t_end)
    pk = find_peaks(h.t, h.mass_centre(system))
    keep = pk.value >= stop_fraction * x0
    # Only the leading run of peaks above the level: the envelope is monotone.
    if not np.all(keep):
        keep[int(np.argmin(keep)) :] = False
    return h, pk.t[keep], pk.value[keep]


def measure_decrement_gradient(
    system: TwoCantilever,
    x0: float = 0.02,
    *,
    max_cycles: int = 60,
    stop_fraction: float = 0.4,
) -> DecrementMeasurement:
    """Decrement gradient ``C`` of one simulated free decay (the Eq. 27 slope).

    .. math::

        \\hat x_k \\approx a_0 - C\\, t_k

    over the positive peaks ``x_k >= stop_fraction * x0`` of the mass-centre
    displacement, both tips released from rest at ``x0``.

    A pilot run of 6 cycles estimates ``C`` and sizes the main run to reach the stop
    level (at most ``max_cycles`` cycles of the stuck pair's frequency).

    Parameters
    ----------
    system : TwoCantilever
        The pair (masses kg, frequencies Hz, eps m, restitution).
    x0 : float, optional
        Initial displacement of both tips (m), >> eps.
    max_cycles : int, optional
        Longest simulated span, in cycles.
    stop_fraction : float, optional
        The fit uses the peaks down to this fraction of ``x0`` (-), in (0, 1).

    Returns
    -------
    DecrementMeasurement

    Examples
    --------
    >>> s = TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3)
    >>> m = measure_decrement_gradient(s, 0.02, max_cycles=12, stop_fraction=0.7)
    >>> 0.005 < m.C < 0.007 and m.fit.r2 > 0.999
    True
    """
    if not (x0 > system.eps and math.isfinite(x0)):
        raise InputError("must be finite and larger than eps", item="x0")
    if not 0.0 < stop_fraction < 1.0:
        raise InputError("must be in (0, 1)", item="stop_fraction")
    f_c = math.sqrt((system.k1 + system.k2) / (system.m1 + system.m2)) / (2.0 * math.pi)
    t_max = max_cycles / f_c
    _, tp, vp = _peaks_fit(system, x0, min(6.0 / f_c, t_max), stop_fraction)
    t_end = t_max
    if tp.size >= 3:
        c0 = fit_linear_envelope(tp, vp).slope_c
        if c0 > 0.0:
            t_end = min(t_max, 1.25 * (1.0 - stop_fraction) * x0 / c0 + 2.0 / f_c)
    h, tp, vp = _peaks_fit(system, x0, t_end, stop_fraction)
    if tp.size < 4:
        raise InputError(
            f"only {tp.size} envelope peaks above {stop_fraction} x0 in {t_end:.3g} s",
            item="system",
        )
    fit = fit_linear_envelope(tp, vp)
    return DecrementMeasurement(
        C=fit.slope_c,
        fit=fit,
        peak_t=frozen_array(tp),
        peak_value=frozen_array(vp),
        n_impacts=int(h.impact_times.size),
        t_end=float(t_end),
    )


def default_sweeps(quick: bool = False) -> list[tuple[str, TwoCantilever]]:
    """The four sweeps of Fig. 11 about :data:`BASELINE`.

    Full: (a) mass ratio 0.1-1 (the lighter tip is the 10 Hz one), (b) frequency
    difference 1-10 Hz above f_a = 10 Hz and 1-7.5 Hz above f_a = 5 Hz (two series, so
    that ``beta`` is determined), (c) eps = 0.25-2 mm, (d) e = 0-0.9. Quick: two points
    per sweep.

    Returns
    -------
    list of (sweep name, TwoCantilever)
    """
    b = BASELINE
    if quick:
        rhos, fbs, fbs5, epss, es = [0.3, 1.0], [12.0, 15.0], [], [0.5e-3, 1e-3], [0.0, 0.6]
    else:
        rhos = [0.1, 0.2, 0.35, 0.5, 0.7, 1.0]
        fbs = [11.0, 12.0, 13.5, 15.0, 17.5, 20.0]
        fbs5 = [6.0, 7.5, 10.0, 12.5]
        epss = [0.25e-3, 0.5e-3, 1e-3, 1.5e-3, 2e-3]
        es = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    out: list[tuple[str, TwoCantilever]] = []
    for r in rhos:
        out.append(("mass", TwoCantilever(**{**b, "m1": r * b["m2"]})))
    for fb in fbs:
        out.append(("frequency", TwoCantilever(**{**b, "f2": fb})))
    for fb in fbs5:
        out.append(("frequency", TwoCantilever(**{**b, "f1": 5.0, "f2": fb})))
    for ep in epss:
        out.append(("clearance", TwoCantilever(**{**b, "eps": ep})))
    for e in es:
        out.append(("restitution", TwoCantilever(**{**b, "restitution": e})))
    return out


def _measure_one(args: tuple[str, TwoCantilever, float, int, float]) -> SweepPoint:
    name, system, x0, max_cycles, stop_fraction = args
    m = measure_decrement_gradient(system, x0, max_cycles=max_cycles, stop_fraction=stop_fraction)
    return SweepPoint(sweep=name, system=system, C=m.C, r2=m.fit.r2, n_peaks=m.fit.n)


def run_sweeps(
    sweeps: Sequence[tuple[str, TwoCantilever]],
    x0: float = 0.02,
    *,
    max_cycles: int = 60,
    stop_fraction: float = 0.4,
    workers: int = 1,
    progress=None,
) -> tuple[SweepPoint, ...]:
    """Measure ``C`` for every system of ``sweeps`` (in parallel with ``workers > 1``);
    ``progress(done, total)`` after each simulation."""
    jobs = [(name, s, x0, max_cycles, stop_fraction) for name, s in sweeps]
    out = []
    if workers > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for pt in pool.map(_measure_one, jobs):
                out.append(pt)
                if progress is not None:
                    progress(len(out), len(jobs))
        return tuple(out)
    for j in jobs:
        out.append(_measure_one(j))
        if progress is not None:
            progress(len(out), len(jobs))
    return tuple(out)


def _law(params: np.ndarray, args: np.ndarray, e_knee: float) -> np.ndarray:
    log_kappa, alpha, beta, power = params
    return np.asarray(
        decrement_gradient(
            args[:, 0],
            args[:, 1],
            args[:, 2],
            args[:, 3],
            args[:, 4],
            kappa=math.exp(log_kappa),
            alpha=alpha,
            beta=beta,
            e_knee=e_knee,
            gamma_power=power,
        )
    )


def fit_impact_law(
    points: Sequence[SweepPoint],
    *,
    x0: float = 0.02,
    stop_fraction: float = 0.4,
    source: str = "jointnet calibrate-impact",
) -> CalibrationResult:
    """Least-squares fit of Eq. (28) to measured decrement gradients, on ``log C``.

    .. math::

        \\min_{\\kappa,\\alpha,\\beta,e_k,p} \\sum_i
        \\left[\\ln C(\\varepsilon_i, \\rho_i, f_{a,i}, f_{b,i}, e_i) - \\ln C_i\\right]^2

    ``e_knee`` (where ``gamma_e`` is not smooth) is searched on a grid of step 0.025
    in [0, 0.85]; the other four by bounded trust-region least squares at each knee.

    Parameters
    ----------
    points : sequence of SweepPoint
        Measured ``C`` (m/s) with their systems.
    x0, stop_fraction : float
        Recorded in the result (how ``C`` was measured).
    source : str
        ``source`` of the returned :class:`ImpactCalibration`.

    Returns
    -------
    CalibrationResult
    """
    if len(points) < 3:
        raise InputError("needs at least 3 sweep points", item="points")
    args = np.array([p.law_arguments() for p in points], dtype=float)
    log_c = np.log([p.C for p in points])
    if not np.all(np.isfinite(log_c)):
        raise InputError("every measured C must be > 0", item="points")
    lo = np.array([-20.0, 0.0, 0.2, 0.0])
    hi = np.array([20.0, 3.0, 6.0, 10.0])
    start = np.array([math.log(PAPER_IMPACT.kappa), PAPER_IMPACT.alpha, PAPER_IMPACT.beta, 1.0])
    best = None
    for knee in np.arange(0.0, 0.85 + 1e-9, 0.025):
        res = least_squares(
            lambda p, knee=knee: np.log(_law(p, args, knee)) - log_c,
            start,
            bounds=(lo, hi),
            x_scale=np.array([1.0, 0.1, 0.1, 0.5]),
        )
        if best is None or res.cost < best[0].cost - 1e-15:
            best = (res, float(knee))
    assert best is not None
    res, knee = best
    cal = ImpactCalibration(
        kappa=float(math.exp(res.x[0])),
        alpha=float(res.x[1]),
        beta=float(res.x[2]),
        e_knee=knee,
        gamma_power=float(res.x[3]),
        source=source,
    )
    fitted = np.log(np.asarray(cal.decrement_gradient(*args.T))) - log_c
    paper = np.log(np.asarray(PAPER_IMPACT.decrement_gradient(*args.T))) - log_c
    return CalibrationResult(
        calibration=cal,
        points=tuple(points),
        log_residuals=frozen_array(fitted),
        paper_log_residuals=frozen_array(paper),
        x0=float(x0),
        stop_fraction=float(stop_fraction),
    )


def calibrate(
    quick: bool = False, *, workers: int = 1, x0: float = 0.02, progress=None
) -> CalibrationResult:
    """Run the Fig. 11 sweeps and fit Eq. (28): the ``calibrate-impact`` command's work.

    Quick mode: two points per sweep, at most 12 cycles, fit down to 0.7 x0 -- a few
    seconds, for tests. Full: 31 simulations, at most 60 cycles, fit down to 0.4 x0.
    """
    max_cycles, stop = (12, 0.7) if quick else (60, 0.4)
    sweeps = default_sweeps(quick)
    points = run_sweeps(
        sweeps, x0, max_cycles=max_cycles, stop_fraction=stop, workers=workers,
        progress=progress,
    )  # fmt: skip
    mode = "quick" if quick else "full"
    source = (
        f"jointnet calibrate-impact ({mode}): {len(points)} event-driven two-cantilever "
        f"simulations, x0 = {x0 * 1e3:g} mm, C from the mass-centre peak envelope "
        f"down to {stop:g} x0"
    )
    return fit_impact_law(points, x0=x0, stop_fraction=stop, source=source)


def plot_sweeps(result: CalibrationResult, directory: str | os.PathLike[str]) -> list[Path]:
    """Write ``calibration_<sweep>.png`` for the four sweeps: simulations, fitted and paper law.

    Returns the written paths. Needs matplotlib (no backend is chosen: a ``Figure`` each).
    """
    from matplotlib.figure import Figure

    from jointnet._atomic import save_figure

    directory = Path(directory)
    written: list[Path] = []
    xlabels = {
        "mass": ("mass ratio rho = m_a / m_b (-)", lambda a: a[:, 1]),
        "frequency": ("frequency difference f_b - f_a (Hz)", lambda a: a[:, 3] - a[:, 2]),
        "clearance": ("half clearance eps (mm)", lambda a: a[:, 0] * 1e3),
        "restitution": ("coefficient of restitution e (-)", lambda a: a[:, 4]),
    }
    cal = result.calibration
    for k, name in enumerate(SWEEP_NAMES):
        pts = [p for p in result.points if p.sweep == name]
        if not pts:
            continue
        args = np.array([p.law_arguments() for p in pts])
        label, xfun = xlabels[name]
        fig = Figure(figsize=(5.0, 3.6), dpi=90)
        ax = fig.subplots()
        series = sorted({float(a) for a in args[:, 2]}) if name == "frequency" else [None]
        for j, fa in enumerate(series):
            sim_style: dict[str, Any] = {"color": f"C{2 * j}", "marker": "o", "linestyle": "none"}
            fit_style: dict[str, Any] = {"color": f"C{2 * j}", "linestyle": "-"}
            paper_style: dict[str, Any] = {"color": f"C{2 * j + 1}", "linestyle": "--"}
            sel = np.ones(len(pts), bool) if fa is None else args[:, 2] == fa
            a = args[sel]
            order = np.argsort(xfun(a))
            a = a[order]
            x = xfun(a)
            c_sim = np.array([p.C for p in pts])[sel][order]
            # A dense line through the sweep: interpolate every law argument along it.
            idx = np.linspace(0, len(a) - 1, 200)
            dense = np.array([np.interp(idx, np.arange(len(a)), a[:, j]) for j in range(5)]).T
            xd = xfun(dense)
            tag = "" if fa is None else f", f_a = {fa:g} Hz"
            ax.plot(x, c_sim * 1e3, label=f"simulation{tag}", **sim_style)
            ax.plot(
                xd,
                np.asarray(cal.decrement_gradient(*dense.T)) * 1e3,
                **fit_style,
                label=f"fitted Eq. (28){tag}",
            )
            ax.plot(
                xd,
                np.asarray(PAPER_IMPACT.decrement_gradient(*dense.T)) * 1e3,
                **paper_style,
                label=f"paper Eq. (28){tag}",
            )
        ax.set_xlabel(label)
        ax.set_ylabel("decrement gradient C (mm/s)")
        ax.set_title(f"Fig. 11{'abcd'[k]}: C vs {name}")
        ax.set_ylim(bottom=0.0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        written.append(save_figure(fig, directory / f"calibration_{name}.png"))
    return written


# -- The amplitude law (jointnet's extension of Eqs. 27-29, docs/theory.md) -----------


@dataclass(frozen=True)
class CycleDecrements:
    """Per-cycle decrements and frequencies of one undamped simulated decay.

    Attributes
    ----------
    system : TwoCantilever
        The simulated pair.
    s, D : ndarray, shape (k,)
        Gap-closing parameter at the cycle's mean peak and the peak drop of the cycle
        over ``eps q`` (-): what ``G(s)`` of the amplitude law predicts.
    s_f, H : ndarray, shape (j,)
        The same at the mean peak of each zero-crossing cycle, and
        ``(1 - f / f_c) a / (q eps)`` (-): what ``H(s)`` predicts.
    """

    system: TwoCantilever
    s: np.ndarray
    D: np.ndarray
    s_f: np.ndarray
    H: np.ndarray


def measure_cycle_decrements(
    system: TwoCantilever, x0: float = 0.02, *, max_cycles: int = 1500, skip: int = 2
) -> CycleDecrements:
    r"""Per-cycle decrement and frequency of a decay from ``x0`` until impacts stop.

    .. math::

        D_k = \frac{p_{k-1} - p_k}{\varepsilon q}, \quad
        H_j = \left(1 - \frac{f_j}{f_c}\right)\frac{\bar p_j}{q \varepsilon}

    on the mass-centre peaks ``p_k`` (both tips released from rest at ``x0``, no
    structural damping) and the zero-crossing cycles ``f_j``; the first ``skip``
    cycles (the release transient) are left out.

    Parameters
    ----------
    system : TwoCantilever
    x0 : float
        Release displacement (m), > eps.
    max_cycles : int
        Longest span in cycles of the stuck pair.
    skip : int
        Leading cycles dropped.

    Returns
    -------
    CycleDecrements
    """
    if not (x0 > system.eps and math.isfinite(x0)):
        raise InputError("must be finite and larger than eps", item="x0")
    m1, f1, m2, f2, eps = system.m1, system.f1, system.m2, system.f2, system.eps
    q = pair_offset_ratio(m1, f1, m2, f2)
    f_c = pair_frequency(m1, f1, m2, f2)
    # Per cycle a / eps falls by q G(s) with G >= about 0.6 K s^(-1/3) above the
    # threshold (K s^(-1/3) is the large-s limit): this bounds the cycles to the end.
    s0 = float(gap_closing_parameter(x0, eps, m1, f1, m2, f2))
    g_low = 0.6 * GAP_CLOSING_CONSTANT * max(s0, 1.0) ** (-1.0 / 3.0)
    n = min(max_cycles, (x0 / eps) / (q * g_low) + 30.0)
    h = simulate_impact_events(system, x0, n / f_c, dt_out=1.0 / (64.0 * max(f1, f2)))
    mt = m1 + m2
    x = (m1 * np.asarray(h.x1) + m2 * np.asarray(h.x2)) / mt
    v = (m1 * np.asarray(h.v1) + m2 * np.asarray(h.v2)) / mt
    pk = find_peaks(np.asarray(h.t), x)
    p = np.concatenate(([x0], pk.value))
    tp = np.concatenate(([0.0], pk.t))
    mean = 0.5 * (p[1:] + p[:-1])
    s = np.asarray(gap_closing_parameter(np.abs(mean), eps, m1, f1, m2, f2))
    D = -np.diff(p) / (eps * q)
    tc = zero_crossings(np.asarray(h.t), x, v, direction="up")
    f = 1.0 / np.diff(tc)
    pm = 0.5 * (np.interp(tc[1:], tp, p) + np.interp(tc[:-1], tp, p))
    s_f = np.asarray(gap_closing_parameter(np.abs(pm), eps, m1, f1, m2, f2))
    H = (1.0 - f / f_c) * pm / (q * eps)
    return CycleDecrements(
        system=system,
        s=frozen_array(s[skip:]),
        D=frozen_array(D[skip:]),
        s_f=frozen_array(s_f[skip:]),
        H=frozen_array(H[skip:]),
    )


@dataclass(frozen=True)
class AmplitudeFit:
    """The fitted amplitude law and how well it reproduces the per-cycle data.

    Attributes
    ----------
    law : ImpactAmplitudeLaw
    s_min : float
        Cycles with ``s >= s_min`` were fitted (-).
    rms_rel, max_rel : float
        Of ``G_law / D - 1`` over the fitted cycles (-).
    rms_H, max_H : float
        Of ``H_law - H`` (-).
    n_cycles : int
        Fitted cycles (decrement).
    """

    law: ImpactAmplitudeLaw
    s_min: float
    rms_rel: float
    max_rel: float
    rms_H: float
    max_H: float
    n_cycles: int

    def summary(self) -> dict[str, object]:
        """JSON-ready: the law and the residuals."""
        return {
            **self.law.to_dict(),
            "fit_s_min": self.s_min,
            "fit_rms_rel_decrement": self.rms_rel,
            "fit_max_rel_decrement": self.max_rel,
            "fit_rms_H": self.rms_H,
            "fit_max_H": self.max_H,
            "fit_n_cycles": self.n_cycles,
        }


def fit_amplitude_law(
    records: Sequence[CycleDecrements], *, s_min: float = 1.0, source: str = "jointnet"
) -> AmplitudeFit:
    r"""Least-squares fit of ``G(s)`` and ``H(s)`` of :class:`ImpactAmplitudeLaw`.

    .. math::

        \min_{b,m,s_t,n} \sum_k \left[\frac{G(s_k)}{D_k} - 1\right]^2, \qquad
        \min_{h_0,h_1,s_h} \sum_j \left[H(s_j) - H_j\right]^2

    over the cycles with ``s >= s_min`` of records with ``e = 0`` (restitution enters
    through ``gamma_e`` of Eq. 28's calibration).

    Parameters
    ----------
    records : sequence of CycleDecrements
    s_min : float
        Smallest ``s`` fitted (-); below it the gap-closing threshold scatters.
    source : str
        ``source`` of the law.

    Returns
    -------
    AmplitudeFit
    """
    rec = [r for r in records if r.system.restitution == 0.0]
    if not rec:
        raise InputError("needs records with restitution 0", item="records")
    s = np.concatenate([np.asarray(r.s) for r in rec])
    D = np.concatenate([np.asarray(r.D) for r in rec])
    sf = np.concatenate([np.asarray(r.s_f) for r in rec])
    H = np.concatenate([np.asarray(r.H) for r in rec])
    sel = (s >= s_min) & (D > 0.0)
    s, D = s[sel], D[sel]
    self_ = (sf >= s_min) & np.isfinite(H)
    sf, H = sf[self_], H[self_]
    if s.size < 8 or sf.size < 4:
        raise InputError("too few cycles above s_min", item="records")

    def g_res(p: np.ndarray) -> np.ndarray:
        law = ImpactAmplitudeLaw(
            b=math.exp(p[0]), m=p[1], s_t=math.exp(p[2]), n=p[3], h0=0.0, h1=0.0, s_h=1.0
        )
        return np.asarray(law.shape(s)) / D - 1.0

    rg = least_squares(g_res, [0.0, 0.6, -0.7, 0.6], bounds=([-10, 0.05, -8, 0.1], [10, 5, 3, 20]))

    def h_res(p: np.ndarray) -> np.ndarray:
        return p[0] + p[1] * np.log(sf / math.exp(p[2])) ** 2 - H

    rh = least_squares(h_res, [0.3, 0.02, 0.0], bounds=([-2.0, 0.0, -3.0], [2.0, 2.0, 3.0]))
    law = ImpactAmplitudeLaw(
        b=float(math.exp(rg.x[0])),
        m=float(rg.x[1]),
        s_t=float(math.exp(rg.x[2])),
        n=float(rg.x[3]),
        h0=float(rh.x[0]),
        h1=float(rh.x[1]),
        s_h=float(math.exp(rh.x[2])),
        source=source,
    )
    eg, eh = g_res(rg.x), h_res(rh.x)
    return AmplitudeFit(
        law=law,
        s_min=float(s_min),
        rms_rel=float(np.sqrt(np.mean(eg**2))),
        max_rel=float(np.max(np.abs(eg))),
        rms_H=float(np.sqrt(np.mean(eh**2))),
        max_H=float(np.max(np.abs(eh))),
        n_cycles=int(s.size),
    )


def _cycles_one(args: tuple[TwoCantilever, float]) -> CycleDecrements:
    return measure_cycle_decrements(args[0], args[1])


def calibrate_amplitude_law(
    quick: bool = False, *, workers: int = 1, x0: float = 0.02, s_min: float = 1.0
) -> AmplitudeFit:
    """Run the ``e = 0`` systems of the Fig. 11 sweeps to the end and fit the law.

    Full: 22 simulations (the mass, frequency and clearance sweeps and the baseline),
    about 40 s on 2 cores. Quick: the 6 ``e = 0`` systems of the quick sweeps.
    """
    systems = []
    for _name, sys_ in default_sweeps(quick):
        if sys_.restitution == 0.0 and sys_ not in systems:
            systems.append(sys_)
    jobs = [(sys_, x0) for sys_ in systems]
    if workers > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            recs = list(pool.map(_cycles_one, jobs))
    else:
        recs = [_cycles_one(j) for j in jobs]
    source = (
        f"jointnet calibrate_amplitude_law ({'quick' if quick else 'full'}): "
        f"{len(recs)} undamped two-cantilever decays from x0 = {x0 * 1e3:g} mm, "
        f"cycles with s >= {s_min:g}"
    )
    return fit_amplitude_law(recs, s_min=s_min, source=source)


#: Grid of the amplitude table: mass fraction of the lower-frequency side (-).
TABLE_PHI: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
#: Grid of the amplitude table: frequency ratio f_low / f_high (-).
TABLE_RATIO: tuple[float, ...] = (0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
#: Grid of the amplitude table: gap-closing parameter s (-), log-spaced 0.2-200.
TABLE_S: tuple[float, ...] = tuple(float(v) for v in np.geomspace(0.2, 200.0, 61))


def _table_system(phi: float, ratio: float) -> TwoCantilever:
    # Scale-free: only phi, ratio and x0/eps matter (checked in test_calibration.py);
    # the low side is 10 Hz, the pair weighs 2 kg, eps = 1 mm.
    return TwoCantilever(m1=2.0 * phi, m2=2.0 * (1.0 - phi), f1=10.0, f2=10.0 / ratio, eps=1e-3)


def _curve_on_grid(rec: CycleDecrements, s_grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A record's ``D(s)`` and ``H(s)`` on ``s_grid`` (0 below its last impact cycle)."""
    s, D = np.asarray(rec.s)[::-1], np.asarray(rec.D)[::-1]
    sf, H = np.asarray(rec.s_f)[::-1], np.asarray(rec.H)[::-1]
    # s falls monotonically along the decay; once impacts stop, D is ~0 and s stalls
    keep = np.concatenate(([True], np.diff(s) > 0))
    s, D = s[keep], D[keep]
    keep = np.concatenate(([True], np.diff(sf) > 0)) & np.isfinite(H)
    sf, H = sf[keep], H[keep]
    ls = np.log(s_grid)
    g = np.interp(ls, np.log(s), D, left=0.0, right=np.nan)
    h = np.interp(ls, np.log(sf), H, left=np.nan, right=np.nan)
    # above the simulated range: the derived large-s law for G, H held at its last value
    top = ~np.isfinite(g)
    g[top] = D[-1] * (s_grid[top] / s[-1]) ** (-1.0 / 3.0)
    h[s_grid > sf[-1]] = H[-1]
    h[s_grid < sf[0]] = H[0]
    return g, h


def tabulate_amplitude_law(
    *,
    phi: Sequence[float] = TABLE_PHI,
    ratio: Sequence[float] = TABLE_RATIO,
    s: Sequence[float] = TABLE_S,
    x0_over_eps: float = 50.0,
    workers: int = 1,
) -> ImpactAmplitudeTable:
    """Tabulate ``G`` and ``H`` of the two-tip model (e = 0) on a regular grid.

    One undamped decay per ``(phi, ratio)`` node, released from ``x0_over_eps`` clearances
    and run until the impacts stop (:func:`measure_cycle_decrements`); its per-cycle
    ``D`` and ``H`` are interpolated onto the ``s`` grid (linear in ``ln s``). The grid
    is regular and generic: no configuration is a node of it.

    Returns
    -------
    ImpactAmplitudeTable
    """
    phis, ratios, s_grid = (np.asarray(v, dtype=float) for v in (phi, ratio, s))
    jobs = [(_table_system(p, r), x0_over_eps * 1e-3) for p in phis for r in ratios]
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            recs = list(pool.map(_cycles_one, jobs))
    else:
        recs = [_cycles_one(j) for j in jobs]
    G = np.empty((phis.size, ratios.size, s_grid.size))
    H = np.empty_like(G)
    for k, rec in enumerate(recs):
        i, j = divmod(k, ratios.size)
        G[i, j], H[i, j] = _curve_on_grid(rec, s_grid)
    source = (
        f"jointnet tabulate_amplitude_law: {len(recs)} undamped two-cantilever decays "
        f"(e = 0) on phi x f_low/f_high = {phis.size} x {ratios.size} nodes, "
        f"from x0 = {x0_over_eps:g} eps"
    )
    return ImpactAmplitudeTable(phi=phis, ratio=ratios, s=s_grid, G=G, H=H, source=source)


def plot_amplitude_table(
    table: ImpactAmplitudeTable, directory: str | os.PathLike[str]
) -> list[Path]:
    """Write ``calibration_amplitude.png``: ``G(s)`` and ``H(s)`` of the table.

    Curves for ``phi = 0.2, 0.5, 0.8`` at ``r_f = 0.6`` and for ``r_f = 0.4, 0.6, 0.9``
    at ``phi = 0.5``, with the derived large-``s`` limit ``K s^(-1/3)``. Needs matplotlib.
    """
    from matplotlib.figure import Figure

    from jointnet._atomic import save_figure
    from jointnet.laws.impact import GAP_CLOSING_CONSTANT

    s = np.asarray(table.s)
    fig = Figure(figsize=(9.0, 3.6), dpi=90)
    ax_g, ax_h = fig.subplots(1, 2)
    picks = [(0.2, 0.6), (0.5, 0.6), (0.8, 0.6), (0.5, 0.4), (0.5, 0.9)]
    for k, (phi, rf) in enumerate(picks):
        # a pair with these shape variables (the table depends on nothing else)
        sys_ = _table_system(phi, rf)
        _, g, h = table.curves(sys_.m1, sys_.f1, sys_.m2, sys_.f2)
        style = {"color": f"C{k}", "label": f"phi = {phi:g}, f_low/f_high = {rf:g}"}
        ax_g.plot(s, g, **style)
        ax_h.plot(s, h, **style)
    ax_g.plot(s, GAP_CLOSING_CONSTANT * s ** (-1.0 / 3.0), "k--", lw=0.8, label="K s^(-1/3)")
    for ax, name in (
        (ax_g, "G = peak drop per cycle / (eps q)"),
        (ax_h, "H = (1 - f/f_c) a / (q eps)"),
    ):
        ax.set_xscale("log")
        ax.set_xlabel("gap-closing parameter s (-)")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    ax_g.set_ylim(0.0, 4.0)
    ax_h.set_ylim(0.0, 1.0)
    ax_g.legend(fontsize=6)
    fig.suptitle("two-tip impact decay, e = 0: tabulated amplitude law", fontsize=9)
    fig.tight_layout()
    out = [save_figure(fig, Path(directory) / "calibration_amplitude.png")]
    return out
