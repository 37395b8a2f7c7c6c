"""The paper's configuration 1 (Figs. 14-15): a vertical cantilever whose root is the joint.

Runs the four cases of the paper -- the constricted joint at n = 0.75 and 1.25 N/mm^2
(Eqs. 3, 17, 23) and the small-clearance joint at theta0 = 0.02 and 0.01 rad
(Eqs. 3, 17, 25, 37) -- with the dimensions of :mod:`jointnet.paper` (ours:
Fig. 13 of the paper is missing), and checks the frequency of every predicted cycle
against the bilinear oscillator of Eq. (1) run at the predicted amplitude. That
reference has no friction: it checks the frequency law, not the envelope.

Usage::

    python examples/paper_config1.py [OUT]      # default OUT = out/paper_config1

Writes ``OUT/<case>/{decay.csv, summary.json, log_decrement.png, frequency.png,
envelope.png}`` and ``OUT/results.json`` (every case's summary).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from jointnet._atomic import write_json
from jointnet.paper import Config1, config1_case
from jointnet.validation import json_safe, run_case, summary, write_run

CASES: dict[str, Config1] = {
    "constricted_n0.75": Config1(root="constricted", n=0.75e6),
    "constricted_n1.25": Config1(root="constricted", n=1.25e6),
    "small_clearance_theta0.02": Config1(root="small_clearance", theta0=0.02),
    "small_clearance_theta0.01": Config1(root="small_clearance", theta0=0.01),
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run every case into the folder ``argv[0]`` (default out/paper_config1)."""
    args = list(sys.argv[1:] if argv is None else argv)
    out = Path(args[0]) if args else Path("out") / "paper_config1"
    results = {}
    for label, cfg in CASES.items():
        run = run_case(config1_case(cfg), reference=True)
        write_run(run, out / label)
        s = summary(run)
        results[label] = s
        r = s["reference"]
        print(
            f"{label:28s} {s['n_cycles']:5d} cycles ({s['stop_reason']}), "
            f"f {s['freq_first_hz']:.4g} -> {s['freq_last_hz']:.4g} Hz, "
            f"frequency vs Eq. (1): max rel. error {r['max_freq_error']:.2e}"
        )
    write_json(out / "results.json", json_safe(results))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
