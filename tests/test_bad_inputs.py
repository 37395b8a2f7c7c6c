# ruff: noqa: E501  (the corpus table: one case a line)
"""A corpus of bad inputs: each gives its exit code and a one-line message, never a traceback.

Every case edits the bundled paper configuration 2 (a 20-element beam with one pin) or
the command line, runs ``jointnet.cli.main(argv)`` in-process (fast: no subprocess), and
checks the exit code (0 with a warning, 1 internal failure, 2 bad input) and a fragment
of stderr. Warnings are lines beginning ``warning:``; errors are one line beginning
``jointnet COMMAND: error:`` (or ``failed:``), and no case prints a traceback.
"""

from __future__ import annotations

import os
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from jointnet.catalogue import write_structure_files
from jointnet.cli import main

# --- the corpus ------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    name: str
    argv: tuple[str, ...]  # {model} = the edited model file, {out} = a fresh folder
    code: int
    fragment: str
    edit: Callable[[str], str] | None = None


def sub(old: str, new: str) -> Callable[[str], str]:
    def edit(text: str) -> str:
        assert old in text, old
        return text.replace(old, new, 1)

    return edit


def add(after: str, lines: str) -> Callable[[str], str]:
    return sub(after, after + "\n" + lines)


CHECK = ("check", "{model}")
RUN = ("run", "{model}", "-o", "{out}", "--no-plot", "--cycles", "3")
MAT = 'E = 71000000000.0'
AN = "[analysis]"

