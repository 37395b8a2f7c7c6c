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

import difflib
import math
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._deprecated import RenamedWarning
from jointnet.errors import InputError
from jointnet.model import (
    DOF_NAMES,
    IMPACT_LAWS,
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

#: Names of a joint's relative DOFs in its own frame (e1, e2, e3; e3 = axis).
JOINT_DOF_NAMES: tuple[str, ...] = ("u1", "u2", "u3", "r1", "r2", "r3")
JOINT_KINDS: tuple[str, ...] = ("rigid", "hinge", "clearance", "constricted", "small_clearance")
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
)  # fmt: skip
_SWEEP_KEYS = ("n", "seed", "sampler", "draw", "vary")
_MESH_KEYS = ("file", "length_unit", "tag_field", "tags")
_MATERIAL_KEYS = ("E", "nu", "G", "rho")
#: Beyond these no material exists (diamond: E = 1.2e12 Pa; osmium: 22,600 kg/m^3) and the
#: FE matrices' products would leave the double range: an error, not a warning.
_MODULUS_MAX = 1e20
_DENSITY_MAX = 1e9
_SHAPE_KEYS = {
    "tube": ("outer_diameter", "wall", "inner_diameter"),
    "circle": ("diameter",),
    "rectangle": ("width", "height"),
    "general": ("A", "Iy", "Iz", "J"),
}
_SECTION_COMMON = ("material", "shape", "orientation", "shear_area_y", "shear_area_z")
_SUPPORT_KEYS = ("nodes", "fix", "joint_nodes")
#: What a support does with joint nodes among its nodes (docs/model-file.md).
JOINT_NODE_RULES = ("auto", "error", "exclude", "ground")
_MASS_KEYS = ("nodes", "mass", "inertia")
_JOINT_PARAMS = ("mu", "b", "h", "l", "E", "n", "e", "d", "k_alpha", "k_beta")
_JOINT_KEYS = (
    "type",
    "axis",
    "split",
    "free_dofs",
    "clearance",
    "theta0",
    "clearance_dofs",
    "hole_diameter",
    "pin_diameter",
    "k0",
    "contact_stiffness",
    *_JOINT_PARAMS,
)
_REQUIRED_PARAMS = {
    "rigid": (),
    "hinge": (),
    "clearance": (),
    "constricted": ("mu", "b", "h", "l", "E", "n"),
    "small_clearance": ("mu", "b", "h", "l", "E"),
}
_DEFAULT_FREE = {
    "rigid": (),
    "hinge": ("r3",),
    "clearance": ("r3",),
    "constricted": (),
    "small_clearance": (),
}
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
    vary : tuple of (str, str)
        ``(path, distribution)`` pairs, in file order.
    """

    n: int | None = None
    seed: int | None = None
    sampler: str | None = None
    draw: str | None = None
    vary: tuple[tuple[str, str], ...] = ()


class _Ctx:
    """Error helper bound to one model file."""

    def __init__(self, path: Path):
        self.file = str(path)

    def error(self, item: str, message: str) -> InputError:
        return InputError(message, file=self.file, item=item)

    def check_keys(self, table: Mapping[str, Any], allowed: tuple[str, ...], item: str) -> None:
        for key in table:
            if key not in allowed:
                close = difflib.get_close_matches(key, allowed, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                where = f"{item}.{key}" if item else key
                raise self.error(where, f"unknown key{hint} (allowed: {', '.join(allowed)})")

    def table(self, value: Any, item: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.error(item, f"must be a table, got {_typename(value)}")
        return value

    def _lookup(
        self, table: Mapping[str, Any], key: str, item: str, default: Any
    ) -> tuple[str, bool, Any]:
        """``(where, found, value)``: ``table[key]``, else ``default`` (``...``: required)."""
        where = f"{item}.{key}" if item else key
        if key not in table:
            if default is ...:
                raise self.error(where, "missing (required)")
            return where, False, default
        return where, True, table[key]

    def number(
        self,
        table: Mapping[str, Any],
        key: str,
        item: str,
        *,
        default: Any = ...,
        min_value: float | None = None,
        min_inclusive: bool = True,
        max_value: float | None = None,
        max_inclusive: bool = True,
        scale: float = 1.0,
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(where, f"must be a number, got {_typename(value)} {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(where, f"must be finite, got {value}")
        if min_value is not None:
            if value < min_value or (not min_inclusive and value == min_value):
                rel = ">=" if min_inclusive else ">"
                raise self.error(where, f"must be {rel} {min_value:g}, got {value:g}")
        if max_value is not None:
            if value > max_value or (not max_inclusive and value == max_value):
                rel = "<=" if max_inclusive else "<"
                raise self.error(where, f"must be {rel} {max_value:g}, got {value:g}")
        return value * scale

    def integer(
        self, table: Mapping[str, Any], key: str, item: str, *, default: Any = ..., min_value=None
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(where, f"must be an integer, got {_typename(value)} {value!r}")
        if min_value is not None and value < min_value:
            raise self.error(where, f"must be >= {min_value}, got {value}")
        return value

    def boolean(self, table: Mapping[str, Any], key: str, item: str, default: bool) -> bool:
        if key not in table:
            return default
        value = table[key]
        if not isinstance(value, bool):
            raise self.error(f"{item}.{key}", f"must be true or false, got {value!r}")
        return value

    def string(
        self, table: Mapping[str, Any], key: str, item: str, *, default: Any = ..., choices=None
    ) -> Any:
        where, found, value = self._lookup(table, key, item, default)
        if not found:
            return value
        if not isinstance(value, str):
            raise self.error(where, f"must be a string, got {_typename(value)} {value!r}")
        if choices is not None and value not in choices:
            close = difflib.get_close_matches(value, choices, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise self.error(where, f"{value!r} is not one of {', '.join(choices)}{hint}")
        return value

    def vector3(self, table: Mapping[str, Any], key: str, item: str, *, unit: bool) -> Any:
        where = f"{item}.{key}" if item else key
        if key not in table:
            return None
        value = table[key]
        if (
            not isinstance(value, list)
            or len(value) != 3
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
        ):
            raise self.error(where, f"must be a list of 3 numbers, got {value!r}")
        vec = np.array(value, dtype=float)
        if not np.all(np.isfinite(vec)):
            raise self.error(where, f"must be finite, got {value!r}")
        if unit:
            norm = float(np.linalg.norm(vec))
            if norm == 0.0:
                raise self.error(where, "must not be the zero vector")
            vec = vec / norm
        return frozen_array(vec)

    def dof_list(self, value: Any, names: tuple[str, ...], where: str) -> tuple[str, ...]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(where, f"must be a list of DOF names ({' '.join(names)})")
        for v in value:
            if v not in names:
                close = difflib.get_close_matches(v, names, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise self.error(where, f"{v!r} is not a DOF name ({' '.join(names)}){hint}")
        if len(set(value)) != len(value):
            raise self.error(where, f"repeated DOF name in {value!r}")
        return tuple(value)

    def nodes(self, table: Mapping[str, Any], item: str) -> NodeSpec:
        where = f"{item}.nodes"
        if "nodes" not in table:
            raise self.error(where, "missing (required): a node tag or a list of node ids")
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
        raise self.error(where, f"must be a tag name or a list of node ids, got {value!r}")


def _typename(value: Any) -> str:
    return {
        dict: "a table",
        list: "a list",
        str: "a string",
        bool: "a boolean",
        int: "an integer",
        float: "a number",
    }.get(type(value), type(value).__name__)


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
    materials = _parse_materials(ctx, ctx.table(data.get("materials", {}), "materials"))
    analysis_table = ctx.table(data.get("analysis", {}), "analysis")
    shear = ctx.boolean(
        analysis_table, "shear_deformation", "analysis", _ANALYSIS_DEFAULT.shear_deformation
    )
    sections = _parse_sections(
        ctx, ctx.table(data.get("sections", {}), "sections"), materials, scale, shear
    )
    supports = _parse_supports(ctx, ctx.table(data.get("supports", {}), "supports"))
    masses = _parse_masses(ctx, ctx.table(data.get("masses", {}), "masses"))
    joint_types, split = _parse_joints(ctx, ctx.table(data.get("joints", {}), "joints"), scale)
    analysis = _parse_analysis(ctx, analysis_table, path, scale)
    sweep = _parse_sweep(ctx, ctx.table(data["sweep"], "sweep")) if "sweep" in data else None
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
    vary = ctx.table(t.get("vary", {}), "sweep.vary")
    pairs = []
    for key, val in vary.items():
        if isinstance(val, list):
            val = "[" + ", ".join(repr(v) for v in val) + "]"
        if not isinstance(val, str):
            raise ctx.error(f"sweep.vary.{key}", f"must be a distribution string or a list, "
                            f"got {_typename(val)}")  # fmt: skip
        pairs.append((str(key), val))
    return SweepSpec(n=n, seed=seed, sampler=sampler, draw=draw, vary=tuple(pairs))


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


def _parse_materials(ctx: _Ctx, t: dict[str, Any]) -> dict[str, Material]:
    out: dict[str, Material] = {}
    for name, raw in t.items():
        item = f"materials.{name}"
        m = ctx.table(raw, item)
        ctx.check_keys(m, _MATERIAL_KEYS, item)
        E = ctx.number(m, "E", item, min_value=0.0, min_inclusive=False)
        rho = ctx.number(m, "rho", item, min_value=0.0)
        if ("nu" in m) == ("G" in m):
            raise ctx.error(item, "give exactly one of nu (Poisson's ratio) and G (shear modulus)")
        if "nu" in m:
            nu = ctx.number(
                m, "nu", item, min_value=-1.0, min_inclusive=False,
                max_value=0.5, max_inclusive=False,
            )  # fmt: skip
            G = E / (2.0 * (1.0 + nu))
        else:
            G = ctx.number(m, "G", item, min_value=0.0, min_inclusive=False)
        for key, val, limit in (("E", E, _MODULUS_MAX), ("G", G, _MODULUS_MAX),
                                ("rho", rho, _DENSITY_MAX)):  # fmt: skip
            if val > limit:
                unit = "kg/m^3" if key == "rho" else "Pa"
                raise ctx.error(
                    f"{item}.{key}",
                    f"{val:g} {unit} is no material's value (over {limit:g} {unit}): the "
                    "FE matrices would overflow; give it in SI units",
                )
        out[name] = Material(name=name, E=E, G=G, rho=rho)
    return out


def _poisson(mat: Material) -> float:
    return mat.E / (2.0 * mat.G) - 1.0


def _parse_sections(
    ctx: _Ctx, t: dict[str, Any], materials: dict[str, Material], scale: float, shear: bool
) -> dict[str, Section]:
    out: dict[str, Section] = {}
    for name, raw in t.items():
        item = f"sections.{name}"
        s = ctx.table(raw, item)
        shape = ctx.string(s, "shape", item, choices=tuple(_SHAPE_KEYS))
        ctx.check_keys(s, (*_SECTION_COMMON, *_SHAPE_KEYS[shape]), item)
        mat_name = ctx.string(s, "material", item)
        if mat_name not in materials:
            close = difflib.get_close_matches(mat_name, list(materials), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            known = ", ".join(materials) or "none defined"
            raise ctx.error(
                f"{item}.material", f"unknown material {mat_name!r}{hint} (known: {known})"
            )
        nu = _poisson(materials[mat_name])
        A, Iy, Iz, J, kappa = _section_properties(ctx, s, shape, item, scale, nu)
        sy = ctx.number(
            s, "shear_area_y", item, default=None, min_value=0.0, min_inclusive=False,
            scale=scale**2,
        )  # fmt: skip
        sz = ctx.number(
            s, "shear_area_z", item, default=None, min_value=0.0, min_inclusive=False,
            scale=scale**2,
        )  # fmt: skip
        if shear:
            # Timoshenko needs shear areas: Cowper's coefficients for the standard shapes.
            if sy is None:
                sy = None if kappa is None else kappa * A
            if sz is None:
                sz = None if kappa is None else kappa * A
            if sy is None or sz is None:
                raise ctx.error(
                    item,
                    "analysis.shear_deformation = true needs shear_area_y and shear_area_z "
                    "for a general section",
                )
        orientation = ctx.vector3(s, "orientation", item, unit=True)
        out[name] = Section(
            name=name,
            material=mat_name,
            shape=shape,
            A=A,
            Iy=Iy,
            Iz=Iz,
            J=J,
            shear_area_y=sy,
            shear_area_z=sz,
            orientation=orientation,
        )
    return out


def _section_properties(
    ctx: _Ctx, s: dict[str, Any], shape: str, item: str, scale: float, nu: float
) -> tuple[float, float, float, float, float | None]:
    """Area, Iy, Iz, J (SI) and Cowper's shear coefficient (None for general)."""
    pos: dict[str, Any] = {"min_value": 0.0, "min_inclusive": False}
    if shape == "tube":
        D = ctx.number(s, "outer_diameter", item, scale=scale, **pos)
        if ("wall" in s) == ("inner_diameter" in s):
            raise ctx.error(item, "a tube needs exactly one of wall and inner_diameter")
        if "wall" in s:
            wall = ctx.number(s, "wall", item, scale=scale, **pos)
            if wall > D / 2.0:
                raise ctx.error(f"{item}.wall", "is larger than half the outer diameter")
            d = D - 2.0 * wall
        else:
            d = ctx.number(s, "inner_diameter", item, scale=scale, min_value=0.0)
            if d >= D:
                raise ctx.error(f"{item}.inner_diameter", "must be smaller than outer_diameter")
        A = math.pi / 4.0 * (D**2 - d**2)
        Iy = Iz = math.pi / 64.0 * (D**4 - d**4)
        J = 2.0 * Iy
        m2 = (d / D) ** 2
        # Cowper (1966), hollow circle.
        kappa = 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
        return A, Iy, Iz, J, kappa
    if shape == "circle":
        D = ctx.number(s, "diameter", item, scale=scale, **pos)
        A = math.pi / 4.0 * D**2
        Iy = Iz = math.pi / 64.0 * D**4
        return A, Iy, Iz, 2.0 * Iy, 6 * (1 + nu) / (7 + 6 * nu)
    if shape == "rectangle":
        w = ctx.number(s, "width", item, scale=scale, **pos)  # along local y
        h = ctx.number(s, "height", item, scale=scale, **pos)  # along local z
        A = w * h
        Iy = w * h**3 / 12.0
        Iz = h * w**3 / 12.0
        a, b = max(w, h), min(w, h)
        # Roark's torsion constant of a solid rectangle (within ~4 % for all aspect ratios).
        J = a * b**3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b**4 / (12.0 * a**4)))
        return A, Iy, Iz, J, 10 * (1 + nu) / (12 + 11 * nu)
    A = ctx.number(s, "A", item, scale=scale**2, **pos)
    Iy = ctx.number(s, "Iy", item, scale=scale**4, **pos)
    Iz = ctx.number(s, "Iz", item, scale=scale**4, **pos)
    J = ctx.number(s, "J", item, scale=scale**4, **pos)
    return A, Iy, Iz, J, None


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
        nodes = ctx.nodes(s, item)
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
        nodes = ctx.nodes(s, item)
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


