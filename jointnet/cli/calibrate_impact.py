"""``jointnet calibrate-impact``: fit Eq. (28) to the project's two-cantilever simulations.

Runs the four sweeps of the paper's Fig. 11 (mass ratio, frequency difference,
clearance, restitution) with the event-driven two-cantilever model, fits ``kappa``,
``alpha``, ``beta``, ``e_knee`` and ``gamma_power`` by least squares on ``log C`` and
writes the calibration JSON (the :class:`jointnet.laws.ImpactCalibration` format) that a
model file names with ``[analysis] impact_calibration = "file.json"``.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any, cast

from jointnet.errors import InputError

HELP = "fit the impact law Eq. (28) to two-cantilever time simulations (Fig. 11)"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Add the subcommand's options."""
    parser.add_argument(
        "--progress", action="store_true", help="progress bar even when stderr is not a terminal"
    )
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="FILE",
        help="calibration JSON to write (atomically)",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="two points per sweep and short runs (seconds; for tests)",
    )
    parser.add_argument(
        "--plots", metavar="DIR", help="also write calibration_<sweep>.png for the four sweeps"
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=1,
        metavar="N",
        help="simulations run in parallel (default 1)",
    )


def run(args: argparse.Namespace) -> int:
    """Run the sweeps, fit, write the file (and plots); return the exit code."""
    from jointnet.calibration import calibrate, plot_sweeps
    from jointnet.cli import emit_json
    from jointnet.laws import save_impact_calibration

    if args.workers < 1:
        raise InputError("must be >= 1", item="--workers")
    from jointnet.cli._common import progress_bar

    t0 = time.perf_counter()
    with progress_bar(args) as bar:
        cb = (lambda d, n: bar("simulations", d, n)) if bar is not None else None
        result = calibrate(quick=args.quick, workers=args.workers, progress=cb)
    path = save_impact_calibration(result.calibration, args.output)
    plots = [str(p) for p in plot_sweeps(result, args.plots)] if args.plots else []
    elapsed = time.perf_counter() - t0
    summary = result.summary()
    summary.update({"output": str(path), "plots": plots, "elapsed_s": elapsed})
    if args.json:
        emit_json(summary)
        return 0
    cal = cast(dict[str, Any], summary["fitted"])
    paper = cast(dict[str, Any], summary["paper"])
    out = sys.stdout
    out.write(f"impact calibration from {len(result.points)} simulations ({elapsed:.1f} s)\n")
    out.write(f"{'':12s}{'fitted':>10s}{'paper':>10s}\n")
    for key in ("kappa", "alpha", "beta", "e_knee", "gamma_power"):
        out.write(f"{key:12s}{cal[key]:10.4g}{paper[key]:10.4g}\n")
    out.write(
        f"log C residuals: rms {summary['rms_log_residual']:.3g}, "
        f"max {summary['max_abs_log_residual']:.3g} "
        f"(paper constants: rms {summary['paper_rms_log_residual']:.3g})\n"
    )
    out.write(f"wrote {path}\n")
    for p in plots:
        out.write(f"wrote {p}\n")
    return 0
