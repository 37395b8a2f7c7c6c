"""Configuration 1's root hinge: the state-switch loss of a joint on a support.

The paper's configuration 1 is a vertical cantilever whose root is a small-clearance
joint; its pinned side is the support. The paper neglects impact there (Sec. III, kept
as ``impact_law = "paper"``); the default, measured impact law simulates the root's own
gap system (its floating state, the beam turning freely about the root, regularised by
a weak spring) and measures the drop of the peak per cycle that the contact and release
switches cause (docs/theory.md §4b, *A side held by a support*). This script predicts
the decay with both laws and prints the root's measured table and the time to 50 % of
each.

Usage::

    python examples/supported_side.py [OUT]      # default OUT = out/supported_side

Writes ``OUT/results.json`` (lengths in m, times in s).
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


def t_fraction(t: np.ndarray, a: np.ndarray, frac: float) -> float:
    """First time (s) the peak is at or below ``frac`` of the start (NaN if never)."""
    ok = np.flatnonzero(a <= frac * a[0])
    return float(t[ok[0]]) if ok.size else float("nan")


def main(out: Path, elements: int | None = None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        options = {"elements": elements} if elements else {}
        files = write_structure_files("paper-config1-small-clearance", tmp, options=options)
        model = jointnet.load(files["model"])
    an = model.analysis
    jm = joint_modes(model, 1)
    result: dict = {"amplitude_m": float(an.amplitude)}
    for law in ("paper", "auto"):
        inp = decay_input(model, jm, 1, impact_law=law)
        d = step_decay(
            inp, float(an.amplitude), cycles=int(an.cycles), peak_floor=an.amplitude_floor
        )
        drop = inp.joints[0].impact_drop
        result[law] = {
            "t50_s": t_fraction(np.r_[0.0, d.t_s], np.r_[d.peak0, d.peak_m], 0.5),
            "cycles": int(d.n_cycles),
            "period_source": inp.period_source,
            "table_rho": None if drop is None else drop.rho.tolist(),
            "table_drop_over_eps_ref": None if drop is None else drop.drop.tolist(),
            "eps_ref_m": float(inp.eps_ref[0]),
        }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "results.json", result)
    tab = result["auto"]
    print("root's measured drop per cycle (over eps_ref) at W/eps_ref:")
    for r, dd in zip(tab["table_rho"], tab["table_drop_over_eps_ref"], strict=True):
        print(f"  {r:7.3f}  {dd:.5f}")
    for law in ("paper", "auto"):
        print(f"{law:6s} t50 {result[law]['t50_s']:.3f} s ({result[law]['cycles']} cycles)")
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out") / "supported_side")
