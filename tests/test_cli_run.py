"""Tests of ``jointnet run``: the whole-structure decay from the command line."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from jointnet.cli import main


@pytest.fixture(scope="module")
def config2_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "c2"
    code = main(["run", "--example", "paper-config2", "-o", str(out), "--cycles", "200"])
    assert code == 0
    return out


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_run_writes_every_output(config2_run) -> None:
    out = config2_run
    for name in ("decay.csv", "joints.csv", "summary.json", "model/paper-config2.toml"):
        assert (out / name).is_file(), name
    for plot in ("envelope", "log_decrement", "frequency", "contact_timeline", "loss_share"):
        png = out / f"{plot}_mode1.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # no temporary files left by the atomic writers
    assert not list(out.glob(".*.tmp"))


def test_run_tables_agree_with_the_library(config2_run) -> None:
    import jointnet

    out = config2_run
    model = jointnet.load(out / "model" / "paper-config2.toml")
    d = jointnet.predict_decay(model, 1, cycles=200)
    rows = _read_csv(out / "decay.csv")
    assert len(rows) == d.n_cycles
    peak = np.array([float(r["peak_m"]) for r in rows])
    np.testing.assert_allclose(peak, d.peak_m, rtol=1e-15)  # repr() round-trips doubles
    t = np.array([float(r["t_s"]) for r in rows])
    np.testing.assert_allclose(t, d.t_s, rtol=1e-15)  # repr() round-trips doubles
    summ = json.loads((out / "summary.json").read_text())
    m = summ["modes"][0]
    assert m["n_cycles"] == d.n_cycles and m["stop_reason"] == d.stop_reason
    # the 50 % time, recomputed from the CSV by linear interpolation of the envelope
    ys = np.concatenate(([d.peak0], peak))
    ts = np.concatenate(([0.0], t))
    k = int(np.argmax(ys <= 0.5 * d.peak0))
    t50 = ts[k - 1] + (ts[k] - ts[k - 1]) * (ys[k - 1] - 0.5 * d.peak0) / (ys[k - 1] - ys[k])
    np.testing.assert_allclose(m["t50_s"], t50, rtol=1e-12)  # same interpolation
    joints = _read_csv(out / "joints.csv")
    assert [j["joint"] for j in joints] == list(d.joint_names)
    assert joints[0]["kind"] == "clearance"
    # the joint shares and the structural share add up to the whole dissipated energy
    share_j = sum(float(j["loss_share"]) for j in joints)
    share_all = sum(m["loss_share_by_mechanism"].values())
    np.testing.assert_allclose(share_all, 1.0, rtol=1e-12)  # fractions of one total
    np.testing.assert_allclose(  # joints' part of the total; rounding only
        share_j, 1.0 - m["loss_share_by_mechanism"]["structural"], rtol=1e-10
    )
    # the pin stops making contact at the time joints.csv gives, inside that cycle
    i = int(joints[0]["switch_cycle"]) - 1
    assert ts[i] <= float(joints[0]["switch_t_s"]) <= ts[i + 1]


def test_run_json_prints_summary_and_per_cycle_arrays(tmp_path, capsys) -> None:
    out = tmp_path / "c1"
    code = main(
        ["run", "--example", "paper-config1-small-clearance", "-o", str(out), "--json",
         "--no-plot"]
    )  # fmt: skip
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    cyc = data["cycles"][0]
    for key in ("t_s", "peak_m", "freq_hz", "delta_exact", "xi", "xi_joint", "contact"):
        assert key in cyc, key
    n = len(cyc["t_s"])
    assert np.shape(cyc["xi_joint"]) == (n, 1) and np.shape(cyc["contact"]) == (n, 1)
    # per joint loss factors and structural add up to the cycle's loss factor
    xi = np.array(cyc["xi"])
    parts = np.array(cyc["xi_joint"]).sum(axis=1) + np.array(cyc["xi_mechanism"]["structural"])
    np.testing.assert_allclose(parts, xi, rtol=1e-12)  # a sum of the same numbers
    assert data["modes"][0]["dominant_joints"][0]["kind"] == "small_clearance"
    assert not list(out.glob("*.png"))


def test_run_text_summary(config2_run, capsys, tmp_path) -> None:
    code = main(
        ["run", str(config2_run / "model" / "paper-config2.toml"), "-o", str(tmp_path / "o"),
         "--no-plot", "--cycles", "50"]
    )  # fmt: skip
    assert code == 0
    text = capsys.readouterr().out
    assert "mode 1: all joints in contact" in text
    assert "time to 50 %" in text and "joints that dominate the loss" in text
    assert "pin:" in text


@pytest.mark.parametrize(
    "argv, item",
    [
        (["run"], "MODEL"),
        (["run", "nonexistent.toml"], "no such file"),
        (["run", "--example", "paper-config2", "--cycles", "0"], "--cycles"),
        (["run", "--example", "no-such-example"], "unknown example"),
    ],
)
def test_run_bad_input_exits_2(argv, item, tmp_path, capsys) -> None:
    code = main([*argv, "-o", str(tmp_path / "x")])
    assert code == 2
    assert item in capsys.readouterr().err


def test_run_old_no_plots_flag_still_works_with_a_warning_line(tmp_path, capsys) -> None:
    # --no-plots was renamed --no-plot (the name of every other command); one release
    out = tmp_path / "old"
    argv = ["run", "--example", "paper-config1-small-clearance", "-o", str(out), "--cycles", "5",
            "--no-plots"]  # fmt: skip
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "warning: --no-plots is deprecated: use --no-plot" in err
    assert not list(out.glob("*.png"))
