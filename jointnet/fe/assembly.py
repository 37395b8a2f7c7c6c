"""Sparse assembly of the frame model: K and M reduced by supports and joint constraints.

DOF ordering
------------
- Full DOFs: node i has ``6i..6i+5 = ux uy uz rx ry rz`` in global axes (m, rad).
- Reduced DOFs ``q`` (length ``n``): ``u = T @ q``. Reduced DOF m sits in the slot
  ``s = system.dofs.slots[m]``: node ``s // 6``, DOF ``s % 6``, global for an independent
  node, or the joint-frame relative DOF of the joint whose dependent node it is
  (:mod:`jointnet.fe.constraints`).
- Clearance DOFs are reduced DOFs of their own; ``clearance.B`` selects them.

All element matrices are computed at once, in chunks of :data:`CHUNK` elements, into
preallocated COO triplets (pyfe3d style); no Python loop runs per element.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from jointnet.errors import InputError
from jointnet.fe import elements as el
from jointnet.fe.constraints import DofMap, dof_map
from jointnet.fe.joints import clearance_entries, default_contact_stiffness, joint_states
from jointnet.model import Model

__all__ = [
    "CHUNK",
    "ClearanceSet",
    "FESystem",
    "ElementData",
    "element_data",
    "element_matrices",
    "assemble",
    "with_contact",
    "rigid_body_q",
]

#: Elements per vectorised chunk (bounds the temporary (chunk, 12, 12) arrays).
CHUNK = 32768


@dataclass(frozen=True)
class ClearanceSet:
    """One entry per clearance relative DOF of every joint (joint order, then DOF order).

    Attributes
    ----------
    joint : ndarray of int, shape (k,)
        Index into ``model.joints``.
    rel_dof : ndarray of int, shape (k,)
        Relative DOF 0..5 in the joint frame.
    B : scipy.sparse.csc_matrix, shape (n, k)
        Column c gives the relative displacement of entry c as ``B[:, c] @ q``
        (a unit vector: clearance DOFs are reduced DOFs of their own).
    eps : ndarray, shape (k,)
        Half clearance, m or rad.
    k0 : ndarray, shape (k,)
        Stiffness while floating, N/m or N m/rad.
    k_contact : ndarray, shape (k,)
        Stiffness in contact: the user's ``contact_stiffness`` or the rigid penalty
        ``RIGID_PENALTY * K_struct[c, c]`` (:mod:`jointnet.fe.joints`).
    q_index : ndarray of int, shape (k,)
        Reduced DOF of each entry (the row of B's nonzero).
    """

    joint: np.ndarray
    rel_dof: np.ndarray
    B: sp.csc_matrix
    eps: np.ndarray
    k0: np.ndarray
    k_contact: np.ndarray
    q_index: np.ndarray

    @property
    def k(self) -> int:
        return int(self.joint.size)


@dataclass(frozen=True)
class ElementData:
    """Per-element section properties, SI, each of shape (n_elem,) unless noted."""

    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray
    A: np.ndarray
    Iy: np.ndarray
    Iz: np.ndarray
    J: np.ndarray
    shear_area_y: np.ndarray
    shear_area_z: np.ndarray
    L: np.ndarray
    axes: np.ndarray  # (n_elem, 3, 3), rows e_x, e_y, e_z


@dataclass(frozen=True)
class FESystem:
    """The assembled, reduced FE model in one contact state.

    Attributes
    ----------
    model : Model
    K : scipy.sparse.csr_matrix, shape (n, n)
        Reduced stiffness in the current contact state, N/m ... N m/rad.
    M : scipy.sparse.csr_matrix, shape (n, n)
        Reduced mass, kg ... kg m^2.
    T : scipy.sparse.csr_matrix, shape (6 n_nodes, n)
        Full nodal DOFs ``u = T @ q``.
    K_struct : scipy.sparse.csr_matrix, shape (n, n)
        K without the clearance springs.
    clearance : ClearanceSet
    contact : ndarray of bool, shape (k,)
        True = in contact.
    K_full, M_full : scipy.sparse.csr_matrix, shape (6 n_nodes, 6 n_nodes)
        Unconstrained element (and point-mass) matrices in full DOFs.
    dofs : DofMap
    elements : ElementData
    lumped, shear : bool
        The options the system was assembled with.
    """

    model: Model
    K: sp.csr_matrix
    M: sp.csr_matrix
    T: sp.csr_matrix
    K_struct: sp.csr_matrix
    clearance: ClearanceSet
    contact: np.ndarray
    K_full: sp.csr_matrix
    M_full: sp.csr_matrix
    dofs: DofMap
    elements: ElementData
    lumped: bool
    shear: bool

    @property
    def n(self) -> int:
        """Number of reduced DOFs."""
        return int(self.K.shape[0])

    def expand(self, q: np.ndarray) -> np.ndarray:
        """Nodal DOFs of reduced vectors.

        Parameters
        ----------
        q : ndarray, shape (n,) or (n, m)

        Returns
        -------
        ndarray, shape (n_nodes, 6) or (n_nodes, 6, m)
            ``ux uy uz rx ry rz`` per node.
        """
        u = self.T @ np.asarray(q)
        return u.reshape((self.model.n_nodes, 6) + u.shape[1:])


def _file(model: Model) -> str | None:
    return str(model.source) if model.source is not None else None


def element_data(model: Model) -> ElementData:
    """Section, material and geometry of every element, checked.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ElementData

    Raises
    ------
    InputError
        Unknown section or material, non-positive properties, zero-length elements,
        orientation vectors parallel to a member.

    Examples
    --------
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> float(element_data(m).L[0])
    2.0
    """
    ne = int(np.asarray(model.elements).shape[0])
    sec_idx = np.asarray(model.element_section, int)
    if ne and (sec_idx.min() < 0 or sec_idx.max() >= len(model.sections)):
        raise InputError("element section index out of range", file=_file(model), item="elements")
    rows = []
    for s in model.sections:
        mat = model.materials.get(s.material)
        if mat is None:
            raise InputError(
                f"material {s.material!r} is not defined",
                file=_file(model),
                item=f"sections.{s.name}",
            )
        vals = (mat.E, mat.G, mat.rho, s.A, s.Iy, s.Iz, s.J)
        if not all(np.isfinite(v) and v > 0 for v in vals):
            raise InputError(
                "E, G, rho, A, Iy, Iz and J must be positive",
                file=_file(model),
                item=f"sections.{s.name}",
            )
        ori = np.full(3, np.nan) if s.orientation is None else np.asarray(s.orientation, float)
        ay = np.inf if s.shear_area_y is None else float(s.shear_area_y)
        az = np.inf if s.shear_area_z is None else float(s.shear_area_z)
        rows.append((*vals, ay, az, *ori))
    table = np.array(rows, float).reshape(len(model.sections), 12)[sec_idx]
    nodes = np.asarray(model.nodes, float)
    conn = np.asarray(model.elements, int).reshape(ne, 2)
    if ne and (conn.min() < 0 or conn.max() >= model.n_nodes):
        raise InputError("element node out of range", file=_file(model), item="elements")
    x1, x2 = nodes[conn[:, 0]], nodes[conn[:, 1]]
    try:
        axes = el.local_axes(x1, x2, table[:, 9:12])
    except ValueError as exc:
        bad = [int(i) for i in str(exc).split("[")[-1].rstrip("]").split(",") if i.strip()]
        names = sorted({model.sections[sec_idx[i]].name for i in bad[:20]})
        raise InputError(
            f"{exc} (section {', '.join(names)})", file=_file(model), item="elements"
        ) from None
    L = np.linalg.norm(x2 - x1, axis=1)
    E, G, rho, A, Iy, Iz, J, shear_y, shear_z = table[:, :9].T
    return ElementData(E, G, rho, A, Iy, Iz, J, shear_y, shear_z, L, axes)


def element_matrices(data: ElementData, *, shear: bool, lumped: bool, sel=slice(None)):
    """Local stiffness and mass and the axes of a selection of elements.

    Parameters
    ----------
    data : ElementData
    shear : bool
        Timoshenko shear deformation and rotary inertia.
    lumped : bool
        HRZ diagonal mass instead of the consistent one.
    sel : slice or index array
        Elements to compute.

    Returns
    -------
    k_local, m_local : ndarray, shape (m, 12, 12)
    axes : ndarray, shape (m, 3, 3)
    """
    d = {f: getattr(data, f)[sel] for f in ElementData.__dataclass_fields__}
    if shear:
        phi_y = el.shear_parameter(d["E"], d["G"], d["Iz"], d["shear_area_y"], d["L"])
        phi_z = el.shear_parameter(d["E"], d["G"], d["Iy"], d["shear_area_z"], d["L"])
    else:
        phi_y = phi_z = np.zeros_like(d["L"])
    k = el.local_stiffness(d["E"], d["G"], d["A"], d["Iy"], d["Iz"], d["J"], d["L"], phi_y, phi_z)
    m = el.local_mass(d["rho"], d["A"], d["Iy"], d["Iz"], d["L"], phi_y, phi_z, rotary=shear)
    if lumped:
        m = el.lumped_mass_hrz(m, d["rho"], d["A"], d["L"], d["Iy"] + d["Iz"])
    return k, m, d["axes"]


def _assemble_full(model: Model, data: ElementData, shear: bool, lumped: bool):
    """Full (6 n_nodes)^2 element stiffness and mass, plus point masses."""
    n = model.n_dof
    nn = model.n_nodes
    conn = np.asarray(model.elements, int).reshape(-1, 2)
    ne = conn.shape[0]
    # Assemble by 6x6 node blocks: element e adds blocks (a,a), (a,b), (b,a), (b,b).
    # Summing duplicates over 4 n_elem block keys is ~36x cheaper than over
    # 144 n_elem scalar COO triplets, and K and M share the pattern.
    kb = np.empty((ne, 2, 2, 6, 6))
    mb = np.empty((ne, 2, 2, 6, 6))
    for start in range(0, ne, CHUNK):
        sel = slice(start, min(start + CHUNK, ne))
        k, m, axes = element_matrices(data, shear=shear, lumped=lumped, sel=sel)
        kb[sel] = el.to_global(k, axes).reshape(-1, 2, 6, 2, 6).transpose(0, 1, 3, 2, 4)
        mb[sel] = el.to_global(m, axes).reshape(-1, 2, 6, 2, 6).transpose(0, 1, 3, 2, 4)
    brow = np.repeat(conn, 2, axis=1).reshape(-1)  # (a, a, b, b) per element
    bcol = np.tile(conn, (1, 2)).reshape(-1)  # (a, b, a, b)
    key = brow.astype(np.int64) * nn + bcol
    ukey, inv = np.unique(key, return_inverse=True)
    urow, ucol = ukey // nn, ukey % nn
    # Scalar CSR laid out directly from the sorted unique blocks: row 6 br + i holds,
    # for each block of block-row br in column order, its 6 entries of row i.
    per_row = np.bincount(urow, minlength=nn)
    bstart = np.r_[0, np.cumsum(per_row)[:-1]]
    pos = np.arange(ukey.size) - bstart[urow]
    i6 = np.arange(6)
    base = 36 * bstart[urow] + 6 * pos
    stride = 6 * per_row[urow]
    dest = (base[:, None, None] + np.multiply.outer(stride, i6)[:, :, None] + i6).reshape(-1)
    itype = np.int32 if n < 2**31 - 1 else np.int64
    indices = np.empty(dest.size, itype)
    indices[dest] = np.broadcast_to(
        (6 * ucol[:, None] + i6)[:, None, :], (ukey.size, 6, 6)
    ).reshape(-1)
    indptr = np.r_[0, np.cumsum(np.repeat(6 * per_row, 6))]
    # Sum duplicate blocks with a 0/1 sparse matrix: one pass, no fancy-index copies.
    S = sp.csr_matrix(
        (np.ones(key.size), (inv.reshape(-1), np.arange(key.size))), shape=(ukey.size, key.size)
    )

    def to_csr(blocks):
        data = np.empty(dest.size)
        data[dest] = (S @ blocks.reshape(-1, 36)).reshape(-1)
        # own copies: eliminate_zeros below compacts the index arrays in place
        return sp.csr_matrix((data, indices.copy(), indptr.copy()), shape=(n, n))

    K, M = to_csr(kb), to_csr(mb)
    del kb, mb
    # Members along the global axes have exact zeros (axial/bending uncoupled).
    K.eliminate_zeros()
    M.eliminate_zeros()
    pm = np.zeros((model.n_nodes, 6))
    for p in model.masses:
        nodes = np.asarray(p.nodes, int)
        vals = np.concatenate([[p.mass] * 3, np.asarray(p.inertia, float).reshape(3)])
        if nodes.size and (nodes.min() < 0 or nodes.max() >= model.n_nodes):
            raise InputError("point-mass node out of range", file=_file(model), item=p.name)
        if np.any(vals < 0):
            raise InputError("mass and inertia must be >= 0", file=_file(model), item=p.name)
        np.add.at(pm, nodes, vals)
    if np.any(pm):
        M = M + sp.diags(pm.reshape(-1))
    return K.tocsr(), M.tocsr()


def _reduce(A: sp.csr_matrix, T: sp.csr_matrix, dofs: DofMap) -> sp.csr_matrix:
    """``T^T A T``; a plain row/column selection where T is one (``T[slots[m], m] = 1``)."""
    Tc = T.tocsc()
    Tc.sort_indices()
    if (
        Tc.nnz == Tc.shape[1]
        and np.array_equal(Tc.indptr, np.arange(Tc.shape[1] + 1))
        and np.array_equal(Tc.indices, dofs.slots)
        and np.all(Tc.data == 1.0)
    ):
        return A[dofs.slots][:, dofs.slots].tocsr()
    return (T.T @ A @ T).tocsr()


def assemble(
    model: Model,
    *,
    lumped: bool | None = None,
    shear: bool | None = None,
    contact: np.ndarray | None = None,
) -> FESystem:
    """Assemble the reduced stiffness and mass of a model.

    .. math::

        K = T^T K_{full} T + B \\, \\mathrm{diag}(k) \\, B^T, \\quad M = T^T M_{full} T,
        \\quad k = \\begin{cases} k_{contact} & \\text{in contact} \\\\ k_0 & \\text{floating}
        \\end{cases}

    Parameters
    ----------
    model : Model
    lumped : bool, optional
        HRZ lumped mass; default ``model.analysis.lumped_mass``.
    shear : bool, optional
        Timoshenko shear deformation and rotary inertia; default
        ``model.analysis.shear_deformation``.
    contact : ndarray of bool, shape (k,), optional
        Contact state of each clearance entry; None: all in contact.

    Returns
    -------
    FESystem

    Raises
    ------
    InputError
        Bad sections, materials, joints or supports (see :func:`element_data`,
        :func:`jointnet.fe.constraints.dof_map`).

    Notes
    -----
    Cost: O(n_elem) vectorised element work, a block-level summation and the
    ``T^T K T`` product: about 1 s of CPU per 1e5 DOF, linear in size (docs/fe.md).

    Examples
    --------
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> s = assemble(m)
    >>> tx = rigid_body_q(s)[:, 0]
    >>> s.n, round(float(tx @ s.M @ tx), 9)  # rho A L
    (12, 0.54)
    """
    lumped = bool(model.analysis.lumped_mass if lumped is None else lumped)
    shear = bool(model.analysis.shear_deformation if shear is None else shear)
    states = joint_states(model)
    dofs = dof_map(model, states)
    data = element_data(model)
    K_full, M_full = _assemble_full(model, data, shear, lumped)
    T = dofs.T
    K_struct = _reduce(K_full, T, dofs)
    M = _reduce(M_full, T, dofs)

    joint, rel, eps, k0, k_user = clearance_entries(model, states)
    q_index = dofs.q_of_slot[dofs.joint_slot[joint, rel]] if joint.size else np.zeros(0, int)
    diag = K_struct.diagonal()
    is_rot = dofs.slots % 6 >= 3
    base = diag[q_index].copy()
    for kind in (False, True):
        typical = diag[(is_rot == kind) & (diag > 0)]
        base[(is_rot[q_index] == kind) & (base <= 0)] = typical.max() if typical.size else 1.0
    k_contact = default_contact_stiffness(base, k_user)
    B = sp.csc_matrix(
        (np.ones(joint.size), (q_index, np.arange(joint.size))),
        shape=(K_struct.shape[0], joint.size),
    )
    clearance = ClearanceSet(joint, rel, B, eps, k0, k_contact, q_index)
    system = FESystem(
        model=model,
        K=K_struct,
        M=M,
        T=T,
        K_struct=K_struct,
        clearance=clearance,
        contact=np.ones(joint.size, dtype=bool),
        K_full=K_full,
        M_full=M_full,
        dofs=dofs,
        elements=data,
        lumped=lumped,
        shear=shear,
    )
    return with_contact(system, system.contact if contact is None else contact)


def with_contact(system: FESystem, contact) -> FESystem:
    """The same system in another contact state (no re-assembly).

    .. math::

        K = K_{struct} + B \\, \\mathrm{diag}\\left(\\mathrm{where}(c, k_{contact}, k_0)\\right) B^T

    Parameters
    ----------
    system : FESystem
    contact : array_like of bool, shape (k,)
        True = in contact.

    Returns
    -------
    FESystem

    Examples
    --------
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> with_contact(assemble(m), []).contact.size
    0
    """
    c = np.asarray(contact, dtype=bool).reshape(-1)
    cs = system.clearance
    if c.shape != (cs.k,):
        raise InputError(
            f"contact must have one entry per clearance DOF ({cs.k}), got {c.size}",
            item="contact",
        )
    k = np.where(c, cs.k_contact, cs.k0)
    K = system.K_struct
    if cs.k:
        K = (K + sp.csr_matrix((k, (cs.q_index, cs.q_index)), shape=K.shape)).tocsr()
    c = c.copy()
    c.setflags(write=False)
    return replace(system, K=K, contact=c)


def rigid_body_q(system: FESystem, about=None) -> np.ndarray:
    """Reduced vectors of the six rigid-body motions (valid where nothing is supported).

    .. math::

        u_i = t + \\theta \\times (x_i - x_0), \\quad s_j = 0

    Parameters
    ----------
    system : FESystem
    about : array_like, shape (3,), optional
        Centre of rotation x_0, m; default the mean of the nodes.

    Returns
    -------
    ndarray, shape (n, 6)
        Columns: unit translations along x, y, z (m), unit rotations about x, y, z (rad);
        supported DOFs are simply left out.

    Examples
    --------
    >>> from jointnet.model import Material, Model, Section
    >>> m = Model(np.array([[0, 0, 0], [2.0, 0, 0]]), np.arange(2), np.array([[0, 1]]),
    ...           np.zeros(1, int), (Section("s", "al", "general", 1e-4, 1e-8, 1e-8, 2e-8),),
    ...           {"al": Material("al", 70e9, 26e9, 2700.0)})
    >>> s = assemble(m)
    >>> float(abs(s.K @ rigid_body_q(s)).max()) < 1e-6
    True
    """
    x = np.asarray(system.model.nodes, float)
    x0 = x.mean(axis=0) if about is None else np.asarray(about, float)
    r = x - x0
    p = np.zeros((system.model.n_nodes, 6, 6))
    for a in range(3):
        p[:, a, a] = 1.0
        e = np.zeros(3)
        e[a] = 1.0
        p[:, :3, 3 + a] = np.cross(e, r)
        p[:, 3 + a, 3 + a] = 1.0
    dep = system.dofs.dependent_joint >= 0
    p[dep] = 0.0
    return p.reshape(-1, 6)[system.dofs.slots]
