"""Sweep costs on the bundled 6-bay mast, side by side in one run (docs/sweep.md).

python benchmarks/bench_sweep.py [N_FAST] [N_SLOW]
Prints: lockstep samples per minute (one core); one clearance sample and one geometry
sample against a fresh `jointnet run` subprocess; 2 Dask workers against 1.
"""

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import jointnet  # noqa: E402
from jointnet.catalogue import write_structure_files  # noqa: E402
from jointnet.sweeps.run import sweep  # noqa: E402

FAST = ["joints.*.e=uniform(0.1, 0.4)", "joints.*.mu=normal(0.3, 0.05)",
        "analysis.amplitude=[1e-3, 3e-3, 5e-3]"]  # fmt: skip


def timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main(n_fast=4000, n_slow=4):
    d = Path(tempfile.mkdtemp())
    path = write_structure_files("mast", d / "m")["model"]
    model = jointnet.load(path)
    t_run = timed(lambda: subprocess.run([sys.executable, "-m", "jointnet", "run", str(path),
                                          "-o", str(d / "run")], check=True, capture_output=True))
    t_fast = timed(lambda: sweep(model, FAST, n_fast, seed=1))
    print(f"fresh `jointnet run`: {t_run:.2f} s")
    print(f"friction/restitution/amplitude per joint: {n_fast} samples in {t_fast:.2f} s "
          f"(prepare included) = {60 * n_fast / t_fast:,.0f} samples/min")
    t_cl = timed(lambda: sweep(model, ["joints.*.clearance=uniform(10e-6, 40e-6)"], n_slow, seed=1))
    print(f"clearance per joint: {t_cl / n_slow:.3f} s/sample (prepare included) = "
          f"{t_cl / n_slow / t_run:.2f} x a fresh run")
    t_geo = timed(lambda: sweep(model, ["sections.longeron.wall=uniform(0.8e-3, 1.2e-3)"],
                                n_slow, seed=1))
    print(f"geometry: {t_geo / n_slow:.3f} s/sample; 100 samples ~{100 * t_geo / n_slow:.0f} s "
          f"vs 100 runs ~{100 * t_run:.0f} s: {t_run * n_slow / t_geo:.1f}x")
    try:
        from dask.distributed import Client, LocalCluster
    except ModuleNotFoundError:
        return
    times = {}
    for w in (1, 2):
        with LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cl, Client(cl) as c:  # fmt: skip
            sweep(model, FAST, 500, seed=1, client=c)  # warm the workers
            times[w] = timed(lambda c=c: sweep(model, FAST, n_fast, seed=1, client=c))
    print(f"Dask: 1 worker {times[1]:.2f} s, 2 workers {times[2]:.2f} s: "
          f"{times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
