"""``[joints]`` of the model file: joint types, their DOF states, clearances and laws.

A joint type's kind (rigid, hinge, clearance, constricted, small_clearance) sets which
of its relative DOFs (``u1 u2 u3 r1 r2 r3`` in the joint frame, e3 the axis) are rigid,
free or clearance, and which law parameters it needs (docs/model-file.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from jointnet.io._toml import TomlReader
from jointnet.model import JOINT_DOF_NAMES, JointType, frozen_array

__all__ = ["JOINT_KINDS", "parse_joints"]


JOINT_KINDS: tuple[str, ...] = ("rigid", "hinge", "clearance", "constricted", "small_clearance")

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


def parse_joints(
    ctx: TomlReader, t: dict[str, Any], scale: float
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
    ctx: TomlReader, s: dict[str, Any], kind: str, item: str, scale: float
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
