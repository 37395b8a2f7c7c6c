"""``jointnet decay-single`` end to end: files, --json, overrides, explicit inputs, errors."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from jointnet.cli import main

COLUMNS_CONFIG2 = [
    "cycle",
    "t_s",
    "peak_m",
    "a_m",
    "freq_hz",
    "xi",
    "xi_impact",
    "xi_structural",
    "delta_a_paper",
    "delta_a_exact",
]


def _json_run(capsys, argv: list[str]) -> dict:
    assert main(argv + ["--json", "--force"]) == 0  # --force: several runs into one folder
    return json.loads(capsys.readouterr().out)


def test_config2_writes_files(tmp_path: Path, capsys) -> None:
    out = tmp_path / "config2"
    assert main(["decay-single", "--example", "paper-config2", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "time to 50 %" in text and "frequency: first" in text
    names = sorted(p.name for p in out.iterdir())
    # atomic writers leave no temporary files behind
    assert names == [
        "decay.csv",
        "envelope.png",
        "frequency.png",
        "log_decrement.png",
        "manifest.json",
        "summary.json",
    ]
    with (out / "decay.csv").open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == COLUMNS_CONFIG2
    s = json.loads((out / "summary.json").read_text())
    assert s["n_cycles"] == len(rows) - 1
    assert s["inputs"]["parameters"]["impact_calibration"]["source"] != "paper"


def test_json_output_is_consistent(tmp_path: Path, capsys) -> None:
    doc = _json_run(
        capsys, ["decay-single", "--example", "paper-config2", "-o", str(tmp_path), "--no-plot"]
    )
    cyc = doc["cycles"]
    n = doc["n_cycles"]
    assert all(len(v) == n for v in cyc.values())
    # t^i = t^{i-1} + 1/f^i (Sec. II.E step 2); float summation only
    np.testing.assert_allclose(cyc["t_s"], np.cumsum(1.0 / np.array(cyc["freq_hz"])), rtol=1e-12)
    # impact only: a linear envelope, a^{i-1} - a^i = C/f per cycle plus the structural
    # part; with the structural term removed the slope is C (Eq. 29) -- checked below
    a = np.concatenate(([doc["inputs"]["a0_m"]], cyc["a_m"]))
    assert np.all(np.diff(a) < 0)
    # the time to 50 % lies between the cycle ends that bracket half the initial peak
    p = np.array(cyc["peak_m"])
    k = int(np.argmax(p <= 0.5 * doc["inputs"]["peak0_m"]))
    assert cyc["t_s"][k - 1] <= doc["t50_s"] <= cyc["t_s"][k]


def test_impact_only_slope_is_c(tmp_path: Path, capsys) -> None:
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--example",
            "paper-config2",
            "--delta-sl",
            "0",
            "-o",
            str(tmp_path),
            "--no-plot",
        ],
    )
    c = doc["inputs"]["parameters"]["decrement_gradient_m_s"]
    a = np.concatenate(([doc["inputs"]["a0_m"]], doc["cycles"]["a_m"]))[:-1]
    t = np.concatenate(([0.0], doc["cycles"]["t_s"]))[:-1]
    slope = np.polyfit(t, a, 1)[0]
    # Eq. (27) exactly (the last cycle, which ends the motion, is excluded); lstsq rounding
    np.testing.assert_allclose(-slope, c, rtol=1e-9)


def test_explicit_parameters_follow_eq3(tmp_path: Path, capsys) -> None:
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--f0",
            "0",
            "--f1",
            "10",
            "--clearance",
            "1e-3",
            "--peak",
            "5e-3",
            "--fa",
            "10",
            "--fb",
            "15",
            "-o",
            str(tmp_path),
            "--no-plot",
        ],
    )
    f = doc["cycles"]["freq_hz"][0]
    # Eq. (3) by hand at a = peak - eps = 4 mm
    np.testing.assert_allclose(f, 10.0 / (1.0 + 2.0 / math.pi * 1e-3 / 4e-3), rtol=1e-12)
    assert "xi_impact" in doc["cycles"]
    assert doc["name"] == "decay-single"


def test_overrides(tmp_path: Path, capsys) -> None:
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--example",
            "paper-config1-small-clearance",
            "--theta0",
            "0.01",
            "-o",
            str(tmp_path),
            "--no-plot",
        ],
    )
    # a unit conversion and a halving: <= 2 roundings, 4e-15 is ~18 ulp
    np.testing.assert_allclose(doc["inputs"]["clearance_m"], 0.005, rtol=4e-15)
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--example",
            "paper-config2",
            "--eps",
            "0.5e-3",
            "--impact-constants",
            "paper",
            "-o",
            str(tmp_path),
            "--no-plot",
        ],
    )
    assert doc["inputs"]["parameters"]["impact_calibration"]["source"] == "paper"
    # a unit conversion and a halving: <= 2 roundings, 4e-15 is ~18 ulp
    np.testing.assert_allclose(doc["inputs"]["clearance_m"], 0.5e-3, rtol=4e-15)
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--example",
            "paper-config1-constricted",
            "--sigma",
            "0.75e6",
            "--cycles",
            "5",
            "-o",
            str(tmp_path),
            "--no-plot",
        ],
    )
    assert doc["inputs"]["parameters"]["n_Pa"] == 0.75e6 and doc["n_cycles"] == 5


def test_reference_config1(tmp_path: Path, capsys) -> None:
    doc = _json_run(
        capsys,
        [
            "decay-single",
            "--example",
            "paper-config1-small-clearance",
            "--reference",
            "-o",
            str(tmp_path),
        ],
    )
    r = doc["reference"]
    # piecewise-exact Eq. (1) vs the closed form Eq. (3): measured ~4e-7 (peak refinement)
    assert r["max_freq_error"] < 1e-5
    assert r["max_envelope_error"] is None  # no time-domain reference of the friction


@pytest.mark.parametrize(
    "argv",
    [
        [],
        ["--example", "paper-config2", "--theta0", "0.01"],
        ["--example", "paper-config2", "--f1", "10"],
        ["--example", "paper-config1-constricted", "--peak", "-1"],
        ["--f0", "0", "--f1", "10", "--clearance", "1e-3"],
        ["--f0", "0", "--f1", "10", "--clearance", "1e-3", "--peak", "5e-4"],
        ["--f0", "0", "--f1", "10", "--clearance", "1e-3", "--peak", "5e-3", "--fa", "10"],
        ["--example", "paper-config2", "--delta-sl", "nan"],
    ],
)
def test_bad_input_exit_code_2(argv: list[str], tmp_path: Path, capsys) -> None:
    assert main(["decay-single", *argv, "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("jointnet decay-single: error:")
    assert not (tmp_path / "x").exists()


def test_subprocess_exit_code(tmp_path: Path) -> None:
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "jointnet",
            "decay-single",
            "--example",
            "paper-config2",
            "--restitution",
            "2",
            "-o",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2, p.stderr
    assert "restitution" in p.stderr


def test_amplitude_law_meets_config2_criterion_from_the_cli(tmp_path, capsys):
    """Issue 2's done-when through the user's command: with the tabulated amplitude law the
    config-2 envelope stays within 5 % and the frequency within 0.5 % of the simulation."""
    from jointnet.cli import main

    assert (
        main(
            [
                "decay-single",
                "--example",
                "paper-config2",
                "--amplitude-law",
                "--reference",
                "--no-plot",
                "--json",
                "-o",
                str(tmp_path),
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    cmp = out["reference"]
    assert cmp["down_to"] == 0.1
    # the done-when bounds themselves (issue 2), not loosened
    assert cmp["max_envelope_error"] < 0.05
    assert cmp["max_freq_error"] < 0.005


def test_amplitude_law_only_for_config2(tmp_path, capsys):
    from jointnet.cli import main

    argv = ["--example", "paper-config1-constricted", "--amplitude-law", "-o", str(tmp_path)]
    code = main(["decay-single", *argv])
    assert code == 2
    assert "--amplitude-law" in capsys.readouterr().err


def test_old_example_names_work_with_a_warning_line(tmp_path, capsys):
    """``--example config2`` (0.1's name) runs paper-config2 and says so on stderr."""
    out = tmp_path / "old"
    assert main(["decay-single", "--example", "config2", "-o", str(out), "--no-plot"]) == 0
    err = capsys.readouterr().err
    assert "warning: example name 'config2' is deprecated" in err and "'paper-config2'" in err
    assert json.loads((out / "summary.json").read_text())["name"] == "paper-config2"
    assert main(["decay-single", "--example", "config3", "-o", str(tmp_path / "bad")]) == 2
    assert "--example: unknown configuration 'config3'" in capsys.readouterr().err
