"""``jointnet.load``: model file + mesh file -> a validated :class:`~jointnet.model.Model`.

The rules applied here (documented for users in ``docs/model-file.md``):

- Every line cell must be either a beam (its tags name exactly one ``[sections]``
  entry) or a joint (its tag names a ``[joints]`` entry); every section and joint
  name must be a tag of the mesh file.
- A joint on a **node tag** splits the node: the beam elements meeting there are
  partitioned (``split = "element"``: one group per element; ``"tag"``: one group per
  section), ordered by their lowest element index. The first group keeps the original
  node; each further group gets a copy of the node, joined to the original by one joint
  (node_a = original, node_b = copy). If the node carries a support, the original stays
  alone as the ground and every group gets a copy joined to it. So two members meeting
  at a pin give one joint (the paper's configuration 2), a supported root node tagged
  with a joint gives the member-to-ground joint of configuration 1.
- A joint on a **two-node line cell** joins its two nodes (node_a = first, node_b =
  second; they may coincide). Each end must be used by a beam element or carry a
  support.
- Nodes used by no beam element and no joint are dropped (their ids are then unknown
  to the model); a support, mass or reference on such a node is an error.
- Copies made by splitting get new ids after the largest id of the file, in order.
- Joint frame: e3 = the type's axis; e1 = the direction from node_a to node_b when
  they are apart, else the direction of the lowest-numbered element at node_a pointing
  into the joint (or of the one at node_b pointing away from it), made orthogonal to
  e3; e2 = e3 x e1. Where that direction is parallel to the axis the global axis least
  aligned with e3 is used.
- Gravity needs a support (a free-free structure has no weight to carry); a structure
  without supports is legal (a spacecraft in orbit) and only reported by ``check``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from jointnet.errors import InputError, did_you_mean
from jointnet.io.mesh import MeshData, read_mesh, split_node
from jointnet.io.model_file import ModelSettings, NodeSpec, read_model_file
from jointnet.model import (
    Analysis,
    Joint,
    Model,
    PointMass,
    Reference,
    Section,
    Support,
    frozen_array,
)

__all__ = ["load", "build_model"]


def load(path: str | Path) -> Model:
    """Read a model file and its mesh into a validated :class:`~jointnet.model.Model`.

    Parameters
    ----------
    path : str or Path
        The TOML model file (see ``docs/model-file.md``).

    Returns
    -------
    Model
        SI units, read-only arrays, node indices 0..n-1 in file order with split-off
        joint copies appended.

    Raises
    ------
    InputError
        Any problem in either file; the message names the file, the item and what is
        wrong.

    Notes
    -----
    Cost: O(n_nodes + n_elements) in numpy apart from meshio's reading and a Python
    loop over joints and split nodes.

    Examples
    --------
    >>> import jointnet
    >>> m = jointnet.load("model.toml")  # doctest: +SKIP
    >>> m.n_nodes  # doctest: +SKIP
    12
    """
    settings = read_model_file(path)
    mesh = read_mesh(
        settings.mesh.file,
        length_scale=settings.mesh.length_scale,
        tag_field=settings.mesh.tag_field,
        tag_names=settings.mesh.tags,
        model_file=str(settings.path),
    )
    model = build_model(settings, mesh)
    from jointnet.plausibility import check_model

    check_model(model, unit=settings.mesh.length_unit)
    return model


@dataclass
class _Err:
    model_file: str
    mesh_file: str

    def model(self, item: str, message: str) -> InputError:
        return InputError(message, file=self.model_file, item=item)

    def mesh(self, item: str, message: str) -> InputError:
        return InputError(message, file=self.mesh_file, item=item)


def _hint(name: str, known: list[str]) -> str:
    hint = did_you_mean(name, known)
    listed = ", ".join(known[:20]) + (", ..." if len(known) > 20 else "")
    return f"{hint} (tags in the mesh: {listed or 'none'})"


@dataclass(frozen=True)
class _Lines:
    """The line cells classified: the section (``sec_of``) or joint type
    (``joint_of_line``) of each, -1 for none; the joint types on node tags."""

    sections: tuple[Section, ...]
    sec_of: np.ndarray
    jt_names: tuple[str, ...]
    joint_of_line: np.ndarray
    node_joint_types: tuple[str, ...]


@dataclass(frozen=True)
class _Beams:
    """The beam elements on the file's node indices, with their sections and ids."""

    elements: np.ndarray
    element_section: np.ndarray
    element_ids: np.ndarray
    line_index: np.ndarray


