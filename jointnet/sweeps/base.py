"""What a sweep computes once, and how one sample's values are applied to it.

:func:`prepare` runs the stages that do not depend on the varied joint parameters once:
the FE model, its modes and reduced basis and the joint modes with their sides
(:func:`jointnet.reduction.joint_modes`), the nested release states
(:func:`jointnet.reduction.nested_states`) and the mode's
:class:`~jointnet.decay.structure.ModeDecayInput`. :func:`apply_sample` is the one place
where a sample's values become a decay input:

- **friction ``mu``, restitution ``e``, ``analysis.delta_sl``**: the force law is unchanged;
  only the affected :class:`~jointnet.decay.structure.JointDecayInput` fields are rebuilt
  (``dataclasses.replace`` of the friction, gravity and impact mechanisms). The impact
  mechanism for a new restitution comes from :func:`_impact_for`, kept alone so that the
  impact law can be swapped there;
- **clearances**: a joint's ``eps_ref`` scales linearly with its clearance (the contact and
  noncontact shapes do not change), so the order in which the joints release changes and
  the nested states are recomputed on the base's reduced basis (no FE assembly, no
  eigensolve of the full model), cached by release order. What does not depend on the
  order is computed once in :func:`prepare`: the basis' projected static vectors
  (:func:`jointnet.reduction.nested.projection`) and the choice of the states'
  eigensolver (:func:`_sample_solver`). Each joint's share of the contact branch's
  offset (``slack_ref``, ``eps |f| / k*``) scales with its clearance too; where the
  base's law is scaled to that offset (``decay_input(..., slack_offset=True)``), each
  sample's law is scaled to its own (:func:`jointnet.decay.slack.offset_consistent`);
- **sections and materials**: the FE model is rebuilt from the model file's tables (the mesh
  is read once) and goes through the reduction (:func:`joint_modes`, Ritz, never a full
  re-solve per joint; its states by the base's sample solver), then the joint values
  are applied to that sample's input. The rebuilt stages are kept by their geometry
  values (:data:`GEOMETRY_CACHE` of them), so lists and grids rebuild each distinct
  model once.

``analysis.amplitude`` is not part of the decay input: :func:`sample_amplitude` reads it.
"""

from __future__ import annotations

import copy
import dataclasses
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.decay.force_law import ForceLaw, force_law
from jointnet.decay.single import Impact, SmallClearanceFriction
from jointnet.decay.slack import offset_consistent, total_slack
from jointnet.decay.structure import (
    JointDecayInput,
    ModeDecayInput,
    decay_input,
    impact_gradient_ref,
)
from jointnet.errors import InputError
from jointnet.reduction.joint_modes import ReducedJointModes
from jointnet.sweeps.geometry import interpolated_input, is_geometry_key, split_key
from jointnet.sweeps.stepper import Batch, batch_from_inputs

__all__ = [
    "SweepBase",
    "prepare",
    "apply_sample",
    "apply_batch",
    "sample_amplitude",
    "rebuilt_base",
    "E_GRID",
    "law_from_states",
]

#: Release orders whose nested states a base keeps (clearance sweeps), most recent first.
STATE_CACHE = 64
#: Mean subspace iterations per warm state above which a clearance sweep solves its
#: samples' states densely. Measured with one BLAS thread (3 release orders each): the
#: 6-bay mast settles in 3.2 iterations and its warm states cost 1.3x the dense ones; the
#: antenna settles in 2.1 and they cost 0.48x; the threshold lies between.
WARM_ITERATIONS_MAX = 2.75
#: Rebuilt models (geometry samples) a base keeps, by their section and material values.
GEOMETRY_CACHE = 16


