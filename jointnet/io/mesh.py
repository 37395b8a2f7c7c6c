"""Read a beam mesh through meshio: nodes, line cells and their tags; split joint nodes.

Any format meshio reads works. What jointnet takes from the file:

- **Nodes**: all points, ordered by id. A node's *id* is the file's
  own node number for ASCII Gmsh files (2.2 and 4.x) and Abaqus ``.inp`` (read here,
  as meshio drops it); for other formats (and binary Gmsh) it is the node's 1-based
  position in the file, which is its number whenever the file numbers nodes 1..n.
- **Line cells**: ``line`` cells are beam elements; a ``line3`` cell (end, end, middle)
  is split into two elements through its middle node, so the mid node is kept and a
  curved member stays curved. Other cell types (surfaces, volumes) are ignored; a
  ``vertex`` cell only carries node tags.
- **Tags**, from every source meshio offers, merged:

  * an integer cell-data array (``gmsh:physical``, ``cell_tags``, ``medit:ref``,
    ``nastran:ref``, ``tag``, ``tags``, ``CellEntityIds`` -- the first present, or the
    one ``[mesh] tag_field`` names); integers are named by ``[mesh.tags]`` of the model
    file, else by the file's ``field_data`` (Gmsh physical names), else by the integer
    itself (``"3"``);
  * cell sets (Abaqus ``*ELSET``, Gmsh 4 physical groups);
  * point sets (Abaqus ``*NSET``) and tagged ``vertex`` cells (Gmsh physical points):
    these are *node tags*.

  A tagged line cell also tags its nodes (that node set is built after joint splitting,
  from the final elements, by :func:`jointnet.io.load`).
"""

from __future__ import annotations

import contextlib
import io
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.errors import InputError

__all__ = ["MeshData", "read_mesh", "split_node", "TAG_FIELDS"]

#: Cell-data arrays searched for integer tags, in this order.
TAG_FIELDS: tuple[str, ...] = (
    "gmsh:physical",
    "cell_tags",
    "medit:ref",
    "nastran:ref",
    "tag",
    "tags",
    "CellEntityIds",
)


@dataclass(frozen=True)
class MeshData:
    """What a mesh file holds, in metres, before the model file is applied.

    Attributes
    ----------
    file : Path
    points : ndarray of float, shape (n_points, 3)
        Coordinates, m (the file's length unit scaled).
    point_ids : ndarray of int, shape (n_points,)
        Node ids (1-based file positions).
    lines : ndarray of int, shape (n_lines, 2)
        Line cells as point-index pairs (``line3`` already split in two).
    line_ids : ndarray of int, shape (n_lines,)
        1-based number of the line cell among the file's line cells (the two halves
        of a ``line3`` share it).
    line_kind : ndarray of str, shape (n_lines,)
        ``"line"`` or ``"line3"``.
    line_sets : dict of str to ndarray of int
        Tag -> indices into ``lines``.
    point_sets : dict of str to ndarray of int
        Node tags from point sets and tagged vertex cells -> point indices.
    ignored : dict of str to int
        Cell types that were ignored and their counts.
    """

    file: Path
    points: np.ndarray
    point_ids: np.ndarray
    lines: np.ndarray
    line_ids: np.ndarray
    line_kind: np.ndarray
    line_sets: dict[str, np.ndarray] = field(default_factory=dict)
    point_sets: dict[str, np.ndarray] = field(default_factory=dict)
    ignored: dict[str, int] = field(default_factory=dict)

    @property
    def tags(self) -> list[str]:
        """All tag names, line tags first."""
        return list(self.line_sets) + [t for t in self.point_sets if t not in self.line_sets]


def _name_tags(
    values: np.ndarray, dim: int, tag_map: dict[int, str], field_data: dict, used_field: str | None
) -> list[str]:
    """Names of integer tags ``values`` of cells of dimension ``dim``."""
    by_dim: dict[tuple[int, int], str] = {}
    by_id: dict[int, str] = {}
    if used_field == "gmsh:physical" or field_data:
        for name, fd in field_data.items():
            arr = np.atleast_1d(np.asarray(fd))
            if arr.size >= 2:
                by_dim[(int(arr[0]), int(arr[1]))] = name
            elif arr.size == 1:
                by_id[int(arr[0])] = name
    names = []
    for v in values.tolist():
        v = int(v)
        if v in tag_map:
            names.append(tag_map[v])
        elif (v, dim) in by_dim:
            names.append(by_dim[(v, dim)])
        elif v in by_id:
            names.append(by_id[v])
        else:
            names.append(str(v))
    return names


