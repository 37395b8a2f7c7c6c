"""Craig-Bampton reduction of the FE model onto its joint clearance DOFs.

The reduced DOFs ``q`` of :func:`jointnet.fe.assemble` are split into the boundary ``r``
(every clearance relative DOF of every joint: one reduced DOF each, the columns of
``ClearanceSet.B``) and the interior ``i``. With the structural stiffness ``K``
(clearance springs left out: the joints' forces are added in the time domain) and the
mass ``M``,

.. math::

    q = V z, \\quad z = \\begin{bmatrix} r \\\\ \\eta \\end{bmatrix}, \\quad
    V = \\begin{bmatrix} I & 0 \\\\ \\Psi & \\Phi \\end{bmatrix}, \\quad
    \\Psi = -K_{ii}^{-1} K_{ir}, \\quad K_{ii} \\Phi = M_{ii} \\Phi \\Omega^2

``Psi`` are the constraint modes (the static response of the structure to a unit
motion of one joint DOF, the others held), ``Phi`` the fixed-interface modes (all
joints locked at ``r = 0``) up to a cut-off, mass-normalised. Then

.. math::

    K_{cb} = V^T K V = \\begin{bmatrix} S & 0 \\\\ 0 & \\Omega^2 \\end{bmatrix}, \\quad
    M_{cb} = V^T M V, \\quad S = K_{rr} - K_{ri} K_{ii}^{-1} K_{ir}

exactly (``S`` is the Schur complement of the structure on the joint DOFs). The
reduction is exact for static loads on the joints and converges in the number of
fixed-interface modes for dynamics. With gravity, the static interior response to the
gravity load (joints held) is added to the fixed-interface modes and the pair is
re-diagonalised (a Ritz step), so that the gravity preload is exact too. This module
knows nothing of the paper's laws.

Notes
-----
Cost: one sparse LU of ``K_ii`` (the structure with every clearance locked), ``n_r``
back-substitutions for the constraint modes, a shift-invert eigensolve for ``n_modes``
fixed-interface modes (dense LAPACK below 600 interior DOFs) and the dense products
``V^T M V`` (O(n (n_r + n_modes)^2)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse.linalg as sla

from jointnet.errors import InputError
from jointnet.fe import FESystem, assemble
from jointnet.model import Model, frozen_array
from jointnet.modes import eigsh_shift_invert

__all__ = [
    "ReducedModel",
    "craig_bampton",
    "gravity_load",
    "reference_row",
    "modal_damping",
    "structural_zeta",
    "DEFAULT_N_MODES",
]

#: Fixed-interface modes kept when neither a number nor a cut-off frequency is given.
#: docs/simulate.md shows the convergence: the frequency and decay of the reference
#: change by less than 1e-3 relative from 8 to 24 modes on the examples.
DEFAULT_N_MODES = 12
#: Below this many interior DOFs the fixed-interface eigenproblem is solved densely.
_DENSE_MAX = 600


@dataclass(frozen=True)
class ReducedModel:
    """A Craig-Bampton model: joint DOFs ``r`` first, then fixed-interface modal DOFs.

    Attributes
    ----------
    M, K : ndarray, shape (nz, nz)
        Mass and structural stiffness (no clearance springs), ``nz = n_r + n_modes``;
        units of the reduced DOFs (kg, N/m for translations; kg m^2, N m/rad for
        rotations; 1 and rad^2/s^2 for the mass-normalised modal DOFs).
    n_r : int
        Number of joint DOFs (``system.clearance.k``).
    omega_fixed : ndarray, shape (n_modes,)
        Angular frequencies of the fixed-interface modes, rad/s, ascending.
    V : ndarray, shape (n, nz)
        ``q = V z``.
    ref : ndarray, shape (nz,)
        Row giving the reference displacement ``w = ref @ z`` (m or rad); zeros if the
        model has no reference.
    gravity : ndarray, shape (nz,)
        Generalised gravity load ``V^T T^T M_full g`` (N, N m); zeros without gravity.
    k_struct_diag : ndarray, shape (n_r,)
        Diagonal of the full structural stiffness on each joint DOF (everything else
        held), N/m or N m/rad: the scale of the contact stiffness.
    system : FESystem
    gravity_vector : bool
        The static interior response to gravity was added to the modes (module notes).
    """

    M: np.ndarray
    K: np.ndarray
    n_r: int
    omega_fixed: np.ndarray
    V: np.ndarray
    ref: np.ndarray
    gravity: np.ndarray
    k_struct_diag: np.ndarray
    system: Any
    gravity_vector: bool = False

    @property
    def nz(self) -> int:
        """Number of reduced DOFs."""
        return int(self.K.shape[0])

    @property
    def n_modes(self) -> int:
        """Number of fixed-interface modes kept."""
        return int(self.omega_fixed.size)


def reference_row(system: FESystem) -> np.ndarray:
    """Row of ``T`` for the model's reference DOF on the reduced DOFs ``q``, shape (n,).

    Zeros when the model has no ``analysis.reference``.

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> s = assemble(load_fe_model(Config1(gravity=0.0), elements=4))
    >>> float(reference_row(s).max())
    1.0
    """
    from jointnet._reference import reference_row as _row

    return _row(system, system.model.analysis.reference)


def gravity_load(system: FESystem) -> np.ndarray:
    """Gravity as a load on the reduced DOFs, ``T^T M_full a_g``, shape (n,), N and N m.

    .. math::

        f_g = T^T M_{full}\\, a_g, \\quad a_g = (g_x, g_y, g_z, 0, 0, 0) \\text{ per node}

    Examples
    --------
    >>> from jointnet.fe import rigid_body_q
    >>> from jointnet.model import Analysis, Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)},
    ...           analysis=Analysis(gravity=np.array([0, 0, -9.81])))
    >>> s = assemble(m)
    >>> round(float(-gravity_load(s) @ rigid_body_q(s)[:, 2]), 6)  # weight rho A L g, N
    5.2974
    """
    g = system.model.analysis.gravity
    if g is None or not np.any(np.asarray(g, float)):
        return np.zeros(system.n)
    a = np.zeros((system.model.n_nodes, 6))
    a[:, :3] = np.asarray(g, float).reshape(3)
    return system.T.T @ (system.M_full @ a.reshape(-1))


def _fixed_interface_modes(K_ii, M_ii, m: int, lu) -> tuple[np.ndarray, np.ndarray]:
    n = K_ii.shape[0]
    m = min(m, n)
    if m <= 0:
        return np.zeros(0), np.zeros((n, 0))
    if n <= _DENSE_MAX or m >= n - 1:
        # The inverted problem M x = mu K x, largest mu = 1 / lam: relative accuracy for
        # the lowest modes (the direct one loses digits to the stiff axial modes).
        mu, X = scipy.linalg.eigh(M_ii.toarray(), K_ii.toarray(), subset_by_index=(n - m, n - 1))
        lam = 1.0 / mu
    else:
        lam, X = eigsh_shift_invert(K_ii, M_ii, m, 0.0, lu=lu)
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    X = X / np.sqrt(np.einsum("im,im->m", X, M_ii @ X))
    return np.sqrt(np.clip(lam, 0.0, None)), X


def _with_static_vector(K_ii, M_ii, lu, f_i, Phi) -> tuple[np.ndarray, np.ndarray]:
    """Fixed-interface Ritz vectors spanning the modes and the static response to ``f_i``."""
    x = lu.solve(f_i)
    x = x - Phi @ (Phi.T @ (M_ii @ x))
    nx = math.sqrt(max(float(x @ (M_ii @ x)), 0.0))
    if nx <= 1e-12 * math.sqrt(max(float(lu.solve(f_i) @ (M_ii @ lu.solve(f_i))), 1e-300)):
        return np.sqrt(np.einsum("im,im->m", Phi, K_ii @ Phi)), Phi
    W = np.column_stack([Phi, x / nx])
    lam, Y = scipy.linalg.eigh(W.T @ (K_ii @ W), W.T @ (M_ii @ W))
    X = W @ Y
    X = X / np.sqrt(np.einsum("im,im->m", X, M_ii @ X))
    return np.sqrt(np.clip(lam, 0.0, None)), X


def craig_bampton(
    model: Model | FESystem,
    *,
    n_modes: int | None = None,
    f_cut_hz: float | None = None,
) -> ReducedModel:
    """Craig-Bampton model of a jointed structure on its clearance DOFs (module notes).

    .. math::

        M_{cb} = V^T M V, \\quad K_{cb} = V^T K_{struct} V
        = \\mathrm{diag}(S, \\Omega^2)

    Parameters
    ----------
    model : Model or FESystem
        Assembled with :func:`jointnet.fe.assemble` if a Model.
    n_modes : int, optional
        Fixed-interface modes kept (default :data:`DEFAULT_N_MODES`, or all below
        ``f_cut_hz``).
    f_cut_hz : float, optional
        Keep the fixed-interface modes below this frequency (Hz); with ``n_modes`` too,
        at most ``n_modes`` of them.

    Returns
    -------
    ReducedModel

    Raises
    ------
    InputError
        The structure with every clearance locked is not supported (``K_ii``
        singular): constraint modes need a statically determinate interior.

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> cb = craig_bampton(load_fe_model(Config1(gravity=0.0), elements=10), n_modes=3)
    >>> cb.nz, round(float(cb.omega_fixed[0] / (2 * np.pi)), 2)  # 1 joint DOF + 3 modes
    (4, 6.63)
    """
    system = assemble(model) if isinstance(model, Model) else model
    cs = system.clearance
    n = system.n
    b = np.asarray(cs.q_index, int)
    interior = np.setdiff1d(np.arange(n), b)
    K = system.K_struct.tocsr()
    M = system.M.tocsr()
    K_ii = K[interior][:, interior].tocsc()
    M_ii = M[interior][:, interior].tocsc()
    K_ib = K[interior][:, b].toarray()
    try:
        lu = sla.splu(K_ii) if interior.size else None
        Psi = -lu.solve(K_ib) if lu is not None and b.size else np.zeros((interior.size, b.size))
    except RuntimeError:
        lu = None
    if interior.size and (lu is None or not np.all(np.isfinite(Psi))):
        raise InputError(
            "the structure with every clearance locked is not supported (singular "
            "stiffness): the simulation needs supports",
            file=str(system.model.source) if system.model.source else None,
            item="supports",
        )
    want = DEFAULT_N_MODES if n_modes is None and f_cut_hz is None else n_modes
    if want is None:
        want = interior.size
    if want < 0:
        raise InputError(f"must be >= 0, got {want}", item="n_modes")
    if f_cut_hz is not None and not f_cut_hz > 0:
        raise InputError(f"must be > 0, got {f_cut_hz}", item="f_cut_hz")
    omega, Phi = _fixed_interface_modes(K_ii, M_ii, int(want), lu)
    if f_cut_hz is not None:
        keep = omega < 2.0 * np.pi * f_cut_hz
        omega, Phi = omega[keep], Phi[:, keep]
    fg = gravity_load(system)
    gravity_vector = bool(interior.size and np.any(fg[interior]))
    if gravity_vector:
        omega, Phi = _with_static_vector(K_ii, M_ii, lu, fg[interior], Phi)
    n_r, m = b.size, omega.size
    V = np.zeros((n, n_r + m))
    V[b, np.arange(n_r)] = 1.0
    V[np.ix_(interior, np.arange(n_r))] = Psi
    V[np.ix_(interior, n_r + np.arange(m))] = Phi
    MV = M @ V
    M_cb = V.T @ MV
    M_cb = 0.5 * (M_cb + M_cb.T)
    K_cb = np.zeros_like(M_cb)
    if n_r:
        S = K[b][:, b].toarray() + K[b][:, interior] @ Psi
        K_cb[:n_r, :n_r] = 0.5 * (S + S.T)
    K_cb[n_r:, n_r:] = np.diag(omega**2)
    ref = reference_row(system) @ V
    grav = fg @ V
    diag = K.diagonal()[b] if n_r else np.zeros(0)
    return ReducedModel(
        M=frozen_array(M_cb),
        K=frozen_array(K_cb),
        n_r=int(n_r),
        omega_fixed=frozen_array(omega),
        V=frozen_array(V),
        ref=frozen_array(ref),
        gravity=frozen_array(grav),
        k_struct_diag=frozen_array(diag),
        system=system,
        gravity_vector=gravity_vector,
    )


def structural_zeta(delta_sl: float) -> float:
    """Damping ratio of a mode whose amplitude falls by ``delta_sl`` per cycle (-).

    .. math:: \\zeta = \\frac{\\delta}{\\sqrt{4\\pi^2 + \\delta^2}}, \\quad
        \\delta = -\\ln(1 - \\delta_{SL})

    >>> round(structural_zeta(0.01), 6)
    0.0016
    """
    d = float(delta_sl)
    if not 0.0 <= d < 1.0:
        raise InputError(f"must be in [0, 1), got {d}", item="analysis.delta_sl")
    dlog = -math.log1p(-d)
    return dlog / math.sqrt(4 * math.pi**2 + dlog**2)


def modal_damping(cb: ReducedModel, delta_sl: float) -> np.ndarray:
    """Damping matrix of a Craig-Bampton model: ``diag(0, 2 zeta Omega)`` (module notes of
    :mod:`jointnet.sim.penalty`), shape ``(nz, nz)``, in the reduced DOFs' units."""
    zeta = structural_zeta(delta_sl)
    C = np.zeros((cb.nz, cb.nz))
    m_idx = cb.n_r + np.arange(cb.n_modes)
    C[m_idx, m_idx] = 2.0 * zeta * np.asarray(cb.omega_fixed)
    return C
