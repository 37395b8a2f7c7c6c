"""Joints that share a load path, against the exact reference: docs/validation-series.md.

Usage::

    python scripts/make_series_validation.py
    python scripts/make_series_validation.py --only knee_b3_c0,knee_b4_c0 --only knee_b0_c1

``--only JOINTS`` (repeatable; comma-separated joint names) runs only the cases whose
kept joints include all of ``JOINTS`` and prints their rows without writing the page.

Two questions the whole-truss validation leaves open (docs/theory.md §4b):

1. **Are the measured drops of joints in the same truss additive?** Sub-structures of the
   2- and 6-bay masts (``scripts/make_looped_exact.py``'s ``substructure``: the listed
   joints keep one translation clearance, every other joint is rigid) with one or two
   gaps, and of the antenna's module-connection hinges, run by the exact event-driven
   reference (``jointnet.sim.exact``) and predicted with the measured law (the sum of the
   joints' drops measured one by one). For each
   pair, the *load relief*: the contact-mode force left in joint ``j`` (per metre of the
   reference DOF) when joint ``i`` floats, as a fraction of its all-contact force (the
   tracked mode of the Craig-Bampton model with ``i``'s opening free).
2. **Where does the combined slack of many joints put the force law's breakpoints?** A
   static pushover of the whole gap structure under the followed mode's inertia load
   ``lambda M phi`` (every impacting joint a gap of its clearance along its opening
   direction, a bounded least-squares problem per load, scipy's BVLS): joint ``j``'s
   breakpoint is the reference displacement above which it stays closed. The force law
   is rebuilt with these breakpoints in place of each joint's own ``eps_ref`` (the same
   nested states, released in the pushover's order) and its frequency at equal peak is
   compared with the penalty references of docs/validation.md (their saved histories,
   ``docs/validation/<case>/history.pkl``, which scripts/make_validation.py writes), by
   the same frequency at equal peak as that page. The same comparison for the *closing
   sequence* (:func:`closing_sequence`): the quasi-static path from rest with every
   joint floating, pushed outwards through the release states, each state's shape the
   mode cluster that carries the contact mode's reference motion, each joint closing
   where its accumulated opening reaches its clearance.

Nothing here changes the prediction: it measures what a sharing model would have to
reproduce. The page is generated; do not edit it by hand.
"""

from __future__ import annotations

import dataclasses
import math
import pickle
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_looped_exact import substructure  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "validation-series.md"
#: The sub-structures: (example, its options, joints that keep a clearance).
_M2, _M6, _ANT = ("mast", (("bays", 2),)), ("mast", (("bays", 6),)), ("antenna", ())
#: A structure none of the laws was developed on: a 3-bay mast of three longerons.
_TRI = ("mast", (("bays", 3), ("sides", 3)))
CASES = (
    (*_M2, ("knee_b0_c0",)), (*_M2, ("knee_b0_c2",)), (*_M2, ("knee_b1_c0",)),
    (*_M2, ("knee_b1_c2",)), (*_M2, ("batten_l2_c3_a",)),
    (*_M2, ("knee_b0_c0", "knee_b1_c0")), (*_M2, ("knee_b0_c0", "knee_b0_c2")),
    (*_M2, ("knee_b0_c0", "knee_b1_c2")), (*_M2, ("knee_b0_c0", "batten_l2_c3_a")),
    (*_M2, ("knee_b1_c0", "knee_b1_c2")), (*_M2, ("knee_b0_c2", "knee_b1_c2")),
    (*_M2, ("knee_b1_c0", "batten_l2_c3_a")),
    (*_M6, ("knee_b0_c0",)), (*_M6, ("knee_b1_c0",)), (*_M6, ("knee_b3_c0",)),
    (*_M6, ("knee_b4_c0",)),
    (*_M6, ("knee_b0_c0", "knee_b1_c0")), (*_M6, ("knee_b1_c0", "knee_b4_c0")),
    (*_M6, ("knee_b3_c0", "knee_b4_c0")), (*_M6, ("knee_b1_c0", "knee_b3_c0")),
    (*_ANT, ("conn_m0_m6_v9_f",)), (*_ANT, ("conn_m0_m6_v9_r",)),
    (*_ANT, ("conn_m3_m4_v18_r",)), (*_ANT, ("conn_m0_m6_v9_f", "conn_m0_m6_v9_r")),
    (*_TRI, ("knee_b0_c0",)), (*_TRI, ("knee_b1_c0",)), (*_TRI, ("knee_b0_c1",)),
    (*_TRI, ("knee_b0_c0", "knee_b1_c0")), (*_TRI, ("knee_b0_c0", "knee_b0_c1")),
)  # fmt: skip
#: Exact reference: cycles and wall time per case (a chattering pair stops at the wall).
CYCLES, WALL_S = 250, 150.0


