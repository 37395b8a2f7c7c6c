"""Regenerate the figures and numbers of docs/examples/paper-config1.md and paper-config2.md.

Runs ``examples/paper_config1.py`` and ``examples/paper_config2.py`` into a temporary
folder, copies the figures the pages show into ``docs/img/`` (atomically) and prints the
numbers the pages quote (as Markdown tables), so that the pages can be checked against
a fresh run.

Usage::

    python scripts/make_example_docs.py [--img docs/img]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import tempfile
from pathlib import Path

from jointnet._atomic import atomic_open

ROOT = Path(__file__).resolve().parent.parent

FIGURES = {
    "paper_config1": {
        "constricted_n1.25": ("log_decrement", "frequency"),
        "constricted_n0.75": ("log_decrement",),
        "small_clearance_theta0.02": ("log_decrement", "frequency"),
        "small_clearance_theta0.01": ("log_decrement",),
    },
    "paper_config2": {
        "eps1.0": ("envelope", "frequency", "log_decrement"),
        "eps0.5": ("envelope", "frequency"),
    },
}


def _run(script: str, out: Path) -> dict:
    spec = importlib.util.spec_from_file_location(script, ROOT / "examples" / f"{script}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if mod.main([str(out)]) != 0:
        raise SystemExit(f"{script} failed")
    return json.loads((out / "results.json").read_text())


def _g(x: float | None) -> str:
    return "not reached" if x is None else f"{x:.4g}"


def _copy(src: Path, dst: Path) -> None:
    with atomic_open(dst, "wb") as fh:
        fh.write(src.read_bytes())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--img", type=Path, default=ROOT / "docs" / "img")
    parser.add_argument("--only", choices=tuple(FIGURES), help="run only this script")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for script, cases in FIGURES.items():
            if args.only and script != args.only:
                continue
            out = Path(tmp) / script
            results[script] = _run(script, out)
            for case, plots in cases.items():
                for plot in plots:
                    name = f"{script.replace('_', '-')}-{case}-{plot}.png"
                    _copy(out / case / f"{plot}.png", args.img / name)
                    print(f"wrote {args.img / name}")
    if "paper_config1" in results:
        _print_config1(results["paper_config1"])
    if "paper_config2" in results:
        _print_config2(results["paper_config2"])
    return 0


def _print_config1(r1: dict) -> None:
    print(
        "\n| case | cycles | stop | f first (Hz) | f last (Hz) | t 50 % (s) | t 10 % (s) | "
        "max freq error vs Eq. (1) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for case, s in r1.items():
        print(
            f"| {case} | {s['n_cycles']} | {s['stop_reason']} | {s['freq_first_hz']:.4g} | "
            f"{s['freq_last_hz']:.4g} | {_g(s['t50_s'])} | {_g(s['t10_s'])} | "
            f"{s['reference']['max_freq_error']:.1e} |"
        )


def _print_config2(r2: dict) -> None:
    print(
        "\n| eps | C calibrated | C simulated | C paper | envelope 10 % (rel.) | "
        "(of peak0) | envelope 40 % | frequency 10 % | constant C: envelope 10 % | "
        "constant C: frequency 10 % |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for case, s in r2.items():
        r, inv = s["reference"], s["investigation"]
        cc = inv["constant_C_to_10pct"]
        print(
            f"| {case} | {inv['C_calibrated_m_s']:.4g} | {inv['C_simulation_undamped_m_s']:.4g} |"
            f" {inv['C_paper_m_s']:.4g} | {r['max_envelope_error']:.4f} | "
            f"{r['max_envelope_error_of_peak0']:.4f} | "
            f"{inv['calibrated_to_40pct']['max_envelope_error']:.4f} | "
            f"{r['max_freq_error']:.5f} | {cc['max_envelope_error']:.3f} | "
            f"{cc['max_freq_error']:.4f} |"
        )


if __name__ == "__main__":
    sys.exit(main())
