"""Contact and noncontact modes of every clearance joint (docs/theory.md §R2, items 1-3).

For the contact mode ``mode`` (all joints in contact) and each joint ``j`` released
alone (its clearance entries floating, stiffness ``k0``; the others in contact):

.. math::

    f_1 = \\frac{\\sqrt{\\lambda_c}}{2\\pi}, \\quad f_{0,j} = \\frac{\\sqrt{\\theta_j}}{2\\pi},
    \\quad m^* = \\frac{\\phi^T M \\phi}{\\phi(\\mathrm{ref})^2}, \\quad
    k^* = (2\\pi f)^2 m^*, \\quad
    \\varepsilon_{ref,j} = \\varepsilon_j \\frac{|\\phi_j(\\mathrm{ref})|}{|\\Delta_j(\\phi_j)|}

with ``theta_j, phi_j`` the mode of the released state that continues the contact mode
(largest MAC at or below the contact eigenvalue, :func:`jointnet.reduction.tracking.track`)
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

from jointnet._reference import reference_row
from jointnet._threads import limits_blas
from jointnet.errors import InputError
from jointnet.fe import assemble, joint_forces, with_contact
from jointnet.model import Model, read_only
from jointnet.reduction.basis import ReducedBasis, eig_lowest, reduced_basis
from jointnet.reduction.contact import contact_group, contact_vector, exact_contact_modes
from jointnet.reduction.joint_frame import joint_rows, joint_rows_compact, m0_p, sparse_row
from jointnet.reduction.joint_results import ExactJointModes, JointModes, ReducedJointModes
from jointnet.reduction.ritz import projected, small_eig
from jointnet.reduction.sides import SIDE_BAND, ordered, side_vectors, sides_exact, sides_reduced
from jointnet.reduction.tracking import cluster_labels, track

__all__ = [
    "MECHANISM_RTOL",
    "REF_TOL",
    "OPEN_TOL",
    "SIDE_BAND",
    "JointModes",
    "ReducedJointModes",
    "ExactJointModes",
    "joint_modes",
    "gap_groups",
    "gap_norm",
    "joint_rows",
    "joint_rows_compact",
    "contact_vector",
    "default_n_base",
    "contact_group",
]

#: A released state's mode is zero-frequency (a mechanism) when its eigenvalue is below
#: this fraction of the contact eigenvalue, i.e. f0 < 1e-3 f1. Below that ratio Eq. (2)
#: and its f0 = 0 limit Eq. (3) differ by < 1e-6, so such a mode is reported as f0 = 0.
MECHANISM_RTOL = 1e-6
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


def gap_groups(eps: np.ndarray, rel: np.ndarray) -> list[tuple[float, np.ndarray]]:
    """A joint's gaps: ``(clearance, entry positions)`` per gap that closes by itself.

    A pin in a hole (two or more translation entries with one clearance) is one radial
    gap on the norm of its translations; every other entry is a gap of its own.

    Parameters
    ----------
    eps : ndarray, shape (k,)
        The joint's clearance entries' half clearances (m or rad).
    rel : ndarray of int, shape (k,)
        Their relative DOFs 0..5.

    Returns
    -------
    list of (float, ndarray of int)
        Positions into ``eps``; the norm of a vector over them is the gap's opening.

    Examples
    --------
    >>> [(e, i.tolist()) for e, i in gap_groups(np.array([1e-3, 1e-3, 0.01]), np.array([1, 2, 3]))]
    [(0.001, [0, 1]), (0.01, [2])]
    """
    trans = rel < 3
    groups = []
    if np.count_nonzero(trans) >= 2 and np.allclose(eps[trans], eps[trans][0], rtol=1e-9):
        groups.append((float(eps[trans][0]), np.flatnonzero(trans)))
        rest = np.flatnonzero(~trans)
    else:
        rest = np.arange(rel.size)
    return groups + [(float(eps[i]), np.array([i])) for i in rest]


def gap_norm(v: np.ndarray, idx: np.ndarray) -> float:
    """``|v[idx]|``: the radial norm of a pin's group, the absolute value of one entry."""
    return float(np.linalg.norm(v[idx])) if idx.size > 1 else abs(float(v[idx[0]]))


