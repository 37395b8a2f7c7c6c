"""Tests of jointnet.laws.impact: Eqs. (28)-(32), gamma_e and the calibration file."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointnet.errors import InputError
from jointnet.laws import (
    PAPER_IMPACT,
    ImpactCalibration,
    decrement_gradient,
    impact_loss,
    internal_energy,
    load_impact_calibration,
    restitution_factor,
    save_impact_calibration,
)


def test_restitution_factor_shape() -> None:
    e = np.array([0.0, 0.2, 0.4, 0.55, 0.7, 1.0])
    got = restitution_factor(e)
    # constant up to the knee, linear to zero at e = 1 for power 1 (hand values)
    np.testing.assert_allclose(got, [1, 1, 1, 0.75, 0.5, 0], rtol=1e-14, atol=1e-15)
    # continuity at the knee and the power law above it
    np.testing.assert_allclose(restitution_factor(0.4 + 1e-12, 0.4, 3.0), 1.0, rtol=1e-10)
    np.testing.assert_allclose(restitution_factor(0.7, 0.4, 2.0), 0.25, rtol=1e-14)
    np.testing.assert_allclose(restitution_factor(0.7, 0.1, 1.0), 0.3 / 0.9, rtol=1e-14)


def test_decrement_gradient_eq28_by_hand() -> None:
    eps, rho, fa, fb = 1e-3, 0.5, 10.0, 15.0
    expected = 1.5 * eps * rho**0.35 * (fb**1.3 - fa**1.3) ** (1 / 1.3)
    # the printed formula evaluated independently; only rounding
    np.testing.assert_allclose(decrement_gradient(eps, rho, fa, fb, 0.2), expected, rtol=1e-14)
    # order of f_a, f_b does not matter (sorted)
    assert decrement_gradient(eps, rho, fb, fa, 0.2) == decrement_gradient(eps, rho, fa, fb, 0.2)
    # gamma_e multiplies: e = 0.7 halves C with the default knee and power
    np.testing.assert_allclose(
        decrement_gradient(eps, rho, fa, fb, 0.7), 0.5 * expected, rtol=1e-14
    )


@settings(max_examples=50, deadline=None)
@given(
    eps=st.floats(1e-5, 1e-2),
    rho=st.floats(0.01, 1.0),
    fa=st.floats(0.0, 50.0),
    df=st.floats(0.0, 50.0),
)
def test_decrement_gradient_scalings(eps: float, rho: float, fa: float, df: float) -> None:
    fb = fa + df
    c = decrement_gradient(eps, rho, fa, fb, 0.0)
    assert c >= 0
    # linear in eps, rho^alpha in the mass ratio (Fig. 11a, c): exact up to rounding
    np.testing.assert_allclose(decrement_gradient(2 * eps, rho, fa, fb, 0.0), 2 * c, rtol=1e-13)
    np.testing.assert_allclose(
        decrement_gradient(eps, 1.0, fa, fb, 0.0) * rho**0.35, c, rtol=1e-13, atol=1e-300
    )


def test_equal_frequencies_give_no_impact_loss() -> None:
    assert decrement_gradient(1e-3, 1.0, 12.0, 12.0, 0.0) == 0.0


def test_impact_loss_reproduces_eq31_with_eq29() -> None:
    k, C, f = 2500.0, 0.02, 8.0
    a1 = np.array([0.01, 0.005, 0.003])
    a2 = a1 - C / f  # Eq. (29)
    e_rl = impact_loss(k, (a1 + a2) / 2, C, f)
    # Eq. (31) with k1 = k2: 4 E_RL = k (a1^2 - a2^2) / 2 holds exactly at the mean a
    np.testing.assert_allclose(
        4 * e_rl, internal_energy(k, a1) - internal_energy(k, a2), rtol=1e-12
    )


@pytest.mark.parametrize(
    ("kwargs", "item"),
    [
        ({"clearance": -1e-3}, "clearance"),
        ({"mass_ratio": 1.5}, "mass_ratio"),
        ({"mass_ratio": -0.1}, "mass_ratio"),
        ({"restitution": 1.2}, "restitution"),
        ({"f_a": -1.0}, "f_a"),
        ({"beta": 0.0}, "beta"),
        ({"e_knee": 1.0}, "e_knee"),
    ],
)
def test_validation(kwargs: dict, item: str) -> None:
    args = {"clearance": 1e-3, "mass_ratio": 0.5, "f_a": 5.0, "f_b": 9.0, "restitution": 0.0}
    with pytest.raises(InputError) as info:
        decrement_gradient(**(args | kwargs))
    assert info.value.item == item


def test_calibration_method_and_defaults() -> None:
    assert PAPER_IMPACT == ImpactCalibration(1.5, 0.35, 1.3, 0.4, 1.0, "paper")
    cal = ImpactCalibration(kappa=1.0, alpha=0.5, beta=2.0, e_knee=0.2, gamma_power=2.0, source="x")
    direct = decrement_gradient(1e-3, 0.3, 5.0, 11.0, 0.6, 1.0, 0.5, 2.0, 0.2, 2.0)
    assert cal.decrement_gradient(1e-3, 0.3, 5.0, 11.0, 0.6) == direct
    with pytest.raises(InputError) as info:
        ImpactCalibration(beta=-1.0)
    assert info.value.item == "beta"
    with pytest.raises(InputError) as info:
        ImpactCalibration(kappa=math.nan)
    assert info.value.item == "kappa"


def test_calibration_roundtrip(tmp_path) -> None:
    cal = ImpactCalibration(
        kappa=0.9, alpha=0.3, beta=1.1, e_knee=0.3, gamma_power=1.7, source="sim"
    )
    path = save_impact_calibration(cal, tmp_path / "sub" / "impact.json")
    assert load_impact_calibration(path) == cal
    assert json.loads(path.read_text())["kappa"] == 0.9
    assert not list((tmp_path / "sub").glob("*.tmp"))


def test_calibration_file_errors(tmp_path) -> None:
    good = PAPER_IMPACT.to_dict()
    path = tmp_path / "cal.json"
    missing = {k: v for k, v in good.items() if k != "beta"}
    path.write_text(json.dumps(missing))
    with pytest.raises(InputError) as info:
        load_impact_calibration(path)
    assert info.value.item == "beta" and info.value.file == str(path)
    path.write_text(json.dumps(good | {"e_knee": 1.5}))
    with pytest.raises(InputError) as info:
        load_impact_calibration(path)
    assert info.value.item == "e_knee" and info.value.file == str(path)
    path.write_text(json.dumps(good | {"kappa": "big"}))
    with pytest.raises(InputError) as info:
        load_impact_calibration(path)
    assert info.value.item == "kappa"
    path.write_text("{not json")
    with pytest.raises(InputError) as info:
        load_impact_calibration(path)
    assert info.value.file == str(path)
    with pytest.raises(InputError):
        load_impact_calibration(tmp_path / "absent.json")
    # source is optional and extra keys (fit metadata) are ignored
    path.write_text(json.dumps({k: v for k, v in good.items() if k != "source"} | {"rms": 0.1}))
    assert load_impact_calibration(path).source == str(path)


# -- amplitude law (jointnet's extension of Eqs. 27-29) ---------------------------------


def test_pair_quantities_closed_form() -> None:
    from jointnet.laws.impact import gap_closing_parameter, pair_frequency, pair_offset_ratio

    m1, f1, m2, f2 = 0.3, 8.0, 0.7, 13.0
    w1, w2 = (2 * np.pi * f1) ** 2, (2 * np.pi * f2) ** 2
    k = m1 * w1 + m2 * w2
    wc2 = k / (m1 + m2)
    # stuck at x1 - x2 = eps: force balance k1 x1 + k2 x2 = 0 with x1 = xc + m2/M eps,
    # x2 = xc - m1/M eps gives the shifted centre |xc| / eps = q, solved here directly
    xc = np.linalg.solve([[m1 * w1 + m2 * w2]], [-(m1 * w1 * m2 - m2 * w2 * m1) / (m1 + m2)])[0]
    # rounding only (a 1x1 solve against the closed form)
    np.testing.assert_allclose(pair_offset_ratio(m1, f1, m2, f2), abs(xc), rtol=1e-12)
    np.testing.assert_allclose(pair_frequency(m1, f1, m2, f2), np.sqrt(wc2) / (2 * np.pi))
    np.testing.assert_allclose(
        gap_closing_parameter(0.02, 1e-3, m1, f1, m2, f2), 20 * abs(w2 - w1) / wc2, rtol=1e-12
    )
    # symmetric in the two sides
    assert pair_offset_ratio(m2, f2, m1, f1) == pytest.approx(pair_offset_ratio(m1, f1, m2, f2))


def test_amplitude_law_limits() -> None:
    from jointnet.laws.impact import GAP_CLOSING_CONSTANT, ImpactAmplitudeLaw

    law = ImpactAmplitudeLaw(b=0.9, m=0.6, s_t=0.5, n=0.6, h0=0.3, h1=0.01, s_h=0.5)
    s = np.array([1e6, 1e8])
    # b s^-m and the threshold vanish at large s: G -> K s^(-1/3) (the derived limit);
    # at s = 1e6 the correction is 0.9e-3.6 = 2.3e-4, so 1e-3 bounds it
    np.testing.assert_allclose(law.shape(s), GAP_CLOSING_CONSTANT * s ** (-1 / 3), rtol=1e-3)
    # the threshold: far below s_t the gap seldom closes and G is small
    assert law.shape(0.0) == 0.0 and law.shape(0.01) < 0.1 * law.shape(2.0)
    assert law.frequency_ratio(0.02, 1e-3, 1.0, 10.0, 1.0, 15.0) < 1.0
    with pytest.raises(InputError):
        ImpactAmplitudeLaw(b=-1.0, m=0.6, s_t=0.5, n=0.6, h0=0.3, h1=0.01, s_h=0.5)


def test_amplitude_law_file(tmp_path) -> None:
    import json

    from jointnet.laws.impact import load_amplitude_law

    shipped = Path(__file__).resolve().parent.parent / "jointnet" / "data"
    law = load_amplitude_law(shipped / "impact_calibration.json")
    assert law is not None and law.s_t > 0
    # the file still loads as a plain Eq. (28) calibration (backward compatible)
    assert load_impact_calibration(shipped / "impact_calibration.json").kappa > 0
    p = tmp_path / "old.json"
    p.write_text(json.dumps(PAPER_IMPACT.to_dict()))
    assert load_amplitude_law(p) is None
    p.write_text(json.dumps({**PAPER_IMPACT.to_dict(), "amplitude_law": {"b": 1.0}}))
    with pytest.raises(InputError, match="missing"):
        load_amplitude_law(p)


def test_amplitude_table_nodes_and_file(tmp_path) -> None:
    import json

    from jointnet.laws.impact import (
        ImpactAmplitudeTable,
        load_amplitude_table,
        pair_offset_ratio,
        pair_shape_variables,
    )

    phi, ratio, s = [0.2, 0.5, 0.8], [0.5, 0.7, 0.9], [0.5, 1.0, 2.0, 4.0]
    P, R, S = np.meshgrid(phi, ratio, s, indexing="ij")
    G = 1.0 + P + 2 * R + 0.1 * np.log(S)  # linear in phi, r_f, ln s: interpolated exactly
    t = ImpactAmplitudeTable(phi, ratio, s, G, 0.5 * G)
    m1, f1, m2, f2 = 1.3, 7.0, 0.7, 10.0  # phi = 0.65, r_f = 0.7
    p_, r_ = pair_shape_variables(m1, f1, m2, f2)
    q = pair_offset_ratio(m1, f1, m2, f2)
    spread = abs(f2**2 - f1**2) / ((m1 * f1**2 + m2 * f2**2) / 2.0)
    eps, a = 1e-3, 1.5e-3 / spread  # s = 1.5
    g = 1.0 + p_ + 2 * r_ + 0.1 * np.log(1.5)
    # splines reproduce a linear function exactly; linear in ln s too: rounding only
    np.testing.assert_allclose(
        t.decrement_per_cycle(a, eps, m1, f1, m2, f2), eps * q * g, rtol=1e-12
    )
    np.testing.assert_allclose(
        t.frequency_ratio(a, eps, m1, f1, m2, f2), 1 - q * eps / a * 0.5 * g, rtol=1e-12
    )
    # below the grid the gap does not close: no loss, no shift
    assert t.decrement_per_cycle(0.1 * a, eps, m1, f1, m2, f2) == 0.0
    # above it, the derived s^(-1/3) continuation of the last node
    big = t.decrement_per_cycle(8 * a / 1.5 * 4, eps, m1, f1, m2, f2)
    top = t.decrement_per_cycle(4 * a / 1.5, eps, m1, f1, m2, f2)
    np.testing.assert_allclose(big / top, 8 ** (-1 / 3), rtol=1e-12)
    p = tmp_path / "tab.json"
    p.write_text(json.dumps({**PAPER_IMPACT.to_dict(), "amplitude_table": t.to_dict()}))
    assert load_amplitude_table(p) == t
    with pytest.raises(InputError, match="shape"):
        ImpactAmplitudeTable(phi, ratio, s, G[:, :, :2], G)
    shipped = Path(__file__).resolve().parent.parent / "jointnet" / "data"
    tab = load_amplitude_table(shipped / "impact_calibration.json")
    assert tab is not None and tab.G.shape == (9, 6, 61)
