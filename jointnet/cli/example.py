"""``jointnet example NAME DIR``: write a bundled structure (mesh + model file) into DIR.

The structures are the catalogue :mod:`jointnet.catalogue` (the names ``run --example``
and ``decay-single --example`` take too). ``--list`` lists them, one line each. Options
change the structure where it takes them (``--bays`` for the masts, ``--rings`` /
``--modules`` for the antennas, ``--eps``, ``--theta0``, ``--n`` for the paper's
configurations); an option a structure does not take is an error. Existing files are
kept unless ``--force``. ``--json`` prints the written paths.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from jointnet.errors import InputError

HELP = "write a bundled structure (mesh + model file) into a folder"

#: --modules -> rings of modules around the centre (1 + 3 r (r + 1) modules).
_MODULES_TO_RINGS = {1: 0, 7: 1, 19: 2, 37: 3}


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", nargs="?", help="structure name (see --list)")
    parser.add_argument("dir", nargs="?", type=Path, help="output folder (created if missing)")
    parser.add_argument("--list", action="store_true", help="list the structures and exit")
    parser.add_argument("--force", action="store_true", help="overwrite existing files")
    g = parser.add_argument_group("structure options (where the structure takes them)")
    g.add_argument("--bays", type=int, default=None, help="mast: number of bays")
    g.add_argument("--sides", type=int, default=None, help="mast: 3 or 4 corners")
    g.add_argument("--bay-length", type=float, default=None, help="mast: bay length, m")
    g.add_argument("--width", type=float, default=None, help="mast: width, m")
    g.add_argument("--tip-mass", type=float, default=None, help="mast: tip mass, kg")
    g.add_argument(
        "--instrument-mass", type=float, default=None, help="mast: mass at tip corner 0, kg"
    )
    g.add_argument("--rings", type=int, default=None, help="antenna: rings around the centre")
    g.add_argument(
        "--modules", type=int, default=None, help="antenna: 1, 7, 19 or 37 modules (sets --rings)"
    )
    g.add_argument("--scale", type=float, default=None, help="antenna: geometric scale factor")
    g.add_argument(
        "--elements-per-member", type=int, default=None, help="mast, antenna: elements per member"
    )
    g.add_argument("--elements", type=int, default=None, help="paper: beam elements")
    g.add_argument("--eps", type=float, default=None, help="paper-config2: half clearance, m")
    g.add_argument("--theta0", type=float, default=None, help="paper-config1: theta0, rad")
    g.add_argument("--n", type=float, default=None, help="paper-config1: constricting stress, Pa")


def _options(args: argparse.Namespace) -> dict[str, Any]:
    opts = {
        k: getattr(args, k)
        for k in (
            "bays",
            "bay_length",
            "width",
            "sides",
            "tip_mass",
            "instrument_mass",
            "rings",
            "scale",
            "elements_per_member",
            "elements",
            "eps",
            "theta0",
            "n",
        )
    }
    if args.modules is not None:
        if args.modules not in _MODULES_TO_RINGS:
            raise InputError(
                f"must be one of {sorted(_MODULES_TO_RINGS)} (a centre module and full rings)",
                item="--modules",
            )
        rings = _MODULES_TO_RINGS[args.modules]
        if opts["rings"] is not None and opts["rings"] != rings:
            raise InputError(f"contradicts --rings {opts['rings']}", item="--modules")
        opts["rings"] = rings
    return opts


def run(args: argparse.Namespace) -> int:
    from jointnet.catalogue import STRUCTURES, write_structure_files

    if args.list:
        if args.json:
            from jointnet.cli import emit_json

            emit_json([{"name": e.name, "description": e.description} for e in STRUCTURES.values()])
            return 0
        width = max(len(n) for n in STRUCTURES)
        for e in STRUCTURES.values():
            print(f"{e.name:<{width}}  {e.description}")
        return 0
    if args.name is None or args.dir is None:
        raise InputError("give NAME and DIR (or --list)", item="arguments")
    if args.dir.exists() and not args.dir.is_dir():
        raise InputError("exists and is not a folder", item=f"DIR {args.dir}")
    files = write_structure_files(args.name, args.dir, force=args.force, options=_options(args))
    if args.json:
        from jointnet.cli import emit_json

        emit_json({"example": args.name, **{k: str(v) for k, v in files.items()}})
        return 0
    print(f"wrote {files['model']} and {files['mesh']}")
    print(f"next: jointnet modes {files['model']} --joints")
    return 0
