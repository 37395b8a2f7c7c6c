"""Configuration 1's period with the contact mode's projected crossing speed.

The paper's configuration 1 (a vertical cantilever whose root is a small-clearance
joint) has one clearance, and its pinned side is supported: when the root releases the
beam turns about it as a rigid body with the contact mode's momentum, so the reference
crosses the clearance at ``c`` times its contact speed, ``c`` the M-orthogonal
projection of the contact mode on the floating one (docs/theory.md §1, *The crossing
speed*). This script predicts the decay with that period (the default,
``period_source = "projected"``) and with the force law's (Eq. 3 as printed), and
prints ``c``, the frequency at a few peaks and the time to 50 % of each.

Usage::

    python examples/crossing_speed.py [OUT]      # default OUT = out/crossing_speed

Writes ``OUT/results.json``.
"""

from __future__ import annotations

import dataclasses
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
    inp = decay_input(model, joint_modes(model, 1), 1)
    eps = float(inp.eps_ref[0])  # m
    peaks = np.array([1.5, 2.0, 3.0, 4.0]) * eps  # m
    result: dict = {
        "speed_ratio": inp.joints[0].speed_ratio,
        "eps_ref_m": eps,
        "f_contact_hz": inp.f_contact_hz,
        "peaks_m": peaks.tolist(),
    }
    for name, i in (("projected", inp), ("law", dataclasses.replace(inp, measured_period=False))):
        d = step_decay(i, float(an.amplitude), cycles=int(an.cycles), peak_floor=an.amplitude_floor)
        result[name] = {
            "period_source": i.period_source,
            "f_at_peaks_hz": (1.0 / i.period_s(peaks)).tolist(),
            "t50_s": t_fraction(np.r_[0.0, d.t_s], np.r_[d.peak0, d.peak_m], 0.5),
            "cycles": int(d.n_cycles),
        }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "results.json", result)
    print(f"c = {result['speed_ratio']:.5f} (contact {result['f_contact_hz']:.4f} Hz)")
    for name in ("projected", "law"):
        r = result[name]
        fs = ", ".join(f"{f:.3f}" for f in r["f_at_peaks_hz"])
        print(f"{name:9s} f at {', '.join(f'{p * 1e3:.0f}' for p in peaks)} mm: {fs} Hz; "
              f"t50 {r['t50_s']:.3f} s")  # fmt: skip
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out") / "crossing_speed")
