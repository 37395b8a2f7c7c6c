"""Time-domain reference of a whole jointed structure: :func:`simulate`.

The FE model is reduced onto its joint DOFs (Craig-Bampton, :mod:`jointnet.sim.reduced`)
and integrated in time with the joints' gap, contact, restitution and friction forces
(:mod:`jointnet.sim.joint_forces`), gravity as a constant load and structural damping
as modal damping of the fixed-interface modes:

.. math::

    M_{cb} \\ddot z + C \\dot z + K_{cb} z = B_r F(r, \\dot r) + f_g, \\qquad
    C = \\mathrm{diag}(0, 2 \\zeta_{SL} \\Omega), \\quad
    \\zeta_{SL} = \\frac{\\delta}{\\sqrt{4\\pi^2 + \\delta^2}}, \\quad
    \\delta = -\\ln(1 - \\delta_{SL})

(``delta_SL`` is the paper's decrement ``1 - a1/a0`` of structural damping, so the
amplitude ratio per cycle is ``1 - delta_SL`` and ``xi_SL = 1 - (1 - delta_SL)^2``.)
Nothing here uses the paper's closed forms: this is what they are checked against.

Initial condition, as the prediction's: the static shape of the nonlinear structure
under gravity plus the inertia load ``s M phi`` of the all-contact mode ``phi`` (mode
``mode``), with ``s`` such that the reference DOF is at the peak ``amplitude``; released
at rest. Joints whose clearance this load takes up start pressed into contact; the
others start where the load leaves them (at the centre, or on their gravity seat).

Integration: an adaptive Dormand-Prince 5(4) (the tableau of scipy's ``RK45``, with
less overhead per step) stepped one step at a time, with its error control and a
maximum step ``1.5 / omega_max`` (``omega_max`` the stiffest mode with every joint in
contact: inside the method's stability region, and shorter than any contact, so no
step can jump over one); its cubic Hermite dense output locates every peak of the
reference displacement (root of its velocity). Memory is bounded: uniformly spaced
samples (thinned by 2 when more than ``max_samples``), the peaks, and each joint's
contact intervals.

Extraction: a cycle runs from one up-crossing of the oscillation centre (the gravity
equilibrium of the reference DOF, 0 without gravity) to the next; its peak is the
largest maximum in it (higher-mode ripples are not cycles). Per cycle: peak, time,
frequency ``1 / (t_k - t_{k-1})`` and decrement; per joint: its contact intervals and
last contact time.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from jointnet._threads import limits_blas
from jointnet.errors import InputError
from jointnet.model import Model, frozen_array
from jointnet.sim.joint_forces import (
    CONTACT_FREQ_TOL,
    CONTACT_HARDNESS,
    JointForces,
    contact_stiffness,
    joint_forces_model,
)
from jointnet.sim.microslip import DEFAULT_SEGMENTS, SlipElements, microslip_joint
from jointnet.sim.reduced import ReducedModel, craig_bampton, modal_damping, structural_zeta

__all__ = ["TimeHistory", "simulate", "initial_state", "STOP_REASONS", "DEFAULT_FLOOR"]

#: Ways the reference models a ``constricted`` joint (:func:`simulate`).
CONSTRICTED_MODELS = ("microslip", "rigid")
#: Relative DOF of a constricted joint that slides: the bending rotation about the axis e3.
_SLIP_DOF = 5
#: Values of :attr:`TimeHistory.stop_reason`.
STOP_REASONS = (
    "cycles", "t_end", "peak_floor", "no_loss", "no_crossing", "wall_time", "interrupted"
)  # fmt: skip
#: "auto" integrates implicitly only up to this many joint DOFs: every change of
#: the contact set refactorises the dense (nz, nz) Newton matrix, which on the many-joint
#: examples costs more than the explicit method's short steps (docs/simulate.md).
_IMPLICIT_MAX_JOINT_DOFS = 8
#: Default stop: the peak about the centre below this fraction of the initial one.
DEFAULT_FLOOR = 0.01
#: Cycles without any contact (and no structural damping) after which nothing changes.
_NO_LOSS_CYCLES = 3
#: Stop when no up-crossing of the centre has come for this many times the longest of
#: the last cycle's period and the contact period: the motion no longer oscillates about
#: the centre (it settled on a stop, or friction holds it off the centre).
_STALL_PERIODS = 20.0


@dataclass(frozen=True)
class TimeHistory:
    """A simulated free decay of one mode (module notes).

    Attributes
    ----------
    mode : int
        1-based all-contact mode the motion starts in.
    t : ndarray, shape (n,)
        Sample times (s), uniform (decimated for long runs).
    w : ndarray, shape (n,)
        Reference displacement at the samples (m, or rad for a rotation reference).
    peak_t, peak_w : ndarray, shape (n_cycles + 1,)
        Time (s) and value (m) of the peak ending each cycle; entry 0 is the release.
    w_centre : float
        Oscillation centre: the reference DOF in the gravity equilibrium (m).
    freq_t : ndarray, shape (n_cycles,)
        Mid time of each cycle (s).
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle, ``1 / (peak_t[k] - peak_t[k-1])`` (Hz).
    delta_exact, delta_paper : ndarray, shape (n_cycles,)
        Logarithmic decrement of each cycle, ``ln(a_{k-1}/a_k)`` and ``1 - a_k/a_{k-1}``
        with ``a = peak_w - w_centre`` (Eq. 36's two forms).
    joint_names : tuple of str, length J
        Joints with clearance DOFs, in model order.
    contact_intervals : tuple of ndarray, length J
        Per joint, ``(n_i, 2)`` start and end times (s) of its contacts (any of its
        clearance DOFs beyond its clearance).
    last_contact_t : ndarray, shape (J,)
        End of each joint's last contact (s); NaN if it never touched.
    in_contact_at_end : ndarray of bool, shape (J,)
    contact_cycle : ndarray of bool, shape (n_cycles, J)
        The joint touched during the cycle.
    f_contact_hz : float
        Frequency of the start mode of the reduced model with every joint in contact.
    settings : Mapping
        What was used: modes kept, contact stiffness, damping ratios, tolerances.
    run_time_s : float
        Wall time of the integration (s), setup excluded (``settings["setup_s"]``).
    n_steps : int
    stopped_early : bool
        Stopped by the wall-time limit or by Ctrl-C (``stop_reason`` ``"interrupted"``):
        what was computed is returned.
    stop_reason : str
        One of :data:`STOP_REASONS`.
    """

    mode: int
    t: np.ndarray
    w: np.ndarray
    peak_t: np.ndarray
    peak_w: np.ndarray
    w_centre: float
    freq_t: np.ndarray
    freq_hz: np.ndarray
    delta_exact: np.ndarray
    delta_paper: np.ndarray
    joint_names: tuple[str, ...]
    contact_intervals: tuple[np.ndarray, ...] = field(repr=False)
    last_contact_t: np.ndarray = field(repr=False)
    in_contact_at_end: np.ndarray = field(repr=False)
    contact_cycle: np.ndarray = field(repr=False)
    f_contact_hz: float = 0.0
    settings: Mapping[str, Any] = field(default_factory=dict, repr=False)
    run_time_s: float = 0.0
    n_steps: int = 0
    stopped_early: bool = False
    stop_reason: str = ""

    @property
    def n_cycles(self) -> int:
        return int(self.freq_hz.size)

    @property
    def amplitude(self) -> np.ndarray:
        """Peak about the oscillation centre, ``peak_w - w_centre`` (m), shape (n_cycles + 1,)."""
        return self.peak_w - self.w_centre


@dataclass(frozen=True)
class _Setup:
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


def _static(
    cb: ReducedModel,
    jf: JointForces,
    load: np.ndarray,
    p: np.ndarray | None = None,
    target: float | None = None,
    max_iter: int = 200,
) -> tuple[np.ndarray, float]:
    """Static shape under ``load + s p`` with ``ref @ z = target`` (``s = 0`` without p).

    Active-set (semismooth Newton) iteration on the piecewise-linear joint springs;
    friction and dashpots do no static work. A tiny spring on floating entries keeps a
    floating mechanism (k0 = 0) solvable: it moves the entry by at most
    ``1e-12`` of what the contact spring would.
    """
    K = np.asarray(cb.K)
    nr, nz = cb.n_r, cb.nz
    idx = np.arange(nr)
    active = np.zeros(nr, bool)
    sgn = np.zeros(nr)
    tiny = 1e-12 * jf.k_contact
    augmented = p is not None
    s = 0.0
    z = np.zeros(nz)
    for _ in range(max_iter):
        J = K.copy()
        J[idx, idx] += jf.k0 + np.where(active, jf.k_contact, tiny)
        rhs = np.array(load, float)
        rhs[:nr] += np.where(active, jf.k_contact * jf.eps * sgn, 0.0)
        if augmented:
            assert p is not None and target is not None  # augmented: both given
            A = np.zeros((nz + 1, nz + 1))
            A[:nz, :nz] = J
            A[:nz, nz] = -p
            A[nz, :nz] = cb.ref
            b = np.append(rhs, target)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)  # as below
                x = scipy.linalg.solve(A, b, assume_a="gen")
            z, s = x[:nz], float(x[nz])
        else:
            with warnings.catch_warnings():
                # A floating mechanism held only by the tiny springs is ill-conditioned
                # on purpose; its solution is still the one wanted (at the centre).
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                z = scipy.linalg.solve(J, rhs, assume_a="sym")
        r = z[:nr]
        new_active = np.abs(r) > jf.eps
        new_sgn = np.where(new_active, np.sign(r), 0.0)
        if np.array_equal(new_active, active) and np.array_equal(new_sgn, sgn):
            return z, s
        active, sgn = new_active, new_sgn
    # The active set cycles (many joints near their clearance): globally convergent path.
    return _static_energy(cb, jf, load, p, target)


def _minimise(cb: ReducedModel, jf: JointForces, f: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Minimiser of the convex energy of the structure and its joint springs under ``f``.

    .. math::

        \\Pi(z) = \tfrac12 z^T K z + \\sum_c \\left[\tfrac12 k_0 r_c^2
        + \tfrac12 k_c \\max(|r_c| - \varepsilon_c, 0)^2\right] - f^T z

    Newton with a backtracking line search (C^1 and convex: global convergence).
    """
    K = np.asarray(cb.K)
    nr = cb.n_r
    idx = np.arange(nr)
    tiny = 1e-12 * jf.k_contact

    def energy_grad(z):
        r = z[:nr]
        pen = np.maximum(np.abs(r) - jf.eps, 0.0)
        e = 0.5 * z @ (K @ z) + np.sum(0.5 * (jf.k0 + tiny) * r**2 + 0.5 * jf.k_contact * pen**2)
        g = K @ z - f
        g[:nr] += (jf.k0 + tiny) * r + jf.k_contact * np.sign(r) * pen
        return e - f @ z, g, pen > 0.0

    e, g, act = energy_grad(z)
    for _ in range(200):
        H = K.copy()
        H[idx, idx] += jf.k0 + tiny + np.where(act, jf.k_contact, 0.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            dz = -scipy.linalg.solve(H, g, assume_a="sym")
        step = 1.0
        while True:
            e_new, g_new, act_new = energy_grad(z + step * dz)
            if e_new <= e + 1e-4 * step * (g @ dz) or step < 1e-12:
                break
            step *= 0.5
        z = z + step * dz
        converged = (
            abs(e_new - e) <= 1e-14 * max(abs(e), 1e-300)
            or np.array_equal(act_new, act)
            and step == 1.0
        )
        e, g, act = e_new, g_new, act_new
        if converged:
            break
    return z


def _static_energy(cb, jf, load, p, target) -> tuple[np.ndarray, float]:
    """:func:`_static` by energy minimisation, with ``s`` found by a safeguarded secant."""
    z = _minimise(cb, jf, np.asarray(load, float), np.zeros(cb.nz))
    if p is None:
        return z, 0.0
    ref = np.asarray(cb.ref)

    def resid(s_, z_):
        z_ = _minimise(cb, jf, load + s_ * p, z_)
        return float(ref @ z_) - target, z_

    r0, z0 = resid(0.0, z)
    # A first guess from the all-contact linear response, then secant with bisection.
    K = np.array(cb.K)
    idx = np.arange(cb.n_r)
    K[idx, idx] += jf.k0 + jf.k_contact
    slope = float(ref @ np.linalg.solve(K, p))
    lo, hi = (0.0, r0), None
    s_ = -r0 / slope if slope else 1.0
    z_ = z0
    for _ in range(100):
        r_, z_ = resid(s_, z_)
        if abs(r_) <= 1e-10 * abs(target):
            return z_, s_
        if (r_ > 0) == (lo[1] > 0):
            lo = (s_, r_)
        else:
            hi = (s_, r_)
        if hi is None:
            s_ = lo[0] + 2.0 * (lo[0] - 0.0 if lo[0] else 1.0) * (1 if r_ < 0 else -1)
            continue
        sec = lo[0] - lo[1] * (hi[0] - lo[0]) / (hi[1] - lo[1])
        mid = 0.5 * (lo[0] + hi[0])
        s_ = sec if min(lo[0], hi[0]) < sec < max(lo[0], hi[0]) else mid
    raise InputError("the static initial shape did not converge", item="amplitude")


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


def _static_slip(cb, jf, slip: SlipElements, load, p=None, target=None):
    """:func:`_static` with micro-slip elements loaded monotonically from their virgin state.

    Newton on the elements' monotone backbone: each pass replaces an element by its
    tangent spring (in ``k0``) and the offset of its moment (in the load), and solves the
    piecewise-linear static problem; converged when the rotations change by less than
    ``1e-10`` of themselves (a piecewise-linear backbone converges in a few passes).
    """
    e = slip.entries
    virgin = [np.zeros(el.n_sliders) for el in slip.joints]
    theta = np.zeros(e.size)
    base_k0 = np.array(jf.k0, float)
    kc = np.array(jf.k_contact, float)
    kc[e] = 0.0
    z, s = np.zeros(cb.nz), 0.0
    for _ in range(60):
        tan = np.empty(e.size)
        off = np.empty(e.size)
        for i, el in enumerate(slip.joints):
            m, _, t = el.response(float(theta[i]), virgin[i])
            tan[i], off[i] = t, m - t * theta[i]
        k0 = base_k0.copy()
        k0[e] += tan
        jf_lin = dataclasses.replace(jf, k0=k0, k_contact=kc, slip=None)
        ld = np.array(load, float)
        ld[e] -= off
        z, s = _static(cb, jf_lin, ld, p=p, target=target)
        new = z[e]
        done = np.all(np.abs(new - theta) <= 1e-10 * np.maximum(np.abs(new), 1e-300))
        theta = new
        if done:
            break
    else:
        raise InputError("the static initial shape with micro-slip did not converge", item="model")
    return z, s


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
    if constricted not in CONSTRICTED_MODELS:
        raise InputError(
            f"must be one of {', '.join(CONSTRICTED_MODELS)}, got {constricted!r}",
            item="constricted",
        )
    fe_model = _with_slip_dofs(model) if constricted == "microslip" else model
    cb = craig_bampton(fe_model, n_modes=n_modes, f_cut_hz=f_cut_hz)
    cs = cb.system.clearance
    slip = _slip_elements(cb, segments) if constricted == "microslip" else None
    if not np.any(cb.ref):
        raise InputError(
            "needs analysis.reference (the DOF whose decay is simulated)",
            file=str(model.source) if model.source else None,
            item="analysis.reference",
        )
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
    w_centre = float(cb.ref @ z_grav)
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


def initial_state(
    model: Model,
    mode: int = 1,
    amplitude: float | None = None,
    *,
    n_modes: int | None = None,
    contact_tol: float = CONTACT_FREQ_TOL,
    constricted: str = "microslip",
) -> tuple[ReducedModel, np.ndarray]:
    """The reduced model and the released static shape ``z0`` (module notes).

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
        As in :func:`simulate`.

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


class _Recorder:
    """Samples, peaks, cycles and contact intervals, in bounded memory."""

    def __init__(self, n_joints: int, dt_out: float, max_samples: int, w0: float, wc: float):
        self.dt_out = dt_out
        self.max_samples = max_samples
        self.t: list[float] = [0.0]
        self.w: list[float] = [w0]
        self.next_sample = dt_out
        self.wc = wc
        self.peak_t = [0.0]
        self.peak_w = [w0]
        self.cur_max: tuple[float, float] | None = None
        self.started = False  # first up-crossing seen
        self.intervals: list[list[list[float]]] = [[] for _ in range(n_joints)]
        self.open_at = np.full(n_joints, np.nan)
        self.contact_since_cycle = False

    def sample(self, t_new: float, dense) -> None:
        if self.next_sample > t_new:
            return
        ts = np.arange(self.next_sample, t_new + 1e-15 * max(1.0, t_new), self.dt_out)
        if ts.size:
            self.t.extend(ts.tolist())
            self.w.extend(dense(ts).tolist())
            self.next_sample = ts[-1] + self.dt_out
        if len(self.t) > self.max_samples:
            self.t = self.t[::2]
            self.w = self.w[::2]
            self.dt_out *= 2.0
            self.next_sample = self.t[-1] + self.dt_out

    def maximum(self, t: float, w: float) -> None:
        if self.started and (self.cur_max is None or w > self.cur_max[1]):
            self.cur_max = (t, w)

    def up_crossing(self) -> bool:
        """A cycle boundary; returns True if a cycle was completed."""
        done = False
        if self.started and self.cur_max is not None:
            self.peak_t.append(self.cur_max[0])
            self.peak_w.append(self.cur_max[1])
            done = True
        self.started = True
        self.cur_max = None
        return done

    def contact(self, t_old: float, t_new: float, d_old, d_new, joint_entries, d_at) -> None:
        """Record contact changes in a step; ``d_at(t)`` gives every penetration at ``t``."""
        for p, ent in enumerate(joint_entries):
            do, dn = float(np.max(d_old[ent])), float(np.max(d_new[ent]))
            was, now = do > 0.0, dn > 0.0
            if was == now:
                continue
            try:
                tc = brentq(
                    lambda tt, _e=ent: float(np.max(d_at(tt)[_e])),
                    t_old,
                    t_new,
                    xtol=1e-13 * max(1.0, t_new),
                )
            except ValueError:  # no sign change of the interpolant: the linear estimate
                tc = t_old + do / (do - dn) * (t_new - t_old)
            if now:
                self.open_at[p] = tc
                self.contact_since_cycle = True
            else:
                self.intervals[p].append([float(self.open_at[p]), tc])
                self.open_at[p] = np.nan


# Dormand-Prince 5(4) tableau (Dormand & Prince 1980), as in scipy's RK45.
_DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_DP_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
)
_DP_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_DP_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])


class _DormandPrince:
    """Adaptive Dormand-Prince 5(4) with FSAL, a step bound and a cubic Hermite dense output.

    scipy's ``RK45`` does the same with about three times the Python overhead per step,
    which dominates for the small dense systems of a Craig-Bampton model.
    """

    def __init__(self, fun, t0, y0, t_bound, rtol, atol, max_step):
        self.fun = fun
        self.t = float(t0)
        self.y = np.array(y0, float)
        self.f = fun(self.t, self.y)
        self.t_bound = float(t_bound)
        self.rtol = rtol
        self.atol = np.asarray(atol, float)
        self.max_step = float(max_step)
        self.h = 0.1 * self.max_step
        self.status = "running"
        self.message = ""
        self.t_old = self.t
        self.y_old = self.y
        self.f_old = self.f
        self._k = np.empty((7, self.y.size))

    def step(self) -> None:
        t, y, f, k = self.t, self.y, self.f, self._k
        h = min(self.h, self.max_step, self.t_bound - t)
        while True:
            k[0] = f
            for i in range(1, 6):
                dy = np.dot(_DP_A[i], k[:i]) * h
                k[i] = self.fun(t + _DP_C[i] * h, y + dy)
            y_new = y + h * (_DP_B @ k[:6])
            f_new = self.fun(t + h, y_new)
            k[6] = f_new
            scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            x = h * (_DP_E @ k) / scale
            err = math.sqrt(float(x @ x) / x.size)
            if err <= 1.0:
                fac = 5.0 if err == 0.0 else min(5.0, 0.9 * err**-0.2)
                self.t_old, self.y_old, self.f_old = t, y, f
                self.t, self.y, self.f = t + h, y_new, f_new
                self.h = min(h * fac, self.max_step)
                if self.t >= self.t_bound:
                    self.status = "finished"
                return
            h *= max(0.2, 0.9 * err**-0.2)
            if h < 1e-14 * max(1.0, abs(t)):
                self.status = "failed"
                self.message = "step size underflow"
                return

    def dense_output(self):
        """Cubic Hermite interpolant of the last step: ``y(t)`` for scalar or array ``t``."""
        t0, h = self.t_old, self.t - self.t_old
        y0, y1, f0, f1 = self.y_old, self.y, self.f_old * h, self.f * h

        def call(tt):
            s = (np.asarray(tt, float) - t0) / h
            s2, s3 = s * s, s * s * s
            h00, h10 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s
            h01, h11 = -2 * s3 + 3 * s2, s3 - s2
            if np.ndim(s) == 0:
                return h00 * y0 + h10 * f0 + h01 * y1 + h11 * f1
            return np.outer(y0, h00) + np.outer(f0, h10) + np.outer(y1, h01) + np.outer(f1, h11)

        return call


class _Trapezoidal:
    """Implicit trapezoidal rule (Newmark average acceleration) with contact events.

    .. math::

        v_1 = \\tfrac{2}{h}(z_1 - z_0) - v_0, \\quad
        a_1 = \\tfrac{4}{h^2}(z_1 - z_0) - \\tfrac{4}{h} v_0 - a_0, \\quad
        M a_1 + C v_1 + K z_1 = B F(r_1, \\dot r_1) + f_g

    solved for ``z_1`` by modified Newton (the matrix of the current contact set). It is
    unconditionally stable, so stiff constraint modes of the reduced model that are
    not in contact (axial DOFs of a pin) do not limit the step; the step resolves the
    lowest modes (``steps_free`` per contact period) and, for one contact-local period
    after a joint makes contact, that contact (``steps_contact`` steps per period): the
    impact and its rebound. A step across a change of contact state is cut back to land
    on it (secant on the penetration).
    """

    def __init__(self, M, C, K, jf, g, nr, t_bound, h_free, h_contact, y0, steps_contact):
        self.M, self.C, self.K = M, C, K
        self.jf, self.g, self.nr = jf, g, nr
        self.nz = K.shape[0]
        self.t_bound = float(t_bound)
        self.h_free, self.h_contact = float(h_free), np.asarray(h_contact, float)
        self.t = 0.0
        self.y = np.array(y0, float)
        self._m_chol = scipy.linalg.cho_factor(M)
        self.a = self._accel(self.y)
        self.f = np.concatenate((self.y[self.nz :], self.a))
        self.t_old, self.y_old, self.f_old = self.t, self.y, self.f
        self.status = "running"
        self.message = ""
        self._lu: dict = {}
        self.h_min = 1e-9 * self.h_free
        self.steps_contact = float(steps_contact)
        self.onset = np.zeros(nr)

    def _accel(self, y):
        nz, nr = self.nz, self.nr
        f, _ = self.jf.force(y[:nr], y[nz : nz + nr])
        rhs = self.g - self.K @ y[:nz] - self.C @ y[nz:]
        rhs[:nr] += f
        return scipy.linalg.cho_solve(self._m_chol, rhs)

    def _matrix(self, h, active, r, v_r):
        jf, nr = self.jf, self.nr
        key = (h, active.tobytes())
        lu = None if jf.has_friction else self._lu.get(key)
        if lu is None:
            A = (4.0 / h**2) * self.M + (2.0 / h) * self.C + self.K
            idx = np.arange(nr)
            A[idx, idx] += jf.k0 + np.where(active, jf.k_contact + (2.0 / h) * jf.c_contact, 0.0)
            if jf.has_friction:
                # The regularised Coulomb law is a steep viscous law near v = 0: its
                # tangent keeps Newton converging (no caching: it changes every step).
                A[idx, idx] += (2.0 / h) * jf.friction_damping(r, v_r)
                if jf.slip is not None:
                    A[idx, idx] += jf.slip_stiffness(r)
                return scipy.linalg.lu_factor(A)
            if len(self._lu) > 64:
                self._lu.clear()
            lu = self._lu[key] = scipy.linalg.lu_factor(A)
        return lu

    def _solve(self, h):
        nz, nr, jf = self.nz, self.nr, self.jf
        z0, v0, a0 = self.y[:nz], self.y[nz:], self.a
        z = z0 + h * v0 + 0.25 * h * h * a0
        for _ in range(30):
            v = (2.0 / h) * (z - z0) - v0
            a = (4.0 / h**2) * (z - z0) - (4.0 / h) * v0 - a0
            f, contact = jf.force(z[:nr], v[:nr])
            R = self.M @ a + self.C @ v + self.K @ z - self.g
            R[:nr] -= f
            dz = scipy.linalg.lu_solve(self._matrix(h, contact, z[:nr], v[:nr]), -R)
            z = z + dz
            if np.max(np.abs(dz)) <= 1e-12 * max(np.max(np.abs(z)), 1e-300):
                v = (2.0 / h) * (z - z0) - v0
                a = (4.0 / h**2) * (z - z0) - (4.0 / h) * v0 - a0
                return z, v, a
        return None

    def step(self) -> None:
        nr, jf = self.nr, self.jf
        d0 = jf.penetration(self.y[:nr])
        in_contact = d0 > 0.0
        h = self.h_free
        # Resolve each contact for one contact-local period after its onset (the impact
        # and its rebound); sustained contact then takes the free step, which the
        # trapezoidal rule integrates stably.
        fresh = in_contact & (self.t - self.onset < self.h_contact * self.steps_contact)
        if np.any(fresh):
            h = min(h, float(np.min(self.h_contact[fresh])))
        h = min(h, self.t_bound - self.t)
        for _ in range(60):
            sol = self._solve(h)
            if sol is None:
                h *= 0.5
                if h < self.h_min:
                    self.status, self.message = "failed", "Newton did not converge"
                    return
                continue
            z, v, a = sol
            d1 = jf.penetration(z[:nr])
            changed = (d0 > 0.0) != (d1 > 0.0)
            if np.any(changed) and h > self.h_min:
                # Land on the first change of contact state (secant on the penetration),
                # just past it so that the next step starts in the new state.
                frac = d0[changed] / (d0[changed] - d1[changed])
                theta = float(np.min(frac))
                # Accept when the change falls at the very start or end of the step: the
                # other state then acts for under 1e-3 of it.
                if 1e-3 < theta < 0.999:
                    h = h * theta * (1.0 + 1e-6)
                    continue
            break
        self.t_old, self.y_old, self.f_old = self.t, self.y, self.f
        self.t = self.t + h
        self.y = np.concatenate((z, v))
        self.onset = np.where(~in_contact & (d1 > 0.0), self.t, self.onset)
        # The acceleration from equilibrium, not from the Newmark difference formula:
        # the latter amplifies round-off by 1/h^2 after a short (event) step.
        a = self._accel(self.y)
        self.a = a
        self.f = np.concatenate((v, a))
        if self.t >= self.t_bound:
            self.status = "finished"

    def dense_output(self):
        return _DormandPrince.dense_output(self)


@limits_blas
def simulate(
    model: Model | str | Path,
    mode: int = 1,
    amplitude: float | None = None,
    t_end: float | None = None,
    cycles: int | None = None,
    n_modes: int | None = None,
    wall_time: float | None = None,
    progress: bool = False,
    *,
    f_cut_hz: float | None = None,
    contact_tol: float = CONTACT_FREQ_TOL,
    contact_hardness: float = CONTACT_HARDNESS,
    rtol: float = 1e-7,
    peak_floor: float | None = None,
    samples_per_cycle: int = 32,
    max_samples: int = 200_000,
    method: str = "auto",
    steps_per_cycle: int = 400,
    steps_per_contact: int = 32,
    constricted: str = "microslip",
    microslip_segments: int = DEFAULT_SEGMENTS,
) -> TimeHistory:
    """Simulate the free decay of one mode of a jointed structure (module notes).

    .. math::

        M_{cb} \\ddot z + C \\dot z + K_{cb} z = B_r F(r, \\dot r) + f_g

    Parameters
    ----------
    model : Model or path
        A model (or a model file, read with :func:`jointnet.load`).
    mode : int
        1-based mode of the all-contact structure the motion starts in.
    amplitude : float, optional
        Peak of the reference DOF at release (m or rad); default
        ``model.analysis.amplitude``.
    t_end : float, optional
        Simulated time (s); default unlimited (the cycles or the floor stop it).
    cycles : int, optional
        Cycles to simulate; default ``model.analysis.cycles``.
    n_modes : int, optional
        Fixed-interface modes kept (default
        :data:`jointnet.sim.reduced.DEFAULT_N_MODES`).
    wall_time : float, optional
        Stop cleanly after this many seconds of integration and return what was
        computed (``stopped_early``).
    progress : bool
        Show a tqdm progress bar of the cycles on stderr.
    f_cut_hz : float, optional
        Keep the fixed-interface modes below this frequency instead.
    contact_tol : float
        Relative all-contact frequency error allowed by the finite contact stiffness.
    contact_hardness : float
        Contact stiffness at least this multiple of the Schur stiffness on the joint DOF
        (:func:`jointnet.sim.joint_forces.contact_stiffness`).
    rtol : float
        Relative tolerance of the integrator.
    peak_floor : float, optional
        Stop when the peak about the centre falls below this (m); default
        ``model.analysis.amplitude_floor``, else :data:`DEFAULT_FLOOR` of the initial
        peak about the centre.
    samples_per_cycle : int
        Sample spacing of the stored history, per all-contact period.
    max_samples : int
        Bound on the stored samples (halved in density when exceeded).
    method : {"auto", "explicit", "implicit"}
        Dormand-Prince 5(4) (accurate; its step is bound by the stiffest mode of the
        reduced model) or the implicit trapezoidal rule with contact events (for models
        whose stiffest modes are not contacts, e.g. the axial DOF of a pin, or whose
        contacts are sustained). ``"auto"``: the one with fewer estimated steps per
        cycle, implicit only up to :data:`_IMPLICIT_MAX_JOINT_DOFS` joint DOFs.
    steps_per_cycle, steps_per_contact : int
        Implicit method: steps per period of the start mode (frequency error about
        ``(2 pi / steps)^2 / 12``), and per contact-local period while in contact.
    constricted : {"microslip", "rigid"}
        How ``constricted`` joints are modelled: their bending rotation released and
        carried by a micro-slip element of Jenkins sliders along the contact length
        (:mod:`jointnet.sim.microslip`), or rigid as in the FE model (no friction).
    microslip_segments : int
        Segments along each constricted joint's contact length (``"microslip"``).

    Returns
    -------
    TimeHistory

    Raises
    ------
    InputError
        No reference or amplitude, a mode out of range, a structure without supports.

    Notes
    -----
    Cost: setup one Craig-Bampton reduction; then per step 7 products with the dense
    ``(nz, nz)`` matrices (``nz`` = joint DOFs + kept modes). The step is bounded by the
    stiffest contact: steps per cycle grow as ``sqrt(k_c)``, i.e. as
    ``contact_tol^-1/2``.

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> model = load_fe_model(Config1(gravity=0.0), elements=6)
    >>> h = simulate(model, amplitude=0.015, cycles=2, n_modes=2)
    >>> h.n_cycles, h.stop_reason
    (2, 'cycles')
    """
    t_setup = time.perf_counter()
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
    floor = model.analysis.amplitude_floor if peak_floor is None else peak_floor
    st = _setup(
        model, int(mode), amp, n_modes, f_cut_hz, contact_tol, contact_hardness,
        constricted, int(microslip_segments),
    )  # fmt: skip
    if floor is None:
        floor = DEFAULT_FLOOR * abs(amp - st.w_centre)
    cb, jf = st.cb, st.jf
    nz, nr = cb.nz, cb.n_r
    Minv = np.linalg.inv(np.asarray(cb.M))
    # acc = A y + Minv_r f(r, v_r) + a_g, with A = -M^-1 [K, C]: one product per call.
    A = -np.hstack((Minv @ np.asarray(cb.K), Minv @ st.C))
    Minv_r = np.ascontiguousarray(Minv[:, :nr])
    a_g = Minv @ np.asarray(cb.gravity)
    ref = np.asarray(cb.ref)
    damped = bool(np.any(st.C))
    force = jf.force

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(2 * nz)
        out[:nz] = y[nz:]
        f, _ = force(y[:nr], y[nz : nz + nr])
        out[nz:] = A @ y + Minv_r @ f + a_g
        return out

    y0 = np.concatenate((st.z0, np.zeros(nz)))
    t_bound = float(t_end) if t_end is not None else 1e12
    # Contact-local angular frequency of each entry: contact spring on the apparent mass.
    m_app = 1.0 / np.diag(Minv)[:nr]
    omega_local = np.sqrt(jf.k_contact / m_app) if nr else np.zeros(0)
    if method == "auto":
        # Steps per start-mode period: explicit, bound by the stiffest mode; implicit, the
        # free steps plus one resolved contact-local period per contact and joint (two
        # contacts a cycle), each about three times as costly (Newton, factorisation).
        n_groups = len(st.joint_entries)
        explicit_steps = st.omega_max / 1.5 * (2 * math.pi / st.omega_contact)
        implicit_steps = 3.0 * (steps_per_cycle + 2 * n_groups * steps_per_contact)
        method = (
            "implicit"
            if (implicit_steps < explicit_steps and nr <= _IMPLICIT_MAX_JOINT_DOFS)
            else "explicit"
        )
    solver: _DormandPrince | _Trapezoidal
    if method == "explicit":
        zs = max(float(np.abs(st.z0).max()), abs(amp), 1e-300)
        atol = np.concatenate((np.full(nz, zs), np.full(nz, zs * st.omega_max))) * rtol * 1e-2
        # h omega_max <= 1.5: inside the stability region with margin, and shorter than
        # any contact (half a period of the stiffest contact mode, pi / omega_max).
        max_step = 1.5 / st.omega_max
        solver = _DormandPrince(rhs, 0.0, y0, t_bound, rtol, atol, max_step)
    elif method == "implicit":
        max_step = 2 * math.pi / (steps_per_cycle * st.omega_contact)
        h_contact = (
            2 * math.pi / (steps_per_contact * np.where(omega_local > 0, omega_local, np.inf))
        )
        solver = _Trapezoidal(
            np.asarray(cb.M),
            st.C,
            np.asarray(cb.K),
            jf,
            np.asarray(cb.gravity),
            nr,
            t_bound,
            max_step,
            h_contact,
            y0,
            steps_per_contact,
        )
    else:
        raise InputError(f'must be "auto", "explicit" or "implicit", got {method!r}', item="method")
    f_c_hz = st.omega_contact / (2 * math.pi)
    rec = _Recorder(
        len(st.joint_entries), 1.0 / (samples_per_cycle * f_c_hz), max_samples, amp, st.w_centre
    )
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_cyc, unit="cycle", desc="simulate", leave=False)
    setup_s = time.perf_counter() - t_setup
    t0 = time.perf_counter()
    n_steps = 0
    reason = "t_end"
    stopped_early = False
    no_contact_cycles = 0
    t_cross = 0.0  # the last up-crossing (the release for the first cycle)
    period = 1.0 / f_c_hz
    v_old = 0.0
    x_old = amp - st.w_centre
    d_old = jf.penetration(y0[:nr])
    for p_, ent in enumerate(st.joint_entries):
        if np.any(d_old[ent] > 0):
            rec.open_at[p_] = 0.0
    try:
        while solver.status == "running":
            solver.step()
            n_steps += 1
            if solver.status == "failed":
                raise InputError(f"the integration failed: {solver.message}", item="model")
            t_old_s, t_new = solver.t_old, solver.t
            y = solver.y
            jf.commit(y[:nr])
            w_new = float(ref @ y[:nz])
            v_new = float(ref @ y[nz:])
            x_new = w_new - st.w_centre
            dense = None
            if rec.next_sample <= t_new:
                dense = solver.dense_output()
                rec.sample(t_new, lambda ts, _d=dense: ref @ _d(ts)[:nz])
            d_new = jf.penetration(y[:nr])
            if nr and not np.array_equal(d_old > 0.0, d_new > 0.0):
                dense = solver.dense_output() if dense is None else dense
                rec.contact(
                    t_old_s,
                    t_new,
                    d_old,
                    d_new,
                    st.joint_entries,
                    lambda tt, _d=dense: jf.penetration(_d(tt)[:nr]),
                )
            if v_old > 0.0 >= v_new:
                dense = solver.dense_output() if dense is None else dense

                def vref(tt, _d=dense):
                    return float(ref @ _d(tt)[nz:])

                try:
                    tp = brentq(vref, t_old_s, t_new, xtol=1e-14 * max(1.0, t_new))
                except ValueError:
                    tp = t_new
                rec.maximum(tp, float(ref @ dense(tp)[:nz]))
            finished_cycle = False
            if x_old < 0.0 <= x_new:
                finished_cycle = rec.up_crossing()
                if finished_cycle:
                    period = max(t_new - t_cross, 1.0 / f_c_hz)
                t_cross = t_new
            if t_new - t_cross > _STALL_PERIODS * period:
                reason = "no_crossing"
                break
            if finished_cycle:
                n_done = len(rec.peak_t) - 1
                if bar is not None:
                    bar.update(1)
                if rec.contact_since_cycle or np.any(~np.isnan(rec.open_at)):
                    no_contact_cycles = 0
                else:
                    no_contact_cycles += 1
                rec.contact_since_cycle = False
                if n_done >= n_cyc:
                    reason = "cycles"
                    break
                if floor is not None and rec.peak_w[-1] - st.w_centre < float(floor):
                    reason = "peak_floor"
                    break
                if no_contact_cycles >= _NO_LOSS_CYCLES and not damped and not jf.has_friction:
                    reason = "no_loss"
                    break
            if wall_time is not None and n_steps % 50 == 0 and time.perf_counter() - t0 > wall_time:
                reason = "wall_time"
                stopped_early = True
                break
            v_old, x_old, d_old = v_new, x_new, d_new
    except KeyboardInterrupt:
        # Ctrl-C: stop here and return the history so far, flagged; the caller writes it
        reason = "interrupted"
        stopped_early = True
    run_s = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    t_final = float(solver.t)
    n_j = len(st.joint_entries)
    in_contact_end = ~np.isnan(rec.open_at)
    intervals = []
    for p in range(n_j):
        iv = list(rec.intervals[p])
        if in_contact_end[p]:
            iv.append([float(rec.open_at[p]), t_final])
        intervals.append(np.array(iv, float).reshape(-1, 2))
    settings = {
        "n_modes": cb.n_modes,
        "n_joint_dofs": nr,
        "nz": nz,
        "f_fixed_max_hz": float(cb.omega_fixed[-1] / (2 * math.pi)) if cb.n_modes else 0.0,
        "contact_tol": contact_tol,
        "contact_hardness": contact_hardness,
        "contact_factor": st.alpha,
        "contact_freq_error": st.freq_error,
        "k_contact": jf.k_contact.tolist(),
        "zeta_contact": jf.zeta.tolist(),
        "restitution": jf.restitution.tolist(),
        "friction_gain": jf.friction_gain.tolist(),
        "friction_const": jf.friction_const.tolist(),
        "friction_not_modelled": list(st.friction_missing),
        "constricted": constricted,
        "microslip": _slip_settings(jf.slip),
        "zeta_structural": st.zeta_sl,
        "gravity": model.analysis.gravity is not None and bool(np.any(model.analysis.gravity)),
        "rtol": rtol,
        "max_step_s": max_step,
        "f_max_hz": st.omega_max / (2 * math.pi),
        "amplitude": amp,
        "initial_joint_dofs": st.z0[:nr].tolist(),
        "t_final_s": t_final,
        "setup_s": setup_s,
        "integrator": method,
    }
    return history_from(
        int(mode), rec.t, rec.w, rec.peak_t, rec.peak_w, st.w_centre, st.joint_names,
        intervals, in_contact_end, f_c_hz, settings, run_s, n_steps, stopped_early, reason,
    )  # fmt: skip


def history_from(
    mode: int, t, w, peak_t, peak_w, w_centre: float, joint_names: tuple[str, ...],
    intervals: list, in_contact_end, f_contact_hz: float, settings: dict, run_s: float,
    n_steps: int, stopped_early: bool, reason: str,
) -> TimeHistory:
    """A :class:`TimeHistory` from a run's samples, peaks and closed contact intervals.

    Shared by the penalty integration (:func:`simulate`) and the exact event-driven one
    (:func:`jointnet.sim.exact.simulate_exact`): frequencies, decrements and the
    per-cycle contact table are derived here the same way for both.
    """
    intervals = [frozen_array(np.asarray(iv, float).reshape(-1, 2)) for iv in intervals]
    n_j = len(intervals)
    last = np.array([iv[-1, 1] if iv.size else np.nan for iv in intervals])
    peak_t = np.asarray(peak_t, dtype=float)
    peak_w = np.asarray(peak_w, dtype=float)
    a = peak_w - w_centre
    dt = np.diff(peak_t)
    freq = 1.0 / dt if dt.size else np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = a[1:] / a[:-1]
        d_exact = np.where(ratio > 0, -np.log(np.where(ratio > 0, ratio, 1.0)), np.nan)
    d_paper = 1.0 - ratio
    n_c = dt.size
    cc = np.zeros((n_c, n_j), bool)
    for p, iv in enumerate(intervals):
        if iv.size and n_c:
            # A contact [s, e] touches cycle k = (peak_t[k], peak_t[k+1]] when it overlaps it.
            lo = np.searchsorted(peak_t, iv[:, 0], side="left") - 1
            hi = np.searchsorted(peak_t, iv[:, 1], side="left") - 1
            for s_, e_ in zip(np.clip(lo, 0, n_c - 1), np.clip(hi, 0, n_c - 1), strict=True):
                cc[s_ : e_ + 1, p] = True
    return TimeHistory(
        mode=int(mode),
        t=frozen_array(t),
        w=frozen_array(w),
        peak_t=frozen_array(peak_t),
        peak_w=frozen_array(peak_w),
        w_centre=float(w_centre),
        freq_t=frozen_array(0.5 * (peak_t[1:] + peak_t[:-1])),
        freq_hz=frozen_array(freq),
        delta_exact=frozen_array(d_exact),
        delta_paper=frozen_array(d_paper),
        joint_names=tuple(joint_names),
        contact_intervals=tuple(intervals),
        last_contact_t=frozen_array(last),
        in_contact_at_end=frozen_array(np.asarray(in_contact_end, bool), dtype=bool),
        contact_cycle=frozen_array(cc, dtype=bool),
        f_contact_hz=float(f_contact_hz),
        settings=MappingProxyType(settings),
        run_time_s=run_s,
        n_steps=n_steps,
        stopped_early=stopped_early,
        stop_reason=reason,
    )
