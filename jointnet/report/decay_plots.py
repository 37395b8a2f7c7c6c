"""Plots of a single-joint free decay on ``matplotlib.figure.Figure`` objects.

Three figures, each with the time-domain reference on the same axes where one exists:

- :func:`log_decrement_figure`: log decrement per cycle against the peak at the cycle's
  start (the paper's Figs. 14a, 15a, 16a), with the share of each loss mechanism;
- :func:`frequency_figure`: frequency per cycle against time (Figs. 14b, 15b, 16b);
- :func:`envelope_figure`: the peak envelope over the displacement it implies, and the
  reference's displacement history;
- :func:`decay_figures`: the three by name.

Each takes :class:`jointnet.validation.DecayCurves` (``pred`` and optional ``refs``)
and returns a Figure (no pyplot, no backend change); ``plot_log_decrement``,
``plot_frequency``, ``plot_envelope`` and ``plot_decay`` write them as PNG, atomically,
and return the paths. Lengths are drawn in mm, times in s, frequencies in Hz.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from jointnet._atomic import save_figure
from jointnet._deprecated import RenamedWarning
from jointnet.report._figure import new_figure

__all__ = [
    "log_decrement_figure",
    "frequency_figure",
    "envelope_figure",
    "decay_figures",
    "plot_log_decrement",
    "plot_frequency",
    "plot_envelope",
    "plot_decay",
]

_REF_STYLES = (
    {"color": "k", "marker": "o", "ms": 3, "ls": "none", "mfc": "none"},
    {"color": "0.5", "marker": "s", "ms": 3, "ls": "none", "mfc": "none"},
)


def _figure(title: str) -> tuple[Figure, Any]:
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _renamed_keyword(new: Any, old: Any) -> Any:
    """``xi_mechanism``, or the deprecated ``xi_by_mechanism`` when only it is given."""
    if old is None:
        return new
    # the warning points at the first caller outside this module (a writer passes the
    # keyword on to its figure function)
    frame, level = sys._getframe(0), 1
    while frame.f_back is not None and frame.f_code.co_filename == __file__:
        frame, level = frame.f_back, level + 1
    warnings.warn(
        "xi_by_mechanism= is deprecated: use xi_mechanism= (the old keyword goes in the "
        "next release)",
        RenamedWarning,
        stacklevel=level,
    )
    return old if new is None else new


def _done(fig: Figure) -> Figure:
    fig.tight_layout()
    return fig


def _save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write a figure of this module atomically (100 dpi)."""
    return save_figure(fig, path, dpi=100)


def log_decrement_figure(
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    xi_mechanism: Mapping[str, np.ndarray] | None = None,
    xi: np.ndarray | None = None,
    extra: Sequence[Any] = (),
    title: str = "",
    xi_by_mechanism: Mapping[str, np.ndarray] | None = None,
) -> Figure:
    """Log decrement ``ln(a0/a1)`` per cycle against the peak at the cycle's start.

    Parameters
    ----------
    pred : DecayCurves
        The prediction (``delta_peak`` m, ``delta`` -).
    refs : sequence of DecayCurves
        References drawn as markers.
    xi_mechanism, xi : mapping of str to ndarray, ndarray, optional
        Per-cycle loss factors of the prediction (shape (n_cycles,) each); when given,
        the decrement is split in proportion ``xi_m / xi`` (dashed lines).
    extra : sequence of DecayCurves
        Further predictions (e.g. with other constants), dash-dotted.
    title : str
    xi_by_mechanism : mapping, optional
        The old name of ``xi_mechanism`` (deprecated, for one release).

    Returns
    -------
    matplotlib.figure.Figure
    """
    xi_mechanism = _renamed_keyword(xi_mechanism, xi_by_mechanism)
    fig, ax = _figure(title or "logarithmic decrement")
    x = np.asarray(pred.delta_peak) * 1e3
    d = np.asarray(pred.delta)
    ax.plot(x, d, "-", color="C0", lw=1.6, label=f"{pred.label}: total")
    if xi_mechanism is not None and xi is not None and d.size:
        xi_ = np.asarray(xi)[: d.size]
        with np.errstate(divide="ignore", invalid="ignore"):
            for k, (name, v) in enumerate(xi_mechanism.items()):
                share = np.where(xi_ > 0, np.asarray(v)[: d.size] / xi_, 0.0)
                if np.any(share > 0):
                    ax.plot(x, d * share, "--", lw=1.0, color=f"C{k + 1}", label=name)
    for k, cur in enumerate(extra):
        ax.plot(
            np.asarray(cur.delta_peak) * 1e3,
            cur.delta,
            "-.",
            lw=1.2,
            color=f"C{k + 6}",
            label=cur.label,
        )
    for style, ref in zip(_REF_STYLES, refs, strict=False):
        if np.asarray(ref.delta).size:
            ax.plot(np.asarray(ref.delta_peak) * 1e3, ref.delta, label=ref.label, **style)
    ax.set_xlabel("peak at the start of the cycle (mm)")
    ax.set_ylabel("log decrement ln(a0/a1) (-)")
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=8)
    return _done(fig)


