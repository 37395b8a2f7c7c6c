"""Member lengths through the builders: a sweep's ``builder.OPTION`` rebuilds the model.

A model file written by a bundled builder (``jointnet example``) ends with a ``[builder]``
table: the structure's name and the options it was built with
(:func:`jointnet.catalogue.builder_table`). A variation ``builder.bay_length=...`` names
one of the structure's geometry options (:attr:`jointnet.catalogue.Structure.geometry`:
options that move the nodes and keep the joints, the members and the node numbering).
:func:`rebuilt_raw` builds the structure again with the sample's options and returns
the new model file's tables with the user's own edits carried over: every value in which
the user's file differs from what the builder writes for the file's own options (a
clearance, a section, the analysis) is set in the new tables too, so that the sample
differs from the model given only by what its options move (the nodes, and what the
builder derives from them: joint axes, the reference node's position).
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from jointnet.errors import InputError, did_you_mean

__all__ = ["builder_of", "check_option", "rebuilt_raw"]


def builder_of(raw: Mapping[str, Any]) -> tuple[str, dict[str, Any]] | None:
    """``(structure, options)`` of a model file's ``[builder]`` table, or None."""
    b = raw.get("builder")
    if not isinstance(b, Mapping) or "structure" not in b:
        return None
    return str(b["structure"]), dict(b.get("options", {}))


def check_option(raw: Mapping[str, Any], key: str, where: str | None, item: str) -> None:
    """Raise InputError unless ``key`` is a geometry option of the file's builder."""
    from jointnet.catalogue import resolve

    got = builder_of(raw)
    if got is None:
        raise InputError(
            "the model file has no [builder] table: builder options vary only in files a "
            "bundled builder wrote (jointnet example); vary sections.NAME.KEY instead",
            file=where,
            item=item,
        )
    st = resolve(got[0])
    if key not in st.geometry:
        known = ", ".join(st.geometry) or "none"
        hint = did_you_mean(key, st.geometry, "builder.")
        raise InputError(
            f"{key!r} is not a geometry option of the {st.name!r} builder{hint} (options "
            f"that move the nodes and keep the joints: {known})",
            file=where,
            item=item,
        )


def _built(structure: str, options: Mapping[str, Any]) -> tuple[Any, dict[str, Any]]:
    from jointnet.catalogue import build_structure

    mesh, toml = build_structure(structure, **dict(options))
    return mesh, tomllib.loads(toml)


def _edits(user: Any, nominal: Any) -> Any:
    """What the user's tables change in the builder's (nested dicts; None: nothing)."""
    if isinstance(user, Mapping) and isinstance(nominal, Mapping):
        out: dict[str, Any] = {}
        for k, v in user.items():
            if k not in nominal:
                out[k] = ("set", v)
            else:
                d = _edits(v, nominal[k])
                if d is not None:
                    out[k] = d
        for k in nominal:
            if k not in user:
                out[k] = ("drop", None)
        return out or None
    return None if user == nominal else ("set", user)


def _apply(raw: dict[str, Any], edits: Mapping[str, Any]) -> None:
    for k, e in edits.items():
        if isinstance(e, tuple):
            if e[0] == "set":
                raw[k] = e[1]
            else:
                raw.pop(k, None)
        elif isinstance(raw.get(k), dict):
            _apply(raw[k], e)


def rebuilt_raw(raw: Mapping[str, Any], changes: Mapping[str, float], directory: Path):
    """The model file's tables and mesh with the builder options ``changes`` (module notes).

    Parameters
    ----------
    raw : mapping
        The user's model file, parsed (with its ``[builder]`` table).
    changes : mapping of str to float
        Geometry options and their values (SI).
    directory : Path
        Where the rebuilt mesh file is written (the caller's temporary folder).

    Returns
    -------
    (dict, Path)
        The new tables (``[mesh] file`` pointing at the new mesh) and the path of a model
        file in ``directory`` to resolve them against.
    """
    import copy

    from jointnet.builders._write import write_structure

    got = builder_of(raw)
    assert got is not None  # checked by check_option when the sweep was designed
    structure, options = got
    _, nominal = _built(structure, options)
    mesh, new = _built(structure, {**options, **{k: float(v) for k, v in changes.items()}})
    user = {k: v for k, v in raw.items() if k != "builder"}
    edits = _edits(user, {k: v for k, v in nominal.items() if k != "builder"})
    new = copy.deepcopy(new)
    if edits:
        _apply(new, edits)
    model_path, mesh_path = write_structure(mesh, "", directory, "rebuilt")
    new.setdefault("mesh", {})["file"] = mesh_path.name
    return new, model_path

