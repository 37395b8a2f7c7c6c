r"""Cycle-by-cycle free decay of one structural mode with many joints (docs/theory.md §R2.4-6).

The paper's Sec. II.E generalised from one joint to a whole structure, one nonlinear
mode at a time, in the mode's reference coordinate ``W`` (the peak of the user's
reference DOF, m). Cycle ``i`` starts at the peak ``W = W^{i-1}`` (``W^0 = peak0``):

1. **Frequency.** ``f^i = 1 / T(W)``, the exact period of the mode's piecewise-linear
   force law (:mod:`jointnet.decay.force_law`; Eq. 2 for one joint); ``t^i = t^{i-1} + 1/f^i``.
2. **Energy.** ``E_I = V(W)``, the potential energy of the force law at the peak (the
   paper's ``k a^2 / 2`` for one joint with ``k0 = 0``).
3. **Losses of each joint ``j`` in contact** (``W > eps_ref_j``), with its overshoot in
   the reference coordinate ``a_j = W - eps_ref_j`` (the paper's ``a``, docs/theory.md §R1):

   - friction, Eq. (23) (constricted) or Eq. (25) (small clearance), with
     ``M0_j = (M0/a)_j a_j`` and ``P_j = (P/a)_j a_j`` from the contact mode;
   - gravity friction, Eq. (37), a constant ``mu m g d theta0`` per cycle in contact;
   - impact: the decrement gradient ``C`` of Eq. (28) at the joint's own clearance,
     weighted by the share of the mode its two sides carry and mapped to the reference
     coordinate, ``C_ref = s C / psi`` (:func:`impact_share`,
     :func:`impact_gradient_ref`): the pair (sides of masses ``m_a, m_b`` moving with the
     joint's amplitude ``u = psi F(W)/k*``) loses ``(m_a + m_b) omega^2 u C / f`` per
     cycle, the two-cantilever law's ``E_pair 2C/(f u)``, and no more than the mode
     holds (``s <= 1``; ``s = 1`` for a bridge, whose sides are the whole structure, as
     in the paper's configuration 2; side masses capped at the structure's). Checked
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

import dataclasses
import math
from bisect import bisect_left
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from jointnet.decay.force_law import ForceLaw, period, period_scalar
from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SmallClearanceFriction,
    _num,
)
from jointnet.errors import InputError
from jointnet.impact.measure import ImpactDrop
from jointnet.model import IMPACT_LAWS, frozen_array  # IMPACT_LAWS: re-exported here

__all__ = [
    "JointDecayInput",
    "ModeDecayInput",
    "Decay",
    "step_decay",
    "decay_input",
    "predict_decay",
    "MECHANISMS",
    "impact_share",
    "impact_gradient_ref",
]


#: Keys of :attr:`Decay.xi_mechanism`.
MECHANISMS: tuple[str, ...] = ("friction", "impact", "gravity", "structural")

_MAX_CYCLES = 1_000_000
_NEWTON_MAX = 60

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
    slip0 = slip0 * (M0 >= c * l / 3.0 + mu * h * (r + abs(r)) / 4.0)  # (r + |r|)/2 = max(r, 0)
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
    """The measured impact tables of a mode's joints, padded for vectorised lookup."""

    index: np.ndarray  # (t,) joints with a table
    rho: np.ndarray  # (t, p) levels W / eps_ref, ascending, padded with the last
    drop: np.ndarray  # (t, p) D / eps_ref
    eps_ref: np.ndarray  # (t,)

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
        return (drop[cols, k] + (xc - rho[cols, k]) * self._slope[cols, k]) * self.eps_ref[None, :]

    @property
    def _slope(self) -> np.ndarray:
        """Slope of each segment, ``(t, p - 1)`` (0 where padded or of zero width)."""
        span = np.diff(self.rho, axis=1)
        ok = span > 0
        return np.where(ok, np.diff(self.drop, axis=1) / np.where(ok, span, 1.0), 0.0)


