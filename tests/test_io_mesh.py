"""Mesh input through meshio: formats, tags, line3, joint splitting, mesh errors."""

from __future__ import annotations

import re
import warnings

import meshio
import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.graph import bodies, joint_sides
from jointnet.io import load, read_mesh

# A frame: longeron 1-2-3 along x, a hinge cell 3-4 (coincident nodes), brace 4-5-6
# along y split at node 5 by the node joint "pin", a tip mass on 6, node 7 unused.
PTS = np.array(
    [[0, 0, 0], [0.5, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0.5, 0], [1, 1, 0], [5, 5, 5]], float
)
LONGERON = np.array([[0, 1], [1, 2]])
BRACE = np.array([[3, 4], [4, 5]])
HINGE = np.array([[2, 3]])

FRAME_TOML = """
[mesh]
file = "{mesh}"
{mesh_extra}
[materials.al]
E = 71e9
nu = 0.33
rho = 2700
[sections.longeron]
material = "al"
shape = "tube"
outer_diameter = 0.02
wall = 0.001
[sections.brace]
material = "al"
shape = "circle"
diameter = 0.01
[supports.base]
nodes = "clamped"
[masses.hub]
nodes = "tip"
mass = 1.5
[joints.hinge]
type = "hinge"
axis = [0, 0, 1]
[joints.pin]
type = "clearance"
axis = [0, 0, 1]
hole_diameter = 0.008
pin_diameter = 0.007
[analysis]
reference = {{ node = 6, direction = "ux" }}
"""


def write_model(tmp_path, mesh_name, toml=FRAME_TOML, mesh_extra=""):
    path = tmp_path / "model.toml"
    path.write_text(toml.format(mesh=mesh_name, mesh_extra=mesh_extra))
    return path


