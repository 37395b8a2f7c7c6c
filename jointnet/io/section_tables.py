"""``[materials]`` and ``[sections]`` of the model file: materials and beam sections, SI.

Each section's area, second moments, torsion constant and (Timoshenko) shear areas from
its shape's dimensions (docs/model-file.md lists the shapes and their keys).
"""

from __future__ import annotations

import math
from typing import Any

from jointnet.errors import did_you_mean
from jointnet.io._toml import TomlReader
from jointnet.model import Material, Section

__all__ = ["parse_materials", "parse_sections"]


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


def parse_materials(ctx: TomlReader, t: dict[str, Any]) -> dict[str, Material]:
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


def parse_sections(
    ctx: TomlReader, t: dict[str, Any], materials: dict[str, Material], scale: float, shear: bool
) -> dict[str, Section]:
    out: dict[str, Section] = {}
    for name, raw in t.items():
        item = f"sections.{name}"
        s = ctx.table(raw, item)
        shape = ctx.string(s, "shape", item, choices=tuple(_SHAPE_KEYS))
        ctx.check_keys(s, (*_SECTION_COMMON, *_SHAPE_KEYS[shape]), item)
        mat_name = ctx.string(s, "material", item)
        if mat_name not in materials:
            hint = did_you_mean(mat_name, materials)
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
    ctx: TomlReader, s: dict[str, Any], shape: str, item: str, scale: float, nu: float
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
