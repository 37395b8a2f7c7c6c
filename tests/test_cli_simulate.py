"""Tests of ``jointnet simulate``: files written, JSON, bad input (exit code 2)."""

from __future__ import annotations

import csv
import json
import textwrap

import meshio
import numpy as np
import pytest

from jointnet.cli import main

TOML = """
title = "unequal pinned beam"
[mesh]
file = "beam.msh"
length_unit = "mm"
[materials.al]
E = 70e9
nu = 0.33
rho = 2700
[sections.beam]
material = "al"
shape = "rectangle"
width = 20
height = 3
orientation = [0, 0, 1]
[supports.ends]
nodes = "clamped"
fix = "all"
[joints.pin]
type = "clearance"
axis = [0, 0, 1]
hole_diameter = 8
pin_diameter = 6
e = 0.0
[analysis]
modes = 4
reference = { node = 5, direction = "uy" }
amplitude = 3
cycles = 3
"""


def write_beam(folder):
    """A clamped-clamped beam of 1 m in 10 elements with a pin at 0.4 m (unequal halves)."""
    x = np.linspace(0.0, 1000.0, 11)
    pts = np.column_stack([x, 0 * x, 0 * x])
    lines = np.column_stack([np.arange(10), np.arange(1, 11)])
    cells = [("line", lines), ("vertex", np.array([[0], [10]])), ("vertex", np.array([[4]]))]
    tags = [np.full(10, 1), np.array([2, 2]), np.array([3])]
    mesh = meshio.Mesh(
        pts,
        cells,
        cell_data={"gmsh:physical": tags, "gmsh:geometrical": tags},
        field_data={"beam": np.array([1, 1]), "clamped": np.array([2, 0]), "pin": np.array([3, 0])},
    )
    mesh.write(folder / "beam.msh", file_format="gmsh22", binary=False)
    path = folder / "beam.toml"
    path.write_text(textwrap.dedent(TOML), encoding="utf-8")
    return path


@pytest.fixture
def beam(tmp_path):
    return write_beam(tmp_path)


def test_simulate_writes_history_cycles_contacts_json_plot(beam, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["simulate", str(beam), "-o", str(out), "--n-modes", "2"]) == 0
    for name in ("history.csv", "cycles.csv", "contacts.csv", "simulate.json", "simulate.png"):
        assert (out / name).is_file(), name
    rows = list(csv.DictReader((out / "cycles.csv").read_text().splitlines()))
    assert len(rows) == 4  # the release and 3 cycles ([analysis] cycles = 3)
    info = json.loads((out / "simulate.json").read_text())
    assert info["n_cycles"] == 3 and info["stop_reason"] == "cycles"
    # The peak written is the model's amplitude, 3 mm, in SI.
    np.testing.assert_allclose(float(rows[0]["peak_m"]), 3e-3, rtol=1e-12)  # exact start
    assert info["joints"][0]["contacts"] >= 1
    assert "simulated 3 cycles" in capsys.readouterr().out


def test_simulate_npz_and_json_output(beam, tmp_path, capsys):
    out = tmp_path / "npz"
    code = main(
        [
            "simulate",
            str(beam),
            "-o",
            str(out),
            "--format",
            "npz",
            "--json",
            "--no-plot",
            "--cycles",
            "2",
            "--n-modes",
            "2",
        ]
    )
    assert code == 0
    info = json.loads(capsys.readouterr().out)
    assert info["n_cycles"] == 2
    data = np.load(out / "history.npz")
    assert data["peak_m"].shape == (3,)
    assert data["t_s"].shape == data["w_m"].shape
    assert not (out / "simulate.png").exists()


def test_simulate_bad_input_exits_2(beam, tmp_path, capsys):
    assert main(["simulate", str(tmp_path / "missing.toml")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["simulate", str(beam), "--cycles", "0", "-o", str(tmp_path / "x")]) == 2
    assert "--cycles" in capsys.readouterr().err
