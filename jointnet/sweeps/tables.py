"""The sweep's tables (one row per sample; one per sample and joint) and its summary."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from jointnet.sweeps.stepper import STOP_REASONS

__all__ = ["tables", "QUANTILES", "write_tables"]

QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
MECH = ("friction", "impact", "gravity", "structural")


def _last_joint(met, names):
    """The joint in contact at the start with the smallest eps_ref: the last to stop."""
    n, J = met.eps_ref.shape
    e = np.where(met.eps_ref < met.peak0[:, None], met.eps_ref, np.inf)
    j = np.argmin(e, axis=1)
    has = np.isfinite(e[np.arange(n), j])
    last = np.array([names[k] if h else "" for k, h in zip(j, has, strict=True)], dtype=object)
    t = np.where(has, met.switch_t[np.arange(n), j], np.nan)
    return last, t, np.where(has, j, -1)


def tables(base, dsg, met, model) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], dict]:
    """Samples table, joints table and summary (columns and units in ``docs/sweep.md``)."""
    n = met.peak0.size
    names = base.names
    J = len(names)
    samples: dict[str, np.ndarray] = {"sample": np.arange(n)}
    for c, col in enumerate(dsg.columns):
        samples[col.label] = dsg.values[:, c]
    total = met.energy.sum(axis=1)
    last, t_last, j_last = _last_joint(met, names)
    samples.update(
        peak0_m=met.peak0,
        t50_s=met.t50,
        t10_s=met.t10,
        f_first_hz=met.f_first,
        f_last_hz=met.f_last,
        f_drop_hz=met.f_first - met.f_last,
        n_cycles=met.n_cycles,
        stop_reason=np.array([STOP_REASONS[s] for s in met.stop], dtype=object),
        t_end_s=met.t_end,
        peak_end_m=met.peak_end,
        energy_J=total,
        **{f"share_{m}": np.where(total > 0, met.energy[:, k] / np.where(total > 0, total, 1), 0.0)
           for k, m in enumerate(MECH)},
        last_joint=last,
        last_contact_s=t_last,
    )  # fmt: skip
    e_j = met.e_friction + met.e_impact + met.e_gravity
    joints = {
        "sample": np.repeat(np.arange(n), J),
        "joint": np.tile(np.array(names, dtype=object), n),
        "type": np.tile(np.array(base.types, dtype=object), n),
        "eps_ref_m": met.eps_ref.reshape(-1),
        "switch_amplitude_m": np.where(np.isfinite(met.switch_t), met.eps_ref, np.nan).reshape(-1),
        "switch_t_s": met.switch_t.reshape(-1),
        "energy_friction_J": met.e_friction.reshape(-1),
        "energy_impact_J": met.e_impact.reshape(-1),
        "energy_gravity_J": met.e_gravity.reshape(-1),
        "loss_share": (e_j / np.where(total > 0, total, 1)[:, None]).reshape(-1),
    }
    keyed = {k: c for c, col in enumerate(dsg.columns) for k in col.keys}
    for key in ("mu", "e", "clearance"):
        cols = [keyed.get(f"joints.{nm}.{key}") for nm in names]
        if any(c is not None for c in cols):
            arr = np.full((n, J), np.nan)
            for j, cj in enumerate(cols):
                if cj is not None:
                    arr[:, j] = dsg.values[:, cj]
            joints[key] = arr.reshape(-1)
    return samples, joints, summary(base, dsg, met, samples, j_last)


def _q(x: np.ndarray) -> dict[str, float | None] | None:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if not x.size:
        return None
    qs = np.quantile(x, QUANTILES)
    return {f"p{int(round(100 * q))}": float(v) for q, v in zip(QUANTILES, qs, strict=True)}


def _spearman(x: np.ndarray, y: np.ndarray) -> float | None:
    from scipy.stats import rankdata

    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3:
        return None
    rx, ry = rankdata(x[ok]), rankdata(y[ok])
    sx, sy = rx.std(), ry.std()
    if sx == 0 or sy == 0:
        return None
    return float(np.mean((rx - rx.mean()) * (ry - ry.mean())) / (sx * sy))


def summary(base, dsg, met, samples, j_last) -> dict[str, Any]:
    n = met.peak0.size
    names = base.names
    counts = np.bincount(j_last[j_last >= 0], minlength=len(names))
    p_last = {names[j]: float(counts[j] / n) for j in np.argsort(-counts) if counts[j]}
    corr = {
        col.label: {
            "t50_s": _spearman(dsg.values[:, c], met.t50),
            "t10_s": _spearman(dsg.values[:, c], met.t10),
        }
        for c, col in enumerate(dsg.columns)
    }
    # mode switch: per joint, its switch amplitude and last-contact time
    sw = {}
    for j, nm in enumerate(names):
        t = met.switch_t[:, j]
        hit = np.isfinite(t)
        if hit.any():
            sw[nm] = {
                "p_switched": float(hit.mean()),
                "switch_amplitude_m": _q(met.eps_ref[hit, j]),
                "last_contact_s": _q(t[hit]),
            }
    first = np.where(np.isfinite(met.switch_t), met.switch_t, np.inf)
    jf = np.argmin(first, axis=1)
    okf = np.isfinite(first[np.arange(n), jf])
    cf = np.bincount(jf[okf], minlength=len(names))
    return {
        "n": int(n),
        "seed": dsg.seed,
        "sampler": dsg.sampler,
        "draw": f"per-{dsg.per}",
        "mode": base.mode,
        "kind": dsg.kind,
        "variations": sorted(
            {c.variation.path + "=" + c.variation.dist.text for c in dsg.columns}
        ),  # fmt: skip
        "columns": len(dsg.columns),
        "quantiles": {
            k: _q(samples[k])
            for k in ("t50_s", "t10_s", "f_first_hz", "f_last_hz", "f_drop_hz", "last_contact_s")
        },
        "not_reached": {
            "t50_s": int(np.isnan(met.t50).sum()),
            "t10_s": int(np.isnan(met.t10).sum()),
        },
        "stop_reasons": {
            r: int((met.stop == k).sum())
            for k, r in enumerate(STOP_REASONS)
            if (met.stop == k).any()
        },  # fmt: skip
        "p_last_to_rattle": p_last,
        "p_first_to_switch": {names[j]: float(cf[j] / n) for j in np.argsort(-cf) if cf[j]},
        "spearman": corr,
        "no_effect": [lbl for lbl, r in corr.items() if r["t50_s"] is None and r["t10_s"] is None],
        "mode_switch": sw,
    }


def write_tables(out, res, *, csv: bool = False) -> list:
    """Write ``samples``, ``joints`` (Parquet, or CSV with ``csv``) and ``summary.json``."""
    from pathlib import Path

    from jointnet._atomic import atomic_open, write_json
    from jointnet.errors import InputError

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, table in (("samples", res.samples), ("joints", res.joints)):
        if csv:
            import csv as csvmod

            path = out / f"{name}.csv"
            with atomic_open(path, "w", newline="") as fh:
                w = csvmod.writer(fh)
                keys = list(table)
                w.writerow(keys)
                cols = [table[k] for k in keys]
                for row in zip(*cols, strict=True):
                    w.writerow([_cell(v) for v in row])
        else:
            try:
                import pyarrow as pa
                import pyarrow.parquet as pq
            except ModuleNotFoundError:
                raise InputError(
                    "writing Parquet needs pyarrow (pip install 'jointnet[parquet]'); or use --csv",
                    item="--csv",
                ) from None
            path = out / f"{name}.parquet"
            t = pa.table({k: (v.tolist() if v.dtype == object else v) for k, v in table.items()})
            with atomic_open(path, "wb") as fh:
                pq.write_table(t, fh)
        files.append(path)
    files.append(write_json(out / "summary.json", res.summary))
    return files


def _cell(v):
    if isinstance(v, float | np.floating):
        return "" if math.isnan(v) else repr(float(v))
    return v
