r"""From a model to a mode's decay input: :func:`decay_input`, and :func:`predict_decay`.

:func:`decay_input` maps one mode's joint modes (:func:`jointnet.reduction.joint_modes`)
and the model's joint parameters to a
:class:`~jointnet.decay.inputs.ModeDecayInput` in the mode's reference coordinate: the
force law from the nested release states, then per joint its friction (Eq. 23 or 25),
gravity friction (Eq. 37) and impact (Eq. 28 mapped by
:func:`~jointnet.decay.inputs.impact_share`, or the drop per cycle measured on the
joint's own sides), and the constricted joints that have no clearance.
:func:`predict_decay` is the whole path from a model to a
:class:`~jointnet.decay.cycle_stepper.Decay`.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from jointnet.decay.cycle_stepper import Decay
from jointnet.decay.force_law import ForceLaw
from jointnet.decay.inputs import Friction, JointDecayInput, ModeDecayInput, impact_share
from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SmallClearanceFriction,
)
from jointnet.decay.slack import joint_slack, offset_consistent, total_slack
from jointnet.errors import InputError
from jointnet.model import IMPACT_LAWS

__all__ = [
    "decay_input",
    "predict_decay",
]


def _side_mass(model, nodes: np.ndarray) -> float:
    """Mass of a node set (kg): beam elements with both ends in it, and point masses."""
    from jointnet.graph import element_lengths

    inside = np.zeros(model.n_nodes, dtype=bool)
    inside[nodes] = True
    el = np.asarray(model.elements, dtype=int)
    keep = inside[el[:, 0]] & inside[el[:, 1]]
    rho_a = np.array([model.materials[s.material].rho * s.A for s in model.sections])
    beam = float(np.sum((rho_a[model.element_section] * element_lengths(model))[keep]))
    point = sum(pm.mass * int(np.count_nonzero(inside[pm.nodes])) for pm in model.masses)
    return beam + float(point)


def _contact_psi(jm, p: int) -> float:
    """``psi``: joint ``p``'s motion along its clearance direction in the contact mode.

    The direction is the unit opening ``Delta / |Delta|`` of the joint's noncontact shape
    over its clearance entries, the direction along which ``JointModes`` measures the
    side masses; the motion is that of node b (in contact, side a's rigid extension at
    node b moves the same along the clearance entries). Per unit reference amplitude.
    """
    from jointnet.reduction.joint_frame import joint_rows_compact

    S = jm.entries[p]
    rel = jm.system.clearance.rel_dof[S]
    d = np.asarray(jm.delta[p, rel], dtype=float)
    nd = float(np.linalg.norm(d))
    if not np.isfinite(nd) or nd == 0.0:
        return 0.0
    cols, _, gb = joint_rows_compact(jm.system, int(jm.joints[p]))
    u = gb[rel] @ np.asarray(jm.shape_contact, dtype=float)[cols]
    return abs(float(d @ u)) / nd


def _param(jt, key: str, joint: str) -> float:
    if key not in jt.params or jt.params[key] is None:
        raise InputError(
            f"needs '{key}' for the {jt.kind} friction law", item=f"joints.{jt.name}.{key}"
        )
    return float(jt.params[key])


def _friction_input(model, jt, joint_name: str, M0: float, P: float) -> Friction | None:
    """The friction mechanism of a joint type (per metre of reference overshoot)."""
    if jt.kind not in ("small_clearance", "constricted"):
        return None
    mu = _param(jt, "mu", joint_name)
    h = _param(jt, "h", joint_name)
    l_ = _param(jt, "l", joint_name)
    E = _param(jt, "E", joint_name)
    b = _param(jt, "b", joint_name)
    # the joint's own section: b x h rectangle unless the model gives I
    I_ = float(jt.params["I"]) if jt.params.get("I") is not None else b * h**3 / 12.0
    name = f"{joint_name}:friction"
    if jt.kind == "small_clearance":
        return SmallClearanceFriction(mu, h, E, I_, l_, M0, P, name=name)
    n = _param(jt, "n", joint_name)
    k_alpha = jt.params.get("k_alpha")
    if k_alpha is not None:
        return ConstrictedFriction(
            mu, b, h, n, E, I_, M0, P, k_alpha=float(k_alpha),
            k_beta=float(jt.params.get("k_beta") or 0.0), l_max=l_, name=name,
        )  # fmt: skip
    return ConstrictedFriction(mu, b, h, n, E, I_, M0, P, l=l_, name=name)


def _constricted_m0_p(model, jm, joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``M0`` (N m) and ``P`` (N) per unit reference amplitude of joints with no clearance.

    The contact mode's joint forces (inertia included), read as
    :func:`jointnet.reduction.joint_modes` reads them for a rotation clearance about the
    pin axis ``e3``: the bending moment about ``e3`` and the shear across it.
    """
    from jointnet.fe import joint_forces
    from jointnet.reduction.joint_frame import m0_p

    if not joints.size:
        return np.zeros(0), np.zeros(0)
    omega = 2.0 * np.pi * jm.f_contact
    forces = joint_forces(jm.system, np.asarray(jm.shape_contact), omega=omega)
    m0 = np.zeros(joints.size)
    p = np.zeros(joints.size)
    for i, j in enumerate(joints):
        m0[i], p[i] = m0_p(model, int(j), np.array([5]), forces[int(j)])
    return m0, p