def _gap_coordinates(jm, cb):
    """Per impacting joint: its position in ``jm``, its column of ``T`` (the opening along
    its direction, as the measured law's gap system takes it,
    :func:`jointnet.impact.sides.opening_direction`) and its clearance along it; the rest
    of ``T`` is the modal block."""
    from jointnet.impact.sides import clearance_along, opening_direction

    cs = jm.system.clearance
    er = np.asarray(jm.eps_ref, float)
    P = [p for p in range(len(jm.names)) if np.isfinite(er[p]) and er[p] > 0]
    nr, nz = cb.n_r, cb.nz
    T = np.zeros((nz, len(P) + nz - nr))
    eps = np.zeros(len(P))
    for c, p in enumerate(P):
        ent, d = opening_direction(jm, p)
        d = d / np.linalg.norm(d)
        T[ent, c] = d
        eps[c] = clearance_along(np.asarray(cs.eps, float)[ent], d)
    T[nr:, len(P):] = np.eye(nz - nr)
    return P, T, eps


def relief(model) -> tuple[list[str], np.ndarray]:
    """``R[i, j]``: joint j's contact-mode force with joint i floating, over its force
    with every joint in contact (per metre of the reference DOF, the tracked mode)."""
    import scipy.linalg as sl

    from jointnet.impact.law import _mode_index
    from jointnet.reduction import joint_modes
    from jointnet.sim.reduced import craig_bampton

    jm = joint_modes(model, 1)
    cb = craig_bampton(jm.system)
    mi = _mode_index(cb, jm)
    M, K, ref = np.asarray(cb.M), np.asarray(cb.K), np.asarray(cb.ref)
    P, T, _ = _gap_coordinates(jm, cb)
    n = len(P)
    D = T[:, :n].T  # opening directions in z

    def mode(free: list[int]):
        cols = [*free, *range(n, T.shape[1])]
        Tf = T[:, cols]
        w, V = sl.eigh(Tf.T @ K @ Tf, Tf.T @ M @ Tf)
        return w, Tf @ V

    w0, Z0 = mode([])
    z0, l0 = Z0[:, mi], w0[mi]

    def force(z, lam):
        return (D @ (K @ z - lam * (M @ z))) / (ref @ z)

    F0 = force(z0, l0)
    R = np.ones((n, n))
    for i in range(n):
        w, Z = mode([i])
        mac = (Z.T @ M @ z0) ** 2 / np.einsum("ij,ij->j", Z, M @ Z)
        k = int(np.argmax(mac))
        R[i] = force(Z[:, k], w[k]) / F0
    return [jm.names[p] for p in P], R


def _exact(model) -> tuple[float, float, str, float]:
    from jointnet.sim.exact import simulate_exact
    from jointnet.validation import time_to_fraction

    t0 = time.perf_counter()
    h = simulate_exact(model, cycles=CYCLES, wall_time=WALL_S)
    a = np.asarray(h.peak_w) - h.w_centre
    t = np.asarray(h.peak_t)
    return (time_to_fraction(t, a, 0.5), time_to_fraction(t, a, 0.1), h.stop_reason,
            time.perf_counter() - t0)  # fmt: skip


def _measured(model) -> tuple[float, float]:
    from jointnet.decay.structure import predict_decay
    from jointnet.validation import time_to_fraction

    # the sum of the joints' drops, each measured alone (what this page measures), not the
    # collective measurement the default now adds for several clearances (§4c)
    d = predict_decay(model, mode=1, impact_law="auto", collective=False)
    return (time_to_fraction(np.asarray(d.t_s), np.asarray(d.peak_m), 0.5),
            time_to_fraction(np.asarray(d.t_s), np.asarray(d.peak_m), 0.1))  # fmt: skip


