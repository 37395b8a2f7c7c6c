"""Benchmark: the nested release states' eigensolvers, warm-started against dense.

:func:`jointnet.reduction.nested_states` solves one symmetric eigenproblem per state
(one state per clearance joint). ``eigensolver="dense"`` reduces every state's matrix
to tridiagonal form from scratch (LAPACK ``?syevx``); the default ``"warm"`` iterates
from the previous state's pairs with one shift-invert factor for all states
(:func:`jointnet.reduction.ritz.warm_lowest`). Both run here side by side on the bundled
examples (the mast and the antenna, and whatever ``--examples`` names), with the whole
prediction (:func:`jointnet.decay.from_model.predict_decay`) timed next to them, and the
largest differences between the two solvers' states.

Run (one BLAS thread, as the validation runs)::

    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 python benchmarks/bench_nested.py

Writes JSON to ``--out`` (default ``benchmarks/results/bench_nested.json``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

import jointnet
from jointnet._atomic import write_text
from jointnet.catalogue import write_structure_files
from jointnet.decay.structure import predict_decay
from jointnet.reduction import joint_modes, nested_states


def best_of(fn, repeat: int) -> float:
    """Best wall time of ``repeat`` calls after one warm-up call, s."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    """Largest relative difference over the nonzero entries of ``b``."""
    nz = np.abs(b) > 0
    return float(np.max(np.abs(a[nz] - b[nz]) / np.abs(b[nz]))) if nz.any() else 0.0


def bench(example: str, repeat: int) -> dict:
    files = write_structure_files(example, tempfile.mkdtemp())
    model = jointnet.load(files["model"])
    mode = int(model.analysis.decay_modes[0])
    jm = joint_modes(model, mode, sides=False)
    warm = nested_states(jm)
    dense = nested_states(jm, eigensolver="dense")
    # Interleaved, so that a change in the machine's load hits both alike.
    t_dense = t_warm = np.inf
    for _ in range(repeat):
        t_dense = min(t_dense, best_of(lambda: nested_states(jm, eigensolver="dense"), 1))
        t_warm = min(t_warm, best_of(lambda: nested_states(jm), 1))
    t_pred = best_of(lambda: predict_decay(model, mode), repeat)
    return {
        "example": example,
        "dof": int(jm.system.n),
        "joints": int(jm.joints.size),
        "ritz_vectors_largest_state": int(jm.basis.m + jm.basis.Psi.shape[1]),
        "dense_s": t_dense,
        "warm_s": t_warm,
        "speedup": t_dense / t_warm,
        "predict_decay_s": t_pred,
        "max_rel_diff": {
            "freq_hz": rel_diff(warm.freq_hz, dense.freq_hz),
            "k_star": rel_diff(warm.k_star, dense.k_star),
            "mac_previous_abs": float(np.max(np.abs(warm.mac_previous - dense.mac_previous))),
        },
        "same_zero_counts": bool(np.array_equal(warm.n_zero, dense.n_zero)),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", nargs="*", default=["mast", "antenna"])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "bench_nested.json"))
    args = ap.parse_args(argv)
    rows = []
    for ex in args.examples:
        r = bench(ex, args.repeat)
        rows.append(r)
        d = r["max_rel_diff"]
        print(
            f"{ex:10s} {r['dof']:6d} DOF {r['joints']:4d} joints  "
            f"dense {r['dense_s']:.3f} s  warm {r['warm_s']:.3f} s  "
            f"= {r['speedup']:.2f}x   predict_decay {r['predict_decay_s']:.3f} s   "
            f"diff f {d['freq_hz']:.1e} k* {d['k_star']:.1e}"
        )
    out = {
        "machine": platform.platform(),
        "cpus": os.cpu_count(),
        "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
        "results": rows,
    }
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