# --- the stages of decay_input, one helper per loss mechanism --------------------------


def _check_reference(model, jm, mode: int | None) -> None:
    """Refuse joint modes of another mode, or without a reference DOF to step in."""
    if mode is not None and int(mode) != int(jm.mode):
        raise InputError(f"the joint modes are of mode {jm.mode}, not {mode}", item="mode")
    if jm.reference is None or jm.normalisation_contact != "reference":
        raise InputError(
            "needs a reference DOF: the decay is stepped in its coordinate",
            file=str(model.source) if model.source else None,
            item="analysis.reference",
        )


def _impact_calibration(an, calibration):
    """The constants of Eq. (28): the call's, else ``analysis.impact_calibration``, else
    the paper's."""
    from jointnet.laws.impact import PAPER_IMPACT, load_impact_calibration

    if calibration is not None:
        return calibration
    if an.impact_calibration:
        return load_impact_calibration(an.impact_calibration)
    return PAPER_IMPACT


def _force_law(jm, ns) -> ForceLaw:
    """The mode's force law in the reference coordinate from its nested release states.

    Breakpoints: the finite ``eps_ref``; segment ``s`` (ascending) has the joints with
    the ``n_all - s`` largest ``eps_ref`` floating and the slope
    ``m*_c (2 pi f_s)^2`` (N/m) of that state's frequency ``f_s`` (Hz).
    """
    from jointnet.decay.force_law import force_law

    m_c = float(jm.m_star_contact)
    eps_desc = np.asarray(ns.eps_ref, dtype=float)
    n_fin = int(np.count_nonzero(np.isfinite(eps_desc)))
    n_all = eps_desc.size
    freq = np.asarray(ns.freq_hz, dtype=float)
    k_seg = m_c * (2.0 * np.pi * freq[n_all - np.arange(n_fin + 1)]) ** 2
    bps = np.sort(eps_desc[np.isfinite(eps_desc)])
    return force_law(bps, k_seg, m_c)


def _impact_law_name(an, impact_law: str | None) -> str:
    """The impact law to use: the call's, else ``analysis.impact_law`` (checked)."""
    law_name = an.impact_law if impact_law is None else impact_law
    if law_name not in IMPACT_LAWS:
        raise InputError(
            f"must be one of {', '.join(IMPACT_LAWS)}, got {law_name!r}", item="impact_law"
        )
    return law_name


def _restitution(jt) -> float:
    """The joint type's coefficient of restitution ``e`` (-), default 0."""
    return float(jt.params.get("e") or 0.0)


def _clearance_joint(
    model, jm, p: int, j: int, g: float, cal, law_name: str, whole: _Structure
) -> tuple[JointDecayInput, bool]:
    """Joint ``p`` of the joint modes (model joint ``j``) with its friction, gravity and
    impact; True when its impact drop is to be measured (:func:`_with_measured_drops`)."""
    joint = model.joints[j]
    jt = model.joint_types[joint.type]
    eps_row = np.asarray(jm.eps[p], dtype=float)
    eps_own = float(np.nanmax(eps_row)) if np.any(np.isfinite(eps_row)) else 0.0
    fr = _friction_input(model, jt, joint.name, float(jm.M0[p]), float(jm.P[p]))
    grav = _gravity_input(model, jt, joint.name, j, eps_row, fr, g)
    imp, psi, share, measure = _impact_input(model, jm, p, j, cal, law_name, whole)
    inp = JointDecayInput(
        joint.name, eps_own, float(jm.eps_ref[p]), fr, grav, imp, impact_psi=psi,
        impact_share=share,
    )  # fmt: skip
    return inp, measure


