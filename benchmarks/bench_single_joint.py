"""Speed of the single-joint prediction against the time-domain reference of the same decay.

The case is the paper's configuration 2 (:mod:`jointnet.paper`) with a small
clearance (eps = 0.01 mm) and light structural damping (delta_SL = 0.002), so that the
impact decay lasts 1,000 cycles. Both are timed in one run, each repeated, on the same
machine:

- prediction: :func:`jointnet.decay.predict_single_joint`, 1,000 cycles;
- reference: the event-driven two-cantilever simulation
  (:func:`jointnet.sim.two_cantilever.simulate_impact_events`) over the same span.

Prints min and median of each and the ratio of the medians (must be >= 1000), and writes
JSON to ``--out`` (default ``benchmarks/results/bench_single_joint.json``).

Usage::

    python benchmarks/bench_single_joint.py [--repeats 3] [--out FILE]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from jointnet._atomic import write_json
from jointnet.paper import Config2, config2_case, predict_case
from jointnet.sim.two_cantilever import simulate_impact_events

N_CYCLES = 1000


def _time(fn, repeats: int) -> list[float]:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3, help="repeats of the reference")
    parser.add_argument(
        "--out", type=Path, default=Path(__file__).parent / "results" / "bench_single_joint.json"
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")

    case = replace(
        config2_case(Config2(eps=0.01e-3, delta_sl=0.002)), n_cycles=N_CYCLES, a_floor=None
    )
    decay = predict_case(case)
    t_span = float(decay.t_s[-1])
    # the prediction is ~1 ms: repeat it more so its min and median are not timer noise
    pred = _time(lambda: predict_case(case), max(20, 10 * args.repeats))
    ref = _time(
        lambda: simulate_impact_events(case.reference_system, case.peak0, t_span), args.repeats
    )
    ratio_median = statistics.median(ref) / statistics.median(pred)
    ratio_min = min(ref) / min(pred)
    result = {
        "case": "config2, eps = 0.01 mm, delta_sl = 0.002",
        "n_cycles": decay.n_cycles,
        "stop_reason": decay.stop_reason,
        "span_s": t_span,
        "prediction_s": {"min": min(pred), "median": statistics.median(pred), "n": len(pred)},
        "reference_s": {"min": min(ref), "median": statistics.median(ref), "n": len(ref)},
        "ratio_median": ratio_median,
        "ratio_min": ratio_min,
        "meets_1000x": ratio_median >= 1000.0,
        "machine": {
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
        },
    }
    write_json(args.out, result)
    print(
        f"{decay.n_cycles} cycles over {t_span:.4g} s of motion\n"
        f"  prediction: min {min(pred) * 1e3:.3f} ms, median {statistics.median(pred) * 1e3:.3f} ms"
        f" ({len(pred)} runs)\n"
        f"  reference:  min {min(ref):.3f} s, median {statistics.median(ref):.3f} s"
        f" ({len(ref)} runs)\n"
        f"  ratio (median): {ratio_median:,.0f}x, (min): {ratio_min:,.0f}x"
        f" -> {'meets' if ratio_median >= 1000 else 'BELOW'} 1000x\n"
        f"wrote {args.out}"
    )
    return 0 if ratio_median >= 1000.0 else 1


if __name__ == "__main__":
    sys.exit(main())
