"""Tests of jointnet.laws.energy: Eqs. (30), (33)-(36) and the structural term."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointnet.errors import InputError
from jointnet.laws import (
    LogDecrement,
    internal_energy,
    log_decrement,
    loss_factor,
    next_amplitude,
    structural_loss_factor,
)


@settings(max_examples=80, deadline=None)
@given(a0=st.floats(1e-6, 1.0), xi=st.floats(0.0, 0.999))
def test_eq35_inverts_eq34(a0: float, xi: float) -> None:
    a1 = next_amplitude(a0, xi)
    # Eq. (34): xi = 1 - (a1/a0)^2; the round trip loses only rounding (relative to 1)
    assert abs((1 - (a1 / a0) ** 2) - xi) < 1e-12
    d = log_decrement(a0, a1)
    # Eq. (36): exact form is -ln(sqrt(1 - xi)); approximate is 1 - sqrt(1 - xi)
    np.testing.assert_allclose(d.exact, -0.5 * math.log1p(-xi), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(d.paper, 1 - math.sqrt(1 - xi), rtol=1e-9, atol=1e-15)
    assert d.exact >= d.paper  # ln(1/u) >= 1 - u


def test_next_amplitude_ends_at_xi_one() -> None:
    got = next_amplitude(np.array([1.0, 1.0, 1.0]), np.array([1.0, 1.5, 0.75]))
    np.testing.assert_array_equal(got, [0.0, 0.0, 0.5])
    d = log_decrement(1.0, 0.0)
    assert isinstance(d, LogDecrement)
    assert d.paper == 1.0 and d.exact == math.inf


def test_log_decrement_small_delta_agree() -> None:
    d = log_decrement(1.0, 1 - 1e-4)
    # ln(1/(1-x)) = x + x^2/2 + ...: relative gap x/2 = 5e-5
    np.testing.assert_allclose(d.paper, d.exact, rtol=6e-5)
    assert not np.isclose(d.paper, d.exact, rtol=4e-5, atol=0.0)


def test_loss_factor_eq33_and_internal_energy() -> None:
    e_i = internal_energy(2000.0, 0.01)
    assert e_i == pytest.approx(0.1, rel=1e-15)  # 2000 * 1e-4 / 2, rounding only
    xi = loss_factor(1e-3, 2e-3, e_i, E_FLg=5e-4, xi_sl=0.0199)
    # 4 * 3.5e-3 / 0.1 + 0.0199 by hand
    np.testing.assert_allclose(xi, 0.14 + 0.0199, rtol=1e-14)
    arr = loss_factor(np.array([0.0, 1e-3]), 0.0, np.array([[0.1], [0.2]]))
    assert arr.shape == (2, 2)


def test_structural_loss_factor() -> None:
    # paper's value delta_SL = 0.01 -> 1 - 0.99^2 by hand
    np.testing.assert_allclose(structural_loss_factor(0.01), 0.0199, rtol=1e-13)
    # consistent with Eq. (35)/(36) in the paper's approximate form
    xi = structural_loss_factor(0.05)
    np.testing.assert_allclose(log_decrement(1.0, next_amplitude(1.0, xi)).paper, 0.05, rtol=1e-12)


@pytest.mark.parametrize(
    ("func", "args", "item"),
    [
        (internal_energy, (-1.0, 0.1), "stiffness"),
        (loss_factor, (1.0, 1.0, 0.0), "E_I"),
        (loss_factor, (1.0, 1.0, 1.0, 0.0, -0.1), "xi_sl"),
        (next_amplitude, (-1.0, 0.1), "a0"),
        (log_decrement, (0.0, 0.1), "a0"),
        (log_decrement, (1.0, -0.1), "a1"),
        (structural_loss_factor, (1.5,), "delta_sl"),
    ],
)
def test_validation(func, args: tuple, item: str) -> None:
    with pytest.raises(InputError) as info:
        func(*args)
    assert info.value.item == item
