"""jointnet.paper: the configurations' modal inputs, and the runnable example scripts end to end."""

from __future__ import annotations

import csv
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from jointnet.errors import InputError
from jointnet.laws import PAPER_IMPACT, friction_loss_constricted_from_load
from jointnet.paper import (
    BETA1L,
    Config1,
    Config2,
    RectBeam,
    cantilever_mode,
    config1_case,
    config2_case,
    configuration,
    predict_case,
)

ROOT = Path(__file__).resolve().parent.parent


def _load_script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _phi(x: float, bl: float = BETA1L) -> tuple[float, float, float, float]:
    """phi and its first three derivatives (per unit length L = 1)."""
    s = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))
    c, ch, sn, sh = math.cos(bl * x), math.cosh(bl * x), math.sin(bl * x), math.sinh(bl * x)
    return (
        ch - c - s * (sh - sn),
        bl * (sh + sn - s * (ch - c)),
        bl**2 * (ch + c - s * (sh + sn)),
        bl**3 * (sh - sn - s * (ch + c)),
    )


def test_cantilever_mode_against_rayleigh_quotient() -> None:
    beam = RectBeam(0.5, 0.02, 0.002)
    mode = cantilever_mode(beam)
    L = beam.length
    tip = _phi(1.0)[0]
    # modal mass and strain energy by quadrature of the exact shape (x in units of L)
    m_q = beam.rho * beam.area * L * quad(lambda x: (_phi(x)[0] / tip) ** 2, 0, 1)[0]
    k_q = beam.EI / L**3 * quad(lambda x: (_phi(x)[2] / tip) ** 2, 0, 1)[0]
    # quad on a smooth integrand is accurate to ~1e-12; 1e-9 leaves margin
    np.testing.assert_allclose(mode.m_star, m_q, rtol=1e-9)
    np.testing.assert_allclose(mode.k_star, k_q, rtol=1e-9)
    # root moment and shear of the tip-normalised shape, EI w''(0) and EI |w'''(0)|
    np.testing.assert_allclose(mode.moment_per_tip, beam.EI / L**2 * _phi(0.0)[2] / tip, rtol=1e-12)
    np.testing.assert_allclose(
        mode.shear_per_tip, beam.EI / L**3 * abs(_phi(0.0)[3]) / tip, rtol=1e-12
    )
    # the modal root moment is 3.516 EI/L^2, 17 % above the static tip-load 3 EI/L^2
    assert mode.moment_per_tip / (3 * beam.EI / L**2) == pytest.approx(1.172, abs=1e-3)


def test_config1_clearances_and_frequency() -> None:
    c = config1_case(Config1(root="small_clearance", theta0=0.01))
    # eps = theta0 L exactly (docs/theory.md §R2 item 3)
    np.testing.assert_allclose(c.clearance, 0.01 * 0.5, rtol=1e-15)
    beam = RectBeam(0.5, 0.02, 0.002)
    f1 = BETA1L**2 / (2 * math.pi) * math.sqrt(beam.EI / (beam.rho * beam.area * 0.5**4))
    np.testing.assert_allclose(c.f1, f1, rtol=1e-14)  # same formula, rounding only
    assert c.f0 == 0.0
    # the constricted reading grows with n (friction moment mu b h n over the joint)
    e1 = config1_case(Config1(root="constricted", n=0.75e6)).clearance
    e2 = config1_case(Config1(root="constricted", n=1.25e6)).clearance
    assert 0 < e1 < e2 < 1e-3


def test_constricted_first_cycle_matches_eq23() -> None:
    cfg = Config1(root="constricted", n=1.25e6)
    case = config1_case(cfg)
    d = predict_case(case)
    mode = cantilever_mode(cfg.beam)
    a = case.a0
    e_fl = friction_loss_constricted_from_load(
        mode.moment_per_tip * a,
        mode.shear_per_tip * a,
        cfg.mu,
        cfg.b,
        cfg.h,
        cfg.n,
        cfg.joint_E,
        cfg.joint_I,
        cfg.l,
    )
    # xi = 4 E_FL / (k a^2 / 2) from the public Eq. (23); the decay's float kernel
    # should agree to rounding
    np.testing.assert_allclose(
        d.xi_mechanism["friction"][0], 8 * e_fl / (mode.k_star * a * a), rtol=1e-10
    )


