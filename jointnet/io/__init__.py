"""Input: the TOML model file, meshes through meshio, and :func:`load`.

``load(path)`` reads a model file and the mesh it names and returns a validated
:class:`jointnet.model.Model`; every problem is an :class:`jointnet.errors.InputError`
naming the file, the item and what is wrong.
"""

from jointnet.io.load import build_model, load
from jointnet.io.mesh import MeshData, read_mesh
from jointnet.io.model_file import ModelSettings, read_model_file

__all__ = ["load", "build_model", "read_mesh", "MeshData", "read_model_file", "ModelSettings"]
