"""Test fixtures: small jointed frame models built in memory (tests and benchmarks only).

Not part of the package (they moved here from ``jointnet/reduction/_examples.py``):
the tests import them as ``from frames import truss_mast`` (pytest puts ``tests/`` on
the path), the benchmarks put ``tests/`` on ``sys.path``. They are not the user-facing
builders (:mod:`jointnet.builders` and :mod:`jointnet.paper.models` write model files,
:func:`jointnet.paper.models.load_fe_model` loads one in memory); they make
:class:`jointnet.model.Model` values directly, with clearance joints placed where the
reduction needs to be exercised: longeron hinges and batten-end pins of a
square truss mast, hinges of a hexagonal looped truss module, the paper's
configuration 1 (a cantilever on a small-clearance root joint) and configuration 2
(a clamped-clamped beam with a pin at its centre).
"""

from __future__ import annotations

import numpy as np

from jointnet.model import (
    Analysis,
    Joint,
    JointType,
    Material,
    Model,
    Reference,
    Section,
    Support,
)

__all__ = ["truss_mast", "hex_truss", "configuration_1", "configuration_2", "tube"]

AL = Material("al", 70e9, 26.3e9, 2700.0)
FREE6 = ("rigid",) * 6


def tube(name: str, d: float, t: float, orientation) -> Section:
    """Thin-walled round tube section: outer diameter ``d`` and wall ``t``, m."""
    ro, ri = d / 2, d / 2 - t
    A = np.pi * (ro**2 - ri**2)
    inertia = np.pi * (ro**4 - ri**4) / 4
    return Section(
        name,
        "al",
        "tube",
        A,
        inertia,
        inertia,
        2 * inertia,
        None,
        None,
        np.asarray(orientation, float),
    )


