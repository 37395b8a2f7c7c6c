"""Shared output of the structure builders: a Gmsh 4.1 mesh and the model-file text.

A builder returns ``(mesh, toml_text)``: a :class:`meshio.Mesh` of ``line`` cells (beam
members and two-node joint cells, one cell block per physical group) and ``vertex``
cells (node sets), plus the text of the model file that names the mesh. This module

- builds that mesh from plain arrays (:func:`line_mesh`),
- turns a nested dict into TOML text (:func:`toml_text`; ``tomllib`` only reads),
- writes both files atomically (:func:`write_structure`).

The mesh is written as ASCII Gmsh 4.1 by :func:`msh41_text`, laid out as Gmsh itself
would lay it out: one point entity per tagged node (carrying every physical group the
node is in), one curve entity per cell block. meshio's own 4.1 writer needs one node
entity per cell block, which a mesh whose every node is shared by several groups
cannot give; meshio reads the file written here (checked in ``tests/test_builders.py``).
Node ``i`` of the mesh has Gmsh node tag ``i + 1``, so a model file can name it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from jointnet._atomic import write_text
from jointnet.errors import InputError

__all__ = ["line_mesh", "msh41_text", "toml_text", "write_structure", "spread", "subdivide"]


def spread(n: int, width: float) -> np.ndarray:
    """Deterministic factors in ``[1 - width, 1 + width]``, evenly filled (golden ratio).

    Used to give the joints of a builder different clearances, so that they switch at
    different amplitudes, without random numbers.

    Parameters
    ----------
    n : int
        Number of factors.
    width : float
        Half width of the interval, ``0 <= width < 1``.

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> spread(3, 0.5).round(3).tolist()
    [1.0, 0.618, 1.236]
    """
    golden = (math.sqrt(5.0) - 1.0) / 2.0
    frac = (np.arange(n) * golden) % 1.0
    # Start at the centre of the interval: frac 0 -> factor 1.
    return 1.0 + width * (2.0 * ((frac + 0.5) % 1.0) - 1.0)


def check_positive(spec: Any, names: Iterable[str]) -> None:
    """Raise :class:`InputError` (``item`` = the name) at the first of ``names`` not > 0.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> check_positive(SimpleNamespace(E=71e9, rho=0.0), ("E", "rho"))
    Traceback (most recent call last):
    ...
    jointnet.errors.InputError: rho: must be positive
    """
    for name in names:
        if not float(getattr(spec, name)) > 0:
            raise InputError("must be positive", item=name)


def check_tubes(spec: Any, names: Iterable[str]) -> None:
    """Raise :class:`InputError` at the first tube section of ``names`` whose wall is not
    in ``(0, outer_diameter / 2)``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from jointnet.builders.mast import Tube
    >>> check_tubes(SimpleNamespace(rib=Tube(0.020, 0.001)), ("rib",))  # 1 mm wall: fine
    """
    for name in names:
        tube = getattr(spec, name)
        if not 0 < tube.wall < tube.outer_diameter / 2:
            raise InputError("need 0 < wall < outer_diameter / 2", item=name)


def check_decay_options(spec: Any) -> None:
    """Check a builder's ``amplitude`` (> 0), ``delta_sl`` and ``clearance_spread``
    (both in ``[0, 1)``), in that order; raise :class:`InputError` at the first bad one.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> check_decay_options(SimpleNamespace(amplitude=5e-3, delta_sl=0.01, clearance_spread=0.5))
    """
    if not float(spec.amplitude) > 0:
        raise InputError("must be positive", item="amplitude")
    if not 0 <= spec.delta_sl < 1:
        raise InputError("must be in [0, 1)", item="delta_sl")
    if not 0 <= spec.clearance_spread < 1:
        raise InputError("must be in [0, 1)", item="clearance_spread")


def clearance_pin(
    eps: float, axis: np.ndarray, free: list[str], restitution: float, mu: float
) -> dict[str, Any]:
    """Model-file table of a ``type = "clearance"`` pin joint with clearance in u1, u2.

    Parameters
    ----------
    eps : float
        Half clearance, m.
    axis : ndarray, shape (3,)
        Pin axis (the joint's e3), unit vector; written rounded to 12 decimals.
    free : list of str
        ``free_dofs`` of the joint (e.g. ``["r3"]`` for a pin free to rotate).
    restitution, mu : float
        Coefficient of restitution ``e`` (-) and friction coefficient (-).

    Examples
    --------
    >>> clearance_pin(25e-6, np.array([0.0, 0.0, 1.0]), [], 0.2, 0.3)["clearance"]
    2.5e-05
    """
    return {
        "type": "clearance",
        "axis": [round(float(v), 12) for v in axis],
        "free_dofs": free,
        "clearance_dofs": ["u1", "u2"],
        "clearance": float(eps),
        "e": float(restitution),
        "mu": float(mu),
    }


def tube_sections(
    spec: Any, tags: Iterable[str], material: str,
    orientation: Mapping[str, Iterable[float]] | None = None,
) -> dict[str, dict[str, Any]]:
    """The model file's ``[sections]`` tables of round tubes: one per member tag, its
    ``outer_diameter`` and ``wall`` (m) from ``getattr(spec, tag)``, with the section's
    ``orientation`` vector where ``orientation`` gives one for the tag.

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> tube_sections(NS(strut=NS(outer_diameter=0.02, wall=1e-3)), ["strut"], "al")
    {'strut': {'material': 'al', 'shape': 'tube', 'outer_diameter': 0.02, 'wall': 0.001}}
    """
    out: dict[str, dict[str, Any]] = {}
    for tag in tags:
        tube = getattr(spec, tag)
        table = {"material": material, "shape": "tube", "outer_diameter": tube.outer_diameter,
                 "wall": tube.wall}  # fmt: skip
        if orientation is not None and tag in orientation:
            table["orientation"] = list(orientation[tag])
        out[tag] = table
    return out


def subdivide(
    points: np.ndarray, members: np.ndarray, k: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split every member (a straight point pair) into ``k`` equal two-node elements.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        End points, m.
    members : ndarray of int, shape (n_members, 2)
        Point indices of the two ends of each member.
    k : int
        Elements per member, >= 1.

    Returns
    -------
    nodes : ndarray, shape (n + n_members (k - 1), 3)
        ``points`` followed by the interior nodes, member by member.
    elements : ndarray of int, shape (n_members k, 2)
        Member by member, from the member's first end to its second.
    element_member : ndarray of int, shape (n_members k,)
        Index of the member of each element.

    Examples
    --------
    >>> nodes, elems, _ = subdivide(np.array([[0.0, 0, 0], [1, 0, 0]]), np.array([[0, 1]]), 2)
    >>> nodes[2].tolist(), elems.tolist()
    ([0.5, 0.0, 0.0], [[0, 2], [2, 1]])
    """
    points = np.asarray(points, dtype=float)
    members = np.asarray(members, dtype=np.int64).reshape(-1, 2)
    n_m, n_p = members.shape[0], points.shape[0]
    s = np.arange(1, k) / k
    interior = (
        points[members[:, 0], None, :] * (1 - s)[None, :, None]
        + points[members[:, 1], None, :] * s[None, :, None]
    ).reshape(-1, 3)
    chain = np.empty((n_m, k + 1), dtype=np.int64)
    chain[:, 0], chain[:, -1] = members[:, 0], members[:, 1]
    chain[:, 1:-1] = n_p + np.arange(n_m * (k - 1)).reshape(n_m, k - 1)
    elements = np.stack([chain[:, :-1], chain[:, 1:]], axis=-1).reshape(-1, 2)
    return np.concatenate([points, interior]), elements, np.repeat(np.arange(n_m), k)


def line_mesh(
    points: np.ndarray,
    line_groups: Mapping[str, np.ndarray],
    node_groups: Mapping[str, npt.ArrayLike] | None = None,
) -> Any:
    """A meshio mesh with one ``line`` block per group and one ``vertex`` block per node set.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        Coordinates, m.
    line_groups : mapping of str to ndarray of int, shape (k, 2)
        Physical group name -> two-node cells (point indices), in the order written.
    node_groups : mapping of str to array_like of int, shape (k,), optional
        Physical group name -> point indices.

    Returns
    -------
    meshio.Mesh
        ``cell_data["gmsh:physical"]`` and ``field_data`` (``name -> [tag, dim]``) set;
        physical tags are 1, 2, ... over line groups then node groups.

    Examples
    --------
    >>> m = line_mesh(np.eye(3), {"beam": np.array([[0, 1], [1, 2]])}, {"base": np.array([0])})
    >>> [c.type for c in m.cells], m.field_data["base"].tolist()
    (['line', 'vertex'], [2, 0])
    """
    import meshio

    node_groups = dict(node_groups or {})
    cells, phys, field = [], [], {}
    tag = 0
    for name, lines in line_groups.items():
        tag += 1
        arr = np.asarray(lines, dtype=np.int64).reshape(-1, 2)
        cells.append(("line", arr))
        phys.append(np.full(len(arr), tag, dtype=np.int64))
        field[name] = np.array([tag, 1])
    for name, nodes in node_groups.items():
        tag += 1
        arr = np.asarray(nodes, dtype=np.int64).reshape(-1, 1)
        cells.append(("vertex", arr))
        phys.append(np.full(len(arr), tag, dtype=np.int64))
        field[name] = np.array([tag, 0])
    return meshio.Mesh(
        np.asarray(points, dtype=float),
        cells,
        cell_data={"gmsh:physical": phys},
        field_data=field,
    )


def msh41_text(mesh: Any) -> str:
    """ASCII Gmsh 4.1 text of a mesh of ``line`` and ``vertex`` cells with physical groups.

    Parameters
    ----------
    mesh : meshio.Mesh
        As made by :func:`line_mesh`: every cell block uniformly tagged through
        ``cell_data["gmsh:physical"]``, names in ``field_data``.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        A cell type other than ``line`` and ``vertex``, or a point used by no cell.

    Notes
    -----
    Cost: O(n_points + n_cells), one Python line per node and per cell.
    """
    points = np.asarray(mesh.points, dtype=float)
    n = points.shape[0]
    phys = mesh.cell_data.get("gmsh:physical")
    names = {int(v[0]): (name, int(v[1])) for name, v in mesh.field_data.items()}

    # Point entities: one per tagged node, carrying all of its physical groups.
    point_phys: dict[int, list[int]] = {}
    curves: list[tuple[int, np.ndarray]] = []  # (physical tag, cells)
    for ib, block in enumerate(mesh.cells):
        tag = int(phys[ib][0]) if phys is not None and len(phys[ib]) else 0
        data = np.asarray(block.data, dtype=np.int64)
        if block.type == "vertex":
            for p in data[:, 0].tolist():
                point_phys.setdefault(p, []).append(tag)
        elif block.type == "line":
            curves.append((tag, data))
        else:
            raise ValueError(f"cell type {block.type!r}: only line and vertex cells are written")
    point_entity = {p: k + 1 for k, p in enumerate(sorted(point_phys))}

    out = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat"]
    if names:
        out += ["$PhysicalNames", str(len(names))]
        out += [f'{dim} {tag} "{name}"' for tag, (name, dim) in sorted(names.items())]
        out.append("$EndPhysicalNames")

    def fmt(values: Any) -> str:
        return " ".join(repr(float(v)) for v in values)

    out += ["$Entities", f"{len(point_entity)} {len(curves)} 0 0"]
    for p, e in point_entity.items():
        tags = sorted(set(point_phys[p]) - {0})
        out.append(f"{e} {fmt(points[p])} {len(tags)} " + " ".join(map(str, tags)))
    for c, (tag, data) in enumerate(curves):
        used = points[np.unique(data)]
        box = fmt(np.concatenate([used.min(axis=0), used.max(axis=0)]))
        out.append(f"{c + 1} {box} {1 if tag else 0}{f' {tag}' if tag else ''} 0")
    out.append("$EndEntities")

    # Every other node is listed under the first curve that uses it.
    owner = np.full(n, -1, dtype=np.int64)
    for c in range(len(curves) - 1, -1, -1):
        owner[curves[c][1].ravel()] = c
    in_point = np.zeros(n, dtype=bool)
    in_point[list(point_entity)] = True
    if np.any((owner < 0) & ~in_point):
        raise ValueError("a point is used by no cell")
    blocks = [(0, e, np.array([p])) for p, e in point_entity.items()]
    for c in range(len(curves)):
        idx = np.flatnonzero((owner == c) & ~in_point)
        if idx.size:
            blocks.append((1, c + 1, idx))
    out += ["$Nodes", f"{len(blocks)} {n} 1 {n}"]
    for dim, ent, idx in blocks:
        out.append(f"{dim} {ent} 0 {idx.size}")
        out += [str(i + 1) for i in idx.tolist()]
        out += [fmt(points[i]) for i in idx.tolist()]
    out.append("$EndNodes")

    n_cells = sum(len(d) for _, d in curves) + len(point_entity)
    out += ["$Elements", f"{len(curves) + len(point_entity)} {n_cells} 1 {n_cells}"]
    next_tag = 1
    for c, (_, data) in enumerate(curves):
        out.append(f"1 {c + 1} 1 {len(data)}")
        for a, b in (data + 1).tolist():
            out.append(f"{next_tag} {a} {b}")
            next_tag += 1
    for p, e in point_entity.items():
        out += [f"0 {e} 15 1", f"{next_tag} {p + 1}"]
        next_tag += 1
    out += ["$EndElements", ""]
    return "\n".join(out)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool | np.bool_):
        return "true" if v else "false"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        x = float(v)
        if not math.isfinite(x):
            raise ValueError(f"not a finite number: {x}")
        return repr(x)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple | np.ndarray):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def toml_text(doc: Mapping[str, Any], comment: str = "") -> str:
    """TOML text of a nested dict: scalars first, then one ``[a.b]`` table per sub-dict.

    A mapping value is a sub-table, except under the keys of :data:`INLINE`
    (``reference``), which are written as inline tables.

    Parameters
    ----------
    doc : mapping
        Top-level keys -> scalars, lists or mappings (tables).
    comment : str
        Lines written first as ``#`` comments.

    Returns
    -------
    str

    Examples
    --------
    >>> print(toml_text({"title": "x", "mesh": {"file": "a.msh"}}), end="")
    title = "x"
    <BLANKLINE>
    [mesh]
    file = "a.msh"
    """
    lines = [f"# {c}".rstrip() for c in comment.splitlines()] if comment else []

    def emit(table: Mapping[str, Any], path: str) -> None:
        scalars = {k: v for k, v in table.items() if not _is_table(k, v)}
        subs = {k: v for k, v in table.items() if _is_table(k, v)}
        if path and (scalars or not subs):
            lines.append("")
            lines.append(f"[{path}]")
        for k, v in scalars.items():
            lines.append(f"{k} = {_toml_value(v)}")
        for k, v in subs.items():
            emit(v, f"{path}.{k}" if path else k)

    emit(doc, "")
    return "\n".join(lines).lstrip("\n") + "\n"


#: Keys whose dict values are written inline, not as sub-tables.
INLINE = ("reference",)


def _is_table(key: str, value: Any) -> bool:
    return isinstance(value, Mapping) and key not in INLINE


def write_structure(
    mesh: Any, toml: str, directory: str | os.PathLike[str], name: str
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` (Gmsh 4.1 ASCII) and ``<name>.toml`` into ``directory``.

    Both go through :func:`jointnet._atomic.write_text`; the mesh first, so that a model
    file on disk always has its mesh.

    Parameters
    ----------
    mesh : meshio.Mesh
    toml : str
        Model-file text; its ``[mesh] file`` must be ``<name>.msh``.
    directory : str or Path
        Created if missing.
    name : str
        Stem of both files.

    Returns
    -------
    (model_path, mesh_path) : tuple of Path
    """
    out = Path(directory)
    mesh_path = write_text(out / f"{name}.msh", msh41_text(mesh))
    model_path = write_text(out / f"{name}.toml", toml)
    return model_path, mesh_path
