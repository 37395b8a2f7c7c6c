"""The ``jointnet`` command line.

Each subcommand is a module of this package with ``HELP`` (one line), ``add_args(parser)``
and ``run(args) -> int``. ``main`` wires them into argparse, turns bad input into a
one-line message and exit code 2, and never lets library code print or exit.

Every subcommand takes ``--json``: its machine-readable result goes to stdout, and the
human-readable text is then not printed.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from collections.abc import Sequence
from typing import Any

from jointnet._threads import blas_threads
from jointnet.errors import InputError, JointnetError

__all__ = ["main", "emit_json", "COMMANDS"]

#: subcommand name -> module under jointnet.cli (modules are imported lazily).
COMMANDS: dict[str, str] = {
    "run": "run",
    "check": "check",
    "modes": "modes",
    "simulate": "simulate",
    "compare": "compare",
    "decay-single": "decay_single",
    "calibrate-impact": "calibrate_impact",
    "example": "example",
}


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout (numpy arrays and scalars become lists and numbers)."""
    from jointnet._atomic import _json_default

    sys.stdout.write(json.dumps(obj, default=_json_default) + "\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="jointnet",
        description="Decay and frequency history of jointed space structures.",
    )
    from jointnet import __version__

    parser.add_argument("--version", action="version", version=f"jointnet {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, modname in COMMANDS.items():
        try:
            mod = importlib.import_module(f"jointnet.cli.{modname}")
        except ModuleNotFoundError as exc:
            if exc.name == f"jointnet.cli.{modname}":
                continue  # subcommand not built yet
            raise
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        p.add_argument(
            "--json", action="store_true", help="print the machine-readable result on stdout"
        )
        mod.add_args(p)
        p.set_defaults(_handler=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 1 failure, 2 bad input)."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_handler", None):
        parser.print_help()
        return 2
    try:
        # the whole command under jointnet's BLAS thread policy (docs/performance.md)
        with blas_threads():
            return int(args._handler(args))
    except InputError as exc:
        sys.stderr.write(f"jointnet {args.command}: error: {exc}\n")
        return 2
    except JointnetError as exc:
        sys.stderr.write(f"jointnet {args.command}: failed: {exc}\n")
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
