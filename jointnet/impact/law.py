r"""Every joint's measured impact drop for one mode (the default impact law).

:func:`structure_drops` builds the Craig-Bampton model of the structure once (the time
reference's own reduction, :func:`jointnet.sim.reduced.craig_bampton`, with its modal
damping), then for each clearance joint that closes in the mode its gap system
(:func:`jointnet.impact.sides.joint_gap`) and its drop table
(:func:`jointnet.impact.measure.measure_drop`). Tables are cached by the joint system's
signature and filled level by level, so the symmetric joints of a truss, and later
calls with a cache passed in (a tolerance study), simulate nothing twice.

Levels: ``rho = 1.5 * sqrt(3)^k`` up to ``LEVEL_DENSE_TO`` (50) and ``1.5 * 3^k`` above
it, below the start ``rho_0 = W_0 / eps_ref`` (capped at ``RHO_MAX``), and ``rho_0``
itself when it is more than 1.5 times the last of them: the stepper interpolates
linearly in ``rho`` between them and holds the end values outside. Below about 50 a
joint's drop curve bends (configuration 2's peaks near ``rho = 10`` and falls by a
factor 3 to ``rho = 40``; the masts' knees rise from the contact point to ``rho`` of
tens), and a factor 3 between levels put the interpolation's error into the decay
(configuration 2's 0.5 mm pin without structural damping: t50 -23 % against the exact
reference, -13 % with the levels a factor ``sqrt(3)`` apart); above it the curves are
close to power laws (``D / eps_ref ~ rho^-0.3`` on the masts) and the denser grid moved
no truss's t50 by more than 0.8 points (docs/theory.md §4b).

Runs per level: ``runs_per_level(n)`` releases, ``n`` the joints measured in the mode.
Each level's drop is a sample of a chaotic impact sequence (about 20 % of t50 on
configuration 2 between BLAS kernels); where the mode's loss is the sum of many joints'
tables their sampling errors average out, but a mode with one or two impacting joints
takes the error of its one table. Such a level is measured by ``RUNS_TOTAL // n``
releases (at least one) a few per cent apart
(:func:`jointnet.impact.measure.release_levels`) and averaged.

Threads: the distinct signatures are measured in a thread pool (the compiled kernel
releases the GIL), one thread per CPU the process may use unless ``workers`` or
``JOINTNET_IMPACT_WORKERS`` says otherwise. The measurements are independent, so the
tables do not depend on the thread count.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from jointnet._threads import limits_blas
from jointnet.errors import InputError
from jointnet.impact.measure import (
    RHO_MAX,
    ImpactDrop,
    LevelDrop,
    drop_table,
    gap_signature,
    measure_levels,
)
from jointnet.impact.sides import JointGap, joint_gap, opening_direction

__all__ = [
    "structure_drops", "levels_for", "measure_workers", "blend_drops", "mix_drops",
    "DropCache", "LEVEL_BASE", "LEVEL_RATIO", "LEVEL_RATIO_DENSE", "LEVEL_DENSE_TO",
    "RUNS_TOTAL", "runs_per_level", "WORKERS_ENV",
]

#: Lowest level ``W / eps_ref`` measured, and the ratio between levels (module notes):
#: ``LEVEL_RATIO_DENSE`` up to ``LEVEL_DENSE_TO``, ``LEVEL_RATIO`` above.
LEVEL_BASE = 1.5
LEVEL_RATIO = 3.0
LEVEL_RATIO_DENSE = math.sqrt(LEVEL_RATIO)
LEVEL_DENSE_TO = 50.0
#: Releases per level summed over the mode's measured joints (``runs_per_level``).
RUNS_TOTAL = 2
#: Environment variable with the number of threads the measurements run on.
WORKERS_ENV = "JOINTNET_IMPACT_WORKERS"
#: Grid the top level is rounded up to.
_FINE = 1.25


@dataclass
class DropCache:
    """Measured levels per joint signature: ``{signature: {level: LevelDrop}}``.

    Pass one to :func:`structure_drops` (or ``predict_decay(..., impact_cache=)``) to reuse
    the simulations across calls; it holds plain data and may be pickled.
    """

    levels: dict[str, dict[float, LevelDrop]] = field(default_factory=dict)
    n_simulated: int = 0
    n_reused: int = 0


def levels_for(rho0: float) -> list[float]:
    """Levels ``rho`` to measure for a decay that starts at ``rho0`` (module notes).

    ``1.5 * sqrt(3)^k`` up to ``LEVEL_DENSE_TO``, ``1.5 * 3^k`` above, below ``rho0``
    (capped at ``RHO_MAX``), then ``rho0`` rounded up to the grid ``1.5 * 1.25^k`` (so
    that joints of the same signature share it) when that is more than 1.5 times the last
    level. The coarse levels are those of the dense grid, so both share measurements.

    >>> [round(x, 2) for x in levels_for(20.0)]
    [1.5, 2.6, 4.5, 7.79, 13.5, 21.83]
    >>> [round(x, 1) for x in levels_for(500.0)][-4:]
    [40.5, 121.5, 364.5, 620.4]
    """
    hi = max(min(float(rho0), RHO_MAX), LEVEL_BASE)
    out = []
    k = 0
    lv = LEVEL_BASE
    while lv < hi * (1 - 1e-12):
        out.append(lv)
        # the level's index on the dense grid, so that every coarse level is one of it
        k += 1 if lv * LEVEL_RATIO_DENSE <= LEVEL_DENSE_TO * (1 + 1e-9) else 2
        lv = LEVEL_BASE * LEVEL_RATIO ** (k // 2) * (LEVEL_RATIO_DENSE if k % 2 else 1.0)
    top = LEVEL_BASE * _FINE ** math.ceil(math.log(hi / LEVEL_BASE) / math.log(_FINE) - 1e-9)
    top = min(top, RHO_MAX)
    if not out or top > 1.5 * out[-1]:
        out.append(top)
    return out


def runs_per_level(n_joints: int) -> int:
    """Releases averaged per level when ``n_joints`` joints of the mode are measured
    (module notes): ``RUNS_TOTAL // n_joints``, at least 1.

    >>> runs_per_level(1), runs_per_level(2), runs_per_level(72)
    (2, 1, 1)
    """
    return max(1, RUNS_TOTAL // max(1, int(n_joints)))


def _mode_index(cb, jm) -> int:
    """The fixed-interface mode of ``cb`` that is ``jm``'s contact mode (largest MAC)."""
    V = np.asarray(cb.V)[:, cb.n_r :]
    phi = np.asarray(jm.shape_contact, dtype=float)
    M = cb.system.M
    Mphi = M @ phi
    num = (V.T @ Mphi) ** 2
    den = np.einsum("ij,ij->j", V, M @ V) * float(phi @ Mphi)
    return int(np.argmax(num / np.where(den > 0, den, np.inf)))


