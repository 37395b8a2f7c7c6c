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

:func:`simulate` is the driver of three stages, each in a module of its own:

1. setup (:mod:`jointnet.sim.setup`): the reduced model, the joint force model, the
   damping and the initial condition -- the static shape of the nonlinear structure
   under gravity plus the inertia load of the all-contact start mode, with the
   reference DOF at the peak ``amplitude``, released at rest
   (:mod:`jointnet.sim.static`, :mod:`jointnet.sim.constricted`);
2. the run loop (:class:`_Run`, here): one integrator step at a time
   (:mod:`jointnet.sim.integrators`), recorded (:class:`jointnet.sim.history._Recorder`)
   and stopped on the cycles, the time, the peak floor, no loss, no crossing, the wall
   time or Ctrl-C;
3. packing (:func:`_pack`): the settings and the :class:`TimeHistory`
   (:func:`jointnet.sim.history.history_from`).

Integration: an adaptive Dormand-Prince 5(4) (the tableau of scipy's ``RK45``, with
less overhead per step) stepped one step at a time, with its error control and a
maximum step ``1.5 / omega_max`` (``omega_max`` the stiffest mode with every joint in
contact: inside the method's stability region, and shorter than any contact, so no
step can jump over one); its cubic Hermite dense output locates every peak of the
reference displacement (root of its velocity). Or, for models whose stiffest modes are
not contacts, the implicit trapezoidal rule with contact events. Memory is bounded:
uniformly spaced samples (thinned by 2 when more than ``max_samples``), the peaks, and
each joint's contact intervals.

Extraction: a cycle runs from one up-crossing of the oscillation centre (the gravity
equilibrium of the reference DOF, 0 without gravity) to the next; its peak is the
largest maximum in it (higher-mode ripples are not cycles). Per cycle: peak, time,
frequency ``1 / (t_k - t_{k-1})`` and decrement; per joint: its contact intervals and
last contact time (:mod:`jointnet.sim.history`).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq

from jointnet._threads import limits_blas
from jointnet.errors import InputError
from jointnet.model import Model
from jointnet.sim.constricted import CONSTRICTED_MODELS, _slip_settings
from jointnet.sim.history import STOP_REASONS, TimeHistory, _Recorder, history_from
from jointnet.sim.integrators import _DormandPrince, _make_solver, _Trapezoidal
from jointnet.sim.joint_forces import CONTACT_FREQ_TOL, CONTACT_HARDNESS
from jointnet.sim.microslip import DEFAULT_SEGMENTS
from jointnet.sim.setup import (
    DEFAULT_FLOOR,
    _peak_floor,
    _progress_bar,
    _run_args,
    _Setup,
    _setup,
    initial_state,
)

__all__ = [
    "TimeHistory", "simulate", "initial_state", "history_from", "STOP_REASONS",
    "DEFAULT_FLOOR", "CONSTRICTED_MODELS",
]  # fmt: skip

#: Cycles without any contact (and no structural damping) after which nothing changes.
_NO_LOSS_CYCLES = 3
#: Stop when no up-crossing of the centre has come for this many times the longest of
#: the last cycle's period and the contact period: the motion no longer oscillates about
#: the centre (it settled on a stop, or friction holds it off the centre).
_STALL_PERIODS = 20.0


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
        cycle, implicit only up to
        :data:`jointnet.sim.integrators._IMPLICIT_MAX_JOINT_DOFS` joint DOFs.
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
    model, mode, amp, n_cyc = _run_args(model, mode, amplitude, cycles, t_end)
    st = _setup(
        model, mode, amp, n_modes, f_cut_hz, contact_tol, contact_hardness,
        constricted, int(microslip_segments),
    )  # fmt: skip
    floor = _peak_floor(model, peak_floor, amp, st.w_centre)
    y0 = np.concatenate((st.z0, np.zeros(st.cb.nz)))
    t_bound = float(t_end) if t_end is not None else 1e12
    solver, method, max_step = _make_solver(
        method, st, y0, t_bound, amp, rtol, steps_per_cycle, steps_per_contact
    )
    f_c_hz = st.omega_contact / (2 * math.pi)
    rec = _Recorder(
        len(st.joint_entries), 1.0 / (samples_per_cycle * f_c_hz), max_samples, amp, st.w_centre
    )
    bar = _progress_bar(progress, n_cyc, "simulate")
    setup_s = time.perf_counter() - t_setup
    run = _Run(solver, st, rec, y0, amp, n_cyc, floor, wall_time, bar)
    run_s = run.run()
    if bar is not None:
        bar.close()
    options = {
        "contact_tol": contact_tol, "contact_hardness": contact_hardness,
        "constricted": constricted, "rtol": rtol, "max_step_s": max_step,
    }  # fmt: skip
    return _pack(model, mode, amp, st, run, options, method, setup_s, run_s)


