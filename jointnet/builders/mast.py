"""A parametric square truss mast: N bays of longerons, battens and face diagonals.

The mast stands on the global x-y plane along +z. Its four corner lines (longerons) are
at ``(+-width/2, +-width/2)``; each level above the base carries a square of four
battens; each bay carries one diagonal per face, alternating direction from bay to bay.
Every member is split into ``elements_per_member`` two-node beam elements. Members
meet at shared nodes (frame connections); the four base corners are clamped.

The geometry is built in two steps, so that a later stage can put joints at member
ends: *members* between corner points (``MastGeometry.members``), then the beam
elements that discretise them. A hinge at a member end becomes a second node at the
same point plus a ``[joints]`` entry, without touching the rest.

Notes
-----
Cost: O(bays * elements_per_member) time and memory; a 10^6-DOF mast is built and
written in a few seconds.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from jointnet._atomic import write_text
from jointnet.builders._write import check_positive, check_tubes
from jointnet.errors import InputError

__all__ = ["Tube", "MastSpec", "MastGeometry", "mast_geometry", "write_mast", "MEMBER_TAGS"]

#: Physical-group names of the line cells, in tag order (gmsh physical tags 1, 2, 3).
MEMBER_TAGS: tuple[str, ...] = ("longeron", "batten", "diagonal")
#: Orientation vector of each member kind: not parallel to any member of that kind.
_ORIENTATION: dict[str, tuple[float, float, float]] = {
    "longeron": (1.0, 0.0, 0.0),
    "batten": (0.0, 0.0, 1.0),
    "diagonal": (0.0, 0.0, 1.0),
}


@dataclass(frozen=True)
class Tube:
    """A thin-walled round tube section.

    Attributes
    ----------
    outer_diameter : float
        m.
    wall : float
        Wall thickness, m (``< outer_diameter / 2``).
    """

    outer_diameter: float
    wall: float


@dataclass(frozen=True)
class MastSpec:
    """Parameters of a square truss mast (SI units).

    Attributes
    ----------
    bays : int
        Number of bays (>= 1).
    bay_length : float
        Height of one bay, m.
    width : float
        Side of the square cross-section (longeron to longeron), m.
    elements_per_member : int
        Beam elements per member (>= 1).
    E, nu, rho : float
        Young's modulus (Pa), Poisson's ratio (-), density (kg/m^3) of all members.
    longeron, batten, diagonal : Tube
        Member sections.
    modes : int
        ``[analysis] modes`` written to the model file.
    reference_dof : str
        Direction of the reference DOF at the tip corner ``(+w/2, +w/2, H)``.
    """

    bays: int = 10
    bay_length: float = 0.5
    width: float = 0.4
    elements_per_member: int = 4
    E: float = 71e9
    nu: float = 0.33
    rho: float = 2700.0
    longeron: Tube = field(default_factory=lambda: Tube(0.020, 0.001))
    batten: Tube = field(default_factory=lambda: Tube(0.016, 0.001))
    diagonal: Tube = field(default_factory=lambda: Tube(0.012, 0.001))
    modes: int = 6
    reference_dof: str = "ux"


@dataclass(frozen=True)
class MastGeometry:
    """Nodes and beam elements of a mast.

    Attributes
    ----------
    nodes : ndarray of float, shape (n_nodes, 3)
        Coordinates, m. The first ``4 * (bays + 1)`` are the corner points, level by
        level (``4 * level + corner``).
    elements : ndarray of int, shape (n_elem, 2)
        Node-index pairs.
    element_tag : ndarray of int, shape (n_elem,)
        Index into ``MEMBER_TAGS``.
    element_member : ndarray of int, shape (n_elem,)
        Index into ``members`` of the member each element discretises.
    members : ndarray of int, shape (n_members, 2)
        Corner-point indices at the two ends of each member.
    member_tag : ndarray of int, shape (n_members,)
        Index into ``MEMBER_TAGS``.
    node_sets : dict of str to ndarray of int
        ``"base"`` (the clamped corners) and ``"tip"`` (the top corners).
    reference_node : int
        Index of the tip corner at ``(+w/2, +w/2, H)``.
    """

    nodes: np.ndarray
    elements: np.ndarray
    element_tag: np.ndarray
    element_member: np.ndarray
    members: np.ndarray
    member_tag: np.ndarray
    node_sets: dict[str, np.ndarray]
    reference_node: int


def _check_spec(spec: MastSpec) -> None:
    if int(spec.bays) < 1:
        raise InputError("must be at least 1", item="bays")
    if int(spec.elements_per_member) < 1:
        raise InputError("must be at least 1", item="elements_per_member")
    check_positive(spec, ("bay_length", "width", "E", "rho"))
    check_tubes(spec, MEMBER_TAGS)


def mast_geometry(spec: MastSpec) -> MastGeometry:
    """Build the nodes and beam elements of the mast described by ``spec``.

    Parameters
    ----------
    spec : MastSpec

    Returns
    -------
    MastGeometry

    Examples
    --------
    >>> g = mast_geometry(MastSpec(bays=10, elements_per_member=1))
    >>> g.nodes.shape, g.elements.shape
    ((44, 3), (120, 2))
    """
    _check_spec(spec)
    bays, k = int(spec.bays), int(spec.elements_per_member)
    half = spec.width / 2
    corner_xy = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    level = np.repeat(np.arange(bays + 1), 4)
    corner = np.tile(np.arange(4), bays + 1)
    points = np.column_stack([corner_xy[corner], level * spec.bay_length])

    def pid(lev: np.ndarray, c: np.ndarray) -> np.ndarray:
        return 4 * lev + c % 4

    bay = np.repeat(np.arange(bays), 4)
    c = np.tile(np.arange(4), bays)
    longerons = np.column_stack([pid(bay, c), pid(bay + 1, c)])
    battens = np.column_stack([pid(bay + 1, c), pid(bay + 1, c + 1)])
    # Alternate the diagonal direction from bay to bay so the faces form a zigzag.
    even = (bay % 2 == 0)[:, None]
    diagonals = np.where(
        even,
        np.column_stack([pid(bay, c), pid(bay + 1, c + 1)]),
        np.column_stack([pid(bay, c + 1), pid(bay + 1, c)]),
    )
    members = np.concatenate([longerons, battens, diagonals])
    member_tag = np.repeat(np.arange(3), 4 * bays)

    # Interior nodes of each member, k - 1 per member, appended after the corners.
    n_pts = points.shape[0]
    s = np.arange(1, k) / k
    interior = (
        points[members[:, 0], None, :] * (1 - s)[None, :, None]
        + points[members[:, 1], None, :] * s[None, :, None]
    ).reshape(-1, 3)
    chain = np.empty((members.shape[0], k + 1), dtype=np.int64)
    chain[:, 0] = members[:, 0]
    chain[:, -1] = members[:, 1]
    chain[:, 1:-1] = n_pts + np.arange(members.shape[0] * (k - 1)).reshape(members.shape[0], k - 1)
    elements = np.stack([chain[:, :-1], chain[:, 1:]], axis=-1).reshape(-1, 2)

    return MastGeometry(
        nodes=np.concatenate([points, interior]),
        elements=elements,
        element_tag=np.repeat(member_tag, k),
        element_member=np.repeat(np.arange(members.shape[0]), k),
        members=members,
        member_tag=member_tag,
        node_sets={
            "base": pid(np.zeros(4, int), np.arange(4)),
            "tip": pid(np.full(4, bays), np.arange(4)),
        },
        reference_node=int(pid(np.array(bays), np.array(2))),
    )


def _msh41_text(g: MastGeometry) -> str:
    """Gmsh 4.1 ASCII text of the mast, entities laid out as Gmsh itself would.

    Each corner point is a point entity (the base and tip corners carry a vertex element
    in the physical groups ``base`` / ``tip``); each member kind is one curve entity in
    its physical group. meshio's writer cannot express this (it needs one node entity
    per cell block), hence a writer of our own; meshio reads the result.
    """
    n_corner = int(g.members.max()) + 1  # corner points come first, level by level
    n_tags = len(MEMBER_TAGS)
    set_tag = {name: n_tags + 1 + j for j, name in enumerate(g.node_sets)}
    point_phys = np.zeros(n_corner, dtype=np.int64)
    for name, nodes in g.node_sets.items():
        point_phys[np.asarray(nodes)] = set_tag[name]

    out = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat", "$PhysicalNames"]
    out.append(str(n_tags + len(set_tag)))
    out += [f'1 {t + 1} "{name}"' for t, name in enumerate(MEMBER_TAGS)]
    out += [f'0 {tag} "{name}"' for name, tag in set_tag.items()]
    out += ["$EndPhysicalNames", "$Entities", f"{n_corner} {n_tags} 0 0"]
    for p in range(n_corner):
        x, y, z = (float(v) for v in g.nodes[p])
        phys = f"1 {point_phys[p]}" if point_phys[p] else "0"
        out.append(f"{p + 1} {x!r} {y!r} {z!r} {phys}")
    for t in range(n_tags):
        nodes = g.nodes[np.unique(g.elements[g.element_tag == t])]
        lo, hi = nodes.min(axis=0), nodes.max(axis=0)
        box = " ".join(repr(float(v)) for v in (*lo, *hi))
        out.append(f"{t + 1} {box} 1 {t + 1} 0")
    out.append("$EndEntities")

    # Interior nodes belong to the curve of their member's kind.
    n_nodes = g.nodes.shape[0]
    interior_kind = np.full(n_nodes, -1)
    interior_kind[g.elements.ravel()] = np.repeat(g.element_tag, 2)
    blocks: list[tuple[int, int, np.ndarray]] = [(0, p + 1, np.array([p])) for p in range(n_corner)]
    for t in range(n_tags):
        idx = np.flatnonzero(interior_kind[n_corner:] == t) + n_corner
        if idx.size:
            blocks.append((1, t + 1, idx))
    out += ["$Nodes", f"{len(blocks)} {n_nodes} 1 {n_nodes}"]
    for dim, tag, idx in blocks:
        out.append(f"{dim} {tag} 0 {idx.size}")
        out += [str(i + 1) for i in idx]
        out += [" ".join(repr(float(v)) for v in g.nodes[i]) for i in idx]
    out.append("$EndNodes")

    vertex_points = np.flatnonzero(point_phys)
    n_elem = g.elements.shape[0] + vertex_points.size
    out += ["$Elements", f"{n_tags + vertex_points.size} {n_elem} 1 {n_elem}"]
    next_tag = 1
    for t in range(n_tags):
        lines = g.elements[g.element_tag == t] + 1
        out.append(f"1 {t + 1} 1 {lines.shape[0]}")
        tags = np.arange(next_tag, next_tag + lines.shape[0])
        out += [f"{e} {a} {b}" for e, a, b in zip(tags, lines[:, 0], lines[:, 1], strict=True)]
        next_tag += lines.shape[0]
    for p in vertex_points.tolist():
        out += [f"0 {p + 1} 15 1", f"{next_tag} {p + 1}"]
        next_tag += 1
    out += ["$EndElements", ""]
    return "\n".join(out)


def _model_toml(spec: MastSpec, g: MastGeometry, mesh_name: str) -> str:
    lines = [
        f"# Square truss mast: {spec.bays} bays x {spec.bay_length} m, width {spec.width} m,",
        f"# {spec.elements_per_member} beam elements per member (jointnet.builders.mast).",
        "[mesh]",
        f'file = "{mesh_name}"',
        'length_unit = "m"',
        "",
        "[materials.al]",
        f"E = {spec.E!r}",
        f"nu = {spec.nu!r}",
        f"rho = {spec.rho!r}",
    ]
    for name in MEMBER_TAGS:
        tube: Tube = getattr(spec, name)
        o = ", ".join(f"{v:g}" for v in _ORIENTATION[name])
        lines += [
            "",
            f"[sections.{name}]",
            'material = "al"',
            'shape = "tube"',
            f"outer_diameter = {tube.outer_diameter!r}",
            f"wall = {tube.wall!r}",
            f"orientation = [{o}]",
        ]
    lines += [
        "",
        "[supports.base]",
        'nodes = "base"',
        'fix = "all"',
        "",
        "[analysis]",
        f"modes = {int(spec.modes)}",
        # gmsh node tags are 1-based: node index i is written as tag i + 1.
        f'reference = {{ node = {g.reference_node + 1}, direction = "{spec.reference_dof}" }}',
        "",
    ]
    return "\n".join(lines)


def write_mast(spec: MastSpec, directory: str | Path, name: str = "mast") -> tuple[Path, Path]:
    """Write ``<name>.msh`` (Gmsh 4.1, ASCII) and ``<name>.toml`` for ``spec``.

    Line cells carry the physical groups ``longeron``, ``batten``, ``diagonal``; vertex
    cells carry the node sets ``base`` and ``tip``. Node ``i`` has gmsh tag ``i + 1``.

    Parameters
    ----------
    spec : MastSpec
    directory : str or Path
        Output folder (created if missing).
    name : str
        Stem of both files.

    Returns
    -------
    (model_path, mesh_path) : tuple of Path

    Examples
    --------
    >>> import tempfile
    >>> toml, msh = write_mast(MastSpec(bays=2), tempfile.mkdtemp())
    >>> toml.name, msh.name
    ('mast.toml', 'mast.msh')
    """
    g = mast_geometry(spec)
    out = Path(directory)
    mesh_path = out / f"{name}.msh"
    model_path = out / f"{name}.toml"
    write_text(mesh_path, _msh41_text(g))
    write_text(model_path, _model_toml(spec, g, mesh_path.name))
    return model_path, mesh_path
