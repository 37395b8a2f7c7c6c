"""Tests of the mode-switch study (``jointnet modes MODEL --joints``) and its plots."""

from __future__ import annotations

import argparse
import csv
import json

import meshio
import numpy as np
import pytest

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.cli import main
from jointnet.cli.joints_study import (
    JOINT_COLUMNS,
    STATE_COLUMNS,
    add_joint_args,
    check_joint_args,
    run_joint_study,
)
from jointnet.errors import InputError
from jointnet.report.joint_plots import frequency_drop_percent


@pytest.fixture(scope="module")
def mast_path(tmp_path_factory):
    d = tmp_path_factory.mktemp("mast")
    files = write_structure_files("mast", d, options={"bays": 3, "elements_per_member": 1})
    return files["model"]


@pytest.fixture(scope="module")
def cli_study(mast_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["modes", str(mast_path), "--joints", "-o", str(out), "--json", "--no-plot"])
    assert code == 0
    return out, json.loads(buf.getvalue())


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def test_cli_writes_joints_csv_sorted_by_switching_amplitude(cli_study, mast_path):
    out, result = cli_study
    header, rows = read_csv(out / "joints.csv")
    assert tuple(header) == JOINT_COLUMNS
    required = "joint f_contact_hz f_noncontact_hz switch_amplitude_m mac mechanism df_percent"
    for col in (required + " M0 P m_a m_b f_a_hz f_b_hz").split():
        assert col in header
    model = jointnet.load(mast_path)
    assert len(rows) == len(model.joints) == 36  # 12 knees + 24 batten ends, all clearance
    col = {c: i for i, c in enumerate(header)}
    amp = np.array([float(r[col["switch_amplitude_m"]]) for r in rows])
    assert np.all(np.diff(amp) <= 0) and np.all(amp > 0)
    assert [int(r[col["switch_order"]]) for r in rows] == list(range(1, 37))
    f1 = np.array([float(r[col["f_contact_hz"]]) for r in rows])
    f0 = np.array([float(r[col["f_noncontact_hz"]]) for r in rows])
    drop = np.array([float(r[col["df_percent"]]) for r in rows])
    # the CSV has 10 significant digits: f1 - f0 is known to ~2e-10 f1, i.e. 2e-8 %
    np.testing.assert_allclose(drop, 100 * (f1 - f0) / f1, rtol=1e-6, atol=1e-6)
    # the study's contact mode is the solver's mode 1 (fixed-interface Ritz vs rigid
    # penalty 1e8: frequencies agree to ~5e-9)
    modes = jointnet.solve_modes(model, 2)
    np.testing.assert_allclose(f1, modes.freq_hz[0], rtol=1e-6)
    names = {j.name for j in model.joints}
    assert {r[col["joint"]] for r in rows} == names


def test_cli_json_holds_the_same_table(cli_study):
    out, result = cli_study
    study = result["joint_study"]
    header, rows = read_csv(out / "joints.csv")
    assert study["n_joints"] == len(rows) == len(study["joints"])
    assert [r["joint"] for r in study["joints"]] == [r[1] for r in rows]
    assert set(study["joints"][0]) == set(JOINT_COLUMNS)
    assert study["states"][0]["n_floating"] == 0
    assert study["states"][0]["switch_amplitude_m"] is None  # inf is not JSON
    assert "joints_csv" in result["files"]


def test_cli_writes_states_and_shapes(cli_study):
    out, result = cli_study
    header, rows = read_csv(out / "joint_states.csv")
    assert tuple(header) == STATE_COLUMNS and len(rows) == 37
    f_contact = result["joint_study"]["f_contact_hz"]
    np.testing.assert_allclose(float(rows[0][3]), f_contact, rtol=1e-9)  # same solve, 10 digits
    mesh = meshio.read(out / "joint_shapes.vtu")
    shapes = [k for k in mesh.point_data if k.startswith("noncontact_") and "rotation" not in k]
    assert len(shapes) == 36 and "contact" in mesh.point_data
    first = result["joint_study"]["joints"][0]["joint"]
    assert shapes[0].startswith("noncontact_001_" + first.split(":")[0])
    # the contact shape is reference-normalised: 1 at the reference DOF (ux of tip corner 0)
    model = jointnet.load(result["model"])
    ref = model.analysis.reference
    np.testing.assert_allclose(mesh.point_data["contact"][ref.node, ref.dof], 1.0, rtol=1e-9)
    assert not (out / "joint_frequency_drop.png").exists()  # --no-plot


def test_study_writes_plots_and_exact_path(tmp_path):
    files = write_structure_files("paper-config2", tmp_path / "m", options={"elements": 20})
    model = jointnet.load(files["model"])
    args = argparse.Namespace(joints=True, exact=True, mode=1)
    study = run_joint_study(args, model, tmp_path / "out")
    assert (tmp_path / "out" / "joint_frequency_drop.png").stat().st_size > 1000
    assert (tmp_path / "out" / "joint_floating_frequency.png").stat().st_size > 1000
    assert study["exact"] and study["n_joints"] == 1
    reduced = run_joint_study(argparse.Namespace(joints=True, exact=False, mode=1), model,
                              tmp_path / "out2")  # fmt: skip
    # one clearance DOF: the Ritz basis contains the released state's modes to ~1e-5
    np.testing.assert_allclose(
        reduced["joints"][0]["f_noncontact_hz"], study["joints"][0]["f_noncontact_hz"], rtol=1e-4
    )


def test_joint_args_and_bad_input(tmp_path):
    p = argparse.ArgumentParser()
    add_joint_args(p)
    args = p.parse_args(["--exact"])
    with pytest.raises(InputError, match="--joints"):
        check_joint_args(args)
    args = p.parse_args(["--joints", "--mode", "0"])
    with pytest.raises(InputError, match="--mode"):
        check_joint_args(args)
    files = write_structure_files("paper-config1-constricted", tmp_path)
    model = jointnet.load(files["model"])
    with pytest.raises(InputError, match="no clearance joint"):
        run_joint_study(p.parse_args(["--joints"]), model, tmp_path / "out")


def test_frequency_drop_percent():
    np.testing.assert_allclose(
        frequency_drop_percent(20.0, np.array([15.0, 20.0, 0.0])), [25.0, 0.0, 100.0],
        rtol=1e-15,  # exact arithmetic on these numbers
    )  # fmt: skip


@pytest.mark.slow
def test_reduced_study_matches_full_re_solves_on_the_mast(mast_path):
    from jointnet.reduction import joint_modes

    model = jointnet.load(mast_path)
    reduced = joint_modes(model)
    exact = joint_modes(model, exact=True)
    # docs/theory.md §R2.2: the Ritz solve reproduced full re-solves to ~2e-5; here 3e-8 on f0
    np.testing.assert_allclose(reduced.f_noncontact, exact.f_noncontact, rtol=1e-6)
    # eps_ref divides by a small relative displacement: 4e-6 measured
    np.testing.assert_allclose(reduced.eps_ref, exact.eps_ref, rtol=1e-4)
