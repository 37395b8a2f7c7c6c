"""The sweep's tables (one row per sample; one per sample and joint) and its summary."""

from __future__ import annotations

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


def _ranks(X: np.ndarray) -> np.ndarray:
    """Average ranks (1-based, ties share their mean rank) of each column of ``X`` (n, c);
    what ``scipy.stats.rankdata(X, axis=0)`` gives, in a few array passes (on the
    transpose: each column sorted as a contiguous row)."""
    T = np.ascontiguousarray(np.asarray(X, dtype=float).T)
    n = T.shape[1]
    order = np.argsort(T, axis=1, kind="stable")
    xs = np.take_along_axis(T, order, axis=1)
    idx = np.arange(n, dtype=float)[None, :]
    new = np.ones(T.shape, dtype=bool)
    new[:, 1:] = xs[:, 1:] != xs[:, :-1]
    start = np.maximum.accumulate(np.where(new, idx, 0.0), axis=1)
    last = np.ones(T.shape, dtype=bool)
    last[:, :-1] = new[:, 1:]
    end = np.minimum.accumulate(np.where(last, idx, float(n))[:, ::-1], axis=1)[:, ::-1]
    ranks = np.empty(T.shape)
    np.put_along_axis(ranks, order, 0.5 * (start + end) + 1.0, axis=1)
    return ranks.T


def _design_correlation_max(rx: np.ndarray) -> float:
    """Largest absolute rank correlation between two columns of the design (ranks ``rx``).

    Independent draws give about ``1/sqrt(n)`` per pair; a large value means two
    parameters' influences cannot be told apart by their rank correlations (a Sobol
    design with many columns and few points has such pairs)."""
    if rx.shape[1] < 2 or rx.shape[0] < 3:
        return 0.0
    r = rx - rx.mean(axis=0)
    norm = np.sqrt(np.sum(r * r, axis=0))
    ok = norm > 0
    r = r[:, ok] / norm[ok]
    c = np.abs(r.T @ r)
    np.fill_diagonal(c, 0.0)
    return float(c.max()) if c.size else 0.0


def _spearman(x: np.ndarray, y: np.ndarray) -> float | None:
    """Spearman rank correlation of ``x`` and ``y`` over their finite pairs (None if
    undefined: fewer than 3 pairs, or a constant)."""
    return _spearman_columns(np.asarray(x, dtype=float)[:, None], np.asarray(y, dtype=float))[0]


def _spearman_columns(X: np.ndarray, y: np.ndarray, rx: np.ndarray | None = None
                      ) -> list[float | None]:  # fmt: skip
    """:func:`_spearman` of every column of ``X`` (n, c) with ``y`` (n,).

    ``rx``: the ranks of ``X`` (:func:`_ranks`), reused when every ``y`` is finite.
    """
    out: list[float | None] = [None] * X.shape[1]
    fin = np.all(np.isfinite(X), axis=0)
    ok = np.isfinite(y)
    if ok.sum() >= 3 and fin.any():
        cols = np.flatnonzero(fin)
        if rx is not None and ok.all():
            r = rx[:, cols]
        else:
            r = _ranks(X[ok][:, cols])
        ry = _ranks(y[ok][:, None])[:, 0]
        r = r - r.mean(axis=0)
        ry = ry - ry.mean()
        sx, sy = np.sqrt(np.mean(r * r, axis=0)), float(np.sqrt(np.mean(ry * ry)))
        cov = ry @ r / ry.size
        for k, c in enumerate(cols):
            if sx[k] > 0 and sy > 0:
                out[c] = float(cov[k] / (sx[k] * sy))
    for c in np.flatnonzero(~fin):
        okc = ok & np.isfinite(X[:, c])
        if okc.sum() >= 3:
            out[c] = _spearman_columns(X[okc][:, [c]], y[okc])[0]
    return out


def summary(base, dsg, met, samples, j_last) -> dict[str, Any]:
    n = met.peak0.size
    names = base.names
    counts = np.bincount(j_last[j_last >= 0], minlength=len(names))
    p_last = {names[j]: float(counts[j] / n) for j in np.argsort(-counts) if counts[j]}
    rx = _ranks(dsg.values)  # the design's ranks, once for t50 and t10
    dcorr = _design_correlation_max(rx)
    r50 = _spearman_columns(dsg.values, met.t50, rx)
    r10 = _spearman_columns(dsg.values, met.t10, rx)
    corr = {col.label: {"t50_s": r50[c], "t10_s": r10[c]} for c, col in enumerate(dsg.columns)}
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
        "design_correlation_max": dcorr,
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
            from jointnet._csv import write_csv

            path = out / f"{name}.csv"
            keys = list(table)
            with atomic_open(path, "w", newline="") as fh:
                write_csv(fh, keys, zip(*(table[k] for k in keys), strict=True))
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