@limits_blas
def structure_drops(
    model, jm, peak0: float | None, joints: list[int], restitution: list[float],
    *, cache: DropCache | None = None, n_modes: int | None = None,
    workers: int | None = None,
) -> dict[int, ImpactDrop]:
    """Measured :class:`ImpactDrop` of the listed joints of ``jm`` (module notes).

    Parameters
    ----------
    model : Model
    jm : JointModes
        The mode's joint modes (contact shape, openings, ``eps_ref``).
    peak0 : float or None
        Initial peak of the reference DOF (m); None: levels up to ``RHO_MAX``.
    joints : list of int
        Positions ``p`` in ``jm`` of the joints to measure (finite ``eps_ref``).
    restitution : list of float
        Their ``e``.
    cache : DropCache, optional
    n_modes : int, optional
        Fixed-interface modes of the reduction (default the reference's).
    workers : int, optional
        Threads the distinct signatures are measured on (:func:`measure_workers`); the
        result does not depend on it.

    Returns
    -------
    dict
        ``p -> ImpactDrop``.
    """
    from jointnet.sim.reduced import craig_bampton, modal_damping

    if not joints:
        return {}
    cache = DropCache() if cache is None else cache
    cb = craig_bampton(jm.system, n_modes=n_modes)
    C = modal_damping(cb, float(model.analysis.delta_sl or 0.0))
    mi = _mode_index(cb, jm)
    period = 1.0 / float(jm.f_contact)
    delta_sl = float(model.analysis.delta_sl or 0.0)
    gravity = bool(np.any(np.asarray(cb.gravity)))
    runs = runs_per_level(len(joints))
    # every joint's gap system and signature; the levels each signature still lacks
    rows: list[tuple[int, str, float]] = []
    jobs: dict[str, tuple[JointGap, float, set[float]]] = {}
    for p, e in zip(joints, restitution, strict=True):
        ent, d = opening_direction(jm, p)
        jg = joint_gap(cb, C, ent, d, mi, float(e))
        eps_ref = float(jm.eps_ref[p])
        sig = gap_signature(jg)
        if gravity:
            sig += f":{eps_ref!r}"
        if runs > 1:
            sig += f":runs{runs}"
        rows.append((p, sig, eps_ref))
        have = cache.levels.setdefault(sig, {})
        rho0 = math.inf if peak0 is None else abs(float(peak0)) / eps_ref
        want = {lv for lv in levels_for(rho0) if lv not in have}
        if want:
            job = jobs.setdefault(sig, (jg, eps_ref, set()))
            job[2].update(want)

    def run(sig: str) -> tuple[str, list[float], list[LevelDrop]]:
        jg, eps_ref, want = jobs[sig]
        lv = sorted(want)
        return sig, lv, measure_levels(jg, eps_ref, np.array(lv), delta_sl, period, runs=runs)

    n_workers = measure_workers(workers, len(jobs))
    if n_workers > 1:
        # the compiled kernel releases the GIL; each job is independent, so the tables
        # are the same whatever the number of threads
        with ThreadPoolExecutor(max_workers=n_workers) as pool:
            results = list(pool.map(run, jobs))
    else:
        results = [run(sig) for sig in jobs]
    for sig, lv, points in results:
        cache.levels[sig].update(zip(lv, points, strict=True))
    cache.n_simulated += len(jobs)
    cache.n_reused += len(rows) - len(jobs)
    out: dict[int, ImpactDrop] = {}
    for p, sig, eps_ref in rows:
        out[p] = drop_table(list(cache.levels[sig].values()), eps_ref)
    return out


