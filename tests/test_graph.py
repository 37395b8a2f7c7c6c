"""jointnet.graph on hand-built models: bodies, joint sides, checks, ordering, summary."""

from __future__ import annotations

import json
import math

import networkx as nx
import numpy as np
import pytest

from jointnet._json import json_safe
from jointnet.graph import (
    bodies,
    check_connectivity,
    joint_bridges,
    joint_sides,
    node_ordering,
    structure_graph,
    summary,
)
from jointnet.model import (
    Joint,
    JointType,
    Material,
    Model,
    PointMass,
    Section,
    Support,
    frozen_array,
)

AL = Material("al", E=71e9, G=26.7e9, rho=2700.0)
D, W = 0.02, 0.001
TUBE_A = math.pi / 4 * (D**2 - (D - 2 * W) ** 2)
TUBE = Section("tube", "al", "tube", A=TUBE_A, Iy=1e-9, Iz=1e-9, J=2e-9)


def jtype(name, kind):
    states = {"rigid": ("rigid",) * 6, "hinge": ("rigid",) * 5 + ("free",)}[kind]
    return JointType(name, kind, frozen_array([0, 0, 1]), states, np.zeros(6), np.zeros(6))


def make(nodes, elements, joints=(), supports=(), masses=(), kinds=None):
    kinds = kinds or {"h": "hinge", "r": "rigid"}
    js = tuple(Joint(f"{t}:{a}-{b}", t, a, b, frozen_array(np.eye(3))) for a, b, t in joints)
    return Model(
        nodes=frozen_array(nodes),
        node_ids=frozen_array(np.arange(1, len(nodes) + 1), dtype=int),
        elements=frozen_array(elements, dtype=int),
        element_section=frozen_array(np.zeros(len(elements)), dtype=int),
        sections=(TUBE,),
        materials={"al": AL},
        supports=tuple(
            Support(f"s{k}", frozen_array(s, int), (True,) * 6) for k, s in enumerate(supports)
        ),  # fmt: skip
        masses=masses,
        joint_types={t: jtype(t, k) for t, k in kinds.items()},
        joints=js,
    )


def config2(n=10):
    """Beam on [0, 1] clamped at both ends, pinned at the centre (node n // 2 + copy)."""
    x = np.linspace(0, 1, n + 1)
    nodes = np.vstack([np.column_stack([x, 0 * x, 0 * x]), [[0.5, 0, 0]]])
    el = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    c = n // 2
    el[c] = [n + 1, c + 1]
    return make(nodes, el, joints=[(c, n + 1, "h")], supports=[[0, n]])


def test_structure_graph():
    m = config2()
    G = structure_graph(m)
    assert G.number_of_nodes() == 12 and G.number_of_edges() == 11
    kinds = [d["kind"] for _, _, d in G.edges(data=True)]
    assert kinds.count("beam") == 10 and kinds.count("joint") == 1
    (u, v, d) = next(e for e in G.edges(data=True) if e[2]["kind"] == "joint")
    assert {u, v} == {5, 11} and d["type"] == "h" and d["joint_kind"] == "hinge"
    assert G.nodes[11]["pos"] == (0.5, 0.0, 0.0) and G.nodes[0]["supported"]
    assert [b.tolist() for b in bodies(G)] == [b.tolist() for b in bodies(m)]


def test_config2_sides():
    m = config2()
    b = bodies(m)
    assert [x.tolist() for x in b] == [[0, 1, 2, 3, 4, 5], [6, 7, 8, 9, 10, 11]]
    s = joint_sides(m, 0)
    assert s.is_bridge and s.supported_a and s.supported_b
    assert s.side_a.tolist() == [0, 1, 2, 3, 4, 5]
    assert s.side_b.tolist() == [6, 7, 8, 9, 10, 11]
    c = check_connectivity(m)
    assert c.mechanism_candidates == [] and c.warnings == [] and len(c.parts) == 1


def test_loop_is_not_a_bridge():
    # square 0-1-2-3-4 with node 4 on node 0, closed by a hinge 4-0: one body, a loop
    nodes = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]]
    m = make(nodes, [[0, 1], [1, 2], [2, 3], [3, 4]], joints=[(4, 0, "h")], supports=[[1]])
    s = joint_sides(m, 0)
    assert not s.is_bridge
    assert s.side_a.tolist() == s.side_b.tolist() == [0, 1, 2, 3, 4]


def test_mechanism_candidates():
    # body A (0-1) clamped at 0, body B (2-3) hinged to it at 1 = 2, body C (4-5) rigidly
    # joined to B at 3 = 4: B and C form one rigid cluster held only through the hinge
    nodes = [[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0], [2, 0, 0], [3, 0, 0]]
    el = [[0, 1], [2, 3], [4, 5]]
    m = make(nodes, el, joints=[(1, 2, "h"), (3, 4, "r")], supports=[[0]])
    c = check_connectivity(m)
    assert len(c.mechanism_candidates) == 1
    assert "ids 3-6" in c.mechanism_candidates[0] and "tube" in c.mechanism_candidates[0]
    # make the hinge rigid: no candidate
    m = make(nodes, el, joints=[(1, 2, "r"), (3, 4, "r")], supports=[[0]])
    assert check_connectivity(m).mechanism_candidates == []