@dataclass
class SweepBase:
    """The precomputed stages of one mode, shared by every sample (picklable).

    Attributes
    ----------
    mode : int
    inp : ModeDecayInput
        The nominal decay input.
    amplitude : float
        Nominal initial peak of the reference DOF (m or rad).
    cycles : int
    peak_floor : float or None
    names : tuple of str
        Joints of ``inp``, in its order.
    types : tuple of str
        Each joint's type (the model file's ``[joints.NAME]`` table).
    jm : JointModes or None
        The joint modes with their reduced basis (its LU factor dropped: the nested states
        do not use it), kept when clearances vary.
    raw : dict or None
        The model file's TOML data, kept when sections or materials vary; with ``path`` and
        ``mesh``.
    projected : Projection or None
        The basis' projected static vectors (clearance sweeps), once for every order.
    eigensolver : str
        ``nested_states``' eigensolver for the samples' states (:func:`_sample_solver`).
    peak_max : float
        The largest initial peak the measured impact tables cover (m or rad).
    kept : dict or None
        The model's ``analysis`` and ``joint_types`` (geometry sweeps): a rebuilt model
        takes its sections and materials from the edited file, and these from the model
        the sweep was given (which may differ from its file).
    kept_joints : tuple of str or None
        The model's joint names (geometry sweeps): a rebuilt model must have the same.
    geo : GeometryNodes or None
        A geometry sweep's prepared nodes (:mod:`jointnet.sweeps.geometry`; set by
        :func:`jointnet.sweeps.sweep` for the ranges its design draws); a sample between
        them is blended from its cell's corners instead of taking its own path.
    e_grid, e_tables : ndarray and dict, or None
        Restitution sweeps of joints with a measured impact law: the grid of ``e``
        (:data:`E_GRID` values over the sampled range) and, per joint position, its
        measured table at each grid value (:func:`jointnet.impact.law.blend_drops`
        interpolates a sample's).
    """

    mode: int
    inp: ModeDecayInput
    amplitude: float
    cycles: int
    peak_floor: float | None
    names: tuple[str, ...]
    types: tuple[str, ...]
    jm: Any = None
    raw: dict | None = None
    path: Path | None = None
    mesh: Any = None
    projected: Any = None
    eigensolver: str = "warm"
    e_grid: np.ndarray | None = None
    e_tables: dict[int, list[Any]] | None = None
    peak_max: float = np.inf
    geo: Any = None
    kept: dict | None = None
    kept_joints: tuple[str, ...] | None = None
    _states: OrderedDict = field(default_factory=OrderedDict, repr=False)
    _models: OrderedDict = field(default_factory=OrderedDict, repr=False)

    def __getstate__(self):
        d = dict(self.__dict__)
        d["_states"] = OrderedDict()  # a worker's caches start empty
        d["_models"] = OrderedDict()
        return d

    @property
    def index(self) -> dict[str, int]:
        return {n: j for j, n in enumerate(self.names)}