def pushover_breakpoints(model, jm, n_loads: int = 240) -> np.ndarray:
    """``eps_ref`` of ``jm`` with each impacting joint's entry replaced by its pushover
    breakpoint (module notes); joints closed at every load keep 1e-3 of their own."""
    from scipy.optimize import lsq_linear

    from jointnet.impact.law import _mode_index
    from jointnet.sim.reduced import craig_bampton

    cb = craig_bampton(jm.system)
    mi = _mode_index(cb, jm)
    P, T, eps = _gap_coordinates(jm, cb)
    n = len(P)
    KT = T.T @ np.asarray(cb.K) @ T
    f = T.T @ np.asarray(cb.M)[:, cb.n_r + mi]
    rT = T.T @ np.asarray(cb.ref)
    x_lock = np.linalg.solve(KT[n:, n:], f[n:])
    if rT[n:] @ x_lock < 0:
        f, x_lock = -f, -x_lock
    w, V = np.linalg.eigh(KT)
    w = np.maximum(w, 1e-12 * w.max())  # mechanisms: a floor far below every elastic mode
    A = np.sqrt(w)[:, None] * V.T  # A^T A = KT: min |A x - y|^2 = min x^T K x - 2 lam f^T x
    g = (V.T @ f) / np.sqrt(w)
    lb, ub = np.full(KT.shape[0], -np.inf), np.full(KT.shape[0], np.inf)
    lb[:n], ub[:n] = -eps, eps
    amp = float(model.analysis.amplitude)
    lams = np.geomspace(1e-4, 10.0, n_loads) * amp / float(rT[n:] @ x_lock)
    Ws, closed = [], []
    for lam in lams:
        x = lsq_linear(A, lam * g, bounds=(lb, ub), method="bvls", tol=1e-14).x
        Ws.append(float(rT @ x))
        closed.append(np.abs(np.abs(x[:n]) - eps) <= 1e-7 * eps)
    Ws_a, C = np.asarray(Ws), np.asarray(closed)
    out = np.asarray(jm.eps_ref, float).copy()
    for c, p in enumerate(P):
        opened = np.flatnonzero(~C[:, c])
        if opened.size == 0:
            out[p] = 1e-3 * out[p]
        elif opened[-1] + 1 < Ws_a.size:
            out[p] = Ws_a[opened[-1] + 1]
    return out


def _closing_step(eps, rel, d0, r) -> float:
    """Reference travel ``dx >= 0`` after which a floating joint closes: its opening
    ``d0 + dx r`` (per gap of :func:`jointnet.reduction.joint_modes.gap_groups`: the
    radial norm of a pin in a hole, each other entry alone) reaches its clearance;
    ``inf`` if never."""
    from jointnet.reduction.joint_modes import gap_groups

    steps = []
    for e, idx in gap_groups(eps, rel):
        a0, ra = d0[idx], r[idx]
        if idx.size > 1:
            A, B, C = ra @ ra, 2.0 * (a0 @ ra), a0 @ a0 - e * e
            if A > 0:
                steps.append((-B + math.sqrt(max(B * B - 4.0 * A * C, 0.0))) / (2.0 * A))
        elif ra[0] != 0:
            steps.append((e - a0[0]) / ra[0] if ra[0] > 0 else (-e - a0[0]) / ra[0])
    return max(min(steps), 0.0) if steps else math.inf