@dataclass(frozen=True, eq=False)
class ModeDecayInput:
    r"""Everything :func:`step_decay` needs for one mode, as plain data.

    Parameters
    ----------
    law : ForceLaw
        The mode's restoring force in the reference coordinate; its breakpoints are the
        finite positive ``eps_ref`` of the joints (checked), its last slope is ``k*``.
    joints : sequence of JointDecayInput
        The joints, in the model's order (names unique).
    delta_sl : float
        Structural logarithmic decrement (-), in [0, 1).
    mode : int
        1-based mode number, for reports.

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

    def __post_init__(self) -> None:
        if not isinstance(self.law, ForceLaw):
            raise InputError("must be a ForceLaw", item="law")
        joints = tuple(self.joints)
        for jt in joints:
            if not isinstance(jt, JointDecayInput):
                raise InputError(f"not a JointDecayInput: {jt!r}", item="joints")
        names = tuple(jt.name for jt in joints)
        if len(set(names)) != len(names):
            dup = next(n for n in names if names.count(n) > 1)
            raise InputError(f"duplicate joint name {dup!r}", item="joints")
        d = _num(self.delta_sl, "delta_sl")
        if d >= 1.0:
            raise InputError(f"must lie in [0, 1), got {d!r}", item="delta_sl")
        if isinstance(self.mode, bool) or not isinstance(self.mode, int) or self.mode < 1:
            raise InputError(f"must be a positive integer, got {self.mode!r}", item="mode")
        if not self.law.stiffness[-1] > 0:
            raise InputError("the all-contact stiffness k* must be > 0", item="law")

        eps = np.array([jt.eps for jt in joints], dtype=float)
        eps_ref = np.array([jt.eps_ref for jt in joints], dtype=float)
        finite = eps_ref[np.isfinite(eps_ref) & (eps_ref > 0)]
        bps = self.law.breakpoints[self.law.breakpoints > 0]
        if finite.size != bps.size or not np.allclose(np.sort(finite), bps, rtol=1e-12, atol=0):
            raise InputError(
                f"the force law's breakpoints ({bps.size} > 0) must be the joints' finite "
                f"eps_ref > 0 ({finite.size})",
                item="law",
            )

        sc_i, sc_c2 = [], []
        cs_i: list[int] = []
        solved_i, solved_fn = [], []
        mpa = np.zeros(len(joints))
        fpa = np.zeros(len(joints))
        grav = np.zeros(len(joints))
        cref = np.zeros(len(joints))
        shares = np.zeros(len(joints))
        tables: list[tuple[int, ImpactDrop]] = []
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
            if jt.gravity is not None:
                gr = jt.gravity
                grav[j] = gr.mu * gr.m * gr.g * gr.d * gr.theta0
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
                        impact_gradient_ref(
                            jt.impact.gradient(jt.eps), jt.impact_share, jt.impact_psi
                        )
                    )

        def by_eps(idx: list[int]) -> np.ndarray:
            arr = np.array(idx, dtype=int)
            return arr[np.argsort(eps_ref[arr], kind="stable")] if arr.size else arr

        sc_idx = np.array(sc_i, dtype=int)
        sc_c2_arr = np.array(sc_c2, dtype=float)
        o = np.argsort(eps_ref[sc_idx], kind="stable") if sc_idx.size else sc_idx
        sc = _SmallClearanceGroup(sc_idx[o], eps_ref[sc_idx[o]], sc_c2_arr[o])
        ci = by_eps(cs_i)

        def attr(name: str) -> np.ndarray:
            return np.array([getattr(joints[j].friction, name) for j in ci], dtype=float)

        cs = _ConstrictedGroup(
            ci, eps_ref[ci], attr("mu"), attr("b"), attr("h"), attr("n"), attr("E"),
            attr("I"), attr("l"), mpa[ci], fpa[ci],
        )  # fmt: skip

        set_ = object.__setattr__
        set_(self, "joints", joints)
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
        set_(self, "_tab", _DropTables.of(tables))
        set_(self, "_sc", sc)
        set_(self, "_cs", cs)
        set_(self, "_solved", (np.array(solved_i, dtype=int), eps_ref[solved_i], solved_fn))
        set_(self, "_order", np.argsort(eps_ref, kind="stable"))

    @property
    def n_joints(self) -> int:
        return len(self.joints)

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
            d[:, tab.index] += tab(w)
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
        peak (m): the distance into the force law's current segment; the paper's ``a``
        for one joint; 0 when no joint is in contact.
    freq_hz : ndarray, shape (n_cycles,)
        Frequency of each cycle (Hz), exact for the force law at its starting peak.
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
    >>> law = force_law([1e-3], [0.0, 4000.0], 1.0)
    >>> pin = JointDecayInput("pin", 1e-3, 1e-3, impact=Impact(1.0, 10.0, 15.0, 0.0))
    >>> d = step_decay(ModeDecayInput(law, [pin]), 5e-3, cycles=1000)
    >>> d.n_cycles, d.stop_reason, round(float(d.peak_m[0]), 9)
    (3, 'ended', 0.003695749)
    >>> round(float(d.switch_t_s[0]), 6)  # the pin stops making contact (s)
    0.38578
    """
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
    sc, cs = inp._sc, inp._cs
    sv_idx, sv_eps, sv_fn = inp._solved
    n_sv = sv_idx.size
    sorted_eps = inp.eps_ref[inp._order]
    grav_cum = np.concatenate(([0.0], np.cumsum(inp.gravity_loss_j[inp._order]))).tolist()
    imp_sel = inp.impact_gradient_ref > 0
    imp_sel[inp._tab.index] = True
    imp_idx = np.flatnonzero(imp_sel)
    imp_idx = imp_idx[np.argsort(inp.eps_ref[imp_idx], kind="stable")]
    imp_eps = inp.eps_ref[imp_idx]
    imp_c = inp.impact_gradient_ref[imp_idx]
    has_imp = imp_idx.size > 0
    has_tab = inp._tab.index.size > 0
    imp_cum = np.concatenate(([0.0], np.cumsum(imp_c))).tolist()
    crossings: list[tuple[int, int, float]] = []
    sc_eps_l, cs_eps_l, sv_eps_l = sc.eps_ref.tolist(), cs.eps_ref.tolist(), sv_eps.tolist()
    imp_eps_l = imp_eps.tolist()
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
    for i in range(max_cycles):
        f_w, v, _ = law.fv(w)
        if freq_inside:
            f = 1.0 / period_scalar(plaw, w)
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
                # the impact drop of the cycle: the peak falls at the rate sum D_j per
                # cycle (C_j / f, or the measured D_j(w)) of the joints still in contact;
                # a joint stops adding when the peak reaches its eps_ref (tau_j < 1,
                # recorded for the per-joint shares)
                if has_tab:
                    dk = inp.impact_drop_at(np.array([w]), np.array([f]))[0, imp_idx[:n]]
                    cum = np.concatenate(([0.0], np.cumsum(dk))).tolist()
                else:
                    cum = [c / f for c in imp_cum[: n + 1]]
                w_cur, used, k = w, 0.0, n
                while k:
                    rate = cum[k]
                    if rate <= 0.0:
                        break  # the joints still in contact lose nothing at this peak
                    e = imp_eps_l[k - 1]
                    need = (w_cur - e) / rate
                    if used + need >= 1.0:
                        w_cur -= rate * (1.0 - used)
                        break
                    # the elapsed fraction itself, not 1 - remainder: it may be tiny
                    used += need
                    w_cur = stop_at = e
                    k -= 1
                    crossings.append((i, k, used))
                dsum = w - w_cur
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
    f_arr = np.array(f_l) if freq_inside else 1.0 / np.asarray(period(plaw, ws), dtype=float)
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

    # a: distance into the force law's segment that holds the end peak
    b = inp.law.breakpoints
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