def prepare(
    model,
    mode: int | None = None,
    *,
    amplitude: float | None = None,
    cycles: int | None = None,
    clearance: bool = False,
    geometry: bool = False,
    path: str | Path | None = None,
    eigensolver: str | None = None,
    restitution: tuple[float, float] | None = None,
    peak_max: float | None = None,
) -> SweepBase:
    """Compute the shared stages of a sweep of ``model`` (module notes).

    Parameters
    ----------
    model : Model
    mode : int, optional
        1-based mode; default the first of ``analysis.decay_modes``.
    amplitude : float, optional
        Nominal initial peak (m or rad); default ``analysis.amplitude``.
    cycles : int, optional
        Default ``analysis.cycles``.
    clearance, geometry : bool
        Keep what clearance and geometry samples need (the basis; the model file).
    path : str or Path, optional
        The model file (geometry sweeps); default ``model.source``.
    eigensolver : {"warm", "dense"}, optional
        The nominal states' solver (default ``"warm"``, as ``jointnet run``) and then the
        samples' (default: chosen from the nominal states, :func:`_sample_solver`).
    restitution : (float, float), optional
        The range of ``e`` a restitution sweep draws: joints whose impact drop is measured
        get their tables at :data:`E_GRID` values over it (the measurement is repeated
        per grid value; the samples interpolate).
    peak_max : float, optional
        The largest initial peak a sample will start from (m or rad): the measured impact
        tables are built up to it (:func:`jointnet.sweeps.sweep` passes its design's
        largest amplitude). Default :data:`_PEAK_MARGIN` times the nominal amplitude.

    Returns
    -------
    SweepBase
    """
    from jointnet.reduction import joint_modes, nested_states

    an = model.analysis
    mode = int(an.decay_modes[0] if mode is None else mode)
    amp = an.amplitude if amplitude is None else amplitude
    if amp is None:
        raise InputError(
            "needs the initial peak of the reference DOF",
            file=str(model.source) if model.source else None,
            item="analysis.amplitude",
        )
    from jointnet.impact.law import DropCache

    jm = joint_modes(model, mode)
    stats: dict = {}
    ns = nested_states(jm, stats=stats, eigensolver=eigensolver or "warm")
    # the measured impact tables cover the largest start peak a sample may draw; one cache
    # for the nominal tables and the restitution grid's, so that a grid value equal to a
    # joint's nominal e (a range centred on it) is not measured twice
    cache = DropCache()
    top = float(amp) * _PEAK_MARGIN if peak_max is None else max(float(peak_max), float(amp))
    inp = decay_input(model, jm, mode, states=ns, peak0=top, impact_cache=cache)
    types = {j.name: j.type for j in model.joints}
    base = SweepBase(
        mode=mode,
        inp=inp,
        amplitude=float(amp),
        cycles=int(an.cycles if cycles is None else cycles),
        peak_floor=an.amplitude_floor,
        names=inp.names,
        types=tuple(types[n] for n in inp.names),
        eigensolver=eigensolver or _sample_solver(stats),
        peak_max=top,
    )
    if restitution is not None and any(j.impact_drop is not None for j in inp.joints):
        lo, hi = float(restitution[0]), float(restitution[1])
        grid = np.unique(np.linspace(lo, hi, E_GRID)) if hi > lo else np.array([lo])
        tabs: dict[int, list[Any]] = {
            j: [] for j, jt in enumerate(inp.joints) if jt.impact_drop is not None
        }
        for e in grid:
            types = {k: dataclasses.replace(v, params={**v.params, "e": float(e)})
                     for k, v in model.joint_types.items()}  # fmt: skip
            inp_e = decay_input(dataclasses.replace(model, joint_types=types), jm, mode,
                                states=ns, peak0=top,
                                impact_cache=cache)  # fmt: skip
            for j in tabs:
                tabs[j].append(inp_e.joints[j].impact_drop)
        base.e_grid, base.e_tables = grid, tabs
    if clearance:
        from jointnet.reduction.nested import projection

        base.jm = _strip(jm)
        base.projected = projection(jm)
        base._states[tuple(np.asarray(ns.order).tolist())] = ns
    if geometry:
        import tomllib

        from jointnet.io.mesh import read_mesh
        from jointnet.io.model_file import parse_model

        p = Path(path if path is not None else model.source)
        raw = tomllib.loads(p.read_text(encoding="utf-8"))
        settings = parse_model(copy.deepcopy(raw), p)
        base.raw, base.path = raw, p
        base.kept = {"analysis": model.analysis, "joint_types": model.joint_types}
        base.kept_joints = tuple(j.name for j in model.joints)
        base.mesh = read_mesh(
            settings.mesh.file,
            length_scale=settings.mesh.length_scale,
            tag_field=settings.mesh.tag_field,
            tag_names=settings.mesh.tags,
            model_file=str(p),
        )
    return base


def _sample_solver(stats: dict) -> str:
    """``"dense"`` when the nominal warm states took more than :data:`WARM_ITERATIONS_MAX`
    iterations on average (``stats`` of :func:`nested_states`), else ``"warm"``.

    Deterministic (iteration counts, not timings), so serial and Dask runs agree. The two
    solvers' laws agree to ~1e-9 in frequency (measured 1.4e-9 on the mast's orders);
    their modal stiffnesses ``k*`` to ~1e-6 (the reference component of the eigenvector).
    """
    its = stats.get("warm_iterations") or []
    return "dense" if its and float(np.mean(its)) > WARM_ITERATIONS_MAX else "warm"


def _strip(jm):
    """The joint modes without the basis' LU factor (not picklable, unused by the states)."""
    if not isinstance(jm, ReducedJointModes):
        return jm
    return dataclasses.replace(jm, basis=dataclasses.replace(jm.basis, lu=None))


