"""Natural modes of the assembled frame: shift-invert Lanczos, normalisation, mechanisms.

The eigensolver is :mod:`jointnet._eigen`, the naming of zero-frequency modes
:mod:`jointnet._zero_modes` (their public names are importable from here too).

:func:`solve_modes` solves the generalised eigenproblem of the reduced system

.. math::

    K \\phi = \\omega^2 M \\phi

for the lowest modes with ARPACK (``scipy.sparse.linalg.eigsh``) in shift-invert mode
about a shift :math:`\\sigma` just below zero, so that a singular ``K`` (a free-free
structure, a released joint) factorises and its zero-frequency modes come out as the
eigenvalues nearest the shift instead of as garbage. Zero-frequency modes are possible
only when the topology allows (:func:`can_move_freely`); they are then detected by their
strain energy and named (which body floats, which joint DOF moves) in
:class:`Mechanism` records. Elastic shapes are scaled so that the reference DOF of
``model.analysis.reference`` equals 1 (the paper's reference coordinate, docs/theory.md
§R2.1): the modal mass and stiffness are then ``m*`` and ``k*`` of that coordinate.

Notes
-----
Cost: one to five sparse LUs of ``K - sigma M`` (the shift estimate; fill is small for
truss masts) and a few dozen solves per mode: 6 modes of a 1,022,400-DOF mast took 59 s
on 2 cores (docs/modes.md).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from jointnet._eigen import (
    DENSE_MAX,
    arpack_start,
    choose_shift,
    eigsh_shift_invert,
    solve,
    stiffness_scale,
)
from jointnet._reference import reference_row
from jointnet._threads import limits_blas
from jointnet._zero_modes import (
    Mechanism,
    bodies_of,
    can_move_freely,
    canonical_rigid,
    joint_relative,
    name_zero_mode,
)
from jointnet.errors import InputError
from jointnet.model import Model, Reference, read_only

#: Below this many DOFs the eigenproblem is solved densely (the old private name).
_DENSE_MAX = DENSE_MAX

__all__ = [
    "Mechanism",
    "Modes",
    "solve_modes",
    "shapes_full",
    "element_forces",
    "joint_forces",
    "mac",
    "bodies_of",
    "can_move_freely",
    "arpack_start",
    "eigsh_shift_invert",
    "reference_fraction",
    "reference_moves",
]

@dataclass(frozen=True)
class Modes:
    """Natural modes of a reduced FE system.

    Attributes
    ----------
    freq_hz : ndarray, shape (m,)
        Natural frequencies, Hz (exactly 0 for rigid-body modes and mechanisms).
    omega : ndarray, shape (m,)
        Angular frequencies, rad/s.
    eigenvalue : ndarray, shape (m,)
        Eigenvalues omega^2 as solved, rad^2/s^2; for zero-frequency modes the Rayleigh
        quotient of the final shape (round-off, of either sign).
    shapes : ndarray, shape (n, m)
        Mode shapes in the reduced DOFs (``u = system.T @ shapes``).
    modal_mass : ndarray, shape (m,)
        ``phi^T M phi``: kg for a translation reference (kg m^2 for a rotation), 1 for
        mass-normalised modes.
    modal_stiffness : ndarray, shape (m,)
        ``omega^2 * modal_mass``: N/m for a translation reference (N m/rad for a rotation).
    normalisation : tuple of str, length m
        ``"reference"`` (reference DOF = 1), ``"largest"`` (the reference DOF does not
        move in this mode: its largest DOF = 1, rotations weighed by the structure's
        span; which one is ``norm_dof``, and ``modal_mass`` is then in that DOF's
        coordinate) or ``"mass"`` (``phi^T M phi = 1``; no
        reference given, or a zero-frequency mode).
    norm_dof : tuple of (int, int) or None, length m
        The DOF scaled to 1, as ``(node index, dof 0..5)``; None for ``"mass"``.
    reference_fraction : ndarray, shape (m,)
        :func:`reference_fraction` of each mode (NaN without a reference and for
        zero-frequency modes): below ``ref_tol`` the reference DOF counts as still.
    kind : tuple of str, length m
        ``"elastic"``, ``"rigid_body"`` or ``"mechanism"``.
    elastic : ndarray of bool, shape (m,)
    mechanisms : tuple of Mechanism
        One record per zero-frequency mode.
    reference : Reference or None
    residual : ndarray, shape (m,)
        ``|K phi - omega^2 M phi| / (|K phi| + omega^2 |M phi|)``, the solve's check;
        for zero-frequency modes ``|K phi| / ||K| |phi||``.
    sigma : float
        Shift used, rad^2/s^2.
    system : object
        The :class:`jointnet.fe.FESystem` the modes belong to.
    """

    freq_hz: np.ndarray
    omega: np.ndarray
    eigenvalue: np.ndarray
    shapes: np.ndarray
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    normalisation: tuple[str, ...]
    norm_dof: tuple[tuple[int, int] | None, ...]
    reference_fraction: np.ndarray
    kind: tuple[str, ...]
    elastic: np.ndarray
    mechanisms: tuple[Mechanism, ...]
    reference: Reference | None
    residual: np.ndarray
    sigma: float
    system: Any

    @property
    def n_modes(self) -> int:
        return int(self.freq_hz.shape[0])


def _span(model: Model) -> float:
    """Largest extent of the model's bounding box (m); 1 for a model without extent."""
    x = np.asarray(model.nodes, dtype=float)
    span = float(np.ptp(x, axis=0).max()) if x.size else 0.0
    return span if span > 0 else 1.0


