"""Plots of a whole-structure decay (``jointnet run``) on ``matplotlib.figure.Figure``s.

Each takes one mode's result (:class:`jointnet.decay.prediction.ModePrediction`, what
:func:`jointnet.decay.prediction.predict_mode` returns) and returns a Figure (no
pyplot, no backend change):

- :func:`envelope_figure`: the displacement history the envelope implies (a cosine at
  each cycle's frequency under the peak envelope);
- :func:`log_decrement_figure`: logarithmic decrement against the cycle's starting peak;
- :func:`frequency_figure`: frequency against time, with the all-contact and
  all-floating frequencies and the joints' switch times;
- :func:`contact_timeline_figure`: a row per joint, coloured while it makes contact (an
  image: hundreds of joints stay legible);
- :func:`loss_share_figure`: the joints with the largest share of the dissipated
  energy, split by mechanism.

``plot_envelope``, ``plot_log_decrement``, ``plot_frequency``, ``plot_contact_timeline``
and ``plot_loss_share`` write the same figures atomically
(:func:`jointnet._atomic.save_figure`, 130 dpi) and return the path.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from jointnet._atomic import save_figure
from jointnet.report._figure import new_figure
from jointnet.report.decay_writers import ModeResult, joint_energy

__all__ = [
    "envelope_figure",
    "log_decrement_figure",
    "frequency_figure",
    "contact_timeline_figure",
    "loss_share_figure",
    "plot_envelope",
    "plot_log_decrement",
    "plot_frequency",
    "plot_contact_timeline",
    "plot_loss_share",
    "signal_from_envelope",
]

_MAX_SAMPLES = 200_000


def _figure(figsize: tuple[float, float] = (8.0, 4.5)) -> tuple[Figure, Any]:
    fig = new_figure(figsize, constrained_layout=True)
    return fig, fig.subplots()


def _save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` atomically (130 dpi)."""
    return save_figure(fig, path, dpi=130)


def _scale(peak_max: float) -> tuple[float, str]:
    """Display unit for displacements: mm below 1 m, um below 1 mm."""
    if peak_max < 1e-3:
        return 1e6, "um"
    if peak_max < 1.0:
        return 1e3, "mm"
    return 1.0, "m"


def _t_show(res: ModeResult) -> float:
    """End of the time axis: the run, or 1.3 x the last switch when every joint has switched
    long before the end (structural decay alone afterwards would squeeze the history)."""
    d = res.decay
    t_end = float(d.t_s[-1]) if d.n_cycles else 1.0
    sw = d.switch_t_s[np.isfinite(d.switch_t_s)]
    never = np.isfinite(d.eps_ref) & (d.eps_ref < d.peak0)
    if sw.size and sw.size == int(never.sum()) and 1.3 * sw.max() < 0.5 * t_end:
        return 1.3 * float(sw.max())
    return t_end


