r"""Restoring-force law of one structural mode with many clearance joints (docs/theory.md §R2.4).

One nonlinear mode in the reference coordinate ``w`` (m) has a continuous, odd,
piecewise-linear restoring force. Its breakpoints are the joints' clearances mapped to
the reference coordinate, ``eps_ref`` (sorted); each segment has the stiffness of the
contact state in which the joints whose ``eps_ref`` exceeds ``|w|`` still float:

.. math::

    F(w) = \operatorname{sign}(w)\left[F_{s-1} + k_s\,(|w| - b_{s-1})\right],
    \qquad b_{s-1} < |w| \le b_s,\quad b_{-1} = 0,\ b_N = \infty,

with ``F_{-1} = 0`` and ``F_s = F_{s-1} + k_s (b_s - b_{s-1})`` (continuity). With one
joint (``N = 1``) this is Eq. (1) of the paper, ``F = k0 w`` for ``|w| <= eps`` and
``F = k1 w - (k1 - k0) eps`` beyond, and :func:`period` is exactly Eq. (2) (Eq. 3 for
``k0 = 0``).

The period is exact and closed-form segment by segment (harmonic arcs where a slope is
positive, uniform acceleration where it is zero); see ``docs/force-law.md`` for the
formulas, the accuracy and the measured cost.

Conventions
-----------
- ``peak`` is the peak displacement ``W`` of the reference DOF (m), its sign ignored.
- A joint is in contact at a peak when the peak exceeds its ``eps_ref`` strictly; a peak
  exactly on a breakpoint just touches (zero overshoot) and does not count.
- Where the force is zero at the peak (a mechanism: leading segments of zero slope and
  the peak inside them) there is no turning point: :func:`period` returns ``inf`` and
  :func:`frequency_hz` returns 0.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from dataclasses import dataclass, field

import numpy as np

from jointnet._validate import finite
from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = [
    "ForceLaw",
    "force_law",
    "force",
    "potential_energy",
    "peak_for_energy",
    "period",
    "period_scalar",
    "frequency_hz",
    "contact_count",
]

# Above this many traversed segments one numpy pass beats a Python loop per segment
# (measured: the loop costs about 0.6 us per segment, the numpy pass 25-50 us).
_SCALAR_LOOP_MAX = 50
# Up to _FEW_PEAKS peaks the vectorised period does (peaks x segments) passes in
# blocks of _BLOCK_ROWS peaks; beyond, a loop over segments (measured crossover
# about 1,000 peaks at N = 500).
_FEW_PEAKS = 768
_BLOCK_ROWS = 256


@dataclass(frozen=True, eq=False)
class ForceLaw:
    r"""A continuous, odd, piecewise-linear restoring force in the reference coordinate.

    Build it with :func:`force_law` (same arguments); the constructor validates too.

    Attributes
    ----------
    breakpoints : ndarray of shape (N,)
        ``eps_ref`` of the joints, ascending (ties allowed), m. ``N = 0`` is a linear
        oscillator.
    stiffness : ndarray of shape (N+1,)
        Slope of each segment, N/m, ``>= 0``: ``stiffness[0]`` innermost (all joints
        floating; 0 makes a mechanism), ``stiffness[N] = k*`` (all joints in contact).
        The slope of a segment of zero width (a tie) is never used.
    modal_mass : float
        ``m*``, kg.
    offset : ndarray of shape (N+1,)
        ``c_s`` in ``F = k_s w + c_s`` on segment ``s`` (``w >= 0``), N; continuity
        fixes it (``c_0 = 0``). Derived.
    segment_frequency_hz : ndarray of shape (N+1,)
        ``sqrt(k_s / m*) / (2 pi)`` per segment, Hz. Derived.
    force_at_breakpoints : ndarray of shape (N,)
        ``F(eps_ref)``, N. Derived.
    energy_at_breakpoints : ndarray of shape (N,)
        ``V(eps_ref)``, J. Derived.

    Notes
    -----
    The private ``_seg_*`` arrays describe the merged segments (ties and a breakpoint
    at 0 removed) used by every evaluation: ``M`` finite segments and one unbounded.
    They are computed once here so that one :func:`period_scalar` call costs
    ``O(log N)`` plus ``O(1)`` per segment below the peak.
    """

    breakpoints: np.ndarray
    stiffness: np.ndarray
    modal_mass: float
    offset: np.ndarray = field(init=False, repr=False)
    segment_frequency_hz: np.ndarray = field(init=False, repr=False)
    force_at_breakpoints: np.ndarray = field(init=False, repr=False)
    energy_at_breakpoints: np.ndarray = field(init=False, repr=False)
    # merged segments s = 0..M: lower end, force and energy there, slope
    _seg_lo: np.ndarray = field(init=False, repr=False)
    _seg_force: np.ndarray = field(init=False, repr=False)
    _seg_energy: np.ndarray = field(init=False, repr=False)
    _seg_k: np.ndarray = field(init=False, repr=False)
    _seg_acc: np.ndarray = field(init=False, repr=False)
    _seg_omega: np.ndarray = field(init=False, repr=False)
    _seg_width: np.ndarray = field(init=False, repr=False)
    _seg_phi: np.ndarray = field(init=False, repr=False)
    _lists: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        b, k, m = _validate(self.breakpoints, self.stiffness, self.modal_mass)
        n = b.size
        keep = np.ones(n + 1, dtype=bool)
        if n:
            lower = np.concatenate(([0.0], b[:-1]))
            keep[:n] = b > lower
        seg_k = k[keep]
        seg_hi = b[keep[:n]]
        seg_lo = np.concatenate(([0.0], seg_hi))
        width = np.diff(seg_lo)
        # cumulative sums of nonnegative terms: no cancellation in F or V
        seg_force = np.concatenate(([0.0], np.cumsum(seg_k[:-1] * width)))
        seg_energy = np.concatenate(
            ([0.0], np.cumsum(width * (seg_force[:-1] + 0.5 * seg_k[:-1] * width)))
        )

        f_bp = _force_abs(seg_lo, seg_force, seg_k, b)
        v_bp = _energy_abs(seg_lo, seg_force, seg_energy, seg_k, b)
        lower_all = np.concatenate(([0.0], b))
        f_lower = np.concatenate(([0.0], f_bp))
        offset = f_lower - k * lower_all

        set_ = object.__setattr__
        set_(self, "breakpoints", frozen_array(b))
        set_(self, "stiffness", frozen_array(k))
        set_(self, "modal_mass", m)
        set_(self, "offset", frozen_array(offset))
        set_(self, "segment_frequency_hz", frozen_array(np.sqrt(k / m) / (2.0 * np.pi)))
        set_(self, "force_at_breakpoints", frozen_array(f_bp))
        set_(self, "energy_at_breakpoints", frozen_array(v_bp))
        set_(self, "_seg_lo", frozen_array(seg_lo))
        set_(self, "_seg_force", frozen_array(seg_force))
        set_(self, "_seg_energy", frozen_array(seg_energy))
        set_(self, "_seg_k", frozen_array(seg_k))
        set_(self, "_seg_acc", frozen_array(seg_force / m))
        set_(self, "_seg_omega", frozen_array(np.sqrt(seg_k / m)))
        set_(self, "_seg_width", frozen_array(width))
        set_(self, "_seg_phi", frozen_array(seg_energy / m))
        set_(
            self,
            "_lists",
            (
                seg_lo[1:].tolist(),
                (seg_force / m).tolist(),
                (seg_energy / m).tolist(),
                np.sqrt(seg_k / m).tolist(),
                (seg_k / m).tolist(),
                width.tolist(),
            ),
        )


def _validate(breakpoints: object, stiffness: object, modal_mass: object):
    try:
        b = np.array(breakpoints, dtype=float).reshape(-1)
        k = np.array(stiffness, dtype=float).reshape(-1)
        m = float(modal_mass)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise InputError(f"must be numbers: {exc}", item="force_law") from exc
    for value, item in ((breakpoints, "breakpoints"), (stiffness, "stiffness")):
        if np.ndim(value) > 1:  # type: ignore[arg-type]
            raise InputError("must be a 1-D array", item=item)
    if not np.all(np.isfinite(b)) or not np.all(b >= 0):
        raise InputError("must be finite and >= 0 (m)", item="breakpoints")
    if b.size > 1 and not np.all(np.diff(b) >= 0):
        raise InputError("must be sorted ascending (eps_ref of the joints, m)", item="breakpoints")
    if k.size != b.size + 1:
        raise InputError(
            f"needs one slope per segment: {b.size + 1} for {b.size} breakpoints, got {k.size}",
            item="stiffness",
        )
    if not np.all(np.isfinite(k)) or not np.all(k >= 0):
        raise InputError("must be finite and >= 0 (N/m)", item="stiffness")
    if not (math.isfinite(m) and m > 0):
        raise InputError(f"must be finite and > 0 (kg), got {m!r}", item="modal_mass")
    return b, k, m


def force_law(breakpoints: object, stiffness: object, modal_mass: float) -> ForceLaw:
    r"""Build the piecewise-linear restoring force of one mode (docs/theory.md §R2.4, Eq. 1).

    .. math::

        F(w) = k_s w + c_s \quad (b_{s-1} < w \le b_s), \qquad F(-w) = -F(w)

    Parameters
    ----------
    breakpoints : array_like of shape (N,)
        ``eps_ref`` of the joints, ascending, ``>= 0``, m. Ties are merged.
    stiffness : array_like of shape (N+1,)
        Segment slopes, ``>= 0``, N/m, innermost (all floating) first, ``k*`` last.
    modal_mass : float
        ``m*``, kg, ``> 0``.

    Returns
    -------
    ForceLaw

    Raises
    ------
    InputError
        Unsorted, negative or non-finite values, or a wrong number of slopes.

    Examples
    --------
    Eq. (1) with ``eps = 1 mm``, ``k0 = 100 N/m``, ``k1 = 400 N/m``:

    >>> law = force_law([1e-3], [100.0, 400.0], 1.0)
    >>> round(float(law.offset[1]), 12)  # -(k1 - k0) eps
    -0.3
    """
    return ForceLaw(breakpoints, stiffness, modal_mass)  # type: ignore[arg-type]


def _out(arr: np.ndarray) -> np.ndarray | float:
    return float(arr) if np.ndim(arr) == 0 else arr


def _force_abs(seg_lo, seg_force, seg_k, x):
    s = np.searchsorted(seg_lo[1:], x, side="left")
    return seg_force[s] + seg_k[s] * (x - seg_lo[s])


def _energy_abs(seg_lo, seg_force, seg_energy, seg_k, x):
    s = np.searchsorted(seg_lo[1:], x, side="left")
    d = x - seg_lo[s]
    return seg_energy[s] + d * (seg_force[s] + 0.5 * seg_k[s] * d)


def force(law: ForceLaw, w: object) -> np.ndarray | float:
    r"""Restoring force ``F(w)`` of the mode, odd in ``w`` (Eq. 1 for one joint).

    .. math::

        F(w) = \operatorname{sign}(w)\left[F_{s-1} + k_s (|w| - b_{s-1})\right],
        \qquad b_{s-1} < |w| \le b_s

    Parameters
    ----------
    law : ForceLaw
    w : float or array_like of any shape
        Reference displacement, m.

    Returns
    -------
    float or ndarray
        ``F``, N, the shape of ``w``.

    Examples
    --------
    >>> law = force_law([1e-3], [100.0, 400.0], 1.0)
    >>> round(force(law, -3e-3), 12)  # -(k1 w - (k1 - k0) eps) at w = 3 mm
    -0.9
    """
    w = finite(w, "w")
    f = _force_abs(law._seg_lo, law._seg_force, law._seg_k, np.abs(w))
    return _out(np.sign(w) * f)


def potential_energy(law: ForceLaw, peak: object) -> np.ndarray | float:
    r"""Potential energy ``V(W) = \int_0^W F\,dw`` at a peak, J (E_I of docs/theory.md §R2.5).

    .. math::

        V(W) = V_{s-1} + F_{s-1}\,d + \tfrac12 k_s d^2, \qquad d = |W| - b_{s-1}

    With one joint and ``k0 = 0`` this is the paper's ``k a^2 / 2``.

    Parameters
    ----------
    law : ForceLaw
    peak : float or array_like of any shape
        Peak displacement ``W``, m (even function).

    Returns
    -------
    float or ndarray
        ``V``, J, the shape of ``peak``.

    Examples
    --------
    >>> law = force_law([1e-3], [0.0, 400.0], 1.0)
    >>> round(potential_energy(law, 3e-3), 12)  # 400 * (2 mm)^2 / 2
    0.0008
    """
    w = np.abs(finite(peak, "peak"))
    return _out(_energy_abs(law._seg_lo, law._seg_force, law._seg_energy, law._seg_k, w))


def peak_for_energy(law: ForceLaw, energy: object) -> np.ndarray | float:
    r"""Peak ``W >= 0`` whose potential energy is ``energy``: the inverse of ``V``, m.

    Used for the next peak of a cycle, ``V(W_next) = (1 - xi) V(W)`` (Eq. 35 generalised,
    docs/theory.md §R2.5). Exact per segment, in the cancellation-free root of the quadratic:

    .. math::

        d = \frac{2R}{F_{s-1} + \sqrt{F_{s-1}^2 + 2 k_s R}}, \qquad
        R = E - V_{s-1}, \qquad W = b_{s-1} + d

    Parameters
    ----------
    law : ForceLaw
    energy : float or array_like of any shape
        ``E >= 0``, J.

    Returns
    -------
    float or ndarray
        ``W``, m, the shape of ``energy``. ``E = 0`` gives 0, also where leading zero
        slopes make ``V = 0`` on a whole range (the smallest such peak).

    Raises
    ------
    InputError
        A negative or non-finite energy, or a positive energy for a law whose force is
        zero everywhere.

    Examples
    --------
    >>> law = force_law([1e-3], [0.0, 400.0], 1.0)
    >>> round(peak_for_energy(law, 8e-4), 12)
    0.003
    """
    e = finite(energy, "energy")
    if not np.all(e >= 0):
        raise InputError("must be >= 0 (J)", item="energy")
    if law._seg_k[-1] == 0 and law._seg_force[-1] == 0 and np.any(e > 0):
        raise InputError("the force law is zero everywhere: no peak stores energy", item="energy")
    s = np.searchsorted(law._seg_energy[1:], e, side="left")
    r = e - law._seg_energy[s]
    f = law._seg_force[s]
    root = f + np.sqrt(f * f + 2.0 * law._seg_k[s] * r)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(r > 0, 2.0 * r / np.where(r > 0, root, 1.0), 0.0)
    return _out(law._seg_lo[s] + d)


def contact_count(law: ForceLaw, peak: object) -> np.ndarray | int:
    """Number of joints in contact at a peak: breakpoints that ``|peak|`` exceeds.

    .. math:: n_c(W) = \\#\\{\\, j : \\varepsilon_{\\mathrm{ref},j} < |W| \\,\\}

    Parameters
    ----------
    law : ForceLaw
    peak : float or array_like of any shape
        Peak displacement, m.

    Returns
    -------
    int or ndarray of int
        The shape of ``peak``. Tied breakpoints count once per joint.

    Examples
    --------
    >>> law = force_law([1e-3, 1e-3, 2e-3], [0.0, 1.0, 2.0, 3.0], 1.0)
    >>> contact_count(law, 1.5e-3)
    2
    """
    w = np.abs(finite(peak, "peak"))
    n = np.searchsorted(law.breakpoints, w, side="left")
    return int(n) if np.ndim(n) == 0 else n


def _arc_time(width, a1, a2, omega, v1, v2):
    """Time to cross a whole segment outward, from speed ``v1`` to ``v2``, s.

    Harmonic arc about the segment's centre for ``omega > 0``: the difference of the
    phase angles ``atan2(x, v / omega)`` at both ends, written as one ``atan2`` of
    their cross and dot products with the energy identity ``y^2 = A^2 - x^2`` so that
    every sum has terms of one sign. Uniform acceleration (or free flight) for
    ``omega = 0``, where the mean speed is exact.
    """
    om2 = omega * omega
    harmonic = omega > 0
    safe = np.where(harmonic, omega, 1.0)
    # the branch not taken may divide by zero (free flight has a1 = 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        # both atan2 arguments divided by a1^2 + omega^2 v1^2 (= omega^4 A^2 > 0 on a
        # harmonic arc with energy) keeps them far from under- and overflow
        p = width * (a1 + a2)
        q = (a2 * v1 + a1 * v2) * (a1 * a2 + om2 * v1 * v2) / (a1 * a1 + om2 * v1 * v1)
        return np.where(harmonic, np.arctan2(safe * p, q) / safe, 2.0 * width / (v1 + v2))


def _turn_time(a_lo, omega, v_lo):
    """Time from the lower end of the turning segment (speed ``v_lo``) to the peak, s."""
    harmonic = omega > 0
    safe = np.where(harmonic, omega, 1.0)
    uniform = np.where(a_lo > 0, v_lo / np.where(a_lo > 0, a_lo, 1.0), np.inf)
    return np.where(harmonic, np.arctan2(safe * v_lo, a_lo) / safe, uniform)


def _arcs_below(law: ForceLaw, t, phi_lo, kin_lo, n_arcs):
    """Sum of the whole-arc times below each peak's turning segment ``t``, s; shape of ``t``."""
    phi = law._seg_phi[: n_arcs + 1]
    acc = law._seg_acc[: n_arcs + 1]
    # speed at every segment end below the turning segment; V(W) - V(b) is taken as
    # (V(b_t) - V(b)) + kinetic energy at b_t so that it does not cancel near b_t
    v = np.sqrt(2.0 * ((phi_lo[:, None] - phi[None, :]) + kin_lo[:, None]))
    arcs = _arc_time(
        law._seg_width[:n_arcs], acc[:-1], acc[1:], law._seg_omega[:n_arcs], v[:, :-1], v[:, 1:]
    )
    crossed = np.arange(n_arcs)[None, :] < t[:, None]
    return np.sum(np.where(crossed, arcs, 0.0), axis=1)