@dataclass(frozen=True)
class _Anchors:
    """Supports, masses and the reference on the file's node indices."""

    support_nodes: tuple[np.ndarray, ...]
    mass_nodes: tuple[np.ndarray, ...]
    ref_index: int | None
    grounded: np.ndarray


@dataclass(frozen=True)
class _Nodes:
    """The nodes after the joints on node tags are split: the file's nodes and the
    copies (appended), the elements on them and every joint as ``(a, b, type)``."""

    points: np.ndarray
    point_ids: np.ndarray
    grounded: np.ndarray
    elements: np.ndarray
    joint_pairs: tuple[tuple[int, int, str], ...]


def build_model(settings: ModelSettings, mesh: MeshData) -> Model:
    """Apply validated settings to a read mesh; see the module notes for the rules.

    The stages, each a function of this module: the line cells classified
    (:func:`_classify_lines`), the beam elements (:func:`_beam_elements`), supports,
    masses and the reference on nodes (:func:`_anchors`), the joints of two-node cells
    (:func:`_cell_joints`) and of node tags, whose nodes are split
    (:func:`_split_joint_nodes`), the unused nodes dropped (:func:`_used_nodes`), the
    joints' frames (:func:`_joints`), the node tags on the final indices
    (:func:`_node_tags`) and the checks across tables (:func:`_cross_checks`).
    """
    err = _Err(str(settings.path), str(mesh.file))
    lines = _classify_lines(settings, mesh, err)
    beams = _beam_elements(mesh, lines, err)
    anchors = _anchors(settings, mesh, lines, err)
    cell_pairs = _cell_joints(mesh, lines, err)
    nodes = _split_joint_nodes(settings, mesh, lines, beams, anchors, cell_pairs, err)
    used, new_index = _used_nodes(nodes, err)

    def remap(idx: np.ndarray, item: str) -> np.ndarray:
        bad = idx[~used[idx]]
        if bad.size:
            raise err.model(
                item,
                f"node {nodes.point_ids[bad[0]]} is used by no element or joint "
                f"({bad.size} such node{'s' if bad.size > 1 else ''})",
            )
        return frozen_array(new_index[idx], dtype=np.int64)

    supports = tuple(
        Support(name=s.name, nodes=remap(idx, f"supports.{s.name}.nodes"), fixed=s.fixed)
        for s, idx in zip(settings.supports, anchors.support_nodes, strict=True)
    )
    masses = tuple(
        PointMass(
            name=m.name, nodes=remap(idx, f"masses.{m.name}.nodes"), mass=m.mass,
            inertia=m.inertia,
        )
        for m, idx in zip(settings.masses, anchors.mass_nodes, strict=True)
    )  # fmt: skip
    an = settings.analysis
    reference = None
    if anchors.ref_index is not None:
        r = remap(np.array([anchors.ref_index]), "analysis.reference.node")
        # the parser sets the reference direction whenever it sets the node
        assert an.reference_dof is not None
        reference = Reference(node=int(r[0]), dof=int(an.reference_dof))

    nodes_si = nodes.points[used]
    elements = new_index[nodes.elements]
    node_ids = nodes.point_ids[used]
    joints = _joints(settings, nodes_si, node_ids, elements, nodes.joint_pairs, new_index)
    node_tags = _node_tags(mesh, lines, beams, elements, joints, new_index)
    _cross_checks(settings, lines, beams, nodes_si, node_ids, elements, joints, supports, err)
    analysis = Analysis(
        modes=an.modes,
        reference=reference,
        decay_modes=an.decay_modes,
        amplitude=an.amplitude,
        cycles=an.cycles,
        amplitude_floor=an.amplitude_floor,
        gravity=an.gravity,
        delta_sl=an.delta_sl,
        impact_calibration=an.impact_calibration,
        impact_law=an.impact_law,
        lumped_mass=an.lumped_mass,
        shear_deformation=an.shear_deformation,
    )
    return Model(
        nodes=frozen_array(nodes_si),
        node_ids=frozen_array(node_ids, dtype=np.int64),
        elements=frozen_array(elements, dtype=np.int64),
        element_section=frozen_array(beams.element_section, dtype=np.int64),
        sections=lines.sections,
        materials=dict(settings.materials),
        supports=supports,
        masses=masses,
        joint_types=dict(settings.joint_types),
        joints=tuple(joints),
        analysis=analysis,
        node_tags=node_tags,
        source=settings.path.resolve(),
        element_ids=frozen_array(beams.element_ids, dtype=np.int64),
        title=settings.title,
        length_unit=settings.mesh.length_unit,
    )


