"""Tests of jointnet.laws.impact: Eqs. (28)-(32), gamma_e and the calibration file."""

from __future__ import annotations

import json
import math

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
