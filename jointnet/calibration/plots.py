"""Plots of the calibration: the Fig. 11 sweeps against the fitted and the paper's law,
and the tabulated amplitude law.

:func:`calibration_sweep_figure` (one sweep), :func:`calibration_sweep_figures` (every
sweep by name) and :func:`amplitude_table_figure` return ``matplotlib.figure.Figure``
objects (no pyplot, no backend change); :func:`plot_sweeps` and
:func:`plot_amplitude_table` write them atomically (:func:`jointnet._atomic.save_figure`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from jointnet._atomic import save_figure
from jointnet.calibration.fit import CalibrationResult, _table_system
from jointnet.calibration.measure import SWEEP_NAMES
from jointnet.errors import InputError
from jointnet.laws import PAPER_IMPACT
from jointnet.laws.impact import (
    GAP_CLOSING_CONSTANT,
    ImpactAmplitudeTable,
)

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn, not with the package
    from matplotlib.figure import Figure

__all__ = [
    "calibration_sweep_figure",
    "calibration_sweep_figures",
    "amplitude_table_figure",
    "plot_sweeps",
    "plot_amplitude_table",
]

#: Per sweep: the x-axis label and the abscissa from the law arguments
#: ``(clearance, mass_ratio, f_a, f_b, restitution)`` (SweepPoint.law_arguments).
_SWEEP_AXES = {
    "mass": ("mass ratio rho = m_a / m_b (-)", lambda a: a[:, 1]),
    "frequency": ("frequency difference f_b - f_a (Hz)", lambda a: a[:, 3] - a[:, 2]),
    "clearance": ("half clearance eps (mm)", lambda a: a[:, 0] * 1e3),
    "restitution": ("coefficient of restitution e (-)", lambda a: a[:, 4]),
}


def calibration_sweep_figure(result: CalibrationResult, sweep: str) -> Figure:
    """One Fig. 11 sweep: the simulated ``C`` (mm/s), the fitted and the paper's Eq. (28).

    Parameters
    ----------
    result : CalibrationResult
        From :func:`jointnet.calibration.calibrate`.
    sweep : str
        One of :data:`jointnet.calibration.SWEEP_NAMES` with points in ``result``.

    Returns
    -------
    matplotlib.figure.Figure
        90 dpi, laid out.

    Raises
    ------
    InputError
        For a sweep that is not a name of ``SWEEP_NAMES`` or has no point in ``result``.
    """
    from matplotlib.figure import Figure

    if sweep not in SWEEP_NAMES:
        raise InputError(f"must be one of {', '.join(SWEEP_NAMES)}, got {sweep!r}", item="sweep")
    pts = [p for p in result.points if p.sweep == sweep]
    if not pts:
        raise InputError(f"the calibration has no point of sweep {sweep!r}", item="sweep")
    k = SWEEP_NAMES.index(sweep)
    cal = result.calibration
    args = np.array([p.law_arguments() for p in pts])
    label, xfun = _SWEEP_AXES[sweep]
    fig = Figure(figsize=(5.0, 3.6), dpi=90)
    ax = fig.subplots()
    series = sorted({float(a) for a in args[:, 2]}) if sweep == "frequency" else [None]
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
    ax.set_title(f"Fig. 11{'abcd'[k]}: C vs {sweep}")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def calibration_sweep_figures(result: CalibrationResult) -> dict[str, Figure]:
    """:func:`calibration_sweep_figure` of every sweep with points, by sweep name, in the
    order of :data:`jointnet.calibration.SWEEP_NAMES`."""
    have = {p.sweep for p in result.points}
    return {name: calibration_sweep_figure(result, name) for name in SWEEP_NAMES if name in have}


def plot_sweeps(result: CalibrationResult, directory: str | os.PathLike[str]) -> list[Path]:
    """Write ``calibration_<sweep>.png`` for the four sweeps: simulations, fitted and paper law.

    The figures of :func:`calibration_sweep_figures`, written atomically; returns the
    written paths.
    """
    directory = Path(directory)
    return [
        save_figure(fig, directory / f"calibration_{name}.png")
        for name, fig in calibration_sweep_figures(result).items()
    ]


def amplitude_table_figure(table: ImpactAmplitudeTable) -> Figure:
    """``G(s)`` and ``H(s)`` (-) of the tabulated amplitude law against ``s`` (-).

    Curves for ``phi = 0.2, 0.5, 0.8`` at ``r_f = 0.6`` and for ``r_f = 0.4, 0.6, 0.9``
    at ``phi = 0.5``, with the derived large-``s`` limit ``K s^(-1/3)``.

    Parameters
    ----------
    table : ImpactAmplitudeTable
        From :func:`jointnet.calibration.tabulate_amplitude_law`.

    Returns
    -------
    matplotlib.figure.Figure
        90 dpi, laid out.
    """
    from matplotlib.figure import Figure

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
    return fig


def plot_amplitude_table(
    table: ImpactAmplitudeTable, directory: str | os.PathLike[str]
) -> list[Path]:
    """Write ``calibration_amplitude.png`` (:func:`amplitude_table_figure`) atomically.

    Returns
    -------
    list of Path
        The one file written.
    """
    return [
        save_figure(amplitude_table_figure(table), Path(directory) / "calibration_amplitude.png")
    ]
