"""Micro-slip of a constricted joint: an Iwan element of Jenkins sliders on its bending DOF.

A constricted (prestressed) joint holds the beam in a sleeve over the contact length
``l`` (m). The beam's section there (width ``b``, height ``h``, m; modulus ``E``, Pa;
second moment ``I``, m^4) bends under the joint moment, and its two faces slide on the
sleeve by the axial strain of the surface fibre, ``h/2`` from the axis (plane sections,
Euler-Bernoulli). The faces are pressed by the constricting stress ``n`` (Pa) and, at the
mouth ``x = 0``, by the point contact ``R`` (N) that carries the moment into the sleeve.

Kinematics (the physical assumptions of Sec. II.C of the paper, nothing of its closed
forms): the moment in the contact zone falls linearly to zero at its inner end
``x = l``, which is the slip datum (the section there is held by the rest of the joint);
the mouth section rotates by ``theta`` (rad, the joint's relative rotation about its
axis) relative to it. With ``M(x) = A (l - x)`` and ``theta = int_0^l M / EI dx``,

.. math::

    A = \\frac{2 E I}{l^2}\\,\\theta, \\qquad
    \\lambda(x) = \\frac{h}{2} \\int_x^l \\frac{M}{EI}\\,dx
               = c(x)\\,\\theta, \\quad c(x) = \\frac{h}{2}\\left(1 - \\frac{x}{l}\\right)^2

(``lambda``: slip of the top face, m; the bottom face slides by the same amount the
other way). The bending energy of the zone is ``int M^2 / 2EI dx = K theta^2 / 2`` with
``K = 4 E I / (3 l)`` (N m/rad).

Discretisation: ``N`` segments of length ``dx = l / N``; at each midpoint ``x_j`` the two
faces carry one Jenkins element each (an elastic shear spring ``k_t dx`` in series with
a Coulomb slider of limit ``mu n b dx``); both faces see the slip ``c_j theta`` and are
combined into one element of twice the stiffness and limit. The mouth contact is a
Jenkins element of slip ``(h/2) theta``, stiffness ``k_t l`` and limit ``mu R`` with the
normal force ``R`` read from the current state: the contact pair must balance the part
``A l`` of the moment that the friction couple of the faces does not carry,

.. math:: R = \\left| A - \\frac{h}{2 l} \\sum_j F_j \\right|

(``F_j`` the combined face forces, N). By virtual work the joint moment is

.. math:: M_j = K \\theta + \\sum_j c_j F_j + \\frac{h}{2} F_R

so the element stores ``K theta^2/2 + sum F^2 / 2k`` and dissipates exactly
``sum F ds`` over its sliders' motions ``ds`` (tested): the energy balance closes.
Each evaluation is a return map of every slider from its committed state (rate
independent; arbitrary histories, partial slip, reversals).

What differs from the paper's Eqs. (22)-(23) by construction, and why (docs/simulate.md):
the sliders stick until their spring carries the limit (finite ``k_t``; full slip is
Eq. 14's assumption); the paper's surface-strain correction ``-f/E`` of Eqs. (10), (12)
is not in Euler-Bernoulli kinematics; ``R`` varies over the cycle with the moment (Eq. 13
takes its peak value); the shear ``P`` is neglected in ``R`` (``R`` changes by ``l P``,
a fraction ``l/L`` for a moment ``P L``).

The element knows nothing of Eqs. (16)-(25): tests check its loop against them.
"""

# ruff: noqa: E741  (l and I are the paper's symbols for the joint length and area moment)
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = [
    "MicroslipJoint",
    "microslip_joint",
    "quasi_static_loop",
    "SlipElements",
    "DEFAULT_SEGMENTS",
]

#: Segments along the contact length: the loop energy's discretisation error is
#: ``-1/(4 N^2)`` relative in full slip (midpoint rule of ``int (1 - x/l)^2``), 2e-4 at 32.
DEFAULT_SEGMENTS = 32


