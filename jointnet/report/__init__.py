"""Writers of results for people and other programs: VTU for ParaView, PNG plots.

Every writer goes through an atomic path (temporary file in the target folder, then
``os.replace``), so an interrupted run never leaves a half-written file.
"""

from jointnet.report.plots import plot_mode_shapes
from jointnet.report.vtu import mode_mesh, write_meshio, write_modes_vtu

__all__ = ["mode_mesh", "plot_mode_shapes", "write_meshio", "write_modes_vtu"]
