"""Tests of the structure builders: mesh + model file written, loaded, solved, checked."""

from __future__ import annotations

import tomllib
from dataclasses import replace

import meshio
import numpy as np
import pytest

import jointnet
from jointnet.builders._write import line_mesh, msh41_text, spread, subdivide, toml_text
from jointnet.builders.antenna import AntennaSpec, antenna, module_centres, write_antenna
from jointnet.builders.mast import MastSpec, Tube, deployable_mast, mast, mast_mass, write_mast
from jointnet.errors import InputError
from jointnet.graph import summary
from jointnet.paper import Config1, Config2, RectBeam, write_fe_model


def tube_area(t: Tube) -> float:
    return np.pi / 4 * (t.outer_diameter**2 - (t.outer_diameter - 2 * t.wall) ** 2)


def joint_nodes_used_on_both_sides(model) -> None:
    used = np.zeros(model.n_nodes, bool)
    used[model.elements.ravel()] = True
    supported = np.zeros(model.n_nodes, bool)
    for s in model.supports:
        supported[s.nodes] = True
    for j in model.joints:
        assert used[j.node_a] or supported[j.node_a], j.name
        assert used[j.node_b], j.name
        assert j.node_a != j.node_b


# --- shared writer -----------------------------------------------------------------


def test_msh41_round_trip_through_meshio_and_jointnet_reader(tmp_path):
    pts = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 0, 0], [3, 0, 0]])
    mesh = line_mesh(
        pts,
        {"beam": np.array([[0, 1], [1, 2]]), "tail": np.array([[3, 4]]), "pin": np.array([[2, 3]])},
        {"base": [0], "ends": [0, 4]},
    )
    path = tmp_path / "m.msh"
    path.write_text(msh41_text(mesh))
    back = meshio.read(path)  # points in the file's block order, not by tag
    assert back.field_data["pin"].tolist() == [3, 1]
    assert sorted(map(tuple, back.points)) == sorted(map(tuple, pts))
    from jointnet.io.mesh import read_mesh

    md = read_mesh(path)
    assert md.point_ids.tolist() == [1, 2, 3, 4, 5]
    np.testing.assert_array_equal(md.points, pts)  # coordinates written with repr: exact
    assert md.lines[md.line_sets["pin"]].tolist() == [[2, 3]]
    assert md.lines[md.line_sets["beam"]].tolist() == [[0, 1], [1, 2]]
    # a node in two groups carries both physical tags
    assert md.point_sets["base"].tolist() == [0]
    assert md.point_sets["ends"].tolist() == [0, 4]


def test_toml_text_round_trips_nested_tables_and_inline_reference():
    doc = {
        "title": 'a "quoted" title',
        "mesh": {"file": "x.msh", "tags": {"a": 1}},
        "joints": {"j1": {"type": "clearance", "free_dofs": [], "axis": [0.0, 1e-05, 1.0]}},
        "analysis": {"modes": 3, "lumped_mass": False, "reference": {"node": 5, "direction": "uz"}},
    }
    text = toml_text(doc, "two\nlines")
    assert text.startswith("# two\n# lines\n")
    assert tomllib.loads(text) == doc


def test_spread_is_deterministic_and_bounded():
    f = spread(50, 0.4)
    assert np.all((f >= 0.6) & (f <= 1.4))
    assert len(np.unique(f.round(12))) == 50
    np.testing.assert_array_equal(f, spread(50, 0.4))
    np.testing.assert_array_equal(spread(5, 0.0), np.ones(5))


def test_subdivide_keeps_member_ends_and_spacing():
    pts = np.array([[0.0, 0, 0], [0, 0, 3.0]])
    nodes, elems, member = subdivide(pts, np.array([[0, 1]]), 3)
    lengths = np.linalg.norm(nodes[elems[:, 1]] - nodes[elems[:, 0]], axis=1)
    np.testing.assert_allclose(lengths, 1.0, rtol=1e-14)  # round-off of the interpolation
    assert elems[0, 0] == 0 and elems[-1, 1] == 1 and member.tolist() == [0, 0, 0]


# --- hinged mast -------------------------------------------------------------------


