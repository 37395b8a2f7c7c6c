"""Curves of the paper's single-joint cases: the prediction and its time-domain reference.

:func:`prediction_curves` turns a prediction into :class:`~jointnet.validation.DecayCurves`;
:func:`reference_curves` runs the case's reference (the bilinear oscillator of Eq. 1 for
configuration 1, the two-cantilever impact model for configuration 2) and extracts the
same curves, for :func:`jointnet.validation.compare_curves`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from jointnet.decay.single import SingleJointDecay
from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.paper.beams import positive as _pos
from jointnet.paper.cases import SingleJointCase
from jointnet.validation.curves import DecayCurves, leading_run

__all__ = ["prediction_curves", "reference_curves"]


def prediction_curves(
    case: SingleJointCase, decay: SingleJointDecay, label: str = "prediction"
) -> DecayCurves:
    """Curves of a prediction, with the displacement it implies (see :class:`DecayCurves`).

    The implied displacement is ``peak(t) cos(theta(t))`` with ``theta`` advancing by
    ``2 pi`` per predicted cycle, the peak interpolated linearly between cycle ends; it
    shows the envelope and the phase the prediction implies, not the waveform.
    """
    peak = np.concatenate(([case.peak0], np.asarray(decay.a_m) + case.peak_offset))
    t_peak = np.concatenate(([0.0], np.asarray(decay.t_s)))
    n = decay.n_cycles
    per_cycle = 48
    s = np.linspace(0.0, float(n), n * per_cycle + 1)
    t_imp = np.interp(s, np.arange(n + 1), t_peak)
    env = np.interp(s, np.arange(n + 1), peak)
    x = env * np.cos(2.0 * np.pi * s)
    ok = np.isfinite(decay.delta_a_exact)
    return DecayCurves(
        label=label,
        t_peak=frozen_array(t_peak),
        peak=frozen_array(peak),
        t_freq=frozen_array(decay.t_s),
        freq_hz=frozen_array(decay.freq_hz),
        peak_at_freq=frozen_array(peak[:-1]),
        delta_peak=frozen_array(peak[:-1][ok]),
        delta=frozen_array(np.asarray(decay.delta_a_exact)[ok]),
        t=frozen_array(t_imp),
        x=frozen_array(x),
    )


def reference_curves(
    case: SingleJointCase,
    t_end: float,
    *,
    decay: SingleJointDecay | None = None,
    samples_per_cycle: int = 64,
    max_cycles: int = 120,
) -> DecayCurves:
    """Run the case's time-domain reference and extract its curves.

    - ``"bilinear"`` (configuration 1): the bilinear oscillator of Eq. (1) with the
      case's ``f0, f1, eps`` gives the **frequency** reference. Its viscous damping is
      not the joint friction, and viscous damping would also act while the beam floats
      as a rigid body (where the beam's structural damping does not), so the reference
      is undamped and is run at the *predicted* amplitudes: for each predicted cycle
      ``i`` (at most ``max_cycles`` of them, evenly spread), Eq. (1) is integrated
      piecewise exactly (:func:`jointnet.sim.bilinear.simulate_bilinear`) from rest at
      the cycle's starting peak ``eps + a^{i-1}`` and the time to the next peak is its
      period. It needs ``decay``. There is no time-domain reference of the friction
      envelope: ``t`` and ``x`` are None and the peaks are the prediction's.
    - ``"two_cantilever"`` (configuration 2): the event-driven two-tip impact model
      (:func:`jointnet.sim.two_cantilever.simulate_impact_events`) for ``t_end``, both
      tips released from rest at ``peak0``; the displacement is their mass centre;
      peaks are parabola-refined (:func:`jointnet.sim.extract.find_peaks`); cycles run
      between up-going zero crossings (cubic Hermite with the velocity); decrements are
      ``ln`` of successive peaks.

    Parameters
    ----------
    case : SingleJointCase
    t_end : float
        Simulated span (s), configuration 2.
    decay : SingleJointDecay, optional
        The prediction whose amplitudes the bilinear reference is run at.
    samples_per_cycle : int
        Output samples per cycle (of ``f1``, or of the faster tip).
    max_cycles : int
        Most predicted cycles given a bilinear run.

    Returns
    -------
    DecayCurves

    Notes
    -----
    Cost: a bilinear run is a few ``solve_ivp`` pieces (~10 ms); the two-tip model
    takes ~10 ms per cycle while impacting.
    """
    from jointnet.sim.extract import find_peaks, zero_crossings

    if case.reference == "bilinear":
        from jointnet.sim.bilinear import BilinearOscillator, simulate_bilinear

        if decay is None:
            raise InputError("the bilinear reference needs the prediction", item="decay")
        osc = replace(case.reference_system, damping_ratio=0.0)
        assert isinstance(osc, BilinearOscillator)
        starts = np.concatenate(([case.a0], np.asarray(decay.a_m)[:-1]))
        pick = np.unique(
            np.linspace(0, decay.n_cycles - 1, min(max_cycles, decay.n_cycles)).astype(int)
        )
        pick = pick[starts[pick] > 0.0]
        freq = np.empty(pick.size)
        for j, i in enumerate(pick):
            w0 = case.clearance + float(starts[i])
            period_guess = 1.0 / float(decay.freq_hz[i])
            span = 1.3 * period_guess
            h = simulate_bilinear(osc, w0, span, n_out=4 * samples_per_cycle + 1)
            pk = find_peaks(np.asarray(h.t), np.asarray(h.w))
            if pk.t.size == 0:  # pragma: no cover - the span holds one full period
                raise RuntimeError("no peak in the bilinear reference run")
            freq[j] = 1.0 / float(pk.t[0])
        peak_pred = np.concatenate(([case.peak0], np.asarray(decay.a_m) + case.peak_offset))
        t_pred = np.concatenate(([0.0], np.asarray(decay.t_s)))
        return DecayCurves(
            label="bilinear Eq. (1) at the predicted amplitudes",
            t_peak=frozen_array(t_pred),
            peak=frozen_array(peak_pred),
            t_freq=frozen_array(np.asarray(decay.t_s)[pick]),
            freq_hz=frozen_array(freq),
            peak_at_freq=frozen_array(peak_pred[pick]),
            delta_peak=frozen_array([]),
            delta=frozen_array([]),
        )
    if case.reference != "two_cantilever":
        raise InputError(f"no time-domain reference for this case ({case.reference})", item="case")
    from jointnet.sim.two_cantilever import simulate_impact_events

    t_end = _pos(t_end, "t_end")
    sys_ = case.reference_system
    ev = simulate_impact_events(
        sys_, case.peak0, t_end, dt_out=1.0 / (samples_per_cycle * max(sys_.f1, sys_.f2))
    )
    t = np.asarray(ev.t)
    mt = sys_.m1 + sys_.m2
    x = (sys_.m1 * np.asarray(ev.x1) + sys_.m2 * np.asarray(ev.x2)) / mt
    v = (sys_.m1 * np.asarray(ev.v1) + sys_.m2 * np.asarray(ev.v2)) / mt
    pk = find_peaks(t, x)
    t_peak = np.concatenate(([0.0], pk.t))
    peak = np.concatenate(([case.peak0], pk.value))
    tc = zero_crossings(t, x, v, direction="up")
    freq = 1.0 / np.diff(tc)
    t_freq = tc[1:]
    peak_at_freq = np.interp(tc[:-1], t_peak, peak)
    label = "two-cantilever impact simulation (mass centre)"
    amp = peak - case.peak_offset
    pos = leading_run(amp > 0.0)
    amp_p = amp[pos]
    delta = np.log(amp_p[:-1] / amp_p[1:]) if amp_p.size > 1 else np.empty(0)
    return DecayCurves(
        label=label,
        t_peak=frozen_array(t_peak),
        peak=frozen_array(peak),
        t_freq=frozen_array(t_freq),
        freq_hz=frozen_array(freq),
        peak_at_freq=frozen_array(peak_at_freq),
        delta_peak=frozen_array(peak[pos][:-1]),
        delta=frozen_array(delta),
        t=frozen_array(t),
        x=frozen_array(x),
    )