# --- from the model -------------------------------------------------------------------


def _side_mass(model, nodes: np.ndarray) -> float:
    """Mass of a node set (kg): beam elements with both ends in it, and point masses."""
    from jointnet.graph import element_lengths

    inside = np.zeros(model.n_nodes, dtype=bool)
    inside[nodes] = True
    el = np.asarray(model.elements, dtype=int)
    keep = inside[el[:, 0]] & inside[el[:, 1]]
    rho_a = np.array([model.materials[s.material].rho * s.A for s in model.sections])
    beam = float(np.sum((rho_a[model.element_section] * element_lengths(model))[keep]))
    point = sum(pm.mass * int(np.count_nonzero(inside[pm.nodes])) for pm in model.masses)
    return beam + float(point)


def _contact_psi(jm, p: int) -> float:
    """``psi``: joint ``p``'s motion along its clearance direction in the contact mode.

    The direction is the unit opening ``Delta / |Delta|`` of the joint's noncontact shape
    over its clearance entries, the direction along which ``JointModes`` measures the
    side masses; the motion is that of node b (in contact, side a's rigid extension at
    node b moves the same along the clearance entries). Per unit reference amplitude.
    """
    from jointnet.reduction.joint_frame import joint_rows_compact

    S = jm.entries[p]
    rel = jm.system.clearance.rel_dof[S]
    d = np.asarray(jm.delta[p, rel], dtype=float)
    nd = float(np.linalg.norm(d))
    if not np.isfinite(nd) or nd == 0.0:
        return 0.0
    cols, _, gb = joint_rows_compact(jm.system, int(jm.joints[p]))
    u = gb[rel] @ np.asarray(jm.shape_contact, dtype=float)[cols]
    return abs(float(d @ u)) / nd