def _eps_ref(eps: np.ndarray, rel: np.ndarray, delta: np.ndarray, ref_value: float) -> float:
    """Reference amplitude at which the first clearance entry (or the radial gap) closes."""
    ref_value = abs(ref_value)
    out = np.inf
    for e, idx in gap_groups(eps, rel):
        d = gap_norm(delta, idx)
        if d > 0:
            out = min(out, e * ref_value / d)
    return out


def _switch_modes(theta, part, lam_c: float, mech_rtol: float, lam_mid: float) -> np.ndarray:
    """The released cluster that carries most of the contact mode's reference motion.

    ``part[i]`` is mode ``i``'s share of the contact mode's reference displacement,
    ``(x_i^T M phi_c) x_i(ref)`` (the shares add up to ``phi_c(ref)``). Clusters of
    repeated eigenvalues (:func:`jointnet.reduction.tracking.cluster_labels`) add their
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


@dataclass(frozen=True)
class _Contact:
    """The followed contact mode, normalised, and the bands derived from it (both paths).

    ``q`` is the contact mode in reduced DOFs (reference DOF = 1, or unit modal mass:
    ``norm``), ``r_unit`` its reference value at unit modal mass, ``lam_band`` the top
    of the side band and ``lam_mid`` the middle of the contact band (the Ritz vectors
    are accurate below it), ``group`` the followed mode's near-degenerate group.
    """

    lam_all: np.ndarray
    zero_all: np.ndarray
    n_modes: int
    n_zero: int
    lam: float
    q: np.ndarray
    norm: str
    m_star: float
    r_unit: float
    group: np.ndarray
    lam_top: float
    lam_band: float
    lam_mid: float


def _contact(system, lam_all, zero_all, lam_c: float, q_c: np.ndarray, t, mode: int) -> _Contact:
    """Normalise the contact mode ``q_c`` (unit modal mass) and derive its bands."""
    model = system.model
    ref = model.analysis.reference
    r_c = float(t @ q_c)
    norm_c = "mass"
    if ref is not None and r_c != 0:
        # the reference DOF must move in the contact mode, not be round-off in it
        # (jointnet.modes.reference_fraction; a torsion mode of a translation reference)
        from jointnet.modes import _span, reference_fraction

        u_c = np.asarray(system.T @ q_c).reshape(-1, 6)
        if reference_fraction(u_c, ref.dof, _span(model), r_c) > REF_TOL:
            norm_c = "reference"
    q_c = q_c / (r_c if norm_c == "reference" else 1.0)
    n_modes = int(lam_all.size)
    n_zero = int(np.count_nonzero(zero_all))
    # Side modes are looked for up to SIDE_BAND times the contact frequency and in the
    # lower half of the contact band, where the Ritz vectors are accurate (near the top
    # of the band they are not: 1e-2 on a mast).
    lam_mid = float(lam_all[n_zero + (n_modes - n_zero) // 2])
    # The followed contact mode's (near-)degenerate group: released states rank their
    # candidates by the overlap with it when the shape splits (tracking.track).
    grp = contact_group(lam_all, zero_all, mode)
    return _Contact(
        lam_all=lam_all,
        zero_all=zero_all,
        n_modes=n_modes,
        n_zero=n_zero,
        lam=lam_c,
        q=q_c,
        norm=norm_c,
        m_star=float(q_c @ (system.M @ q_c)),
        r_unit=r_c,
        group=grp,
        lam_top=float(np.max(lam_all[grp])),
        lam_band=min(SIDE_BAND**2 * lam_c, lam_mid),
        lam_mid=lam_mid,
    )


@dataclass(frozen=True)
class _Released:
    """One joint's released state in a path's coordinates (exact: reduced DOFs; reduced:
    the Ritz coordinates of ``[Phi, Psi_S]``).

    ``theta, X``: its eigenpairs (X M-orthonormal); ``c``: the contact mode's
    participation in each; ``group``: each mode's overlap with the followed contact
    group; ``ref_row`` reads the reference DOF, ``open_rows`` the clearance entries'
    openings and ``node_rows`` the reduced DOFs ``jcols`` at the joint's nodes.
    """

    theta: np.ndarray
    X: np.ndarray
    c: np.ndarray
    group: np.ndarray
    ref_row: np.ndarray
    open_rows: Any
    node_rows: Any


@dataclass(frozen=True)
class _JointRow:
    """What the tracking gives for one joint (Notes of :func:`joint_modes`)."""

    y: np.ndarray
    norm: str
    m_star: float
    k_star: float
    f0: float
    mac: float
    mechanism: bool
    floating: bool
    delta: np.ndarray
    eps_ref: float
    f_switch: float
    ga: sp.csr_matrix
    gb: sp.csr_matrix


def _selection(idx: np.ndarray, n: int) -> sp.csr_matrix:
    """The rows ``idx`` of the identity of size ``n`` (a gather as a sparse matrix)."""
    k = idx.size
    return sp.csr_matrix((np.ones(k), idx, np.arange(k + 1)), shape=(k, n))


def _follow(system, contact: _Contact, j: int, S, st: _Released, mech_rtol: float) -> _JointRow:
    """Track the contact mode into joint ``j``'s released state and read it (both paths).

    The followed mode (:func:`jointnet.reduction.tracking.track`), its normalisation, the
    opening across the joint, and the switch point ``eps_ref`` read in the followed
    shape or in the released mode that carries the contact mode's reference motion.
    """
    model, cs = system.model, system.clearance
    ref = model.analysis.reference
    rel = cs.rel_dof[S]
    tr = track(
        st.theta, st.X, st.c, contact.lam, contact.n_zero, mech_rtol,
        bound=contact.lam, top=contact.lam_top, group=st.group,
    )  # fmt: skip
    r = float(st.ref_row @ tr.y)
    d_raw = st.open_rows @ tr.y
    ok = ref is not None and abs(r) > REF_TOL * abs(contact.r_unit)
    s = r if ok else 1.0
    if not ok:
        s = 1.0 if d_raw.size == 0 or d_raw[np.argmax(np.abs(d_raw))] >= 0 else -1.0
    y, d = tr.y / s, d_raw / s
    m_star = 1.0 / s**2
    f0 = float(np.sqrt(tr.theta) / (2 * np.pi))
    # The switch point in the reference coordinate (Notes): read in the followed
    # shape when the reference moves in it, else in the released mode that carries
    # the contact mode's reference motion (the reference's own side).
    has_ref = ref is not None and contact.norm == "reference"
    jcols, Ga, Gb = joint_rows_compact(system, int(j))
    if ok or not has_ref:
        f_sw, psi, r_psi, d_psi = f0, y, 1.0, d
    else:
        part = st.c * (st.ref_row @ st.X)
        i_sw = _switch_modes(st.theta, part, contact.lam, mech_rtol, contact.lam_mid)
        th_sw = float(np.mean(st.theta[i_sw]))
        f_sw = 0.0 if th_sw <= mech_rtol * contact.lam else float(np.sqrt(th_sw) / (2 * np.pi))
        psi = st.X[:, i_sw] @ st.c[i_sw]
        r_psi, d_psi = float(st.ref_row @ psi), st.open_rows @ psi
    q_j = st.node_rows @ psi
    eps_ref = _switch_point(
        cs.eps[S], rel, d_psi, r_psi, (Ga[rel] @ q_j, Gb[rel] @ q_j), has_ref, model,
        int(j), 1.0 if ok else contact.r_unit,
    )  # fmt: skip
    # the rows along the opening direction that hold one side for the other (Eq. 28)
    nd = np.linalg.norm(d)
    dirn = d / nd if nd > 0 else np.eye(rel.size)[0]
    return _JointRow(
        y=read_only(y),
        norm="reference" if ok else "mass",
        m_star=m_star,
        k_star=tr.theta * m_star,
        f0=f0,
        mac=tr.mac,
        mechanism=tr.mechanism,
        floating=tr.floating,
        delta=d,
        eps_ref=eps_ref,
        f_switch=f_sw,
        ga=sparse_row(dirn @ Ga[rel], jcols, system.n),
        gb=sparse_row(dirn @ Gb[rel], jcols, system.n),
    )


def _selected(system, joints) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...]]:
    """The joints with clearance entries (those asked), the others, and their entries."""
    cs = system.clearance
    jset = np.unique(cs.joint) if cs.k else np.zeros(0, int)
    not_sw = np.setdiff1d(np.arange(len(system.model.joints)), jset)
    if joints is not None:
        jset = np.intersect1d(jset, np.asarray(joints, int))
    return jset, not_sw, tuple(np.flatnonzero(cs.joint == j) for j in jset)


def _common(system, mode, jset, not_sw, entries, contact: _Contact, rows, m_side, f_side):
    """The fields of :class:`JointModes` from the contact mode and the joints' rows."""
    model, cs = system.model, system.clearance
    J = jset.size
    omega_c = float(np.sqrt(max(contact.lam, 0.0)))
    forces = joint_forces(system, contact.q, omega=omega_c)[jset] if J else np.zeros((0, 6))
    delta = np.full((J, 6), np.nan)
    epsm = np.full((J, 6), np.nan)
    m0 = np.zeros(J)
    pp = np.zeros(J)
    for p, (j, S, row) in enumerate(zip(jset, entries, rows, strict=True)):
        rel = cs.rel_dof[S]
        delta[p, rel] = row.delta
        epsm[p, rel] = cs.eps[S]
        m0[p], pp[p] = m0_p(model, int(j), rel, forces[p])
    m_a, m_b, f_a, f_b = ordered(m_side, f_side)

    def col(name, dtype=float):
        return read_only(np.array([getattr(r, name) for r in rows], dtype=dtype).reshape(J))

    return dict(
        mode=int(mode),
        joints=read_only(jset),
        names=tuple(model.joints[j].name for j in jset),
        not_switching=read_only(not_sw),
        entries=tuple(read_only(e) for e in entries),
        f_contact=float(omega_c / (2 * np.pi)),
        m_star_contact=contact.m_star,
        k_star_contact=float(contact.lam * contact.m_star),
        shape_contact=read_only(contact.q),
        normalisation_contact=contact.norm,
        f_noncontact=col("f0"),
        m_star=col("m_star"),
        k_star=col("k_star"),
        mac=col("mac"),
        mechanism=col("mechanism", bool),
        floating=col("floating", bool),
        normalisation=tuple(r.norm for r in rows),
        delta=read_only(delta),
        eps=read_only(epsm),
        eps_ref=col("eps_ref"),
        f_switch=col("f_switch"),
        joint_force=read_only(forces),
        M0=read_only(m0),
        P=read_only(pp),
        m_side=read_only(m_side),
        f_side=read_only(f_side),
        m_a=read_only(m_a),
        m_b=read_only(m_b),
        f_a=read_only(f_a),
        f_b=read_only(f_b),
        system=system,
        reference=model.analysis.reference,
    )


