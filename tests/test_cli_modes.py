"""Tests of ``jointnet modes MODEL -n N -o DIR``: outputs, JSON, atomicity, bad input."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from jointnet.builders import MastSpec, write_mast
from jointnet.cli import main


@pytest.fixture(scope="module")
def mast(tmp_path_factory):
    return write_mast(MastSpec(bays=3, elements_per_member=2), tmp_path_factory.mktemp("m"))[0]


def test_writes_csv_json_vtu_png(mast, tmp_path, capsys):
    import meshio

    from jointnet.io import load
    from jointnet.modes import shapes_full, solve_modes

    out = tmp_path / "out"
    assert main(["modes", str(mast), "-n", "4", "-o", str(out)]) == 0
    assert "mode" in capsys.readouterr().out
    names = {p.name for p in out.iterdir()}
    # Atomic writes leave no temporary files behind.
    assert names == {"modes.csv", "modes.json", "modes.vtu", "mode_shapes.png", "manifest.json"}
    # every output file gets the same permissions (the VTU was 0600)
    modes_set = {(p.stat().st_mode & 0o777) for p in out.iterdir()}
    assert len(modes_set) == 1, modes_set

    ref = solve_modes(load(mast), 4)
    with open(out / "modes.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [int(r["mode"]) for r in rows] == [1, 2, 3, 4]
    assert set(rows[0]) >= {"freq_hz", "modal_mass", "modal_stiffness", "kind"}
    # CSV carries 10 significant digits.
    np.testing.assert_allclose([float(r["freq_hz"]) for r in rows], ref.freq_hz, rtol=1e-9)
    assert [r["kind"] for r in rows] == list(ref.kind)

    data = json.loads((out / "modes.json").read_text())
    np.testing.assert_allclose(data["freq_hz"], ref.freq_hz, rtol=1e-12)  # JSON keeps repr
    assert data["reference"]["direction"] == "ux"

    vtu = meshio.read(out / "modes.vtu")
    assert {"mode_01", "mode_04", "mode_04_rotation"} <= set(vtu.point_data)
    full = shapes_full(ref)
    # VTU stores float64 in base64/binary: exact.
    np.testing.assert_allclose(vtu.point_data["mode_02"], full[:, :3, 1], rtol=0, atol=0)
    assert (out / "mode_shapes.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_json_on_stdout(mast, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["modes", str(mast), "-n", "2", "-o", str(out), "--json", "--no-plot"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["freq_hz"]) == 2 and data["kind"] == ["elastic", "elastic"]
    assert not (out / "mode_shapes.png").exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["modes", "does-not-exist.toml"],
        ["modes", "{mast}", "-n", "0"],
        ["modes", "{mast}", "-n", "100000"],
    ],
)
def test_bad_input_exits_2(mast, tmp_path, capsys, argv):
    argv = [a.format(mast=mast) for a in argv] + ["-o", str(tmp_path / "x")]
    assert main(argv) == 2
    assert "error" in capsys.readouterr().err
