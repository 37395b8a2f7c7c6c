"""The catalogue of bundled structures: ``jointnet example NAME DIR`` and every ``--example``.

One name per structure, the same on every command (``jointnet example``, ``jointnet run
--example``, ``jointnet decay-single --example``). Each :class:`Structure` names a
builder that returns ``(mesh, toml_text)``, the options it accepts (with their defaults)
and a one-line description; the paper's configurations also carry their single-joint
configuration (:mod:`jointnet.paper`), from which both the FE model and the single-joint
case are made. :func:`build_structure` checks the options and calls the builder;
:func:`write_structure_files` writes the mesh, the model file and a ``README.txt`` line.

>>> sorted(STRUCTURES)[:2]
['antenna', 'antenna-half-scale']
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from jointnet.errors import InputError, did_you_mean

__all__ = [
    "Structure",
    "STRUCTURES",
    "resolve",
    "build_structure",
    "structure_files",
    "write_structure_files",
    "paper_configuration",
    "builder_table",
]


@dataclass(frozen=True)
class Structure:
    """One bundled structure.

    Attributes
    ----------
    name : str
        The name given to ``jointnet example`` and ``--example``; also the stem of the
        written files.
    description : str
        One line.
    build : callable
        ``build(name, **options) -> (meshio.Mesh, toml_text)``.
    options : dict of str to object
        The options the structure accepts and their defaults (``bays``, ``rings``, ...).
    geometry : tuple of str
        The options that move the nodes and keep the joints, members and node numbering
        (a member length, a width, a scale): a tolerance sweep varies them as
        ``builder.OPTION`` (docs/sweep.md).
    paper : str or None
        For the paper's configurations: the name in :data:`jointnet.paper.CONFIGURATION_NAMES`
        (``decay-single --example`` takes only these).
    """

    name: str
    description: str
    build: Callable[..., tuple[Any, str]]
    options: dict[str, Any] = field(default_factory=dict)
    paper: str | None = None
    geometry: tuple[str, ...] = ()


def _mast(name: str, **opts: Any) -> tuple[Any, str]:
    from jointnet.builders.mast import deployable_mast, mast

    return mast(deployable_mast(**opts), name)


def _antenna(name: str, **opts: Any) -> tuple[Any, str]:
    from jointnet.builders.antenna import AntennaSpec, antenna

    return antenna(replace(AntennaSpec(), **opts), name)


def _paper(name: str, elements: int | None = None, **opts: Any) -> tuple[Any, str]:
    from jointnet.paper.models import DEFAULT_ELEMENTS, fe_model

    cfg = paper_configuration(name, **opts)
    return fe_model(cfg, elements=DEFAULT_ELEMENTS if elements is None else elements, name=name)


_MAST_OPTS = {
    "bays": 6,
    "bay_length": 0.5,
    "width": 0.4,
    "sides": 4,
    "elements_per_member": 2,
    "tip_mass": 0.0,
    "instrument_mass": 0.5,
}
_ANTENNA_OPTS = {"rings": 1, "elements_per_member": 2, "scale": 1.0}

#: Every bundled structure, by name.
STRUCTURES: dict[str, Structure] = {
    e.name: e
    for e in (
        Structure(
            "mast",
            "deployable square truss mast, knee hinges at mid-bay and batten-end hinges "
            "with 12-60 um pin play",
            _mast,
            dict(_MAST_OPTS),
            geometry=("bay_length", "width"),
        ),
        Structure(
            "mast-triangular",
            "deployable triangular truss mast, knee and batten-end clearance hinges",
            _mast,
            {**_MAST_OPTS, "sides": 3},
            geometry=("bay_length", "width"),
        ),
        Structure(
            "antenna",
            "ETS-VIII-like reflector: 7 hexagonal truss modules (4.8 m), module-connection "
            "and rib hinges with clearance",
            _antenna,
            dict(_ANTENNA_OPTS),
            geometry=("scale",),
        ),
        Structure(
            "antenna-half-scale",
            "the same antenna at half scale (2.4 m modules), as the flight experiment",
            _antenna,
            {**_ANTENNA_OPTS, "scale": 0.5},
            geometry=("scale",),
        ),
        Structure(
            "paper-config1-small-clearance",
            "the paper's configuration 1: vertical aluminium cantilever on a "
            "small-clearance root joint (theta0 = 0.02 rad)",
            _paper,
            {"theta0": None, "elements": None},
            paper="paper-config1-small-clearance",
        ),
        Structure(
            "paper-config1-constricted",
            "the paper's configuration 1 with a constricted (prestressed) root joint "
            "(n = 1.25 N/mm^2)",
            _paper,
            {"n": None, "elements": None},
            paper="paper-config1-constricted",
        ),
        Structure(
            "paper-config2",
            "the paper's configuration 2: beam fixed at both ends, pin joint at 0.55 of "
            "its length (hole 8 mm, pin 6 mm: eps = 1.0 mm), unequal halves",
            _paper,
            {"eps": None, "elements": None},
            paper="paper-config2",
        ),
    )
}


def paper_configuration(name: str, **overrides: Any) -> Any:
    """The single-joint configuration of a paper structure (:func:`jointnet.paper.configuration`).

    Examples
    --------
    >>> paper_configuration("paper-config2", eps=5e-4).eps
    0.0005
    """
    from jointnet.paper.configurations import configuration

    return configuration(resolve(name).paper or name, **overrides)


def resolve(name: str) -> Structure:
    """The structure called ``name``; an old name (``config2``, ...) warns and maps to the new.

    Raises
    ------
    InputError
        An unknown name (with the closest known one).
    """
    from jointnet.paper.configurations import OLD_NAMES, canonical_name

    if name in OLD_NAMES:
        name = canonical_name(name)
    return _get(name)


def _get(name: str) -> Structure:
    if name not in STRUCTURES:
        hint = did_you_mean(name, STRUCTURES)
        raise InputError(
            f"unknown example {name!r} (known: {', '.join(STRUCTURES)}){hint}", item="NAME"
        )
    return STRUCTURES[name]


def build_structure(name: str, **options: Any) -> tuple[Any, str]:
    """Mesh and model-file text of structure ``name``, with some options changed.

    Parameters
    ----------
    name : str
        A key of :data:`STRUCTURES`.
    **options
        Options of that structure (``None`` values are ignored: the default stands).

    Returns
    -------
    (meshio.Mesh, str)

    Raises
    ------
    InputError
        Unknown name, or an option the structure does not take.

    Examples
    --------
    >>> mesh, toml = build_structure("mast", bays=2)
    >>> 'title = "hinged square truss mast, 2 bays"' in toml
    True
    """
    ex = resolve(name)
    given = {k: v for k, v in options.items() if v is not None}
    bad = sorted(set(given) - set(ex.options))
    if bad:
        flags = ", ".join("--" + b.replace("_", "-") for b in bad)
        takes = ", ".join("--" + k.replace("_", "-") for k in ex.options) or "none"
        raise InputError(f"does not apply to structure {name!r} (it takes: {takes})", item=flags)
    merged = {k: v for k, v in {**ex.options, **given}.items() if v is not None}
    mesh, toml = ex.build(ex.name, **merged)
    return mesh, toml + builder_table(ex.name, merged)


def builder_table(name: str, options: Mapping[str, Any]) -> str:
    """The model file's ``[builder]`` table: the structure and the options it was built
    with, so that a sweep can rebuild it with a geometry option changed.

    Examples
    --------
    >>> print(builder_table("mast", {"bays": 2, "bay_length": 0.5}))
    <BLANKLINE>
    # How this file was built (jointnet example): a sweep's builder.OPTION rebuilds it.
    [builder]
    structure = "mast"
    <BLANKLINE>
    [builder.options]
    bays = 2
    bay_length = 0.5
    <BLANKLINE>
    """
    lines = [
        "",
        "# How this file was built (jointnet example): a sweep's builder.OPTION rebuilds it.",
        "[builder]",
        f'structure = "{name}"',
        "",
        "[builder.options]",
    ]
    for k, v in options.items():
        if isinstance(v, bool):
            lines.append(f"{k} = {'true' if v else 'false'}")
        elif isinstance(v, int | float):
            lines.append(f"{k} = {v!r}")
        elif isinstance(v, str):
            lines.append(f'{k} = "{v}"')
    return "\n".join(lines) + "\n"


def structure_files(name: str, directory: str | os.PathLike[str]) -> dict[str, Path]:
    """The files :func:`write_structure_files` writes: ``model``, ``mesh``, ``readme``."""
    out = Path(directory)
    return {
        "model": out / f"{name}.toml",
        "mesh": out / f"{name}.msh",
        "readme": out / "README.txt",
    }


def write_structure_files(
    name: str,
    directory: str | os.PathLike[str],
    *,
    force: bool = False,
    options: Mapping[str, Any] | None = None,
) -> dict[str, Path]:
    """Write structure ``name`` (mesh, model file, README.txt) into ``directory``.

    Parameters
    ----------
    name : str
    directory : str or PathLike
        Created if missing.
    force : bool
        Overwrite existing files (else an existing target is an error).
    options : mapping, optional
        Passed to :func:`build_structure`.

    Returns
    -------
    dict of str to Path
        ``model``, ``mesh``, ``readme`` (one paragraph per structure written there).

    Raises
    ------
    InputError
        The model or mesh file exists and ``force`` is false; a bad name or option.
    """
    from jointnet._atomic import write_text
    from jointnet.builders._write import write_structure

    ex = resolve(name)
    files = structure_files(ex.name, directory)
    if not force:
        existing = [str(files[k]) for k in ("model", "mesh") if files[k].exists()]
        if existing:
            raise InputError("exists; use --force to overwrite", item=", ".join(existing))
    mesh, toml = build_structure(ex.name, **dict(options or {}))
    model, msh = write_structure(mesh, toml, directory, ex.name)
    # README.txt holds one paragraph per structure written into the folder.
    line = (
        f"{ex.name}: {ex.description}.\n"
        f"  files: {model.name} (model), {msh.name} (Gmsh 4.1 mesh); "
        f"try: jointnet check {model.name}; jointnet modes {model.name} --joints\n"
    )
    old = files["readme"].read_text(encoding="utf-8") if files["readme"].exists() else ""
    kept = [p for p in old.split("\n\n") if p.strip() and not p.startswith(f"{ex.name}: ")]
    readme = write_text(files["readme"], "\n".join(p.rstrip("\n") + "\n" for p in [*kept, line]))
    return {"model": model, "mesh": msh, "readme": readme}
