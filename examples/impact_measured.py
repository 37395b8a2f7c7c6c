"""The impact law measured on the joint's own sides, against Eq. (28) and the exact reference.

The paper's configuration 2 (a clamped-clamped aluminium beam, pin at 0.55 m, eps = 1 mm):
its pin is a graph bridge, so the default impact law (``analysis.impact_law = "auto"``)
measures its drop per cycle by short exact simulations of the beam with the pin's gap
(docs/theory.md §4b). This script predicts the decay with that law and with Eq. (28),
and computes the exact event-driven reference of the same Craig-Bampton model
(``jointnet simulate --method exact``), then prints the time to 50 % and 10 % of each
and the first cycle's frequency. The pin is the mode's only clearance, so with the
measured law the prediction also steps with the period measured in the pin's exact gap
system (the force law's with Eq. 28).

Usage::

    python examples/impact_measured.py [OUT]      # default OUT = out/impact_measured

Writes ``OUT/results.json``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.sim.exact import simulate_exact


def t_fraction(t: np.ndarray, a: np.ndarray, frac: float) -> float:
    """First time (s) the peak about the centre is at or below ``frac`` of the start."""
    ok = np.flatnonzero(a <= frac * a[0])
    return float(t[ok[0]]) if ok.size else float("nan")


def main(out: Path, elements: int | None = None, cycles: int | None = None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        options = {"elements": elements} if elements else {}
        model = jointnet.load(write_structure_files("paper-config2", tmp, options=options)["model"])
    result = {}
    for law in ("auto", "paper"):
        d = jointnet.predict_decay(model, 1, impact_law=law, cycles=cycles)
        t = np.r_[0.0, d.t_s]
        a = np.r_[d.peak0, d.peak_m]
        result[law] = {
            "t50_s": t_fraction(t, a, 0.5), "t10_s": t_fraction(t, a, 0.1),
            "f1_hz": float(d.freq_hz[0]),
        }  # fmt: skip
    h = simulate_exact(model, cycles=cycles)
    result["exact"] = {
        "t50_s": t_fraction(np.asarray(h.peak_t), np.asarray(h.amplitude), 0.5),
        "t10_s": t_fraction(np.asarray(h.peak_t), np.asarray(h.amplitude), 0.1),
        "f1_hz": 1.0 / float(h.peak_t[1] - h.peak_t[0]) if h.n_cycles else float("nan"),
        "cycles": h.n_cycles,
        "impacts": h.settings["n_impacts"],
        "balance_error": h.settings["balance_error"],
    }
    out.mkdir(parents=True, exist_ok=True)
    from jointnet._atomic import write_json

    write_json(out / "results.json", result)
    for k, v in result.items():
        t50, t10, f1 = v["t50_s"], v["t10_s"], v["f1_hz"]
        print(f"{k:6s} t50 = {t50:.3g} s, t10 = {t10:.3g} s, f1 = {f1:.4g} Hz")
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/impact_measured"))
    sys.exit(0)