def measure_workers(workers: int | None, n_jobs: int) -> int:
    """Threads for the measurements: ``workers`` if given, else ``JOINTNET_IMPACT_WORKERS``,
    else the CPUs this process may use; never more than the jobs.

    >>> measure_workers(4, 2), measure_workers(1, 10)
    (2, 1)
    """
    if workers is None:
        raw = os.environ.get(WORKERS_ENV, "").strip()
        if raw:
            try:
                workers = int(raw)
            except ValueError:
                workers = 0
            if workers < 1:
                raise InputError(
                    f"must be a thread count >= 1, got {raw!r}",
                    item=f"environment variable {WORKERS_ENV}",
                )
        else:
            try:
                workers = len(os.sched_getaffinity(0))
            except AttributeError:  # not on Linux
                workers = os.cpu_count() or 1
    return max(1, min(int(workers), n_jobs))


def blend_drops(tables: list[ImpactDrop], grid: np.ndarray, value: float) -> ImpactDrop:
    """A joint's table at a parameter ``value`` between tables measured on a ``grid``.

    Used for a restitution varied in a tolerance study: the joint's drop is measured at a
    few values of ``e`` and the table of a sample is the linear blend of the two grid
    tables around its ``e`` (held at the ends), evaluated on the union of their ``rho``.
    Restitution moves the drop little (as the paper says of Fig. 11; on configuration 2
    the exact reference's t50 is 6.12 s at ``e = 0`` and 6.32 s at ``e = 0.3``,
    docs/validation-exact.md), so a coarse grid is enough.

    Parameters
    ----------
    tables : list of ImpactDrop
        One per grid value, the same joint (same ``eps_ref``).
    grid : ndarray
        The parameter values, ascending.
    value : float
        The sample's value.

    Returns
    -------
    ImpactDrop

    Examples
    --------
    >>> a = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.3]), 1e-3)
    >>> b = ImpactDrop(np.array([1.5, 10.0]), np.array([0.2, 0.5]), 1e-3)
    >>> t = blend_drops([a, b], np.array([0.0, 0.4]), 0.1)
    >>> [round(float(x), 3) for x in t.drop]
    [0.125, 0.35]
    """
    g = np.asarray(grid, dtype=float)
    if len(tables) != g.size or g.size == 0:
        raise ValueError("one table per grid value")
    if g.size == 1:
        return tables[0]
    x = float(np.clip(value, g[0], g[-1]))
    k = int(np.clip(np.searchsorted(g, x, side="right") - 1, 0, g.size - 2))
    w = (x - g[k]) / (g[k + 1] - g[k]) if g[k + 1] > g[k] else 0.0
    lo, hi = tables[k], tables[k + 1]
    return mix_drops([lo, hi], [1.0 - w, w], lo.eps_ref)


