"""``jointnet modes MODEL -n N -o DIR``: natural modes, with CSV, JSON, VTU and a plot.

Writes into DIR (all atomically):

- ``modes.csv``: mode, freq_hz, modal_mass, modal_stiffness, kind,
  normalisation (units are kg m^2 and N m/rad for a rotation reference; a
  mass-normalised mode has modal mass 1);
- ``modes.json``: the same and the zero-frequency modes named, the reference, the shift;
- ``modes.vtu``: every mode shape as point data ``mode_01``, ``mode_01_rotation``, ...;
- ``mode_shapes.png``: the first modes in 3D;
- with ``--joints``: the mode-switch study of :mod:`jointnet.cli.joints_study`
  (``joints.csv``, ``joint_states.csv``, ``joint_shapes.vtu``, two PNGs; ``--json``
  adds it under ``joint_study``).

The handler is split into option parsing, solving and writing so that options
(``--joints``, ``--exact``) can be added without touching the rest.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from jointnet._csv import csv_text as _csv_text
from jointnet.errors import InputError

HELP = "natural frequencies and mode shapes (CSV, JSON, VTU, PNG)"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", type=Path, help="model file (TOML)")
    parser.add_argument(
        "-n", "--modes", type=int, default=None, help="number of modes (default: [analysis] modes)"
    )
    parser.add_argument(
        "-o", "--out", type=Path, default=None, help="output folder (default: ./modes-<model>)"
    )
    parser.add_argument(
        "--plot-modes", type=int, default=6, help="modes drawn in mode_shapes.png (default 6)"
    )
    parser.add_argument("--no-plot", action="store_true", help="skip mode_shapes.png")
    parser.add_argument("--no-vtu", action="store_true", help="skip modes.vtu")
    from jointnet.cli._common import add_output_args

    add_output_args(parser)
    from jointnet.cli.joints_study import add_joint_args

    add_joint_args(parser)  # --joints, --exact, --mode: the mode-switch study


@dataclass(frozen=True)
class Options:
    model: Path
    n: int | None
    out: Path
    plot_modes: int
    plot: bool
    vtu: bool


def options(args: argparse.Namespace) -> Options:
    """Check the command-line options (bad values are InputError, exit code 2)."""
    if args.modes is not None and args.modes < 1:
        raise InputError(f"must be at least 1, got {args.modes}", item="-n")
    if args.plot_modes < 0:
        raise InputError(f"must be >= 0, got {args.plot_modes}", item="--plot-modes")
    model = Path(args.model)
    if not model.is_file():
        raise InputError("no such file", file=str(model))
    out = args.out if args.out is not None else Path(f"modes-{model.stem}")
    from jointnet.cli._common import prepare_out

    prepare_out(out, force=bool(getattr(args, "force", False)))
    return Options(model, args.modes, out, args.plot_modes, not args.no_plot, not args.no_vtu)


def solve(opts: Options) -> Any:
    """Load the model and solve its modes."""
    from jointnet.io import load
    from jointnet.modes import solve_modes

    return solve_modes(load(opts.model), opts.n)


def summary(modes: Any, opts: Options) -> dict[str, Any]:
    """The machine-readable result (also ``modes.json``)."""
    model = modes.system.model
    from jointnet.model import DOF_NAMES

    ref = modes.reference
    return {
        "model": str(opts.model),
        "n_dof": int(modes.shapes.shape[0]),
        "freq_hz": modes.freq_hz,
        "omega": modes.omega,
        "modal_mass": modes.modal_mass,
        "modal_stiffness": modes.modal_stiffness,
        "kind": list(modes.kind),
        "normalisation": list(modes.normalisation),
        "normalised_dof": [
            None
            if d is None
            else {
                "node": int(modes.system.model.node_ids[d[0]])
                if getattr(modes.system, "model", None) is not None
                else int(d[0]),
                "dof": ("ux", "uy", "uz", "rx", "ry", "rz")[d[1]],
            }
            for d in modes.norm_dof
        ],
        "reference": None
        if ref is None
        else {"node": int(model.node_ids[ref.node]), "direction": DOF_NAMES[ref.dof]},
        "mechanisms": [
            {
                "mode": m.mode + 1,
                "kind": m.kind,
                "body": m.body,
                "body_nodes": m.body_nodes,
                "joint": m.joint,
                "rel_dof": m.rel_dof,
                "description": m.description,
            }
            for m in modes.mechanisms
        ],
        "residual": modes.residual,
        "sigma": modes.sigma,
    }


def csv_text(modes: Any) -> str:
    """``modes.csv``: one row per mode (module notes)."""
    return _csv_text(
        ["mode", "freq_hz", "modal_mass", "modal_stiffness", "kind", "normalisation"],
        (
            [i + 1, modes.freq_hz[i], modes.modal_mass[i], modes.modal_stiffness[i],
             modes.kind[i], modes.normalisation[i]]
            for i in range(modes.n_modes)
        ),
    )  # fmt: skip


def write_outputs(modes: Any, opts: Options) -> dict[str, Path]:
    """Write every output file; return them by name."""
    from jointnet._atomic import write_json, write_text
    from jointnet.modes import shapes_full

    out = opts.out
    files = {
        "csv": write_text(out / "modes.csv", csv_text(modes)),
        "json": write_json(out / "modes.json", summary(modes, opts)),
    }
    if opts.vtu:
        from jointnet.report.vtu import write_modes_vtu

        files["vtu"] = write_modes_vtu(out / "modes.vtu", modes)
    if opts.plot and opts.plot_modes > 0:
        from jointnet.report.plots import plot_mode_shapes

        model = modes.system.model
        files["png"] = plot_mode_shapes(
            out / "mode_shapes.png",
            model.nodes,
            model.elements,
            shapes_full(modes),
            modes.freq_hz,
            max_modes=opts.plot_modes,
            titles=[k.replace("_", " ") for k in modes.kind],
        )
    return files


def _norm_note(modes: Any, i: int) -> str:
    """Which DOF a ``largest``-normalised mode is scaled to (the reference does not move)."""
    if modes.normalisation[i] != "largest":
        return ""
    node, dof = modes.norm_dof[i]
    model = getattr(modes.system, "model", None)
    nid = int(model.node_ids[node]) if model is not None else node
    name = ("ux", "uy", "uz", "rx", "ry", "rz")[dof]
    return f": the reference DOF does not move; scaled to node {nid} {name}"


def run(args: argparse.Namespace) -> int:
    from jointnet.cli.joints_study import check_joint_args

    opts = options(args)
    check_joint_args(args)
    modes = solve(opts)
    files = write_outputs(modes, opts)
    study = None
    if getattr(args, "joints", False):
        from jointnet.cli.joints_study import run_joint_study

        study = run_joint_study(args, modes.system.model, opts.out)
        files.update({k: Path(v) for k, v in study["files"].items()})
    from jointnet.cli._common import write_manifest

    files["manifest"] = write_manifest(opts.out, files.values(), "modes", model=str(opts.model))
    if args.json:
        from jointnet.cli import emit_json

        result = summary(modes, opts)
        result["files"] = {k: str(v) for k, v in files.items()}
        if study is not None:
            result["joint_study"] = study
        emit_json(result)
        return 0
    print(f"{opts.model}: {modes.shapes.shape[0]} DOFs, {modes.n_modes} modes")
    print(f"{'mode':>4} {'freq_hz':>12} {'modal_mass':>12} {'modal_stiff':>12}  kind")
    for i in range(modes.n_modes):
        print(
            f"{i + 1:>4} {modes.freq_hz[i]:>12.6g} {modes.modal_mass[i]:>12.6g} "
            f"{modes.modal_stiffness[i]:>12.6g}  {modes.kind[i]} ({modes.normalisation[i]}"
            + _norm_note(modes, i)
            + ")"
        )
    for m in modes.mechanisms:
        print(f"mode {m.mode + 1}: {m.description}")
    if study is not None:
        from jointnet.cli.joints_study import text_summary

        print("\n".join(text_summary(study)))
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0
