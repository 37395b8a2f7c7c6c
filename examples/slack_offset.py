"""The contact branch's offset of a truss mast: the slack of all its joints by virtual work.

With several clearance joints, each joint's ``eps_ref`` is read with the others in
contact and the force law's contact branch is not centred where the structure's is.
The structure's offset is the virtual work of the contact mode's joint forces through
the clearances over the modal stiffness, ``S = sum_j eps_j |f_j| / k*``
(docs/force-law.md §1.1); :func:`jointnet.decay.from_model.decay_input` scales the law's
breakpoints by ``alpha = S / S_law`` with ``slack_offset=True`` (off by default: exact at
large peaks, too soft at small ones on some trusses). This script builds the 2-bay mast
(``jointnet example mast --bays 2``), prints the joints with the largest shares of
``S``, the two offsets and ``alpha``, and the predicted frequency at a few peaks with
the scaled law and with the joints' own ``eps_ref`` (the default).

Usage::

    python examples/slack_offset.py [OUT]      # default OUT = out/slack_offset

Writes ``OUT/results.json``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import jointnet
from jointnet._atomic import write_json
from jointnet.catalogue import write_structure_files
from jointnet.decay.force_law import frequency_hz
from jointnet.decay.from_model import decay_input
from jointnet.decay.slack import law_slack
from jointnet.reduction import joint_modes


def main(out: Path, bays: int = 2) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        files = write_structure_files("mast", tmp, options={"bays": bays})
        model = jointnet.load(files["model"])
    jm = joint_modes(model, 1)
    scaled = decay_input(model, jm, 1, slack_offset=True)
    own = decay_input(model, jm, 1)
    s = np.array([jt.slack_ref for jt in scaled.joints])  # m
    top = np.argsort(-s)[:5]
    peaks = np.array([0.5, 1.0, 2.0, 4.0]) * 1e-3  # m
    result = {
        "slack_m": float(s.sum()),
        "law_slack_own_m": law_slack(own.law),
        "law_slack_scaled_m": law_slack(scaled.law),
        "alpha": scaled.slack_scale,
        "largest_shares": {scaled.names[i]: float(s[i]) for i in top},
        "peaks_m": peaks.tolist(),
        "f_scaled_hz": np.asarray(frequency_hz(scaled.law, peaks)).tolist(),
        "f_own_hz": np.asarray(frequency_hz(own.law, peaks)).tolist(),
        "f_contact_hz": scaled.f_contact_hz,
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "results.json", result)
    print(f"contact mode {result['f_contact_hz']:.2f} Hz; offset by virtual work "
          f"S = {1e3 * result['slack_m']:.4f} mm, the own law's S_law = "
          f"{1e3 * result['law_slack_own_m']:.4f} mm: alpha = {result['alpha']:.3f}")  # fmt: skip
    for name, v in result["largest_shares"].items():
        print(f"  {name:24s} s_j = {1e3 * v:.4f} mm")
    for w, a, b in zip(peaks, result["f_scaled_hz"], result["f_own_hz"], strict=True):
        print(f"  peak {1e3 * w:4.1f} mm: {a:7.2f} Hz scaled, {b:7.2f} Hz own eps_ref")
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/slack_offset"))
