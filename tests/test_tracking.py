"""The prediction follows the right mode on every valid model (issue 11, Build item 5).

- The switch point ``eps_ref`` is defined for any reference DOF that moves in the
  contact mode: configuration 2 with the pin left of mid-span (the reference on the
  shorter half, which stays still in the followed floating mode).
- The followed released mode never lies above the eigenvalue it comes from
  (interlacing): a hinged mast whose first two modes are 0.8 % apart.
"""


import numpy as np
import pytest

import jointnet
from jointnet.builders.mast import deployable_mast, write_mast
from jointnet.decay.structure import predict_decay
from jointnet.errors import InputError
from jointnet.fe import assemble
from jointnet.reduction import joint_modes, nested_states
from jointnet.reduction.basis import eig_lowest
from jointnet.reduction.joint_modes import _switch_point
from jointnet.reduction.ritz import TRACK_RTOL, TrackingError, track

# eps_ref = eps |psi(ref)| / |Delta(psi)| is a ratio of two displacements of one
# converged eigenvector: measured within 3.1e-11 of eps (reduced and exact solves).
EPS_RTOL = 1e-8
# A released state's followed eigenvalue is at most the bound times (1 + TRACK_RTOL)
# (ritz.track): cluster means within CLUSTER_RTOL, eigensolver errors far below.
# In frequency that is half of it.
F_RTOL = TRACK_RTOL / 2


def _config2(tmp_path, pin_position, elements):
    from jointnet.paper import Config2, write_fe_model

    d = tmp_path / f"c2_{pin_position:g}"
    cfg = Config2(pin_position=pin_position)
    return jointnet.load(write_fe_model(cfg, d, elements=elements)[0])


@pytest.mark.parametrize("pos", [0.40, 0.45, 0.48])
@pytest.mark.parametrize("exact", [False, True])
def test_configuration_2_pin_left_of_mid_span_switches_at_its_clearance(tmp_path, pos, exact):
    # The reference (the pin node's uy on the left half) is on the shorter half: the
    # followed floating mode is the longer half's cantilever, which leaves it still.
    # In contact both pin nodes move together, so the structure is the mirror image of
    # a pin right of mid-span with the reference on the other pin node: the joint
    # closes at its own clearance there, and so here.
    model = _config2(tmp_path, pos, elements=20)
    jm = joint_modes(model, 1, exact=exact)
    eps = 1e-3
    assert np.isfinite(jm.eps_ref[0]) and jm.eps_ref[0] > 0
    np.testing.assert_allclose(jm.eps_ref[0], eps, rtol=EPS_RTOL)
    assert jm.normalisation == ("mass",)  # the reference is still in the followed mode
    # the followed mode is the longer (lower) half's, at or below the contact frequency;
    # the switch is read in the reference half's own cantilever mode, above it
    assert jm.f_noncontact[0] <= jm.f_contact * (1 + F_RTOL)
    assert jm.f_switch[0] > jm.f_contact
    d = predict_decay(model, 1)
    assert d.n_cycles > 1 and np.all(np.isfinite(d.peak_m))
    assert np.any(np.asarray(d.contact))  # the pin impacts at the start


def test_configuration_2_mirror_images_predict_the_same_decay(tmp_path) -> None:
    # 0.45 with the reference on the shorter half is 0.55 mirrored with the reference
    # on the other pin node (same contact motion): the same prediction. Measured
    # peaks within 2e-12 of each other (the eps_ref differ by rounding, 3e-12). With
    # Eq. (28): the measured impact law simulates a chaotic impact sequence, which
    # rounding differences between the two meshes send apart (docs/theory.md §4b).
    left = predict_decay(_config2(tmp_path, 0.45, elements=20), 1, impact_law="paper")
    right = predict_decay(_config2(tmp_path, 0.55, elements=20), 1, impact_law="paper")
    assert left.n_cycles == right.n_cycles
    np.testing.assert_allclose(left.peak_m, right.peak_m, rtol=1e-9)
    np.testing.assert_allclose(left.freq_hz, right.freq_hz, rtol=1e-9)


def test_configuration_2_mid_span_pin_never_switches(tmp_path) -> None:
    # At mid-span the first mode is both halves' cantilever mode in phase: the pin
    # carries no force and never opens (the time-domain reference records no contact).
    model = _config2(tmp_path, 0.50, elements=20)
    for exact in (False, True):
        jm = joint_modes(model, 1, exact=exact)
        assert np.isinf(jm.eps_ref[0])
    d = predict_decay(model, 1)
    assert not np.any(np.asarray(d.contact))
    # structural damping alone: the same decrement every cycle (rounding: 1e-12)
    r = np.asarray(d.peak_m[1:]) / np.asarray(d.peak_m[:-1])
    np.testing.assert_allclose(r, r[0], rtol=1e-9)