def _classify_lines(settings: ModelSettings, mesh: MeshData, err: _Err) -> _Lines:
    """Each line cell a beam (its tag names a section) or a joint (a joint type)."""
    n_lines = len(mesh.lines)
    tags = mesh.tags
    sections = list(settings.sections.values())
    sec_of = np.full(n_lines, -1, dtype=np.int64)
    for k, sec in enumerate(sections):
        if sec.name not in mesh.line_sets:
            if sec.name in mesh.point_sets:
                why = f"is a node tag in {mesh.file.name}, not a tag of line cells"
            else:
                why = f"no line cells in {mesh.file.name} carry this tag" + _hint(sec.name, tags)
            raise err.model(f"sections.{sec.name}", why)
        idx = mesh.line_sets[sec.name]
        clash = idx[sec_of[idx] >= 0]
        if clash.size:
            other = sections[sec_of[clash[0]]].name
            raise err.mesh(
                f"line cell {mesh.line_ids[clash[0]]}",
                f"tagged with two sections, {other!r} and {sec.name!r}",
            )
        sec_of[idx] = k

    jt_names = list(settings.joint_types)
    joint_of_line = np.full(n_lines, -1, dtype=np.int64)
    node_joint_types: list[str] = []
    for k, name in enumerate(jt_names):
        if name in mesh.line_sets:
            idx = mesh.line_sets[name]
            both = idx[(sec_of[idx] >= 0) | (joint_of_line[idx] >= 0)]
            if both.size:
                raise err.mesh(
                    f"line cell {mesh.line_ids[both[0]]}",
                    f"tagged both as joint {name!r} and as a section or another joint",
                )
            joint_of_line[idx] = k
        elif name in mesh.point_sets:
            node_joint_types.append(name)
        else:
            why = f"no cells or nodes in {mesh.file.name} carry this tag" + _hint(name, tags)
            raise err.model(f"joints.{name}", why)
    return _Lines(tuple(sections), sec_of, tuple(jt_names), joint_of_line, tuple(node_joint_types))


