"""Plots of a sweep (:func:`jointnet.sweeps.sweep`) on ``matplotlib.figure.Figure`` objects.

No pyplot state and no backend change: each ``*_figure`` function builds and returns a
Figure, :func:`sweep_figures` all four by name, and the ``plot_*`` functions and
:func:`write_plots` write them atomically (``docs/sweep.md`` shows and explains each).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from jointnet._atomic import save_figure
from jointnet.report._figure import new_figure

__all__ = [
    "histograms_figure",
    "tornado_figure",
    "envelope_band_figure",
    "switch_first_figure",
    "sweep_figures",
    "plot_histograms",
    "plot_tornado",
    "plot_envelope_band",
    "plot_switch_first",
    "write_plots",
]


def _fig(w: float = 8.0, h: float = 4.5) -> Figure:
    return new_figure((w, h))


def _done(fig: Figure) -> Figure:
    fig.tight_layout()
    return fig


def _save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    # "tight": the tornado's long parameter labels are not clipped at the left edge
    return save_figure(fig, path, dpi=90, bbox_inches="tight")


def histograms_figure(res: Any) -> Figure:
    """Histograms of t50 and t10 (s) and of the frequency drop (Hz) over the samples.

    Parameters
    ----------
    res : SweepResult
        From :func:`jointnet.sweeps.sweep`.

    Returns
    -------
    matplotlib.figure.Figure
    """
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
    return _done(fig)


def tornado_figure(res: Any, top: int = 15) -> Figure:
    """Spearman rank correlation of each parameter with t50 and t10 (the largest ``top``).

    Parameters
    ----------
    res : SweepResult
    top : int
        Parameters shown at the most.

    Returns
    -------
    matplotlib.figure.Figure
    """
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
    return _done(fig)


def envelope_band_figure(res: Any) -> Figure:
    """Median and 5-95 % band of the peak ``W(t)/W0`` (-) over the samples, against t (s).

    Parameters
    ----------
    res : SweepResult

    Returns
    -------
    matplotlib.figure.Figure
    """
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
    return _done(fig)


def switch_first_figure(res: Any, top: int = 12) -> Figure:
    """Which joints stop contact first and last: their probability over the samples.

    Parameters
    ----------
    res : SweepResult
    top : int
        Joints shown at the most, per panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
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
    return _done(fig)


def sweep_figures(res: Any) -> dict[str, Figure]:
    """The four figures by name: ``histograms``, ``tornado``, ``envelope_band``,
    ``switch_first`` (the files :func:`write_plots` writes, ``<name>.png``)."""
    return {
        "histograms": histograms_figure(res),
        "tornado": tornado_figure(res),
        "envelope_band": envelope_band_figure(res),
        "switch_first": switch_first_figure(res),
    }


def plot_histograms(path: str | os.PathLike[str], res: Any) -> Path:
    """Write :func:`histograms_figure` to ``path`` atomically; return the path."""
    return _save(histograms_figure(res), path)


def plot_tornado(path: str | os.PathLike[str], res: Any, top: int = 15) -> Path:
    """Write :func:`tornado_figure` to ``path`` atomically; return the path."""
    return _save(tornado_figure(res, top), path)


def plot_envelope_band(path: str | os.PathLike[str], res: Any) -> Path:
    """Write :func:`envelope_band_figure` to ``path`` atomically; return the path."""
    return _save(envelope_band_figure(res), path)


def plot_switch_first(path: str | os.PathLike[str], res: Any, top: int = 12) -> Path:
    """Write :func:`switch_first_figure` to ``path`` atomically; return the path."""
    return _save(switch_first_figure(res, top), path)


def write_plots(out: str | os.PathLike[str], res: Any) -> list[Path]:
    """Write :func:`sweep_figures` into ``out`` as ``<name>.png``; return the paths."""
    out = Path(out)
    return [_save(fig, out / f"{name}.png") for name, fig in sweep_figures(res).items()]
