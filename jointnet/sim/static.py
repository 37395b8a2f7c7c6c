"""Static shapes of the reduced structure with its piecewise-linear joint springs.

The initial condition of a reference run (:func:`jointnet.sim.setup._setup`) is a static
shape: under gravity (the oscillation centre), and under gravity plus a scaled inertia
load of the start mode with the reference DOF at its peak (the release). Three solvers of
that one problem: the active-set iteration (:func:`_static`), its globally convergent
fallback by energy minimisation (:func:`_static_energy`), and the same with micro-slip
elements loaded monotonically from their virgin state (:func:`_static_slip`).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import scipy.linalg

from jointnet.errors import InputError
from jointnet.sim.joint_forces import JointForces
from jointnet.sim.microslip import SlipElements
from jointnet.sim.reduced import ReducedModel


def _static(
    cb: ReducedModel,
    jf: JointForces,
    load: np.ndarray,
    p: np.ndarray | None = None,
    target: float | None = None,
    max_iter: int = 200,
) -> tuple[np.ndarray, float]:
    """Static shape under ``load + s p`` with ``ref @ z = target`` (``s = 0`` without p).

    Active-set (semismooth Newton) iteration on the piecewise-linear joint springs;
    friction and dashpots do no static work. A tiny spring on floating entries keeps a
    floating mechanism (k0 = 0) solvable: it moves the entry by at most
    ``1e-12`` of what the contact spring would.
    """
    K = np.asarray(cb.K)
    nr, nz = cb.n_r, cb.nz
    idx = np.arange(nr)
    active = np.zeros(nr, bool)
    sgn = np.zeros(nr)
    tiny = 1e-12 * jf.k_contact
    augmented = p is not None
    s = 0.0
    z = np.zeros(nz)
    for _ in range(max_iter):
        J = K.copy()
        J[idx, idx] += jf.k0 + np.where(active, jf.k_contact, tiny)
        rhs = np.array(load, float)
        rhs[:nr] += np.where(active, jf.k_contact * jf.eps * sgn, 0.0)
        if augmented:
            assert p is not None and target is not None  # augmented: both given
            A = np.zeros((nz + 1, nz + 1))
            A[:nz, :nz] = J
            A[:nz, nz] = -p
            A[nz, :nz] = cb.ref
            b = np.append(rhs, target)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)  # as below
                x = scipy.linalg.solve(A, b, assume_a="gen")
            z, s = x[:nz], float(x[nz])
        else:
            with warnings.catch_warnings():
                # A floating mechanism held only by the tiny springs is ill-conditioned
                # on purpose; its solution is still the one wanted (at the centre).
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                z = scipy.linalg.solve(J, rhs, assume_a="sym")
        r = z[:nr]
        new_active = np.abs(r) > jf.eps
        new_sgn = np.where(new_active, np.sign(r), 0.0)
        if np.array_equal(new_active, active) and np.array_equal(new_sgn, sgn):
            return z, s
        active, sgn = new_active, new_sgn
    # The active set cycles (many joints near their clearance): globally convergent path.
    return _static_energy(cb, jf, load, p, target)


def _minimise(cb: ReducedModel, jf: JointForces, f: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Minimiser of the convex energy of the structure and its joint springs under ``f``.

    .. math::

        \\Pi(z) = \tfrac12 z^T K z + \\sum_c \\left[\tfrac12 k_0 r_c^2
        + \tfrac12 k_c \\max(|r_c| - \varepsilon_c, 0)^2\right] - f^T z

    Newton with a backtracking line search (C^1 and convex: global convergence).
    """
    K = np.asarray(cb.K)
    nr = cb.n_r
    idx = np.arange(nr)
    tiny = 1e-12 * jf.k_contact

    def energy_grad(z):
        r = z[:nr]
        pen = np.maximum(np.abs(r) - jf.eps, 0.0)
        e = 0.5 * z @ (K @ z) + np.sum(0.5 * (jf.k0 + tiny) * r**2 + 0.5 * jf.k_contact * pen**2)
        g = K @ z - f
        g[:nr] += (jf.k0 + tiny) * r + jf.k_contact * np.sign(r) * pen
        return e - f @ z, g, pen > 0.0

    e, g, act = energy_grad(z)
    for _ in range(200):
        H = K.copy()
        H[idx, idx] += jf.k0 + tiny + np.where(act, jf.k_contact, 0.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            dz = -scipy.linalg.solve(H, g, assume_a="sym")
        step = 1.0
        while True:
            e_new, g_new, act_new = energy_grad(z + step * dz)
            if e_new <= e + 1e-4 * step * (g @ dz) or step < 1e-12:
                break
            step *= 0.5
        z = z + step * dz
        converged = (
            abs(e_new - e) <= 1e-14 * max(abs(e), 1e-300)
            or np.array_equal(act_new, act)
            and step == 1.0
        )
        e, g, act = e_new, g_new, act_new
        if converged:
            break
    return z


def _static_energy(cb, jf, load, p, target) -> tuple[np.ndarray, float]:
    """:func:`_static` by energy minimisation, with ``s`` found by a safeguarded secant."""
    z = _minimise(cb, jf, np.asarray(load, float), np.zeros(cb.nz))
    if p is None:
        return z, 0.0
    ref = np.asarray(cb.ref)

    def resid(s_, z_):
        z_ = _minimise(cb, jf, load + s_ * p, z_)
        return float(ref @ z_) - target, z_

    r0, z0 = resid(0.0, z)
    # A first guess from the all-contact linear response, then secant with bisection.
    K = np.array(cb.K)
    idx = np.arange(cb.n_r)
    K[idx, idx] += jf.k0 + jf.k_contact
    slope = float(ref @ np.linalg.solve(K, p))
    lo, hi = (0.0, r0), None
    s_ = -r0 / slope if slope else 1.0
    z_ = z0
    for _ in range(100):
        r_, z_ = resid(s_, z_)
        if abs(r_) <= 1e-10 * abs(target):
            return z_, s_
        if (r_ > 0) == (lo[1] > 0):
            lo = (s_, r_)
        else:
            hi = (s_, r_)
        if hi is None:
            s_ = lo[0] + 2.0 * (lo[0] - 0.0 if lo[0] else 1.0) * (1 if r_ < 0 else -1)
            continue
        sec = lo[0] - lo[1] * (hi[0] - lo[0]) / (hi[1] - lo[1])
        mid = 0.5 * (lo[0] + hi[0])
        s_ = sec if min(lo[0], hi[0]) < sec < max(lo[0], hi[0]) else mid
    raise InputError("the static initial shape did not converge", item="amplitude")



def _static_slip(cb, jf, slip: SlipElements, load, p=None, target=None):
    """:func:`_static` with micro-slip elements loaded monotonically from their virgin state.

    Newton on the elements' monotone backbone: each pass replaces an element by its
    tangent spring (in ``k0``) and the offset of its moment (in the load), and solves the
    piecewise-linear static problem; converged when the rotations change by less than
    ``1e-10`` of themselves (a piecewise-linear backbone converges in a few passes).
    """
    e = slip.entries
    virgin = [np.zeros(el.n_sliders) for el in slip.joints]
    theta = np.zeros(e.size)
    base_k0 = np.array(jf.k0, float)
    kc = np.array(jf.k_contact, float)
    kc[e] = 0.0
    z, s = np.zeros(cb.nz), 0.0
    for _ in range(60):
        tan = np.empty(e.size)
        off = np.empty(e.size)
        for i, el in enumerate(slip.joints):
            m, _, t = el.response(float(theta[i]), virgin[i])
            tan[i], off[i] = t, m - t * theta[i]
        k0 = base_k0.copy()
        k0[e] += tan
        jf_lin = dataclasses.replace(jf, k0=k0, k_contact=kc, slip=None)
        ld = np.array(load, float)
        ld[e] -= off
        z, s = _static(cb, jf_lin, ld, p=p, target=target)
        new = z[e]
        done = np.all(np.abs(new - theta) <= 1e-10 * np.maximum(np.abs(new), 1e-300))
        theta = new
        if done:
            break
    else:
        raise InputError("the static initial shape with micro-slip did not converge", item="model")
    return z, s


