"""One piece of an event-driven integration, shared by the time-domain references.

A piecewise-linear model is integrated piece by piece: DOP853 from the start of a piece
to its first terminal event (a region boundary, a contact, a separation) or ``t_end``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp


def dop853_piece(
    fun: Callable[[float, np.ndarray], Any],
    t: float,
    t_end: float,
    y: np.ndarray,
    *,
    rtol: float,
    atol: Any,
    events: Sequence[Callable[[float, np.ndarray], float]],
    first_step: float,
) -> Any:
    """Integrate ``y' = fun(t, y)`` with DOP853 from ``t`` to the first terminal event.

    Parameters
    ----------
    fun : callable ``(t, y) -> dy/dt``
    t, t_end : float
        Start of the piece and end of the run, s.
    y : ndarray, shape (n,)
        State at ``t`` (units of the caller's model).
    rtol : float
        Relative tolerance (-).
    atol : float or array_like, shape (n,)
        Absolute tolerance, units of ``y``.
    events : sequence of callable
        ``solve_ivp`` event functions (with ``terminal`` / ``direction`` attributes).
    first_step : float
        Largest first step, s; capped at the time left, ``t_end - t``.

    Returns
    -------
    scipy.integrate OdeResult
        With ``dense_output``; ``status`` 1 if a terminal event stopped it.

    Raises
    ------
    RuntimeError
        The integrator failed.

    Examples
    --------
    >>> sol = dop853_piece(lambda t, y: -y, 0.0, 1.0, np.array([1.0]), rtol=1e-10,
    ...                    atol=1e-12, events=[], first_step=1e-3)
    >>> round(float(sol.y[0, -1]), 8)  # exp(-1)
    0.36787944
    """
    sol = solve_ivp(
        fun,
        (t, t_end),
        y,
        method="DOP853",
        rtol=rtol,
        atol=atol,
        events=events,
        dense_output=True,
        first_step=min(first_step, t_end - t),
    )
    if sol.status < 0:  # pragma: no cover - DOP853 on a linear ODE does not fail
        raise RuntimeError(sol.message)
    return sol
