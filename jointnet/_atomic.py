"""Atomic file output: an interrupted run leaves no half-written file.

Every writer in jointnet writes to a temporary file in the target folder and renames
it over the target (``os.replace`` is atomic on POSIX and Windows within one folder).
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

__all__ = ["atomic_open", "atomic_path", "write_json", "write_text", "save_figure"]


def _create_temp(target: Path, suffix: str) -> tuple[int, Path]:
    """Create a new, empty file next to ``target``; return its descriptor and path.

    The file is created by ``os.open(..., 0o666)``, as ``open()`` creates one, so the
    operating system applies the process umask (and any default ACL of the folder) at
    creation: the file gets an ordinary file's permissions and no process-wide state
    (the umask) is read by changing it. ``O_EXCL`` makes the name ours alone.
    """
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        tmp = target.parent / f".{target.name}.{secrets.token_hex(6)}{suffix}"
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"{target.parent}: no free temporary name for {target.name}")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path next to ``path`` that is renamed over it when the block succeeds.

    For writers that open a file by name themselves (``meshio.write``). On an exception
    inside the ``with`` block the temporary file is removed and the target is left as
    it was.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with atomic_path(Path(d) / "a.txt") as tmp:
    ...         _ = tmp.write_text("x")
    ...     sorted(p.name for p in Path(d).iterdir())
    ['a.txt']
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _create_temp(target, suffix)
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w", **kwargs: Any) -> Iterator[IO[Any]]:
    """Open ``path`` for writing through a temporary file renamed into place on success.

    On an exception inside the ``with`` block the temporary file is removed and the
    target is left as it was. The file has the permissions ``open()`` would give it.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _create_temp(target, ".tmp")
    try:
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically and return the path."""
    with atomic_open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
    return Path(path)


def write_json(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``data`` as indented JSON to ``path`` atomically and return the path.

    Numpy values become numbers and lists, non-finite numbers ``null``
    (:func:`jointnet._json.json_safe`): the file is valid JSON.
    """
    from jointnet._json import json_safe

    return write_text(path, json.dumps(json_safe(data), indent=2, allow_nan=False) + "\n")


def save_figure(fig: Any, path: str | os.PathLike[str], **kwargs: Any) -> Path:
    """Save a matplotlib figure atomically (format from the suffix of ``path``)."""
    target = Path(path)
    fmt = target.suffix.lstrip(".") or "png"
    with atomic_open(target, "wb") as fh:
        fig.savefig(fh, format=fmt, **kwargs)
    return target
