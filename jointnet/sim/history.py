"""What a reference run returns: :class:`TimeHistory`, and how it is recorded and packed.

- :class:`_Recorder` keeps, while the penalty integration runs
  (:func:`jointnet.sim.penalty.simulate`), the uniformly spaced samples (thinned by 2
  when more than ``max_samples``), the peak of each cycle and each joint's contact
  intervals, in bounded memory.
- :func:`history_from` packs a run's samples, peaks and contact intervals into a
  :class:`TimeHistory`, for the penalty and the exact (:mod:`jointnet.sim.exact`)
  integrations alike: frequencies, decrements and the per-cycle contact table are
  derived the same way for both.

A cycle runs from one up-crossing of the oscillation centre (the gravity equilibrium of
the reference DOF, 0 without gravity) to the next; its peak is the largest maximum in it
(higher-mode ripples are not cycles). Per cycle: peak, time, frequency
``1 / (t_k - t_{k-1})`` and decrement (Eq. 36's two forms); per joint: its contact
intervals and last contact time.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from scipy.optimize import brentq

from jointnet.model import frozen_array

__all__ = ["TimeHistory", "history_from", "STOP_REASONS"]

#: Values of :attr:`TimeHistory.stop_reason`.
STOP_REASONS = (
    "cycles", "t_end", "peak_floor", "no_loss", "no_crossing", "wall_time", "interrupted"
)  # fmt: skip


@dataclass(frozen=True)
class TimeHistory:
    """A simulated free decay of one mode (notes of :mod:`jointnet.sim.history`).

    Attributes
    ----------
    mode : int
        1-based all-contact mode the motion starts in.
    t : ndarray, shape (n,)
        Sample times (s), uniform (decimated for long runs).
    w : ndarray, shape (n,)
        Reference displacement at the samples (m, or rad for a rotation reference).
    peak_t, peak_w : ndarray, shape (n_cycles + 1,)
        Time (s) and value (m) of the peak ending each cycle; entry 0 is the release.
    w_centre : float
        Oscillation centre: the reference DOF in the gravity equilibrium (m).
    freq_t : ndarray, shape (n_cycles,)
        Mid time of each cycle (s).
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle, ``1 / (peak_t[k] - peak_t[k-1])`` (Hz).
    delta_exact, delta_paper : ndarray, shape (n_cycles,)
        Logarithmic decrement of each cycle, ``ln(a_{k-1}/a_k)`` and ``1 - a_k/a_{k-1}``
        with ``a = peak_w - w_centre`` (Eq. 36's two forms).
    joint_names : tuple of str, length J
        Joints with clearance DOFs, in model order.
    contact_intervals : tuple of ndarray, length J
        Per joint, ``(n_i, 2)`` start and end times (s) of its contacts (any of its
        clearance DOFs beyond its clearance).
    last_contact_t : ndarray, shape (J,)
        End of each joint's last contact (s); NaN if it never touched.
    in_contact_at_end : ndarray of bool, shape (J,)
    contact_cycle : ndarray of bool, shape (n_cycles, J)
        The joint touched during the cycle.
    f_contact_hz : float
        Frequency of the start mode of the reduced model with every joint in contact.
    settings : Mapping
        What was used: modes kept, contact stiffness, damping ratios, tolerances.
    run_time_s : float
        Wall time of the integration (s), setup excluded (``settings["setup_s"]``).
    n_steps : int
    stopped_early : bool
        Stopped by the wall-time limit or by Ctrl-C (``stop_reason`` ``"interrupted"``):
        what was computed is returned.
    stop_reason : str
        One of :data:`STOP_REASONS`.
    """

    mode: int
    t: np.ndarray
    w: np.ndarray
    peak_t: np.ndarray
    peak_w: np.ndarray
    w_centre: float
    freq_t: np.ndarray
    freq_hz: np.ndarray
    delta_exact: np.ndarray
    delta_paper: np.ndarray
    joint_names: tuple[str, ...]
    contact_intervals: tuple[np.ndarray, ...] = field(repr=False)
    last_contact_t: np.ndarray = field(repr=False)
    in_contact_at_end: np.ndarray = field(repr=False)
    contact_cycle: np.ndarray = field(repr=False)
    f_contact_hz: float = 0.0
    settings: Mapping[str, Any] = field(default_factory=dict, repr=False)
    run_time_s: float = 0.0
    n_steps: int = 0
    stopped_early: bool = False
    stop_reason: str = ""

    @property
    def n_cycles(self) -> int:
        return int(self.freq_hz.size)

    @property
    def amplitude(self) -> np.ndarray:
        """Peak about the oscillation centre, ``peak_w - w_centre`` (m), shape (n_cycles + 1,)."""
        return self.peak_w - self.w_centre



def history_from(
    mode: int, t, w, peak_t, peak_w, w_centre: float, joint_names: tuple[str, ...],
    intervals: list, in_contact_end, f_contact_hz: float, settings: dict, run_s: float,
    n_steps: int, stopped_early: bool, reason: str,
) -> TimeHistory:
    """A :class:`TimeHistory` from a run's samples, peaks and closed contact intervals.

    Shared by the penalty integration (:func:`jointnet.sim.penalty.simulate`) and the
    exact event-driven one (:func:`jointnet.sim.exact.simulate_exact`): frequencies,
    decrements and the per-cycle contact table are derived here the same way for both.
    """
    intervals = [frozen_array(np.asarray(iv, float).reshape(-1, 2)) for iv in intervals]
    n_j = len(intervals)
    last = np.array([iv[-1, 1] if iv.size else np.nan for iv in intervals])
    peak_t = np.asarray(peak_t, dtype=float)
    peak_w = np.asarray(peak_w, dtype=float)
    a = peak_w - w_centre
    dt = np.diff(peak_t)
    freq = 1.0 / dt if dt.size else np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = a[1:] / a[:-1]
        d_exact = np.where(ratio > 0, -np.log(np.where(ratio > 0, ratio, 1.0)), np.nan)
    d_paper = 1.0 - ratio
    n_c = dt.size
    cc = np.zeros((n_c, n_j), bool)
    for p, iv in enumerate(intervals):
        if iv.size and n_c:
            # A contact [s, e] touches cycle k = (peak_t[k], peak_t[k+1]] when it overlaps it.
            lo = np.searchsorted(peak_t, iv[:, 0], side="left") - 1
            hi = np.searchsorted(peak_t, iv[:, 1], side="left") - 1
            for s_, e_ in zip(np.clip(lo, 0, n_c - 1), np.clip(hi, 0, n_c - 1), strict=True):
                cc[s_ : e_ + 1, p] = True
    return TimeHistory(
        mode=int(mode),
        t=frozen_array(t),
        w=frozen_array(w),
        peak_t=frozen_array(peak_t),
        peak_w=frozen_array(peak_w),
        w_centre=float(w_centre),
        freq_t=frozen_array(0.5 * (peak_t[1:] + peak_t[:-1])),
        freq_hz=frozen_array(freq),
        delta_exact=frozen_array(d_exact),
        delta_paper=frozen_array(d_paper),
        joint_names=tuple(joint_names),
        contact_intervals=tuple(intervals),
        last_contact_t=frozen_array(last),
        in_contact_at_end=frozen_array(np.asarray(in_contact_end, bool), dtype=bool),
        contact_cycle=frozen_array(cc, dtype=bool),
        f_contact_hz=float(f_contact_hz),
        settings=MappingProxyType(settings),
        run_time_s=run_s,
        n_steps=n_steps,
        stopped_early=stopped_early,
        stop_reason=reason,
    )


class _Recorder:
    """Samples, peaks, cycles and contact intervals, in bounded memory."""

    def __init__(self, n_joints: int, dt_out: float, max_samples: int, w0: float, wc: float):
        self.dt_out = dt_out
        self.max_samples = max_samples
        self.t: list[float] = [0.0]
        self.w: list[float] = [w0]
        self.next_sample = dt_out
        self.wc = wc
        self.peak_t = [0.0]
        self.peak_w = [w0]
        self.cur_max: tuple[float, float] | None = None
        self.started = False  # first up-crossing seen
        self.intervals: list[list[list[float]]] = [[] for _ in range(n_joints)]
        self.open_at = np.full(n_joints, np.nan)
        self.contact_since_cycle = False

    def sample(self, t_new: float, dense) -> None:
        if self.next_sample > t_new:
            return
        ts = np.arange(self.next_sample, t_new + 1e-15 * max(1.0, t_new), self.dt_out)
        if ts.size:
            self.t.extend(ts.tolist())
            self.w.extend(dense(ts).tolist())
            self.next_sample = ts[-1] + self.dt_out
        if len(self.t) > self.max_samples:
            self.t = self.t[::2]
            self.w = self.w[::2]
            self.dt_out *= 2.0
            self.next_sample = self.t[-1] + self.dt_out

    def maximum(self, t: float, w: float) -> None:
        if self.started and (self.cur_max is None or w > self.cur_max[1]):
            self.cur_max = (t, w)

    def up_crossing(self) -> bool:
        """A cycle boundary; returns True if a cycle was completed."""
        done = False
        if self.started and self.cur_max is not None:
            self.peak_t.append(self.cur_max[0])
            self.peak_w.append(self.cur_max[1])
            done = True
        self.started = True
        self.cur_max = None
        return done

    def contact(self, t_old: float, t_new: float, d_old, d_new, joint_entries, d_at) -> None:
        """Record contact changes in a step; ``d_at(t)`` gives every penetration at ``t``."""
        for p, ent in enumerate(joint_entries):
            do, dn = float(np.max(d_old[ent])), float(np.max(d_new[ent]))
            was, now = do > 0.0, dn > 0.0
            if was == now:
                continue
            try:
                tc = brentq(
                    lambda tt, _e=ent: float(np.max(d_at(tt)[_e])),
                    t_old,
                    t_new,
                    xtol=1e-13 * max(1.0, t_new),
                )
            except ValueError:  # no sign change of the interpolant: the linear estimate
                tc = t_old + do / (do - dn) * (t_new - t_old)
            if now:
                self.open_at[p] = tc
                self.contact_since_cycle = True
            else:
                self.intervals[p].append([float(self.open_at[p]), tc])
                self.open_at[p] = np.nan


