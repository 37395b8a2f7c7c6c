"""Constricted joints in the reference: their bending rotation released to a micro-slip element.

A ``constricted`` joint is rigid in the FE model. The reference can model it instead
(``constricted="microslip"``, :func:`jointnet.sim.penalty.simulate`) with its bending
rotation about e3 released (:func:`_with_slip_dofs`) and carried by a micro-slip element
of Jenkins sliders along the contact length (:func:`_slip_elements`,
:mod:`jointnet.sim.microslip`); :func:`_slip_settings` reports what the elements were.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from jointnet.errors import InputError
from jointnet.model import Model
from jointnet.sim.microslip import SlipElements, microslip_joint
from jointnet.sim.reduced import ReducedModel

__all__ = ["CONSTRICTED_MODELS"]

#: Ways the reference models a ``constricted`` joint (:func:`jointnet.sim.penalty.simulate`).
CONSTRICTED_MODELS = ("microslip", "rigid")
#: Relative DOF of a constricted joint that slides: the bending rotation about the axis e3.
_SLIP_DOF = 5


def _with_slip_dofs(model: Model) -> Model:
    """The model with each constricted joint's bending rotation (about e3) released.

    The released DOF is a clearance entry with ``eps = 0`` and no stiffness of its own:
    the micro-slip element supplies its moment (:mod:`jointnet.sim.microslip`).
    """
    types = dict(model.joint_types)
    changed = False
    for name, jt in model.joint_types.items():
        if jt.kind != "constricted":
            continue
        states = list(jt.dof_states)
        states[_SLIP_DOF] = "clearance"
        types[name] = dataclasses.replace(
            jt,
            dof_states=tuple(states),  # type: ignore[arg-type]  # six, as jt.dof_states
            clearance=np.zeros(6),
            k0=np.zeros(6),
            contact_stiffness=None,
        )
        changed = True
    return dataclasses.replace(model, joint_types=types) if changed else model


def _slip_elements(cb: ReducedModel, segments: int) -> SlipElements | None:
    """The micro-slip elements of the reduced model's constricted joints (None if none)."""
    cs = cb.system.clearance
    model = cb.system.model
    entries, joints, names = [], [], []
    for c in range(cs.k):
        joint = model.joints[int(cs.joint[c])]
        jt = model.joint_types[joint.type]
        if jt.kind != "constricted" or int(cs.rel_dof[c]) != _SLIP_DOF:
            continue
        p = jt.params or {}
        item = f"joints.{jt.name}"
        for key in ("mu", "b", "h", "n", "E", "l"):
            if p.get(key) is None:
                raise InputError(
                    f"needs '{key}' for the micro-slip reference",
                    file=str(model.source) if model.source else None,
                    item=f"{item}.{key}",
                )
        el = microslip_joint(
            float(p["mu"]), float(p["b"]), float(p["h"]), float(p["n"]), float(p["E"]),
            float(p["l"]), I=None if p.get("I") is None else float(p["I"]),
            segments=segments, item=item,
        )  # fmt: skip
        entries.append(c)
        joints.append(el)
        names.append(joint.name)
    return SlipElements(entries, joints, names) if entries else None



def _slip_settings(slip: SlipElements | None) -> list[dict[str, Any]]:
    """What the micro-slip elements were, and what they dissipated (J) in the run."""
    if slip is None:
        return []
    out = []
    for name, el in zip(slip.names, slip.joints, strict=True):
        out.append(
            {"joint": name, **el.params, "K_Nm_per_rad": el.K,
             "stick_stiffness_Nm_per_rad": el.stick_stiffness()}
        )  # fmt: skip
    if out:
        out[0]["dissipated_J_all"] = slip.dissipated
    return out


