"""Figures of the report modules: ``matplotlib.figure.Figure`` objects, no pyplot.

A ``Figure`` made directly carries its own canvas, so the report modules neither
switch the process-wide backend (``matplotlib.use``) nor register figures with pyplot
(a notebook keeps its inline backend, and nothing has to be closed). Every plot has a
``*_figure`` function that returns the Figure and a ``plot_*`` writer that saves it
atomically (:func:`jointnet._atomic.save_figure`); docs/plots.md lists them.
"""

from __future__ import annotations

from typing import Any

from matplotlib.figure import Figure

__all__ = ["new_figure"]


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