def reference_fraction(u: np.ndarray, dof: int, span: float, value: float | None = None) -> float:
    """How much the reference DOF moves in a shape, relative to the shape's largest motion.

    .. math::

        r = \\frac{|u_{ref}|}{\\max(\\max|u_t|,\\ L \\max|u_r|)} \\ \\text{(translation
        reference)}, \\qquad
        r = \\frac{|u_{ref}|}{\\max(\\max|u_r|,\\ \\max|u_t| / L)} \\ \\text{(rotation)}

    with ``L`` the structure's span, so that a torsion mode (all translations round-off)
    does not count as moving a translation reference.

    Parameters
    ----------
    u : ndarray, shape (n_nodes, 6)
        The shape on all nodes (m and rad).
    dof : int
        The reference DOF, 0..5 (``ux uy uz rx ry rz``).
    span : float
        Length scale ``L`` (m), > 0.
    value : float, optional
        The reference DOF's value when already known (it is ``u[node, dof]``).

    Returns
    -------
    float
        In [0, 1]; 0 for a zero shape.
    """
    ut = float(np.abs(u[:, :3]).max(initial=0.0))
    ur = float(np.abs(u[:, 3:]).max(initial=0.0))
    largest = max(ut, span * ur) if dof < 3 else max(ur, ut / span)
    if value is None or not largest > 0:
        return 0.0 if not largest > 0 else float("nan")
    return abs(float(value)) / largest


def _rotate_clusters(lam, V, t, rel_gap=1e-6):
    """Within each group of repeated eigenvalues, rotate the (M-orthonormal) basis so that
    only its first vector moves the reference DOF (row ``t``): the eigenspace of a
    symmetric structure then has one mode "in the reference direction".

    ``rel_gap`` is the relative spread below which eigenvalues count as repeated: the
    lowest eigenvalues of a slender 10^5-DOF mast carry round-off of ~1e-7 relative
    (their ratio to the element scale ``s`` is ~1e-11)."""
    V = V.copy()
    m = lam.shape[0]
    i = 0
    while i < m:
        j = i + 1
        while j < m and abs(lam[j] - lam[i]) <= rel_gap * max(abs(lam[i]), abs(lam[j])):
            j += 1
        if j - i > 1:
            r = t @ V[:, i:j]
            nr = np.linalg.norm(r)
            if nr > 0:
                # Householder reflection taking e1 to r / |r|: orthogonal, so the columns
                # stay M-orthonormal.
                e1 = np.zeros(j - i)
                e1[0] = 1.0
                w = e1 - r / nr
                Q = (
                    np.eye(j - i)
                    if np.linalg.norm(w) < 1e-14
                    else np.eye(j - i) - 2 * np.outer(w, w) / (w @ w)
                )
                V[:, i:j] = V[:, i:j] @ Q
        i = j
    return V


