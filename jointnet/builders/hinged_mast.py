"""Deprecated: the hinged mast is :func:`jointnet.builders.mast.mast` with hinges.

One mast generator (:mod:`jointnet.builders.mast`) now builds the plain frame mast and the
deployable hinged one; this module keeps the names of jointnet 0.1 for one release (each
warns, :class:`~jointnet.errors.JointnetDeprecationWarning`):

=========================  ==================================================
old                        new
=========================  ==================================================
``HingedMastSpec(...)``    ``jointnet.builders.mast.deployable_mast(...)``
``hinged_mast(spec, n)``   ``jointnet.builders.mast.mast(spec, n)``
``write_hinged_mast``      ``jointnet.builders.mast.write_mast``
``mast_mass``              ``jointnet.builders.mast.mast_mass``
=========================  ==================================================
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

from jointnet.builders.mast import MastSpec, deployable_mast, mast, mast_mass, write_mast
from jointnet.errors import JointnetDeprecationWarning

__all__ = ["HingedMastSpec", "hinged_mast", "write_hinged_mast", "mast_mass"]


def _warn(old: str, new: str) -> None:
    warnings.warn(
        f"jointnet.builders.hinged_mast.{old} is deprecated and will be removed in the next "
        f"release; use jointnet.builders.mast.{new}",
        JointnetDeprecationWarning,
        stacklevel=3,
    )


def HingedMastSpec(**fields: Any) -> MastSpec:  # noqa: N802  (the old class name)
    """Deprecated: :func:`jointnet.builders.mast.deployable_mast`."""
    _warn("HingedMastSpec", "deployable_mast")
    return deployable_mast(**fields)


def hinged_mast(spec: MastSpec | None = None, name: str = "mast") -> tuple[Any, str]:
    """Deprecated: :func:`jointnet.builders.mast.mast` (default: the deployable mast)."""
    _warn("hinged_mast", "mast")
    return mast(deployable_mast() if spec is None else spec, name)


def write_hinged_mast(
    spec: MastSpec | None = None, directory: str | Path = ".", name: str = "mast"
) -> tuple[Path, Path]:
    """Deprecated: :func:`jointnet.builders.mast.write_mast` (default: the deployable mast)."""
    _warn("write_hinged_mast", "write_mast")
    return write_mast(deployable_mast() if spec is None else spec, directory, name)
