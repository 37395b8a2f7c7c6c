"""Plots of a single-joint free decay (matplotlib, Agg backend: no display needed).

Three figures, each with the time-domain reference on the same axes where one exists:

- :func:`plot_log_decrement`: log decrement per cycle against the peak at the cycle's
  start (the paper's Figs. 14a, 15a, 16a), with the share of each loss mechanism;
- :func:`plot_frequency`: frequency per cycle against time (Figs. 14b, 15b, 16b);
- :func:`plot_envelope`: the peak envelope over the displacement it implies, and the
  reference's displacement history.

Each takes :class:`jointnet.validation.DecayCurves` (``pred`` and optional
``refs``), writes one PNG atomically and returns its path. Lengths are drawn in mm,
times in s, frequencies in Hz.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._deprecated import RenamedWarning
from jointnet.report._figure import new_figure, save_tight

__all__ = ["plot_log_decrement", "plot_frequency", "plot_envelope", "plot_decay"]

_REF_STYLES = (
    {"color": "k", "marker": "o", "ms": 3, "ls": "none", "mfc": "none"},
    {"color": "0.5", "marker": "s", "ms": 3, "ls": "none", "mfc": "none"},
)


def _figure(title: str) -> tuple[Any, Any]:
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _renamed_keyword(new: Any, old: Any) -> Any:
    """``xi_mechanism``, or the deprecated ``xi_by_mechanism`` when only it is given."""
    if old is None:
        return new
    warnings.warn(
        "xi_by_mechanism= is deprecated: use xi_mechanism= (the old keyword goes in the "
        "next release)",
        RenamedWarning,
        stacklevel=3,
    )
    return old if new is None else new


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    return save_tight(fig, path, dpi=100)


def plot_log_decrement(
    path: str | os.PathLike[str],
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    xi_mechanism: Mapping[str, np.ndarray] | None = None,
    xi: np.ndarray | None = None,
    extra: Sequence[Any] = (),
    title: str = "",
    xi_by_mechanism: Mapping[str, np.ndarray] | None = None,
) -> Path:
    """Log decrement ``ln(a0/a1)`` per cycle against the peak at the cycle's start.

    Parameters
    ----------
    path : str or PathLike
        Target PNG.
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
    Path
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
    return _save(fig, path)


def plot_frequency(
    path: str | os.PathLike[str],
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    title: str = "",
) -> Path:
    """Frequency of each cycle against the time at its end.

    Parameters
    ----------
    path : str or PathLike
    pred : DecayCurves
        The prediction (``t_freq`` s, ``freq_hz`` Hz), a solid line with dots.
    refs : sequence of DecayCurves
        References drawn as markers.
    extra : sequence of DecayCurves
        Further predictions (e.g. with the reference's damping only), dashed.
    title : str

    Returns
    -------
    Path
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
    return _save(fig, path)


def plot_envelope(
    path: str | os.PathLike[str],
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    title: str = "",
) -> Path:
    """Peak envelope of the prediction on the displacement it implies, and references.

    Parameters
    ----------
    path : str or PathLike
    pred : DecayCurves
        The prediction: ``t_peak, peak`` (s, m) and the implied ``t, x``.
    refs : sequence of DecayCurves
        References: their displacement ``t, x`` (thin line) and peaks (markers).
    extra : sequence of DecayCurves
        Further predictions, their envelopes dash-dotted.
    title : str

    Returns
    -------
    Path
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
    return _save(fig, path)


def plot_decay(
    directory: str | os.PathLike[str],
    pred: Any,
    refs: Sequence[Any] = (),
    *,
    extra: Sequence[Any] = (),
    xi_mechanism: Mapping[str, np.ndarray] | None = None,
    xi: np.ndarray | None = None,
    title: str = "",
    xi_by_mechanism: Mapping[str, np.ndarray] | None = None,
) -> dict[str, Path]:
    """All three figures into ``directory``: log_decrement.png, frequency.png, envelope.png.

    Returns
    -------
    dict of str to Path
        ``{"log_decrement": ..., "frequency": ..., "envelope": ...}``.
    """
    xi_mechanism = _renamed_keyword(xi_mechanism, xi_by_mechanism)
    d = Path(directory)
    return {
        "log_decrement": plot_log_decrement(
            d / "log_decrement.png",
            pred,
            refs,
            xi_mechanism=xi_mechanism,
            xi=xi,
            extra=extra,
            title=f"{title}: log decrement" if title else "",
        ),
        "frequency": plot_frequency(
            d / "frequency.png",
            pred,
            refs,
            extra=extra,
            title=f"{title}: frequency" if title else "",
        ),
        "envelope": plot_envelope(
            d / "envelope.png",
            pred,
            refs,
            extra=extra,
            title=f"{title}: envelope" if title else "",
        ),
    }
