"""The row that reads the analysis' reference DOF off the reduced DOFs.

One helper for the modes (:mod:`jointnet.modes`), the joint modes
(:mod:`jointnet.reduction`) and the time-domain reference (:mod:`jointnet.sim`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from jointnet.errors import InputError
from jointnet.model import Reference

__all__ = ["reference_row"]


def reference_row(system: Any, ref: Reference | None) -> np.ndarray:
    """Row of ``T`` mapping the reduced DOFs ``q`` to the reference DOF, shape (n,), -.

    Zeros when there is no reference (``ref`` None).

    Parameters
    ----------
    system : FESystem
    ref : Reference or None
        Node index and DOF (0-5: ux, uy, uz in m, rx, ry, rz in rad).

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    InputError
        The node index is out of range (item ``analysis.reference``).

    Examples
    --------
    >>> from jointnet.fe import assemble
    >>> from jointnet.paper import Config1, load_fe_model
    >>> s = assemble(load_fe_model(Config1(gravity=0.0), elements=4))
    >>> float(reference_row(s, s.model.analysis.reference).max())
    1.0
    """
    if ref is None:
        return np.zeros(system.n)
    row = 6 * int(ref.node) + int(ref.dof)
    if not 0 <= row < system.T.shape[0]:
        raise InputError(f"node index {ref.node} out of range", item="analysis.reference")
    return np.asarray(system.T[[row], :].toarray()).ravel()
