"""Benchmark of the whole-structure decay stepper (jointnet.decay.cycle_stepper.step_decay).

Target (issue 5): 10,000 cycles x 500 joints in under a second once the modes are
known. Measures the time of ``step_decay`` on synthetic modes (every joint with
small-clearance friction, impact and gravity friction) over a grid of cycles x joints,
and the scaling exponents (log time vs log size). Run:

    python benchmarks/bench_decay.py [--quick]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from jointnet.decay.force_law import force_law, period_scalar
from jointnet.decay.single import GravityFriction, Impact, SmallClearanceFriction
from jointnet.decay.structure import JointDecayInput, ModeDecayInput, step_decay


def synthetic_mode(n_joints: int, seed: int = 0) -> ModeDecayInput:
    """A mode with ``n_joints`` clearance joints closing between 0.1 and 1 mm.

    Losses are small (loss factor ~1e-4 per cycle) so that 10,000 cycles do not end the
    motion, and every joint stays in contact in most cycles (the costly case).
    """
    rng = np.random.default_rng(seed)
    m_star = 2.0
    k_star = m_star * (2 * np.pi * 12.0) ** 2
    eps_ref = np.sort(rng.uniform(1e-4, 1e-3, n_joints))
    # stiffness grows as joints close: from 30 % of k* (all floating) to k*
    k = k_star * np.linspace(0.3, 1.0, n_joints + 1)
    law = force_law(eps_ref, k, m_star)
    joints = []
    for j, e in enumerate(eps_ref):
        joints.append(
            JointDecayInput(
                f"j{j}",
                e / 10.0,
                float(e),
                friction=SmallClearanceFriction(0.2, 5e-3, 70e9, 2e-10, 5e-3, 5e-3 / n_joints),
                gravity=GravityFriction(0.2, 1e-3 / n_joints, 9.81, 0.01, 1e-3),
                impact=Impact(0.5, 8.0, 9.0, 1.0 - 6e-6 / n_joints),
                # the model path's reading (C_ref = s C / psi); psi = eps / eps_ref and
                # s = 1 keep the loss level of the one-joint reading
                impact_psi=0.1,
                impact_share=1.0,
            )
        )
    return ModeDecayInput(law, tuple(joints), delta_sl=1e-5)


def time_step(inp: ModeDecayInput, cycles: int, repeat: int = 3) -> tuple[float, float]:
    """Best time of ``step_decay`` and of the exact periods alone at the same peaks (s).

    The periods (:func:`period_scalar`, one per cycle) are a floor of any exact stepper;
    their ratio to the whole is less sensitive to other jobs on the machine.
    """
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        d = step_decay(inp, 1.2e-2, cycles=cycles)
        best = min(best, time.perf_counter() - t0)
    assert d.n_cycles == cycles, (d.n_cycles, d.stop_reason)
    peaks = d.peak_start.tolist()
    best_p = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for w in peaks:
            period_scalar(inp.law, w)
        best_p = min(best_p, time.perf_counter() - t0)
    return best, best_p


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grid")
    args = ap.parse_args()
    cycles_grid = [1_000, 10_000] if args.quick else [1_000, 3_000, 10_000]
    joints_grid = [50, 500] if args.quick else [50, 150, 500]
    rows = []
    for nj in joints_grid:
        inp = synthetic_mode(nj)
        for nc in cycles_grid:
            t_all, t_per = time_step(inp, nc)
            rows.append((nc, nj, t_all, t_per))
            print(
                f"cycles={nc:6d} joints={nj:4d}  {t_all:.3f} s"
                f"  (periods alone {t_per:.3f} s, ratio {t_all / t_per:.2f})"
            )
    arr = np.array(rows)
    for nj in joints_grid:
        sel = arr[arr[:, 1] == nj]
        slope = np.polyfit(np.log(sel[:, 0]), np.log(sel[:, 2]), 1)[0]
        print(f"joints={nj}: time ~ cycles^{slope:.2f}")
    for nc in cycles_grid:
        sel = arr[arr[:, 0] == nc]
        slope = np.polyfit(np.log(sel[:, 1]), np.log(sel[:, 2]), 1)[0]
        print(f"cycles={nc}: time ~ joints^{slope:.2f}")
    sel = (arr[:, 0] == 10_000) & (arr[:, 1] == 500)
    target, periods = arr[sel, 2][0], arr[sel, 3][0]
    print(f"10,000 cycles x 500 joints: {target:.3f} s (target < 1 s); the exact periods")
    print(f"alone take {periods:.3f} s of it (ratio {target / periods:.2f})")


if __name__ == "__main__":
    main()
