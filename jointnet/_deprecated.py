"""Old names kept for one release: attributes and command-line flags that warn.

A renamed attribute stays readable under its old name through :class:`renamed`, and
a renamed flag through :class:`RenamedFlag`; both emit a :class:`RenamedWarning` (a
``DeprecationWarning``) that names the new spelling (the CLI shows it as one
``warning:`` line).
"""

from __future__ import annotations

import argparse
import warnings
from collections.abc import Sequence
from typing import Any

from jointnet.errors import JointnetWarning

__all__ = ["RenamedWarning", "renamed", "RenamedFlag"]


class RenamedWarning(JointnetWarning, DeprecationWarning):
    """An old name used (attribute, keyword, flag or model-file table): it goes next release.

    A :class:`jointnet.errors.JointnetWarning`, so the CLI prints it as a ``warning:``
    line, and a ``DeprecationWarning``, so test runs and ``-W error`` catch it.
    """


class renamed:  # noqa: N801  (used like property)
    """A read-only attribute alias ``old -> new`` that warns once per access.

    Examples
    --------
    >>> import warnings
    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class Result:
    ...     t_s: float
    ...     t = renamed("t_s")
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     Result(2.0).t, str(w[0].message)
    (2.0, 'Result.t is deprecated: use Result.t_s (the old name goes in the next release)')
    """

    def __init__(self, new: str) -> None:
        self.new = new
        self.old = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self.old = name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return self
        cls = type(obj).__name__
        warnings.warn(
            f"{cls}.{self.old} is deprecated: use {cls}.{self.new} "
            "(the old name goes in the next release)",
            RenamedWarning,
            stacklevel=2,
        )
        return getattr(obj, self.new)


class RenamedFlag(argparse.Action):
    """An old command-line flag that sets the new flag's ``store_true`` destination.

    ``parser.add_argument("--no-plots", dest="no_plot", action=RenamedFlag,
    new="--no-plot", help=argparse.SUPPRESS)``.

    Examples
    --------
    >>> import warnings
    >>> p = argparse.ArgumentParser()
    >>> _ = p.add_argument("--no-plot", action="store_true")
    >>> _ = p.add_argument("--no-plots", dest="no_plot", action=RenamedFlag, new="--no-plot")
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     p.parse_args(["--no-plots"]).no_plot, str(w[0].message)
    (True, '--no-plots is deprecated: use --no-plot (the old flag goes in the next release)')
    """

    def __init__(self, option_strings: Sequence[str], dest: str, new: str, **kwargs: Any):
        kwargs.setdefault("default", False)
        super().__init__(option_strings, dest, nargs=0, **kwargs)
        self.new = new

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        warnings.warn(
            f"{option_string} is deprecated: use {self.new} (the old flag goes in the next "
            "release)",
            RenamedWarning,
            stacklevel=2,
        )
        setattr(namespace, self.dest, True)