def _param(jt, key: str, joint: str) -> float:
    if key not in jt.params or jt.params[key] is None:
        raise InputError(
            f"needs '{key}' for the {jt.kind} friction law", item=f"joints.{jt.name}.{key}"
        )
    return float(jt.params[key])


def _friction(model, jt, joint_name: str, M0: float, P: float) -> Friction | None:
    """The friction mechanism of a joint type (per metre of reference overshoot)."""
    if jt.kind not in ("small_clearance", "constricted"):
        return None
    mu = _param(jt, "mu", joint_name)
    h = _param(jt, "h", joint_name)
    l_ = _param(jt, "l", joint_name)
    E = _param(jt, "E", joint_name)
    b = _param(jt, "b", joint_name)
    # the joint's own section: b x h rectangle unless the model gives I
    I_ = float(jt.params["I"]) if jt.params.get("I") is not None else b * h**3 / 12.0
    name = f"{joint_name}:friction"
    if jt.kind == "small_clearance":
        return SmallClearanceFriction(mu, h, E, I_, l_, M0, P, name=name)
    n = _param(jt, "n", joint_name)
    k_alpha = jt.params.get("k_alpha")
    if k_alpha is not None:
        return ConstrictedFriction(
            mu, b, h, n, E, I_, M0, P, k_alpha=float(k_alpha),
            k_beta=float(jt.params.get("k_beta") or 0.0), l_max=l_, name=name,
        )  # fmt: skip
    return ConstrictedFriction(mu, b, h, n, E, I_, M0, P, l=l_, name=name)


