"""Parametric structure builders: write a mesh file and a model TOML ready for ``load``.

Each builder is a pure geometry function (spec -> nodes, line cells, tags) plus a
writer that puts the mesh (Gmsh ``.msh`` 4.1 ASCII, laid out as Gmsh does and read back
by meshio) and the model file side by side.

The truss mast (plain frame or deployable with hinges) is :mod:`jointnet.builders.mast`
(its generator ``mast`` is not re-exported here: ``jointnet.builders.mast`` stays the module),
the hexagonal-module antenna :mod:`jointnet.builders.antenna`; the paper's configurations
are :mod:`jointnet.paper.models`, the catalogue of bundled structures
:mod:`jointnet.catalogue`.
"""

from jointnet.builders.mast import (
    MastGeometry,
    MastSpec,
    Tube,
    deployable_mast,
    mast_geometry,
    mast_mass,
    write_mast,
)

__all__ = [
    "MastGeometry",
    "MastSpec",
    "Tube",
    "deployable_mast",
    "mast_geometry",
    "mast_mass",
    "write_mast",
]
