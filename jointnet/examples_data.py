"""The example structures that ``jointnet example NAME DIR`` writes: name -> builder.

Each :class:`Example` names a builder of :mod:`jointnet.builders` that returns
``(mesh, toml_text)``, the options it accepts (with their defaults) and a one-line
description. :func:`build_example` checks the options and calls the builder;
:func:`write_example` writes the mesh, the model file and a ``README.txt`` line. The
paper's configurations are built from the single-joint examples of
:mod:`jointnet.examples.paper` (``example_config``), so that both describe the same
structure; their options are that module's parameters (``theta0``, ``n``, ``eps``) plus
``elements``.

>>> sorted(EXAMPLES)[:2]
['antenna', 'antenna-half-scale']
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from jointnet.errors import InputError

__all__ = ["Example", "EXAMPLES", "build_example", "example_files", "write_example"]


@dataclass(frozen=True)
class Example:
    """One example structure.

    Attributes
    ----------
    name : str
        The name given to ``jointnet example``; also the stem of the written files.
    description : str
        One line.
    build : callable
        ``build(name, **options) -> (meshio.Mesh, toml_text)``.
    options : dict of str to object
        The options the example accepts and their defaults (``bays``, ``rings``, ...).
    """

    name: str
    description: str
    build: Callable[..., tuple[Any, str]]
    options: dict[str, Any] = field(default_factory=dict)


def _mast(name: str, **opts: Any) -> tuple[Any, str]:
    from jointnet.builders.hinged_mast import HingedMastSpec, hinged_mast

    return hinged_mast(replace(HingedMastSpec(), **opts), name)


def _antenna(name: str, **opts: Any) -> tuple[Any, str]:
    from jointnet.builders.antenna import AntennaSpec, antenna

    return antenna(replace(AntennaSpec(), **opts), name)


def _paper(single_joint_name: str) -> Callable[..., tuple[Any, str]]:
    """Builder of a paper configuration from the single-joint example of the same name."""

    def build(name: str, elements: int | None = None, **opts: Any) -> tuple[Any, str]:
        from jointnet.builders.paper import (
            Config1Spec,
            configuration_1,
            configuration_2,
            from_single_joint,
        )
        from jointnet.examples.paper import example_config

        spec = from_single_joint(example_config(single_joint_name, **opts), elements)
        if isinstance(spec, Config1Spec):
            return configuration_1(spec, name)
        return configuration_2(spec, name)

    return build


_MAST_OPTS = {
    "bays": 6,
    "sides": 4,
    "elements_per_member": 2,
    "tip_mass": 0.0,
    "instrument_mass": 0.5,
}
_ANTENNA_OPTS = {"rings": 1, "elements_per_member": 2, "scale": 1.0}

#: Every example, by name.
EXAMPLES: dict[str, Example] = {
    e.name: e
    for e in (
        Example(
            "mast",
            "deployable square truss mast, knee hinges at mid-bay and batten-end hinges "
            "with 12-60 um pin play",
            _mast,
            dict(_MAST_OPTS),
        ),
        Example(
            "mast-triangular",
            "deployable triangular truss mast, knee and batten-end clearance hinges",
            _mast,
            {**_MAST_OPTS, "sides": 3},
        ),
        Example(
            "antenna",
            "ETS-VIII-like reflector: 7 hexagonal truss modules (4.8 m), module-connection "
            "and rib hinges with clearance",
            _antenna,
            dict(_ANTENNA_OPTS),
        ),
        Example(
            "antenna-half-scale",
            "the same antenna at half scale (2.4 m modules), as the flight experiment",
            _antenna,
            {**_ANTENNA_OPTS, "scale": 0.5},
        ),
        Example(
            "paper-config1-small-clearance",
            "the paper's configuration 1: vertical aluminium cantilever on a "
            "small-clearance root joint (theta0 = 0.02 rad)",
            _paper("config1-small-clearance"),
            {"theta0": None, "elements": None},
        ),
        Example(
            "paper-config1-constricted",
            "the paper's configuration 1 with a constricted (prestressed) root joint "
            "(n = 1.25 N/mm^2)",
            _paper("config1-constricted"),
            {"n": None, "elements": None},
        ),
        Example(
            "paper-config2",
            "the paper's configuration 2: beam fixed at both ends, pin joint at 0.55 of "
            "its length (hole 8 mm, pin 6 mm: eps = 1.0 mm), unequal halves",
            _paper("config2"),
            {"eps": None, "elements": None},
        ),
    )
}


def _get(name: str) -> Example:
    if name not in EXAMPLES:
        import difflib

        close = difflib.get_close_matches(name, list(EXAMPLES), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(
            f"unknown example {name!r} (known: {', '.join(EXAMPLES)}){hint}", item="NAME"
        )
    return EXAMPLES[name]


def build_example(name: str, **options: Any) -> tuple[Any, str]:
    """Mesh and model-file text of example ``name``, with some options changed.

    Parameters
    ----------
    name : str
        A key of :data:`EXAMPLES`.
    **options
        Options of that example (``None`` values are ignored: the default stands).

    Returns
    -------
    (meshio.Mesh, str)

    Raises
    ------
    InputError
        Unknown name, or an option the example does not take.

    Examples
    --------
    >>> mesh, toml = build_example("mast", bays=2)
    >>> 'title = "hinged square truss mast, 2 bays"' in toml
    True
    """
    ex = _get(name)
    given = {k: v for k, v in options.items() if v is not None}
    bad = sorted(set(given) - set(ex.options))
    if bad:
        flags = ", ".join("--" + b.replace("_", "-") for b in bad)
        takes = ", ".join("--" + k.replace("_", "-") for k in ex.options) or "none"
        raise InputError(f"does not apply to example {name!r} (it takes: {takes})", item=flags)
    merged = {k: v for k, v in {**ex.options, **given}.items() if v is not None}
    return ex.build(name, **merged)


def example_files(name: str, directory: str | os.PathLike[str]) -> dict[str, Path]:
    """The files :func:`write_example` writes: ``model``, ``mesh``, ``readme``."""
    out = Path(directory)
    return {
        "model": out / f"{name}.toml",
        "mesh": out / f"{name}.msh",
        "readme": out / "README.txt",
    }


def write_example(
    name: str,
    directory: str | os.PathLike[str],
    *,
    force: bool = False,
    options: Mapping[str, Any] | None = None,
) -> dict[str, Path]:
    """Write example ``name`` (mesh, model file, README.txt) into ``directory``.

    Parameters
    ----------
    name : str
    directory : str or PathLike
        Created if missing.
    force : bool
        Overwrite existing files (else an existing target is an error).
    options : mapping, optional
        Passed to :func:`build_example`.

    Returns
    -------
    dict of str to Path
        ``model``, ``mesh``, ``readme`` (one paragraph per example written there).

    Raises
    ------
    InputError
        The model or mesh file exists and ``force`` is false; a bad name or option.
    """
    from jointnet._atomic import write_text
    from jointnet.builders._write import write_structure

    ex = _get(name)
    files = example_files(name, directory)
    if not force:
        existing = [str(files[k]) for k in ("model", "mesh") if files[k].exists()]
        if existing:
            raise InputError("exists; use --force to overwrite", item=", ".join(existing))
    mesh, toml = build_example(name, **dict(options or {}))
    model, msh = write_structure(mesh, toml, directory, name)
    # README.txt holds one paragraph per example written into the folder.
    line = (
        f"{name}: {ex.description}.\n"
        f"  files: {model.name} (model), {msh.name} (Gmsh 4.1 mesh); "
        f"try: jointnet check {model.name}; jointnet modes {model.name} --joints\n"
    )
    old = files["readme"].read_text(encoding="utf-8") if files["readme"].exists() else ""
    kept = [p for p in old.split("\n\n") if p.strip() and not p.startswith(f"{name}: ")]
    readme = write_text(files["readme"], "\n".join(p.rstrip("\n") + "\n" for p in [*kept, line]))
    return {"model": model, "mesh": msh, "readme": readme}
