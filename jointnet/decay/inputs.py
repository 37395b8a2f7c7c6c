r"""The decay's inputs: one joint's and one mode's data for the stepper (docs/theory.md §R2.4-6).

:class:`JointDecayInput` holds one joint's loss mechanisms (friction, Eq. 23 or 25;
gravity friction, Eq. 37; impact, Eq. 28 or the measured drop table) with its contact
point ``eps_ref`` in the mode's reference coordinate; :class:`ModeDecayInput` holds the
mode's force law and all its joints, and groups them for the stepper
(:func:`jointnet.decay.cycle_stepper.step_decay`): the small-clearance joints
(``E_FL = c2 a^2``), the constricted joints with a fixed effective length (Eq. 23
vectorised, :func:`_constricted_loss`), those whose length is solved per cycle, and the
measured impact tables padded for one vectorised lookup (:class:`_DropTables`), and,
where the mode has a single clearance joint whose sides were measured, the period
measured there (:class:`_MeasuredPeriod`, used instead of the force law's).
:func:`impact_share` and :func:`impact_gradient_ref` map Eq. (28) of a joint's pair to
the reference coordinate (the readings: :mod:`jointnet.decay.cycle_stepper`).
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass, field

import numpy as np

from jointnet.decay.force_law import ForceLaw, period
from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SmallClearanceFriction,
    _num,
)
from jointnet.errors import InputError
from jointnet.impact.collective import CollectiveDrop
from jointnet.impact.measure import ImpactDrop
from jointnet.laws.friction import full_slip_moment_unchecked
from jointnet.laws.transition import transition_frequency, transition_frequency_scalar
from jointnet.model import frozen_array

__all__ = [
    "JointDecayInput",
    "ModeDecayInput",
    "impact_share",
    "impact_gradient_ref",
]

Friction = ConstrictedFriction | SmallClearanceFriction


@dataclass(frozen=True)
class JointDecayInput:
    """One joint's data for the decay of one mode.

    The friction mechanisms of :mod:`jointnet.decay.single` are reused with their
    amplitude read as the joint's overshoot in the reference coordinate:
    ``moment_per_amplitude`` is ``M0`` at the joint per metre of ``a_j = W - eps_ref``
    (N m/m), ``force_per_amplitude`` likewise ``P`` (N/m). An :class:`Impact` gives the
    two sides' mass ratio and noncontact frequencies and the restitution of Eq. (28),
    with its calibration.

    Attributes
    ----------
    name : str
        The joint's name (``Joint.name``).
    eps : float
        Half clearance in the joint's own coordinate (m or rad), >= 0.
    eps_ref : float
        The peak of the reference coordinate at which the joint makes contact (m),
        >= 0; ``inf`` for a joint that this mode never closes.
    friction : ConstrictedFriction or SmallClearanceFriction or None
    gravity : GravityFriction or None
        Eq. (37); counted in the cycles in which the joint is in contact.
    impact : Impact or None
    impact_psi : float or None
        ``psi_j``: the joint's displacement along its clearance direction per metre of
        the reference in the contact mode (m/m, or rad/m for a rotation clearance),
        > 0. The pair's amplitude is ``u_j = psi_j A`` (:func:`impact_gradient_ref`).
        None: ``eps / eps_ref``, the one-joint reading (the joint's own clearance
        scaled to the reference).
    impact_share : float
        ``s_j`` in [0, 1]: the share of the mode's energy that the joint's two sides
        carry (:func:`impact_share`); 1 (the default) for a pair that is the whole
        mode, as in the paper's two configurations.
    impact_drop : ImpactDrop or None
        The joint's impact drop of the reference peak per cycle, measured on its own
        sides (:mod:`jointnet.impact`, the default law); used instead of ``impact``.
    speed_ratio : float or None
        ``c`` (-), > 0: the reference coordinate's speed just after the joint releases
        over its speed in contact, the M-orthogonal projection of the contact mode
        ``phi`` on the joint's floating mode ``psi`` (both 1 at the reference),
        ``c = psi^T M phi / psi^T M psi`` (docs/theory.md §1, *The crossing speed*).
        Given (by :func:`jointnet.decay.from_model.decay_input`) for a joint with one
        side held by a support, the mode's only clearance; None: not known.
    slack_ref : float
        ``s_j`` (m), >= 0: the joint's share of the mode's contact-branch offset, the
        virtual work of the contact mode's joint force through the clearance over
        ``k*`` (:func:`jointnet.decay.slack.joint_slack`); linear in the clearance.
        0 (the default): not known. With ``slack_offset=True``,
        :func:`jointnet.decay.from_model.decay_input` scales the force law's
        breakpoints of a mode with several clearance joints so that its contact branch
        is centred at ``sum_j s_j`` (:class:`ModeDecayInput` ``slack_scale``).
    kind : str
        ``"constricted"``, ``"small_clearance"`` or ``"none"`` (the friction law), derived.
    """

    name: str
    eps: float
    eps_ref: float
    friction: Friction | None = None
    gravity: GravityFriction | None = None
    impact: Impact | None = None
    impact_psi: float | None = None
    impact_share: float = 1.0
    impact_drop: ImpactDrop | None = None
    speed_ratio: float | None = None
    slack_ref: float = 0.0
    kind: str = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"must be a non-empty string, got {self.name!r}", item="name")
        _num(self.eps, f"{self.name}.eps")
        er = self.eps_ref
        if isinstance(er, bool) or not isinstance(er, int | float | np.floating | np.integer):
            raise InputError(f"must be a number, got {er!r}", item=f"{self.name}.eps_ref")
        if not float(er) >= 0.0:
            raise InputError(f"must be >= 0 (or inf), got {er!r}", item=f"{self.name}.eps_ref")
        object.__setattr__(self, "eps", float(self.eps))
        object.__setattr__(self, "eps_ref", float(er))
        if self.friction is not None and not isinstance(self.friction, Friction):
            raise InputError(
                "must be a ConstrictedFriction or SmallClearanceFriction",
                item=f"{self.name}.friction",
            )
        if self.gravity is not None and not isinstance(self.gravity, GravityFriction):
            raise InputError("must be a GravityFriction", item=f"{self.name}.gravity")
        if self.impact is not None and not isinstance(self.impact, Impact):
            raise InputError("must be an Impact", item=f"{self.name}.impact")
        if self.impact_drop is not None and not isinstance(self.impact_drop, ImpactDrop):
            raise InputError("must be an ImpactDrop", item=f"{self.name}.impact_drop")
        if self.impact_psi is not None:
            psi = _num(self.impact_psi, f"{self.name}.impact_psi", strict=True)
            object.__setattr__(self, "impact_psi", psi)
        if self.speed_ratio is not None:
            c = _num(self.speed_ratio, f"{self.name}.speed_ratio", strict=True)
            object.__setattr__(self, "speed_ratio", c)
        object.__setattr__(self, "slack_ref", _num(self.slack_ref, f"{self.name}.slack_ref"))
        share = _num(self.impact_share, f"{self.name}.impact_share")
        if share > 1.0:
            raise InputError(
                f"must lie in [0, 1], got {self.impact_share!r}", item=f"{self.name}.impact_share"
            )
        object.__setattr__(self, "impact_share", share)
        if isinstance(self.friction, ConstrictedFriction):
            kind = "constricted"
        elif isinstance(self.friction, SmallClearanceFriction):
            kind = "small_clearance"
        else:
            kind = "none"
        object.__setattr__(self, "kind", kind)


def impact_share(m_a, m_b, psi, m_star, bridge=False, m_cap=np.inf) -> np.ndarray:
    r"""Share of the mode's energy that a joint's two sides carry (Eqs. 28-32 in a structure).

    .. math::

        s_j = \min\left(1, \frac{(\min(m_a, M) + \min(m_b, M))\, \psi_j^2}{m^*}
        \right), \qquad s_j = 1 \text{ for a graph bridge}

    The two-cantilever law (Eqs. 28-32) is a law of the pair: two sides of masses
    ``m_a, m_b`` at the joint, moving together in contact with the joint's amplitude
    ``u``, hold ``E_pair = (m_a + m_b) omega^2 u^2 / 2`` and lose ``E_pair 2C/(f u)`` per
    cycle. In the mode, with the joint moving ``u = psi A`` for a reference amplitude
    ``A``, the whole mode holds ``m* omega^2 A^2 / 2``, so the pair's share is
    ``(m_a + m_b) psi^2 / m*``. It is capped at 1: the pair cannot hold more than the
    mode (side masses are apparent masses at the joint, ``1 / participation``, and
    grow without bound for a side mode that barely moves the joint). Where the joint
    is a bridge the two sides are the two substructures, which together carry all of
    the mode's energy: the share is then exactly 1, as in the paper's configuration 2
    (where the estimate gives 0.989). Each side's mass is first capped at ``M``, the
    structure's mass (``m_cap``): the law's sides are lumped masses at the joint, and an
    apparent mass above the whole structure's is a side mode that barely moves the
    joint, not inertia that the impact can engage.

    Parameters
    ----------
    m_a, m_b : array_like
        The sides' masses at the joint (kg, or kg m^2 for a rotation clearance), >= 0
        (``JointModes.m_a, m_b``); ``inf`` allowed (capped).
    psi : array_like
        The joint's displacement along its clearance direction per metre of the
        reference in the contact mode (m/m or rad/m), >= 0.
    m_star : float
        The contact mode's modal mass in the reference coordinate (kg), > 0.
    bridge : array_like of bool
        The joint is a bridge of the structure's graph.
    m_cap : float
        Cap on each side's mass (kg), > 0; default none.

    Returns
    -------
    ndarray
        ``s_j`` in [0, 1], the broadcast shape of the inputs.

    Examples
    --------
    A pair holding a tenth of the modal mass at a joint that moves half as much as the
    reference:

    >>> float(impact_share(0.1, 0.1, 0.5, 0.5))
    0.1
    >>> float(impact_share(0.1, 1e4, 0.5, 0.5, m_cap=0.3))  # a side mode barely moving it
    0.2
    """
    cap = float(m_cap)
    m = np.minimum(np.asarray(m_a, dtype=float), cap) + np.minimum(np.asarray(m_b, float), cap)
    psi = np.asarray(psi, dtype=float)
    with np.errstate(invalid="ignore"):
        est = np.where(psi > 0, m * psi * psi / float(m_star), 0.0)
    return np.where(np.asarray(bridge, dtype=bool), 1.0, np.minimum(est, 1.0))


def impact_gradient_ref(c, share, psi) -> np.ndarray:
    r"""Decrement gradient of a joint in the reference coordinate (m/s), Eqs. (28)-(32).

    .. math::

        C_{ref,j} = s_j\, \frac{C_j}{\psi_j}, \qquad
        4 E_{RL,j} = F(\bar W)\, \frac{C_{ref,j}}{f}
        \approx (m_a + m_b)\, \omega^2\, u_j\, \frac{C_j}{f}
        \quad (s_j < 1), \qquad u_j = \psi_j \frac{F(\bar W)}{k^*}

    ``C_j`` (Eq. 28 at the joint's own clearance) lowers the pair's amplitude by
    ``C_j / f`` per cycle (Eq. 29), i.e. the reference by ``C_j / (f psi_j)`` if the
    pair held the whole mode; it holds the share ``s_j`` (:func:`impact_share`), so the
    energy it takes per cycle lowers the reference by ``s_j C_j / (f psi_j)``. The
    amplitude of the pair is read from the force law, ``u_j = psi_j F(W)/k*`` (the
    joint's motion at the contact-mode amplitude that stores the force ``F``; the
    paper's overshoot ``a`` for one joint with ``k0 = 0``, where Eq. 32 is exact).

    Parameters
    ----------
    c : array_like
        ``C_j`` (m/s, or rad/s for a rotation clearance), >= 0.
    share : array_like
        ``s_j`` in [0, 1].
    psi : array_like
        ``psi_j`` > 0 (m/m or rad/m).

    Returns
    -------
    ndarray
        ``C_ref,j`` (m/s).

    Examples
    --------
    >>> float(impact_gradient_ref(2e-3, 0.1, 0.5))
    0.0004
    """
    return np.asarray(share, dtype=float) * np.asarray(c, dtype=float) / np.asarray(psi, float)


@dataclass(frozen=True)
class _SmallClearanceGroup:
    """Small-clearance joints: ``E_FL = c2 a^2`` (Eq. 25 with Q, R proportional to a)."""

    index: np.ndarray  # joint indices, ascending eps_ref
    eps_ref: np.ndarray
    c2: np.ndarray  # J/m^2


@dataclass(frozen=True)
class _ConstrictedGroup:
    """Constricted joints with a fixed effective length: Eq. (17), (22)-(23) vectorised."""

    index: np.ndarray
    eps_ref: np.ndarray
    mu: np.ndarray
    b: np.ndarray
    h: np.ndarray
    n: np.ndarray
    E: np.ndarray
    I: np.ndarray
    l: np.ndarray
    mpa: np.ndarray
    fpa: np.ndarray


def _small_clearance_c2(fr: SmallClearanceFriction) -> float:
    """``E_FL / a^2`` of Eq. (25) (J/m^2), as :class:`SmallClearanceFriction` reads it."""
    # the single-joint stepper's loss factor is 8 E_FL / (k a^2): with k = 8 it is E_FL/a^2
    return float(fr._xi_fn(8.0)(1.0))


def _constricted_terms(a, mu, b, h, n, E, I, l, mpa, fpa):  # noqa: E741
    """Eq. (23)'s ``E_FL`` and Eq. (22)'s slip at the joint end ``lambda(0)`` at overshoot
    ``a`` (m): plain arithmetic, for floats or broadcasting arrays alike."""
    M0 = mpa * a
    P = fpa * a
    c = mu * b * h * n
    den = l + mu * h / 2.0
    q = (M0 - mu * h * P / 2.0 - c * l) / den
    r = (M0 + l * P - c * l) / den
    gg = (q + c) / (E * I)
    slip0 = gg * h * l * l / 4.0 - mu * n * l / E
    e_fl = mu * r * slip0 + 2.0 * mu * b * n * (gg * h * l**3 / 12.0 - mu * n * l * l / (2.0 * E))
    # full slip needs the moment to do the faces' and the mouth's friction work
    # (jointnet.laws.friction.full_slip_moment): below it the joint sticks
    slip0 = slip0 * (M0 >= full_slip_moment_unchecked(mu, b, h, n, l, r))
    return e_fl, slip0


def _constricted_loss(a: np.ndarray, g: _ConstrictedGroup) -> np.ndarray:
    """Quarter-cycle friction loss of Eq. (23) (J) at overshoots ``a`` (m), any shape
    broadcasting with the group's joints along the last axis; 0 for ``a <= 0``.

    The same formulas and the same stuck rule (``lambda(0) <= 0``, a moment below
    :func:`jointnet.laws.friction.full_slip_moment` or a negative Eq. 23 gives 0) as
    :class:`jointnet.decay.single.ConstrictedFriction`, vectorised (tested equal to it).
    """
    e_fl, slip0 = _constricted_terms(a, g.mu, g.b, g.h, g.n, g.E, g.I, g.l, g.mpa, g.fpa)
    return np.where((a > 0) & (slip0 > 0), np.maximum(e_fl, 0.0), 0.0)


def _constricted_loss_scalar(a: float, row: tuple[float, ...]) -> float:
    """:func:`_constricted_loss` of one joint at one overshoot, in plain floats.

    ``row = (mu, b, h, n, E, I, l, mpa, fpa)`` (the stepper uses it for the first few
    joints, where numpy's per-call cost dominates).
    """
    if not a > 0.0:
        return 0.0
    e_fl, slip0 = _constricted_terms(a, *row)
    return max(e_fl, 0.0) if slip0 > 0.0 else 0.0


#: Constricted joints in contact up to which the stepper sums Eq. (23) in plain floats.
_SCALAR_MAX = 8


@dataclass(frozen=True)
class _DropTables:
    """The measured impact tables of a mode's joints, padded for vectorised lookup.

    Examples
    --------
    Two tables of different lengths (the shorter is padded), at peaks above both contact
    points (below them the stepper masks the drop): each column is the row's
    :meth:`ImpactDrop.__call__`, to rounding (``np.interp`` orders the same linear
    interpolation's operations differently, hence the 1e-15 relative tolerance).

    >>> a = ImpactDrop(np.array([1.0, 2.0, 4.0]), np.array([0.0, 0.1, 0.3]), 1e-3)
    >>> b = ImpactDrop(np.array([1.5, 3.0]), np.array([0.05, 0.2]), 2e-3)
    >>> tab = _DropTables.of([(0, a), (3, b)])
    >>> w = np.array([2.1e-3, 3.1e-3, 5e-3, 9e-3])  # m
    >>> d = tab(w)
    >>> d.shape, bool(np.allclose(d[:, 0], a(w), rtol=1e-15, atol=0))
    ((4, 2), True)
    >>> bool(np.allclose(d[:, 1], b(w), rtol=1e-15, atol=0))
    True
    """

    index: np.ndarray  # (t,) joints with a table
    rho: np.ndarray  # (t, p) levels W / eps_ref, ascending, padded with the last
    drop: np.ndarray  # (t, p) D / eps_ref
    eps_ref: np.ndarray  # (t,)
    #: Slope of each segment, ``(t, p - 1)`` (0 where padded or of zero width), derived
    #: once here rather than per lookup.
    slope: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        span = np.diff(self.rho, axis=1)
        ok = span > 0
        slope = np.where(ok, np.diff(self.drop, axis=1) / np.where(ok, span, 1.0), 0.0)
        slope.setflags(write=False)
        object.__setattr__(self, "slope", slope)

    @classmethod
    def of(cls, tables: list[tuple[int, ImpactDrop]]) -> _DropTables:
        if not tables:
            z = np.zeros((0, 1))
            return cls(np.zeros(0, int), z, z, np.zeros(0))
        p = max(t.rho.size for _, t in tables)
        rho = np.array([np.pad(t.rho, (0, p - t.rho.size), mode="edge") for _, t in tables])
        drop = np.array([np.pad(t.drop, (0, p - t.drop.size), mode="edge") for _, t in tables])
        return cls(
            np.array([j for j, _ in tables], dtype=int), rho, drop,
            np.array([t.eps_ref for _, t in tables]),
        )  # fmt: skip

    def __call__(self, w: np.ndarray) -> np.ndarray:
        """Drop per cycle (m), shape ``(len(w), t)``: :meth:`ImpactDrop.__call__` per row
        (linear between levels, held outside; one gather per row, not a pass per level)."""
        x = np.asarray(w, dtype=float).reshape(-1, 1) / self.eps_ref[None, :]
        rho, drop = self.rho, self.drop
        p = rho.shape[1]
        xc = np.clip(x, rho[:, 0], rho[:, -1])
        if p == 1:
            return np.broadcast_to(drop[:, 0] * self.eps_ref, xc.shape).copy()
        # segment s with rho[s] <= x < rho[s+1] (the last one closed); padded levels repeat
        # the last value, so they never start a segment
        k = np.zeros(xc.shape, dtype=np.intp)
        for s in range(1, p - 1):
            k += xc >= rho[None, :, s]
        cols = np.arange(rho.shape[0])[None, :]
        return (drop[cols, k] + (xc - rho[cols, k]) * self.slope[cols, k]) * self.eps_ref[None, :]


def _interp_held(x: float, xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """``np.interp(x, xs, ys)`` in plain floats (the cycle loop): linear between the points,
    held at the end values outside them.

    >>> _interp_held(1.5, (1.0, 2.0), (10.0, 20.0)), _interp_held(3.0, (1.0, 2.0), (10.0, 20.0))
    (15.0, 20.0)
    """
    k = bisect_right(xs, x)
    if k == 0:
        return ys[0]
    if k == len(xs):
        return ys[-1]
    return ys[k - 1] + (x - xs[k - 1]) * (ys[k] - ys[k - 1]) / (xs[k] - xs[k - 1])


@dataclass(frozen=True)
class _MeasuredPeriod:
    r"""The period measured in a single-clearance mode's exact gap system, as a factor
    on the force law's period (docs/theory.md §4b).

    .. math::

        T(W) = T_{law}(W)\, r(W / \varepsilon_{ref}), \qquad
        r_k = \frac{P_k\, T_c}{T_{law}(\rho_k \varepsilon_{ref})}

    with ``P_k`` the measured period over the contact period ``T_c`` at the level
    ``rho_k`` (:class:`~jointnet.impact.measure.ImpactDrop`). ``r`` is linear in ``rho``
    between levels and held outside them, like the drop, and 1 at or below the contact
    point, where the joint does not impact and the law's floating segment holds. The
    factor rather than the measured period itself is interpolated: the levels are a
    factor 3 apart, and the law carries the period's shape between them.

    Examples
    --------
    >>> mp = _MeasuredPeriod(1e-3, (1.5, 4.5), (1.04, 1.02))
    >>> round(mp.at(3e-3), 12), mp.at(9e-3), mp.at(0.8e-3)  # between, above, below the levels
    (1.03, 1.02, 1.0)
    >>> mp.at_array(np.array([3e-3, 0.8e-3])).round(12).tolist()
    [1.03, 1.0]
    """

    eps_ref: float  # m
    rho: tuple[float, ...]  # levels W / eps_ref (-), ascending
    ratio: tuple[float, ...]  # r_k (-)

    def at(self, w: float) -> float:
        """``r`` at the peak ``w`` (m), in plain floats (the cycle loop)."""
        x = w / self.eps_ref
        if not x > 1.0:
            return 1.0
        return _interp_held(x, self.rho, self.ratio)

    def at_array(self, w: np.ndarray) -> np.ndarray:
        """``r`` at peaks ``w`` (m), any shape."""
        x = np.asarray(w, dtype=float) / self.eps_ref
        return np.where(x > 1.0, np.interp(x, self.rho, self.ratio), 1.0)


def _measured_period(law: ForceLaw, joints: tuple[JointDecayInput, ...]) -> _MeasuredPeriod | None:
    """The measured period of a single-clearance mode, or None (the force law's period).

    The rule, a property of the inputs: exactly one joint has a clearance (``eps > 0``;
    joints without one are rigid in the gap system as in the structure), and its
    impact drop was measured with its period. Its gap system then locks no other joint:
    it is the whole mode's structure, the motion the force law reads with one modal
    mass. With several clearance joints each gap system holds the others in contact
    while the mode releases them one after another, so a joint's measured period is
    not the mode's (docs/theory.md §4b, the sharing problem) and the law is kept.
    """
    clear = [jt for jt in joints if jt.eps > 0.0]
    if len(clear) != 1:
        return None
    jt = clear[0]
    drop = jt.impact_drop
    er = jt.eps_ref
    if drop is None or drop.period is None or not (np.isfinite(er) and er > 0.0):
        return None
    t_c = 1.0 / float(law.segment_frequency_hz[-1])
    t_law = np.asarray(period(law, drop.rho * er), dtype=float)
    ratio = drop.period * t_c / t_law
    if not np.all(np.isfinite(ratio) & (ratio > 0)):
        return None
    return _MeasuredPeriod(er, tuple(drop.rho.tolist()), tuple(ratio.tolist()))


@dataclass(frozen=True)
class _ProjectedPeriod:
    r"""The period of a single-clearance mode whose joint has one supported side, as a
    factor on the force law's period (docs/theory.md §1, *The crossing speed*).

    .. math::

        T(W) = T_{law}(W)\, \frac{f(a)}{f_c(a)}, \qquad a = W - \varepsilon_{ref}

    with ``f`` Eq. (2) (Eq. 3 for ``f0 = 0``) and ``f_c`` the same with the floating arc
    started at ``c`` times the speed at the contact point
    (:func:`jointnet.laws.transition.transition_frequency`, ``speed_ratio``): the free
    side turns about the joint with the momentum of the contact mode, i.e. with the
    contact mode's M-orthogonal projection on the floating mode. 1 at or below the
    contact point (no contact arc: the floating state's own motion).

    Examples
    --------
    >>> pp = _ProjectedPeriod(1e-3, 0.0, 10.0, 0.5)
    >>> round(pp.at(2e-3), 12), pp.at(0.5e-3)  # (1 + 4/pi) / (1 + 2/pi) at a = eps
    (1.388984529648, 1.0)
    """

    eps_ref: float  # m
    f0: float  # Hz, the floating segment's
    f1: float  # Hz, the contact segment's
    c: float  # - (speed_ratio)

    def at(self, w: float) -> float:
        """The factor at the peak ``w`` (m), in plain floats (the cycle loop)."""
        a = w - self.eps_ref
        if not a > 0.0 or self.f0 == self.f1:
            return 1.0
        arg = (self.f0, self.f1, self.eps_ref, a)
        return transition_frequency_scalar(*arg) / transition_frequency_scalar(*arg, self.c)

    def at_array(self, w: np.ndarray) -> np.ndarray:
        """The factor at peaks ``w`` (m), any shape (:meth:`at` elementwise)."""
        a = np.asarray(w, dtype=float) - self.eps_ref
        if self.f0 == self.f1:
            return np.ones_like(a)
        pos = a > 0.0
        a = np.where(pos, a, self.eps_ref)  # any overshoot > 0 where masked
        f = (self.f0, self.f1, self.eps_ref)
        ratio = transition_frequency(*f, a) / transition_frequency(*f, a, speed_ratio=self.c)
        return np.where(pos, ratio, 1.0)


def _period_rule(
    law: ForceLaw, joints: tuple[JointDecayInput, ...]
) -> _MeasuredPeriod | _ProjectedPeriod | None:
    """The period's correction of a single-clearance mode, or None (the force law's).

    A property of the inputs, for a mode with exactly one clearance joint (``eps > 0``):
    its measured period where its impact table carries one (both sides move,
    :func:`_measured_period`), else the projected crossing speed where the joint has a
    ``speed_ratio`` (one side supported: its impact table, if any, carries no period,
    :class:`_ProjectedPeriod`).
    Several clearance joints keep the law (docs/theory.md §4b).
    """
    mp = _measured_period(law, joints)
    if mp is not None:
        return mp
    clear = [jt for jt in joints if jt.eps > 0.0]
    c = clear[0].speed_ratio if len(clear) == 1 else None
    if c is None:
        return None
    er = clear[0].eps_ref
    if not (np.isfinite(er) and er > 0.0) or law.breakpoints.size != 1:
        return None
    f = law.segment_frequency_hz
    return _ProjectedPeriod(er, float(f[0]), float(f[-1]), float(c))


@dataclass(frozen=True)
class _Collective:
    r"""The collective measurement (:mod:`jointnet.impact.collective`) as two factors,
    each linear in the peak ``W`` between its points and held outside them: ``share`` on
    the joints' measured drops (at the drops' peaks), ``ratio`` on the force law's period
    (at the periods' peaks).

    .. math::

        s_k = \frac{D_k}{\sum_j D_j(W_k)}, \qquad
        r_k = \frac{P_k\, T_c}{T_{law}(W_k)}

    Examples
    --------
    >>> c = _Collective((1e-3, 3e-3), (0.5, 0.7), (1e-3, 3e-3), (1.2, 1.1))
    >>> round(c.at(2e-3), 12), c.at(5e-3)
    (1.15, 1.1)
    >>> c.share_at(np.array([0.5e-3, 2e-3])).round(12).tolist()
    [0.5, 0.6]
    """

    peak: tuple[float, ...]  # m, ascending: the drops'
    share: tuple[float, ...]  # -
    period_peak: tuple[float, ...]  # m, ascending: the periods'
    ratio: tuple[float, ...]  # -
    n_steps: int = 0  # the measurement's Moreau-Jean steps

    def scaled(self, c: float) -> _Collective:
        """The same factors for clearances scaled by ``c`` (> 0): at peaks ``c`` times
        theirs (rigid walls scale lengths, not times)."""
        c = float(c)
        return _Collective(tuple(x * c for x in self.peak), self.share,
                           tuple(x * c for x in self.period_peak), self.ratio,
                           self.n_steps)  # fmt: skip

    @staticmethod
    def blend(parts: list[_Collective], w) -> _Collective:
        """The weighted mean of factors (a geometry blend's nodes), each read linearly in
        the peak and held at its ends, on the union of their peaks."""
        pk = np.unique(np.concatenate([np.asarray(c.peak) for c in parts]))
        pp = np.unique(np.concatenate([np.asarray(c.period_peak) for c in parts]))
        sh = sum(wi * c.share_at(pk) for wi, c in zip(w, parts, strict=True))
        ra = sum(wi * c.at_array(pp) for wi, c in zip(w, parts, strict=True))
        return _Collective(tuple(pk.tolist()), tuple(np.asarray(sh).tolist()),
                           tuple(pp.tolist()), tuple(np.asarray(ra).tolist()),
                           sum(c.n_steps for c in parts))  # fmt: skip

    def at(self, w: float) -> float:
        """The period factor at the peak ``w`` (m), in plain floats (the cycle loop)."""
        return _interp_held(w, self.period_peak, self.ratio)

    def at_array(self, w: np.ndarray) -> np.ndarray:
        """The period factor at peaks ``w`` (m), any shape."""
        return np.interp(np.asarray(w, dtype=float), self.period_peak, self.ratio)

    def share_at(self, w: np.ndarray) -> np.ndarray:
        """The drops' factor at peaks ``w`` (m), any shape."""
        return np.interp(np.asarray(w, dtype=float), self.peak, self.share)


def _collective_factors(
    law: ForceLaw, cd: CollectiveDrop, tab: _DropTables, eps_ref: np.ndarray
) -> _Collective | None:
    """:class:`_Collective` of a measurement against the joints' tables and the law, or
    None where no point has a table sum to scale (every table below its contact point)
    or no finite period factor."""
    pk = np.asarray(cd.peak, dtype=float)
    if tab.index.size:
        d = tab(pk) * (pk[:, None] > eps_ref[tab.index][None, :])
        tot = d.sum(axis=1)
    else:
        tot = np.zeros(pk.size)
    ok = tot > 0
    pp = np.asarray(cd.period_peak, dtype=float)
    t_c = 1.0 / float(law.segment_frequency_hz[-1])
    ratio = np.asarray(cd.period) * t_c / np.asarray(period(law, pp), dtype=float)
    okp = np.isfinite(ratio) & (ratio > 0)
    if not (np.any(ok) and np.any(okp)):
        return None
    return _Collective(
        tuple(pk[ok].tolist()), tuple((np.asarray(cd.drop)[ok] / tot[ok]).tolist()),
        tuple(pp[okp].tolist()), tuple(ratio[okp].tolist()), int(cd.n_steps),
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class ModeDecayInput:
    r"""Everything the stepper needs for one mode, as plain data.

    The input of :func:`~jointnet.decay.cycle_stepper.step_decay`.

    Parameters
    ----------
    law : ForceLaw
        The mode's restoring force in the reference coordinate; its breakpoints are the
        finite positive ``eps_ref`` of the joints times ``slack_scale`` (checked), its
        last slope is ``k*``.
    joints : sequence of JointDecayInput
        The joints, in the model's order (names unique).
    delta_sl : float
        Structural logarithmic decrement (-), in [0, 1).
    mode : int
        1-based mode number, for reports.
    measured_period : bool
        Where the mode has a single clearance joint, correct the force law's period
        (:func:`_period_rule`; default True): by the period measured in the joint's
        exact gap system where its impact table carries one (:func:`_measured_period`),
        else by the projected crossing speed where the joint has a ``speed_ratio``
        (:class:`_ProjectedPeriod`). False: the force law's period everywhere.
    collective : CollectiveDrop, optional
        The mode's impact drop and period measured with every clearance at once
        (:mod:`jointnet.impact.collective`): the joints' measured drops are scaled by
        its share (:meth:`impact_drop_at`) and the law's period by its ratio
        (:class:`_Collective`; with ``measured_period``). A sweep's samples carry
        their base's factors instead (a :class:`_Collective`: the base's sharing, not
        one recomputed against the sample's own tables). None (the default): the
        joints' drops add.
    slack_scale : float
        ``alpha`` (-), > 0: the law's breakpoints over the joints' ``eps_ref``
        (:func:`jointnet.decay.slack.offset_consistent`; default 1). Only the period
        reads the law's breakpoints; every joint's contact, overshoot and losses stay
        on its own ``eps_ref``.

    Attributes
    ----------
    f_contact_hz : float
        All joints in contact: ``sqrt(k*/m*)/(2 pi)`` (Hz).
    f_floating_hz : float
        All joints floating: the innermost segment's frequency (Hz), 0 for a mechanism.
    m_star, k_star : float
        Modal mass (kg) and contact stiffness (N/m) in the reference coordinate.
    names : tuple of str
    eps, eps_ref : ndarray of shape (n_joints,)
        Clearances in own units (m or rad) and in the reference coordinate (m).
    kind : tuple of str
        Friction law per joint: ``"constricted"``, ``"small_clearance"``, ``"none"``.
    moment_per_ref, force_per_ref : ndarray of shape (n_joints,)
        ``M0`` (N m/m) and ``P`` (N/m) per metre of overshoot, 0 without friction.
    gravity_loss_j : ndarray of shape (n_joints,)
        ``E_FLg`` of Eq. (37) per cycle in contact (J), 0 without gravity.
    impact_gradient_ref : ndarray of shape (n_joints,)
        ``C_ref = s C / psi`` (m/s), Eq. (28) mapped to the reference coordinate and
        weighted by the pair's share of the mode (:func:`impact_gradient_ref`), 0
        without impact.
    impact_share : ndarray of shape (n_joints,)
        ``s_j`` (:func:`impact_share`), 0 without impact.
    xi_sl : float
        ``1 - (1 - delta_sl)^2`` (-).
    period_source : str
        ``"measured"`` where the measured period is used, ``"projected"`` where the
        projected crossing speed is, ``"collective"`` where the collective
        measurement's is, else ``"law"``.

    Examples
    --------
    >>> from jointnet.decay.force_law import force_law
    >>> law = force_law([1e-3], [0.0, 4000.0], 1.0)
    >>> inp = ModeDecayInput(law, [JointDecayInput("pin", 1e-3, 1e-3)])
    >>> round(inp.f_contact_hz, 6), inp.f_floating_hz
    (10.065842, 0.0)
    """

    law: ForceLaw
    joints: tuple[JointDecayInput, ...]
    delta_sl: float = 0.0
    mode: int = 1
    measured_period: bool = True
    slack_scale: float = 1.0
    collective: CollectiveDrop | _Collective | None = None
    names: tuple[str, ...] = field(init=False, repr=False)
    eps: np.ndarray = field(init=False, repr=False)
    eps_ref: np.ndarray = field(init=False, repr=False)
    kind: tuple[str, ...] = field(init=False, repr=False)
    moment_per_ref: np.ndarray = field(init=False, repr=False)
    force_per_ref: np.ndarray = field(init=False, repr=False)
    gravity_loss_j: np.ndarray = field(init=False, repr=False)
    impact_gradient_ref: np.ndarray = field(init=False, repr=False)
    impact_share: np.ndarray = field(init=False, repr=False)
    xi_sl: float = field(init=False, repr=False)
    _tab: _DropTables = field(init=False, repr=False)
    _sc: _SmallClearanceGroup = field(init=False, repr=False)
    _cs: _ConstrictedGroup = field(init=False, repr=False)
    _solved: tuple = field(init=False, repr=False)  # (index, eps_ref, E_FL(a) closure)
    _order: np.ndarray = field(init=False, repr=False)
    _period: _MeasuredPeriod | _ProjectedPeriod | _Collective | None = field(
        init=False, repr=False
    )
    _coll: _Collective | None = field(init=False, repr=False)

    def __post_init__(self) -> None:
        joints, names, d = _checked_mode_input(self.law, self.joints, self.delta_sl, self.mode)
        eps = np.array([jt.eps for jt in joints], dtype=float)
        eps_ref = np.array([jt.eps_ref for jt in joints], dtype=float)
        alpha = _num(self.slack_scale, "slack_scale", strict=True)
        _check_breakpoints(self.law, alpha * eps_ref)  # exact for the default scale 1
        sc, cs, solved, mpa, fpa = _friction_groups(joints, eps_ref)
        grav = np.zeros(len(joints))
        for j, jt in enumerate(joints):
            if jt.gravity is not None:
                gr = jt.gravity
                grav[j] = gr.mu * gr.m * gr.g * gr.d * gr.theta0
        cref, shares, tables = _impact_terms(joints)

        set_ = object.__setattr__
        set_(self, "joints", joints)
        set_(self, "slack_scale", alpha)
        set_(self, "delta_sl", d)
        set_(self, "names", names)
        set_(self, "eps", frozen_array(eps))
        set_(self, "eps_ref", frozen_array(eps_ref))
        set_(self, "kind", tuple(jt.kind for jt in joints))
        set_(self, "moment_per_ref", frozen_array(mpa))
        set_(self, "force_per_ref", frozen_array(fpa))
        set_(self, "gravity_loss_j", frozen_array(grav))
        set_(self, "impact_gradient_ref", frozen_array(cref))
        set_(self, "impact_share", frozen_array(shares))
        set_(self, "xi_sl", 1.0 - (1.0 - d) ** 2)
        raw = _DropTables.of(tables)
        coll = None
        if isinstance(self.collective, _Collective):
            coll = self.collective  # a base's factors, carried to a sample (jointnet.sweeps)
        elif self.collective is not None:
            if not isinstance(self.collective, CollectiveDrop):
                raise InputError("must be a CollectiveDrop or None", item="collective")
            coll = _collective_factors(self.law, self.collective, raw, eps_ref)
        set_(self, "_coll", coll)
        set_(self, "_tab", raw)
        set_(self, "_sc", sc)
        set_(self, "_cs", cs)
        set_(self, "_solved", solved)
        set_(self, "_order", np.argsort(eps_ref, kind="stable"))
        if not isinstance(self.measured_period, bool):
            raise InputError(
                f"must be True or False, got {self.measured_period!r}", item="measured_period"
            )
        rule = coll if coll is not None else _period_rule(self.law, joints)
        set_(self, "_period", rule if self.measured_period else None)

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    @property
    def period_source(self) -> str:
        if self._period is None:
            return "law"
        if isinstance(self._period, _Collective):
            return "collective"
        return "measured" if isinstance(self._period, _MeasuredPeriod) else "projected"

    def period_s(self, w) -> np.ndarray:
        """Period (s) at peaks ``w`` (m): the force law's, times the measured or the
        projected factor where the mode has one (:func:`_period_rule`); ``inf`` for a
        mechanism peak."""
        t = np.asarray(period(self.law, w), dtype=float)
        return t if self._period is None else t * self._period.at_array(w)

    @property
    def has_impact(self) -> bool:
        """Any joint loses energy by impact (either law)."""
        return bool(np.any(self.impact_gradient_ref > 0) or self._tab.index.size)

    def impact_drop_at(self, w: np.ndarray, f: np.ndarray) -> np.ndarray:
        """Impact drop per cycle (m) of every joint at cycle-start peaks ``w`` (m) with
        frequencies ``f`` (Hz): ``C_ref / f`` (Eq. 28) or the measured table, shape
        ``(len(w), n_joints)``; 0 for joints not in contact (``w <= eps_ref``)."""
        w = np.asarray(w, dtype=float).reshape(-1)
        f = np.asarray(f, dtype=float).reshape(-1)
        d = self.impact_gradient_ref[None, :] / f[:, None]
        tab = self._tab
        if tab.index.size:
            t = tab(w)
            if self._coll is not None:
                t *= self._coll.share_at(w)[:, None]  # the collective's sharing
            d[:, tab.index] += t
        d *= w[:, None] > self.eps_ref[None, :]
        return d

    @property
    def m_star(self) -> float:
        return float(self.law.modal_mass)

    @property
    def k_star(self) -> float:
        return float(self.law.stiffness[-1])

    @property
    def f_contact_hz(self) -> float:
        return float(self.law.segment_frequency_hz[-1])

    @property
    def f_floating_hz(self) -> float:
        return float(self.law.segment_frequency_hz[0])


def _checked_mode_input(
    law, joints, delta_sl, mode
) -> tuple[tuple[JointDecayInput, ...], tuple[str, ...], float]:
    """:class:`ModeDecayInput`'s arguments checked: the joints as a tuple, their names
    (unique) and ``delta_sl`` in [0, 1) as a float."""
    if not isinstance(law, ForceLaw):
        raise InputError("must be a ForceLaw", item="law")
    joints = tuple(joints)
    for jt in joints:
        if not isinstance(jt, JointDecayInput):
            raise InputError(f"not a JointDecayInput: {jt!r}", item="joints")
    names = tuple(jt.name for jt in joints)
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(f"duplicate joint name {dup!r}", item="joints")
    d = _num(delta_sl, "delta_sl")
    if d >= 1.0:
        raise InputError(f"must lie in [0, 1), got {d!r}", item="delta_sl")
    if isinstance(mode, bool) or not isinstance(mode, int) or mode < 1:
        raise InputError(f"must be a positive integer, got {mode!r}", item="mode")
    if not law.stiffness[-1] > 0:
        raise InputError("the all-contact stiffness k* must be > 0", item="law")
    return joints, names, d


def _check_breakpoints(law: ForceLaw, eps_ref: np.ndarray) -> None:
    """The force law's breakpoints > 0 must be the joints' finite ``eps_ref > 0`` (m),
    as passed: the caller scales them by the input's ``slack_scale``."""
    finite = eps_ref[np.isfinite(eps_ref) & (eps_ref > 0)]
    bps = law.breakpoints[law.breakpoints > 0]
    if finite.size != bps.size or not np.allclose(np.sort(finite), bps, rtol=1e-12, atol=0):
        raise InputError(
            f"the force law's breakpoints ({bps.size} > 0) must be the joints' finite "
            f"eps_ref > 0 ({finite.size})",
            item="law",
        )


def _friction_groups(
    joints: tuple[JointDecayInput, ...], eps_ref: np.ndarray
) -> tuple[_SmallClearanceGroup, _ConstrictedGroup, tuple, np.ndarray, np.ndarray]:
    """The joints' friction sorted for the stepper: the small-clearance group
    (Eq. 25), the constricted group with a fixed effective length (Eq. 23), the
    constricted joints whose length is solved per call ``(index, eps_ref, E_FL/a^2
    closures)``, and ``M0, P`` per metre of overshoot (N m/m, N/m; 0 without friction)."""
    sc_i, sc_c2 = [], []
    cs_i: list[int] = []
    solved_i, solved_fn = [], []
    mpa = np.zeros(len(joints))
    fpa = np.zeros(len(joints))
    for j, jt in enumerate(joints):
        fr = jt.friction
        if isinstance(fr, SmallClearanceFriction):
            sc_i.append(j)
            sc_c2.append(_small_clearance_c2(fr))
        elif isinstance(fr, ConstrictedFriction):
            if fr.k_alpha is None and fr.reaction is None:
                cs_i.append(j)
            else:
                # the single-joint closure (effective length solved per call) with
                # k = 8 returns E_FL / a^2
                solved_i.append(j)
                solved_fn.append(fr._xi_fn(8.0))
        if fr is not None:
            mpa[j] = fr.moment_per_amplitude
            fpa[j] = fr.force_per_amplitude

    sc_idx = np.array(sc_i, dtype=int)
    sc_c2_arr = np.array(sc_c2, dtype=float)
    o = np.argsort(eps_ref[sc_idx], kind="stable") if sc_idx.size else sc_idx
    sc = _SmallClearanceGroup(sc_idx[o], eps_ref[sc_idx[o]], sc_c2_arr[o])
    ci = np.array(cs_i, dtype=int)
    ci = ci[np.argsort(eps_ref[ci], kind="stable")] if ci.size else ci

    def attr(name: str) -> np.ndarray:
        return np.array([getattr(joints[j].friction, name) for j in ci], dtype=float)

    cs = _ConstrictedGroup(
        ci, eps_ref[ci], attr("mu"), attr("b"), attr("h"), attr("n"), attr("E"),
        attr("I"), attr("l"), mpa[ci], fpa[ci],
    )  # fmt: skip
    solved = (np.array(solved_i, dtype=int), eps_ref[solved_i], solved_fn)
    return sc, cs, solved, mpa, fpa


def _impact_terms(
    joints: tuple[JointDecayInput, ...],
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, ImpactDrop]]]:
    """Each joint's impact: ``C_ref`` (m/s, Eq. 28 mapped by :func:`impact_gradient_ref`)
    and its share ``s`` (0 without Eq. 28), and the measured tables ``(index, table
    scaled to the joint's eps_ref)`` of the joints that lose by them."""
    cref = np.zeros(len(joints))
    shares = np.zeros(len(joints))
    tables: list[tuple[int, ImpactDrop]] = []
    for j, jt in enumerate(joints):
        if jt.impact_drop is not None and np.isfinite(jt.eps_ref) and jt.eps_ref > 0:
            if float(np.max(jt.impact_drop.drop)) > 0:
                tables.append((j, jt.impact_drop.scaled(jt.eps_ref)))
        elif jt.impact is not None and np.isfinite(jt.eps_ref) and jt.impact_share > 0:
            shares[j] = jt.impact_share
            if jt.impact_psi is None:
                # psi = eps / eps_ref: Eq. (28) is linear in eps, so C/psi = C(eps_ref)
                cref[j] = jt.impact_share * jt.impact.gradient(jt.eps_ref)
            else:
                cref[j] = float(
                    impact_gradient_ref(jt.impact.gradient(jt.eps), jt.impact_share, jt.impact_psi)
                )
    return cref, shares, tables
