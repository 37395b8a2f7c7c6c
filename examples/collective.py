"""Joints that share a load path: the collective measurement of a truss mast.

The measured impact law (docs/theory.md §4b) measures each joint's drop per cycle with
every other joint in contact; the decay adds them. Joints in one load path do not add
their losses, so a mode with several clearance joints is also measured with every
clearance free (docs/theory.md §4c, docs/decay.md §1.3): the structure's gap system
released from the start peak and stepped by the Moreau-Jean scheme. Its drop per cycle
scales the joints' drops, its period the force law's.

This script builds the 2-bay mast (``jointnet example mast --bays 2``), predicts its
decay with the joints' drops added (``collective=False``) and with the collective
measurement (the default), and prints the times to 50 % and 10 %, the share
``s(W) = D(W) / sum_j D_j(W)`` and the period ratio at the measured peaks.

Usage::

    python examples/collective.py [OUT]      # default OUT = out/collective

Writes ``OUT/results.json``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import jointnet
from jointnet._atomic import write_json
from jointnet.catalogue import write_structure_files
from jointnet.decay.cycle_stepper import step_decay
from jointnet.decay.from_model import decay_input
from jointnet.reduction import joint_modes
from jointnet.validation import time_to_fraction


def main(out: Path, bays: int = 2) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        files = write_structure_files("mast", tmp, options={"bays": bays})
        model = jointnet.load(files["model"])
    jm = joint_modes(model, 1)
    amp = float(model.analysis.amplitude)  # m
    result: dict = {"peak0_m": amp}
    for label, coll in (("sum", False), ("collective", None)):
        inp = decay_input(model, jm, 1, collective=coll)
        d = step_decay(inp, amp, cycles=int(model.analysis.cycles),
                       peak_floor=model.analysis.amplitude_floor)  # fmt: skip
        t, a = np.asarray(d.t_s), np.asarray(d.peak_m)
        result[label] = {
            "period_source": inp.period_source,
            "t50_s": time_to_fraction(t, a, 0.5),
            "t10_s": time_to_fraction(t, a, 0.1),
            "freq_first_hz": float(d.freq_hz[0]),
        }
        if inp._coll is not None:
            c = inp._coll
            result[label].update(
                measured_peak_m=list(c.peak), share=list(c.share),
                period_peak_m=list(c.period_peak), period_ratio=list(c.ratio),
                moreau_steps=c.n_steps,
            )  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "results.json", result)
    for label in ("sum", "collective"):
        r = result[label]
        print(f"{label:10s}: t50 {r['t50_s']:.4f} s, t10 {r['t10_s']:.4f} s "
              f"(period: {r['period_source']})")  # fmt: skip
    c = result["collective"]
    for w, s in zip(c["measured_peak_m"], c["share"], strict=True):
        print(f"  peak {1e3 * w:6.3f} mm: collective drop / sum of the joints' = {s:.3f}")
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/collective"))
