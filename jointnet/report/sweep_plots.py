"""Plots of a sweep (:func:`jointnet.sweeps.sweep`) on ``matplotlib.figure.Figure`` objects.

No pyplot state and no backend change: each function builds a Figure and writes it
atomically (``docs/sweep.md`` shows and explains each).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from jointnet._atomic import save_figure
from jointnet.report._figure import new_figure

__all__ = [
    "plot_histograms",
    "plot_tornado",
    "plot_envelope_band",
    "plot_switch_first",
    "write_plots",
]


def _fig(w=8.0, h=4.5):
    return new_figure((w, h))


def _save(fig, path) -> Path:
    # "tight": the tornado's long parameter labels are not clipped at the left edge
    fig.tight_layout()
    return save_figure(fig, path, dpi=90, bbox_inches="tight")


def plot_histograms(path: str | os.PathLike[str], res) -> Path:
    """Histograms of t50 and t10 (s) and of the frequency drop (Hz)."""
    fig = _fig(10.0, 3.4)
    for ax, (key, label) in zip(
        fig.subplots(1, 3),
        (("t50_s", "time to 50 % (s)"), ("t10_s", "time to 10 % (s)"),
         ("f_drop_hz", "frequency drop, first - last cycle (Hz)")),
        strict=True,
    ):  # fmt: skip
        x = np.asarray(res.samples[key], dtype=float)
        x = x[np.isfinite(x)]
        if x.size:
            ax.hist(x, bins=40, color="tab:blue", alpha=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
    return _save(fig, path)


def plot_tornado(path: str | os.PathLike[str], res, top: int = 15) -> Path:
    """Spearman rank correlation of each parameter with t50 and t10 (the largest ``top``)."""
    corr = res.summary["spearman"]
    items = [(k, v["t50_s"] or 0.0, v["t10_s"] or 0.0) for k, v in corr.items()]
    items.sort(key=lambda r: max(abs(r[1]), abs(r[2])), reverse=True)
    items = items[:top][::-1]
    fig = _fig(8.0, 0.35 * len(items) + 1.5)
    ax = fig.subplots()
    y = np.arange(len(items))
    ax.barh(y + 0.2, [r[1] for r in items], height=0.4, label="t50")
    ax.barh(y - 0.2, [r[2] for r in items], height=0.4, label="t10")
    ax.set_yticks(y, [r[0] for r in items], fontsize=7)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Spearman rank correlation with the decay time (-)")
    ax.legend(loc="lower right")
    return _save(fig, path)


def plot_envelope_band(path: str | os.PathLike[str], res) -> Path:
    """Median and 5-95 % band of the peak ``W(t)/W0`` over the samples."""
    fig = _fig()
    ax = fig.subplots()
    env = res.envelope
    t = res.envelope_t
    ok = np.isfinite(env).sum(axis=0) > 0
    if ok.any():
        q = np.nanquantile(env[:, ok], [0.05, 0.5, 0.95], axis=0)
        ax.fill_between(t[ok], q[0], q[2], alpha=0.3, label="5-95 %")
        ax.plot(t[ok], q[1], label="median")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("peak / initial peak (-)")
    ax.legend()
    return _save(fig, path)


def plot_switch_first(path: str | os.PathLike[str], res, top: int = 12) -> Path:
    """Which joints stop contact first and last, and when (probability and times)."""
    s = res.summary
    fig = _fig(10.0, 4.0)
    ax1, ax2 = fig.subplots(1, 2)
    for ax, key, title in ((ax1, "p_first_to_switch", "first to stop contact"),
                           (ax2, "p_last_to_rattle", "last to stop contact")):  # fmt: skip
        items = list(s[key].items())[:top][::-1]
        ax.barh(range(len(items)), [v for _, v in items])
        ax.set_yticks(range(len(items)), [k for k, _ in items], fontsize=7)
        ax.set_xlabel("probability (-)")
        ax.set_title(title)
    return _save(fig, path)


def write_plots(out: str | os.PathLike[str], res) -> list[Path]:
    out = Path(out)
    return [
        plot_histograms(out / "histograms.png", res),
        plot_tornado(out / "tornado.png", res),
        plot_envelope_band(out / "envelope_band.png", res),
        plot_switch_first(out / "switch_first.png", res),
    ]