def test_a_reference_that_does_not_move_in_the_contact_mode_is_an_input_error(
    tmp_path,
) -> None:
    model = _config2(tmp_path, 0.45, elements=20)
    path = model.source
    text = path.read_text().replace('direction = "uy"', 'direction = "ux"')
    path.write_text(text)
    model = jointnet.load(path)
    with pytest.raises(InputError, match="reference"):
        predict_decay(model, 1)


def test_switch_point_without_a_moving_released_mode_says_why(tmp_path) -> None:
    model = _config2(tmp_path, 0.45, elements=4)
    sides = (np.array([1.0]), np.array([0.0]))
    with pytest.raises(InputError, match="switch point"):
        _switch_point(np.array([1e-3]), np.array([1]), np.array([1.0]), 0.0, sides, True,
                      model, 0, 1.0)  # fmt: skip
    # a joint that does not open (symmetry) switches never; no reference: undefined
    tiny = np.array([1e-13])
    assert np.isinf(_switch_point(np.array([1e-3]), np.array([1]), tiny, 1.0, sides, True,
                                  model, 0, 1.0))  # fmt: skip
    assert np.isnan(_switch_point(np.array([1e-3]), np.array([1]), tiny, 1.0, sides, False,
                                  model, 0, 1.0))  # fmt: skip


def test_track_never_follows_above_the_bound() -> None:
    theta = np.array([1.0, 2.0, 3.0])
    # the shape split (largest MAC 0.45, above the followed group): the part at or below
    t = track(theta, np.eye(3), np.sqrt([0.3, 0.25, 0.45]), 1.0, 0, 1e-6, bound=1.5)
    assert t.theta == 1.0 and not t.capped
    # a turned pair (within the group's top): the shape is kept, the eigenvalue capped
    t = track(theta, np.eye(3), np.sqrt([0.3, 0.45, 0.25]), 1.0, 0, 1e-6, bound=1.5, top=2.0)
    assert t.theta == 1.5 and t.theta_mode == 2.0 and t.capped
    # a split shape does not fall into a mechanism unless nothing else is left
    theta0 = np.array([0.0, 1.0, 3.0])
    t = track(theta0, np.eye(3), np.sqrt([0.35, 0.2, 0.45]), 1.0, 0, 1e-6, bound=1.5)
    assert t.theta == 1.0 and not t.floating
    with pytest.raises(TrackingError):
        track(np.array([2.0, 3.0]), np.eye(2), np.sqrt([0.3, 0.7]) * [1, 0.5], 1.0, 0,
              1e-6, bound=1.5)  # fmt: skip


@pytest.fixture(scope="module")
def close_pair_mast(tmp_path_factory):
    """4-bay square hinged mast, 16 knee hinges, first two modes 0.8 % apart."""
    d = tmp_path_factory.mktemp("mast")
    spec = deployable_mast(bays=4, batten_hinges=False, instrument_mass=0.2)
    write_mast(spec, d)
    return jointnet.load(d / "mast.toml")


def test_close_pair_mast_floating_frequencies_at_most_the_contact_one(close_pair_mast):
    s = assemble(close_pair_mast)
    lam, _, _ = eig_lowest(s.K, s.M, 2, 0.0)
    f12 = np.sqrt(lam)
    assert 0 < f12[1] / f12[0] - 1 < 0.01  # measured 0.78 %
    # Before: eight knees floated above the contact mode (61.92 against 61.67 Hz), the
    # nested states rose to 75.6 Hz and ended at 15.3 Hz on a mode unlike the contact
    # one. The all-knees-floating state's mode like the contact one (MAC 0.975) is at
    # 4.04 Hz.
    red = joint_modes(close_pair_mast, 1)
    ex = joint_modes(close_pair_mast, 1, exact=True)
    for jm in (red, ex):
        assert np.all(jm.f_noncontact <= jm.f_contact * (1 + F_RTOL))
    np.testing.assert_allclose(red.f_noncontact, ex.f_noncontact, rtol=1e-4)  # 1.2e-9
    np.testing.assert_allclose(red.eps_ref, ex.eps_ref, rtol=1e-3)  # 2.4e-7
    ns = nested_states(red)
    nx = nested_states(red, exact=True)
    for st in (ns, nx):
        f = np.asarray(st.freq_hz)
        assert np.all(f[1:] <= f[:-1] * (1 + F_RTOL))
        assert f[-1] < 0.1 * f[0]  # every knee floating: the mast is soft (4.04 Hz)
    np.testing.assert_allclose(ns.freq_hz, nx.freq_hz, rtol=1e-3)  # 8.2e-10
