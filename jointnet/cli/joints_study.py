"""The mode-switch study of ``jointnet modes MODEL --joints -o DIR``.

For one contact mode (``--mode``, 1-based among the elastic modes) every clearance joint
is released alone (:func:`jointnet.reduction.joint_modes`), and the joints are released
cumulatively in switching order (:func:`jointnet.reduction.nested_states`). Writes into
DIR (all atomically):

- ``joints.csv``: one row per clearance joint, sorted by switching amplitude, largest
  first (the order in which the joints stop making contact as the vibration decays):
  ``switch_order, joint, type, kind, clearance_dofs, eps, switch_amplitude_m,
  f_contact_hz, f_noncontact_hz, df_percent, mac, mechanism, floating, delta, M0, P,
  m_a, m_b, f_a_hz, f_b_hz, m_star, k_star``. ``switch_amplitude_m`` is ``eps_ref``:
  the reference amplitude at which the joint reaches contact (rad for a rotation
  reference); ``df_percent`` the frequency drop ``100 (f1 - f0) / f1``; ``M0`` (N m)
  and ``P`` (N) per unit reference amplitude; ``m_a <= m_b`` (kg) and ``f_a, f_b`` (Hz)
  the two sides of Eq. (28) (``inf`` / ``nan`` for a side held by a support);
  ``delta`` the relative displacement across the joint per unit reference amplitude in
  its own noncontact shape (m or rad).
- ``joint_states.csv``: the nested states, ``n_floating, last_released,
  switch_amplitude_m, freq_hz, m_star, k_star, mac_contact, mechanism, floating``.
- ``joint_shapes.vtu``: the contact shape (point data ``contact``) and every noncontact
  shape (``noncontact_NNN_<joint>``, NNN the switch order = the row of ``joints.csv``
  holding its frequency), m per unit reference, with ``*_rotation`` companions.
  (meshio's VTU writer drops field data, so the frequencies are not in the file.)
- ``joint_frequency_drop.png`` and ``joint_floating_frequency.png``.

:func:`run_joint_study` returns the same tables for ``--json``.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

import numpy as np

from jointnet._csv import csv_text
from jointnet._json import finite_or_none
from jointnet.errors import InputError

__all__ = [
    "add_joint_args",
    "check_joint_args",
    "joint_table",
    "state_table",
    "run_joint_study",
    "text_summary",
]

JOINT_COLUMNS = (
    "switch_order",
    "joint",
    "type",
    "kind",
    "clearance_dofs",
    "eps",
    "switch_amplitude_m",
    "f_contact_hz",
    "f_noncontact_hz",
    "df_percent",
    "mac",
    "mechanism",
    "floating",
    "delta",
    "M0",
    "P",
    "m_a",
    "m_b",
    "f_a_hz",
    "f_b_hz",
    "m_star",
    "k_star",
)
STATE_COLUMNS = (
    "n_floating",
    "last_released",
    "switch_amplitude_m",
    "freq_hz",
    "m_star",
    "k_star",
    "mac_contact",
    "mechanism",
    "floating",
)
_REL_NAMES = ("u1", "u2", "u3", "r1", "r2", "r3")


def add_joint_args(parser: argparse.ArgumentParser) -> None:
    """Add ``--joints``, ``--exact`` and ``--mode`` to the ``modes`` subcommand."""
    g = parser.add_argument_group("mode-switch study")
    g.add_argument(
        "--joints",
        action="store_true",
        help="contact and noncontact modes of every clearance joint (joints.csv, VTU, PNG)",
    )
    g.add_argument(
        "--exact",
        action="store_true",
        help="with --joints: a full re-solve per joint and state instead of the reduced solve",
    )
    g.add_argument(
        "--mode",
        type=int,
        default=1,
        help="with --joints: the contact mode studied, 1-based among elastic modes (default 1)",
    )


def check_joint_args(args: argparse.Namespace) -> None:
    """Bad combinations are InputError (exit code 2)."""
    if not getattr(args, "joints", False):
        if getattr(args, "exact", False):
            raise InputError("needs --joints", item="--exact")
        if getattr(args, "mode", 1) != 1:
            raise InputError("needs --joints", item="--mode")
        return
    if args.mode < 1:
        raise InputError(f"must be at least 1, got {args.mode}", item="--mode")


def joint_table(model: Any, jm: Any) -> list[dict[str, Any]]:
    """One row per clearance joint, by switching amplitude descending (module notes).

    Parameters
    ----------
    model : jointnet.model.Model
    jm : jointnet.reduction.JointModes

    Returns
    -------
    list of dict
        Keys :data:`JOINT_COLUMNS`; floats may be ``inf`` or ``nan``.
    """
    from jointnet.report.joint_plots import frequency_drop_percent

    order = np.argsort(-np.asarray(jm.eps_ref), kind="stable")
    drop = frequency_drop_percent(jm.f_contact, jm.f_noncontact)
    rows = []
    for k, p in enumerate(order.tolist()):
        joint = model.joints[int(jm.joints[p])]
        jt = model.joint_types[joint.type]
        cl = np.flatnonzero(np.isfinite(jm.eps[p]))
        rows.append(
            {
                "switch_order": k + 1,
                "joint": jm.names[p],
                "type": joint.type,
                "kind": jt.kind,
                "clearance_dofs": " ".join(_REL_NAMES[i] for i in cl),
                "eps": float(np.max(jm.eps[p][cl])) if cl.size else float("nan"),
                "switch_amplitude_m": float(jm.eps_ref[p]),
                "f_contact_hz": float(jm.f_contact),
                "f_noncontact_hz": float(jm.f_noncontact[p]),
                "df_percent": float(drop[p]),
                "mac": float(jm.mac[p]),
                "mechanism": bool(jm.mechanism[p]),
                "floating": bool(jm.floating[p]),
                "delta": float(np.linalg.norm(jm.delta[p][cl])) if cl.size else float("nan"),
                "M0": float(jm.M0[p]),
                "P": float(jm.P[p]),
                "m_a": float(jm.m_a[p]),
                "m_b": float(jm.m_b[p]),
                "f_a_hz": float(jm.f_a[p]),
                "f_b_hz": float(jm.f_b[p]),
                "m_star": float(jm.m_star[p]),
                "k_star": float(jm.k_star[p]),
            }
        )
    return rows


def state_table(ns: Any) -> list[dict[str, Any]]:
    """One row per nested release state (``n_floating`` = 0 .. J).

    Parameters
    ----------
    ns : jointnet.reduction.NestedStates

    Returns
    -------
    list of dict
        Keys :data:`STATE_COLUMNS`; state 0 has ``last_released = ""`` and
        ``switch_amplitude_m = inf``.
    """
    rows = []
    for s in range(len(ns.freq_hz)):
        rows.append(
            {
                "n_floating": s,
                "last_released": ns.names[s - 1] if s else "",
                "switch_amplitude_m": float(ns.eps_ref[s - 1]) if s else float("inf"),
                "freq_hz": float(ns.freq_hz[s]),
                "m_star": float(ns.m_star[s]),
                "k_star": float(ns.k_star[s]),
                "mac_contact": float(ns.mac_contact[s]),
                "mechanism": bool(ns.mechanism[s]),
                "floating": bool(ns.floating[s]),
            }
        )
    return rows


def _csv(rows: list[dict[str, Any]], columns: tuple[str, ...]) -> str:
    return csv_text(columns, ([r[c] for c in columns] for r in rows))


def _field_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]+", "_", name).strip("_")


def write_shapes_vtu(path: Path, model: Any, jm: Any, order: np.ndarray) -> Path:
    """The contact shape and every noncontact shape (in ``order``) in one ``.vtu``."""
    import meshio

    from jointnet.report.vtu import write_meshio

    system = jm.system
    point_data: dict[str, np.ndarray] = {}
    u = np.asarray(system.expand(jm.shape_contact)).reshape(-1, 6)
    point_data["contact"] = np.ascontiguousarray(u[:, :3])
    point_data["contact_rotation"] = np.ascontiguousarray(u[:, 3:])
    for k, p in enumerate(order.tolist()):
        u = np.asarray(jm.nodal_shape(p)).reshape(-1, 6)
        key = f"noncontact_{k + 1:03d}_{_field_name(jm.names[p])}"
        point_data[key] = np.ascontiguousarray(u[:, :3])
        point_data[key + "_rotation"] = np.ascontiguousarray(u[:, 3:])
    mesh = meshio.Mesh(
        np.asarray(model.nodes, float),
        [("line", np.asarray(model.elements, np.int64))],
        point_data=point_data,
        cell_data={"section": [np.asarray(model.element_section, np.int32)]},
    )
    return write_meshio(path, mesh, file_format="vtu")


def run_joint_study(args: argparse.Namespace, model: Any, outdir: str | Path) -> dict[str, Any]:
    """Run the mode-switch study of ``model`` and write its files into ``outdir``.

    Parameters
    ----------
    args : argparse.Namespace
        ``mode`` (1-based elastic contact mode), ``exact``; ``no_plot`` and ``no_vtu``
        are honoured when present.
    model : jointnet.model.Model
    outdir : str or Path

    Returns
    -------
    dict
        ``mode, exact, f_contact_hz, m_star, k_star, n_joints, not_switching, joints``
        (the rows of ``joints.csv``), ``states`` (of ``joint_states.csv``) and ``files``;
        non-finite numbers are ``None`` (JSON has no inf / NaN).

    Raises
    ------
    InputError
        The model has no clearance joint, or ``--mode`` is out of range.
    """
    from jointnet._atomic import write_text
    from jointnet.reduction import joint_modes, nested_states

    check_joint_args(args)
    if not model.joints or not any(
        "clearance" in model.joint_types[j.type].dof_states for j in model.joints
    ):
        raise InputError(
            "has no clearance joint: nothing switches (use a joint of type clearance, "
            "small_clearance)",
            file=str(model.source) if model.source else None,
            item="joints",
        )
    exact = bool(getattr(args, "exact", False))
    jm = joint_modes(model, int(args.mode), exact=exact)
    ns = (
        nested_states(jm, exact=exact)
        if not exact
        else nested_states(model, int(args.mode), exact=True)
    )
    rows = joint_table(model, jm)
    states = state_table(ns)
    out = Path(outdir)
    files: dict[str, Path] = {
        "joints_csv": write_text(out / "joints.csv", _csv(rows, JOINT_COLUMNS)),
        "states_csv": write_text(out / "joint_states.csv", _csv(states, STATE_COLUMNS)),
    }
    order = np.argsort(-np.asarray(jm.eps_ref), kind="stable")
    if not getattr(args, "no_vtu", False):
        files["joints_vtu"] = write_shapes_vtu(out / "joint_shapes.vtu", model, jm, order)
    if not getattr(args, "no_plot", False):
        from jointnet.report.joint_plots import plot_floating_frequency, plot_frequency_drop

        what = f"mode {jm.mode}, f1 = {jm.f_contact:.4g} Hz"
        files["drop_png"] = plot_frequency_drop(
            out / "joint_frequency_drop.png",
            [r["joint"] for r in rows],
            np.array([r["df_percent"] for r in rows]),
            mechanism=np.array([r["mechanism"] for r in rows]),
            switch_amplitude=np.array([r["switch_amplitude_m"] for r in rows]),
            title=f"frequency drop per joint released alone ({what})",
        )
        files["floating_png"] = plot_floating_frequency(
            out / "joint_floating_frequency.png",
            ns.freq_hz,
            ns.eps_ref,
            title=f"joints floating one by one ({what})",
        )

    def clean(rs: list[dict[str, Any]]) -> list[dict[str, Any]]:
        return [{k: finite_or_none(v) for k, v in r.items()} for r in rs]

    return {
        "mode": int(jm.mode),
        "exact": exact,
        "f_contact_hz": float(jm.f_contact),
        "m_star": finite_or_none(float(jm.m_star_contact)),
        "k_star": finite_or_none(float(jm.k_star_contact)),
        "n_joints": len(rows),
        "not_switching": [model.joints[int(j)].name for j in jm.not_switching],
        "joints": clean(rows),
        "states": clean(states),
        "files": {k: str(v) for k, v in files.items()},
    }


def text_summary(study: dict[str, Any], max_rows: int = 10) -> list[str]:
    """Lines for the terminal: the first joints to switch and the nested states' range.

    Parameters
    ----------
    study : dict
        The result of :func:`run_joint_study`.
    max_rows : int
        Joints listed (the first to stop making contact).

    Returns
    -------
    list of str
    """

    def num(x: Any, fmt: str) -> str:
        return "inf" if x is None else format(x, fmt)

    rows = study["joints"]
    out = [
        f"joint study, mode {study['mode']}: f1 = {study['f_contact_hz']:.6g} Hz, "
        f"{study['n_joints']} clearance joints" + (" (full re-solves)" if study["exact"] else ""),
        f"{'#':>4} {'switch_amp_m':>12} {'f0_hz':>10} {'drop_%':>8} {'mac':>6}  joint",
    ]
    for r in rows[:max_rows]:
        flag = " (release makes a mechanism)" if r["mechanism"] else ""
        out.append(
            f"{r['switch_order']:>4} {num(r['switch_amplitude_m'], '12.4g')} "
            f"{num(r['f_noncontact_hz'], '10.5g')} {num(r['df_percent'], '8.3g')} "
            f"{num(r['mac'], '6.3f')}  {r['joint']}{flag}"
        )
    if len(rows) > max_rows:
        out.append(f"     ... {len(rows) - max_rows} more in joints.csv")
    states = study["states"]
    if states:
        last = states[-1]
        out.append(
            f"all {last['n_floating']} joints floating: {num(last['freq_hz'], '.6g')} Hz"
            + (" (and a zero-frequency mechanism)" if last["mechanism"] else "")
        )
    return out
