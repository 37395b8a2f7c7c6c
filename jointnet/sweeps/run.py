"""The sweep driver: design, chunks of samples, serial or Dask, and the result tables.

Every sample's values come from the design matrix drawn once on the driver from the seed
(:func:`design`); the samples are cut into chunks of a size that depends only on the kind
of sweep and ``n``, and each chunk is computed by :func:`run_chunk` whether it runs here or
on a Dask worker, so serial and Dask results are identical sample for sample.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from jointnet.errors import InputError
from jointnet.sweeps.base import (
    SweepBase,
    apply_batch,
    apply_sample,
    prepare,
    rebuilt_base,
    sample_amplitude,
)
from jointnet.sweeps.geometry import build_nodes, is_geometry_key
from jointnet.sweeps.spec import (
    BUILDER_RANGE,
    RANGES,
    Variation,
    match_names,
    parse_variation,
)
from jointnet.sweeps.stepper import (
    Metrics,
    lockstep_ok,
    metrics_from_decay,
    step_many,
)

__all__ = ["Column", "Design", "SweepResult", "design", "sweep", "run_chunk", "SAMPLERS"]

SAMPLERS = ("sobol", "lhs", "random")
#: Samples per chunk: lockstep sweeps, and sweeps whose samples rebuild states or models.
CHUNK_FAST = 500
CHUNK_SLOW = 4
#: Points of the envelope's time grid.
GRID_POINTS = 200


@dataclass(frozen=True)
class Column:
    """One drawn column of the design: a variation applied to some joints (or one key)."""

    label: str
    keys: tuple[str, ...]  # the canonical per-sample keys it sets
    variation: Variation


@dataclass(frozen=True)
class Design:
    columns: tuple[Column, ...]
    values: np.ndarray  # (n, n_columns), SI
    sampler: str
    seed: int
    per: str

    @property
    def kind(self) -> str:
        keys = [k for c in self.columns for k in c.keys]
        if any(is_geometry_key(k) for k in keys):
            return "geometry"
        if any(k.endswith(".clearance") for k in keys):
            return "clearance"
        return "fast"

    def sample(self, i: int) -> dict[str, float]:
        out: dict[str, float] = {}
        for c, col in enumerate(self.columns):
            for k in col.keys:
                out[k] = float(self.values[i, c])
        return out

    def arrays(self, rows: slice) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        for c, col in enumerate(self.columns):
            for k in col.keys:
                out[k] = self.values[rows, c]
        return out


def _model_file(model, where: str | None) -> dict:
    """The model file's tables (for its ``[builder]`` table)."""
    import tomllib

    if model.source is None:
        raise InputError("the model has no model file: builder options need one", file=where,
                         item="builder")  # fmt: skip
    return tomllib.loads(model.source.read_text(encoding="utf-8"))


def _columns(variations: Sequence[Variation], model, per: str, where: str | None):
    """Resolve the variations against the model; later ones override earlier ones."""
    joint_names = [j.name for j in model.joints]
    types = list(model.joint_types)
    by_type: dict[str, list[str]] = {}
    for j in model.joints:
        by_type.setdefault(j.type, []).append(j.name)
    owner: dict[str, int] = {}
    cols: list[tuple[str, list[str], Variation]] = []
    for v in variations:
        item = v.path
        if v.table == "analysis":
            groups = [(v.path, [v.path])]
        elif v.table == "joints":
            try:
                tnames = match_names(v.pattern, types, "joint type", item, where)
                groups = [(t, by_type.get(t, [])) for t in tnames]
            except InputError:
                jn = match_names(v.pattern, joint_names, "joint type or joint", item, where)
                groups = [(n, [n]) for n in jn]
            if v.key == "clearance":
                groups = [(g, [n for n in ns if _has_clearance(model, n)]) for g, ns in groups]
            if per == "joint":
                groups = [(n, [n]) for _, ns in groups for n in ns]
            groups = [(f"joints.{g}.{v.key}", [f"joints.{n}.{v.key}" for n in ns])
                      for g, ns in groups if ns]  # fmt: skip
        elif v.table == "builder":
            from jointnet.sweeps.builder import check_option

            check_option(_model_file(model, where), v.key, where, item)
            groups = [(f"builder.{v.key}", [f"builder.{v.key}"])]
        else:
            known = [s.name for s in model.sections] if v.table == "sections" else list(
                model.materials
            )
            names = match_names(v.pattern, known, v.table[:-1], item, where)
            groups = [(f"{v.table}.{n}.{v.key}", [f"{v.table}.{n}.{v.key}"]) for n in names]
        if not groups:
            raise InputError("matches no joint with that parameter", file=where, item=item)
        for label, keys in groups:
            cols.append((label, keys, v))
            for k in keys:
                owner[k] = len(cols) - 1
    out = []
    for c, (label, keys, v) in enumerate(cols):
        mine = tuple(k for k in keys if owner[k] == c)
        if mine:
            out.append(Column(label, mine, v))
    return tuple(out)