def _beam_elements(mesh: MeshData, lines: _Lines, err: _Err) -> _Beams:
    """The beam elements: every line cell has a section or a joint, none has zero length."""
    sec_of, joint_of_line = lines.sec_of, lines.joint_of_line
    orphan = np.flatnonzero((sec_of < 0) & (joint_of_line < 0))
    if orphan.size:
        i = int(orphan[0])
        its = [t for t, idx in mesh.line_sets.items() if np.isin(i, idx)]
        a, b = mesh.point_ids[mesh.lines[i]].tolist()
        what = f"its tags {its} name no [sections] entry" if its else "it has no tag"
        more = f" ({orphan.size} such cells)" if orphan.size > 1 else ""
        raise err.mesh(
            f"line cell {mesh.line_ids[i]} (nodes {a}-{b})", f"has no section: {what}{more}"
        )
    is_beam = sec_of >= 0
    if not is_beam.any():
        raise err.model(
            "sections", f"no beam elements: no line cell of {mesh.file.name} has a section"
        )
    elements = mesh.lines[is_beam].copy()
    element_ids = mesh.line_ids[is_beam]
    points, point_ids = mesh.points, mesh.point_ids
    lengths = np.linalg.norm(points[elements[:, 1]] - points[elements[:, 0]], axis=1)
    span = float(np.ptp(points[np.unique(elements)], axis=0).max()) if len(elements) else 0.0
    short = np.flatnonzero(lengths <= 1e-12 * max(span, 1e-300))
    if short.size:
        i = int(short[0])
        a, b = point_ids[elements[i]].tolist()
        raise err.mesh(f"line cell {element_ids[i]} (nodes {a}-{b})", "has zero length")
    return _Beams(elements, sec_of[is_beam], element_ids, np.flatnonzero(is_beam))


class _Resolver:
    """Node specs (a tag of nodes or of line cells, or node ids) -> file node indices."""

    def __init__(self, mesh: MeshData, err: _Err):
        self.mesh, self.err = mesh, err
        self.id_to_index = {int(v): i for i, v in enumerate(mesh.point_ids.tolist())}
        self.line_node_sets = {
            t: np.unique(mesh.lines[idx]) for t, idx in mesh.line_sets.items() if idx.size
        }

    def __call__(self, spec: NodeSpec, item: str) -> np.ndarray:
        mesh = self.mesh
        if spec.tag is not None:
            if spec.tag in mesh.point_sets:
                return mesh.point_sets[spec.tag]
            if spec.tag in self.line_node_sets:
                return self.line_node_sets[spec.tag]
            raise self.err.model(
                item, f"node tag {spec.tag!r} not found" + _hint(spec.tag, mesh.tags)
            )
        out = []
        for nid in spec.ids:
            if nid not in self.id_to_index:
                raise self.err.model(
                    item,
                    f"node id {nid} is not in {mesh.file.name} "
                    f"(ids {int(mesh.point_ids.min())}..{int(mesh.point_ids.max())})",
                )
            out.append(self.id_to_index[nid])
        return np.unique(np.array(out, dtype=np.int64))


