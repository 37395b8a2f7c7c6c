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
    shown = set()
    for m in s.get("mechanisms", []):
        if m["kind"] == "mechanism":
            if (m["joint"], m["rel_dof"]) not in shown:
                shown.add((m["joint"], m["rel_dof"]))
                lines.append(f"mechanism joint {m['joint']} moves freely in {m['rel_dof']}")
        else:
            lines.append(f"rigid     {m['description']}")
    lines += [f"warning: {w}" for w in s["warnings"]]
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from jointnet.cli import emit_json
    from jointnet.graph import summary
    from jointnet.io import load
    from jointnet.modes import mechanisms

    model = load(args.model)
    s = summary(model)
    mech = mechanisms(model)
    s["mechanisms"] = [
        {"kind": m.kind, "joint": m.joint, "rel_dof": m.rel_dof, "description": m.description}
        for m in mech
    ]
    n_mech = len({(m.joint, m.rel_dof) for m in mech if m.kind == "mechanism"})
    if n_mech:
        s["warnings"] = [
            *s["warnings"],
            f"{n_mech} mechanism(s): a joint DOF that nothing holds (listed above); "
            "`jointnet run` refuses a mechanism under gravity",
        ]
    if args.json:
        emit_json(s)
    else:
        sys.stdout.write(_format(s))
    return 1 if (args.strict and s["warnings"]) else 0
