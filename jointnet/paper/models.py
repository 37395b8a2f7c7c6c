"""The paper's two configurations as FE models (mesh + model file), from the one definition.

:func:`fe_model` turns a :class:`~jointnet.paper.configurations.Config1` or
:class:`~jointnet.paper.configurations.Config2` into a mesh and the text of its model
file, the same beam, joint and analysis numbers as the single-joint case of that
configuration (:mod:`jointnet.paper.cases`), so that the FE prediction can be checked
against the single-joint one; :func:`write_fe_model` writes them.

- **Configuration 1**: a vertical aluminium cantilever (y up: along +y, gravity -y)
  whose root is the joint: the root node is clamped and tagged with the joint, so the
  loader splits it into the ground and the beam's first node, joined by a
  ``small_clearance`` joint (rotation clearance ``theta0 = eps / L`` about the pin axis
  z, the rest rigid, ``k0 = 0``: floating, the beam is a rigid pendulum, ``f0 = 0``) or a
  ``constricted`` joint (all rigid; friction from the prestress ``n``, Eq. 23). The
  pin axis is z and the beam bends in the x-y plane (thickness along x); the
  reference is the tip's ``ux``. In contact its frequency is the clamped cantilever's
  (:func:`jointnet.paper.beams.cantilever_frequency`); ``eps_ref = theta0 L``.
- **Configuration 2**: a beam along x fixed at both ends with a pin joint between two
  halves; the pin (axis z) has the half clearance ``eps = (hole - pin) / 2`` on the
  transverse translation ``u2`` (y) and turns freely (``r3``). The pin sits off centre
  so that the two halves (cantilevers while the joint floats) have different
  frequencies ``f_a != f_b`` (Eq. 28). The reference is the pin node's ``uy`` on the
  left half, the longer one (0.55 L): its cantilever mode is the noncontact mode that
  continues the contact mode, so the reference moves in it.

``[analysis] amplitude`` is the configuration's initial peak; ``amplitude_floor`` stops
the decay when the overshoot beyond the tip clearance (``theta0 L`` for the
small-clearance joint; 0 for the constricted one, rigid in the FE model) falls below
``a_floor_fraction`` of its start. Fig. 13 of the paper, with the real dimensions, is
missing.
"""

# ruff: noqa: E741  (l is the paper's symbol)
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from jointnet.builders._write import line_mesh, toml_text, write_structure
from jointnet.errors import InputError
from jointnet.paper.configurations import Config1, Config2

__all__ = ["DEFAULT_ELEMENTS", "fe_model", "write_fe_model", "load_fe_model", "peak_floor"]

#: Beam elements of the FE models unless told (over the cantilever; over the whole beam).
DEFAULT_ELEMENTS = 40


def peak_floor(cfg: Config1 | Config2) -> float:
    """``[analysis] amplitude_floor`` of the FE model (m): the peak below which it stops.

    Examples
    --------
    >>> round(peak_floor(Config1(theta0=0.02)), 6)  # eps 10 mm + 1 % of the 30-mm overshoot
    0.0103
    """
    if isinstance(cfg, Config2):
        return float(cfg.a_floor_fraction * cfg.peak)
    eps = cfg.clearance() if cfg.root == "small_clearance" else 0.0
    return eps + cfg.a_floor_fraction * (cfg.initial_peak() - eps)


def _beam_doc(
    E: float,
    nu: float,
    rho: float,
    width: float,
    thickness: float,
    name: str,
    orientation: list[float],
) -> dict[str, Any]:
    return {
        "mesh": {"file": f"{name}.msh", "length_unit": "m"},
        "materials": {"al": {"E": E, "nu": nu, "rho": rho}},
        "sections": {
            "beam": {
                "material": "al",
                "shape": "rectangle",
                # width along the local y axis (= the vibration direction), height along z
                "width": thickness,
                "height": width,
                "orientation": orientation,
            }
        },
    }


