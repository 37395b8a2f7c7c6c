"""3D plots of mode shapes on a ``matplotlib.figure.Figure`` (no pyplot, no backend change).

- :func:`mode_shapes_figure` -- the figure, for a notebook or further drawing;
- :func:`plot_mode_shapes` -- the same figure written to a file, atomically.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from jointnet._atomic import save_figure
from jointnet.report._figure import new_figure

__all__ = ["mode_shapes_figure", "plot_mode_shapes"]


def _set_equal_axes(ax: Any, points: np.ndarray) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-12)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def mode_shapes_figure(
    nodes: np.ndarray,
    elements: np.ndarray,
    shapes: np.ndarray,
    freq_hz: np.ndarray,
    *,
    max_modes: int = 6,
    scale: float = 0.1,
    titles: list[str] | None = None,
) -> Figure:
    """The first modes: undeformed mesh in grey, deformed shape coloured by |u|.

    One 3D axes per mode, three to a row.

    Parameters
    ----------
    nodes : ndarray, shape (n_nodes, 3)
        Coordinates, m.
    elements : ndarray of int, shape (n_elem, 2)
    shapes : ndarray, shape (n_nodes, 6, m)
        Full mode shapes; only the translations are drawn.
    freq_hz : ndarray, shape (m,)
        Frequencies for the titles, Hz.
    max_modes : int
        Number of modes drawn (the first ones).
    scale : float
        Largest drawn displacement as a fraction of the structure's size.
    titles : list of str, optional
        Extra text per mode appended to the title (e.g. the kind).

    Returns
    -------
    matplotlib.figure.Figure
        Laid out (``tight_layout``), not known to pyplot.
    """
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    nodes = np.asarray(nodes, float)
    elements = np.asarray(elements, int)
    shapes = np.asarray(shapes, float)
    m = min(int(max_modes), shapes.shape[2])
    cols = min(3, max(m, 1))
    rows = max(1, -(-m // cols))
    size = float(np.ptp(nodes, axis=0).max()) or 1.0
    fig = new_figure((4.2 * cols, 4.6 * rows))
    for i in range(m):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        u = shapes[:, :3, i]
        umax = float(np.linalg.norm(u, axis=1).max())
        x = nodes + (scale * size / umax) * u if umax > 0 else nodes
        ax.add_collection3d(Line3DCollection(nodes[elements], colors="0.75", linewidths=0.6))
        mag = np.linalg.norm(u[elements].mean(axis=1), axis=1) / (umax or 1.0)
        deformed = Line3DCollection(x[elements], cmap="viridis", linewidths=1.2)
        deformed.set_array(mag)
        deformed.set_clim(0.0, 1.0)
        ax.add_collection3d(deformed)
        _set_equal_axes(ax, np.concatenate([nodes, x]))
        extra = f"\n{titles[i]}" if titles else ""
        ax.set_title(f"mode {i + 1}: {freq_hz[i]:.4g} Hz{extra}", fontsize=10)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
    fig.tight_layout()
    return fig


def plot_mode_shapes(
    path: str | os.PathLike[str],
    nodes: np.ndarray,
    elements: np.ndarray,
    shapes: np.ndarray,
    freq_hz: np.ndarray,
    **kwargs: Any,
) -> Path:
    """Write :func:`mode_shapes_figure` to ``path`` atomically (110 dpi).

    Parameters
    ----------
    path : str or PathLike
        Target image (format from the suffix, e.g. ``.png``).
    nodes, elements, shapes, freq_hz, **kwargs
        As :func:`mode_shapes_figure` (``max_modes``, ``scale``, ``titles``).

    Returns
    -------
    Path
    """
    return save_figure(
        mode_shapes_figure(nodes, elements, shapes, freq_hz, **kwargs), path, dpi=110
    )
