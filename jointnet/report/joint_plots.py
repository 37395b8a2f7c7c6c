"""Plots of a mode-switch study: frequency drop per joint, frequency vs floating joints.

Both take plain arrays (from :class:`jointnet.reduction.JointModes` and
:class:`jointnet.reduction.NestedStates`): :func:`frequency_drop_figure` and
:func:`floating_frequency_figure` return a ``matplotlib.figure.Figure`` (no pyplot, no
backend change), :func:`plot_frequency_drop` and :func:`plot_floating_frequency` write
it atomically (:func:`jointnet._atomic.save_figure`).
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
    "frequency_drop_percent",
    "frequency_drop_figure",
    "floating_frequency_figure",
    "plot_frequency_drop",
    "plot_floating_frequency",
]


def frequency_drop_percent(f_contact: float, f_noncontact: np.ndarray) -> np.ndarray:
    """Frequency drop when a joint floats, percent of the contact frequency.

    .. math::

        \\Delta f\\,[\\%] = 100 \\, \\frac{f_1 - f_{0,j}}{f_1}

    Parameters
    ----------
    f_contact : float
        Contact frequency ``f1``, Hz.
    f_noncontact : ndarray, shape (J,)
        Noncontact frequency ``f0`` of each joint released alone, Hz.

    Returns
    -------
    ndarray, shape (J,)
        Percent; 100 for a joint that floats as a mechanism (``f0 = 0``).

    Examples
    --------
    >>> frequency_drop_percent(10.0, np.array([9.0, 0.0])).tolist()
    [10.0, 100.0]
    """
    f0 = np.asarray(f_noncontact, dtype=float)
    return 100.0 * (float(f_contact) - f0) / float(f_contact)


def frequency_drop_figure(
    names: list[str] | tuple[str, ...],
    drop_percent: np.ndarray,
    *,
    mechanism: np.ndarray | None = None,
    switch_amplitude: np.ndarray | None = None,
    title: str = "",
    max_bars: int = 60,
) -> Figure:
    """Bar chart of the frequency drop per joint, in the order given (switching order).

    Parameters
    ----------
    names : sequence of str, length J
        Joint names.
    drop_percent : ndarray, shape (J,)
        From :func:`frequency_drop_percent`, percent.
    mechanism : ndarray of bool, shape (J,), optional
        Joints whose release makes a mechanism: drawn in another colour.
    switch_amplitude : ndarray, shape (J,), optional
        Switching amplitude of each joint, m (shown on a second axis as points).
    title : str
    max_bars : int
        Only the first ``max_bars`` joints are drawn (the rest are counted in the title).

    Returns
    -------
    matplotlib.figure.Figure
    """
    drop = np.asarray(drop_percent, dtype=float)
    n = min(drop.size, int(max_bars))
    mech = np.zeros(drop.size, bool) if mechanism is None else np.asarray(mechanism, bool)
    x = np.arange(n)
    fig = new_figure((max(6.0, 0.22 * n + 2.0), 4.2))
    ax = fig.subplots()
    colours = np.where(mech[:n], "tab:red", "tab:blue")
    ax.bar(x, drop[:n], color=colours)
    ax.set_xticks(x)
    ax.set_xticklabels([str(s) for s in list(names)[:n]], rotation=90, fontsize=6)
    ax.set_ylabel("frequency drop when floating (%)")
    ax.set_xlabel("joint, in switching order (largest switching amplitude first)")
    more = f" (first {n} of {drop.size})" if n < drop.size else ""
    ax.set_title((title + more) or f"{drop.size} joints", fontsize=10)
    if switch_amplitude is not None:
        amp = np.asarray(switch_amplitude, dtype=float)[:n]
        ax2 = ax.twinx()
        ok = np.isfinite(amp) & (amp > 0)
        ax2.plot(x[ok], amp[ok], "k.", markersize=4)
        if ok.any():
            ax2.set_yscale("log")
        ax2.set_ylabel("switching amplitude (m), dots")
    if mech[:n].any():
        from matplotlib.patches import Patch

        ax.legend(
            handles=[
                Patch(color="tab:blue", label="elastic"),
                Patch(color="tab:red", label="mechanism"),
            ],
            fontsize=8,
            loc="upper right",
        )
    fig.tight_layout()
    return fig


def floating_frequency_figure(
    freq_hz: np.ndarray,
    eps_ref: np.ndarray | None = None,
    *,
    title: str = "",
) -> Figure:
    """Frequency of the mode against the number of floating joints (nested states).

    Parameters
    ----------
    freq_hz : ndarray, shape (J + 1,)
        Frequency of state ``s`` (``s`` joints floating, ``s = 0``: all in contact), Hz.
    eps_ref : ndarray, shape (J,), optional
        Breakpoints (descending switching amplitudes), m: the amplitude below which
        state ``s + 1`` holds, plotted on a second panel.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = np.asarray(freq_hz, dtype=float)
    s = np.arange(f.size)
    panels = 2 if eps_ref is not None and np.size(eps_ref) else 1
    fig = new_figure((5.0 * panels, 3.8))
    axes = fig.subplots(1, panels, squeeze=False)
    ax = axes[0, 0]
    ax.step(s, f, where="post", color="tab:blue")
    ax.plot(s, f, "o", color="tab:blue", markersize=3)
    ax.set_xlabel("number of floating joints")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(title or "nested release states", fontsize=10)
    ax.grid(alpha=0.3)
    if panels == 2:
        amp = np.asarray(eps_ref, dtype=float)
        ok = np.isfinite(amp) & (amp > 0)
        ax = axes[0, 1]
        # Below amplitude eps_ref[s] the first s + 1 joints float: state s + 1.
        ax.step(amp[ok], f[1:][ok], where="post", color="tab:green")
        ax.plot(amp[ok], f[1:][ok], "o", color="tab:green", markersize=3)
        ax.set_xscale("log")
        ax.invert_xaxis()
        ax.set_xlabel("reference amplitude (m), decaying to the right")
        ax.set_ylabel("frequency of the state below it (Hz)")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_frequency_drop(
    path: str | os.PathLike[str],
    names: list[str] | tuple[str, ...],
    drop_percent: np.ndarray,
    **kwargs: Any,
) -> Path:
    """Write :func:`frequency_drop_figure` (same arguments after ``path``) atomically (110 dpi).

    Returns
    -------
    Path
    """
    return save_figure(frequency_drop_figure(names, drop_percent, **kwargs), path, dpi=110)


def plot_floating_frequency(
    path: str | os.PathLike[str],
    freq_hz: np.ndarray,
    eps_ref: np.ndarray | None = None,
    *,
    title: str = "",
) -> Path:
    """Write :func:`floating_frequency_figure` to ``path`` atomically (110 dpi).

    Returns
    -------
    Path
    """
    return save_figure(floating_frequency_figure(freq_hz, eps_ref, title=title), path, dpi=110)