def mix_drops(tables: list[ImpactDrop], weights, eps_ref: float) -> ImpactDrop:
    """The weighted mean of a joint's dimensionless tables, scaled by ``eps_ref``.

    Each table is read linearly in ``rho = W / eps_ref`` (held at its ends, as
    :meth:`ImpactDrop.__call__`) on the union of their levels, so the result is, level
    by level, the same weighted mean of the tables' drops ``D / eps_ref``. Used for a
    parameter measured at a few values (:func:`blend_drops`; the geometry nodes of a
    tolerance sweep, :mod:`jointnet.sweeps.blend`).

    Parameters
    ----------
    tables : list of ImpactDrop
    weights : sequence of float
        One per table, >= 0, summing to 1.
    eps_ref : float
        The contact point (m) of the joint the result is for.

    Returns
    -------
    ImpactDrop
        ``n_impacts`` the tables' sum, ``balance_error`` their largest; ``period`` the
        same weighted mean of the tables' periods when every table has them, else None.

    Examples
    --------
    >>> a = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.3]), 1e-3)
    >>> b = ImpactDrop(np.array([3.0]), np.array([0.5]), 2e-3)
    >>> t = mix_drops([a, b], [0.5, 0.5], 1.5e-3)
    >>> t.rho.tolist(), [round(float(x), 4) for x in t.drop]
    ([1.5, 3.0, 10.0], [0.3, 0.3176, 0.4])
    """
    w = np.asarray(weights, dtype=float)
    if len(tables) != w.size or w.size == 0:
        raise ValueError("one weight per table")
    rho = tables[0].rho
    for t in tables[1:]:
        rho = np.union1d(rho, t.rho)
    drop = sum(wi * np.interp(rho, t.rho, t.drop) for wi, t in zip(w, tables, strict=True))
    per: np.ndarray | None = None
    periods = [t.period for t in tables]
    if all(p is not None for p in periods):
        # the periods (over the contact period) the same way, where every table has them
        per = np.zeros(rho.size)
        for wi, t, p in zip(w, tables, periods, strict=True):
            per = per + wi * np.interp(rho, t.rho, np.asarray(p, dtype=float))
    return ImpactDrop(
        rho, np.maximum(drop, 0.0), float(eps_ref), sum(t.n_impacts for t in tables),
        max(t.balance_error for t in tables), per,
    )  # fmt: skip