def read_mesh(
    path: str | Path,
    *,
    length_scale: float = 1.0,
    tag_field: str | None = None,
    tag_names: dict[str, int] | None = None,
    model_file: str | None = None,
) -> MeshData:
    """Read the nodes, line cells and tags of a mesh file.

    Parameters
    ----------
    path : str or Path
        Mesh file in any format meshio reads (format from the suffix).
    length_scale : float
        Metres per coordinate unit of the file (1e-3 for a file in mm).
    tag_field : str, optional
        Cell-data array holding integer tags; default: the first of :data:`TAG_FIELDS`.
    tag_names : dict of str to int, optional
        Tag name -> integer, for files whose tags are bare integers.
    model_file : str, optional
        Model file that named this mesh, for messages.

    Returns
    -------
    MeshData

    Raises
    ------
    InputError
        Missing or unreadable file, no line cells, NaN/inf coordinates, a missing
        ``tag_field``.

    Notes
    -----
    Cost: reading is meshio's (linear in the file size); tag naming loops over the
    tagged cells in Python, O(n_cells).

    Examples
    --------
    >>> import meshio, numpy as np, tempfile, os
    >>> m = meshio.Mesh(np.eye(3), [("line", np.array([[0, 1], [1, 2]]))],
    ...                 cell_sets={"beam": [np.array([0, 1])]})
    >>> p = os.path.join(tempfile.mkdtemp(), "two.inp")
    >>> meshio.write(p, m)
    >>> read_mesh(p).line_sets["beam"].tolist()
    [0, 1]
    """
    path = Path(path)
    mesh = _read_file(path, model_file)
    points, point_ids = _points(mesh, path, length_scale)
    used_field = _tag_field(mesh, tag_field, model_file)
    tag_map = {v: k for k, v in (tag_names or {}).items()}
    cells = _line_cells(mesh, used_field, tag_map)
    set_lines, set_points = _cell_sets(mesh, cells.offsets)
    line_sets = _merged(cells.line_sets, set_lines)
    point_sets = _merged(cells.point_sets, set_points)
    if cells.n_lines == 0:
        found = ", ".join(sorted({cb.type for cb in mesh.cells})) or "none"
        raise InputError(
            f"no line cells (beam elements) in the mesh; cells: {found}", file=str(path)
        )
    lines = np.concatenate(cells.blocks)
    if lines.min() < 0 or lines.max() >= len(points):
        raise InputError("a line cell refers to a node that does not exist", file=str(path))
    pset = {k: np.unique(np.concatenate(v)) for k, v in point_sets.items()}
    # Order nodes by id so that every format gives the same model.
    perm = np.argsort(point_ids, kind="stable")
    if np.any(perm != np.arange(len(perm))):
        inv = np.empty_like(perm)
        inv[perm] = np.arange(len(perm))
        points, point_ids = points[perm], point_ids[perm]
        lines = inv[lines]
        pset = {k: np.unique(inv[v]) for k, v in pset.items()}
    return MeshData(
        file=path,
        points=points,
        point_ids=point_ids,
        lines=lines,
        line_ids=np.concatenate(cells.block_ids),
        line_kind=np.concatenate(cells.block_kind),
        line_sets={k: np.unique(np.concatenate(v)) for k, v in line_sets.items()},
        point_sets=pset,
        ignored=cells.ignored,
    )


def _read_file(path: Path, model_file: str | None) -> Any:
    """The meshio mesh of ``path`` (a missing or unreadable file is an InputError)."""
    import meshio

    if not path.is_file():
        raise InputError(f"mesh file not found: {path}", file=model_file, item="mesh.file")
    try:
        # meshio prints stray lines (and warnings) on some formats; keep stdout clean
        # for `--json` output.
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            return meshio.read(path)
    except Exception as exc:  # meshio raises many types (ReadError, KeyError, ValueError)
        raise InputError(f"meshio cannot read it: {exc}", file=str(path)) from None