def _has_clearance(model, name: str) -> bool:
    j = next(j for j in model.joints if j.name == name)
    return bool(np.any(np.asarray(model.joint_types[j.type].clearance) > 0))


def design(
    model,
    variations: Sequence[Variation | str],
    n: int,
    seed: int = 0,
    *,
    sampler: str = "sobol",
    per: str = "joint",
    where: str | None = None,
) -> Design:
    """Draw the design matrix: ``n`` samples of every column, reproducible from ``seed``.

    ``per="joint"`` draws each joint independently, ``per="type"`` once per joint type
    (all its joints share the draw). Sobol draws ``2^ceil(log2 n)`` points and keeps the
    first ``n`` (scrambled with the seed).
    """
    from scipy.stats import qmc

    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n <= 0:
        raise InputError(f"must be a positive integer, got {n!r}", file=where, item="n")
    if sampler not in SAMPLERS:
        raise InputError(f"must be one of {', '.join(SAMPLERS)}, got {sampler!r}", file=where,
                         item="sampler")  # fmt: skip
    if per not in ("joint", "type"):
        raise InputError(f"must be 'joint' or 'type', got {per!r}", file=where, item="draw")
    vs = [parse_variation(v, where=where) if isinstance(v, str) else v for v in variations]
    if not vs:
        raise InputError("no variations given (--vary PATH=DISTRIBUTION)", file=where,
                         item="vary")  # fmt: skip
    cols = _columns(vs, model, per, where)
    d = len(cols)
    if sampler == "sobol":
        u = qmc.Sobol(d, scramble=True, seed=seed).random_base2(max(0, math.ceil(math.log2(n))))
        u = u[:n]
    elif sampler == "lhs":
        u = qmc.LatinHypercube(d, seed=seed).random(n)
    else:
        u = np.random.default_rng(seed).random((n, d))
    vals = np.empty((n, d))
    for c, col in enumerate(cols):
        lo, hi = (BUILDER_RANGE if col.variation.table == "builder"
                  else RANGES[col.variation.key])[:2]  # fmt: skip
        vals[:, c] = col.variation.dist.ppf(u[:, c], lo, hi)
    return Design(cols, vals, sampler, int(seed), per)


def _grid(base: SweepBase) -> np.ndarray:
    """The envelope's time grid: three times the nominal sample's t10 (or its end)."""
    from jointnet.decay.structure import step_decay
    from jointnet.report.decay_writers import time_to_fraction

    d = step_decay(base.inp, base.amplitude, cycles=base.cycles, peak_floor=base.peak_floor)
    t10 = time_to_fraction(d, 0.1)
    t_end = float(d.t_s[-1]) if d.n_cycles else 1.0
    span = 3.0 * t10 if math.isfinite(t10) and t10 > 0 else t_end
    return np.linspace(0.0, span, GRID_POINTS)


def run_chunk(base: SweepBase, dsg_rows: tuple[dict[str, np.ndarray], int], kind: str,
              grid: np.ndarray) -> Metrics:  # fmt: skip
    """The metrics of one chunk of samples (the unit of work, serial or on a worker)."""
    from jointnet.decay.structure import step_decay

    cols, m = dsg_rows
    if kind == "fast":
        batch = apply_batch(base, cols, m)
        if lockstep_ok([base.inp]):
            return step_many(batch, cycles=base.cycles, peak_floor=base.peak_floor, grid=grid)
    parts = []
    for i in range(m):
        vals = {k: float(a[i]) for k, a in cols.items()}
        inp = apply_sample(base, vals)
        amp = sample_amplitude(base, vals)
        d = step_decay(inp, amp, cycles=base.cycles, peak_floor=base.peak_floor)
        parts.append(metrics_from_decay(d, inp, grid))
    return Metrics.concat(parts)


