"""The plots as matplotlib Figures, as in a notebook: predict, draw, adjust, save.

Every plot of jointnet has a ``*_figure`` function that returns a
``matplotlib.figure.Figure`` (no pyplot, the backend left as it is: a notebook keeps
its inline backend) and a ``plot_*`` writer of the same figure (docs/plots.md). This
script predicts the decay of the paper's configuration 2, takes three of the
structure's figures, draws on one of them and saves them (``jointnet.report.save_figure``:
``Figure.savefig`` through a temporary file); in a notebook the last line of a cell,
``fig``, shows it.

Run: python examples/figures_in_python.py [OUT_DIR]
Writes envelope.png, log_decrement.png and frequency.png into OUT_DIR.
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.decay.prediction import predict_mode
from jointnet.report import save_figure
from jointnet.report.structure_plots import (
    envelope_figure,
    frequency_figure,
    log_decrement_figure,
)
from jointnet.validation import time_to_fraction


def main(out: Path, cycles: int = 300) -> dict:
    files = write_structure_files("paper-config2", out / "model", force=True)
    model = jointnet.load(files["model"])
    res = predict_mode(model, mode=1, cycles=cycles)  # one mode's ModePrediction

    fig = envelope_figure(res)  # a matplotlib.figure.Figure
    ax = fig.axes[0]
    # draw on it like any figure: mark the time to half the start peak (s)
    d = res.decay
    t50 = time_to_fraction(np.r_[0.0, d.t_s], np.r_[d.peak0, d.peak_m], 0.5)
    ax.axvline(t50, color="k", lw=0.8, ls=":", label=f"t50 = {t50:.3g} s")
    ax.legend(loc="upper right", fontsize=8)

    figs = {
        "envelope": fig,
        "log_decrement": log_decrement_figure(res),
        "frequency": frequency_figure(res),
    }
    for name, f in figs.items():
        save_figure(f, out / f"{name}.png", dpi=100)  # f.savefig, atomically
    print(f"mode 1: t50 = {t50:.4g} s; wrote {', '.join(figs)} into {out}")
    return {"t50_s": t50, "figures": figs}


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp())
    main(out)