def law_from_states(ns, m_star_contact: float) -> ForceLaw:
    """The mode's force law from its nested states, as :func:`decay_input` builds it.

    Segment ``s`` (ascending) has the joints with the largest ``eps_ref`` floating; its
    slope is ``m*_c (2 pi f_s)^2``.
    """
    eps_desc = np.asarray(ns.eps_ref, dtype=float)
    n_fin = int(np.count_nonzero(np.isfinite(eps_desc)))
    n_all = eps_desc.size
    freq = np.asarray(ns.freq_hz, dtype=float)
    k_seg = m_star_contact * (2.0 * np.pi * freq[n_all - np.arange(n_fin + 1)]) ** 2
    return force_law(np.sort(eps_desc[np.isfinite(eps_desc)]), k_seg, m_star_contact)


#: The measured impact tables are built up to this multiple of the base start peak when
#: :func:`prepare` is not told the largest one (``peak_max``).
_PEAK_MARGIN = 3.0
#: Restitution values at which a measured joint's table is built for a restitution sweep
#: (the drop moves little with ``e``: linear between them).
E_GRID = 3


def _impact_for(jt: JointDecayInput, restitution: float) -> Impact | None:
    """The impact mechanism of joint input ``jt`` with restitution ``e`` (-).

    The one place where a sweep builds an impact input: today the same Eq. (28) mechanism
    with its restitution replaced (its sides, mass ratio and calibration unchanged). The
    decrement gradient at the joint's clearance is evaluated by
    :class:`~jointnet.decay.structure.ModeDecayInput` (linear in the clearance).
    """
    if jt.impact is None:
        return None
    return dataclasses.replace(jt.impact, restitution=float(restitution))


def _impact_cref_for(jt: JointDecayInput, restitution: np.ndarray) -> np.ndarray:
    """``C_ref`` (m/s) of joint input ``jt`` for many restitutions at once (lockstep path).

    The vectorised twin of :func:`_impact_for` (tested equal to what
    :class:`~jointnet.decay.structure.ModeDecayInput` computes from it): Eq. (28) at the
    joint's clearance for each ``e``, mapped to the reference coordinate as
    :func:`jointnet.decay.structure.impact_gradient_ref` does.
    """
    e = np.asarray(restitution, dtype=float)
    imp = jt.impact
    if imp is None or not np.isfinite(jt.eps_ref) or not jt.impact_share > 0:
        return np.zeros(e.shape)

    def grad(eps):
        return np.asarray(imp.calibration.decrement_gradient(
            eps, imp.mass_ratio, imp.f_a, imp.f_b, e), dtype=float)  # fmt: skip

    if jt.impact_psi is None:
        return jt.impact_share * grad(jt.eps_ref)
    return np.asarray(impact_gradient_ref(grad(jt.eps), jt.impact_share, jt.impact_psi))


def apply_batch(base: SweepBase, values: Mapping[str, np.ndarray], n: int) -> Batch:
    """Many samples' values applied at once, for samples that keep the base's force law.

    The batch form of :func:`apply_sample` for friction ``mu``, restitution ``e``,
    ``analysis.delta_sl`` and ``analysis.amplitude`` (``values`` maps the same keys to
    arrays of length ``n``); its rows equal ``apply_sample``'s inputs (tested).
    """
    from jointnet.decay.structure import _small_clearance_c2

    inp = base.inp
    index = base.index
    nom = batch_from_inputs([inp], [base.amplitude])
    J = inp.n_joints
    c2 = np.repeat(nom.c2, n, axis=0)
    grav = np.repeat(nom.grav, n, axis=0)
    cref = np.repeat(nom.cref, n, axis=0)
    cs = nom.cs
    if cs is not None:
        cs = dataclasses.replace(
            cs, **{k: np.repeat(getattr(cs, k), n, axis=0) for k in cs.__dataclass_fields__
                   if k not in ("index", "eps_ref")}
        )  # fmt: skip
    sc_pos = {int(j): q for q, j in enumerate(nom.sc_index)}
    cs_pos = {int(j): q for q, j in enumerate(cs.index)} if cs is not None else {}
    e_meas: dict[int, np.ndarray] = {}  # restitution samples of measured joints
    for key, arr in values.items():
        if not key.startswith("joints."):
            continue
        name, _, k = key[7:].rpartition(".")
        j = index[name]
        jt = inp.joints[j]
        arr = np.asarray(arr, dtype=float)
        if k == "e":
            if jt.impact_drop is not None:
                e_meas[j] = arr
                continue
            cref[:, j] = _impact_cref_for(jt, arr)
        elif k == "mu":
            if jt.gravity is not None:
                gr = jt.gravity
                grav[:, j] = arr * gr.m * gr.g * gr.d * gr.theta0
            if j in sc_pos:
                assert isinstance(jt.friction, SmallClearanceFriction)  # sc_index: these
                c2[:, sc_pos[j]] = [
                    _small_clearance_c2(dataclasses.replace(jt.friction, mu=float(m))) for m in arr
                ]
            elif j in cs_pos:
                assert cs is not None  # cs_pos is empty without it
                cs.mu[:, cs_pos[j]] = arr
        else:
            raise InputError(f"{key} changes the force law: use apply_sample", item=key)
    xi = np.full(n, inp.xi_sl)
    if "analysis.delta_sl" in values:
        xi = 1.0 - (1.0 - np.asarray(values["analysis.delta_sl"], dtype=float)) ** 2
    amp = np.asarray(values.get("analysis.amplitude", np.full(n, base.amplitude)), dtype=float)
    del J
    tab_grid, tab_w = _restitution_tables(base, e_meas, n) if e_meas else (None, None)
    return Batch(inp.law, nom.eps_ref, nom.sc_index, nom.sc_eps, c2, cs, grav, cref, xi,
                 amp.reshape(n), tab=nom.tab, tab_grid=tab_grid, tab_w=tab_w,
                 period_rule=nom.period_rule, share_rule=nom.share_rule)  # fmt: skip