def _points(mesh: Any, path: Path, length_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates (m, 3D, finite) and node ids of the file's points, in file order."""
    fname = str(path)
    points = np.asarray(mesh.points, dtype=float)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise InputError(f"points have shape {points.shape}, expected (n, 3)", file=fname)
    if points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    point_ids = _file_node_ids(path, len(points))
    bad = ~np.all(np.isfinite(points), axis=1)
    if np.any(bad):
        ids = point_ids[bad][:5].tolist()
        raise InputError(
            f"coordinates are NaN or infinite (first: {points[bad][0].tolist()})",
            file=fname,
            item=f"node {ids[0]}" if len(ids) == 1 else f"nodes {ids}",
        )
    return points * length_scale, point_ids


def _tag_field(mesh: Any, tag_field: str | None, model_file: str | None) -> str | None:
    """The cell-data array of integer tags: the one named, else the first of TAG_FIELDS."""
    if tag_field is None:
        return next((f for f in TAG_FIELDS if f in mesh.cell_data), None)
    if tag_field not in mesh.cell_data:
        known = ", ".join(mesh.cell_data) or "none"
        raise InputError(
            f"no cell-data array {tag_field!r} (arrays in the file: {known})",
            file=model_file,
            item="mesh.tag_field",
        )
    return tag_field


@dataclass(frozen=True)
class _Cells:
    """The line cells of the file's cell blocks and the tags of their cell data.

    ``offsets[ib]``: ``(first line index, lines per cell)`` of block ``ib``, None for a
    block that is not of line cells. The tags map a name to index arrays, one per block
    (concatenated at the end).
    """

    blocks: tuple[np.ndarray, ...]
    block_ids: tuple[np.ndarray, ...]
    block_kind: tuple[np.ndarray, ...]
    line_sets: dict[str, list[np.ndarray]]
    point_sets: dict[str, list[np.ndarray]]
    ignored: dict[str, int]
    offsets: tuple[tuple[int, int] | None, ...]
    n_lines: int


def _merged(a: dict[str, list[np.ndarray]], b: dict[str, list[np.ndarray]]):
    """Tag maps ``a`` and ``b`` merged (a's names first), as new lists."""
    out = {k: list(v) for k, v in a.items()}
    for k, v in b.items():
        out.setdefault(k, []).extend(v)
    return out


def _line_cells(mesh: Any, used_field: str | None, tag_map: dict[int, str]) -> _Cells:
    """Line cells (``line3`` split in two), their integer tags and the vertex tags."""
    field_data = dict(mesh.field_data)
    blocks: list[np.ndarray] = []
    block_ids: list[np.ndarray] = []
    block_kind: list[np.ndarray] = []
    line_sets: dict[str, list[np.ndarray]] = {}
    point_sets: dict[str, list[np.ndarray]] = {}
    ignored: dict[str, int] = {}
    offsets: list[tuple[int, int] | None] = []
    n_lines = 0
    n_cells_line = 0
    for ib, cb in enumerate(mesh.cells):
        data = np.asarray(cb.data, dtype=np.int64)
        tags_here = None
        if used_field is not None:
            tags_here = np.asarray(mesh.cell_data[used_field][ib]).reshape(-1)
        if cb.type == "line":
            elems = data
            ids = n_cells_line + 1 + np.arange(len(data))
            per_cell = 1
        elif cb.type == "line3":
            elems = np.empty((2 * len(data), 2), dtype=np.int64)
            elems[0::2] = data[:, [0, 2]]
            elems[1::2] = data[:, [2, 1]]
            ids = np.repeat(n_cells_line + 1 + np.arange(len(data)), 2)
            per_cell = 2
        elif cb.type == "vertex":
            offsets.append(None)
            if tags_here is not None:
                for name, idx in _group(_name_tags(tags_here, 0, tag_map, field_data, used_field)):
                    point_sets.setdefault(name, []).append(data[idx, 0])
            continue
        else:
            ignored[cb.type] = ignored.get(cb.type, 0) + len(data)
            offsets.append(None)
            continue
        offsets.append((n_lines, per_cell))
        blocks.append(elems)
        block_ids.append(ids)
        block_kind.append(np.full(len(elems), cb.type))
        if tags_here is not None:
            for name, idx in _group(_name_tags(tags_here, 1, tag_map, field_data, used_field)):
                line_sets.setdefault(name, []).append(_expand(n_lines, per_cell, idx))
        n_lines += len(elems)
        n_cells_line += len(data)
    return _Cells(
        tuple(blocks), tuple(block_ids), tuple(block_kind), line_sets, point_sets, ignored,
        tuple(offsets), n_lines,
    )  # fmt: skip


def _cell_sets(
    mesh: Any, offsets: tuple[tuple[int, int] | None, ...]
) -> tuple[dict[str, list[np.ndarray]], dict[str, list[np.ndarray]]]:
    """The file's named cell sets (line and vertex cells) and point sets, as tag maps."""
    line_sets: dict[str, list[np.ndarray]] = {}
    point_sets: dict[str, list[np.ndarray]] = {}
    for name, per_block in (mesh.cell_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        for ib, idx in enumerate(per_block):
            if idx is None or ib >= len(offsets):
                continue
            idx = np.asarray(idx, dtype=np.int64).reshape(-1)
            if idx.size == 0:
                continue
            off = offsets[ib]
            if off is None:
                cb = mesh.cells[ib]
                if cb.type == "vertex":
                    point_sets.setdefault(name, []).append(np.asarray(cb.data)[idx, 0])
                continue
            line_sets.setdefault(name, []).append(_expand(off[0], off[1], idx))
    for name, idx in (mesh.point_sets or {}).items():
        point_sets.setdefault(name, []).append(np.asarray(idx, dtype=np.int64).reshape(-1))
    return line_sets, point_sets


def _file_node_ids(path: Path, n_points: int) -> np.ndarray:
    """Node numbers as written in the file, in meshio's point order; else 1..n."""
    ids: list[int] | None = None
    suffix = path.suffix.lower()
    try:
        if suffix == ".msh":
            ids = _gmsh_node_ids(path)
        elif suffix == ".inp":
            ids = _abaqus_node_ids(path)
    except (ValueError, IndexError, UnicodeDecodeError, OSError):
        ids = None
    if ids is None or len(ids) != n_points or len(set(ids)) != n_points:
        return np.arange(1, n_points + 1)
    return np.array(ids, dtype=np.int64)


def _gmsh_node_ids(path: Path) -> list[int] | None:
    with open(path, encoding="utf-8") as fh:
        lines = iter(fh)
        version = None
        for line in lines:
            tok = line.strip()
            if tok == "$MeshFormat":
                head = next(lines).split()
                if head[1] != "0":  # binary: node tags not parsed here
                    return None
                version = head[0]
            elif tok == "$Nodes":
                break
        else:
            return None
        if version is None:
            return None
        if version.startswith("2"):
            n = int(next(lines))
            return [int(next(lines).split()[0]) for _ in range(n)]
        n_blocks = int(next(lines).split()[0])
        ids: list[int] = []
        for _ in range(n_blocks):
            head = next(lines).split()
            n = int(head[3])  # one coordinate line per node, parametric or not
            block = [int(next(lines)) for _ in range(n)]
            for _ in range(n):
                next(lines)
            ids.extend(block)
        return ids


def _abaqus_node_ids(path: Path) -> list[int] | None:
    ids: list[int] = []
    in_nodes = False
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            tok = line.strip()
            if not tok or tok.startswith("**"):
                continue
            if tok.startswith("*"):
                kw = tok.split(",")[0].strip().upper()
                in_nodes = kw == "*NODE"
                continue
            if in_nodes:
                ids.append(int(tok.split(",")[0]))
    return ids or None


def _group(names: list[str]) -> list[tuple[str, np.ndarray]]:
    """Group positions by name: [(name, positions)], in first-seen order."""
    out: dict[str, list[int]] = {}
    for i, n in enumerate(names):
        out.setdefault(n, []).append(i)
    return [(k, np.array(v, dtype=np.int64)) for k, v in out.items()]


def _expand(offset: int, per_cell: int, idx: np.ndarray) -> np.ndarray:
    """Element indices of cells ``idx`` of a block starting at element ``offset``."""
    if per_cell == 1:
        return offset + idx
    return (offset + per_cell * idx[:, None] + np.arange(per_cell)).reshape(-1)


def split_node(incident: np.ndarray, element_section: np.ndarray, rule: str) -> list[np.ndarray]:
    """Partition the elements meeting at a joint node into the sides of the joint.

    Parameters
    ----------
    incident : ndarray of int, shape (k,)
        Indices of the beam elements that use the node, ascending.
    element_section : ndarray of int, shape (k,)
        Section index of each of those elements.
    rule : {"element", "tag"}
        ``"element"``: every element is its own group; ``"tag"``: the elements of one
        section form one group. Groups are ordered by their lowest element index.

    Returns
    -------
    list of ndarray of int
        The element groups. :func:`jointnet.io.load` keeps the first group on the
        original node and moves every other group to a copy of the node joined to the
        original by one joint (at a supported node every group moves to a copy and the
        original stays as the ground).

    Notes
    -----
    Cost: O(k^2) for the tag rule, O(k) otherwise (k is a handful at a joint).

    Examples
    --------
    >>> [g.tolist() for g in split_node(np.array([3, 4, 9]), np.array([0, 1, 0]), "tag")]
    [[3, 9], [4]]
    """
    incident = np.asarray(incident)
    element_section = np.asarray(element_section)
    if rule == "tag":
        order: list[int] = []
        for t in element_section.tolist():
            if t not in order:
                order.append(t)
        return [incident[element_section == t] for t in order]
    return [incident[i : i + 1] for i in range(len(incident))]