@limits_blas
def solve_modes(
    model_or_system: Any,
    n: int | None = None,
    *,
    sigma: float | None = None,
    lumped: bool | None = None,
    model: Model | None = None,
    zero_tol: float = 1e-13,
    ref_tol: float = 1e-6,
) -> Modes:
    """Lowest natural modes, reference-normalised, with zero-frequency modes named.

    .. math::

        K \\phi = \\omega^2 M \\phi, \\qquad
        (K - \\sigma M)^{-1} M \\phi = \\frac{1}{\\omega^2 - \\sigma} \\phi, \\qquad
        m^* = \\phi^T M \\phi, \\quad k^* = \\omega^2 m^*

    Parameters
    ----------
    model_or_system : Model or FESystem
        A model (assembled here with :func:`jointnet.fe.assemble`) or an assembled system.
    n : int, optional
        Number of modes; default ``model.analysis.modes``.
    sigma : float, optional
        Shift, rad^2/s^2. Default: first ``-1e-6 * s`` with ``s`` the median of
        ``K_ii / M_ii`` (an element's own squared angular frequency), negative so that
        ``K - sigma M`` is positive definite even when ``K`` is singular; then, on the
        sparse path, moved to about ``-0.01`` times an estimate of the lowest elastic
        eigenvalue (it matters on fine or slender meshes).
    lumped : bool, optional
        Lumped mass (passed to ``assemble``; default: the model's setting). Ignored when
        an assembled system is given.
    model : Model, optional
        The model of ``model_or_system`` when a bare system is given (for the
        reference DOF, joints and bodies); default ``system.model`` if it has one.
    zero_tol : float
        A mode is zero-frequency when its strain energy ``phi^T K phi`` is below
        ``zero_tol`` times ``|phi|^T |K| |phi|`` (the energy without cancellation).
        Rigid-body modes give 1e-17..1e-16 (round-off); the lowest elastic mode of a
        139,000-DOF, 50 m slender mast gives 6e-12 (see docs/modes.md). Not used when
        :func:`can_move_freely` says the structure cannot move (all modes elastic).
    ref_tol : float
        The reference DOF counts as not moving in a mode when
        :func:`reference_fraction` is below ``ref_tol``: it is then round-off in the
        mode, and the mode is scaled to its largest DOF instead (``"largest"``).

    Returns
    -------
    Modes

    Raises
    ------
    InputError
        If ``n`` is not a positive integer up to the number of DOFs.

    Examples
    --------
    A two-DOF spring chain (k = 1 N/m, m = 1 kg, fixed at one end):

    >>> import scipy.sparse as sp
    >>> from types import SimpleNamespace
    >>> K = sp.csr_matrix([[2.0, -1.0], [-1.0, 1.0]])
    >>> s = SimpleNamespace(K=K, M=sp.identity(2, format="csr"), T=sp.identity(2, format="csr"))
    >>> round(float(solve_modes(s, 2).omega[0]), 6)  # (3 - sqrt 5) / 2, square-rooted
    0.618034
    """
    if isinstance(model_or_system, Model):
        from jointnet.fe import assemble

        model = model_or_system
        system = assemble(model, lumped=lumped)
    else:
        system = model_or_system
        if model is None:
            model = getattr(system, "model", None)
    K = sp.csr_matrix(system.K)
    M = sp.csr_matrix(system.M)
    n_dof = K.shape[0]
    if n is None:
        n = model.analysis.modes if model is not None else 6
    if not isinstance(n, int | np.integer) or isinstance(n, bool) or n < 1:
        raise InputError(f"must be a positive integer, got {n!r}", item="n")
    if n > n_dof or (n >= n_dof - 1 and n_dof > DENSE_MAX):
        raise InputError(f"asks for {n} modes of a system with only {n_dof} DOFs", item="n")

    if not can_move_freely(system, model):
        zero_tol = 0.0
    s = stiffness_scale(K, M)
    shift = -1e-6 * s if sigma is None else float(sigma)
    v0 = lu = None
    if sigma is None and n_dof > DENSE_MAX:
        shift, lu, v0 = choose_shift(K, M, n, shift, zero_tol)
    lam, V, zero = solve(K, M, n, shift, zero_tol, v0, lu)

    canonical = canonical_rigid(system, model, M, V, zero) if np.any(zero) else None
    rigid_names: dict[int, str] = {}
    if canonical is not None:
        V, rigid_names = canonical

    ref = model.analysis.reference if model is not None else None
    t = reference_row(system, ref) if ref is not None else None
    if t is not None:
        V[:, ~zero] = _rotate_clusters(lam[~zero], V[:, ~zero], t)

    norm = []
    norm_dofs: list[tuple[int, int] | None] = []
    ref_frac = np.full(V.shape[1], np.nan)
    span = _span(model) if model is not None else 1.0
    for i in range(V.shape[1]):
        if t is not None and not zero[i]:
            r_i = float(t @ V[:, i])
            u_i = np.asarray(system.T @ V[:, i]).reshape(-1, 6)
            assert ref is not None  # t is set only from a reference
            ref_frac[i] = reference_fraction(u_i, ref.dof, span, r_i)
            if ref_frac[i] > ref_tol:
                V[:, i] /= r_i
                norm.append("reference")
                norm_dofs.append((int(ref.node), int(ref.dof)))
                continue
            # The reference DOF is round-off in this mode: scale to its largest DOF
            # instead (rotations weighed by the span, as in reference_fraction; a
            # torsion mode is scaled to a rotation), and say which.
            w = np.abs(u_i) * np.array([1.0, 1.0, 1.0, span, span, span])
            node_i, dof_i = (int(k) for k in np.unravel_index(int(np.argmax(w)), w.shape))
            V[:, i] /= u_i[node_i, dof_i]
            norm.append("largest")
            norm_dofs.append((node_i, dof_i))
        else:
            # Mass-normalised already; fix the sign so the largest component is positive.
            j = int(np.argmax(np.abs(V[:, i])))
            V[:, i] *= np.sign(V[j, i])
            norm.append("mass")
            norm_dofs.append(None)

    omega2 = np.where(zero, 0.0, np.maximum(lam, 0.0))
    omega = np.sqrt(omega2)
    MV, KV = M @ V, K @ V
    modal_mass = np.einsum("im,im->m", V, MV)
    # Zero-frequency modes: the Rayleigh quotient of the final (possibly rotated) shapes,
    # and a residual against the size of K phi without cancellation, since K phi ~ 0.
    lam = np.where(zero, np.einsum("im,im->m", V, KV) / modal_mass, lam)
    scale = np.where(
        zero,
        np.linalg.norm(abs(K) @ np.abs(V), axis=0),
        np.linalg.norm(KV, axis=0) + np.abs(lam) * np.linalg.norm(MV, axis=0),
    )
    residual = np.linalg.norm(KV - MV * lam, axis=0) / scale

    mechanisms = []
    kinds = []
    nodal = system.T.shape[0] % 6 == 0
    body = bodies_of(model) if model is not None and nodal else None
    for i in range(V.shape[1]):
        if zero[i]:
            u_i = np.asarray(system.T @ V[:, i])
            # A system that is not nodal (a bare K, M) is named as one body of "nodes" = DOFs.
            u_i = u_i.reshape(-1, 6) if nodal else np.column_stack([u_i, np.zeros((u_i.size, 5))])
            rel = joint_relative(system, model if nodal else None, V[:, i], u_i)
            mech = name_zero_mode(model if nodal else None, u_i, rel, i, body)
            if i in rigid_names:
                desc = f"rigid-body mode: the whole structure, {rigid_names[i]}"
                mech = dataclasses.replace(mech, description=desc)
            mechanisms.append(mech)
            kinds.append(mech.kind)
        else:
            kinds.append("elastic")

    return Modes(
        freq_hz=read_only(omega / (2 * np.pi)),
        omega=read_only(omega),
        eigenvalue=read_only(lam),
        shapes=read_only(V),
        modal_mass=read_only(modal_mass),
        modal_stiffness=read_only(omega2 * modal_mass),
        normalisation=tuple(norm),
        norm_dof=tuple(norm_dofs),
        reference_fraction=read_only(ref_frac),
        kind=tuple(kinds),
        elastic=read_only(~zero),
        mechanisms=tuple(mechanisms),
        reference=ref,
        residual=read_only(residual),
        sigma=shift,
        system=system,
    )