def _gravity_input(
    model, jt, joint_name: str, j: int, eps_row: np.ndarray, fr: Friction | None, g: float
) -> GravityFriction | None:
    """Eq. (37) for a rotation clearance with ``d`` given, on a bridge with exactly one
    supported side: ``m`` the unsupported side's mass (kg), ``g = |gravity|`` (m/s^2);
    None elsewhere (the weight on the joint is not determined by the graph)."""
    rot = np.isfinite(eps_row[3:]).any()
    if not (g > 0 and rot and jt.params.get("d") is not None and fr is not None):
        return None
    from jointnet.graph import joint_sides

    sides = joint_sides(model, j)
    if not (sides.is_bridge and sides.supported_a != sides.supported_b):
        return None
    free = sides.side_b if sides.supported_a else sides.side_a
    theta0 = float(np.nanmax(eps_row[3:]))
    return GravityFriction(
        fr.mu, _side_mass(model, free), g, float(jt.params["d"]), theta0,
        name=f"{joint_name}:gravity",
    )  # fmt: skip


class _Structure:
    """The whole structure's mass (kg) and graph bridges, computed on first use (only
    joints that impact need them)."""

    def __init__(self, model) -> None:
        self._model = model

    @functools.cached_property
    def mass(self) -> float:
        from jointnet.graph import structural_mass

        return float(sum(structural_mass(self._model)))

    @functools.cached_property
    def bridges(self) -> np.ndarray:
        from jointnet.graph import joint_bridges

        return joint_bridges(self._model)


def _supported_side(jm, p: int) -> bool:
    """Joint ``p`` has a side held by a support (its side mass ``m_a`` or ``m_b`` in ``jm``
    infinite)."""
    return bool(np.isinf([jm.m_a[p], jm.m_b[p]]).any())


def _impact_input(
    model, jm, p: int, j: int, cal, law_name: str, whole: _Structure
) -> tuple[Impact | None, float | None, float, bool]:
    """Joint ``p``'s impact: ``(impact, psi, share, measure)``.

    With the measured law (``"auto"``, ``"structure"``) a clearance joint the mode
    closes (finite ``eps_ref``) is marked for measuring (``measure`` True, no Eq. 28
    data) where one of its sides is held by a support (``m_a`` or ``m_b`` infinite:
    its contact mode clamps it, ``psi = 0``, but each crossing of its clearance
    switches the state), or where both sides move (``m_a, m_b > 0``) and it moves in
    the contact mode (``psi > 0``) with a share ``s > 0`` of it
    (:func:`~jointnet.decay.inputs.impact_share`, side masses capped at the
    structure's): its gap system's exact runs hold the loss of the contact and release
    switches (docs/theory.md §4b). With ``"paper"`` the two sides must both move
    (finite masses and frequencies) and the joint gets Eq. (28) with
    ``rho = m_a / m_b``, its ``psi`` (m/m or rad/m) and ``s``. Any other joint:
    ``(None, None, 1.0, False)``, no impact loss.
    """
    none = (None, None, 1.0, False)
    m_a, m_b = float(jm.m_a[p]), float(jm.m_b[p])
    f_a, f_b = float(jm.f_a[p]), float(jm.f_b[p])
    measured = law_name in ("auto", "structure")
    if measured:
        # the joint's own gap system is simulated: a side held by a support (m = inf,
        # no side frequency) is fine, the state switch's loss is measured there too
        ok = not (math.isnan(m_a) or math.isnan(m_b)) and m_a > 0 and m_b > 0
    else:
        ok = all(np.isfinite(v) for v in (m_a, m_b, f_a, f_b)) and m_b > 0
    if not (np.isfinite(jm.eps_ref[p]) and ok):
        return none
    if measured and _supported_side(jm, p):
        # a side held by a support: the contact mode clamps the joint (psi = 0 at a root
        # hinge held on its stop), yet the mode crosses its clearance (eps_ref finite) and
        # each crossing switches the state (docs/theory.md §4b): measured
        return None, None, 1.0, True
    psi = _contact_psi(jm, p)
    if not psi > 0:
        # the joint does not move in the contact mode: its pair holds none of it
        return none
    # the law's lumped side masses, capped at the structure's (impact_share)
    m_a, m_b = min(m_a, whole.mass), min(m_b, whole.mass)
    m_c = float(jm.m_star_contact)
    share = float(impact_share(m_a, m_b, psi, m_c, bool(whole.bridges[j])))
    if not share > 0:
        return none
    if measured:
        return None, None, 1.0, True
    jt = model.joint_types[model.joints[j].type]
    imp = Impact(
        min(m_a, m_b) / max(m_a, m_b), f_a, f_b, _restitution(jt), calibration=cal,
        name=f"{model.joints[j].name}:impact",
    )  # fmt: skip
    return imp, psi, share, False


