"""Writing a finished matplotlib figure, shared by the report modules."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from jointnet._atomic import save_figure


def save_and_close(fig: Any, path: str | os.PathLike[str], dpi: int) -> Path:
    """Lay ``fig`` out tightly, write it atomically at ``dpi`` and close it (also on error).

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
    >>> import tempfile, matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_and_close(plt.figure(), Path(d) / "a.png", dpi=50).name
    'a.png'
    """
    import matplotlib.pyplot as plt

    fig.tight_layout()
    try:
        return save_figure(fig, path, dpi=dpi)
    finally:
        plt.close(fig)
