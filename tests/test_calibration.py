"""Tests of jointnet.calibration and the ``jointnet calibrate-impact`` command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from jointnet.calibration import (
    SweepPoint,
    calibrate,
    fit_impact_law,
    measure_decrement_gradient,
)
from jointnet.cli import main
from jointnet.laws import (
    PAPER_IMPACT,
    ImpactCalibration,
    decrement_gradient,
    load_impact_calibration,
)
from jointnet.sim.two_cantilever import TwoCantilever

SHIPPED = Path(__file__).resolve().parents[1] / "jointnet" / "data" / "impact_calibration.json"


def test_fit_recovers_known_constants():
    # Synthetic "measurements" made by Eq. (28) itself with known constants: the fit
    # must give them back (no simulation involved).
    truth = ImpactCalibration(kappa=0.9, alpha=0.42, beta=1.2, e_knee=0.6, gamma_power=1.5)
    pts = []
    for rho, fb, eps, e in [
        (0.1, 15, 1e-3, 0),
        (0.5, 15, 1e-3, 0),
        (1.0, 12, 1e-3, 0),
        (1.0, 20, 1e-3, 0),
        (1.0, 15, 5e-4, 0),
        (1.0, 15, 2e-3, 0),
        (1.0, 15, 1e-3, 0.3),
        (1.0, 15, 1e-3, 0.7),
        (1.0, 15, 1e-3, 0.8),
        (1.0, 15, 1e-3, 0.9),
        (1.0, 7.5, 1e-3, 0),
    ]:
        fa = 5.0 if fb == 7.5 else 10.0
        s = TwoCantilever(m1=rho, m2=1.0, f1=fa, f2=fb, eps=eps, restitution=e)
        c = float(truth.decrement_gradient(eps, rho, fa, fb, e))
        pts.append(SweepPoint("x", s, c, 1.0, 10))
    res = fit_impact_law(pts)
    cal = res.calibration
    # Noise-free data and the true knee on the 0.025 grid: the optimum is exact up to
    # the least-squares tolerances (~1e-8 in log C).
    np.testing.assert_allclose(
        [cal.kappa, cal.alpha, cal.beta, cal.e_knee, cal.gamma_power],
        [0.9, 0.42, 1.2, 0.6, 1.5],
        rtol=1e-4,
    )
    assert res.max_abs_log_residual < 1e-6


def test_measured_c_is_proportional_to_clearance_at_fixed_eps_over_x0():
    # The two-cantilever model has no length scale but eps and x0: scaling both
    # scales every displacement, so C must scale exactly with eps.
    base = dict(m1=1.0, m2=1.0, f1=10.0, f2=15.0)
    m1 = measure_decrement_gradient(
        TwoCantilever(eps=1e-3, **base), 0.02, max_cycles=12, stop_fraction=0.7
    )
    m2 = measure_decrement_gradient(
        TwoCantilever(eps=2e-3, **base), 0.04, max_cycles=12, stop_fraction=0.7
    )
    # Exact similarity; event location and the pilot-sized span differ only by
    # solver tolerance (rtol 1e-10) -> 1e-6.
    np.testing.assert_allclose(m2.C, 2.0 * m1.C, rtol=1e-6)


def test_cli_quick_end_to_end(tmp_path, capsys):
    out = tmp_path / "cal.json"
    plots = tmp_path / "plots"
    code = main(["calibrate-impact", "-o", str(out), "--quick", "--plots", str(plots), "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    cal = load_impact_calibration(out)
    assert set(json.loads(out.read_text())) == {
        "kappa",
        "alpha",
        "beta",
        "e_knee",
        "gamma_power",
        "source",
    }
    vals = np.array([cal.kappa, cal.alpha, cal.beta, cal.e_knee, cal.gamma_power])
    assert np.all(np.isfinite(vals)) and cal.kappa > 0
    # The fitted law must reproduce the 8 quick simulations it was fitted to within
    # 25 % (5 parameters, 8 points, but C is not exactly linear in eps: measured max
    # |ln ratio| 0.17); the paper's constants miss them by a factor ~2.
    law = np.array([p["C_fitted_law"] for p in summary["points"]])
    sim = np.array([p["C"] for p in summary["points"]])
    np.testing.assert_allclose(law, sim, rtol=0.25)
    assert summary["rms_log_residual"] < summary["paper_rms_log_residual"]
    assert sorted(p.name for p in plots.iterdir()) == [
        "calibration_clearance.png",
        "calibration_frequency.png",
        "calibration_mass.png",
        "calibration_restitution.png",
    ]


def test_cli_bad_workers(tmp_path, capsys):
    assert main(["calibrate-impact", "-o", str(tmp_path / "c.json"), "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err


def test_shipped_calibration_loads_and_is_sane():
    cal = load_impact_calibration(SHIPPED)
    # Physics.md §1: the project's contact model gives 0.56-0.70 of the paper's C at
    # the baseline; the shipped constants must put the baseline in that band (+-10 %).
    ratio = cal.decrement_gradient(1e-3, 1.0, 10.0, 15.0, 0.0) / decrement_gradient(
        1e-3, 1.0, 10.0, 15.0, 0.0
    )
    assert 0.5 < ratio < 0.77
    assert cal != PAPER_IMPACT


@pytest.mark.slow
def test_full_calibration_matches_shipped_file():
    res = calibrate(quick=False, workers=2)
    shipped = load_impact_calibration(SHIPPED)
    got = res.calibration
    # Deterministic simulations and fit: the same numbers up to solver round-off.
    np.testing.assert_allclose(
        [got.kappa, got.alpha, got.beta, got.e_knee, got.gamma_power],
        [shipped.kappa, shipped.alpha, shipped.beta, shipped.e_knee, shipped.gamma_power],
        rtol=1e-5,
    )
    # Stated fit quality of the shipped calibration (docs/calibration.md).
    assert res.rms_log_residual < 0.12 and res.max_abs_log_residual < 0.45


def test_cycle_decrements_are_self_similar() -> None:
    from jointnet.calibration import measure_cycle_decrements

    s1 = TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=1e-3)
    s2 = TwoCantilever(m1=1.0, m2=1.0, f1=10.0, f2=15.0, eps=0.5e-3)
    # the model's only length scale is eps: D(s) is the same curve for both clearances
    r1 = measure_cycle_decrements(s1, 0.02, max_cycles=30)
    r2 = measure_cycle_decrements(s2, 0.01, max_cycles=30)
    common = np.asarray(r1.s)[(r1.s > 6) & (r1.s < 12)]
    d2 = np.interp(common, np.asarray(r2.s)[::-1], np.asarray(r2.D)[::-1])
    d1 = np.asarray(r1.D)[(r1.s > 6) & (r1.s < 12)]
    # same release x0/eps = 20: identical up to the peak refinement (~1e-4)
    np.testing.assert_allclose(d1, d2, rtol=2e-3)
    # the envelope steepens as the amplitude falls (D grows as s falls, s > 2)
    assert np.all(np.diff(d1) > 0)


def test_tabulated_table_reproduces_its_simulation() -> None:
    from jointnet.calibration import measure_cycle_decrements, tabulate_amplitude_law

    tab = tabulate_amplitude_law(phi=(0.3, 0.5), ratio=(0.6, 0.7), x0_over_eps=12.0)
    # a node of the table: its simulation, scaled (2.5x masses, eps 0.4 mm, 3x
    # frequencies: G depends on phi, r_f and s only), must give the tabulated curve
    s = TwoCantilever(m1=2.5 * 0.6, m2=2.5 * 1.4, f1=30.0, f2=30.0 / 0.7, eps=0.4e-3)
    rec = measure_cycle_decrements(s, 12.0 * 0.4e-3)
    sg, g, _ = tab.curves(s.m1, s.f1, s.m2, s.f2)
    pick = (np.asarray(rec.s) > 1.5) & (np.asarray(rec.s) < 0.9 * np.asarray(rec.s)[0])
    got = np.interp(np.log(np.asarray(rec.s)[pick]), np.log(sg), g)
    # scale-free model (peaks refined the same way) plus linear interpolation in ln s on
    # a 0.05-decade grid of a smooth curve: ~1e-3; 5e-3 is margin
    np.testing.assert_allclose(got, np.asarray(rec.D)[pick], rtol=5e-3)