@pytest.fixture(scope="module")
def mast_model(tmp_path_factory):
    spec = deployable_mast(bays=3, elements_per_member=2, tip_mass=1.0)
    path, _ = write_mast(spec, tmp_path_factory.mktemp("mast"), "mast")
    return spec, jointnet.load(path)


def test_mast_joints_counted_and_connected(mast_model):
    spec, model = mast_model
    s, b = spec.sides, spec.bays
    kinds = [model.joint_types[j.type].kind for j in model.joints]
    assert len(model.joints) == s * b + 2 * s * b  # knees + both ends of every batten
    assert set(kinds) == {"clearance"}
    joint_nodes_used_on_both_sides(model)
    for j in model.joints:
        assert np.linalg.norm(model.nodes[j.node_a] - model.nodes[j.node_b]) < 1e-12


def test_mast_mass_is_sum_of_rho_a_l(mast_model):
    spec, model = mast_model
    s, b, L, w = spec.sides, spec.bays, spec.bay_length, spec.width
    expected = (
        spec.rho
        * s
        * b
        * (
            tube_area(spec.longeron) * L
            + tube_area(spec.batten) * w
            + tube_area(spec.diagonal) * np.hypot(L, w)
        )
    )
    info = summary(model)
    # member lengths are exact sums of element lengths: round-off only
    np.testing.assert_allclose(info["beam_mass_kg"], expected, rtol=1e-12)
    np.testing.assert_allclose(mast_mass(spec), expected, rtol=1e-12)  # the builder's own
    np.testing.assert_allclose(
        info["point_mass_kg"], spec.tip_mass + spec.instrument_mass, rtol=1e-12
    )  # round-off


def test_mast_joint_frames_and_clearances(mast_model):
    spec, model = mast_model
    for j in model.joints:
        jt = model.joint_types[j.type]
        e1, e3 = j.axes[0], j.axes[2]
        eps = jt.clearance[:2]
        assert jt.dof_states[:2] == ("clearance", "clearance")
        assert jt.dof_states[5] == "rigid"  # latched fold
        if j.type.startswith("knee"):
            # e1 up the longeron, e3 horizontal (tangential pin)
            np.testing.assert_allclose(e1, [0, 0, 1], atol=1e-12)  # exact directions
            assert abs(e3[2]) < 1e-12
            lo, hi = (
                spec.knee_clearance * (1 - spec.clearance_spread),
                spec.knee_clearance * (1 + spec.clearance_spread),
            )
        else:
            assert abs(e1[2]) < 1e-12 and abs(e3[2]) < 1e-12  # batten and face normal horizontal
            lo = spec.batten_clearance * (1 - spec.clearance_spread)
            hi = spec.batten_clearance * (1 + spec.clearance_spread)
        assert np.all((eps >= lo * (1 - 1e-12)) & (eps <= hi * (1 + 1e-12)))
    all_eps = [model.joint_types[j.type].clearance[0] for j in model.joints]
    assert len(np.unique(np.round(all_eps, 15))) == len(all_eps)


def test_mast_solves_with_reference_normalised_bending_mode(mast_model):
    _, model = mast_model
    modes = jointnet.solve_modes(model, 4)
    assert modes.kind[0] == "elastic" and modes.normalisation[0] == "reference"
    assert 20.0 < modes.freq_hz[0] < 500.0  # a 1.5 m aluminium truss: tens to hundreds of Hz
    # the instrument splits the bending pair (a few percent)
    assert modes.freq_hz[1] > 1.02 * modes.freq_hz[0]


def test_symmetric_mast_has_a_degenerate_bending_pair(tmp_path):
    spec = deployable_mast(bays=2, elements_per_member=1, instrument_mass=0.0)
    path, _ = write_mast(spec, tmp_path)
    modes = jointnet.solve_modes(jointnet.load(path), 2)
    # C4 symmetry: x and y bending have the same frequency, to solver accuracy
    np.testing.assert_allclose(modes.freq_hz[0], modes.freq_hz[1], rtol=1e-6)