def _check_mode(zero_all: np.ndarray, mode: int) -> None:
    n_elastic = int(np.count_nonzero(~zero_all))
    if mode > n_elastic:
        raise InputError(
            f"mode {mode} asked, only {n_elastic} elastic modes in the basis", item="mode"
        )


def _reduced_joint_modes(
    system, mode, jset, not_sw, entries, basis: ReducedBasis, *, sides, mech_rtol,
    side_krylov, progress,
) -> ReducedJointModes:  # fmt: skip
    """The reduced path: contact mode of the basis, released states by Rayleigh-Ritz."""
    t = reference_row(system, system.model.analysis.reference)
    _check_mode(basis.zero, mode)
    # the reduced contact mode is exact up to the eigensolver (rigid contact exactly fixed)
    lam_c, coef = contact_vector(basis.lam, basis.zero, t @ basis.Phi, mode)
    contact = _contact(system, basis.lam, basis.zero, lam_c, basis.Phi @ coef, t, mode)
    tPhi, tPsi = t @ basis.Phi, t @ basis.Psi
    rows: list[_JointRow] = []
    for j, S in zip(jset, entries, strict=True):
        Kv, Mv = projected(basis, S)
        theta, X = small_eig(Kv, Mv)
        cols = basis.columns(S)
        jcols = joint_rows_compact(system, int(j))[0]
        st = _Released(
            theta=theta,
            X=X,
            c=X.T @ (Mv[:, : basis.m] @ coef),  # |coef|_M = 1: Phi is M-orthonormal
            group=np.sum((X.T @ Mv[:, contact.group]) ** 2, axis=1),
            ref_row=np.concatenate([tPhi, tPsi[cols]]),
            open_rows=np.hstack([basis.row_Phi[S], basis.row_Psi[S][:, cols]]),
            node_rows=np.hstack([basis.Phi[jcols], basis.Psi[jcols][:, cols]]),
        )
        rows.append(_follow(system, contact, int(j), S, st, mech_rtol))
    J = jset.size
    m_side = np.full((J, 2), np.inf)
    f_side = np.full((J, 2), np.nan)
    if sides and J:
        # the reduced sides, after the loop: their back-substitutions many joints at once
        side_rows = [(r.ga, r.gb) for r in rows]
        vecs = side_vectors(basis, side_rows, side_krylov)
        for p, (S, (ga, gb), v) in enumerate(zip(entries, side_rows, vecs, strict=True)):
            if progress is not None:
                progress(p, len(side_rows))
            res = sides_reduced(
                basis, S, ga, gb, contact.lam, mech_rtol, contact.lam_band, side_krylov,
                vectors=v,
            )  # fmt: skip
            m_side[p] = [res[0][0], res[1][0]]
            f_side[p] = [res[0][1], res[1][1]]
    return ReducedJointModes(
        **_common(system, mode, jset, not_sw, entries, contact, rows, m_side, f_side),
        contact_coef=read_only(coef),
        coords=tuple(r.y for r in rows),
        basis=basis,
    )


