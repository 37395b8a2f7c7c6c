"""The paper's configuration 2 (Fig. 16): a clamped-clamped beam with a pin joint.

The pin sits at 0.55 of the length (ours: Fig. 13 is missing; off centre so that the
halves differ, f_a != f_b), in an 8-mm hole with 6- and 7-mm pins (eps = 1.0 and
0.5 mm). The decay is predicted with Eq. (28) using the calibrated constants
(jointnet/data/impact_calibration.json) and, for comparison, the paper's; the
prediction also uses jointnet's amplitude law (decrement per cycle and frequency
as functions of a / eps, docs/theory.md), shipped in the same file; the
reference is the two-cantilever impact simulation with the same tip masses,
frequencies, clearance, restitution (0) and structural damping (delta_SL = 0.01).

Compared (the same extraction on both): the positive peaks of the mass-centre
displacement of the two tips, and the frequency of each cycle between up-going zero
crossings, down to 10 % of the initial peak (and 40 %). As an investigation of the
envelope error, ``C`` is also measured on the undamped simulation the way the
calibration measures it (line through the peaks down to 0.4 x0), and the prediction
is rerun with that ``C`` ("oracle").

Usage::

    python examples/paper_config2.py [OUT]      # default OUT = out/paper_config2

Writes ``OUT/eps<mm>/{decay.csv, summary.json, *.png}`` and ``OUT/results.json``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from jointnet._atomic import write_json
from jointnet.laws import PAPER_IMPACT
from jointnet.paper import Config2, config2_case, predict_case, prediction_curves
from jointnet.validation import compare_curves, json_safe, run_case, summary, write_run

CASES: dict[str, Config2] = {
    "eps1.0": Config2(eps=1.0e-3, amplitude_law=True),
    "eps0.5": Config2(eps=0.5e-3, amplitude_law=True),
}


def investigate(cfg: Config2, run) -> dict:
    """C of the simulation measured as the calibration does, and the oracle prediction."""
    from jointnet.calibration import measure_decrement_gradient

    case = run.case
    imp = case.mechanisms[0]
    system = replace(case.reference_system, damping_ratio=0.0)
    m = measure_decrement_gradient(system, cfg.peak, max_cycles=200)
    c_cal = imp.gradient(cfg.eps)
    oracle = replace(imp.calibration, kappa=imp.calibration.kappa * m.C / c_cal, source="oracle")
    case_o = replace(case, mechanisms=(replace(imp, calibration=oracle, amplitude_law=None),))
    pred_o = prediction_curves(case_o, predict_case(case_o), "prediction, C of the simulation")
    ref = run.refs[0]
    case_c = config2_case(replace(cfg, amplitude_law=False))
    pred_c = prediction_curves(case_c, predict_case(case_c))
    return {
        "constant_C_to_10pct": compare_curves(pred_c, ref, down_to=0.1).to_dict(),
        "C_calibrated_m_s": c_cal,
        "C_paper_m_s": replace(imp, calibration=PAPER_IMPACT).gradient(cfg.eps),
        "C_simulation_undamped_m_s": m.C,
        "C_simulation_fit_r2": m.fit.r2,
        "oracle_to_10pct": compare_curves(pred_o, ref, down_to=0.1).to_dict(),
        "calibrated_to_40pct": compare_curves(run.pred, ref, down_to=0.4).to_dict(),
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Run both clearances into the folder ``argv[0]`` (default out/paper_config2)."""
    args = list(sys.argv[1:] if argv is None else argv)
    out = Path(args[0]) if args else Path("out") / "paper_config2"
    results = {}
    for label, cfg in CASES.items():
        case = config2_case(cfg)
        run = run_case(case, reference=True)
        case_p = config2_case(cfg, calibration=PAPER_IMPACT)
        paper = prediction_curves(case_p, predict_case(case_p), "prediction, paper's constants")
        case_c = config2_case(replace(cfg, amplitude_law=False))
        const = prediction_curves(case_c, predict_case(case_c), "prediction, constant C (Eq. 28)")
        run = replace(run, extra=(paper, const))
        write_run(run, out / label)
        s = summary(run)
        s["investigation"] = investigate(cfg, run)
        results[label] = s
        r = s["reference"]
        inv = s["investigation"]
        print(
            f"{label}: down to 10 %: envelope max rel. error {r['max_envelope_error']:.3f} "
            f"({r['max_envelope_error_of_peak0']:.3f} of peak0), frequency "
            f"{r['max_freq_error']:.4f}; C calibrated {inv['C_calibrated_m_s']:.4g}, "
            f"simulated {inv['C_simulation_undamped_m_s']:.4g}, paper {inv['C_paper_m_s']:.4g} m/s"
        )
    write_json(out / "results.json", json_safe(results))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