def _with_measured_drops(
    model, jm, joints: list[JointDecayInput], measured: list[int], measured_e: list[float],
    w0, cache,
) -> list[JointDecayInput]:
    """The joints with the impact drop per cycle measured on their own sides
    (:func:`jointnet.impact.law.structure_drops`) for those at ``measured`` (indices
    into ``joints``, restitutions ``measured_e``), up to the peak ``w0`` (m). A joint
    with a side held by a support keeps its table's drops but not its periods: its
    mode's period is the projected crossing speed's (:func:`_with_speed_ratio`)."""
    if not measured:
        return joints
    from jointnet.impact.law import structure_drops

    drops = structure_drops(model, jm, w0, measured, measured_e, cache=cache)
    for p in drops:
        if _supported_side(jm, p):
            # a side held by a support: the table is for the drop only; the period stays
            # the projected crossing speed's (_with_speed_ratio, docs/theory.md §1)
            drops[p] = dataclasses.replace(drops[p], period=None)
    return [
        dataclasses.replace(jt, impact_drop=drops[p]) if p in drops else jt
        for p, jt in enumerate(joints)
    ]


def _with_speed_ratio(jm, ns, joints: list[JointDecayInput]) -> list[JointDecayInput]:
    """The joints with ``speed_ratio`` set where the mode's only clearance joint has one
    side held by a support (``m_a`` or ``m_b`` infinite in ``jm``; its measured impact
    table, if any, carries no period, :func:`_with_measured_drops`): the contact mode's
    M-orthogonal projection on the floating state's mode, both 1 at the reference,

        c = psi^T M phi / psi^T M psi = sqrt(MAC m*_c / m*_f)

    (``ns.mac_contact[1]``, ``ns.m_star``; docs/theory.md §1, *The crossing speed*).
    Elsewhere the joints are returned unchanged."""
    clear = [p for p, jt in enumerate(joints) if jt.eps > 0.0]
    if len(clear) != 1 or np.asarray(ns.eps_ref).size != 1:
        return joints
    p = clear[0]
    if not (np.isfinite(joints[p].eps_ref) and _supported_side(jm, p)):
        return joints
    mac, m_c, m_f = float(ns.mac_contact[1]), float(ns.m_star[0]), float(ns.m_star[1])
    c = float(np.sqrt(mac * m_c / m_f)) if m_f > 0 else float("nan")
    if not (np.isfinite(c) and c > 0):
        return joints
    out = list(joints)
    out[p] = dataclasses.replace(joints[p], speed_ratio=c)
    return out


def _constricted_inputs(model, jm) -> list[JointDecayInput]:
    """The constricted joints (no clearance: ``eps_ref = 0``, always in contact) with
    their friction, Eq. (23), from the contact mode's joint forces."""
    constricted = np.array(
        [
            int(j)
            for j in np.asarray(jm.not_switching, dtype=int)
            if model.joint_types[model.joints[int(j)].type].kind == "constricted"
        ],
        dtype=int,
    )
    m0, pp = _constricted_m0_p(model, jm, constricted)
    out = []
    for i, j in enumerate(constricted):
        joint = model.joints[int(j)]
        jt = model.joint_types[joint.type]
        fr = _friction_input(model, jt, joint.name, float(m0[i]), float(pp[i]))
        out.append(JointDecayInput(joint.name, 0.0, 0.0, fr))
    return out


