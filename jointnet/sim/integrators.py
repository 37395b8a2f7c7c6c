"""Integrators of the penalty reference (:func:`jointnet.sim.penalty.simulate`).

- :class:`_DormandPrince`: adaptive explicit Dormand-Prince 5(4) (the tableau of scipy's
  ``RK45``, with less overhead per step), stepped one step at a time, with its error
  control, a maximum step and a cubic Hermite dense output.
- :class:`_Trapezoidal`: the implicit trapezoidal rule (Newmark average acceleration)
  with contact events, for models whose stiffest modes are not contacts.

Both expose ``step()``, ``status``, ``message``, ``t``, ``t_old``, ``y`` and
``dense_output()``: the run loop does not know which one it drives.
:func:`_make_solver` chooses the method (``"auto"``: the one with fewer estimated steps
per cycle) and builds it for a run's setup, with its step bounds.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from jointnet.errors import InputError

if TYPE_CHECKING:
    from jointnet.sim.setup import _Setup

#: "auto" integrates implicitly only up to this many joint DOFs: every change of
#: the contact set refactorises the dense (nz, nz) Newton matrix, which on the many-joint
#: examples costs more than the explicit method's short steps (docs/simulate.md).
_IMPLICIT_MAX_JOINT_DOFS = 8

# Dormand-Prince 5(4) tableau (Dormand & Prince 1980), as in scipy's RK45.
_DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_DP_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
)
_DP_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_DP_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])


class _DormandPrince:
    """Adaptive Dormand-Prince 5(4) with FSAL, a step bound and a cubic Hermite dense output.

    scipy's ``RK45`` does the same with about three times the Python overhead per step,
    which dominates for the small dense systems of a Craig-Bampton model.
    """

    def __init__(self, fun, t0, y0, t_bound, rtol, atol, max_step):
        self.fun = fun
        self.t = float(t0)
        self.y = np.array(y0, float)
        self.f = fun(self.t, self.y)
        self.t_bound = float(t_bound)
        self.rtol = rtol
        self.atol = np.asarray(atol, float)
        self.max_step = float(max_step)
        self.h = 0.1 * self.max_step
        self.status = "running"
        self.message = ""
        self.t_old = self.t
        self.y_old = self.y
        self.f_old = self.f
        self._k = np.empty((7, self.y.size))

    def step(self) -> None:
        t, y, f, k = self.t, self.y, self.f, self._k
        h = min(self.h, self.max_step, self.t_bound - t)
        while True:
            k[0] = f
            for i in range(1, 6):
                dy = np.dot(_DP_A[i], k[:i]) * h
                k[i] = self.fun(t + _DP_C[i] * h, y + dy)
            y_new = y + h * (_DP_B @ k[:6])
            f_new = self.fun(t + h, y_new)
            k[6] = f_new
            scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            x = h * (_DP_E @ k) / scale
            err = math.sqrt(float(x @ x) / x.size)
            if err <= 1.0:
                fac = 5.0 if err == 0.0 else min(5.0, 0.9 * err**-0.2)
                self.t_old, self.y_old, self.f_old = t, y, f
                self.t, self.y, self.f = t + h, y_new, f_new
                self.h = min(h * fac, self.max_step)
                if self.t >= self.t_bound:
                    self.status = "finished"
                return
            h *= max(0.2, 0.9 * err**-0.2)
            if h < 1e-14 * max(1.0, abs(t)):
                self.status = "failed"
                self.message = "step size underflow"
                return

    def dense_output(self):
        """Cubic Hermite interpolant of the last step: ``y(t)`` for scalar or array ``t``."""
        t0, h = self.t_old, self.t - self.t_old
        y0, y1, f0, f1 = self.y_old, self.y, self.f_old * h, self.f * h

        def call(tt):
            s = (np.asarray(tt, float) - t0) / h
            s2, s3 = s * s, s * s * s
            h00, h10 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s
            h01, h11 = -2 * s3 + 3 * s2, s3 - s2
            if np.ndim(s) == 0:
                return h00 * y0 + h10 * f0 + h01 * y1 + h11 * f1
            return np.outer(y0, h00) + np.outer(f0, h10) + np.outer(y1, h01) + np.outer(f1, h11)

        return call


class _Trapezoidal:
    """Implicit trapezoidal rule (Newmark average acceleration) with contact events.

    .. math::

        v_1 = \\tfrac{2}{h}(z_1 - z_0) - v_0, \\quad
        a_1 = \\tfrac{4}{h^2}(z_1 - z_0) - \\tfrac{4}{h} v_0 - a_0, \\quad
        M a_1 + C v_1 + K z_1 = B F(r_1, \\dot r_1) + f_g

    solved for ``z_1`` by modified Newton (the matrix of the current contact set). It is
    unconditionally stable, so stiff constraint modes of the reduced model that are
    not in contact (axial DOFs of a pin) do not limit the step; the step resolves the
    lowest modes (``steps_free`` per contact period) and, for one contact-local period
    after a joint makes contact, that contact (``steps_contact`` steps per period): the
    impact and its rebound. A step across a change of contact state is cut back to land
    on it (secant on the penetration).
    """

    def __init__(self, M, C, K, jf, g, nr, t_bound, h_free, h_contact, y0, steps_contact):
        self.M, self.C, self.K = M, C, K
        self.jf, self.g, self.nr = jf, g, nr
        self.nz = K.shape[0]
        self.t_bound = float(t_bound)
        self.h_free, self.h_contact = float(h_free), np.asarray(h_contact, float)
        self.t = 0.0
        self.y = np.array(y0, float)
        self._m_chol = scipy.linalg.cho_factor(M)
        self.a = self._accel(self.y)
        self.f = np.concatenate((self.y[self.nz :], self.a))
        self.t_old, self.y_old, self.f_old = self.t, self.y, self.f
        self.status = "running"
        self.message = ""
        self._lu: dict = {}
        self.h_min = 1e-9 * self.h_free
        self.steps_contact = float(steps_contact)
        self.onset = np.zeros(nr)

    def _accel(self, y):
        nz, nr = self.nz, self.nr
        f, _ = self.jf.force(y[:nr], y[nz : nz + nr])
        rhs = self.g - self.K @ y[:nz] - self.C @ y[nz:]
        rhs[:nr] += f
        return scipy.linalg.cho_solve(self._m_chol, rhs)

    def _matrix(self, h, active, r, v_r):
        jf, nr = self.jf, self.nr
        key = (h, active.tobytes())
        lu = None if jf.has_friction else self._lu.get(key)
        if lu is None:
            A = (4.0 / h**2) * self.M + (2.0 / h) * self.C + self.K
            idx = np.arange(nr)
            A[idx, idx] += jf.k0 + np.where(active, jf.k_contact + (2.0 / h) * jf.c_contact, 0.0)
            if jf.has_friction:
                # The regularised Coulomb law is a steep viscous law near v = 0: its
                # tangent keeps Newton converging (no caching: it changes every step).
                A[idx, idx] += (2.0 / h) * jf.friction_damping(r, v_r)
                if jf.slip is not None:
                    A[idx, idx] += jf.slip_stiffness(r)
                return scipy.linalg.lu_factor(A)
            if len(self._lu) > 64:
                self._lu.clear()
            lu = self._lu[key] = scipy.linalg.lu_factor(A)
        return lu

    def _solve(self, h):
        nz, nr, jf = self.nz, self.nr, self.jf
        z0, v0, a0 = self.y[:nz], self.y[nz:], self.a
        z = z0 + h * v0 + 0.25 * h * h * a0
        for _ in range(30):
            v = (2.0 / h) * (z - z0) - v0
            a = (4.0 / h**2) * (z - z0) - (4.0 / h) * v0 - a0
            f, contact = jf.force(z[:nr], v[:nr])
            R = self.M @ a + self.C @ v + self.K @ z - self.g
            R[:nr] -= f
            dz = scipy.linalg.lu_solve(self._matrix(h, contact, z[:nr], v[:nr]), -R)
            z = z + dz
            if np.max(np.abs(dz)) <= 1e-12 * max(np.max(np.abs(z)), 1e-300):
                v = (2.0 / h) * (z - z0) - v0
                a = (4.0 / h**2) * (z - z0) - (4.0 / h) * v0 - a0
                return z, v, a
        return None

    def step(self) -> None:
        nr, jf = self.nr, self.jf
        d0 = jf.penetration(self.y[:nr])
        in_contact = d0 > 0.0
        h = self.h_free
        # Resolve each contact for one contact-local period after its onset (the impact
        # and its rebound); sustained contact then takes the free step, which the
        # trapezoidal rule integrates stably.
        fresh = in_contact & (self.t - self.onset < self.h_contact * self.steps_contact)
        if np.any(fresh):
            h = min(h, float(np.min(self.h_contact[fresh])))
        h = min(h, self.t_bound - self.t)
        for _ in range(60):
            sol = self._solve(h)
            if sol is None:
                h *= 0.5
                if h < self.h_min:
                    self.status, self.message = "failed", "Newton did not converge"
                    return
                continue
            z, v, a = sol
            d1 = jf.penetration(z[:nr])
            changed = (d0 > 0.0) != (d1 > 0.0)
            if np.any(changed) and h > self.h_min:
                # Land on the first change of contact state (secant on the penetration),
                # just past it so that the next step starts in the new state.
                frac = d0[changed] / (d0[changed] - d1[changed])
                theta = float(np.min(frac))
                # Accept when the change falls at the very start or end of the step: the
                # other state then acts for under 1e-3 of it.
                if 1e-3 < theta < 0.999:
                    h = h * theta * (1.0 + 1e-6)
                    continue
            break
        self.t_old, self.y_old, self.f_old = self.t, self.y, self.f
        self.t = self.t + h
        self.y = np.concatenate((z, v))
        self.onset = np.where(~in_contact & (d1 > 0.0), self.t, self.onset)
        # The acceleration from equilibrium, not from the Newmark difference formula:
        # the latter amplifies round-off by 1/h^2 after a short (event) step.
        a = self._accel(self.y)
        self.a = a
        self.f = np.concatenate((v, a))
        if self.t >= self.t_bound:
            self.status = "finished"

    def dense_output(self):
        return _DormandPrince.dense_output(self)




def _make_solver(
    method: str, st: _Setup, y0: np.ndarray, t_bound: float, amp: float, rtol: float,
    steps_per_cycle: int, steps_per_contact: int,
) -> tuple[_DormandPrince | _Trapezoidal, str, float]:
    """The integrator of a run, the method it is (``"auto"`` resolved) and its maximum step (s).

    ``y0`` is the initial state ``(z, dz/dt)``, ``t_bound`` the end time (s), ``amp`` the
    initial peak (m), ``rtol`` the explicit method's relative tolerance; the options as in
    :func:`jointnet.sim.penalty.simulate`.
    """
    cb, jf = st.cb, st.jf
    nz, nr = cb.nz, cb.n_r
    Minv = np.linalg.inv(np.asarray(cb.M))
    # Contact-local angular frequency of each entry: contact spring on the apparent mass.
    m_app = 1.0 / np.diag(Minv)[:nr]
    omega_local = np.sqrt(jf.k_contact / m_app) if nr else np.zeros(0)
    if method == "auto":
        # Steps per start-mode period: explicit, bound by the stiffest mode; implicit, the
        # free steps plus one resolved contact-local period per contact and joint (two
        # contacts a cycle), each about three times as costly (Newton, factorisation).
        n_groups = len(st.joint_entries)
        explicit_steps = st.omega_max / 1.5 * (2 * math.pi / st.omega_contact)
        implicit_steps = 3.0 * (steps_per_cycle + 2 * n_groups * steps_per_contact)
        method = (
            "implicit"
            if (implicit_steps < explicit_steps and nr <= _IMPLICIT_MAX_JOINT_DOFS)
            else "explicit"
        )
    solver: _DormandPrince | _Trapezoidal
    if method == "explicit":
        zs = max(float(np.abs(st.z0).max()), abs(amp), 1e-300)
        atol = np.concatenate((np.full(nz, zs), np.full(nz, zs * st.omega_max))) * rtol * 1e-2
        # h omega_max <= 1.5: inside the stability region with margin, and shorter than
        # any contact (half a period of the stiffest contact mode, pi / omega_max).
        max_step = 1.5 / st.omega_max
        solver = _DormandPrince(_explicit_rhs(st, Minv), 0.0, y0, t_bound, rtol, atol, max_step)
    elif method == "implicit":
        max_step = 2 * math.pi / (steps_per_cycle * st.omega_contact)
        h_contact = (
            2 * math.pi / (steps_per_contact * np.where(omega_local > 0, omega_local, np.inf))
        )
        solver = _Trapezoidal(
            np.asarray(cb.M),
            st.C,
            np.asarray(cb.K),
            jf,
            np.asarray(cb.gravity),
            nr,
            t_bound,
            max_step,
            h_contact,
            y0,
            steps_per_contact,
        )
    else:
        raise InputError(f'must be "auto", "explicit" or "implicit", got {method!r}', item="method")
    return solver, method, max_step


def _explicit_rhs(st: _Setup, Minv: np.ndarray):
    """``dy/dt`` of the first-order form, ``y = (z, dz/dt)``, for the explicit method."""
    cb, force = st.cb, st.jf.force
    nz, nr = cb.nz, cb.n_r
    # acc = A y + Minv_r f(r, v_r) + a_g, with A = -M^-1 [K, C]: one product per call.
    A = -np.hstack((Minv @ np.asarray(cb.K), Minv @ st.C))
    Minv_r = np.ascontiguousarray(Minv[:, :nr])
    a_g = Minv @ np.asarray(cb.gravity)

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(2 * nz)
        out[:nz] = y[nz:]
        f, _ = force(y[:nr], y[nz : nz + nr])
        out[nz:] = A @ y + Minv_r @ f + a_g
        return out

    return rhs