def _parse_joints(
    ctx: _Ctx, t: dict[str, Any], scale: float
) -> tuple[dict[str, JointType], dict[str, str]]:
    types: dict[str, JointType] = {}
    split: dict[str, str] = {}
    for name, raw in t.items():
        item = f"joints.{name}"
        s = ctx.table(raw, item)
        ctx.check_keys(s, _JOINT_KEYS, item)
        kind = ctx.string(s, "type", item, choices=JOINT_KINDS)
        axis = ctx.vector3(s, "axis", item, unit=True)
        if axis is None:
            if kind != "rigid":
                raise ctx.error(f"{item}.axis", f"missing (required for a {kind} joint)")
            axis = frozen_array([0.0, 0.0, 1.0])
        split[name] = ctx.string(s, "split", item, default="element", choices=("element", "tag"))

        params: dict[str, Any] = {}
        for key in _REQUIRED_PARAMS[kind]:
            if key not in s:
                raise ctx.error(f"{item}.{key}", f"missing (required for a {kind} joint)")
        length_params = ("b", "h", "l", "d")
        positive = ("b", "h", "l", "E")
        for key in _JOINT_PARAMS:
            if key not in s:
                continue
            kw: dict[str, Any] = {"min_value": 0.0}
            if key in positive:
                kw["min_inclusive"] = False
            if key == "e":
                kw["max_value"] = 1.0
            if key in length_params:
                kw["scale"] = scale
            params[key] = ctx.number(s, key, item, **kw)

        free = _DEFAULT_FREE[kind]
        if "free_dofs" in s:
            free = ctx.dof_list(s["free_dofs"], JOINT_DOF_NAMES, f"{item}.free_dofs")
        clearance = np.zeros(6)
        states = ["free" if d in free else "rigid" for d in JOINT_DOF_NAMES]
        cl_keys = ("clearance", "theta0", "clearance_dofs", "hole_diameter", "pin_diameter")
        cl_dofs: tuple[str, ...] = ()
        if kind in ("clearance", "small_clearance"):
            cl_dofs, values = _parse_clearance(ctx, s, kind, item, scale)
            overlap = set(cl_dofs) & set(free)
            if overlap:
                raise ctx.error(
                    f"{item}.free_dofs",
                    f"{sorted(overlap)} cannot be both free and a clearance DOF",
                )
            for dof, value in zip(cl_dofs, values, strict=True):
                k = JOINT_DOF_NAMES.index(dof)
                states[k] = "clearance"
                clearance[k] = value
        else:
            for key in cl_keys:
                if key in s:
                    raise ctx.error(
                        f"{item}.{key}",
                        f"a {kind} joint has no clearance "
                        "(use type = 'clearance' or 'small_clearance')",
                    )
        k0 = np.zeros(6)
        if "k0" in s:
            if not cl_dofs:
                raise ctx.error(f"{item}.k0", f"a {kind} joint has no clearance DOF")
            value = s["k0"]
            if isinstance(value, list):
                if len(value) != len(cl_dofs):
                    raise ctx.error(
                        f"{item}.k0",
                        f"needs one value per clearance DOF {list(cl_dofs)}, got {len(value)}",
                    )
                vals = [ctx.number({"k0": v}, "k0", item, min_value=0.0) for v in value]
            else:
                vals = [ctx.number(s, "k0", item, min_value=0.0)] * len(cl_dofs)
            for dof, v in zip(cl_dofs, vals, strict=True):
                k0[JOINT_DOF_NAMES.index(dof)] = v
            params["k0"] = vals[0] if len(set(vals)) == 1 else tuple(vals)
        contact = ctx.number(
            s, "contact_stiffness", item, default=None, min_value=0.0, min_inclusive=False
        )
        types[name] = JointType(
            name=name,
            kind=kind,
            axis=axis,
            dof_states=tuple(states),  # type: ignore[arg-type]
            clearance=frozen_array(clearance),
            k0=frozen_array(k0),
            contact_stiffness=contact,
            params=params,
        )
    return types, split


