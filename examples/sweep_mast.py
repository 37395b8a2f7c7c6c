"""Tolerance study of the bundled 6-bay mast: restitution and amplitude scatter.

Every joint's restitution uniform in [0.3, 0.8] (it straddles the knee of Eq. (28) at
0.4, below which the paper's calibration holds the impact loss constant) and the start
amplitude 3 or 5 mm; stepped in lockstep.

Run: python examples/sweep_mast.py [OUT_DIR] [N]
Writes the sweep's tables (CSV), summary.json and plots into OUT_DIR.
"""

import sys
import tempfile
from pathlib import Path

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.report.sweep_plots import write_plots
from jointnet.sweeps.tables import write_tables


def main(out: Path, n: int = 64) -> dict:
    files = write_structure_files("mast", out / "model", force=True)
    model = jointnet.load(files["model"])
    res = jointnet.sweep(
        model,
        ["joints.*.e=uniform(0.3, 0.8)", "analysis.amplitude=[3e-3, 5e-3]"],
        n,
        seed=1,
    )
    write_tables(out, res, csv=True)
    write_plots(out, res)
    q = res.summary["quantiles"]["t50_s"]
    print(f"t50 median {q['p50']:.4g} s, 5-95 %: {q['p5']:.4g} - {q['p95']:.4g} s")
    return res.summary


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp())
    main(out, int(sys.argv[2]) if len(sys.argv) > 2 else 64)
