"""Linear structures with box-gap joints, and the exact solution of each contact state.

:class:`GapSystem` is what the exact reference (:mod:`jointnet.sim.exact`, whose notes
give the equations) integrates: a linear structure whose joints are box gaps with rigid
walls and Newton restitution. :class:`_State` solves one contact state exactly by its
own modes, with the output rows the event search evaluates. :func:`gap_system` builds
the :class:`GapSystem` of a Craig-Bampton model (:mod:`jointnet.sim.reduced`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from jointnet.errors import InputError
from jointnet.model import frozen_array

__all__ = ["GapSystem", "gap_system", "MECHANISM_SPRING", "GRID_PER_PERIOD", "POS_TOL", "FORCE_TOL"]

#: Grid points per period of a state's fastest mode for the event search.
GRID_PER_PERIOD = 12
#: Gap position tolerance, relative to the gap's clearance (-).
POS_TOL = 1e-10
#: Wall-force tolerance, relative to the gap's stiffness times its clearance (-).
FORCE_TOL = 1e-10


@dataclass(frozen=True)
class GapSystem:
    """A linear structure with box-gap joints (notes of :mod:`jointnet.sim.exact`).

    Attributes
    ----------
    M, K, C : ndarray, shape (n, n)
        Mass, stiffness (floating joint springs included) and damping, in the units of
        the coordinates ``z``.
    f : ndarray, shape (n,)
        Constant load (gravity), N (or the coordinates' force units).
    G : ndarray, shape (g, n)
        Gap coordinate rows: ``g = G z`` (m or rad).
    eps : ndarray, shape (g,)
        Half clearance of each gap, > 0 (m or rad).
    restitution : ndarray, shape (g,)
        Newton's coefficient of each gap, in [0, 1].
    ref : ndarray, shape (n,)
        The reference coordinate ``w = ref @ z`` (m).
    group : ndarray of int, shape (g,)
        Joint of each gap (contact intervals are recorded per joint).
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    f: np.ndarray
    G: np.ndarray
    eps: np.ndarray
    restitution: np.ndarray
    ref: np.ndarray
    group: np.ndarray
    Minv: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = np.asarray(self.M).shape[0]
        for name in ("M", "K", "C"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != (n, n) or not np.all(np.isfinite(a)):
                raise InputError(f"must be a finite ({n}, {n}) matrix", item=name)
            object.__setattr__(self, name, frozen_array(a))
        G = np.atleast_2d(np.asarray(self.G, dtype=float))
        if G.shape[1] != n:
            raise InputError(f"must have {n} columns, got {G.shape[1]}", item="G")
        eps = np.asarray(self.eps, dtype=float).reshape(-1)
        e = np.asarray(self.restitution, dtype=float).reshape(-1)
        if eps.size != G.shape[0] or e.size != G.shape[0]:
            raise InputError("needs one eps and one restitution per gap row", item="eps")
        if not np.all(eps > 0) or not np.all(np.isfinite(eps)):
            raise InputError("every clearance must be finite and > 0", item="eps")
        if not np.all((e >= 0) & (e <= 1)):
            raise InputError("every restitution must lie in [0, 1]", item="restitution")
        grp = np.asarray(self.group, dtype=int).reshape(-1)
        if grp.size != G.shape[0]:
            raise InputError("needs one joint index per gap row", item="group")
        object.__setattr__(self, "G", frozen_array(G))
        object.__setattr__(self, "eps", frozen_array(eps))
        object.__setattr__(self, "restitution", frozen_array(e))
        object.__setattr__(self, "group", frozen_array(grp, dtype=int))
        object.__setattr__(self, "f", frozen_array(np.asarray(self.f, float).reshape(n)))
        object.__setattr__(self, "ref", frozen_array(np.asarray(self.ref, float).reshape(n)))
        object.__setattr__(self, "Minv", frozen_array(np.linalg.inv(self.M)))

    @property
    def n(self) -> int:
        return int(self.M.shape[0])

    @property
    def n_gaps(self) -> int:
        return int(self.G.shape[0])

    def energy(self, z: np.ndarray, v: np.ndarray) -> float:
        """Kinetic plus potential energy ``v^T M v / 2 + z^T K z / 2 - f^T z`` (J)."""
        return float(0.5 * v @ self.M @ v + 0.5 * z @ self.K @ z - self.f @ z)


class _State:
    """One contact state's exact solution (notes of :mod:`jointnet.sim.exact`); built once, reused.

    Output rows over the modal coefficients: ``0`` the reference ``w``, ``1`` its rate,
    then the event rows: ``+g_k`` and ``-g_k`` of each free gap (an impact when above
    ``eps_k``) and ``s mu_k`` of each held gap (a release when above ``FORCE_TOL``).
    """

    def __init__(self, sys: GapSystem, active: tuple[tuple[int, int], ...], p_tol, f_tol):
        n = sys.n
        self.active = active
        ks = [k for k, _ in active]
        ss = np.array([s for _, s in active], dtype=float)
        M, K, C, Minv = sys.M, sys.K, sys.C, sys.Minv
        if ks:
            GA = sys.G[ks]
            N = scipy.linalg.null_space(GA)
            zp = np.linalg.lstsq(GA, ss * sys.eps[ks], rcond=None)[0]
            W = GA @ Minv @ GA.T
            mu_rows = np.linalg.solve(W, GA @ Minv)  # mu = mu_rows (C v + K z - f)
        else:
            N = np.eye(n)
            zp = np.zeros(n)
            mu_rows = np.zeros((0, n))
        m = N.shape[1]
        Mr, Kr, Cr = N.T @ M @ N, N.T @ K @ N, N.T @ C @ N
        fr = N.T @ (sys.f - K @ zp)
        ys = None
        if np.linalg.cond(Kr) < 1e13:
            ys = np.linalg.solve(Kr, fr)
        if ys is None or not np.all(np.isfinite(ys)):
            raise InputError(
                "a contact state is a mechanism (singular stiffness): the exact method "
                "needs every state statically stable",
                item="joints",
            )
        A = np.zeros((2 * m, 2 * m))
        A[:m, m:] = np.eye(m)
        A[m:, :m] = -np.linalg.solve(Mr, Kr)
        A[m:, m:] = -np.linalg.solve(Mr, Cr)
        lam, V = np.linalg.eig(A)
        self.lam = lam
        self.Vinv = np.linalg.inv(V)
        Pm = np.zeros((2 * n, 2 * m))
        Pm[:n, :m] = N
        Pm[n:, m:] = N
        self.N = N
        self.zp = zp
        self.Ys = np.concatenate((ys, np.zeros(m)))
        Zs = Pm @ self.Ys
        Zs[:n] += zp
        self.Zs = Zs
        self.full = Pm @ V  # (2n, 2m) complex
        self.free = np.array([k for k in range(sys.n_gaps) if k not in ks], dtype=int)
        zn = np.zeros(n)
        rows = [np.concatenate((sys.ref, zn)), np.concatenate((zn, sys.ref))]
        consts = [0.0, 0.0]
        lim, at, kind, gap = [], [], [], []
        for k in self.free:
            for sg in (1.0, -1.0):
                rows.append(sg * np.concatenate((sys.G[k], zn)))
                consts.append(0.0)
                lim.append(sys.eps[k] + p_tol[k])
                at.append(sys.eps[k])
                kind.append(0)
                gap.append(int(k))
        for i, (k, s) in enumerate(active):
            rows.append(s * np.concatenate((mu_rows[i] @ K, mu_rows[i] @ C)))
            consts.append(-s * float(mu_rows[i] @ sys.f))
            lim.append(f_tol[k])
            at.append(0.0)
            kind.append(1)
            gap.append(int(k))
        R = np.array(rows)
        self.RV = R @ self.full
        self.o_s = R @ Zs + np.array(consts)
        self.lim = np.array(lim)  # detection thresholds
        self.root_at = np.array(at)  # where the event is located: the wall, or mu = 0
        self.kind = np.array(kind, dtype=int)
        self.gap = np.array(gap, dtype=int)
        self.mu_rows = mu_rows
        wmax = float(np.max(np.abs(lam), initial=0.0))
        self.h = (2.0 * math.pi / wmax) / GRID_PER_PERIOD if wmax > 0 else math.inf

    def coefficients(self, z: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Modal coefficients of a state ``(z, v)`` that lies on this state's constraints."""
        Y = np.concatenate((self.N.T @ (z - self.zp), self.N.T @ v))
        return self.Vinv @ (Y - self.Ys)

    def state(self, c: np.ndarray, tau: float) -> np.ndarray:
        return (self.full @ (c * np.exp(self.lam * tau))).real + self.Zs



#: Stiffness added to every free gap, relative to the structure's own stiffness on it, so
#: that a state in which released joints form a mechanism (``k0 = 0``) stays statically
#: stable: the mechanism's period is then 10^4 times the structure's, far longer than any
#: decay simulated, so it does not change the motion measurably.
MECHANISM_SPRING = 1e-8


def gap_system(cb, damping: np.ndarray, jf, groups) -> GapSystem:
    """The :class:`GapSystem` of a Craig-Bampton model: every clearance entry a box gap.

    A pin in a round hole (two translations with one ``eps``) becomes its square: each
    translation keeps its ``eps`` independently (the exact method needs plane walls).
    """
    nr = cb.n_r
    K = np.array(cb.K, dtype=float)
    idx = np.arange(nr)
    K[idx, idx] += np.asarray(jf.k0, dtype=float) + MECHANISM_SPRING * np.diag(K)[:nr]
    G = np.eye(cb.nz)[:nr]
    grp = np.zeros(nr, dtype=int)
    for p, ent in enumerate(groups):
        grp[np.asarray(ent, int)] = p
    return GapSystem(
        np.asarray(cb.M), K, damping, np.asarray(cb.gravity), G, np.asarray(jf.eps),
        np.asarray(jf.restitution), np.asarray(cb.ref), grp,
    )  # fmt: skip
