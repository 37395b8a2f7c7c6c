r"""The mode's impact drop and period measured with every joint's gap at once.

Each joint's table (:mod:`jointnet.impact.measure`) is measured with the other joints in
contact, and the decay adds the tables. On a looped truss that sum is wrong where
joints share a load path: on the 6-bay mast two knees of one longeron measured together
lose 0.54 of their two tables' sum, three 0.36, the longeron's six 0.31
(docs/theory.md §4c). This module measures what the sum stands for: the same
Craig-Bampton model with **every** clearance entry a box gap
(:func:`jointnet.sim.gaps.gap_system`, the exact reference's own; ``round_pins=True``: a
pin's two translations of one clearance one round hole,
:func:`jointnet.sim.joint_forces.round_pins`, as the penalty reference has it,
measured in docs/theory.md §4c and not the default), released from the followed mode's
static shape at the start peak as the reference is, and stepped by the Moreau-Jean
scheme (:mod:`jointnet.sim.moreau`), which does not stall on a whole truss's chatter.

The run goes from the release until the first cycle below ``FLOOR`` of the start (the
decay time t10), at most ``CYCLES`` cycles or ``MAX_PERIODS`` contact periods. Each
cycle, from the peak ``a_i`` to ``a_{i+1}`` in the time ``t_{i+1} - t_i``, gives

.. math::

    D_i = a_i - a_{i+1} - \delta_{SL}\, a_i \quad \text{at } a_i, \qquad
    P_i = \frac{t_{i+1} - t_i}{T_c} \quad \text{at } \tfrac12 (a_i + a_{i+1})

the impact part of the drop at the cycle's start peak (the stepper's drop is from a
cycle's start) and the period over the followed mode's contact period at its mean peak
(the period of the oscillation at that peak, :mod:`jointnet.validation.frequency`).
Single cycles' drops scatter with the impact sequence: they are averaged in bands a
factor ``BIN_RATIO`` wide; the periods over two consecutive cycles (the higher modes'
ripple moves a peak's time between its two cycles).

How the decay uses them (:class:`jointnet.decay.inputs.ModeDecayInput`, ``collective``):
the joints' measured drops are scaled by ``D(W) / sum_j D_j(W)`` (so that the per-joint
shares of the loss, the mode-switch history and the tolerance studies keep the
tables), and the force law's period by ``P(W) T_c / T_{law}(W)``; both factors are
linear in ``W`` between the measured points and held outside them.

Step: ``STEPS_PER_PERIOD`` steps per contact period. On a 6-bay knee alone the drop per
cycle moves by 1 % from 1000 to 4000 steps and by 11 % at 500. Cost: the impact problem
of the walls in contact, about the cube of their number a step (the 6-bay mast's 144
entries about 20 us a step; the antenna's 240 about 1 ms in contact), hence the
default's guard ``COLLECTIVE_MAX_ENTRIES`` (:func:`jointnet.decay.from_model.decay_input`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array
from jointnet.sim.gaps import GapSystem
from jointnet.sim.moreau import run_moreau

__all__ = [
    "CollectiveDrop", "collective_drop",
    "mode_collective",
    "CYCLES", "FLOOR", "MAX_PERIODS", "STEPS_PER_PERIOD", "BIN_RATIO", "COLLECTIVE_MAX_ENTRIES",
]

#: Cycles simulated at most.
CYCLES = 100
#: The run stops after the first cycle whose peak is below this fraction of the start (the
#: decay time t10; below it the decay holds the last factors).
FLOOR = 0.1
#: Contact periods simulated at most (the floating cycles of small peaks are long).
MAX_PERIODS = 150
#: Ratio of the bands the cycles' samples are averaged in (module notes).
BIN_RATIO = 3.0 ** 0.25
#: The cost guard of the default (module notes): the collective measurement is made where
#: the structure has at most this many clearance entries.
COLLECTIVE_MAX_ENTRIES = 160
#: Moreau-Jean steps per contact period (module notes).
STEPS_PER_PERIOD = 1000


@dataclass(frozen=True)
class CollectiveDrop:
    """The mode's measured impact drop and period with every gap free (module notes).

    Attributes
    ----------
    peak : ndarray
        The drops' peaks (m), ascending: the bands' mean start peaks.
    drop : ndarray
        The impact part of the drop per cycle from each (m), >= 0.
    period_peak : ndarray
        The periods' peaks (m), ascending: the cycles' mean peaks.
    period : ndarray
        The period at each over the contact period (-), > 0.
    n_steps : int
        Moreau-Jean steps taken.
    balance_error : float
        The run's relative energy-balance error (-).

    Examples
    --------
    >>> cd = CollectiveDrop(np.array([1e-3, 3e-3]), np.array([1e-4, 2e-4]),
    ...                     np.array([1e-3, 3e-3]), np.array([1.2, 1.05]))
    >>> cd.peak.flags.writeable, cd.drop.tolist()  # frozen, as given
    (False, [0.0001, 0.0002])
    """

    peak: np.ndarray
    drop: np.ndarray
    period_peak: np.ndarray
    period: np.ndarray
    n_steps: int = 0
    balance_error: float = 0.0

    def __post_init__(self) -> None:
        for name, pos in (("peak", False), ("drop", False), ("period_peak", False),
                          ("period", True)):  # fmt: skip
            a = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if a.size == 0 or not np.all(np.isfinite(a)):
                raise InputError("must be a non-empty finite array", item=f"collective.{name}")
            if np.any(a < 0) or (pos and np.any(a <= 0)):
                raise InputError("must be >= 0 (periods > 0)", item=f"collective.{name}")
            object.__setattr__(self, name, frozen_array(a))
        pairs = ((self.peak, self.drop, "drop"), (self.period_peak, self.period, "period"))
        for x, y, name in pairs:
            if x.size != y.size or np.any(x <= 0) or np.any(np.diff(x) <= 0):
                raise InputError("needs one value per peak, the peaks > 0 and ascending",
                                 item=f"collective.{name}")  # fmt: skip



def collective_drop(
    sys: GapSystem, z0: np.ndarray, delta_sl: float, period_s: float, *,
    w_centre: float = 0.0, steps_per_period: int = STEPS_PER_PERIOD, cycles: int = CYCLES,
    floor: float = FLOOR, radial: list[np.ndarray] | None = None,
) -> CollectiveDrop | None:
    """Measure the collective drop and period from the release ``z0`` (module notes).

    Parameters
    ----------
    sys : GapSystem
        The structure with every clearance entry a gap (:func:`jointnet.sim.gaps.gap_system`).
    z0 : ndarray
        The static release shape, as the reference simulation starts.
    delta_sl : float
        Structural decrement per cycle (-) of the damping in ``sys`` (taken out).
    period_s : float
        The followed mode's contact period (s).
    w_centre : float
        The reference's oscillation centre (m; 0 without gravity).
    steps_per_period, cycles, floor :
        Module constants by default.
    radial : list of ndarray, optional
        The round holes' gap rows (:func:`jointnet.sim.moreau.run_moreau`).

    Returns
    -------
    CollectiveDrop or None
        None where fewer than two cycles completed.
    """
    h = period_s / int(steps_per_period)
    peak0 = float(np.asarray(sys.ref) @ np.asarray(z0)) - w_centre
    run = run_moreau(
        sys, z0, h=h, cycles=int(cycles), max_steps=int(steps_per_period) * MAX_PERIODS,
        w_centre=w_centre, peak_floor=float(floor) * abs(peak0), radial=radial,
    )  # fmt: skip
    a, t = run.peak_w, run.peak_t
    if a.size < 3:
        return None
    # each cycle, from the peak a_i to a_i+1: its drop at its start peak (the stepper's
    # drop is from a cycle's start), its period at its mean peak (the period of the
    # oscillation at that peak: jointnet.validation.frequency)
    ok = (a[1:] > 0) & (np.diff(t) > 0)
    drops = np.column_stack((a[:-1], (a[:-1] - a[1:]) - delta_sl * a[:-1]))[ok]
    periods = np.column_stack((0.5 * (a[:-1] + a[1:]), np.diff(t) / period_s))[ok]
    if drops.shape[0] < 2:
        return None
    xd, d = _bands(drops)
    order = np.argsort(periods[:, 0])
    pp, pv = periods[order, 0], periods[order, 1]
    keep = np.concatenate(([True], np.diff(pp) > 0))
    return CollectiveDrop(np.exp(xd), np.maximum(d, 0.0), pp[keep], pv[keep], run.n_steps,
                          run.balance_error)  # fmt: skip


def _bands(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The drops averaged in bands of ``BIN_RATIO`` around a geometric grid of that ratio
    (the drops of single cycles scatter with the impact sequence): ``(log peaks, drops)``,
    the log peaks the bands' means, ascending."""
    arr = samples[np.argsort(samples[:, 0])]
    x = np.log(arr[:, 0])
    step = math.log(BIN_RATIO)
    grid = np.arange(x[-1], x[0] - 1e-12, -step)[::-1]
    xs, ds = [], []
    for g in grid:
        sel = np.abs(x - g) <= 0.5 * step * (1 + 1e-12)
        if np.any(sel):
            xs.append(float(np.mean(x[sel])))
            ds.append(float(np.mean(arr[sel, 1])))
    xa, da = np.array(xs), np.array(ds)
    keep = np.concatenate(([True], np.diff(xa) > 0))
    return xa[keep], da[keep]