def shapes_full(modes: Modes) -> np.ndarray:
    """Mode shapes on all nodes: ``u = T @ phi`` reshaped.

    Parameters
    ----------
    modes : Modes

    Returns
    -------
    ndarray, shape (n_nodes, 6, m)
        ``ux uy uz`` (m per unit reference) and ``rx ry rz`` (rad per unit reference).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from types import SimpleNamespace
    >>> I6 = sp.identity(6, format="csr")
    >>> s = SimpleNamespace(K=I6, M=I6, T=I6)
    >>> shapes_full(solve_modes(s, 2)).shape
    (1, 6, 2)
    """
    u = np.asarray(modes.system.T @ modes.shapes)
    return u.reshape(-1, 6, modes.n_modes)


def _check_index(modes: Modes, i: int) -> int:
    if not -modes.n_modes <= int(i) < modes.n_modes:
        raise InputError(f"mode index {i} out of range (0..{modes.n_modes - 1})", item="i")
    return int(i) % modes.n_modes


def element_forces(modes: Modes, i: int) -> np.ndarray:
    """Local element end forces of mode ``i`` per unit reference amplitude.

    The forces on each element from its end nodes at the peak of free vibration in mode
    ``i`` (elastic plus the element's inertia), by :func:`jointnet.fe.element_end_forces`:

    .. math::

        f_e = (k_e - \\omega_i^2 m_e) \\Lambda_e T \\phi_i

    Parameters
    ----------
    modes : Modes
    i : int
        Mode index, 0-based.

    Returns
    -------
    ndarray, shape (n_elem, 12)
        N and N m per unit reference displacement (m or rad).
    """
    from jointnet.fe import element_end_forces

    i = _check_index(modes, i)
    return element_end_forces(modes.system, modes.shapes[:, i], omega=float(modes.omega[i]))


