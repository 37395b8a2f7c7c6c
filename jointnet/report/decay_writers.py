"""Tables and JSON of a whole-structure decay (``jointnet run``): decay.csv, joints.csv, summary.

Pure functions from a :class:`jointnet.decay.cycle_stepper.Decay` (and its
:class:`~jointnet.decay.inputs.ModeDecayInput`) to rows and dicts, and atomic
writers for them. Column names follow ``docs/glossary.md``; ``docs/decay.md`` says how
to read each one.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._atomic import write_json, write_text
from jointnet._csv import csv_text
from jointnet._json import finite_or_none
from jointnet.decay.force_law import potential_energy
from jointnet.decay.prediction import ModePrediction
from jointnet.decay.slack import total_slack
from jointnet.decay.structure import MECHANISMS, Decay

__all__ = [
    "ModeResult",
    "DECAY_COLUMNS",
    "JOINT_COLUMNS",
    "time_to_fraction",
    "joint_energy",
    "decay_rows",
    "joint_rows",
    "mode_summary",
    "per_cycle_json",
    "write_decay_csv",
    "write_joints_csv",
    "write_summary_json",
]

DECAY_COLUMNS: tuple[str, ...] = (
    "mode", "cycle", "t_s", "peak_m", "a_m", "freq_hz", "xi",
    "xi_friction", "xi_impact", "xi_gravity", "xi_structural",
    "delta_paper", "delta_exact", "n_contact",
)  # fmt: skip
JOINT_COLUMNS: tuple[str, ...] = (
    "mode", "joint", "kind", "eps", "eps_ref_m", "f_noncontact_hz", "mac",
    "loss_share", "loss_share_friction", "loss_share_impact", "loss_share_gravity",
    "xi_first", "in_contact_cycles", "switch_t_s", "switch_cycle",
)  # fmt: skip


#: One mode's decay with what the report needs alongside it: the library's
#: :class:`jointnet.decay.prediction.ModePrediction` (``jointnet run`` writes what
#: :func:`jointnet.decay.prediction.predict_mode` returns).
ModeResult = ModePrediction


def time_to_fraction(decay: Decay, fraction: float) -> float:
    r"""Time for the peak to fall to ``fraction`` of its initial value (s), ``nan`` if not reached.

    .. math:: t_\phi = \min\{t : W(t) \le \phi\, W_0\}

    Linear interpolation between cycle end points (exact on an impact envelope, Eq. 27).

    Examples
    --------
    >>> from jointnet.decay.force_law import force_law
    >>> from jointnet.decay.structure import ModeDecayInput, step_decay
    >>> inp = ModeDecayInput(force_law([], [400.0], 1.0), [], delta_sl=0.1)
    >>> d = step_decay(inp, 1.0, cycles=100)
    >>> round(time_to_fraction(d, 0.5), 4)  # 0.9^n crosses 0.5 in cycle 7 (T = 0.314 s)
    2.0708
    """
    target = fraction * decay.peak0
    ys = np.concatenate(([decay.peak0], decay.peak_m))
    ts = np.concatenate(([0.0], decay.t_s))
    hit = np.flatnonzero(ys <= target)
    if not hit.size:
        return math.nan
    j = int(hit[0])
    if j == 0:
        return 0.0
    return float(ts[j - 1] + (ts[j] - ts[j - 1]) * (ys[j - 1] - target) / (ys[j - 1] - ys[j]))


def joint_energy(res: ModeResult) -> dict[str, np.ndarray]:
    """Energy each joint dissipated over the run (J): ``total`` and per mechanism."""
    e = {k: np.asarray(v) for k, v in res.decay.energy_joint.items()}
    e["total"] = e["friction"] + e["impact"] + e["gravity"]
    return e


def _energy_by_mechanism(res: ModeResult) -> dict[str, float]:
    """Energy dissipated over the run by each mechanism, structural damping included (J)."""
    d = res.decay
    v = np.asarray(potential_energy(res.inp.law, d.peak_start), dtype=float)
    return {k: float(v @ d.xi_mechanism[k]) for k in MECHANISMS}


def decay_rows(decay: Decay) -> list[list[Any]]:
    """Rows of ``decay.csv`` for one mode, in :data:`DECAY_COLUMNS` order."""
    m = decay.xi_mechanism
    n_contact = decay.contact.sum(axis=1)
    cols = [
        np.full(decay.n_cycles, decay.mode), decay.cycle, decay.t_s, decay.peak_m, decay.a_m,
        decay.freq_hz, decay.xi, m["friction"], m["impact"], m["gravity"], m["structural"],
        decay.delta_paper, decay.delta_exact, n_contact,
    ]  # fmt: skip
    return [list(r) for r in zip(*[c.tolist() for c in cols], strict=True)]


def joint_rows(res: ModeResult) -> list[list[Any]]:
    """Rows of ``joints.csv`` for one mode, in :data:`JOINT_COLUMNS` order.

    Shares are fractions of all the energy dissipated in the run, structural damping
    included (so the joints' shares add up to ``1 - structural share``).
    """
    d, inp = res.decay, res.inp
    e = joint_energy(res)
    tot = sum(_energy_by_mechanism(res).values())
    share = (lambda x: x / tot) if tot > 0 else (lambda x: np.zeros_like(x))
    rows = []
    for j, name in enumerate(d.joint_names):
        rows.append(
            [
                d.mode, name, res.kinds[j], float(inp.eps[j]), float(inp.eps_ref[j]),
                float(res.f_noncontact_hz[j]), float(res.mac[j]),
                float(share(e["total"])[j]), float(share(e["friction"])[j]),
                float(share(e["impact"])[j]), float(share(e["gravity"])[j]),
                float(d.xi_joint[0, j]) if d.n_cycles else 0.0,
                int(d.contact[:, j].sum()), float(d.switch_t_s[j]), int(d.switch_cycle[j]),
            ]
        )  # fmt: skip
    return rows


def mode_summary(res: ModeResult, top: int = 10) -> dict[str, Any]:
    """The summary of one mode (a ``summary.json`` entry; also printed on the terminal)."""
    d, inp = res.decay, res.inp
    e = joint_energy(res)
    tot = float(e["total"].sum())
    by_mech = _energy_by_mechanism(res)
    all_loss = sum(by_mech.values())
    order = np.argsort(-e["total"], kind="stable")[:top]
    dominant = [
        {
            "joint": d.joint_names[j],
            "kind": res.kinds[j],
            "loss_share": float(e["total"][j] / all_loss) if all_loss > 0 else 0.0,
            "eps_ref_m": finite_or_none(float(inp.eps_ref[j])),
            "switch_t_s": finite_or_none(float(d.switch_t_s[j])),
        }
        for j in order
        if e["total"][j] > 0
    ]
    return {
        "mode": d.mode,
        "f_contact_hz": d.f_contact_hz,
        "f_floating_hz": d.f_floating_hz,
        "m_star": inp.m_star,
        "k_star": inp.k_star,
        "n_joints": inp.n_joints,
        "slack_scale": inp.slack_scale,
        "contact_offset_m": total_slack(inp.joints),
        "period_source": inp.period_source,
        "impact_sharing": "collective" if inp._coll is not None else "sum",
        "collective_steps": inp._coll.n_steps if inp._coll is not None else 0,
        "peak0_m": d.peak0,
        "amplitude_note": res.amplitude_note,
        "n_cycles": d.n_cycles,
        "stop_reason": d.stop_reason,
        "ended": d.ended,
        "t_end_s": float(d.t_s[-1]) if d.n_cycles else 0.0,
        "peak_end_m": float(d.peak_m[-1]) if d.n_cycles else d.peak0,
        "t50_s": finite_or_none(time_to_fraction(d, 0.5)),
        "t10_s": finite_or_none(time_to_fraction(d, 0.1)),
        "freq_first_hz": float(d.freq_hz[0]) if d.n_cycles else None,
        "freq_last_hz": float(d.freq_hz[-1]) if d.n_cycles else None,
        "energy_dissipated_J": all_loss,
        "loss_share_by_mechanism": {
            k: (val / all_loss if all_loss > 0 else 0.0) for k, val in by_mech.items()
        },
        "joints_in_contact_at_start": int(d.contact[0].sum()) if d.n_cycles else 0,
        "joints_switched": int(np.count_nonzero(d.switch_cycle)),
        "joint_loss_total_share": tot / all_loss if all_loss > 0 else 0.0,
        "dominant_joints": dominant,
    }


def per_cycle_json(res: ModeResult) -> dict[str, Any]:
    """The per-cycle arrays for ``--json``: the envelope and every joint's loss and contact."""
    d = res.decay
    return {
        "mode": d.mode,
        "t_s": d.t_s,
        "peak_m": d.peak_m,
        "a_m": d.a_m,
        "freq_hz": d.freq_hz,
        "delta_exact": d.delta_exact,
        "delta_paper": d.delta_paper,
        "xi": d.xi,
        "xi_mechanism": dict(d.xi_mechanism),
        "joints": list(d.joint_names),
        "eps_ref_m": [finite_or_none(float(x)) for x in d.eps_ref],
        "switch_t_s": [finite_or_none(float(x)) for x in d.switch_t_s],
        "xi_joint": d.xi_joint,
        "contact": d.contact.astype(np.int8),
    }


def write_decay_csv(path: str | os.PathLike[str], results: Sequence[ModeResult]) -> Path:
    """Write ``decay.csv``: one row per cycle and mode (atomic)."""
    rows = [r for res in results for r in decay_rows(res.decay)]
    return write_text(path, csv_text(DECAY_COLUMNS, rows))


def write_joints_csv(path: str | os.PathLike[str], results: Sequence[ModeResult]) -> Path:
    """Write ``joints.csv``: one row per joint and mode (atomic)."""
    rows = [r for res in results for r in joint_rows(res)]
    return write_text(path, csv_text(JOINT_COLUMNS, rows))


def write_summary_json(path: str | os.PathLike[str], summary: dict[str, Any]) -> Path:
    """Write ``summary.json`` (atomic)."""
    return write_json(path, summary)
