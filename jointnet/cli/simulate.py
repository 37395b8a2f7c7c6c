"""``jointnet simulate MODEL -o DIR``: the time-domain reference decay of one mode.

Runs :func:`jointnet.sim.penalty.simulate` (Craig-Bampton model on the joint DOFs,
gap / contact / restitution / friction forces, adaptive integration; it knows nothing
of the paper's laws) and writes into DIR, every file atomically:

- ``history.csv`` (``t_s, w_m``: the sampled reference displacement) or, with
  ``--format npz``, ``history.npz`` with every array of the result;
- ``cycles.csv``: ``cycle, t_s, peak_m, amplitude_m, freq_hz, delta_exact,
  delta_paper, joints_in_contact`` (row 0 is the release);
- ``contacts.csv``: ``joint, start_s, end_s`` for every contact of every joint;
- ``simulate.json``: the summary (settings, stop reason, run time, each joint's last
  contact) -- also what ``--json`` prints;
- ``simulate.png``: envelope, frequency, decrement and contact timeline (unless
  ``--no-plot``).
"""

from __future__ import annotations

import argparse
import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._csv import csv_text
from jointnet.errors import InputError

HELP = "time-domain reference simulation of a mode's free decay (CSV/NPZ, JSON, PNG)"


def add_common(parser: argparse.ArgumentParser) -> None:
    """Options shared with ``jointnet compare``."""
    parser.add_argument("model", type=Path, help="model file (TOML)")
    parser.add_argument("-o", "--out", type=Path, default=None, help="output folder")
    parser.add_argument(
        "--mode",
        type=int,
        default=None,
        help="1-based contact mode (default: first of [analysis] decay_modes)",
    )
    parser.add_argument(
        "--amplitude",
        type=float,
        default=None,
        help="initial peak, in the model's length_unit (mm or m; rad for a rotation "
        "reference); default [analysis] amplitude",
    )
    parser.add_argument(
        "--cycles", type=int, default=None, help="cycles to simulate (default [analysis] cycles)"
    )
    parser.add_argument("--t-end", type=float, default=None, help="simulated time limit, s")
    parser.add_argument(
        "--n-modes", type=int, default=None, help="fixed-interface modes kept in the reduced model"
    )
    parser.add_argument(
        "--wall-time",
        type=float,
        default=None,
        help="stop the integration after this many seconds (result flagged)",
    )
    parser.add_argument(
        "--progress",
        action="store_true",
        help="progress bar even when stderr is not a terminal (on a terminal by default)",
    )
    parser.add_argument("--no-plot", action="store_true", help="skip the PNG")
    parser.add_argument(
        "--method",
        choices=("penalty", "exact"),
        default="penalty",
        help="penalty contact integrated in time (default), or exact: rigid gaps, each "
        "contact state solved by its own modes, Newton restitution (docs/simulate.md)",
    )


def add_args(parser: argparse.ArgumentParser) -> None:
    add_common(parser)
    from jointnet.cli._common import add_output_args

    add_output_args(parser)
    parser.add_argument(
        "--format", choices=("csv", "npz"), default="csv", help="history file format (default csv)"
    )


def check_common(args: argparse.Namespace, prefix: str) -> Path:
    """Check the shared options; return the output folder."""
    model = Path(args.model)
    if not model.is_file():
        raise InputError("no such file", file=str(model))
    for name in ("cycles", "n_modes", "mode"):
        val = getattr(args, name)
        if val is not None and val < 1:
            raise InputError(
                f"must be >= 1, got {val}"
                + (" (the reduced model needs a fixed-interface mode)" * (name == "n_modes")),
                item="--" + name.replace("_", "-"),
            )
    for name in ("t_end", "wall_time"):
        val = getattr(args, name)
        if val is not None and not val > 0:
            raise InputError(f"must be > 0, got {val}", item="--" + name.replace("_", "-"))
    for name in ("amplitude",):
        val = getattr(args, name, None)
        if val is not None and not (np.isfinite(val) and val > 0):
            raise InputError(f"must be a finite number > 0, got {val}", item="--amplitude")
    out = args.out if args.out is not None else Path(f"{prefix}-{model.stem}")
    from jointnet.cli._common import prepare_out

    prepare_out(out, force=bool(getattr(args, "force", False)))
    return out


def run_simulation(model: Any, args: argparse.Namespace) -> Any:
    """Call :func:`jointnet.sim.penalty.simulate` with the command-line options."""
    from jointnet.cli._common import cli_length, progress_enabled
    from jointnet.modes import reference_moves
    from jointnet.sim.penalty import simulate

    mode = args.mode if args.mode is not None else int(model.analysis.decay_modes[0])
    reference_moves(model, mode)  # refuses a mode whose reference DOF is round-off
    amp = cli_length(args.amplitude, model, "--amplitude")
    if amp is not None:
        from jointnet.plausibility import check_amplitude

        check_amplitude(model, amp, item="--amplitude", unit=model.length_unit)
    if getattr(args, "method", "penalty") == "exact":
        from jointnet.sim.exact import simulate_exact

        return simulate_exact(
            model, mode=mode, amplitude=amp, t_end=args.t_end, cycles=args.cycles,
            n_modes=args.n_modes, wall_time=args.wall_time, progress=progress_enabled(args),
        )  # fmt: skip
    return simulate(
        model,
        mode=mode,
        amplitude=amp,
        t_end=args.t_end,
        cycles=args.cycles,
        n_modes=args.n_modes,
        wall_time=args.wall_time,
        progress=progress_enabled(args),
    )