def _parse_clearance(
    ctx: _Ctx, s: dict[str, Any], kind: str, item: str, scale: float
) -> tuple[tuple[str, ...], list[float]]:
    """Clearance DOFs and their half clearances (m or rad) of a clearance joint."""
    if kind == "small_clearance":
        if "clearance_dofs" in s or "hole_diameter" in s or "pin_diameter" in s:
            bad = next(k for k in ("clearance_dofs", "hole_diameter", "pin_diameter") if k in s)
            raise ctx.error(
                f"{item}.{bad}",
                "a small_clearance joint has a rotation clearance on r3 only "
                "(give clearance or theta0 in rad)",
            )
        if ("clearance" in s) == ("theta0" in s):
            raise ctx.error(item, "give exactly one of clearance and theta0 (rad)")
        key = "clearance" if "clearance" in s else "theta0"
        return ("r3",), [ctx.number(s, key, item, min_value=0.0, min_inclusive=False)]

    if "theta0" in s:
        raise ctx.error(
            f"{item}.theta0", "theta0 is for small_clearance; use clearance with clearance_dofs"
        )
    by_diameters = "hole_diameter" in s or "pin_diameter" in s
    if by_diameters == ("clearance" in s):
        raise ctx.error(
            item, "give either clearance or hole_diameter and pin_diameter (not both, not none)"
        )
    default_dofs: tuple[str, ...] = ("u1", "u2")
    dofs = default_dofs
    if "clearance_dofs" in s:
        dofs = ctx.dof_list(s["clearance_dofs"], JOINT_DOF_NAMES, f"{item}.clearance_dofs")
        if not dofs:
            raise ctx.error(f"{item}.clearance_dofs", "names no DOF")
    is_translation = [JOINT_DOF_NAMES.index(d) < 3 for d in dofs]
    if by_diameters:
        hole = ctx.number(s, "hole_diameter", item, min_value=0.0, min_inclusive=False, scale=scale)
        pin = ctx.number(s, "pin_diameter", item, min_value=0.0, min_inclusive=False, scale=scale)
        if hole <= pin:
            raise ctx.error(
                f"{item}.pin_diameter", "must be smaller than hole_diameter (no clearance)"
            )
        if not all(is_translation):
            raise ctx.error(
                f"{item}.clearance_dofs",
                "hole and pin diameters give a translation clearance: use u1 u2 u3 only",
            )
        return dofs, [(hole - pin) / 2.0] * len(dofs)
    value = s["clearance"]
    values = value if isinstance(value, list) else [value] * len(dofs)
    if len(values) != len(dofs):
        raise ctx.error(
            f"{item}.clearance",
            f"needs one value per clearance DOF {list(dofs)}, got {len(values)}",
        )
    out = []
    for v, trans in zip(values, is_translation, strict=True):
        x = ctx.number(
            {"clearance": v}, "clearance", item, min_value=0.0, min_inclusive=False,
            scale=scale if trans else 1.0,
        )  # fmt: skip
        out.append(x)
    return dofs, out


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
