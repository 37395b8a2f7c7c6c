r"""The predicted frequency against the reference's at equal peak (library, no I/O).

The prediction gives a frequency law ``f(W)`` of the peak ``W`` of the reference DOF
(m): the exact period of its force law, sampled at the start peak of each predicted
cycle (:attr:`jointnet.decay.cycle_stepper.Decay.freq_hz`, ``peak_start``). The
reference (:class:`jointnet.sim.history.TimeHistory`) gives the peaks ``a_k`` about the
oscillation centre at the times ``t_k`` that end its cycles. :func:`freq_at_equal_peak`
compares the two at equal peak:

.. math::

    \bar a_k = \tfrac12 (a_k + a_{k+1}), \qquad
    \hat f_j = \frac{m}{\sum_{k=j}^{j+m-1} 1 / f(\bar a_k)}, \qquad
    f_j = \frac{m}{t_{j+m} - t_j}, \qquad e_j = \hat f_j / f_j - 1,

over windows of ``m`` consecutive reference cycles (:data:`WINDOW_CYCLES`).

Two readings, each measured (tests/test_freq_equal_peak.py, docs/validation.md):

- **A cycle is paired at its mean peak.** Reference cycle ``k`` runs from the peak
  ``a_k`` down to ``a_{k+1}``; its period is the law's period at an amplitude between
  the two, to first order at their mean. Pairing it with ``f(a_k)``, the start peak (as
  the page did until this release), adds ``f'(a) (a_k - a_{k+1}) / 2`` to the error: on
  a bilinear oscillator integrated to 1e-11 whose peak falls 6 % a cycle towards its
  breakpoint, 3.2 % where the pairing at the mean is within 0.1 %; on configuration 1 (a
  peak falling 1 mm a cycle near the 10 mm breakpoint) it made the worst cycle +15.6 %
  instead of +9.5 %.
- **Two cycles, not one.** The reference's cycle ends at the largest maximum between
  two up-crossings, so the ripple of the higher modes moves each peak time; an early
  peak shortens one cycle and lengthens the next by the same time. Over two cycles that
  error cancels for the middle peak and is halved for the outer ones. On configuration 2
  run with elastic contact and no damping from seven start peaks (20 to 1.2 mm), the
  peak-to-peak frequency of single cycles scatters 1.7-6x more than the up-crossing one
  (standard deviation 0.19-0.42 Hz against 0.04-0.25 Hz, of 10 Hz); on its validation
  run the worst cycle reads -11.3 % per cycle, -6.5 % over two cycles and -7.5 % from
  the up-crossings of the full history (which the saved references do not keep). On a
  bilinear oscillator with a 63.7 Hz ripple of 3 % of the clearance, two cycles halve
  the rms error (0.68 % to 0.27 %).

The errors keep their sign: negative is a prediction below the reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = ["WINDOW_CYCLES", "EqualPeakFrequency", "freq_at_equal_peak"]

#: Reference cycles per window of the frequency at equal peak (module notes).
WINDOW_CYCLES = 2


@dataclass(frozen=True)
class EqualPeakFrequency:
    """The predicted frequency against the reference's at equal peak, per window.

    Attributes
    ----------
    window : int
        Reference cycles per window (-).
    first_cycle : ndarray of int, shape (n,)
        0-based index of each window's first reference cycle.
    peak_m : ndarray, shape (n,)
        Mean of the window's cycle-mean peaks ``mean(a_bar)`` (m).
    f_ref_hz, f_pred_hz : ndarray, shape (n,)
        The reference's and the prediction's frequency over the window (Hz).
    rel_err : ndarray, shape (n,)
        ``f_pred / f_ref - 1`` (-), signed.
    n_outside : int
        Windows left out because a cycle's mean peak lies outside the predicted
        cycles' start peaks (the law is not sampled there).
    """

    window: int
    first_cycle: np.ndarray
    peak_m: np.ndarray
    f_ref_hz: np.ndarray
    f_pred_hz: np.ndarray
    rel_err: np.ndarray
    n_outside: int

    @property
    def worst(self) -> float:
        """The error of largest magnitude, with its sign (-); NaN without windows."""
        if not self.rel_err.size:
            return float("nan")
        return float(self.rel_err[int(np.argmax(np.abs(self.rel_err)))])

    @property
    def median(self) -> float:
        """Median error (-), the bias; NaN without windows."""
        return float(np.median(self.rel_err)) if self.rel_err.size else float("nan")

    @property
    def rms(self) -> float:
        """Root mean square error (-); NaN without windows."""
        return float(np.sqrt(np.mean(self.rel_err**2))) if self.rel_err.size else float("nan")


def freq_at_equal_peak(
    ref_peak_t: object,
    ref_peak: object,
    n_cycles: int,
    pred_peak: object,
    pred_freq_hz: object,
    *,
    window: int = WINDOW_CYCLES,
) -> EqualPeakFrequency:
    r"""Compare a predicted frequency law with a reference's cycles at equal peak.

    Parameters
    ----------
    ref_peak_t : array_like, shape (k,)
        Times of the reference's peaks (s): the release, then the end of each cycle.
    ref_peak : array_like, shape (k,)
        The peaks about the oscillation centre (m), paired with ``ref_peak_t``.
    n_cycles : int
        Reference cycles to compare (the first ``n_cycles``), ``<= k - 1``.
    pred_peak : array_like, shape (p,)
        Peaks at which the prediction's frequency is sampled (m), e.g. its cycles'
        start peaks, any order.
    pred_freq_hz : array_like, shape (p,)
        The prediction's frequency at those peaks (Hz), > 0.
    window : int
        Reference cycles per window, >= 1 (1: cycle by cycle).

    Returns
    -------
    EqualPeakFrequency

    Examples
    --------
    A reference of 10 Hz cycles against a prediction of 9.5 Hz at every peak:

    >>> t = np.arange(6) * 0.1; a = np.linspace(1.0, 0.5, 6)
    >>> r = freq_at_equal_peak(t, a, 5, [0.4, 1.0], [9.5, 9.5])
    >>> round(r.worst, 12), r.first_cycle.tolist()
    (-0.05, [0, 1, 2, 3])
    """
    t = np.asarray(ref_peak_t, dtype=float).reshape(-1)
    a = np.asarray(ref_peak, dtype=float).reshape(-1)
    wp = np.asarray(pred_peak, dtype=float).reshape(-1)
    fp = np.asarray(pred_freq_hz, dtype=float).reshape(-1)
    n = int(n_cycles)
    m = int(window)
    if t.shape != a.shape:
        raise InputError("ref_peak_t and ref_peak must have the same length", item="ref_peak")
    if wp.shape != fp.shape or not wp.size:
        raise InputError("pred_peak and pred_freq_hz: same length, >= 1", item="pred_freq_hz")
    if not 0 <= n <= t.size - 1:
        raise InputError(f"must lie in [0, {t.size - 1}], got {n}", item="n_cycles")
    if n and not np.all(np.diff(t[: n + 1]) > 0):
        raise InputError("must increase (s)", item="ref_peak_t")
    if m < 1:
        raise InputError(f"must be >= 1, got {m}", item="window")
    if not np.all(np.isfinite(fp)) or not np.all(fp > 0):
        raise InputError("must be finite and > 0 (Hz)", item="pred_freq_hz")
    order = np.argsort(wp)
    wp, fp = wp[order], fp[order]
    a_bar = 0.5 * (a[:n] + a[1 : n + 1])
    inside = (a_bar >= wp[0]) & (a_bar <= wp[-1])
    period_pred = 1.0 / np.interp(a_bar, wp, fp)
    starts = np.arange(max(n - m + 1, 0))
    ok = np.array([bool(np.all(inside[j : j + m])) for j in starts], dtype=bool)
    j = starts[ok]
    f_ref = m / (t[j + m] - t[j])
    f_pred = np.array([m / float(np.sum(period_pred[i : i + m])) for i in j])
    peak = np.array([float(np.mean(a_bar[i : i + m])) for i in j])
    return EqualPeakFrequency(
        window=m,
        first_cycle=frozen_array(j, dtype=int),
        peak_m=frozen_array(peak),
        f_ref_hz=frozen_array(f_ref),
        f_pred_hz=frozen_array(f_pred),
        rel_err=frozen_array(f_pred / f_ref - 1.0 if j.size else np.zeros(0)),
        n_outside=int(starts.size - j.size),
    )