def _elements(elements: int, least: int) -> int:
    if isinstance(elements, bool) or int(elements) != elements or int(elements) < least:
        raise InputError(f"must be an integer >= {least}, got {elements!r}", item="elements")
    return int(elements)


def _config1_model(cfg: Config1, elements: int, name: str) -> tuple[Any, str]:
    beam = cfg.beam
    k = _elements(elements, 1)
    pts = np.zeros((k + 1, 3))
    pts[:, 1] = np.linspace(0.0, beam.length, k + 1)
    cells = np.column_stack([np.arange(k), np.arange(1, k + 1)])
    mesh = line_mesh(pts, {"beam": cells}, {"clamp": [0], "root": [0]})

    # y up, pin along z: joint frame e1 = y (along the beam), e2 = -x, e3 = z.
    joint: dict[str, Any] = {"type": cfg.root, "axis": [0.0, 0.0, 1.0]}
    theta0 = cfg.clearance() / beam.length
    if cfg.root == "small_clearance":
        joint["theta0"] = float(theta0)
        joint["k0"] = 0.0
    else:
        if not cfg.n > 0.0:
            raise InputError(f"must be > 0 for the FE model, got {cfg.n!r}", item="n")
        joint["n"] = float(cfg.n)
    joint.update(mu=cfg.mu, b=cfg.b, h=cfg.h, l=cfg.l, E=cfg.joint_E)
    if cfg.gravity > 0:
        joint["d"] = float(cfg.d)
    doc = {
        "title": f"paper configuration 1: cantilever on a {cfg.root.replace('_', '-')} root joint",
        **_beam_doc(beam.E, beam.nu, beam.rho, beam.width, beam.thickness, name, [1.0, 0.0, 0.0]),
        "supports": {"clamp": {"nodes": "clamp", "fix": "all", "joint_nodes": "ground"}},
        "joints": {"root": joint},
        "analysis": {
            "modes": 4,
            "reference": {"node": k + 1, "direction": "ux"},
            "amplitude": cfg.initial_peak(),
            "amplitude_floor": peak_floor(cfg),
            "delta_sl": float(cfg.delta_sl),
        },
    }
    if cfg.gravity > 0:
        doc["analysis"]["gravity"] = [0.0, -float(cfg.gravity), 0.0]
    what = f"theta0 = {theta0:g} rad" if cfg.root == "small_clearance" else f"n = {cfg.n:g} Pa"
    comment = (
        f"Yoshida's configuration 1: vertical aluminium cantilever, L = {beam.length:g} m,"
        f" {beam.width * 1e3:g} x {beam.thickness * 1e3:g} mm,\n"
        f"root joint {cfg.root} ({what}). Written by jointnet.paper.models; SI units."
    )
    return mesh, toml_text(doc, comment)


def _config2_model(cfg: Config2, elements: int, name: str) -> tuple[Any, str]:
    k = _elements(elements, 2)
    k_left = min(max(1, int(round(k * cfg.pin_position))), k - 1)
    x_pin = cfg.pin_position * cfg.length
    x = np.r_[
        np.linspace(0.0, x_pin, k_left + 1), np.linspace(x_pin, cfg.length, k - k_left + 1)[1:]
    ]
    pts = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    cells = np.column_stack([np.arange(k), np.arange(1, k + 1)])
    mesh = line_mesh(pts, {"beam": cells}, {"ends": [0, k], "pin": [k_left]})
    pin_d = cfg.hole_diameter - 2 * cfg.eps
    doc = {
        "title": "paper configuration 2: fixed-fixed beam with a pin joint",
        **_beam_doc(cfg.E, cfg.nu, cfg.rho, cfg.width, cfg.thickness, name, [0.0, 1.0, 0.0]),
        "supports": {"ends": {"nodes": "ends", "fix": "all"}},
        "joints": {
            "pin": {
                "type": "clearance",
                "axis": [0.0, 0.0, 1.0],
                "clearance_dofs": ["u2"],
                "hole_diameter": float(cfg.hole_diameter),
                "pin_diameter": float(pin_d),
                "e": float(cfg.restitution),
            }
        },
        "analysis": {
            "modes": 4,
            "reference": {"node": k_left + 1, "direction": "uy"},
            "amplitude": float(cfg.peak),
            "amplitude_floor": peak_floor(cfg),
            "delta_sl": float(cfg.delta_sl),
        },
    }
    comment = (
        f"Yoshida's configuration 2: aluminium beam fixed at both ends, L = {cfg.length:g} m,"
        f" pin at x = {x_pin:g} m;\nhole {cfg.hole_diameter * 1e3:g} mm, pin"
        f" {pin_d * 1e3:g} mm (eps = {cfg.eps * 1e3:g} mm). Written by jointnet.paper.models."
    )
    return mesh, toml_text(doc, comment)


