"""Benchmark: the whole decay prediction with jointnet's BLAS thread policy vs one thread.

jointnet limits the BLAS pool to one thread in its stages dominated by small dense
problems (:mod:`jointnet._threads`, docs/performance.md). This times, side by side in
one run, each case in fresh subprocesses under three settings:

- ``policy``: nothing set (no ``*_NUM_THREADS``, no ``JOINTNET_BLAS_THREADS``): what a
  user gets by default;
- ``one``: ``OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1``: the whole process on one thread;
- ``pool``: ``JOINTNET_BLAS_THREADS=0``: jointnet leaves the pool at the BLAS default
  (the behaviour before the policy).

The cases: ``jointnet run`` on the antenna example (``python -m jointnet example
antenna DIR``; the wall time of the command, imports included) and
:func:`jointnet.decay.from_model.predict_decay` on a 200-joint truss mast (100 bays, one
longeron hinge and one batten pin per bay, as in ``bench_reduction.py``; the time of the
call). The variants run interleaved (policy, one, pool, policy, ...) and the best of
``--repeat`` is kept, so that the load of a shared machine hits all of them alike.
Ratios ``policy / one`` <= 1 mean the default is no slower than one thread.

Run::

    python benchmarks/bench_threads.py               # antenna + 200-joint mast, best of 5
    python benchmarks/bench_threads.py --quick       # a small mast, best of 1

Writes JSON to ``--out`` (default ``benchmarks/results/bench_threads.json``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from jointnet._atomic import write_text

VARIANTS = {
    "policy": {},
    "one": {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"},
    "pool": {"JOINTNET_BLAS_THREADS": "0"},
}
_CLEAR = (
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "JOINTNET_BLAS_THREADS",
)

_MAST = """
import json, sys, time
import numpy as np
from jointnet.decay.structure import decay_input, step_decay
from jointnet.reduction import joint_modes
sys.path.insert(0, {tests!r})
from frames import truss_mast  # a test fixture
model = truss_mast({bays}, n_el={n_el}, hinges="one", width=1.0, bay=0.5)
t0 = time.perf_counter()
# what jointnet run does: the joints' modes, the mode's law and losses, the stepping from
# 3x the largest eps_ref (the model file has no amplitude)
jm = joint_modes(model, 1)
inp = decay_input(model, jm, 1)
d = step_decay(inp, 3.0 * float(np.max(inp.eps_ref)), cycles=model.analysis.cycles)
print(json.dumps({{"seconds": time.perf_counter() - t0, "cycles": d.n_cycles,
                  "joints": int(jm.joints.size)}}))
"""

_INFO = """
import json, numpy, scipy.linalg
from threadpoolctl import threadpool_info
import jointnet.reduction
import jointnet
from jointnet._threads import blas_thread_limit
print(json.dumps({"limit": blas_thread_limit(), "jointnet": jointnet.__file__,
    "pools": [[i.get("architecture"), i["num_threads"]] for i in threadpool_info()
              if i["user_api"] == "blas"]}))
"""


ROOT = Path(__file__).resolve().parents[1]  # this checkout: the subprocesses import it


def env_for(variant: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in _CLEAR}
    env.update(VARIANTS[variant])
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    return env


def run_case(case: dict, variant: str) -> float:
    """Seconds of one run of ``case`` under ``variant`` (a fresh subprocess)."""
    env = env_for(variant)
    if case["kind"] == "cli":
        with tempfile.TemporaryDirectory() as out:
            cmd = [sys.executable, "-m", "jointnet", "run", case["model"], "-o", out, "--no-plot"]
            t0 = time.perf_counter()
            res = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True)
            if res.returncode:
                raise SystemExit(f"{case['name']} ({variant}) failed:\n{res.stderr}")
            return time.perf_counter() - t0
    res = subprocess.run(
        [sys.executable, "-c", case["code"]], env=env, cwd=ROOT, capture_output=True, text=True
    )
    if res.returncode:
        raise SystemExit(f"{case['name']} ({variant}) failed:\n{res.stderr}")
    return float(json.loads(res.stdout.strip().splitlines()[-1])["seconds"])


def pool_info(variant: str) -> dict:
    res = subprocess.run(
        [sys.executable, "-c", _INFO], env=env_for(variant), cwd=ROOT, check=True,
        capture_output=True, text=True,
    )  # fmt: skip
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs per variant (best kept)")
    ap.add_argument("--bays", type=int, default=100, help="mast bays (2 joints each)")
    ap.add_argument("--n-el", type=int, default=2, help="beam elements per mast member")
    ap.add_argument("--no-antenna", action="store_true")
    ap.add_argument("--quick", action="store_true", help="10 bays, best of 1")
    default_out = Path(__file__).parent / "results" / "bench_threads.json"
    ap.add_argument("--out", default=str(default_out))
    args = ap.parse_args()
    if args.quick:
        args.bays, args.repeat = 10, 1

    cases = []
    with tempfile.TemporaryDirectory() as tmp:
        if not args.no_antenna:
            subprocess.run(
                [sys.executable, "-m", "jointnet", "example", "antenna", str(Path(tmp) / "a")],
                env=env_for("policy"), cwd=ROOT, check=True, capture_output=True,
            )  # fmt: skip
            model = str(Path(tmp) / "a" / "antenna.toml")
            cases.append({"name": "antenna: jointnet run", "kind": "cli", "model": model})
        tests = str(Path(__file__).resolve().parents[1] / "tests")
        code = _MAST.format(bays=args.bays, n_el=args.n_el, tests=tests)
        cases.append(
            {"name": f"mast {2 * args.bays} joints: predict_decay", "kind": "py", "code": code}
        )
        info = {v: pool_info(v) for v in VARIANTS}
        times: dict[str, dict[str, list[float]]] = {
            c["name"]: {v: [] for v in VARIANTS} for c in cases
        }
        for _ in range(args.repeat):
            for c in cases:
                for v in VARIANTS:  # interleaved: the machine's load hits all variants alike
                    times[c["name"]][v].append(run_case(c, v))

    rows = []
    print(f"{'case':34s} {'policy s':>9s} {'one s':>8s} {'pool s':>8s} "
          f"{'policy/one':>11s} {'pool/one':>9s}")  # fmt: skip
    for c in cases:
        best = {v: min(t) for v, t in times[c["name"]].items()}
        row = {
            "case": c["name"],
            "best_s": best,
            "all_s": times[c["name"]],
            "policy_over_one": best["policy"] / best["one"],
            "pool_over_one": best["pool"] / best["one"],
        }
        rows.append(row)
        print(
            f"{c['name']:34s} {best['policy']:9.2f} {best['one']:8.2f} {best['pool']:8.2f} "
            f"{row['policy_over_one']:11.2f} {row['pool_over_one']:9.2f}"
        )
    out = {
        "benchmark": "bench_threads",
        "variants": {k: v or "(nothing set)" for k, v in VARIANTS.items()},
        "blas": info,
        "jointnet": info["policy"]["jointnet"],
        "repeat": args.repeat,
        "cpu_count": os.cpu_count(),
        "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None,
        "platform": platform.platform(),
        "results": rows,
    }
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(out, indent=2) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
