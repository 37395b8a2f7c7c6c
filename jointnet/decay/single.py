"""Cycle-by-cycle free decay of a single joint: the paper's Sec. II.E, steps 1-4.

One cycle ``i`` (from amplitude ``a^{i-1}`` to ``a^i``):

1. frequency ``f^i`` from Eq. (2) at ``a^{i-1}`` (the paper's step 2), and
   ``t^i = t^{i-1} + 1/f^i``;
2. loss factor (Eq. 33 with the gravity and structural terms of Sec. III): friction
   (Eqs. 17, 23/25, with ``M0`` and ``P`` proportional to ``a^{i-1}``), gravity friction
   (Eq. 37) and structural damping evaluated at ``a^{i-1}``; impact (Eq. 32) at the
   mean amplitude ``(a^{i-1} + a^i)/2`` as Eq. (32) defines it;
3. ``a^i = sqrt(1 - xi) a^{i-1}`` (Eq. 35) and the decrement (Eq. 36).

Because Eq. (32) uses the mean amplitude, step 2-3 is implicit in ``u = a^i/a^{i-1}``.
With ``s = sum C / (f a^{i-1})`` over the impact mechanisms and ``x`` the other loss
factors it is the quadratic ``1 - u^2 = x + s (1 + u)``, solved in closed form:
``u = 2 (1 - s - x) / (s + sqrt((2 - s)^2 - 4 x))`` (the stable root), and the motion in
contact ends (``u = 0``) when ``x + s >= 1``. With impact only this gives exactly
``a^{i-1} - a^i = C / f^i`` (Eq. 29), the linear envelope of Eq. (27).

The per-cycle work is a few plain-float operations (``math``, no numpy), so 1,000
cycles take about a millisecond; a friction mechanism whose effective length is
solved from Eq. (21) each cycle costs about 0.1 ms per cycle more.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from jointnet._deprecated import renamed
from jointnet.decay.mechanisms import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    Mechanism,
    SmallClearanceFriction,
    _num,
)
from jointnet.errors import InputError
from jointnet.laws.transition import transition_frequency_scalar
from jointnet.model import frozen_array

__all__ = [
    "ConstrictedFriction",
    "SmallClearanceFriction",
    "GravityFriction",
    "Impact",
    "SingleJointDecay",
    "predict_single_joint",
    "decay_time",
]

_MAX_CYCLES = 1_000_000


@dataclass(frozen=True)
class SingleJointDecay:
    """Result of :func:`predict_single_joint`: arrays with one entry per cycle.

    Entry ``i`` describes cycle ``i + 1``: it starts at amplitude ``a_m[i-1]``
    (``a0`` for the first) and ends at ``a_m[i]``. The names are the glossary's, as in
    :class:`jointnet.decay.cycle_stepper.Decay` and the CSV columns; the old ones (``t``,
    ``peak``, ``a``, ``xi_by_mechanism``, ``delta_paper``, ``delta_exact``) still read,
    with a ``DeprecationWarning``, for one release.

    Attributes
    ----------
    clearance : float
        Half clearance ``eps`` (m).
    a0, peak0 : float
        Initial overshoot and peak displacement (m), ``peak0 = a0 + eps``.
    cycle : ndarray, shape (n_cycles,)
        Cycle numbers 1..n_cycles.
    t_s : ndarray, shape (n_cycles,)
        Time at the end of each cycle (s), ``t^i = t^{i-1} + 1/f^i``.
    peak_m : ndarray, shape (n_cycles,)
        Peak displacement at the end of each cycle (m), ``a + eps``.
    a_m : ndarray, shape (n_cycles,)
        Overshoot beyond the clearance at the end of each cycle (m).
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle (Hz), Eq. (2) at the cycle's starting amplitude (times
        the frequency ratio of any impact amplitude law, at the cycle's mean amplitude).
    xi : ndarray, shape (n_cycles,)
        Total loss factor of each cycle (-); >= 1 only on a last cycle that ended the
        motion.
    xi_mechanism : Mapping[str, ndarray]
        Loss factor of each mechanism (by its ``name``), shape (n_cycles,) each; they
        sum to ``xi``. ``"structural"`` holds ``xi_SL``.
    delta_a_paper, delta_a_exact : ndarray, shape (n_cycles,)
        Decrement of the overshoot ``a``, ``1 - a^i/a^{i-1}`` and ``ln(a^{i-1}/a^i)``
        (Eq. 36); on a cycle that ended the motion they are 1 and ``inf``. (The
        structure's ``delta_paper, delta_exact`` are those of the peak.)
    n_cycles : int
        Number of cycles computed.
    ended : bool
        True when the motion in contact ended (``xi >= 1`` on the last cycle, ``a = 0``).
        Motion floating inside the clearance after that is outside the model.
    stop_reason : str
        ``"ended"``, ``"n_cycles"``, ``"t_end"``, ``"a_floor"`` or ``"max_cycles"``.
    """

    clearance: float
    a0: float
    peak0: float
    cycle: np.ndarray
    t_s: np.ndarray
    peak_m: np.ndarray
    a_m: np.ndarray
    freq_hz: np.ndarray
    xi: np.ndarray
    xi_mechanism: Mapping[str, np.ndarray] = field(repr=False)
    delta_a_paper: np.ndarray
    delta_a_exact: np.ndarray
    n_cycles: int
    ended: bool
    stop_reason: str

    # the names before the glossary's, for one release
    t = renamed("t_s")
    peak = renamed("peak_m")
    a = renamed("a_m")
    xi_by_mechanism = renamed("xi_mechanism")
    delta_paper = renamed("delta_a_paper")
    delta_exact = renamed("delta_a_exact")


def _next_ratio(x: float, s: float, xi_m: float) -> float:
    """Stable root ``u = a^i / a^{i-1}`` of ``1 - u^2 = x + s (1 + u) + xi_m (1 + u)^2 / 4``.

    0 when the motion in contact ends (no root in (0, 1]).
    """
    if x + s + 0.25 * xi_m >= 1.0:
        return 0.0
    if xi_m == 0.0:
        return 2.0 * (1.0 - s - x) / (s + math.sqrt((2.0 - s) ** 2 - 4.0 * x))
    A = 1.0 + 0.25 * xi_m
    B = 0.5 * xi_m + s
    c = 1.0 - x - s - 0.25 * xi_m
    return 2.0 * c / (B + math.sqrt(B * B + 4.0 * A * c))


def _bilinear_energy(a: float, eps: float, k0: float, k1: float) -> float:
    """Potential of Eq. (1)'s bilinear spring at the peak ``eps + a`` (J per unit k)."""
    w = eps + a
    return 0.5 * k0 * w * w + 0.5 * (k1 - k0) * a * a


def _next_ratio_bilinear(x: float, s: float, a: float, eps: float, k0: float, k1: float) -> float:
    """``u = a^i / a^{i-1}`` from the energy balance of the bilinear spring.

    ``V(a^i) + d F(eps + (a^{i-1} + a^i)/2) = (1 - x) V(a^{i-1})``, ``d = s a^{i-1}`` the
    impact drop (Eq. 29) and ``F(eps + a) = k0 eps + k1 a``: a quadratic in ``a^i``,
    solved in its stable form; 0 when no overshoot is left (the motion in contact ends).
    With ``k0 = 0`` it is :func:`_next_ratio`'s ``1 - u^2 = x + s (1 + u)``.
    """
    d = s * a
    A = 0.5 * k1
    B = k0 * eps + 0.5 * d * k1
    C = (
        0.5 * k0 * eps * eps
        + d * (k0 * eps + 0.5 * k1 * a)
        - (1.0 - x) * _bilinear_energy(a, eps, k0, k1)
    )
    if C >= 0.0:
        return 0.0
    return -2.0 * C / (B + math.sqrt(B * B - 4.0 * A * C)) / a


def predict_single_joint(
    clearance: float,
    f0: float,
    f1: float,
    stiffness: float,
    *,
    peak: float | None = None,
    a0: float | None = None,
    mechanisms: Sequence[Mechanism] = (),
    delta_sl: float = 0.0,
    n_cycles: int | None = None,
    t_end: float | None = None,
    a_floor: float | None = None,
    structural_at_mean: bool = False,
    energy: str = "paper",
) -> SingleJointDecay:
    r"""Free decay of one joint, cycle by cycle (Sec. II.E, steps 1-4).

    .. math::

        f^i = f(\varepsilon, a^{i-1}) \ \text{(Eq. 2)}, \quad t^i = t^{i-1} + 1/f^i,
        \quad a^i = \sqrt{1 - \xi^i}\, a^{i-1} \ \text{(Eq. 35)},

        \xi^i = \frac{4 (E_{FL} + E_{RL} + E_{FLg})}{k (a^{i-1})^2 / 2} + \xi_{SL},
        \qquad E_{RL} = \frac{k C}{4 f^i}\, \frac{a^{i-1} + a^i}{2}

    The implicit impact term is solved exactly (see the module docstring).

    Parameters
    ----------
    clearance : float
        Half clearance ``eps`` (m or rad), >= 0.
    f0, f1 : float
        Noncontact and contact frequencies (Hz); ``f0 >= 0``, ``f1 > 0``.
    stiffness : float
        Equivalent stiffness ``k`` in the amplitude coordinate (N/m), ``E_I = k a^2/2``.
    peak : float, optional
        Initial peak displacement (m), > ``clearance``; then ``a0 = peak - clearance``.
    a0 : float, optional
        Initial overshoot beyond the clearance (m), > 0. Give exactly one of ``peak``
        and ``a0``.
    mechanisms : sequence
        Loss mechanisms (:class:`ConstrictedFriction`, :class:`SmallClearanceFriction`,
        :class:`GravityFriction`, :class:`Impact`), with distinct names.
    delta_sl : float
        Structural decrement (-), ``xi_SL = 1 - (1 - delta_sl)^2``.
    n_cycles : int, optional
        Stop after this many cycles.
    t_end : float, optional
        Stop after the first cycle that ends at or after ``t_end`` (s).
    a_floor : float, optional
        Stop after the first cycle that ends with ``a <= a_floor`` (m).
    structural_at_mean : bool
        False (default, the paper's Eqs. 33-35): ``xi_SL`` is a fraction of the
        cycle's starting energy. True: the structural loss is taken at the cycle's mean
        amplitude, as Eq. (32) takes the impact loss (docs/theory.md),

        .. math::

            1 - u^2 = x + s (1 + u) + \xi'_{SL} \frac{(1 + u)^2}{4}, \qquad
            \xi'_{SL} = \frac{4 \delta_{SL}}{2 - \delta_{SL}}

        (``xi'_SL`` makes a structural-only decay lose exactly ``delta_SL`` per
        cycle); with impact it gives ``a^{i-1} - a^i = C/f + d_m a_mean``,
        ``d_m = 2 delta_SL / (2 - delta_SL)``: the two losses additive at the mean
        amplitude, as the two-tip simulation with viscous damping shows. Matters when
        the impact removes a large part of the amplitude per cycle.
    energy : {"paper", "bilinear"}
        The energy ``E_I`` the loss factors are fractions of. ``"paper"`` (default,
        Eqs. 33-35): ``k a^2 / 2`` of the overshoot. ``"bilinear"``: the potential of
        Eq. (1)'s bilinear spring at the peak ``w = eps + a``,
        ``k0 w^2 / 2 + (k - k0) a^2 / 2`` with ``k0 = k (f0/f1)^2`` (docs/theory.md §R2.5, the
        reading of :mod:`jointnet.decay.cycle_stepper`), and the next peak from the energy
        balance ``V(a^i) + (C/f) F(eps + a_mean) = (1 - x) V(a^{i-1})``. The two are the
        same when ``f0 = 0``; when ``f0 > 0`` the paper's ``k a^2 / 2`` leaves out the
        energy the floating state stores (``k0 w^2 / 2``), which structural damping acts on
        too. Not with ``structural_at_mean``.

    Returns
    -------
    SingleJointDecay

    Raises
    ------
    InputError
        For a bad argument (``item`` names it), or when no stopping rule is given.

    Notes
    -----
    Cost: O(1) plain-float work per cycle. At most 1,000,000 cycles are computed.

    Examples
    --------
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-3, n_cycles=100,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> d.n_cycles, d.ended
    (1, True)
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-2, n_cycles=100,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> d.n_cycles, round(float(d.a_m[0]), 9)
    (9, 0.008867417)
    """
    eps = _num(clearance, "clearance")
    f0_ = _num(f0, "f0")
    f1_ = _num(f1, "f1", strict=True)
    k = _num(stiffness, "stiffness", strict=True)
    if (peak is None) == (a0 is None):
        raise InputError("give exactly one of peak and a0", item="peak")
    if peak is not None:
        pk = _num(peak, "peak")
        if not pk > eps:
            raise InputError(
                f"the peak ({pk:g}) must exceed the clearance ({eps:g}): the joint must be "
                "in contact to decay by the paper's laws",
                item="peak",
            )
        amp0 = pk - eps
    else:
        amp0 = _num(a0, "a0", strict=True)
    xi_sl_d = _num(delta_sl, "delta_sl")
    if xi_sl_d > 1.0:
        raise InputError(f"must lie in [0, 1], got {xi_sl_d!r}", item="delta_sl")
    xi_sl = 1.0 - (1.0 - xi_sl_d) ** 2
    if not isinstance(structural_at_mean, bool):
        raise InputError("must be true or false", item="structural_at_mean")
    # at the mean amplitude: xi_m (1 + u)^2 / 4 in place of xi_sl (see the docstring)
    xi_m = 4.0 * xi_sl_d / (2.0 - xi_sl_d) if structural_at_mean else 0.0
    x_sl = 0.0 if structural_at_mean else xi_sl
    if energy not in ("paper", "bilinear"):
        raise InputError(f"must be 'paper' or 'bilinear', got {energy!r}", item="energy")
    bilinear = energy == "bilinear"
    if bilinear and structural_at_mean:
        raise InputError("'bilinear' energy does not combine with structural_at_mean",
                         item="energy")  # fmt: skip
    k0 = k * (f0_ / f1_) ** 2
    if n_cycles is None and t_end is None and a_floor is None:
        raise InputError("give a stopping rule: n_cycles, t_end or a_floor", item="n_cycles")
    if n_cycles is not None:
        if isinstance(n_cycles, bool) or not isinstance(n_cycles, int | np.integer) or n_cycles < 1:
            raise InputError(f"must be a positive integer, got {n_cycles!r}", item="n_cycles")
    max_cycles = min(int(n_cycles), _MAX_CYCLES) if n_cycles is not None else _MAX_CYCLES
    t_stop = math.inf if t_end is None else _num(t_end, "t_end")
    a_stop = -math.inf if a_floor is None else _num(a_floor, "a_floor")

    names: list[str] = []
    loss_fns: list[Callable[[float], float]] = []
    gradients: list[float] = []
    impact_names: list[str] = []
    amp_fns: list[tuple[int, Callable[[float, float], float], Callable[[float, float], float]]]
    amp_fns = []
    for mech in mechanisms:
        if not isinstance(
            mech, ConstrictedFriction | SmallClearanceFriction | GravityFriction | Impact
        ):
            raise InputError(f"not a loss mechanism: {mech!r}", item="mechanisms")
        if mech.name in names or mech.name in impact_names or mech.name == "structural":
            raise InputError(f"duplicate mechanism name {mech.name!r}", item="mechanisms")
        if isinstance(mech, Impact):
            fns = mech._amplitude_fns()
            if fns is not None:
                if not eps > 0.0:
                    raise InputError("the amplitude law needs a clearance > 0", item="clearance")
                amp_fns.append((len(gradients), fns[0], fns[1]))
            impact_names.append(mech.name)
            gradients.append(0.0 if fns is not None else mech.gradient(eps))
        else:
            names.append(mech.name)
            loss_fns.append(mech._xi_fn(k))

    n_other = len(loss_fns)
    n_imp = len(gradients)
    c_total = math.fsum(gradients)
    t_l: list[float] = []
    a_l: list[float] = []
    f_l: list[float] = []
    xi_l: list[float] = []
    dp_l: list[float] = []
    de_l: list[float] = []
    other_l: list[list[float]] = [[] for _ in range(n_other)]
    imp_l: list[list[float]] = [[] for _ in range(n_imp)]

    a = amp0
    t = 0.0
    ended = False
    stop_reason = "max_cycles"
    grad_i = list(gradients)
    for i in range(max_cycles):
        f = f_eq2 = transition_frequency_scalar(f0_, f1_, eps, a)
        parts = [fn(a) for fn in loss_fns]
        if bilinear:
            # the laws' fractions of k a^2 / 2, re-expressed as fractions of V
            v_ratio = 0.5 * k * a * a / _bilinear_energy(a, eps, k0, k)
            parts = [p * v_ratio for p in parts]
        x = math.fsum(parts) + x_sl
        s = c_total / (f * a)
        u = _next_ratio_bilinear(x, s, a, eps, k0, k) if bilinear else _next_ratio(x, s, xi_m)
        if amp_fns:
            # The amplitude law is evaluated at the cycle's mean peak (as Eq. 32 takes
            # the mean amplitude); the mean depends on the cycle's end, so iterate. The
            # decrement changes slowly with a: 4 passes converge to ~1e-8 relative.
            for _ in range(4):
                a_mean = 0.5 * a * (1.0 + u)
                f = f_eq2
                for _j, _da, ratio in amp_fns:
                    f *= ratio(a_mean, eps)
                for j, da, _r in amp_fns:
                    grad_i[j] = f * da(a_mean, eps)
                s = math.fsum(grad_i) / (f * a)
                if bilinear:
                    u = _next_ratio_bilinear(x, s, a, eps, k0, k)
                else:
                    u = _next_ratio(x, s, xi_m)
                if u == 0.0:
                    break
        t += 1.0 / f
        for j in range(n_other):
            other_l[j].append(parts[j])
        if bilinear:
            # the impact's share of V: (C_j / f) F(eps + a_mean) / V(a)
            imp_scale = (k0 * eps + 0.5 * k * a * (1.0 + u)) / _bilinear_energy(a, eps, k0, k)
            for j in range(n_imp):
                imp_l[j].append(grad_i[j] / f * imp_scale)
            xi_l.append(x + s * a * imp_scale)
        else:
            for j in range(n_imp):
                imp_l[j].append(grad_i[j] / (f * a) * (1.0 + u))
            xi_l.append(x + s * (1.0 + u) + xi_m * (1.0 + u) ** 2 / 4.0)
        a = u * a
        t_l.append(t)
        a_l.append(a)
        f_l.append(f)
        dp_l.append(1.0 - u)
        de_l.append(-math.log(u) if u > 0.0 else math.inf)
        if u == 0.0:
            ended, stop_reason = True, "ended"
            break
        if i + 1 == n_cycles:
            stop_reason = "n_cycles"
            break
        if t >= t_stop:
            stop_reason = "t_end"
            break
        if a <= a_stop:
            stop_reason = "a_floor"
            break

    by_mech = {name: frozen_array(v) for name, v in zip(names, other_l, strict=True)}
    by_mech.update({name: frozen_array(v) for name, v in zip(impact_names, imp_l, strict=True)})
    if structural_at_mean:
        u_l = 1.0 - np.asarray(dp_l)
        by_mech["structural"] = frozen_array(xi_m * (1.0 + u_l) ** 2 / 4.0)
    else:
        by_mech["structural"] = frozen_array(np.full(len(a_l), xi_sl))
    a_arr = frozen_array(a_l)
    return SingleJointDecay(
        clearance=eps,
        a0=amp0,
        peak0=amp0 + eps,
        cycle=frozen_array(np.arange(1, len(a_l) + 1), dtype=int),
        t_s=frozen_array(t_l),
        peak_m=frozen_array(a_arr + eps),
        a_m=a_arr,
        freq_hz=frozen_array(f_l),
        xi=frozen_array(xi_l),
        xi_mechanism=MappingProxyType(by_mech),
        delta_a_paper=frozen_array(dp_l),
        delta_a_exact=frozen_array(de_l),
        n_cycles=len(a_l),
        ended=ended,
        stop_reason=stop_reason,
    )


def decay_time(decay: SingleJointDecay, fraction: float, *, quantity: str = "peak") -> float:
    r"""Time for the peak (or the overshoot ``a``) to fall to a fraction of its start value.

    .. math:: t_\phi = \min\{t : y(t) \le \phi\, y(0)\}

    Linear interpolation between the cycle end points ``(0, y0), (t^1, y^1), ...``; the
    envelope of impact decay is linear (Eq. 27), so there the interpolation is exact.

    Parameters
    ----------
    decay : SingleJointDecay
        A result of :func:`predict_single_joint`.
    fraction : float
        Target fraction of the initial value (-), in (0, 1].
    quantity : {"peak", "a"}
        Which envelope: the peak displacement or the overshoot.

    Returns
    -------
    float
        Time (s); ``nan`` when the envelope does not fall that far within the computed
        cycles (for ``"peak"`` it never falls below the clearance).

    Examples
    --------
    >>> d = predict_single_joint(1e-3, 10.0, 10.0, 1000.0, a0=1e-2, n_cycles=20,
    ...                          mechanisms=[Impact(1.0, 10.0, 15.0, 0.0)])
    >>> round(decay_time(d, 0.5, quantity="a"), 6)
    0.441469
    """
    if not isinstance(decay, SingleJointDecay):
        raise InputError("must be a SingleJointDecay", item="decay")
    phi = _num(fraction, "fraction", strict=True)
    if phi > 1.0:
        raise InputError(f"must lie in (0, 1], got {phi!r}", item="fraction")
    if quantity == "peak":
        y0, y = decay.peak0, decay.peak_m
    elif quantity == "a":
        y0, y = decay.a0, decay.a_m
    else:
        raise InputError(f'must be "peak" or "a", got {quantity!r}', item="quantity")
    target = phi * y0
    ys = np.concatenate(([y0], y))
    ts = np.concatenate(([0.0], decay.t_s))
    hit = np.nonzero(ys <= target)[0]
    if hit.size == 0:
        return math.nan
    j = int(hit[0])
    if j == 0:
        return 0.0
    y_a, y_b = ys[j - 1], ys[j]
    return float(ts[j - 1] + (ts[j] - ts[j - 1]) * (y_a - target) / (y_a - y_b))