@dataclass(frozen=True, eq=False)
class MicroslipJoint:
    """One constricted joint's Iwan element (module notes); arrays over its sliders.

    The last slider is the mouth contact ``R``; the others are the combined faces of
    the segments, from the mouth inwards.

    Attributes
    ----------
    c : ndarray, shape (N + 1,)
        Slip per unit joint rotation, m/rad.
    k : ndarray, shape (N + 1,)
        Stiffness of each slider's spring, N/m.
    limit : ndarray, shape (N + 1,)
        Slider limits, N; the last entry (the mouth) is recomputed from ``R`` at each
        evaluation unless ``R_fixed`` is set.
    K : float
        Bending stiffness of the contact zone on the rotation, N m/rad.
    A_per_theta : float
        ``2 E I / l^2`` (N/rad): the moment slope ``A`` per unit rotation.
    h_over_2l : float
        ``h / (2 l)`` (-): the friction couple's share of the contact pair.
    R_fixed : float or None
        A constant mouth normal force (N) instead of the state's (for checks).
    params : dict
        ``mu, b, h, n, E, I, l, segments, k_t`` as given (SI).
    """

    c: np.ndarray
    k: np.ndarray
    limit: np.ndarray
    K: float
    A_per_theta: float
    h_over_2l: float
    mu: float
    R_fixed: float | None
    params: dict
    _kc: np.ndarray = field(init=False, repr=False, compare=False)
    _kcc: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        nf = self.c.size - 1
        object.__setattr__(self, "_kc", frozen_array(self.k[:nf] * self.c[:nf]))
        object.__setattr__(self, "_kcc", frozen_array(self.k[:nf] * self.c[:nf] ** 2))

    @property
    def n_sliders(self) -> int:
        """Sliders including the mouth contact."""
        return int(self.c.size)

    def stick_stiffness(self) -> float:
        """Tangent stiffness of the virgin element for a small rotation, N m/rad.

        Every face slider stuck; the mouth contact, unloaded at zero moment, slides at once
        with its limit ``mu R`` growing with the rotation.
        """
        nf = self.c.size - 1
        dR = abs(self.A_per_theta - self.h_over_2l * float(self._kc.sum()))
        if self.R_fixed is not None:
            dR = 0.0
        return float(self.K + self._kcc.sum() + self.c[nf] * self.mu * dR)

    def response(self, theta: float, s: np.ndarray) -> tuple[float, np.ndarray, float]:
        """Joint moment, new slider positions and tangent at rotation ``theta`` (rad).

        Parameters
        ----------
        theta : float
            Joint rotation, rad.
        s : ndarray, shape (N + 1,)
            Committed slider positions (m), from the last accepted state.

        Returns
        -------
        moment : float
            ``M_j`` (N m), positive along ``theta`` (the element resists with ``-M_j``).
        s_new : ndarray
            Slider positions after the return map (m).
        tangent : float
            ``dM_j / dtheta`` at this state (N m/rad).

        Examples
        --------
        >>> el = microslip_joint(0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01, segments=4)
        >>> # a small rotation: at exactly 0 the mouth's friction limit mu R is still 0
        >>> m, s, kt = el.response(1e-9, np.zeros(el.n_sliders))
        >>> bool(np.isclose(kt, el.stick_stiffness(), rtol=1e-12))  # same sums, other order
        True
        """
        c, k = self.c, self.k
        nf = c.size - 1
        cf, kf, lf = c[:nf], k[:nf], self.limit[:nf]
        trial = k * (c * theta - s)
        tf = trial[:nf]
        F = np.minimum(np.maximum(tf, -lf), lf)
        stuck = np.abs(tf) < lf
        A = self.A_per_theta * theta
        if self.R_fixed is None:
            Rs = A - self.h_over_2l * float(F.sum())
            R = abs(Rs)
        else:
            Rs, R = self.R_fixed, self.R_fixed
        lim_R = self.mu * R
        tR = float(trial[nf])
        if abs(tR) < lim_R:
            FR, stuck_R = tR, True
        else:
            FR, stuck_R = math.copysign(lim_R, tR), False
        s_new = c * theta
        s_new[:nf] -= F / kf
        s_new[nf] -= FR / k[nf]
        moment = self.K * theta + float(cf @ F) + c[nf] * FR
        kcc = self._kcc
        tangent = self.K + float(kcc @ stuck)
        if stuck_R:
            tangent += k[nf] * c[nf] ** 2
        elif self.R_fixed is None and R > 0.0:
            # F_R = +-mu R(theta, F): its change through A and the stuck face forces
            dR = math.copysign(1.0, Rs) * (
                self.A_per_theta - self.h_over_2l * float(self._kc @ stuck)
            )
            tangent += c[nf] * math.copysign(self.mu, tR) * dR
        return moment, s_new, tangent


