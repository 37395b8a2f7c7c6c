"""Tests of ``jointnet compare`` and its metrics."""

from __future__ import annotations

import json
import types

import numpy as np

from jointnet.cli import main
from jointnet.validation import compare_metrics, time_to_fraction


def test_time_to_fraction_interpolates_between_peaks():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    a = np.array([1.0, 0.8, 0.4, 0.1])
    # 0.5 lies 3/4 of the way from 0.8 (t = 1) to 0.4 (t = 2).
    # an interpolation of decimal inputs (0.8, 0.4 are not binary): a few roundings, which
    # the differences 0.8 - 0.5, 0.8 - 0.4 amplify ~3x; 4e-15 is ~18 ulp
    np.testing.assert_allclose(time_to_fraction(t, a, 0.5), 1.75, rtol=4e-15)
    assert np.isnan(time_to_fraction(t, a, 0.01))


def _history(peak_t, amp, freq, last):
    return types.SimpleNamespace(
        amplitude=np.asarray(amp),
        peak_t=np.asarray(peak_t),
        n_cycles=len(freq),
        freq_hz=np.asarray(freq),
        joint_names=("j",),
        last_contact_t=np.array([last]),
    )


def _decay(t_s, peaks, freq, switch):
    t_s = np.asarray(t_s)
    peaks = np.asarray(peaks)
    return types.SimpleNamespace(
        t_s=t_s,
        peak0=1.0,
        peak_m=peaks,
        freq_hz=np.asarray(freq),
        n_cycles=t_s.size,
        peak_start=np.r_[1.0, peaks[:-1]],
        joint_names=("j",),
        switch_t_s=np.array([switch]),
        contact=np.zeros((t_s.size, 1), bool),
    )


def test_compare_metrics_on_known_numbers():
    h = _history([0, 1, 2, 3, 4], [1.0, 0.8, 0.6, 0.4, 0.05], [1.0, 1.0, 1.0, 1.0], 3.0)
    d = _decay([1.1, 2.2, 3.3, 4.4], [0.8, 0.6, 0.4, 0.05], [1.0, 1.02, 0.97, 1.0], 3.3)
    m = compare_metrics(h, d)
    # t50: sim 2.5 s (0.6 -> 0.4), pred 2.75 s: +10 %.
    np.testing.assert_allclose(m["t50"]["rel_err"], 0.1, rtol=1e-12)  # exact arithmetic
    # frequencies over the cycles before t10 (sim t10 = 3 + 0.3/0.35 s -> 4 cycles).
    np.testing.assert_allclose(m["freq"]["max_rel_err"], 0.03, rtol=1e-12)  # exact
    # last contact: (3.3 - 3.0) / t10_sim.
    t10 = 3.0 + (0.4 - 0.1) / (0.4 - 0.05)
    np.testing.assert_allclose(
        m["last_contact"]["max_abs_err_rel_decay_time"], 0.3 / t10, rtol=1e-12
    )  # exact arithmetic
    assert m["met"] == {"t50": True, "freq": False, "last_contact": True}


def test_compare_cli_writes_json_with_metrics_and_timing(tmp_path, capsys):
    from jointnet.catalogue import write_structure_files

    model = write_structure_files("paper-config2", tmp_path, options={"elements": 10})["model"]
    out = tmp_path / "cmp"
    args = ["compare", str(model), "-o", str(out), "--n-modes", "2", "--cycles", "3", "--json"]
    assert main(args) == 0
    info = json.loads(capsys.readouterr().out)
    saved = json.loads((out / "compare.json").read_text())
    assert saved["metrics"].keys() == info["metrics"].keys()
    assert info["timing"]["ratio_sim_over_pred"] > 0
    assert info["simulation"]["n_cycles"] == 3
    assert (out / "compare.png").is_file() and (out / "cycles.csv").is_file()
    assert not (out / "simulate.json").exists()
