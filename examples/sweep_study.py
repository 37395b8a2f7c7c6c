"""Worked tolerance study of docs/sweep.md: the bundled 6-bay mast and the antenna.

Run: python examples/sweep_study.py [OUT_DIR] [N] [--img DIR]

For each structure, every joint's half clearance and restitution are drawn
independently (Latin hypercube, seed 1), ``N`` samples (default 256):

- mast: clearance uniform in [15, 35] um (nominal 25 um), restitution in [0.3, 0.8];
- antenna: clearance uniform in [30, 60] um (its joints span 31-62 um), restitution in
  [0.3, 0.8].

The restitution range straddles the knee of Eq. (28) at ``e = 0.4``: below it the
paper's calibration holds the impact loss constant, so a range inside [0, 0.4] would
change nothing. Latin hypercube rather than the default Sobol: with 144 and 240 columns
and a few hundred samples, some pairs of Sobol columns are strongly rank-correlated
(``design_correlation_max`` in summary.json: 0.75 for 144 columns and 256 points, LHS
0.23), which would mix their parameters' influence in the tornado chart.

Writes into OUT_DIR/<model>/ the tables (CSV), summary.json and the four plots, prints
the figures docs/sweep.md quotes (as Markdown), and with ``--img DIR`` copies the plots
to ``DIR/sweep-<model>-<plot>.png`` (docs/img for the page).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.report.sweep_plots import write_plots
from jointnet.sweeps.tables import write_tables

STUDIES = {
    "mast": ["joints.*.clearance=uniform(15e-6, 35e-6)", "joints.*.e=uniform(0.3, 0.8)"],
    "antenna": ["joints.*.clearance=uniform(30e-6, 60e-6)", "joints.*.e=uniform(0.3, 0.8)"],
}


def study(name: str, out: Path, n: int, img: Path | None = None) -> dict:
    """Run one structure's study into ``out``; return its summary (and its wall time)."""
    files = write_structure_files(name, out / "model", force=True)
    model = jointnet.load(files["model"])
    t = time.perf_counter()
    res = jointnet.sweep(model, STUDIES[name], n, seed=1, sampler="lhs")
    wall = time.perf_counter() - t
    write_tables(out, res, csv=True)
    plots = write_plots(out, res)
    if img is not None:
        img.mkdir(parents=True, exist_ok=True)
        for p in plots:
            shutil.copyfile(p, img / f"sweep-{name}-{p.name}")
    return {**res.summary, "wall_s": wall}


def report(name: str, s: dict) -> str:
    """The figures docs/sweep.md quotes, as Markdown."""
    q = s["quantiles"]

    def band(k, f="{:.3g}"):
        v = q.get(k)
        if v is None:
            return "not reached"
        return f"{f.format(v['p50'])} [{f.format(v['p5'])}, {f.format(v['p95'])}]"

    lines = [
        f"### {name}: {s['n']} samples, {s['columns']} parameters, {s['wall_s']:.0f} s",
        "",
        "| quantity | median [5 %, 95 %] |",
        "| --- | --- |",
        f"| t50 (s) | {band('t50_s')} |",
        f"| t10 (s) | {band('t10_s')} |",
        f"| first-cycle frequency (Hz) | {band('f_first_hz', '{:.4g}')} |",
        f"| frequency drop (Hz) | {band('f_drop_hz')} |",
        f"| last contact (s) | {band('last_contact_s')} |",
        "",
        f"not reached: {s['not_reached']}; stop reasons: {s['stop_reasons']}; largest rank "
        f"correlation between two design columns: {s['design_correlation_max']:.2f}",
        "",
        "| parameter | Spearman with t50 | with t10 |",
        "| --- | --- | --- |",
    ]
    corr = sorted(s["spearman"].items(), key=lambda kv: -abs(kv[1]["t50_s"] or 0.0))
    for k, v in corr[:6]:
        a, b = v["t50_s"], v["t10_s"]
        lines.append(f"| `{k}` | {a:+.2f} | {b:+.2f} |" if a is not None and b is not None
                     else f"| `{k}` | - | - |")  # fmt: skip
    lines += [
        "",
        "| joint | P(first to stop contact) | P(last) | switch amplitude (m) | "
        "last contact (s), median [5 %, 95 %] |",
        "| --- | --- | --- | --- | --- |",
    ]
    first = s["p_first_to_switch"]
    last = s["p_last_to_rattle"]
    keys = list(dict.fromkeys(list(first)[:3] + list(last)[:3]))
    for j in keys:
        ms = s["mode_switch"].get(j)
        amp = ms["switch_amplitude_m"] if ms else None
        lc = ms["last_contact_s"] if ms else None
        lines.append(
            f"| `{j}` | {first.get(j, 0.0):.2f} | {last.get(j, 0.0):.2f} | "
            + (f"{amp['p50']:.3g}" if amp else "-")
            + " | "
            + (f"{lc['p50']:.3g} [{lc['p5']:.3g}, {lc['p95']:.3g}]" if lc else "-")
            + " |"
        )
    return "\n".join(lines)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path, default=None)
    ap.add_argument("n", nargs="?", type=int, default=256)
    ap.add_argument("--img", type=Path, default=None, help="copy the plots here")
    ap.add_argument("--only", choices=sorted(STUDIES), default=None)
    a = ap.parse_args(argv)
    out = a.out if a.out is not None else Path(tempfile.mkdtemp())
    done = {}
    for name in STUDIES if a.only is None else [a.only]:
        done[name] = study(name, out / name, a.n, a.img)
        sys.stdout.write(report(name, done[name]) + "\n\n")
    return done


if __name__ == "__main__":
    main()
