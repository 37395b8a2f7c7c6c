"""Validation metrics of a structure's decay prediction against its time simulation.

:func:`compare_metrics` measures a :class:`jointnet.decay.cycle_stepper.Decay` against a
:class:`jointnet.sim.penalty.TimeHistory` of the same model, mode and initial peak;
:func:`time_prediction` times the prediction as ``timeit`` does. ``jointnet compare``,
``scripts/make_validation.py`` and the tests call these; the single-joint curves are
compared by :mod:`jointnet.validation.curves`.

Metrics
-------
- ``t50``, ``t10``: time at which the peak about the oscillation centre first falls to
  50 % and 10 % of its initial value (linear between cycle peaks); relative error of the
  prediction against the simulation.
- frequency per cycle: the largest relative error of the prediction's cycle frequency
  against the simulation's, cycle by cycle (same index), over the cycles before the
  simulation's peak falls to 10 %.
- frequency at equal peak (``*_by_amplitude``: insensitive to a drift in time): the
  prediction's frequency law at each simulated cycle's mean peak against the
  simulation, over windows of two cycles (:mod:`jointnet.validation.frequency`, which
  gives the reasons and the checks); ``worst_rel_err_by_amplitude`` keeps the sign
  (negative: the prediction is below the reference), ``max_rel_err_by_amplitude`` is
  its magnitude, ``median_rel_err_by_amplitude`` the bias and
  ``worst_rel_err_by_amplitude_per_cycle`` the worst of single cycles.
- each joint's last contact time: prediction minus simulation, relative to the decay
  time (the simulation's ``t10``, else its last peak).
- run-time ratio (measured by ``jointnet compare``): simulation time / prediction
  time, each from the model to its result (the FE assembly, the reduction and the
  modes included in both). Both run in one process after the package's modules are
  imported; the prediction is timed as the best of :data:`PRED_REPEATS` warm calls
  (as ``timeit`` does: its first call in a process also pays for scipy's lazy imports
  and first-touch allocations, ~0.25 s, which a sweep pays once), and the first call is
  reported next to it
  (``prediction_first_call_s``, ``ratio_first_call``). The simulation runs once: at
  seconds to hours, its first-call overhead is negligible.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from jointnet._json import finite_or_none
from jointnet.validation.frequency import freq_at_equal_peak

__all__ = [
    "TARGETS",
    "PRED_REPEATS",
    "time_to_fraction",
    "compare_metrics",
    "time_prediction",
    "compare_structure",
]

#: Targets of the validation (issue 6): relative errors.
TARGETS = {"t50": 0.10, "freq": 0.02, "last_contact": 0.10}
#: Warm calls of the prediction after its first one; the fastest is its run time.
PRED_REPEATS = 3


def time_to_fraction(t: np.ndarray, a: np.ndarray, frac: float) -> float:
    """First time ``a`` falls to ``frac * a[0]``, linear between points; NaN if never.

    Parameters
    ----------
    t : ndarray, shape (k,)
        Times of the peaks (s), increasing; ``t[0]`` the release.
    a : ndarray, shape (k,)
        Peaks about the centre (m).
    frac : float
        Fraction of ``a[0]``.

    Returns
    -------
    float
        Time (s).

    Examples
    --------
    >>> time_to_fraction(np.array([0.0, 1.0, 2.0]), np.array([1.0, 0.6, 0.2]), 0.5)
    1.25
    """
    t = np.asarray(t, float)
    a = np.asarray(a, float)
    target = frac * a[0]
    below = np.flatnonzero(a <= target)
    if not below.size or below[0] == 0:
        return float("nan")
    i = int(below[0])
    return float(t[i - 1] + (a[i - 1] - target) / (a[i - 1] - a[i]) * (t[i] - t[i - 1]))


def _rel(pred: float, ref: float) -> float:
    if not (math.isfinite(pred) and math.isfinite(ref)) or ref == 0:
        return float("nan")
    return (pred - ref) / ref


_num = finite_or_none  # the one NaN-to-None helper


def compare_metrics(history: Any, decay: Any) -> dict[str, Any]:
    """Error metrics of a prediction against a simulation (module notes).

    Parameters
    ----------
    history : TimeHistory
    decay : Decay

    Returns
    -------
    dict
        JSON-ready; NaN values are None.
    """
    h, d = history, decay
    a_sim = h.amplitude
    t_sim = h.peak_t
    t_pred = np.r_[0.0, d.t_s]
    a_pred = np.r_[d.peak0, d.peak_m]
    out: dict[str, Any] = {}
    for frac, key in ((0.5, "t50"), (0.1, "t10")):
        ts = time_to_fraction(t_sim, a_sim, frac)
        tp = time_to_fraction(t_pred, a_pred, frac)
        out[key] = {"sim_s": _num(ts), "pred_s": _num(tp), "rel_err": _num(_rel(tp, ts))}
    t10 = out["t10"]["sim_s"]
    decay_time = t10 if t10 is not None else float(t_sim[-1])
    n_ok = h.n_cycles
    if t10 is not None:
        n_ok = int(np.searchsorted(t_sim, t10))  # cycles that end before t10
    n = min(n_ok, d.n_cycles)
    f_err = np.abs(d.freq_hz[:n] - h.freq_hz[:n]) / h.freq_hz[:n] if n else np.zeros(0)
    # The prediction's frequency law at the simulation's peaks (jointnet.validation.frequency)
    by_a = by_a1 = None
    sampled = np.isfinite(d.freq_hz) & (d.freq_hz > 0)  # a cycle that ended the motion: none
    if n_ok and np.any(sampled):
        law = (d.peak_start[sampled], d.freq_hz[sampled])
        by_a = freq_at_equal_peak(t_sim, a_sim, n_ok, *law)
        by_a1 = freq_at_equal_peak(t_sim, a_sim, n_ok, *law, window=1)
    out["freq"] = {
        "cycles": int(n),
        "max_rel_err": _num(float(f_err.max())) if f_err.size else None,
        "rms_rel_err": _num(float(np.sqrt(np.mean(f_err**2)))) if f_err.size else None,
        **_by_amplitude(by_a, by_a1),
        "first_sim_hz": _num(float(h.freq_hz[0])) if h.n_cycles else None,
        "first_pred_hz": _num(float(d.freq_hz[0])) if d.n_cycles else None,
    }
    pred_switch = dict(zip(d.joint_names, np.asarray(d.switch_t_s, float), strict=True))
    pred_end = float(d.t_s[-1]) if d.n_cycles else 0.0
    joints = []
    errs = []
    for p, name in enumerate(h.joint_names):
        ts = float(h.last_contact_t[p])
        tp = pred_switch.get(name, float("nan"))
        # A joint the prediction keeps in contact to its end: its last contact is the end.
        if name in pred_switch and not math.isfinite(tp):
            cyc = np.asarray(d.contact)[:, list(d.joint_names).index(name)]
            tp = pred_end if cyc.size and cyc[-1] else float("nan")
        err = (tp - ts) / decay_time if math.isfinite(tp) and math.isfinite(ts) else float("nan")
        if math.isfinite(err):
            errs.append(abs(err))
        joints.append(
            {
                "name": name,
                "last_contact_sim_s": _num(ts),
                "last_contact_pred_s": _num(tp),
                "err_rel_decay_time": _num(err),
            }
        )
    out["last_contact"] = {
        "decay_time_s": decay_time,
        "max_abs_err_rel_decay_time": _num(max(errs)) if errs else None,
        "joints_compared": len(errs),
        "joints": joints,
    }
    met = {
        "t50": _met(out["t50"]["rel_err"], TARGETS["t50"]),
        "freq": _met(out["freq"]["max_rel_err"], TARGETS["freq"]),
        "last_contact": _met(
            out["last_contact"]["max_abs_err_rel_decay_time"], TARGETS["last_contact"]
        ),
    }
    out["targets"] = dict(TARGETS)
    out["met"] = met
    return out


def _by_amplitude(by_a: Any, by_a1: Any) -> dict[str, Any]:
    """The ``freq`` entries of the frequency at equal peak (module notes)."""
    if by_a is None or not by_a.rel_err.size:
        return {"max_rel_err_by_amplitude": None, "worst_rel_err_by_amplitude": None}
    return {
        "max_rel_err_by_amplitude": _num(abs(by_a.worst)),
        "worst_rel_err_by_amplitude": _num(by_a.worst),
        "median_rel_err_by_amplitude": _num(by_a.median),
        "rms_rel_err_by_amplitude": _num(by_a.rms),
        "by_amplitude_window_cycles": by_a.window,
        "by_amplitude_windows": int(by_a.rel_err.size),
        "by_amplitude_windows_outside": by_a.n_outside,
        "worst_rel_err_by_amplitude_per_cycle": _num(by_a1.worst),
    }


def _met(err: float | None, target: float) -> bool | None:
    return None if err is None else bool(abs(err) <= target)


def time_prediction(model: Any, mode: int, **kwargs: Any) -> tuple[Any, float, float]:
    """Run :func:`predict_decay` ``1 + PRED_REPEATS`` times; (decay, first s, best warm s).

    The prediction is deterministic: every call returns the same result.
    """
    from jointnet.decay.structure import predict_decay

    times = []
    for _ in range(1 + PRED_REPEATS):
        t0 = time.perf_counter()
        decay = predict_decay(model, mode, **kwargs)
        times.append(time.perf_counter() - t0)
    return decay, times[0], min(times[1:])


def compare_structure(
    model: Any,
    mode: int,
    simulate: Callable[[], Any],
    *,
    amplitude: float | None = None,
    cycles: int | None = None,
) -> tuple[Any, Any, dict[str, Any]]:
    """Predict and simulate ``model`` in one process; the record of ``compare.json``.

    Parameters
    ----------
    model : Model
    mode : int
        The decaying mode (1-based).
    simulate : callable
        ``simulate() -> TimeHistory``: the time simulation of the same model, mode and
        initial peak (e.g. :func:`jointnet.sim.penalty.simulate` with its options),
        called once after the prediction has been timed.
    amplitude : float, optional
        Initial peak of the reference DOF, m (default: the model's).
    cycles : int, optional
        Most predicted cycles.

    Returns
    -------
    decay : Decay
    history : TimeHistory
    info : dict
        ``mode``, ``amplitude`` (m), ``metrics`` (:func:`compare_metrics`), ``timing``
        (s and the ratio simulation / prediction, module notes), ``simulation`` and
        ``prediction`` (what ran and why it stopped).
    """
    from jointnet.sim import penalty as _sim  # noqa: F401  (imported before timing)

    decay, first_s, pred_s = time_prediction(model, mode, amplitude=amplitude, cycles=cycles)
    t0 = time.perf_counter()
    history = simulate()
    sim_s = time.perf_counter() - t0
    info = {
        "mode": mode,
        "amplitude": float(history.peak_w[0]),
        "metrics": compare_metrics(history, decay),
        "timing": {
            "prediction_s": pred_s,
            "prediction_first_call_s": first_s,
            "prediction_repeats": PRED_REPEATS,
            "simulation_s": sim_s,
            "simulation_integration_s": history.run_time_s,
            "ratio_sim_over_pred": sim_s / pred_s if pred_s > 0 else None,
            "ratio_first_call": sim_s / first_s if first_s > 0 else None,
        },
        "simulation": {
            "n_cycles": history.n_cycles,
            "stop_reason": history.stop_reason,
            "stopped_early": history.stopped_early,
            "integrator": history.settings["integrator"],
            "n_modes": history.settings["n_modes"],
            "friction_not_modelled": history.settings["friction_not_modelled"],
            "constricted": history.settings.get("constricted"),
            "microslip_joints": [m["joint"] for m in history.settings.get("microslip", [])],
        },
        "prediction": {
            "n_cycles": decay.n_cycles,
            "stop_reason": decay.stop_reason,
            "f_contact_hz": decay.f_contact_hz,
            "f_floating_hz": decay.f_floating_hz,
        },
    }
    return decay, history, info