def _constricted_m0_p(model, jm, joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``M0`` (N m) and ``P`` (N) per unit reference amplitude of joints with no clearance.

    The contact mode's joint forces (inertia included), read as
    :func:`jointnet.reduction.joint_modes` reads them for a rotation clearance about the
    pin axis ``e3``: the bending moment about ``e3`` and the shear across it.
    """
    from jointnet.fe import joint_forces
    from jointnet.reduction.joint_frame import m0_p

    if not joints.size:
        return np.zeros(0), np.zeros(0)
    omega = 2.0 * np.pi * jm.f_contact
    forces = joint_forces(jm.system, np.asarray(jm.shape_contact), omega=omega)
    m0 = np.zeros(joints.size)
    p = np.zeros(joints.size)
    for i, j in enumerate(joints):
        m0[i], p[i] = m0_p(model, int(j), np.array([5]), forces[int(j)])
    return m0, p


def decay_input(
    model, jm, mode: int | None = None, *, states=None, calibration=None, peak0=None,
    impact_law: str | None = None, impact_cache=None, progress=None,
) -> ModeDecayInput:
    r"""Map one mode's joint modes and the model's joint parameters to a :class:`ModeDecayInput`.

    .. math::

        k_s = m^*_c\,(2\pi f_s)^2, \qquad a_j = W - \varepsilon_{ref,j}, \qquad
        M_{0,j} = \hat M_{0,j}\, a_j, \quad P_j = \hat P_j\, a_j

    Readings (documented in ``docs/decay.md``):

    - **Force law.** Breakpoints: the finite ``eps_ref`` of the clearance joints. The
      slope of each segment is ``m*_c (2 pi f_s)^2`` with ``f_s`` the frequency of the
      nested release state in which the joints whose ``eps_ref`` exceeds the segment
      float (:func:`jointnet.reduction.nested_states`) and ``m*_c`` the contact mode's
      modal mass: each state keeps its own frequency in a one-mass model. Joints that
      the mode never closes (``eps_ref = inf``) float in every state.
    - **Friction.** ``small_clearance`` joints: Eq. (25) with ``mu, h, l, E`` and
      ``I = b h^3 / 12`` (or ``I`` given) and ``M0, P`` per unit reference amplitude from
      the contact mode (``JointModes.M0, P``). ``constricted`` joints have no clearance:
      ``eps_ref = 0`` (always in contact, ``a_j = W``), Eq. (23) with ``n`` and the
      length ``l`` (or solved from Eq. 21 when ``k_alpha`` is given, capped at ``l``);
      their ``M0, P`` come from the contact mode's joint forces. Pins (``clearance``)
      carry no friction (the paper's configuration 2: ``M0 = 0``).
    - **Gravity** (``analysis.gravity``): Eq. (37) for a rotation clearance with ``d``
      given, with ``m`` the mass carried by the joint: the unsupported side's mass where
      the joint is a bridge with exactly one supported side (``jointnet.graph``), and
      ``g = |gravity|``. Elsewhere the weight on the joint is not determined by the
      graph and Eq. (37) is not applied.
    - **Impact.** Every clearance joint whose two sides both move: Eq. (28) at its own
      clearance with ``rho = m_a / m_b``, ``f_a, f_b`` of the sides (``JointModes``),
      ``e`` (default 0) and ``analysis.impact_calibration`` (default the paper's
      constants), with ``psi`` the joint's motion along its clearance direction in the
      contact mode per unit reference and the share
      ``s = min(1, (m_a + m_b) psi^2 / m*)`` of the mode its sides carry (1 for a graph
      bridge: the sides are the whole structure), so ``C_ref = s C / psi``; ``m_a, m_b``
      (in ``s`` and in ``rho``) capped at the structure's mass
      (:func:`impact_share`). A side held by a support has ``m = inf``: ``rho = 0`` and
      no impact loss, as for the paper's configuration 1 (impact negligible). A joint
      that does not move in the contact mode (``psi = 0``) has no impact loss.

    Parameters
    ----------
    model : Model
    jm : JointModes
        From :func:`jointnet.reduction.joint_modes` for the mode.
    mode : int, optional
        Checked against ``jm.mode``.
    states : NestedStates, optional
        Computed from ``jm`` when not given.
    calibration : ImpactCalibration, optional
        Constants of Eq. (28); default ``analysis.impact_calibration`` or the paper's.
    peak0 : float, optional
        Initial peak of the reference (m): the measured impact tables cover it; default
        ``analysis.amplitude`` (else up to ``jointnet.impact.measure.RHO_MAX``).
    impact_law : {"auto", "structure", "paper"}, optional
        Default ``analysis.impact_law``. ``"auto"`` (the default) or ``"structure"``:
        every impacting joint's drop per cycle measured on its own sides
        (:func:`jointnet.impact.law.structure_drops`), bridges and joints in loops
        alike; ``"paper"``: Eq. (28) mapped as described above (docs/theory.md §4b).
    impact_cache : DropCache, optional
        Reused measured tables (:class:`jointnet.impact.law.DropCache`).
    progress : callable, optional
        ``progress(done, total)`` over the nested release states.

    Returns
    -------
    ModeDecayInput

    Raises
    ------
    InputError
        No reference DOF (the force law lives in the reference coordinate), or a joint
        parameter missing for its friction law.

    Examples
    --------
    The paper's configuration 2: the pin closes at 1 mm of the reference (its own
    clearance: the reference is the pin node), 10.2 Hz in contact, 8.2 Hz floating.

    >>> import tempfile, jointnet
    >>> from jointnet.catalogue import write_structure_files
    >>> from jointnet.reduction import joint_modes
    >>> files = write_structure_files("paper-config2", tempfile.mkdtemp(), options={"elements": 20})
    >>> model = jointnet.load(files["model"])
    >>> inp = decay_input(model, joint_modes(model, 1))
    >>> round(inp.f_contact_hz, 3), round(inp.f_floating_hz, 3), round(float(inp.eps_ref[0]), 6)
    (10.215, 8.215, 0.001)
    """
    from jointnet.laws.impact import PAPER_IMPACT, load_impact_calibration
    from jointnet.reduction import nested_states

    if mode is not None and int(mode) != int(jm.mode):
        raise InputError(f"the joint modes are of mode {jm.mode}, not {mode}", item="mode")
    if jm.reference is None or jm.normalisation_contact != "reference":
        raise InputError(
            "needs a reference DOF: the decay is stepped in its coordinate",
            file=str(model.source) if model.source else None,
            item="analysis.reference",
        )
    an = model.analysis
    if calibration is not None:
        cal = calibration
    elif an.impact_calibration:
        cal = load_impact_calibration(an.impact_calibration)
    else:
        cal = PAPER_IMPACT
    ns = nested_states(jm, progress=progress) if states is None else states
    m_c = float(jm.m_star_contact)
    eps_desc = np.asarray(ns.eps_ref, dtype=float)
    n_fin = int(np.count_nonzero(np.isfinite(eps_desc)))
    n_all = eps_desc.size
    # segment s (ascending) has the n_all - s joints with the largest eps_ref floating
    freq = np.asarray(ns.freq_hz, dtype=float)
    k_seg = m_c * (2.0 * np.pi * freq[n_all - np.arange(n_fin + 1)]) ** 2
    bps = np.sort(eps_desc[np.isfinite(eps_desc)])
    from jointnet.decay.force_law import force_law

    law = force_law(bps, k_seg, m_c)

    gvec = an.gravity
    g = float(np.linalg.norm(gvec)) if gvec is not None else 0.0
    law_name = an.impact_law if impact_law is None else impact_law
    if law_name not in IMPACT_LAWS:
        raise InputError(
            f"must be one of {', '.join(IMPACT_LAWS)}, got {law_name!r}", item="impact_law"
        )
    joints: list[JointDecayInput] = []
    m_total = None
    bridges = None
    measured: list[int] = []
    measured_e: list[float] = []
    for p, j in enumerate(np.asarray(jm.joints, dtype=int)):
        joint = model.joints[int(j)]
        jt = model.joint_types[joint.type]
        eps_row = np.asarray(jm.eps[p], dtype=float)
        eps_own = float(np.nanmax(eps_row)) if np.any(np.isfinite(eps_row)) else 0.0
        fr = _friction(model, jt, joint.name, float(jm.M0[p]), float(jm.P[p]))
        grav = None
        rot = np.isfinite(eps_row[3:]).any()
        if g > 0 and rot and jt.params.get("d") is not None and fr is not None:
            from jointnet.graph import joint_sides

            sides = joint_sides(model, int(j))
            if sides.is_bridge and sides.supported_a != sides.supported_b:
                free = sides.side_b if sides.supported_a else sides.side_a
                theta0 = float(np.nanmax(eps_row[3:]))
                grav = GravityFriction(
                    fr.mu, _side_mass(model, free), g, float(jt.params["d"]), theta0,
                    name=f"{joint.name}:gravity",
                )  # fmt: skip
        imp = None
        psi, share = None, 1.0
        m_a, m_b = float(jm.m_a[p]), float(jm.m_b[p])
        f_a, f_b = float(jm.f_a[p]), float(jm.f_b[p])
        if (
            np.isfinite(jm.eps_ref[p])
            and all(np.isfinite(v) for v in (m_a, m_b, f_a, f_b))
            and m_b > 0
        ):
            psi = _contact_psi(jm, p)
            if m_total is None:
                from jointnet.graph import structural_mass

                m_total = float(sum(structural_mass(model)))
            # the law's lumped side masses, capped at the structure's (impact_share)
            m_a, m_b = min(m_a, m_total), min(m_b, m_total)
            if psi > 0:
                if bridges is None:
                    from jointnet.graph import joint_bridges

                    bridges = joint_bridges(model)
                share = float(impact_share(m_a, m_b, psi, m_c, bool(bridges[int(j)])))
            measure = law_name in ("auto", "structure")
            if psi > 0 and share > 0 and measure:
                measured.append(p)
                measured_e.append(float(jt.params.get("e") or 0.0))
                psi, share = None, 1.0
            elif psi > 0 and share > 0:
                imp = Impact(
                    min(m_a, m_b) / max(m_a, m_b), f_a, f_b, float(jt.params.get("e") or 0.0),
                    calibration=cal, name=f"{joint.name}:impact",
                )  # fmt: skip
            else:
                # the joint does not move in the contact mode: its pair holds none of it
                psi, share = None, 1.0
        er = float(jm.eps_ref[p])
        joints.append(
            JointDecayInput(joint.name, eps_own, er, fr, grav, imp, impact_psi=psi,
                            impact_share=share)
        )  # fmt: skip
    if measured:
        from jointnet.impact.law import structure_drops

        w0 = an.amplitude if peak0 is None else peak0
        drops = structure_drops(model, jm, w0, measured, measured_e, cache=impact_cache)
        joints = [
            dataclasses.replace(jt, impact_drop=drops[p]) if p in drops else jt
            for p, jt in enumerate(joints)
        ]
    constricted = np.array(
        [
            int(j)
            for j in np.asarray(jm.not_switching, dtype=int)
            if model.joint_types[model.joints[int(j)].type].kind == "constricted"
        ],
        dtype=int,
    )
    m0, pp = _constricted_m0_p(model, jm, constricted)
    for i, j in enumerate(constricted):
        joint = model.joints[int(j)]
        jt = model.joint_types[joint.type]
        fr = _friction(model, jt, joint.name, float(m0[i]), float(pp[i]))
        joints.append(JointDecayInput(joint.name, 0.0, 0.0, fr))
    return ModeDecayInput(law, tuple(joints), delta_sl=float(an.delta_sl), mode=int(jm.mode))


def predict_decay(
    model,
    mode: int = 1,
    amplitude: float | None = None,
    cycles: int | None = None,
    *,
    exact: bool = False,
    calibration=None,
    impact_law: str | None = None,
    impact_cache=None,
) -> Decay:
    r"""Whole-structure free decay of one mode from a model (docs/theory.md §2).

    .. math:: V(W^i) = (1 - \xi^i)\, V(W^{i-1}), \qquad W^0 = \text{amplitude}

    ``jointnet.decay.prediction.predict_mode(...).decay``: the one path that
    ``jointnet run`` also takes (:func:`jointnet.reduction.joint_modes` and
    ``nested_states`` for the mode, then :func:`decay_input` and :func:`step_decay`).

    Parameters
    ----------
    model : Model
    mode : int
        1-based elastic mode.
    amplitude : float, optional
        Initial peak of the reference DOF (m); default ``analysis.amplitude``, else
        :func:`jointnet.decay.prediction.default_amplitude` (3 x the largest eps_ref).
    cycles : int, optional
        Maximum number of cycles; default ``analysis.cycles``.
    exact : bool
        Full re-solves instead of the Ritz reduction (verification).
    calibration : ImpactCalibration, optional
        Constants of Eq. (28), overriding ``analysis.impact_calibration``.
    impact_law : {"auto", "structure", "paper"}, optional
        Default ``analysis.impact_law`` (:func:`decay_input`).
    impact_cache : DropCache, optional
        Measured impact tables to reuse (:class:`jointnet.impact.law.DropCache`).

    Returns
    -------
    Decay
        Stops also at ``analysis.amplitude_floor`` when given.

    Raises
    ------
    InputError
        No reference DOF, or one that does not move in the mode (the message names the
        modes where it does).
    InternalError
        The joint modes came out NaN.

    Examples
    --------
    >>> import tempfile, jointnet
    >>> from jointnet.catalogue import write_structure_files
    >>> files = write_structure_files("paper-config2", tempfile.mkdtemp(), options={"elements": 20})
    >>> d = predict_decay(jointnet.load(files["model"]), 1)
    >>> # the pin keeps impacting for several seconds (measured impact law; the chaotic
    >>> # impact sequence makes the exact time depend on rounding, docs/theory.md §4b)
    >>> d.stop_reason, bool(d.switch_t_s[0] > 5.0)
    ('peak_floor', True)
    """
    from jointnet.decay.prediction import predict_mode

    return predict_mode(
        model, mode, amplitude, cycles, exact=exact, calibration=calibration,
        impact_law=impact_law, impact_cache=impact_cache,
    ).decay  # fmt: skip