def fe_model(
    cfg: Config1 | Config2 | None = None,
    *,
    elements: int = DEFAULT_ELEMENTS,
    name: str | None = None,
) -> tuple[Any, str]:
    """Mesh and model-file text of a paper configuration (module notes).

    Parameters
    ----------
    cfg : Config1 or Config2, optional
        Default ``Config1()`` (the small-clearance root joint).
    elements : int
        Beam elements: along the cantilever (configuration 1, >= 1) or over the whole
        beam, split between the halves by length (configuration 2, >= 2).
    name : str, optional
        Stem of the mesh file the model file names (default ``config1`` / ``config2``).

    Returns
    -------
    mesh : meshio.Mesh
        Configuration 1: nodes 1..elements+1 from the root (y = 0) to the tip (y = L);
        line cells in ``beam``; the root node in ``clamp`` (the support) and ``root``
        (the joint). Configuration 2: nodes from x = 0 to x = L, line cells in ``beam``,
        the two ends in ``ends``, the pin node in ``pin`` (split by the loader: the left
        half keeps it).
    toml : str

    Examples
    --------
    >>> mesh, toml = fe_model(Config1(), elements=4)
    >>> mesh.points.shape, 'type = "small_clearance"' in toml
    ((5, 3), True)
    >>> mesh, toml = fe_model(Config2(), elements=10)
    >>> 'clearance_dofs = ["u2"]' in toml
    True
    """
    cfg = Config1() if cfg is None else cfg
    if isinstance(cfg, Config1):
        return _config1_model(cfg, elements, name or "config1")
    if isinstance(cfg, Config2):
        return _config2_model(cfg, elements, name or "config2")
    raise InputError("must be a Config1 or Config2 of jointnet.paper", item="cfg")


def write_fe_model(
    cfg: Config1 | Config2 | None = None,
    directory: str | Path = ".",
    *,
    elements: int = DEFAULT_ELEMENTS,
    name: str | None = None,
) -> tuple[Path, Path]:
    """Write ``<name>.toml`` and ``<name>.msh`` of :func:`fe_model` into ``directory``.

    Returns
    -------
    (model_path, mesh_path) : tuple of Path
    """
    cfg = Config1() if cfg is None else cfg
    stem = name or ("config2" if isinstance(cfg, Config2) else "config1")
    mesh, toml = fe_model(cfg, elements=elements, name=stem)
    return write_structure(mesh, toml, directory, stem)


def load_fe_model(
    cfg: Config1 | Config2 | None = None, *, elements: int = DEFAULT_ELEMENTS
) -> Any:
    """The :class:`jointnet.model.Model` of :func:`fe_model`, loaded as a user's file is.

    The mesh and model file are written into a temporary folder, read by
    :func:`jointnet.io.load` and removed; nothing stays on disk.

    Examples
    --------
    >>> m = load_fe_model(Config1(), elements=4)
    >>> m.nodes.shape[0], m.joint_types["root"].kind  # the split root: ground + 5 nodes
    (6, 'small_clearance')
    """
    import tempfile

    from jointnet.io import load

    with tempfile.TemporaryDirectory() as tmp:
        model_path, _ = write_fe_model(cfg, tmp, elements=elements)
        return load(model_path)