class _Run:
    """The run loop of :func:`simulate`: steps the integrator, records, decides the stop.

    After :meth:`run`: ``n_steps``, ``reason`` (one of :data:`STOP_REASONS`) and
    ``stopped_early`` (the wall time or Ctrl-C stopped it).
    """

    def __init__(
        self, solver: _DormandPrince | _Trapezoidal, st: _Setup, rec: _Recorder,
        y0: np.ndarray, amp: float, n_cyc: int, floor: float, wall_time: float | None, bar,
    ) -> None:
        self.solver, self.st, self.rec, self.bar = solver, st, rec, bar
        self.n_cyc, self.floor, self.wall_time = n_cyc, floor, wall_time
        self.ref = np.asarray(st.cb.ref)
        self.jf, self.nz, self.nr, self.w_centre = st.jf, st.cb.nz, st.cb.n_r, st.w_centre
        self.damped = bool(np.any(st.C))
        self.f_c_hz = st.omega_contact / (2 * math.pi)
        self.n_steps = 0
        self.reason = "t_end"
        self.stopped_early = False
        self.no_contact_cycles = 0
        self.t_cross = 0.0  # the last up-crossing (the release for the first cycle)
        self.period = 1.0 / self.f_c_hz
        self.v_old = 0.0
        self.x_old = amp - st.w_centre
        self.d_old = st.jf.penetration(y0[: st.cb.n_r])
        for p_, ent in enumerate(st.joint_entries):
            if np.any(self.d_old[ent] > 0):
                rec.open_at[p_] = 0.0
        self.t0 = 0.0

    def run(self) -> float:
        """Integrate until a stop; returns the wall time of the integration (s)."""
        self.t0 = time.perf_counter()
        try:
            while self.solver.status == "running":
                if self._step():
                    break
        except KeyboardInterrupt:
            # Ctrl-C: stop here and return the history so far, flagged; the caller writes it
            self._stop("interrupted", early=True)
        return time.perf_counter() - self.t0

    def _stop(self, reason: str, early: bool = False) -> bool:
        self.reason = reason
        self.stopped_early = early
        return True

    def _step(self) -> bool:
        """One integrator step, recorded; True when the run stops after it."""
        solver, rec = self.solver, self.rec
        solver.step()
        self.n_steps += 1
        if solver.status == "failed":
            raise InputError(f"the integration failed: {solver.message}", item="model")
        t_new = solver.t
        self.jf.commit(solver.y[: self.nr])
        x_new, v_new, d_new = self._record()
        finished_cycle = False
        if self.x_old < 0.0 <= x_new:
            finished_cycle = rec.up_crossing()
            if finished_cycle:
                self.period = max(t_new - self.t_cross, 1.0 / self.f_c_hz)
            self.t_cross = t_new
        if t_new - self.t_cross > _STALL_PERIODS * self.period:
            return self._stop("no_crossing")
        if finished_cycle and self._cycle_stop():
            return True
        if (
            self.wall_time is not None
            and self.n_steps % 50 == 0
            and time.perf_counter() - self.t0 > self.wall_time
        ):
            return self._stop("wall_time", early=True)
        self.v_old, self.x_old, self.d_old = v_new, x_new, d_new
        return False

    def _record(self) -> tuple[float, float, np.ndarray]:
        """Samples, contact changes and the maximum in the last step.

        Returns the reference DOF about the centre (m), its rate (m/s) and the
        penetrations at the step's end.
        """
        solver, rec, ref, jf, nz, nr = self.solver, self.rec, self.ref, self.jf, self.nz, self.nr
        t_old_s, t_new, y = solver.t_old, solver.t, solver.y
        w_new = float(ref @ y[:nz])
        v_new = float(ref @ y[nz:])
        x_new = w_new - self.w_centre
        dense = None
        if rec.next_sample <= t_new:
            dense = solver.dense_output()
            rec.sample(t_new, lambda ts, _d=dense: ref @ _d(ts)[:nz])
        d_new = jf.penetration(y[:nr])
        if nr and not np.array_equal(self.d_old > 0.0, d_new > 0.0):
            dense = solver.dense_output() if dense is None else dense
            rec.contact(
                t_old_s,
                t_new,
                self.d_old,
                d_new,
                self.st.joint_entries,
                lambda tt, _d=dense: jf.penetration(_d(tt)[:nr]),
            )
        if self.v_old > 0.0 >= v_new:
            dense = solver.dense_output() if dense is None else dense

            def vref(tt, _d=dense):
                return float(ref @ _d(tt)[nz:])

            try:
                tp = brentq(vref, t_old_s, t_new, xtol=1e-14 * max(1.0, t_new))
            except ValueError:
                tp = t_new
            rec.maximum(tp, float(ref @ dense(tp)[:nz]))
        return x_new, v_new, d_new

    def _cycle_stop(self) -> bool:
        """At the end of a cycle: True (and the reason set) if the run stops here."""
        rec = self.rec
        n_done = len(rec.peak_t) - 1
        if self.bar is not None:
            self.bar.update(1)
        if rec.contact_since_cycle or np.any(~np.isnan(rec.open_at)):
            self.no_contact_cycles = 0
        else:
            self.no_contact_cycles += 1
        rec.contact_since_cycle = False
        if n_done >= self.n_cyc:
            return self._stop("cycles")
        if rec.peak_w[-1] - self.w_centre < float(self.floor):
            return self._stop("peak_floor")
        if (
            self.no_contact_cycles >= _NO_LOSS_CYCLES
            and not self.damped
            and not self.jf.has_friction
        ):
            return self._stop("no_loss")
        return False