@dataclass
class SweepResult:
    """What :func:`sweep` returns: the tables as dicts of columns, and the summary.

    Attributes
    ----------
    samples : dict of str to ndarray
        One row per sample (see ``docs/sweep.md`` for the columns and units).
    joints : dict of str to ndarray
        One row per sample and joint.
    summary : dict
        JSON-ready: quantiles, last-to-rattle probabilities, rank correlations.
    envelope_t : ndarray
        Time grid of ``envelope`` (s).
    envelope : ndarray (n, G)
        ``W(t)/W0`` per sample.
    design : Design
    metrics : Metrics
    joint_names : tuple of str
    """

    samples: dict[str, np.ndarray]
    joints: dict[str, np.ndarray]
    summary: dict[str, Any]
    envelope_t: np.ndarray
    envelope: np.ndarray
    design: Design
    metrics: Metrics
    joint_names: tuple[str, ...]


def sweep(
    model,
    variations: Sequence[Variation | str],
    n: int,
    seed: int = 0,
    client=None,
    *,
    sampler: str = "sobol",
    per: str = "joint",
    mode: int | None = None,
    progress: Callable[[int], None] | None = None,
    where: str | None = None,
    base: SweepBase | None = None,
    geometry: str = "auto",
) -> SweepResult:
    """Run a tolerance sweep of ``model`` (``docs/sweep.md``).

    Parameters
    ----------
    model : Model
    variations : sequence of str or Variation
        ``PATH=DISTRIBUTION`` (:mod:`jointnet.sweeps.spec`).
    n : int
        Samples, > 0.
    seed : int
    client : dask.distributed.Client, optional
        Run the chunks on its workers (the shared stages scattered once); None: here.
    sampler : {"sobol", "lhs", "random"}
    per : {"joint", "type"}
    mode : int, optional
    progress : callable, optional
        Called with the number of samples finished after each chunk (driver side).
    where : str, optional
        The file the variations came from, for messages.
    base : SweepBase, optional
        Precomputed stages (else :func:`prepare`).
    geometry : {"auto", "direct"}
        Section and material samples: ``"auto"`` blends them from nodes of the drawn
        ranges when that needs fewer prepared models than the design has distinct
        geometries (:mod:`jointnet.sweeps.geometry`); ``"direct"``: every distinct
        geometry its own path (its model rebuilt, reduced and its tables measured).

    Returns
    -------
    SweepResult
    """
    dsg = design(model, variations, n, seed, sampler=sampler, per=per, where=where)
    kind = dsg.kind
    if base is None:
        e_cols = [c for c, col in enumerate(dsg.columns) if col.label.endswith(".e")]
        e_range = (
            (float(np.min(dsg.values[:, e_cols])), float(np.max(dsg.values[:, e_cols])))
            if e_cols else None
        )  # fmt: skip
        a_cols = [c for c, col in enumerate(dsg.columns) if col.label == "analysis.amplitude"]
        # the measured tables up to the largest start peak drawn (the nominal one when the
        # amplitude is not varied: then the nominal sample's tables are `jointnet run`'s)
        peak_max = float(np.max(dsg.values[:, a_cols])) if a_cols else None
        if peak_max is None and model.analysis.amplitude is not None:
            peak_max = float(model.analysis.amplitude)
        base = prepare(model, mode, clearance=kind != "fast", geometry=kind == "geometry",
                       restitution=e_range, peak_max=peak_max)  # fmt: skip
    _check_amplitudes(base, dsg)
    geo_info = _geometry_nodes(base, dsg, geometry) if kind == "geometry" else None
    grid = _grid(base)
    size = CHUNK_FAST if kind == "fast" else CHUNK_SLOW
    chunks = [(s, min(s + size, n)) for s in range(0, n, size)]
    args = [(dsg.arrays(slice(a, b)), b - a) for a, b in chunks]
    parts: list[Metrics | None] = [None] * len(chunks)
    if client is None:
        for c, arg in enumerate(args):
            parts[c] = run_chunk(base, arg, kind, grid)
            if progress:
                progress(chunks[c][1] - chunks[c][0])
    else:
        from dask.distributed import as_completed

        # hash=False: a key of its own per sweep. With the default content hash, a second
        # sweep of the same base scatters under the key whose release the first one's end
        # has just sent, and its tasks can be cancelled for "lost dependencies" (seen once
        # in CI on tests/test_sweep.py::test_serial_equals_dask)
        base_f = client.scatter(base, broadcast=True, hash=False)
        futs = [client.submit(run_chunk, base_f, arg, kind, grid, pure=False) for arg in args]
        pos = {f.key: c for c, f in enumerate(futs)}
        for fut in as_completed(futs):
            c = pos[fut.key]
            parts[c] = fut.result()
            if progress:
                progress(chunks[c][1] - chunks[c][0])
    from jointnet.sweeps.tables import tables

    met = Metrics.concat([p for p in parts if p is not None])
    samples, joints, summ = tables(base, dsg, met, model)
    if geo_info is not None:
        summ["geometry"] = geo_info
    return SweepResult(samples, joints, summ, grid, met.envelope, dsg, met, base.names)


