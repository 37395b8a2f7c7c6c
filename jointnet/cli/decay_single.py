"""``jointnet decay-single``: the free decay of one joint, cycle by cycle (Sec. II.E).

Two ways to give the joint:

- a bundled configuration of the paper (``--example paper-config2``,
  ``paper-config1-constricted``, ``paper-config1-small-clearance``: the names of
  ``jointnet example``, :mod:`jointnet.catalogue`, :mod:`jointnet.paper`; the old names
  ``config2``, ... still work for one release, with a ``warning:`` line), with overrides
  ``--theta0`` (rad), ``--sigma`` (Pa), ``--eps`` (m), ``--peak`` (m), ``--restitution``,
  ``--delta-sl`` and ``--impact-constants calibrated|paper``;
- explicit parameters: ``--f0 --f1 --clearance --peak`` (Hz, Hz, m, m), optional
  ``--stiffness`` (N/m), ``--delta-sl`` and an impact joint ``--fa --fb --mass-ratio
  --restitution`` (Eq. 28 with the calibrated constants unless
  ``--impact-constants paper`` or ``--calibration FILE``).

Writes into ``-o DIR`` (default ``out/<name>``), all atomically:

- ``decay.csv``: per cycle ``cycle, t_s, peak_m, a_m, freq_hz, xi, xi_<mechanism>...,
  delta_a_paper, delta_a_exact`` (the decrement of the overshoot ``a``, Eq. 36);
- ``summary.json``: the inputs, the readings used, times to decay to 50 % and 10 % of
  the initial peak, first and last frequency (and, with ``--reference``, the agreement
  with the time-domain reference);
- ``log_decrement.png``, ``frequency.png``, ``envelope.png`` (unless ``--no-plot``).

``--reference`` also runs the time-domain reference (configuration 1: the bilinear
oscillator of Eq. 1 with structural damping only; configuration 2: the two-cantilever
impact simulation) and overlays it. ``--json`` prints the summary and the per-cycle
arrays on stdout. The run, its summary and its files are
:mod:`jointnet.validation.single`; this module only reads the options.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from jointnet._validate import number
from jointnet.errors import InputError

HELP = "free decay of a single joint, cycle by cycle (paper examples or explicit parameters)"

_EXPLICIT = ("f0", "f1", "clearance", "stiffness", "fa", "fb", "mass_ratio")


def add_args(parser: argparse.ArgumentParser) -> None:
    """Add the subcommand's options."""
    from jointnet.paper.configurations import CONFIGURATION_NAMES

    g = parser.add_argument_group("paper configuration")
    g.add_argument(
        "--example",
        metavar="NAME",
        help="a bundled paper configuration: " + ", ".join(CONFIGURATION_NAMES),
    )
    g.add_argument(
        "--theta0", type=float, help="rotating-free angle, rad (paper-config1-small-clearance)"
    )
    g.add_argument(
        "--sigma", type=float, help="constricting stress n, Pa (paper-config1-constricted)"
    )
    g.add_argument(
        "--eps", type=float, help="clearance, m (paper-config2: half clearance of the pin)"
    )
    e = parser.add_argument_group("explicit parameters")
    e.add_argument("--f0", type=float, help="noncontact frequency, Hz")
    e.add_argument("--f1", type=float, help="contact frequency, Hz")
    e.add_argument("--clearance", type=float, help="half clearance eps, m")
    e.add_argument("--stiffness", type=float, help="modal stiffness k, N/m (default 1)")
    e.add_argument("--fa", type=float, help="impact: noncontact frequency of side a, Hz")
    e.add_argument("--fb", type=float, help="impact: noncontact frequency of side b, Hz")
    e.add_argument("--mass-ratio", type=float, help="impact: m_a/m_b <= 1 (default 1)")
    c = parser.add_argument_group("common")
    c.add_argument("--peak", type=float, help="initial peak displacement, m")
    c.add_argument("--restitution", type=float, help="impact: coefficient of restitution")
    c.add_argument("--delta-sl", type=float, help="structural decrement (default 0.01)")
    c.add_argument(
        "--impact-constants",
        choices=("calibrated", "paper"),
        default="calibrated",
        help="constants of Eq. (28) (default: calibrated, jointnet/data/impact_calibration.json)",
    )
    c.add_argument("--calibration", type=Path, help="an impact calibration JSON file")
    c.add_argument(
        "--amplitude-law",
        action="store_true",
        help="paper-config2: the amplitude-dependent impact law tabulated from the two-cantilever "
        "simulation (docs/calibration.md) instead of the constant C of Eq. (28)",
    )
    c.add_argument("--cycles", type=int, help="at most this many cycles")
    c.add_argument("--reference", action="store_true", help="also run the time-domain reference")
    c.add_argument("--no-plot", action="store_true", help="skip the PNG plots")
    c.add_argument("-o", "--out", type=Path, help="output folder (default out/<name>)")
    c.add_argument(
        "--force", action="store_true", help="replace an earlier run's files in the folder"
    )