def _restitution_tables(base: SweepBase, e_meas: dict[int, np.ndarray], n: int):
    """The lockstep's tables for restitution samples of measured joints: the nominal
    tables and one set per grid value of ``e`` (the same joints, in the same order), and
    each sample's and joint's weights on them (:class:`~jointnet.sweeps.stepper.Batch`)."""
    from jointnet.decay.structure import _DropTables

    inp = base.inp
    nom = inp._tab
    if base.e_tables is None or base.e_grid is None:
        j = next(iter(e_meas))
        raise InputError(
            "varies the restitution of a joint whose impact drop is measured: prepare the "
            "sweep with restitution=(lo, hi)",
            item=f"joints.{inp.joints[j].name}.e",
        )
    grid = np.asarray(base.e_grid, dtype=float)
    idx = [int(j) for j in nom.index]
    sets = [nom]
    e_tables = base.e_tables

    def table(j: int, g: int) -> Any:
        t = e_tables[j][g] if j in e_tables else inp.joints[j].impact_drop
        assert t is not None  # every joint of nom has a measured table
        return t.scaled(inp.joints[j].eps_ref)

    for g in range(grid.size):
        sets.append(_DropTables.of([(j, table(j, g)) for j in idx]))
    w = np.zeros((n, len(idx), len(sets)))
    w[:, :, 0] = 1.0
    col = {j: q for q, j in enumerate(idx)}
    for j, e in e_meas.items():
        if j not in col:
            continue  # its table measured no loss: nothing to blend
        q = col[j]
        w[:, q, 0] = 0.0
        x = np.clip(np.asarray(e, dtype=float), grid[0], grid[-1])
        if grid.size == 1:
            w[:, q, 1] = 1.0
            continue
        k = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
        span = grid[k + 1] - grid[k]
        frac = np.where(span > 0, (x - grid[k]) / np.where(span > 0, span, 1.0), 0.0)
        rows = np.arange(n)
        w[rows, q, 1 + k] = 1.0 - frac
        w[rows, q, 2 + k] += frac
    return sets, w


def sample_amplitude(base: SweepBase, values: Mapping[str, float]) -> float:
    """The sample's initial peak (m or rad): ``analysis.amplitude`` or the nominal one."""
    return float(values.get("analysis.amplitude", base.amplitude))


def _geometry_base(base: SweepBase, values: Mapping[str, float]) -> SweepBase:
    """A base for the sample's sections and materials (its own path), cached by them."""
    geo = tuple(sorted((k, float(v)) for k, v in values.items() if is_geometry_key(k)))
    sub = base._models.get(geo)
    if sub is not None:
        base._models.move_to_end(geo)
        return sub
    sub = rebuilt_base(base, dict(geo), clearance=any(k.endswith(".clearance") for k in values))
    base._models[geo] = sub
    if len(base._models) > GEOMETRY_CACHE:
        base._models.popitem(last=False)
    return sub


