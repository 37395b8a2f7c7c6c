"""Calibration of the decrement-gradient law, Eq. (28), against the two-cantilever model.

The paper's constants ``kappa = 1.5, alpha = 0.35, beta = 1.3`` were fitted to the
author's own time simulations (Fig. 11); they depend on the contact model
(physics.md §1). This module reproduces Fig. 11 with jointnet's event-driven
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

import numpy as np
from scipy.optimize import least_squares

from jointnet.errors import InputError
from jointnet.laws import PAPER_IMPACT, ImpactCalibration, decrement_gradient
from jointnet.model import frozen_array
from jointnet.sim.extract import LinearEnvelopeFit, find_peaks, fit_linear_envelope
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
) -> tuple[SweepPoint, ...]:
    """Measure ``C`` for every system of ``sweeps`` (in parallel with ``workers > 1``)."""
    jobs = [(name, s, x0, max_cycles, stop_fraction) for name, s in sweeps]
    if workers > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            return tuple(pool.map(_measure_one, jobs))
    return tuple(_measure_one(j) for j in jobs)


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


def calibrate(quick: bool = False, *, workers: int = 1, x0: float = 0.02) -> CalibrationResult:
    """Run the Fig. 11 sweeps and fit Eq. (28): the ``calibrate-impact`` command's work.

    Quick mode: two points per sweep, at most 12 cycles, fit down to 0.7 x0 -- a few
    seconds, for tests. Full: 31 simulations, at most 60 cycles, fit down to 0.4 x0.
    """
    max_cycles, stop = (12, 0.7) if quick else (60, 0.4)
    sweeps = default_sweeps(quick)
    points = run_sweeps(sweeps, x0, max_cycles=max_cycles, stop_fraction=stop, workers=workers)
    mode = "quick" if quick else "full"
    source = (
        f"jointnet calibrate-impact ({mode}): {len(points)} event-driven two-cantilever "
        f"simulations, x0 = {x0 * 1e3:g} mm, C from the mass-centre peak envelope "
        f"down to {stop:g} x0"
    )
    return fit_impact_law(points, x0=x0, stop_fraction=stop, source=source)


def plot_sweeps(result: CalibrationResult, directory: str | os.PathLike[str]) -> list[Path]:
    """Write ``calibration_<sweep>.png`` for the four sweeps: simulations, fitted and paper law.

    Returns the written paths. Needs matplotlib (Agg backend).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
        fig, ax = plt.subplots(figsize=(5.0, 3.6), dpi=90)
        series = sorted({float(a) for a in args[:, 2]}) if name == "frequency" else [None]
        for j, fa in enumerate(series):
            sim_style = {"color": f"C{2 * j}", "marker": "o", "linestyle": "none"}
            fit_style = {"color": f"C{2 * j}", "linestyle": "-"}
            paper_style = {"color": f"C{2 * j + 1}", "linestyle": "--"}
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
        plt.close(fig)
    return written