def closing_sequence(jm, n_modes: int = 40):
    """Breakpoints and segment frequencies of the closing sequence (module notes, 2).

    From the reference at rest with every clearance joint floating, the reference
    coordinate ``x`` (m) is pushed outwards through the states: in each state (full
    re-solve) the followed shape is the mode cluster, up to 1.2 times the contact
    eigenvalue, that carries the largest share ``(y_i^T M phi_c) y_i(ref)`` of the
    contact mode's reference motion (zero-frequency modes one cluster), the contact
    mode projected on it and scaled to 1 at the reference; every floating joint's
    opening grows along it from its value at the state's start, and the first joint to
    reach its clearance closes, which starts the next state. Returns each joint's
    closing point (m, ``inf`` if it never closes), and the force law built from them
    with each segment's frequency that of its state's cluster (the contact frequency
    beyond the last).
    """
    from jointnet._reference import reference_row
    from jointnet.decay.force_law import force_law
    from jointnet.fe import with_contact
    from jointnet.reduction.basis import eig_lowest

    system = jm.system
    cs = system.clearance
    t = reference_row(system, jm.reference)
    lam, X, _ = eig_lowest(system.K, system.M, 12, -1.0)
    f = np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi)
    i0 = int(np.argmin(np.abs(f - float(jm.f_contact))))
    q = X[:, i0] / (t @ X[:, i0])
    Mq, lam_c = system.M @ q, float(lam[i0])
    entries = [np.asarray(e) for e in jm.entries]
    floating = set(range(len(entries)))
    x, opening = 0.0, np.zeros(cs.k)
    closes = np.full(len(entries), np.inf)
    f_seg: list[float] = []
    while floating:
        contact = np.ones(cs.k, bool)
        for p in floating:
            contact[entries[p]] = False
        K = with_contact(system, contact).K
        theta, Y, _ = eig_lowest(K, system.M, min(n_modes, system.n - 2), -1e-3 * lam_c)
        c = Y.T @ Mq
        part = c * (t @ Y)
        label = np.where(theta <= 1e-6 * lam_c, -1, np.arange(theta.size))
        share: dict[int, float] = {}
        for i in np.flatnonzero(theta <= 1.2 * lam_c):
            share[int(label[i])] = share.get(int(label[i]), 0.0) + float(part[i])
        best = max(share, key=lambda k: abs(share[k]))
        idx = np.flatnonzero(label == best)
        psi = Y[:, idx] @ c[idx]
        psi = psi / (t @ psi)
        w2 = c[idx] ** 2
        f_seg.append(math.sqrt(max(float(w2 @ theta[idx] / w2.sum()), 0.0)) / (2 * np.pi))
        rate = psi[cs.q_index]
        steps = {p: _closing_step(np.asarray(cs.eps)[entries[p]],
                                  np.asarray(cs.rel_dof)[entries[p]],
                                  opening[entries[p]], rate[entries[p]])
                 for p in floating}  # fmt: skip
        p_next = min(steps, key=steps.get)
        if not math.isfinite(steps[p_next]):
            break
        x += steps[p_next]
        opening = opening + steps[p_next] * rate
        closes[p_next] = x
        floating.discard(p_next)
    bps = np.sort(closes[np.isfinite(closes)])
    f_all = np.asarray(f_seg[: bps.size] + [float(jm.f_contact)])
    m_c = float(jm.m_star_contact)
    return closes, force_law(bps, m_c * (2 * np.pi * f_all) ** 2, m_c)


#: Force-law constructions compared in section 2 (labels of :func:`frequency_rows`).
LAWS = ("own", "offset", "pushover", "closing")


def frequency_rows(case: str, model, pushover: bool = True) -> dict | None:
    """The frequency at equal peak (:func:`jointnet.validation.freq_at_equal_peak`, the
    windows of docs/validation.md) of the prediction's force law (the joints' own
    ``eps_ref``), of the same scaled to the contact branch's offset
    (``slack_offset=True``), with the pushover's breakpoints and the closing sequence's,
    each joint's losses on its own ``eps_ref``."""
    from jointnet.decay import structure as ds
    from jointnet.decay.from_model import _force_law
    from jointnet.reduction import joint_modes, nested_states
    from jointnet.validation import freq_at_equal_peak
    from jointnet.validation.structure import time_to_fraction

    path = ROOT / "docs" / "validation" / case / "history.pkl"
    if not path.exists():
        return None
    with open(path, "rb") as fh:
        h = pickle.load(fh)
    pt = np.asarray(h.peak_t)
    a = np.asarray(h.amplitude)
    t10 = time_to_fraction(pt, a, 0.1)
    n_ok = int(np.searchsorted(pt, t10)) if math.isfinite(t10) else h.n_cycles
    jm = joint_modes(model, 1)
    amp = float(model.analysis.amplitude)
    inp = ds.decay_input(model, jm, 1, peak0=amp)
    scaled = ds.decay_input(model, jm, 1, peak0=amp, slack_offset=True).law
    laws = {"own": inp.law, "offset": scaled, "closing": closing_sequence(jm)[1]}
    if pushover:
        ns = nested_states(dataclasses.replace(jm, eps_ref=pushover_breakpoints(model, jm)))
        laws["pushover"] = _force_law(jm, ns)
    out: dict = {}
    for label, law in laws.items():
        one = dataclasses.replace(inp)  # a copy, checked as built
        # the law with each joint's losses on its own eps_ref: set past the input's check
        # that the law's breakpoints are the joints' eps_ref (probe only)
        object.__setattr__(one, "law", law)
        d = ds.step_decay(one, amp, cycles=int(model.analysis.cycles),
                          peak_floor=model.analysis.amplitude_floor)  # fmt: skip
        ok = np.isfinite(d.freq_hz) & (d.freq_hz > 0)
        out[label] = freq_at_equal_peak(pt, a, n_ok, d.peak_start[ok], d.freq_hz[ok])
    return out


