"""The truss mast generator: N bays of longerons, battens and face diagonals, hinged or not.

The mast stands on the global x-y plane along +z, a prism of ``bays`` bays whose cross
section is a regular polygon of ``sides`` corners (3: triangular, 4: square) and side
``width``. Members:

- **longerons** along the corner lines; with ``knee_hinges`` each bay's longeron folds
  at a *knee hinge* at mid-bay, as in folding-longeron masts (the longeron halves fold
  inwards about a pin tangential to the cross section and lock straight when deployed);
- **battens** around each level above the base; with ``batten_hinges`` each is
  connected to the corner fittings through a *batten-end hinge* (pin normal to the face
  the batten lies in);
- **diagonals**, one per face and bay, alternating direction from bay to bay, fixed to
  the corner fittings.

Without hinges (the :class:`MastSpec` defaults) the members meet at shared nodes: a
plain frame mast, used for the FE benchmarks and the comparison with OpenSees.
:func:`deployable_mast` gives the deployable mast of ``jointnet example mast``: both
kinds of hinge, 6 bays, an instrument mass.

Every hinge is a ``clearance`` joint: deployed and latched, the pin sits in its hole
with a radial play ``eps`` (half clearance, m) on the two translations normal to the
pin (``u1`` along the member, ``u2`` across it). The latch locks the fold rotation
(``free_dofs = []``) unless ``batten_free_rotation`` is set, which releases the batten
pins (a pinned-pinned batten: its noncontact states are then mechanisms). Clearances
are realistic pin plays (tens of micrometres) with a deterministic spread
(:func:`jointnet.builders._write.spread`) so that the joints switch at different
amplitudes; each joint has a joint type of its own (``knee_b<bay>_c<corner>``,
``batten_l<level>_c<face>_<a|b>``) carrying its clearance and pin axis.

The base corners are clamped; an optional tip mass is shared by the tip corners, and an
optional instrument mass sits at tip corner 0 (it splits the degenerate pair of first
bending modes). Corner 0 lies on the +x axis (corners at angles ``360 c / sides``
degrees) and the reference DOF is ``reference_dof`` (default the lateral ``ux``) of tip
corner 0.

The geometry is built in two steps (:func:`mast_geometry`): *members* between points
(corners, and the two sides of each hinge), then the beam elements that discretise
them; :func:`mast` adds the model file.

Notes
-----
Cost: O(bays * sides * elements_per_member) time and memory; a 10^6-DOF mast is built
and written in a few seconds. The model file has one joint type per hinge
(``sides * bays * 3`` hinges with both kinds).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from jointnet.builders._write import (
    check_decay_options,
    check_positive,
    check_tubes,
    clearance_pin,
    line_mesh,
    spread,
    subdivide,
    toml_text,
    tube_sections,
    write_structure,
)
from jointnet.errors import InputError

__all__ = [
    "Tube",
    "MastSpec",
    "DEPLOYABLE",
    "deployable_mast",
    "MastGeometry",
    "mast_geometry",
    "mast",
    "write_mast",
    "mast_mass",
    "MEMBER_TAGS",
]

#: Physical-group names of the member kinds, in order.
MEMBER_TAGS: tuple[str, ...] = ("longeron", "batten", "diagonal")
#: Orientation vector of each member kind, written to the model file: not parallel to
#: any member of that kind; the loader's default for these members (z, x for vertical
#: ones), written out so that other programs reading the file get the same frames.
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
    """Parameters of a truss mast (SI units); the defaults are a plain 10-bay frame mast.

    Attributes
    ----------
    bays : int
        Number of bays, >= 1.
    bay_length : float
        Height of one bay, m.
    width : float
        Side of the cross-section polygon (corner to corner along a face), m.
    sides : int
        3 (triangular) or 4 (square) corners.
    elements_per_member : int
        Beam elements per member (a longeron or half longeron, a batten, a diagonal), >= 1.
    E, nu, rho : float
        Young's modulus (Pa), Poisson's ratio (-), density (kg/m^3) of all members.
    longeron, batten, diagonal : Tube
        Member sections.
    knee_hinges : bool
        A knee hinge at mid-bay of every longeron.
    batten_hinges : bool
        Hinge the battens to the corners (else battens are fixed to the corners).
    knee_clearance : float
        Mean half clearance of the knee-hinge pins, m.
    batten_clearance : float
        Mean half clearance of the batten-end pins, m.
    clearance_spread : float
        Clearances are spread over ``mean * [1 - s, 1 + s]``, ``0 <= s < 1``.
    batten_free_rotation : bool
        Leave the batten pins free to rotate (``type = "clearance"`` default, a pin).
    restitution, mu : float
        Coefficient of restitution ``e`` and friction coefficient of every hinge.
    tip_mass : float
        Total mass at the tip, kg, shared equally by the tip corners (0: none).
    instrument_mass : float
        A mass at tip corner 0 only, kg (an instrument at the tip plate's edge). It
        splits the degenerate pair of first bending modes of the symmetric mast (0.5 kg:
        by 0.4 % on 6 bays, 6 % on 3 bays), so that mode 1 is one definite shape; 0:
        none, the pair stays degenerate.
    modes : int
        ``[analysis] modes``.
    reference_dof : str
        Direction of the reference DOF at tip corner 0.
    amplitude : float
        ``[analysis] amplitude`` of a hinged mast: initial peak of the reference DOF, m
        (above every joint's switching amplitude, so the decay starts with all joints in
        contact).
    delta_sl : float
        ``[analysis] delta_sl`` of a hinged mast: structural logarithmic decrement.
    """

    bays: int = 10
    bay_length: float = 0.5
    width: float = 0.4
    sides: int = 4
    elements_per_member: int = 4
    E: float = 71e9
    nu: float = 0.33
    rho: float = 2700.0
    longeron: Tube = field(default_factory=lambda: Tube(0.020, 0.001))
    batten: Tube = field(default_factory=lambda: Tube(0.016, 0.001))
    diagonal: Tube = field(default_factory=lambda: Tube(0.012, 0.001))
    knee_hinges: bool = False
    batten_hinges: bool = False
    knee_clearance: float = 25e-6
    batten_clearance: float = 40e-6
    clearance_spread: float = 0.5
    batten_free_rotation: bool = False
    restitution: float = 0.2
    mu: float = 0.3
    tip_mass: float = 0.0
    instrument_mass: float = 0.0
    modes: int = 6
    reference_dof: str = "ux"
    amplitude: float = 5e-3
    delta_sl: float = 0.01

    @property
    def hinged(self) -> bool:
        """Whether the mast has any hinge."""
        return bool(self.knee_hinges or self.batten_hinges)


#: The deployable mast of ``jointnet example mast``: what differs from :class:`MastSpec`.
DEPLOYABLE: Mapping[str, Any] = MappingProxyType(
    {
        "bays": 6,
        "elements_per_member": 2,
        "knee_hinges": True,
        "batten_hinges": True,
        "instrument_mass": 0.5,
    }
)


def deployable_mast(**changes: Any) -> MastSpec:
    """The deployable hinged mast (:data:`DEPLOYABLE`), with some fields changed.

    Examples
    --------
    >>> spec = deployable_mast(bays=2)
    >>> spec.bays, spec.knee_hinges, spec.batten_hinges, spec.elements_per_member
    (2, True, True, 2)
    """
    return replace(MastSpec(**DEPLOYABLE), **changes)


@dataclass(frozen=True)
class Hinge:
    """One hinge of a mast: a clearance joint between two coincident nodes.

    Attributes
    ----------
    name : str
        Joint (and joint type, and mesh group) name.
    node_a, node_b : int
        Node indices; ``node_a`` is on the member side (its ``e1`` runs along it).
    axis : ndarray, shape (3,)
        Pin axis (unit).
    clearance : float
        Half clearance, m.
    free : tuple of str
        ``free_dofs`` (``("r3",)`` for a batten pin free to rotate).
    """

    name: str
    node_a: int
    node_b: int
    axis: np.ndarray
    clearance: float
    free: tuple[str, ...] = ()


@dataclass(frozen=True)
class MastGeometry:
    """Nodes, beam elements and hinges of a mast.

    Attributes
    ----------
    nodes : ndarray of float, shape (n_nodes, 3)
        Coordinates, m. The first ``sides * (bays + 1)`` are the corner points, level by
        level (``sides * level + corner``); then the hinge nodes, then the interior
        nodes of the members.
    elements : ndarray of int, shape (n_elem, 2)
        Node-index pairs.
    element_tag : ndarray of int, shape (n_elem,)
        Index into ``MEMBER_TAGS``.
    element_member : ndarray of int, shape (n_elem,)
        Index into ``members`` of the member each element discretises.
    members : ndarray of int, shape (n_members, 2)
        Point indices at the two ends of each member.
    member_tag : ndarray of int, shape (n_members,)
        Index into ``MEMBER_TAGS``.
    node_sets : dict of str to ndarray of int
        ``"base"`` (the clamped corners) and ``"tip"`` (the top corners).
    reference_node : int
        Index of tip corner 0.
    hinges : tuple of Hinge
    """

    nodes: np.ndarray
    elements: np.ndarray
    element_tag: np.ndarray
    element_member: np.ndarray
    members: np.ndarray
    member_tag: np.ndarray
    node_sets: dict[str, np.ndarray]
    reference_node: int
    hinges: tuple[Hinge, ...] = ()


def _check(spec: MastSpec) -> None:
    if int(spec.bays) < 1:
        raise InputError("must be at least 1", item="bays")
    if int(spec.sides) not in (3, 4):
        raise InputError(f"must be 3 or 4, got {spec.sides}", item="sides")
    if int(spec.elements_per_member) < 1:
        raise InputError("must be at least 1", item="elements_per_member")
    check_positive(spec, ("bay_length", "width", "E", "rho", "knee_clearance", "batten_clearance"))
    check_decay_options(spec)
    if not 0 <= spec.restitution <= 1:
        raise InputError("must be in [0, 1]", item="restitution")
    for name in ("mu", "tip_mass", "instrument_mass"):
        if float(getattr(spec, name)) < 0:
            raise InputError("must be >= 0", item=name)
    check_tubes(spec, MEMBER_TAGS)


def _tube_area(t: Tube) -> float:
    d_in = t.outer_diameter - 2 * t.wall
    return float(np.pi / 4 * (t.outer_diameter**2 - d_in**2))


def mast_mass(spec: MastSpec) -> float:
    """Structural mass of the mast, sum of rho A L over its members, kg (no tip mass).

    .. math::

        m = \\rho\\, n_s\\, n_b \\left(A_l L_b + A_t w + A_d \\sqrt{L_b^2 + w^2}\\right)

    Examples
    --------
    >>> round(mast_mass(deployable_mast(bays=1)), 4)
    0.7649
    """
    s, b = int(spec.sides), int(spec.bays)
    diag = float(np.hypot(spec.bay_length, spec.width))
    per_bay = (
        _tube_area(spec.longeron) * spec.bay_length
        + _tube_area(spec.batten) * spec.width
        + _tube_area(spec.diagonal) * diag
    )
    return float(spec.rho * s * b * per_bay)


def mast_geometry(spec: MastSpec) -> MastGeometry:
    """Build the nodes, beam elements and hinges of the mast described by ``spec``.

    Parameters
    ----------
    spec : MastSpec

    Returns
    -------
    MastGeometry

    Examples
    --------
    >>> g = mast_geometry(MastSpec(bays=10, elements_per_member=1))
    >>> g.nodes.shape, g.elements.shape, len(g.hinges)
    ((44, 3), (120, 2), 0)
    >>> len(mast_geometry(deployable_mast(bays=2)).hinges)  # 8 knees + 16 batten ends
    24
    """
    _check(spec)
    s, nb, k = int(spec.sides), int(spec.bays), int(spec.elements_per_member)
    radius = spec.width / (2 * np.sin(np.pi / s))
    # Corner 0 on the +x axis, so the reference ux at tip corner 0 is radial there.
    theta = 2 * np.pi / s * np.arange(s)
    corner_xy = radius * np.column_stack([np.cos(theta), np.sin(theta)])
    tangent = np.column_stack([-np.sin(theta), np.cos(theta), np.zeros(s)])
    face_mid = (theta + np.pi / s)[:, None]
    face_normal = np.column_stack([np.cos(face_mid), np.sin(face_mid), np.zeros((s, 1))])

    pts: list[np.ndarray] = []

    def add(p: np.ndarray) -> np.ndarray:
        start = sum(len(a) for a in pts)
        pts.append(np.atleast_2d(p))
        return start + np.arange(len(pts[-1]))

    level = np.repeat(np.arange(nb + 1), s)
    corner_id = add(np.column_stack([np.tile(corner_xy, (nb + 1, 1)), level * spec.bay_length]))

    def cid(lev: Any, c: Any) -> Any:
        return corner_id[s * np.asarray(lev) + np.asarray(c) % s]

    bay = np.repeat(np.arange(nb), s)
    c = np.tile(np.arange(s), nb)
    if spec.knee_hinges:
        knee_xyz = np.column_stack([np.tile(corner_xy, (nb, 1)), (bay + 0.5) * spec.bay_length])
        knee_lo, knee_up = add(knee_xyz), add(knee_xyz)
        longerons = np.concatenate(
            [np.column_stack([cid(bay, c), knee_lo]), np.column_stack([knee_up, cid(bay + 1, c)])]
        )
    else:
        knee_lo = knee_up = np.zeros(0, dtype=np.int64)
        longerons = np.column_stack([cid(bay, c), cid(bay + 1, c)])

    lev = bay + 1  # battens at every level above the base
    bat_a, bat_b = cid(lev, c), cid(lev, c + 1)
    if spec.batten_hinges:
        end_a = add(np.concatenate(pts)[bat_a])
        end_b = add(np.concatenate(pts)[bat_b])
        battens = np.column_stack([end_a, end_b])
    else:
        battens = np.column_stack([bat_a, bat_b])
    # Alternate the diagonal direction from bay to bay so the faces form a zigzag.
    even = (bay % 2 == 0)[:, None]
    diagonals = np.where(
        even,
        np.column_stack([cid(bay, c), cid(bay + 1, c + 1)]),
        np.column_stack([cid(bay, c + 1), cid(bay + 1, c)]),
    )

    members = np.concatenate([longerons, battens, diagonals])
    kinds = np.repeat([0, 1, 2], [len(longerons), len(battens), len(diagonals)])
    nodes, elements, elem_member = subdivide(np.concatenate(pts), members, k)

    hinges: list[Hinge] = []
    n_knee = len(knee_lo)
    n_hinge = n_knee + (2 * len(battens) if spec.batten_hinges else 0)
    factor = spread(n_hinge, spec.clearance_spread)
    # Knee: node_a = lower half's end, so e1 points up the longeron, e2 outwards.
    for j in range(n_knee):
        hinges.append(
            Hinge(
                f"knee_b{bay[j]}_c{c[j]}",
                int(knee_lo[j]),
                int(knee_up[j]),
                tangent[c[j]],
                spec.knee_clearance * factor[j],
            )
        )
    if spec.batten_hinges:
        free = ("r3",) if spec.batten_free_rotation else ()
        i = n_knee
        for j in range(len(battens)):
            # node_a = the batten's end, so e1 runs along the batten into the corner.
            for end, corner, suffix in ((end_a[j], bat_a[j], "a"), (end_b[j], bat_b[j], "b")):
                hinges.append(
                    Hinge(
                        f"batten_l{lev[j]}_c{c[j]}_{suffix}",
                        int(end),
                        int(corner),
                        face_normal[c[j]],
                        spec.batten_clearance * factor[i],
                        free,
                    )
                )
                i += 1

    return MastGeometry(
        nodes=nodes,
        elements=elements,
        element_tag=kinds[elem_member],
        element_member=elem_member,
        members=members,
        member_tag=kinds,
        node_sets={
            "base": cid(np.zeros(s, int), np.arange(s)),
            "tip": cid(np.full(s, nb), np.arange(s)),
        },
        reference_node=int(cid(nb, 0)),
        hinges=tuple(hinges),
    )


def mast(spec: MastSpec | None = None, name: str = "mast") -> tuple[Any, str]:
    """Mesh and model-file text of the mast described by ``spec``.

    Parameters
    ----------
    spec : MastSpec, optional
        Default: ``MastSpec()`` (a plain 10-bay square frame mast, 0.5 m bays, 0.4 m
        wide); :func:`deployable_mast` for the hinged one.
    name : str
        Stem of the mesh file the model file names (``<name>.msh``).

    Returns
    -------
    mesh : meshio.Mesh
        Line cells in the groups ``longeron``, ``batten``, ``diagonal`` and one group per
        hinge; vertex cells in ``base`` and ``tip``. Node ``i`` has Gmsh tag ``i + 1``;
        the corners come first, level by level (``sides * level + corner``).
    toml : str

    Examples
    --------
    >>> mesh, toml = mast(deployable_mast(bays=2, elements_per_member=1))
    >>> toml.count('type = "clearance"')  # 8 knees + 16 batten ends
    24
    """
    spec = MastSpec() if spec is None else spec
    g = mast_geometry(spec)
    s, nb = int(spec.sides), int(spec.bays)
    groups: dict[str, np.ndarray] = {
        tag: g.elements[g.element_tag == i] for i, tag in enumerate(MEMBER_TAGS)
    }
    joints: dict[str, dict[str, Any]] = {}
    for h in g.hinges:
        groups[h.name] = np.array([[h.node_a, h.node_b]])
        joints[h.name] = clearance_pin(h.clearance, h.axis, list(h.free), spec.restitution, spec.mu)
    mesh = line_mesh(g.nodes, groups, g.node_sets)

    shape = "triangular" if s == 3 else "square"
    kind = "hinged " if spec.hinged else ""
    doc: dict[str, Any] = {
        "title": f"{kind}{shape} truss mast, {nb} bays",
        "mesh": {"file": f"{name}.msh", "length_unit": "m"},
        "materials": {"al": {"E": spec.E, "nu": spec.nu, "rho": spec.rho}},
        "sections": tube_sections(spec, MEMBER_TAGS, "al", _ORIENTATION),
        "supports": {"base": {"nodes": "base", "fix": "all"}},
    }
    masses: dict[str, Any] = {}
    if spec.tip_mass > 0:
        masses["tip"] = {"nodes": "tip", "mass": spec.tip_mass / s}
    if spec.instrument_mass > 0:
        masses["instrument"] = {"nodes": [g.reference_node + 1], "mass": spec.instrument_mass}
    if masses:
        doc["masses"] = masses
    if joints:
        doc["joints"] = joints
    # gmsh node tags are 1-based: node index i is written as tag i + 1.
    analysis: dict[str, Any] = {
        "modes": int(spec.modes),
        "reference": {"node": g.reference_node + 1, "direction": spec.reference_dof},
    }
    if spec.hinged:
        analysis.update(amplitude=float(spec.amplitude), delta_sl=float(spec.delta_sl))
    doc["analysis"] = analysis
    lines = [
        f"{kind.capitalize() or 'Frame '}{shape} truss mast: {nb} bays x {spec.bay_length} m,"
        f" width {spec.width} m, {spec.elements_per_member} beam elements per member."
    ]
    if spec.knee_hinges:
        lines.append(f"Knee hinges at mid-bay (pin play {spec.knee_clearance * 1e6:g} um mean).")
    if spec.batten_hinges:
        lines.append(f"Batten-end hinges ({spec.batten_clearance * 1e6:g} um mean).")
    lines.append("Written by jointnet.builders.mast; SI units.")
    return mesh, toml_text(doc, "\n".join(lines))


def write_mast(
    spec: MastSpec | None = None, directory: str | Path = ".", name: str = "mast"
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` (Gmsh 4.1, ASCII) and ``<name>.toml`` of :func:`mast`.

    Parameters
    ----------
    spec : MastSpec, optional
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
    mesh, toml = mast(spec, name)
    return write_structure(mesh, toml, directory, name)
