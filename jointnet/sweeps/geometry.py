"""Geometry sweeps between nodes: the structure prepared at a few section and material
values, a sample's decay input blended from the nodes around it.

A sample of a section or material parameter is a new FE model. Its own path (the model
rebuilt, :func:`jointnet.reduction.joint_modes`, the nested states and the impact
tables measured on the new sides) costs about a third of a fresh ``jointnet run``
(docs/sweep.md). Over a continuous distribution every sample is a new model, so
:func:`build_nodes` prepares the structure at a few **nodes** of each geometry parameter
instead, and :func:`interpolated_input` gives a sample the multilinear blend of the
decay inputs at the corners of its cell (:func:`jointnet.sweeps.blend.blend_inputs`),
with the sample's joint values (friction, restitution, clearance) applied at each
corner first. Nothing is extrapolated: the nodes span the values the design drew.

**Nodes.** Per parameter: the lowest and highest drawn value and the nominal one (the
model file's; the midpoint when the nominal lies outside), so that a sample at the
nominal value is ``jointnet run``'s. The tensor grid of the parameters' nodes is
prepared, each node as a sample of its own would be.

**Error estimate and refinement.** The nodes' intervals are halved once (five nodes
per parameter) and the three-node grid's actual error is measured at the new nodes:
:func:`output_difference` steps the blend and the node's own input with the node's own
measured tables, so that only the deterministic inputs differ, and compares what a
sweep reports (t50, t10, the first frequency). Halving the intervals at least
halves that error (a quadratic's quarters it), so half of it is the estimate for the
refined grid; while it exceeds ``rtol`` (default :data:`GEOMETRY_RTOL`) the intervals
are halved again, up to :data:`NODES_MAX` nodes, and the summary reports the estimate.
The check is measured, not extrapolated from the nodes' curvature, because the inputs
are not all smooth: where two nearly equal modes veer the followed mode's shape turns,
and a joint whose opening it changes has a kink in its ``eps_ref`` (on the 6-bay mast,
over a longeron wall of 0.8-1.2 mm, one batten's falls from 0.30 to 0.20 mm and rises
to 0.77 mm). There the three-node grid errs by 0.86 % at the two new nodes (the
estimate for five nodes, 0.43 %).
The measured impact tables are not part of the estimate: they are a sample of a chaotic
contact sequence and scatter from node to node by about 10 % in t50 (docs/sweep.md), so
the blend smooths that scatter, it does not resolve it.

**When not.** If the grid would need as many nodes as the design has distinct geometry
values (lists, grids, small designs), the samples take their own path (exact, and no
dearer). A cell whose corners differ in structure (a joint with friction at one corner
and not at another, a joint that never closes at one) is not blended: its samples take
their own path too (:attr:`GeometryNodes.direct` lists those cells).
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from jointnet.sweeps.blend import NotBlendable, blend_inputs

__all__ = [
    "GeometryNodes",
    "GEOMETRY_RTOL",
    "NODES_MAX",
    "is_geometry_key",
    "split_key",
    "build_nodes",
    "interpolated_input",
    "output_difference",
]

#: Estimated relative error of a sweep's outputs (t50, t10, the first frequency) from
#: interpolating the deterministic inputs, above which a parameter's node
#: intervals are halved again. 1 % is half the 2 % the validation asks of the predicted
#: frequency (the blend should not use up the prediction's own allowance), a tenth of the
#: spread of t50 the measured tables' scatter gives, and small against the spread a
#: geometry tolerance gives (the 6-bay mast's first frequency moves 11 % over a +-20 %
#: longeron wall).
GEOMETRY_RTOL = 1e-2
#: Most nodes per parameter.
NODES_MAX = 9


def split_key(key: str) -> tuple[str, str, str]:
    """``(table, name, key)`` of a geometry key in the model file's tables:
    ``sections.NAME.KEY`` and ``materials.NAME.KEY``; ``builder.OPTION`` is
    ``("builder", "options", OPTION)`` (the ``[builder.options]`` table).

    >>> split_key("sections.longeron.wall"), split_key("builder.bay_length")
    (('sections', 'longeron', 'wall'), ('builder', 'options', 'bay_length'))
    """
    table, _, rest = key.partition(".")
    if table == "builder":
        return table, "options", rest
    name, _, k = rest.rpartition(".")
    return table, name, k


def is_geometry_key(key: str) -> bool:
    """A per-sample key that rebuilds the FE model (``sections.*``, ``materials.*``,
    ``builder.*``)."""
    return key.startswith(("sections.", "materials.", "builder."))


@dataclass(frozen=True)
class GeometryNodes:
    """The prepared nodes of a geometry sweep (picklable; a Dask worker gets them once).

    Attributes
    ----------
    keys : tuple of str
        The geometry parameters (``sections.NAME.KEY``, ``materials.NAME.KEY``,
        ``builder.OPTION``).
    grid : tuple of ndarray
        Per parameter, its node values, ascending (SI).
    bases : dict
        Node index tuple (one index per parameter) to the node's
        :class:`~jointnet.sweeps.base.SweepBase`.
    error : dict of str to float
        Per parameter, the estimated relative error of the sweep's outputs from the blend
        (module notes); nan where no check was made (a parameter drawn at one value).
    direct : frozenset of tuple
        Cells (the lower corner's index tuple) whose samples take their own path.
    clearance : bool
        The nodes keep what clearance samples need (their reduced basis).
    """

    keys: tuple[str, ...]
    grid: tuple[np.ndarray, ...]
    bases: dict[tuple[int, ...], Any] = field(repr=False)
    error: dict[str, float]
    direct: frozenset = frozenset()
    clearance: bool = False

    def covers(self, ranges: Mapping[str, tuple[float, float]]) -> bool:
        """True if these nodes span ``ranges`` (the same parameters)."""
        if set(ranges) != set(self.keys):
            return False
        return all(g[0] <= ranges[k][0] and ranges[k][1] <= g[-1]
                   for k, g in zip(self.keys, self.grid, strict=True))  # fmt: skip

    def corners(self, x: np.ndarray) -> tuple[tuple[int, ...], list[tuple[tuple[int, ...], float]]]:
        """The cell of the point ``x`` (one value per key) and its corners' weights
        (multilinear; zero weights left out). Raises ValueError outside the nodes."""
        lower, pairs = [], []
        for v, g in zip(x, self.grid, strict=True):
            if not g[0] <= v <= g[-1]:
                raise ValueError("outside the nodes")
            if g.size == 1:
                lower.append(0)
                pairs.append([(0, 1.0)])
                continue
            k = int(np.clip(np.searchsorted(g, v, side="right") - 1, 0, g.size - 2))
            f = (v - g[k]) / (g[k + 1] - g[k])
            lower.append(k)
            pairs.append([(k, 1.0 - f), (k + 1, f)])
        out = []
        for combo in itertools.product(*pairs):
            wt = float(np.prod([c[1] for c in combo]))
            if wt > 0:
                out.append((tuple(c[0] for c in combo), wt))
        return tuple(lower), out


def _split_values(values: Mapping[str, float]) -> tuple[dict, dict]:
    geo = {k: float(v) for k, v in values.items() if is_geometry_key(k)}
    rest = {k: v for k, v in values.items() if not is_geometry_key(k)}
    return geo, rest


def interpolated_input(nodes: GeometryNodes, values: Mapping[str, float], apply_sample):
    """The sample's decay input blended from its cell's corners, or None when the sample
    must take its own path (outside the nodes, a direct cell, or not blendable).

    ``apply_sample(base, joint_values)`` applies the non-geometry values at a corner
    (:func:`jointnet.sweeps.base.apply_sample`).
    """
    geo, rest = _split_values(values)
    if set(geo) - set(nodes.keys):
        return None
    x = np.array([geo.get(k, np.nan) for k in nodes.keys])
    if not np.all(np.isfinite(x)):
        return None
    try:
        cell, corners = nodes.corners(x)
    except ValueError:
        return None
    if cell in nodes.direct:
        return None
    ins = [apply_sample(nodes.bases[idx], rest) for idx, _ in corners]
    try:
        return blend_inputs(ins, [wt for _, wt in corners])
    except NotBlendable:
        return None


def output_difference(a, b, peak: float, cycles: int, peak_floor: float | None = None) -> float:
    """Largest relative difference of the decays of two inputs (``b`` the reference) in
    what a sweep reports: t50, t10 and the first cycle's frequency, both stepped from
    ``peak`` (m) with ``b``'s measured impact tables (rescaled to ``a``'s ``eps_ref``),
    so that only the deterministic inputs differ (module notes).

    Not the last cycle's frequency: where the decay ends, among the smallest contact
    points, it jumps wherever a joint's ``eps_ref`` crosses the final peak (on the 2-bay
    mast, by a factor of 7 between two walls 0.05 mm apart), in a sample's own path as
    much as in the blend.

    Outputs, not inputs: the free frequency at a fixed peak has a kink in the
    parameter where a joint's ``eps_ref`` crosses that peak, and one joint's ``eps_ref``
    kinks where two modes veer, so the inputs' own differences converge only as O(h)
    when the intervals are halved; the decay integrates over the peaks and the joints.
    """
    from jointnet.decay.structure import step_decay
    from jointnet.report.decay_writers import time_to_fraction

    joints = tuple(
        dataclasses.replace(ja, impact_drop=None if jb.impact_drop is None
                            else jb.impact_drop.scaled(ja.eps_ref))  # fmt: skip
        for ja, jb in zip(a.joints, b.joints, strict=True)
    )
    a = dataclasses.replace(a, joints=joints)
    out = []
    for inp in (a, b):
        d = step_decay(inp, peak, cycles=cycles, peak_floor=peak_floor)
        f = d.freq_hz
        out.append(np.array([time_to_fraction(d, 0.5), time_to_fraction(d, 0.1),
                             f[0] if f.size else np.nan]))  # fmt: skip
    x, y = out
    ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
    return float(np.max(np.abs(x[ok] / y[ok] - 1.0))) if ok.any() else 0.0


def build_nodes(
    base,
    ranges: Mapping[str, tuple[float, float]],
    distinct: int,
    rebuild,
    *,
    clearance: bool = False,
    rtol: float = GEOMETRY_RTOL,
) -> GeometryNodes | None:
    """Prepare the nodes of a geometry sweep (module notes), or None when the samples'
    own paths are no dearer (the grid would need ``distinct`` nodes or more).

    Parameters
    ----------
    base : SweepBase
        The nominal base (its ``raw`` model file data gives the nominal values).
    ranges : mapping of str to (float, float)
        Per geometry parameter, the lowest and highest value the design drew (SI).
    distinct : int
        The design's distinct geometry points.
    rebuild : callable
        ``rebuild(geo_values)`` -> the SweepBase of the model with those values
        (:func:`jointnet.sweeps.base.rebuilt_base`).
    clearance : bool
        Whether ``rebuild`` keeps the bases' reduced basis (clearance samples).
    rtol : float
        Refinement tolerance (module notes).
    """
    keys = tuple(sorted(ranges))
    grid = []
    for k in keys:
        lo, hi = (float(v) for v in ranges[k])
        nom = _nominal(base, k)
        if hi <= lo:
            grid.append(np.array([lo]))
        elif nom is not None and lo < nom < hi:
            grid.append(np.array([lo, nom, hi]))
        else:
            grid.append(np.array([lo, 0.5 * (lo + hi), hi]))
    by_value: dict[tuple[float, ...], Any] = {}

    def node(vals: tuple[float, ...]):
        b = by_value.get(vals)
        if b is None:
            b = rebuild(dict(zip(keys, vals, strict=True)))
            by_value[vals] = b
        return b

    def all_nodes(grid):
        return {
            idx: node(tuple(float(g[i]) for g, i in zip(grid, idx, strict=True)))
            for idx in itertools.product(*(range(g.size) for g in grid))
        }

    error = {k: float("nan") for k in keys}
    todo = [a for a, g in enumerate(grid) if g.size > 1]
    if int(np.prod([g.size for g in grid])) >= distinct:
        return None
    bases = all_nodes(grid)
    while todo:
        # halve the intervals of the parameters still above rtol, if the grid may grow
        new = [np.sort(np.concatenate([g, 0.5 * (g[:-1] + g[1:])])) if a in todo else g
               for a, g in enumerate(grid)]  # fmt: skip
        if int(np.prod([g.size for g in new])) >= distinct or any(
            new[a].size > NODES_MAX for a in todo
        ):
            if np.isnan([error[keys[a]] for a in todo]).any():
                return None  # not even one check: the samples' own paths
            break
        coarse = GeometryNodes(keys, tuple(grid), bases, error)
        grid = new
        bases = all_nodes(grid)
        for a in list(todo):
            # the coarse grid's actual error at the new nodes of this parameter; halving
            # the intervals at least halves it (a quadratic's quarters it)
            error[keys[a]] = 0.5 * _check_error(coarse, grid, bases, a)
            if error[keys[a]] <= rtol:
                todo.remove(a)
    nodes = GeometryNodes(keys, tuple(grid), bases, error, clearance=clearance)
    return dataclasses.replace(nodes, direct=frozenset(_direct_cells(nodes)))


def _nominal(base, key: str) -> float | None:
    table, name, k = split_key(key)
    try:
        v = base.raw[table][name][k]
    except (KeyError, TypeError):
        return None
    return float(v) if isinstance(v, int | float) else None


def _check_error(coarse: GeometryNodes, grid, bases, a: int) -> float:
    """The coarse grid's largest output error (:func:`output_difference`) at the new
    nodes of parameter ``a`` (the odd indices of its refined grid), at the other
    parameters' middle nodes."""
    mid = [g.size // 2 for g in grid]
    worst = 0.0
    for i in range(1, grid[a].size, 2):
        idx = list(mid)
        idx[a] = i
        own = bases[tuple(idx)]
        x = np.array([float(g[q]) for g, q in zip(grid, idx, strict=True)])
        _, corners = coarse.corners(x)
        try:
            est = blend_inputs([coarse.bases[c].inp for c, _ in corners],
                               [wt for _, wt in corners])  # fmt: skip
        except NotBlendable:
            continue  # a change of structure: that cell is left to the samples' own paths
        d = output_difference(est, own.inp, own.amplitude, own.cycles, own.peak_floor)
        worst = max(worst, d)
    return worst


def _direct_cells(nodes: GeometryNodes):
    """Cells whose corners (nominal joint values) cannot be blended."""
    ranges = [range(max(g.size - 1, 1)) for g in nodes.grid]
    for cell in itertools.product(*ranges):
        corners = list(itertools.product(*(
            [c] if g.size == 1 else [c, c + 1] for c, g in zip(cell, nodes.grid, strict=True)
        )))  # fmt: skip
        w = np.full(len(corners), 1.0 / len(corners))
        try:
            blend_inputs([nodes.bases[c].inp for c in corners], w)
        except NotBlendable:
            yield cell