def test_config2_halves_differ() -> None:
    c = config2_case(Config2(), calibration=PAPER_IMPACT)
    imp = c.mechanisms[0]
    assert imp.f_a != imp.f_b and imp.gradient(1e-3) > 0
    # stuck pair's frequency lies between the halves'
    assert min(imp.f_a, imp.f_b) < c.f1 < max(imp.f_a, imp.f_b)
    # half lengths 0.55 / 0.45 m with one section: mass ratio = length ratio
    np.testing.assert_allclose(imp.mass_ratio, 0.45 / 0.55, rtol=1e-12)
    with pytest.raises(InputError):
        configuration("paper-config2", theta0=0.01)
    with pytest.raises(InputError):
        Config2(pin_position=1.2)
    with pytest.raises(InputError, match="hole_diameter"):
        Config2(eps=5e-3)  # a 10-mm clearance in the 8-mm hole


def test_old_configuration_names_warn_and_map_to_the_new() -> None:
    from jointnet.errors import JointnetDeprecationWarning

    with pytest.warns(JointnetDeprecationWarning, match="paper-config2"):
        old = configuration("config2", eps=5e-4)
    assert old == configuration("paper-config2", eps=5e-4)
    with pytest.raises(InputError, match="unknown configuration"):
        configuration("config3")
    with pytest.warns(JointnetDeprecationWarning, match="jointnet.paper"):
        import importlib

        import jointnet.examples.paper as old_module

        importlib.reload(old_module)
    assert old_module.Config1 is Config1 and old_module.example_config is configuration


def test_fe_model_and_single_joint_case_read_one_configuration(tmp_path) -> None:
    """One definition: the model file carries the case's peak, clearance and section."""
    import tomllib

    from jointnet.paper import fe_model

    cfg = Config1(root="small_clearance", theta0=0.01, peak=0.04)
    case = config1_case(cfg)
    _, toml = fe_model(cfg, elements=4)
    doc = tomllib.loads(toml)
    assert doc["analysis"]["amplitude"] == case.peak0  # the same number, not recomputed
    # theta0 = eps / L back from the tip clearance: one rounding (0.01 * 0.5 / 0.5)
    np.testing.assert_allclose(doc["joints"]["root"]["theta0"] * 0.5, case.clearance, rtol=1e-15)
    assert doc["sections"]["beam"]["height"] == cfg.beam.width


