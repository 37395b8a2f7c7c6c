"""`jointnet check MODEL`: summary text, --json, warnings and exit codes."""

from __future__ import annotations

import json
import warnings

import meshio
import numpy as np
import pytest

from jointnet.cli import main
from jointnet.graph import summary
from jointnet.io import load

MODEL = """
[mesh]
file = "beam.msh"
[materials.al]
E = 71e9
nu = 0.33
rho = 2700
[sections.beam]
material = "al"
shape = "tube"
outer_diameter = 0.02
wall = 0.001
[supports.base]
nodes = "clamped"
[joints.pin]
type = "clearance"
axis = [0, 0, 1]
hole_diameter = 0.008
pin_diameter = 0.006
[masses.tip]
nodes = [11]
mass = 0.5
"""


@pytest.fixture
def model_path(tmp_path):
    n = 10
    x = np.linspace(0, 1, n + 1)
    mesh = meshio.Mesh(
        np.column_stack([x, 0 * x, 0 * x]),
        [("line", np.column_stack([np.arange(n), np.arange(1, n + 1)])),
         ("vertex", np.array([[0], [n], [5]]))],
        cell_data={"gmsh:physical": [np.ones(n, int), np.array([2, 2, 3])],
                   "gmsh:geometrical": [np.ones(n, int), np.array([1, 2, 3])]},
        field_data={"beam": np.array([1, 1]), "clamped": np.array([2, 0]),
                    "pin": np.array([3, 0])},
    )  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        meshio.write(tmp_path / "beam.msh", mesh, file_format="gmsh22", binary=False)
    p = tmp_path / "model.toml"
    p.write_text(MODEL)
    return p


def test_check_text(model_path, capsys):
    assert main(["check", str(model_path)]) == 0
    out = capsys.readouterr().out
    assert "nodes     12" in out
    assert "joints    1  (1 clearance)" in out
    assert "bodies    2" in out
    # 1 m of 20 x 1 mm Al tube (0.161164 kg) + 0.5 kg
    assert "mass      0.661164 kg" in out
    assert "warning" not in out


def test_check_reports_mechanism_candidate(model_path, capsys):
    # clamp only node 1: the right half hangs on the pin alone
    model_path.write_text(MODEL.replace('nodes = "clamped"', "nodes = [1]"))
    assert main(["check", str(model_path)]) == 0
    out = capsys.readouterr().out
    assert "warning: 1 bodies are held only through non-rigid joints" in out
    assert "ids 7-12" in out


def test_check_json_equals_summary(model_path, capsys):
    assert main(["check", "--json", str(model_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("{")  # nothing else on stdout (meshio's stray prints silenced)
    got = json.loads(out)
    assert got.pop("mechanisms") == []  # check adds the named zero-frequency modes
    want = json.loads(json.dumps(summary(load(model_path))))
    assert got == want
    assert got["joints_by_type"] == {"pin": 1} and got["supported"] is True


def test_check_free_free_warns(model_path, capsys):
    model_path.write_text(MODEL.replace('[supports.base]\nnodes = "clamped"\n', ""))
    assert main(["check", str(model_path)]) == 0
    out = capsys.readouterr().out
    assert "warning: no support: a free-free structure" in out
    assert main(["check", "--strict", str(model_path)]) == 1


@pytest.mark.parametrize(
    "old,new,patterns",
    [
        ("[mesh]", "[mesh", ["TOML syntax", "line 2"]),
        ('file = "beam.msh"', 'file = "none.msh"', ["mesh.file", "not found"]),
        ("E = 71e9", "E = -1", ["materials.al.E", "> 0"]),
        ("[sections.beam]", "[sections.bean]", ["sections.bean", "did you mean 'beam'"]),
    ],
)
def test_check_bad_input_exits_2(model_path, capsys, old, new, patterns):
    model_path.write_text(MODEL.replace(old, new))
    assert main(["check", str(model_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("jointnet check: error: ") and str(model_path) in err
    for p in patterns:
        assert p in err, err
