"""Fits of the impact laws to the measured decays: Eq. (28)'s constants and the
amplitude law (jointnet's extension of Eqs. 27-29, docs/theory.md), fitted or tabulated.

:func:`calibrate` runs the Fig. 11 sweeps (:mod:`jointnet.calibration.measure`) and fits
``kappa, alpha, beta`` by least squares on ``log C`` (:func:`fit_impact_law`);
:func:`calibrate_amplitude_law` and :func:`tabulate_amplitude_law` do the same for the
amplitude law.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from jointnet.calibration.measure import (
    CycleDecrements,
    SweepPoint,
    default_sweeps,
    measure_cycle_decrements,
    run_sweeps,
)
from jointnet.errors import InputError
from jointnet.laws import PAPER_IMPACT, ImpactCalibration, decrement_gradient
from jointnet.laws.impact import (
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
)
from jointnet.model import frozen_array
from jointnet.sim.two_cantilever import TwoCantilever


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