def test_triangular_mast_and_bad_spec():
    mesh, toml = mast(deployable_mast(bays=2, sides=3, elements_per_member=1))
    assert toml.count('type = "clearance"') == 3 * 2 * 3
    with pytest.raises(InputError, match="sides"):
        mast(deployable_mast(sides=5))
    with pytest.raises(InputError, match="bays"):
        mast(deployable_mast(bays=0))


def test_builders_are_deterministic():
    a = mast(deployable_mast(bays=2))
    b = mast(deployable_mast(bays=2))
    assert a[1] == b[1] and msh41_text(a[0]) == msh41_text(b[0])


# --- antenna -----------------------------------------------------------------------


@pytest.fixture(scope="module")
def antenna_model(tmp_path_factory):
    spec = AntennaSpec(rings=1, elements_per_member=1)
    path, _ = write_antenna(spec, tmp_path_factory.mktemp("antenna"), "antenna")
    return spec, jointnet.load(path)


def test_module_centres_form_a_hex_ring():
    c = module_centres(1, 2.0)
    assert c.shape == (7, 2)
    d = np.linalg.norm(c[1:], axis=1)
    np.testing.assert_allclose(d, np.sqrt(3) * 2.0, rtol=1e-14)  # round-off
    neighbours = np.linalg.norm(c[1:] - np.roll(c[1:], 1, axis=0), axis=1)
    np.testing.assert_allclose(neighbours, np.sqrt(3) * 2.0, rtol=1e-14)  # round-off
    assert module_centres(2, 1.0).shape == (19, 2)


def test_antenna_has_seven_modules_and_joints(antenna_model):
    spec, model = antenna_model
    hubs = model.node_tags["fittings"]
    assert hubs.size == 7 * 14  # corner and hub fittings of 7 modules
    by = {}
    for j in model.joints:
        by.setdefault(j.type.split("_")[0], []).append(j)
    assert len(by["rib"]) == 7 * 12
    # 6 centre corners shared by 3 modules (2 joints) + 6 outer shared by 2, two layers
    assert len(by["conn"]) == 2 * (6 * 2 + 6 * 1)
    joint_nodes_used_on_both_sides(model)
    edge_angles = {0.0, 60.0, 120.0}
    for j in by["conn"]:
        assert np.linalg.norm(model.nodes[j.node_a] - model.nodes[j.node_b]) < 1e-9
        e3 = model.joint_types[j.type].axis
        ang = np.degrees(np.arctan2(e3[1], e3[0])) % 180.0
        assert min(abs(ang - a) for a in edge_angles | {180.0}) < 1e-6  # along a hexagon edge
        assert model.joint_types[j.type].dof_states[5] == "free"  # connection pin turns


def test_antenna_mass(antenna_model):
    spec, model = antenna_model
    R, d = spec.module_diameter / 2, spec.depth
    diag = np.hypot(R, d)
    per_module = (
        tube_area(spec.rib) * (12 * R + d)
        + tube_area(spec.ring) * 12 * R
        + tube_area(spec.post) * 6 * d
        + tube_area(spec.diagonal) * 12 * diag
    ) * spec.rho
    info = summary(model)
    np.testing.assert_allclose(info["beam_mass_kg"], 7 * per_module, rtol=1e-12)  # round-off
    np.testing.assert_allclose(info["point_mass_kg"], 7 * 14 * spec.fitting_mass, rtol=1e-12)


def test_antenna_modes_and_scale(antenna_model):
    _, model = antenna_model
    modes = jointnet.solve_modes(model, 3)
    assert modes.kind[0] == "elastic"
    assert 1.0 < modes.freq_hz[0] < 30.0  # a 14 m CFRP truss held at its centre module
    half, _ = antenna(AntennaSpec(rings=1, elements_per_member=1, scale=0.5))
    full, _ = antenna(AntennaSpec(rings=1, elements_per_member=1))
    np.testing.assert_allclose(half.points, 0.5 * full.points, atol=1e-15)  # exact scaling


# --- the paper's configurations ------------------------------------------------------


