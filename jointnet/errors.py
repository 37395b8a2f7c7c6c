"""Errors that jointnet raises for bad input.

Every error names the file, the item in it and what is wrong, so that a user can fix
the input without reading a traceback. The CLI turns :class:`InputError` into a
one-line message on stderr and exit code 2.
"""

from __future__ import annotations

__all__ = [
    "did_you_mean",
    "InputError",
    "JointnetError",
    "NoRootError",
    "InternalError",
    "PlausibilityWarning",
    "JointnetWarning",
]


class JointnetError(Exception):
    """Base class of jointnet's own errors."""


class InputError(JointnetError, ValueError):
    """Bad input: a file, an item in it, and what is wrong.

    Parameters
    ----------
    message : str
        What is wrong, in words a user understands.
    file : str, optional
        The file the bad item came from (model file, mesh file, calibration file).
    item : str, optional
        The item: a TOML key path (``joints.hinge.clearance``), a node or element id,
        a function argument name.

    Examples
    --------
    >>> str(InputError("must be positive", file="mast.toml", item="materials.al.E"))
    'mast.toml: materials.al.E: must be positive'
    """

    def __init__(self, message: str, *, file: str | None = None, item: str | None = None):
        self.file = file
        self.item = item
        self.reason = message
        parts = [p for p in (file, item, message) if p]
        super().__init__(": ".join(parts))


def did_you_mean(word: str, choices, prefix: str | None = None) -> str:
    """The ``"; did you mean X?"`` hint of an error message for the closest of ``choices``
    to ``word`` (:func:`difflib.get_close_matches`), or ``""`` when none is close. ``X``
    is the choice's repr, or ``'PREFIX' + choice`` in quotes when ``prefix`` is given (a
    key path: ``'builder.bay_length'``).

    >>> did_you_mean("moduls", ["modes", "mode_count"]), did_you_mean("x", ["abc"])
    ("; did you mean 'modes'?", '')
    >>> did_you_mean("bay_lenght", ["bay_length"], "builder.")
    "; did you mean 'builder.bay_length'?"
    """
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1)
    if not close:
        return ""
    shown = repr(close[0]) if prefix is None else f"'{prefix}{close[0]}'"
    return f"; did you mean {shown}?"


class NoRootError(JointnetError, ValueError):
    """A closed-form equation has no root in its physical range (e.g. Eqs. 19-21)."""


class InternalError(JointnetError, RuntimeError):
    """A computation inside jointnet went wrong (a NaN, a solver that did not converge).

    Not the user's input: the CLI reports it as a failure (exit code 1), with the
    traceback only under ``--debug``.
    """


class JointnetWarning(UserWarning):
    """Base class of jointnet's warnings (issued with :func:`warnings.warn`)."""


class PlausibilityWarning(JointnetWarning):
    """A value that is legal but almost surely a unit slip (``E = 71`` for 71 GPa, a mesh
    in metres read as millimetres, a start amplitude larger than the structure).

    The CLI prints each one as a line beginning ``warning:`` on stderr and lists them
    under ``warnings`` in ``--json`` output.
    """


class JointnetDeprecationWarning(JointnetWarning, DeprecationWarning):
    """A name that still works for one release and will then be removed.

    A :class:`DeprecationWarning` (hidden by Python's default filters outside
    ``__main__`` and shown by pytest), and a :class:`JointnetWarning`, so the CLI prints it
    as a ``warning:`` line.
    """
