"""Parametric structure builders: write a mesh file and a model TOML ready for ``load``.

Each builder is a pure geometry function (spec -> nodes, line cells, tags) plus a
writer that puts the mesh (Gmsh ``.msh`` 4.1 ASCII, laid out as Gmsh does and read back
by meshio) and the model file side by side.
"""

from jointnet.builders.mast import MastGeometry, MastSpec, Tube, mast_geometry, write_mast

__all__ = ["MastGeometry", "MastSpec", "Tube", "mast_geometry", "write_mast"]