CASES: list[Case] = [
    # TOML syntax and structure
    Case("toml-syntax", CHECK, 2, "TOML syntax error", sub("[analysis]", "[analysis")),
    Case("toml-deep", CHECK, 2, "nested too deeply", lambda t: t + "x = " + "[" * 5000 + "]" * 5000 + "\n"),
    Case("unknown-top-key", CHECK, 2, "unknown", lambda t: "colour = 1\n" + t),
    Case("unknown-analysis-key", CHECK, 2, "did you mean 'modes'", add(AN, "mode = 3")),
    Case("title-not-string", CHECK, 2, "title", lambda t: t.replace('title = "', 'title = 3 #"', 1)),
    # mesh
    Case("mesh-missing", CHECK, 2, "not found", sub('file = "paper-config2.msh"', 'file = "nope.msh"')),
    Case("mesh-unit-bad", CHECK, 2, "length_unit", sub('length_unit = "m"', 'length_unit = "inch"')),
    Case("mesh-unknown-key", CHECK, 2, "mesh.", add('length_unit = "m"', "colour = 2")),
    # materials
    Case("E-negative", CHECK, 2, "materials.al.E", sub(MAT, "E = -71e9")),
    Case("E-zero", CHECK, 2, "materials.al.E", sub(MAT, "E = 0")),
    Case("E-string", CHECK, 2, "materials.al.E", sub(MAT, 'E = "71e9"')),
    Case("E-bool", CHECK, 2, "materials.al.E", sub(MAT, "E = true")),
    Case("E-nan", CHECK, 2, "materials.al.E", sub(MAT, "E = nan")),
    Case("E-inf", CHECK, 2, "materials.al.E", sub(MAT, "E = inf")),
    Case("E-GPa-typed", CHECK, 0, "warning: ", sub(MAT, "E = 71")),
    Case("E-huge", CHECK, 2, "materials.al.E: 1e+300 Pa is no material's value", sub(MAT, "E = 1e300")),
    Case("E-huge-run", RUN, 2, "the FE matrices would overflow", sub(MAT, "E = 1e300")),
    Case("rho-overflow", CHECK, 2, "materials.al.rho: 1e+12 kg/m^3 is no material's value", sub("rho = 2700.0", "rho = 1e12")),
    Case("E-missing", CHECK, 2, "materials.al.E", sub(MAT + "\n", "")),
    Case("nu-too-large", CHECK, 2, "materials.al.nu", sub("nu = 0.33", "nu = 0.5")),
    Case("nu-and-G", CHECK, 2, "materials.al", sub("nu = 0.33", "nu = 0.33\nG = 26e9")),
    Case("rho-negative", CHECK, 2, "materials.al.rho", sub("rho = 2700.0", "rho = -1")),
    Case("rho-g-per-cm3", CHECK, 0, "materials.al.rho: 2.7 kg/m^3", sub("rho = 2700.0", "rho = 2.7")),
    Case("rho-huge", CHECK, 0, "materials.al.rho", sub("rho = 2700.0", "rho = 2.7e6")),
    Case("material-unknown", CHECK, 2, "material", sub('material = "al"', 'material = "steel"')),
    # sections
    Case("width-negative", CHECK, 2, "sections.beam.width", sub("width = 0.003", "width = -0.003")),
    Case("width-missing", CHECK, 2, "sections.beam", sub("width = 0.003\n", "")),
    Case("shape-unknown", CHECK, 2, "sections.beam.shape", sub('shape = "rectangle"', 'shape = "oval"')),
    Case("section-tag-missing", CHECK, 2, "sections", sub("[sections.beam]", "[sections.bean]")),
    Case("orientation-zero", CHECK, 2, "orientation", sub("orientation = [0.0, 1.0, 0.0]", "orientation = [0.0, 0.0, 0.0]")),
    Case("orientation-parallel", CHECK, 2, "parallel", sub("orientation = [0.0, 1.0, 0.0]", "orientation = [1.0, 0.0, 0.0]")),
    # supports
    Case("support-tag-missing", CHECK, 2, "supports.ends.nodes", sub('nodes = "ends"', 'nodes = "end"')),
    Case("support-id-missing", CHECK, 2, "supports.ends.nodes", sub('nodes = "ends"', "nodes = [9999]")),
    Case("support-fix-bad", CHECK, 2, "supports.ends.fix", sub('fix = "all"', 'fix = ["ux", "uq"]')),
    Case("support-line-tag-joint", CHECK, 2, "of joint 'pin'", add('fix = "all"', '\n[supports.plane]\nnodes = "beam"\nfix = ["uz"]')),
    Case("support-joint-nodes-bad", CHECK, 2, "joint_nodes", add('fix = "all"', 'joint_nodes = "maybe"')),
    Case("support-line-tag-excluded", CHECK, 0, "", add('fix = "all"', '\n[supports.plane]\nnodes = "beam"\nfix = ["uz"]\njoint_nodes = "exclude"')),
    # joints
    Case("joint-type-bad", CHECK, 2, "joints.pin.type", sub('type = "clearance"', 'type = "bolt"')),
    Case("joint-tag-missing", CHECK, 2, "joints", sub("[joints.pin]", "[joints.pinn]")),
    Case("joint-pin-larger", CHECK, 2, "joints.pin", sub("pin_diameter = 0.006", "pin_diameter = 0.009")),
    Case("joint-axis-zero", CHECK, 2, "joints.pin.axis", sub("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 0.0]")),
    Case("joint-e-large", CHECK, 2, "joints.pin.e", sub("e = 0.0", "e = 1.5")),
    Case("joint-dof-bad", CHECK, 2, "joints.pin.clearance_dofs", sub('clearance_dofs = ["u2"]', 'clearance_dofs = ["u7"]')),
    Case("clearance-mm-in-m", CHECK, 0, "larger than the section", sub("hole_diameter = 0.008\npin_diameter = 0.006", "hole_diameter = 8\npin_diameter = 6")),
    # analysis
    Case("modes-zero", CHECK, 2, "analysis.modes", sub("modes = 4", "modes = 0")),
    Case("modes-float", CHECK, 2, "analysis.modes", sub("modes = 4", "modes = 2.5")),
    Case("reference-node-missing", CHECK, 2, "analysis.reference", lambda t: re.sub(r"node = \d+,", "node = 999,", t)),
    Case("reference-dir-bad", CHECK, 2, "analysis.reference", sub('direction = "uy"', 'direction = "up"')),
    Case("amplitude-negative", CHECK, 2, "analysis.amplitude", sub("amplitude = 0.02", "amplitude = -0.02")),
    Case("amplitude-large", CHECK, 0, "more than a tenth", sub("amplitude = 0.02", "amplitude = 5")),
    Case("delta-sl-bad", CHECK, 2, "analysis.delta_sl", sub("delta_sl = 0.01", "delta_sl = 2")),
    Case("gravity-bad", CHECK, 2, "analysis.gravity", add(AN, "gravity = [0, 1]")),
    Case("calibration-missing", RUN, 2, "nope.json", add(AN, 'impact_calibration = "nope.json"')),
    Case("unit-mm-on-metres", CHECK, 0, "is mesh.length_unit right", sub('length_unit = "m"', 'length_unit = "mm"')),
    # gravity on a mechanism, the reference DOF that does not move
    Case("mechanism-gravity", RUN, 2, "is a mechanism", lambda t: add(AN, "gravity = [0.0, -9.81, 0.0]")(sub('nodes = "ends"', "nodes = [1]")(t))),
    Case("mode-ref-still", ("run", "{model}", "-o", "{out}", "--no-plot", "--mode", "4"), 2, "does not move in mode 4"),
    # the command line
    Case("no-such-model", ("check", "{tmp}/nothing.toml"), 2, "not found"),
    Case("model-is-folder", ("check", "{tmp}"), 2, "error"),
    Case("run-no-model", ("run",), 2, "MODEL"),
    Case("run-cycles-zero", ("run", "{model}", "-o", "{out}", "--cycles", "0"), 2, "--cycles"),
    Case("run-amplitude-zero", ("run", "{model}", "-o", "{out}", "--amplitude", "0"), 2, "--amplitude"),
    Case("run-amplitude-nan", ("run", "{model}", "-o", "{out}", "--amplitude", "nan"), 2, "--amplitude"),
    Case("run-mode-zero", ("run", "{model}", "-o", "{out}", "--mode", "0"), 2, "--mode"),
    Case("run-mode-too-high", ("run", "{model}", "-o", "{out}", "--mode", "500", "--no-plot"), 2, "mode"),
    Case("run-top-negative", ("run", "{model}", "-o", "{out}", "--top", "-1"), 2, "--top"),
    Case("run-bad-int", ("run", "{model}", "--cycles", "many"), 2, "invalid int"),
    Case("run-unknown-option", ("run", "{model}", "--colour"), 2, "unrecognized"),
    Case("run-example-and-model", ("run", "{model}", "--example", "mast"), 2, "one of them"),
    Case("out-is-file", ("run", "{model}", "-o", "{model}"), 2, "not a folder"),
    Case("out-under-file", ("run", "{model}", "-o", "{model}/sub"), 2, "is a file"),
    Case("out-earlier-run", ("run", "{model}", "-o", "{tmp}/model", "--no-plot"), 2, "--force"),
    Case("simulate-n-modes-zero", ("simulate", "{model}", "-o", "{out}", "--n-modes", "0"), 2, "--n-modes"),
    Case("simulate-t-end-neg", ("simulate", "{model}", "-o", "{out}", "--t-end", "-1"), 2, "--t-end"),
    Case("simulate-mode-ref-still", ("simulate", "{model}", "-o", "{out}", "--mode", "4"), 2, "does not move in mode 4"),
    Case("modes-n-zero", ("modes", "{model}", "-o", "{out}", "-n", "0"), 2, "-n"),
    Case("modes-too-many", ("modes", "{model}", "-o", "{out}", "-n", "100000", "--no-plot", "--no-vtu"), 2, "DOFs"),
    Case("example-unknown", ("example", "nosuch", "{out}"), 2, "nosuch"),
    Case("decay-single-neg-peak", ("decay-single", "--example", "config2", "--peak", "-1", "-o", "{out}"), 2, "--peak"),
    Case("no-command", (), 2, ""),
]


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 60
    assert len({c.name for c in CASES}) == len(CASES)


