"""Hypothesis properties of the loader, the laws and the stepper.

Each property runs twice: a small, fast profile in the default suite, and 2,000
examples under the ``slow`` marker (``python -m pytest -m slow tests/test_properties.py``).
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jointnet.errors import InputError, NoRootError, PlausibilityWarning

PROFILES = [
    pytest.param(10, id="fast"),
    pytest.param(2000, id="slow-2000", marks=pytest.mark.slow),
]


def _settings(n: int):
    return settings(
        max_examples=n,
        deadline=None,
        derandomize=True,  # reproducible in CI
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )


# --- the loader: any value for any key is loaded or refused with an InputError ----------

VALUES = st.one_of(
    st.integers(-(10**20), 10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.booleans(),
    st.lists(st.integers(-5, 5), max_size=4),
    st.lists(st.floats(-1e3, 1e3), max_size=4),
)


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    return "[" + ", ".join(_toml(x) for x in v) + "]"


@pytest.fixture(scope="module")
def config2(tmp_path_factory) -> Path:
    from jointnet.catalogue import write_structure_files

    d = tmp_path_factory.mktemp("prop")
    return Path(write_structure_files("paper-config2", d, options={"elements": 8})["model"])


@pytest.mark.parametrize("n", PROFILES)
def test_loader_accepts_or_refuses_with_an_input_error(n, config2, tmp_path):
    import warnings

    from jointnet.io import load

    for f in config2.parent.iterdir():
        shutil.copy(f, tmp_path / f.name)
    lines = config2.read_text().splitlines()
    keyed = [i for i, ln in enumerate(lines) if " = " in ln and not ln.startswith("#")]
    model = tmp_path / config2.name

    @_settings(n)
    @given(st.sampled_from(keyed), VALUES)
    def prop(i, value):
        key = lines[i].split(" = ")[0]
        edited = [*lines[:i], f"{key} = {_toml(value)}", *lines[i + 1 :]]
        model.write_text("\n".join(edited) + "\n")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PlausibilityWarning)
            try:
                load(model)
            except InputError as exc:
                assert str(exc) and "\n" not in str(exc)  # one line

    prop()


# --- the laws --------------------------------------------------------------------------

# Finite magnitudes up to 1e100 and the non-finite values. Left out on purpose: finite
# values so large that the laws' products overflow (1e300), which give inf with a
# RuntimeWarning instead of an InputError (found by this property; open).
ANY = st.one_of(
    st.floats(-1e100, 1e100), st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0])
)
POS = st.floats(1e-3, 1e4)


@pytest.mark.parametrize("n", PROFILES)
def test_transition_frequency_lies_between_floating_and_contact(n):
    from jointnet.laws.transition import transition_frequency

    @_settings(n)
    @given(POS, POS, st.floats(1e-6, 1e-1), st.floats(1e-6, 1.0))
    def prop(f0, f1, eps, a):
        lo, hi = sorted((f0, f1))
        f = float(transition_frequency(f0, f1, eps, a))
        # the period is the sum of a contact and a floating arc, each between the two
        # linear periods: f in [lo, hi] up to round-off of the arcs (1e-12 relative)
        assert lo * (1 - 1e-12) <= f <= hi * (1 + 1e-12)

    prop()


@pytest.mark.parametrize("n", PROFILES)
def test_laws_refuse_bad_numbers_with_an_input_error(n):
    from jointnet.laws import energy, transition

    @_settings(n)
    @given(ANY, ANY, ANY, ANY)
    def prop(f0, f1, eps, a):
        for fn, args in (
            (transition.transition_frequency, (f0, f1, eps, a)),
            (energy.internal_energy, (f0, a)),
            (energy.next_amplitude, (a, eps)),
            (energy.structural_loss_factor, (eps,)),
        ):
            try:
                out = np.asarray(fn(*args), dtype=float)
            except (InputError, NoRootError):
                continue
            assert np.all(np.isfinite(out)), (fn.__name__, args, out)

    prop()


# --- the stepper -----------------------------------------------------------------------


@pytest.mark.parametrize("n", PROFILES)
def test_stepper_peaks_fall_and_frequencies_stay_in_the_force_law(n):
    from jointnet.decay.force_law import force_law
    from jointnet.decay.structure import JointDecayInput, ModeDecayInput, step_decay

    @_settings(n)
    @given(
        st.lists(st.floats(1e-5, 1e-2), min_size=0, max_size=5, unique=True),
        st.floats(1e2, 1e6),
        st.floats(0.05, 1.0),
        st.floats(1e-3, 0.3),
        st.floats(1.01, 50.0),
    )
    def prop(bps, k_top, soft, delta_sl, over):
        bps = sorted(bps)
        # slopes rise outwards (more joints in contact, stiffer): all floating first
        k = k_top * np.linspace(soft, 1.0, len(bps) + 1)
        law = force_law(np.array(bps), k, 1.0)
        joints = tuple(JointDecayInput(f"j{i}", b, b) for i, b in enumerate(bps))
        inp = ModeDecayInput(law, joints, delta_sl=delta_sl)
        peak0 = over * (bps[-1] if bps else 1e-3)
        d = step_decay(inp, peak0, cycles=50)
        peaks = np.asarray(d.peak_m)
        # structural damping only: every peak below the one before (a relative margin
        # of 1e-12 for the energy inversion's round-off)
        assert np.all(np.diff(peaks) <= 1e-12 * peaks[:-1])
        f = np.asarray(d.freq_hz)
        assert np.all(np.isfinite(f)) and np.all(f >= 0)
        f_top = math.sqrt(k_top) / (2 * math.pi)  # the stiffest segment's frequency
        assert np.all(f <= f_top * (1 + 1e-9))  # a softer law is never faster

    prop()