def summary(history: Any, model_path: Path) -> dict[str, Any]:
    """The machine-readable result (also ``simulate.json``)."""
    h = history
    return {
        "model": str(model_path),
        "mode": h.mode,
        "n_cycles": h.n_cycles,
        "stop_reason": h.stop_reason,
        "stopped_early": h.stopped_early,
        "run_time_s": h.run_time_s,
        "n_steps": h.n_steps,
        "f_contact_hz": h.f_contact_hz,
        "w_centre_m": h.w_centre,
        "peak0_m": float(h.peak_w[0]),
        "peak_end_m": float(h.peak_w[-1]),
        "joints": [
            {
                "name": name,
                "contacts": int(h.contact_intervals[p].shape[0]),
                "last_contact_s": None
                if np.isnan(h.last_contact_t[p])
                else float(h.last_contact_t[p]),
                "in_contact_at_end": bool(h.in_contact_at_end[p]),
            }
            for p, name in enumerate(h.joint_names)
        ],
        "settings": dict(h.settings),
    }


def cycles_csv(h: Any) -> str:
    """``cycles.csv``: one row per peak (the first has no cycle before it)."""
    header = ["cycle", "t_s", "peak_m", "amplitude_m", "freq_hz", "delta_exact", "delta_paper",
              "joints_in_contact"]  # fmt: skip
    rows = []
    for k in range(h.peak_t.size):
        before: list[Any] = [math.nan, math.nan, math.nan, ""]
        if k:
            before = [h.freq_hz[k - 1], h.delta_exact[k - 1], h.delta_paper[k - 1],
                      int(h.contact_cycle[k - 1].sum())]  # fmt: skip
        rows.append([k, h.peak_t[k], h.peak_w[k], h.amplitude[k], *before])
    return csv_text(header, rows)


def contacts_csv(h: Any) -> str:
    """``contacts.csv``: one row per contact interval of a joint."""
    return csv_text(
        ["joint", "start_s", "end_s"],
        ([name, s, e] for name, iv in zip(h.joint_names, h.contact_intervals, strict=True)
         for s, e in iv),
    )  # fmt: skip


def history_csv(h: Any) -> str:
    buf = io.StringIO()
    buf.write("t_s,w_m\n")
    np.savetxt(buf, np.column_stack([h.t, h.w]), fmt="%.10g", delimiter=",")
    return buf.getvalue()


def write_history(out: Path, h: Any, fmt: str) -> Path:
    """``history.csv`` or ``history.npz`` (atomically)."""
    from jointnet._atomic import atomic_open, write_text

    if fmt == "csv":
        return write_text(out / "history.csv", history_csv(h))
    path = out / "history.npz"
    arrays = {
        "t_s": h.t,
        "w_m": h.w,
        "peak_t_s": h.peak_t,
        "peak_m": h.peak_w,
        "freq_t_s": h.freq_t,
        "freq_hz": h.freq_hz,
        "delta_exact": h.delta_exact,
        "delta_paper": h.delta_paper,
        "last_contact_s": h.last_contact_t,
        "contact_cycle": h.contact_cycle,
        "joint_names": np.array(h.joint_names, dtype=str),
    }
    for p, iv in enumerate(h.contact_intervals):
        arrays[f"contacts_{p}"] = iv
    with atomic_open(path, "wb") as fh:
        np.savez(fh, **arrays)
    return path


def write_outputs(
    out: Path, h: Any, info: dict[str, Any], fmt: str, plot: bool, title: str
) -> dict[str, Path]:
    from jointnet._atomic import write_json, write_text

    files = {
        "history": write_history(out, h, fmt),
        "cycles": write_text(out / "cycles.csv", cycles_csv(h)),
        "contacts": write_text(out / "contacts.csv", contacts_csv(h)),
        "json": write_json(out / "simulate.json", info),
    }
    if plot:
        from jointnet.report.compare_plots import plot_history

        files["plot"] = plot_history(out / "simulate.png", h, title=title)
    return files


def run(args: argparse.Namespace) -> int:
    out = check_common(args, "simulate")
    from jointnet.cli import emit_json
    from jointnet.cli._common import write_manifest
    from jointnet.io import load

    model = load(args.model)
    h = run_simulation(model, args)
    info = summary(h, Path(args.model))
    files = write_outputs(
        out, h, info, args.format, not args.no_plot, model.title or Path(args.model).stem
    )
    man = write_manifest(out, files.values(), "simulate", model=str(args.model))
    info["files"] = {**{k: str(v) for k, v in files.items()}, "manifest": str(man)}
    if args.json:
        emit_json(info)
    else:
        early = {
            "wall_time": " (stopped by the wall-time limit)",
            "interrupted": " (interrupted: the history so far is written)",
        }.get(h.stop_reason, " (stopped by the wall-time limit)" if h.stopped_early else "")
        print(
            f"simulated {h.n_cycles} cycles of mode {h.mode} in {h.run_time_s:.2f} s"
            f"{early}; peak {h.peak_w[0]:.4g} -> {h.peak_w[-1]:.4g}; "
            f"stop: {h.stop_reason}; wrote {out}"
        )
    return 130 if h.stop_reason == "interrupted" else 0
