r"""Agreement of a decay prediction with a reference, as curves (library, no I/O).

A decay, predicted or simulated, becomes a :class:`DecayCurves` (peaks against time,
frequency per cycle, log decrement per cycle); :func:`compare_curves` measures the
envelope and per-cycle frequency errors of one against the other down to a fraction of
the initial peak, as a :class:`Comparison`. The paper's single-joint cases make their
curves in :mod:`jointnet.paper.references`; the structure-level metrics (prediction
against the FE time simulation) are in :mod:`jointnet.validation.structure`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = ["DecayCurves", "Comparison", "compare_curves", "leading_run"]


@dataclass(frozen=True)
class DecayCurves:
    """A decay as curves for plots and comparisons (prediction or reference).

    Attributes
    ----------
    label : str
    t_peak, peak : ndarray, shape (k,)
        Times (s) and values (m) of the positive peaks of the reference displacement,
        starting with the release ``(0, peak0)``.
    t_freq, freq_hz : ndarray, shape (j,)
        End time (s) and frequency (Hz) of each cycle.
    peak_at_freq : ndarray, shape (j,)
        Peak (m) at the start of each of those cycles.
    delta_peak, delta : ndarray, shape (i,)
        Peak at the start of a cycle (m) and the cycle's log decrement ``ln(a0/a1)``
        (-) of the amplitude (for configuration 1 the overshoot ``peak - eps``).
    t, x : ndarray, shape (n,) or None
        A displacement history (s, m): the reference's, or the one the prediction
        implies (the envelope times a cosine at the predicted frequency).
    """

    label: str
    t_peak: np.ndarray
    peak: np.ndarray
    t_freq: np.ndarray
    freq_hz: np.ndarray
    peak_at_freq: np.ndarray
    delta_peak: np.ndarray
    delta: np.ndarray
    t: np.ndarray | None = None
    x: np.ndarray | None = None


def leading_run(mask: np.ndarray) -> np.ndarray:
    """``mask`` with everything after its first False set to False (the leading run).

    Examples
    --------
    >>> leading_run(np.array([True, True, False, True])).tolist()
    [True, True, False, False]
    """
    keep = np.array(mask, dtype=bool)
    if keep.size and not np.all(keep):
        keep[int(np.argmin(keep)) :] = False
    return keep


@dataclass(frozen=True)
class Comparison:
    """Agreement of a prediction with a reference, down to a fraction of the start.

    Attributes
    ----------
    down_to : float
        The comparison covers the reference's peaks ``>= down_to * peak0`` (the leading
        run) and the cycles that end before the last of them (-).
    t_stop : float
        Time of the last compared peak (s).
    n_peaks, n_cycles : int
        Compared peaks and frequency cycles.
    envelope_error : ndarray, shape (n_peaks,)
        ``peak_pred(t_k) / peak_ref(t_k) - 1`` at the reference peak times (-), the
        prediction interpolated linearly between its cycle ends.
    envelope_error_of_peak0 : ndarray, shape (n_peaks,)
        ``(peak_pred - peak_ref) / peak0`` (-).
    freq_error : ndarray, shape (n_cycles,)
        ``f_pred / f_ref - 1`` per reference cycle (-), the prediction's frequency of
        the cycle in which the reference cycle ends.
    max_envelope_error, max_envelope_error_of_peak0, max_freq_error : float
        Largest absolute values (-).
    """

    down_to: float
    t_stop: float
    n_peaks: int
    n_cycles: int
    envelope_error: np.ndarray
    envelope_error_of_peak0: np.ndarray
    freq_error: np.ndarray
    max_envelope_error: float
    max_envelope_error_of_peak0: float
    max_freq_error: float

    def to_dict(self) -> dict[str, float | int]:
        """The scalar numbers, JSON-ready."""
        return {
            "down_to": self.down_to,
            "t_stop_s": self.t_stop,
            "n_peaks": self.n_peaks,
            "n_cycles": self.n_cycles,
            "max_envelope_error": self.max_envelope_error,
            "max_envelope_error_of_peak0": self.max_envelope_error_of_peak0,
            "max_freq_error": self.max_freq_error,
        }


def compare_curves(pred: DecayCurves, ref: DecayCurves, *, down_to: float = 0.1) -> Comparison:
    """Envelope and per-cycle frequency errors of ``pred`` against ``ref``.

    .. math::

        e_k = \\frac{\\hat p(t_k)}{p_k} - 1, \\qquad
        e^f_j = \\frac{\\hat f(t_j)}{f_j} - 1

    over the reference's leading run of peaks ``p_k >= down_to p_0`` and the reference
    cycles ending by the last of them. A reference without a displacement history
    (``ref.t is None``: configuration 1's frequency reference) gives no envelope errors
    (empty, ``nan``). ``\\hat p`` interpolates the predicted peaks
    linearly in time; ``\\hat f(t)`` is the frequency of the predicted cycle that
    contains ``t`` (the first cycle ending at or after ``t``).

    Parameters
    ----------
    pred, ref : DecayCurves
    down_to : float
        Fraction of the initial peak (-), in (0, 1).

    Returns
    -------
    Comparison

    Examples
    --------
    >>> t = np.array([0.0, 1.0, 2.0]); p = np.array([1.0, 0.8, 0.6])
    >>> c = DecayCurves("a", t, p, t[1:], np.array([1.0, 1.0]), p[:-1], p[:-1], p[:-1],
    ...                 t=t, x=p)
    >>> compare_curves(c, c).max_envelope_error
    0.0
    """
    if not 0.0 < down_to < 1.0:
        raise InputError("must lie in (0, 1)", item="down_to")
    p0 = float(ref.peak[0])
    keep = leading_run(np.asarray(ref.peak) >= down_to * p0)
    tk, pk = np.asarray(ref.t_peak)[keep], np.asarray(ref.peak)[keep]
    t_stop = float(tk[-1])
    if ref.t is None:
        # a frequency-only reference (configuration 1): its peaks are the prediction's
        env = env0 = np.empty(0)
    else:
        pred_pk = np.interp(tk, pred.t_peak, pred.peak)
        env = pred_pk / pk - 1.0
        env0 = (pred_pk - pk) / p0
    sel = np.asarray(ref.t_freq) <= t_stop
    tf, ff = np.asarray(ref.t_freq)[sel], np.asarray(ref.freq_hz)[sel]
    idx = np.clip(np.searchsorted(pred.t_freq, tf), 0, len(pred.t_freq) - 1)
    fe = np.asarray(pred.freq_hz)[idx] / ff - 1.0

    def amax(a: np.ndarray) -> float:
        return float(np.max(np.abs(a))) if a.size else math.nan

    return Comparison(
        down_to=float(down_to),
        t_stop=t_stop,
        n_peaks=int(tk.size),
        n_cycles=int(tf.size),
        envelope_error=frozen_array(env),
        envelope_error_of_peak0=frozen_array(env0),
        freq_error=frozen_array(fe),
        max_envelope_error=amax(env),
        max_envelope_error_of_peak0=amax(env0),
        max_freq_error=amax(fe),
    )
