"""Sweep costs on the bundled 6-bay mast against a fresh `jointnet run`, side by side.

python benchmarks/bench_sweep.py [--fast N] [--clearance N] [--geometry N] [--dask N]

The machine may be loaded, so every sweep is timed between two fresh `jointnet run`
subprocesses of the same model (outputs written, as a user runs it) and reported as a
ratio to their mean. The BLAS threads are what the environment gives: run it once as is
(the default threads a user gets) and once with ``OPENBLAS_NUM_THREADS=1``.

Prints, per kind of sweep (docs/sweep.md, "What a sample costs"):

- friction / restitution / amplitude varied per joint (lockstep): samples per minute, end
  to end (prepare included) and stepping alone;
- clearances varied per joint: seconds per sample once the base is prepared, and with
  the prepare shared by the samples, as a fraction of a fresh run;
- a section's wall thickness varied (uniform: every sample a new model): 100 samples end
  to end (the prepare and the geometry nodes included, docs/sweep.md) against 100 fresh
  runs; each sample's own path (``geometry="direct"``) in seconds per sample; and 100
  samples of five wall gauges with every joint's restitution (the prepare included)
  against 100 runs;
- Dask: the lockstep sweep on a LocalCluster (processes, one thread each) of 1 and of 2
  workers, both alive, timed alternately (the load on a shared machine drifts), the base
  prepared once and scattered (its cost is in both): each pair's ratio and the median.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.sweeps import prepare
from jointnet.sweeps.run import sweep

FAST = ["joints.*.e=uniform(0.3, 0.8)", "joints.*.mu=normal(0.3, 0.05)",
        "analysis.amplitude=[1e-3, 3e-3, 5e-3]"]  # fmt: skip
CLEARANCE = ["joints.*.clearance=uniform(10e-6, 40e-6)"]
GEOMETRY = ["sections.longeron.wall=uniform(0.8e-3, 1.2e-3)"]
#: Five wall gauges, with every joint's restitution drawn too: five models rebuilt.
GEOMETRY_GRID = ["sections.longeron.wall=grid(0.8e-3, 1.2e-3, 5)", "joints.*.e=uniform(0.1, 0.4)"]


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


class Runs:
    """Fresh `jointnet run` subprocesses of one model, timed."""

    def __init__(self, path: Path, out: Path):
        self.path, self.out, self.times = path, out, []

    def __call__(self) -> float:
        out = self.out / f"run{len(self.times)}"  # a new folder: a fresh run
        cmd = [sys.executable, "-m", "jointnet", "run", str(self.path), "-o", str(out)]
        t, _ = timed(lambda: subprocess.run(cmd, check=True, capture_output=True))
        self.times.append(t)
        return t

    def around(self, fn):
        """Time ``fn`` between two runs; return (its time, the mean of the two runs)."""
        a = self()
        t, _ = timed(fn)
        b = self()
        return t, 0.5 * (a + b)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fast", type=int, default=10_000)
    ap.add_argument("--clearance", type=int, default=8)
    ap.add_argument("--geometry", type=int, default=8)
    ap.add_argument("--dask", type=int, default=16_000)
    ap.add_argument("--repeat", type=int, default=3, help="Dask pairs, alternating")
    ap.add_argument("--only", nargs="+", default=["fast", "clearance", "geometry", "dask"],
                    choices=["fast", "clearance", "geometry", "dask"])  # fmt: skip
    a = ap.parse_args(argv)
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    print(f"BLAS threads: {threads}; {os.cpu_count()} cores; load {os.getloadavg()[0]:.1f}")
    d = Path(tempfile.mkdtemp())
    path = write_structure_files("mast", d / "m")["model"]
    model = jointnet.load(path)
    runs = Runs(path, d / "run")
    runs()  # warm the file cache and the compiled kernels

    if "fast" in a.only:
        fast(a, model, runs)
    if "clearance" in a.only:
        clearance(a, model, runs)
    if "geometry" in a.only:
        geometry(a, model, path, runs)
    if "dask" in a.only:
        dask(a, model)
    print(f"fresh runs: {', '.join(f'{x:.2f}' for x in runs.times)} s")


def fast(a, model, runs):
    """Friction / restitution / amplitude: lockstep."""
    t, t_run = runs.around(lambda: sweep(model, FAST, a.fast, seed=1))
    t_prep, base = timed(lambda: prepare(model, restitution=(0.3, 0.8), peak_max=5e-3))
    t_step, _ = timed(lambda: sweep(model, FAST, a.fast, seed=1, base=base))
    print(f"fresh `jointnet run`: {t_run:.2f} s (mean of the two around the sweep)")
    print(f"friction/restitution/amplitude per joint, {a.fast} samples: {t:.2f} s end to end "
          f"= {60 * a.fast / t:,.0f} samples/min; stepping alone (prepare {t_prep:.2f} s "
          f"excluded) {60 * a.fast / t_step:,.0f}/min")



def clearance(a, model, runs):
    t_prep, base = timed(lambda: prepare(model, clearance=True))
    t, t_run = runs.around(lambda: sweep(model, CLEARANCE, a.clearance, seed=1, base=base))
    per = t / a.clearance
    print(f"clearance per joint ({base.eigensolver} states), {a.clearance} samples: "
          f"{per:.3f} s/sample = {per / t_run:.3f} of a fresh run ({t_run:.2f} s); "
          f"with the prepare ({t_prep:.2f} s) shared: {(t + t_prep) / a.clearance / t_run:.3f}")



def geometry(a, model, path, runs):
    """A section's wall: 100 samples end to end (prepare and the nodes included) against
    100 fresh runs; each sample's own path timed on ``--geometry`` samples."""

    def hundred():
        base = prepare(model, geometry=True, path=path)
        return sweep(model, GEOMETRY, 100, seed=1, base=base)

    out: dict = {}
    t, t_run = runs.around(lambda: out.setdefault("res", hundred()))
    geo = out["res"].summary.get("geometry", {})
    nodes = {k: len(v) for k, v in geo.get("nodes", {}).items()}
    print(f"geometry (longeron wall, uniform), 100 samples end to end: {t:.1f} s against "
          f"100 runs ~{100 * t_run:.0f} s: {100 * t_run / t:.1f}x ({geo.get('method')}, "
          f"nodes {nodes}, error estimate {geo.get('error_estimate')})")
    t_prep, base = timed(lambda: prepare(model, geometry=True, path=path))
    t, t_run = runs.around(lambda: sweep(model, GEOMETRY, a.geometry, seed=1, base=base,
                                         geometry="direct"))  # fmt: skip
    per = t / a.geometry
    print(f"the same, each sample its own path ({a.geometry} samples): {per:.3f} s/sample = "
          f"{per / t_run:.3f} of a fresh run; 100 samples ~{t_prep + 100 * per:.0f} s: "
          f"{100 * t_run / (t_prep + 100 * per):.1f}x")

    def grid():
        return sweep(model, GEOMETRY_GRID, 100, seed=1,
                     base=prepare(model, geometry=True, path=path, restitution=(0.1, 0.4)))

    t, t_run = runs.around(grid)
    print(f"geometry, 5 wall gauges x restitution per joint, 100 samples: {t:.1f} s (prepare "
          f"included) against 100 runs ~{100 * t_run:.0f} s: {100 * t_run / t:.0f}x")


