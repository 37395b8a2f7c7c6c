r"""The cycle stepper: free decay of one structural mode with many joints (docs/theory.md §R2.4-6).

The paper's Sec. II.E generalised from one joint to a whole structure, one nonlinear
mode at a time, in the mode's reference coordinate ``W`` (the peak of the user's
reference DOF, m). Cycle ``i`` starts at the peak ``W = W^{i-1}`` (``W^0 = peak0``):

1. **Frequency.** ``f^i = 1 / T(W)``, the exact period of the mode's piecewise-linear
   force law (:mod:`jointnet.decay.force_law`; Eq. 2 for one joint); ``t^i = t^{i-1} + 1/f^i``.
   Where the mode's only clearance joint has its impact measured on its sides, ``T(W)``
   is the law's times the factor measured in that joint's exact gap system
   (:class:`~jointnet.decay.inputs._MeasuredPeriod`, docs/theory.md §4b).
2. **Energy.** ``E_I = V(W)``, the potential energy of the force law at the peak (the
   paper's ``k a^2 / 2`` for one joint with ``k0 = 0``).
3. **Losses of each joint ``j`` in contact** (``W > eps_ref_j``), with its overshoot in
   the reference coordinate ``a_j = W - eps_ref_j`` (the paper's ``a``, docs/theory.md §R1):

   - friction, Eq. (23) (constricted) or Eq. (25) (small clearance), with
     ``M0_j = (M0/a)_j a_j`` and ``P_j = (P/a)_j a_j`` from the contact mode;
   - gravity friction, Eq. (37), a constant ``mu m g d theta0`` per cycle in contact;
   - impact: the decrement gradient ``C`` of Eq. (28) at the joint's own clearance,
     weighted by the share of the mode its two sides carry and mapped to the reference
     coordinate, ``C_ref = s C / psi`` (:func:`~jointnet.decay.inputs.impact_share`,
     :func:`~jointnet.decay.inputs.impact_gradient_ref`): the pair (sides of masses
     ``m_a, m_b`` moving with the joint's amplitude ``u = psi F(W)/k*``) loses
     ``(m_a + m_b) omega^2 u C / f`` per cycle, the two-cantilever law's
     ``E_pair 2C/(f u)``, and no more than the mode holds (``s <= 1``; ``s = 1`` for a
     bridge, whose sides are the whole structure, as in the paper's configuration 2;
     side masses capped at the structure's). Checked
     against the time-domain reference in ``docs/decay.md`` §1.2: it is an energy
     bound, still 5x too lossy on a 6-bay looped mast. Eq. (32) is Eq. (31) for a drop of the
     amplitude by ``C/f`` (Eq. 29): ``4 E_RL = E_I(a_1) - E_I(a_2) = k \bar a\, C/f``,
     where ``k \bar a = dE_I/da`` at the mean amplitude. With ``E_I = V(W)`` the same
     step gives ``4 E_RL_j = F(\bar W)\, D_j`` with ``F = dV/dW`` the force law at the
     mean peak ``\bar W = (W^{i-1} + W^i)/2`` and ``D_j = \tau_j C_{ref,j}/f``: the
     impacts lower the peak at the rate ``sum C_ref/f`` of the joints still in contact
     (the linear envelope, Eq. 27), and joint ``j`` stops adding when the peak reaches
     its own contact point, after the fraction ``tau_j <= 1`` of the cycle's drop (for
     one joint ``D = min(C/f, a)``);
   - structural damping ``xi_SL = 1 - (1 - delta_SL)^2`` (Sec. III).

   .. math::

       \xi = \frac{4 \sum_j (E_{FL} + E_{RL} + E_{FLg})_j}{V(W)} + \xi_{SL}

4. **Next peak.** ``V(W^i) = (1 - xi) V(W)`` (Eq. 35 generalised). The impact term
   makes this implicit in ``W^i`` (through ``\bar W``), as in the single-joint stepper:
   ``V(W^i) + D F(\bar W) = (1 - x) V(W)`` with ``D = sum_j D_j`` and ``x`` the other
   loss factors, solved by a safeguarded Newton iteration (the left side increases
   with ``W^i``). ``xi >= 1`` ends the motion cleanly: ``W^i`` is then the largest peak
   with ``V = 0`` (the first clearance of a mechanism, 0 otherwise).

With one joint whose floating stiffness is 0 every step above is the single-joint
stepper's (:func:`jointnet.decay.single.predict_single_joint`), and the results agree
to rounding (tested). With a floating stiffness ``k0 > 0`` they differ on purpose: the
paper's ``E_I = k a^2/2`` leaves out the energy stored while floating, ``V(W)`` keeps it.

The losses are evaluated at the cycle's starting peak, as the paper does (its step 2),
except impact at the mean peak (Eq. 32). A joint is in contact in a cycle when the
cycle's starting peak exceeds its ``eps_ref`` strictly (the force law's convention).

Notes
-----
Cost: per cycle one exact period (``O(log N)`` plus ``O(1)`` per force-law segment
below the peak, :func:`~jointnet.decay.force_law.period_scalar`) and a few numpy
passes over the joints in contact; the per-joint arrays (``n_cycles x n_joints``) are
filled afterwards in one vectorised pass. Constricted joints whose effective length
is solved from Eq. (21) each cycle (``k_alpha`` given) take a scalar root solve per
joint per cycle (about 0.1 ms each): the slow path.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from bisect import bisect_left
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from jointnet.decay.force_law import ForceLaw, period_scalar
from jointnet.decay.inputs import (
    _SCALAR_MAX,
    ModeDecayInput,
    _constricted_loss,
    _constricted_loss_scalar,
    _ConstrictedGroup,
)
from jointnet.decay.single import _num
from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = [
    "Decay",
    "MECHANISMS",
    "step_decay",
]


#: Keys of :attr:`Decay.xi_mechanism`.
MECHANISMS: tuple[str, ...] = ("friction", "impact", "gravity", "structural")

_MAX_CYCLES = 1_000_000
_NEWTON_MAX = 60


@dataclass(frozen=True, eq=False)
class Decay:
    """Result of :func:`step_decay`: one mode's decay, arrays with one entry per cycle.

    Entry ``i`` describes cycle ``i + 1``: it starts at the peak ``peak_start[i]``
    (``peak0`` for the first) and ends at ``peak_m[i]``.

    Attributes
    ----------
    mode : int
    joint_names : tuple of str, length n_joints
    eps_ref : ndarray, shape (n_joints,)
        Contact points in the reference coordinate (m).
    peak0 : float
        Initial peak of the reference DOF (m).
    f_contact_hz, f_floating_hz : float
        All-contact and all-floating frequencies (Hz).
    cycle : ndarray of int, shape (n_cycles,)
        1..n_cycles.
    t_s : ndarray, shape (n_cycles,)
        Time at the end of each cycle (s).
    peak_m : ndarray, shape (n_cycles,)
        Peak of the reference DOF at the end of each cycle (m): what a sensor sees.
    a_m : ndarray, shape (n_cycles,)
        Overshoot at the end of each cycle beyond the largest ``eps_ref`` below the
        peak (m): the paper's ``a`` for one joint; 0 when no joint is in contact.
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle (Hz), exact for the force law at its starting peak (times
        the measured factor of a single-clearance mode, ``ModeDecayInput.period_source``).
    xi : ndarray, shape (n_cycles,)
        Loss factor of each cycle (-): ``V(end) = (1 - xi) V(start)``; >= 1 only on a
        last cycle that ended the motion.
    xi_joint : ndarray, shape (n_cycles, n_joints)
        Each joint's share: ``4 (E_FL + E_RL + E_FLg)_j / V`` (-), >= 0.
    xi_mechanism : Mapping[str, ndarray]
        ``"friction"``, ``"impact"``, ``"gravity"``, ``"structural"``, shape
        (n_cycles,) each; they sum to ``xi``.
    energy_joint : Mapping[str, ndarray]
        Energy each joint dissipated over the run (J), ``"friction"``, ``"impact"``,
        ``"gravity"``, shape (n_joints,) each: ``sum_i xi_ij V(W^{i-1})`` split by law.
    delta_paper, delta_exact : ndarray, shape (n_cycles,)
        Logarithmic decrement of the peak, ``1 - W1/W0`` and ``ln(W0/W1)`` (Eq. 36).
    contact : ndarray of bool, shape (n_cycles, n_joints)
        Joint in contact during the cycle (its starting peak exceeds ``eps_ref``).
    switch_t_s : ndarray, shape (n_joints,)
        Mode-switch history: when each joint stops making contact (s), interpolated
        linearly in the peak within the cycle where the peak falls to its ``eps_ref``;
        ``nan`` for a joint never in contact or still in contact at the end.
    switch_cycle : ndarray of int, shape (n_joints,)
        The 1-based cycle in which it stops, 0 when it does not.
    n_cycles : int
    ended : bool
        The motion ended (``xi >= 1``): the peak is at the largest ``V = 0`` point.
    stop_reason : str
        ``"ended"``, ``"cycles"``, ``"t_end"``, ``"peak_floor"``, ``"no_loss"`` (no
        joint in contact and no structural damping: nothing changes any more) or
        ``"max_cycles"``.
    """

    mode: int
    joint_names: tuple[str, ...]
    eps_ref: np.ndarray
    peak0: float
    f_contact_hz: float
    f_floating_hz: float
    cycle: np.ndarray
    t_s: np.ndarray
    peak_m: np.ndarray
    a_m: np.ndarray
    freq_hz: np.ndarray
    xi: np.ndarray
    xi_joint: np.ndarray = field(repr=False)
    xi_mechanism: Mapping[str, np.ndarray] = field(repr=False)
    energy_joint: Mapping[str, np.ndarray] = field(repr=False)
    delta_paper: np.ndarray = field(repr=False)
    delta_exact: np.ndarray = field(repr=False)
    contact: np.ndarray = field(repr=False)
    switch_t_s: np.ndarray = field(repr=False)
    switch_cycle: np.ndarray = field(repr=False)
    n_cycles: int = 0
    ended: bool = False
    stop_reason: str = ""

    @property
    def peak_start(self) -> np.ndarray:
        """Peak at the start of each cycle (m), shape (n_cycles,)."""
        return np.concatenate(([self.peak0], self.peak_m[:-1]))

    @property
    def t_start(self) -> np.ndarray:
        """Time at the start of each cycle (s), shape (n_cycles,)."""
        return np.concatenate(([0.0], self.t_s[:-1]))


class _Law:
    """Plain-float evaluation of a :class:`ForceLaw` for the cycle loop.

    Built from the law's public arrays. Segment ``s`` (``b[s-1] < w <= b[s]``) found
    by bisection; ties give zero-width segments that bisection never returns.
    """

    def __init__(self, law: ForceLaw):
        b = law.breakpoints.tolist()
        self.b = b
        self.k = law.stiffness.tolist()
        self.lo = [0.0, *b]
        self.f_lo = [0.0, *law.force_at_breakpoints.tolist()]
        self.v_lo = [0.0, *law.energy_at_breakpoints.tolist()]
        self.v_bp = law.energy_at_breakpoints.tolist()
        # the largest peak with V = 0: where the leading zero-force segments end
        fb = law.force_at_breakpoints
        zero = np.flatnonzero(fb == 0.0)
        self.w_dead = float(law.breakpoints[zero[-1]]) if zero.size else 0.0

    def fv(self, w: float) -> tuple[float, float, float]:
        """Force (N), energy (J) and slope (N/m) at ``w >= 0``."""
        s = bisect_left(self.b, w)
        d = w - self.lo[s]
        f_lo = self.f_lo[s]
        k = self.k[s]
        return f_lo + k * d, self.v_lo[s] + d * (f_lo + 0.5 * k * d), k

    def peak_for_energy(self, e: float) -> float:
        """Inverse of ``V`` on ``e > 0`` (m), the cancellation-free root per segment."""
        s = bisect_left(self.v_bp, e)
        r = e - self.v_lo[s]
        f_lo = self.f_lo[s]
        k = self.k[s]
        den = f_lo + math.sqrt(f_lo * f_lo + 2.0 * k * r)
        if den == 0.0:
            # f_lo = 0 and k r below the smallest double: the plain root does not underflow
            return self.lo[s] + math.sqrt(2.0 * r / k)
        return self.lo[s] + 2.0 * r / den


def _next_peak(
    law: _Law, w: float, v: float, f_w: float, x: float, dsum: float
) -> tuple[float, float]:
    """Solve ``V(w2) + dsum F((w + w2)/2) = (1 - x) V(w)`` for ``w2``; return it and ``F(wbar)``.

    ``v = V(w)`` and ``f_w = F(w)``. The left side increases with ``w2``. Without impact
    it is the inverse of ``V``. With impact, ``w_lo = V^{-1}((1 - x) V - dsum F(w))``
    bounds the root from below (``F(wbar) <= F(w)``); on the segments that hold ``w2``
    and ``wbar`` the equation is a quadratic, solved exactly and accepted when the root
    stays on them (nearly always: ``w2`` is within ``dsum`` of ``w_lo``); otherwise a
    safeguarded Newton iteration (bisection when a step leaves the bracket).
    """
    target = (1.0 - x) * v
    dead = law.w_dead
    if dsum == 0.0:
        if target <= 0.0:
            return dead, 0.0
        return law.peak_for_energy(target), 0.0
    f_dead = law.fv(0.5 * (w + dead))[0]
    if target - dsum * f_dead <= 0.0:
        # even a peak at w_dead leaves no energy: the motion in contact ends
        return dead, f_dead
    e0 = target - dsum * f_w
    w2 = law.peak_for_energy(e0) if e0 > 0.0 else dead
    b, lo_l, k_l, f_l, v_l = law.b, law.lo, law.k, law.f_lo, law.v_lo
    half_w = 0.5 * w
    for _ in range(3):
        s2 = bisect_left(b, w2)
        sb = bisect_left(b, half_w + 0.5 * w2)
        lo2, lob, kb = lo_l[s2], lo_l[sb], k_l[sb]
        c0 = v_l[s2] + dsum * (f_l[sb] + kb * (half_w + 0.5 * lo2 - lob)) - target
        bq = f_l[s2] + 0.5 * dsum * kb
        root = bq * bq - 2.0 * k_l[s2] * c0
        if c0 > 0.0 or root < 0.0 or bq <= 0.0:
            break
        u = -2.0 * c0 / (bq + math.sqrt(root))
        cand = lo2 + u
        if bisect_left(b, cand) == s2 and bisect_left(b, half_w + 0.5 * cand) == sb:
            return cand, f_l[sb] + kb * (half_w + 0.5 * cand - lob)
        w2 = min(max(cand, w2), w)
    lo = max(dead, min(w2, law.peak_for_energy(e0) if e0 > 0.0 else dead))
    hi = w
    w2 = lo
    for _ in range(_NEWTON_MAX):
        f_bar, _, k_bar = law.fv(half_w + 0.5 * w2)
        f2, v2, _ = law.fv(w2)
        g = v2 + dsum * f_bar - target
        if g == 0.0:
            break
        if g < 0.0:
            lo = w2
        else:
            hi = w2
        slope = f2 + 0.5 * dsum * k_bar
        w_new = w2 - g / slope if slope > 0.0 else math.inf
        if not lo <= w_new <= hi:
            w_new = 0.5 * (lo + hi)
        if abs(w_new - w2) <= 4e-16 * w:
            w2 = w_new
            break
        w2 = w_new
    return w2, law.fv(half_w + 0.5 * w2)[0]


def step_decay(
    inp: ModeDecayInput,
    peak0: float,
    *,
    cycles: int,
    t_end: float | None = None,
    peak_floor: float | None = None,
) -> Decay:
    r"""Free decay of one mode with many joints, cycle by cycle (docs/theory.md §R2.4-6).

    .. math::

        f^i = 1/T(W^{i-1}), \qquad t^i = t^{i-1} + 1/f^i, \qquad
        V(W^i) = (1 - \xi^i)\, V(W^{i-1}),

        \xi^i = \frac{4}{V(W^{i-1})} \sum_{j:\, W^{i-1} > \varepsilon_{ref,j}}
            \left[E_{FL,j}(a_j) + E_{FLg,j}
            + \tfrac14 F(\bar W)\, \tau_j \frac{C_{ref,j}}{f^i}\right]
            + \xi_{SL}, \qquad a_j = W^{i-1} - \varepsilon_{ref,j}

    See the module docstring for every reading (Eqs. 23/25, 28, 32, 35, 37).

    Parameters
    ----------
    inp : ModeDecayInput
    peak0 : float
        Initial peak of the reference DOF (m), where the force law stores energy
        (``V(peak0) > 0``).
    cycles : int
        Maximum number of cycles (>= 1).
    t_end : float, optional
        Stop after the first cycle that ends at or after ``t_end`` (s).
    peak_floor : float, optional
        Stop after the first cycle that ends with a peak ``<= peak_floor`` (m).

    Returns
    -------
    Decay

    Raises
    ------
    InputError
        A bad argument (``item`` names it), or a peak that stores no energy.

    Notes
    -----
    Cost: ``O(cycles x joints)`` with numpy over the joints in contact per cycle, plus
    one exact period per cycle; measured in ``benchmarks/bench_decay.py``.

    Examples
    --------
    One pin, floating freely (``k0 = 0``), impact only: the peak falls by ``C_ref / f``
    per cycle.

    >>> from jointnet.decay.force_law import force_law
    >>> from jointnet.decay.inputs import JointDecayInput, Impact
    >>> law = force_law([1e-3], [0.0, 4000.0], 1.0)
    >>> pin = JointDecayInput("pin", 1e-3, 1e-3, impact=Impact(1.0, 10.0, 15.0, 0.0))
    >>> d = step_decay(ModeDecayInput(law, [pin]), 5e-3, cycles=1000)
    >>> d.n_cycles, d.stop_reason, round(float(d.peak_m[0]), 9)
    (3, 'ended', 0.003695749)
    >>> round(float(d.switch_t_s[0]), 6)  # the pin stops making contact (s)
    0.38578
    """
    w0, max_cycles, t_stop, w_stop, law = _start(inp, peak0, cycles, t_end, peak_floor)
    sc, cs = inp._sc, inp._cs
    sv_idx, sv_eps, sv_fn = inp._solved
    n_sv = sv_idx.size
    sorted_eps = inp.eps_ref[inp._order]
    grav_cum = np.concatenate(([0.0], np.cumsum(inp.gravity_loss_j[inp._order]))).tolist()
    imp_idx, imp_eps_l, imp_cum = _impact_order(inp)
    has_imp = imp_idx.size > 0
    has_tab = inp._tab.index.size > 0
    crossings: list[tuple[int, int, float]] = []
    sc_eps_l, cs_eps_l, sv_eps_l = sc.eps_ref.tolist(), cs.eps_ref.tolist(), sv_eps.tolist()
    sorted_eps_l = sorted_eps.tolist()
    xi_sl = inp.xi_sl
    plaw = inp.law
    cs_slices: dict[int, _ConstrictedGroup] = {}  # the first n constricted joints, by n
    fields = ("mu", "b", "h", "n", "E", "I", "l", "mpa", "fpa")
    cs_rows = [
        tuple(float(getattr(cs, f)[i]) for f in fields)
        for i in range(min(_SCALAR_MAX, cs.eps_ref.size))
    ]

    w_start: list[float] = []
    w_end: list[float] = []
    f_l: list[float] = []
    v_l: list[float] = []
    fbar_l: list[float] = []
    sv_rows: list[list[float]] = []
    w = w0
    t = 0.0
    ended = False
    stop_reason = "max_cycles"
    # the frequency is needed inside the loop only by impact (C/f) and a time limit;
    # otherwise all periods are computed after the loop in one vectorised call
    freq_inside = has_imp or t_end is not None
    f = math.nan
    mp = inp._period
    for i in range(max_cycles):
        f_w, v, _ = law.fv(w)
        if freq_inside:
            f = 1.0 / (period_scalar(plaw, w) * (1.0 if mp is None else mp.at(w)))
            t += 1.0 / f
        e_fr = 0.0
        n = bisect_left(sc_eps_l, w)
        if n:
            a = w - sc.eps_ref[:n]
            e_fr += float(np.dot(sc.c2[:n], a * a))
        n = bisect_left(cs_eps_l, w)
        if n:
            if n <= _SCALAR_MAX:
                e_fr += math.fsum(
                    _constricted_loss_scalar(w - cs_eps_l[i], cs_rows[i]) for i in range(n)
                )
            else:
                if n not in cs_slices:
                    cs_slices[n] = _slice(cs, n)
                e_fr += float(_constricted_loss(w - cs.eps_ref[:n], cs_slices[n]).sum())
        if n_sv:
            row = [
                fn(w - e) * (w - e) ** 2 if w > e else 0.0
                for fn, e in zip(sv_fn, sv_eps_l, strict=True)
            ]
            sv_rows.append(row)
            e_fr += math.fsum(row)
        e_g = grav_cum[bisect_left(sorted_eps_l, w)]
        x = 4.0 * (e_fr + e_g) / v + xi_sl
        dsum = 0.0
        stop_at = -1.0
        if has_imp:
            n = bisect_left(imp_eps_l, w)
            if n:
                if has_tab:
                    dk = inp.impact_drop_at(np.array([w]), np.array([f]))[0, imp_idx[:n]]
                    cum = np.concatenate(([0.0], np.cumsum(dk))).tolist()
                else:
                    cum = [c / f for c in imp_cum[: n + 1]]
                dsum, stop_at = _impact_drop(w, n, cum, imp_eps_l, i, crossings)
        w2, f_bar = _next_peak(law, w, v, f_w, x, dsum)
        # the inverse of V may return w itself plus an ulp when nothing is lost
        w2 = min(w2, w)
        if 0.0 < w2 - stop_at <= 8.0 * math.ulp(stop_at):
            # the drop ended on a joint's contact point and nothing else was lost: a peak
            # an ulp above it is that point (else the joint would count as in contact for
            # one more cycle on rounding alone)
            w2 = stop_at
        w_start.append(w)
        w_end.append(w2)
        f_l.append(f)
        v_l.append(v)
        fbar_l.append(f_bar)
        if w2 - law.w_dead <= 8.0 * math.ulp(w):
            # within rounding of the dead point: the overshoot is not representable
            w2 = law.w_dead
            w_end[-1] = w2
        w = w2
        if w2 <= law.w_dead and law.fv(w2)[1] <= 0.0:
            ended, stop_reason = True, "ended"
            break
        if i + 1 == cycles:
            stop_reason = "cycles"
            break
        if t >= t_stop:
            stop_reason = "t_end"
            break
        if w2 <= w_stop:
            stop_reason = "peak_floor"
            break
        if x == 0.0 and dsum == 0.0:
            stop_reason = "no_loss"
            break

    ws = np.array(w_start)
    f_arr = np.array(f_l) if freq_inside else 1.0 / inp.period_s(ws)
    tau = (
        np.array([c[0] for c in crossings], dtype=int),
        imp_idx[[c[1] for c in crossings]],
        np.array([c[2] for c in crossings], dtype=float),
    )
    return _assemble(
        inp, w0, ws, np.array(w_end), f_arr, np.array(v_l),
        np.array(fbar_l), np.array(sv_rows).reshape(len(w_start), n_sv), tau, ended,
        stop_reason,
    )  # fmt: skip


def _start(
    inp: ModeDecayInput, peak0, cycles, t_end, peak_floor
) -> tuple[float, int, float, float, _Law]:
    """:func:`step_decay`'s arguments checked: the initial peak (m), the cycle limit,
    the stopping time (s) and peak (m) (``inf`` and ``-inf`` when not given) and the
    plain-float force law, which must store energy at the initial peak."""
    if not isinstance(inp, ModeDecayInput):
        raise InputError("must be a ModeDecayInput", item="inp")
    w0 = _num(peak0, "peak0", strict=True)
    if isinstance(cycles, bool) or not isinstance(cycles, int | np.integer) or cycles < 1:
        raise InputError(f"must be a positive integer, got {cycles!r}", item="cycles")
    max_cycles = min(int(cycles), _MAX_CYCLES)
    t_stop = math.inf if t_end is None else _num(t_end, "t_end")
    w_stop = -math.inf if peak_floor is None else _num(peak_floor, "peak_floor")
    law = _Law(inp.law)
    if not law.fv(w0)[1] > 0.0:
        raise InputError(
            f"the initial peak ({w0:g} m) stores no energy: it lies inside the clearances "
            f"of a mechanism (V = 0 up to {law.w_dead:g} m); give a larger amplitude",
            item="peak0",
        )
    return w0, max_cycles, t_stop, w_stop, law


def _impact_order(inp: ModeDecayInput) -> tuple[np.ndarray, list[float], list[float]]:
    """The joints that lose by impact (Eq. 28 or a measured table), by ascending
    ``eps_ref``: their indices, their ``eps_ref`` (m) and the cumulative sums of their
    ``C_ref`` (m/s) from 0 (the Eq. 28 rate with the first ``n`` in contact)."""
    imp_sel = inp.impact_gradient_ref > 0
    imp_sel[inp._tab.index] = True
    imp_idx = np.flatnonzero(imp_sel)
    imp_idx = imp_idx[np.argsort(inp.eps_ref[imp_idx], kind="stable")]
    imp_cum = np.concatenate(([0.0], np.cumsum(inp.impact_gradient_ref[imp_idx]))).tolist()
    return imp_idx, inp.eps_ref[imp_idx].tolist(), imp_cum


def _impact_drop(
    w: float, n: int, cum: list[float], imp_eps: list[float], i: int,
    crossings: list[tuple[int, int, float]],
) -> tuple[float, float]:
    """The impact drop of cycle ``i`` from the peak ``w`` (m): ``(dsum, stop_at)``.

    The peak falls at the rate ``cum[k]`` per cycle (m; ``sum D_j``, ``C_j / f`` or the
    measured ``D_j(w)``, of the ``k`` joints still in contact, the first ``n`` of
    ``imp_eps`` at the start); a joint stops adding when the peak reaches its
    ``eps_ref`` after the fraction ``tau_j < 1`` of the cycle, appended to
    ``crossings`` as ``(i, k, tau)`` for the per-joint shares. ``dsum`` is the drop (m),
    ``stop_at`` the last contact point reached (m), -1 when none.
    """
    stop_at = -1.0
    w_cur, used, k = w, 0.0, n
    while k:
        rate = cum[k]
        if rate <= 0.0:
            break  # the joints still in contact lose nothing at this peak
        e = imp_eps[k - 1]
        need = (w_cur - e) / rate
        if used + need >= 1.0:
            w_cur -= rate * (1.0 - used)
            break
        # the elapsed fraction itself, not 1 - remainder: it may be tiny
        used += need
        w_cur = stop_at = e
        k -= 1
        crossings.append((i, k, used))
    return w - w_cur, stop_at


def _readonly(arr: np.ndarray) -> np.ndarray:
    """Mark an array this module owns read-only, without the copy of ``frozen_array``."""
    arr.setflags(write=False)
    return arr


def _slice(g: _ConstrictedGroup, n: int) -> _ConstrictedGroup:
    """The first ``n`` joints of a group (ascending ``eps_ref``)."""
    return _ConstrictedGroup(*(getattr(g, f)[:n] for f in g.__dataclass_fields__))


def _assemble(
    inp: ModeDecayInput,
    w0: float,
    ws: np.ndarray,
    we: np.ndarray,
    f: np.ndarray,
    v: np.ndarray,
    fbar: np.ndarray,
    sv_rows: np.ndarray,
    tau: tuple[np.ndarray, np.ndarray, np.ndarray],
    ended: bool,
    stop_reason: str,
) -> Decay:
    """Per-joint arrays in one vectorised pass over (cycles x joints).

    Three (cycles x joints) float buffers are allocated and updated in place (the
    cost at 10^4 x 500 is their first touch, not the arithmetic).
    """
    nc, nj = ws.size, inp.n_joints
    eref = inp.eps_ref
    # overshoot of every joint at every cycle start; -inf for joints never closed
    a = np.subtract(ws[:, None], eref[None, :])
    contact = a > 0
    np.maximum(a, 0.0, out=a)
    sc, cs = inp._sc, inp._cs
    c2 = np.zeros(nj)
    c2[sc.index] = sc.c2
    xi_joint = np.multiply(a, a)
    xi_joint *= c2
    if cs.index.size:
        xi_joint[:, cs.index] = _constricted_loss(a[:, cs.index], cs)
    if sv_rows.shape[1]:
        xi_joint[:, inp._solved[0]] = sv_rows
    scale = 4.0 / v
    # energy per joint over the run: sum over cycles of the quarter-cycle loss times 4
    energy = {"friction": 4.0 * xi_joint.sum(axis=0)}
    xi_joint *= scale[:, None]
    xi_fr = xi_joint.sum(axis=1)
    g = inp.gravity_loss_j
    xi_gr = (contact @ g) * scale
    energy["gravity"] = 4.0 * g * contact.sum(axis=0)
    if np.any(g > 0):
        xi_joint += np.where(contact, g, 0.0) * scale[:, None]
    xi_im = np.zeros(nc)
    energy["impact"] = np.zeros(nj)
    if inp.has_impact:
        # D_j = tau_j C_ref / f (or tau_j times the measured drop) in contact: tau_j = 1
        # except in the cycle where the impact drop takes the peak to the joint's eps_ref
        d = inp.impact_drop_at(ws, f)
        d *= contact
        ci, cj, ct = tau
        d[ci, cj] *= ct
        energy["impact"] = fbar @ d
        w_im = 0.25 * fbar * scale
        xi_im = d.sum(axis=1) * w_im
        d *= w_im[:, None]
        xi_joint += d
    by_mech = {
        "friction": xi_fr,
        "impact": xi_im,
        "gravity": xi_gr,
        "structural": np.full(nc, inp.xi_sl),
    }
    xi = xi_fr + xi_im + xi_gr + inp.xi_sl
    t_end = np.cumsum(1.0 / f)
    t_start = np.concatenate(([0.0], t_end[:-1]))

    # a: distance beyond the largest eps_ref below the end peak (the law's breakpoints
    # are the joints' eps_ref times slack_scale)
    b = inp.law.breakpoints / inp.slack_scale  # exact for the default scale 1
    s = np.searchsorted(b, we, side="left")
    below = np.concatenate(([0.0], b))[s]
    a_m = np.where(s > 0, we - below, 0.0)

    ratio = we / ws
    with np.errstate(divide="ignore"):
        delta_exact = -np.log(ratio)

    # mode switch: the first cycle whose end peak is at or below eps_ref (peaks fall)
    switch_cycle = np.zeros(nj, dtype=int)
    switch_t = np.full(nj, np.nan)
    if nc:
        first = np.searchsorted(-we, -eref, side="left")  # first i with we[i] <= eref
        hit = (eref < w0) & (first < nc)
        i = first[hit]
        frac = (ws[i] - eref[hit]) / (ws[i] - we[i])
        switch_t[hit] = t_start[i] + (t_end[i] - t_start[i]) * frac
        switch_cycle[hit] = i + 1

    return Decay(
        mode=inp.mode,
        joint_names=inp.names,
        eps_ref=inp.eps_ref,
        peak0=w0,
        f_contact_hz=inp.f_contact_hz,
        f_floating_hz=inp.f_floating_hz,
        cycle=frozen_array(np.arange(1, nc + 1), dtype=int),
        t_s=frozen_array(t_end),
        peak_m=frozen_array(we),
        a_m=frozen_array(a_m),
        freq_hz=frozen_array(f),
        xi=frozen_array(xi),
        xi_joint=_readonly(xi_joint),
        xi_mechanism=MappingProxyType({k: frozen_array(val) for k, val in by_mech.items()}),
        energy_joint=MappingProxyType({k: frozen_array(val) for k, val in energy.items()}),
        delta_paper=frozen_array(1.0 - ratio),
        delta_exact=frozen_array(delta_exact),
        contact=_readonly(contact),
        switch_t_s=frozen_array(switch_t),
        switch_cycle=frozen_array(switch_cycle, dtype=int),
        n_cycles=nc,
        ended=ended,
        stop_reason=stop_reason,
    )