def _anchors(settings: ModelSettings, mesh: MeshData, lines: _Lines, err: _Err) -> _Anchors:
    """Supports (their ``joint_nodes`` rule applied), masses and the reference on nodes."""
    resolve = _Resolver(mesh, err)
    point_ids = mesh.point_ids
    support_nodes = [resolve(s.nodes, f"supports.{s.name}.nodes") for s in settings.supports]
    # A support on a node that a joint tag splits would ground every member there and
    # turn the joint into member-to-ground joints: never silently (docs/model-file.md).
    joint_node_of: dict[int, str] = {}
    for name in lines.node_joint_types:
        for p in mesh.point_sets[name].tolist():
            joint_node_of.setdefault(int(p), name)
    # the two end nodes of each joint cell (a two-node joint element) too
    for li in np.flatnonzero(lines.joint_of_line >= 0).tolist():
        for p in mesh.lines[li].tolist():
            joint_node_of.setdefault(int(p), lines.jt_names[int(lines.joint_of_line[li])])
    for k, s in enumerate(settings.supports):
        nodes = support_nodes[k]
        hit = [int(p) for p in nodes.tolist() if int(p) in joint_node_of]
        rule = s.joint_nodes
        if rule == "auto":
            # nodes named one by one (a node tag, ids) are grounded as documented; a tag
            # of line cells names them only in passing
            on_lines = s.nodes.tag is not None and s.nodes.tag not in mesh.point_sets
            rule = "error" if on_lines else "ground"
        if not hit or rule == "ground":
            continue
        if rule == "exclude":
            nodes = np.setdiff1d(nodes, np.array(hit, dtype=nodes.dtype))
            if not nodes.size:
                raise err.model(
                    f"supports.{s.name}.nodes",
                    'has only joint nodes, and joint_nodes = "exclude" leaves none',
                )
            support_nodes[k] = nodes
            continue
        p = hit[0]
        more = f" and {len(hit) - 1} more joint nodes" if len(hit) > 1 else ""
        raise err.model(
            f"supports.{s.name}.nodes",
            f"tag {s.nodes.tag!r} of line cells includes node {int(point_ids[p])} of joint "
            f"{joint_node_of[p]!r}{more}: a support there grounds the joint "
            "(member-to-ground joints); set joint_nodes = 'exclude' to leave the joint "
            "nodes free or 'ground' to ground them",
        )
    mass_nodes = [resolve(m.nodes, f"masses.{m.name}.nodes") for m in settings.masses]
    grounded = np.zeros(len(mesh.points), dtype=bool)
    for nodes in support_nodes:
        grounded[nodes] = True
    an = settings.analysis
    ref_index: int | None = None
    if an.reference_node is not None:
        ref = resolve(an.reference_node, "analysis.reference.node")
        if ref.size != 1:
            raise err.model(
                "analysis.reference.node", f"tag names {ref.size} nodes; give a single node"
            )
        ref_index = int(ref[0])
    return _Anchors(tuple(support_nodes), tuple(mass_nodes), ref_index, grounded)


def _cell_joints(mesh: MeshData, lines: _Lines, err: _Err) -> list[tuple[int, int, str]]:
    """The joints of two-node line cells, ``(a, b, type)`` on file node indices."""
    pairs: list[tuple[int, int, str]] = []
    for i in np.flatnonzero(lines.joint_of_line >= 0).tolist():
        name = lines.jt_names[lines.joint_of_line[i]]
        if mesh.line_kind[i] != "line":
            raise err.mesh(
                f"line cell {mesh.line_ids[i]}", f"joint {name!r} must be a two-node line cell"
            )
        a, b = (int(v) for v in mesh.lines[i])
        if a == b:
            raise err.mesh(
                f"line cell {mesh.line_ids[i]}",
                f"joint {name!r} joins node {mesh.point_ids[a]} to itself; tag the node instead",
            )
        pairs.append((a, b, name))
    return pairs


def _split_joint_nodes(
    settings: ModelSettings, mesh: MeshData, lines: _Lines, beams: _Beams, anchors: _Anchors,
    cell_pairs: list[tuple[int, int, str]], err: _Err,
) -> _Nodes:  # fmt: skip
    """Split every node of a joint's node tag (module notes): copies and their joints."""
    points, point_ids, grounded = mesh.points, mesh.point_ids, anchors.grounded
    elements = beams.elements.copy()
    joint_pairs = list(cell_pairs)
    n_file = len(points)
    new_points: list[np.ndarray] = []
    next_id = int(point_ids.max()) + 1
    new_ids: list[int] = []
    order = np.argsort(elements.reshape(-1), kind="stable")
    flat_nodes = elements.reshape(-1)[order]
    flat_elem = order // 2
    joint_node_owner: dict[int, str] = {}
    for name in lines.node_joint_types:
        rule = settings.joint_split[name]
        for p in mesh.point_sets[name].tolist():
            if p in joint_node_owner:
                raise err.mesh(
                    f"node {point_ids[p]}",
                    f"tagged with two joints, {joint_node_owner[p]!r} and {name!r}",
                )
            joint_node_owner[p] = name
            lo, hi = np.searchsorted(flat_nodes, [p, p + 1])
            incident = np.unique(flat_elem[lo:hi])
            if incident.size == 0:
                raise err.mesh(f"node {point_ids[p]}", f"joint {name!r}: no element uses the node")
            if incident.size == 1 and not grounded[p]:
                raise err.mesh(
                    f"node {point_ids[p]}",
                    f"joint {name!r}: only one element meets at the node, so there is "
                    "nothing to join (to join a member to the ground, support the node)",
                )
            groups = split_node(incident, beams.element_section[incident], rule)
            moved = groups if grounded[p] else groups[1:]
            for group in moved:
                q = n_file + len(new_points)
                new_points.append(points[p])
                new_ids.append(next_id)
                next_id += 1
                sub = elements[group]
                sub[sub == p] = q
                elements[group] = sub
                joint_pairs.append((p, q, name))
    if new_points:
        points = np.vstack([points, np.array(new_points)])
        point_ids = np.concatenate([point_ids, np.array(new_ids, dtype=point_ids.dtype)])
        grounded = np.concatenate([grounded, np.zeros(len(new_points), dtype=bool)])
    return _Nodes(points, point_ids, grounded, elements, tuple(joint_pairs))


