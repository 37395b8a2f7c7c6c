"""Writers of results for people and other programs: VTU for ParaView, PNG plots.

Every writer goes through an atomic path (temporary file in the target folder, then
``os.replace``), so an interrupted run never leaves a half-written file. Every plot is
also a ``matplotlib.figure.Figure`` from its ``*_figure`` function (docs/plots.md);
:func:`save_figure` writes any figure atomically.
"""

from jointnet._atomic import save_figure
from jointnet.report.plots import mode_shapes_figure, plot_mode_shapes
from jointnet.report.vtu import mode_mesh, write_meshio, write_modes_vtu

__all__ = [
    "mode_mesh",
    "mode_shapes_figure",
    "plot_mode_shapes",
    "save_figure",
    "write_meshio",
    "write_modes_vtu",
]
