"""``jointnet sweep MODEL -o DIR``: a tolerance and mode-switch study (``docs/sweep.md``).

Variations from ``--vary PATH=DISTRIBUTION`` (repeatable) and the model file's ``[sweep]``
table (the command line's come after the file's and override them for the same joints).
Writes into DIR (atomically): ``samples.parquet`` and ``joints.parquet`` (``.csv`` with
``--csv``), ``summary.json`` and the plots ``histograms.png``, ``tornado.png``,
``envelope_band.png``, ``switch_first.png``. ``--workers N`` runs on a local Dask cluster,
``--scheduler ADDRESS`` on an existing one (``pip install 'jointnet[dask]'``).
``--geometry direct`` gives every distinct section or material sample its own rebuilt
model instead of blending it from prepared nodes (``jointnet.sweeps.geometry``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from jointnet._deprecated import RenamedFlag
from jointnet.errors import InputError

HELP = "tolerance / mode-switch study: sample joint, analysis and geometry parameters"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", type=Path, help="model file (TOML)")
    parser.add_argument("-o", "--out", type=Path, default=None,
                        help="output folder (default ./sweep-<model>)")  # fmt: skip
    parser.add_argument("--vary", action="append", default=[], metavar="PATH=DIST",
                        help='e.g. "joints.*.mu=normal(0.2, 0.05)" (repeatable)')  # fmt: skip
    parser.add_argument("-n", type=int, default=None, help="samples (default [sweep] n or 1000)")
    parser.add_argument("--seed", type=int, default=None, help="seed (default [sweep] seed or 0)")
    parser.add_argument("--sampler", choices=("sobol", "lhs", "random"), default=None)
    g = parser.add_mutually_exclusive_group()
    g.add_argument("--per-joint", dest="draw", action="store_const", const="per-joint",
                   help="independent draws per joint (default)")  # fmt: skip
    g.add_argument("--per-type", dest="draw", action="store_const", const="per-type",
                   help="one draw per joint type")  # fmt: skip
    parser.add_argument("--mode", type=int, default=None, help="1-based mode")
    parser.add_argument("--geometry", choices=("auto", "direct"), default=None,
                        help="section/material samples: blended from prepared nodes "
                        "(auto, docs/sweep.md) or each rebuilt, reduced and measured "
                        "(direct); default [sweep] geometry or auto")  # fmt: skip
    h = parser.add_mutually_exclusive_group()
    h.add_argument("--workers", type=int, default=None, help="Dask LocalCluster with N workers")
    h.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:8786)")
    parser.add_argument("--csv", action="store_true", help="write CSV instead of Parquet")
    parser.add_argument("--no-plot", action="store_true", help="skip the PNG plots")
    parser.add_argument(  # the old spelling, for one release
        "--no-plots", dest="no_plot", action=RenamedFlag, new="--no-plot", help=argparse.SUPPRESS
    )
    parser.add_argument("--no-progress", action="store_true")


def _client(args):
    if args.workers is None and args.scheduler is None:
        return None, None
    if args.workers is not None and args.workers < 1:
        raise InputError(f"must be >= 1, got {args.workers}", item="--workers")
    try:
        from dask.distributed import Client, LocalCluster
    except ModuleNotFoundError:
        raise InputError("needs dask.distributed: pip install 'jointnet[dask]'",
                         item="--workers" if args.workers else "--scheduler") from None  # fmt: skip
    if args.scheduler is not None:
        return Client(args.scheduler), None
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)  # fmt: skip
    return Client(cluster), cluster


def run(args: argparse.Namespace) -> int:
    from jointnet.cli import emit_json
    from jointnet.io import load
    from jointnet.io.model_file import read_model_file
    from jointnet.sweeps.spec import parse_variation, variation

    if not Path(args.model).is_file():
        raise InputError("no such file", file=str(args.model))
    where = str(args.model)
    spec = read_model_file(args.model).sweep
    vs = [variation(p, d, where=where, item="sweep.vary") for p, d in (spec.vary if spec else ())]
    vs += [parse_variation(v) for v in args.vary]
    n = args.n if args.n is not None else (spec.n if spec and spec.n else 1000)
    if n <= 0:
        raise InputError(f"must be > 0, got {n}", item="-n")
    seed = args.seed if args.seed is not None else (spec.seed if spec and spec.seed else 0)
    sampler = args.sampler or (spec.sampler if spec and spec.sampler else "sobol")
    draw = args.draw or (spec.draw if spec and spec.draw else "per-joint")
    geometry = args.geometry or (spec.geometry if spec and spec.geometry else "auto")
    out = args.out if args.out is not None else Path(f"sweep-{Path(args.model).stem}")
    if out.exists() and not out.is_dir():
        raise InputError("exists and is not a folder", item=f"-o {out}")
    model = load(args.model)
    from jointnet.report.sweep_plots import write_plots
    from jointnet.sweeps.run import sweep
    from jointnet.sweeps.tables import write_tables

    bar = None
    if not args.no_progress and not args.json:
        from tqdm import tqdm

        bar = tqdm(total=n, unit="sample", file=sys.stderr, leave=False)
    client, cluster = _client(args)
    try:
        res = sweep(model, vs, n, seed, client, sampler=sampler, per=draw.split("-")[1],
                    mode=args.mode, progress=bar.update if bar else None, where=where,
                    geometry=geometry)  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    files = write_tables(out, res, csv=args.csv)
    if not args.no_plot:
        files += write_plots(out, res)
    if args.json:
        emit_json({**res.summary, "files": [str(p) for p in files]})
    else:
        q = res.summary["quantiles"]

        def fmt(k):
            v = q.get(k)
            return "not reached" if v is None else f"{v['p50']:.4g} [{v['p5']:.4g}, {v['p95']:.4g}]"

        lines = [
            f"jointnet sweep: {args.model}: {n} samples ({res.summary['kind']}, {sampler}, "
            f"{draw}, seed {seed}), {res.summary['columns']} parameters",
            f"  t50 (s), median [5 %, 95 %]: {fmt('t50_s')}",
            f"  t10 (s): {fmt('t10_s')}",
            f"  frequency drop (Hz): {fmt('f_drop_hz')}",
            "  last to rattle: " + ", ".join(
                f"{k} {100 * v:.0f} %" for k, v in list(res.summary["p_last_to_rattle"].items())[:3]
            ),
            f"wrote {len(files)} files into {out}: " + ", ".join(p.name for p in files),
        ]  # fmt: skip
        geo = res.summary.get("geometry")
        if geo is not None and geo["method"] == "interpolated":
            nodes = ", ".join(f"{k} {len(v)}" for k, v in geo["nodes"].items())
            est = max((v for v in geo["error_estimate"].values() if v is not None), default=None)
            lines.insert(-1, f"  geometry: blended from nodes ({nodes}); estimated error "
                         + ("n/a" if est is None else f"{100 * est:.2g} %")
                         + f"; {geo['samples_direct']} samples on their own path")
        elif geo is not None:
            lines.insert(-1, f"  geometry: each of {geo['distinct_geometries']} distinct "
                         "geometries on its own path")
        sys.stdout.write("\n".join(lines) + "\n")
    return 0