def _used_nodes(nodes: _Nodes, err: _Err) -> tuple[np.ndarray, np.ndarray]:
    """The nodes kept (used by an element or a joint) and each node's new index (-1)."""
    in_element = np.zeros(len(nodes.points), dtype=bool)
    in_element[nodes.elements.reshape(-1)] = True
    for a, b, name in nodes.joint_pairs:
        for end in (a, b):
            if not in_element[end] and not nodes.grounded[end]:
                raise err.mesh(
                    f"node {nodes.point_ids[end]}",
                    f"joint {name!r}: no element uses the node and it has no support",
                )
    used = in_element.copy()
    for a, b, _ in nodes.joint_pairs:
        used[a] = used[b] = True
    new_index = np.full(len(nodes.points), -1, dtype=np.int64)
    new_index[used] = np.arange(int(used.sum()))
    return used, new_index


def _joints(
    settings: ModelSettings, nodes_si: np.ndarray, node_ids: np.ndarray, elements: np.ndarray,
    joint_pairs: tuple[tuple[int, int, str], ...], new_index: np.ndarray,
) -> list[Joint]:  # fmt: skip
    """The joints on the final node indices, named ``type:id_a-id_b``, with their frames."""
    order = np.argsort(elements.reshape(-1), kind="stable")
    flat_nodes = elements.reshape(-1)[order]
    flat_pos = order  # element * 2 + end
    joints = []
    seen: dict[str, int] = {}
    size = max(float(np.ptp(nodes_si, axis=0).max()), 1e-300)
    for a_old, b_old, name in joint_pairs:
        a, b = int(new_index[a_old]), int(new_index[b_old])
        jt = settings.joint_types[name]
        axes = _joint_frame(nodes_si, elements, flat_nodes, flat_pos, a, b, jt.axis, size)
        label = f"{name}:{node_ids[a]}-{node_ids[b]}"
        if label in seen:
            seen[label] += 1
            label = f"{label}#{seen[label]}"
        else:
            seen[label] = 1
        joints.append(Joint(name=label, type=name, node_a=a, node_b=b, axes=axes))
    return joints


