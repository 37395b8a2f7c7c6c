"""The paper's configuration 2 against the exact event-driven reference: docs/validation-exact.md.

Usage::

    python scripts/make_exact_validation.py

For each variant (pin clearance eps = 1.0 and 0.5 mm, i.e. the paper's 6 and 7 mm pins
in the 8 mm hole; restitution e = 0 and 0.3; structural decrement delta_sl = 0 and
0.01): the prediction (``predict_decay`` with each impact law) and the exact reference
(the Craig-Bampton model of ``jointnet simulate`` with rigid walls and Newton restitution,
``jointnet.sim.exact``; the one-gap compiled kernel, which gives the same peaks as
``simulate --method exact``) from the same start peak, to the same floor. Reported:
t50 and t10 (time to 50 % and 10 % of the start peak about the centre), the frequency
of the first cycle, and the run times side by side (the prediction as the best of 3
warm calls). The page is generated; do not edit it by hand.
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
PAGE = ROOT / "docs" / "validation-exact.md"


def _t_frac(t: np.ndarray, a: np.ndarray, frac: float) -> float:
    """First time the peak about the centre is at or below ``frac`` of the start (s)."""
    ok = np.flatnonzero(a <= frac * a[0])
    return float(t[ok[0]]) if ok.size else math.nan


def exact_reference(model, amplitude: float, floor: float, max_cycles: int = 5000):
    """Peaks ``(t, a)`` of the exact reference of a one-gap model, and its run time (s)."""
    from jointnet.sim._gap1 import one_gap_arrays, run_one_gap
    from jointnet.sim.exact import FORCE_TOL, POS_TOL, STICK_VELOCITY, gap_system
    from jointnet.sim.joint_forces import CONTACT_FREQ_TOL
    from jointnet.sim.setup import _setup

    t0 = time.perf_counter()
    st = _setup(model, 1, amplitude, None, None, CONTACT_FREQ_TOL, constricted="rigid")
    gs = gap_system(st.cb, st.C, st.jf, st.joint_entries)
    eps = float(gs.eps[0])
    period = 2 * math.pi / st.omega_contact
    p_tol, f_tol = POS_TOL * eps, FORCE_TOL * abs(float(gs.K[0, 0])) * eps
    arrays = one_gap_arrays(gs, p_tol, f_tol)
    z0 = np.array(st.z0, dtype=float)
    peak_t, peak_w, n_imp, n_ev, imp, damp, e0, e1, stop, t_end, _ = run_one_gap(
        gs, arrays, z0, cycles=max_cycles, period=period, max_events=5_000_000,
        v_stick=STICK_VELOCITY * 2 * math.pi / period * eps, p_tol=p_tol, f_tol=f_tol,
        w_centre=st.w_centre, floor=floor,
    )  # fmt: skip
    run_s = time.perf_counter() - t0
    balance = abs(e0 - (e1 + imp + damp)) / abs(e0)
    return np.asarray(peak_t), np.asarray(peak_w) - st.w_centre, run_s, n_imp, balance


def predict(model, law: str):
    """Prediction's peaks and its time (best of 3 warm calls, s)."""
    from jointnet.decay.structure import predict_decay

    best = math.inf
    d = None
    for _ in range(4):
        t0 = time.perf_counter()
        d = predict_decay(model, 1, impact_law=law)
        best = min(best, time.perf_counter() - t0)
    t = np.r_[0.0, np.asarray(d.t_s)]
    a = np.r_[d.peak0, np.asarray(d.peak_m)]
    return t, a, best, float(d.freq_hz[0])


