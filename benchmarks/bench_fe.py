"""Benchmark: FE assembly and modal solve against DOF count, side by side with OpenSees.

For a family of square truss masts (more bays and more elements per member as the size
grows; :mod:`jointnet.builders.mast`), times

- jointnet: ``load`` (TOML + mesh), ``assemble`` (K, M reduced), ``solve_modes`` (6 modes);
- OpenSees (``openseespy``) on the same mesh file: reading, model definition, ``eigen``;

and prints a table with the ratios measured in the same run on the same machine. The
frequencies of the two programs are compared too (largest relative difference).

Usage::

    python benchmarks/bench_fe.py [--max-dof 1100000] [--opensees-max-dof 150000]
                                  [--modes 6] [--out benchmarks/results/bench_fe.json]

The default run (up to about 10^6 DOF) takes about 10 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.util
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: (bays, elements per member) of the meshes, smallest first.
SIZES: tuple[tuple[int, int], ...] = (
    (10, 4),
    (20, 8),
    (40, 8),
    (60, 14),
    (100, 20),
    (150, 30),
    (200, 35),
    (300, 48),
)

HERE = Path(__file__).resolve().parent


def n_dof_of(bays: int, k: int) -> int:
    """Reduced DOFs of a clamped mast: 6 per node except the 4 clamped base nodes."""
    nodes = 4 * (bays + 1) + 12 * bays * (k - 1)
    return 6 * (nodes - 4)


def _opensees():
    """The OpenSees runner of tests/test_opensees.py, or None if OpenSees does not import."""
    spec = importlib.util.spec_from_file_location(
        "_test_opensees", HERE.parent / "tests" / "test_opensees.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    try:
        import openseespy.opensees  # noqa: F401
    except Exception as exc:  # ImportError or OSError (missing libblas.so.3)
        print(f"OpenSees not available ({exc!r}); jointnet only", file=sys.stderr)
        return None
    return mod.opensees_modes


def run_size(bays: int, k: int, n_modes: int, ops_modes, workdir: Path) -> dict:
    from jointnet.builders import MastSpec, write_mast
    from jointnet.fe import assemble
    from jointnet.io import load
    from jointnet.modes import solve_modes

    t0 = time.perf_counter()
    model_path, _ = write_mast(MastSpec(bays=bays, elements_per_member=k), workdir / f"b{bays}k{k}")
    t1 = time.perf_counter()
    model = load(model_path)
    t2 = time.perf_counter()
    system = assemble(model)
    t3 = time.perf_counter()
    modes = solve_modes(system, n_modes)
    t4 = time.perf_counter()
    row = {
        "bays": bays,
        "elements_per_member": k,
        "n_nodes": model.n_nodes,
        "n_elem": int(model.elements.shape[0]),
        "n_dof": int(system.K.shape[0]),
        "nnz_K": int(system.K.nnz),
        "write_s": t1 - t0,
        "load_s": t2 - t1,
        "assemble_s": t3 - t2,
        "modes_s": t4 - t3,
        "freq_hz": modes.freq_hz.tolist(),
        "kind": list(modes.kind),
        "residual_max": float(modes.residual.max()),
        "sigma": modes.sigma,
    }
    if ops_modes is not None:
        timing: dict = {}
        f_ops = ops_modes(model_path, n_modes, timing=timing)
        row.update({f"opensees_{key}": v for key, v in timing.items()})
        row["opensees_freq_hz"] = f_ops.tolist()
        row["max_rel_freq_diff"] = float(np.max(np.abs(modes.freq_hz / f_ops - 1)))
        jn = row["assemble_s"] + row["modes_s"]
        op = timing["build_s"] + timing["eigen_s"]
        row["ratio_assemble_eigen"] = jn / op
        row["ratio_total"] = (row["load_s"] + jn) / (timing["read_s"] + op)
    return row


def _table(rows: list[dict]) -> str:
    head = (
        f"{'DOF':>9} {'assemble s':>10} {'modes s':>9} {'OpenSees s':>10} "
        f"{'ratio a+e':>9} {'ratio tot':>9} {'max |df|/f':>10}  f1 Hz"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        ops_s = r.get("opensees_build_s", np.nan) + r.get("opensees_eigen_s", np.nan)
        lines.append(
            f"{r['n_dof']:>9d} {r['assemble_s']:>10.3f} {r['modes_s']:>9.2f} {ops_s:>10.2f} "
            f"{r.get('ratio_assemble_eigen', np.nan):>9.3f} {r.get('ratio_total', np.nan):>9.3f} "
            f"{r.get('max_rel_freq_diff', np.nan):>10.1e}  {r['freq_hz'][0]:.6g}"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-dof", type=float, default=1.1e6, help="largest mesh, DOFs")
    parser.add_argument(
        "--opensees-max-dof", type=float, default=1.5e5, help="largest mesh run in OpenSees"
    )
    parser.add_argument("--modes", type=int, default=6)
    parser.add_argument("--out", type=Path, default=None, help="JSON result file")
    args = parser.parse_args(argv)
    stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%dT%H%M%SZ")
    out = args.out or HERE / "results" / f"bench_fe-{stamp}.json"

    from jointnet._atomic import write_json

    ops_modes = _opensees()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for bays, k in SIZES:
            if n_dof_of(bays, k) > args.max_dof:
                continue
            use_ops = ops_modes if n_dof_of(bays, k) <= args.opensees_max_dof else None
            rows.append(run_size(bays, k, args.modes, use_ops, Path(tmp)))
            print(_table(rows[-1:]).splitlines()[-1], flush=True)
            # Write after every size so an interrupted run keeps what it measured.
            write_json(
                out,
                {
                    "date": stamp,
                    "python": sys.version.split()[0],
                    "machine": platform.platform(),
                    "processor": platform.processor(),
                    "rows": rows,
                },
            )
    print()
    print(_table(rows))
    print(f"\nwrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
