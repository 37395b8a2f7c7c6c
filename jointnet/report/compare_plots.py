"""Plots of a simulated decay and of its comparison with the prediction.

Each figure is a ``matplotlib.figure.Figure`` (no pyplot, no backend change); the
``plot_*`` functions write it to a file atomically.

- :func:`history_figure` (:func:`plot_history`) -- the reference displacement with its
  peak envelope, the frequency per cycle, the log decrement against amplitude and each
  joint's contact timeline, from a :class:`jointnet.sim.penalty.TimeHistory`.
- :func:`compare_figure` (:func:`plot_compare`) -- the same four panels with the
  prediction (:class:`jointnet.decay.cycle_stepper.Decay`) overlaid.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from jointnet._atomic import save_figure
from jointnet.report._figure import new_figure

__all__ = ["history_figure", "compare_figure", "plot_history", "plot_compare"]

#: Joints drawn in a contact timeline (the rest are summarised in the title).
_MAX_TIMELINE = 40


def _figure():
    fig = new_figure((12.0, 8.0), constrained_layout=True)
    return fig, fig.subplots(2, 2, squeeze=False)


def _timeline(
    ax: Any,
    names: tuple[str, ...],
    intervals,
    color: str,
    offset: float = 0.0,
    label: str | None = None,
) -> None:
    shown = min(len(names), _MAX_TIMELINE)
    for p in range(shown):
        iv = np.asarray(intervals[p]).reshape(-1, 2)
        if iv.size:
            ax.broken_barh(
                list(zip(iv[:, 0], iv[:, 1] - iv[:, 0], strict=True)),
                (p + offset - 0.35, 0.35),
                facecolors=color,
                label=label if p == 0 else None,
            )
    ax.set_yticks(range(shown))
    ax.set_yticklabels(names[:shown], fontsize=6)
    ax.set_xlabel("t (s)")
    more = f" (first {shown} of {len(names)})" if len(names) > shown else ""
    ax.set_title("contact timeline" + more)


def history_figure(history: Any, *, title: str = "") -> Figure:
    """Four panels of a simulated decay.

    Displacement with its peaks (m), frequency per cycle (Hz), log decrement against
    amplitude (-, m) and the joints' contact timeline (s), in a 2 x 2 grid.

    Parameters
    ----------
    history : TimeHistory
        From :func:`jointnet.sim.penalty.simulate`.
    title : str
        Figure title; default "simulated free decay".

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure()
    h = history
    ax[0, 0].plot(h.t, h.w, lw=0.5, color="0.4", label="reference DOF")
    ax[0, 0].plot(h.peak_t, h.peak_w, "o-", ms=2, color="C0", label="peaks")
    ax[0, 0].set_xlabel("t (s)")
    ax[0, 0].set_ylabel("w (m)")
    ax[0, 0].legend(fontsize=7)
    ax[0, 0].set_title("displacement and peak envelope")
    ax[0, 1].plot(h.freq_t, h.freq_hz, ".-", color="C0")
    ax[0, 1].set_xlabel("t (s)")
    ax[0, 1].set_ylabel("f (Hz)")
    ax[0, 1].set_title("frequency per cycle")
    ok = np.isfinite(h.delta_exact) & (h.amplitude[:-1] > 0)
    ax[1, 0].plot(h.amplitude[:-1][ok], h.delta_exact[ok], ".", color="C0")
    ax[1, 0].set_xlabel("amplitude about the centre (m)")
    ax[1, 0].set_ylabel("log decrement ln(a0/a1)")
    ax[1, 0].set_title("log decrement against amplitude")
    _timeline(ax[1, 1], h.joint_names, h.contact_intervals, "C0")
    fig.suptitle(title or "simulated free decay")
    return fig


def plot_history(path: str | os.PathLike[str], history: Any, *, title: str = "") -> Path:
    """Write :func:`history_figure` to ``path`` atomically (PNG, 110 dpi); return the path."""
    return save_figure(history_figure(history, title=title), path, dpi=110)


def _decay_intervals(decay: Any) -> list[np.ndarray]:
    """Per joint, the predicted cycles in contact as time intervals."""
    t0 = decay.t_start
    t1 = decay.t_s
    out = []
    for p in range(len(decay.joint_names)):
        c = np.asarray(decay.contact)[:, p]
        out.append(np.column_stack([t0[c], t1[c]]) if c.any() else np.zeros((0, 2)))
    return out


def compare_figure(history: Any, decay: Any, *, title: str = "") -> Figure:
    """Simulation and prediction overlaid in the four panels of :func:`history_figure`.

    Parameters
    ----------
    history : TimeHistory
    decay : Decay
        From :func:`jointnet.decay.from_model.predict_decay` (``t_s``, ``peak_m``,
        ``freq_hz``, ``contact``, ``joint_names``, ``peak0``).
    title : str
        Figure title; default "prediction against the time-domain reference".

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure()
    h = history
    ax[0, 0].plot(h.peak_t, h.peak_w, "o-", ms=2, color="C0", label="simulation")
    ax[0, 0].plot(
        np.r_[0.0, decay.t_s],
        np.r_[decay.peak0, decay.peak_m],
        "-",
        color="C3",
        label="prediction",
    )
    ax[0, 0].set_xlabel("t (s)")
    ax[0, 0].set_ylabel("peak (m)")
    ax[0, 0].legend(fontsize=7)
    ax[0, 0].set_title("peak envelope")
    ax[0, 1].plot(h.freq_t, h.freq_hz, ".", color="C0", label="simulation")
    ax[0, 1].plot(
        0.5 * (decay.t_start + decay.t_s), decay.freq_hz, "-", color="C3", label="prediction"
    )
    ax[0, 1].set_xlabel("t (s)")
    ax[0, 1].set_ylabel("f (Hz)")
    ax[0, 1].legend(fontsize=7)
    ax[0, 1].set_title("frequency per cycle")
    ok = np.isfinite(h.delta_exact) & (h.amplitude[:-1] > 0)
    ax[1, 0].plot(h.amplitude[:-1][ok], h.delta_exact[ok], ".", color="C0", label="simulation")
    ax[1, 0].plot(decay.peak_start, decay.delta_exact, "-", color="C3", label="prediction")
    ax[1, 0].set_xlabel("amplitude (m)")
    ax[1, 0].set_ylabel("log decrement ln(a0/a1)")
    ax[1, 0].legend(fontsize=7)
    ax[1, 0].set_title("log decrement against amplitude")
    names = tuple(h.joint_names)
    pred = dict(zip(decay.joint_names, _decay_intervals(decay), strict=True))
    _timeline(ax[1, 1], names, h.contact_intervals, "C0", 0.0, "simulation")
    _timeline(
        ax[1, 1], names, [pred.get(n, np.zeros((0, 2))) for n in names], "C3", 0.4, "prediction"
    )
    if ax[1, 1].get_legend_handles_labels()[0]:
        ax[1, 1].legend(fontsize=7, loc="upper right")
    fig.suptitle(title or "prediction against the time-domain reference")
    return fig


def plot_compare(
    path: str | os.PathLike[str], history: Any, decay: Any, *, title: str = ""
) -> Path:
    """Write :func:`compare_figure` to ``path`` atomically (PNG, 110 dpi); return the path."""
    return save_figure(compare_figure(history, decay, title=title), path, dpi=110)
