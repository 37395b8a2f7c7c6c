"""``jointnet run MODEL -o DIR``: the whole-structure decay and mode-switch history.

For each mode in ``analysis.decay_modes`` (or ``--mode``): the contact and noncontact
modes of the joints (:func:`jointnet.reduction.joint_modes`), the mode's force law and
losses (:func:`jointnet.decay.from_model.decay_input`) and the cycle stepping
(:func:`jointnet.decay.cycle_stepper.step_decay`). Prints a summary table and writes into
DIR (all atomically):

- ``decay.csv``: one row per cycle and mode (time, peak, frequency, loss factors,
  decrements, joints in contact);
- ``joints.csv``: one row per joint and mode (clearance, eps_ref, share of the loss,
  when it stops making contact);
- ``summary.json``: the summary printed on the terminal;
- per mode ``envelope_modeN.png``, ``log_decrement_modeN.png``,
  ``frequency_modeN.png``, ``contact_timeline_modeN.png``, ``loss_share_modeN.png``.

``--example NAME`` instead of MODEL writes the bundled example into ``DIR/model`` and
runs it. ``--json`` prints the summary and the per-cycle arrays on stdout.
``docs/decay.md`` says how to read every output.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._deprecated import RenamedFlag
from jointnet.errors import InputError

HELP = "predict the free decay, frequency history and joint mode switches of a structure"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", nargs="?", type=Path, help="model file (TOML)")
    parser.add_argument(
        "-o", "--out", type=Path, default=None, help="output folder (default: ./run-<model>)"
    )
    parser.add_argument(
        "--example",
        default=None,
        metavar="NAME",
        help="run a bundled example (written to OUT/model) instead of MODEL",
    )
    parser.add_argument(
        "--mode",
        type=int,
        action="append",
        default=None,
        help="1-based mode to predict (repeatable; default analysis.decay_modes)",
    )
    parser.add_argument(
        "--amplitude",
        type=float,
        default=None,
        help="initial peak of the reference DOF, in the model's length_unit (mm or m; rad for "
        "a rotation reference); default analysis.amplitude, else 3 x the largest eps_ref",
    )
    parser.add_argument(
        "--cycles",
        type=int,
        default=None,
        help="maximum number of cycles (default analysis.cycles)",
    )
    parser.add_argument(
        "--top", type=int, default=10, help="joints listed as dominating the loss (default 10)"
    )
    parser.add_argument(
        "--exact",
        action="store_true",
        help="full eigen re-solves instead of the Ritz reduction (slow)",
    )
    parser.add_argument("--no-plot", action="store_true", help="skip the PNG plots")
    parser.add_argument(  # the old spelling, for one release
        "--no-plots", dest="no_plot", action=RenamedFlag, new="--no-plot", help=argparse.SUPPRESS
    )
    parser.add_argument(
        "--progress", action="store_true", help="progress bars even when stderr is not a terminal"
    )
    from jointnet.cli._common import add_output_args

    add_output_args(parser)


@dataclass(frozen=True)
class Options:
    model: Path | None
    example: str | None
    out: Path
    modes: tuple[int, ...] | None
    amplitude: float | None
    cycles: int | None
    top: int
    exact: bool
    plots: bool


def options(args: argparse.Namespace) -> Options:
    """Check the command-line options (bad values are InputError, exit code 2)."""
    if (args.model is None) == (args.example is None):
        raise InputError("give a MODEL file or --example NAME (one of them)", item="MODEL")
    if args.model is not None and not Path(args.model).is_file():
        raise InputError("no such file", file=str(args.model))
    if args.amplitude is not None and not (np.isfinite(args.amplitude) and args.amplitude > 0):
        raise InputError(f"must be a finite number > 0, got {args.amplitude}", item="--amplitude")
    if args.cycles is not None and args.cycles < 1:
        raise InputError(f"must be at least 1, got {args.cycles}", item="--cycles")
    if args.mode is not None and any(m < 1 for m in args.mode):
        raise InputError("modes are numbered from 1", item="--mode")
    if args.top < 0:
        raise InputError(f"must be >= 0, got {args.top}", item="--top")
    stem = args.example if args.example is not None else Path(args.model).stem
    out = args.out if args.out is not None else Path(f"run-{stem}")
    from jointnet.cli._common import prepare_out

    prepare_out(out, force=bool(getattr(args, "force", False)))
    return Options(
        model=None if args.model is None else Path(args.model),
        example=args.example,
        out=out,
        modes=None if args.mode is None else tuple(dict.fromkeys(args.mode)),
        amplitude=args.amplitude,
        cycles=args.cycles,
        top=args.top,
        exact=args.exact,
        plots=not args.no_plot,
    )


def model_path(opts: Options) -> Path:
    """The model file: MODEL, or the example written into ``OUT/model``."""
    if opts.example is None:
        assert opts.model is not None
        return opts.model
    from jointnet.catalogue import write_structure_files

    return write_structure_files(opts.example, opts.out / "model", force=True)["model"]


def solve(model: Any, opts: Options, progress: Any = None) -> list[Any]:
    """Every requested mode's :class:`jointnet.decay.prediction.ModePrediction`:
    :func:`jointnet.decay.prediction.predict_mode`, the library's one path."""
    from jointnet.cli._common import cli_length
    from jointnet.decay.prediction import predict_mode

    an = model.analysis
    modes = opts.modes if opts.modes is not None else tuple(an.decay_modes)
    amp = cli_length(opts.amplitude, model, "--amplitude")
    refuse_mechanism_under_gravity(model)
    return [
        predict_mode(model, mode, amp, opts.cycles, exact=opts.exact, progress=progress)
        for mode in modes
    ]