def _frame(axis) -> np.ndarray:
    """Orthonormal joint frame with e3 along ``axis``."""
    e3 = np.asarray(axis, float)
    e3 = e3 / np.linalg.norm(e3)
    trial = np.array([1.0, 0, 0]) if abs(e3[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = np.cross(trial, e3)
    e1 /= np.linalg.norm(e1)
    return np.array([e1, np.cross(e3, e1), e3])


class _Builder:
    """Accumulates nodes, elements and joints."""

    def __init__(self):
        self.nodes: list[np.ndarray] = []
        self.elements: list[tuple[int, int]] = []
        self.esec: list[int] = []
        self.joints: list[Joint] = []

    def node(self, x) -> int:
        self.nodes.append(np.asarray(x, float))
        return len(self.nodes) - 1

    def member(self, a: int, b: int, n_el: int, sec: int) -> list[int]:
        xa, xb = self.nodes[a], self.nodes[b]
        chain = [a] + [self.node(xa + t * (xb - xa)) for t in np.linspace(0, 1, n_el + 1)[1:-1]]
        chain.append(b)
        for p, q in zip(chain[:-1], chain[1:], strict=True):
            self.elements.append((p, q))
            self.esec.append(sec)
        return chain

    def joint(self, name: str, jtype: str, a: int, axis) -> int:
        """A new node coincident with ``a``, joined to it; returns the new node."""
        b = self.node(self.nodes[a])
        self.joints.append(Joint(name, jtype, a, b, _frame(axis)))
        return b

    def model(self, sections, joint_types, supports, reference, modes=6, title="") -> Model:
        nodes = np.array(self.nodes)
        return Model(
            nodes=nodes,
            node_ids=np.arange(1, len(nodes) + 1),
            elements=np.array(self.elements, int).reshape(-1, 2),
            element_section=np.array(self.esec, int),
            sections=tuple(sections),
            materials={"al": AL},
            supports=tuple(supports),
            joint_types=joint_types,
            joints=tuple(self.joints),
            analysis=Analysis(modes=modes, reference=reference),
            title=title,
        )


def _jtype(name, states, clearance=0.0, k0=0.0, contact_stiffness=None) -> JointType:
    clr = np.array([clearance if s == "clearance" else 0.0 for s in states])
    k0v = np.array([k0 if s == "clearance" else 0.0 for s in states])
    return JointType(
        name, "clearance", np.array([0, 0, 1.0]), tuple(states), clr, k0v, contact_stiffness
    )


#: Longeron hinge: rotation about the hinge axis e3 with a rotating-free angle.
HINGE = ("rigid",) * 5 + ("clearance",)
#: Pin in a hole: both translations across the pin (e1, e2) with clearance, free about e3.
PIN = ("clearance", "clearance", "rigid", "rigid", "rigid", "free")


def truss_mast(
    bays: int = 4,
    *,
    n_el: int = 2,
    width: float = 0.5,
    bay: float = 0.5,
    hinges: str = "all",
    batten_pins: bool = True,
    theta0: float = 2e-3,
    eps: float = 2e-4,
    k0: float = 0.0,
    contact_stiffness: float | None = None,
) -> Model:
    """A square truss mast clamped at its base, with clearance joints.

    Every bay has four longerons, four battens at its top and one diagonal per face.
    A longeron hinge sits at the middle of each longeron (``hinges="all"``), of one
    longeron per bay (``"one"``) or nowhere (``"none"``): a rotational clearance
    ``theta0`` (rad) about the horizontal axis tangent to the mast. With
    ``batten_pins``, the first batten of every bay ends in a pin (translational
    clearance ``eps`` m across the vertical pin, free rotation about it).

    Returns
    -------
    Model
        Reference: the tip corner (+w/2, +w/2, H) in x.
    """
    b = _Builder()
    half = width / 2
    corners = np.array([[half, half], [-half, half], [-half, -half], [half, -half]])
    levels = [[b.node([*corners[c], lev * bay]) for c in range(4)] for lev in range(bays + 1)]
    njoint = 0
    for lev in range(bays):
        for c in range(4):
            lo, hi = levels[lev][c], levels[lev + 1][c]
            if hinges == "all" or (hinges == "one" and c == lev % 4):
                mid = b.node(0.5 * (b.nodes[lo] + b.nodes[hi]))
                b.member(lo, mid, max(1, n_el // 2), 0)
                radial = np.array([*corners[c], 0.0])
                axis = np.cross([0, 0, 1.0], radial)
                top = b.joint(f"hinge:{njoint}", "hinge", mid, axis)
                njoint += 1
                b.member(top, hi, max(1, n_el // 2), 0)
            else:
                b.member(lo, hi, n_el, 0)
        for c in range(4):
            p, q = levels[lev + 1][c], levels[lev + 1][(c + 1) % 4]
            if batten_pins and c == 0:
                end = b.joint(f"pin:{njoint}", "pin", q, [0, 0, 1.0])
                njoint += 1
                b.member(p, end, n_el, 1)
            else:
                b.member(p, q, n_el, 1)
            d0, d1 = (levels[lev][c], levels[lev + 1][(c + 1) % 4])
            if lev % 2:
                d0, d1 = levels[lev][(c + 1) % 4], levels[lev + 1][c]
            b.member(d0, d1, n_el, 2)
    sections = (
        tube("longeron", 0.03, 1.5e-3, [1.0, 0.3, 0.0]),
        tube("batten", 0.02, 1e-3, [0, 0, 1.0]),
        tube("diagonal", 0.016, 1e-3, [0, 0, 1.0]),
    )
    types = {
        "hinge": _jtype("hinge", HINGE, theta0, k0, contact_stiffness),
        "pin": _jtype("pin", PIN, eps, k0, contact_stiffness),
    }
    support = Support("base", np.array(levels[0]), (True,) * 6)
    return b.model(sections, types, [support], Reference(levels[-1][0], 0), title="mast")


def hex_truss(
    *,
    n_el: int = 2,
    radius: float = 1.0,
    depth: float = 0.3,
    eps: float = 2e-4,
    theta0: float = 2e-3,
) -> Model:
    """One hexagonal module of a truss antenna: a looped, two-layer truss.

    A top and a bottom hexagon (rings), verticals at the six corners, one diagonal
    per side face and spokes from the top centre; clamped at the bottom centre through
    three bottom spokes. Clearance joints: a hinge (rotation about the ring tangent)
    at the top end of every vertical and a pin (translational clearance across a
    vertical pin) at the outer end of every top spoke.

    Returns
    -------
    Model
        Reference: top corner 0 in z.
    """
    b = _Builder()
    ang = np.arange(6) * np.pi / 3
    ring = np.column_stack([radius * np.cos(ang), radius * np.sin(ang)])
    top = [b.node([*ring[i], depth]) for i in range(6)]
    bot = [b.node([*ring[i], 0.0]) for i in range(6)]
    tc = b.node([0, 0, depth])
    bc = b.node([0, 0, 0.0])
    nj = 0
    for i in range(6):
        k = (i + 1) % 6
        b.member(top[i], top[k], n_el, 0)
        b.member(bot[i], bot[k], n_el, 0)
        tangent = np.array([-np.sin(ang[i]), np.cos(ang[i]), 0.0])
        up = b.joint(f"vhinge:{nj}", "hinge", top[i], tangent)
        nj += 1
        b.member(bot[i], up, n_el, 1)
        b.member(bot[i], top[k], n_el, 1)
        pin = b.joint(f"spin:{nj}", "pin", top[i], [0, 0, 1.0])
        nj += 1
        b.member(tc, pin, n_el, 0)
        if i % 2 == 0:
            b.member(bc, bot[i], n_el, 0)
    b.member(bc, tc, n_el, 1)
    sections = (tube("ring", 0.025, 1.2e-3, [0, 0, 1.0]), tube("post", 0.02, 1e-3, [1.0, 0.2, 0]))
    types = {"hinge": _jtype("hinge", HINGE, theta0), "pin": _jtype("pin", PIN, eps)}
    support = Support("centre", np.array([bc]), (True,) * 6)
    return b.model(sections, types, [support], Reference(top[0], 2), title="hex module")


def configuration_1(
    *, L: float = 0.5, n_el: int = 40, theta0: float = 0.02, d: float = 0.02, t: float = 0.002
) -> Model:
    """The paper's configuration 1: a vertical cantilever on a small-clearance root joint.

    A rectangular aluminium beam of width ``d`` and thickness ``t`` along +z; its root
    node is clamped, the beam's first node is joined to it by a joint whose rotation
    about y (e3) has the rotating-free angle ``theta0`` and ``k0 = 0``; every other
    relative DOF is rigid. The reference is the tip's x displacement (bending about
    the weak axis, in the x-z plane).
    """
    b = _Builder()
    root = b.node([0, 0, 0.0])
    base = b.joint("root", "root", root, [0, 1.0, 0])
    # The pin along -y (e1 = x, e2 = z, e3 = -y): a joint frame that is not a plain
    # permutation of the global axes, so the test also covers the frame rotation.
    frame = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    b.joints[-1] = Joint("root", "root", root, base, frame)
    tip = b.node([0, 0, L])
    b.member(base, tip, n_el, 0)
    A, Iy = d * t, d * t**3 / 12  # weak axis: bending in x (thickness along x)
    Iz = t * d**3 / 12
    J = d * t**3 / 3 * (1 - 0.63 * t / d)
    sec = Section("beam", "al", "rectangle", A, Iy, Iz, J, None, None, np.array([0, 1.0, 0]))
    types = {"root": _jtype("root", HINGE, theta0)}
    support = Support("root", np.array([root]), (True,) * 6)
    return b.model([sec], types, [support], Reference(tip, 0), title="configuration 1")


def configuration_2(
    *, L: float = 1.0, n_el: int = 20, eps: float = 1e-3, d: float = 0.02, t: float = 0.003
) -> Model:
    """The paper's configuration 2: a clamped-clamped beam with a pin joint at its centre.

    Two halves of length ``L / 2`` along x, each clamped at its outer end; at the
    centre, a pin along z joins them: the translation across the pin in y (e2 of the
    joint frame) has the half clearance ``eps``, the rotation about the pin is free,
    everything else rigid. The reference is the centre node's y displacement on the
    left half.
    """
    b = _Builder()
    left = b.node([0, 0, 0.0])
    mid = b.node([L / 2, 0, 0.0])
    right = b.node([L, 0, 0.0])
    b.member(left, mid, n_el // 2, 0)
    mid_b = b.joint("pin", "pin", mid, [0, 0, 1.0])
    b.member(mid_b, right, n_el // 2, 0)
    A, Iz = d * t, d * t**3 / 12  # weak axis: bending in y (thickness along y)
    Iy = t * d**3 / 12
    J = d * t**3 / 3 * (1 - 0.63 * t / d)
    sec = Section("beam", "al", "rectangle", A, Iy, Iz, J, None, None, np.array([0, 1.0, 0]))
    states = ("rigid", "clearance", "rigid", "rigid", "rigid", "free")
    jt = _jtype("pin", states, eps)
    # The frame of _frame([0, 0, 1]) has e1 = y x z... fix it to e1 = x, e2 = y, e3 = z.
    joints = [Joint("pin", "pin", mid, mid_b, np.eye(3))]
    b.joints = joints
    supports = [Support("ends", np.array([left, right]), (True,) * 6)]
    return b.model([sec], {"pin": jt}, supports, Reference(mid, 1), title="configuration 2")
