"""Cross-check against an independent FE program: OpenSees on the same mesh file.

A 10-bay square truss mast of aluminium tubes with frame connections and a clamped base
is written by :mod:`jointnet.builders.mast`. OpenSees (``openseespy``) reads the same
``.msh`` through meshio and the same model TOML through ``tomllib`` (section properties
computed here, independently of jointnet's loader), builds ``elasticBeamColumn``
elements with consistent mass (``-cMass``) and the same orientation vectors, and solves
its first six modes. jointnet must agree to 1e-4 relative in all six frequencies.

The test runs when ``openseespy`` imports (it needs the system BLAS/LAPACK:
``apt-get install libblas3 liblapack3``); it skips otherwise, except when the
environment variable ``CI`` is set, where a missing OpenSees is a failure.
"""

from __future__ import annotations

import math
import os
import tomllib
from pathlib import Path

import numpy as np
import pytest


def _import_opensees():
    try:
        import openseespy.opensees as ops
    except Exception as exc:  # ImportError, or OSError for a missing libblas.so.3
        if os.environ.get("CI"):
            pytest.fail(f"OpenSees is required in CI but does not import: {exc!r}")
        pytest.skip(f"openseespy does not import: {exc!r}")
    return ops


def tube_properties(outer_diameter: float, wall: float) -> dict[str, float]:
    """Area, second moments and torsion constant of a round tube (m^2, m^4)."""
    d_in = outer_diameter - 2 * wall
    area = math.pi / 4 * (outer_diameter**2 - d_in**2)
    inertia = math.pi / 64 * (outer_diameter**4 - d_in**4)
    return {"A": area, "Iy": inertia, "Iz": inertia, "J": 2 * inertia}


def read_for_opensees(model_path: Path) -> dict:
    """Nodes, elements with section properties, and clamped nodes from the files alone."""
    import meshio

    settings = tomllib.loads(model_path.read_text())
    mesh = meshio.read(model_path.parent / settings["mesh"]["file"])
    names = {int(tag): name for name, (tag, _dim) in mesh.field_data.items()}
    elements, section_of, fixed = [], [], set()
    for block, phys in zip(mesh.cells, mesh.cell_data["gmsh:physical"], strict=True):
        for cell, tag in zip(block.data, phys, strict=True):
            name = names[int(tag)]
            if block.type == "line":
                elements.append(cell)
                section_of.append(name)
            elif block.type == "vertex" and name == settings["supports"]["base"]["nodes"]:
                fixed.add(int(cell[0]))
    return {
        "settings": settings,
        "nodes": mesh.points,
        "elements": np.array(elements),
        "section": section_of,
        "fixed": sorted(fixed),
    }


def opensees_modes(model_path: Path, n: int = 6, *, timing: dict | None = None) -> np.ndarray:
    """First ``n`` natural frequencies (Hz) of the model by OpenSees.

    ``timing``, if given, receives ``read_s`` (mesh and TOML), ``build_s`` (model
    definition, the analogue of the assembly) and ``eigen_s`` (the eigen solve, which
    assembles and factorises inside).
    """
    import time

    ops = _import_opensees()
    t_read = time.perf_counter()
    data = read_for_opensees(model_path)
    t0 = time.perf_counter()
    st = data["settings"]
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for i, (x, y, z) in enumerate(data["nodes"]):
        ops.node(i + 1, float(x), float(y), float(z))
    for i in data["fixed"]:
        ops.fix(i + 1, 1, 1, 1, 1, 1, 1)
    props = {}
    for name, sec in st["sections"].items():
        mat = st["materials"][sec["material"]]
        p = tube_properties(sec["outer_diameter"], sec["wall"])
        p.update(E=mat["E"], G=mat["E"] / (2 * (1 + mat["nu"])), rho=mat["rho"])
        p["v"] = np.array(sec["orientation"], float)
        props[name] = p
    x = data["nodes"]
    for e, ((a, b), name) in enumerate(zip(data["elements"], data["section"], strict=True)):
        p = props[name]
        ex = x[b] - x[a]
        ex /= np.linalg.norm(ex)
        # The orientation vector fixes local y; OpenSees wants a vector in the local x-z plane.
        vecxz = np.cross(ex, p["v"])
        ops.geomTransf("Linear", e + 1, *map(float, vecxz))
        ops.element(
            "elasticBeamColumn", e + 1, int(a) + 1, int(b) + 1,
            p["A"], p["E"], p["G"], p["J"], p["Iy"], p["Iz"], e + 1,
            "-mass", p["rho"] * p["A"], "-cMass",
        )  # fmt: skip
    t1 = time.perf_counter()
    lam = np.array(ops.eigen("-genBandArpack", n))
    t2 = time.perf_counter()
    ops.wipe()
    if timing is not None:
        timing.update(read_s=t0 - t_read, build_s=t1 - t0, eigen_s=t2 - t1)
    return np.sqrt(lam) / (2 * np.pi)


@pytest.fixture(scope="module")
def mast10(tmp_path_factory):
    from jointnet.builders import MastSpec, write_mast

    model_path, _ = write_mast(
        MastSpec(bays=10, elements_per_member=4), tmp_path_factory.mktemp("mast10")
    )
    return model_path


def test_mast_frequencies_agree_with_opensees(mast10):
    _import_opensees()
    from jointnet import load
    from jointnet.modes import solve_modes

    f_ops = opensees_modes(mast10, 6)
    modes = solve_modes(load(mast10), 6)
    assert all(k == "elastic" for k in modes.kind)
    # Same element (Euler-Bernoulli, consistent mass with torsional inertia rho*J, no rotary
    # inertia) on the same mesh: only the eigensolvers' round-off differs, far below 1e-4.
    np.testing.assert_allclose(modes.freq_hz, f_ops, rtol=1e-4)
