"""Plots of the calibration: the Fig. 11 sweeps against the fitted and the paper's law,
and the tabulated amplitude law. Needs matplotlib.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.calibration.fit import CalibrationResult, _table_system
from jointnet.calibration.measure import SWEEP_NAMES
from jointnet.laws import PAPER_IMPACT
from jointnet.laws.impact import (
    GAP_CLOSING_CONSTANT,
    ImpactAmplitudeTable,
)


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



def plot_amplitude_table(
    table: ImpactAmplitudeTable, directory: str | os.PathLike[str]
) -> list[Path]:
    """Write ``calibration_amplitude.png``: ``G(s)`` and ``H(s)`` of the table.

    Curves for ``phi = 0.2, 0.5, 0.8`` at ``r_f = 0.6`` and for ``r_f = 0.4, 0.6, 0.9``
    at ``phi = 0.5``, with the derived large-``s`` limit ``K s^(-1/3)``. Needs matplotlib.
    """
    from matplotlib.figure import Figure

    from jointnet._atomic import save_figure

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