def _finite(value: float | None, item: str, *, positive: bool = False) -> float | None:
    return None if value is None else number(value, item, strict=positive)


def _calibration(args: argparse.Namespace) -> Any:
    from jointnet.laws import PAPER_IMPACT, load_impact_calibration
    from jointnet.paper.impact_data import calibrated_impact

    if args.calibration is not None:
        return load_impact_calibration(args.calibration)
    return calibrated_impact() if args.impact_constants == "calibrated" else PAPER_IMPACT


def build_case(args: argparse.Namespace) -> Any:
    """The :class:`~jointnet.paper.cases.SingleJointCase` the options describe."""
    from jointnet.paper.cases import SingleJointCase, case_from_config
    from jointnet.paper.configurations import canonical_name, configuration

    explicit = [k for k in _EXPLICIT if getattr(args, k, None) is not None]
    for item in ("theta0", "sigma", "eps", "peak", "restitution", "delta_sl", *_EXPLICIT):
        _finite(getattr(args, item, None), "--" + item.replace("_", "-"))
    if args.cycles is not None and args.cycles < 1:
        raise InputError(f"must be >= 1, got {args.cycles}", item="--cycles")
    if args.example and explicit:
        raise InputError(
            "give either --example or explicit parameters, not both "
            f"(--{explicit[0].replace('_', '-')})",
            item="--example",
        )
    name = None
    if args.example:
        try:  # an old name warns (the CLI prints it as a warning: line)
            name = canonical_name(args.example)
        except InputError as err:
            raise InputError(err.reason, item="--example") from None
    if args.amplitude_law and name != "paper-config2":
        raise InputError("only for --example paper-config2", item="--amplitude-law")
    if name is not None:
        if args.theta0 is not None and name != "paper-config1-small-clearance":
            raise InputError("only for --example paper-config1-small-clearance", item="--theta0")
        if args.sigma is not None and name != "paper-config1-constricted":
            raise InputError("only for --example paper-config1-constricted", item="--sigma")
        if args.restitution is not None and name != "paper-config2":
            raise InputError("only for --example paper-config2", item="--restitution")
        over: dict[str, Any] = {
            "peak": args.peak,
            "delta_sl": args.delta_sl,
            "eps": args.eps,
        }
        if name == "paper-config1-small-clearance":
            over["theta0"] = args.theta0
        elif name == "paper-config1-constricted":
            over["n"] = args.sigma
        else:
            over["restitution"] = args.restitution
            over["impact_constants"] = args.impact_constants
            over["amplitude_law"] = True if args.amplitude_law else None
        cfg = configuration(name, **over)
        cal = _calibration(args) if name == "paper-config2" else None
        case = case_from_config(cfg, cal)
    else:
        if args.theta0 is not None or args.sigma is not None or args.eps is not None:
            raise InputError("--theta0/--sigma/--eps go with --example", item="--example")
        missing = [k for k in ("f0", "f1", "clearance", "peak") if getattr(args, k) is None]
        if missing:
            raise InputError(
                "give --example NAME, or --f0 --f1 --clearance --peak (missing: "
                + ", ".join("--" + m for m in missing)
                + ")",
                item="--example",
            )
        case = _explicit_case(args, SingleJointCase)
    if args.cycles is not None:
        case = replace(case, n_cycles=int(args.cycles))
    return case