def test_free_free_and_disconnected():
    nodes = [[0, 0, 0], [1, 0, 0], [5, 0, 0], [6, 0, 0]]
    m = make(nodes, [[0, 1], [2, 3]])
    c = check_connectivity(m)
    assert len(c.parts) == 2 and c.unsupported_parts == [0, 1]
    assert any("free-free" in w for w in c.warnings)
    assert any("2 disconnected parts" in w for w in c.warnings)
    # one part supported: the other is reported by name
    m = make(nodes, [[0, 1], [2, 3]], supports=[[0]])
    c = check_connectivity(m)
    assert c.unsupported_parts == [1]
    assert any("part 2" in w and "no support" in w for w in c.warnings)
    s = summary(make(nodes, [[0, 1], [2, 3]]))
    assert not s["supported"] and "free-free" in s["support_statement"]


def test_node_ordering_reduces_bandwidth():
    rng = np.random.default_rng(1)
    n = 200
    chain = np.column_stack([np.arange(n - 1), np.arange(1, n)])
    shuffle = rng.permutation(n)  # node k of the chain gets index shuffle[k]
    nodes = np.zeros((n, 3))
    nodes[shuffle, 0] = np.arange(n)
    m = make(nodes, shuffle[chain])
    perm = node_ordering(m)
    assert sorted(perm.tolist()) == list(range(n))
    inv = np.empty(n, dtype=int)
    inv[perm] = np.arange(n)
    before = np.abs(np.diff(m.elements, axis=1)).max()
    after = np.abs(np.diff(inv[m.elements], axis=1)).max()
    assert before > 50 and after == 1  # a chain has bandwidth 1 in the right order


@pytest.mark.parametrize("seed", range(5))
def test_bodies_match_networkx(seed):
    rng = np.random.default_rng(seed)
    n = 60
    el = rng.integers(0, n, size=(50, 2))
    el = el[el[:, 0] != el[:, 1]]
    m = make(rng.random((n, 3)), el)
    H = nx.Graph()
    H.add_nodes_from(range(n))
    H.add_edges_from(el.tolist())
    ref = sorted((sorted(c) for c in nx.connected_components(H)), key=lambda c: c[0])
    assert [b.tolist() for b in bodies(m)] == ref


def test_summary_mass_and_box():
    tip = PointMass("tip", frozen_array([10], int), 1.5, frozen_array(np.zeros(3)))
    m = config2()
    m = Model(**{**m.__dict__, "masses": (tip,)})
    s = summary(m)
    # 1 m of a 20 x 1 mm aluminium tube: 2700 * pi/4 (0.02^2 - 0.018^2) = 0.161164 kg
    np.testing.assert_allclose(s["beam_mass_kg"], 0.1611637, rtol=1e-6)  # 7 digits typed
    np.testing.assert_allclose(s["total_mass_kg"], 0.1611637 + 1.5, rtol=1e-6)
    assert s["nodes"] == 12 and s["elements"] == 10 and s["dofs"] == 72
    assert s["joints"] == 1 and s["joints_by_kind"] == {"hinge": 1}
    assert s["bodies"] == 2 and s["parts"] == 1 and s["supported"]
    assert s["bounding_box_m"] == {"min": [0, 0, 0], "max": [1, 0, 0]}
    np.testing.assert_allclose(s["total_length_m"], 1.0, rtol=1e-12)  # sum of 0.1 steps
    json.dumps(json_safe(s), allow_nan=False)  # JSON-ready


def test_summary_invariant_under_rotation():
    m = config2()
    c, s_ = math.cos(0.7), math.sin(0.7)
    R = np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1]]) @ np.array(
        [[1, 0, 0], [0, c, -s_], [0, s_, c]]
    )
    r = Model(**{**m.__dict__, "nodes": frozen_array(m.nodes @ R.T)})
    a, b = summary(m), summary(r)
    # lengths and masses of a rotated copy: round-off only
    np.testing.assert_allclose(b["total_mass_kg"], a["total_mass_kg"], rtol=1e-13)
    np.testing.assert_allclose(b["total_length_m"], a["total_length_m"], rtol=1e-13)
    assert b["bodies"] == a["bodies"]


def test_joint_bridges_equal_joint_sides_one_by_one():
    # random bodies (short chains) tied by random joints: loops, parallel joints between
    # the same two bodies, joints inside one body and tree joints all occur
    seen = []
    for seed in range(8):
        rng = np.random.default_rng(seed)
        n = 40
        el = np.column_stack([np.arange(n - 1), np.arange(1, n)])
        el = el[rng.random(n - 1) < 0.8]  # cut the chain into bodies
        joints = [(int(a), int(b), "h") for a, b in rng.integers(0, n, size=(8, 2)) if a != b]
        joints.append(joints[0][:2] + ("h",))  # a parallel joint: never a bridge
        m = make(rng.random((n, 3)), el, joints=joints)
        ref = [joint_sides(m, j).is_bridge for j in range(len(m.joints))]
        got = joint_bridges(m).tolist()
        assert got == ref, seed
        assert not got[0] and not got[-1]
        seen += ref
    assert any(seen) and not all(seen)  # both kinds were there to find


def test_joint_bridges_of_config2_and_a_loop():
    assert joint_bridges(config2()).tolist() == [True]
    nodes = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]]
    m = make(nodes, [[0, 1], [1, 2], [2, 3], [3, 4]], joints=[(4, 0, "h")], supports=[[1]])
    assert joint_bridges(m).tolist() == [False]
