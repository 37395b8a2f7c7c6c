"""Looped joints against the exact reference: docs/validation-looped.md.

Usage::

    python scripts/make_looped_exact.py

The exact event-driven reference (``jointnet.sim.exact``) resolves the chatter of a few
gaps but not of a whole truss's: on the 2-bay mast's 48 clearance entries it completes
no cycle in 250 s. So the exact and the penalty references, and the prediction, are
compared here on sub-structures of the 2-bay mast (``jointnet example mast --bays 2``)
in which a few joints keep a clearance and every other joint is rigid: the truss and
its loops are the mast's, only the number of gaps changes. Each kept joint keeps one
translation clearance (``u1``; the exact reference has box gaps, the penalty one round
pins, which coincide on one DOF). Reported: t50 and t10 of the reference peak about the
centre (linear between cycle peaks), the first cycle's frequency, and the run times
side by side. The page is generated; do not edit it by hand.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "validation-looped.md"

#: The sub-structures: the joints that keep their clearance (on u1), and what they show.
CASES = (
    (2, ("knee_b0_c0",), "one knee of the lower bay"),
    (2, ("knee_b1_c0",), "one knee of the upper bay"),
    (2, ("batten_l2_c3_a",), "one batten pin at the top"),
    (2, ("knee_b0_c0", "knee_b1_c0"), "two knees in series on one longeron"),
    (6, ("knee_b1_c0",), "6-bay mast: one knee"),
    (
        6,
        tuple(f"knee_b{b}_c0" for b in range(6)),
        "6-bay mast: the six knees of one longeron, in series",
    ),
)
#: Gaps up to which the exact reference is run (beyond, its chatter takes hours).
EXACT_MAX_GAPS = 2
CYCLES = 250
WALL_S = 1800.0


def substructure(model, keep: tuple[str, ...], dof: str = "u1"):
    """The model with only the joints ``keep`` (by name prefix) keeping a clearance, on
    ``dof``; every other joint rigid."""
    names = {jn.name: jn for jn in model.joints}
    prefix = {n.split(":")[0]: n for n in names}
    missing = [k for k in keep if k not in prefix]
    if missing:
        raise KeyError(f"no joint {missing} in the model")
    kept = {prefix[k] for k in keep}
    i_dof = ("u1", "u2", "u3", "r1", "r2", "r3").index(dof)
    types = dict(model.joint_types)
    joints = []
    for jn in model.joints:
        jt = model.joint_types[jn.type]
        if jn.name in kept:
            states = tuple(
                s if (s != "clearance" or k == i_dof) else "rigid"
                for k, s in enumerate(jt.dof_states)
            )
            clear = np.where(np.arange(6) == i_dof, jt.clearance, 0.0)
            new = dataclasses.replace(
                jt, name=f"{jt.name}:sub", dof_states=states, clearance=clear
            )
        else:
            new = dataclasses.replace(
                jt, name=f"{jt.name}:rigid", kind="rigid", dof_states=("rigid",) * 6,
                clearance=np.zeros(6), k0=np.zeros(6),
            )  # fmt: skip
        types[new.name] = new
        joints.append(dataclasses.replace(jn, type=new.name))
    return dataclasses.replace(model, joints=tuple(joints), joint_types=types)


def _times(t, a) -> tuple[float, float]:
    from jointnet.validation import time_to_fraction

    t, a = np.asarray(t, float), np.asarray(a, float)
    return time_to_fraction(t, a, 0.5), time_to_fraction(t, a, 0.1)


def run_case(model, exact: bool = True) -> dict:
    from jointnet.decay.structure import predict_decay
    from jointnet.sim.exact import simulate_exact
    from jointnet.sim.penalty import simulate

    row: dict = {}
    for name, fn in (("exact", simulate_exact), ("penalty", simulate)):
        if name == "exact" and not exact:
            row.update(exact_s=math.nan, t50_exact=math.nan, t10_exact=math.nan,
                       f_exact=math.nan, stop_exact="not run", balance=math.nan)  # fmt: skip
            continue
        t0 = time.perf_counter()
        h = fn(model, cycles=CYCLES, wall_time=WALL_S)
        row[f"{name}_s"] = time.perf_counter() - t0
        a = np.asarray(h.peak_w) - h.w_centre
        row[f"t50_{name}"], row[f"t10_{name}"] = _times(h.peak_t, a)
        row[f"f_{name}"] = float(h.freq_hz[0]) if len(h.freq_hz) else math.nan
        row[f"stop_{name}"] = h.stop_reason
        if name == "exact":
            row["balance"] = float(h.settings.get("balance_error", math.nan))
    for law in ("auto", "paper"):
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            d = predict_decay(model, mode=1, impact_law=law)
            best = min(best, time.perf_counter() - t0)
        row[f"t50_{law}"], row[f"t10_{law}"] = _times(d.t_s, d.peak_m)
        row[f"f_{law}"] = float(d.freq_hz[0])
        row[f"pred_s_{law}"] = best
    return row


def main() -> int:
    from jointnet.catalogue import write_structure_files
    from jointnet.io import load

    rows = []
    bases = {}
    with tempfile.TemporaryDirectory() as tmp:
        for bays, keep, what in CASES:
            if bays not in bases:
                files = write_structure_files("mast", Path(tmp) / str(bays), force=True,
                                      options={"bays": bays})  # fmt: skip
                bases[bays] = load(files["model"])
            row = run_case(substructure(bases[bays], keep), exact=len(keep) <= EXACT_MAX_GAPS)
            row["keep"], row["what"] = keep, what
            rows.append(row)
            sys.stderr.write(f"{row}\n")

    from _tables import pct, write_page  # scripts/_tables.py

    lines = [
        "# Looped joints against the exact reference",
        "",
        "Generated by `python scripts/make_looped_exact.py` (do not edit by hand).",
        "Sub-structures of the 2- and 6-bay hinged masts (`jointnet example mast --bays N`,",
        "5 mm start peak at the tip, delta_sl = 0.01, e = 0.2): the listed joints keep their",
        "clearance on `u1`, every other joint is rigid, so each joint below sits in the",
        "mast's loops. The exact reference (rigid walls, Newton restitution,",
        "docs/simulate.md) does not resolve the chatter of the whole mast's 48 gaps in",
        "useful time; on these it does, and it checks the penalty reference",
        "(`jointnet simulate`) and the prediction (`auto`: the drop measured on each",
        "joint's own sides, docs/theory.md §4b; `paper`: Eq. 28 with the share mapping)",
        "on looped joints. Errors are against the exact reference, or against the penalty",
        "one where the exact one is not run (more than two gaps). Run times side by side",
        "in one process, one BLAS thread.",
        "",
        "| joints with a clearance | t50 exact s | t50 penalty (err) | t50 auto (err) | "
        "t50 paper (err) | t10 exact s | t10 penalty (err) | t10 auto (err) | "
        "t10 paper (err) | f1 exact / penalty / auto Hz | energy balance | "
        "run time exact / penalty / auto s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        # errors against the exact reference; against the penalty one where exact is not run
        exact = math.isfinite(r["t50_exact"])
        r50 = r["t50_exact"] if exact else r["t50_penalty"]
        r10 = r["t10_exact"] if exact else r["t10_penalty"]
        mark = "" if exact else " vs penalty"
        lines.append(
            f"| {', '.join(r['keep'])} ({r['what']}) | {r['t50_exact']:.4g} | "
            f"{r['t50_penalty']:.4g} ({pct(r['t50_penalty'], r['t50_exact'])}) | "
            f"{r['t50_auto']:.4g} ({pct(r['t50_auto'], r50)}{mark}) | "
            f"{r['t50_paper']:.4g} ({pct(r['t50_paper'], r50)}{mark}) | "
            f"{r['t10_exact']:.4g} | "
            f"{r['t10_penalty']:.4g} ({pct(r['t10_penalty'], r['t10_exact'])}) | "
            f"{r['t10_auto']:.4g} ({pct(r['t10_auto'], r10)}{mark}) | "
            f"{r['t10_paper']:.4g} ({pct(r['t10_paper'], r10)}{mark}) | "
            f"{r['f_exact']:.2f} / {r['f_penalty']:.2f} / {r['f_auto']:.2f} | "
            f"{r['balance']:.1e} | "
            f"{r['exact_s']:.3g} / {r['penalty_s']:.3g} / {r['pred_s_auto']:.3g} |"
        )
    lines += [
        "",
        "With more gaps the exact event loop slows sharply (each gap's chatter interleaves",
        "with the others'; on four parallel knees it completed no cycle in 600 s), which is",
        "why the whole trusses are checked against the penalty reference only",
        "(docs/validation.md).",
        "",
        "The six knees of one longeron of the 6-bay mast, in series, show what the sum of the",
        "joints measured one by one misses on a whole truss: together they decay barely",
        "faster than one of them alone, while the sum of their six measured drops is",
        "several times the loss. Joints in series share one load path, and the impacts of one",
        "take up relative motion that the others would otherwise stop. The measured law is",
        "right joint by joint; the interaction of joints in series is the open problem",
        "(docs/theory.md §4b).",
        "",
    ]
    write_page(PAGE, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
