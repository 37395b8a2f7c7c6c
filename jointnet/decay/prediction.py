r"""One path from a model to a mode's decay: :func:`predict_mode` (docs/decay.md §"One path").

``jointnet run`` is :func:`predict_mode` for each mode plus the writers of
:mod:`jointnet.report`; :func:`jointnet.decay.from_model.predict_decay` is
``predict_mode(...).decay``. Everything that both need lives here, once:

- the **start amplitude** when neither the call nor ``analysis.amplitude`` gives one:
  :func:`default_amplitude`, three times the largest finite ``eps_ref`` of the mode
  (every joint in contact at the start, so the whole mode-switch history shows);
- the **per-joint mapping** of the joint modes onto the decay's joints
  (:func:`joint_mapping`): each joint's noncontact frequency ``f0`` (Hz) and MAC with
  the contact mode, NaN for joints without a clearance;
- the **checks** that refuse what cannot be predicted: a reference DOF that does not
  move in the mode (:func:`jointnet.modes.reference_moves`), and a NaN from the joint
  modes (an :class:`~jointnet.errors.InternalError`, not an input error).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from jointnet.errors import InputError, InternalError

__all__ = [
    "AMPLITUDE_FACTOR",
    "ModePrediction",
    "default_amplitude",
    "joint_mapping",
    "predict_mode",
]

#: The default start peak is this many times the largest finite eps_ref of the mode.
AMPLITUDE_FACTOR = 3.0

#: Progress callback: ``progress(stage, done, total)``; ``stage`` is a short label.
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class ModePrediction:
    """One mode's decay with what a report needs alongside it.

    Attributes
    ----------
    decay : Decay
    inp : ModeDecayInput
    joint_modes : JointModes
    amplitude_m : float
        The start peak used (m, or rad for a rotation reference).
    f_noncontact_hz : ndarray, shape (n_joints,)
        Each joint released alone (Hz), NaN where not known (joints without clearance).
    mac : ndarray, shape (n_joints,)
        MAC of that noncontact shape with the contact shape, NaN where not known.
    amplitude_note : str
        Empty, or how the start peak was chosen when neither the call nor the model
        gave it.
    joint_kind : tuple of str
        The model's joint type kind per joint (``clearance``, ``small_clearance``, ...).
    """

    decay: Any
    inp: Any
    joint_modes: Any
    amplitude_m: float
    f_noncontact_hz: np.ndarray
    mac: np.ndarray
    amplitude_note: str = ""
    joint_kind: tuple[str, ...] = ()

    @property
    def kinds(self) -> tuple[str, ...]:
        return self.joint_kind if self.joint_kind else self.inp.kind


def default_amplitude(inp: Any) -> float:
    """The start peak when none is given: ``AMPLITUDE_FACTOR`` x the largest finite eps_ref.

    Parameters
    ----------
    inp : ModeDecayInput or JointModes
        Anything with the mode's ``eps_ref`` (m).

    Returns
    -------
    float
        m (or rad for a rotation reference).

    Raises
    ------
    InputError
        No joint of the mode has a finite, positive ``eps_ref`` (nothing to scale by).
    """
    er = np.asarray(inp.eps_ref, dtype=float)
    fin = er[np.isfinite(er) & (er > 0)]
    if not fin.size:
        raise InputError(
            "needs the initial peak of the reference DOF (no joint clearance to scale a "
            "default by)",
            item="analysis.amplitude",
        )
    return AMPLITUDE_FACTOR * float(fin.max())


def joint_mapping(jm: Any, inp: Any) -> tuple[np.ndarray, np.ndarray]:
    """Each decay joint's noncontact frequency (Hz) and MAC, NaN where the joint modes
    have none (joints that do not switch)."""
    f0 = np.full(inp.n_joints, np.nan)
    mac = np.full(inp.n_joints, np.nan)
    pos = {name: p for p, name in enumerate(jm.names)}
    for j, name in enumerate(inp.names):
        if name in pos:
            f0[j] = jm.f_noncontact[pos[name]]
            mac[j] = jm.mac[pos[name]]
    return f0, mac


def _check_finite(model: Any, jm: Any) -> None:
    er = np.asarray(jm.eps_ref, dtype=float)
    bad = np.flatnonzero(np.isnan(er))
    if bad.size:
        raise InternalError(
            f"mode {jm.mode}: the noncontact shape of joint {jm.names[int(bad[0])]} "
            f"({bad.size} joint(s)) does not move the reference DOF, so the peak at which "
            "it switches cannot be found in the reference coordinate (eps_ref is NaN); "
            "try another --mode or reference DOF"
        )
    for key in ("f_noncontact", "m_star", "k_star"):
        arr = np.asarray(getattr(jm, key), dtype=float)
        bad = np.flatnonzero(np.isnan(arr))
        if bad.size:
            raise InternalError(
                f"the joint modes of mode {jm.mode} came out NaN ({key} of joint "
                f"{jm.names[int(bad[0])]}, {bad.size} joint(s)); the model may hold "
                "unmerged duplicate nodes or a near-mechanism"
            )
    for key in ("m_star_contact", "k_star_contact"):
        v = float(getattr(jm, key))
        if not np.isfinite(v):
            raise InternalError(f"the contact mode of mode {jm.mode} has {key} = {v}")


def predict_mode(
    model: Any,
    mode: int = 1,
    amplitude: float | None = None,
    cycles: int | None = None,
    *,
    exact: bool = False,
    calibration: Any = None,
    progress: Progress | None = None,
    impact_law: str | None = None,
    impact_cache: Any = None,
    collective: bool | None = None,
) -> ModePrediction:
    r"""Whole-structure free decay of one mode, with its joint modes and mapping.

    .. math:: V(W^i) = (1 - \xi^i)\, V(W^{i-1}), \qquad W^0 = \text{amplitude}

    :func:`jointnet.modes.reference_moves` (only when the contact mode's reference DOF
    is round-off), :func:`jointnet.reduction.joint_modes`,
    :func:`jointnet.decay.from_model.decay_input`, :func:`default_amplitude`,
    :func:`jointnet.decay.cycle_stepper.step_decay`.

    Parameters
    ----------
    model : Model
    mode : int
        1-based elastic mode.
    amplitude : float, optional
        Start peak of the reference DOF (m, or rad); default ``analysis.amplitude``,
        else :func:`default_amplitude`.
    cycles : int, optional
        Maximum number of cycles; default ``analysis.cycles``.
    exact : bool
        Full re-solves instead of the Ritz reduction (verification).
    calibration : ImpactCalibration, optional
        Constants of Eq. (28), overriding ``analysis.impact_calibration``.
    impact_law : {"auto", "structure", "paper"}, optional
        Default ``analysis.impact_law`` (:func:`jointnet.decay.from_model.decay_input`).
    impact_cache : DropCache, optional
        Measured impact tables to reuse (:class:`jointnet.impact.law.DropCache`).
    collective : bool, optional
        The collective measurement (:func:`jointnet.decay.from_model.decay_input`): None
        by its rule and cost guard, True by its rule, False never.
    progress : callable, optional
        ``progress(stage, done, total)``, called as the work advances (stages
        ``"joint modes"``, ``"decay"``); the library prints nothing itself.

    Returns
    -------
    ModePrediction

    Raises
    ------
    InputError
        No reference DOF, a reference DOF that does not move in the mode (naming the
        modes where it does), bad amplitude or cycles.
    InternalError
        The joint modes came out NaN.
    """
    from jointnet.decay.cycle_stepper import step_decay
    from jointnet.decay.from_model import decay_input
    from jointnet.modes import reference_moves
    from jointnet.plausibility import check_amplitude
    from jointnet.reduction import joint_modes

    an = model.analysis
    if an.reference is None:
        reference_moves(model, mode)  # raises the no-reference error
    n_cyc = int(an.cycles if cycles is None else cycles)
    if n_cyc < 1:
        raise InputError(f"must be at least 1, got {n_cyc}", item="cycles")
    if amplitude is not None and not (np.isfinite(amplitude) and amplitude > 0):
        raise InputError(f"must be a finite number > 0, got {amplitude}", item="amplitude")
    if progress is not None:
        progress("joint modes", 0, 1)
    def stage(name: str):
        return (lambda d, n: progress(name, d, n)) if progress is not None else None

    jm = joint_modes(model, mode, exact=exact, progress=stage("joint sides"))
    if jm.normalisation_contact != "reference":
        reference_moves(model, mode)  # raises, naming the modes where the reference moves
        raise InputError(
            f"the reference DOF does not move in the contact mode of mode {mode}",
            file=str(model.source) if model.source else None,
            item="mode",
        )
    _check_finite(model, jm)
    if progress is not None:
        progress("joint modes", 1, 1)
    note = ""
    amp = an.amplitude if amplitude is None else amplitude
    if amp is None:
        amp = default_amplitude(jm)  # JointModes carries the same eps_ref
        note = (
            f"analysis.amplitude not given: {AMPLITUDE_FACTOR:g} x the largest eps_ref "
            "(all joints in contact)"
        )
    elif amplitude is not None:
        check_amplitude(model, float(amplitude), item="amplitude", unit=model.length_unit)
    inp = decay_input(
        model, jm, mode, calibration=calibration, peak0=float(amp), impact_law=impact_law,
        impact_cache=impact_cache, progress=stage("nested states"), collective=collective,
    )  # fmt: skip
    decay = step_decay(inp, float(amp), cycles=n_cyc, peak_floor=an.amplitude_floor)
    if progress is not None:
        progress("decay", 1, 1)
    f0, mac = joint_mapping(jm, inp)
    kinds = {jt.name: model.joint_types[jt.type].kind for jt in model.joints}
    return ModePrediction(
        decay, inp, jm, float(amp), f0, mac, note, tuple(kinds[n] for n in inp.names)
    )
