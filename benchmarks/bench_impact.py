"""Benchmark of the measured impact law: the drop tables' cost and the whole prediction's.

For each structure, the time of ``decay_input`` from the mode's joint modes (every
impacting joint's table measured from an empty cache: the gap systems, the releases, the
compiled kernel; the rest of it is a few per cent) and of
``predict_decay`` (model to decay, the tables included), the best of ``--repeat`` warm
calls in a fresh process (the first call compiles or loads the numba kernels and is not
counted). With ``--against DIR`` (another checkout of jointnet, e.g. a ``git worktree``
of an older commit) the same cases run from that tree too, alternating one process of
each, so that the ratios are measured side by side on the same machine load. Run:

    python benchmarks/bench_impact.py [--cases paper-config2 mast:bays=2 mast antenna]
        [--against DIR] [--repeat 3]

Each case runs with one BLAS thread and the measurement threads the process may use
(``taskset`` a single core for the one-core figure).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

_CHILD = r"""
import json, sys, tempfile, time
src, case, repeat = sys.argv[1], sys.argv[2], int(sys.argv[3])
# import jointnet from SRC, not from an installed copy
sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in type(f).__name__.lower()
                    and "editable" not in str(getattr(f, "__module__", ""))]
sys.path.insert(0, src)
import jointnet
assert jointnet.__file__.startswith(src), jointnet.__file__
from jointnet.catalogue import write_structure_files
from jointnet.decay.from_model import decay_input, predict_decay
from jointnet.impact.law import DropCache
from jointnet.reduction import joint_modes
name, _, opts = case.partition(":")
options = {k: int(v) for k, v in (o.split("=") for o in opts.split(",") if o)}
with tempfile.TemporaryDirectory() as tmp:
    model = jointnet.load(write_structure_files(name, tmp, options=options)["model"])
jm = joint_modes(model, 1)
def drops():
    # the mode's input from its joint modes, every table measured from an empty cache
    return decay_input(model, jm, 1, impact_cache=DropCache())
def pred():
    return predict_decay(model, 1)
out = {}
for name, f in (("drops", drops), ("predict", pred)):
    f()
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter(); f(); best = min(best, time.perf_counter() - t0)
    out[name] = best
out["joints_measured"] = sum(jt.impact_drop is not None for jt in drops().joints)
print(json.dumps(out))
"""


def run_case(src: Path, case: str, repeat: int) -> dict:
    env = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    import os

    proc = subprocess.run(
        [sys.executable, "-c", _CHILD, str(src), case, str(repeat)],
        capture_output=True, text=True, env={**os.environ, **env}, check=False,
    )  # fmt: skip
    if proc.returncode != 0:
        raise SystemExit(f"{case} from {src}: {proc.stderr.strip().splitlines()[-1]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--cases", nargs="*", default=["paper-config2", "mast:bays=2", "mast", "antenna"],
        help="examples (jointnet example), NAME:OPTION=INT,... for integer options",
    )  # fmt: skip
    ap.add_argument("--against", type=Path, default=None, help="another jointnet checkout")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    trees = [("this", HERE)] + ([("against", args.against.resolve())] if args.against else [])
    print(f"{'case':16s} {'tree':8s} {'joints':>6s} {'tables s':>9s} {'predict s':>10s}")
    for case in args.cases:
        res = {}
        for label, src in trees:
            res[label] = run_case(src, case, args.repeat)
            r = res[label]
            print(
                f"{case:16s} {label:8s} {r['joints_measured']:6d} {r['drops']:9.3f} "
                f"{r['predict']:10.3f}"
            )
        if "against" in res:
            a, b = res["this"], res["against"]
            print(
                f"{case:16s} ratio this / against: tables {a['drops'] / b['drops']:.2f}, "
                f"prediction {a['predict'] / b['predict']:.2f}"
            )


if __name__ == "__main__":
    main()
