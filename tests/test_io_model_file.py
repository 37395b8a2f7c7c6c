"""The TOML model file: values, units, joint semantics and every input error."""

from __future__ import annotations

import math
import re
import warnings

import meshio
import numpy as np
import pytest

from jointnet.errors import InputError
from jointnet.io import load, read_model_file

# A 1 m beam along x in 4 elements, clamped at node 1, node joint at node 3 (x = 0.5).
BASE = """
title = "base"
[mesh]
file = "beam.inp"
length_unit = "m"
[materials.al]
E = 71e9
nu = 0.33
rho = 2700
[sections.beam]
material = "al"
shape = "tube"
outer_diameter = 0.02
wall = 0.001
[supports.root]
nodes = "clamped"
fix = "all"
[masses.tip]
nodes = [5]
mass = 1.5
inertia = [0.01, 0.02, 0.03]
[joints.mid]
type = "clearance"
axis = [0, 0, 1]
clearance = 0.0005
clearance_dofs = ["u2"]
e = 0.1
[analysis]
modes = 4
reference = { node = 5, direction = "uy" }
decay_modes = [1, 2]
amplitude = 0.01
amplitude_floor = 0.0001
cycles = 200
gravity = [0, 0, -9.81]
delta_sl = 0.01
lumped_mass = true
"""


