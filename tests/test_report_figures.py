"""The report modules draw on their own ``Figure`` objects: no backend switch, no pyplot."""

import re
import subprocess
import sys
from pathlib import Path

import jointnet

_SRC = Path(jointnet.__file__).parent
#: lines that switch the backend or bring in pyplot's global figure registry
_GLOBAL = r"matplotlib\.use\(|import matplotlib\.pyplot|from matplotlib import pyplot"


def test_no_backend_switch_in_the_library():
    hits = [
        f"{p.relative_to(_SRC)}:{i}"
        for p in sorted(_SRC.rglob("*.py"))
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if re.search(_GLOBAL, line)
    ]
    assert hits == []


def test_plotting_leaves_backend_and_pyplot_alone(tmp_path):
    # in a fresh interpreter with a chosen (non-Agg) backend: after the plots the backend
    # is the same and pyplot was never imported by them
    code = f"""
import sys, matplotlib
matplotlib.use("svg")
import numpy as np
from jointnet.report.joint_plots import plot_floating_frequency, plot_frequency_drop
plot_floating_frequency(r"{tmp_path / 'a.png'}", np.array([3.0, 2.5, 2.0]),
                        np.array([1e-3, 1e-4]))
plot_frequency_drop(r"{tmp_path / 'b.png'}", ["j1", "j2"], np.array([5.0, 1.0]))
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["svg", "False"]
    assert (tmp_path / "a.png").stat().st_size > 0
    assert (tmp_path / "b.png").stat().st_size > 0