def _exact_joint_modes(
    system, mode, jset, not_sw, entries, n_base: int, sigma, *, sides, mech_rtol
) -> ExactJointModes:
    """The exact path: the contact mode and every released state by full solves."""
    cs = system.clearance
    t = reference_row(system, system.model.analysis.reference)
    # a full solve of the penalty-contact system, as a user's own re-solve would do
    lam_all, Xc, zero_all, sig_e = exact_contact_modes(system, n_base, sigma)
    _check_mode(zero_all, mode)
    lam_c, coef_x = contact_vector(lam_all, zero_all, t @ Xc, mode)
    contact = _contact(system, lam_all, zero_all, lam_c, Xc @ coef_x, t, mode)
    Mq_c = np.asarray(system.M @ contact.q)
    nq_c = np.sqrt(contact.m_star)
    MG_c = np.asarray(system.M @ Xc[:, contact.group])
    J = jset.size
    rows: list[_JointRow] = []
    m_side = np.full((J, 2), np.inf)
    f_side = np.full((J, 2), np.nan)
    for p, (j, S) in enumerate(zip(jset, entries, strict=True)):
        mask = np.ones(cs.k, bool)
        mask[S] = False
        K_rel = with_contact(system, mask).K
        theta, X, _ = eig_lowest(K_rel, system.M, contact.n_modes, sig_e)
        st = _Released(
            theta=theta,
            X=X,
            c=X.T @ Mq_c / nq_c,
            group=np.sum((X.T @ MG_c) ** 2, axis=1),
            ref_row=t,
            open_rows=_selection(cs.q_index[S], system.n),
            node_rows=_selection(joint_rows_compact(system, int(j))[0], system.n),
        )
        row = _follow(system, contact, int(j), S, st, mech_rtol)
        rows.append(row)
        if sides:
            ga, gb = row.ga.toarray().ravel(), row.gb.toarray().ravel()
            res = sides_exact(
                system, K_rel, ga, gb, contact.n_modes, sig_e, contact.lam, mech_rtol,
                contact.lam_band,
            )  # fmt: skip
            m_side[p] = [res[0][0], res[1][0]]
            f_side[p] = [res[0][1], res[1][1]]
    shapes = np.column_stack([r.y for r in rows]) if rows else np.zeros((system.n, 0))
    return ExactJointModes(
        **_common(system, mode, jset, not_sw, entries, contact, rows, m_side, f_side),
        shapes=read_only(shapes),
    )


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
    ReducedJointModes or ExactJointModes
        Both are :class:`JointModes`; the reduced result carries the Ritz basis and
        coordinates, the exact one the released shapes in reduced DOFs.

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
    never above the contact eigenvalue (interlacing, :func:`jointnet.reduction.tracking.track`:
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
    m_req = default_n_base(model, mode) if n_base is None else int(n_base)
    jset, not_sw, entries = _selected(system, joints)
    if exact:
        return _exact_joint_modes(
            system, int(mode), jset, not_sw, entries, m_req, sigma, sides=sides,
            mech_rtol=mech_rtol,
        )  # fmt: skip
    if basis is None:
        basis = reduced_basis(system, m_req, sigma=sigma, n_blocks=n_blocks, ref_mode=mode)
    elif basis.system is not system:
        raise InputError("the basis was built for another system", item="basis")
    return _reduced_joint_modes(
        system, int(mode), jset, not_sw, entries, basis, sides=sides, mech_rtol=mech_rtol,
        side_krylov=side_krylov, progress=progress,
    )  # fmt: skip