def joint_forces(modes: Modes, i: int) -> np.ndarray:
    """Joint forces of mode ``i`` per unit reference amplitude (:func:`jointnet.fe.joint_forces`).

    .. math::

        f_{jk} = t_{jk}^T (K_{full} - \\omega_i^2 M_{full}) T \\phi_i

    Parameters
    ----------
    modes : Modes
    i : int
        Mode index, 0-based.

    Returns
    -------
    ndarray, shape (n_joints, 6)
        Joint-frame forces (N) and moments (N m) per unit reference displacement.
    """
    from jointnet.fe import joint_forces as fe_joint_forces

    i = _check_index(modes, i)
    return fe_joint_forces(modes.system, modes.shapes[:, i], omega=float(modes.omega[i]))


def mac(phi_a: np.ndarray, phi_b: np.ndarray, M: Any = None) -> np.ndarray:
    """Modal assurance criterion between two sets of shapes.

    .. math::

        \\mathrm{MAC}_{ij} = \\frac{|a_i^T M b_j|^2}{(a_i^T M a_i)(b_j^T M b_j)}

    Parameters
    ----------
    phi_a : array_like, shape (n,) or (n, p)
    phi_b : array_like, shape (n,) or (n, q)
    M : array_like or sparse, shape (n, n), optional
        Weighting (the mass matrix); identity if omitted.

    Returns
    -------
    ndarray, shape (p, q)
        Values in [0, 1]; 1 for parallel shapes.

    Examples
    --------
    >>> mac(np.array([1.0, 0.0]), np.array([1.0, 1.0])).round(6).tolist()
    [[0.5]]
    """
    a = np.asarray(phi_a, float)
    b = np.asarray(phi_b, float)
    a = a[:, None] if a.ndim == 1 else a
    b = b[:, None] if b.ndim == 1 else b
    Mb = b if M is None else np.asarray(M @ b)
    Ma = a if M is None else np.asarray(M @ a)
    cross = a.T @ Mb
    return cross**2 / np.outer(np.einsum("ip,ip->p", a, Ma), np.einsum("iq,iq->q", b, Mb))