def _explicit_case(args: argparse.Namespace, case_cls: Any) -> Any:
    from jointnet.decay.single import Impact
    from jointnet.paper.cases import reference_damping_ratio
    from jointnet.sim.bilinear import BilinearOscillator

    eps, peak = float(args.clearance), float(args.peak)
    if not peak > eps:
        raise InputError(
            f"the peak ({peak:g} m) must exceed the clearance ({eps:g} m)", item="--peak"
        )
    if not args.f1 > 0.0:
        raise InputError("must be > 0", item="--f1")
    delta_sl = 0.01 if args.delta_sl is None else float(args.delta_sl)
    if delta_sl >= 1.0:
        raise InputError("must lie in [0, 1)", item="--delta-sl")
    stiffness = 1.0 if args.stiffness is None else float(args.stiffness)
    if not stiffness > 0.0:
        raise InputError("must be > 0", item="--stiffness")
    mechs: list[Any] = []
    params: dict[str, Any] = {"explicit": True}
    if (args.fa is None) != (args.fb is None):
        raise InputError("give both --fa and --fb for an impact joint", item="--fa")
    if args.fa is not None:
        rho = 1.0 if args.mass_ratio is None else float(args.mass_ratio)
        cal = _calibration(args)
        imp = Impact(
            mass_ratio=rho,
            f_a=float(args.fa),
            f_b=float(args.fb),
            restitution=0.0 if args.restitution is None else float(args.restitution),
            calibration=cal,
            name="impact",
        )
        mechs.append(imp)
        params.update(impact_calibration=cal.to_dict(), decrement_gradient_m_s=imp.gradient(eps))
    elif args.mass_ratio is not None or args.restitution is not None:
        raise InputError("needs --fa and --fb", item="--mass-ratio")
    f0 = float(args.f0)
    osc = BilinearOscillator(
        f0=f0, f1=float(args.f1), eps=eps, damping_ratio=reference_damping_ratio(delta_sl)
    )
    return case_cls(
        name="decay-single",
        title=f"single joint, f0 = {f0:g} Hz, f1 = {args.f1:g} Hz, eps = {eps * 1e3:g} mm",
        clearance=eps,
        f0=f0,
        f1=float(args.f1),
        stiffness=stiffness,
        a0=peak - eps,
        peak_offset=eps,
        mechanisms=tuple(mechs),
        delta_sl=delta_sl,
        n_cycles=100_000,
        a_floor=1e-3 * (peak - eps),
        reference="bilinear",
        reference_system=osc,
        parameters=params,
        notes=(
            "explicit parameters; the reference is the bilinear oscillator of Eq. (1) "
            "with structural damping only",
        ),
    )


def run(args: argparse.Namespace) -> int:
    """Build the case, predict (and simulate), write, report; return the exit code."""
    from jointnet.cli._common import prepare_out, write_manifest
    from jointnet.validation.single import columns, json_safe, run_case, summary, write_run

    case = build_case(args)
    out = args.out if args.out is not None else Path("out") / case.name
    prepare_out(out, force=bool(getattr(args, "force", False)))
    result = run_case(case, reference=args.reference)
    files = write_run(result, out, plot=not args.no_plot)
    files["manifest"] = write_manifest(out, files.values(), "decay-single")
    if args.json:
        from jointnet.cli import emit_json

        doc = summary(result)
        doc["cycles"] = {k: v for k, v in columns(result).items()}
        doc["files"] = {k: str(v) for k, v in files.items()}
        emit_json(json_safe(doc))
        return 0
    s = summary(result)
    print(f"{case.title}")
    print(
        f"  {s['n_cycles']} cycles ({s['stop_reason']}), peak {case.peak0 * 1e3:.4g} mm -> "
        f"{s['peak_end_m'] * 1e3:.4g} mm in {s['t_end_s']:.4g} s"
    )

    def when(x: float) -> str:
        return "not reached" if not math.isfinite(x) else f"{x:.4g} s"

    print(f"  time to 50 %: {when(s['t50_s'])}, to 10 %: {when(s['t10_s'])}")
    print(f"  frequency: first {s['freq_first_hz']:.5g} Hz, last {s['freq_last_hz']:.5g} Hz")
    if "reference" in s:
        r = s["reference"]
        env = r["max_envelope_error"]
        env_s = "not compared" if not math.isfinite(env) else f"{env:.3g}"
        print(
            f"  vs {r['label']} (down to {r['down_to']:.0%}): max relative error of the "
            f"envelope {env_s}, of the frequency {r['max_freq_error']:.3g} "
            f"(reference {r['run_time_s']:.3g} s, prediction {s['prediction_s'] * 1e3:.3g} ms)"
        )
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0