def mode_collective(
    model, jm, peak0: float, *, n_modes: int | None = None, round_pins: bool = False
) -> CollectiveDrop | None:
    """The collective measurement of a model's mode (module notes): its Craig-Bampton
    model on every clearance entry (the impact law's own reduction of ``jm.system``),
    the reference's contact stiffness, followed mode and static release shape at
    ``peak0`` (m; :mod:`jointnet.sim.setup`), and :func:`collective_drop`: every
    clearance entry a box gap, as the exact reference has it (``round_pins=True``: a
    pin's translations one round hole, as the penalty reference has it; measured in the
    module notes). None where the mode has no clearance entry or fewer than two cycles
    completed."""
    from jointnet.sim.gaps import gap_system
    from jointnet.sim.joint_forces import CONTACT_FREQ_TOL, CONTACT_HARDNESS, joint_forces_model
    from jointnet.sim.joint_forces import round_pins as pin_pairs  # the keyword has its name
    from jointnet.sim.reduced import craig_bampton, modal_damping
    from jointnet.sim.setup import _contact_mode, _initial_shapes, _joint_groups

    cb = craig_bampton(jm.system, n_modes=n_modes)
    if cb.n_r == 0:
        return None
    delta_sl = float(model.analysis.delta_sl or 0.0)
    C = modal_damping(cb, delta_sl)
    kc, _, _, phi, omega_c, _ = _contact_mode(
        model, cb, None, int(jm.mode), CONTACT_FREQ_TOL, CONTACT_HARDNESS
    )
    # the exact reference's gap system: every entry a box gap, its floating spring and
    # restitution from the reference's joint forces
    sys = gap_system(cb, C, joint_forces_model(cb, k_contact=kc), _joint_groups(cb)[0])
    try:
        z_grav, z0 = _initial_shapes(cb, kc, None, phi, float(peak0))
    except InputError:  # the static release shape did not converge: no measurement
        return None
    return collective_drop(
        sys, z0, delta_sl, 2.0 * math.pi / omega_c, w_centre=float(np.asarray(cb.ref) @ z_grav),
        radial=pin_pairs(cb) if round_pins else None,
    )