def _f(x: float, digits: int = 3) -> str:
    return "n/a" if not math.isfinite(x) else f"{x:.{digits}g}"


def _selected(argv: list[str]) -> tuple[tuple, ...] | None:
    """The cases ``--only`` selects (module notes), or None without it."""
    import argparse

    ap = argparse.ArgumentParser(description="docs/validation-series.md")
    ap.add_argument("--only", action="append", default=[], metavar="JOINTS",
                    help="run only the cases keeping all these (comma-separated) joints")
    args = ap.parse_args(argv)
    if not args.only:
        return None
    wanted = [set(w.split(",")) for w in args.only]
    cases = tuple(c for c in CASES if any(w <= set(c[2]) for w in wanted))
    if not cases:
        ap.error(f"--only {args.only}: no case keeps these joints")
    return cases


def main(argv: list[str] | None = None) -> int:
    from jointnet.catalogue import write_structure_files
    from jointnet.io import load

    only = _selected(sys.argv[1:] if argv is None else argv)
    bases = {}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for example, opts, keep in CASES if only is None else only:
            key = (example, opts)
            if key not in bases:
                files = write_structure_files(example, Path(tmp) / f"{example}{len(bases)}",
                                              force=True, options=dict(opts))  # fmt: skip
                bases[key] = load(files["model"])
            m = substructure(bases[key], keep)
            t50x, t10x, stop, run_s = _exact(m)
            t50m, t10m = _measured(m)
            R = relief(m)[1] if len(keep) == 2 else None
            name = f"{example} {' '.join(f'{k}={v}' for k, v in opts)}".strip()
            rows.append(dict(case=name, keep=keep, t50x=t50x, t10x=t10x, stop=stop,
                             run_s=run_s, t50m=t50m, t10m=t10m, R=R))  # fmt: skip
            sys.stderr.write(f"{rows[-1]}\n")
        if only is not None:
            for r in rows:
                print(f"{r['case']} | {', '.join(r['keep'])} | exact t50 {_f(r['t50x'])} s, "
                      f"t10 {_f(r['t10x'])} s ({r['stop']}, {r['run_s']:.3g} s) | measured "
                      f"t50 {_f(r['t50m'])} s, t10 {_f(r['t10m'])} s")
            return 0
        freq = {}
        for case, key in (("mast-2bays", _M2), ("mast", _M6), ("antenna", _ANT)):
            if key not in bases:
                files = write_structure_files(key[0], Path(tmp) / f"{key[0]}{len(bases)}",
                                              force=True, options=dict(key[1]))  # fmt: skip
                bases[key] = load(files["model"])
            freq[case] = frequency_rows(case, bases[key])
    from _tables import pct, write_page  # scripts/_tables.py

    single = {(r["case"], r["keep"][0]): r["t50x"] for r in rows if len(r["keep"]) == 1}
    lines = [
        "# Joints that share a load path, against the exact reference",
        "",
        "Generated by `python scripts/make_series_validation.py`; do not edit by hand. What",
        "it measures and why: the script's docstring and docs/theory.md §4b. Sub-structures",
        "of the 2- and 6-bay masts (`jointnet example mast --bays N`), of the antenna",
        "(`jointnet example antenna`) and of a 3-bay mast of three longerons (`--sides 3`, a",
        "structure no law was developed on): the listed joints keep",
        "one translation clearance, every other joint is rigid. Exact: the event-driven",
        f"reference, at most {CYCLES} cycles or {WALL_S:g} s. Measured: the prediction with the",
        "measured impact law without the collective measurement (`collective=False`), i.e.",
        "the sum of the listed joints' drops, each measured alone (with the collective",
        "measurement, the default since this page was made: docs/theory.md §4c).",
        "Relief `R(i -> j)`: the contact-mode force left in joint j when joint i floats, as a",
        "fraction of its all-contact force (0: i's release unloads j entirely, 1: no effect).",
        "",
        "## 1. One and two gaps",
        "",
        "| structure | joints with a clearance | exact t50 / t10 s (stop, run s) | "
        "measured t50 (err) | measured t10 (err) | R(1 -> 2), R(2 -> 1) | "
        "each alone, exact t50 s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        alone = " / ".join(_f(single.get((r["case"], k), math.nan)) for k in r["keep"])
        R = r["R"]
        rel = "" if R is None else f"{R[0, 1]:.2f}, {R[1, 0]:.2f}"
        lines.append(
            f"| {r['case']} | {', '.join(r['keep'])} | {_f(r['t50x'])} / {_f(r['t10x'])} "
            f"({r['stop']}, {r['run_s']:.3g}) | {_f(r['t50m'])} ({pct(r['t50m'], r['t50x'])}) | "
            f"{_f(r['t10m'])} ({pct(r['t10m'], r['t10x'])}) | {rel} | "
            f"{alone if len(r['keep']) > 1 else ''} |"
        )
    m6 = [100.0 * (r["t50m"] - r["t50x"]) / r["t50x"] for r in rows
          if r["case"] == "mast bays=6" and len(r["keep"]) == 2 and math.isfinite(r["t50x"])]
    span = f"{-max(m6):.0f}-{-min(m6):.0f} %" if m6 else "n/a"
    stalled = [f"{r['case']} {', '.join(r['keep'])}" for r in rows if r["stop"] == "wall_time"]
    chatter = (
        [f"- Stopped at the wall time (stop `wall_time`): {'; '.join(stalled)}."] if stalled
        else [
            f"- Every case ends on its cycles or its floor within the {WALL_S:g} s wall time",
            f"  (longest {max(r['run_s'] for r in rows):.3g} s): the exact reference's Zeno, "
            "bracket",
            "  and grazing rules (docs/simulate.md) end the chatter of the pairs that used to "
            "stall.",
        ]
    )
    lines += [
        "",
        "- **The masts' joints alone** are measured within -15 % to +7 % in t50, most within",
        "  3 %; the antenna's largest module-connection hinge alone is 34 % too lossy.",
        "- **The sums** hold for every pair of the 2-bay mast, including pairs in which one",
        "  joint's release unloads the other almost entirely; on the 6-bay mast's longeron a",
        "  pair decays about as slowly as its stronger member alone and the sum of the two",
        f"  drops is {span} too lossy in t50, as on the antenna's front/rear hinge pair. The load",
        "  relief does not tell the two kinds apart (both masts have pairs that unload each",
        "  other), so a sharing factor computed from it would be wrong on one of them.",
        "- **The 3-longeron mast** (a structure no law was developed on) is outside what the",
        "  one-mode decay describes: its first two modes are 63 and 70 Hz, the release from",
        "  the static shape with a gap excites both, and the reference DOF beats at their",
        "  difference (knee_b1_c0 alone: peaks 4.5, 4.3, 3.6, 2.7, 1.7, 1.5, 2.4, 3.3, 3.9,",
        "  4.1 mm). The exact t50 is then the first trough of the beat (0.05 s), and the",
        "  measured drops, taken from the same peaks over 11 cycles, are samples of the beat:",
        "  -59 % to +73 % on single knees. Measuring the followed mode's own amplitude (its",
        "  M-orthogonal projection) instead of the reference DOF's peaks, in the measurement",
        "  and in the references' comparison, is what this case needs (docs/theory.md",
        "  §4b: tried in the measurement alone, not adopted).",
        *chatter,
        "",
        "## 2. Breakpoints of the combined slack",
        "",
        "The frequency at equal peak of docs/validation.md (windows of two reference cycles",
        "down to the reference's t10, `jointnet.validation.freq_at_equal_peak`) against the",
        "saved penalty references, for four force laws of the same mode, each joint's",
        "losses kept on its own `eps_ref`: **own**, the prediction's, each joint's",
        "`eps_ref` read with it released alone and the nested states' tracked",
        "frequencies; **offset**, the same law with its breakpoints scaled so that its",
        "contact branch is centred at the contact mode's offset by virtual work",
        "(docs/force-law.md §1.1, `slack_offset=True`);",
        "**pushover**, the static pushover's breakpoints in the same nested states; and",
        "**closing**, the closing sequence (module notes of the script): from rest with",
        "every joint floating, the reference pushed outwards through the states, each",
        "state's shape the mode cluster that carries the contact mode's reference motion,",
        "the joints' openings accumulated state by state until each reaches its clearance,",
        "each segment at its state's frequency.",
        "",
        "| case | windows | own: worst / median | offset: worst / median | "
        "pushover: worst / median | closing: worst / median |",
        "|---|---|---|---|---|---|",
    ]

    def _wm(r) -> str:
        e = 100.0 * np.asarray(r.rel_err)
        return f"{e[np.argmax(np.abs(e))]:+.1f} / {np.median(e):+.1f} %" if e.size else "n/a"

    for case, fr in freq.items():
        if fr is None:
            lines.append(f"| {case} | no saved reference (scripts/make_validation.py) | | | | |")
            continue
        cells = " | ".join(_wm(fr[k]) if k in fr else "n/a" for k in LAWS)
        lines.append(f"| {case} | {fr['own'].rel_err.size} | {cells} |")
    lines.append("")
    for case, fr in freq.items():
        if fr is None:
            continue
        lines += [
            f"**{case}**, window by window (Hz; every second window):",
            "",
            "| mean peak mm | reference | own (err) | offset (err) | pushover (err) | "
            "closing (err) |",
            "|---|---|---|---|---|---|",
        ]
        own = fr["own"]
        for w in range(0, own.rel_err.size, 2):
            cells = []
            for k in LAWS:
                r = fr.get(k)
                cells.append(f"{r.f_pred_hz[w]:.1f} ({100 * r.rel_err[w]:+.1f} %)" if r else "n/a")
            lines.append(f"| {1e3 * own.peak_m[w]:.2f} | {own.f_ref_hz[w]:.1f} | "
                         f"{' | '.join(cells)} |")  # fmt: skip
        lines.append("")
    lines += [
        "- **Offset**: within 3 % down to a third of the start peak on all three (the",
        "  2-bay mast down to a fifth), where the own breakpoints are 5 % (2-bay) and 9.5 %",
        "  (6-bay) high at a third (the offset is 2.7 times the own law's on the 2-bay",
        "  mast, 1.07 times on the 6-bay mast, 0.68 times on the antenna); below, the",
        "  stretched inner segments are left: the 2-bay mast's last window -6.4 %, the",
        "  6-bay mast's last two +5.5 and +18.6 %. On two masts not used in development it",
        "  is too soft there (docs/force-law.md §1.1), so the prediction keeps its own.",
        "- **Pushover**: within 5 % on the 2-bay mast and the antenna; far too soft on the",
        "  6-bay mast: in the static solution many lightly loaded joints float at the peak",
        "  and the nested states release them entirely, which the reference's motion does",
        "  not show.",
        "- **Closing sequence**: halves the own breakpoints' worst error on both masts",
        "  (the 2-bay mast's joints close between 0.03 and 0.38 mm, and its frequency",
        "  jumps from 40 to 120 Hz near 0.13 mm), but is too soft on the antenna: there the",
        "  states' reference motion splits over modes that cancel (the followed cluster's",
        "  share of it is -3.3 to +4.5 in the first states, against 0-1.0 on the masts),",
        "  and the ribs' hinges, which barely open in their own release (`eps_ref`",
        "  1-35 um), close only at 0.5-0.7 mm.",
        "",
    ]
    write_page(PAGE, lines)
    print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
