"""The paper's two test configurations as FE models (Yoshida, Sec. III, Figs. 12-13).

- **Configuration 1**: a vertical aluminium cantilever (y up: along +y, gravity -y)
  whose root is the joint: the root node is clamped and tagged with the joint, so the
  loader splits it into the ground and the beam's first node, joined by a
  ``small_clearance`` joint (rotation clearance ``theta0`` about the pin axis z, the
  rest rigid, ``k0 = 0``: floating, the beam is a rigid pendulum, ``f0 = 0``) or a
  ``constricted`` joint (all rigid; friction from the prestress ``n``, Eq. 23). The
  pin axis is z and the beam bends in the x-y plane (thickness along x); the
  reference is the tip's ``ux``.
  In contact its frequency is the clamped cantilever's,
  ``f1 = (1.8751^2 / 2 pi) sqrt(E I / (rho A L^4))``; ``eps_ref = theta0 L``.
- **Configuration 2**: a beam along x fixed at both ends with a pin joint between two
  halves; the pin (axis z) has the half clearance ``eps = (hole - pin) / 2`` on the
  transverse translation ``u2`` (y) and turns freely (``r3``). The pin sits off centre
  so that the two halves (cantilevers while the joint floats) have different
  frequencies ``f_a != f_b`` (Eq. 28). The reference is the pin node's ``uy`` on the
  left half, the longer one (0.55 L): its cantilever mode is the noncontact mode that
  continues the contact mode, so the reference moves in it.

The dimensions and joint parameters are those of the single-joint examples of
:mod:`jointnet.examples.paper` (so that the FE prediction can be checked against the
single-joint one): the defaults below are the same numbers (a test keeps them equal),
and :func:`from_single_joint` turns any ``Config1`` / ``Config2`` of that module into the
spec of the same structure. Fig. 13 of the paper, with the real dimensions, is missing.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from jointnet.builders._write import check_positive, line_mesh, toml_text, write_structure
from jointnet.errors import InputError

__all__ = [
    "Config1Spec",
    "Config2Spec",
    "configuration_1",
    "configuration_2",
    "write_configuration_1",
    "write_configuration_2",
    "cantilever_frequency",
    "from_single_joint",
]

#: First root of 1 + cos(x) cosh(x) = 0 (clamped-free beam).
BETA1 = 1.8751040687119611


def cantilever_frequency(E: float, I: float, rho: float, A: float, L: float) -> float:  # noqa: E741
    """First bending frequency of a clamped-free Euler-Bernoulli beam, Hz.

    .. math::

        f_1 = \\frac{\\beta_1^2}{2\\pi} \\sqrt{\\frac{E I}{\\rho A L^4}}, \\quad
        \\beta_1 = 1.87510

    Parameters
    ----------
    E : float
        Pa.
    I : float
        Second moment of area about the bending axis, m^4.
    rho : float
        kg/m^3.
    A : float
        m^2.
    L : float
        m.

    Examples
    --------
    >>> round(cantilever_frequency(71e9, 0.02 * 0.002**3 / 12, 2700.0, 0.02 * 0.002, 0.5), 3)
    6.627
    """
    return BETA1**2 / (2 * np.pi) * float(np.sqrt(E * I / (rho * A * L**4)))


@dataclass(frozen=True)
class Config1Spec:
    """The paper's configuration 1 (SI units).

    Attributes
    ----------
    root : str
        ``"small_clearance"`` or ``"constricted"``.
    length : float
        Beam length L, m.
    width : float
        Beam width along the pin axis (z), m.
    thickness : float
        Beam thickness along the bending direction (x), m.
    E, nu, rho : float
        Aluminium: Pa, -, kg/m^3 (E = 71,000 N/mm^2 as in the paper).
    elements : int
        Beam elements along the length.
    theta0 : float
        Rotating-free angle of the small-clearance joint, rad (0.02 or 0.01 in the paper).
    n : float
        Constricting stress of the constricted joint, Pa (0.75e6 or 1.25e6 in the paper).
        Default 1.25e6.
    mu, b, h, l, joint_E, d : float
        Joint friction coefficient (-), width, height, length (m), Young's modulus (Pa)
        and the length d from the rotation centre to the contact point (m, Eq. 37).
    gravity : float
        Acceleration along -y, m/s^2 (0: none).
    amplitude : float or None
        Initial peak of the tip displacement, m; None: 20 mm for the constricted joint,
        ``theta0 L + 30 mm`` for the small-clearance one (as :mod:`jointnet.examples.paper`).
    delta_sl : float
        Structural logarithmic decrement (0.01 in the paper).
    a_floor_fraction : float
        ``[analysis] amplitude_floor``: stop when the overshoot beyond the tip clearance
        (``theta0 L``; 0 for the constricted joint, rigid in the FE model) falls below
        this fraction of its start.
    """

    root: str = "small_clearance"
    length: float = 0.5
    width: float = 0.02
    thickness: float = 0.002
    E: float = 71e9
    nu: float = 0.33
    rho: float = 2700.0
    elements: int = 40
    theta0: float = 0.02
    n: float = 1.25e6
    mu: float = 0.3
    b: float = 0.02
    h: float = 0.002
    l: float = 0.01  # noqa: E741
    joint_E: float = 71e9
    d: float = 0.01
    gravity: float = 9.80665
    amplitude: float | None = None
    delta_sl: float = 0.01
    a_floor_fraction: float = 0.01

    def peak(self) -> float:
        """Initial peak of the tip displacement, m (``amplitude`` or its default)."""
        if self.amplitude is not None:
            return float(self.amplitude)
        return 0.02 if self.root == "constricted" else self.theta0 * self.length + 0.03

    def peak_floor(self) -> float:
        """Peak of the tip displacement below which the decay stops, m."""
        eps = self.theta0 * self.length if self.root == "small_clearance" else 0.0
        return eps + self.a_floor_fraction * (self.peak() - eps)


@dataclass(frozen=True)
class Config2Spec:
    """The paper's configuration 2 (SI units).

    Attributes
    ----------
    length : float
        Total length between the fixed ends, m.
    pin_position : float
        Position of the pin as a fraction of ``length`` from the left end (0.5: centre;
        off centre so that ``f_a != f_b``; above 0.5 the reference half is the longer).
    width : float
        Beam width along the pin axis (z), m.
    thickness : float
        Beam thickness along the vibration direction (y), m.
    E, nu, rho : float
    elements : int
        Beam elements over the whole length (split between the halves by length).
    hole_diameter : float
        m (8 mm in the paper).
    eps : float
        Half clearance, m: the pin diameter is ``hole_diameter - 2 eps`` (1.0 mm: 6-mm
        pin, 0.5 mm: 7-mm pin).
    restitution : float
        Coefficient of restitution e.
    amplitude : float
        Initial peak of the reference displacement, m (the single-joint example's peak
        of the tips' mass centre; here the pin node of the left half).
    delta_sl : float
        Structural logarithmic decrement.
    a_floor_fraction : float
        ``[analysis] amplitude_floor`` as a fraction of ``amplitude``.
    """

    length: float = 1.0
    pin_position: float = 0.55
    width: float = 0.02
    thickness: float = 0.003
    E: float = 71e9
    nu: float = 0.33
    rho: float = 2700.0
    elements: int = 40
    hole_diameter: float = 8e-3
    eps: float = 1e-3
    restitution: float = 0.0
    amplitude: float = 0.02
    delta_sl: float = 0.01
    a_floor_fraction: float = 0.02


def from_single_joint(cfg: Any, elements: int | None = None) -> Config1Spec | Config2Spec:
    """The FE spec of a single-joint example of :mod:`jointnet.examples.paper`.

    Parameters
    ----------
    cfg : jointnet.examples.paper.Config1 or Config2
    elements : int, optional
        Beam elements (default: the spec's).

    Returns
    -------
    Config1Spec or Config2Spec
        Same beam, joint and analysis numbers; the initial peak is the example's.

    Examples
    --------
    >>> from jointnet.examples.paper import Config1
    >>> round(from_single_joint(Config1(theta0=0.01)).peak(), 6)
    0.035
    """
    from jointnet.examples.paper import Config1, Config2

    extra = {} if elements is None else {"elements": int(elements)}
    if isinstance(cfg, Config1):
        beam = cfg.beam
        return Config1Spec(
            root=cfg.root, length=beam.length, width=beam.width, thickness=beam.thickness,
            E=beam.E, rho=beam.rho, theta0=cfg.theta0, n=cfg.n, mu=cfg.mu, b=cfg.b, h=cfg.h,
            l=cfg.l, joint_E=cfg.joint_E, d=cfg.d, gravity=cfg.gravity, amplitude=cfg.peak,
            delta_sl=cfg.delta_sl, a_floor_fraction=cfg.a_floor_fraction, **extra,
        )  # fmt: skip
    if isinstance(cfg, Config2):
        hole = Config2Spec().hole_diameter
        return Config2Spec(
            length=cfg.length, pin_position=cfg.pin_position, width=cfg.width,
            thickness=cfg.thickness, E=cfg.E, rho=cfg.rho, hole_diameter=hole, eps=cfg.eps,
            restitution=cfg.restitution, amplitude=cfg.peak, delta_sl=cfg.delta_sl,
            a_floor_fraction=cfg.a_floor_fraction, **extra,
        )  # fmt: skip
    raise InputError("must be a Config1 or Config2 of jointnet.examples.paper", item="cfg")


def _beam_doc(spec: Any, name: str, orientation: list[float]) -> dict[str, Any]:
    return {
        "mesh": {"file": f"{name}.msh", "length_unit": "m"},
        "materials": {"al": {"E": spec.E, "nu": spec.nu, "rho": spec.rho}},
        "sections": {
            "beam": {
                "material": "al",
                "shape": "rectangle",
                # width along the local y axis (= the vibration direction), height along z
                "width": spec.thickness,
                "height": spec.width,
                "orientation": orientation,
            }
        },
    }


def configuration_1(spec: Config1Spec | None = None, name: str = "config1") -> tuple[Any, str]:
    """Mesh and model-file text of the paper's configuration 1 (module notes).

    Parameters
    ----------
    spec : Config1Spec, optional
    name : str
        Stem of the mesh file the model file names.

    Returns
    -------
    mesh : meshio.Mesh
        Nodes 1..elements+1 from the root (y = 0) to the tip (y = L); line cells in
        ``beam``; the root node in ``clamp`` (the support) and ``root`` (the joint).
    toml : str

    Examples
    --------
    >>> mesh, toml = configuration_1(Config1Spec(elements=4))
    >>> mesh.points.shape, 'type = "small_clearance"' in toml
    ((5, 3), True)
    """
    spec = Config1Spec() if spec is None else spec
    if spec.root not in ("small_clearance", "constricted"):
        raise InputError(f"must be small_clearance or constricted, got {spec.root!r}", item="root")
    check_positive(spec, ("length", "width", "thickness", "E", "rho", "b", "h", "l", "joint_E"))
    check_positive(spec, ("theta0",) if spec.root == "small_clearance" else ("n",))
    if int(spec.elements) < 1:
        raise InputError("must be at least 1", item="elements")
    k = int(spec.elements)
    pts = np.zeros((k + 1, 3))
    pts[:, 1] = np.linspace(0.0, spec.length, k + 1)
    cells = np.column_stack([np.arange(k), np.arange(1, k + 1)])
    mesh = line_mesh(pts, {"beam": cells}, {"clamp": [0], "root": [0]})

    # y up, pin along z: joint frame e1 = y (along the beam), e2 = -x, e3 = z.
    joint: dict[str, Any] = {"type": spec.root, "axis": [0.0, 0.0, 1.0]}
    if spec.root == "small_clearance":
        joint["theta0"] = float(spec.theta0)
        joint["k0"] = 0.0
    else:
        joint["n"] = float(spec.n)
    joint.update(mu=spec.mu, b=spec.b, h=spec.h, l=spec.l, E=spec.joint_E)
    if spec.gravity > 0:
        joint["d"] = float(spec.d)
    doc = {
        "title": f"paper configuration 1: cantilever on a {spec.root.replace('_', '-')} root joint",
        **_beam_doc(spec, name, [1.0, 0.0, 0.0]),
        "supports": {"clamp": {"nodes": "clamp", "fix": "all", "joint_nodes": "ground"}},
        "joints": {"root": joint},
        "analysis": {
            "modes": 4,
            "reference": {"node": k + 1, "direction": "ux"},
            "amplitude": spec.peak(),
            "amplitude_floor": spec.peak_floor(),
            "delta_sl": float(spec.delta_sl),
        },
    }
    if spec.gravity > 0:
        doc["analysis"]["gravity"] = [0.0, -float(spec.gravity), 0.0]
    what = (
        f"theta0 = {spec.theta0:g} rad" if spec.root == "small_clearance" else f"n = {spec.n:g} Pa"
    )
    comment = (
        f"Yoshida's configuration 1: vertical aluminium cantilever, L = {spec.length:g} m,"
        f" {spec.width * 1e3:g} x {spec.thickness * 1e3:g} mm,\n"
        f"root joint {spec.root} ({what}). Written by jointnet.builders.paper; SI units."
    )
    return mesh, toml_text(doc, comment)


def configuration_2(spec: Config2Spec | None = None, name: str = "config2") -> tuple[Any, str]:
    """Mesh and model-file text of the paper's configuration 2 (module notes).

    Parameters
    ----------
    spec : Config2Spec, optional
    name : str

    Returns
    -------
    mesh : meshio.Mesh
        Nodes from x = 0 to x = L, line cells in ``beam``, the two ends in ``ends``, the
        pin node in ``pin`` (split by the loader: the left half keeps it).
    toml : str

    Examples
    --------
    >>> mesh, toml = configuration_2(Config2Spec(elements=10))
    >>> 'clearance_dofs = ["u2"]' in toml
    True
    """
    spec = Config2Spec() if spec is None else spec
    check_positive(spec, ("length", "width", "thickness", "E", "rho", "hole_diameter", "eps"))
    if not 0 < spec.pin_position < 1:
        raise InputError("must be between 0 and 1", item="pin_position")
    if not 2 * spec.eps < spec.hole_diameter:
        raise InputError("must be smaller than hole_diameter / 2", item="eps")
    if int(spec.elements) < 2:
        raise InputError("must be at least 2", item="elements")
    k = int(spec.elements)
    k_left = min(max(1, int(round(k * spec.pin_position))), k - 1)
    x_pin = spec.pin_position * spec.length
    x = np.r_[
        np.linspace(0.0, x_pin, k_left + 1), np.linspace(x_pin, spec.length, k - k_left + 1)[1:]
    ]
    pts = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    cells = np.column_stack([np.arange(k), np.arange(1, k + 1)])
    mesh = line_mesh(pts, {"beam": cells}, {"ends": [0, k], "pin": [k_left]})
    pin_d = spec.hole_diameter - 2 * spec.eps
    doc = {
        "title": "paper configuration 2: fixed-fixed beam with a pin joint",
        **_beam_doc(spec, name, [0.0, 1.0, 0.0]),
        "supports": {"ends": {"nodes": "ends", "fix": "all"}},
        "joints": {
            "pin": {
                "type": "clearance",
                "axis": [0.0, 0.0, 1.0],
                "clearance_dofs": ["u2"],
                "hole_diameter": float(spec.hole_diameter),
                "pin_diameter": float(pin_d),
                "e": float(spec.restitution),
            }
        },
        "analysis": {
            "modes": 4,
            "reference": {"node": k_left + 1, "direction": "uy"},
            "amplitude": float(spec.amplitude),
            "amplitude_floor": float(spec.a_floor_fraction * spec.amplitude),
            "delta_sl": float(spec.delta_sl),
        },
    }
    comment = (
        f"Yoshida's configuration 2: aluminium beam fixed at both ends, L = {spec.length:g} m,"
        f" pin at x = {x_pin:g} m;\nhole {spec.hole_diameter * 1e3:g} mm, pin"
        f" {pin_d * 1e3:g} mm (eps = {spec.eps * 1e3:g} mm). Written by jointnet.builders.paper."
    )
    return mesh, toml_text(doc, comment)


def write_configuration_1(
    spec: Config1Spec | None = None, directory: str | Path = ".", name: str = "config1"
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` and ``<name>.toml`` of :func:`configuration_1`."""
    mesh, toml = configuration_1(spec, name)
    return write_structure(mesh, toml, directory, name)


def write_configuration_2(
    spec: Config2Spec | None = None, directory: str | Path = ".", name: str = "config2"
) -> tuple[Path, Path]:
    """Write ``<name>.msh`` and ``<name>.toml`` of :func:`configuration_2`."""
    mesh, toml = configuration_2(spec, name)
    return write_structure(mesh, toml, directory, name)
