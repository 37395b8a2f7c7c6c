"""Setup of a reference run: the reduced system, its joint forces, damping and initial state.

One helper a job, used by the penalty (:func:`jointnet.sim.penalty.simulate`) and the
exact (:func:`jointnet.sim.exact.simulate_exact`) references alike:

- :func:`_run_args`: the model (read if a path) and the checked mode, initial peak and
  cycles; :func:`_peak_floor`, the stop below a peak; :func:`_progress_bar`.
- :func:`_setup`, in stages: the Craig-Bampton model on the joint DOFs
  (:func:`_reduce`, with the constricted joints' slip DOFs released where modelled,
  :mod:`jointnet.sim.constricted`); the contact stiffness and the all-contact start mode
  (:func:`_contact_mode`); the static shapes at the centre and at release
  (:func:`_initial_shapes`, :mod:`jointnet.sim.static`); the joint force model
  (:func:`_force_model`); the structural damping
  (:func:`jointnet.sim.reduced.modal_damping`). What it returns, :class:`_Setup`, is
  frozen.

Initial condition, as the prediction's: the static shape of the nonlinear structure
under gravity plus the inertia load ``s M phi`` of the all-contact mode ``phi`` (mode
``mode``), with ``s`` such that the reference DOF is at the peak ``amplitude``; released
at rest. Joints whose clearance this load takes up start pressed into contact; the
others start where the load leaves them (at the centre, or on their gravity seat).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg

from jointnet.errors import InputError
from jointnet.model import Model, frozen_array
from jointnet.sim.constricted import CONSTRICTED_MODELS, _slip_elements, _with_slip_dofs
from jointnet.sim.joint_forces import (
    CONTACT_FREQ_TOL,
    CONTACT_HARDNESS,
    JointForces,
    contact_stiffness,
    joint_forces_model,
)
from jointnet.sim.microslip import DEFAULT_SEGMENTS, SlipElements
from jointnet.sim.reduced import ReducedModel, craig_bampton, modal_damping, structural_zeta
from jointnet.sim.static import _static, _static_slip

__all__ = ["initial_state", "DEFAULT_FLOOR"]

#: Default stop: the peak about the centre below this fraction of the initial one.
DEFAULT_FLOOR = 0.01


@dataclass(frozen=True)
class _Setup:
    """A reference run's reduced system, joint forces, damping and initial state.

    ``C`` is the damping matrix (``(nz, nz)``, N s/m in the reduced units); ``z0`` the
    released and ``z_grav`` the gravity static shape, ``w_centre`` the reference DOF in
    the latter (m); ``omega_contact`` and ``omega_max`` the start mode's and the stiffest
    mode's angular frequencies with every joint in contact (rad/s); ``zeta_sl`` the
    structural damping ratio; ``alpha`` and ``freq_error`` what
    :func:`jointnet.sim.joint_forces.contact_stiffness` returned; ``joint_entries`` and
    ``joint_names`` the clearance entries of each joint; ``friction_missing`` the
    constricted joints modelled rigid.
    """

    cb: ReducedModel
    jf: JointForces
    C: np.ndarray
    z0: np.ndarray
    z_grav: np.ndarray
    w_centre: float
    omega_contact: float
    omega_max: float
    zeta_sl: float
    alpha: float
    freq_error: float
    joint_entries: tuple[np.ndarray, ...]
    joint_names: tuple[str, ...]
    friction_missing: tuple[str, ...]


def _run_args(
    model: Model | str | Path, mode: Any, amplitude: float | None, cycles: int | None,
    t_end: float | None,
) -> tuple[Model, int, float, int]:
    """The model (read with :func:`jointnet.load` if a path), the checked mode, peak and cycles.

    Raises :class:`~jointnet.errors.InputError` naming the argument for a mode that is
    not a positive integer, no initial peak, fewer than one cycle or ``t_end <= 0`` (s).
    """
    if isinstance(model, str | Path):
        from jointnet.io import load

        model = load(model)
    if not isinstance(mode, int | np.integer) or isinstance(mode, bool) or mode < 1:
        raise InputError(f"must be a positive integer, got {mode!r}", item="mode")
    amp = _amplitude(model, amplitude)
    n_cyc = int(model.analysis.cycles if cycles is None else cycles)
    if n_cyc < 1:
        raise InputError(f"must be >= 1, got {n_cyc}", item="cycles")
    if t_end is not None and not t_end > 0:
        raise InputError(f"must be > 0, got {t_end}", item="t_end")
    return model, int(mode), amp, n_cyc


def _peak_floor(model: Model, peak_floor: float | None, amp: float, w_centre: float) -> float:
    """The stop below a peak about the centre (m): given, ``analysis.amplitude_floor``, or
    :data:`DEFAULT_FLOOR` of the initial peak about the centre."""
    floor = model.analysis.amplitude_floor if peak_floor is None else peak_floor
    if floor is None:
        floor = DEFAULT_FLOOR * abs(amp - w_centre)
    return floor


def _progress_bar(progress: bool, n_cyc: int, desc: str | None = None):
    """A tqdm bar of the cycles on stderr, or None without ``progress``."""
    if not progress:
        return None
    from tqdm import tqdm

    return tqdm(total=n_cyc, unit="cycle", desc=desc, leave=False)


def _setup(
    model: Model,
    mode: int,
    amplitude: float,
    n_modes: int | None,
    f_cut_hz: float | None,
    contact_tol: float,
    hardness: float = CONTACT_HARDNESS,
    constricted: str = "microslip",
    segments: int = DEFAULT_SEGMENTS,
) -> _Setup:
    """Reduced system, joint forces, damping and initial state of a run (module notes).

    ``amplitude`` is the reference DOF's peak at release (m or rad), ``f_cut_hz`` (Hz)
    and ``n_modes`` the fixed-interface modes kept, ``contact_tol`` and ``hardness`` as
    in :func:`jointnet.sim.joint_forces.contact_stiffness`.
    """
    cb, slip = _reduce(model, n_modes, f_cut_hz, constricted, segments)
    kc, alpha, ferr, phi, omega_c, omega_max = _contact_mode(
        model, cb, slip, mode, contact_tol, hardness
    )
    z_grav, z0 = _initial_shapes(cb, kc, slip, phi, amplitude)
    w_centre = float(cb.ref @ z_grav)
    jf = _force_model(cb, kc, slip, z_grav, z0, omega_c)
    delta_sl = float(model.analysis.delta_sl or 0.0)
    zeta_sl = structural_zeta(delta_sl)
    C = modal_damping(cb, delta_sl)
    entries, names = _joint_groups(cb)
    missing = (
        tuple(jn.name for jn in model.joints if model.joint_types[jn.type].kind == "constricted")
        if slip is None
        else ()
    )
    return _Setup(
        cb,
        jf,
        C,
        z0,
        z_grav,
        w_centre,
        omega_c,
        omega_max,
        zeta_sl,
        alpha,
        ferr,
        entries,
        names,
        missing,
    )


def _reduce(
    model: Model, n_modes: int | None, f_cut_hz: float | None, constricted: str, segments: int
) -> tuple[ReducedModel, SlipElements | None]:
    """The Craig-Bampton model (slip DOFs released for ``"microslip"``) and its slip elements."""
    if constricted not in CONSTRICTED_MODELS:
        raise InputError(
            f"must be one of {', '.join(CONSTRICTED_MODELS)}, got {constricted!r}",
            item="constricted",
        )
    fe_model = _with_slip_dofs(model) if constricted == "microslip" else model
    cb = craig_bampton(fe_model, n_modes=n_modes, f_cut_hz=f_cut_hz)
    slip = _slip_elements(cb, segments) if constricted == "microslip" else None
    if not np.any(cb.ref):
        raise InputError(
            "needs analysis.reference (the DOF whose decay is simulated)",
            file=str(model.source) if model.source else None,
            item="analysis.reference",
        )
    return cb, slip


def _contact_mode(
    model: Model, cb: ReducedModel, slip: SlipElements | None, mode: int,
    contact_tol: float, hardness: float,
) -> tuple[np.ndarray, float, float, np.ndarray, float, float]:
    """Contact stiffness (``kc``, ``alpha``, ``freq_error``) and the all-contact modes.

    ``model`` is the user's (its joints' contact stiffness, N/m or N m/rad), before any
    slip DOF was released. Returns also the start mode ``phi`` scaled to 1 at the
    reference DOF, its angular frequency and that of the stiffest mode (rad/s).
    """
    cs = cb.system.clearance
    user = np.array(
        [
            np.nan if (k_c := model.joint_types[model.joints[int(j)].type].contact_stiffness)
            is None else float(k_c)
            for j in cs.joint
        ]
    )
    if slip is not None:
        # the element's stick tangent stands for its entry in the all-contact modes
        user[slip.entries] = slip.stick_stiffness()
    if mode < 1 or mode > cb.nz:
        raise InputError(f"mode {mode} out of range 1..{cb.nz}", item="mode")
    kc, alpha, ferr = contact_stiffness(
        cb, user, tol=contact_tol, hardness=hardness, mode_index=mode - 1
    )
    Kc = np.array(cb.K)
    idx = np.arange(cb.n_r)
    Kc[idx, idx] += kc
    lam, X = scipy.linalg.eigh(Kc, np.asarray(cb.M))
    phi = X[:, mode - 1]
    ref_phi = float(cb.ref @ phi)
    if abs(ref_phi) < 1e-12 * np.abs(phi).max():
        raise InputError(f"the reference DOF does not move in mode {mode}", item="mode")
    phi = phi / ref_phi
    omega_c = float(np.sqrt(max(lam[mode - 1], 0.0)))
    omega_max = float(np.sqrt(max(lam[-1], 0.0)))
    return kc, alpha, ferr, phi, omega_c, omega_max


def _initial_shapes(
    cb: ReducedModel, kc: np.ndarray, slip: SlipElements | None, phi: np.ndarray,
    amplitude: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Static shapes under gravity and at release (reference DOF at ``amplitude``)."""
    # A provisional force model (no friction) for the static solves.
    jf0 = joint_forces_model(cb, k_contact=kc)
    g = np.asarray(cb.gravity)
    p_load = np.asarray(cb.M) @ phi
    if slip is None:
        z_grav, _ = _static(cb, jf0, g)
        z0, _ = _static(cb, jf0, g, p=p_load, target=float(amplitude))
    else:
        z_grav, _ = _static_slip(cb, jf0, slip, g)
        z0, _ = _static_slip(cb, jf0, slip, g, p=p_load, target=float(amplitude))
    return z_grav, z0


