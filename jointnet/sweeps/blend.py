"""A decay input between decay inputs: the weighted mean of their physics, field by field.

A geometry sweep (:mod:`jointnet.sweeps.geometry`) prepares the structure at a few nodes
of its section and material parameters and gives a sample between them the mean of the
nodes' :class:`~jointnet.decay.structure.ModeDecayInput`, weighted by the sample's
multilinear weights. :func:`blend_inputs` forms it:

- every number that differs between the inputs (a joint's ``eps_ref``, its friction
  moments and lengths, the Eq. (28) masses and frequencies, its share of the mode) is
  the weighted mean; numbers, strings and flags equal in all inputs are kept;
- a joint's measured impact table is the weighted mean of the nodes' dimensionless
  tables in ``rho = W / eps_ref`` (:func:`jointnet.impact.law.mix_drops`), scaled by
  the blended ``eps_ref``;
- the force law's segment ``s`` (counted from the innermost: ``s`` joints in contact)
  gets the weighted mean of the nodes' ``k_s / m*`` (the segment's frequency squared)
  times the blended modal mass ``m*``, and the breakpoints are the blended joints'
  ``eps_ref``, sorted. The kinks move with the joints, so a joint whose ``eps_ref``
  changes with the parameter is interpolated to second order; where the nodes release
  the joints in different orders, segment ``s`` blends the nodes' states with ``s``
  joints in contact, whichever they are (the nodes' slopes rise with ``s``, so the
  blend's do). Where the nodes' laws are scaled to the contact branch's offset
  (``ModeDecayInput.slack_scale``), the blend's is scaled by the same rule to its
  joints' blended ``slack_ref``. Blending the backbones ``F(W)`` instead (tried) puts a
  kink at every node's breakpoint and errs to first order in the node spacing: on one
  joint whose ``eps_ref`` doubles over the range, by 18 % in the decay's outputs (t50,
  t10, the first and last frequency) with three nodes, against 2 % by segments; on the
  6-bay mast both err by 1.1 %.

Inputs that do not have the same structure (a joint with friction at one node and none
at the other, a joint that closes at one node and never at the other) raise
:class:`NotBlendable`: the caller then computes the sample itself.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from jointnet.decay.force_law import ForceLaw, force_law
from jointnet.decay.slack import offset_consistent, total_slack
from jointnet.decay.structure import JointDecayInput, ModeDecayInput
from jointnet.impact.law import mix_drops
from jointnet.impact.measure import ImpactDrop

__all__ = ["NotBlendable", "blend_inputs"]

class NotBlendable(ValueError):
    """The inputs differ in structure (module notes)."""


def blend_inputs(
    inputs: Sequence[ModeDecayInput], weights: Sequence[float] | np.ndarray
) -> ModeDecayInput:
    """The weighted mean of decay inputs of one mode (module notes).

    Parameters
    ----------
    inputs : sequence of ModeDecayInput
        The same joints in the same order, the same mode and structural decrement.
    weights : sequence of float
        One per input, >= 0, summing to 1 (to 1e-12).

    Returns
    -------
    ModeDecayInput
        The input itself when one weight carries everything.

    Raises
    ------
    NotBlendable
        The inputs differ in structure.

    Examples
    --------
    >>> from jointnet.decay.force_law import force_law
    >>> a = ModeDecayInput(force_law([1e-3], [100.0, 400.0], 1.0),
    ...                    [JointDecayInput("pin", 1e-3, 1e-3)])
    >>> b = ModeDecayInput(force_law([2e-3], [300.0, 600.0], 2.0),
    ...                    [JointDecayInput("pin", 1e-3, 2e-3)])
    >>> c = blend_inputs([a, b], [0.5, 0.5])
    >>> c.eps_ref.tolist(), c.law.modal_mass, c.law.stiffness.tolist()  # 1.5 (100 + 150)
    ([0.0015], 1.5, [187.5, 525.0])
    """
    w = np.asarray(weights, dtype=float)
    if len(inputs) != w.size or w.size == 0 or np.any(w < 0) or abs(w.sum() - 1.0) > 1e-12:
        raise ValueError("one weight >= 0 per input, summing to 1")
    keep = np.flatnonzero(w > 0)
    if keep.size == 1:
        return inputs[int(keep[0])]
    ins = [inputs[int(i)] for i in keep]
    w = w[keep] / w[keep].sum()
    first = ins[0]
    for inp in ins[1:]:
        if inp.names != first.names:
            raise NotBlendable("the inputs have different joints")
        if (inp.mode, inp.delta_sl, inp.measured_period) != (
            first.mode, first.delta_sl, first.measured_period
        ):
            raise NotBlendable("the inputs differ in mode, structural decrement or period rule")
    joints = tuple(
        _blend_joint([inp.joints[j] for inp in ins], w) for j in range(len(first.joints))
    )
    law = _blend_law([inp.law for inp in ins], [inp.eps_ref for inp in ins], joints, w)
    scaled = [inp.slack_scale != 1.0 for inp in ins]
    if any(scaled) and not all(scaled):
        raise NotBlendable("the force law is scaled to the contact branch's offset at one "
                           "node and not at another")  # fmt: skip
    alpha = 1.0
    if scaled[0]:
        # the same rule as a direct input: the blended joints' slack centres the branch
        law, alpha = offset_consistent(law, total_slack(joints))
    colls = [inp._coll for inp in ins]
    if any(c is not None for c in colls) and not all(c is not None for c in colls):
        raise NotBlendable("the collective measurement was made at one node and not at another")
    coll = None
    if colls[0] is not None:
        from jointnet.decay.inputs import _Collective

        coll = _Collective.blend(colls, w)  # type: ignore[arg-type]
    return ModeDecayInput(law, joints, delta_sl=first.delta_sl, mode=first.mode,
                          measured_period=first.measured_period, slack_scale=alpha,
                          collective=coll)  # fmt: skip


def _blend_joint(joints: list[JointDecayInput], w: np.ndarray) -> JointDecayInput:
    out = _blend(joints, w, f"joint {joints[0].name}")
    drops = [jt.impact_drop for jt in joints]
    if drops[0] is not None:
        # the tables in rho, then scaled by the blended eps_ref (the joint's contact point)
        out = dataclasses.replace(
            out, impact_drop=mix_drops(drops, w, out.eps_ref)  # type: ignore[arg-type]
        )
    return out


def _blend(objs: list[Any], w: np.ndarray, where: str) -> Any:
    """Field by field: numbers that differ are averaged, everything else must agree."""
    a = objs[0]
    if any(type(o) is not type(a) for o in objs[1:]):
        raise NotBlendable(f"{where}: {type(a).__name__} at one node, not at another")
    if a is None or isinstance(a, str | bool | np.bool_):
        if any(o != a for o in objs[1:]):
            raise NotBlendable(f"{where}: {a!r} differs between the nodes")
        return a
    if isinstance(a, ImpactDrop):
        return a  # replaced by the caller (it needs the blended eps_ref)
    if isinstance(a, int | np.integer):
        if any(o != a for o in objs[1:]):
            raise NotBlendable(f"{where}: the count {a} differs between the nodes")
        return a
    if isinstance(a, float | np.floating):
        if all(o == a for o in objs[1:]):
            return a
        x = np.array(objs, dtype=float)
        if np.all(np.isnan(x)):
            return a
        if not np.all(np.isfinite(x)):
            raise NotBlendable(f"{where}: finite at one node, not at another")
        return float(w @ x)
    if isinstance(a, np.ndarray):
        if any(o.shape != a.shape for o in objs[1:]):
            raise NotBlendable(f"{where}: arrays of different shapes")
        return np.tensordot(w, np.stack(objs).astype(float), axes=1)
    if isinstance(a, tuple | list):
        if any(len(o) != len(a) for o in objs[1:]):
            raise NotBlendable(f"{where}: sequences of different lengths")
        return type(a)(_blend([o[i] for o in objs], w, where) for i in range(len(a)))
    if dataclasses.is_dataclass(a):
        kw = {
            f.name: _blend([getattr(o, f.name) for o in objs], w, f"{where}.{f.name}")
            for f in dataclasses.fields(a)
            if f.init
        }
        return type(a)(**kw)  # type: ignore[misc]
    if any(o != a for o in objs[1:]):
        raise NotBlendable(f"{where}: {type(a).__name__} differs between the nodes")
    return a


def _blend_law(
    laws: list[ForceLaw], eps_nodes: list[np.ndarray], joints: tuple, w: np.ndarray
) -> ForceLaw:
    """The blended force law (module notes): segment by segment, counted from the
    innermost, the mean ``k_s / m*`` times the blended ``m*``; the breakpoints are the
    blended joints' ``eps_ref``, sorted (scaled afterwards where the nodes' laws are,
    :func:`jointnet.decay.slack.offset_consistent`)."""
    eps = np.array([jt.eps_ref for jt in joints], dtype=float)
    closes = np.isfinite(eps)
    for e in eps_nodes:
        if not (np.array_equal(np.isfinite(e), closes)
                and np.array_equal(e[closes] == 0, eps[closes] == 0)):  # fmt: skip
            raise NotBlendable("a joint closes at one node and never (or at once) at another")
    bps = np.sort(eps[closes])
    if any(law.stiffness.size != bps.size + 1 for law in laws):
        raise NotBlendable("the force laws' breakpoints are not the joints' eps_ref")
    m_b = float(w @ np.array([law.modal_mass for law in laws], dtype=float))
    k = m_b * (w @ np.stack([law.stiffness / law.modal_mass for law in laws]))
    return force_law(bps, k, m_b)