def _mesh(tmp_path, scale=1.0, name="beam.inp"):
    x = np.linspace(0, 1, 5) * scale
    pts = np.column_stack([x, 0 * x, 0 * x])
    mesh = meshio.Mesh(
        pts,
        [("line", np.column_stack([np.arange(4), np.arange(1, 5)]))],
        cell_sets={"beam": [np.arange(4)]},
        point_sets={"clamped": np.array([0]), "mid": np.array([2])},
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        meshio.write(tmp_path / name, mesh)


def _model(tmp_path, text=BASE):
    _mesh(tmp_path)
    p = tmp_path / "model.toml"
    p.write_text(text)
    return p


def test_base_values(tmp_path):
    m = load(_model(tmp_path))
    mat = m.materials["al"]
    # G = E / (2 (1 + nu)) = 71e9 / 2.66, from a calculator
    np.testing.assert_allclose(mat.G, 26.691729e9, rtol=1e-7)  # 8 digits typed
    s = m.sections[0]
    # tube 20 x 1 mm: A = pi/4 (20^2 - 18^2) mm^2, I = pi/64 (20^4 - 18^4) = 859.75 pi mm^4
    np.testing.assert_allclose(s.A, 59.69026e-6, rtol=1e-6)  # 7 digits typed
    np.testing.assert_allclose(s.Iy, 2700.9843e-12, rtol=1e-7)  # 8 digits typed
    np.testing.assert_allclose(s.J, 2 * 2700.9843e-12, rtol=1e-7)  # 8 digits typed
    assert s.shear_area_y is None  # Euler-Bernoulli unless asked
    assert m.masses[0].mass == 1.5
    assert m.masses[0].inertia.tolist() == [0.01, 0.02, 0.03]
    an = m.analysis
    assert an.modes == 4 and an.decay_modes == (1, 2) and an.cycles == 200
    assert an.reference.dof == 1 and m.node_ids[an.reference.node] == 5
    assert an.amplitude == 0.01 and an.amplitude_floor == 1e-4 and an.delta_sl == 0.01
    assert an.lumped_mass and not an.shear_deformation
    assert an.gravity.tolist() == [0, 0, -9.81]
    jt = m.joint_types["mid"]
    assert jt.dof_states == ("rigid", "clearance", "rigid", "rigid", "rigid", "free")
    assert jt.clearance.tolist() == [0, 0.0005, 0, 0, 0, 0]
    assert jt.params == {"e": 0.1}
    assert m.title == "base"
    assert not m.nodes.flags.writeable


def test_analysis_defaults_are_the_dataclass_defaults(tmp_path):
    # one place for the defaults: a file without [analysis] keys gets Analysis()'s values
    from dataclasses import fields

    from jointnet.model import Analysis

    text = BASE[: BASE.index("[analysis]")]
    got = load(_model(tmp_path, text)).analysis
    for f in fields(Analysis):
        a, b = getattr(got, f.name), getattr(Analysis(), f.name)
        assert a == b, f.name  # the same values as given (ints, bools, tuples, None)


def test_analysis_extra_is_a_deprecation_warning(tmp_path):
    text = BASE + "[analysis.extra]\nanything = 1\n"
    with pytest.warns(DeprecationWarning, match=r"\[analysis.extra\] is ignored"):
        m = load(_model(tmp_path, text))
    with pytest.warns(DeprecationWarning, match="Analysis.extra is deprecated"):
        assert m.analysis.extra == {}


def test_mm_equals_m(tmp_path):
    """length_unit = "mm" scales coordinates and every length key, nothing else."""
    m_m = load(_model(tmp_path))
    mm = tmp_path / "mm"
    mm.mkdir()
    _mesh(mm, scale=1000.0)
    text = (
        BASE.replace('length_unit = "m"', 'length_unit = "mm"')
        .replace("outer_diameter = 0.02", "outer_diameter = 20")
        .replace("wall = 0.001", "wall = 1")
        .replace("clearance = 0.0005", "clearance = 0.5")
        .replace("amplitude = 0.01", "amplitude = 10")
        .replace("amplitude_floor = 0.0001", "amplitude_floor = 0.1")
    )
    (mm / "model.toml").write_text(text)
    m_mm = load(mm / "model.toml")
    # products by 1e-3 powers: round-off only
    np.testing.assert_allclose(m_mm.nodes, m_m.nodes, rtol=1e-14, atol=1e-16)
    for a, b in [("A", 1), ("Iy", 1), ("J", 1)]:
        np.testing.assert_allclose(getattr(m_mm.sections[0], a), getattr(m_m.sections[0], a),
                                   rtol=1e-12 * b)  # fmt: skip
    np.testing.assert_allclose(
        m_mm.joint_types["mid"].clearance, m_m.joint_types["mid"].clearance, rtol=1e-14
    )
    np.testing.assert_allclose(m_mm.analysis.amplitude, 0.01, rtol=1e-14)  # round-off
    assert m_mm.materials == m_m.materials  # moduli and density never scaled
    assert m_mm.masses[0].inertia.tolist() == [0.01, 0.02, 0.03]  # kg m^2, never scaled


def test_mm_rotation_clearance_not_scaled(tmp_path):
    text = BASE.replace('length_unit = "m"', 'length_unit = "mm"').replace(
        'clearance_dofs = ["u2"]', 'clearance_dofs = ["r1"]'
    )
    _mesh(tmp_path, 1000.0)
    (tmp_path / "model.toml").write_text(
        text.replace("outer_diameter = 0.02", "outer_diameter = 20").replace(
            "wall = 0.001", "wall = 1"
        )
    )
    jt = load(tmp_path / "model.toml").joint_types["mid"]
    assert jt.clearance[3] == 0.0005  # rad, as given


def test_rectangle_torsion_constant():
    s = _sections({"width": 0.01, "height": 0.01})
    # exact square: J = 0.140577 a^4 (Saint-Venant series); Roark's fit is within 0.2 %
    np.testing.assert_allclose(s.J, 0.140577e-8, rtol=2e-3)
    np.testing.assert_allclose(s.Iy, 1e-8 / 12, rtol=1e-12)  # b h^3 / 12, round-off
    s = _sections({"width": 0.1, "height": 0.01})
    # b/t = 10: beta = 0.312 (Timoshenko & Goodier table), J = beta b t^3
    np.testing.assert_allclose(s.J, 0.312 * 0.1 * 1e-6, rtol=2e-3)  # 3-digit table
    np.testing.assert_allclose(s.Iy, 0.1 * 1e-6 / 12, rtol=1e-12)  # about y: width * h^3
    np.testing.assert_allclose(s.Iz, 0.01 * 1e-3 / 12, rtol=1e-12)


def _sections(extra, shape="rectangle", shear=False, nu=0.3):
    from jointnet.io.model_file import parse_model

    data = {
        "mesh": {"file": "x.msh"},
        "materials": {"m": {"E": 1e9, "nu": nu, "rho": 1.0}},
        "sections": {"s": {"material": "m", "shape": shape, **extra}},
        "analysis": {"shear_deformation": shear},
    }
    return parse_model(data, "inline.toml").sections["s"]


def test_shear_areas_when_asked():
    s = _sections({"diameter": 0.01}, shape="circle", shear=True, nu=0.3)
    A = math.pi / 4 * 1e-4
    # Cowper's solid circle: 6 (1 + nu) / (7 + 6 nu) = 7.8 / 8.8
    np.testing.assert_allclose(s.shear_area_y, 7.8 / 8.8 * A, rtol=1e-12)
    s = _sections({"width": 0.01, "height": 0.02}, shear=True, nu=0.0)
    np.testing.assert_allclose(s.shear_area_z, 10 / 12 * 2e-4, rtol=1e-12)  # 10/12 at nu=0
    # a thin tube tends to Cowper's 0.5 (exact at m -> 1: 6(1+nu)4/((7+6nu)4+(20+12nu)))
    s = _sections({"outer_diameter": 0.1, "wall": 0.0001}, shape="tube", shear=True, nu=0.0)
    np.testing.assert_allclose(s.shear_area_y / s.A, 24 / 48, rtol=2e-3)  # wall/D = 1e-3
    with pytest.raises(InputError, match="shear_area_y"):
        _sections({"A": 1, "Iy": 1, "Iz": 1, "J": 1}, shape="general", shear=True)


def _joint(extra, kind):
    from jointnet.io.model_file import parse_model

    data = {"mesh": {"file": "x.msh"}, "joints": {"j": {"type": kind, **extra}}}
    return parse_model(data, "inline.toml").joint_types["j"]


def test_joint_kinds():
    jt = _joint({}, "rigid")
    assert jt.dof_states == ("rigid",) * 6 and jt.axis.tolist() == [0, 0, 1]
    jt = _joint({"axis": [0, 2, 0]}, "hinge")
    assert jt.dof_states == ("rigid",) * 5 + ("free",)
    np.testing.assert_allclose(jt.axis, [0, 1, 0], rtol=1e-15)  # normalised, round-off
    jt = _joint({"axis": [0, 0, 1], "hole_diameter": 0.008, "pin_diameter": 0.007}, "clearance")
    assert jt.dof_states == ("clearance", "clearance", "rigid", "rigid", "rigid", "free")
    np.testing.assert_allclose(jt.clearance[:2], 0.5e-3, rtol=1e-12)  # (8-7)/2 mm, round-off
    jt = _joint(
        {
            "axis": [1, 0, 0],
            "clearance": [0.001, 0.01],
            "clearance_dofs": ["u3", "r1"],
            "k0": [10.0, 0.0],
            "free_dofs": ["r3", "r2"],
            "contact_stiffness": 1e8,
        },
        "clearance",
    )
    assert jt.dof_states == ("rigid", "rigid", "clearance", "clearance", "free", "free")
    assert jt.clearance.tolist() == [0, 0, 0.001, 0.01, 0, 0]
    assert jt.k0.tolist() == [0, 0, 10.0, 0, 0, 0]
    assert jt.contact_stiffness == 1e8 and jt.params["k0"] == (10.0, 0.0)
    params = {"mu": 0.2, "b": 0.02, "h": 0.003, "l": 0.01, "E": 71e9, "n": 0.75e6}
    jt = _joint({"axis": [0, 0, 1], **params, "k_alpha": 1e6, "k_beta": 1e-12}, "constricted")
    assert jt.dof_states == ("rigid",) * 6
    assert jt.params == {**params, "k_alpha": 1e6, "k_beta": 1e-12}
    jt = _joint({"axis": [0, 0, 1], "theta0": 0.01, "d": 0.004, **params}, "small_clearance")
    assert jt.dof_states == ("rigid",) * 5 + ("clearance",)
    assert jt.clearance[5] == 0.01 and jt.params["d"] == 0.004


def test_impact_calibration_path(tmp_path):
    (tmp_path / "cal.json").write_text("{}")
    p = _model(tmp_path, BASE + 'impact_calibration = "cal.json"\n')
    assert read_model_file(p).analysis.impact_calibration == str(tmp_path / "cal.json")


def test_free_free_is_allowed_without_gravity(tmp_path):
    text = BASE.replace('[supports.root]\nnodes = "clamped"\nfix = "all"\n', "").replace(
        "gravity = [0, 0, -9.81]\n", ""
    )
    m = load(_model(tmp_path, text))
    assert m.supports == ()


# (replace this, with that, patterns the message must contain)
ERRORS = [
    ("[materials.al]", "[materials.al\n", [r"model\.toml", "TOML syntax", "line 6"]),
    ("[analysis]", "[analysys]", ["analysys", "did you mean 'analysis'"]),
    ("modes = 4", "mode = 4", ["analysis.mode", "did you mean 'modes'"]),
    ("E = 71e9", "E = -71e9", ["materials.al.E", "must be > 0"]),
    ("E = 71e9", 'E = "71e9"', ["materials.al.E", "must be a number"]),
    ("nu = 0.33", "nu = 0.33\nG = 26e9", ["materials.al", "exactly one of nu"]),
    ("nu = 0.33", "nu = 0.5", ["materials.al.nu", "< 0.5"]),
    ("rho = 2700", "rho = -1", ["materials.al.rho", ">= 0"]),
    ('material = "al"', 'material = "all"', ["sections.beam.material", "did you mean 'al'"]),
    ('shape = "tube"', 'shape = "tubes"', ["sections.beam.shape", "did you mean 'tube'"]),
    ("wall = 0.001", "wall = 0.011", ["sections.beam.wall", "half the outer diameter"]),
    ("wall = 0.001", "", ["sections.beam", "wall and inner_diameter"]),
    ("wall = 0.001", "wall = 0.001\nwidth = 1", ["sections.beam.width", "unknown key"]),
    ('fix = "all"', 'fix = ["ux", "uq"]', ["supports.root.fix", "'uq'"]),
    ("mass = 1.5", "mass = true", ["masses.tip.mass", "must be a number"]),
    ('type = "clearance"', 'type = "clearence"', ["joints.mid.type", "did you mean 'clearance'"]),
    ("axis = [0, 0, 1]", "axis = [0, 0, 0]", ["joints.mid.axis", "zero vector"]),
    ("axis = [0, 0, 1]", "", ["joints.mid.axis", "required for a clearance joint"]),
    ('clearance_dofs = ["u2"]', 'clearance_dofs = ["u4"]', ["clearance_dofs", "'u4'"]),
    ('clearance_dofs = ["u2"]', 'clearance_dofs = ["r3"]', ["free_dofs", "both free"]),
    ("clearance = 0.0005", "clearance = [0.1, 0.2]", ["joints.mid.clearance", "one value per"]),
    (
        "clearance = 0.0005\n",
        "hole_diameter = 0.007\npin_diameter = 0.007\n",
        ["joints.mid.pin_diameter", "smaller than hole_diameter"],
    ),
    (
        "clearance = 0.0005\n",
        "clearance = 0.0005\nhole_diameter = 0.008\n",
        ["joints.mid", "not both"],
    ),
    ('type = "clearance"', 'type = "constricted"', ["joints.mid.mu", "required for a constricted"]),
    ('type = "clearance"', 'type = "hinge"', ["joints.mid.clearance", "has no clearance"]),
    ("e = 0.1", "e = 1.5", ["joints.mid.e", "<= 1"]),
    ("decay_modes = [1, 2]", "decay_modes = [1, 5]", ["analysis.decay_modes", r"\[5\]"]),
    ("delta_sl = 0.01", "delta_sl = 1.0", ["analysis.delta_sl", "< 1"]),
    ('reference = { node = 5, direction = "uy" }\n', "", ["analysis.amplitude", "reference"]),
    ('direction = "uy"', 'direction = "y"', ["analysis.reference.direction", "'y'"]),
    ("amplitude_floor = 0.0001", "amplitude_floor = 0.1", ["amplitude_floor", "smaller"]),
    ("cycles = 200", "cycles = 2.5", ["analysis.cycles", "integer"]),
    ("gravity = [0, 0, -9.81]", "gravity = [0, -9.81]", ["analysis.gravity", "3 numbers"]),
    ("lumped_mass = true", 'lumped_mass = "yes"', ["analysis.lumped_mass", "true or false"]),
    ("lumped_mass = true", 'impact_calibration = "nope.json"', ["impact_calibration", "not found"]),
    ('length_unit = "m"', 'length_unit = "cm"', ["mesh.length_unit", "'cm'"]),
    ('file = "beam.inp"', 'file = "gone.inp"', ["mesh.file", "not found", "gone.inp"]),
    # checks that need the mesh
    (
        '[supports.root]\nnodes = "clamped"\nfix = "all"\n',
        "",
        ["analysis.gravity", "needs a support"],
    ),
    ("nodes = [5]", "nodes = [9]", ["masses.tip.nodes", "node id 9"]),
]


@pytest.mark.parametrize("old,new,patterns", ERRORS, ids=[e[1][:24] or e[0][:24] for e in ERRORS])
def test_errors(tmp_path, old, new, patterns):
    assert old in BASE
    p = _model(tmp_path, BASE.replace(old, new, 1))
    with pytest.raises(InputError) as exc:
        load(p)
    msg = str(exc.value)
    for pat in patterns:
        assert re.search(pat, msg), msg


def test_error_missing_model_file(tmp_path):
    with pytest.raises(InputError, match="model file not found"):
        load(tmp_path / "none.toml")


def test_error_small_clearance_gravity_needs_d(tmp_path):
    text = BASE.replace(
        'type = "clearance"\naxis = [0, 0, 1]\nclearance = 0.0005\nclearance_dofs = ["u2"]\n',
        'type = "small_clearance"\naxis = [0, 0, 1]\ntheta0 = 0.01\n'
        "mu = 0.2\nb = 0.02\nh = 0.003\nl = 0.01\nE = 71e9\n",
    )
    assert text != BASE
    with pytest.raises(InputError, match=r"joints\.mid\.d.*Eq\. 37"):
        load(_model(tmp_path, text))


def test_docs_example_loads(tmp_path):
    """The first example of docs/model-file.md is valid and means what it says."""
    from pathlib import Path

    doc = (Path(__file__).parents[1] / "docs" / "model-file.md").read_text()
    text = re.search(r"```toml\n(.*?)```", doc, re.S).group(1)
    n = 20
    x = np.linspace(0, 1000, n + 1)  # mm
    mesh = meshio.Mesh(
        np.column_stack([x, 0 * x, 0 * x]),
        [
            ("line", np.column_stack([np.arange(n), np.arange(1, n + 1)])),
            ("vertex", np.array([[0], [n], [n // 2]])),
        ],
        cell_data={
            "gmsh:physical": [np.ones(n, int), np.array([2, 2, 3])],
            "gmsh:geometrical": [np.ones(n, int), np.array([1, 2, 3])],
        },
        field_data={"beam": np.array([1, 1]), "clamped": np.array([2, 0]), "pin": np.array([3, 0])},
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        meshio.write(tmp_path / "beam.msh", mesh, file_format="gmsh22", binary=False)
    (tmp_path / "m.toml").write_text(text)
    m = load(tmp_path / "m.toml")
    np.testing.assert_allclose(m.nodes[:, 0].max(), 1.0, rtol=1e-15)  # 1000 mm, round-off
    np.testing.assert_allclose(m.joint_types["pin"].clearance[:2], 1e-3, rtol=1e-12)  # 1 mm
    np.testing.assert_allclose(m.analysis.amplitude, 5e-3, rtol=1e-15)  # 5 mm
    np.testing.assert_allclose(m.sections[0].A, 60e-6, rtol=1e-12)  # 20 x 3 mm
    assert len(m.joints) == 1 and m.title.startswith("pinned beam")