def _force_model(
    cb: ReducedModel, kc: np.ndarray, slip: SlipElements | None, z_grav: np.ndarray,
    z0: np.ndarray, omega_c: float,
) -> JointForces:
    """The joint forces of the run, with the gravity normal loads and, if any, the slip
    elements in their released state (loaded monotonically from virgin)."""
    cs = cb.system.clearance
    free = np.ones(cs.k, bool)
    if slip is not None:
        free[slip.entries] = False
    scale = max(
        float(np.max(np.abs(z0[: cb.n_r][free]), initial=0.0)), float(np.max(cs.eps, initial=0))
    )
    jf = joint_forces_model(
        cb,
        k_contact=kc,
        gravity_normal=_gravity_normal(cb, z_grav),
        v_scale=omega_c * max(scale, 1e-12),
    )
    if slip is not None:
        # the released state: every element loaded monotonically from its virgin state
        slip.commit(z0[: cb.n_r])
        slip.dissipated = 0.0
        zero = np.where(free, 1.0, 0.0)
        jf = dataclasses.replace(
            jf,
            k0=frozen_array(jf.k0 * zero),
            k_contact=frozen_array(jf.k_contact * zero),
            c_contact=frozen_array(jf.c_contact * zero),
            slip=slip,
        )
    return jf


