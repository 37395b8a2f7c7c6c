"""The structure as a graph: bodies, the two sides of a joint, connectivity checks.

Nodes of the graph are node indices of a :class:`~jointnet.model.Model`; edges are beam
elements (``kind="beam"``) and joints (``kind="joint"``). A *body* is a set of nodes
connected by beam elements alone (every joint cut). The *ground* is not a graph node:
supports are node attributes, so the paper's configuration 2 (a beam clamped at both
ends, pinned at its centre) has two bodies and its pin is a bridge whose sides are the
two clamped halves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import networkx as nx
import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, reverse_cuthill_mckee

from jointnet.model import Model

__all__ = [
    "structure_graph",
    "bodies",
    "JointSides",
    "joint_sides",
    "joint_bridges",
    "Connectivity",
    "check_connectivity",
    "node_ordering",
    "summary",
    "element_lengths",
    "structural_mass",
]

_RIGID_KINDS = ("rigid", "constricted")


def structure_graph(model: Model) -> nx.MultiGraph:
    """Build the multigraph of nodes, beam elements and joints.

    Parameters
    ----------
    model : Model

    Returns
    -------
    networkx.MultiGraph
        Node ``i`` has ``pos`` (tuple, m), ``id`` (mesh node id) and ``supported``
        (bool). A beam edge has ``kind="beam"``, ``index`` (element index) and
        ``section`` (name); a joint edge has ``kind="joint"``, ``index`` (joint index),
        ``type`` (joint type name) and ``joint_kind``.

    Notes
    -----
    Cost: O(n_nodes + n_elements + n_joints) time and memory, in Python objects
    (about 1 kB per edge); the array functions of this module do not need it.

    Examples
    --------
    >>> G = structure_graph(_example_model())  # 4 beams, 1 pin
    >>> G.number_of_nodes(), G.number_of_edges()
    (6, 5)
    """
    G = nx.MultiGraph()
    supported = _supported(model)
    for i, (pos, nid) in enumerate(zip(model.nodes.tolist(), model.node_ids.tolist(), strict=True)):
        G.add_node(i, pos=tuple(pos), id=nid, supported=bool(supported[i]))
    names = [s.name for s in model.sections]
    G.add_edges_from(
        (int(a), int(b), {"kind": "beam", "index": e, "section": names[int(s)]})
        for e, ((a, b), s) in enumerate(
            zip(model.elements.tolist(), model.element_section.tolist(), strict=True)
        )
    )
    G.add_edges_from(
        (
            j.node_a,
            j.node_b,
            {
                "kind": "joint",
                "index": k,
                "type": j.type,
                "joint_kind": model.joint_types[j.type].kind,
            },
        )
        for k, j in enumerate(model.joints)
    )
    return G


def _example_model() -> Model:
    """Configuration 2 in miniature: a 1 m beam clamped at both ends, pinned at 0.5 m.

    Nodes 0-1-2 (left half, x = 0, 0.25, 0.5) and 3-4-5 (3 is the pin's copy of node 2,
    then x = 0.75, 1); section 1e-4 m^2 of aluminium. Used by the examples.
    """
    from jointnet.model import Joint, JointType, Material, Section, Support, frozen_array

    x = [0.0, 0.25, 0.5, 0.5, 0.75, 1.0]
    pin = JointType(
        "pin", "hinge", frozen_array([0, 0, 1]), ("rigid",) * 5 + ("free",),
        frozen_array(np.zeros(6)), frozen_array(np.zeros(6)),
    )  # fmt: skip
    return Model(
        nodes=frozen_array(np.column_stack([x, np.zeros(6), np.zeros(6)])),
        node_ids=frozen_array([1, 2, 3, 7, 4, 5], dtype=np.int64),
        elements=frozen_array([[0, 1], [1, 2], [3, 4], [4, 5]], dtype=np.int64),
        element_section=frozen_array(np.zeros(4), dtype=np.int64),
        sections=(Section("beam", "al", "general", A=1e-4, Iy=1e-9, Iz=1e-9, J=2e-9),),
        materials={"al": Material("al", E=71e9, G=26.7e9, rho=2700.0)},
        supports=(Support("ends", frozen_array([0, 5], dtype=np.int64), (True,) * 6),),
        joint_types={"pin": pin},
        joints=(Joint("pin:3-7", "pin", 2, 3, frozen_array(np.eye(3))),),
    )


def _supported(model: Model) -> np.ndarray:
    out = np.zeros(model.n_nodes, dtype=bool)
    for s in model.supports:
        if any(s.fixed):
            out[s.nodes] = True
    return out


def _components(n: int, a: np.ndarray, b: np.ndarray) -> tuple[int, np.ndarray]:
    """Connected components of the graph with edges (a, b): (count, label per node)."""
    adj = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n)).tocsr()
    return connected_components(adj, directed=False)


def _label_groups(labels: np.ndarray) -> list[np.ndarray]:
    """Node-index arrays per label, ordered by their smallest node."""
    order = np.argsort(labels, kind="stable")
    cuts = np.flatnonzero(np.diff(labels[order])) + 1
    groups = np.split(order, cuts)
    groups.sort(key=lambda g: int(g[0]))
    return groups


def _joint_arrays(model: Model, select=None) -> tuple[np.ndarray, np.ndarray]:
    js = [j for j in model.joints if select is None or select(j)]
    a = np.array([j.node_a for j in js], dtype=np.int64)
    b = np.array([j.node_b for j in js], dtype=np.int64)
    return a, b


def bodies(model: Model | nx.MultiGraph) -> list[np.ndarray]:
    """Bodies: the parts held together by beam elements alone (every joint cut).

    Parameters
    ----------
    model : Model or networkx.MultiGraph
        A model, or a graph from :func:`structure_graph`.

    Returns
    -------
    list of ndarray of int
        Node indices of each body, ascending, bodies ordered by their smallest node.

    Notes
    -----
    Cost: O(n_nodes + n_elements) with scipy's connected components for a Model;
    networkx's (pure Python) for a graph.

    Examples
    --------
    The paper's configuration 2 (two clamped halves pinned at the centre) has two bodies:

    >>> [b.tolist() for b in bodies(_example_model())]
    [[0, 1, 2], [3, 4, 5]]
    """
    if isinstance(model, nx.Graph):
        H = nx.Graph()
        H.add_nodes_from(model.nodes)
        H.add_edges_from((u, v) for u, v, d in model.edges(data=True) if d["kind"] == "beam")
        return sorted(
            (np.array(sorted(c), dtype=np.int64) for c in nx.connected_components(H)),
            key=lambda g: int(g[0]),
        )
    _, labels = _components(model.n_nodes, model.elements[:, 0], model.elements[:, 1])
    return _label_groups(labels)


@dataclass(frozen=True)
class JointSides:
    """The two sides of a joint.

    Attributes
    ----------
    joint : int
        Joint index.
    side_a, side_b : ndarray of int
        Node indices on the side of ``node_a`` and of ``node_b``.
    is_bridge : bool
        True if cutting this joint alone splits the structure: the sides are then the
        two parts. False (a loop): the sides are the bodies (beam-connected, every
        joint cut) containing ``node_a`` and ``node_b``.
    supported_a, supported_b : bool
        Whether a side holds a supported node.
    """

    joint: int
    side_a: np.ndarray
    side_b: np.ndarray
    is_bridge: bool
    supported_a: bool
    supported_b: bool


def joint_sides(model: Model, j: int) -> JointSides:
    """The node sets on either side of joint ``j`` and whether it is a bridge.

    Parameters
    ----------
    model : Model
    j : int
        Joint index into ``model.joints``.

    Returns
    -------
    JointSides

    Notes
    -----
    Cost: one connected-components pass, O(n_nodes + n_elements + n_joints); for all
    joints at once, precompute :func:`networkx.bridges` instead.

    Examples
    --------
    >>> s = joint_sides(_example_model(), 0)  # configuration 2: the pin is a bridge
    >>> s.is_bridge, s.side_b.tolist(), s.supported_b
    (True, [3, 4, 5], True)
    """
    jt = model.joints[j]
    ja, jb = _joint_arrays(model)
    keep = np.arange(len(model.joints)) != j
    a = np.concatenate([model.elements[:, 0], ja[keep]])
    b = np.concatenate([model.elements[:, 1], jb[keep]])
    _, labels = _components(model.n_nodes, a, b)
    bridge = labels[jt.node_a] != labels[jt.node_b]
    if not bridge:
        _, labels = _components(model.n_nodes, model.elements[:, 0], model.elements[:, 1])
    side_a = np.flatnonzero(labels == labels[jt.node_a])
    side_b = np.flatnonzero(labels == labels[jt.node_b])
    supported = _supported(model)
    return JointSides(
        joint=j,
        side_a=side_a,
        side_b=side_b,
        is_bridge=bool(bridge),
        supported_a=bool(supported[side_a].any()),
        supported_b=bool(supported[side_b].any()),
    )


def joint_bridges(model: Model) -> np.ndarray:
    """Whether each joint is a bridge (cutting it alone splits the structure), all at once.

    Equal to ``joint_sides(model, j).is_bridge`` for every ``j``, from one pass: the
    bodies (beam elements only) are contracted to single vertices, and joint ``j`` is a
    bridge exactly when its edge is a bridge of that small multigraph (a joint inside one
    body, or doubled by a parallel joint between the same two bodies, never is).

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray of bool, shape (n_joints,)

    Notes
    -----
    Cost: one connected-components pass over the elements and one bridge search
    (:func:`networkx.bridges`) over the bodies, O(n_nodes + n_elements + n_joints).

    Examples
    --------
    >>> joint_bridges(_example_model()).tolist()  # configuration 2: the pin is a bridge
    [True]
    """
    ja, jb = _joint_arrays(model)
    _, labels = _components(model.n_nodes, model.elements[:, 0], model.elements[:, 1])
    la, lb = labels[ja], labels[jb]
    pairs: dict[tuple[int, int], int] = {}
    for a, b in zip(la.tolist(), lb.tolist(), strict=True):
        if a != b:
            key = (min(a, b), max(a, b))
            pairs[key] = pairs.get(key, 0) + 1
    g = nx.Graph()
    g.add_edges_from(pairs)
    found = {(min(a, b), max(a, b)) for a, b in nx.bridges(g)}
    return np.array(
        [
            a != b and pairs[(min(a, b), max(a, b))] == 1 and (min(a, b), max(a, b)) in found
            for a, b in zip(la.tolist(), lb.tolist(), strict=True)
        ],
        dtype=bool,
    )


@dataclass(frozen=True)
class Connectivity:
    """What :func:`check_connectivity` found.

    Attributes
    ----------
    parts : list of ndarray of int
        Connected parts (through elements and joints), node indices.
    unsupported_parts : list of int
        Indices into ``parts`` of the parts without any support.
    mechanism_candidates : list of str
        Names of rigid clusters (bodies joined by rigid or constricted joints) that
        have no support: each can move as a mechanism unless its joints' other DOFs
        or loops hold it.
    warnings : list of str
    """

    parts: list[np.ndarray]
    unsupported_parts: list[int]
    mechanism_candidates: list[str]
    warnings: list[str]


def _describe(model: Model, nodes: np.ndarray) -> str:
    """A name for a node set: its sections and mesh node id range."""
    in_set = np.zeros(model.n_nodes, dtype=bool)
    in_set[nodes] = True
    elems = np.flatnonzero(in_set[model.elements[:, 0]])
    names = sorted({model.sections[int(s)].name for s in model.element_section[elems]})
    ids = model.node_ids[nodes]
    what = f"sections {', '.join(names)}" if names else "no elements"
    return f"{len(nodes)} nodes, ids {int(ids.min())}-{int(ids.max())}, {what}"


def check_connectivity(model: Model) -> Connectivity:
    """Find disconnected parts, unsupported parts and mechanism candidates.

    A rigid cluster is a set of bodies joined by joints all of whose DOFs are rigid
    (kinds ``rigid`` and ``constricted``). With supports, every rigid cluster without
    one is a mechanism candidate. Without any support (a free-free structure, legal
    for a spacecraft) the largest cluster is taken as the reference and the others
    are the candidates.

    Parameters
    ----------
    model : Model

    Returns
    -------
    Connectivity

    Notes
    -----
    Cost: two connected-components passes, O(n_nodes + n_elements + n_joints).

    Examples
    --------
    >>> import dataclasses
    >>> free = dataclasses.replace(_example_model(), supports=())
    >>> check_connectivity(free).warnings[0]
    'no support: a free-free structure (six rigid-body modes expected)'
    """
    n = model.n_nodes
    ja, jb = _joint_arrays(model)
    e0, e1 = model.elements[:, 0], model.elements[:, 1]
    _, labels = _components(n, np.concatenate([e0, ja]), np.concatenate([e1, jb]))
    parts = _label_groups(labels)
    supported = _supported(model)
    unsupported = [k for k, p in enumerate(parts) if not supported[p].any()]
    warnings: list[str] = []
    has_support = bool(supported.any())
    if not has_support:
        warnings.append("no support: a free-free structure (six rigid-body modes expected)")
    if len(parts) > 1:
        warnings.append(f"the structure has {len(parts)} disconnected parts")
        if has_support:
            for k in unsupported:
                warnings.append(f"part {k + 1} ({_describe(model, parts[k])}) has no support")

    ra, rb = _joint_arrays(model, lambda j: model.joint_types[j.type].kind in _RIGID_KINDS)
    _, rl = _components(n, np.concatenate([e0, ra]), np.concatenate([e1, rb]))
    clusters = _label_groups(rl)
    if has_support:
        free = [c for c in clusters if not supported[c].any()]
    else:
        biggest = max(range(len(clusters)), key=lambda k: len(clusters[k]))
        free = [c for k, c in enumerate(clusters) if k != biggest]
    candidates = [_describe(model, c) for c in free]
    if candidates:
        warnings.append(
            f"{len(candidates)} bodies are held only through non-rigid joints "
            "(mechanism candidates): " + "; ".join(candidates[:5])
            + ("; ..." if len(candidates) > 5 else "")
        )  # fmt: skip
    return Connectivity(
        parts=parts,
        unsupported_parts=unsupported,
        mechanism_candidates=candidates,
        warnings=warnings,
    )


def node_ordering(model: Model) -> np.ndarray:
    """A node permutation that keeps the bandwidth, and so the factorisation, small.

    Reverse Cuthill-McKee on the node graph of elements and joints.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ndarray of int, shape (n_nodes,)
        ``perm[k]`` is the old index of the node placed k-th; renumber DOFs with it.

    Notes
    -----
    Cost: O(n_nodes + n_edges) (scipy's compiled RCM, plus a sort per level).

    Examples
    --------
    >>> node_ordering(_example_model()).tolist()
    [5, 4, 3, 2, 1, 0]
    """
    n = model.n_nodes
    ja, jb = _joint_arrays(model)
    a = np.concatenate([model.elements[:, 0], ja])
    b = np.concatenate([model.elements[:, 1], jb])
    adj = sp.coo_matrix((np.ones(2 * len(a)), (np.r_[a, b], np.r_[b, a])), shape=(n, n))
    return np.asarray(reverse_cuthill_mckee(adj.tocsr(), symmetric_mode=True), dtype=np.int64)


def element_lengths(model: Model) -> np.ndarray:
    """Length of each beam element, m, shape (n_elem,)."""
    d = model.nodes[model.elements[:, 1]] - model.nodes[model.elements[:, 0]]
    return np.linalg.norm(d, axis=1)


def structural_mass(model: Model) -> tuple[float, float]:
    """Beam mass sum(rho A L) and point mass sum(mass x nodes), both kg.

    Examples
    --------
    1 m of aluminium (rho 2700 kg/m^3) of area 1e-4 m^2:

    >>> [round(v, 6) for v in structural_mass(_example_model())]
    [0.27, 0.0]
    """
    rho_a = np.array([model.materials[s.material].rho * s.A for s in model.sections])
    beam = float(np.sum(rho_a[model.element_section] * element_lengths(model)))
    point = float(sum(m.mass * len(m.nodes) for m in model.masses))
    return beam, point


def summary(model: Model) -> dict[str, Any]:
    """A JSON-ready summary of a model (what ``jointnet check`` prints).

    Parameters
    ----------
    model : Model

    Returns
    -------
    dict
        ``nodes``, ``elements``, ``dofs``, ``joints``, ``joints_by_kind``,
        ``joints_by_type``, ``bodies``, ``parts``, ``supports``, ``supported``,
        ``support_statement``, ``beam_mass_kg``, ``point_mass_kg``, ``total_mass_kg``,
        ``total_length_m``, ``bounding_box_m`` (``min``, ``max``), ``sections``,
        ``mechanism_candidates``, ``warnings``, ``source``.

    Notes
    -----
    Cost: O(n_nodes + n_elements + n_joints).

    Examples
    --------
    >>> round(summary(_example_model())["total_mass_kg"], 6)  # 2700 * 1e-4 * 1 m
    0.27
    """
    conn = check_connectivity(model)
    beam_mass, point_mass = structural_mass(model)
    by_kind: dict[str, int] = {}
    by_type: dict[str, int] = {}
    for j in model.joints:
        kind = model.joint_types[j.type].kind
        by_kind[kind] = by_kind.get(kind, 0) + 1
        by_type[j.type] = by_type.get(j.type, 0) + 1
    supported = any(any(s.fixed) and len(s.nodes) for s in model.supports)
    n_fixed = sum(int(sum(s.fixed)) * len(s.nodes) for s in model.supports)
    counts = np.bincount(model.element_section, minlength=len(model.sections))
    return {
        "source": str(model.source) if model.source else None,
        "title": model.title,
        "nodes": model.n_nodes,
        "elements": int(len(model.elements)),
        "dofs": model.n_dof,
        "joints": len(model.joints),
        "joints_by_kind": by_kind,
        "joints_by_type": by_type,
        "bodies": len(bodies(model)),
        "parts": len(conn.parts),
        "supports": {s.name: int(len(s.nodes)) for s in model.supports},
        "supported": supported,
        "support_statement": (
            f"supported: {n_fixed} fixed DOFs"
            if supported
            else "no support: free-free structure (six rigid-body modes expected)"
        ),
        "sections": {s.name: int(c) for s, c in zip(model.sections, counts, strict=True)},
        "beam_mass_kg": beam_mass,
        "point_mass_kg": point_mass,
        "total_mass_kg": beam_mass + point_mass,
        "total_length_m": float(element_lengths(model).sum()),
        "bounding_box_m": {
            "min": model.nodes.min(axis=0).tolist(),
            "max": model.nodes.max(axis=0).tolist(),
        },
        "mechanism_candidates": conn.mechanism_candidates,
        "warnings": conn.warnings,
    }