def microslip_joint(
    mu: float,
    b: float,
    h: float,
    n: float,
    E: float,
    l: float,
    *,
    I: float | None = None,
    segments: int = DEFAULT_SEGMENTS,
    k_t: float | None = None,
    R_fixed: float | None = None,
    item: str = "joint",
) -> MicroslipJoint:
    """Build the Iwan element of a constricted joint (module notes).

    Parameters
    ----------
    mu : float
        Friction coefficient, -, >= 0.
    b, h : float
        Width and height of the beam section in the sleeve, m, > 0.
    n : float
        Constricting stress, Pa, >= 0.
    E : float
        Young's modulus, Pa, > 0.
    l : float
        Contact length, m, > 0.
    I : float, optional
        Second moment of area, m^4; default ``b h^3 / 12`` (as the prediction).
    segments : int
        ``N``, segments along ``l``.
    k_t : float, optional
        Tangential stiffness of the contact per face per metre of contact, N/m^2;
        default ``E b / h`` (a surface layer as deep as the beam: the faces stick until
        the slip reaches ``mu n h / E``, 1 % of the slip at the mouth of configuration 1
        at its initial amplitude; docs/simulate.md shows the sensitivity).
    R_fixed : float, optional
        Hold the mouth normal force constant (N), for checks against Eq. (13).
    item : str
        Name used in error messages.

    Returns
    -------
    MicroslipJoint

    Raises
    ------
    InputError
        A parameter out of range.

    Examples
    --------
    >>> el = microslip_joint(0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01, segments=8)
    >>> el.n_sliders, round(el.K, 3)
    (9, 126.222)
    """
    vals = {"mu": mu, "b": b, "h": h, "n": n, "E": E, "l": l}
    for key, v in vals.items():
        v = float(v)
        ok = math.isfinite(v) and (v >= 0 if key in ("mu", "n") else v > 0)
        if not ok:
            raise InputError(
                f"must be {'>= 0' if key in ('mu', 'n') else '> 0'}, got {v}", item=f"{item}.{key}"
            )
    if not isinstance(segments, int | np.integer) or isinstance(segments, bool) or segments < 1:
        raise InputError(f"must be a positive integer, got {segments!r}", item="segments")
    mu, b, h, n, E, l = (float(x) for x in (mu, b, h, n, E, l))
    I_ = b * h**3 / 12.0 if I is None else float(I)
    kt = E * b / h if k_t is None else float(k_t)
    if not (math.isfinite(I_) and I_ > 0):
        raise InputError(f"must be > 0, got {I_}", item=f"{item}.I")
    if not (math.isfinite(kt) and kt > 0):
        raise InputError(f"must be > 0, got {kt}", item="k_t")
    N = int(segments)
    dx = l / N
    x = (np.arange(N) + 0.5) * dx
    c = np.append(0.5 * h * (1.0 - x / l) ** 2, 0.5 * h)
    k = np.append(np.full(N, 2.0 * kt * dx), kt * l)
    limit = np.append(np.full(N, 2.0 * mu * n * b * dx), 0.0)
    return MicroslipJoint(
        c=frozen_array(c),
        k=frozen_array(k),
        limit=frozen_array(limit),
        K=4.0 * E * I_ / (3.0 * l),
        A_per_theta=2.0 * E * I_ / l**2,
        h_over_2l=h / (2.0 * l),
        mu=mu,
        R_fixed=None if R_fixed is None else float(R_fixed),
        params={"mu": mu, "b": b, "h": h, "n": n, "E": E, "I": I_, "l": l,
                "segments": N, "k_t": kt},
    )  # fmt: skip


