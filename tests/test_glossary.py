"""Every CSV column and JSON key the writers emit is a name of docs/glossary.md.

The commands run on small bundled examples (the paper's configuration 2 in 10
elements, the single-joint examples), every ``*.csv`` header and ``*.json`` file they
write and their ``--json`` output are read, and each name must stand in the first
column of one of the glossary's tables. Keys that are data (joint names, parameter
paths, file roles) are not names: the glossary says which tables hold them.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re
from pathlib import Path

import pytest

from jointnet.catalogue import write_structure_files
from jointnet.cli import main

GLOSSARY = Path(__file__).resolve().parents[1] / "docs" / "glossary.md"

#: JSON objects whose keys are data, not names: joint names, varied parameters' paths,
#: stop reasons counted, file roles (docs/glossary.md, "Keys that are data").
DATA_KEYED = {"spearman", "mode_switch", "p_first_to_switch", "p_last_to_rattle",
              "stop_reasons", "files"}  # fmt: skip
#: A varied model-file parameter as a column of a sweep's samples.csv.
PARAMETER_PATH = re.compile(r"^(joints|analysis|sections|materials)\.")


def glossary_names() -> set[str]:
    """The backquoted names in the first column of the glossary's tables."""
    names: set[str] = set()
    for line in GLOSSARY.read_text(encoding="utf-8").splitlines():
        if line.startswith("| `"):
            names.update(re.findall(r"`([^`]+)`", line.split("|")[1]))
    return names


def _keys(obj, where: str, out: dict[str, set[str]], parent: str = "") -> None:
    if isinstance(obj, dict):
        for k, v in obj.items():
            if parent not in DATA_KEYED:
                out.setdefault(k, set()).add(where)
            _keys(v, where, out, "" if parent in DATA_KEYED else k)
    elif isinstance(obj, list):
        for v in obj:
            _keys(v, where, out)


def _run(argv: list[str]) -> str:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(argv) == 0, argv
    return buf.getvalue()


@pytest.fixture(scope="module")
def emitted(tmp_path_factory) -> dict[str, set[str]]:
    root = tmp_path_factory.mktemp("glossary")
    model = write_structure_files("paper-config2", root / "ex", options={"elements": 10})["model"]
    swept = Path(model).with_name("swept.toml")
    swept.write_text(
        Path(model).read_text(encoding="utf-8")
        + '\n[sweep]\nn = 4\nseed = 1\n[sweep.vary]\n'
        '"joints.*.clearance" = "uniform(0.0009, 0.0011)"\n"analysis.amplitude" = [3e-3, 5e-3]\n',
        encoding="utf-8",
    )
    m = str(model)
    runs = {
        "run": ["run", m, "-o", str(root / "run"), "--cycles", "40", "--no-plot"],
        "modes": ["modes", m, "-n", "3", "--joints", "-o", str(root / "modes"), "--no-plot"],
        "simulate": ["simulate", m, "-o", str(root / "sim"), "--n-modes", "2", "--cycles", "3",
                     "--no-plot"],
        "compare": ["compare", m, "-o", str(root / "cmp"), "--n-modes", "2", "--cycles", "3",
                    "--no-plot"],
        "sweep": ["sweep", str(swept), "-o", str(root / "sweep"), "--csv", "--no-plot",
                  "--no-progress"],
        "decay-single config2": ["decay-single", "--example", "config2", "-o",
                                 str(root / "ds2"), "--no-plot"],
        "decay-single config1": ["decay-single", "--example", "config1-constricted", "-o",
                                 str(root / "ds1"), "--no-plot"],
    }  # fmt: skip
    out: dict[str, set[str]] = {}
    for name, argv in runs.items():
        _keys(json.loads(_run([*argv, "--json"])), f"{name} --json", out)
    for path in sorted(root.rglob("*.csv")):
        with open(path, newline="", encoding="utf-8") as fh:
            header = next(csv.reader(fh))
        for col in header:
            if not PARAMETER_PATH.match(col):
                out.setdefault(col, set()).add(str(path.relative_to(root)))
    for path in sorted(root.rglob("*.json")):
        _keys(json.loads(path.read_text(encoding="utf-8")), str(path.relative_to(root)), out)
    return out


def test_every_emitted_name_is_in_the_glossary(emitted) -> None:
    missing = {k: sorted(v) for k, v in emitted.items() if k not in glossary_names()}
    assert missing == {}


def test_the_writers_were_read(emitted) -> None:
    # the check above can only fail if the outputs were found: the main files' names
    for name in ("t_s", "peak_m", "delta_exact", "xi_mechanism", "freq_hz", "modal_mass",
                 "t50_s", "switch_amplitude_m", "delta_a_exact", "w_m", "sample"):  # fmt: skip
        assert name in emitted, name


def test_old_names_are_gone(emitted) -> None:
    # renamed for one name per quantity (the old ones: docs/glossary.md, "Renamed")
    for old in ("log_decrement", "log_decrement_paper", "log_decrement_exact", "t_50_s",
                "time_to_50pct_s", "peak_last_m", "final_peak_m", "m_star_kg",
                "modal_mass_kg", "xi_gravity_friction"):  # fmt: skip
        assert old not in emitted, old


def test_old_python_names_read_with_a_warning() -> None:
    import numpy as np

    from jointnet._deprecated import RenamedWarning
    from jointnet.decay import predict_single_joint
    from jointnet.decay.single import GravityFriction

    g = GravityFriction(0.2, 0.5, 9.80665, 0.01, 0.01)
    d = predict_single_joint(1e-2, 0.0, 10.0, 400.0, a0=1e-2, mechanisms=[g], n_cycles=5)
    assert "gravity" in d.xi_mechanism  # the structure's key, not "gravity_friction"
    for old, new in (("t", "t_s"), ("peak", "peak_m"), ("a", "a_m"),
                     ("xi_by_mechanism", "xi_mechanism"), ("delta_paper", "delta_a_paper"),
                     ("delta_exact", "delta_a_exact")):  # fmt: skip
        with pytest.warns(RenamedWarning, match=f"SingleJointDecay.{old} is deprecated"):
            value = getattr(d, old)
        assert value is getattr(d, new)  # the same object under the old name
    assert np.all(np.isfinite(d.t_s))
