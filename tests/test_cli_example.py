"""Tests of ``jointnet example``: list, write, refuse to overwrite, options, JSON."""

from __future__ import annotations

import json

import pytest

import jointnet
from jointnet.catalogue import STRUCTURES, build_structure
from jointnet.cli import main


def test_list_names_every_example(capsys):
    assert main(["example", "--list"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(STRUCTURES)
    for name, line in zip(STRUCTURES, out, strict=True):
        assert line.startswith(name + " ")
    for required in ("mast", "antenna", "paper-config1-small-clearance",
                     "paper-config1-constricted", "paper-config2"):  # fmt: skip
        assert required in STRUCTURES


def test_list_json(capsys):
    assert main(["example", "--list", "--json"]) == 0
    items = json.loads(capsys.readouterr().out)
    assert [i["name"] for i in items] == list(STRUCTURES)
    assert all(i["description"] for i in items)


@pytest.mark.parametrize("name", list(STRUCTURES))
def test_every_example_builds_and_loads(name, tmp_path):
    opts = {"bays": 2, "elements_per_member": 1} if name.startswith("mast") else {}
    if name.startswith("antenna"):
        opts = {"rings": 1, "elements_per_member": 1}
    assert main(["example", name, str(tmp_path), "--json"] + _flags(opts)) == 0
    model = jointnet.load(tmp_path / f"{name}.toml")
    assert model.joints
    assert (tmp_path / "README.txt").read_text().startswith(f"{name}: ")


def _flags(opts):
    out = []
    for k, v in opts.items():
        out += ["--" + k.replace("_", "-"), str(v)]
    return out


def test_json_prints_written_paths_and_refuses_to_overwrite(tmp_path, capsys):
    argv = ["example", "mast", str(tmp_path), "--bays", "2", "--json"]
    assert main(argv) == 0
    files = json.loads(capsys.readouterr().out)
    assert files["example"] == "mast"
    for key in ("model", "mesh", "readme"):
        assert (tmp_path / files[key].split("/")[-1]).is_file()
    before = (tmp_path / "mast.toml").read_text()
    assert main(["example", "mast", str(tmp_path), "--bays", "3"]) == 2
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "mast.toml").read_text() == before
    assert main(["example", "mast", str(tmp_path), "--bays", "3", "--force"]) == 0
    assert "3 bays" in (tmp_path / "mast.toml").read_text()


def test_readme_keeps_one_paragraph_per_example(tmp_path):
    assert main(["example", "paper-config2", str(tmp_path)]) == 0
    assert main(["example", "paper-config1-constricted", str(tmp_path)]) == 0
    assert main(["example", "paper-config2", str(tmp_path), "--force"]) == 0
    text = (tmp_path / "README.txt").read_text()
    assert text.count("paper-config2: ") == 1 and text.count("paper-config1-constricted: ") == 1


def test_bad_input_exits_2(tmp_path, capsys):
    assert main(["example", "mastt", str(tmp_path)]) == 2
    assert "did you mean 'mast'" in capsys.readouterr().err
    assert main(["example", "antenna", str(tmp_path), "--bays", "3"]) == 2
    assert "--bays" in capsys.readouterr().err
    assert main(["example", "antenna", str(tmp_path), "--modules", "5"]) == 2
    assert main(["example", "mast"]) == 2
    assert not list(tmp_path.iterdir())


def test_modules_option_sets_rings():
    _, toml = build_structure("antenna", rings=None, elements_per_member=1)
    assert "7 modules" in toml
    argv_ok = main(["example", "antenna", "--list"])  # --list ignores the rest
    assert argv_ok == 0
    from jointnet.cli.example import _MODULES_TO_RINGS

    for modules, rings in _MODULES_TO_RINGS.items():
        assert 1 + 3 * rings * (rings + 1) == modules


def test_options_reach_the_structure():
    _, toml = build_structure("paper-config2", eps=0.5e-3)
    assert "pin_diameter = 0.007" in toml
    _, toml = build_structure("paper-config1-small-clearance", theta0=0.01)
    assert "theta0 = 0.01" in toml
    _, toml = build_structure("mast-triangular", bays=2)
    assert "triangular" in toml


def test_writes_leave_no_temporary_files(tmp_path):
    assert main(["example", "paper-config1-small-clearance", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["README.txt", "paper-config1-small-clearance.msh",
                     "paper-config1-small-clearance.toml"]  # fmt: skip
