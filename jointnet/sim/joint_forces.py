"""Gap, contact, restitution and friction forces on the joint DOFs of the reduced model.

Each clearance entry ``c`` (one joint relative DOF ``r_c``, m or rad) carries, with
``delta = |r| - eps`` its penetration beyond the half clearance and ``s = sgn r``,

.. math::

    F_c = -k_0 r - s \\max\\left(0,\\; k_c \\delta + c_c s \\dot r\\right)[\\delta > 0]
          - L_c \\tanh(\\dot r / v_{reg}), \\qquad
    L_c = L_{0,c} + \\gamma_c \\max(0, k_c \\delta + c_c s \\dot r)

(N or N m, positive along ``r``):

- **free travel** inside ``|r| <= eps`` (for a pin in a round hole, the two translations
  of the same joint with the same ``eps``: inside the circle ``|(r_1, r_2)| <= eps``, the
  contact force along the radius) with the joint's floating stiffness ``k0``;
- **contact**: a linear penalty spring ``k_c`` beyond the clearance with a dashpot
  ``c_c``, clipped so that the contact never pulls. ``k_c`` is the user's
  ``contact_stiffness`` when the model gives one, else the larger of a multiple of the
  structure's own stiffness on the DOF that brings the all-contact frequency within a
  tolerance of the locked joint's, and :data:`CONTACT_HARDNESS` times the Schur
  stiffness of the structure on the DOF (:func:`contact_stiffness`);
- **restitution**: ``c_c = 2 zeta sqrt(k_c m_c)`` with ``m_c = 1 / (M^{-1})_{cc}`` the
  apparent mass at the DOF (the reduced mass of the two sides) and ``zeta`` solved so
  that one impact of that clipped spring-dashpot rebounds with the joint's ``e``
  (:func:`jointnet.sim.two_cantilever.penalty_damping_ratio`). ``e = 0`` (the default)
  cannot be reached with a finite dashpot: it gets :data:`ZETA_MAX`, i.e. a single
  impact rebounds with ``e = 0.048``;
- **friction** (regularised Coulomb, ``v_reg`` small): only on the rotational
  clearance DOF of a ``small_clearance`` joint. The contact moment ``M_c`` is carried by
  the two edge forces ``|M_c| / l`` of the joint of length ``l``; the beam slides on both
  at its surface ``h / 2`` from the axis, so ``gamma = mu h / l``. With gravity and the
  joint's ``d``, the static joint force ``N_g`` (from the gravity preload) presses the
  beam on its seat at lever ``d``: ``L_0 = mu N_g d``. This is a plain Coulomb model of
  the same contacts, **not** the paper's micro-slip law (Eqs. 13-25, 37);
- **micro-slip** of a ``constricted`` joint: its bending rotation about the joint axis is
  a joint DOF of its own (``eps = 0``, no contact spring) that carries the moment of an
  Iwan element of Jenkins sliders along the joint's contact length
  (:mod:`jointnet.sim.microslip`, ``JointForces.slip``); the element's slider state is
  committed after each accepted step (:meth:`JointForces.commit`). These entries are
  always in contact.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from jointnet.model import frozen_array
from jointnet.sim.microslip import SlipElements
from jointnet.sim.reduced import ReducedModel
from jointnet.sim.two_cantilever import clipped_dashpot_restitution, penalty_damping_ratio

__all__ = [
    "JointForces",
    "contact_stiffness",
    "joint_forces_model",
    "CONTACT_FREQ_TOL",
    "CONTACT_HARDNESS",
    "ZETA_MAX",
]

#: Default relative error of the all-contact frequency left by the finite contact
#: stiffness (vs the locked joints). The error falls as 1 / k_c (docs/simulate.md).
CONTACT_FREQ_TOL = 1e-3
#: Contact stiffness at least this multiple of the structure's own (Schur) stiffness
#: on the joint DOF: hard impacts, lasting about 1/30 of the floating half period.
CONTACT_HARDNESS = 1000.0
#: Damping ratio of the contact dashpot for e = 0 (a single impact then rebounds with
#: e = 0.048); larger values make the integration stiffer for little change.
ZETA_MAX = 2.0
#: The rigid penalty used as the "locked" reference when choosing k_c.
_LOCKED_FACTOR = 1e8


@dataclass(frozen=True)
class JointForces:
    """Force law of every clearance entry (module notes), arrays of shape (k,).

    Attributes
    ----------
    eps : ndarray
        Half clearance, m or rad.
    k0 : ndarray
        Floating stiffness, N/m or N m/rad.
    k_contact : ndarray
        Penalty contact stiffness, N/m or N m/rad.
    c_contact : ndarray
        Contact dashpot, N s/m or N m s/rad.
    zeta : ndarray
        Contact damping ratio, -.
    restitution : ndarray
        The joint's ``e``, -.
    friction_gain : ndarray
        ``gamma``: friction limit per unit contact force, - (0: no friction).
    friction_const : ndarray
        ``L_0``: constant friction limit, N or N m.
    v_reg : ndarray
        Regularisation velocity of the Coulomb law, m/s or rad/s.
    pairs : ndarray of int, shape (p, 2)
        Entries that are the two translations of a pin in a round hole (same joint,
        same ``eps``): their gap is radial, ``delta = |(r_1, r_2)| - eps``, and the
        contact force acts along the radius.
    slip : SlipElements or None
        Micro-slip elements of constricted joints on their entries (module notes); they
        carry no ``k0``, contact spring or dashpot of their own.
    has_friction : bool
        Any friction limit > 0 or any micro-slip element (derived).
    """

    eps: np.ndarray
    k0: np.ndarray
    k_contact: np.ndarray
    c_contact: np.ndarray
    zeta: np.ndarray
    restitution: np.ndarray
    friction_gain: np.ndarray
    friction_const: np.ndarray
    v_reg: np.ndarray
    pairs: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    slip: SlipElements | None = None
    has_friction: bool = field(init=False)

    def __post_init__(self) -> None:
        fr = bool(np.any(self.friction_gain > 0) or np.any(self.friction_const > 0))
        object.__setattr__(self, "has_friction", fr or self.slip is not None)

    def commit(self, r: np.ndarray) -> None:
        """Accept the joint DOFs ``r`` of an accepted step (the micro-slip state)."""
        if self.slip is not None:
            self.slip.commit(r)

    def slip_stiffness(self, r: np.ndarray) -> np.ndarray:
        """Tangent stiffness of the micro-slip elements at ``r``, shape (k,), N m/rad."""
        out = np.zeros(self.eps.size)
        if self.slip is not None:
            out[self.slip.entries] = self.slip.moments(r)[1]
        return out

    def force(self, r: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Generalised force on each entry and its contact flag (module notes).

        Parameters
        ----------
        r, v : ndarray, shape (k,)
            Joint relative displacement (m or rad) and velocity (m/s or rad/s).

        Returns
        -------
        force : ndarray, shape (k,)
            N or N m, positive along ``r``.
        contact : ndarray of bool, shape (k,)
            Beyond the clearance (``|r| > eps``).

        Examples
        --------
        >>> one = np.ones(1)
        >>> jf = JointForces(one, 0 * one, 10 * one, 0 * one, 0 * one, one, 0 * one,
        ...                  0 * one, one)
        >>> f, c = jf.force(np.array([1.5]), np.array([0.0]))
        >>> float(f[0]), bool(c[0])
        (-5.0, True)
        """
        s = np.sign(r)
        d = np.abs(r) - self.eps
        contact = d > 0.0
        fn = self.k_contact * d + self.c_contact * s * v
        np.maximum(fn, 0.0, out=fn)
        fn *= contact
        f = -self.k0 * r - s * fn
        if self.pairs.size:
            a, b = self.pairs[:, 0], self.pairs[:, 1]
            rho = np.hypot(r[a], r[b])
            safe = np.where(rho > 0.0, rho, 1.0)
            n1, n2 = r[a] / safe, r[b] / safe
            dp = rho - self.eps[a]
            cp = dp > 0.0
            fp = self.k_contact[a] * dp + self.c_contact[a] * (n1 * v[a] + n2 * v[b])
            np.maximum(fp, 0.0, out=fp)
            fp *= cp
            f[a] = -self.k0[a] * r[a] - n1 * fp
            f[b] = -self.k0[b] * r[b] - n2 * fp
            contact[a] = cp
            contact[b] = cp
            fn[a] = fp
            fn[b] = fp
        if self.has_friction:
            lim = self.friction_const + self.friction_gain * fn
            f -= lim * np.tanh(v / self.v_reg)
        if self.slip is not None:
            e = self.slip.entries
            f[e] = -self.slip.moments(r)[0]
            contact[e] = True
        return f, contact

    def friction_damping(self, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``-dF/dv`` of the friction term at ``(r, v)``, shape (k,), N s/m or N m s/rad.

        Friction acts on single (non-pin) entries only, so their own normal force is used.
        """
        d = np.abs(r) - self.eps
        fn = np.maximum(self.k_contact * d + self.c_contact * np.sign(r) * v, 0.0) * (d > 0)
        lim = self.friction_const + self.friction_gain * fn
        return lim / self.v_reg / np.cosh(np.clip(v / self.v_reg, -350.0, 350.0)) ** 2

    def penetration(self, r: np.ndarray) -> np.ndarray:
        """Penetration beyond the clearance of each entry (radial for pin pairs), shape (k,).

        Examples
        --------
        >>> one = np.ones(2)
        >>> jf = JointForces(one, 0 * one, one, 0 * one, 0 * one, one, 0 * one, 0 * one,
        ...                  one, pairs=np.array([[0, 1]]))
        >>> jf.penetration(np.array([0.8, 0.8])).round(4).tolist()  # |r| = 1.1314
        [0.1314, 0.1314]
        """
        d = np.abs(r) - self.eps
        if self.pairs.size:
            a, b = self.pairs[:, 0], self.pairs[:, 1]
            d[a] = d[b] = np.hypot(r[a], r[b]) - self.eps[a]
        if self.slip is not None:
            d[self.slip.entries] = 1.0  # a constricted joint is always in contact
        return d

    def tangent(self, contact: np.ndarray) -> np.ndarray:
        """Stiffness of each entry in a contact state, shape (k,), N/m or N m/rad."""
        return self.k0 + np.where(contact, self.k_contact, 0.0)


def _contact_freq(cb: ReducedModel, k: np.ndarray, which: int) -> float:
    K = np.array(cb.K)
    idx = np.arange(cb.n_r)
    K[idx, idx] += k
    lam = scipy.linalg.eigh(K, cb.M, eigvals_only=True, subset_by_index=(which, which))
    return float(np.sqrt(max(lam[0], 0.0)))


def contact_stiffness(
    cb: ReducedModel,
    user: np.ndarray,
    *,
    tol: float = CONTACT_FREQ_TOL,
    hardness: float = CONTACT_HARDNESS,
    mode_index: int = 0,
) -> tuple[np.ndarray, float, float]:
    r"""Penalty contact stiffness: the user's, or the larger of two physical bounds.

    .. math::

        k_c = \max\left(\alpha K^{struct}_{cc},\; h\, S_{cc}\right), \qquad
        1 - \frac{\omega_1(\alpha)}{\omega_1(\infty)} \approx \frac{A}{\alpha}
        = \mathrm{tol}

    - ``alpha K_cc`` (``K_cc`` the structure's stiffness on the DOF with every other
      DOF held): the all-contact frequency of the reduced model falls short of the
      locked joint's by an amount proportional to ``1 / alpha`` (measured,
      docs/simulate.md); ``alpha`` is set from the error at ``alpha = 1`` and checked.
    - ``h S_cc`` (``S`` the Schur stiffness of the structure on the joint DOFs, every
      other DOF free): the impact is hard, its duration about ``1 / sqrt(h)`` of the
      floating half period.

    Parameters
    ----------
    cb : ReducedModel
    user : ndarray, shape (k,)
        User contact stiffness per entry, NaN where the model gives none.
    tol : float
        Target relative frequency error, -.
    hardness : float
        ``h``, -.
    mode_index : int
        0-based index of the all-contact mode whose frequency is converged.

    Returns
    -------
    k_contact : ndarray, shape (k,)
        N/m or N m/rad.
    alpha : float
        Factor on the structural diagonal (NaN if every entry is the user's).
    freq_error : float
        Relative frequency error left, -.

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> from jointnet.sim.reduced import craig_bampton
    >>> cb = craig_bampton(load_fe_model(Config1(gravity=0.0), elements=10), n_modes=3)
    >>> k, alpha, err = contact_stiffness(cb, np.array([np.nan]), tol=1e-3)
    >>> bool(err < 1.5e-3)
    True
    """
    user = np.asarray(user, float)
    base = np.where(cb.k_struct_diag > 0, cb.k_struct_diag, 1.0)
    schur = np.clip(np.diag(np.asarray(cb.K))[: cb.n_r], 0.0, None)
    mine = np.isnan(user)
    if not np.any(mine):
        return user.copy(), float("nan"), 0.0
    if np.all(mine) and cb.n_modes > mode_index:
        # Every joint locked exactly (r = 0) is the fixed-interface problem itself.
        w_inf = float(cb.omega_fixed[mode_index])
    else:
        w_inf = _contact_freq(cb, np.where(mine, _LOCKED_FACTOR * base, user), mode_index)

    def k_of(alpha: float) -> np.ndarray:
        return np.where(mine, np.maximum(alpha * base, hardness * schur), user)

    def err(alpha: float) -> float:
        return max(1.0 - _contact_freq(cb, k_of(alpha), mode_index) / w_inf, 0.0)

    alpha = 1.0
    e = err(alpha)
    for _ in range(6):
        if e <= tol and (e >= 0.3 * tol or alpha <= 1e-6):
            break
        # e ~ A / alpha: aim 20 % below the tolerance.
        alpha = float(np.clip(alpha * max(e, 1e-3 * tol) / (0.8 * tol), 1e-6, _LOCKED_FACTOR))
        e = err(alpha)
    while e > tol and alpha < _LOCKED_FACTOR:
        alpha = min(2.0 * alpha, _LOCKED_FACTOR)
        e = err(alpha)
    k = k_of(alpha)
    pairs = round_pins(cb)
    if not pairs:
        return k, float(alpha), float(e)
    # A round pin has one radial stiffness for its two entries. The softer entry's value
    # keeps the impacts cheap to integrate (along a beam, the other entry is the pin's
    # axial constraint, 1e3-1e4 times stiffer); but where the softer value lets the pin
    # give along the stiffer direction enough to move the mode (the antenna's rib hinges,
    # Schur stiffnesses 170 N/m across the rib and 1e7 along it: two spurious modes at
    # 6.9 and 7.3 Hz below the first mode's 9.65 Hz; the masts' first mode 2-3 % low),
    # the stiffer one is used.
    lo, hi = k.copy(), k.copy()
    for a, b in pairs:
        lo[a] = lo[b] = min(k[a], k[b])
        hi[a] = hi[b] = max(k[a], k[b])
    e_lo = max(1.0 - _contact_freq(cb, lo, mode_index) / w_inf, 0.0)
    if e_lo <= tol:
        return lo, float(alpha), float(e_lo)
    e_hi = max(1.0 - _contact_freq(cb, hi, mode_index) / w_inf, 0.0)
    return hi, float(alpha), float(e_hi)


def round_pins(cb: ReducedModel) -> list[np.ndarray]:
    """The entry pairs of round pins: a joint's two translation entries of one ``eps``."""
    cs = cb.system.clearance
    pairs = []
    for j in np.unique(cs.joint):
        tr = np.flatnonzero((cs.joint == j) & (cs.rel_dof < 3))
        if tr.size == 2 and cs.eps[tr[0]] == cs.eps[tr[1]]:
            pairs.append(tr)
    return pairs


def joint_forces_model(
    cb: ReducedModel,
    *,
    k_contact: np.ndarray,
    gravity_normal: np.ndarray | None = None,
    v_scale: float = 1.0,
    zeta_max: float = ZETA_MAX,
) -> JointForces:
    """The :class:`JointForces` of a model's clearance entries (module notes).

    Parameters
    ----------
    cb : ReducedModel
    k_contact : ndarray, shape (k,)
        From :func:`contact_stiffness`.
    gravity_normal : ndarray, shape (n_joints,), optional
        Static joint force from the gravity preload per joint, N.
    v_scale : float
        Typical joint velocity, m/s or rad/s: ``v_reg = 1e-2 v_scale``.
    zeta_max : float
        Contact damping ratio used for ``e`` at or below what it can give.

    Returns
    -------
    JointForces

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> from jointnet.sim.reduced import craig_bampton
    >>> cb = craig_bampton(load_fe_model(Config1(gravity=0.0), elements=10), n_modes=3)
    >>> jf = joint_forces_model(cb, k_contact=np.array([1e3]))
    >>> float(jf.eps[0]), round(float(jf.zeta[0]), 1)
    (0.02, 2.0)
    """
    system = cb.system
    model = system.model
    cs = system.clearance
    k = cs.k
    minv_diag = np.diag(np.linalg.inv(np.asarray(cb.M)))[:k] if k else np.zeros(0)
    m_eff = 1.0 / minv_diag
    e = np.zeros(k)
    gain = np.zeros(k)
    const = np.zeros(k)
    e_floor = clipped_dashpot_restitution(zeta_max)
    for c in range(k):
        j = int(cs.joint[c])
        jt = model.joint_types[model.joints[j].type]
        p = jt.params or {}
        e[c] = float(p.get("e", 0.0) or 0.0)
        if jt.kind == "small_clearance" and int(cs.rel_dof[c]) >= 3 and "mu" in p:
            mu = float(p["mu"])
            if "h" in p and "l" in p and float(p["l"]) > 0:
                gain[c] = mu * float(p["h"]) / float(p["l"])
            if gravity_normal is not None and "d" in p:
                const[c] = mu * float(gravity_normal[j]) * float(p["d"])
    zeta = np.array(
        [zeta_max if ec <= e_floor else penalty_damping_ratio(min(ec, 1.0), zeta_max) for ec in e]
    )
    kc = np.array(k_contact, float)
    pairs = round_pins(cb)
    # One stiffness and dashpot per pin (the radial direction varies): contact_stiffness
    # gives a pin's two entries one value already (the softer one where that keeps the
    # all-contact frequency within its tolerance, else the stiffer); a user's values are
    # paired to the softer. The dashpot's mass is the lighter entry's.
    for a, b in pairs:
        kc[a] = kc[b] = min(kc[a], kc[b])
        m_eff[a] = m_eff[b] = min(m_eff[a], m_eff[b])
    cc = 2.0 * zeta * np.sqrt(kc * m_eff)
    return JointForces(
        eps=frozen_array(cs.eps),
        k0=frozen_array(cs.k0),
        k_contact=frozen_array(kc),
        c_contact=frozen_array(cc),
        zeta=frozen_array(zeta),
        restitution=frozen_array(e),
        friction_gain=frozen_array(gain),
        friction_const=frozen_array(const),
        v_reg=frozen_array(np.full(k, 1e-2 * max(v_scale, 1e-300))),
        pairs=frozen_array(np.array(pairs, int).reshape(-1, 2), dtype=int),
    )
