"""Figures of the report modules: ``matplotlib.figure.Figure`` objects, no pyplot.

A ``Figure`` made directly carries its own canvas, so the report modules neither
switch the process-wide backend (``matplotlib.use``) nor register figures with pyplot
(a notebook keeps its inline backend, and nothing has to be closed).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from jointnet._atomic import save_figure

__all__ = ["new_figure", "save_tight"]


def new_figure(figsize: tuple[float, float] = (8.0, 4.5), **kwargs: Any) -> Figure:
    """A new figure of ``figsize`` (inches), not known to pyplot.

    Parameters
    ----------
    figsize : (float, float)
        Width and height, inches.
    **kwargs
        Passed to ``matplotlib.figure.Figure`` (``constrained_layout``, ...).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> new_figure((2.0, 1.0)).get_size_inches().tolist()
    [2.0, 1.0]
    """
    return Figure(figsize=figsize, **kwargs)


def save_tight(fig: Figure, path: str | os.PathLike[str], dpi: int) -> Path:
    """Lay ``fig`` out tightly and write it atomically at ``dpi``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or PathLike
        Output file; the format follows the suffix.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    Path
        The file written.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_tight(new_figure((2.0, 1.0)), Path(d) / "a.png", dpi=50).name
    'a.png'
    """
    fig.tight_layout()
    return save_figure(fig, path, dpi=dpi)
