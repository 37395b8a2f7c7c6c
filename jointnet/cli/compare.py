"""``jointnet compare MODEL -o DIR``: the prediction against the time-domain reference.

Runs :func:`jointnet.decay.from_model.predict_decay` and
:func:`jointnet.sim.penalty.simulate` on the same model, mode and initial peak, times
both in the same process, and writes into DIR (atomically):

- ``compare.json``: the error metrics (:func:`jointnet.validation.compare_metrics`), the targets and
  whether they are met, the run times and their ratio;
- ``compare.png``: envelope, frequency against time, log decrement against amplitude
  and the contact timelines, both overlaid (unless ``--no-plot``);
- the simulation's own files (``cycles.csv``, ``contacts.csv``, ``history.csv``).

The metrics, their targets and how the run times are measured are those of
:mod:`jointnet.validation.structure` (the library module that the scripts and tests
call too); this module reads the options, runs both and writes the files.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from jointnet.cli.simulate import add_common, check_common, run_simulation, write_outputs
from jointnet.validation.structure import compare_structure

HELP = "compare the cycle-by-cycle prediction with the time-domain reference (JSON, PNG)"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_common(parser)
    from jointnet.cli._common import add_output_args

    add_output_args(parser)


def run_compare(model: Any, args: argparse.Namespace) -> tuple[Any, Any, dict[str, Any]]:
    """Predict and simulate ``model``; return (decay, history, compare.json data)."""
    from jointnet.cli._common import cli_length

    mode = args.mode if args.mode is not None else int(model.analysis.decay_modes[0])
    amp = cli_length(args.amplitude, model, "--amplitude")
    decay, history, info = compare_structure(
        model, mode, lambda: run_simulation(model, args), amplitude=amp, cycles=args.cycles
    )
    return decay, history, {"model": str(args.model), **info}


def run(args: argparse.Namespace) -> int:
    out = check_common(args, "compare")
    from jointnet._atomic import write_json
    from jointnet.cli import emit_json
    from jointnet.io import load

    model = load(args.model)
    decay, history, info = run_compare(model, args)
    title = model.title or Path(args.model).stem
    sim_info = {"simulation": info["simulation"], "settings": dict(history.settings)}
    files = write_outputs(out, history, sim_info, "csv", False, title)
    files.pop("json")
    (out / "simulate.json").unlink(missing_ok=True)
    files["compare"] = write_json(out / "compare.json", info)
    if not args.no_plot:
        from jointnet.report.compare_plots import plot_compare

        files["plot"] = plot_compare(out / "compare.png", history, decay, title=title)
    from jointnet.cli._common import write_manifest

    files["manifest"] = write_manifest(out, files.values(), "compare", model=str(args.model))
    info["files"] = {k: str(v) for k, v in files.items()}
    if args.json:
        emit_json(info)
    else:
        m = info["metrics"]
        print(
            f"t50 error {_fmt(m['t50']['rel_err'])}, t10 error {_fmt(m['t10']['rel_err'])}, "
            f"frequency max error {_fmt(m['freq']['max_rel_err'])} (at equal peak "
            f"{_fmt(m['freq'].get('worst_rel_err_by_amplitude'))}), last contact max error "
            f"{_fmt(m['last_contact']['max_abs_err_rel_decay_time'])} of the decay time; "
            f"simulation / prediction time {info['timing']['ratio_sim_over_pred']:.3g}; "
            f"wrote {out}"
        )
    return 0


def _fmt(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:+.1f} %"