def refuse_mechanism_under_gravity(model: Any) -> None:
    """A mechanism cannot carry its weight: refuse it when the model has gravity."""
    g = model.analysis.gravity
    if g is None or not np.any(np.asarray(g) != 0):
        return
    from jointnet.modes import mechanisms

    mech = [m for m in mechanisms(model) if m.kind == "mechanism"]
    if mech:
        m = mech[0]
        more = f" (and {len(mech) - 1} more)" if len(mech) > 1 else ""
        raise InputError(
            f"the structure is a mechanism: joint {m.joint} moves freely in {m.rel_dof}{more}, "
            "so it cannot carry its weight under analysis.gravity; fix the joint DOF or "
            "add a support",
            file=str(model.source) if model.source else None,
            item="analysis.gravity",
        )


def summary(model: Any, path: Path, results: list[Any], opts: Options) -> dict[str, Any]:
    """The machine-readable summary (also ``summary.json``)."""
    from jointnet.report.decay_writers import mode_summary

    ref = model.analysis.reference
    return {
        "model": str(path),
        "title": model.title,
        "example": opts.example,
        "reference": None
        if ref is None
        else {
            "node": int(model.node_ids[ref.node]),
            "dof": ("ux", "uy", "uz", "rx", "ry", "rz")[ref.dof],
        },
        "modes": [mode_summary(r, top=opts.top) for r in results],
    }


def write(opts: Options, results: list[Any], summ: dict[str, Any]) -> list[Path]:
    """Write the tables, the summary and the plots into ``opts.out``."""
    from jointnet.report import decay_writers as w

    out = opts.out
    files = [
        w.write_decay_csv(out / "decay.csv", results),
        w.write_joints_csv(out / "joints.csv", results),
        w.write_summary_json(out / "summary.json", summ),
    ]
    if opts.plots:
        from jointnet.report import structure_plots as sp

        for r in results:
            m = r.decay.mode
            files.append(sp.plot_envelope(out / f"envelope_mode{m}.png", r))
            files.append(sp.plot_log_decrement(out / f"log_decrement_mode{m}.png", r))
            files.append(sp.plot_frequency(out / f"frequency_mode{m}.png", r))
            files.append(sp.plot_contact_timeline(out / f"contact_timeline_mode{m}.png", r))
            files.append(sp.plot_loss_share(out / f"loss_share_mode{m}.png", r))
    return files


def _length(x: float | None, unit: str) -> str:
    if x is None:
        return "-"
    return f"{x * 1e3:.4g} mm" if unit == "m" else f"{x:.4g} rad"


def _time(x: float | None) -> str:
    return "not reached" if x is None else f"{x:.4g} s"


