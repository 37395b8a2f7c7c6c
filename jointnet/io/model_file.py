"""Read and validate a jointnet model file (TOML) into plain settings.

The model file names the mesh file and gives everything the mesh does not carry:
materials, sections (per line-cell tag), supports, point masses, joint types (per tag)
and analysis settings. :func:`read_model_file` checks every key and value and returns
:class:`ModelSettings` in SI units; tags and node ids are resolved against the mesh
later, by :func:`jointnet.io.load`. The reference of every key is ``docs/model-file.md``.

Units: SI everywhere, except that ``[mesh] length_unit = "mm"`` makes the mesh
coordinates and every *length-valued* key of the file millimetres (see
:data:`LENGTH_KEYS`); moduli, stresses, densities, masses, inertias, stiffnesses and
gravity are always SI.
"""

from __future__ import annotations

import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._deprecated import RenamedWarning
from jointnet.errors import InputError
from jointnet.io._toml import TomlReader as _Ctx
from jointnet.io._toml import _typename
from jointnet.io.joint_tables import JOINT_KINDS, parse_joints
from jointnet.io.section_tables import parse_materials, parse_sections
from jointnet.model import (
    DOF_NAMES,
    IMPACT_LAWS,
    JOINT_DOF_NAMES,
    Analysis,
    JointType,
    Material,
    Section,
    frozen_array,
)

__all__ = [
    "JOINT_DOF_NAMES",
    "JOINT_KINDS",
    "LENGTH_UNITS",
    "LENGTH_KEYS",
    "MeshSettings",
    "NodeSpec",
    "SupportSpec",
    "MassSpec",
    "AnalysisSpec",
    "ModelSettings",
    "SweepSpec",
    "read_model_file",
    "parse_model",
]

#: Length unit name -> metres.
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "mm": 1e-3}

#: Keys scaled by ``length_unit`` (table, key) -> power of length.
LENGTH_KEYS: dict[tuple[str, str], int] = {
    ("sections", "outer_diameter"): 1,
    ("sections", "inner_diameter"): 1,
    ("sections", "wall"): 1,
    ("sections", "diameter"): 1,
    ("sections", "width"): 1,
    ("sections", "height"): 1,
    ("sections", "A"): 2,
    ("sections", "shear_area_y"): 2,
    ("sections", "shear_area_z"): 2,
    ("sections", "Iy"): 4,
    ("sections", "Iz"): 4,
    ("sections", "J"): 4,
    ("joints", "hole_diameter"): 1,
    ("joints", "pin_diameter"): 1,
    ("joints", "b"): 1,
    ("joints", "h"): 1,
    ("joints", "l"): 1,
    ("joints", "d"): 1,
    # joints.clearance on translation DOFs, analysis.amplitude and amplitude_floor on a
    # translation reference are lengths too (handled where the DOF is known).
}

_TOP_KEYS = (
    "title", "mesh", "materials", "sections", "supports", "masses", "joints", "analysis", "sweep",
    "builder",
)  # fmt: skip
_BUILDER_KEYS = ("structure", "options")
_SWEEP_KEYS = ("n", "seed", "sampler", "draw", "geometry", "vary")
_MESH_KEYS = ("file", "length_unit", "tag_field", "tags")
_SUPPORT_KEYS = ("nodes", "fix", "joint_nodes")
#: What a support does with joint nodes among its nodes (docs/model-file.md).
JOINT_NODE_RULES = ("auto", "error", "exclude", "ground")
_MASS_KEYS = ("nodes", "mass", "inertia")
_ANALYSIS_KEYS = (
    "modes",
    "reference",
    "decay_modes",
    "amplitude",
    "cycles",
    "amplitude_floor",
    "gravity",
    "delta_sl",
    "impact_calibration",
    "impact_law",
    "lumped_mass",
    "shear_deformation",
    "extra",  # removed: read by nothing; a file with it gets a deprecation warning
)
#: The defaults of ``[analysis]``: those of :class:`jointnet.model.Analysis`.
_ANALYSIS_DEFAULT = Analysis()


