"""A deployable truss mast with clearance hinges: folding longerons and hinged battens.

The mast stands on the global x-y plane along +z, a prism of ``bays`` bays whose cross
section is a regular polygon of ``sides`` corners (3: triangular, 4: square) and side
``width``. Members:

- **longerons** along the corner lines, each bay's longeron folding at a *knee hinge*
  at mid-bay, as in folding-longeron masts (the longeron halves fold inwards about a
  pin tangential to the cross section and lock straight when deployed);
- **battens** around each level above the base, each connected to the corner fittings
  through a *batten-end hinge* (pin normal to the face the batten lies in);
- **diagonals**, one per face and bay, alternating direction from bay to bay, fixed to
  the corner fittings.

Every hinge is a ``clearance`` joint: deployed and latched, the pin sits in its hole
with a radial play ``eps`` (half clearance, m) on the two translations normal to the
pin (``u1`` along the member, ``u2`` across it). The latch locks the fold rotation
(``free_dofs = []``) unless ``batten_free_rotation`` is set, which releases the batten
pins (a pinned-pinned batten: its noncontact states are then mechanisms). Clearances
are realistic pin plays (tens of micrometres) with a deterministic spread
(:func:`jointnet.builders._write.spread`) so that the joints switch at different
amplitudes; each joint has a joint type of its own (``knee_b<bay>_c<corner>``,
``batten_l<level>_c<face>_<a|b>``) carrying its clearance and pin axis.

The four (or three) base corners are clamped; an optional tip mass is shared by the
tip corners, and an instrument mass sits at tip corner 0 (it splits the degenerate
pair of first bending modes). Corner 0 lies on the +x axis (corners at angles
``360 c / sides`` degrees) and the reference DOF is the lateral ``ux`` of tip corner 0.

Notes
-----
Cost: O(bays * sides * elements_per_member) nodes and elements; the model file has one
joint type per hinge (``sides * bays * 3`` hinges with batten hinges).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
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
    write_structure,
)
from jointnet.builders.mast import Tube
from jointnet.errors import InputError

__all__ = ["HingedMastSpec", "hinged_mast", "write_hinged_mast", "mast_mass"]


@dataclass(frozen=True)
class HingedMastSpec:
    """Parameters of a hinged deployable truss mast (SI units).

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
        Beam elements per member (a half longeron, a batten, a diagonal), >= 1.
    E, nu, rho : float
        Young's modulus (Pa), Poisson's ratio (-), density (kg/m^3) of all members.
    longeron, batten, diagonal : Tube
        Member sections.
    knee_clearance : float
        Mean half clearance of the knee-hinge pins, m.
    batten_clearance : float
        Mean half clearance of the batten-end pins, m.
    clearance_spread : float
        Clearances are spread over ``mean * [1 - s, 1 + s]``, ``0 <= s < 1``.
    batten_hinges : bool
        Hinge the battens to the corners (else battens are fixed to the corners).
    batten_free_rotation : bool
        Leave the batten pins free to rotate (``type = "clearance"`` default, a pin).
    restitution, mu : float
        Coefficient of restitution ``e`` and friction coefficient of every hinge.
    tip_mass : float
        Total mass at the tip, kg, shared equally by the tip corners (0: none).
    instrument_mass : float
        A mass at tip corner 0 only, kg (an instrument at the tip plate's edge). It
        splits the degenerate pair of first bending modes of the symmetric mast (0.5 kg:
        by 0.4 % on the default 6 bays, 6 % on 3 bays), so that mode 1 is one definite
        shape; 0: none, the pair stays degenerate.
    modes : int
        ``[analysis] modes``.
    amplitude : float
        ``[analysis] amplitude``: initial peak of the reference DOF, m (above every
        joint's switching amplitude, so the decay starts with all joints in contact).
    delta_sl : float
        ``[analysis] delta_sl``: structural logarithmic decrement (the paper's 0.01).
    """

    bays: int = 6
    bay_length: float = 0.5
    width: float = 0.4
    sides: int = 4
    elements_per_member: int = 2
    E: float = 71e9
    nu: float = 0.33
    rho: float = 2700.0
    longeron: Tube = field(default_factory=lambda: Tube(0.020, 0.001))
    batten: Tube = field(default_factory=lambda: Tube(0.016, 0.001))
    diagonal: Tube = field(default_factory=lambda: Tube(0.012, 0.001))
    knee_clearance: float = 25e-6
    batten_clearance: float = 40e-6
    clearance_spread: float = 0.5
    batten_hinges: bool = True
    batten_free_rotation: bool = False
    restitution: float = 0.2
    mu: float = 0.3
    tip_mass: float = 0.0
    instrument_mass: float = 0.5
    modes: int = 6
    amplitude: float = 5e-3
    delta_sl: float = 0.01


def _check(spec: HingedMastSpec) -> None:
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
    check_tubes(spec, ("longeron", "batten", "diagonal"))


def _tube_area(t: Tube) -> float:
    d_in = t.outer_diameter - 2 * t.wall
    return float(np.pi / 4 * (t.outer_diameter**2 - d_in**2))


def mast_mass(spec: HingedMastSpec) -> float:
    """Structural mass of the mast, sum of rho A L over its members, kg (no tip mass).

    .. math::

        m = \\rho\\, n_s\\, n_b \\left(A_l L_b + A_t w + A_d \\sqrt{L_b^2 + w^2}\\right)

    Examples
    --------
    >>> round(mast_mass(HingedMastSpec(bays=1)), 4)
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


def hinged_mast(spec: HingedMastSpec | None = None, name: str = "mast") -> tuple[Any, str]:
    """Mesh and model-file text of the hinged mast described by ``spec``.

    Parameters
    ----------
    spec : HingedMastSpec, optional
        Default: ``HingedMastSpec()`` (6 square bays of 0.5 m, 0.4 m wide).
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
    >>> mesh, toml = hinged_mast(HingedMastSpec(bays=2, elements_per_member=1))
    >>> toml.count('type = "clearance"')  # 8 knees + 16 batten ends
    24
    """
    spec = HingedMastSpec() if spec is None else spec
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
    knee_xyz = np.column_stack([np.tile(corner_xy, (nb, 1)), (bay + 0.5) * spec.bay_length])
    knee_lo, knee_up = add(knee_xyz), add(knee_xyz)
    longerons = np.concatenate(
        [np.column_stack([cid(bay, c), knee_lo]), np.column_stack([knee_up, cid(bay + 1, c)])]
    )

    lev = bay + 1  # battens at every level above the base
    bat_a, bat_b = cid(lev, c), cid(lev, c + 1)
    if spec.batten_hinges:
        end_a = add(np.concatenate(pts)[bat_a])
        end_b = add(np.concatenate(pts)[bat_b])
        battens = np.column_stack([end_a, end_b])
    else:
        battens = np.column_stack([bat_a, bat_b])
    even = (bay % 2 == 0)[:, None]
    diagonals = np.where(
        even,
        np.column_stack([cid(bay, c), cid(bay + 1, c + 1)]),
        np.column_stack([cid(bay, c + 1), cid(bay + 1, c)]),
    )

    members = np.concatenate([longerons, battens, diagonals])
    kinds = np.repeat([0, 1, 2], [len(longerons), len(battens), len(diagonals)])
    nodes, elements, elem_member = subdivide(np.concatenate(pts), members, k)
    elem_kind = kinds[elem_member]
    groups: dict[str, np.ndarray] = {
        tag: elements[elem_kind == i] for i, tag in enumerate(("longeron", "batten", "diagonal"))
    }

    joints: dict[str, dict[str, Any]] = {}
    n_knee = len(knee_lo)
    n_hinge = n_knee + (2 * len(battens) if spec.batten_hinges else 0)
    factor = spread(n_hinge, spec.clearance_spread)

    def hinge(eps: float, axis: np.ndarray, free: list[str]) -> dict[str, Any]:
        return clearance_pin(eps, axis, free, spec.restitution, spec.mu)

    # Knee: node_a = lower half's end, so e1 points up the longeron, e2 outwards.
    for j in range(n_knee):
        tag = f"knee_b{bay[j]}_c{c[j]}"
        groups[tag] = np.array([[knee_lo[j], knee_up[j]]])
        joints[tag] = hinge(spec.knee_clearance * factor[j], tangent[c[j]], [])
    if spec.batten_hinges:
        free = ["r3"] if spec.batten_free_rotation else []
        i = n_knee
        for j in range(len(battens)):
            # node_a = the batten's end, so e1 runs along the batten into the corner.
            for end, corner, suffix in ((end_a[j], bat_a[j], "a"), (end_b[j], bat_b[j], "b")):
                tag = f"batten_l{lev[j]}_c{c[j]}_{suffix}"
                groups[tag] = np.array([[end, corner]])
                joints[tag] = hinge(spec.batten_clearance * factor[i], face_normal[c[j]], free)
                i += 1

    node_groups = {
        "base": cid(np.zeros(s, int), np.arange(s)),
        "tip": cid(np.full(s, nb), np.arange(s)),
    }
    mesh = line_mesh(nodes, groups, node_groups)

    shape = "triangular" if s == 3 else "square"
    doc: dict[str, Any] = {
        "title": f"hinged {shape} truss mast, {nb} bays",
        "mesh": {"file": f"{name}.msh", "length_unit": "m"},
        "materials": {"al": {"E": spec.E, "nu": spec.nu, "rho": spec.rho}},
        "sections": {
            tag: {
                "material": "al",
                "shape": "tube",
                "outer_diameter": getattr(spec, tag).outer_diameter,
                "wall": getattr(spec, tag).wall,
            }
            for tag in ("longeron", "batten", "diagonal")
        },
        "supports": {"base": {"nodes": "base", "fix": "all"}},
    }
    masses: dict[str, Any] = {}
    if spec.tip_mass > 0:
        masses["tip"] = {"nodes": "tip", "mass": spec.tip_mass / s}
    if spec.instrument_mass > 0:
        masses["instrument"] = {"nodes": [int(cid(nb, 0)) + 1], "mass": spec.instrument_mass}
    if masses:
        doc["masses"] = masses
    doc["joints"] = joints
    doc["analysis"] = {
        "modes": int(spec.modes),
        "reference": {"node": int(cid(nb, 0)) + 1, "direction": "ux"},
        "amplitude": float(spec.amplitude),
        "delta_sl": float(spec.delta_sl),
    }
    comment = (
        f"Deployable {shape} truss mast: {nb} bays x {spec.bay_length} m, width {spec.width} m,\n"
        f"knee hinges at mid-bay (pin play {spec.knee_clearance * 1e6:g} um mean),"
        f" batten-end hinges ({spec.batten_clearance * 1e6:g} um mean).\n"
        "Written by jointnet.builders.hinged_mast; SI units."
    )
    return mesh, toml_text(doc, comment)


def write_hinged_mast(
    spec: HingedMastSpec | None = None, directory: str | Path = ".", name: str = "mast"
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` and ``<name>.toml`` of :func:`hinged_mast` into ``directory``.

    Returns
    -------
    (model_path, mesh_path) : tuple of Path
    """
    mesh, toml = hinged_mast(spec, name)
    return write_structure(mesh, toml, directory, name)