def _timed_chunk(base, arg, kind, grid):
    """One chunk on a worker: its wall time and the CPU time of the thread that ran it."""
    from jointnet.sweeps.run import run_chunk

    w, c = time.perf_counter(), time.thread_time()
    run_chunk(base, arg, kind, grid)
    return time.perf_counter() - w, time.thread_time() - c, os.getpid()


def _load() -> str:
    return "load average " + ", ".join(f"{x:.2f}" for x in os.getloadavg())


def dask(a, model):
    """1 and 2 workers alive side by side, timed alternately ``--repeat`` times; then the
    chunks of one sweep timed on the 2 workers (wall and CPU per chunk, per worker), which
    shows what the pair would give on two free cores."""
    try:
        from dask.distributed import Client, LocalCluster
    except ModuleNotFoundError:
        print("Dask: not installed")
        return
    import contextlib

    from jointnet.sweeps.run import CHUNK_FAST, _grid, design

    base = prepare(model, restitution=(0.3, 0.8), peak_max=5e-3)  # FAST's restitution range
    print(f"Dask: {_load()} before")
    with contextlib.ExitStack() as stack:
        clients = {}
        for w in (1, 2):
            cl = LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                              dashboard_address=None)  # fmt: skip
            stack.enter_context(cl)
            clients[w] = stack.enter_context(Client(cl))
            sweep(model, FAST, 1000, seed=1, client=clients[w], base=base)  # warm the workers
        ratios = []
        for _ in range(a.repeat):
            t = {w: timed(lambda c=c: sweep(model, FAST, a.dask, seed=1, client=c,
                                            base=base))[0] for w, c in clients.items()}  # fmt: skip
            ratios.append(t[1] / t[2])
            print(f"Dask, {a.dask} lockstep samples: 1 worker {t[1]:.2f} s, 2 workers "
                  f"{t[2]:.2f} s: {t[1] / t[2]:.2f}x ({_load()})")
        print(f"Dask 2 workers / 1, median of {len(ratios)} alternating pairs: "
              f"{sorted(ratios)[len(ratios) // 2]:.2f}x")
        # the breakdown: the same chunks as the sweep, timed where they run
        dsg = design(model, FAST, a.dask, 1)
        grid = _grid(base)
        args = [(dsg.arrays(slice(s, min(s + CHUNK_FAST, a.dask))), min(CHUNK_FAST, a.dask - s))
                for s in range(0, a.dask, CHUNK_FAST)]  # fmt: skip
        for w, c in clients.items():
            t0 = time.perf_counter()
            bf = c.scatter(base, broadcast=True, hash=False)
            futs = [c.submit(_timed_chunk, bf, arg, "fast", grid, pure=False) for arg in args]
            got = c.gather(futs)
            wall = time.perf_counter() - t0
            per: dict[int, list[float]] = {}
            for cw, cc, pid in got:
                per.setdefault(pid, [0.0, 0.0])
                per[pid][0] += cw
                per[pid][1] += cc
            busy = max(v[0] for v in per.values())
            cpu = sum(v[1] for v in per.values())
            print(f"Dask {w} worker(s), {len(args)} chunks of {CHUNK_FAST}: driver wall "
                  f"{wall:.2f} s; per worker wall/CPU "
                  + ", ".join(f"{v[0]:.2f}/{v[1]:.2f} s" for v in per.values())
                  + f"; CPU of all chunks {cpu:.2f} s; driver overhead (wall - busiest "
                  f"worker) {wall - busy:.2f} s")  # fmt: skip
            if w == 1:
                one = (cpu, wall - busy)
            else:
                # two free cores: each worker's wall equals its CPU; the overheads stay
                ideal = (one[0] + one[1]) / (max(v[1] for v in per.values()) + (wall - busy))
                print(f"Dask on two free cores (wall = CPU per worker, overheads as measured): "
                      f"{ideal:.2f}x; CPU time of the chunks 1 worker / 2 workers "
                      f"{one[0]:.2f} / {cpu:.2f} s")
    print(f"Dask: {_load()} after")


if __name__ == "__main__":
    main()