def main() -> int:
    from jointnet.catalogue import write_structure_files
    from jointnet.io import load

    rows = []
    for eps in (1.0e-3, 0.5e-3):
        for e in (0.0, 0.3):
            for dsl in (0.0, 0.01):
                with tempfile.TemporaryDirectory() as tmp:
                    files = write_structure_files(
                        "paper-config2", tmp, force=True, options={"eps": eps}
                    )
                    model = load(files["model"])
                jt = {k: dataclasses.replace(v, params={**v.params, "e": e})
                      for k, v in model.joint_types.items()}  # fmt: skip
                an = dataclasses.replace(model.analysis, delta_sl=dsl)
                model = dataclasses.replace(model, joint_types=jt, analysis=an)
                amp = float(model.analysis.amplitude)
                floor = float(model.analysis.amplitude_floor or 0.01 * amp)
                tx, ax, sim_s, n_imp, bal = exact_reference(model, amp, floor)
                row = {"eps_mm": eps * 1e3, "e": e, "delta_sl": dsl,
                       "t50_exact": _t_frac(tx, ax, 0.5), "t10_exact": _t_frac(tx, ax, 0.1),
                       "f_exact": 1.0 / (tx[1] - tx[0]) if tx.size > 1 else math.nan,
                       "sim_s": sim_s, "impacts": n_imp, "balance": bal}  # fmt: skip
                for law in ("auto", "paper"):
                    tp, ap, pred_s, f0 = predict(model, law)
                    row[f"t50_{law}"] = _t_frac(tp, ap, 0.5)
                    row[f"t10_{law}"] = _t_frac(tp, ap, 0.1)
                    row[f"f_{law}"] = f0
                    row[f"pred_s_{law}"] = pred_s
                rows.append(row)
                sys.stderr.write(f"{row}\n")

    from _tables import pct, write_page  # scripts/_tables.py

    lines = [
        "# Configuration 2 against the exact reference",
        "",
        "Generated by `python scripts/make_exact_validation.py` (do not edit by hand). The",
        "paper's configuration 2 (`jointnet example paper-config2`, pin at 0.55 m of the 1 m",
        "beam, reference at the pin node, start peak 20 mm, floor 0.4 mm) for both pins",
        "(eps = 1.0 and 0.5 mm), e = 0 and 0.3, delta_sl = 0 and 0.01. Reference: the exact",
        "event-driven solution of the same Craig-Bampton model (rigid walls, Newton",
        "restitution with the mass matrix, sticking contact; docs/simulate.md). Prediction:",
        "`predict_decay` with the default impact law (`auto`: the pin is a graph bridge, so",
        "its drop per cycle is measured on its own sides, docs/theory.md §4b; the pin being",
        "the mode's only clearance, the period measured there replaces the force law's) and",
        "with the paper's Eq. (28) (`paper`). Errors are prediction minus reference over",
        "reference. Targets (issue 11): t50 within 15 %, t10 within 20 %. Run with one BLAS",
        "thread: the measured tables sample a chaotic impact sequence, and the BLAS kernel's",
        "rounding moves them (docs/theory.md §4b, *Run-to-run sensitivity*).",
        "",
        "| eps mm | e | delta_sl | t50 exact s | t50 auto (err) | t50 paper (err) | "
        "t10 exact s | t10 auto (err) | t10 paper (err) | f1 exact / auto Hz | impacts | "
        "energy balance | run time exact / auto s (ratio) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['eps_mm']:.1f} | {r['e']:.1f} | {r['delta_sl']:.2f} | {r['t50_exact']:.3g} | "
            f"{r['t50_auto']:.3g} ({pct(r['t50_auto'], r['t50_exact'])}) | "
            f"{r['t50_paper']:.3g} ({pct(r['t50_paper'], r['t50_exact'])}) | "
            f"{r['t10_exact']:.3g} | {r['t10_auto']:.3g} ({pct(r['t10_auto'], r['t10_exact'])}) | "
            f"{r['t10_paper']:.3g} ({pct(r['t10_paper'], r['t10_exact'])}) | "
            f"{r['f_exact']:.3f} / {r['f_auto']:.3f} | {r['impacts']} | {r['balance']:.1e} | "
            f"{r['sim_s']:.3g} / {r['pred_s_auto']:.3g} ({r['sim_s'] / r['pred_s_auto']:.1f}) |"
        )
    lines += [
        "",
        "The run times were measured side by side in one process on the 2-core machine; the",
        "exact reference here is the compiled one-gap kernel (a Python event loop is about",
        "30x slower), so its ratio to the prediction is much smaller than the penalty",
        "reference's in docs/validation.md: the measured impact law itself runs 12-14 short",
        "exact simulations of the same kind (six or seven levels, two releases each, for the",
        "mode's one impacting joint), so on this one-gap structure the exact reference costs",
        "about as much as the prediction. The ratio that matters for a structure with many",
        "joints is against the penalty reference (docs/validation.md).",
        "",
    ]
    write_page(PAGE, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
