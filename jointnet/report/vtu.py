"""Mode shapes as VTK unstructured grids (``.vtu``) for ParaView, via meshio.

One file holds all modes: the mesh once, and per mode two point-data vectors,
``mode_01`` (displacement, m per unit reference) and ``mode_01_rotation`` (rad per unit
reference). In ParaView, *Warp By Vector* on ``mode_01`` shows the shape; the field data
``freq_hz`` lists the frequencies. A file per mode would repeat the mesh for nothing:
ParaView switches arrays within one file.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._atomic import atomic_path

__all__ = ["mode_mesh", "write_modes_vtu", "write_meshio"]


def write_meshio(path: str | os.PathLike[str], mesh: Any, **kwargs: Any) -> Path:
    """Write a meshio mesh atomically: to a temporary name in the same folder, then rename.

    meshio's writers take a file name (they pick the format from it or ``file_format``),
    not a file object, so it writes to :func:`jointnet._atomic.atomic_path`.

    Parameters
    ----------
    path : str or PathLike
        Target file.
    mesh : meshio.Mesh
    **kwargs
        Passed to ``meshio.write`` (``file_format``, ``binary``, ...).

    Returns
    -------
    Path
    """
    import meshio

    target = Path(path)
    # the temporary name keeps the suffix: meshio chooses the format by it
    with atomic_path(target, suffix=target.suffix) as tmp:
        meshio.write(tmp, mesh, **kwargs)
    return target


def mode_mesh(
    nodes: np.ndarray,
    elements: np.ndarray,
    shapes: np.ndarray,
    freq_hz: np.ndarray,
    element_section: np.ndarray | None = None,
) -> Any:
    """A meshio mesh of line cells carrying every mode shape as point data.

    Parameters
    ----------
    nodes : ndarray, shape (n_nodes, 3)
        Coordinates, m.
    elements : ndarray of int, shape (n_elem, 2)
        Node-index pairs.
    shapes : ndarray, shape (n_nodes, 6, m)
        Full mode shapes (``jointnet.modes.shapes_full``): m and rad per unit reference.
    freq_hz : ndarray, shape (m,)
        Frequencies, Hz.
    element_section : ndarray of int, shape (n_elem,), optional
        Section index per element, written as cell data ``section``.

    Returns
    -------
    meshio.Mesh

    Examples
    --------
    >>> m = mode_mesh(np.zeros((2, 3)), np.array([[0, 1]]), np.ones((2, 6, 1)), np.array([5.0]))
    >>> sorted(m.point_data)
    ['mode_01', 'mode_01_rotation']
    """
    import meshio

    shapes = np.asarray(shapes, float)
    point_data = {}
    for i in range(shapes.shape[2]):
        point_data[f"mode_{i + 1:02d}"] = np.ascontiguousarray(shapes[:, :3, i])
        point_data[f"mode_{i + 1:02d}_rotation"] = np.ascontiguousarray(shapes[:, 3:, i])
    cell_data = {}
    if element_section is not None:
        cell_data["section"] = [np.asarray(element_section, np.int32)]
    return meshio.Mesh(
        np.asarray(nodes, float),
        [("line", np.asarray(elements, np.int64))],
        point_data=point_data,
        cell_data=cell_data,
        field_data={"freq_hz": np.asarray(freq_hz, float)},
    )


def write_modes_vtu(path: str | os.PathLike[str], modes: Any) -> Path:
    """Write all modes of a :class:`jointnet.modes.Modes` to one ``.vtu`` file.

    Parameters
    ----------
    path : str or PathLike
        Target ``.vtu`` file.
    modes : jointnet.modes.Modes

    Returns
    -------
    Path
    """
    from jointnet.modes import shapes_full

    model = modes.system.model
    mesh = mode_mesh(
        model.nodes, model.elements, shapes_full(modes), modes.freq_hz, model.element_section
    )
    return write_meshio(path, mesh, file_format="vtu")