def _node_tags(
    mesh: MeshData, lines: _Lines, beams: _Beams, elements: np.ndarray, joints: list[Joint],
    new_index: np.ndarray,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Every tag of the mesh as the final node indices it touches (joint ends included)."""
    node_tags: dict[str, np.ndarray] = {}
    for t, idx in mesh.point_sets.items():
        kept = new_index[idx]
        node_tags[t] = kept[kept >= 0]
    joint_ends: dict[str, list[int]] = {}
    for j in joints:
        joint_ends.setdefault(j.type, []).extend([j.node_a, j.node_b])
    beam_line_pos = np.full(len(mesh.lines), -1, dtype=np.int64)
    beam_line_pos[beams.line_index] = np.arange(len(beams.line_index))
    for t, idx in mesh.line_sets.items():
        pos = beam_line_pos[idx]
        pos = pos[pos >= 0]
        parts = [elements[pos].reshape(-1)]
        if t in joint_ends:
            parts.append(np.array(joint_ends[t], dtype=np.int64))
        if t in node_tags:
            parts.append(node_tags[t])
        node_tags[t] = np.concatenate(parts)
    for t in lines.node_joint_types:
        ends = np.array(joint_ends.get(t, []), dtype=np.int64)
        node_tags[t] = np.concatenate([node_tags.get(t, np.array([], np.int64)), ends])
    return {t: frozen_array(np.unique(v), dtype=np.int64) for t, v in node_tags.items()}


def _cross_checks(
    settings: ModelSettings, lines: _Lines, beams: _Beams, nodes_si: np.ndarray,
    node_ids: np.ndarray, elements: np.ndarray, joints: list[Joint],
    supports: tuple[Support, ...], err: _Err,
) -> None:  # fmt: skip
    """Checks across tables: section orientations, gravity's support and d."""
    for k, sec in enumerate(lines.sections):
        if sec.orientation is None:
            continue
        sel = np.flatnonzero(beams.element_section == k)
        d = nodes_si[elements[sel, 1]] - nodes_si[elements[sel, 0]]
        d /= np.linalg.norm(d, axis=1)[:, None]
        par = np.flatnonzero(np.linalg.norm(np.cross(d, sec.orientation), axis=1) < 1e-6)
        if par.size:
            e = sel[par[0]]
            raise err.model(
                f"sections.{sec.name}.orientation",
                f"is parallel to line cell {beams.element_ids[e]} (nodes "
                f"{node_ids[elements[e, 0]]}-{node_ids[elements[e, 1]]})",
            )
    an = settings.analysis
    if an.gravity is not None and np.any(an.gravity != 0) and not supports:
        raise err.model(
            "analysis.gravity", "gravity needs a support to carry the weight; add [supports]"
        )
    if an.gravity is not None and np.any(an.gravity != 0):
        used_types = {j.type for j in joints}
        for name, jt in settings.joint_types.items():
            if jt.kind == "small_clearance" and "d" not in jt.params and name in used_types:
                raise err.model(
                    f"joints.{name}.d",
                    "missing: the gravity friction of a small_clearance joint (Eq. 37) needs d",
                )


def _joint_frame(
    nodes: np.ndarray,
    elements: np.ndarray,
    flat_nodes: np.ndarray,
    flat_pos: np.ndarray,
    a: int,
    b: int,
    axis: np.ndarray,
    size: float,
) -> np.ndarray:
    """Rows e1, e2, e3 of a joint frame (see the module notes); ``size``: model size, m."""
    e3 = np.asarray(axis, dtype=float)
    d = nodes[b] - nodes[a]
    if np.linalg.norm(d) <= 1e-9 * size:
        d = np.zeros(3)
        for node, sign in ((a, 1.0), (b, -1.0)):
            lo, hi = np.searchsorted(flat_nodes, [node, node + 1])
            if hi > lo:
                pos = int(flat_pos[lo:hi].min())
                elem, end = divmod(pos, 2)
                other = elements[elem, 1 - end]
                d = sign * (nodes[node] - nodes[other])
                break
    e1 = d - np.dot(d, e3) * e3
    if np.linalg.norm(e1) <= 1e-6 * max(float(np.linalg.norm(d)), 1e-300):
        g = np.eye(3)[int(np.argmin(np.abs(e3)))]
        e1 = g - np.dot(g, e3) * e3
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(e3, e1)
    return frozen_array(np.vstack([e1, e2, e3]))