def period(law: ForceLaw, peak: object) -> np.ndarray | float:
    r"""Exact free-vibration period at a peak, closed form segment by segment, s.

    .. math::

        T(W) = 4 \int_0^W \frac{dw}{\sqrt{2\,(V(W) - V(w)) / m^*}}
             = 4\left[\sum_{s<t} \Delta t_s + \tau_t\right]

    with ``t`` the segment containing ``W`` (``b_{t-1} < W <= b_t``); per segment,
    acceleration ``a = F / m*``, ``omega_s = sqrt(k_s / m*)``, speeds ``v_1, v_2`` at its
    ends and width ``Delta_s``:

    .. math::

        \Delta t_s = \frac{1}{\omega_s}\operatorname{atan2}\!\left(
            \omega_s \Delta_s (a_1 + a_2),\;
            \frac{(a_2 v_1 + a_1 v_2)(a_1 a_2 + \omega_s^2 v_1 v_2)}
                 {a_1^2 + \omega_s^2 v_1^2}\right)
        \ \ (\to 2\Delta_s / (v_1 + v_2)\ \text{at}\ \omega_s = 0),
        \qquad
        \tau_t = \frac{1}{\omega_t}\operatorname{atan2}(\omega_t v_{lo}, a_{lo})
        \ \ (\to v_{lo} / a_{lo}),

    ``v_lo^2 = d (2 a_lo + omega_t^2 d)``, ``d = W - b_{t-1}``. With one joint this is
    Eq. (2) (Eq. 3 for ``k0 = 0``) with ``a = W - eps``.

    Parameters
    ----------
    law : ForceLaw
    peak : float or array_like of any shape
        Peak displacement ``W``, m (sign ignored).

    Returns
    -------
    float or ndarray
        ``T``, s, the shape of ``peak``. ``W = 0`` gives the small-amplitude limit
        ``2 pi / omega_0``; ``inf`` where the force at the peak is zero (mechanism).

    Notes
    -----
    Every term of every sum has one sign, so there is no cancellation; the speed at a
    breakpoint below the turning segment is taken from ``V(b_{t-1}) - V(b)`` plus the
    kinetic energy at ``b_{t-1}`` (from ``d``), never from ``V(W) - V(b)``.

    Cost: ``O(P log N)`` to sort the peaks by segment, then up to 768 peaks masked
    (peaks x segments) array passes in blocks of 256 peaks, beyond that a loop over
    segments (not peaks) on the peaks that cross each. 10^4 peaks over 500 breakpoints:
    0.05-0.14 s measured on a shared 2-core machine (docs/force-law.md). A single
    call has a fixed overhead of about 0.1 ms: use :func:`period_scalar` in loops.

    Examples
    --------
    Eq. (3): ``k0 = 0``, ``f1 = 20 Hz``, ``eps = a = 1 mm``, ``f = f1 / (1 + 2/pi)``:

    >>> k1 = (2 * np.pi * 20.0) ** 2
    >>> law = force_law([1e-3], [0.0, k1], 1.0)
    >>> round(1.0 / period(law, 2e-3), 6)
    12.220309
    """
    w = np.abs(finite(peak, "peak"))
    shape = w.shape
    w = w.ravel()
    lo, acc, phi, om, width = (
        law._seg_lo,
        law._seg_acc,
        law._seg_phi,
        law._seg_omega,
        law._seg_width,
    )
    t = np.searchsorted(lo[1:], w, side="left")
    order = np.argsort(t, kind="stable")
    ts = t[order]
    d = w[order] - lo[ts]
    a_lo = acc[ts]
    om_t = om[ts]
    # kinetic energy per unit mass at the turning segment's lower end, computed from
    # the overshoot d itself: V(W) - V(b) would cancel for W close to b
    kin_lo = d * (a_lo + 0.5 * om_t * om_t * d)
    phi_lo = phi[ts]
    with np.errstate(divide="ignore", invalid="ignore"):
        # the speed as a product of roots stays representable for tiny overshoots
        v_lo = np.sqrt(d) * np.sqrt(2.0 * a_lo + om_t * om_t * d)
        quarter = _turn_time(a_lo, om_t, v_lo)
        zero = d == 0
        quarter[zero] = np.where(
            om_t[zero] > 0, 0.5 * np.pi / np.where(om_t[zero] > 0, om_t[zero], 1.0), np.inf
        )
        if ts.size <= _FEW_PEAKS:
            # few peaks: masked (peaks x segments) passes beat a Python loop over
            # segments, whose cost is per segment whatever the number of peaks
            for start in range(0, ts.size, _BLOCK_ROWS):
                blk = slice(start, start + _BLOCK_ROWS)
                n_arcs = int(ts[blk][-1])
                if n_arcs:
                    quarter[blk] += _arcs_below(law, ts[blk], phi_lo[blk], kin_lo[blk], n_arcs)
        else:
            # sorted by segment, the peaks that cross segment s entirely are a suffix
            v_prev = np.sqrt(2.0 * (phi_lo + kin_lo))
            for s in range(width.size):
                start = int(np.searchsorted(ts, s, side="right"))
                if start == ts.size:
                    break
                sl = slice(start, None)
                v1 = v_prev[sl]
                v2 = np.sqrt(2.0 * (phi_lo[sl] - phi[s + 1] + kin_lo[sl]))
                quarter[sl] += _arc_time(width[s], acc[s], acc[s + 1], om[s], v1, v2)
                v_prev[sl] = v2
    out = np.empty_like(quarter)
    out[order] = 4.0 * quarter
    return _out(out.reshape(shape))


