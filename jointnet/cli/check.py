"""``jointnet check MODEL``: validate a model and print its summary."""

from __future__ import annotations

import argparse
import sys

HELP = "validate a model file and its mesh and print a summary (nodes, joints, bodies, mass)"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", help="the TOML model file")
    parser.add_argument(
        "--strict", action="store_true", help="exit with code 1 if there are warnings"
    )


def _format(s: dict) -> str:
    joints = ", ".join(f"{n} {k}" for k, n in s["joints_by_kind"].items()) or "none"
    lo, hi = s["bounding_box_m"]["min"], s["bounding_box_m"]["max"]
    lines = [
        f"model     {s['source']}" + (f"  ({s['title']})" if s["title"] else ""),
        f"nodes     {s['nodes']}  ({s['dofs']} DOFs)",
        f"elements  {s['elements']}  ("
        + ", ".join(f"{k}: {v}" for k, v in s["sections"].items())
        + f"), total length {s['total_length_m']:.6g} m",
        f"joints    {s['joints']}  ({joints})",
        f"bodies    {s['bodies']}  in {s['parts']} connected part(s)",
        f"supports  {s['support_statement']}",
        f"mass      {s['total_mass_kg']:.6g} kg  (beams {s['beam_mass_kg']:.6g} kg, "
        f"point masses {s['point_mass_kg']:.6g} kg)",
        "bbox      [" + ", ".join(f"{v:.6g}" for v in lo) + "] .. ["
        + ", ".join(f"{v:.6g}" for v in hi) + "] m",
    ]  # fmt: skip
    lines += [f"warning: {w}" for w in s["warnings"]]
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from jointnet.cli import emit_json
    from jointnet.graph import summary
    from jointnet.io import load

    s = summary(load(args.model))
    if args.json:
        emit_json(s)
    else:
        sys.stdout.write(_format(s))
    return 1 if (args.strict and s["warnings"]) else 0