def quasi_static_loop(
    joint: MicroslipJoint, theta: np.ndarray, s0: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Drive the element quasi-statically along a rotation path.

    Parameters
    ----------
    joint : MicroslipJoint
    theta : ndarray, shape (m,)
        Rotation path, rad (each step a return map from the previous state).
    s0 : ndarray, optional
        Initial slider positions (m); default the virgin state (zeros).

    Returns
    -------
    moment : ndarray, shape (m,)
        Joint moment along the path, N m.
    dissipated : ndarray, shape (m,)
        Energy dissipated by the sliders since the start, J (``sum F ds``, each step's
        force at its end: exact for the piecewise-constant forces of a sliding step).
    s : ndarray, shape (N + 1,)
        Final slider positions, m.

    Examples
    --------
    >>> el = microslip_joint(0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01, segments=8)
    >>> th = 2e-3 * np.sin(np.linspace(0, 2 * np.pi, 401))
    >>> m, d, _ = quasi_static_loop(el, th)
    >>> bool(d[-1] > 0)
    True
    """
    theta = np.asarray(theta, float)
    s = np.zeros(joint.n_sliders) if s0 is None else np.array(s0, float)
    moment = np.empty(theta.size)
    diss = np.empty(theta.size)
    total = 0.0
    for i, th in enumerate(theta):
        m, s_new, _ = joint.response(float(th), s)
        F = joint.k * (joint.c * th - s_new)
        total += float(F @ (s_new - s))
        s = s_new
        moment[i] = m
        diss[i] = total
    return moment, diss, s


class SlipElements:
    """The Iwan elements of a reduced model's constricted joints and their committed state.

    The one mutable object of the reference: the sliders' positions after the last
    accepted time step. :meth:`moments` return-maps from them without changing them (an
    integrator may evaluate trial states freely); :meth:`commit` stores the state of an
    accepted step.

    Parameters
    ----------
    entries : array_like of int, shape (p,)
        Joint-DOF entries (indices into the reduced model's joint DOFs) of the elements.
    joints : sequence of MicroslipJoint, length p
    names : sequence of str, length p
        Joint names (for the settings).

    Examples
    --------
    >>> el = microslip_joint(0.3, 0.02, 0.002, 1.25e6, 71e9, 0.01, segments=4)
    >>> se = SlipElements([0], [el], ["root"])
    >>> m, t = se.moments(np.array([1e-4]))
    >>> bool(m[0] > 0), se.dissipated
    (True, 0.0)
    """

    def __init__(self, entries, joints, names) -> None:
        self.entries = np.asarray(entries, int).reshape(-1)
        self.joints = tuple(joints)
        self.names = tuple(names)
        self.state = [np.zeros(j.n_sliders) for j in self.joints]
        self.dissipated = 0.0
        self._last: tuple | None = None

    def moments(self, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Moments (N m) and tangents (N m/rad) of the elements at joint DOFs ``r``."""
        key = r[self.entries].tobytes()
        if self._last is not None and self._last[0] == key:
            return self._last[1], self._last[2]
        m = np.empty(self.entries.size)
        t = np.empty(self.entries.size)
        for i, (e, el) in enumerate(zip(self.entries, self.joints, strict=True)):
            m[i], _, t[i] = el.response(float(r[e]), self.state[i])
        self._last = (key, m, t)
        return m, t

    def commit(self, r: np.ndarray) -> None:
        """Accept the state at joint DOFs ``r`` (after an accepted step)."""
        for i, (e, el) in enumerate(zip(self.entries, self.joints, strict=True)):
            _, s_new, _ = el.response(float(r[e]), self.state[i])
            F = el.k * (el.c * float(r[e]) - s_new)
            self.dissipated += float(F @ (s_new - self.state[i]))
            self.state[i] = s_new
        self._last = None

    def stick_stiffness(self) -> np.ndarray:
        """Every element's tangent with all sliders stuck, N m/rad."""
        return np.array([el.stick_stiffness() for el in self.joints])