def _pack(
    model: Model, mode: int, amp: float, st: _Setup, run: _Run, options: dict[str, Any],
    method: str, setup_s: float, run_s: float,
) -> TimeHistory:
    """The :class:`TimeHistory` of a finished run, with its settings.

    ``options`` holds ``contact_tol``, ``contact_hardness``, ``constricted``, ``rtol`` and
    ``max_step_s`` as used; ``setup_s`` and ``run_s`` are wall times (s).
    """
    cb, jf, rec = st.cb, st.jf, run.rec
    t_final = float(run.solver.t)
    in_contact_end = ~np.isnan(rec.open_at)
    intervals = []
    for p in range(len(st.joint_entries)):
        iv = list(rec.intervals[p])
        if in_contact_end[p]:
            iv.append([float(rec.open_at[p]), t_final])
        intervals.append(np.array(iv, float).reshape(-1, 2))
    settings = {
        "n_modes": cb.n_modes,
        "n_joint_dofs": cb.n_r,
        "nz": cb.nz,
        "f_fixed_max_hz": float(cb.omega_fixed[-1] / (2 * math.pi)) if cb.n_modes else 0.0,
        "contact_tol": options["contact_tol"],
        "contact_hardness": options["contact_hardness"],
        "contact_factor": st.alpha,
        "contact_freq_error": st.freq_error,
        "k_contact": jf.k_contact.tolist(),
        "zeta_contact": jf.zeta.tolist(),
        "restitution": jf.restitution.tolist(),
        "friction_gain": jf.friction_gain.tolist(),
        "friction_const": jf.friction_const.tolist(),
        "friction_not_modelled": list(st.friction_missing),
        "constricted": options["constricted"],
        "microslip": _slip_settings(jf.slip),
        "zeta_structural": st.zeta_sl,
        "gravity": model.analysis.gravity is not None and bool(np.any(model.analysis.gravity)),
        "rtol": options["rtol"],
        "max_step_s": options["max_step_s"],
        "f_max_hz": st.omega_max / (2 * math.pi),
        "amplitude": amp,
        "initial_joint_dofs": st.z0[: cb.n_r].tolist(),
        "t_final_s": t_final,
        "setup_s": setup_s,
        "integrator": method,
    }
    return history_from(
        mode, rec.t, rec.w, rec.peak_t, rec.peak_w, st.w_centre, st.joint_names,
        intervals, in_contact_end, run.f_c_hz, settings, run_s, run.n_steps,
        run.stopped_early, run.reason,
    )  # fmt: skip
