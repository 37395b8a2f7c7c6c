"""A deployable antenna reflector of hexagonal truss modules (ETS-VIII-like).

ETS-VIII's large deployable reflector is an assembly of hexagonal modules, each a
deployable truss backup structure, connected to its neighbours at module connecting
points (docs/theory.md §R4). This builder tiles ``rings`` rings of hexagonal modules around a
centre module (1 ring: 7 modules, as the half-scale flight experiment; 2 rings: 19).

Each module is a two-layer hexagonal truss of depth ``depth``: a front (reflector side,
+z) and a rear hexagon of corner radius ``module_diameter / 2``, six corner posts and a
central hub post, twelve radial ribs from the hub nodes to the corners, and diagonals in
the six side faces and the six radial planes. Members are CFRP tubes.

Joints, all ``clearance`` joints (a pin with radial play ``eps`` on ``u1 u2``):

- **module connections**: neighbouring modules have their own corner fittings at the
  same point, joined by a hinge whose pin lies along the edge the two modules share; at
  a point where three modules meet, the two higher-numbered modules are each joined to
  the lowest-numbered one. The pin rotation is free (``r3``): two modules share four
  hinges (two front, two rear) on two parallel pin lines, which together lock them.
- **rib hinges**: each rib folds at the hub (umbrella-like deployment) about a pin
  tangential to the module; deployed, the latch locks the fold (``free_dofs = []``).

Clearances have a deterministic spread so that joints switch at different amplitudes.
The reflector is held at the centre module: four of its rear corners, on two opposite
edges, are clamped (the interface to the deployment arm; three-fold symmetric support
points would make every bending mode a degenerate pair). Fittings (hinges, latches,
mesh attachment) are lumped masses at every corner and hub node.

Notes
-----
Cost: 49 members per module, each split into ``elements_per_member`` elements; one
joint type per joint (per module: 12 rib hinges; per shared corner: one or two
connection hinges).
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
    tube_sections,
    write_structure,
)
from jointnet.builders.mast import Tube
from jointnet.errors import InputError

__all__ = ["AntennaSpec", "antenna", "write_antenna", "module_centres"]


@dataclass(frozen=True)
class AntennaSpec:
    """Parameters of a hexagonal-module truss antenna (SI units).

    Attributes
    ----------
    rings : int
        Rings of modules around the centre module (0: one module, 1: 7, 2: 19).
    module_diameter : float
        Corner-to-corner size of a module, m (ETS-VIII: about 4.8 m).
    depth : float
        Distance between the front and rear layers, m.
    scale : float
        Factor on ``module_diameter`` and ``depth`` (0.5: a half-scale model); tube
        sections are not scaled.
    elements_per_member : int
        Beam elements per member, >= 1.
    E, nu, rho : float
        CFRP tube properties: Young's modulus (Pa), Poisson's ratio, density (kg/m^3).
    rib, ring, post, diagonal : Tube
        Sections of the radial ribs (and hub post), the hexagon edges, the corner
        posts and the diagonals.
    connection_clearance : float
        Mean half clearance of the module-connection pins, m.
    rib_clearance : float
        Mean half clearance of the rib hinges at the hubs, m.
    clearance_spread : float
        Clearances spread over ``mean * [1 - s, 1 + s]``, ``0 <= s < 1``.
    fitting_mass : float
        Lumped mass at every corner and hub node of every module, kg.
    restitution, mu : float
        Coefficient of restitution and friction coefficient of every joint.
    modes : int
        ``[analysis] modes``.
    amplitude : float
        ``[analysis] amplitude``: initial peak of the reference DOF, m (above every
        joint's switching amplitude, so the decay starts with all joints in contact).
    delta_sl : float
        ``[analysis] delta_sl``: structural logarithmic decrement (the paper's 0.01).
    """

    rings: int = 1
    module_diameter: float = 4.8
    depth: float = 0.5
    scale: float = 1.0
    elements_per_member: int = 2
    E: float = 120e9
    nu: float = 0.3
    rho: float = 1600.0
    rib: Tube = field(default_factory=lambda: Tube(0.020, 0.0008))
    ring: Tube = field(default_factory=lambda: Tube(0.016, 0.0008))
    post: Tube = field(default_factory=lambda: Tube(0.016, 0.0008))
    diagonal: Tube = field(default_factory=lambda: Tube(0.012, 0.0008))
    connection_clearance: float = 50e-6
    rib_clearance: float = 30e-6
    clearance_spread: float = 0.5
    fitting_mass: float = 0.3
    restitution: float = 0.2
    mu: float = 0.3
    modes: int = 6
    amplitude: float = 5e-3
    delta_sl: float = 0.01


#: Member groups, in the order written.
MEMBER_TAGS = ("rib", "ring", "post", "diagonal")


def _check(spec: AntennaSpec) -> None:
    if int(spec.rings) < 0:
        raise InputError("must be >= 0", item="rings")
    if int(spec.elements_per_member) < 1:
        raise InputError("must be at least 1", item="elements_per_member")
    check_positive(spec, ("module_diameter", "depth", "scale", "E", "rho"))
    check_positive(spec, ("connection_clearance", "rib_clearance"))
    check_decay_options(spec)
    if spec.fitting_mass < 0 or spec.mu < 0:
        raise InputError("must be >= 0", item="fitting_mass" if spec.fitting_mass < 0 else "mu")
    if not 0 <= spec.restitution <= 1:
        raise InputError("must be in [0, 1]", item="restitution")
    check_tubes(spec, MEMBER_TAGS)


def module_centres(rings: int, radius: float) -> np.ndarray:
    """Centres of the hexagonal modules of ``rings`` rings around the origin, ring by ring.

    Hexagons have corners at angles 0, 60, ... degrees and circumradius ``radius``;
    neighbours' centres are ``sqrt(3) radius`` apart.

    Parameters
    ----------
    rings : int
    radius : float
        Corner radius of a module, m.

    Returns
    -------
    ndarray, shape (1 + 3 rings (rings + 1), 2)
        x, y of the centres, m.

    Examples
    --------
    >>> module_centres(1, 1.0).shape
    (7, 2)
    """
    # Axial hex coordinates (q, r); neighbour directions at 30 + 60 k degrees.
    d = np.sqrt(3.0) * radius
    ang = np.deg2rad(30.0 + 60.0 * np.arange(6))
    dirs = np.column_stack([np.cos(ang), np.sin(ang)]) * d
    out = [np.zeros(2)]
    for ring in range(1, rings + 1):
        # Walk the ring: start ring steps along direction 4, then ring steps per side.
        p = ring * dirs[4]
        for side in range(6):
            for _ in range(ring):
                out.append(p.copy())
                p = p + dirs[side]
    return np.array(out)


def antenna(spec: AntennaSpec | None = None, name: str = "antenna") -> tuple[Any, str]:
    """Mesh and model-file text of the hexagonal-module antenna described by ``spec``.

    Parameters
    ----------
    spec : AntennaSpec, optional
        Default: ``AntennaSpec()`` (7 full-scale modules of 4.8 m).
    name : str
        Stem of the mesh file the model file names.

    Returns
    -------
    mesh : meshio.Mesh
        Line cells in ``rib``, ``ring``, ``post``, ``diagonal`` and one group per joint;
        vertex cells in ``mount`` (the clamped rear corners of the centre module) and
        ``fittings`` (the corner and hub nodes carrying the fitting masses).
        Module ``m``'s own nodes are ``14 m .. 14 m + 13``: front corners 0-5, rear
        corners 6-11, front hub 12, rear hub 13.
    toml : str

    Examples
    --------
    >>> mesh, toml = antenna(AntennaSpec(rings=1, elements_per_member=1))
    >>> toml.count("[joints.conn_")  # 6 centre corners x 2 + 6 outer corners, x 2 layers
    36
    """
    spec = AntennaSpec() if spec is None else spec
    _check(spec)
    radius = spec.scale * spec.module_diameter / 2
    depth = spec.scale * spec.depth
    centres = module_centres(int(spec.rings), radius)
    n_mod = len(centres)
    ang = np.deg2rad(60.0 * np.arange(6))
    unit = np.column_stack([np.cos(ang), np.sin(ang)])

    # Corner positions shared exactly by neighbouring modules: deduplicate on a grid.
    corner_xy = centres[:, None, :] + radius * unit[None, :, :]  # (n_mod, 6, 2)
    keys = np.round(corner_xy.reshape(-1, 2) / radius, 6)
    _, vertex, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    corner_xy = corner_xy.reshape(-1, 2)[vertex][inverse.ravel()].reshape(n_mod, 6, 2)
    vertex_of = inverse.ravel().reshape(n_mod, 6)

    per = 14
    pts = np.zeros((n_mod * per, 3))
    pts[:, 2] = np.tile(np.r_[np.full(6, depth), np.zeros(6), depth, 0.0], n_mod)
    pts.reshape(n_mod, per, 3)[:, :6, :2] = corner_xy
    pts.reshape(n_mod, per, 3)[:, 6:12, :2] = corner_xy
    pts.reshape(n_mod, per, 3)[:, 12, :2] = centres
    pts.reshape(n_mod, per, 3)[:, 13, :2] = centres

    i6 = np.arange(6)
    # Each rib's hub end is a copy of its module's hub node, joined to it by a rib hinge.
    copies = n_mod * per + np.arange(n_mod * 12).reshape(n_mod, 12)
    hub_of_copy = np.empty((n_mod, 12), dtype=np.int64)
    mem: dict[str, list[np.ndarray]] = {t: [] for t in MEMBER_TAGS}
    for m in range(n_mod):
        o = per * m
        front, rear, hf, hr = o + i6, o + 6 + i6, o + 12, o + 13
        hub_of_copy[m, :6], hub_of_copy[m, 6:] = hf, hr
        mem["rib"].append(np.column_stack([copies[m, :6], front]))
        mem["rib"].append(np.column_stack([copies[m, 6:], rear]))
        mem["rib"].append(np.array([[hr, hf]]))  # the hub post
        mem["ring"].append(np.column_stack([front, np.roll(front, -1)]))
        mem["ring"].append(np.column_stack([rear, np.roll(rear, -1)]))
        mem["post"].append(np.column_stack([rear, front]))
        mem["diagonal"].append(np.column_stack([rear, np.roll(front, -1)]))
        mem["diagonal"].append(np.column_stack([np.full(6, hr), front]))
    pts = np.vstack([pts, pts[hub_of_copy.ravel()]])

    members = np.concatenate([np.concatenate(mem[t]) for t in MEMBER_TAGS])
    kinds = np.repeat(np.arange(4), [sum(len(a) for a in mem[t]) for t in MEMBER_TAGS])
    nodes, elements, elem_member = subdivide(pts, members, int(spec.elements_per_member))
    groups: dict[str, np.ndarray] = {
        t: elements[kinds[elem_member] == i] for i, t in enumerate(MEMBER_TAGS)
    }

    # Module connections: at each shared corner point, star from the lowest module.
    conn: list[tuple[str, int, int, np.ndarray]] = []
    owners: dict[int, list[tuple[int, int]]] = {}
    for m in range(n_mod):
        for c in range(6):
            owners.setdefault(int(vertex_of[m, c]), []).append((m, c))
    for v in sorted(owners):
        group = owners[v]
        if len(group) < 2:
            continue
        m0, c0 = group[0]
        for m1, c1 in group[1:]:
            # The edge shared by m0 and m1 through this point: towards the corner of m0
            # that is also a corner of m1.
            others = set(vertex_of[m1].tolist())
            nxt = [c for c in ((c0 + 1) % 6, (c0 - 1) % 6) if int(vertex_of[m0, c]) in others]
            edge = corner_xy[m0, nxt[0]] - corner_xy[m0, c0]
            axis = np.r_[edge / np.linalg.norm(edge), 0.0]
            for layer, off in (("f", 0), ("r", 6)):
                tag = f"conn_m{m0}_m{m1}_v{v}_{layer}"
                conn.append((tag, per * m0 + off + c0, per * m1 + off + c1, axis))

    n_joint = len(conn) + 12 * n_mod
    factor = spread(n_joint, spec.clearance_spread)
    joints: dict[str, dict[str, Any]] = {}

    def pin(eps: float, axis: np.ndarray, free: list[str]) -> dict[str, Any]:
        return clearance_pin(eps, axis, free, spec.restitution, spec.mu)

    for j, (tag, a, b, axis) in enumerate(conn):
        groups[tag] = np.array([[a, b]])
        joints[tag] = pin(spec.connection_clearance * factor[j], axis, ["r3"])
    j = len(conn)
    for m in range(n_mod):
        for r in range(12):
            layer, c = ("f", r) if r < 6 else ("r", r - 6)
            tag = f"rib_m{m}_c{c}_{layer}"
            # node_a = the rib's hub end, so e1 runs along the rib into the hub.
            groups[tag] = np.array([[copies[m, r], hub_of_copy[m, r]]])
            tangent = np.r_[-unit[c, 1], unit[c, 0], 0.0]
            joints[tag] = pin(spec.rib_clearance * factor[j], tangent, [])
            j += 1

    # Four rear corners on two opposite edges: a rectangular interface to the arm. With
    # three-fold symmetric support points every bending mode would come in a degenerate
    # pair; this interface leaves one mirror symmetry and distinct frequencies.
    mount = 6 + np.array([0, 1, 3, 4])
    fittings = np.arange(n_mod * per)
    mesh = line_mesh(nodes, groups, {"mount": mount, "fittings": fittings})

    ref_module = n_mod - 1 if n_mod > 1 else 0
    ref_corner = int(np.argmax(np.linalg.norm(corner_xy[ref_module], axis=1)))
    doc: dict[str, Any] = {
        "title": f"hexagonal-module truss antenna, {n_mod} modules",
        "mesh": {"file": f"{name}.msh", "length_unit": "m"},
        "materials": {"cfrp": {"E": spec.E, "nu": spec.nu, "rho": spec.rho}},
        "sections": tube_sections(spec, MEMBER_TAGS, "cfrp"),
        "supports": {"mount": {"nodes": "mount", "fix": "all"}},
    }
    if spec.fitting_mass > 0:
        doc["masses"] = {"fittings": {"nodes": "fittings", "mass": float(spec.fitting_mass)}}
    doc["joints"] = joints
    doc["analysis"] = {
        "modes": int(spec.modes),
        "reference": {"node": per * ref_module + ref_corner + 1, "direction": "uz"},
        "amplitude": float(spec.amplitude),
        "delta_sl": float(spec.delta_sl),
    }
    comment = (
        f"Deployable antenna of {n_mod} hexagonal truss modules, {2 * radius:g} m across each,"
        f" {depth:g} m deep;\nmodule-connection hinges ({spec.connection_clearance * 1e6:g} um"
        f" mean pin play) and rib hinges at the hubs ({spec.rib_clearance * 1e6:g} um).\n"
        "Written by jointnet.builders.antenna; SI units."
    )
    return mesh, toml_text(doc, comment)


def write_antenna(
    spec: AntennaSpec | None = None, directory: str | Path = ".", name: str = "antenna"
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` and ``<name>.toml`` of :func:`antenna` into ``directory``.

    Returns
    -------
    (model_path, mesh_path) : tuple of Path
    """
    mesh, toml = antenna(spec, name)
    return write_structure(mesh, toml, directory, name)