def test_configuration_1_contact_frequency_is_the_cantilevers(tmp_path):
    spec = Config1(root="small_clearance")
    path, _ = write_fe_model(spec, tmp_path, elements=40, name="c1")
    model = jointnet.load(path)
    assert len(model.joints) == 1 and model.joint_types["root"].kind == "small_clearance"
    joint_nodes_used_on_both_sides(model)
    modes = jointnet.solve_modes(model, 2)
    b = spec.beam
    I = b.width * b.thickness**3 / 12  # noqa: E741
    A = b.width * b.thickness
    f1 = 1.875104068711961**2 / (2 * np.pi) * np.sqrt(b.E * I / (b.rho * A * b.length**4))
    # 40 cubic Euler-Bernoulli elements: discretisation error O(h^4) ~ 1e-9
    np.testing.assert_allclose(modes.freq_hz[0], f1, rtol=1e-6)
    jt = model.joint_types["root"]
    assert jt.clearance[5] == spec.theta0 and jt.k0[5] == 0.0
    assert model.analysis.gravity is not None and model.analysis.gravity[1] < 0  # y is up


def test_configuration_1_floats_as_a_pendulum_with_eps_ref_theta0_l(tmp_path):
    from jointnet.reduction import joint_modes

    spec = Config1(root="small_clearance", theta0=0.01)
    path, _ = write_fe_model(spec, tmp_path, elements=20, name="c1")
    jm = joint_modes(jointnet.load(path))
    assert bool(jm.floating[0]) and jm.f_noncontact[0] == 0.0
    # docs/theory.md §R2.3: eps_ref = theta0 L for a rigid rotation about the root; the
    # reduced solve gives the rigid rotation to the eigensolver's accuracy (2e-9 measured)
    np.testing.assert_allclose(jm.eps_ref[0], spec.theta0 * spec.beam.length, rtol=1e-7)


def test_configuration_1_constricted_has_its_prestress(tmp_path):
    path, _ = write_fe_model(Config1(root="constricted", n=1.25e6), tmp_path, name="c1")
    model = jointnet.load(path)
    jt = model.joint_types["root"]
    assert jt.kind == "constricted" and jt.params["n"] == 1.25e6
    with pytest.raises(InputError, match="root"):
        Config1(root="glued")
    with pytest.raises(InputError, match="elements"):
        write_fe_model(Config2(), tmp_path, elements=1)


def test_configuration_2_unequal_halves(tmp_path):
    spec = Config2(eps=0.5e-3)
    path, _ = write_fe_model(spec, tmp_path, elements=40, name="c2")
    model = jointnet.load(path)
    (joint,) = model.joints
    jt = model.joint_types[joint.type]
    assert jt.dof_states == ("rigid", "clearance", "rigid", "rigid", "rigid", "free")
    np.testing.assert_allclose(jt.clearance[1], 0.5e-3, rtol=1e-12)  # (8 - 7) / 2 mm
    joint_nodes_used_on_both_sides(model)
    # the two halves: lengths from the pin position, unequal
    x = model.nodes[:, 0]
    left = x[model.elements[np.any(model.elements == joint.node_a, axis=1)]].max()
    np.testing.assert_allclose(left, spec.pin_position * spec.length, rtol=1e-12)  # round-off
    assert spec.pin_position != 0.5
    np.testing.assert_allclose(model.nodes[model.analysis.reference.node, 0], left, rtol=1e-12)
    modes = jointnet.solve_modes(model, 2)
    assert modes.kind[0] == "elastic"


def test_configuration_2_sides_are_the_two_cantilevers(tmp_path):
    from jointnet.reduction import joint_modes

    spec = Config2()
    path, _ = write_fe_model(spec, tmp_path, elements=40, name="c2")
    jm = joint_modes(jointnet.load(path))
    I = spec.width * spec.thickness**3 / 12  # noqa: E741
    A = spec.width * spec.thickness
    lengths = np.array([1 - spec.pin_position, spec.pin_position]) * spec.length  # short first
    f = 1.875104068711961**2 / (2 * np.pi) * np.sqrt(spec.E * I / (spec.rho * A * lengths**4))
    # 18 and 22 cubic elements per half: discretisation error ~1e-8
    np.testing.assert_allclose([jm.f_a[0], jm.f_b[0]], f, rtol=1e-5)
    # tip modal mass of a cantilever's first mode is a quarter of its mass
    np.testing.assert_allclose([jm.m_a[0], jm.m_b[0]], spec.rho * A * lengths / 4, rtol=1e-5)
    np.testing.assert_allclose(jm.eps_ref[0], spec.eps, rtol=1e-6)  # the reference half moves