def decay_input(
    model, jm, mode: int | None = None, *, states=None, calibration=None, peak0=None,
    impact_law: str | None = None, impact_cache=None, progress=None, slack_offset: bool = False,
    collective: bool | None = None,
) -> ModeDecayInput:
    r"""Map one mode's joint modes and the model's joint parameters to a mode's input.

    The result is a :class:`~jointnet.decay.inputs.ModeDecayInput`.

    .. math::

        k_s = m^*_c\,(2\pi f_s)^2, \qquad a_j = W - \varepsilon_{ref,j}, \qquad
        M_{0,j} = \hat M_{0,j}\, a_j, \quad P_j = \hat P_j\, a_j

    Readings (documented in ``docs/decay.md``):

    - **Force law.** Breakpoints: the finite ``eps_ref`` of the clearance joints. The
      slope of each segment is ``m*_c (2 pi f_s)^2`` with ``f_s`` the frequency of the
      nested release state in which the joints whose ``eps_ref`` exceeds the segment
      float (:func:`jointnet.reduction.nested_states`) and ``m*_c`` the contact mode's
      modal mass: each state keeps its own frequency in a one-mass model. Joints that
      the mode never closes (``eps_ref = inf``) float in every state.
    - **Friction.** ``small_clearance`` joints: Eq. (25) with ``mu, h, l, E`` and
      ``I = b h^3 / 12`` (or ``I`` given) and ``M0, P`` per unit reference amplitude from
      the contact mode (``JointModes.M0, P``). ``constricted`` joints have no clearance:
      ``eps_ref = 0`` (always in contact, ``a_j = W``), Eq. (23) with ``n`` and the
      length ``l`` (or solved from Eq. 21 when ``k_alpha`` is given, capped at ``l``);
      their ``M0, P`` come from the contact mode's joint forces. Pins (``clearance``)
      carry no friction (the paper's configuration 2: ``M0 = 0``).
    - **Gravity** (``analysis.gravity``): Eq. (37) for a rotation clearance with ``d``
      given, with ``m`` the mass carried by the joint: the unsupported side's mass where
      the joint is a bridge with exactly one supported side (``jointnet.graph``), and
      ``g = |gravity|``. Elsewhere the weight on the joint is not determined by the
      graph and Eq. (37) is not applied.
    - **Impact** (``"paper"``). Every clearance joint whose two sides both move: Eq. (28) at its own
      clearance with ``rho = m_a / m_b``, ``f_a, f_b`` of the sides (``JointModes``),
      ``e`` (default 0) and ``analysis.impact_calibration`` (default the paper's
      constants), with ``psi`` the joint's motion along its clearance direction in the
      contact mode per unit reference and the share
      ``s = min(1, (m_a + m_b) psi^2 / m*)`` of the mode its sides carry (1 for a graph
      bridge: the sides are the whole structure), so ``C_ref = s C / psi``; ``m_a, m_b``
      (in ``s`` and in ``rho``) capped at the structure's mass
      (:func:`~jointnet.decay.inputs.impact_share`). With ``"paper"`` a side held by a
      support has ``m = inf``: ``rho = 0`` and no impact loss (the paper's Sec. III
      reading of configuration 1, impact negligible); with the measured law such a
      joint is measured like any other (its floating state, a mechanism, regularised:
      :mod:`jointnet.impact.sides`), which holds the loss of its state switches
      (docs/theory.md §4b). A joint with two moving sides that does not move in the
      contact mode (``psi = 0``) has no impact loss.
    - **Crossing speed.** Where the mode's only clearance joint has a side held by a
      support (its measured table, if any, gives the drop, not the period), the joint
      gets ``speed_ratio``
      ``c = sqrt(MAC m*_c / m*_f)``, the contact mode's M-orthogonal projection on the
      floating state's mode (``states``), and the stepper's period crosses the
      clearance at ``c`` times the contact speed (docs/theory.md §1).
    - **The contact branch's offset** (several clearance joints). Every clearance joint
      gets ``slack_ref``, its share ``s_j = eps_j |f_j| / k*`` of the contact branch's
      offset (:func:`jointnet.decay.slack.joint_slack`). With ``slack_offset=True``, where
      the mode has two or more joints with a finite ``eps_ref > 0``, the force law's
      breakpoints are scaled by ``alpha = sum_j s_j / S_law``
      (:func:`jointnet.decay.slack.offset_consistent`, ``ModeDecayInput.slack_scale``),
      which makes the law's frequency at large peaks exact but stretches its inner
      segments; measured on five trusses (docs/force-law.md §1.1) it is too soft at
      small peaks on the two that were not used in development, so it is off by
      default.
    - **The collective measurement** (several clearance joints with measured tables).
      The joints' drops are measured one by one with the others in contact, and joints
      that share a load path do not add their drops (docs/theory.md §4c). The mode's
      drop and period are measured with every clearance free
      (:func:`jointnet.impact.collective.mode_collective`: the structure's gap system
      stepped by Moreau-Jean from the release at ``peak0``); the joints' tables are
      scaled to its drop and the law's period to its period
      (``ModeDecayInput.collective``). By default only where the structure has at most
      ``COLLECTIVE_MAX_ENTRIES`` clearance entries (its cost grows with the cube of the
      walls in contact: about 3 s for the 6-bay mast's 144, minutes for the antenna's 240);
      elsewhere the drops add.

    Parameters
    ----------
    model : Model
    jm : JointModes
        From :func:`jointnet.reduction.joint_modes` for the mode.
    mode : int, optional
        Checked against ``jm.mode``.
    states : NestedStates, optional
        Computed from ``jm`` when not given.
    calibration : ImpactCalibration, optional
        Constants of Eq. (28); default ``analysis.impact_calibration`` or the paper's.
    peak0 : float, optional
        Initial peak of the reference (m): the measured impact tables cover it; default
        ``analysis.amplitude`` (else up to ``jointnet.impact.measure.RHO_MAX``).
    impact_law : {"auto", "structure", "paper"}, optional
        Default ``analysis.impact_law``. ``"auto"`` (the default) or ``"structure"``:
        every impacting joint's drop per cycle measured on its own sides
        (:func:`jointnet.impact.law.structure_drops`), bridges and joints in loops
        alike; ``"paper"``: Eq. (28) mapped as described above (docs/theory.md §4b).
    impact_cache : DropCache, optional
        Reused measured tables (:class:`jointnet.impact.law.DropCache`).
    progress : callable, optional
        ``progress(done, total)`` over the nested release states.
    slack_offset : bool
        Scale the force law's breakpoints to the contact branch's offset where the mode
        has several clearance joints (above; default False: the joints' own
        ``eps_ref``).
    collective : bool, optional
        The collective measurement (above): None (the default) where its rule and its
        cost guard allow, True wherever its rule allows, False never.

    Returns
    -------
    ModeDecayInput

    Raises
    ------
    InputError
        No reference DOF (the force law lives in the reference coordinate), or a joint
        parameter missing for its friction law.

    Examples
    --------
    The paper's configuration 2: the pin closes at 1 mm of the reference (its own
    clearance: the reference is the pin node), 10.2 Hz in contact, 8.2 Hz floating.

    >>> import tempfile, jointnet
    >>> from jointnet.catalogue import write_structure_files
    >>> from jointnet.reduction import joint_modes
    >>> files = write_structure_files("paper-config2", tempfile.mkdtemp(), options={"elements": 20})
    >>> model = jointnet.load(files["model"])
    >>> inp = decay_input(model, joint_modes(model, 1))
    >>> round(inp.f_contact_hz, 3), round(inp.f_floating_hz, 3), round(float(inp.eps_ref[0]), 6)
    (10.215, 8.215, 0.001)
    """
    from jointnet.reduction import nested_states

    _check_reference(model, jm, mode)
    an = model.analysis
    cal = _impact_calibration(an, calibration)
    ns = nested_states(jm, progress=progress) if states is None else states
    law = _force_law(jm, ns)
    law_name = _impact_law_name(an, impact_law)
    g = float(np.linalg.norm(an.gravity)) if an.gravity is not None else 0.0
    whole = _Structure(model)
    joints: list[JointDecayInput] = []
    measured: list[int] = []
    measured_e: list[float] = []
    for p, j in enumerate(np.asarray(jm.joints, dtype=int)):
        inp, measure = _clearance_joint(model, jm, p, int(j), g, cal, law_name, whole)
        joints.append(inp)
        if measure:
            measured.append(p)
            measured_e.append(_restitution(model.joint_types[model.joints[int(j)].type]))
    w0 = an.amplitude if peak0 is None else peak0
    joints = _with_measured_drops(model, jm, joints, measured, measured_e, w0, impact_cache)
    joints = _with_speed_ratio(jm, ns, joints)
    slack = joint_slack(jm)
    joints = [
        dataclasses.replace(jt, slack_ref=float(s)) for jt, s in zip(joints, slack, strict=True)
    ]
    law, alpha = offset_consistent(law, total_slack(joints)) if slack_offset else (law, 1.0)
    coll = None
    if law_name != "paper" and _collective_applies(joints, jm, collective):
        from jointnet.impact.collective import mode_collective

        coll = mode_collective(model, jm, float(w0))
    joints.extend(_constricted_inputs(model, jm))
    return ModeDecayInput(
        law, tuple(joints), delta_sl=float(an.delta_sl), mode=int(jm.mode), slack_scale=alpha,
        collective=coll,
    )


