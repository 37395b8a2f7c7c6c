"""The one-mass force law's frequency against the penalty reference (docs/force-law.md,
*The one-mass reading against the structure*): configuration 1 without friction or
damping, released from 20 mm.

The force law gives every state the contact mode's modal mass, so the reference
coordinate keeps its speed across the clearance (Eq. 3 for this mechanism). The beam
turns about the pin with the contact mode's momentum instead: the coordinate moves at
``c = sqrt(MAC m*_c / m*_f)`` times its contact speed (0.853). The reference's
frequency, from the up-crossings of its reference DOF, must sit at the projected value,
not at Eq. (3).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from jointnet.catalogue import write_structure_files
from jointnet.io import load
from jointnet.reduction import nested_states
from jointnet.reduction.joint_modes import joint_modes
from jointnet.sim.penalty import simulate


def _upcrossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def test_configuration1_floating_speed_is_the_projected_contact_speed(tmp_path):
    path = write_structure_files("paper-config1-small-clearance", tmp_path, force=True)["model"]
    text = path.read_text()
    assert "mu = 0.3" in text and "delta_sl = 0.01" in text
    path.write_text(
        text.replace("mu = 0.3", "mu = 0.0").replace("delta_sl = 0.01", "delta_sl = 0.0")
    )
    model = load(path)
    jm = joint_modes(model, 1)
    ns = nested_states(jm)
    eps, f1 = float(jm.eps_ref[0]), float(jm.f_contact)
    m, mac = np.asarray(ns.m_star), np.asarray(ns.mac_previous)
    c = math.sqrt(mac[1] * m[0] / m[1])
    # a clamped cantilever's first mode against the rigid turn about its root:
    # m*_f / m*_c = 4/3 and the mass-weighted MAC 0.9707 (Euler-Bernoulli shapes)
    assert c == pytest.approx(0.8532, abs=2e-3)

    h = simulate(model, mode=1, amplitude=0.02, cycles=5, progress=False)
    tu = _upcrossings(np.asarray(h.t), np.asarray(h.w) - h.w_centre)
    f_ref = float(np.mean(1.0 / np.diff(tu)[1:]))  # the release's cycle left out
    a = float(np.mean(h.amplitude[1:])) - eps  # overshoot at the cycles' mean peak
    w1 = 2 * math.pi * f1
    # one cycle: two half-periods in contact plus two crossings of 2 eps at speed u
    f_eq3 = 1.0 / (2 * math.pi / w1 + 4 * eps / (w1 * a))
    f_proj = 1.0 / (2 * math.pi / w1 + 4 * eps / (c * w1 * a))
    # measured: Eq. (3) +7.1 %, projected +0.3 % (docs/force-law.md); the bounds leave
    # room for the penalty contact's chatter, which moves single runs by about 1 %
    assert f_eq3 / f_ref - 1 > 0.05
    assert abs(f_proj / f_ref - 1) < 0.02
