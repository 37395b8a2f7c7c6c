"""Measurements on the two-cantilever model: the decrement gradient ``C`` of a free decay
(Eq. 27) and its per-cycle decrements, and the sweeps of Fig. 11 that they are taken on.

Measurement of ``C`` (see ``docs/calibration.md``): both tips are released from rest at
``x0`` (default 20 mm); the positive peaks of the mass-centre displacement
``(m1 x1 + m2 x2) / (m1 + m2)`` are found with parabolic refinement; a straight line
(Eq. 27) is fitted to the peaks down to ``stop_fraction * x0`` (default 0.4, the
top 60 % of the decay, where the envelope is linear); ``C`` is minus its slope.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.laws.impact import (
    GAP_CLOSING_CONSTANT,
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


