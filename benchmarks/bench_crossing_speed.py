"""Benchmark: the cost of the projected crossing speed on a single-clearance mode.

The stepper multiplies the force law's period by the factor of
``jointnet.decay.inputs._ProjectedPeriod`` (docs/theory.md §1, *The crossing speed*).
This measures ``step_decay`` on a one-joint mode (small-clearance friction, gravity,
structural damping) with that factor and with the force law's period alone
(``measured_period=False``), side by side in one run, alternating the two, for the
vectorised period after the loop (the default) and the per-cycle one (a time limit),
and prints the ratio of the best times. Run:

    python benchmarks/bench_crossing_speed.py [--quick]
"""

from __future__ import annotations

import argparse
import dataclasses
import timeit

from jointnet.decay.cycle_stepper import step_decay
from jointnet.decay.force_law import force_law
from jointnet.decay.inputs import JointDecayInput, ModeDecayInput
from jointnet.decay.single import GravityFriction, SmallClearanceFriction


def mode() -> ModeDecayInput:
    """Configuration 1's numbers in round form: eps_ref 10 mm, 6.6 Hz in contact."""
    law = force_law([0.01], [0.0, 0.0135 * (2 * 3.141592653589793 * 6.627) ** 2], 0.0135)
    fr = SmallClearanceFriction(0.3, 2e-3, 71e9, 1.33e-11, 0.01, 0.05, 0.0)
    gr = GravityFriction(0.3, 0.054, 9.80665, 0.01, 0.02)
    jt = JointDecayInput("root", 0.02, 0.01, fr, gr, speed_ratio=0.853)
    return ModeDecayInput(law, [jt], delta_sl=0.01)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    n, rep = (20, 3) if args.quick else (200, 7)
    proj = mode()
    law = dataclasses.replace(proj, measured_period=False)
    for label, kw in (("period after the loop", {}), ("period per cycle (t_end)", {"t_end": 1e9})):
        best = {"projected": float("inf"), "law": float("inf")}
        for _ in range(rep):
            for name, inp in (("projected", proj), ("law", law)):
                t = timeit.timeit(
                    lambda i=inp, k=kw: step_decay(i, 0.04, cycles=1000, **k), number=n
                )
                best[name] = min(best[name], t / n)
        d = step_decay(proj, 0.04, cycles=1000, **kw)
        print(
            f"{label}: {d.n_cycles} cycles, projected {best['projected'] * 1e6:.0f} us, "
            f"law {best['law'] * 1e6:.0f} us, ratio {best['projected'] / best['law']:.2f}"
        )


if __name__ == "__main__":
    main()
