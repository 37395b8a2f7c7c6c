"""Pictures and first frequencies of the bundled structures, for docs/structures.md.

Run from the repository root:

    python scripts/make_structure_docs.py

For every example of :data:`jointnet.catalogue.STRUCTURES` (default options) it writes
the model into a temporary folder, loads it, solves the first modes, and

- draws the structure (members grey, joints red) into ``docs/img/structures/<name>.png``;
- puts a table of the first frequencies between the ``<!-- frequencies -->`` markers of
  ``docs/structures.md``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "structures.md"
IMG = ROOT / "docs" / "img" / "structures"
BEGIN, END = "<!-- frequencies -->", "<!-- /frequencies -->"
N_MODES = 4


def draw(path: Path, model, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    from jointnet._atomic import save_figure

    x = np.asarray(model.nodes)
    fig = plt.figure(figsize=(3.6, 3.6))
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Line3DCollection(x[model.elements], colors="0.35", linewidths=0.6))
    if model.joints:
        p = x[[j.node_b for j in model.joints]]
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=4, c="tab:red", depthshade=False)
    lo, hi = x.min(axis=0), x.max(axis=0)
    # True proportions without the empty space of a cube: each axis spans its own range.
    span = np.maximum(hi - lo, 0.04 * float((hi - lo).max()))
    c = (lo + hi) / 2
    ax.set_xlim(c[0] - span[0] / 2, c[0] + span[0] / 2)
    ax.set_ylim(c[1] - span[1] / 2, c[1] + span[1] / 2)
    ax.set_zlim(c[2] - span[2] / 2, c[2] + span[2] / 2)
    ax.set_box_aspect(tuple(span), zoom=1.1 if span[2] < span[:2].max() else 0.95)
    ax.view_init(elev=25, azim=-60)
    ax.set_axis_off()
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    try:
        save_figure(fig, path, dpi=80)
    finally:
        plt.close(fig)


def main() -> int:
    import jointnet
    from jointnet._atomic import write_text
    from jointnet.catalogue import STRUCTURES, write_structure_files
    from jointnet.graph import summary

    rows = [
        "| example | nodes | elements | joints | mass (kg) | "
        + " | ".join(f"f{i + 1} (Hz)" for i in range(N_MODES))
        + " | solve (s) |",
        "|---|---|---|---|---|" + "---|" * N_MODES + "---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for name in STRUCTURES:
            files = write_structure_files(name, Path(tmp) / name)
            model = jointnet.load(files["model"])
            t0 = time.perf_counter()
            modes = jointnet.solve_modes(model, N_MODES)
            dt = time.perf_counter() - t0
            info = summary(model)
            freqs = " | ".join(
                f"{f:.4g}" if k == "elastic" else f"0 ({k})"
                for f, k in zip(modes.freq_hz, modes.kind, strict=True)
            )
            rows.append(
                f"| `{name}` | {model.n_nodes} | {len(model.elements)} | {len(model.joints)} | "
                f"{info['total_mass_kg']:.4g} | {freqs} | {dt:.2f} |"
            )
            draw(IMG / f"{name}.png", model, name)
            print(rows[-1])
    text = DOC.read_text(encoding="utf-8")
    if BEGIN not in text or END not in text:
        print(f"{DOC}: markers {BEGIN} ... {END} not found", file=sys.stderr)
        return 1
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    write_text(DOC, head + BEGIN + "\n" + "\n".join(rows) + "\n" + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
