"""Contact and noncontact modes of every clearance joint (docs/theory.md §R2, items 1-3).

For the contact mode ``mode`` (all joints in contact) and each joint ``j`` released
alone (its clearance entries floating, stiffness ``k0``; the others in contact):

.. math::

    f_1 = \\frac{\\sqrt{\\lambda_c}}{2\\pi}, \\quad f_{0,j} = \\frac{\\sqrt{\\theta_j}}{2\\pi},
    \\quad m^* = \\frac{\\phi^T M \\phi}{\\phi(\\mathrm{ref})^2}, \\quad
    k^* = (2\\pi f)^2 m^*, \\quad
    \\varepsilon_{ref,j} = \\varepsilon_j \\frac{|\\phi_j(\\mathrm{ref})|}{|\\Delta_j(\\phi_j)|}

with ``theta_j, phi_j`` the mode of the released state that continues the contact mode
(largest MAC at or below the contact eigenvalue, :func:`jointnet.reduction.ritz.track`)
and ``Delta_j`` the relative displacement across joint ``j`` in its clearance
direction(s); when the reference does not move in ``phi_j``, ``eps_ref`` is read in
the released mode that carries the contact mode's reference motion instead
(:func:`joint_modes` Notes). The released states are
solved by Rayleigh-Ritz on ``[Phi, Psi_j]`` (:mod:`jointnet.reduction.basis`), or by
full re-solves with ``exact=True`` for verification.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from jointnet._threads import limits_blas
from jointnet.errors import InputError
from jointnet.fe import assemble, joint_forces, with_contact
from jointnet.fe.joints import frame6, rigid_link
from jointnet.model import Model, Reference, read_only
from jointnet.reduction.basis import ReducedBasis, eig_lowest, reduced_basis, zero_modes
from jointnet.reduction.ritz import (
    Tracked,
    cluster_labels,
    group_of,
    projected,
    small_eig,
    track,
)

__all__ = [
    "MECHANISM_RTOL",
    "REF_TOL",
    "OPEN_TOL",
    "JointModes",
    "joint_modes",
    "default_n_base",
    "contact_group",
]

#: A released state's mode is zero-frequency (a mechanism) when its eigenvalue is below
#: this fraction of the contact eigenvalue, i.e. f0 < 1e-3 f1. Below that ratio Eq. (2)
#: and its f0 = 0 limit Eq. (3) differ by < 1e-6, so such a mode is reported as f0 = 0.
MECHANISM_RTOL = 1e-6
#: Side modes (Eq. 28) are sought up to this multiple of the contact frequency: the
#: sides that impact while the followed mode vibrates are those tuned near it.
SIDE_BAND = 1.5
#: The reference DOF counts as still for a shape when its value is below this fraction
#: of its value in the contact mode at the same modal mass (shape then mass-normalised);
#: and still in the contact mode when below this fraction of the mode's largest nodal
#: translation (or rotation, for a rotation reference): an axial DOF in a bending mode
#: comes out at ~1e-17 of it, rounding.
REF_TOL = 1e-6
#: A joint does not open in a shape (``eps_ref = inf``) when the relative displacement
#: across it is below this fraction of its sides' own motion there. The opening is a
#: difference of the two sides' motions; where symmetry cancels it (configuration 2
#: with the pin at mid-span) it comes out at 4e-13 to 9e-13 of them, rounding; the
#: smallest genuine opening measured (100-bay mast pins) is ~1e-5 of it.
OPEN_TOL = 1e-9


@dataclass(frozen=True)
class JointModes:
    """Contact mode and per-joint noncontact modes, per unit reference amplitude.

    Arrays indexed ``[p]`` run over the joints that have clearance entries, in model
    order (``joints[p]`` is the index into ``model.joints``). Rigid or hinge joints
    without a clearance DOF never switch: they are listed in ``not_switching``.

    Attributes
    ----------
    mode : int
        1-based number of the contact mode among the elastic contact modes.
    joints : ndarray of int, shape (J,)
    names : tuple of str, length J
    not_switching : ndarray of int
        Joints without clearance entries.
    entries : tuple of ndarray of int, length J
        Clearance entries (columns of ``system.clearance.B``) of each joint.
    f_contact : float
        Hz.
    m_star_contact, k_star_contact : float
        Modal mass (kg, or kg m^2 for a rotation reference) and stiffness (N/m or
        N m/rad) in the reference coordinate.
    shape_contact : ndarray, shape (n,)
        Contact mode in reduced DOFs, reference DOF = 1 (or unit modal mass, see
        ``normalisation_contact``).
    normalisation_contact : str
        ``"reference"`` or ``"mass"``.
    f_noncontact : ndarray, shape (J,)
        Hz; 0 when the tracked mode is a mechanism (``floating``).
    m_star, k_star : ndarray, shape (J,)
        Modal mass and stiffness of each noncontact mode in the reference coordinate.
    mac : ndarray, shape (J,)
        MAC of each noncontact shape against the contact shape.
    mechanism : ndarray of bool, shape (J,)
        Releasing the joint adds a zero-frequency mode.
    floating : ndarray of bool, shape (J,)
        The tracked mode is that zero-frequency mode (the paper's f0 = 0).
    normalisation : tuple of str, length J
    delta : ndarray, shape (J, 6)
        Relative displacement across the joint in its frame (m or rad) per unit
        reference amplitude in its own noncontact shape; NaN on non-clearance DOFs.
    eps : ndarray, shape (J, 6)
        Half clearances, NaN on non-clearance DOFs.
    eps_ref : ndarray, shape (J,)
        Reference amplitude at which the joint reaches contact, m (or rad), read in
        the released mode that carries the contact mode's reference motion
        (:func:`joint_modes` Notes): ``inf`` when the joint does not open in it, NaN
        only without a reference DOF that moves in the contact mode.
    f_switch : ndarray, shape (J,)
        Frequency (Hz) of that released mode (``f_noncontact`` when it is the
        followed one; 0 for a mechanism).
    joint_force : ndarray, shape (J, 6)
        Force (N) and moment (N m) across the joint in its frame in the contact mode
        per unit reference amplitude, inertia included (:func:`jointnet.fe.joint_forces`).
    M0, P : ndarray, shape (J,)
        The paper's joint moment (N m) and shear force (N) per unit reference
        amplitude (Eqs. 16-25): see :func:`joint_modes` Notes.
    m_side, f_side : ndarray, shape (J, 2)
        Mass (kg) and noncontact frequency (Hz) of the side of node a and of node b
        (Notes); ``inf`` and NaN for a side that cannot move (a support).
    m_a, m_b, f_a, f_b : ndarray, shape (J,)
        The same ordered for Eq. (28): ``m_a <= m_b``.
    contact_coef : ndarray, shape (m,) or None
        The contact mode as a combination of the basis' contact modes ``Phi``
        (reduced solver; one 1 unless it lies in a cluster of repeated modes).
    coords : tuple of ndarray, length J
        Noncontact shapes in the coordinates of ``[Phi, Psi_S]`` (reduced solver), or
        None (exact).
    shapes : ndarray, shape (n, J) or None
        Noncontact shapes in reduced DOFs (exact solver only; see :meth:`shape`).
    basis : ReducedBasis or None
    system : FESystem
    reference : Reference or None
    exact : bool
    """

    mode: int
    joints: np.ndarray
    names: tuple[str, ...]
    not_switching: np.ndarray
    entries: tuple[np.ndarray, ...]
    f_contact: float
    m_star_contact: float
    k_star_contact: float
    shape_contact: np.ndarray
    normalisation_contact: str
    f_noncontact: np.ndarray
    m_star: np.ndarray
    k_star: np.ndarray
    mac: np.ndarray
    mechanism: np.ndarray
    floating: np.ndarray
    normalisation: tuple[str, ...]
    delta: np.ndarray
    eps: np.ndarray
    eps_ref: np.ndarray
    f_switch: np.ndarray
    joint_force: np.ndarray
    M0: np.ndarray
    P: np.ndarray
    m_side: np.ndarray
    f_side: np.ndarray
    m_a: np.ndarray
    m_b: np.ndarray
    f_a: np.ndarray
    f_b: np.ndarray
    contact_coef: np.ndarray | None
    coords: tuple[np.ndarray, ...] | None
    shapes: np.ndarray | None
    basis: ReducedBasis | None
    system: Any
    reference: Reference | None
    exact: bool

    def index(self, joint: int | str) -> int:
        """Position ``p`` of a joint given by name or model index."""
        key = self.names.index(joint) if isinstance(joint, str) else None
        if key is None:
            hits = np.flatnonzero(self.joints == int(joint))
            if not hits.size:
                raise InputError(f"joint {joint} has no clearance entry", item="joint")
            key = int(hits[0])
        return key

    def shape(self, p: int) -> np.ndarray:
        """Noncontact shape of joint position ``p`` in reduced DOFs, shape (n,)."""
        if self.shapes is not None:
            return self.shapes[:, p]
        S = self.entries[p]
        y = self.coords[p]
        m = self.basis.m
        return self.basis.Phi @ y[:m] + self.basis.Psi[:, self.basis.columns(S)] @ y[m:]

    def nodal_shape(self, p: int) -> np.ndarray:
        """Noncontact shape on all nodes, shape (n_nodes, 6): m and rad per unit reference."""
        return self.system.expand(self.shape(p))


def default_n_base(model: Model, mode: int) -> int:
    """Contact modes kept in the basis: ``max(2 r, r + 10)``, ``r`` = modes wanted.

    ``r = max(mode, analysis.modes)`` plus 6 when nothing is supported (rigid-body
    modes come first).

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> default_n_base(load_fe_model(Config1(gravity=0.0), elements=4), 1)  # analysis.modes = 4
    14
    """
    r = max(int(mode), int(model.analysis.modes))
    if not any(np.any(s.fixed) and np.size(s.nodes) for s in model.supports):
        r += 6
    return max(2 * r, r + 10)


def _reference_row(system, ref: Reference | None) -> np.ndarray:
    if ref is None:
        return np.zeros(system.n)
    row = 6 * int(ref.node) + int(ref.dof)
    if not 0 <= row < system.T.shape[0]:
        raise InputError(f"node index {ref.node} out of range", item="analysis.reference")
    return np.asarray(system.T[[row], :].toarray()).ravel()


def joint_rows(system, j: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Motion of both sides of joint ``j`` in its frame, as rows on the reduced DOFs.

    .. math::

        g_a = R_6 L(x_b - x_a) T_a, \\qquad g_b = R_6 T_b, \\qquad s_j = (g_b - g_a) q

    so ``g_a q`` is the motion of side a's rigid extension at node b and ``g_b q`` that
    of node b, both in the joint frame.

    Parameters
    ----------
    system : FESystem
    j : int

    Returns
    -------
    G_a, G_b : scipy.sparse.csr_matrix, shape (6, n)

    Examples
    --------
    >>> from jointnet.fe import assemble
    >>> from jointnet.paper import Config2, load_fe_model
    >>> s = assemble(load_fe_model(Config2(), elements=4))
    >>> Ga, Gb = joint_rows(s, 0)
    >>> q = np.arange(s.n, dtype=float)
    >>> bool(np.isclose((Gb[1] - Ga[1]) @ q, q[s.clearance.q_index[0]]))
    True
    """
    n = system.T.shape[1]
    cols, Ga, Gb = joint_rows_compact(system, j)
    c = cols.size
    indptr = np.arange(0, 6 * c + 1, max(c, 1)) if c else np.zeros(7, dtype=int)
    ind = np.tile(cols, 6)
    return (
        sp.csr_matrix((Ga.ravel(), ind, indptr), shape=(6, n)),
        sp.csr_matrix((Gb.ravel(), ind, indptr), shape=(6, n)),
    )


def joint_rows_compact(system, j: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`joint_rows` on the columns that either row set touches, as dense blocks.

    Returns
    -------
    cols : ndarray of int, shape (c,)
        Reduced DOFs, ascending.
    G_a, G_b : ndarray, shape (6, c)
        ``G_a[:, cols]`` and ``G_b[:, cols]`` of :func:`joint_rows` (the rest is zero).

    Notes
    -----
    Reads the twelve rows of the CSR ``T`` directly: no sparse product, so a joint costs
    a few microseconds whatever the model's size.
    """
    joint = system.model.joints[j]
    a, b = int(joint.node_a), int(joint.node_b)
    x = np.asarray(system.model.nodes, float)
    R6 = frame6(np.asarray(joint.axes, float)[None])[0]
    L = rigid_link((x[b] - x[a])[None])[0]
    T = system.T
    ptr = T.indptr
    spans = [(int(ptr[6 * nd]), int(ptr[6 * nd + 6])) for nd in (a, b)]
    cols = np.unique(np.concatenate([T.indices[lo:hi] for lo, hi in spans]))
    blocks = []
    for nd, (lo, hi) in zip((a, b), spans, strict=True):
        D = np.zeros((6, cols.size))
        rows = np.repeat(np.arange(6), np.diff(ptr[6 * nd : 6 * nd + 7]))
        np.add.at(D, (rows, np.searchsorted(cols, T.indices[lo:hi])), T.data[lo:hi])
        blocks.append(D)
    return cols, (R6 @ L) @ blocks[0], R6 @ blocks[1]


def _sparse_row(vals: np.ndarray, cols: np.ndarray, n: int) -> sp.csr_matrix:
    """A (1, n) CSR row with ``vals`` at ``cols``, exact zeros dropped."""
    keep = vals != 0
    return sp.csr_matrix(
        (vals[keep], cols[keep], np.array([0, int(np.count_nonzero(keep))])), shape=(1, n)
    )


def _eps_ref(eps: np.ndarray, rel: np.ndarray, delta: np.ndarray, ref_value: float) -> float:
    """Reference amplitude at which the first clearance entry (or the radial gap) closes."""
    ref_value = abs(ref_value)
    trans = rel < 3
    groups = []
    if np.count_nonzero(trans) >= 2 and np.allclose(eps[trans], eps[trans][0], rtol=1e-9):
        # A pin in a hole: the gap closes on the radial norm of the translations.
        groups.append((float(eps[trans][0]), float(np.linalg.norm(delta[trans]))))
        rest = ~trans
    else:
        rest = np.ones(rel.size, bool)
    groups += [(float(e), abs(float(d))) for e, d in zip(eps[rest], delta[rest], strict=True)]
    out = np.inf
    for e, d in groups:
        if d > 0:
            out = min(out, e * ref_value / d)
    return out


def _switch_modes(theta, part, lam_c: float, mech_rtol: float, lam_mid: float) -> np.ndarray:
    """The released cluster that carries most of the contact mode's reference motion.

    ``part[i]`` is mode ``i``'s share of the contact mode's reference displacement,
    ``(x_i^T M phi_c) x_i(ref)`` (the shares add up to ``phi_c(ref)``). Clusters of
    repeated eigenvalues (:func:`jointnet.reduction.ritz.cluster_labels`) add their
    members' shares; only modes up to ``lam_mid`` (where the Ritz vectors are accurate)
    compete, zero-frequency ones included.

    Returns
    -------
    ndarray of int
        The cluster's mode indices.
    """
    theta = np.asarray(theta, float)
    label = cluster_labels(theta, lam_c, mech_rtol)
    share = np.abs(np.bincount(label, weights=np.where(theta <= lam_mid, part, 0.0)))
    return np.flatnonzero(label == int(np.argmax(share)))


def _switch_point(eps, rel, d, r, sides, has_ref, model, j, r_scale) -> float:
    """``eps_ref`` from a released shape's opening ``d`` and reference value ``r``.

    ``inf`` when the joint does not open in it (``|d|`` at most :data:`OPEN_TOL` of its
    sides' motion ``sides``); NaN without a reference DOF that moves in the contact mode.

    Raises
    ------
    InputError
        The reference moves in the contact mode but in no released mode computed.
    """
    if not has_ref:
        return np.nan
    d = np.asarray(d, float)
    scale = max(float(np.linalg.norm(sides[0])), float(np.linalg.norm(sides[1])))
    if not np.linalg.norm(d) > OPEN_TOL * scale:
        return np.inf
    if not abs(r) > REF_TOL * abs(r_scale):
        joint = model.joints[j].name
        raise InputError(
            "the reference DOF moves in the contact mode but in none of the released "
            "modes computed with this joint floating, so the joint's switch point in "
            "the reference coordinate is undefined; raise [analysis] modes",
            file=str(model.source) if model.source else None,
            item=f"joints.{joint}",
        )
    return _eps_ref(eps, rel, d, r)


def _member_axis(model: Model, node: int) -> np.ndarray | None:
    """Unit axis of the first element at ``node`` (global), None if there is none."""
    conn = np.asarray(model.elements, int)
    hit = np.flatnonzero((conn == node).any(axis=1))
    if not hit.size:
        return None
    e = conn[hit[0]]
    d = model.nodes[e[1]] - model.nodes[e[0]]
    return d / np.linalg.norm(d)


def _m0_p(model: Model, j: int, rel: np.ndarray, force: np.ndarray) -> tuple[float, float]:
    """The paper's M0 and P of joint ``j`` from its joint-frame force (Notes of joint_modes)."""
    joint = model.joints[j]
    axes = np.asarray(joint.axes, float)
    rot = rel[rel >= 3]
    if rot.size:
        k = int(rot[0]) - 3
        m0 = abs(float(force[3 + k]))
        t = _member_axis(model, joint.node_b)
        t = _member_axis(model, joint.node_a) if t is None else t
        if t is None:
            return m0, float(np.linalg.norm(np.delete(force[:3], k)))
        s = np.cross(np.eye(3)[k], axes @ t)
        ns = np.linalg.norm(s)
        p = abs(float(force[:3] @ s / ns)) if ns > 1e-12 else float(np.linalg.norm(force[:3]))
        return m0, p
    return abs(float(force[5])), float(np.linalg.norm(force[rel[rel < 3]]))


def _side_choice(theta, X, part_row, mech_rtol, lam_c, lam_band) -> tuple[float, float]:
    """Mass and frequency of the side mode that dominates the node's low-band compliance.

    Mode i contributes ``(g x_i)^2 / theta_i`` to the static flexibility of the node
    along ``g`` (``x_i`` mass-normalised). Among the modes up to ``lam_band`` (the top
    of the contact modes kept), the side's own mode is the one with the largest
    contribution, a zero-frequency mode that moves the node first. The band (up to
    :data:`SIDE_BAND` times the contact frequency, and within the lower half of the
    contact modes kept in the basis) keeps out
    the stiff local modes of the members at the joint, which carry most of a rotation's
    flexibility (and the most participation per unit mass) but are not what impacts.
    """
    p = (part_row @ X) ** 2
    zero = theta <= mech_rtol * lam_c
    inband = theta <= lam_band
    p = np.where(inband, p, 0.0)
    if not p.size or p.max() <= 0:
        return np.inf, np.nan
    moving = p > 1e-12 * p.max()
    if np.any(zero & moving):
        i = int(np.flatnonzero(zero & moving)[np.argmax(p[zero & moving])])
        return 1.0 / float(p[i]), 0.0
    score = np.where(zero, 0.0, p / np.where(zero, 1.0, theta))
    i = int(np.argmax(score))
    return 1.0 / float(p[i]), float(np.sqrt(theta[i]) / (2 * np.pi))


def _null_space(h: np.ndarray) -> np.ndarray | None:
    """Orthonormal basis of the coordinates with ``h @ y = 0`` (None: no constraint)."""
    nh = np.linalg.norm(h)
    if nh == 0:
        return None
    _, _, vt = np.linalg.svd((h / nh)[None, :])
    return vt[1:].T


#: Bytes of the (n, 2 (1 + side_krylov)) blocks of side vectors solved at once.
_SIDE_CHUNK_BYTES = 64e6


def _side_vectors(basis, rows, side_krylov=1):
    """Each joint's side Ritz vectors and their products, solved many joints at a time.

    For joint ``i`` with rows ``(g_a, g_b)``: ``Z_i = [A^{-1} G, (A^{-1} M)^l A^{-1} G]``,
    ``G = [g_a^T, g_b^T]``, ``l = 1 .. side_krylov`` (the side's own mode is dynamic),
    columns scaled to unit norm, with ``K0 Z_i`` and ``M Z_i``. The joints are taken in
    chunks of :data:`_SIDE_CHUNK_BYTES`, so each back-substitution and sparse product
    serves many right-hand sides.

    Yields
    ------
    (Z, KZ, MZ) per joint, in the order of ``rows``: ndarray, shape (n, 2 (1 + side_krylov))
    """
    system = basis.system
    n, M = system.n, system.M
    w = 2 * (1 + side_krylov)
    per_joint = max(1, int(_SIDE_CHUNK_BYTES // (8 * n * w * 3)))
    for start in range(0, len(rows), per_joint):
        chunk = rows[start : start + per_joint]
        G = np.zeros((n, 2 * len(chunk)))
        for i, (ga, gb) in enumerate(chunk):
            G[ga.indices, 2 * i] = ga.data
            G[gb.indices, 2 * i + 1] = gb.data
        blocks = [basis.solve_interior(G)]
        for _ in range(side_krylov):
            blocks.append(basis.solve_interior(np.asarray(M @ blocks[-1])))
        # joint i's columns, block by block: [b0_a, b0_b, b1_a, b1_b, ...]
        order = np.array([[2 * i + c + 2 * len(chunk) * lvl for lvl in range(1 + side_krylov)
                           for c in (0, 1)] for i in range(len(chunk))]).ravel()  # fmt: skip
        Z = np.hstack(blocks)[:, order]
        Z /= np.maximum(np.linalg.norm(Z, axis=0), 1e-300)
        KZ, MZ = np.asarray(basis.K0 @ Z), np.asarray(M @ Z)
        for i in range(len(chunk)):
            sl = slice(w * i, w * (i + 1))
            yield Z[:, sl], KZ[:, sl], MZ[:, sl]


def _sides_reduced(basis, S, ga, gb, lam_c, mech_rtol, lam_band, side_krylov=1, vectors=None):
    """Side masses and frequencies from the released Ritz problem (Notes of joint_modes).

    ``vectors``: this joint's ``(Z, KZ, MZ)`` from :func:`_side_vectors` (made here if
    omitted).
    """
    if vectors is None:
        vectors = next(_side_vectors(basis, [(ga, gb)], side_krylov))
    Z, KZ, MZ = vectors
    Kz, Mz = projected(basis, S, extra=Z, extra_products=(KZ, MZ))
    cols = basis.columns(S)

    def row(g):
        # g is a sparse row with a few entries: read only those rows of the basis.
        nz, val = g.indices, g.data
        return np.concatenate([val @ basis.Phi[nz], val @ basis.Psi[nz][:, cols], val @ Z[nz]])

    V_rows_a, V_rows_b = row(ga), row(gb)
    out = []
    for own, other in ((V_rows_a, V_rows_b), (V_rows_b, V_rows_a)):
        if not np.any(own):
            out.append((np.inf, np.nan))
            continue
        N = _null_space(other)
        if N is None:
            theta, X = small_eig(Kz, Mz)
            out.append(_side_choice(theta, X, own, mech_rtol, lam_c, lam_band))
        else:
            theta, X = small_eig(N.T @ Kz @ N, N.T @ Mz @ N)
            out.append(_side_choice(theta, N @ X, own, mech_rtol, lam_c, lam_band))
    return out


def _eliminate(g: np.ndarray) -> sp.csr_matrix:
    """Map ``C`` (n, n - 1) onto the DOFs with ``g @ q = 0``: one DOF eliminated exactly."""
    n = g.size
    k = int(np.argmax(np.abs(g)))
    keep = np.delete(np.arange(n), k)
    C = sp.lil_matrix((n, n - 1))
    C[keep, np.arange(n - 1)] = 1.0
    nz = np.flatnonzero(g)
    nz = nz[nz != k]
    cols = np.searchsorted(keep, nz)
    C[k, cols] = -g[nz] / g[k]
    return C.tocsr()


def _sides_exact(system, K_rel, ga, gb, n_modes, sigma, lam_c, mech_rtol, lam_band):
    """Side masses and frequencies by full solves with the other node's motion eliminated."""
    M = system.M
    out = []
    for own, other in ((ga, gb), (gb, ga)):
        if not np.any(own):
            out.append((np.inf, np.nan))
            continue
        if np.any(other):
            C = _eliminate(other)
            theta, X, _ = eig_lowest(
                (C.T @ K_rel @ C).tocsr(), (C.T @ M @ C).tocsr(), n_modes, sigma
            )
            X = C @ X
        else:
            theta, X, _ = eig_lowest(K_rel, M, n_modes, sigma)
        out.append(_side_choice(theta, X, own, mech_rtol, lam_c, lam_band))
    return out


def _ordered(m_side, f_side):
    swap = m_side[:, 0] > m_side[:, 1]
    m_a = np.where(swap, m_side[:, 1], m_side[:, 0])
    m_b = np.where(swap, m_side[:, 0], m_side[:, 1])
    f_a = np.where(swap, f_side[:, 1], f_side[:, 0])
    f_b = np.where(swap, f_side[:, 0], f_side[:, 1])
    return m_a, m_b, f_a, f_b


def contact_vector(lam, zero, tX, mode: int) -> tuple[float, np.ndarray]:
    """The contact mode ``mode`` as a combination of eigenvectors, clusters resolved.

    Inside a cluster of repeated eigenvalues (a symmetric structure's pairs) the
    eigensolver's basis is arbitrary; as :mod:`jointnet.modes` does, the cluster is
    rotated so that its first vector alone moves the reference DOF, and the others
    follow orthogonally. Both the reduced and the exact solvers then follow the same
    contact shape.

    Parameters
    ----------
    lam : ndarray, shape (m,)
        Ascending eigenvalues, rad^2/s^2.
    zero : ndarray of bool, shape (m,)
    tX : ndarray, shape (m,)
        Reference DOF of each (mass-normalised) eigenvector.
    mode : int
        1-based among the elastic ones.

    Returns
    -------
    lam_c : float
    coef : ndarray, shape (m,)
        Unit-norm coefficients: the contact mode is ``X @ coef``.

    Examples
    --------
    >>> lam = np.array([4.0, 4.0, 9.0])
    >>> _, coef = contact_vector(lam, np.zeros(3, bool), np.array([3.0, 4.0, 1.0]), 1)
    >>> np.abs(coef).round(2).tolist()
    [0.6, 0.8, 0.0]
    """
    from jointnet.reduction.ritz import CLUSTER_RTOL

    elastic = np.flatnonzero(~zero)
    idx = int(elastic[mode - 1])
    near = np.abs(lam - lam[idx]) <= CLUSTER_RTOL * abs(lam[idx])
    cl = np.flatnonzero(near & ~zero)
    coef = np.zeros(lam.size)
    r = tX[cl]
    if cl.size == 1 or not np.any(r):
        coef[idx] = 1.0
        return float(lam[idx]), coef
    Q, _ = np.linalg.qr(np.column_stack([r, np.eye(cl.size)])[:, : cl.size])
    coef[cl] = Q[:, int(np.searchsorted(cl, idx))]
    return float(np.mean(lam[cl])), coef


def contact_group(lam, zero, mode: int) -> np.ndarray:
    """Elastic contact modes in the (near-)degenerate group of mode ``mode``.

    The chain of neighbours within :data:`jointnet.reduction.ritz.PAIR_RTOL` of the
    ``mode``-th elastic eigenvalue (:func:`jointnet.reduction.ritz.group_of`).

    Examples
    --------
    >>> contact_group(np.array([0.0, 1.0, 1.01, 2.0]), np.array([1, 0, 0, 0], bool), 1).tolist()
    [1, 2]
    """
    lam = np.asarray(lam, float)
    elastic = np.flatnonzero(~np.asarray(zero, bool))
    idx = int(elastic[mode - 1])
    g = group_of(lam, idx)
    return g[~np.asarray(zero, bool)[g]]


def _exact_contact_modes(system, m: int, sigma: float | None):
    """Lowest ``m`` modes of the penalty-contact system and the shift for re-solves.

    The shift of the re-solves is ``-1e-4`` times the lowest elastic eigenvalue, so
    that released mechanisms and rigid-body modes factorise; the contact solve itself
    starts at 0 for a supported structure (else at ``-1e-6`` of an element's squared
    frequency) and is repeated about the final shift when it finds zero modes.
    """
    K, M = system.K, system.M
    kd, md = K.diagonal(), M.diagonal()
    ok = (kd > 0) & (md > 0)
    scale = float(np.median(kd[ok] / md[ok])) if ok.any() else 1.0
    model = system.model
    supported = any(np.any(sp_.fixed) and np.size(sp_.nodes) for sp_ in model.supports)
    s0 = (0.0 if supported else -1e-6 * scale) if sigma is None else float(sigma)
    m = min(m, K.shape[0] - (0 if K.shape[0] <= 600 else 2))
    try:
        lam, X, _ = eig_lowest(K, M, m, s0)
    except (RuntimeError, np.linalg.LinAlgError):
        s0 = -1e-6 * scale
        lam, X, _ = eig_lowest(K, M, m, s0)
    zero = zero_modes(K, lam, X)
    if not np.any(~zero):
        raise InputError(f"the contact structure has no elastic mode among its {m} lowest")
    shift = -1e-4 * float(lam[~zero].min())
    if zero.any() and s0 == 0.0:
        lam, X, _ = eig_lowest(K, M, m, shift)
        zero = zero_modes(K, lam, X)
    return lam, X, zero, shift


@limits_blas
def joint_modes(
    model: Model | Any,
    mode: int = 1,
    *,
    exact: bool = False,
    n_base: int | None = None,
    sides: bool = True,
    mech_rtol: float = MECHANISM_RTOL,
    sigma: float | None = None,
    n_blocks: int | str = "auto",
    joints=None,
    side_krylov: int = 1,
    basis: ReducedBasis | None = None,
    progress=None,
) -> JointModes:
    """Contact mode and the noncontact mode of every clearance joint (module notes).

    .. math::

        K_V y = \\theta M_V y \\;\\text{on}\\; V = [\\Phi, \\Psi_j], \\qquad
        \\varepsilon_{ref,j} = \\varepsilon_j |\\phi_j(\\mathrm{ref})| / |\\Delta_j(\\phi_j)|

    Parameters
    ----------
    model : Model or FESystem
        Assembled here with :func:`jointnet.fe.assemble` if a Model.
    mode : int
        1-based number of the contact mode among the elastic ones (rigid-body modes of
        a free structure are skipped).
    exact : bool
        Full re-solves per joint (a new factorisation and eigensolve each) instead of
        the reduced solve: for verification.
    n_base : int, optional
        Contact modes in the Ritz basis (and modes per exact solve); default
        :func:`default_n_base`.
    sides : bool
        Compute the two sides' masses and frequencies (Eq. 28).
    mech_rtol : float
        Zero-frequency threshold on ``theta / lambda_contact`` (:data:`MECHANISM_RTOL`).
    sigma : float, optional
        Shift of the factorisation, rad^2/s^2 (default automatic,
        :mod:`jointnet.reduction.basis`).
    n_blocks : int or "auto"
        Ritz vectors per clearance entry: the static one plus ``n_blocks - 1`` Krylov
        steps; ``"auto"`` chooses 1 to 3 from the static vectors' Rayleigh quotients
        against the contact eigenvalue (:func:`jointnet.reduction.basis.krylov_blocks`).
    side_krylov : int
        Krylov steps on the sides' static responses (each costs two back-substitutions
        per joint; on a 3-bay mast 1 step gives m_side within 1e-6 of full solves).
    joints : array_like of int, optional
        Only these joints (indices into ``model.joints``; those without clearance are
        ignored); default all.
    basis : ReducedBasis, optional
        A basis already built for this system
        (:func:`jointnet.reduction.basis.reduced_basis`); ``n_base``, ``sigma`` and
        ``n_blocks`` are then its own.

    progress : callable, optional
        ``progress(done, total)`` over the joints' reduced sides (a bar on large models).
    Returns
    -------
    JointModes

    Raises
    ------
    InputError
        ``mode`` out of range, no elastic contact mode, or a reference that moves in
        the contact mode but in none of a joint's released modes computed.

    Notes
    -----
    *Tracking.* The contact mode is ``e_mode`` in the Ritz coordinates; in each released
    state the mode (or cluster of repeated modes) with the largest MAC, computed with the
    projected mass, continues it, so the same mode is followed when frequencies cross;
    never above the contact eigenvalue (interlacing, :func:`jointnet.reduction.ritz.track`:
    a turned near-degenerate pair keeps the shape with its frequency capped, a mode
    above the contact pair is never followed).

    *Mechanisms.* A release whose state has more zero-frequency modes
    (``theta <= mech_rtol * lambda_contact``) than the contact state sets ``mechanism``;
    if the followed mode is that zero mode, ``floating`` is set and ``f_noncontact = 0``
    (the paper's configuration 1 floats as a rigid rotation). Not an error.

    *eps_ref* ``= eps |psi(ref)| / |Delta(psi)|``, read in the followed shape
    ``psi = phi_j`` when the reference moves in it; when it does not (the followed mode
    lives on the other side of the joint: configuration 2 with the reference on the
    shorter half), in the released mode that carries the largest part of the contact
    mode's reference displacement, ``|(x_i^T M phi_c) x_i(ref)|`` (docs/joint-modes.md
    section 4). ``inf`` when the joint does not open in ``psi`` (:data:`OPEN_TOL`). With
    two translational clearance entries of the same ``eps`` (a pin in a hole) the radial
    norm of the relative displacement is used; otherwise the most restrictive entry
    (smallest ``eps_c |psi(ref)| / |Delta_c|``).

    *M0 and P* (Eqs. 16-25) come from the contact mode's joint force per unit reference
    amplitude, inertia included. For a joint with a rotational clearance about ``e_k``,
    ``M0`` is the moment about ``e_k`` and ``P`` the force across the joint along
    ``e_k x t`` (``t`` the axis of the member at node b): the bending moment and shear
    at the root of the paper's joint. For translational clearance only, ``M0`` is the
    moment about the pin axis ``e3`` (0 for a free pin, as in the paper's
    configuration 2) and ``P`` the norm of the force along the clearance directions.

    *Sides* (Eq. 28). With ``d`` the unit direction of ``Delta_j`` over the joint's
    entries, side a is the released structure with node b's motion along ``d`` held
    (``g_b q = 0``, :func:`joint_rows`); its mode with the largest participation of
    node a along ``d`` gives ``m_a = phi^T M phi / (g_a phi)^2`` and ``f_a``. Side b
    likewise. For the paper's configuration 2 these are the two cantilevers. The
    reduced solver adds to the Ritz basis the static responses to unit forces ``g_a``,
    ``g_b`` and ``side_krylov`` Krylov steps on them (two back-substitutions each). A
    side whose node cannot move along ``d`` (a support) has ``m = inf`` and ``f = NaN``.

    Cost (reduced): one factorisation and eigensolve, ``n_blocks`` solves with ``k``
    right-hand sides, then per joint O(n s^2 + (m + s)^3) and no back-substitution; with ``sides``
    ``2 (1 + side_krylov)`` back-substitutions and O(nnz(K)) products more (``s`` = the
    joint's Ritz vectors, ``n_blocks`` per clearance entry).

    Examples
    --------
    >>> from jointnet.paper import Config1, load_fe_model
    >>> jm = joint_modes(load_fe_model(Config1(gravity=0.0), elements=10))
    >>> bool(jm.floating[0]), round(float(jm.eps_ref[0] / (0.02 * 0.5)), 6)
    (True, 1.0)
    """
    if isinstance(model, Model):
        system = assemble(model)
    else:
        system = model
        model = system.model
    if not isinstance(mode, int | np.integer) or isinstance(mode, bool) or mode < 1:
        raise InputError(f"must be a positive integer, got {mode!r}", item="mode")
    cs = system.clearance
    m_req = default_n_base(model, mode) if n_base is None else int(n_base)
    ref = model.analysis.reference
    t = _reference_row(system, ref)
    if exact:
        # Contact mode by a full solve of the penalty-contact system, as a user's own
        # re-solve would do; no reduced basis at all.
        basis = None
        lam_all, Xc, zero_all, sig_e = _exact_contact_modes(system, m_req, sigma)
        n_modes = lam_all.size
    else:
        if basis is None:
            basis = reduced_basis(system, m_req, sigma=sigma, n_blocks=n_blocks, ref_mode=mode)
        elif basis.system is not system:
            raise InputError("the basis was built for another system", item="basis")
        lam_all, zero_all, n_modes = basis.lam, basis.zero, basis.m
    elastic = np.flatnonzero(~zero_all)
    if mode > elastic.size:
        raise InputError(
            f"mode {mode} asked, only {elastic.size} elastic modes in the basis", item="mode"
        )
    n_zero = int(np.count_nonzero(zero_all))

    jset = np.unique(cs.joint) if cs.k else np.zeros(0, int)
    not_sw = np.setdiff1d(np.arange(len(model.joints)), jset)
    if joints is not None:
        jset = np.intersect1d(jset, np.asarray(joints, int))
    entries = tuple(np.flatnonzero(cs.joint == j) for j in jset)

    # Contact mode: the reduced one is exact up to the eigensolver (rigid contact exactly
    # fixed); the exact path re-solves the penalty-contact system, as a user's solve would.
    if exact:
        lam_c, coef_x = contact_vector(lam_all, zero_all, t @ Xc, mode)
        q_c = Xc @ coef_x
    else:
        lam_c, coef = contact_vector(basis.lam, basis.zero, t @ basis.Phi, mode)
        q_c = basis.Phi @ coef
    r_c = float(t @ q_c)
    norm_c = "mass"
    if ref is not None and r_c != 0:
        # the reference DOF must move in the contact mode, not be round-off in it
        # (jointnet.modes.reference_fraction; a torsion mode of a translation reference)
        from jointnet.modes import _span, reference_fraction

        u_c = np.asarray(system.T @ q_c).reshape(-1, 6)
        if reference_fraction(u_c, ref.dof, _span(model), r_c) > REF_TOL:
            norm_c = "reference"
    scale_c = r_c if norm_c == "reference" else 1.0
    q_c /= scale_c
    omega_c = np.sqrt(max(lam_c, 0.0))
    m_star_c = float(q_c @ (system.M @ q_c))
    r_c_unit = r_c  # reference value at unit modal mass

    J = jset.size
    f0 = np.zeros(J)
    mstar = np.zeros(J)
    kstar = np.zeros(J)
    macs = np.zeros(J)
    mech = np.zeros(J, bool)
    floating = np.zeros(J, bool)
    norms: list[str] = []
    delta = np.full((J, 6), np.nan)
    epsm = np.full((J, 6), np.nan)
    eps_ref = np.zeros(J)
    f_sw = np.full(J, np.nan)
    m_side = np.full((J, 2), np.inf)
    f_side = np.full((J, 2), np.nan)
    coords: list[np.ndarray] = []
    shapes = np.zeros((system.n, J)) if exact else None

    # Side modes are looked for up to SIDE_BAND times the contact frequency and in the
    # lower half of the contact band, where the Ritz vectors are accurate (near the top
    # of the band they are not: 1e-2 on a mast).
    lam_band = min(SIDE_BAND**2 * lam_c, float(lam_all[n_zero + (n_modes - n_zero) // 2]))
    # Ritz vectors are accurate in the lower half of the contact band.
    lam_mid = float(lam_all[n_zero + (n_modes - n_zero) // 2])
    Mq_c = np.asarray(system.M @ q_c)
    if not exact:
        tPhi, tPsi = t @ basis.Phi, t @ basis.Psi
    nq_c = np.sqrt(m_star_c)
    # The followed contact mode's (near-)degenerate group: released states rank their
    # candidates by the overlap with it when the shape splits (ritz.track).
    grp = contact_group(lam_all, zero_all, mode)
    lam_top = float(np.max(lam_all[grp]))
    MG_c = np.asarray(system.M @ Xc[:, grp]) if exact else None
    side_rows: list[tuple[sp.csr_matrix, sp.csr_matrix]] = []
    for p, (j, S) in enumerate(zip(jset, entries, strict=True)):
        rel = cs.rel_dof[S]
        if exact:
            mask = np.ones(cs.k, bool)
            mask[S] = False
            K_rel = with_contact(system, mask).K
            theta, X, _ = eig_lowest(K_rel, system.M, n_modes, sig_e)
            c = X.T @ Mq_c / nq_c
            gw = np.sum((X.T @ MG_c) ** 2, axis=1)
            tr: Tracked = track(
                theta, X, c, lam_c, n_zero, mech_rtol, bound=lam_c, top=lam_top, group=gw
            )
            y = tr.y
            r = float(t @ y)
            d_raw = y[cs.q_index[S]]
            tX = t @ X
        else:
            Kv, Mv = projected(basis, S)
            theta, X = small_eig(Kv, Mv)
            c = X.T @ (Mv[:, : basis.m] @ coef)  # |coef|_M = 1: Phi is M-orthonormal
            gw = np.sum((X.T @ Mv[:, grp]) ** 2, axis=1)
            tr = track(theta, X, c, lam_c, n_zero, mech_rtol, bound=lam_c, top=lam_top, group=gw)
            y = tr.y
            cols = basis.columns(S)
            tv = np.concatenate([tPhi, tPsi[cols]])
            r = float(tv @ y)
            rows = np.hstack([basis.row_Phi[S], basis.row_Psi[S][:, cols]])
            d_raw = rows @ y
            tX = tv @ X
        ok = ref is not None and abs(r) > REF_TOL * abs(r_c_unit)
        s = r if ok else 1.0
        if not ok:
            s = 1.0 if d_raw.size == 0 or d_raw[np.argmax(np.abs(d_raw))] >= 0 else -1.0
        y = y / s
        d = d_raw / s
        norms.append("reference" if ok else "mass")
        if exact:
            shapes[:, p] = y
        else:
            coords.append(read_only(y))
        mstar[p] = 1.0 / s**2
        kstar[p] = tr.theta * mstar[p]
        f0[p] = np.sqrt(tr.theta) / (2 * np.pi)
        macs[p] = tr.mac
        mech[p] = tr.mechanism
        floating[p] = tr.floating
        delta[p, rel] = d
        epsm[p, rel] = cs.eps[S]
        # The switch point in the reference coordinate (Notes): read in the followed
        # shape when the reference moves in it, else in the released mode that carries
        # the contact mode's reference motion (the reference's own side).
        has_ref = ref is not None and norm_c == "reference"
        jcols, Ga, Gb = joint_rows_compact(system, int(j))
        if ok or not has_ref:
            f_sw[p], psi, r_psi, d_psi = f0[p], y, 1.0, d
        else:
            i_sw = _switch_modes(theta, c * tX, lam_c, mech_rtol, lam_mid)
            th_sw = float(np.mean(theta[i_sw]))
            f_sw[p] = 0.0 if th_sw <= mech_rtol * lam_c else np.sqrt(th_sw) / (2 * np.pi)
            psi = X[:, i_sw] @ c[i_sw]
            if exact:
                r_psi, d_psi = float(t @ psi), psi[cs.q_index[S]]
            else:
                r_psi, d_psi = float(tv @ psi), rows @ psi
        if exact:
            q_j = psi[jcols]
        else:
            q_j = basis.Phi[jcols] @ psi[: basis.m] + basis.Psi[jcols][:, cols] @ psi[basis.m :]
        eps_ref[p] = _switch_point(
            cs.eps[S], rel, d_psi, r_psi, (Ga[rel] @ q_j, Gb[rel] @ q_j), has_ref, model,
            int(j), 1.0 if ok else r_c_unit,
        )  # fmt: skip
        if sides:
            nd = np.linalg.norm(d)
            dirn = d / nd if nd > 0 else np.eye(rel.size)[0]
            ga = _sparse_row(dirn @ Ga[rel], jcols, system.n)
            gb = _sparse_row(dirn @ Gb[rel], jcols, system.n)
            if exact:
                ga, gb = ga.toarray().ravel(), gb.toarray().ravel()
                res = _sides_exact(
                    system, K_rel, ga, gb, n_modes, sig_e, lam_c, mech_rtol, lam_band
                )
                m_side[p] = [res[0][0], res[1][0]]
                f_side[p] = [res[0][1], res[1][1]]
            else:
                side_rows.append((ga, gb))
    if side_rows:
        # the reduced sides, after the loop: their back-substitutions many joints at once
        vecs = _side_vectors(basis, side_rows, side_krylov)
        for p, (S, (ga, gb), v) in enumerate(zip(entries, side_rows, vecs, strict=True)):
            if progress is not None:
                progress(p, len(side_rows))
            res = _sides_reduced(
                basis, S, ga, gb, lam_c, mech_rtol, lam_band, side_krylov, vectors=v
            )
            m_side[p] = [res[0][0], res[1][0]]
            f_side[p] = [res[0][1], res[1][1]]

    forces = joint_forces(system, q_c, omega=omega_c)[jset] if J else np.zeros((0, 6))
    m0 = np.zeros(J)
    pp = np.zeros(J)
    for p, (j, S) in enumerate(zip(jset, entries, strict=True)):
        m0[p], pp[p] = _m0_p(model, int(j), cs.rel_dof[S], forces[p])
    m_a, m_b, f_a, f_b = _ordered(m_side, f_side)
    return JointModes(
        mode=int(mode),
        joints=read_only(jset),
        names=tuple(model.joints[j].name for j in jset),
        not_switching=read_only(not_sw),
        entries=tuple(read_only(e) for e in entries),
        f_contact=float(omega_c / (2 * np.pi)),
        m_star_contact=m_star_c,
        k_star_contact=float(lam_c * m_star_c),
        shape_contact=read_only(q_c),
        normalisation_contact=norm_c,
        f_noncontact=read_only(f0),
        m_star=read_only(mstar),
        k_star=read_only(kstar),
        mac=read_only(macs),
        mechanism=read_only(mech),
        floating=read_only(floating),
        normalisation=tuple(norms),
        delta=read_only(delta),
        eps=read_only(epsm),
        eps_ref=read_only(eps_ref),
        f_switch=read_only(f_sw),
        joint_force=read_only(forces),
        M0=read_only(m0),
        P=read_only(pp),
        m_side=read_only(m_side),
        f_side=read_only(f_side),
        m_a=read_only(m_a),
        m_b=read_only(m_b),
        f_a=read_only(f_a),
        f_b=read_only(f_b),
        contact_coef=None if exact else read_only(coef),
        coords=tuple(coords) if not exact else None,
        shapes=read_only(shapes) if exact else None,
        basis=None if exact else basis,
        system=system,
        reference=ref,
        exact=bool(exact),
    )