# --- running it ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def example(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("config2")
    files = write_structure_files("paper-config2", d, options={"elements": 20})
    return Path(files["model"])


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input(case: Case, example: Path, tmp_path: Path, capsys) -> None:
    for f in example.parent.iterdir():
        shutil.copy(f, tmp_path / f.name)
    model = tmp_path / example.name
    if case.edit is not None:
        model.write_text(case.edit(model.read_text()))
    if case.name == "out-earlier-run":
        (tmp_path / "model").mkdir()
        (tmp_path / "model" / "manifest.json").write_text('{"files": []}')
    out = tmp_path / "out"
    argv = [
        a.replace("{model}", str(model)).replace("{out}", str(out)).replace("{tmp}", str(tmp_path))
        for a in case.argv
    ]
    code = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code == case.code, err
    assert case.fragment in err, err
    lines = [ln for ln in err.splitlines() if ln and not ln.startswith("warning: ")]
    if code == 2 and case.argv and case.argv[0] != "run" or code == 2 and "usage:" not in err:
        # one line of error (argparse's usage errors add their usage line)
        assert len(lines) <= 1 or "usage:" in err, err


def test_internal_failure_is_exit_1_with_the_traceback_only_under_debug(
    example: Path, tmp_path: Path, capsys, monkeypatch
) -> None:
    import jointnet.cli.check as chk

    def boom(args):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(chk, "run", boom)
    assert main(["check", str(example)]) == 1
    err = capsys.readouterr().err
    assert "internal error: ZeroDivisionError: boom" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert main(["check", "--debug", str(example)]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_ctrl_c_exits_130_with_one_line(example: Path, capsys, monkeypatch) -> None:
    import jointnet.cli.check as chk

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(chk, "run", interrupted)
    assert main(["check", str(example)]) == 130
    err = capsys.readouterr().err
    assert err.strip() == "jointnet check: interrupted: stopped by Ctrl-C"


def test_closed_stdout_ends_quietly(example: Path, capsys, monkeypatch) -> None:
    import jointnet.cli.check as chk

    def closed(args):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(chk, "run", closed)
    monkeypatch.setattr(os, "dup2", lambda *a: None)  # keep pytest's stdout
    assert main(["check", str(example)]) == 0
    assert capsys.readouterr().err == ""


def test_json_carries_the_warnings(example: Path, tmp_path: Path, capsys) -> None:
    import json

    model = tmp_path / example.name
    for f in example.parent.iterdir():
        shutil.copy(f, tmp_path / f.name)
    model.write_text(model.read_text().replace(MAT, "E = 71"))
    assert main(["check", "--json", str(model)]) == 0
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert any("materials.al.E" in w for w in doc["warnings"])
    assert "warning:" not in cap.err  # in the JSON, not repeated on stderr


def test_force_replaces_the_earlier_run(example: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    argv = ["run", str(example), "-o", str(out), "--no-plot", "--cycles", "3"]
    assert main(argv) == 0
    stale = out / "decay.csv"
    assert stale.is_file() and (out / "manifest.json").is_file()
    assert main(argv) == 2
    assert "--force" in capsys.readouterr().err
    assert main([*argv, "--force"]) == 0
    import json

    man = json.loads((out / "manifest.json").read_text())
    names = {f["path"] for f in man["files"]}
    assert {"decay.csv", "joints.csv", "summary.json"} <= names
    assert {p.name for p in out.iterdir()} == names | {"manifest.json"}
    assert len({p.stat().st_mode & 0o777 for p in out.iterdir()}) == 1


def test_amplitude_on_the_command_line_is_in_the_model_length_unit(
    example: Path, tmp_path: Path, capsys
) -> None:
    import json

    from jointnet.cli import main as cli

    assert cli(["run", str(example), "-o", str(tmp_path / "m"), "--no-plot", "--cycles", "2",
                "--amplitude", "0.02", "--json"]) == 0  # fmt: skip
    peak_m = json.loads(capsys.readouterr().out)["modes"][0]["peak0_m"]
    mm = tmp_path / "mm"
    mm.mkdir()
    msh = example.with_suffix(".msh")
    # the same beam in millimetres: mesh coordinates and length keys x 1000
    import meshio

    mesh = meshio.read(msh)
    mesh.points = mesh.points * 1e3
    meshio.write(mm / msh.name, mesh, file_format="gmsh22", binary=False)
    text = example.read_text().replace('length_unit = "m"', 'length_unit = "mm"')
    for key, v in (("width", 0.003), ("height", 0.02), ("hole_diameter", 0.008),
                   ("pin_diameter", 0.006), ("amplitude", 0.02), ("amplitude_floor", 0.0004)):
        text = text.replace(f"{key} = {v}\n", f"{key} = {v * 1e3:g}\n")  # fmt: skip
    (mm / example.name).write_text(text)
    assert cli(["run", str(mm / example.name), "-o", str(tmp_path / "mmo"), "--no-plot",
                "--cycles", "2", "--amplitude", "20", "--json"]) == 0  # fmt: skip
    peak_mm = json.loads(capsys.readouterr().out)["modes"][0]["peak0_m"]
    # 20 (mm) on the mm model is 0.02 m on the metre model: the same start peak, SI inside
    assert abs(peak_mm - peak_m) <= 1e-12 * peak_m  # 20 * 1e-3 vs 0.02: a few ulps