def reference_moves(model: Model, mode: int, *, n: int | None = None, ref_tol: float = 1e-6):
    """Refuse a mode for decay prediction when its reference DOF does not move.

    The decay is stepped in the reference DOF's coordinate; in a mode where that DOF is
    round-off (:func:`reference_fraction` below ``ref_tol``) the modal mass in that
    coordinate is meaningless (1e27 kg and more) and so is every prediction.

    Parameters
    ----------
    model : Model
    mode : int
        1-based elastic mode (as ``jointnet run --mode``).
    n : int, optional
        Modes solved to look for ones where the reference moves; default
        ``max(model.analysis.modes, mode)``.
    ref_tol : float

    Returns
    -------
    Modes
        The modes solved (when the reference moves in ``mode``).

    Raises
    ------
    InputError
        No reference DOF, or it does not move in ``mode``; the message names the
        modes among the first ``n`` where it does move.
    """
    ref = model.analysis.reference
    src = str(model.source) if model.source else None
    if ref is None:
        raise InputError(
            "needs a reference DOF: the decay is stepped in its coordinate",
            file=src,
            item="analysis.reference",
        )
    n_want = max(int(model.analysis.modes), int(mode))
    n_want = n_want if n is None else max(int(n), int(mode))
    from jointnet.fe import assemble

    system = assemble(model)
    n_rigid = 0
    n_dof = system.K.shape[0]
    modes = None
    for _ in range(2):
        k = min(n_want + n_rigid, n_dof)
        modes = solve_modes(system, k, model=model, ref_tol=ref_tol)
        n_rigid = int(np.count_nonzero(~modes.elastic))
        if int(np.count_nonzero(modes.elastic)) >= min(mode, n_dof - n_rigid) or k == n_dof:
            break
    assert modes is not None
    elastic = np.flatnonzero(modes.elastic)
    if mode > elastic.size:
        raise InputError(
            f"mode {mode} asked, only {elastic.size} elastic modes solved", item="mode"
        )
    moving = [k + 1 for k, i in enumerate(elastic) if modes.normalisation[i] == "reference"]
    i = elastic[mode - 1]
    if modes.normalisation[i] != "reference":
        dof = ("ux", "uy", "uz", "rx", "ry", "rz")[ref.dof]
        node = int(model.node_ids[ref.node])
        where = (
            "it moves in mode" + ("s " if len(moving) > 1 else " ") + ", ".join(map(str, moving))
            if moving
            else f"it moves in none of the first {elastic.size} elastic modes"
        )
        raise InputError(
            f"the reference DOF (node {node} {dof}) does not move in mode {mode} "
            f"({modes.reference_fraction[i]:.1e} of the mode's largest motion): its decay "
            f"cannot be stepped in that coordinate; {where}",
            file=src,
            item="mode",
        )
    return modes


def mechanisms(model: Model, *, max_modes: int = 256) -> tuple[Mechanism, ...]:
    """Every zero-frequency mode of a model (rigid-body modes and mechanisms), named.

    Solves for more modes until an elastic one appears (``12, 24, ...`` up to
    ``max_modes``), so that no mechanism is missed behind the first few. Without the
    topology for free motion (:func:`can_move_freely`) it solves nothing.

    Returns
    -------
    tuple of Mechanism
        Each with its ``kind`` (``"rigid_body"`` or ``"mechanism"``), ``joint`` and
        ``rel_dof`` (the joint and its relative DOF that moves most).
    """
    from jointnet.fe import assemble

    system = assemble(model)
    if not can_move_freely(system, model):
        return ()
    n_dof = system.K.shape[0]
    k = 12
    while True:
        k = min(k, n_dof if n_dof <= DENSE_MAX else n_dof - 2)
        modes = solve_modes(system, k, model=model)
        if np.any(modes.elastic) or k >= min(max_modes, n_dof - 2):
            return modes.mechanisms
        k *= 2