@dataclass(frozen=True)
class MeshSettings:
    """The ``[mesh]`` table.

    Attributes
    ----------
    file : Path
        Mesh file, absolute (resolved relative to the model file).
    length_unit : str
    length_scale : float
        Metres per file length unit.
    tag_field : str or None
        Name of the cell-data array holding integer tags (None: automatic).
    tags : dict of str to int
        Names of integer tags (``[mesh.tags]``), e.g. ``{"longeron": 1}``.
    """

    file: Path
    length_unit: str = "m"
    length_scale: float = 1.0
    tag_field: str | None = None
    tags: dict[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class NodeSpec:
    """Which nodes an item applies to: a tag name or explicit mesh node ids."""

    tag: str | None = None
    ids: tuple[int, ...] = ()

    def describe(self) -> str:
        return f"tag {self.tag!r}" if self.tag is not None else f"node ids {list(self.ids)}"


@dataclass(frozen=True)
class SupportSpec:
    name: str
    nodes: NodeSpec
    fixed: tuple[bool, bool, bool, bool, bool, bool]
    joint_nodes: str = "auto"


@dataclass(frozen=True)
class MassSpec:
    name: str
    nodes: NodeSpec
    mass: float
    inertia: np.ndarray


@dataclass(frozen=True)
class AnalysisSpec:
    """``[analysis]`` with the reference still as a mesh node id (or tag).

    Every field is given by the parser; the defaults of the keys a file leaves out are
    :class:`jointnet.model.Analysis`'s (the one place they are set).
    """

    modes: int
    reference_node: NodeSpec | None
    reference_dof: int | None
    decay_modes: tuple[int, ...]
    amplitude: float | None
    cycles: int
    amplitude_floor: float | None
    gravity: np.ndarray | None
    delta_sl: float
    impact_calibration: str | None
    impact_law: str
    lumped_mass: bool
    shear_deformation: bool


@dataclass(frozen=True)
class ModelSettings:
    """Everything a model file says, validated, SI, before the mesh is read.

    Attributes
    ----------
    path : Path
    title : str
    mesh : MeshSettings
    materials : dict of str to Material
    sections : dict of str to Section
    supports : tuple of SupportSpec
    masses : tuple of MassSpec
    joint_types : dict of str to JointType
    joint_split : dict of str to str
        Split rule of each joint type used on node tags (``"element"`` or ``"tag"``).
    analysis : AnalysisSpec
    """

    path: Path
    title: str
    mesh: MeshSettings
    materials: dict[str, Material]
    sections: dict[str, Section]
    supports: tuple[SupportSpec, ...]
    masses: tuple[MassSpec, ...]
    joint_types: dict[str, JointType]
    joint_split: dict[str, str]
    analysis: AnalysisSpec
    sweep: SweepSpec | None = None


@dataclass(frozen=True)
class SweepSpec:
    """``[sweep]``: a tolerance sweep's settings (``docs/sweep.md``), checked for type here;
    the variations' paths and distributions are checked by :mod:`jointnet.sweeps.spec`.

    Attributes
    ----------
    n : int or None
    seed : int or None
    sampler : str or None
    draw : str or None
        ``"per-joint"`` or ``"per-type"``.
    geometry : str or None
        ``"auto"`` or ``"direct"``: how section, material and builder samples are made
        (``jointnet.sweeps.geometry``).
    vary : tuple of (str, str)
        ``(path, distribution)`` pairs, in file order.
    """

    n: int | None = None
    seed: int | None = None
    sampler: str | None = None
    draw: str | None = None
    vary: tuple[tuple[str, str], ...] = ()
    geometry: str | None = None


def read_model_file(path: str | Path) -> ModelSettings:
    """Read and validate a model file.

    Parameters
    ----------
    path : str or Path
        The TOML model file.

    Returns
    -------
    ModelSettings
        Validated settings in SI units; the mesh is not read yet.

    Raises
    ------
    InputError
        For a missing file, a TOML syntax error (with its line) or any bad key or value;
        the message names the file and the key path.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("model file not found", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read model file: {exc}", file=str(path)) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"TOML syntax error: {exc}", file=str(path)) from None
    except RecursionError:
        raise InputError("TOML nested too deeply to read", file=str(path)) from None
    try:
        return parse_model(data, path)
    except RecursionError:
        raise InputError("TOML nested too deeply to read", file=str(path)) from None


def parse_model(data: dict[str, Any], path: str | Path) -> ModelSettings:
    """Validate the parsed TOML ``data`` of the model file at ``path``.

    ``path`` is used for messages and to resolve relative file names.
    """
    path = Path(path)
    ctx = _Ctx(path)
    ctx.check_keys(data, _TOP_KEYS, "")
    title = ctx.string(data, "title", "", default="") if "title" in data else ""

    mesh = _parse_mesh(ctx, ctx.table(data.get("mesh", {}), "mesh"), path)
    scale = mesh.length_scale
    materials = parse_materials(ctx, ctx.table(data.get("materials", {}), "materials"))
    analysis_table = ctx.table(data.get("analysis", {}), "analysis")
    shear = ctx.boolean(
        analysis_table, "shear_deformation", "analysis", _ANALYSIS_DEFAULT.shear_deformation
    )
    sections = parse_sections(
        ctx, ctx.table(data.get("sections", {}), "sections"), materials, scale, shear
    )
    supports = _parse_supports(ctx, ctx.table(data.get("supports", {}), "supports"))
    masses = _parse_masses(ctx, ctx.table(data.get("masses", {}), "masses"))
    joint_types, split = parse_joints(ctx, ctx.table(data.get("joints", {}), "joints"), scale)
    analysis = _parse_analysis(ctx, analysis_table, path, scale)
    sweep = _parse_sweep(ctx, ctx.table(data["sweep"], "sweep")) if "sweep" in data else None
    if "builder" in data:
        _check_builder(ctx, ctx.table(data["builder"], "builder"))
    return ModelSettings(
        path=path,
        title=title,
        mesh=mesh,
        materials=materials,
        sections=sections,
        supports=supports,
        masses=masses,
        joint_types=joint_types,
        joint_split=split,
        analysis=analysis,
        sweep=sweep,
    )


def _check_builder(ctx: _Ctx, t: dict[str, Any]) -> None:
    """``[builder]``: the structure and options a bundled builder wrote the file with
    (read by a sweep's ``builder.OPTION``, :mod:`jointnet.sweeps.base`); checked here."""
    ctx.check_keys(t, _BUILDER_KEYS, "builder")
    if "structure" not in t:
        raise ctx.error("builder.structure", "missing (the bundled structure's name)")
    ctx.string(t, "structure", "builder", default="")
    opts = ctx.table(t.get("options", {}), "builder.options")
    for k, v in opts.items():
        if isinstance(v, dict | list):
            raise ctx.error(f"builder.options.{k}", "must be a number, a string or a boolean")


def _parse_sweep(ctx: _Ctx, t: dict[str, Any]) -> SweepSpec:
    ctx.check_keys(t, _SWEEP_KEYS, "sweep")
    n = ctx.integer(t, "n", "sweep", default=None, min_value=1) if "n" in t else None
    seed = ctx.integer(t, "seed", "sweep", default=None, min_value=0) if "seed" in t else None
    sampler = ctx.string(t, "sampler", "sweep", default=None) if "sampler" in t else None
    if sampler is not None and sampler not in ("sobol", "lhs", "random"):
        raise ctx.error("sweep.sampler", f"must be sobol, lhs or random, got {sampler!r}")
    draw = ctx.string(t, "draw", "sweep", default=None) if "draw" in t else None
    if draw is not None and draw not in ("per-joint", "per-type"):
        raise ctx.error("sweep.draw", f"must be per-joint or per-type, got {draw!r}")
    geometry = ctx.string(t, "geometry", "sweep", default=None) if "geometry" in t else None
    if geometry is not None and geometry not in ("auto", "direct"):
        raise ctx.error("sweep.geometry", f"must be auto or direct, got {geometry!r}")
    vary = ctx.table(t.get("vary", {}), "sweep.vary")
    pairs = []
    for key, val in vary.items():
        if isinstance(val, list):
            val = "[" + ", ".join(repr(v) for v in val) + "]"
        if not isinstance(val, str):
            raise ctx.error(f"sweep.vary.{key}", f"must be a distribution string or a list, "
                            f"got {_typename(val)}")  # fmt: skip
        pairs.append((str(key), val))
    return SweepSpec(n=n, seed=seed, sampler=sampler, draw=draw, vary=tuple(pairs),
                     geometry=geometry)  # fmt: skip


def _parse_mesh(ctx: _Ctx, t: dict[str, Any], path: Path) -> MeshSettings:
    ctx.check_keys(t, _MESH_KEYS, "mesh")
    name = ctx.string(t, "file", "mesh")
    unit = ctx.string(t, "length_unit", "mesh", default="m", choices=tuple(LENGTH_UNITS))
    tag_field = ctx.string(t, "tag_field", "mesh", default=None)
    tags_t = ctx.table(t.get("tags", {}), "mesh.tags")
    tags: dict[str, int] = {}
    seen: dict[int, str] = {}
    for tag_name in tags_t:
        number = ctx.integer(tags_t, tag_name, "mesh.tags")
        if number in seen:
            raise ctx.error(
                f"mesh.tags.{tag_name}", f"integer tag {number} is already named {seen[number]!r}"
            )
        seen[number] = tag_name
        tags[tag_name] = number
    file = (path.parent / name).resolve()
    return MeshSettings(
        file=file, length_unit=unit, length_scale=LENGTH_UNITS[unit], tag_field=tag_field, tags=tags
    )


def _node_spec(ctx: _Ctx, table: Mapping[str, Any], item: str) -> NodeSpec:
    """``nodes = ...`` of a support or mass: a tag name, a node id or a list of ids."""
    where = f"{item}.nodes"
    if "nodes" not in table:
        raise ctx.error(where, "missing (required): a node tag or a list of node ids")
    value = table["nodes"]
    if isinstance(value, str):
        return NodeSpec(tag=value)
    if isinstance(value, int) and not isinstance(value, bool):
        return NodeSpec(ids=(value,))
    if (
        isinstance(value, list)
        and value
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        return NodeSpec(ids=tuple(value))
    raise ctx.error(where, f"must be a tag name or a list of node ids, got {value!r}")


def _parse_fix(ctx: _Ctx, value: Any, where: str) -> tuple[bool, bool, bool, bool, bool, bool]:
    presets = {
        "all": DOF_NAMES,
        "translations": DOF_NAMES[:3],
        "rotations": DOF_NAMES[3:],
    }
    if isinstance(value, str) and value in presets:
        names = presets[value]
    else:
        if isinstance(value, str) and value not in DOF_NAMES:
            raise ctx.error(
                where, f"{value!r}: use all, translations, rotations or a list of ux uy uz rx ry rz"
            )
        names = ctx.dof_list(value, DOF_NAMES, where)
        if not names:
            raise ctx.error(where, "fixes no DOF")
    fixed = tuple(n in names for n in DOF_NAMES)
    return fixed  # type: ignore[return-value]


def _parse_supports(ctx: _Ctx, t: dict[str, Any]) -> tuple[SupportSpec, ...]:
    out = []
    for name, raw in t.items():
        item = f"supports.{name}"
        s = ctx.table(raw, item)
        ctx.check_keys(s, _SUPPORT_KEYS, item)
        nodes = _node_spec(ctx, s, item)
        fixed = _parse_fix(ctx, s.get("fix", "all"), f"{item}.fix")
        rule = s.get("joint_nodes", "auto")
        if rule not in JOINT_NODE_RULES:
            raise ctx.error(
                f"{item}.joint_nodes",
                f"must be one of {', '.join(map(repr, JOINT_NODE_RULES))}, got {rule!r}",
            )
        out.append(SupportSpec(name=name, nodes=nodes, fixed=fixed, joint_nodes=rule))
    return tuple(out)


def _parse_masses(ctx: _Ctx, t: dict[str, Any]) -> tuple[MassSpec, ...]:
    out = []
    for name, raw in t.items():
        item = f"masses.{name}"
        s = ctx.table(raw, item)
        ctx.check_keys(s, _MASS_KEYS, item)
        nodes = _node_spec(ctx, s, item)
        mass = ctx.number(s, "mass", item, min_value=0.0)
        inertia = np.zeros(3)
        if "inertia" in s:
            value = s["inertia"]
            if isinstance(value, int | float) and not isinstance(value, bool):
                inertia = np.full(3, float(ctx.number(s, "inertia", item, min_value=0.0)))
            else:
                vec = ctx.vector3(s, "inertia", item, unit=False)
                if np.any(vec < 0):
                    raise ctx.error(f"{item}.inertia", "must be >= 0")
                inertia = np.array(vec)
        if mass == 0.0 and not np.any(inertia):
            raise ctx.error(item, "mass and inertia are both zero")
        out.append(MassSpec(name=name, nodes=nodes, mass=mass, inertia=frozen_array(inertia)))
    return tuple(out)


def _parse_analysis(ctx: _Ctx, t: dict[str, Any], path: Path, scale: float) -> AnalysisSpec:
    item = "analysis"
    ctx.check_keys(t, _ANALYSIS_KEYS, item)
    dflt = _ANALYSIS_DEFAULT
    modes = ctx.integer(t, "modes", item, default=dflt.modes, min_value=1)
    ref_node: NodeSpec | None = None
    ref_dof: int | None = None
    if "reference" in t:
        r = ctx.table(t["reference"], "analysis.reference")
        ctx.check_keys(r, ("node", "direction"), "analysis.reference")
        if "node" not in r:
            raise ctx.error("analysis.reference.node", "missing (required)")
        node = r["node"]
        if isinstance(node, str):
            ref_node = NodeSpec(tag=node)
        elif isinstance(node, int) and not isinstance(node, bool):
            ref_node = NodeSpec(ids=(node,))
        else:
            raise ctx.error("analysis.reference.node", f"must be a node id or tag, got {node!r}")
        ref_dof = DOF_NAMES.index(
            ctx.string(r, "direction", "analysis.reference", choices=DOF_NAMES)
        )
    # amplitudes are lengths when the reference DOF is a translation
    amp_scale = scale if (ref_dof is None or ref_dof < 3) else 1.0
    amplitude = ctx.number(
        t, "amplitude", item, default=None, min_value=0.0, min_inclusive=False, scale=amp_scale
    )
    if amplitude is not None and ref_node is None:
        raise ctx.error("analysis.amplitude", "needs analysis.reference (the DOF it applies to)")
    floor = ctx.number(t, "amplitude_floor", item, default=None, min_value=0.0, scale=amp_scale)
    if floor is not None and amplitude is not None and floor >= amplitude:
        raise ctx.error("analysis.amplitude_floor", "must be smaller than amplitude")
    decay_modes = dflt.decay_modes
    if "decay_modes" in t:
        value = t["decay_modes"]
        if isinstance(value, int) and not isinstance(value, bool):
            value = [value]
        if (
            not isinstance(value, list)
            or not value
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        ):
            raise ctx.error("analysis.decay_modes", "must be a list of mode numbers (1-based)")
        bad = [v for v in value if not 1 <= v <= modes]
        if bad:
            raise ctx.error(
                "analysis.decay_modes", f"mode numbers {bad} outside 1..modes = 1..{modes}"
            )
        decay_modes = tuple(value)
    cycles = ctx.integer(t, "cycles", item, default=dflt.cycles, min_value=1)
    gravity = ctx.vector3(t, "gravity", item, unit=False)
    delta_sl = ctx.number(t, "delta_sl", item, default=dflt.delta_sl, min_value=0.0,
                          max_value=1.0, max_inclusive=False)  # fmt: skip
    calibration = None
    if "impact_calibration" in t:
        name = ctx.string(t, "impact_calibration", item)
        cal = (path.parent / name).resolve()
        if not cal.is_file():
            raise ctx.error("analysis.impact_calibration", f"file not found: {cal}")
        calibration = str(cal)
    if "extra" in t:
        ctx.table(t["extra"], "analysis.extra")
        warnings.warn(
            f"{path}: [analysis.extra] is ignored (nothing ever read it) and will be an "
            "error in the next release; delete the table",
            RenamedWarning,
            stacklevel=2,
        )
    return AnalysisSpec(
        modes=modes,
        reference_node=ref_node,
        reference_dof=ref_dof,
        decay_modes=decay_modes,
        amplitude=amplitude,
        cycles=cycles,
        amplitude_floor=floor,
        gravity=gravity,
        delta_sl=delta_sl,
        impact_calibration=calibration,
        impact_law=ctx.string(
            t, "impact_law", item, default=dflt.impact_law, choices=IMPACT_LAWS
        ),
        lumped_mass=ctx.boolean(t, "lumped_mass", item, dflt.lumped_mass),
        shear_deformation=ctx.boolean(t, "shear_deformation", item, dflt.shear_deformation),
    )
