"""jointnet: dynamic characteristics of jointed space structures.

Yoshida's closed-form joint laws (frequency transition, friction and impact loss)
applied joint by joint to a 3D frame FE model, stepped cycle by cycle.
All quantities are SI inside (m, kg, s, N, Pa, rad, Hz).
"""

__version__ = "0.1.0"


def __getattr__(name: str):
    # Lazy: `import jointnet` stays cheap; numpy and meshio load on first use of `load`.
    if name == "load":
        from jointnet.io import load

        return load
    if name == "solve_modes":
        from jointnet.modes import solve_modes

        return solve_modes
    if name == "joint_modes":
        from jointnet.reduction import joint_modes

        return joint_modes
    if name == "predict_decay":
        from jointnet.decay.structure import predict_decay

        return predict_decay
    if name == "sweep":
        from jointnet.sweeps.run import sweep

        return sweep
    if name == "blas_threads":
        from jointnet._threads import blas_threads

        return blas_threads
    if name == "simulate":
        from jointnet.sim.penalty import simulate

        return simulate
    raise AttributeError(f"module 'jointnet' has no attribute {name!r}")
