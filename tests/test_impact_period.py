"""The period measured in a joint's exact gap system (jointnet.impact.measure)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from jointnet.decay.force_law import force_law, period
from jointnet.errors import InputError
from jointnet.impact.law import mix_drops
from jointnet.impact.measure import ImpactDrop, drop_table, measure_levels
from jointnet.impact.sides import JointGap
from jointnet.sim.exact import GapSystem

#: The bilinear oscillator: a mass M on a spring K0, striking a stop of stiffness KS at
#: +-EPS. The stop is a mass MY << M on its spring, so that the contact is a rigid gap
#: of the exact integrator; the motion is then the bilinear one up to O(MY / M).
M, K0, KS, MY, EPS = 1.0, 1000.0, 3000.0, 1e-5, 1e-3


def bilinear_gap() -> JointGap:
    """The oscillator as a one-gap system in ``z = (r, x)``: the gap ``r = x - y`` and the
    mass's displacement ``x`` (the reference; ``x = y`` is the contact mode)."""
    T = np.array([[0.0, 1.0], [-1.0, 1.0]])  # (x, y) = T (r, x)
    Mz = T.T @ np.diag([M, MY]) @ T
    Kz = T.T @ np.diag([K0, KS]) @ T
    s = GapSystem(
        Mz, Kz, np.zeros((2, 2)), np.zeros(2), np.array([[1.0, 0.0]]), np.array([EPS]),
        np.array([0.0]), np.array([0.0, 1.0]), np.array([0]),
    )  # fmt: skip
    return JointGap(s, 0, EPS)


def test_measured_period_is_the_bilinear_oscillators():
    jg = bilinear_gap()
    t_c = 2 * math.pi * math.sqrt((M + MY) / (K0 + KS))  # s, the contact period
    law = force_law([EPS], [K0, K0 + KS], M)  # F = K0 w + KS (|w| - EPS): Eq. (2)'s oscillator
    pts = measure_levels(jg, EPS, np.array([1.5, 4.5, 13.5]), 0.0, t_c)
    for p in pts:
        assert p.measured and p.balance_error < 1e-9
        # the level's mean peak: the stop's plastic impacts lose a fraction ~MY/M a cycle
        exact = float(period(law, p.rho * EPS))
        # 5e-5: the stop's mass moves with M in contact (MY/M = 1e-5; measured 3.5e-6 -
        # 5.5e-6 from rho 1.2 to 40); the floating and contact periods differ by a factor
        # 2, so a period of the wrong segment or cycle count would miss by percents
        assert p.period * t_c == pytest.approx(exact, rel=5e-5)
    tab = drop_table(pts, EPS)
    assert tab.period is not None and tab.period.size == tab.rho.size


def test_period_tables_are_checked_and_carried():
    with pytest.raises(InputError, match="period"):
        ImpactDrop(np.array([1.5, 4.5]), np.array([0.1, 0.1]), 1e-3, period=np.array([1.1]))
    with pytest.raises(InputError, match="period"):
        ImpactDrop(np.array([1.5]), np.array([0.1]), 1e-3, period=np.array([0.0]))
    a = ImpactDrop(np.array([1.5, 4.5]), np.array([0.1, 0.2]), 1e-3, period=np.array([1.2, 1.1]))
    b = ImpactDrop(np.array([3.0]), np.array([0.3]), 1e-3, period=np.array([1.0]))
    assert a.scaled(2e-3).period.tolist() == [1.2, 1.1]
    m = mix_drops([a, b], [0.5, 0.5], 1e-3)
    # on the union of the levels, each table read linearly and held at its ends
    np.testing.assert_allclose(m.period, [1.1, 1.075, 1.05], rtol=1e-12)
    assert mix_drops([a, dataclasses.replace(b, period=None)], [0.5, 0.5], 1e-3).period is None
