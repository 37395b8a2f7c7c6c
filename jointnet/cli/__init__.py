"""The ``jointnet`` command line.

Each subcommand is a module of this package with ``HELP`` (one line), ``add_args(parser)``
and ``run(args) -> int``. ``main`` wires them into argparse, turns bad input into a
one-line message and exit code 2, and never lets library code print or exit.

Every subcommand takes ``--json``: its machine-readable result goes to stdout (with a
``warnings`` list), and the human-readable text is then not printed; ``--quiet`` turns
the progress bars off (they are on when stderr is a terminal), ``--debug`` shows the
traceback of an internal failure. Exit codes: 0 ok, 1 internal failure, 2 bad input,
130 interrupted.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import sys
import traceback
import warnings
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
    "sweep": "sweep",
}


#: Warnings caught while a command runs (main sets it; emit_json adds them to the JSON).
_CAUGHT: list[warnings.WarningMessage] | None = None


def _warning_lines() -> list[str]:
    """The caught warnings as one line each: jointnet's own as they are, numpy's
    floating-point RuntimeWarnings collapsed into one line; duplicates dropped."""
    from jointnet.errors import JointnetWarning

    out: list[str] = []
    numeric = False
    for w in _CAUGHT or []:
        if issubclass(w.category, JointnetWarning):
            line = str(w.message)
        elif issubclass(w.category, RuntimeWarning) and (
            "overflow" in str(w.message)
            or "invalid value" in str(w.message)
            or "divide by zero" in str(w.message)
            or "underflow" in str(w.message)
        ):
            numeric = True
            continue
        else:
            continue  # other libraries' deprecation notes and the like: not the user's
        if line not in out:
            out.append(line)
    if numeric:
        out.append(
            "floating-point overflow or invalid values in the computation: the inputs' "
            "magnitudes are out of range (see the warnings above); do not trust the results"
        )
    return out


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout (numpy arrays and scalars become lists and numbers).

    A dict gets a ``warnings`` list: the plausibility warnings met so far.
    """
    from jointnet._json import json_safe

    if isinstance(obj, dict) and _CAUGHT is not None:
        own = obj.get("warnings")
        own = list(own) if isinstance(own, list | tuple) else []
        obj = {**obj, "warnings": own + [w for w in _warning_lines() if w not in own]}
    sys.stdout.write(json.dumps(json_safe(obj), allow_nan=False) + "\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="jointnet",
        description="Decay and frequency history of jointed space structures.",
        epilog="exit codes: 0 ok, 1 internal failure, 2 bad input, 130 interrupted",
    )
    from jointnet import __version__

    parser.add_argument("--version", action="version", version=f"jointnet {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an internal failure"
    )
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
        p.add_argument(
            "-q", "--quiet", action="store_true", help="no progress bars (also off with --json)"
        )
        p.add_argument(
            "--debug",
            action="store_true",
            default=argparse.SUPPRESS,
            help="show the traceback of an internal failure",
        )
        mod.add_args(p)
        p.set_defaults(_handler=mod.run)
    return parser


def _fail(command: str, kind: str, message: str) -> None:
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write(f"jointnet {command}: {kind}: {message}\n")
        sys.stderr.flush()


def _flush_warnings() -> None:
    with contextlib.suppress(OSError, ValueError):
        for line in _warning_lines():
            sys.stderr.write(f"warning: {line}\n")
        sys.stderr.flush()


def _stdout_closed() -> None:
    """stdout went away (``| head``): point it at /dev/null so that Python's final
    flush does not complain, and end quietly."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    0 ok; 1 an internal failure (one line; the traceback with ``--debug``); 2 bad input
    (one line naming the file, the item and what is wrong); 130 interrupted (Ctrl-C).
    A closed stdout (``jointnet ... | head``) ends quietly with 0. Warnings (a line
    beginning ``warning:`` each) go to stderr, and into ``--json`` output as ``warnings``.
    """
    global _CAUGHT
    try:
        return _main(argv)
    finally:
        _CAUGHT = None


def _main(argv: Sequence[str] | None) -> int:
    global _CAUGHT
    parser = _build_parser()
    with warnings.catch_warnings(record=True) as parse_caught:  # an old flag's warning
        warnings.simplefilter("always")
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
            return int(exc.code) if isinstance(exc.code, int) else 2
    if not getattr(args, "_handler", None):
        parser.print_help()
        return 2
    command = args.command
    debug = bool(getattr(args, "debug", False))
    from jointnet.errors import InternalError

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        caught.extend(parse_caught)
        _CAUGHT = caught
        try:
            # the whole command under jointnet's BLAS thread policy (docs/performance.md)
            with blas_threads():
                code = int(args._handler(args))
        except InputError as exc:
            _flush_warnings()
            _fail(command, "error", str(exc))
            return 2
        except (InternalError, JointnetError) as exc:
            _flush_warnings()
            if debug:
                traceback.print_exc()
            _fail(command, "failed", str(exc))
            return 1
        except KeyboardInterrupt:
            _flush_warnings()
            _fail(command, "interrupted", "stopped by Ctrl-C")
            return 130
        except BrokenPipeError:
            _stdout_closed()
            return 0
        except OSError as exc:
            _flush_warnings()
            if debug:
                traceback.print_exc()
            where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
            _fail(command, "error", f"{where}{exc.strerror or exc}")
            return 2
        except RecursionError:
            _flush_warnings()
            if debug:
                traceback.print_exc()
            _fail(command, "error", "input nested too deeply to read")
            return 2
        except Exception as exc:  # an internal failure: one line, traceback on --debug
            _flush_warnings()
            if debug:
                traceback.print_exc()
            _fail(
                command,
                "internal error",
                f"{type(exc).__name__}: {exc} (rerun with --debug for the traceback)",
            )
            return 1
        if not args.json:
            _flush_warnings()
        _CAUGHT = None
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _stdout_closed()
    return code