def frequency_figure(
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    title: str = "",
) -> Figure:
    """Frequency of each cycle against the time at its end.

    Parameters
    ----------
    pred : DecayCurves
        The prediction (``t_freq`` s, ``freq_hz`` Hz), a solid line with dots.
    refs : sequence of DecayCurves
        References drawn as markers.
    extra : sequence of DecayCurves
        Further predictions (e.g. with the reference's damping only), dashed.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure(title or "time-frequency characteristic")
    ax.plot(pred.t_freq, pred.freq_hz, ".-", color="C0", lw=1.2, ms=3, label=pred.label)
    for k, cur in enumerate(extra):
        ax.plot(cur.t_freq, cur.freq_hz, "--", color=f"C{k + 2}", lw=1.0, label=cur.label)
    for style, ref in zip(_REF_STYLES, refs, strict=False):
        ax.plot(ref.t_freq, ref.freq_hz, label=ref.label, **style)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("frequency (Hz)")
    ax.legend(fontsize=8)
    return _done(fig)


def envelope_figure(
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    title: str = "",
) -> Figure:
    """Peak envelope of the prediction on the displacement it implies, and references.

    Parameters
    ----------
    pred : DecayCurves
        The prediction: ``t_peak, peak`` (s, m) and the implied ``t, x``.
    refs : sequence of DecayCurves
        References: their displacement ``t, x`` (thin line) and peaks (markers).
    extra : sequence of DecayCurves
        Further predictions, their envelopes dash-dotted.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure(title or "free decay")
    for k, ref in enumerate(refs):
        if ref.t is None:
            continue  # a frequency-only reference has no envelope of its own
        ax.plot(
            ref.t,
            np.asarray(ref.x) * 1e3,
            "-",
            lw=0.4,
            color=("0.6", "0.8")[k % 2],
            label=f"{ref.label}: displacement",
        )
        ax.plot(
            ref.t_peak,
            np.asarray(ref.peak) * 1e3,
            **_REF_STYLES[k % 2],
            label=f"{ref.label}: peaks",
        )
    if pred.t is not None:
        ax.plot(
            pred.t,
            np.asarray(pred.x) * 1e3,
            "-",
            lw=0.4,
            color="C0",
            alpha=0.45,
            label=f"{pred.label}: implied displacement",
        )
    ax.plot(
        pred.t_peak,
        np.asarray(pred.peak) * 1e3,
        "-",
        lw=1.8,
        color="C3",
        label=f"{pred.label}: envelope",
    )
    for k, cur in enumerate(extra):
        ax.plot(
            cur.t_peak,
            np.asarray(cur.peak) * 1e3,
            "-.",
            lw=1.2,
            color=f"C{k + 6}",
            label=f"{cur.label}: envelope",
        )
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement (mm)")
    ax.legend(fontsize=7, loc="upper right")
    return _done(fig)


def decay_figures(
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    xi_mechanism: Mapping[str, np.ndarray] | None = None,
    xi: np.ndarray | None = None,
    title: str = "",
    xi_by_mechanism: Mapping[str, np.ndarray] | None = None,
) -> dict[str, Figure]:
    """The three figures by name, each titled ``"<title>: <name>"``.

    Parameters
    ----------
    pred, refs, extra, xi_mechanism, xi
        As :func:`log_decrement_figure` (``xi_mechanism`` and ``xi`` only go to it).
    title : str
        Common start of the titles; empty for each figure's default.
    xi_by_mechanism : mapping, optional
        The old name of ``xi_mechanism`` (deprecated, for one release).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``{"log_decrement": ..., "frequency": ..., "envelope": ...}``.
    """
    xi_mechanism = _renamed_keyword(xi_mechanism, xi_by_mechanism)

    def sub(name: str) -> str:
        return f"{title}: {name.replace('_', ' ')}" if title else ""

    return {
        "log_decrement": log_decrement_figure(
            pred, refs, xi_mechanism=xi_mechanism, xi=xi, extra=extra, title=sub("log_decrement")
        ),
        "frequency": frequency_figure(pred, refs, extra=extra, title=sub("frequency")),
        "envelope": envelope_figure(pred, refs, extra=extra, title=sub("envelope")),
    }


def plot_log_decrement(
    path: str | os.PathLike[str], pred: Any, refs: Sequence[Any] = (), **kwargs: Any
) -> Path:
    """Write :func:`log_decrement_figure` (same arguments after ``path``) as PNG; its path."""
    return _save(log_decrement_figure(pred, refs, **kwargs), path)


def plot_frequency(
    path: str | os.PathLike[str], pred: Any, refs: Sequence[Any] = (), **kwargs: Any
) -> Path:
    """Write :func:`frequency_figure` (same arguments after ``path``) as PNG; its path."""
    return _save(frequency_figure(pred, refs, **kwargs), path)


def plot_envelope(
    path: str | os.PathLike[str], pred: Any, refs: Sequence[Any] = (), **kwargs: Any
) -> Path:
    """Write :func:`envelope_figure` (same arguments after ``path``) as PNG; its path."""
    return _save(envelope_figure(pred, refs, **kwargs), path)


def plot_decay(
    directory: str | os.PathLike[str], pred: Any, refs: Sequence[Any] = (), **kwargs: Any
) -> dict[str, Path]:
    """Write :func:`decay_figures` into ``directory``: log_decrement.png, frequency.png,
    envelope.png (keyword arguments as :func:`decay_figures`).

    Returns
    -------
    dict of str to Path
        ``{"log_decrement": ..., "frequency": ..., "envelope": ...}``.
    """
    d = Path(directory)
    figs = decay_figures(pred, refs, **kwargs)
    return {name: _save(fig, d / f"{name}.png") for name, fig in figs.items()}