def period_scalar(law: ForceLaw, peak: float) -> float:
    """Exact period at one peak, the fast path of :func:`period` for the cycle loop, s.

    .. math:: T(W) = 4\\left[\\sum_{s<t} \\Delta t_s + \\tau_t\\right]

    Same formulas and result as :func:`period` (to rounding). Every quantity that does
    not depend on the peak (segment ends, forces, energies, frequencies) is precomputed
    in :class:`ForceLaw`; the arc times themselves depend on the energy of the cycle
    and cannot be. Cost: a bisection (``O(log N)``) plus ``O(1)`` per segment below the
    peak, in plain floats up to 50 segments and in one numpy pass beyond.

    Parameters
    ----------
    law : ForceLaw
    peak : float
        Peak displacement ``W``, m (sign ignored), finite.

    Returns
    -------
    float
        ``T``, s; ``inf`` where the force at the peak is zero (mechanism).

    Examples
    --------
    >>> k1 = (2 * np.pi * 20.0) ** 2
    >>> round(1.0 / period_scalar(force_law([1e-3], [0.0, k1], 1.0), 2e-3), 6)
    12.220309
    """
    w = abs(float(peak))
    if not math.isfinite(w):
        raise InputError("must be finite", item="peak")
    his, acc, phi, om, om2, width = law._lists
    t = bisect_left(his, w)
    lo = his[t - 1] if t else 0.0
    d = w - lo
    a_lo = acc[t]
    om_t = om[t]
    if d == 0.0:
        return 2.0 * math.pi / om_t if om_t > 0 else math.inf
    kin_lo = d * (a_lo + 0.5 * om2[t] * d)
    v = math.sqrt(d) * math.sqrt(2.0 * a_lo + om2[t] * d)
    if om_t > 0:
        quarter = math.atan2(om_t * v, a_lo) / om_t
    elif a_lo > 0:
        quarter = v / a_lo
    else:
        return math.inf
    if t > _SCALAR_LOOP_MAX:
        ph = law._seg_phi
        vs = np.sqrt(2.0 * ((ph[t] - ph[: t + 1]) + kin_lo))
        a = law._seg_acc
        arcs = _arc_time(
            law._seg_width[:t], a[:t], a[1 : t + 1], law._seg_omega[:t], vs[:-1], vs[1:]
        )
        return 4.0 * (quarter + float(np.sum(arcs)))
    phi_t = phi[t]
    v1 = math.sqrt(2.0 * (phi_t + kin_lo))
    for s in range(t):
        v2 = math.sqrt(2.0 * (phi_t - phi[s + 1] + kin_lo))
        a1 = acc[s]
        a2 = acc[s + 1]
        if om[s] > 0:
            p = width[s] * (a1 + a2)
            q = (a2 * v1 + a1 * v2) * (a1 * a2 + om2[s] * v1 * v2) / (a1 * a1 + om2[s] * v1 * v1)
            quarter += math.atan2(om[s] * p, q) / om[s]
        else:
            if v1 + v2 == 0.0:
                return math.inf
            quarter += 2.0 * width[s] / (v1 + v2)
        v1 = v2
    return 4.0 * quarter


def frequency_hz(law: ForceLaw, peak: object) -> np.ndarray | float:
    r"""Free-vibration frequency at a peak, ``1 / T``, Hz (Eq. 2 for one joint).

    .. math:: f(W) = 1 / T(W)

    Parameters
    ----------
    law : ForceLaw
    peak : float or array_like of any shape
        Peak displacement ``W``, m.

    Returns
    -------
    float or ndarray
        ``f``, Hz, the shape of ``peak``; 0 where the period is infinite.

    Examples
    --------
    Eq. (2) with ``f0 = 10 Hz``, ``f1 = 20 Hz``, ``eps = a = 1 mm``:

    >>> k0, k1 = (2 * np.pi * 10.0) ** 2, (2 * np.pi * 20.0) ** 2
    >>> round(frequency_hz(force_law([1e-3], [k0, k1], 1.0), 2e-3), 6)
    14.648634
    """
    with np.errstate(divide="ignore"):
        return _out(1.0 / np.asarray(period(law, peak)))