def _write(path, mesh, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        meshio.write(path, mesh, **kw)


def frame_gmsh(path, fmt):
    cells = [
        ("line", LONGERON),
        ("line", BRACE),
        ("line", HINGE),
        ("vertex", np.array([[0]])),
        ("vertex", np.array([[4]])),
        ("vertex", np.array([[5]])),
    ]
    phys = [np.array(v) for v in ([1, 1], [2, 2], [3], [4], [5], [6])]
    geo = [np.array(v) for v in ([1, 1], [2, 2], [3], [1], [2], [3])]
    fd = {
        "longeron": np.array([1, 1]),
        "brace": np.array([2, 1]),
        "hinge": np.array([3, 1]),
        "clamped": np.array([4, 0]),
        "pin": np.array([5, 0]),
        "tip": np.array([6, 0]),
    }
    # Gmsh 4 needs every entity to own a node; this scatters the nodes over entities,
    # so meshio reads them back out of order: a test of node ids from the file.
    dim_tags = np.array([[0, 1], [1, 1], [1, 1], [1, 3], [0, 2], [0, 3], [1, 2]])
    mesh = meshio.Mesh(
        PTS,
        cells,
        cell_data={"gmsh:physical": phys, "gmsh:geometrical": geo},
        field_data=fd,
        point_data={"gmsh:dim_tags": dim_tags} if fmt == "gmsh" else {},
    )
    _write(path, mesh, file_format=fmt, binary=False)


def frame_abaqus(path):
    lines = np.vstack([LONGERON, BRACE, HINGE])
    mesh = meshio.Mesh(
        PTS,
        [("line", lines)],
        cell_sets={
            "longeron": [np.array([0, 1])],
            "brace": [np.array([2, 3])],
            "hinge": [np.array([4])],
        },
        point_sets={"clamped": np.array([0]), "pin": np.array([4]), "tip": np.array([5])},
    )
    _write(path, mesh)


def frame_int_tags(path, field):
    """Integer tags on line and vertex cells (VTU 'tag', Nastran property ids)."""
    lines = np.vstack([LONGERON, BRACE, HINGE])
    verts = np.array([[0], [4], [5]])
    mesh = meshio.Mesh(
        PTS,
        [("line", lines), ("vertex", verts)],
        cell_data={field: [np.array([1, 1, 2, 2, 3]), np.array([4, 5, 6])]},
    )
    _write(path, mesh)


INT_TAGS = "[mesh.tags]\nlongeron = 1\nbrace = 2\nhinge = 3\nclamped = 4\npin = 5\ntip = 6"


def _frame_model(tmp_path, kind):
    if kind in ("gmsh22", "gmsh"):
        frame_gmsh(tmp_path / "frame.msh", kind)
        return load(write_model(tmp_path, "frame.msh"))
    if kind == "abaqus":
        frame_abaqus(tmp_path / "frame.inp")
        return load(write_model(tmp_path, "frame.inp"))
    if kind == "vtu":
        frame_int_tags(tmp_path / "frame.vtu", "tag")
        return load(write_model(tmp_path, "frame.vtu", mesh_extra=INT_TAGS))
    if kind == "nastran":
        frame_int_tags(tmp_path / "frame.nas", "nastran:ref")
        return load(write_model(tmp_path, "frame.nas", mesh_extra=INT_TAGS))
    raise AssertionError(kind)


FORMATS = ["gmsh22", "gmsh", "abaqus", "vtu", "nastran"]


@pytest.mark.parametrize("kind", FORMATS)
def test_frame_every_format(tmp_path, kind):
    m = _frame_model(tmp_path, kind)
    # node 7 (unused) dropped; node 5 split into 5 and a copy with id 8
    assert m.node_ids.tolist() == [1, 2, 3, 4, 5, 6, 8]
    ids = m.node_ids
    pairs = sorted(tuple(ids[e].tolist()) for e in m.elements)
    assert pairs == [(1, 2), (2, 3), (4, 5), (8, 6)]
    sec = {
        tuple(ids[e].tolist()): m.sections[s].name
        for e, s in zip(m.elements, m.element_section, strict=True)
    }
    assert sec[(1, 2)] == "longeron" and sec[(8, 6)] == "brace"
    joints = sorted((j.type, int(ids[j.node_a]), int(ids[j.node_b])) for j in m.joints)
    assert joints == [("hinge", 3, 4), ("pin", 5, 8)]
    # exact: coordinates are copied, not computed
    np.testing.assert_array_equal(m.nodes[ids.tolist().index(8)], [1, 0.5, 0])
    assert m.supports[0].nodes.tolist() == [0]
    assert ids[m.masses[0].nodes].tolist() == [6]
    assert m.analysis.reference.node == ids.tolist().index(6)
    assert m.analysis.reference.dof == 0


def test_formats_agree(tmp_path):
    (tmp_path / "a").mkdir()
    ref = _frame_model(tmp_path / "a", "gmsh22")
    for k, kind in enumerate(FORMATS[1:]):
        d = tmp_path / f"b{k}"
        d.mkdir()
        m = _frame_model(d, kind)
        # exact: same numbers through different writers (ASCII round trip of these
        # short decimals is exact)
        np.testing.assert_array_equal(m.nodes, ref.nodes)
        np.testing.assert_array_equal(m.elements, ref.elements)
        np.testing.assert_array_equal(m.node_ids, ref.node_ids)
        assert [j.name for j in m.joints] == [j.name for j in ref.joints]


def test_gmsh41_node_ids_follow_file_tags(tmp_path):
    frame_gmsh(tmp_path / "f.msh", "gmsh")
    raw = meshio.read(tmp_path / "f.msh")
    # meshio returns the nodes in entity-block order, not by tag ...
    assert not np.array_equal(raw.points, PTS)
    mesh = read_mesh(tmp_path / "f.msh")
    # ... read_mesh restores the order of the file's node tags
    np.testing.assert_array_equal(mesh.points, PTS)
    assert mesh.point_ids.tolist() == list(range(1, 8))


def test_joint_frames(tmp_path):
    m = _frame_model(tmp_path, "gmsh22")
    for j in m.joints:
        # frames are built with unit vectors: round-off only
        np.testing.assert_allclose(j.axes @ j.axes.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(np.linalg.det(j.axes), 1.0, atol=1e-12)
        np.testing.assert_allclose(j.axes[2], [0, 0, 1], atol=1e-12)
    hinge = next(j for j in m.joints if j.type == "hinge")
    # coincident nodes: e1 follows the longeron at node_a into the joint (+x)
    np.testing.assert_allclose(hinge.axes[0], [1, 0, 0], atol=1e-12)
    pin = next(j for j in m.joints if j.type == "pin")
    # the brace element 4-5 (lowest index at node 5) points +y into the joint
    np.testing.assert_allclose(pin.axes[0], [0, 1, 0], atol=1e-12)


def test_node_tags_after_split(tmp_path):
    m = _frame_model(tmp_path, "abaqus")
    ids = m.node_ids
    assert sorted(ids[m.node_tags["brace"]].tolist()) == [4, 5, 6, 8]
    assert sorted(ids[m.node_tags["pin"]].tolist()) == [5, 8]
    assert sorted(ids[m.node_tags["longeron"]].tolist()) == [1, 2, 3]


def _config2(tmp_path, n=10, rule=None, toml_joint=None):
    x = np.linspace(0.0, 1.0, n + 1)
    pts = np.column_stack([x, 0 * x, 0 * x])
    lines = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    mesh = meshio.Mesh(
        pts,
        [("line", lines)],
        cell_sets={"beam": [np.arange(n)]},
        point_sets={"clamped": np.array([0, n]), "pin": np.array([n // 2])},
    )
    _write(tmp_path / "c2.inp", mesh)
    split = f'split = "{rule}"' if rule else ""
    (tmp_path / "c2.toml").write_text(
        f"""
[mesh]
file = "c2.inp"
length_unit = "m"
[materials.al]
E = 71e9
G = 26.7e9
rho = 2700
[sections.beam]
material = "al"
shape = "rectangle"
width = 0.02
height = 0.003
[supports.ends]
nodes = "clamped"
[joints.pin]
type = "clearance"
axis = [0, 0, 1]
hole_diameter = 0.008
pin_diameter = 0.006
{split}
"""
    )
    return load(tmp_path / "c2.toml")


def test_config2_two_halves_pinned(tmp_path):
    n = 10
    m = _config2(tmp_path, n)
    assert m.n_nodes == n + 2
    assert len(m.joints) == 1
    j = m.joints[0]
    assert (j.node_a, j.node_b) == (n // 2, n + 1)
    assert m.node_ids[j.node_b] == n + 2
    # elements 0..4 keep the centre node, elements 5..9 use the copy
    assert m.elements[n // 2 - 1].tolist() == [n // 2 - 1, n // 2]
    assert m.elements[n // 2].tolist() == [n + 1, n // 2 + 1]
    b = bodies(m)
    assert [g.tolist() for g in b] == [list(range(0, 6)), list(range(6, 11)) + [11]]
    s = joint_sides(m, 0)
    assert s.is_bridge and s.supported_a and s.supported_b
    assert s.side_a.tolist() == list(range(6))
    jt = m.joint_types["pin"]
    # eps = (8 - 6) / 2 mm, exact in binary to round-off
    np.testing.assert_allclose(jt.clearance[:2], [1e-3, 1e-3], rtol=1e-12)
    assert jt.dof_states == ("clearance", "clearance", "rigid", "rigid", "rigid", "free")


def _star(tmp_path, rule):
    """Three members meet at node 0: two tagged 'a', one tagged 'b'."""
    pts = np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0]], float)
    lines = np.array([[0, 1], [0, 2], [0, 3]])
    mesh = meshio.Mesh(
        pts,
        [("line", lines)],
        cell_sets={"a": [np.array([0, 2])], "b": [np.array([1])]},
        point_sets={"j": np.array([0]), "ends": np.array([1, 2, 3])},
    )
    _write(tmp_path / "s.inp", mesh)
    (tmp_path / "s.toml").write_text(
        f"""
[mesh]
file = "s.inp"
[materials.m]
E = 1e9
nu = 0.3
rho = 1000
[sections.a]
material = "m"
shape = "circle"
diameter = 0.01
[sections.b]
material = "m"
shape = "circle"
diameter = 0.01
[supports.s]
nodes = "ends"
[joints.j]
type = "hinge"
axis = [0, 0, 1]
split = "{rule}"
"""
    )
    return load(tmp_path / "s.toml")


def test_split_rules(tmp_path):
    m = _star(tmp_path, "element")
    # one group per element: the first stays, two copies
    assert len(m.joints) == 2 and m.n_nodes == 6
    assert m.elements[:, 0].tolist() == [0, 4, 5]
    m = _star(tmp_path, "tag")
    # groups 'a' (elements 0, 2) and 'b' (element 1): one copy
    assert len(m.joints) == 1 and m.n_nodes == 5
    assert m.elements[:, 0].tolist() == [0, 4, 0]


def test_joint_at_support_grounds_the_member(tmp_path):
    """Configuration 1: a cantilever whose root is the joint."""
    pts = np.column_stack([np.zeros(5), np.zeros(5), np.linspace(0, 0.4, 5)])
    mesh = meshio.Mesh(
        pts,
        [("line", np.column_stack([np.arange(4), np.arange(1, 5)]))],
        cell_sets={"beam": [np.arange(4)]},
        point_sets={"root": np.array([0])},
    )
    _write(tmp_path / "c1.inp", mesh)
    (tmp_path / "c1.toml").write_text(
        """
[mesh]
file = "c1.inp"
[materials.al]
E = 71e9
nu = 0.33
rho = 2700
[sections.beam]
material = "al"
shape = "rectangle"
width = 0.02
height = 0.002
[supports.ground]
nodes = "root"
[joints.root]
type = "small_clearance"
axis = [0, 1, 0]
theta0 = 0.02
mu = 0.2
b = 0.02
h = 0.002
l = 0.01
E = 71e9
d = 0.005
[analysis]
gravity = [0, 0, -9.81]
"""
    )
    m = load(tmp_path / "c1.toml")
    assert m.n_nodes == 6
    j = m.joints[0]
    assert (j.node_a, j.node_b) == (0, 5)
    assert m.supports[0].nodes.tolist() == [0]
    assert not np.any(m.elements == 0)  # the ground node has no element
    assert m.elements[0].tolist() == [5, 1]
    # e1 points from the joint into the beam (+z), e3 the pin axis (+y)
    np.testing.assert_allclose(j.axes, [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-12)
    jt = m.joint_types["root"]
    assert jt.dof_states[5] == "clearance" and jt.clearance[5] == 0.02


def test_line3_split_into_two(tmp_path):
    pts = np.array([[0, 0, 0], [2, 0, 0], [1, 0.1, 0]], float)
    mesh = meshio.Mesh(pts, [("line3", np.array([[0, 1, 2]]))], cell_sets={"arc": [np.array([0])]})
    _write(tmp_path / "l3.vtu", mesh)
    data = read_mesh(tmp_path / "l3.vtu")
    # VTU has no cell sets: the cell is untagged, but still split through its mid node
    assert data.lines.tolist() == [[0, 2], [2, 1]]
    assert data.line_ids.tolist() == [1, 1]
    assert data.line_kind.tolist() == ["line3", "line3"]


def test_length_scale_applies_to_coordinates(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    a = read_mesh(tmp_path / "f.inp")
    b = read_mesh(tmp_path / "f.inp", length_scale=1e-3)
    # a product by 1e-3, to round-off
    np.testing.assert_allclose(b.points, a.points * 1e-3, rtol=1e-15)


# --- errors ------------------------------------------------------------------------


def _assert_error(path, *patterns):
    with pytest.raises(InputError) as exc:
        load(path)
    msg = str(exc.value)
    for p in patterns:
        assert re.search(p, msg), msg
    return msg


def test_error_missing_tag(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    p = write_model(tmp_path, "f.inp", FRAME_TOML.replace("sections.brace", "sections.bracee"))
    _assert_error(p, r"model\.toml", r"sections\.bracee", "did you mean 'brace'")


def test_error_line_cell_without_section(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    toml = FRAME_TOML.replace("[sections.brace]", "[sections.unused_name]")
    p = write_model(tmp_path, "f.inp", toml)
    _assert_error(p, "sections.unused_name", "no line cells")
    # now make the tags match but leave the brace cells without a section entry
    toml = FRAME_TOML.replace(
        '[sections.brace]\nmaterial = "al"\nshape = "circle"\ndiameter = 0.01\n', ""
    )
    p = write_model(tmp_path, "f.inp", toml)
    _assert_error(p, r"f\.inp", r"line cell 3 \(nodes 4-5\)", "no section", "brace")


def test_error_zero_length_element(tmp_path):
    pts = np.array([[0, 0, 0], [0, 0, 0], [1, 0, 0]], float)
    mesh = meshio.Mesh(pts, [("line", np.array([[0, 1], [1, 2]]))], cell_sets={"beam": [[0, 1]]})
    _write(tmp_path / "z.inp", mesh)
    (tmp_path / "z.toml").write_text(_SIMPLE.format(mesh="z.inp"))
    _assert_error(tmp_path / "z.toml", r"z\.inp", r"line cell 1 \(nodes 1-2\)", "zero length")


_SIMPLE = """
[mesh]
file = "{mesh}"
[materials.al]
E = 71e9
nu = 0.33
rho = 2700
[sections.beam]
material = "al"
shape = "circle"
diameter = 0.01
"""


def test_error_nan_coordinates(tmp_path):
    pts = np.array([[0, 0, 0], [np.nan, 0, 0], [1, 0, 0]], float)
    mesh = meshio.Mesh(pts, [("line", np.array([[0, 1], [1, 2]]))], cell_sets={"beam": [[0, 1]]})
    _write(tmp_path / "n.inp", mesh)
    (tmp_path / "n.toml").write_text(_SIMPLE.format(mesh="n.inp"))
    _assert_error(tmp_path / "n.toml", r"n\.inp", "node 2", "NaN")


def test_error_joint_on_unused_node(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    mesh = meshio.read(tmp_path / "f.inp")
    mesh.point_sets["pin"] = np.array([6])  # node 7, used by no element
    _write(tmp_path / "f.inp", mesh)
    _assert_error(write_model(tmp_path, "f.inp"), "node 7", "pin", "no element uses the node")


def test_error_joint_cell_end_without_element_or_support(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    mesh = meshio.read(tmp_path / "f.inp")
    lines = mesh.cells[0].data.copy()
    lines[4] = [2, 6]  # hinge cell to the unused node 7
    new = meshio.Mesh(
        mesh.points, [("line", lines)], cell_sets=mesh.cell_sets, point_sets=mesh.point_sets
    )
    _write(tmp_path / "f.inp", new)
    msg = _assert_error(write_model(tmp_path, "f.inp"), "node 7", "hinge")
    assert "no support" in msg


def test_error_single_member_node_joint(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    mesh = meshio.read(tmp_path / "f.inp")
    mesh.point_sets["pin"] = np.array([5])  # node 6: end of the brace, one member
    _write(tmp_path / "f.inp", mesh)
    _assert_error(write_model(tmp_path, "f.inp"), "node 6", "only one element")


def test_error_support_on_unused_node(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    toml = FRAME_TOML.replace('nodes = "clamped"', "nodes = [1, 7]")
    _assert_error(
        write_model(tmp_path, "f.inp", toml), "supports.base.nodes", "node 7", "no element"
    )


def test_error_unknown_node_id(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    toml = FRAME_TOML.replace("node = 6,", "node = 99,")
    _assert_error(write_model(tmp_path, "f.inp", toml), "analysis.reference.node", "99")


def test_error_unknown_node_tag(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    toml = FRAME_TOML.replace('nodes = "tip"', 'nodes = "tipp"')
    _assert_error(write_model(tmp_path, "f.inp", toml), "masses.hub.nodes", "did you mean 'tip'")


def test_error_two_sections_on_a_cell(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    mesh = meshio.read(tmp_path / "f.inp")
    mesh.cell_sets["brace"] = [np.array([1, 2, 3])]  # cell 2 in longeron and brace
    _write(tmp_path / "f.inp", mesh)
    _assert_error(write_model(tmp_path, "f.inp"), "line cell 2", "two sections")


def test_error_missing_mesh_file(tmp_path):
    _assert_error(write_model(tmp_path, "nothere.msh"), r"model\.toml", "mesh.file", "not found")


def test_error_unreadable_mesh(tmp_path):
    (tmp_path / "bad.msh").write_text("$MeshFormat\ngarbage\n")
    _assert_error(write_model(tmp_path, "bad.msh"), r"bad\.msh", "meshio cannot read")


def test_error_orientation_parallel(tmp_path):
    frame_abaqus(tmp_path / "f.inp")
    toml = FRAME_TOML.replace("wall = 0.001", "wall = 0.001\norientation = [2, 0, 0]")
    _assert_error(write_model(tmp_path, "f.inp", toml), "sections.longeron.orientation", "parallel")


def test_error_tag_field_missing(tmp_path):
    frame_int_tags(tmp_path / "f.vtu", "tag")
    p = write_model(tmp_path, "f.vtu", mesh_extra=INT_TAGS + "\n[mesh.x]\n")
    _assert_error(p, "mesh.x", "unknown key")
    p = write_model(tmp_path, "f.vtu", mesh_extra='tag_field = "nope"\n' + INT_TAGS)
    _assert_error(p, "mesh.tag_field", "nope", "tag")


def test_joint_cell_to_ground_node(tmp_path):
    """Configuration 1 with an explicit ground node: joint cell ground -> root."""
    z = np.linspace(0, 0.4, 5)
    pts = np.vstack([np.column_stack([0 * z, 0 * z, z]), [[0, 0, 0]]])  # node 6 = ground
    lines = np.vstack([np.column_stack([np.arange(4), np.arange(1, 5)]), [[5, 0]]])
    mesh = meshio.Mesh(
        pts,
        [("line", lines)],
        cell_sets={"beam": [np.arange(4)], "root": [np.array([4])]},
        point_sets={"ground": np.array([5]), "top": np.array([4])},
    )
    _write(tmp_path / "g.inp", mesh)
    (tmp_path / "g.toml").write_text(
        _SIMPLE.format(mesh="g.inp")
        + '[supports.g]\nnodes = "ground"\n'
        + '[joints.root]\ntype = "hinge"\naxis = [1, 0, 0]\n'
        + '[analysis]\nreference = { node = "top", direction = "uy" }\n'
    )
    m = load(tmp_path / "g.toml")
    j = m.joints[0]
    assert (m.node_ids[j.node_a], m.node_ids[j.node_b]) == (6, 1)
    # e1 from the joint into the beam (+z), e3 the pin axis (+x), e2 = e3 x e1 = -y
    np.testing.assert_allclose(j.axes, [[0, 0, 1], [0, -1, 0], [1, 0, 0]], atol=1e-12)
    assert m.node_ids[m.analysis.reference.node] == 5  # the tag "top" names one node
    s = joint_sides(m, 0)
    assert s.is_bridge and s.side_a.tolist() == [j.node_a] and s.supported_a
    assert not s.supported_b


def test_unnamed_integer_tags_are_their_own_names(tmp_path):
    frame_int_tags(tmp_path / "f.vtu", "tag")
    toml = FRAME_TOML
    for name, k in [("longeron", 1), ("brace", 2), ("hinge", 3), ("pin", 5)]:
        toml = toml.replace(f"[sections.{name}]", f'[sections."{k}"]')
        toml = toml.replace(f"[joints.{name}]", f'[joints."{k}"]')
    toml = toml.replace('"clamped"', '"4"').replace('"tip"', '"6"')
    m = load(write_model(tmp_path, "f.vtu", toml))
    assert sorted(j.type for j in m.joints) == ["3", "5"]
    assert [s.name for s in m.sections] == ["1", "2"]
    assert m.node_ids[m.supports[0].nodes].tolist() == [1]