def _collective_applies(joints: list[JointDecayInput], jm, collective: bool | None) -> bool:
    """The collective measurement's rule (:mod:`jointnet.impact.collective`): two or more
    clearance joints (``eps > 0``) that close in the mode (finite ``eps_ref > 0``) and
    lose by a measured table; by default (``collective=None``) also at most
    ``COLLECTIVE_MAX_ENTRIES`` clearance entries in the structure (the cost guard),
    ``True`` without the guard, ``False`` never."""
    from jointnet.impact.collective import COLLECTIVE_MAX_ENTRIES

    if collective is False:
        return False
    n = sum(
        1 for jt in joints
        if jt.eps > 0 and np.isfinite(jt.eps_ref) and jt.eps_ref > 0 and jt.impact_drop is not None
    )  # fmt: skip
    if n < 2:
        return False
    return collective is True or int(jm.system.clearance.k) <= COLLECTIVE_MAX_ENTRIES


def predict_decay(
    model,
    mode: int = 1,
    amplitude: float | None = None,
    cycles: int | None = None,
    *,
    exact: bool = False,
    calibration=None,
    impact_law: str | None = None,
    impact_cache=None,
    collective: bool | None = None,
) -> Decay:
    r"""Whole-structure free decay of one mode from a model (docs/theory.md §2).

    .. math:: V(W^i) = (1 - \xi^i)\, V(W^{i-1}), \qquad W^0 = \text{amplitude}

    ``jointnet.decay.prediction.predict_mode(...).decay``: the one path that
    ``jointnet run`` also takes (:func:`jointnet.reduction.joint_modes` and
    ``nested_states`` for the mode, then :func:`decay_input` and
    :func:`~jointnet.decay.cycle_stepper.step_decay`).

    Parameters
    ----------
    model : Model
    mode : int
        1-based elastic mode.
    amplitude : float, optional
        Initial peak of the reference DOF (m); default ``analysis.amplitude``, else
        :func:`jointnet.decay.prediction.default_amplitude` (3 x the largest eps_ref).
    cycles : int, optional
        Maximum number of cycles; default ``analysis.cycles``.
    exact : bool
        Full re-solves instead of the Ritz reduction (verification).
    calibration : ImpactCalibration, optional
        Constants of Eq. (28), overriding ``analysis.impact_calibration``.
    impact_law : {"auto", "structure", "paper"}, optional
        Default ``analysis.impact_law`` (:func:`decay_input`).
    impact_cache : DropCache, optional
        Measured impact tables to reuse (:class:`jointnet.impact.law.DropCache`).
    collective : bool, optional
        The collective measurement (:func:`decay_input`): None by its rule and cost
        guard, True by its rule, False never.

    Returns
    -------
    Decay
        Stops also at ``analysis.amplitude_floor`` when given.

    Raises
    ------
    InputError
        No reference DOF, or one that does not move in the mode (the message names the
        modes where it does).
    InternalError
        The joint modes came out NaN.

    Examples
    --------
    >>> import tempfile, jointnet
    >>> from jointnet.catalogue import write_structure_files
    >>> files = write_structure_files("paper-config2", tempfile.mkdtemp(), options={"elements": 20})
    >>> d = predict_decay(jointnet.load(files["model"]), 1)
    >>> # the pin keeps impacting for several seconds (measured impact law; the chaotic
    >>> # impact sequence makes the exact time depend on rounding, docs/theory.md §4b)
    >>> d.stop_reason, bool(d.switch_t_s[0] > 5.0)
    ('peak_floor', True)
    """
    from jointnet.decay.prediction import predict_mode

    return predict_mode(
        model, mode, amplitude, cycles, exact=exact, calibration=calibration,
        impact_law=impact_law, impact_cache=impact_cache, collective=collective,
    ).decay  # fmt: skip
