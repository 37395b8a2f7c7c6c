r"""Exact event-driven reference for joints that are gaps with rigid contact.

A linear structure (mass ``M``, stiffness ``K``, damping ``C``, constant load ``f``)
whose joints are **box gaps**: gap coordinates ``g = G z`` with ``|g_k| <= eps_k``,
rigid walls at ``g_k = ±eps_k``, Newton restitution ``e_k`` at each impact.
Between events the motion is linear, so each contact state (the set ``A`` of gaps held
at a wall, with their sides ``s``) is integrated **exactly** by superposition of its own
modes:

.. math::

    M \ddot z + C \dot z + K z = f + G_A^T \mu, \qquad G_A z = s\,\varepsilon_A,

    z = z_p + N y, \quad G_A N = 0: \qquad
    N^T M N \ddot y + N^T C N \dot y + N^T K N y = N^T (f - K z_p)

solved through the complex eigenpairs of its first-order form
(``Y(t) = Re(V e^{\Lambda t} V^{-1} (Y_0 - Y_s)) + Y_s``). The wall force
``mu = W^{-1} G_A M^{-1} (C \dot z + K z - f)`` (``W = G_A M^{-1} G_A^T``) is linear in
the state too.

Events, located on each state's own modal solution:

- **impact**: a free gap reaches a wall. Newton's law with the mass matrix: the impulse
  ``P`` on the impacting gap and on the gaps already held (sticking) solves
  ``G_k \dot z^+ = -e_k G_k \dot z^-`` and ``G_A \dot z^+ = 0`` with
  ``\dot z^+ = \dot z^- + M^{-1} G^T P``; a held gap whose impulse would pull is released
  and the impulse solved again. The energy lost, ``T^- - T^+``, is recorded.
- **sticking**: with ``e_k = 0``, or an impact slower than ``v_stick`` (the
  accumulation rule that ends a Zeno sequence of ever smaller rebounds: below
  ``v_stick`` the rebound would carry less than ``(v_stick/v_0)^2`` of the energy), the
  gap stays at the wall as a constraint.
- **Zeno rule** (an accumulation point of rebounds): at an impact with ``0 < e_k < 1``
  on a gap that the structure presses on the wall (its acceleration ``a`` with the gap
  free, the other held gaps held, at the stopped velocity: ``s a > 0``), the rebounds
  under that nearly constant acceleration form a geometric series, flights
  ``2 e^j v_0 / a``, which accumulates after ``T_acc = 2 e v_0 / ((1 - e) a)`` and
  dissipates the whole relative kinetic energy of the first impact (each flight returns
  at the speed it left). When ``T_acc <= ACCUMULATION_FRACTION`` (1e-3) of the contact
  state's fastest period, the series is summed: the first impact is plastic and the gap
  sticks. The energy removed is the series' own, counted as impact loss (the share of
  the rebounds after the first, ``e^2`` of the first impact's relative kinetic energy,
  is reported as ``accumulation_loss``), so the energy balance stays closed; the error
  is in the timing, the gap held up to ``T_acc`` before the accumulation point, over
  which the force on it changes by at most ``2 pi 1e-3`` of its fastest mode's
  amplitude. The rule ends a series in a few impacts. Resolved impact by impact, the
  series did not reach ``v_stick`` on the 6-bay mast's knees: the impacts are located
  to the rounding ``d`` of the modal sums (about 1e-16 m), which set a floor
  ``sqrt(2 a d / (1 - e^2))`` under the rebound speed (1.7e-7 m/s, 25 times its
  ``v_stick``), and the loop ran an impact a nanosecond (the bracket rule of the root
  location, below, now ends such a series too, once a flight is shallower than
  ``POS_TOL eps``).
- **grazing rule**: an impact slower than ``v_stick`` onto a wall whose force would be
  tensile (the gap, stopped, would leave it) holds the gap when the flight it would
  start stays within the position tolerance: with ``mu_0 > 0`` the force and
  ``mu_1 < 0`` its rate in the held state, the flight's depth
  ``(2/3) W mu_0^3 / mu_1^2 <= POS_TOL eps`` (``W``: the gap's inverse effective mass),
  or the gap re-met the wall at the very start of its free state (a flight the search
  could not resolve). If the force stays tensile, the held state's release search lets
  the gap go at once. Without the rule a gap that reached its wall at zero speed while
  its wall force crossed zero (tensile to compressive) was left free and re-met its
  wall at the rounding of its position, about 1e-13 s later, each time (5 million
  impacts on configuration 2 with ``e = 0``; the force needed 4e-9 s to turn). The
  wall does no work on a held gap (it does not move), so the energy balance is
  unchanged; the error is a flight shallower than ``POS_TOL eps`` not flown, and the
  wall's tensile impulse until its force turns, about ``mu_0 tau_c / 2`` (there 1e-6 N
  over 4e-9 s, 2e-15 N s, against 2e-5 to 4e-4 N s at the pin's impacts).
- **release**: a held gap's wall force turns tensile (``s mu > 0``).

Root location: each state's gap positions and wall forces are evaluated on a grid of
``1/GRID_PER_PERIOD`` of its fastest mode's period (vectorised) and the first sign change
is refined by Newton's method (bisection as the fallback) on the exact solution. A row
that starts on its wall to within its tolerance (a free state after an impact, a held
one after sticking) is bracketed from its first point inside by more than the
tolerance, not from its start: its rounding there (some 1e-17 m on configuration 2's
pin) is no root. So a rebound shallower than ``POS_TOL eps`` is not
flown: the gap meets the wall again at the state's start, not approaching it, and
sticks (the energy its flight would have dissipated, at most ``m a POS_TOL eps``, is
counted as impact loss). A grazing contact that enters and
leaves the wall between two grid points (less than a twelfth of the fastest period) is
missed; its impact velocity would be below ``omega_max eps / 12``. Tolerances:
positions ``POS_TOL`` of the clearance, forces ``FORCE_TOL`` of the gap's stiffness
times its clearance.

Energy balance: ``E_0 = T + V + D_impact + D_damping`` with ``V = z^T K z / 2 - f^T z``;
the damping loss of each state is its energy drop (the walls do no work: a held gap
does not move), so the check that means something is ``C = 0``: then
``T + V + D_impact`` stays ``E_0`` to rounding, which tests the modal propagation and
the impulse bookkeeping (tests/test_sim_exact.py).

Notes
-----
Cost: one eigendecomposition of a ``2 m x 2 m`` matrix per distinct contact state
(cached), then per state visited a grid evaluation (``O(m)`` per point and output) and a
few root refinements. Chatter (many micro-impacts as higher modes ring at the walls)
costs one state change each; the Zeno and grazing rules bound it where it would
otherwise not end (a rebound series held above ``v_stick`` by rounding, re-contacts at
the rounding of a wall), so that the 6-bay mast's knee pairs, which completed no cycle
in 150 s, now run some 25 events a cycle (docs/validation-series.md).

Where the code is: :mod:`jointnet.sim.gaps` (the :class:`GapSystem`, each contact
state's exact solution, and the :class:`GapSystem` of a Craig-Bampton model),
:mod:`jointnet.sim.events` (the event loop, :func:`integrate_exact`), and here the driver
:func:`simulate_exact`, which shares its setup with the penalty reference
(:mod:`jointnet.sim.setup`).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.errors import InputError
from jointnet.model import Model
from jointnet.sim.events import (
    ACCUMULATION_FRACTION,
    EXACT_STOP_REASONS,
    STICK_VELOCITY,
    ExactRun,
    integrate_exact,
)
from jointnet.sim.gaps import (
    FORCE_TOL,
    GRID_PER_PERIOD,
    MECHANISM_SPRING,
    POS_TOL,
    GapSystem,
    gap_system,
)
from jointnet.sim.history import TimeHistory, history_from
from jointnet.sim.joint_forces import CONTACT_FREQ_TOL
from jointnet.sim.setup import _peak_floor, _progress_bar, _run_args, _Setup, _setup

__all__ = [
    "GapSystem",
    "gap_system",
    "simulate_exact",
    "MECHANISM_SPRING",
    "ExactRun",
    "integrate_exact",
    "GRID_PER_PERIOD",
    "POS_TOL",
    "FORCE_TOL",
    "STICK_VELOCITY",
    "ACCUMULATION_FRACTION",
    "EXACT_STOP_REASONS",
]


def simulate_exact(
    model: Model | str | Path,
    mode: int = 1,
    amplitude: float | None = None,
    t_end: float | None = None,
    cycles: int | None = None,
    n_modes: int | None = None,
    wall_time: float | None = None,
    progress: bool = False,
    *,
    peak_floor: float | None = None,
    samples_per_cycle: int = 32,
    max_samples: int = 200_000,
    max_events: int = 2_000_000,
) -> TimeHistory:
    """Exact event-driven reference of a model whose joints are gaps with rigid contact.

    The same Craig-Bampton model, damping, initial shape and cycle extraction as
    :func:`jointnet.sim.penalty.simulate`, with the penalty contact replaced by rigid
    walls and Newton restitution (module notes). Friction is not modelled (a
    small-clearance joint's Coulomb friction, or a constricted joint's micro-slip, make
    the model refuse the method), nor round holes (box gaps, :func:`gap_system`).

    Parameters
    ----------
    model : Model or path
    mode, amplitude, t_end, cycles, n_modes, wall_time, progress :
        As :func:`jointnet.sim.penalty.simulate`.
    peak_floor : float, optional
        Stop below this peak about the centre (m); default ``analysis.amplitude_floor``,
        else ``DEFAULT_FLOOR`` of the start.
    samples_per_cycle, max_samples : int
        Output samples.
    max_events : int
        Stop after this many impacts and releases (stop reason ``max_events``).

    Returns
    -------
    TimeHistory
        ``settings["method"] = "exact"``, with the energy balance (``energy0_J``,
        ``impact_loss_J``, ``damping_loss_J``, ``energy_end_J``, ``balance_error``; the
        Zeno rule's share of the impact loss ``accumulation_loss_J``) and the counts of
        impacts, events, collapsed rebound sequences (``n_collapsed``) and grazing holds
        (``n_grazing``).
    """
    t0 = time.perf_counter()
    model, mode, amp, n_cyc = _run_args(model, mode, amplitude, cycles, t_end)
    st = _setup(model, mode, amp, n_modes, None, CONTACT_FREQ_TOL, constricted="rigid")
    if st.jf.has_friction:
        raise InputError(
            "the exact method has no friction (a small_clearance joint's Coulomb friction): "
            "use the penalty method",
            file=str(model.source) if model.source else None,
            item="method",
        )
    cb = st.cb
    if cb.n_r == 0:
        raise InputError("no clearance joint: nothing to simulate exactly", item="method")
    gs = gap_system(cb, st.C, st.jf, st.joint_entries)
    floor = _peak_floor(model, peak_floor, amp, st.w_centre)
    period = 2 * math.pi / st.omega_contact
    bar = _progress_bar(progress, n_cyc)
    setup_s = time.perf_counter() - t0
    try:
        run = integrate_exact(
            gs, st.z0, w_centre=st.w_centre, cycles=n_cyc, t_end=t_end, peak_floor=floor,
            max_events=max_events, wall_time=wall_time, samples_per_period=samples_per_cycle,
            max_samples=max_samples, period_hint=period,
            progress=(lambda k: bar.update(1)) if bar is not None else None,
        )  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    settings = _settings(st, run, amp, setup_s)
    reason = run.stop_reason
    in_contact = np.array(
        [iv.size > 0 and abs(iv[-1, 1] - run.t_end) <= 1e-12 * max(1.0, run.t_end)
         for iv in run.intervals], dtype=bool,
    )  # fmt: skip
    return history_from(
        mode, run.t, run.w, run.peak_t, run.peak_w, st.w_centre, st.joint_names,
        list(run.intervals), in_contact, st.omega_contact / (2 * math.pi), settings,
        run.run_time_s, run.n_events, reason == "wall_time", reason,
    )  # fmt: skip


def _settings(st: _Setup, run: ExactRun, amp: float, setup_s: float) -> dict[str, Any]:
    """What :func:`simulate_exact` used and the run's energy balance (J) and counts."""
    cb = st.cb
    return {
        "method": "exact",
        "n_modes": cb.n_modes,
        "n_joint_dofs": cb.n_r,
        "nz": cb.nz,
        "zeta_structural": st.zeta_sl,
        "restitution": np.asarray(st.jf.restitution).tolist(),
        "mechanism_spring": MECHANISM_SPRING,
        "stick_velocity": STICK_VELOCITY,
        "accumulation_fraction": ACCUMULATION_FRACTION,
        "grid_per_period": GRID_PER_PERIOD,
        "amplitude": amp,
        "n_impacts": run.n_impacts,
        "n_events": run.n_events,
        "energy0_J": run.energy0,
        "impact_loss_J": run.impact_loss,
        "accumulation_loss_J": run.accumulation_loss,
        "n_collapsed": run.n_collapsed,
        "n_grazing": run.n_grazing,
        "damping_loss_J": run.damping_loss,
        "energy_end_J": run.energy_end,
        "balance_error": run.balance_error,
        "t_final_s": run.t_end,
        "setup_s": setup_s,
        "integrator": "exact",
        "contact_hardness": None,
        "contact_freq_error": 0.0,
        "friction_not_modelled": list(st.friction_missing),
    }
