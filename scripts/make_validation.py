"""Compare prediction and simulation (as ``jointnet compare``) on every bundled structure
and write docs/validation.md from the numbers.

Usage::

    python scripts/make_validation.py [--wall-time S] [--only NAME ...] [--reuse | --repredict
        [--keep-timing]]

For each case: write the example's files (``jointnet example``), predict its decay
(:func:`jointnet.decay.from_model.predict_decay`) and simulate it
(:func:`jointnet.sim.penalty.simulate`) in the same process, and keep
``docs/validation/<case>/compare.json``, ``compare.png`` and ``history.pkl`` (the
simulation without its samples). ``--reuse`` keeps the cases whose compare.json exists
(to regenerate the page, or to add a case); ``--repredict`` redoes only the predictions
and the metrics against the saved simulations (after a change to the prediction), and
with ``--keep-timing`` keeps their saved timings (after a change to the metrics only). The page
reports every measured number, whether the issue's targets are met, and for a miss,
by how much and which of the prediction's loss mechanisms dominates it (from the
prediction's own breakdown of the loss factor), i.e. which assumption to blame.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "validation"
PAGE = ROOT / "docs" / "validation.md"

#: (case, example name, example options, note on the case)
CASES = [
    (
        "paper-config1-small-clearance",
        "paper-config1-small-clearance",
        {},
        "one rotational clearance (theta0) at the root of a vertical cantilever, gravity, "
        "small-clearance friction",
    ),
    (
        "paper-config1-constricted",
        "paper-config1-constricted",
        {},
        "one constricted (prestressed, rigid) root joint, gravity",
    ),
    (
        "paper-config2",
        "paper-config2",
        {},
        "beam fixed at both ends, off-centre pin with eps = 1.0 mm: impacts",
    ),
    (
        "paper-config2-eps0.5",
        "paper-config2",
        {"eps": 0.5e-3},
        "the same with the 7 mm pin, eps = 0.5 mm",
    ),
    (
        "mast-2bays",
        "mast",
        {"bays": 2},
        "2-bay hinged truss mast: knee and batten-end hinges of different clearances (10-40 um)",
    ),
    ("mast", "mast", {}, "6-bay hinged truss mast (the example's default)"),
    (
        "antenna",
        "antenna",
        {},
        "ETS-VIII-like 7-module hexagonal truss reflector, module-connection and rib hinges",
    ),
    (
        "mast-2bays-tip",
        "mast",
        {"bays": 2, "tip_mass": 2.0, "width": 0.5},
        "2-bay mast with a 2 kg tip mass, 0.5 m wide: a truss no law was developed on",
    ),
    ("mast-3bays", "mast", {"bays": 3}, "3-bay hinged truss mast: a truss no law was developed on"),
]


#: Wall-time limits of the simulations, s, where they differ from ``--wall-time``: long
#: enough for the reference to reach (or nearly reach) its 10 % time, so that the
#: comparison and the run-time ratio cover the decay a user would simulate.
WALL_TIME = {
    "paper-config1-small-clearance": 1200.0,
    "mast-2bays": 1800.0,
    "mast": 3600.0,
    "antenna": 3600.0,
    "mast-2bays-tip": 1800.0,
    "mast-3bays": 2400.0,
}


def run_case(case: str, example: str, options: dict, wall_time: float) -> dict:
    from jointnet.catalogue import write_structure_files
    from jointnet.io import load
    from jointnet.report.compare_plots import plot_compare
    from jointnet.sim.penalty import simulate
    from jointnet.validation.structure import compare_structure

    with tempfile.TemporaryDirectory() as tmp:
        files = write_structure_files(example, tmp, force=True, options=options)
        model = load(files["model"])
        mode = int(model.analysis.decay_modes[0])
        t0 = time.perf_counter()
        decay, history, info = compare_structure(
            model, mode, lambda: simulate(model, mode=mode, wall_time=wall_time, progress=False)
        )
        info["wall_s"] = time.perf_counter() - t0
        info["metrics_paper"] = _metrics_paper(model, history, info)
    info = {"model": example, **info}
    info["options"] = options
    info["n_joints"] = len(history.joint_names)
    info["n_joint_dofs"] = int(history.settings["n_joint_dofs"])
    info["prediction"]["loss_share"] = loss_share(decay)
    info["prediction"]["loss_share_over"] = "cycles to 50 %"
    info["prediction"]["peak0_m"] = float(decay.peak0)
    info["simulation"]["amplitude_centre_m"] = float(history.amplitude[0])
    info["simulation"]["contact_hardness"] = history.settings["contact_hardness"]
    info["simulation"]["contact_freq_error"] = history.settings["contact_freq_error"]
    out = OUT / case
    from jointnet._atomic import write_json

    write_json(out / "compare.json", info)
    save_history(out / "history.pkl", history)
    plot_compare(out / "compare.png", history, decay, title=f"{case}: {example} {options or ''}")
    return info


def save_history(path: Path, history) -> None:
    """The simulation without its samples (peaks, frequencies, contacts), for --repredict."""
    import dataclasses
    import pickle

    from jointnet._atomic import atomic_open

    slim = dataclasses.replace(
        history, t=np.zeros(0), w=np.zeros(0), settings=dict(history.settings)
    )
    with atomic_open(path, "wb") as fh:
        pickle.dump(slim, fh)


def repredict(case: str, example: str, options: dict, keep_timing: bool = False) -> dict | None:
    """Redo the prediction and the metrics of a saved case against its saved simulation.

    ``keep_timing``: keep the saved prediction timings (when only the metrics changed,
    the prediction's run time is the one measured next to the simulation's)."""
    import pickle

    from jointnet._atomic import write_json
    from jointnet.catalogue import write_structure_files
    from jointnet.io import load
    from jointnet.report.compare_plots import plot_compare
    from jointnet.validation import compare_metrics, time_prediction

    path = OUT / case / "history.pkl"
    if not path.exists():
        return None
    info = json.loads((OUT / case / "compare.json").read_text())
    with path.open("rb") as fh:
        history = pickle.load(fh)  # written by this script
    with tempfile.TemporaryDirectory() as tmp:
        model = load(write_structure_files(example, tmp, force=True, options=options)["model"])
        decay, first_s, pred_s = time_prediction(model, info["mode"], amplitude=info["amplitude"])
        info["metrics_paper"] = _metrics_paper(model, history, info)
    info["metrics"] = compare_metrics(history, decay)
    # The simulation was timed in an earlier run: the ratio is marked as not of one run.
    if not keep_timing:
        info["timing"].update(
            prediction_s=pred_s,
            prediction_first_call_s=first_s,
            ratio_sim_over_pred=info["timing"]["simulation_s"] / pred_s,
            ratio_first_call=info["timing"]["simulation_s"] / first_s,
            repredicted=True,
        )
    info["prediction"].update(
        n_cycles=decay.n_cycles,
        stop_reason=decay.stop_reason,
        f_contact_hz=decay.f_contact_hz,
        f_floating_hz=decay.f_floating_hz,
        loss_share=loss_share(decay),
        loss_share_over="cycles to 50 %",
    )
    write_json(OUT / case / "compare.json", info)
    plot_compare(
        OUT / case / "compare.png", history, decay, title=f"{case}: {example} {options or ''}"
    )
    return info


def loss_share(decay) -> dict:
    """Share of each loss mechanism in the prediction's loss factor over the cycles that
    take the peak down to 50 % (at least one): the mechanism that sets t50."""
    a = np.r_[decay.peak0, decay.peak_m]
    n = int(np.searchsorted(-a, -0.5 * a[0])) or 1
    xi = {k: float(np.nansum(np.asarray(v)[:n])) for k, v in decay.xi_mechanism.items()}
    total = sum(xi.values()) or 1.0
    return {k: v / total for k, v in xi.items()}


def refresh_share(case: str, example: str, options: dict, info: dict) -> dict:
    """Recompute the loss shares of a saved case (the prediction only)."""
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.structure import predict_decay
    from jointnet.io import load

    with tempfile.TemporaryDirectory() as tmp:
        model = load(write_structure_files(example, tmp, force=True, options=options)["model"])
        info["prediction"]["loss_share"] = loss_share(predict_decay(model, info["mode"]))
    info["prediction"]["loss_share_over"] = "cycles to 50 %"
    from jointnet._atomic import write_json

    write_json(OUT / case / "compare.json", info)
    return info


def _pct(x) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{100 * x:+.1f} %"


#: Issue 6: the prediction at least this many times faster than the simulation.
RATIO_TARGET = 1000.0


def _ratio_met(x) -> bool | None:
    return None if x is None else bool(x >= RATIO_TARGET)


def _ratio(x) -> str:
    return "n/a" if x is None else f"{x:,.0f}"


def _s(x) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def _mark(ok) -> str:
    return {True: "met", False: "missed", None: "n/a"}[ok]


def _equal_peak(fr: dict):
    """The signed worst frequency error at equal peak (its magnitude in older records)."""
    return fr.get("worst_rel_err_by_amplitude", fr.get("max_rel_err_by_amplitude"))


def diagnosis(info: dict) -> list[str]:
    """Which assumption a miss points to, from the numbers (no judgement by hand)."""
    m, p, s = info["metrics"], info["prediction"], info["simulation"]
    lines = []
    share = p.get("loss_share", {})
    top = max(share, key=share.get) if share else None
    ts, tp = m["t50"]["sim_s"], m["t50"]["pred_s"]
    if ts and tp:
        ratio = ts / tp
        faster = "faster" if tp < ts else "slower"
        lines.append(
            f"The prediction decays {faster} than the reference: t50 {tp:.3g} s against "
            f"{ts:.3g} s, i.e. its loss per cycle is about {ratio:.2f} x the reference's. "
            f"Over the cycles down to 50 % its dominant loss mechanism is **{top}** "
            f"({100 * share.get(top, 0):.0f} % of the summed loss factor), so that law's "
            "assumption carries the miss."
        )
    elif ts is None:
        lines.append(
            "The reference did not reach 50 % within the run "
            f"(stop: {s['stop_reason']}); t50 cannot be compared."
        )
    if s.get("friction_not_modelled"):
        lines.append(
            "The reference has no friction for the constricted joints "
            f"({', '.join(s['friction_not_modelled'][:4])}): they are rigid in the FE "
            "model, so the paper's micro-slip loss (Eq. 23) has nothing to act on in the "
            "simulation; here the comparison measures that loss's whole size."
        )
    if s.get("microslip_joints"):
        lines.append(
            "The reference models the constricted joints "
            f"({', '.join(s['microslip_joints'][:4])}) by micro-slip: an Iwan element of "
            "Jenkins sliders along the contact length on the joint's released bending "
            "rotation (docs/simulate.md, *Constricted joints*)."
        )
    fr = m["freq"]
    if fr["max_rel_err"] is not None and fr["max_rel_err"] > 0.02:
        by_a = fr["max_rel_err_by_amplitude"]
        text = (
            f"Frequency: first cycle {fr['first_pred_hz']:.4g} Hz predicted, "
            f"{fr['first_sim_hz']:.4g} Hz simulated; the largest cycle error "
            f"{_pct(fr['max_rel_err'])} (rms {_pct(fr['rms_rel_err'])}); at equal peak "
            f"the worst {_pct(_equal_peak(fr))}, median "
            f"{_pct(fr.get('median_rel_err_by_amplitude'))}, worst single cycle "
            f"{_pct(fr.get('worst_rel_err_by_amplitude_per_cycle'))}. "
        )
        if by_a is not None and by_a <= 0.02:
            text += (
                "At equal peak the frequency law holds: the error at equal cycle comes "
                "from the envelope drifting."
            )
        elif by_a is not None and by_a <= 0.05:
            text += (
                "At equal peak the frequency is within issue 11's 5 % (not issue 6's 2 %): "
                "most of the error at equal cycle comes from the envelope drifting."
            )
        else:
            worst = fr.get("worst_rel_err_by_amplitude")
            side = "" if worst is None else (" high" if worst > 0 else " low")
            from jointnet.impact.collective import COLLECTIVE_MAX_ENTRIES

            n_dofs = int(info.get("n_joint_dofs") or 0)
            collective = int(info.get("n_joints") or 0) > 1 and n_dofs <= COLLECTIVE_MAX_ENTRIES
            if collective:
                text += (
                    f"Even at equal peak the prediction's frequency is{side or ' off'} "
                    "where it is worst: its period is the collective measurement's (every "
                    "clearance free, box gaps and rigid walls, Moreau-Jean from the "
                    "release; docs/theory.md §4c), whose frequency collapses at somewhat "
                    "larger peaks than the penalty reference's (round holes, penalty "
                    "contact) where the last joints open."
                )
            elif int(info.get("n_joints") or 0) > 1:
                text += (
                    f"Even at equal peak the prediction's frequency is{side or ' off'} "
                    "where it is worst: its force law (one mode; breakpoints at the "
                    "joints' own eps_ref, each read with the others in contact; the "
                    "contact mode's modal mass in every state) does not follow the "
                    "reference's small peaks; docs/force-law.md §1.1 and "
                    "docs/validation-series.md §2 compare other constructions of its "
                    "breakpoints."
                )
            else:
                text += (
                    f"Even at equal peak the prediction's frequency is{side or ' off'}: its "
                    "force law (one mode, joints switching at their eps_ref, the contact "
                    "mode's modal mass in every state) does not follow the reference; "
                    "docs/force-law.md (*The one-mass reading against the structure*) "
                    "measures why on the single-joint cases."
                )
        lines.append(text)
    lc = m["last_contact"]
    if lc["max_abs_err_rel_decay_time"] is not None and lc["max_abs_err_rel_decay_time"] > 0.1:
        worst = max(
            (j for j in lc["joints"] if j["err_rel_decay_time"] is not None),
            key=lambda j: abs(j["err_rel_decay_time"]),
        )
        lines.append(
            f"Last contact: worst joint {worst['name']}, predicted "
            f"{_s(worst['last_contact_pred_s'])} s, simulated "
            f"{_s(worst['last_contact_sim_s'])} s. In the reference, joints "
            "keep touching after the peak has fallen below their eps_ref: the higher "
            "modes and the other joints' rattling move them, which the one-mode force law "
            "does not."
        )
    if s["stopped_early"]:
        lines.append(
            f"The simulation hit its wall-time limit after {s['n_cycles']} cycles: "
            "the times it did not reach are n/a."
        )
    if s.get("stop_reason") == "no_crossing":
        lines.append(
            "The reference stopped oscillating about its centre after "
            f"{s['n_cycles']} cycles (stop: no_crossing): the structure settled off the "
            "centre, held by the joint's friction; later times are n/a."
        )
    t = info["timing"]
    if t.get("ratio_sim_over_pred") is not None and t["ratio_sim_over_pred"] < RATIO_TARGET:
        lines.append(
            f"Run time: the prediction took {t['prediction_s']:.3g} s against the "
            f"simulation's {t['simulation_s']:.4g} s ({_ratio(t['ratio_sim_over_pred'])} x, "
            f"below the {RATIO_TARGET:,.0f} x target). With {info['n_joints']} joints "
            f"({info['n_joint_dofs']} clearance DOFs) the prediction's time is mostly the "
            "collective measurement (the structure's gap system stepped by Moreau-Jean "
            "down to 10 % of the start, docs/theory.md §4c), then the nested release "
            "states' Ritz eigenproblems (one per joint, up to three vectors per released "
            "DOF); issue 11's target is 100 x."
        )
    return lines


def _paper(info: dict) -> str:
    """The t50 cell of the prediction with Eq. (28) (``metrics_paper``), if it was made."""
    mp = info.get("metrics_paper")
    if not mp:
        return "n/a"
    return f"{_s(mp['t50']['pred_s'])} ({_pct(mp['t50']['rel_err'])})"


def _metrics_paper(model, history, info: dict) -> dict:
    """compare_metrics of the prediction with ``impact_law = "paper"`` (Eq. 28)."""
    from jointnet.decay.structure import predict_decay
    from jointnet.validation import compare_metrics

    decay = predict_decay(model, info["mode"], amplitude=info["amplitude"], impact_law="paper")
    return compare_metrics(history, decay)


def page(results: list[tuple[str, str, dict, str, dict]], wall_time: float) -> str:
    from jointnet.impact.collective import COLLECTIVE_MAX_ENTRIES

    rows = []
    for case, _ex, _opt, _note, info in results:
        m, t = info["metrics"], info["timing"]
        rows.append(
            f"| {case} | {info['n_joints']} ({info['n_joint_dofs']}) | "
            f"{info['simulation']['n_cycles']} ({info['simulation']['stop_reason']}) | "
            f"{_s(m['t50']['sim_s'])} / {_s(m['t50']['pred_s'])} ({_pct(m['t50']['rel_err'])}) | "
            f"{_s(m['t10']['sim_s'])} / {_s(m['t10']['pred_s'])} ({_pct(m['t10']['rel_err'])}) | "
            f"{_paper(info)} | "
            f"{_pct(m['freq']['max_rel_err'])} ({_pct(_equal_peak(m['freq']))}) | "
            f"{_pct(m['last_contact']['max_abs_err_rel_decay_time'])} | "
            f"{_ratio(t['ratio_sim_over_pred'])} |"
        )
    lines = [
        "# Validation: the prediction against the time-domain reference",
        "",
        "Generated by `python scripts/make_validation.py` (do not edit by hand). Each case's",
        "numbers were measured in one run of it for that case (`--only CASE`; the page",
        "collects them with `--reuse`). For each example, `jointnet compare` ran",
        "`predict_decay` (the cycle-by-cycle prediction from the paper's laws) and",
        "`simulate` (a Craig-Bampton model on the joint DOFs with penalty contact,",
        "restitution dashpots, Coulomb friction and modal structural damping, integrated in",
        "time: docs/simulate.md) on the same model, mode and initial peak, in the same",
        "process. The simulations ran under a wall-time limit ("
        + ", ".join(f"{c} {w:.0f} s" for c, w in WALL_TIME.items())
        + f", {wall_time:.0f} s for the others); a case stopped by it says so.",
        "The run-time ratio is the simulation's time over the prediction's, each from the",
        "model to its result (assembly, reduction and modes included in both), in one",
        "process: the prediction as the best of 3 warm calls, as `timeit` does (its first",
        "call, which also pays ~0.25 s of scipy's lazy imports, is in compare.json as",
        "`prediction_first_call_s`). The runs used one BLAS thread, and at most two cases",
        "ran at once on this 2-core machine, each on its own core.",
        "",
        "Targets (issue 6): time to 50 % within 10 %, frequency per cycle within 2 %, each",
        "joint's last contact within 10 % of the decay time; the prediction at least",
        "1,000 x faster than the simulation. Issue 11: t50 within 15 % and t10 within",
        "20 % on the paper's configurations against the exact reference (docs/validation-",
        "exact.md), t50 within 20 % on the masts and the antenna, the prediction at",
        "least 100 x faster than the reference; the frequency at equal peak within 5 %.",
        "",
        "Frequency: the column's first number is the largest error of a cycle against the",
        "reference's cycle of the same index; the second, in brackets, the worst at equal",
        "peak with its sign (negative: the prediction below the reference): the",
        "prediction's frequency law at each reference cycle's mean peak, over windows of",
        "two reference cycles, whose peak-to-peak times carry the higher modes' ripple",
        "(jointnet.validation.frequency gives the reasons and the checks).",
        "",
        "Impact law: the default `auto` (docs/theory.md §4b): every impacting joint's drop",
        "per cycle is measured on its own sides, the bridge pin of configuration 2, the",
        "trusses' joints in loops and joints with a side on a support (configuration 1's",
        "root, the antenna's hinges at its supports) alike; levels a factor sqrt(3) apart up",
        "to `rho = 50`, two releases per level where one joint carries the mode's impacts, and",
        "a level whose peaks beat read from its impacts' dissipated energy. Configuration 2,",
        "whose pin is the mode's only clearance, also steps with the period measured there;",
        "configuration 1's small-clearance root (one clearance, a supported side) with the",
        "contact mode's projected crossing speed (docs/theory.md §1). The masts (at most",
        f"{COLLECTIVE_MAX_ENTRIES} clearance entries) scale the joints' drops and the force "
        "law's period to the",
        "collective measurement: the structure with every clearance free, stepped by",
        "Moreau-Jean from the release (docs/theory.md §4c); the antenna (240 entries, beyond",
        "that measurement's cost guard) adds its joints' drops and steps with the force",
        "law's period, whose breakpoints are the joints' own eps_ref (scaling them to the",
        "contact branch's offset by virtual work, an option, is measured in",
        "docs/force-law.md §1.1). The column `t50 Eq. 28` is the same prediction",
        "with `impact_law = \"paper\"` (Eq. 28 with the share mapping) against the same",
        "reference; with it the configuration 1 cases have no impact loss (a supported side;",
        "Sec. III). The constricted case's reference slides (micro-slip, docs/simulate.md).",
        "",
        "The trusses' references were re-run in this release: the penalty reference now gives",
        "a round pin its stiffer entry's contact stiffness where the softer one would move the",
        "mode (docs/simulate.md); with the softer one the antenna's reference had followed a",
        "spurious 7.3 Hz mode from a release shape holding 6e5 J (its earlier t50 of 17.7 s",
        "was of that motion), and the masts' first mode was 2-3 % low. They were made on a",
        "machine carrying several other jobs, so the mast's and the antenna's stopped at",
        "their wall-time limit before t10. The run-time ratios of the re-predicted cases put",
        "a prediction timed on that loaded machine against a simulation timed in its own run.",
        "",
        "| case | joints (DOFs) | sim cycles (stop) | t50 sim / pred, s (error) | "
        "t10 sim / pred, s (error) | t50 Eq. 28, s (error) | freq max error (at equal "
        "peak) | last contact max error / decay time | run time sim / pred |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        'Errors are prediction minus simulation, relative to the simulation. "n/a": the',
        "quantity was not reached in the run, or does not exist (no clearance joint).",
        "",
        "How far the reference itself can be trusted on the late, rattling part of a decay:",
        "before every ARPACK solve started from a fixed vector (`modes.arpack_start`), two",
        "runs of the 6-bay mast differed only in that start, i.e. in the modes at ARPACK's",
        "1e-8 tolerance. They gave nearly the same t50 (0.419 s and 0.412 s; 0.415 s in the",
        "run on this page), but t10 17.6 s and 3.4 s (14.1 s here) and worst last-contact",
        "errors of 166 % and 893 % of the decay time (223 % here). Once many joints rattle",
        "near the 10 % level, the contact sequence is chaotic, and t10 and the last",
        "contacts of such a run are one sample of it. The runs are now reproducible bit for",
        "bit; the sensitivity remains.",
        "",
    ]
    for case, ex, opt, note, info in results:
        m = info["metrics"]
        lines += [
            f"## {case}",
            "",
            f"{note}. Example `{ex}` {json.dumps(opt) if opt else ''}; mode {info['mode']}, "
            f"initial peak {info['amplitude']:.4g} m. Simulation: {info['simulation']['n_cycles']} "
            f"cycles, {info['simulation']['integrator']} integrator, "
            f"{info['simulation']['n_modes']} fixed-interface modes, stop: "
            f"{info['simulation']['stop_reason']}; prediction: {info['prediction']['n_cycles']}"
            f" cycles, stop: {info['prediction']['stop_reason']}. Run times: prediction "
            f"{info['timing']['prediction_s']:.3g} s (first call "
            f"{info['timing'].get('prediction_first_call_s', float('nan')):.3g} s), simulation "
            f"{info['timing']['simulation_s']:.3g} s"
            + (
                " (the prediction re-timed in a later run)"
                if info["timing"].get("repredicted")
                else ""
            )
            + ".",
            "",
            f"- t50: {_mark(m['met']['t50'])} ({_pct(m['t50']['rel_err'])}); frequency: "
            f"{_mark(m['met']['freq'])} ({_pct(m['freq']['max_rel_err'])}); last contact: "
            f"{_mark(m['met']['last_contact'])} "
            f"({_pct(m['last_contact']['max_abs_err_rel_decay_time'])}); run-time ratio: "
            f"{_mark(_ratio_met(info['timing']['ratio_sim_over_pred']))} "
            f"({_ratio(info['timing']['ratio_sim_over_pred'])} x, target >= "
            f"{RATIO_TARGET:,.0f} x; first call "
            f"{_ratio(info['timing'].get('ratio_first_call'))} x).",
            "- Predicted loss shares (cycles down to 50 %): "
            + ", ".join(
                f"{k} {100 * v:.0f} %" for k, v in info["prediction"].get("loss_share", {}).items()
            )
            + ".",
            "",
        ]
        lines += [f"{d}" for d in diagnosis(info)] + [""]
        lines += [f"![{case}](validation/{case}/compare.png)", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wall-time", type=float, default=240.0)
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument(
        "--repredict",
        action="store_true",
        help="redo only the predictions and metrics against the saved simulations",
    )
    ap.add_argument(
        "--keep-timing",
        action="store_true",
        help="with --repredict: keep the saved prediction timings (the prediction unchanged)",
    )
    args = ap.parse_args(argv)
    from jointnet._atomic import write_text

    results = []
    for case, ex, opt, note in CASES:
        path = OUT / case / "compare.json"
        if args.repredict and (args.only is None or case in args.only):
            info = repredict(case, ex, opt, keep_timing=args.keep_timing)
            if info is not None:
                results.append((case, ex, opt, note, info))
            continue
        if (args.only is not None and case not in args.only) or (args.reuse and path.exists()):
            if path.exists():
                info = json.loads(path.read_text())
                if "loss_share_over" not in info["prediction"]:
                    info = refresh_share(case, ex, opt, info)
                results.append((case, ex, opt, note, info))
            continue
        sys.stderr.write(f"{case} ...\n")
        try:
            info = run_case(case, ex, opt, WALL_TIME.get(case, args.wall_time))
        except Exception as exc:  # a failing case is reported, not fatal
            sys.stderr.write(f"{case}: failed: {exc}\n")
            continue
        results.append((case, ex, opt, note, info))
        write_text(PAGE, page(results, args.wall_time))
    write_text(PAGE, page(results, args.wall_time))
    return 0


if __name__ == "__main__":
    sys.exit(main())