def text(summ: dict[str, Any], files: list[Path]) -> str:
    """The terminal summary."""
    ref = summ["reference"]
    unit = "rad" if ref and ref["dof"].startswith("r") else "m"
    lines = [f"jointnet run: {summ['model']}" + (f"  ({summ['title']})" if summ["title"] else "")]
    if ref:
        lines.append(f"reference DOF: node {ref['node']} {ref['dof']}")
    for m in summ["modes"]:
        ff = m["f_floating_hz"]
        lines += [
            "",
            f"mode {m['mode']}: all joints in contact {m['f_contact_hz']:.4g} Hz, all floating "
            + (f"{ff:.4g} Hz" if ff > 0 else "0 Hz (a mechanism)")
            + f"; {m['n_joints']} joints with losses",
            f"  start peak {_length(m['peak0_m'], unit)}"
            + (f"  [{m['amplitude_note']}]" if m["amplitude_note"] else "")
            + f", {m['joints_in_contact_at_start']} joints in contact",
            f"  {m['n_cycles']} cycles ({_reason(m['stop_reason'])}), "
            f"end peak {_length(m['peak_end_m'], unit)} at {m['t_end_s']:.4g} s",
            f"  frequency: first cycle {m['freq_first_hz']:.4g} Hz, "
            f"last {m['freq_last_hz']:.4g} Hz",
            f"  time to 50 % of the start peak: {_time(m['t50_s'])}, "
            f"to 10 %: {_time(m['t10_s'])}",
            f"  {m['joints_switched']} joints stopped making contact"
            + (
                "; with every joint floating the structure is a mechanism (0 Hz): the "
                "frequency falls towards 0 as the joints open"
                if not ff > 0
                else ""
            ),
            "  loss by mechanism: "
            + ", ".join(f"{k} {100 * v:.1f} %" for k, v in m["loss_share_by_mechanism"].items()),
        ]
        if m["dominant_joints"]:
            lines.append("  joints that dominate the loss:")
            width = max(len(j["joint"]) for j in m["dominant_joints"])
            lines.append(
                f"    {'joint':<{width}}  {'kind':<15}  {'share':>7}  {'eps_ref':>11}"
                "  stops contact"
            )
            for j in m["dominant_joints"]:
                lines.append(
                    f"    {j['joint']:<{width}}  {j['kind']:<15}  {100 * j['loss_share']:6.2f} %"
                    f"  {_length(j['eps_ref_m'], unit):>11}  "
                    + (
                        "still in contact"
                        if j["switch_t_s"] is None
                        else f"{j['switch_t_s']:.4g} s"
                    )
                )
    if files:
        lines += [
            "",
            f"wrote {len(files)} files into {_common_dir(files)}: "
            + ", ".join(str(p.relative_to(_common_dir(files))) for p in files),
        ]
    return "\n".join(lines) + "\n"


def _common_dir(files: list[Path]) -> Path:
    import os

    return Path(os.path.commonpath([str(p.parent) for p in files]))


def _reason(r: str) -> str:
    return {
        "ended": "ended: the motion in contact dissipated",
        "cycles": "cycle limit",
        "t_end": "time limit",
        "peak_floor": "amplitude floor",
        "no_loss": "no joint in contact and no damping left",
        "max_cycles": "cycle limit",
    }.get(r, r)


def run(args: argparse.Namespace) -> int:
    from jointnet.cli import emit_json
    from jointnet.cli._common import progress_bar, write_manifest
    from jointnet.io import load
    from jointnet.report.decay_writers import per_cycle_json

    opts = options(args)
    path = model_path(opts)
    model = load(path)
    with progress_bar(args) as progress:
        results = solve(model, opts, progress)
    summ = summary(model, path, results, opts)
    files = write(opts, results, summ)
    if opts.example is not None:
        files = [*sorted(p for p in (opts.out / "model").iterdir() if p.is_file()), *files]
    files.append(write_manifest(opts.out, files, "run", model=str(path)))
    if args.json:
        emit_json(
            {
                **summ,
                "files": [str(p) for p in files],
                "cycles": [per_cycle_json(r) for r in results],
            }
        )
    else:
        sys.stdout.write(text(summ, files))
    return 0
