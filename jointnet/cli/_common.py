"""What the subcommands share: output folders with a manifest, progress bars, CLI lengths.

- :func:`prepare_out`: the output folder is checked (a folder, writable) before any
  work; a folder holding an earlier run (a ``manifest.json``, or any file) is refused
  unless ``--force``, which first removes the files that the earlier manifest lists.
- :func:`write_manifest`: ``manifest.json`` lists every file a run wrote, with its size
  (bytes) and sha256, so that a folder's contents are never a mix of two runs.
- :func:`progress_bar`: a tqdm bar on stderr when stderr is a terminal, none with
  ``--quiet`` or ``--json``; library functions take it as their ``progress`` callback.
- :func:`cli_length`: a length given on the command line (``--amplitude``) is in the
  model's ``length_unit`` (mm or m) for a translation reference, rad for a rotation.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from jointnet.errors import InputError

__all__ = [
    "MANIFEST",
    "add_output_args",
    "prepare_out",
    "write_manifest",
    "progress_bar",
    "progress_enabled",
    "cli_length",
]

MANIFEST = "manifest.json"


def add_output_args(parser: argparse.ArgumentParser) -> None:
    """``--force``: replace an earlier run's files in the output folder."""
    parser.add_argument(
        "--force",
        action="store_true",
        help="write into a folder that holds an earlier run (its manifest's files are "
        "removed first)",
    )


def _earlier_files(out: Path) -> list[Path]:
    man = out / MANIFEST
    if not man.is_file():
        return []
    try:
        data = json.loads(man.read_text(encoding="utf-8"))
        names = [str(f["path"]) for f in data.get("files", [])]
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        raise InputError(
            "holds an unreadable manifest.json; remove the folder or pick another",
            item=f"-o {out}",
        ) from None
    root = out.resolve()
    files = []
    for name in names:
        p = (out / name).resolve()
        if root in p.parents and p.is_file():  # never outside the folder
            files.append(p)
    return files


def prepare_out(out: Path, force: bool = False, item: str = "-o") -> Path:
    """Check (and create) the output folder before any work is done.

    Raises
    ------
    InputError
        ``out`` is a file, cannot be created or written, or holds an earlier run's
        files and ``force`` is not set.
    """
    out = Path(out)
    where = f"{item} {out}"
    if out.exists() and not out.is_dir():
        raise InputError("exists and is not a folder", item=where)
    for parent in out.parents:
        if parent.exists() and not parent.is_dir():
            raise InputError(f"{parent} is a file, not a folder", item=where)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the folder: {exc.strerror or exc}", item=where) from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise InputError("the folder is not writable", item=where)
    earlier = _earlier_files(out)
    others = [p for p in out.iterdir() if not p.name.startswith(".")]
    if others and not force:
        what = "an earlier run's files (manifest.json)" if earlier else f"{len(others)} file(s)"
        raise InputError(
            f"holds {what}; pass --force to replace them, or pick another folder",
            item=where,
        )
    if force:
        for p in earlier:
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
        with contextlib.suppress(FileNotFoundError):
            (out / MANIFEST).unlink()
    return out


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_manifest(out: Path, files: Iterable[Path], command: str, **extra: Any) -> Path:
    """Write ``out/manifest.json``: every file written (path relative to ``out``, size in
    bytes, sha256), atomically; returns its path."""
    from jointnet import __version__
    from jointnet._atomic import write_json

    out = Path(out)
    root = out.resolve()
    rows = []
    seen = set()
    for f in files:
        p = Path(f).resolve()
        if p in seen or not p.is_file():
            continue
        seen.add(p)
        rel = p.relative_to(root) if root in p.parents else p
        rows.append({"path": str(rel), "bytes": p.stat().st_size, "sha256": _sha256(p)})
    data = {"command": command, "jointnet": __version__, **extra, "files": rows}
    return write_json(out / MANIFEST, data)


def progress_enabled(args: argparse.Namespace) -> bool:
    """Bars on a terminal by default; off with ``--quiet`` or ``--json``."""
    if getattr(args, "quiet", False) or getattr(args, "json", False):
        return False
    if getattr(args, "progress", False):
        return True
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


@contextlib.contextmanager
def progress_bar(args: argparse.Namespace) -> Iterator[Callable[[str, int, int], None] | None]:
    """A ``progress(stage, done, total)`` callback drawing tqdm bars on stderr, or None.

    One bar per stage; a new stage closes the previous bar.
    """
    if not progress_enabled(args):
        yield None
        return
    from tqdm import tqdm

    state: dict[str, Any] = {"stage": None, "bar": None}

    def update(stage: str, done: int, total: int) -> None:
        if stage != state["stage"]:
            if state["bar"] is not None:
                state["bar"].close()
            state["stage"] = stage
            state["bar"] = tqdm(total=total, desc=stage, leave=False, file=sys.stderr)
        bar = state["bar"]
        if total != bar.total:
            bar.total = total
        bar.n = done
        bar.refresh()

    try:
        yield update
    finally:
        if state["bar"] is not None:
            state["bar"].close()


def cli_length(value: float | None, model: Any, item: str) -> float | None:
    """A command-line length in the model's ``length_unit`` -> SI (m); rad stays rad."""
    if value is None:
        return None
    from jointnet._validate import number

    value = number(value, item, strict=True)
    ref = model.analysis.reference
    if getattr(model, "length_unit", "m") == "mm" and (ref is None or ref.dof < 3):
        return float(value) * 1e-3
    return float(value)