@pytest.fixture(scope="module")
def config1_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("config1")
    assert _load_script("paper_config1").main([str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def config2_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("config2")
    assert _load_script("paper_config2").main([str(out)]) == 0
    return out


def test_config1_script_outputs(config1_run: Path) -> None:
    res = json.loads((config1_run / "results.json").read_text())
    assert set(res) == {
        "constricted_n0.75",
        "constricted_n1.25",
        "small_clearance_theta0.02",
        "small_clearance_theta0.01",
    }
    for label, s in res.items():
        for name in (
            "decay.csv",
            "summary.json",
            "log_decrement.png",
            "frequency.png",
            "envelope.png",
        ):
            assert (config1_run / label / name).stat().st_size > 0
        # the bilinear reference is piecewise exact (rtol 1e-12), its period read from a
        # parabola-refined peak on 256 samples per period: errors ~1e-7; 1e-5 is margin
        assert s["reference"]["max_freq_error"] < 1e-5, label


def test_config1_small_clearance_frequency_falls_to_zero(config1_run: Path) -> None:
    for label in ("small_clearance_theta0.02", "small_clearance_theta0.01"):
        d = _read_csv(config1_run / label / "decay.csv")
        f = d["freq_hz"]
        assert np.all(np.diff(f) < 0), label
        # Eq. (3) with f0 = 0: f -> 0 as a -> 0; the motion ends with f well below f1
        assert f[-1] < 0.45 * f[0], label
        # and each frequency is Eq. (3) at the cycle's starting overshoot
        eps = d["peak_m"][0] - d["a_m"][0]
        a_start = np.concatenate(
            (
                [json.loads((config1_run / label / "summary.json").read_text())["inputs"]["a0_m"]],
                d["a_m"][:-1],
            )
        )
        f1 = json.loads((config1_run / label / "summary.json").read_text())["inputs"]["f1_hz"]
        # CSV holds 10 significant digits
        np.testing.assert_allclose(f, f1 / (1 + 2 / np.pi * eps / a_start), rtol=1e-8)


def test_config1_gravity_dominates_at_small_amplitude(config1_run: Path) -> None:
    d = _read_csv(config1_run / "small_clearance_theta0.01" / "decay.csv")
    g, fr = d["xi_gravity"], d["xi_friction"]
    assert g[0] < fr[0]  # at the start (a0 = 30 mm) friction is larger
    assert g[-2] > 5 * (fr[-2] + d["xi_structural"][-2])  # near the end gravity dominates
    # xi_g a^2 is constant (Eq. 37 is amplitude independent); CSV rounding 1e-9
    a_start = np.concatenate(([0.03], d["a_m"][:-1]))
    np.testing.assert_allclose(g * a_start**2, g[0] * 0.03**2, rtol=1e-8)
    # friction of the small-clearance joint does not depend on the amplitude (Eq. 25)
    np.testing.assert_allclose(fr, fr[0], rtol=1e-9)


def test_config1_constricted_xi_depends_on_amplitude(config1_run: Path) -> None:
    d = _read_csv(config1_run / "constricted_n1.25" / "decay.csv")
    x = d["xi_friction"]
    k = int(np.argmax(x))
    # rises as the amplitude falls (the n terms of Eq. 23), then the joint sticks
    assert 0 < k < len(x) - 1 and x[k] > 2 * x[0]
    assert x[-1] == 0.0
    d75 = _read_csv(config1_run / "constricted_n0.75" / "decay.csv")
    # the lower prestress slips down to smaller amplitudes
    a_stick_125 = d["a_m"][np.nonzero(x == 0)[0][0]]
    a_stick_075 = d75["a_m"][np.nonzero(d75["xi_friction"] == 0)[0][0]]
    assert a_stick_075 < a_stick_125


def test_config2_script_outputs(config2_run: Path) -> None:
    res = json.loads((config2_run / "results.json").read_text())
    for label in ("eps1.0", "eps0.5"):
        s = res[label]
        d = _read_csv(config2_run / label / "decay.csv")
        # peak = a for configuration 2 (the clearance is in the relative coordinate)
        np.testing.assert_array_equal(d["peak_m"], d["a_m"])
        # the amplitude law lowers the frequency below f1 by q eps H(s)/a, with
        # q = 0.196 and H about 0.4-0.5: about 0.5 % at the start (a = 20 eps; the
        # simulation's first cycles run at 0.9953 f1), a few percent at a = 2 eps, and
        # it falls as the amplitude falls
        f, f1 = d["freq_hz"], s["inputs"]["f1_hz"]
        assert np.all(f < f1) and np.all(np.diff(f) <= 0)
        assert 0.993 * f1 < f[0] < 0.998 * f1
        inv = s["investigation"]
        # the calibration and the simulation agree on C to ~8 % here (measured 8.4 %
        # and 7.1 %); 12 % flags a regression of either
        assert abs(inv["C_calibrated_m_s"] / inv["C_simulation_undamped_m_s"] - 1) < 0.12
        # the paper's constants are about twice the simulation's C (docs/theory.md §R1)
        assert inv["C_paper_m_s"] > 1.5 * inv["C_simulation_undamped_m_s"]


def test_config2_agreement_measured(config2_run: Path) -> None:
    """The agreement reached (docs/examples/paper-config2.md); bounds just above it."""
    res = json.loads((config2_run / "results.json").read_text())
    r1, r05 = res["eps1.0"]["reference"], res["eps0.5"]["reference"]
    # with the tabulated amplitude law, measured down to 10 %: envelope 0.011 and 0.014
    # relative (0.0015 of the initial peak both), frequency 0.0018 and 0.00063; Eq. (28)'s
    # constant C and f = f1 gave 0.63 / 0.10 and 0.027 / 0.017. Bounds ~25 % above.
    assert r1["max_envelope_error"] < 0.014
    assert r05["max_envelope_error"] < 0.018
    assert r1["max_freq_error"] < 0.0023
    assert r05["max_freq_error"] < 0.0008
    inv1, inv05 = res["eps1.0"]["investigation"], res["eps0.5"]["investigation"]
    # down to 40 % of the initial peak the relative envelope error was 0.0029 and 0.0027
    assert inv1["calibrated_to_40pct"]["max_envelope_error"] < 0.004
    # the constant-C prediction is the one that failed (the amplitude dependence matters)
    assert inv1["constant_C_to_10pct"]["max_envelope_error"] > 0.3
    assert inv05["constant_C_to_10pct"]["max_freq_error"] > 0.01


def test_config2_done_when_criterion(config2_run: Path) -> None:
    """Issue 2: envelope within 5 % down to 10 % of the start, frequency within 0.5 %."""
    res = json.loads((config2_run / "results.json").read_text())
    for label in ("eps1.0", "eps0.5"):
        r = res[label]["reference"]
        assert r["max_envelope_error"] <= 0.05, label
        assert r["max_freq_error"] <= 0.005, label