def signal_from_envelope(
    res: ModeResult, samples_per_cycle: int = 32
) -> tuple[np.ndarray, np.ndarray]:
    r"""A displacement history consistent with the envelope: ``W(t) cos(phase(t))``.

    .. math::

        x(t) = W(t) \cos\theta(t), \qquad \theta = 2\pi (i - 1 + \tau), \quad
        W = W^{i-1} + (W^i - W^{i-1})\, \tau

    with ``tau`` the fraction of cycle ``i`` elapsed (its period ``1/f^i``): a peak at
    every cycle boundary, the cycle's frequency inside it. An illustration, not a time
    integration.

    Returns
    -------
    t_s, x_m : ndarray, shape (n_samples,)
        At most 200,000 samples (fewer per cycle for long runs).
    """
    d = res.decay
    n = d.n_cycles
    k = int(max(4, min(samples_per_cycle, _MAX_SAMPLES // max(n, 1))))
    tau = np.arange(k) / k
    t0, t1 = d.t_start, d.t_s
    w0, w1 = d.peak_start, d.peak_m
    t = (t0[:, None] + (t1 - t0)[:, None] * tau[None, :]).ravel()
    w = (w0[:, None] + (w1 - w0)[:, None] * tau[None, :]).ravel()
    x = w * np.cos(2 * np.pi * tau)[None, :].repeat(n, axis=0).ravel()
    if n:
        t = np.append(t, t1[-1])
        x = np.append(x, w1[-1])
    return t, x


def envelope_figure(res: ModeResult) -> Figure:
    """Displacement history implied by the envelope, with the envelope ``+-W``.

    Parameters
    ----------
    res : ModePrediction
        One mode's result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.decay
    fig, ax = _figure()
    s, unit = _scale(d.peak0)
    t, x = signal_from_envelope(res)
    ax.plot(t, x * s, lw=0.6, color="0.35", label="displacement (cosine at each cycle's f)")
    te = np.concatenate(([0.0], d.t_s))
    we = np.concatenate(([d.peak0], d.peak_m)) * s
    ax.plot(te, we, color="C3", lw=1.5, label="envelope: peak of each cycle")
    ax.plot(te, -we, color="C3", lw=1.5)
    fin = d.eps_ref[np.isfinite(d.eps_ref) & (d.eps_ref > 0)]
    if fin.size:
        ax.axhline(
            fin.max() * s,
            color="C0",
            lw=0.8,
            ls="--",
            label=(
                f"largest eps_ref ({fin.max() * s:.3g} {unit}): first joint opens"
                if fin.min() < fin.max()
                else f"eps_ref ({fin.max() * s:.3g} {unit}): the joint opens"
            ),
        )
        if fin.min() < fin.max():
            ax.axhline(
                fin.min() * s,
                color="C2",
                lw=0.8,
                ls=":",
                label=f"smallest eps_ref ({fin.min() * s:.3g} {unit}): last joint opens",
            )
    # after the last joint opens the mode only floats; the same window as the frequency
    # plot keeps the decay itself readable
    t_show = _t_show(res)
    ax.set_xlim(0.0, t_show)
    ax.set_xlabel("time t (s)" + _cut_note(res, t_show))
    ax.set_ylabel(f"reference displacement ({unit})")
    ax.set_title(
        f"mode {d.mode}: free decay from a {d.peak0 * s:.3g} {unit} peak "
        f"({d.n_cycles} cycles, stopped by: {d.stop_reason})"
    )
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def log_decrement_figure(res: ModeResult) -> Figure:
    """Logarithmic decrement of each cycle against its starting peak (the paper's Figs. 14-16a).

    Parameters
    ----------
    res : ModePrediction
        One mode's result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.decay
    fig, ax = _figure()
    s, unit = _scale(d.peak0)
    # a cycle that ended the motion drops to the dead point: not a decrement of a cycle
    ok = np.isfinite(d.delta_exact) & (d.xi < 1.0)
    ax.plot(d.peak_start[ok] * s, d.delta_exact[ok], ".-", ms=3, lw=0.8, label="ln(W0/W1) (exact)")
    ax.plot(
        d.peak_start[ok] * s,
        d.delta_paper[ok],
        ".",
        ms=2,
        color="C1",
        alpha=0.7,
        label="1 - W1/W0 (the paper's Eq. 36)",
    )
    ax.set_xlabel(f"peak at the start of the cycle ({unit})")
    ax.set_ylabel("logarithmic decrement (-)")
    ax.set_title(f"mode {d.mode}: logarithmic decrement against amplitude")
    if np.any(d.delta_paper[ok] > 0):
        pos = d.delta_paper[ok][d.delta_paper[ok] > 0]
        if pos.max() / pos.min() > 100:
            ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def frequency_figure(res: ModeResult) -> Figure:
    """Frequency of each cycle against time, with the limits and the joints' switch times.

    Parameters
    ----------
    res : ModePrediction
        One mode's result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.decay
    fig, ax = _figure()
    edges = np.concatenate((d.t_start, d.t_s[-1:]))
    ax.stairs(d.freq_hz, edges, lw=1.2, baseline=None, label="frequency of each cycle")
    ax.axhline(
        d.f_contact_hz,
        color="C3",
        ls="--",
        lw=0.8,
        label=f"all joints in contact: {d.f_contact_hz:.4g} Hz",
    )
    if d.f_floating_hz > 0:
        ax.axhline(
            d.f_floating_hz,
            color="C2",
            ls=":",
            lw=0.8,
            label=f"all joints floating: {d.f_floating_hz:.4g} Hz",
        )
    sw = d.switch_t_s[np.isfinite(d.switch_t_s)]
    if sw.size:
        lo = ax.get_ylim()[0]
        ax.plot(
            sw,
            np.full(sw.size, lo),
            "|",
            color="k",
            ms=10,
            label=f"a joint stops making contact ({sw.size})",
        )
    t_show = _t_show(res)
    ax.set_xlim(0.0, t_show)
    ax.set_xlabel("time t (s)" + _cut_note(res, t_show))
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(f"mode {d.mode}: frequency against time")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return fig


def contact_timeline_figure(res: ModeResult, max_columns: int = 1500) -> Figure:
    """Joint-contact timeline: one row per joint (largest eps_ref on top), dark while in contact.

    Drawn on a uniform time grid of at most ``max_columns`` columns, each joint dark from
    the start until its switch time, so the image stays small for 10^4 cycles x 500
    joints.

    Parameters
    ----------
    res : ModePrediction
        One mode's result.
    max_columns : int
        Columns of the image at the most.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.decay
    nj = len(d.joint_names)
    order = np.argsort(-np.where(np.isfinite(d.eps_ref), d.eps_ref, -1.0), kind="stable")
    t_end = _t_show(res)
    ncol = int(min(max_columns, max(d.n_cycles, 1) * 4))
    tc = (np.arange(ncol) + 0.5) * t_end / ncol
    # the peaks fall monotonically, so a joint is in contact from the start until its
    # interpolated switch time (to the end if it never opens): the same instants as the
    # ticks, finer than the per-cycle flags of Decay.contact within long cycles
    run_end = float(d.t_s[-1]) if d.n_cycles else 0.0
    closed = d.contact[0] if d.n_cycles else np.zeros(nj, bool)
    until = np.where(np.isfinite(d.switch_t_s), d.switch_t_s, np.where(closed, run_end, 0.0))
    img = tc[None, :] < until[order][:, None]
    height = float(np.clip(1.5 + 0.18 * nj, 3.0, 9.0))
    fig, ax = _figure((9.0, height))
    from matplotlib.colors import ListedColormap

    ax.imshow(
        img,
        aspect="auto",
        interpolation="nearest",
        origin="upper",
        cmap=ListedColormap(["#f2f2f2", "#1f5fa8"]),
        vmin=0,
        vmax=1,
        extent=(0.0, t_end, nj - 0.5, -0.5),
    )
    ax.set_xlabel("time t (s)" + _cut_note(res, t_end))
    if nj <= 40:
        ax.set_yticks(np.arange(nj))
        ax.set_yticklabels([d.joint_names[j] for j in order], fontsize=7)
        ax.set_ylabel("joint (largest eps_ref on top)")
    else:
        ax.set_ylabel(f"joint rank by eps_ref ({nj} joints, largest on top)")
    sw = d.switch_t_s[order]
    ok = np.isfinite(sw)
    ax.plot(
        sw[ok],
        np.flatnonzero(ok),
        "|",
        color="C3",
        ms=4 if nj > 40 else 8,
        label="stops making contact",
    )
    from matplotlib.patches import Patch

    handles = [Patch(color="#1f5fa8", label="in contact"), Patch(color="#f2f2f2", label="floating")]
    if ok.any():
        handles.append(ax.get_lines()[-1])
    ax.legend(handles=handles, fontsize=8, loc="lower right", framealpha=0.9)
    ax.set_title(f"mode {d.mode}: joint contact timeline (mode-switch history)")
    return fig


def loss_share_figure(res: ModeResult, top: int = 20) -> Figure:
    """Share of the dissipated energy of the ``top`` joints, stacked by mechanism (%).

    Parameters
    ----------
    res : ModePrediction
        One mode's result.
    top : int
        Joints shown at the most (those that dissipate most).

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.decay
    e = joint_energy(res)
    v_total = float(e["total"].sum())
    struct = (
        float(np.dot(np.asarray(_energy_start(res)), d.xi_mechanism["structural"]))
        if d.n_cycles
        else 0.0
    )
    total = v_total + struct
    order = np.argsort(-e["total"], kind="stable")[:top]
    order = order[e["total"][order] > 0]
    fig, ax = _figure((8.0, float(np.clip(1.2 + 0.3 * max(order.size, 1), 3.0, 9.0))))
    y = np.arange(order.size)
    left = np.zeros(order.size)
    colours = {"friction": "C0", "impact": "C3", "gravity": "C2"}
    for mech, col in colours.items():
        val = 100.0 * e[mech][order] / total if total > 0 else np.zeros(order.size)
        if np.any(val > 0):
            ax.barh(y, val, left=left, color=col, label=mech)
        left += val
    ax.set_yticks(y)
    ax.set_yticklabels([d.joint_names[j] for j in order], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("share of the energy dissipated over the run (%)")
    share_s = 100.0 * struct / total if total > 0 else 0.0
    ax.set_title(
        f"mode {d.mode}: "
        + (f"the {order.size} joints that dissipate most " if order.size != 1 else "the joint ")
        + f"(structural damping: {share_s:.1f} %)"
    )
    if order.size:
        ax.legend(fontsize=8, loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    return fig


def plot_envelope(path: str | os.PathLike[str], res: ModeResult) -> Path:
    """Write :func:`envelope_figure` to ``path`` atomically; return the path."""
    return _save(envelope_figure(res), path)


def plot_log_decrement(path: str | os.PathLike[str], res: ModeResult) -> Path:
    """Write :func:`log_decrement_figure` to ``path`` atomically; return the path."""
    return _save(log_decrement_figure(res), path)


def plot_frequency(path: str | os.PathLike[str], res: ModeResult) -> Path:
    """Write :func:`frequency_figure` to ``path`` atomically; return the path."""
    return _save(frequency_figure(res), path)


def plot_contact_timeline(
    path: str | os.PathLike[str], res: ModeResult, max_columns: int = 1500
) -> Path:
    """Write :func:`contact_timeline_figure` to ``path`` atomically; return the path."""
    return _save(contact_timeline_figure(res, max_columns), path)


def plot_loss_share(path: str | os.PathLike[str], res: ModeResult, top: int = 20) -> Path:
    """Write :func:`loss_share_figure` to ``path`` atomically; return the path."""
    return _save(loss_share_figure(res, top), path)


def _cut_note(res: ModeResult, t_show: float) -> str:
    t_end = float(res.decay.t_s[-1]) if res.decay.n_cycles else 0.0
    if t_show < t_end:
        return f"  [shown to {t_show:.3g} s of {t_end:.3g} s: every joint open after that]"
    return ""


def _energy_start(res: ModeResult) -> np.ndarray:
    from jointnet.decay.force_law import potential_energy

    return np.asarray(potential_energy(res.inp.law, res.decay.peak_start), dtype=float)