def rebuilt_base(base: SweepBase, geo: Mapping[str, float], *, clearance: bool) -> SweepBase:
    """The base of the model file with the section, material and builder values ``geo``
    (SI): the FE model rebuilt from the file's tables (the mesh read once; through the
    builder for ``builder.OPTION``, :mod:`jointnet.sweeps.builder`), then the reduction
    and the measured tables of :func:`prepare`, with the base's solver, restitution
    range and largest peak. The nominal values give ``base`` itself."""
    import tempfile

    from jointnet.io.load import build_model
    from jointnet.io.mesh import read_mesh
    from jointnet.io.model_file import parse_model
    from jointnet.sweeps.builder import rebuilt_raw

    # set together when the base was read from a model file (the only caller's test)
    assert base.raw is not None and base.path is not None
    raw = copy.deepcopy(base.raw)
    parts = {key: split_key(key) for key in sorted(geo)}

    def at_nominal(key: str) -> bool:
        table, name, k = parts[key]
        return raw.get(table, {}).get(name, {}).get(k) == geo[key]

    builder = [key for key, (table, _, _) in parts.items() if table == "builder"]
    if all(at_nominal(key) for key in parts) and (clearance is False or base.jm is not None):
        return base
    changes = {parts[key][2]: float(geo[key]) for key in builder}
    with tempfile.TemporaryDirectory(prefix="jointnet-builder-") as tmp:
        path, mesh = base.path, base.mesh
        if not all(at_nominal(key) for key in builder):
            raw, path = rebuilt_raw(raw, changes, Path(tmp))
        for key, (table, name, k) in parts.items():
            if table == "builder":
                continue
            raw[table][name][k] = float(geo[key])
            if table == "materials" and k in ("E", "G", "nu"):
                # the file gives two of E, G, nu: keep the one not varied consistent
                t = raw[table][name]
                if "G" in t and "nu" in t:
                    t.pop("G" if k != "G" else "nu")
        settings = parse_model(raw, path)
        if path is not base.path:
            mesh = read_mesh(settings.mesh.file, length_scale=settings.mesh.length_scale,
                             tag_field=settings.mesh.tag_field, tag_names=settings.mesh.tags,
                             model_file=str(path))  # fmt: skip
        model = build_model(settings, mesh)
    if base.kept is not None:
        kept = dict(base.kept)
        if changes:
            # the builder moved the nodes: each joint type's axis is the rebuilt one
            kept["joint_types"] = {
                k: dataclasses.replace(v, axis=model.joint_types[k].axis)
                if k in model.joint_types else v
                for k, v in kept["joint_types"].items()
            }
        model = dataclasses.replace(model, **kept)
    names = tuple(j.name for j in model.joints)
    if sorted(names) != sorted(base.kept_joints or names):
        raise InputError(
            "changes the structure's joints (a builder option that keeps them: a length, "
            "a width, a scale)",
            item=", ".join(f"{k}={v:g}" for k, v in sorted(geo.items())),
        )
    e_range = None if base.e_grid is None else (float(base.e_grid[0]), float(base.e_grid[-1]))
    return prepare(model, base.mode, amplitude=base.amplitude, cycles=base.cycles,
                   clearance=clearance, eigensolver=base.eigensolver,
                   restitution=e_range, peak_max=base.peak_max)  # fmt: skip


def _states_for(base: SweepBase, eps_ref_p: np.ndarray):
    """Nested states of the base's joint modes with the contact points ``eps_ref_p``."""
    from jointnet.reduction import nested_states

    order = np.asarray(base.jm.joints)[np.argsort(-eps_ref_p, kind="stable")]
    key = tuple(order.tolist())
    ns = base._states.get(key)
    if ns is None:
        ns = nested_states(dataclasses.replace(base.jm, eps_ref=eps_ref_p),
                           eigensolver=base.eigensolver, projected=base.projected)  # fmt: skip
        base._states[key] = ns
        if len(base._states) > STATE_CACHE:
            base._states.popitem(last=False)
    else:
        base._states.move_to_end(key)
    # the frequencies depend on the order alone; the breakpoints are this sample's
    return dataclasses.replace(ns, eps_ref=eps_ref_p[np.argsort(-eps_ref_p, kind="stable")])