def test_antenna_bad_spec_and_larger_antenna():
    with pytest.raises(InputError, match="rings"):
        antenna(AntennaSpec(rings=-1))
    with pytest.raises(InputError, match="clearance_spread"):
        antenna(AntennaSpec(clearance_spread=1.0))
    mesh, toml = antenna(AntennaSpec(rings=2, elements_per_member=1))
    assert "19 modules" in toml
    assert toml.count("[joints.rib_") == 19 * 12


def test_deprecated_paper_builders_still_build_the_same_model(tmp_path):
    """jointnet.builders.paper (0.1) warns and writes what jointnet.paper.fe_model writes."""
    from jointnet.errors import JointnetDeprecationWarning
    from jointnet.paper import fe_model

    with pytest.warns(JointnetDeprecationWarning):
        from jointnet.builders.paper import Config1Spec, Config2Spec, configuration_1

        old = Config1Spec(root="constricted", elements=6, length=0.4, amplitude=0.01)
        mesh_old, toml_old = configuration_1(old, "c1")
        spec2 = Config2Spec(eps=0.5e-3)
    cfg = Config1(root="constricted", beam=RectBeam(0.4, 0.02, 0.002), peak=0.01)
    mesh_new, toml_new = fe_model(cfg, elements=6, name="c1")
    assert toml_old == toml_new and old.length == 0.4 and old.amplitude == 0.01
    np.testing.assert_array_equal(mesh_old.points, mesh_new.points)
    assert spec2.config == Config2(eps=0.5e-3) and spec2.elements == 40


def test_mast_hinge_options(tmp_path):
    spec = deployable_mast(bays=2, elements_per_member=1, batten_hinges=False)
    model = jointnet.load(write_mast(spec, tmp_path / "a")[0])
    assert len(model.joints) == 4 * 2 and all(j.type.startswith("knee") for j in model.joints)
    spec = deployable_mast(bays=2, elements_per_member=1, batten_free_rotation=True)
    model = jointnet.load(write_mast(spec, tmp_path / "b")[0])
    states = {j.type: model.joint_types[j.type].dof_states[5] for j in model.joints}
    assert {v for k, v in states.items() if k.startswith("batten")} == {"free"}
    assert {v for k, v in states.items() if k.startswith("knee")} == {"rigid"}


def test_deprecated_hinged_mast_names_build_the_deployable_mast():
    """jointnet.builders.hinged_mast (0.1) warns and builds what mast(deployable_mast()) does."""
    from jointnet.errors import JointnetDeprecationWarning

    with pytest.warns(JointnetDeprecationWarning, match="deployable_mast"):
        from jointnet.builders.hinged_mast import HingedMastSpec, hinged_mast

        old_spec = HingedMastSpec(bays=2, sides=3)
    with pytest.warns(JointnetDeprecationWarning, match="mast.mast"):
        mesh_old, toml_old = hinged_mast(old_spec)
    mesh_new, toml_new = mast(deployable_mast(bays=2, sides=3))
    assert old_spec == deployable_mast(bays=2, sides=3) and toml_old == toml_new
    np.testing.assert_array_equal(mesh_old.points, mesh_new.points)


def test_one_mast_generator_plain_and_hinged():
    """The plain frame mast is the same generator without hinges: shared nodes, no joints."""
    plain_mesh, plain = mast(MastSpec(bays=2, elements_per_member=1))
    hinged_mesh, hinged = mast(replace(MastSpec(bays=2, elements_per_member=1), knee_hinges=True))
    assert "[joints" not in plain and "amplitude" not in plain
    assert hinged.count('type = "clearance"') == 8  # one knee per longeron and bay
    # the knee adds two coincident nodes per longeron (the split): 8 longerons, 16 nodes
    assert hinged_mesh.points.shape[0] - plain_mesh.points.shape[0] == 16