def _geometry_nodes(base: SweepBase, dsg: Design, method: str) -> dict[str, Any]:
    """Set ``base.geo`` for the design's geometry ranges (or clear it); the summary's
    ``geometry`` entry: the method, the nodes, their error estimate, the direct samples."""
    if method not in ("auto", "direct"):
        raise InputError(f"must be 'auto' or 'direct', got {method!r}", item="geometry")
    cols = [c for c, col in enumerate(dsg.columns) if is_geometry_key(col.keys[0])]
    keys = [dsg.columns[c].keys[0] for c in cols]
    vals = dsg.values[:, cols]
    ranges = {k: (float(vals[:, q].min()), float(vals[:, q].max())) for q, k in enumerate(keys)}
    distinct = int(np.unique(vals, axis=0).shape[0])
    clearance = any(col.label.endswith(".clearance") for col in dsg.columns)
    if method == "direct":
        base.geo = None
    elif base.geo is None or not base.geo.covers(ranges) or base.geo.clearance != clearance:
        base.geo = build_nodes(base, ranges, distinct,
                               lambda geo: rebuilt_base(base, geo, clearance=clearance),
                               clearance=clearance)  # fmt: skip
    nodes = base.geo
    if nodes is None:
        return {"method": "direct", "distinct_geometries": distinct}
    n_direct = 0
    for row in vals:
        x = np.array([row[keys.index(k)] for k in nodes.keys])
        cell, _ = nodes.corners(x)
        n_direct += cell in nodes.direct
    return {
        "method": "interpolated",
        "distinct_geometries": distinct,
        "nodes": {k: g.tolist() for k, g in zip(nodes.keys, nodes.grid, strict=True)},
        "error_estimate": {k: (None if not np.isfinite(v) else v) for k, v in nodes.error.items()},
        "samples_direct": int(n_direct),
    }


def _check_amplitudes(base: SweepBase, dsg: Design) -> None:
    from jointnet.decay.force_law import potential_energy

    for c, col in enumerate(dsg.columns):
        if col.label == "analysis.amplitude":
            hi = float(np.max(dsg.values[:, c]))
            if base.inp._tab.index.size and hi > base.peak_max * (1.0 + 1e-12):
                raise InputError(
                    f"{col.variation.dist.text} reaches {hi:g} m, above the {base.peak_max:g} m "
                    "the base's measured impact tables cover: prepare it with peak_max",
                    item="analysis.amplitude",
                )
            lo = float(np.min(dsg.values[:, c]))
            if not potential_energy(base.inp.law, lo) > 0:
                raise InputError(
                    f"{col.variation.dist.text} reaches {lo:g} m, inside the clearances of a "
                    "mechanism (no energy stored)",
                    item="analysis.amplitude",
                )
