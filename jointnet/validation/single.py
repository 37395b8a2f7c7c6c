"""A single-joint decay run: the prediction, its time-domain reference, their agreement.

:func:`run_case` predicts the decay of a
:class:`~jointnet.paper.cases.SingleJointCase` (Sec. II.E, Eqs. 2-37 through
:func:`jointnet.decay.predict_single_joint`), optionally runs its reference and compares
the two (:func:`jointnet.validation.compare_curves`), as a :class:`SingleJointRun`.
:func:`summary` and :func:`columns` are its machine-readable forms, :func:`write_run`
writes them (``decay.csv``, ``summary.json``, the plots) atomically. ``jointnet
decay-single`` and the example scripts under ``examples/`` call these; ``json_safe`` is
:func:`jointnet._json.json_safe` (the one JSON helper), re-exported for those scripts.

Units: the columns and summary keys carry theirs (``t_s``, ``peak_m``, ``freq_hz``, ...);
``xi`` and the log decrements are per cycle (-).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._csv import csv_text as _csv_text
from jointnet._json import json_safe
from jointnet.validation.structure import time_to_fraction

__all__ = [
    "SingleJointRun",
    "run_case",
    "summary",
    "columns",
    "csv_text",
    "write_run",
    "json_safe",
]


@dataclass(frozen=True)
class SingleJointRun:
    """A computed single-joint decay with everything the writers need.

    Attributes
    ----------
    case : SingleJointCase
    decay : SingleJointDecay
        The prediction.
    pred : DecayCurves
        The prediction's curves.
    refs : tuple of DecayCurves
        The reference's curves (empty without ``reference``).
    extra : tuple of DecayCurves
        Further curves to overlay in the plots.
    comparison : Comparison or None
        ``pred`` against ``refs[0]`` down to 10 % of the initial peak.
    elapsed_s, reference_s : float
        Run times of the prediction and of the reference (s).
    """

    case: Any
    decay: Any
    pred: Any
    refs: tuple[Any, ...]
    extra: tuple[Any, ...]
    comparison: Any
    elapsed_s: float
    reference_s: float


def run_case(case: Any, *, reference: bool = False) -> SingleJointRun:
    """Predict the decay of ``case`` (and run its reference and compare, if asked).

    Parameters
    ----------
    case : SingleJointCase
    reference : bool
        Also run the time-domain reference and compare down to 10 % of the initial peak.

    Returns
    -------
    SingleJointRun

    Examples
    --------
    >>> from jointnet.paper import Config1, config1_case
    >>> r = run_case(config1_case(Config1()))
    >>> r.decay.ended, r.comparison is None
    (True, True)
    """
    from jointnet.paper.cases import predict_case
    from jointnet.paper.references import prediction_curves, reference_curves
    from jointnet.validation.curves import compare_curves

    t0 = time.perf_counter()
    decay = predict_case(case)
    elapsed = time.perf_counter() - t0
    pred = prediction_curves(case, decay)
    refs: tuple[Any, ...] = ()
    extra: tuple[Any, ...] = ()
    comparison = None
    t_ref = 0.0
    if reference:
        t1 = time.perf_counter()
        ref = reference_curves(case, float(decay.t_s[-1]), decay=decay)
        t_ref = time.perf_counter() - t1
        refs = (ref,)
        comparison = compare_curves(pred, ref, down_to=0.1)
    return SingleJointRun(case, decay, pred, refs, extra, comparison, elapsed, t_ref)


def _mechanism_dict(m: Any) -> dict[str, Any]:
    from dataclasses import fields

    out: dict[str, Any] = {"kind": type(m).__name__}
    for f in fields(m):
        v = getattr(m, f.name)
        if f.name == "calibration":
            v = v.to_dict()
        elif callable(v):
            v = repr(v)
        out[f.name] = v
    return out


def summary(run: SingleJointRun) -> dict[str, Any]:
    """The machine-readable result (also ``summary.json``)."""
    c, d = run.case, run.decay
    out: dict[str, Any] = {
        "name": c.name,
        "title": c.title,
        "inputs": {
            "clearance_m": c.clearance,
            "f0_hz": c.f0,
            "f1_hz": c.f1,
            "stiffness_N_m": c.stiffness,
            "peak0_m": c.peak0,
            "a0_m": c.a0,
            "peak_offset_m": c.peak_offset,
            "delta_sl": c.delta_sl,
            "mechanisms": [_mechanism_dict(m) for m in c.mechanisms],
            "parameters": dict(c.parameters),
        },
        "notes": list(c.notes),
        "n_cycles": d.n_cycles,
        "stop_reason": d.stop_reason,
        "ended": d.ended,
        "t_end_s": float(d.t_s[-1]),
        "t50_s": time_to_fraction(run.pred.t_peak, run.pred.peak, 0.5),
        "t10_s": time_to_fraction(run.pred.t_peak, run.pred.peak, 0.1),
        "freq_first_hz": float(d.freq_hz[0]),
        "freq_last_hz": float(d.freq_hz[-1]),
        "peak_end_m": float(d.a_m[-1] + c.peak_offset),
        "prediction_s": run.elapsed_s,
    }
    if run.comparison is not None:
        out["reference"] = {
            "kind": c.reference,
            "label": run.refs[0].label,
            "run_time_s": run.reference_s,
            "compared_with": run.pred.label,
            **run.comparison.to_dict(),
        }
    return out


def columns(run: SingleJointRun) -> dict[str, np.ndarray]:
    """Per-cycle arrays, in the order of ``decay.csv``."""
    d, c = run.decay, run.case
    cols: dict[str, np.ndarray] = {
        "cycle": np.asarray(d.cycle),
        "t_s": np.asarray(d.t_s),
        "peak_m": np.asarray(d.a_m) + c.peak_offset,
        "a_m": np.asarray(d.a_m),
        "freq_hz": np.asarray(d.freq_hz),
        "xi": np.asarray(d.xi),
    }
    for name, v in d.xi_mechanism.items():
        cols[f"xi_{name}"] = np.asarray(v)
    cols["delta_a_paper"] = np.asarray(d.delta_a_paper)
    cols["delta_a_exact"] = np.asarray(d.delta_a_exact)
    return cols


def csv_text(run: SingleJointRun) -> str:
    """``decay.csv`` as text (``inf`` for the decrement of a cycle that ended the motion)."""
    cols = columns(run)
    n = len(cols["cycle"])
    return _csv_text(list(cols), ([v[i] for v in cols.values()] for i in range(n)))


def write_run(run: SingleJointRun, out: Path, *, plot: bool = True) -> dict[str, Path]:
    """Write decay.csv, summary.json and the plots into ``out``; return them by name."""
    from jointnet._atomic import write_json, write_text

    files = {
        "csv": write_text(out / "decay.csv", csv_text(run)),
        "summary": write_json(out / "summary.json", json_safe(summary(run))),
    }
    if plot:
        from jointnet.report.decay_plots import plot_decay

        files.update(
            plot_decay(
                out,
                run.pred,
                run.refs,
                extra=run.extra,
                xi_mechanism=run.decay.xi_mechanism,
                xi=run.decay.xi,
                title=run.case.title,
            )
        )
    return files