def apply_sample(base: SweepBase, values: Mapping[str, float]) -> ModeDecayInput:
    """The decay input of one sample: the base's stages with the sample's values applied.

    Parameters
    ----------
    base : SweepBase
    values : mapping of str to float
        ``joints.JOINT.KEY`` (a joint's name, ``KEY`` in ``mu e clearance``),
        ``analysis.delta_sl``, ``sections.NAME.KEY``, ``materials.NAME.KEY`` (SI); keys
        not given keep the base's values (``analysis.amplitude`` is read by
        :func:`sample_amplitude`).

    Returns
    -------
    ModeDecayInput
        Shares the base's force law (the same object) unless a clearance, section or
        material varied.
    """
    if base.raw is not None and any(is_geometry_key(k) for k in values):
        if base.geo is not None:
            blended = interpolated_input(base.geo, values, apply_sample)
            if blended is not None:
                return blended
        base = _geometry_base(base, values)
    inp = base.inp
    per_joint: dict[int, dict[str, float]] = {}
    index = base.index
    for key, v in values.items():
        if key.startswith("joints."):
            name, _, k = key[7:].rpartition(".")
            per_joint.setdefault(index[name], {})[k] = float(v)
    joints = list(inp.joints)
    new_clearance = False
    for j, vals in per_joint.items():
        jt = joints[j]
        ch: dict[str, Any] = {}
        if "mu" in vals:
            if jt.friction is not None:
                ch["friction"] = dataclasses.replace(jt.friction, mu=vals["mu"])
            if jt.gravity is not None:
                ch["gravity"] = dataclasses.replace(jt.gravity, mu=vals["mu"])
        if "e" in vals and jt.impact_drop is not None:
            if base.e_tables is None or j not in base.e_tables:
                raise InputError(
                    "varies the restitution of a joint whose impact drop is measured: "
                    "prepare the sweep with restitution=(lo, hi)",
                    item=f"joints.{jt.name}.e",
                )
            from jointnet.impact.law import blend_drops

            assert base.e_grid is not None  # set with e_tables
            ch["impact_drop"] = blend_drops(base.e_tables[j], base.e_grid, vals["e"])
        if "e" in vals and jt.impact is not None:
            ch["impact"] = _impact_for(jt, vals["e"])
        if "clearance" in vals and jt.eps > 0:
            c = vals["clearance"]
            # eps_ref = eps |phi(ref)| / |Delta|: linear in the joint's own clearance
            ch["eps"] = c
            ch["eps_ref"] = jt.eps_ref * (c / jt.eps)
            ch["slack_ref"] = jt.slack_ref * (c / jt.eps)  # eps |f| / k*, linear in eps too
            new_clearance = True
        if ch:
            joints[j] = dataclasses.replace(jt, **ch)
    law, alpha = inp.law, inp.slack_scale
    if new_clearance:
        if base.jm is None:
            raise InputError("clearances vary but the base was prepared without clearance=True",
                             item="base")  # fmt: skip
        pos = {n: p for p, n in enumerate(base.jm.names)}
        eps_ref_p = np.array(base.jm.eps_ref, dtype=float)
        for jt in joints:
            if jt.name in pos:
                eps_ref_p[pos[jt.name]] = jt.eps_ref
        ns = _states_for(base, eps_ref_p)
        law = law_from_states(ns, float(base.jm.m_star_contact))
        if inp.slack_scale != 1.0:  # the base's rule (decay_input): the sample's own offset
            law, alpha = offset_consistent(law, total_slack(joints))
    delta_sl = float(values.get("analysis.delta_sl", inp.delta_sl))
    coll = inp._coll
    if coll is not None and new_clearance:
        # the base's collective factors at the sample's clearance scale: exact where the
        # clearances scale together (rigid walls scale lengths), the base's sharing where
        # they vary one by one (docs/sweep.md)
        s0, s1 = total_slack(inp.joints), total_slack(joints)
        if s0 > 0 and s1 > 0:
            coll = coll.scaled(s1 / s0)
    return ModeDecayInput(law, tuple(joints), delta_sl=delta_sl, mode=inp.mode,
                          measured_period=inp.measured_period, slack_scale=alpha,
                          collective=coll)  # fmt: skip