def _joint_groups(cb: ReducedModel) -> tuple[tuple[np.ndarray, ...], tuple[str, ...]]:
    cs = cb.system.clearance
    model = cb.system.model
    joints = np.unique(cs.joint)
    entries = tuple(np.flatnonzero(cs.joint == j) for j in joints)
    return entries, tuple(model.joints[int(j)].name for j in joints)


def _gravity_normal(cb: ReducedModel, z_grav: np.ndarray) -> np.ndarray:
    from jointnet.fe import joint_forces

    system = cb.system
    g = system.model.analysis.gravity
    nj = len(system.model.joints)
    if g is None or not np.any(np.asarray(g, float)) or nj == 0:
        return np.zeros(nj)
    a = np.zeros((system.model.n_nodes, 6))
    a[:, :3] = np.asarray(g, float).reshape(3)
    load = (system.M_full @ a.reshape(-1)).reshape(-1, 6)
    f = joint_forces(system, np.asarray(cb.V) @ z_grav, load=load)
    return np.linalg.norm(f[:, :3], axis=1)


def initial_state(
    model: Model,
    mode: int = 1,
    amplitude: float | None = None,
    *,
    n_modes: int | None = None,
    contact_tol: float = CONTACT_FREQ_TOL,
    constricted: str = "microslip",
) -> tuple[ReducedModel, np.ndarray]:
    """The reduced model and the released static shape ``z0`` (:mod:`jointnet.sim.setup` notes).

    Parameters
    ----------
    model : Model
    mode : int
        1-based all-contact mode.
    amplitude : float, optional
        Peak of the reference DOF at release (m); default ``model.analysis.amplitude``.
    n_modes : int, optional
        Fixed-interface modes kept.
    contact_tol : float
        See :func:`jointnet.sim.joint_forces.contact_stiffness`.
    constricted : {"microslip", "rigid"}
        As in :func:`jointnet.sim.penalty.simulate`.

    Returns
    -------
    cb : ReducedModel
    z0 : ndarray, shape (cb.nz,)
        Reduced displacements (m, rad; modal amplitudes).

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> model = load_fe_model(Config1(gravity=0.0), elements=10)
    >>> cb, z0 = initial_state(model, amplitude=0.015, n_modes=3)
    >>> round(float(cb.ref @ z0), 9), bool(abs(z0[0]) > 0.02)  # peak; joint pressed
    (0.015, True)
    """
    amp = _amplitude(model, amplitude)
    s = _setup(model, int(mode), amp, n_modes, None, contact_tol, constricted=constricted)
    return s.cb, s.z0


def _amplitude(model: Model, amplitude: float | None) -> float:
    amp = model.analysis.amplitude if amplitude is None else amplitude
    if amp is None or not (math.isfinite(float(amp)) and float(amp) != 0.0):
        raise InputError(
            "needs an initial peak (analysis.amplitude or amplitude=)", item="amplitude"
        )
    return float(amp)


