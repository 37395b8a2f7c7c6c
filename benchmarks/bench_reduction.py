"""Benchmark: per-joint noncontact modes by reduction vs full re-solves.

A square truss mast with one longeron hinge (rotational clearance) and one batten pin
(two translational clearance entries) per bay. The reduced solver
(:func:`jointnet.reduction.joint_modes`) does all joints; the full re-solves
(``exact=True``: a new factorisation and eigensolve per joint) are timed on a random
sample of joints and extrapolated to all of them (the sample is stated in the output).
The reduced nested release states (:func:`jointnet.reduction.nested_states`) are timed
on the same basis. Then the reduced solver's cost per joint is measured against the DOF
count, next to the cost of one back-substitution with the same factorisation.

Run::

    python benchmarks/bench_reduction.py               # 100 bays, n_el 8: ~55k DOF
    python benchmarks/bench_reduction.py --quick       # a small smoke run

Writes JSON to ``--out`` (default ``benchmarks/results/bench_reduction.json``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from jointnet._atomic import write_text
from jointnet.fe import assemble
from jointnet.reduction import joint_modes, nested_states
from jointnet.reduction.basis import reduced_basis
from jointnet.reduction.joint_modes import default_n_base

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from frames import truss_mast  # noqa: E402  (a test fixture)


def build(bays: int, n_el: int, hinges: str = "one"):
    model = truss_mast(bays, n_el=n_el, hinges=hinges, width=1.0, bay=0.5)
    t0 = time.perf_counter()
    system = assemble(model)
    return model, system, time.perf_counter() - t0


def backsub_time(basis, repeats: int = 5) -> float:
    """Seconds for one back-substitution with the interior factorisation."""
    rng = np.random.default_rng(0)
    b = rng.standard_normal(basis.interior.size)
    basis.lu.solve(b)
    t0 = time.perf_counter()
    for _ in range(repeats):
        basis.lu.solve(b)
    return (time.perf_counter() - t0) / repeats


def per_joint_cost(bays: int, n_el: int) -> dict:
    """Basis once, then the per-joint phase timed on its own (``basis=``)."""
    model, system, _ = build(bays, n_el)
    m = default_n_base(model, 1)
    joint_modes(system, sides=False)  # warm-up
    t0 = time.perf_counter()
    basis = reduced_basis(system, m)
    t_basis = time.perf_counter() - t0
    out = {"bays": bays, "n_el": n_el, "n_dof": int(system.n), "basis_s": t_basis}
    for sides in (False, True):
        t0 = time.perf_counter()
        jm = joint_modes(system, sides=sides, basis=basis)
        t_all = time.perf_counter() - t0
        key = "with_sides" if sides else "noncontact_only"
        out["joints"] = int(jm.joints.size)
        out[key + "_per_joint_s"] = t_all / jm.joints.size
    out["backsub_s"] = backsub_time(basis)
    out["basis_per_joint_s"] = t_basis / out["joints"]
    for key in ("noncontact_only", "with_sides", "basis"):
        out[key + "_over_backsub"] = out[key + "_per_joint_s"] / out["backsub_s"]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bays", type=int, default=100)
    ap.add_argument("--n-el", type=int, default=8)
    ap.add_argument("--sample", type=int, default=8, help="joints re-solved in full")
    ap.add_argument(
        "--hinges",
        choices=("one", "all"),
        default="one",
        help="longeron hinges: one per bay (200 joints at 100 bays) or all four (500)",
    )
    ap.add_argument("--sizes", default="12:4,25:4,50:4,50:8,100:8", help="bays:n_el,...")
    ap.add_argument("--repeats", type=int, default=3, help="best of this many runs")
    ap.add_argument("--quick", action="store_true", help="small smoke run")
    ap.add_argument(
        "--out", default=str(Path(__file__).parent / "results" / "bench_reduction.json")
    )
    args = ap.parse_args(argv)
    if args.quick:
        args.bays, args.n_el, args.sample, args.sizes = 12, 2, 3, "6:2,12:2"

    model, system, t_asm = build(args.bays, args.n_el, args.hinges)
    m = default_n_base(model, 1)
    # Warm-up (not timed): the first large allocations of a process pay for page
    # faults, which would otherwise land on whichever solver runs first.
    joint_modes(system, sides=False)
    t0 = time.perf_counter()
    reduced_basis(system, m)
    t_b = time.perf_counter() - t0
    rng = np.random.default_rng(42)
    print(
        f"mast {args.bays} bays, n_el {args.n_el}, hinges {args.hinges}: {system.n} DOF, "
        f"{system.clearance.k} clearance entries (assembly {t_asm:.2f} s, "
        f"reduced basis {t_b:.2f} s)"
    )
    big = {
        "bays": args.bays,
        "n_el": args.n_el,
        "hinges": args.hinges,
        "n_dof": int(system.n),
        "clearance_entries": int(system.clearance.k),
        "assemble_s": t_asm,
        "basis_s": t_b,
    }
    for sides in (False, True):
        # Best of `repeats` runs for both solvers: the machine is shared, and the
        # minimum is the run least disturbed by other jobs.
        t_red = np.inf
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            jm = joint_modes(system, sides=sides)
            t_red = min(t_red, time.perf_counter() - t0)
        J = int(jm.joints.size)
        sample = np.sort(rng.choice(jm.joints, size=min(args.sample, J), replace=False))
        t_ex = t_contact = np.inf
        for _ in range(max(1, args.repeats - 1)):
            t0 = time.perf_counter()
            jx = joint_modes(system, exact=True, joints=sample, sides=sides)
            t_ex = min(t_ex, time.perf_counter() - t0)
            # The exact run solves the contact state once: not a per-joint cost.
            t0 = time.perf_counter()
            joint_modes(system, exact=True, joints=[], sides=sides)
            t_contact = min(t_contact, time.perf_counter() - t0)
        per_exact = max(t_ex - t_contact, 0.0) / sample.size
        t_full_all = t_contact + per_exact * J
        pos = np.searchsorted(jm.joints, sample)
        fx = jx.f_noncontact
        f_err = np.where(
            fx == 0,
            np.abs(jm.f_noncontact[pos]),
            np.abs(jm.f_noncontact[pos] / np.where(fx == 0, 1, fx) - 1),
        )
        k_err = np.abs(jm.k_star[pos] / np.where(jx.k_star == 0, 1, jx.k_star) - 1)
        e_err = np.abs(jm.eps_ref[pos] / jx.eps_ref - 1)
        key = "with_sides" if sides else "noncontact_only"
        big["joints"] = J
        big[key] = {
            "reduced_all_joints_s": t_red,
            "exact_sample": [int(j) for j in sample],
            "exact_per_joint_s": per_exact,
            "exact_all_joints_extrapolated_s": t_full_all,
            "speedup": t_full_all / t_red,
            "f0_rel_err_max": float(f_err.max()),
            "k_star_rel_err_max": float(k_err.max()),
            "eps_ref_rel_err_max": float(e_err.max()),
        }
        if sides:
            s_err = np.abs(jm.m_side[pos] / jx.m_side - 1)
            big[key]["m_side_rel_err_max"] = float(
                np.nanmax(np.where(np.isinf(jx.m_side), 0, s_err))
            )
        if not sides:
            # The same comparison with fewer Krylov vectors per entry (cheaper basis).
            big["n_blocks_auto"] = int(jm.basis.n_blocks)
            print(f"    (n_blocks chosen by 'auto': {jm.basis.n_blocks})")
            for nb in sorted({1, 2, 3} - {jm.basis.n_blocks}):
                t_nb = np.inf
                for _ in range(args.repeats):
                    t0 = time.perf_counter()
                    jb = joint_modes(system, sides=False, n_blocks=nb)
                    t_nb = min(t_nb, time.perf_counter() - t0)
                fb = jb.f_noncontact[pos]
                eb = np.where(fx == 0, np.abs(fb), np.abs(fb / np.where(fx == 0, 1, fx) - 1))
                big[key][f"n_blocks_{nb}"] = {
                    "reduced_all_joints_s": t_nb,
                    "speedup": t_full_all / t_nb,
                    "f0_rel_err_max": float(eb.max()),
                }
                print(
                    f"    n_blocks={nb}: reduced {t_nb:6.2f} s, speed-up "
                    f"{t_full_all / t_nb:5.1f} x, f0 error {eb.max():.1e}"
                )
        if not sides:
            # The nested release states (the force law's slopes) on the same basis.
            t_ns = np.inf
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                nested_states(jm)
                t_ns = min(t_ns, time.perf_counter() - t0)
            big["nested_states_s"] = t_ns
            print(f"    nested states ({J} states), reduced: {t_ns:.2f} s")
        big["f_contact_hz"] = jm.f_contact
        big["mechanisms"] = int(jm.mechanism.sum())
        what = "f0, shapes, eps_ref, M0/P and sides" if sides else "f0, shapes, eps_ref, M0/P"
        print(f"\n  {what}:")
        print(f"    reduced, all {J} joints            : {t_red:9.2f} s")
        print(f"    full re-solve ({sample.size} sampled joints)  : {per_exact:9.3f} s per joint")
        print(f"    full re-solves, all (extrapolated) : {t_full_all:9.1f} s")
        print(f"    speed-up                           : {t_full_all / t_red:9.1f} x")
        print(
            f"    max rel. error on the sample: f0 {f_err.max():.1e}, "
            f"k* {k_err.max():.1e}, eps_ref {e_err.max():.1e}"
        )

    rows = []
    print("\n  per joint, in back-substitutions (basis built once, then all joints):")
    print("  bays n_el    DOF  joints  basis s  backsub ms  basis/J  joint  +sides")
    for spec in args.sizes.split(","):
        b, e = (int(v) for v in spec.split(":"))
        r = per_joint_cost(b, e)
        rows.append(r)
        print(
            f"  {b:4d} {e:4d} {r['n_dof']:6d} {r['joints']:7d} {r['basis_s']:8.2f} "
            f"{1e3 * r['backsub_s']:11.2f} {r['basis_over_backsub']:8.1f} "
            f"{r['noncontact_only_over_backsub']:6.1f} {r['with_sides_over_backsub']:7.1f}"
        )
    out = {
        "benchmark": "reduction",
        "machine": platform.platform(),
        "python": platform.python_version(),
        "note": (
            "full re-solves timed on a random sample of joints and extrapolated "
            "(one contact solve plus the sample's mean per joint times all joints); "
            "both solvers best of --repeats runs"
        ),
        "repeats": args.repeats,
        "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "default"),
        "large": big,
        "per_joint_vs_dof": rows,
    }
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(out, indent=2) + "\n")
    print(f"\nwrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
