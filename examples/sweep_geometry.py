"""A geometry tolerance study: the longeron wall of a hinged mast, blended from nodes.

Run: python examples/sweep_geometry.py [OUT_DIR] [N] [--bays B] [--check K] [--img DIR]

The mast's longeron wall thickness is drawn uniform in [0.8, 1.2] mm (nominal 1 mm), N
samples (default 64), every joint's restitution uniform in [0.1, 0.4] with it. Each
wall is a new FE model; the sweep prepares the structure at a few walls (the nodes:
the lowest and highest drawn, the nominal, and the midpoints its error check adds) and
blends each sample's decay input from the two nodes around it (docs/sweep.md,
"Sections and materials"). Then ``K`` samples (default 3) are recomputed on their own
path (each model rebuilt, reduced and its impact tables measured: ``geometry="direct"``)
and compared with their blended values, and the times of both are printed. The
measured tables scatter from one wall to the next (a chaotic contact sequence), so t50
and t10 differ by that scatter; the frequencies by the blend's own error.

Writes the tables (CSV), summary.json and the plots into OUT_DIR (default: a temporary
folder). ``--bays`` (default 2) sets the mast's bays; 6 is the bundled mast of the page
(``python examples/sweep_geometry.py OUT 100 --bays 6 --check 8 --img docs/img``).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.report.sweep_plots import write_plots
from jointnet.sweeps import prepare
from jointnet.sweeps.tables import write_tables

VARY = ["sections.longeron.wall=uniform(0.8e-3, 1.2e-3)", "joints.*.e=uniform(0.1, 0.4)"]


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path, default=None)
    ap.add_argument("n", nargs="?", type=int, default=64)
    ap.add_argument("--bays", type=int, default=2)
    ap.add_argument("--check", type=int, default=3)
    ap.add_argument("--img", type=Path, default=None,
                    help="copy the plots to DIR/sweep-geometry-<plot>.png")  # fmt: skip
    a = ap.parse_args(argv)
    out = a.out if a.out is not None else Path(tempfile.mkdtemp(prefix="sweep-geometry-"))
    files = write_structure_files("mast", out / "model", options={"bays": a.bays}, force=True)
    model = jointnet.load(files["model"])

    t = time.perf_counter()
    base = prepare(model, geometry=True, restitution=(0.1, 0.4))
    res = jointnet.sweep(model, VARY, a.n, seed=1, base=base)
    t_blend = time.perf_counter() - t
    write_tables(out, res, csv=True)
    plots = write_plots(out, res)
    if a.img is not None:
        a.img.mkdir(parents=True, exist_ok=True)
        for p in plots:
            shutil.copyfile(p, a.img / f"sweep-geometry-{p.name}")
    geo = res.summary["geometry"]
    print(f"{a.n} samples in {t_blend:.1f} s (prepare and nodes included): {geo['method']}, "
          f"nodes {geo.get('nodes')}, estimated error {geo.get('error_estimate')}")  # fmt: skip

    # the first samples again, each on its own path (the design's first k rows are the
    # same for k samples as for n: one scrambled Sobol sequence from the seed)
    k = min(a.check, a.n)
    rows = []
    if k:
        t = time.perf_counter()
        own = jointnet.sweep(model, VARY, k, seed=1, base=base, geometry="direct")
        t_own = time.perf_counter() - t
        assert np.array_equal(own.design.values, res.design.values[:k])
        for c in ("t50_s", "t10_s", "f_first_hz", "f_last_hz"):
            x, y = res.samples[c][:k], own.samples[c]
            ok = np.isfinite(x) & np.isfinite(y)
            rel = np.abs(x[ok] / y[ok] - 1.0) if ok.any() else np.array([np.nan])
            rows.append((c, float(np.max(rel))))
            print(f"  {c}: blended against own path, largest difference {100 * rows[-1][1]:.2f} %")
        print(f"own path: {t_own / k:.2f} s a sample; {a.n} samples would take "
              f"~{a.n * t_own / k:.0f} s, {a.n * t_own / k / max(t_blend, 1e-9):.1f}x the "
              "blended sweep")  # fmt: skip
    print(f"wrote {out}")
    return {"summary": res.summary, "differences": dict(rows), "out": out}


if __name__ == "__main__":
    main(sys.argv[1:])
